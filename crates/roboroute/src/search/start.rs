//! What the search starts from and returns: the sites in polar order around the depot (the
//! sweep's giant tour), nested crossing-free routes for large instances, the route slots and
//! their robots, and the conversions between a `Plan` and the search's per-slot site lists.

use super::clock::Clock;
use super::data;
use super::individual::Indiv;
use super::{repair, split};
use crate::model::Instance;
use crate::plan::{Plan, Route};

/// Sites in polar order around the depot, starting after the widest empty angle (index order
/// without positions).
pub(super) fn polar_tour(inst: &Instance) -> Vec<u32> {
    let n = inst.n_sites();
    if !inst.has_positions() {
        return (1..=n as u32).collect();
    }
    crate::construct::polar_order(inst)
        .into_iter()
        .map(|s| s as u32)
        .collect()
}

/// Least number of robots that the sites' task energy needs for `nested_start` under
/// `Crossings::Avoid`: nested routes pay where many robots fan out of the depot. On the XXL
/// instances at 60 s (`bench --time-limit 60`, seeds 1 and 2, beside the search without them)
/// they gain on the six that need 200 robots or more: Flanders1 (683) 10.5% and 9.4%, Flanders2
/// (256, the depot off-centre) 5.6% and 6.1%, Ghent1 (485) 2.5% and 4.3%, Brussels1 (512) 3.1%
/// and 3.9%, Antwerp1 (343) 3.4% and 3.5%, Leuven1 (203) 0.2% and 1.8%. The four others, with
/// the depot off-centre and longer routes, lose: Antwerp2 (120), Ghent2 (110) and Brussels2
/// (182) 0.2-1.3% over four runs, Leuven2 (46) 3.2% and 2.7%. Under `Crossings::Allow` nested
/// routes start a run of any number of robots (see `run`). Below this number they are a floor
/// of a crossing-free run (the keeper's, not a seed): under a short budget they are often
/// the cheapest crossing-free plan, by far where the sweep crosses (Ghent2 at 5 s: 294362
/// against 371309 without, `solve --time-limit 5`), and at 60 s the four instances are level
/// (seeds 1 and 2, side by side: from -1.8% on Brussels2 to +0.4% on Ghent2).
pub(super) const NESTED_MIN_ROUTES: f64 = 200.0;

/// Whether the sites' task energy needs `NESTED_MIN_ROUTES` robots (the first robot's usable
/// energy) or more.
pub(super) fn fans_out(inst: &Instance) -> bool {
    let Some(usable) = inst.fleet.robot(0).map(|r| r.usable()) else {
        return false;
    };
    let task: f64 = (1..=inst.n_sites()).map(|s| inst.task(s)).sum();
    usable > 0.0 && task >= NESTED_MIN_ROUTES * usable
}

/// The cheapest crossing-free plan of nested routes (`construct::nested_cheapest`) as route
/// slots, if it keeps the limits. `stop` is asked between the plans tried
/// (`construct::nested_cheapest_until`).
pub(super) fn nested_start(
    inst: &Instance,
    data: &data::Data,
    makespan: bool,
    stop: &mut dyn FnMut() -> bool,
) -> Option<Vec<Vec<u32>>> {
    if inst.fleet.robot(0)?.usable() <= 0.0 {
        return None;
    }
    let plan = crate::construct::nested_cheapest_until(inst, stop)?;
    let ind = Indiv::new(
        data,
        &data.initial_penalty(),
        from_plan(data, &plan),
        makespan,
    );
    ind.cost.feasible.then_some(ind.routes)
}

/// Nested routes (`nested_start`), stopped between two plans (one per number of bands) when
/// the next, taking as long as the last, would end after the time limit (not a hard stop's
/// deadline, which shapes no phase).
pub(super) fn nested_until(
    inst: &Instance,
    data: &data::Data,
    makespan: bool,
    clock: &mut Clock,
) -> Option<Vec<Vec<u32>>> {
    let mut last = std::time::Instant::now();
    nested_start(inst, data, makespan, &mut || {
        let now = std::time::Instant::now();
        let next = now + (now - last);
        last = now;
        let late = clock.hard.is_none() && clock.deadline().is_some_and(|d| next > d);
        clock.reported_out() || late
    })
}

/// The robot of each route slot. A fixed fleet gets a slot per robot, except that of robots
/// alike but for their id no more than the sites are kept (a plan cannot use more: 10,000
/// robots for 21 sites would otherwise cost a slot each in every move). An unlimited fleet gets
/// enough copies for any sensible plan.
pub(super) fn slot_robots(inst: &Instance, probe: &data::Data, polar: &[u32]) -> Vec<usize> {
    let n = inst.n_sites();
    if !inst.fleet.is_unlimited() {
        let listed = inst.fleet.listed();
        let mut kept: Vec<(usize, usize)> = Vec::new(); // (first robot of a kind, slots kept)
        let mut robots = Vec::new();
        for (k, r) in listed.iter().enumerate() {
            let kind = match kept.iter().position(|&(f, _)| listed[f].same_limits(r)) {
                Some(i) => i,
                None => {
                    kept.push((k, 0));
                    kept.len() - 1
                }
            };
            if kept[kind].1 < n.max(1) {
                kept[kind].1 += 1;
                robots.push(k);
            }
        }
        return robots;
    }
    (0..slot_count(inst, probe, polar)).collect()
}

