//! Tests of the search: plans keep every limit and serve every site once (property tests on
//! random small instances with random limits and fleets), the local search's predicted cost
//! changes equal the recomputed ones (the `debug_assert` in `Ls::commit`, active in tests),
//! and determinism under an iteration limit. Golden costs on CVRPLIB instances are in `golden`,
//! the starting plan's tests in `start`, instances given by a distance matrix alone in `matrix`.

use super::*;
use crate::model::{Convention, Distances, Fleet, Id, Node, Point, Robot};
use proptest::prelude::*;

pub(super) fn instance(
    pts: &[(f64, f64, f64)],
    robots: Vec<Robot>,
    unlimited: bool,
    conv: Convention,
) -> Instance {
    let nodes: Vec<Node> = std::iter::once((50.0, 50.0, 0.0))
        .chain(pts.iter().copied())
        .enumerate()
        .map(|(i, (x, y, t))| Node {
            id: Id::Num(i as u64),
            pos: Some(Point::new(x, y)),
            task_energy: t,
        })
        .collect();
    let pos = nodes.iter().map(|n| n.pos.unwrap()).collect();
    let fleet = if unlimited {
        Fleet::unlimited(robots[0].clone())
    } else {
        Fleet::fixed(robots)
    };
    Instance {
        name: "t".into(),
        nodes,
        fleet,
        dist: Distances::Euclidean {
            pos,
            convention: conv,
        },
        excluded: vec![],
        network: None,
    }
}

pub(super) fn params(
    seed: u64,
    iterations: u64,
    crossings: Crossings,
    objective: Objective,
) -> Params {
    Params {
        seed,
        time_limit: None,
        iterations: Some(iterations),
        crossings,
        objective,
        stop: None,
    }
}

/// Every site once, robots valid and distinct, every route within its robot's limits.
pub(super) fn assert_valid(inst: &Instance, plan: &Plan) {
    let mut seen = vec![0; inst.nodes.len()];
    let mut robots = Vec::new();
    for r in &plan.routes {
        assert!(!r.sites.is_empty());
        let robot = inst.fleet.robot(r.robot).expect("robot of the fleet");
        let (task, dist) = (inst.route_task(&r.sites), inst.route_distance(&r.sites));
        assert!(
            robot.fits(r.sites.len(), task, dist),
            "route {:?} breaks {:?}",
            r,
            robot.broken(r.sites.len(), task, dist)
        );
        r.sites.iter().for_each(|&s| seen[s] += 1);
        robots.push(r.robot);
    }
    plan.unassigned.iter().for_each(|(s, _)| seen[*s] += 1);
    assert!(
        seen[1..].iter().all(|&c| c == 1),
        "every site exactly once: {seen:?}"
    );
    robots.sort();
    robots.dedup();
    assert_eq!(robots.len(), plan.routes.len(), "one route per robot");
    if let Some(m) = inst.fleet.size() {
        assert!(plan.routes.len() <= m);
    }
}

