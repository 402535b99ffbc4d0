//! Clarke-Wright parallel savings (Clarke & Wright 1963; the seed paper's Section 2, steps 1-6):
//! every site starts on its own route `0-i-0`; pairs are taken in decreasing saving
//! `s(i, j) = d(i, 0) + d(0, j) - d(i, j)` and the route ending at `i` is joined to the route
//! starting at `j` when both are ends of different routes and a robot can drive the result. On
//! symmetric distances a route may be reversed to bring `i` to its end and `j` to its start.
//!
//! Routes must fit some robot of the fleet; a fixed fleet then gets its routes by best fit (the
//! largest routes first, each to the smallest robot that can drive it); routes left without a
//! robot are unassigned (every robot full). Above 2000 sites only the 100 nearest neighbours of
//! each site are paired, which keeps memory linear; with positions they are found on a grid
//! (by position), without, by a scan of the distances.

use crate::model::{Instance, Reason, Robot};
use crate::plan::{Plan, Route};
use rayon::prelude::*;

const FULL_PAIRS_UP_TO: usize = 2000;
const NEIGHBOURS: usize = 100;

struct Routes {
    /// Route id of each node (sites only), `usize::MAX` for the depot.
    of: Vec<usize>,
    seq: Vec<Vec<usize>>,
    task: Vec<f64>,
    dist: Vec<f64>,
}

/// Candidate pairs `(saving, i, j)`, best first; ties by `(i, j)`. Above `FULL_PAIRS_UP_TO`
/// sites each site's `NEIGHBOURS` nearest, found on a grid when `by_grid` (the instance has
/// positions), else by a scan.
fn pairs(inst: &Instance, symmetric: bool, by_grid: bool) -> Vec<(f64, u32, u32)> {
    let n = inst.n_sites();
    let saving = |i: usize, j: usize| inst.d(i, 0) + inst.d(0, j) - inst.d(i, j);
    let by_grid = by_grid && n > FULL_PAIRS_UP_TO;
    let mut list: Vec<(f64, u32, u32)> = if by_grid {
        // Each site's nearest by position, from a grid (`geometry::neighbours`), both ends'
        // choices (a symmetric pair in one order, deduplicated below). The scan of every
        // site's distances to all others took 13 s on Flanders1's 20,000 sites.
        let near = crate::geometry::neighbours(inst, NEIGHBOURS);
        near.par_iter()
            .enumerate()
            .flat_map_iter(|(i, js)| {
                js.iter().map(move |&j| {
                    let j = j as usize;
                    let (a, b) = if symmetric {
                        (i.min(j), i.max(j))
                    } else {
                        (i, j)
                    };
                    (saving(a, b), a as u32, b as u32)
                })
            })
            .collect()
    } else if n <= FULL_PAIRS_UP_TO {
        (1..=n)
            .into_par_iter()
            .flat_map_iter(|i| {
                let from = if symmetric { i + 1 } else { 1 };
                (from..=n)
                    .filter(move |&j| j != i)
                    .map(move |j| (saving(i, j), i as u32, j as u32))
            })
            .collect()
    } else {
        (1..=n)
            .into_par_iter()
            .flat_map_iter(|i| {
                let mut near: Vec<(f64, usize)> = (1..=n)
                    .filter(|&j| j != i)
                    .map(|j| (inst.d(i, j), j))
                    .collect();
                let k = NEIGHBOURS.min(near.len());
                near.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                near.truncate(k);
                near.into_iter().filter_map(move |(_, j)| {
                    let (a, b) = if symmetric {
                        (i.min(j), i.max(j))
                    } else {
                        (i, j)
                    };
                    (!symmetric || a == i).then_some((saving(a, b), a as u32, b as u32))
                })
            })
            .collect()
    };
    if n > FULL_PAIRS_UP_TO && !by_grid && symmetric {
        // A pair kept by either end: gather both directions' choices, then deduplicate.
        let extra: Vec<(f64, u32, u32)> = (1..=n)
            .into_par_iter()
            .flat_map_iter(|j| {
                let mut near: Vec<(f64, usize)> = (1..=n)
                    .filter(|&i| i != j)
                    .map(|i| (inst.d(i, j), i))
                    .collect();
                let k = NEIGHBOURS.min(near.len());
                near.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                near.truncate(k);
                near.into_iter()
                    .filter(move |&(_, i)| i < j)
                    .map(move |(_, i)| (saving(i, j), i as u32, j as u32))
            })
            .collect();
        list.extend(extra);
    }
    list.par_sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    list.dedup_by(|a, b| a.1 == b.1 && a.2 == b.2);
    list
}

/// Whether some robot of the fleet can drive a route of these measures.
fn drivable(robots: &[Robot], sites: usize, task: f64, dist: f64) -> bool {
    robots.iter().any(|r| r.fits(sites, task, dist))
}