/// Route slots for an unlimited fleet: enough for any sensible plan.
pub(super) fn slot_count(inst: &Instance, probe: &data::Data, polar: &[u32]) -> usize {
    let n = inst.n_sites();
    let r = &inst.fleet.listed()[0];
    let total: f64 = (1..=n).map(|i| inst.task(i)).sum();
    let by_energy = if r.usable() > 0.0 {
        (total / r.usable()).ceil() as usize
    } else {
        n
    };
    let by_sites = r.max_sites.map_or(1, |m| n.div_ceil(m.max(1)));
    let lb = by_energy.max(by_sites).max(1);
    let greedy = split::split(probe, &probe.initial_penalty().times(1e6), polar, n)
        .iter()
        .filter(|r| !r.is_empty())
        .count();
    (lb * 13 / 10 + 3).max(greedy + 2).min(n)
}

/// A plan's routes as one site list per slot (a fixed fleet's robot in its own slot); sites it
/// leaves out go to the cheapest position.
pub(super) fn from_plan(data: &data::Data, plan: &Plan) -> Vec<Vec<u32>> {
    let slots = data.slots.len();
    let mut routes = vec![Vec::new(); slots];
    let mut seen = vec![false; data.nodes];
    let mut next_free = 0;
    for r in &plan.routes {
        let mut k = if data.unlimited {
            usize::MAX
        } else {
            data.slots
                .iter()
                .position(|s| s.robot == r.robot)
                .unwrap_or(usize::MAX)
        };
        if k >= slots || !routes[k].is_empty() {
            while next_free < slots && !routes[next_free].is_empty() {
                next_free += 1;
            }
            k = next_free.min(slots - 1);
        }
        for &s in &r.sites {
            if s > 0 && s < data.nodes && !seen[s] {
                seen[s] = true;
                routes[k].push(s as u32);
            }
        }
    }
    insert_unserved(data, &mut routes, &seen);
    routes
}

/// Puts each site that `seen` leaves out at its cheapest position next to one of its granular
/// neighbours on a route (or in the first empty route), in passes over the sites in index
/// order; a site none of whose neighbours is served yet waits for the next pass, and when a
/// pass serves none the first site left goes to its cheapest position anywhere. Measuring every
/// position for each site took 5 of the 5 s of `solve Flanders2.vrp --robots 50
/// --time-limit 5` (30,000 sites, the sweep's 50 routes leaving 24,000 out), so that the
/// search made no step. The routes are linked lists while the sites go in.
fn insert_unserved(data: &data::Data, routes: &mut [Vec<u32>], seen: &[bool]) {
    const DEPOT: u32 = 0;
    let mut waiting: Vec<usize> = (1..seen.len()).filter(|&s| !seen[s]).collect();
    if waiting.is_empty() {
        return;
    }
    // Per node: the nodes before and after it (the depot at a route's ends) and its route.
    let mut prev = vec![DEPOT; data.nodes];
    let mut next = vec![DEPOT; data.nodes];
    let mut route = vec![u32::MAX; data.nodes];
    let mut head = vec![DEPOT; routes.len()];
    for (k, r) in routes.iter().enumerate() {
        head[k] = r.first().copied().unwrap_or(DEPOT);
        for (i, &s) in r.iter().enumerate() {
            prev[s as usize] = if i == 0 { DEPOT } else { r[i - 1] };
            next[s as usize] = r.get(i + 1).copied().unwrap_or(DEPOT);
            route[s as usize] = k as u32;
        }
    }
    let gain = |a: u32, s: usize, b: u32| {
        data.d(a as usize, s) + data.d(s, b as usize) - data.d(a as usize, b as usize)
    };
    let mut first_empty = head.iter().position(|&h| h == DEPOT);
    let mut anywhere = false;
    while !waiting.is_empty() {
        let mut later = Vec::new();
        let mut served = false;
        for &s in &waiting {
            if anywhere && served {
                later.push(s);
                continue;
            }
            // (cost, route, node before, node after)
            let mut best: Option<(i64, usize, u32, u32)> = None;
            let consider = |best: &mut Option<(i64, usize, u32, u32)>, g: i64, k, a, b| {
                if best.is_none_or(|c| g < c.0) {
                    *best = Some((g, k, a, b));
                }
            };
            if anywhere {
                for (k, &h) in head.iter().enumerate() {
                    let (mut a, mut b) = (DEPOT, h);
                    loop {
                        consider(&mut best, gain(a, s, b), k, a, b);
                        if b == DEPOT {
                            break;
                        }
                        (a, b) = (b, next[b as usize]);
                    }
                }
            } else {
                for &v in &data.near[s] {
                    let k = route[v as usize];
                    if k != u32::MAX {
                        let (before, after) = (prev[v as usize], next[v as usize]);
                        consider(&mut best, gain(before, s, v), k as usize, before, v);
                        consider(&mut best, gain(v, s, after), k as usize, v, after);
                    }
                }
                if best.is_some()
                    && let Some(e) = first_empty
                {
                    consider(&mut best, gain(DEPOT, s, DEPOT), e, DEPOT, DEPOT);
                }
            }
            let Some((_, k, a, b)) = best else {
                later.push(s);
                continue;
            };
            let s32 = s as u32;
            (prev[s], next[s], route[s]) = (a, b, k as u32);
            if a == DEPOT {
                head[k] = s32;
            } else {
                next[a as usize] = s32;
            }
            if b != DEPOT {
                prev[b as usize] = s32;
            }
            if first_empty == Some(k) {
                first_empty = head.iter().position(|&h| h == DEPOT);
            }
            served = true;
        }
        if anywhere && !served {
            break; // no route at all (a search always has one)
        }
        anywhere = !served;
        waiting = later;
    }
    for (k, r) in routes.iter_mut().enumerate() {
        r.clear();
        let mut v = head[k];
        while v != DEPOT {
            r.push(v);
            v = next[v as usize];
        }
    }
}

