//! Tests of the crossing-free tools: ruin and recreate keeps plans crossing free and complete,
//! the guard allows exactly the moves that add no crossing (also in release builds, where its
//! debug recount is off), the paid guarded local search never adds crossings (its window count
//! is checked against a full recount by a `debug_assert` in `guard_allows`), the untangling's
//! sweep finds the crossings a comparison of every pair of routes finds, in the same order, and
//! `Crossings::Avoid` returns crossing-free plans.

use super::super::data::Data;
use super::super::ls::Ls;
use super::super::rng::Rng;
use super::super::step::{CLEAN_RUIN_FROM, Step};
use super::super::{Crossings, Objective, Params, polar_tour, run, split};
use super::{Geo, Guard, count, ruin};
use crate::model::{Convention, Distances, Fleet, Id, Instance, Node, Point, Robot};

/// `n` random sites around a central depot, with an unlimited fleet of capacity `cap`.
fn random_instance(n: usize, cap: f64, seed: u64) -> Instance {
    let mut rng = Rng::new(seed);
    let nodes: Vec<Node> = (0..=n)
        .map(|i| {
            let (x, y, t) = if i == 0 {
                (500.0, 500.0, 0.0)
            } else {
                (
                    rng.below(1_000_000) as f64 / 1000.0,
                    rng.below(1_000_000) as f64 / 1000.0,
                    1.0 + rng.below(9) as f64,
                )
            };
            Node {
                id: Id::Num(i as u64),
                pos: Some(Point::new(x, y)),
                task_energy: t,
            }
        })
        .collect();
    let pos = nodes.iter().map(|n| n.pos.unwrap()).collect();
    Instance {
        name: "t".into(),
        nodes,
        fleet: Fleet::unlimited(Robot::new(Id::Num(1), cap, 0.0)),
        dist: Distances::Euclidean {
            pos,
            convention: Convention::Exact,
        },
        excluded: vec![],
        network: None,
    }
}

fn keeps_limits(data: &Data, routes: &[Vec<u32>]) -> bool {
    routes.iter().enumerate().all(|(k, r)| {
        let (mut dist, mut prev) = (0, 0usize);
        for &s in r {
            dist += data.d(prev, s as usize);
            prev = s as usize;
        }
        if !r.is_empty() {
            dist += data.d(prev, 0);
        }
        let task = r.iter().map(|&s| data.task[s as usize]).sum();
        data.slots[k].excess(dist, task, r.len()).none()
    })
}

#[test]
fn ruin_and_recreate_keeps_plans_crossing_free_and_complete() {
    let inst = random_instance(60, 40.0, 3);
    let data = Data::new(&inst, 30, 10);
    let geo = Geo::new(&inst).unwrap();
    // Routes in disjoint sectors around the depot (no two sites at one angle) do not cross.
    let start = split::split(
        &data,
        &data.initial_penalty().times(1e6),
        &polar_tour(&inst),
        30,
    );
    assert_eq!(count(&inst, &start), 0);
    let mut rng = Rng::new(5);
    let mut done = 0;
    for _ in 0..60 {
        let mut routes = start.clone();
        if !ruin::ruin_recreate(&geo, &data, &mut routes, &mut rng, 10) {
            continue;
        }
        done += 1;
        assert_eq!(
            count(&inst, &routes),
            0,
            "ruin and recreate added a crossing"
        );
        assert!(keeps_limits(&data, &routes));
        let mut sites: Vec<u32> = routes.concat();
        sites.sort_unstable();
        assert_eq!(sites, (1..=60).collect::<Vec<u32>>());
    }
    assert!(done > 30, "ruin and recreate rarely succeeds: {done}");
}

#[test]
fn the_crossing_free_ruin_of_a_large_instance_leaves_no_crossing() {
    // Without local search the recreate bends the sectors of the start, so that shortcuts over
    // strings can cross other routes; the ruin must leave those strings in.
    let n = CLEAN_RUIN_FROM;
    let inst = random_instance(n, 40.0, 4);
    let data = Data::new(&inst, 20, 10);
    let tour = polar_tour(&inst);
    let start = split::split(&data, &data.initial_penalty().times(1e6), &tour, 20);
    let mut ls = Ls::new(&data, false);
    let mut step = Step::new(&data, &mut ls, start);
    step.geo = Some(Geo::new(&inst).unwrap());
    let mut rng = Rng::new(9);
    let mut kept = 0;
    for i in 0..300 {
        step.ruin(&mut rng);
        let ruined = step.ls.export();
        assert_eq!(
            count(&inst, &ruined),
            0,
            "step {i}: the ruin left a crossing"
        );
        step.recreate(&mut rng);
        let routes = step.ls.export();
        let mut sites = routes.concat();
        sites.sort_unstable();
        assert_eq!(
            sites,
            (1..=n as u32).collect::<Vec<u32>>(),
            "step {i}: a site is missing or twice in the plan"
        );
        if count(&inst, &routes) == 0 {
            kept += 1;
            let total = step.ls.total();
            step.accept(total);
        } else {
            step.reject();
        }
    }
    assert!(kept > 100, "{kept} steps kept");
}