/// Plans `inst` with parallel savings.
pub fn savings(inst: &Instance) -> Plan {
    let n = inst.n_sites();
    let symmetric = inst.dist.is_symmetric();
    let robots = inst.fleet.listed();
    let mut r = Routes {
        of: (0..=n)
            .map(|i| if i == 0 { usize::MAX } else { i - 1 })
            .collect(),
        seq: (1..=n).map(|i| vec![i]).collect(),
        task: (1..=n).map(|i| inst.task(i)).collect(),
        dist: (1..=n).map(|i| inst.d(0, i) + inst.d(i, 0)).collect(),
    };
    // A fixed fleet keeps merging past the positive savings while it has more routes than robots.
    let robots_available = inst.fleet.size().unwrap_or(0);
    let mut count_routes = n;
    for (s, i, j) in pairs(inst, symmetric, inst.has_positions()) {
        let (i, j) = (i as usize, j as usize);
        if s <= 0.0 && (inst.fleet.is_unlimited() || count_routes <= robots_available) {
            break;
        }
        let (ri, rj) = (r.of[i], r.of[j]);
        if ri == rj {
            continue;
        }
        // Orientations that put i at the end of its route and j at the start of the other.
        let (a, b) = (&r.seq[ri], &r.seq[rj]);
        let i_last = *a.last().unwrap_or(&0) == i;
        let i_first = a[0] == i;
        let j_first = b[0] == j;
        let j_last = *b.last().unwrap_or(&0) == j;
        let (rev_a, rev_b) = if i_last && j_first {
            (false, false)
        } else if !symmetric {
            continue;
        } else if i_first && j_first {
            (true, false)
        } else if i_last && j_last {
            (false, true)
        } else if i_first && j_last {
            (true, true)
        } else {
            continue;
        };
        let dist = r.dist[ri] + r.dist[rj] - inst.d(i, 0) - inst.d(0, j) + inst.d(i, j);
        let task = r.task[ri] + r.task[rj];
        let count = a.len() + b.len();
        if !drivable(robots, count, task, dist) {
            continue;
        }
        let mut left = std::mem::take(&mut r.seq[ri]);
        let mut right = std::mem::take(&mut r.seq[rj]);
        if rev_a {
            left.reverse();
        }
        if rev_b {
            right.reverse();
        }
        for &s in &right {
            r.of[s] = ri;
        }
        left.extend(right);
        r.seq[ri] = left;
        r.task[ri] = task;
        r.dist[ri] = dist;
        count_routes -= 1;
    }
    let mut routes: Vec<(usize, f64, f64, Vec<usize>)> = r
        .seq
        .into_iter()
        .enumerate()
        .filter(|(_, s)| !s.is_empty())
        .map(|(k, s)| (s.len(), r.task[k], r.dist[k], s))
        .collect();
    if inst.fleet.is_unlimited() {
        return Plan::from_routes(routes.into_iter().map(|r| r.3).collect());
    }
    // Best fit: largest routes first, each to the smallest free robot that can drive it.
    routes.sort_by(|a, b| b.1.total_cmp(&a.1).then(b.0.cmp(&a.0)).then(a.3.cmp(&b.3)));
    let mut free: Vec<bool> = vec![true; robots.len()];
    let mut by_size: Vec<usize> = (0..robots.len()).collect();
    by_size.sort_by(|&x, &y| {
        robots[x]
            .usable()
            .total_cmp(&robots[y].usable())
            .then(x.cmp(&y))
    });
    let mut plan = Plan::default();
    for (count, task, dist, sites) in routes {
        match by_size
            .iter()
            .find(|&&k| free[k] && robots[k].fits(count, task, dist))
        {
            Some(&k) => {
                free[k] = false;
                plan.routes.push(Route { robot: k, sites });
            }
            None => plan
                .unassigned
                .extend(sites.into_iter().map(|s| (s, Reason::FleetFull))),
        }
    }
    plan.routes.sort_by_key(|r| r.robot);
    plan
}

#[cfg(test)]
mod tests {
    use crate::formats::{Overrides, load_text};

    /// Above 2000 sites the grid finds the same nearest sites as the scan of every distance,
    /// so savings pairs the same sites (positions spread without ties of distance).
    #[test]
    fn the_grid_pairs_the_sites_the_scan_pairs() {
        let sites: Vec<String> = (1..=2100u64)
            .map(|i| {
                let h = i.wrapping_mul(0x9e37_79b9_7f4a_7c15);
                let (x, y) = (
                    (h >> 40) as f64 / 997.0,
                    (h >> 20 & 0xfffff) as f64 / 1013.0,
                );
                format!(r#"{{"id": {i}, "x": {x}, "y": {y}, "task_energy": 1}}"#)
            })
            .collect();
        let text = format!(
            r#"{{"depot": {{"id": 0, "x": 8000, "y": 500}}, "sites": [{}],
                "robots": [{{"capacity": 40}}]}}"#,
            sites.join(",")
        );
        let inst = load_text(&text, "m.json", None, &Overrides::default()).unwrap();
        assert!(inst.n_sites() > super::FULL_PAIRS_UP_TO && inst.has_positions());
        let grid = super::pairs(&inst, true, true);
        let scan = super::pairs(&inst, true, false);
        assert!(grid.len() > 100 * 2100 / 2);
        assert_eq!(grid, scan);
    }
}