fn limits() -> impl Strategy<Value = (f64, f64, f64, Option<usize>, Option<f64>)> {
    (
        10.0..60.0f64,
        prop_oneof![Just(0.0), 0.0..0.3f64],
        prop_oneof![Just(0.0), 0.0..5.0f64],
        proptest::option::of(2..6usize),
        proptest::option::of(150.0..400.0f64),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn plans_keep_every_limit(
        pts in proptest::collection::vec((0.0..100.0f64, 0.0..100.0f64, 1.0..10.0f64), 1..25),
        limits in limits(),
        fixed in proptest::option::of(1..6usize),
        hetero in any::<bool>(),
        avoid in any::<bool>(),
        makespan in any::<bool>(),
        seed in 0..1000u64,
    ) {
        let ob = if makespan { Objective::Makespan } else { Objective::Energy };
        plan_keeps_every_limit(&pts, limits, fixed, hetero, avoid, ob, seed);
    }
}

/// Plans a random mission (sites `pts`, robots from `limits`) and checks the plan.
fn plan_keeps_every_limit(
    pts: &[(f64, f64, f64)],
    (cap, alpha, reserve, max_sites, max_distance): (f64, f64, f64, Option<usize>, Option<f64>),
    fixed: Option<usize>,
    hetero: bool,
    avoid: bool,
    ob: Objective,
    seed: u64,
) {
    let m = fixed.unwrap_or(1);
    let robots: Vec<Robot> = (0..m)
        .map(|k| {
            let f = if hetero { 1.0 + k as f64 * 0.5 } else { 1.0 };
            let mut r = Robot::new(
                Id::Num(k as u64 + 1),
                cap * f + 2.0 * 150.0 * alpha,
                alpha * f,
            );
            r.reserve = reserve;
            r.max_sites = max_sites;
            r.max_distance = max_distance;
            r
        })
        .collect();
    let inst = instance(pts, robots, fixed.is_none(), Convention::Exact);
    // Screen like `solve` does: only sites some robot can serve alone.
    let sub = {
        let drop: Vec<(usize, crate::model::Reason)> = (1..inst.nodes.len())
            .filter(|&i| {
                !inst
                    .fleet
                    .listed()
                    .iter()
                    .any(|r| r.fits(1, inst.task(i), 2.0 * inst.d(0, i)))
            })
            .map(|i| (i, crate::model::Reason::FleetFull))
            .collect();
        inst.without(&drop)
    };
    let cr = if avoid {
        Crossings::Avoid
    } else {
        Crossings::Allow
    };
    let plan = run(&sub, &params(seed, 30, cr, ob), None, &mut |_| {});
    assert_valid(&sub, &plan);
    if fixed.is_none() {
        assert!(
            plan.unassigned.is_empty(),
            "an unlimited fleet serves every site"
        );
    }
}

/// A case the property test found: under the makespan objective with strict penalties, route
/// costs reach 1e14 and two 2-opt* moves undoing each other both seemed to gain 2^-16 (rounding),
/// so the local search cycled until its pass bound. The debug build asserts it never hits it.
#[test]
fn makespan_with_huge_penalties_does_not_cycle() {
    let pts = [
        (55.95174877744007, 11.722074687453857, 1.6372429166510314),
        (36.08720260036042, 94.16119564482597, 7.718774092936491),
        (64.2382043140089, 39.14738633789034, 6.2751894341717405),
        (72.3346683800151, 79.61296985402147, 2.4616651840219235),
        (54.9816239316512, 90.30656943033146, 5.9360493903507665),
        (30.914566715213095, 98.58735580985989, 4.813402882060065),
        (0.0, 0.0, 1.0),
        (43.10514627930831, 0.0, 1.0),
        (2.617030776285277, 50.387398388449405, 8.631204695390581),
        (70.61694252833682, 79.3331727106426, 9.465061527565583),
        (94.04253543541748, 0.0, 1.0),
        (92.47084996228924, 73.47026065669144, 6.518992883786511),
        (2.2359784923861743, 71.67391052652528, 2.381965777886251),
        (75.7181985203362, 91.38068122680208, 2.969411914529582),
        (58.331102274210444, 58.288580349887916, 6.692986754945278),
        (0.0, 3.653664034954974, 7.5234672205110265),
        (9.624712071689192, 54.299602056762346, 1.748747717973856),
        (0.0, 0.0, 3.4993451297569798),
        (8.633544373545748, 43.261131315209326, 4.114114605475794),
        (81.66631151826495, 66.87071271756064, 7.532422993102742),
    ];
    let limits = (
        36.725836059926614,
        0.03172388645043273,
        1.0502085693535856,
        None,
        None,
    );
    plan_keeps_every_limit(&pts, limits, Some(3), true, false, Objective::Makespan, 0);
}

/// `n` sites scattered pseudo-randomly over [0, 100]^2, with task energies of 1 to 3.
pub(super) fn scattered(n: usize) -> Vec<(f64, f64, f64)> {
    (0..n as u64)
        .map(|i| {
            let h = (i + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15);
            (
                (h % 10_000) as f64 / 100.0,
                (h / 10_000 % 10_000) as f64 / 100.0,
                1.0 + (h / 100_000_000 % 3) as f64,
            )
        })
        .collect()
}

/// `n` scattered sites (`scattered`) for an unlimited fleet of robots of `capacity`, rounded
/// distances.
pub(super) fn scattered_fleet(n: usize, capacity: f64) -> Instance {
    instance(
        &scattered(n),
        vec![Robot::new(Id::Num(1), capacity, 0.0)],
        true,
        Convention::Rounded,
    )
}

/// From `ILS_MIN` sites the makespan objective gets the iterated local search, whose
/// annealing and local search then weigh the longest route: with an unlimited fleet its longest
/// route comes within a quarter of the round trip to the farthest site (160 against 138 with
/// crossings allowed, 161 without), far below the energy objective's (236, 248), with the same
/// plan for the same seed. An iterated local search that ignored the makespan gave the energy
/// objective's longest route; one whose ruin and recreate left the longest routes stale broke
/// the local search's deltas.
#[test]
fn the_makespan_objective_on_large_instances_shortens_the_longest_route() {
    let inst = scattered_fleet(ILS_MIN + 49, 60.0);
    let farthest = (1..inst.nodes.len())
        .map(|s| inst.d(0, s) + inst.d(s, 0))
        .fold(0.0, f64::max);
    for cr in [Crossings::Allow, Crossings::Avoid] {
        let longest = |ob| {
            let p = params(2, 200, cr, ob);
            let plan = run(&inst, &p, None, &mut |_| {});
            assert_valid(&inst, &plan);
            if ob == Objective::Makespan {
                assert_eq!(plan, run(&inst, &p, None, &mut |_| {}));
            }
            crate::plan::Report::new(&inst, &plan).max_route_distance
        };
        let (makespan, energy) = (longest(Objective::Makespan), longest(Objective::Energy));
        assert!(
            makespan <= 1.25 * farthest && makespan < 0.8 * energy,
            "{cr:?}: longest route {makespan} against {energy} (farthest round trip {farthest})"
        );
    }
}

#[test]
fn same_seed_and_iterations_give_the_same_plan() {
    let pts: Vec<(f64, f64, f64)> = (0..40)
        .map(|i| {
            (
                (i * 37 % 100) as f64,
                (i * 61 % 100) as f64,
                1.0 + (i % 7) as f64,
            )
        })
        .collect();
    let inst = instance(
        &pts,
        vec![Robot::new(Id::Num(1), 30.0, 0.0)],
        true,
        Convention::Rounded,
    );
    let p = params(5, 200, Crossings::Allow, Objective::Energy);
    let a = run(&inst, &p, None, &mut |_| {});
    let b = run(&inst, &p, None, &mut |_| {});
    assert_eq!(a, b);
    assert_valid(&inst, &a);
}

#[test]
fn local_search_deltas_match_recomputation_and_reach_a_local_optimum() {
    let pts: Vec<(f64, f64, f64)> = (0..60)
        .map(|i| {
            (
                (i * 37 % 97) as f64,
                (i * 53 % 89) as f64,
                1.0 + (i % 5) as f64,
            )
        })
        .collect();
    let inst = instance(
        &pts,
        vec![Robot::new(Id::Num(1), 25.0, 0.0)],
        true,
        Convention::Exact,
    );
    let data = data::Data::new(&inst, 20, 10);
    let mut ls = ls::Ls::new(&data, false);
    let mut rng = rng::Rng::new(1);
    let tour: Vec<u32> = (1..=60).collect();
    let routes = split::split(&data, &data.initial_penalty(), &tour, 20);
    ls.load(&routes);
    let before = ls.total();
    // Every applied move asserts (debug builds) that its predicted delta is the recomputed one.
    ls.run(&mut rng, data.initial_penalty(), &mut || false);
    ls.check();
    assert!(ls.applied > 0 && ls.total() < before);
    let again = ls.applied;
    ls.run(&mut rng, data.initial_penalty(), &mut || false);
    assert_eq!(
        ls.applied, again,
        "a second run from a local optimum applies no move"
    );
}

#[test]
fn the_route_ceiling_keeps_the_local_search_from_opening_routes() {
    let pts: Vec<(f64, f64, f64)> = (0..60)
        .map(|i| ((i * 37 % 97) as f64, (i * 53 % 89) as f64, 1.0))
        .collect();
    let inst = instance(
        &pts,
        vec![Robot::new(Id::Num(1), 20.0, 0.0)],
        true,
        Convention::Exact,
    );
    let data = data::Data::new(&inst, 20, 10);
    let recount = |ls: &ls::Ls| ls.routes.iter().filter(|r| r.sites > 0).count();
    // Two routes of 30 sites each, against a capacity of 20: under a high penalty the local
    // search opens routes to take the excess, unless the ceiling says two.
    let two: Vec<Vec<u32>> = vec![(1..=30).collect(), (31..=60).collect()];
    for (limit, opens) in [(usize::MAX, true), (2, false)] {
        let mut ls = ls::Ls::new(&data, false);
        ls.open_limit = limit;
        ls.load(&two);
        assert_eq!((ls.used(), recount(&ls)), (2, 2));
        let first = data.initial_penalty();
        let pen = data::Penalty {
            energy: 100.0 * first.energy,
            ..first
        };
        ls.run(&mut rng::Rng::new(1), pen, &mut || false);
        assert_eq!(ls.used(), recount(&ls), "the count of used routes is kept");
        assert_eq!(ls.used() > 2, opens, "limit {limit}: {} routes", ls.used());
        assert_eq!(ls.first_empty().is_some(), opens);
    }
}

#[test]
fn asymmetric_distances_keep_deltas_exact() {
    // A one-way ring: going clockwise costs 1 per step, anticlockwise 3.
    let n = 12;
    let mut d = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let cw = ((j + n - i) % n) as f64;
            let acw = ((i + n - j) % n) as f64;
            d[i * n + j] = cw.min(3.0 * acw);
        }
    }
    let nodes = (0..n)
        .map(|i| Node {
            id: Id::Num(i as u64),
            pos: None,
            task_energy: if i == 0 { 0.0 } else { 1.0 },
        })
        .collect();
    let inst = Instance {
        name: "ring".into(),
        nodes,
        fleet: Fleet::unlimited(Robot::new(Id::Num(1), 4.0, 0.0)),
        dist: Distances::Matrix { n, d },
        excluded: vec![],
        network: None,
    };
    let plan = run(
        &inst,
        &params(1, 100, Crossings::Allow, Objective::Energy),
        None,
        &mut |_| {},
    );
    assert_valid(&inst, &plan);
    let total: f64 = plan
        .routes
        .iter()
        .map(|r| inst.route_distance(&r.sites))
        .sum();
    // Three routes of four sites each, clockwise: 12 + 12 + 12 at best.
    assert_eq!(total, 36.0);
}

#[test]
fn a_fixed_fleet_too_small_leaves_sites_unassigned() {
    let pts: Vec<(f64, f64, f64)> = (0..10).map(|i| (10.0 * i as f64, 20.0, 5.0)).collect();
    let inst = instance(
        &pts,
        vec![
            Robot::new(Id::Num(1), 20.0, 0.0),
            Robot::new(Id::Num(2), 10.0, 0.0),
        ],
        false,
        Convention::Exact,
    );
    let plan = run(
        &inst,
        &params(1, 50, Crossings::Avoid, Objective::Energy),
        None,
        &mut |_| {},
    );
    assert_valid(&inst, &plan);
    assert_eq!(plan.unassigned.len(), 4);
    assert!(
        plan.unassigned
            .iter()
            .all(|(_, r)| *r == crate::model::Reason::FleetFull)
    );
}

mod golden;
mod large;
mod matrix;
mod start;