#[test]
fn the_paid_guarded_search_never_adds_crossings() {
    let inst = random_instance(50, 45.0, 8);
    let data = Data::new(&inst, 25, 10);
    let mut rng = Rng::new(2);
    for round in 0..5 {
        let mut tour: Vec<u32> = (1..=50).collect();
        rng.shuffle(&mut tour);
        let pen = data.initial_penalty().times(1e4);
        let routes = split::split(&data, &pen, &tour, 25);
        let before = count(&inst, &routes);
        let mut ls = Ls::new(&data, false);
        ls.guard = Some(Guard::new(Geo::new(&inst).unwrap()));
        ls.load(&routes);
        ls.set_crossing_value(if round % 2 == 0 { 0.0 } else { 1e5 });
        ls.run(&mut rng, pen, &mut || false);
        let after = count(&inst, &ls.export());
        assert!(after <= before, "round {round}: {before} -> {after}");
        if round % 2 == 1 {
            assert!(after < before, "paid crossings were not removed: {before}");
        }
    }
}

#[test]
fn avoid_returns_crossing_free_plans_the_same_for_the_same_seed() {
    for seed in 0..3 {
        let inst = random_instance(40, 30.0, 20 + seed);
        let params = Params {
            seed,
            time_limit: None,
            iterations: Some(100),
            crossings: Crossings::Avoid,
            objective: Objective::Energy,
            stop: None,
        };
        let plan = run(&inst, &params, None, &mut |_| {});
        let report = crate::plan::Report::new(&inst, &plan);
        assert!(report.feasible);
        assert_eq!(report.crossings, Some(0), "seed {seed}");
        let again = run(&inst, &params, None, &mut |_| {});
        assert_eq!(
            plan.routes.iter().map(|r| &r.sites).collect::<Vec<_>>(),
            again.routes.iter().map(|r| &r.sites).collect::<Vec<_>>()
        );
    }
}

/// A random rewrite of routes `a` and `b`: a site moved from `a` into `b`, a reversed stretch
/// of `a` (when `b == a`), or exchanged tails.
fn random_move(rng: &mut Rng, ra: &[u32], rb: &[u32], same: bool) -> (Vec<u32>, Vec<u32>) {
    let (mut na, mut nb) = (ra.to_vec(), rb.to_vec());
    if same {
        let (i, j) = (rng.below(na.len()), rng.below(na.len()));
        na[i.min(j)..=i.max(j)].reverse();
    } else if rng.below(2) == 0 {
        let s = na.remove(rng.below(na.len()));
        nb.insert(rng.below(nb.len() + 1), s);
    } else {
        let (i, j) = (rng.below(na.len() + 1), rng.below(nb.len() + 1));
        let (ta, tb) = (na.split_off(i), nb.split_off(j));
        na.extend(tb);
        nb.extend(ta);
    }
    (na, nb)
}

#[test]
fn the_guard_allows_exactly_the_moves_that_add_no_crossing() {
    let inst = random_instance(40, 30.0, 11);
    let data = Data::new(&inst, 20, 10);
    let mut rng = Rng::new(5);
    let mut tour: Vec<u32> = (1..=40).collect();
    rng.shuffle(&mut tour);
    // A tangled start: the guard's budget (the crossings a move removes) is rarely zero.
    let routes = split::split(&data, &data.initial_penalty(), &tour, 20);
    let mut ls = Ls::new(&data, false);
    ls.guard = Some(Guard::new(Geo::new(&inst).unwrap()));
    ls.load(&routes);
    let m = routes.len();
    let (mut allowed, mut refused) = (0, 0);
    for trial in 0..3000 {
        let cur = ls.export();
        let used: Vec<usize> = (0..m).filter(|&k| !cur[k].is_empty()).collect();
        let a = used[rng.below(used.len())];
        let b = if rng.below(3) == 0 { a } else { rng.below(m) };
        let (na, nb) = random_move(&mut rng, &cur[a], &cur[b], a == b);
        let mut after = cur.clone();
        after[a] = na.clone();
        if b != a {
            after[b] = nb.clone();
        }
        let full = count(&inst, &after) as i64 - count(&inst, &cur) as i64;
        (ls.ba, ls.bb) = (na, nb);
        let ok = ls.guard_allows(a, b, -1e9);
        assert_eq!(ok, full <= 0, "trial {trial}: change of crossings {full}");
        if ok {
            // As `Ls::commit` does; otherwise, now and then, a change behind the guard's back.
            allowed += 1;
            ls.moves += 1;
            ls.rewrite(a, &after[a]);
            ls.rewrite(b, &after[b]);
        } else {
            refused += 1;
            if trial % 7 == 0 {
                ls.moves += 1;
                ls.rewrite(a, &after[a]);
                ls.rewrite(b, &after[b]);
            }
        }
        assert_eq!(ls.guard_crossings(), Some(count(&inst, &ls.export())));
    }
    assert!(
        allowed > 300 && refused > 300,
        "{allowed} allowed, {refused} refused"
    );
}

