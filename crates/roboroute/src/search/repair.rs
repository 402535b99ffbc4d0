//! Makes a plan keep every robot's limits, measured exactly as `plan::Report` measures them:
//! sites are taken off routes that break a limit (the site saving the most first), then put back
//! wherever they fit at least added distance; sites that fit nowhere are left unassigned
//! (`Reason::FleetFull`). Used on the final plan when a fixed fleet cannot serve every site, and as
//! a guard against fixed-point rounding on the bounds.

use crate::model::{Instance, Reason, Robot};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Margin of the estimated length of a route (its length plus an insertion's change) below
/// which a position is measured exactly: sums in another order may differ in their last bits.
const ROUNDING: f64 = 1e-6;

/// Length change of inserting `s` between `a` and `b`.
fn gain(inst: &Instance, a: usize, s: usize, b: usize) -> f64 {
    inst.d(a, s) + inst.d(s, b) - inst.d(a, b)
}

/// Whether robot `robot` may drive `sites`.
fn fits(inst: &Instance, robot: usize, sites: &[usize]) -> bool {
    inst.fleet.robot(robot).is_some_and(|r| {
        r.fits(
            sites.len(),
            inst.route_task(sites),
            inst.route_distance(sites),
        )
    })
}

/// Takes sites off `sites` until robot `r` may drive them, into `out`: each time the site whose
/// task energy plus `1 + alpha` times the length its removal saves is highest (the first of
/// equals). The scores sit in a heap and the route in a linked list, so that a route of `L`
/// sites costs `O(L log L)`: rescanning the route for each removal took seconds on routes of
/// thousands of sites, which a search's plan for a fleet far too small leaves (`solve
/// Flanders2.vrp --robots 50`). The route's length is kept by the removals' changes and
/// measured exactly once it seems to keep the limits (see `ROUNDING`).
fn trim(inst: &Instance, r: &Robot, sites: &mut Vec<usize>, out: &mut Vec<usize>) {
    const NONE: usize = usize::MAX;
    let n = sites.len();
    let (mut task, mut dist) = (inst.route_task(sites), inst.route_distance(sites));
    if n == 0 || r.fits(n, task, dist) {
        return;
    }
    let mut prev: Vec<usize> = (0..n).map(|i| i.wrapping_sub(1)).collect();
    let mut next: Vec<usize> = (1..=n).map(|i| if i == n { NONE } else { i }).collect();
    let mut version = vec![0u32; n];
    let mut gone = vec![false; n];
    let node = |i: usize| if i == NONE { 0 } else { sites[i] };
    let score = |i: usize, prev: &[usize], next: &[usize]| {
        let g = gain(inst, node(prev[i]), sites[i], node(next[i]));
        (inst.task(sites[i]) + (r.travel_energy_rate + 1.0) * g, g)
    };
    let mut heap: BinaryHeap<(Score, Reverse<usize>, u32)> = (0..n)
        .map(|i| (Score(score(i, &prev, &next).0), Reverse(i), 0))
        .collect();
    let mut count = n;
    let left =
        |gone: &[bool]| -> Vec<usize> { (0..n).filter(|&i| !gone[i]).map(|i| sites[i]).collect() };
    while count > 0 {
        if r.fits(count, task - ROUNDING, dist - ROUNDING) {
            let rest = left(&gone);
            if r.fits(count, inst.route_task(&rest), inst.route_distance(&rest)) {
                break;
            }
        }
        // The highest score still current (a site's entries before its neighbours changed are
        // stale).
        let Some(i) = std::iter::from_fn(|| heap.pop())
            .find(|&(_, Reverse(i), v)| !gone[i] && v == version[i])
            .map(|(_, Reverse(i), _)| i)
        else {
            break;
        };
        let (_, g) = score(i, &prev, &next);
        gone[i] = true;
        out.push(sites[i]);
        count -= 1;
        task -= inst.task(sites[i]);
        dist -= g;
        let (a, b) = (prev[i], next[i]);
        if a != NONE {
            next[a] = b;
        }
        if b != NONE {
            prev[b] = a;
        }
        for j in [a, b] {
            if j != NONE {
                version[j] += 1;
                heap.push((Score(score(j, &prev, &next).0), Reverse(j), version[j]));
            }
        }
    }
    *sites = left(&gone);
}

/// A score ordered by `f64::total_cmp`, for the heap of `trim`.
#[derive(Clone, Copy, PartialEq)]
struct Score(f64);

impl Eq for Score {}

impl PartialOrd for Score {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Score {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// Routes `(robot, sites)` made feasible; returns the sites left out.
pub(crate) fn repair(
    inst: &Instance,
    routes: &mut Vec<(usize, Vec<usize>)>,
) -> Vec<(usize, Reason)> {
    let mut out: Vec<usize> = Vec::new();
    for (robot, sites) in routes.iter_mut() {
        match inst.fleet.robot(*robot) {
            Some(r) => trim(inst, &r, sites, &mut out),
            None => out.append(sites),
        }
    }
    out.sort_by(|&a, &b| inst.task(b).total_cmp(&inst.task(a)).then(a.cmp(&b)));
    // Each route's task energy and length, so that a position is first judged in O(1): a
    // route whose robot cannot take the site's task even at no added distance is passed over
    // whole, and a position whose estimated length breaks a limit (with a margin for rounding)
    // is not measured. Only a position cheaper than the best so far is measured exactly. Each
    // site used to measure every position of every route: `solve Flanders2.vrp --robots 50
    // --time-limit 5` (30,000 sites, 23,797 left out) ran 225 s.
    let measure = |robot: usize, sites: &[usize]| {
        let r = inst.fleet.robot(robot);
        (r, inst.route_task(sites), inst.route_distance(sites))
    };
    let mut measures: Vec<(Option<Robot>, f64, f64)> = routes
        .iter()
        .map(|(robot, sites)| measure(*robot, sites))
        .collect();
    let mut left = Vec::new();
    let mut trial = Vec::new();
    for s in out {
        let task = inst.task(s);
        let mut best: Option<(f64, usize, usize)> = None;
        for (k, (_, sites)) in routes.iter().enumerate() {
            let (Some(r), route_task, dist) = &measures[k] else {
                continue;
            };
            let (route_task, dist) = (*route_task, *dist);
            if !r.fits(sites.len() + 1, route_task + task, 0.0) {
                continue;
            }
            for i in 0..=sites.len() {
                let a = if i == 0 { 0 } else { sites[i - 1] };
                let b = sites.get(i).copied().unwrap_or(0);
                let g = gain(inst, a, s, b);
                if best.is_some_and(|b| b.0 <= g)
                    || !r.fits(sites.len() + 1, route_task + task, dist + g - ROUNDING)
                {
                    continue;
                }
                trial.clear();
                trial.extend_from_slice(sites);
                trial.insert(i, s);
                if r.fits(
                    trial.len(),
                    inst.route_task(&trial),
                    inst.route_distance(&trial),
                ) {
                    best = Some((g, k, i));
                }
            }
        }
        match best {
            Some((_, k, i)) => {
                routes[k].1.insert(i, s);
                measures[k] = measure(routes[k].0, &routes[k].1);
            }
            None => {
                let used: Vec<usize> = routes
                    .iter()
                    .filter(|r| !r.1.is_empty())
                    .map(|r| r.0)
                    .collect();
                let free = match inst.fleet.size() {
                    Some(m) => (0..m).find(|k| !used.contains(k)),
                    None => (0..).find(|k| !routes.iter().any(|r| r.0 == *k)),
                };
                match free.filter(|&k| fits(inst, k, &[s])) {
                    Some(k) => {
                        if let Some(at) = routes.iter().position(|r| r.0 == k) {
                            routes[at].1.push(s);
                            measures[at] = measure(k, &routes[at].1);
                        } else {
                            routes.push((k, vec![s]));
                            measures.push(measure(k, &[s]));
                        }
                    }
                    None => left.push((s, Reason::FleetFull)),
                }
            }
        }
    }
    routes.retain(|r| !r.1.is_empty());
    left.sort_by_key(|l| l.0);
    left
}

#[cfg(test)]
mod tests {
    use super::super::tests::instance;
    use super::*;
    use crate::model::{Convention, Id};
    use proptest::prelude::*;

    /// The removal `trim` replaced: rescans the route for each site it takes off.
    fn trim_by_scans(inst: &Instance, r: &Robot, sites: &mut Vec<usize>, out: &mut Vec<usize>) {
        let fits = |s: &[usize]| r.fits(s.len(), inst.route_task(s), inst.route_distance(s));
        while !sites.is_empty() && !fits(sites) {
            let mut best = (f64::MIN, 0);
            for i in 0..sites.len() {
                let a = if i == 0 { 0 } else { sites[i - 1] };
                let b = sites.get(i + 1).copied().unwrap_or(0);
                let g = gain(inst, a, sites[i], b);
                let score = inst.task(sites[i]) + (r.travel_energy_rate + 1.0) * g;
                if score > best.0 {
                    best = (score, i);
                }
            }
            out.push(sites.remove(best.1));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// `trim` takes off the same sites in the same order as rescanning the route, and
        /// `repair` returns routes that keep every limit and each site once, served or left.
        #[test]
        fn trim_matches_rescans_and_repair_keeps_the_limits(
            pts in proptest::collection::vec((0.0..100.0f64, 0.0..100.0f64, 0.0..9.0f64), 1..40),
            robots in 1..5usize,
            cap in 5.0..60.0f64,
            alpha in prop_oneof![Just(0.0), 0.0..0.3f64],
            max_sites in proptest::option::of(1..8usize),
            max_distance in proptest::option::of(150.0..400.0f64),
            cuts in proptest::collection::vec(any::<u8>(), 40),
            rounded in any::<bool>(),
        ) {
            let fleet: Vec<Robot> = (0..robots)
                .map(|k| {
                    let mut r = Robot::new(Id::Num(k as u64 + 1), cap + 10.0 * k as f64, alpha);
                    r.max_sites = max_sites;
                    r.max_distance = max_distance;
                    r
                })
                .collect();
            let conv = if rounded { Convention::Rounded } else { Convention::Exact };
            let inst = instance(&pts, fleet, false, conv);
            let mut routes: Vec<(usize, Vec<usize>)> = (0..robots).map(|k| (k, Vec::new())).collect();
            for s in 1..=pts.len() {
                routes[cuts[s - 1] as usize % robots].1.push(s);
            }
            for (k, sites) in &routes {
                let r = inst.fleet.robot(*k).unwrap();
                let (mut fast, mut slow) = (sites.clone(), sites.clone());
                let (mut out_fast, mut out_slow) = (Vec::new(), Vec::new());
                trim(&inst, &r, &mut fast, &mut out_fast);
                trim_by_scans(&inst, &r, &mut slow, &mut out_slow);
                prop_assert_eq!(&fast, &slow);
                prop_assert_eq!(&out_fast, &out_slow);
            }
            let left = repair(&inst, &mut routes);
            let mut seen = vec![0; pts.len() + 1];
            for (k, sites) in &routes {
                let r = inst.fleet.robot(*k).unwrap();
                prop_assert!(r.fits(sites.len(), inst.route_task(sites), inst.route_distance(sites)));
                sites.iter().for_each(|&s| seen[s] += 1);
            }
            left.iter().for_each(|(s, _)| seen[*s] += 1);
            prop_assert!(seen[1..].iter().all(|&c| c == 1));
        }
    }
}