/// The plan of a solution, made to keep every limit on exact measures.
pub(super) fn to_plan(inst: &Instance, data: &data::Data, indiv: Option<Indiv>) -> Plan {
    let Some(indiv) = indiv else {
        return Plan::default();
    };
    let mut routes: Vec<(usize, Vec<usize>)> = indiv
        .routes
        .iter()
        .enumerate()
        .filter(|(_, r)| !r.is_empty())
        .map(|(k, r)| (data.slots[k].robot, r.iter().map(|&s| s as usize).collect()))
        .collect();
    let unassigned = repair::repair(inst, &mut routes);
    Plan {
        routes: routes
            .into_iter()
            .map(|(robot, sites)| Route { robot, sites })
            .collect(),
        unassigned,
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::instance;
    use super::*;
    use crate::model::{Convention, Id, Robot};
    use proptest::prelude::*;

    /// The insertion `insert_unserved` replaced: every position of every route, for each site
    /// in index order.
    fn insert_anywhere(data: &data::Data, routes: &mut [Vec<u32>], seen: &[bool]) {
        for (s, &served) in seen.iter().enumerate().skip(1) {
            if !served {
                let (mut best, mut at) = (i64::MAX, (0, 0));
                for (k, r) in routes.iter().enumerate() {
                    for i in 0..=r.len() {
                        let a = if i == 0 { 0 } else { r[i - 1] as usize };
                        let b = r.get(i).map_or(0, |&x| x as usize);
                        let g = data.d(a, s) + data.d(s, b) - data.d(a, b);
                        if g < best {
                            (best, at) = (g, (k, i));
                        }
                    }
                }
                routes[at.0].insert(at.1, s as u32);
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Where every site is a granular neighbour of every other (at most 21 sites), the
        /// insertion next to neighbours places each site where the scan of every position
        /// does; on more sites, each site once, the served ones in their order.
        #[test]
        fn unserved_sites_go_where_the_full_scan_puts_them(
            pts in proptest::collection::vec((0.0..100.0f64, 0.0..100.0f64, 1.0..9.0f64), 1..60),
            slots in 1..6usize,
            cuts in proptest::collection::vec(0..8usize, 60),
        ) {
            let robots = (0..slots).map(|k| Robot::new(Id::Num(k as u64 + 1), 50.0, 0.0)).collect();
            let inst = instance(&pts, robots, false, Convention::Exact);
            let data = data::Data::new(&inst, slots, 20);
            let n = pts.len();
            // A route per cut below `slots`; the other sites unserved.
            let mut routes = vec![Vec::new(); slots];
            let mut seen = vec![false; n + 1];
            for s in 1..=n {
                if cuts[s - 1] < slots {
                    routes[cuts[s - 1]].push(s as u32);
                    seen[s] = true;
                }
            }
            let mut fast = routes.clone();
            insert_unserved(&data, &mut fast, &seen);
            let mut count = vec![0; n + 1];
            fast.iter().flatten().for_each(|&s| count[s as usize] += 1);
            prop_assert!(count[1..].iter().all(|&c| c == 1));
            for (k, r) in routes.iter().enumerate() {
                let kept: Vec<u32> = fast[k].iter().copied().filter(|&s| seen[s as usize]).collect();
                prop_assert_eq!(&kept, r);
            }
            if n <= 21 {
                let mut slow = routes.clone();
                insert_anywhere(&data, &mut slow, &seen);
                prop_assert_eq!(fast, slow);
            }
        }
    }
}