/// The untangling's crossings, by the old comparison of every pair of routes: the first
/// `max` in the order (route met first from `from` on, the other route, edge, edge).
fn crossings_by_pairs(
    geo: &Geo,
    routes: &[Vec<u32>],
    from: usize,
    max: usize,
) -> Vec<(usize, usize, usize, usize)> {
    let mut found = Vec::new();
    let m = routes.len();
    for da in 0..m {
        let a = (from + da) % m;
        for b in 0..m {
            if (b + m - from) % m <= da || routes[a].is_empty() || routes[b].is_empty() {
                continue;
            }
            for i in 0..=routes[a].len() {
                let (p, q) = geo.seg(&routes[a], i);
                for j in 0..=routes[b].len() {
                    let (r, s) = geo.seg(&routes[b], j);
                    if p != q && r != s && crate::geometry::segments_cross(p, q, r, s, geo.pos[0]) {
                        found.push((a, i, b, j));
                        if found.len() >= max {
                            return found;
                        }
                    }
                }
            }
        }
    }
    found
}

#[test]
fn the_untangling_finds_the_crossings_the_pairwise_comparison_finds() {
    for seed in 1..6 {
        let mut inst = random_instance(50, 40.0, seed);
        // Sites on one spot and on the depot's spot: segments that are a point, touching ends.
        for (i, j) in [(5, 6), (7, 8), (9, 0)] {
            let p = inst.nodes[j].pos;
            inst.nodes[i].pos = p;
        }
        let pos: Vec<Point> = inst.nodes.iter().map(|n| n.pos.unwrap()).collect();
        inst.dist = Distances::Euclidean {
            pos,
            convention: Convention::Exact,
        };
        let geo = Geo::new(&inst).unwrap();
        let mut rng = Rng::new(seed);
        let mut sites: Vec<u32> = (1..=50).collect();
        rng.shuffle(&mut sites);
        // Seven tangled routes (random orders) and an empty one.
        let mut routes: Vec<Vec<u32>> = sites.chunks(7).map(|c| c.to_vec()).collect();
        routes.insert(3, Vec::new());
        let total = count(&inst, &routes);
        assert!(total > 24, "a tangled plan: {total} crossings");
        for from in 0..routes.len() {
            for max in [1, 24, usize::MAX] {
                let want = crossings_by_pairs(&geo, &routes, from, max);
                let mut got = super::untangle::crossings(&geo, &routes, from);
                if max == usize::MAX {
                    assert_eq!(want.len(), total, "every crossing once");
                } else {
                    got.truncate(max);
                    let want: Vec<_> = want.into_iter().take(max.min(24)).collect();
                    assert_eq!(got, want, "seed {seed}, from {from}, first {max}");
                }
            }
        }
    }
}

#[test]
fn the_untangling_keeps_its_crossings_up_to_date_through_its_moves() {
    for seed in 1..4 {
        let inst = random_instance(60, 400.0, seed);
        let (geo, data) = (Geo::new(&inst).unwrap(), Data::new(&inst, 8, 10));
        let mut rng = Rng::new(seed);
        let mut sites: Vec<u32> = (1..=60).collect();
        rng.shuffle(&mut sites);
        // Eight tangled routes (random orders), one slot each.
        let tangled: Vec<Vec<u32>> = sites.chunks(8).map(|c| c.to_vec()).collect();
        let before = count(&inst, &tangled);
        let pen = data.initial_penalty();
        for pen in [None, Some(&pen)] {
            let mut routes = tangled.clone();
            // Each move's recount is checked against a new sweep by a `debug_assert`.
            let left = super::untangle_with(&geo, &data, &mut routes, pen, &mut || false);
            assert_eq!(
                left,
                count(&inst, &routes),
                "seed {seed}: the crossings left"
            );
            assert!(
                left < before / 2,
                "seed {seed}: {before} -> {left} crossings"
            );
        }
    }
}

#[test]
fn crossing_free_agrees_with_the_counts_by_pairs_and_by_sweep() {
    let mut seen = [0usize; 2];
    for seed in 1..40 {
        let inst = random_instance(60, 40.0, seed);
        let geo = Geo::new(&inst).unwrap();
        let mut rng = Rng::new(seed);
        // Sectors of the polar order (crossing free, or nearly) with a few sites swapped
        // between them, in 4 routes (compared by pairs) or 20 (by the sweep).
        let k = if seed % 2 == 0 { 4 } else { 20 };
        let mut order = polar_tour(&inst);
        for _ in 0..rng.below(3) {
            let (a, b) = (rng.below(order.len()), rng.below(order.len()));
            order.swap(a, b);
        }
        let routes: Vec<Vec<u32>> = order
            .chunks(60usize.div_ceil(k))
            .map(|c| c.to_vec())
            .collect();
        let n = count(&inst, &routes);
        assert_eq!(n, geo.total(&routes), "seed {seed}");
        assert_eq!(
            geo.crossing_free(&routes),
            n == 0,
            "seed {seed}: {n} crossings"
        );
        assert_eq!(super::crossing_free(&inst, &routes), n == 0, "seed {seed}");
        seen[(n == 0) as usize] += 1;
    }
    assert!(seen[0] > 3 && seen[1] > 3, "both kinds of plan: {seen:?}");
}
