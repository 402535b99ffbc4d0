//! Conflict phase for missions on a network (grid maps, roadmaps) under `--crossings avoid`:
//! after the search, moves between and within routes that lower the conflicts of the robots'
//! expanded paths (issue "maps", Conflicts).
//!
//! The search plans on the terminal-by-terminal distance matrix and knows nothing of the paths
//! behind it; two routes whose stops are far apart may still drive the same aisle. This phase
//! takes the search's plan and applies first-improvement moves (relocate, swap, 2-opt* between
//! routes; relocate and 2-opt within one, see `moves`) for each site (in a seeded random order,
//! those of crossing routes first) and its nearest sites, on the
//! key (crossings, shared nodes, total distance) compared lexicographically, as counted by
//! `graph::Occupancy` on the paths (see `graph::conflicts` for the definitions). A move is tried
//! only when every robot it changes keeps all its limits (`Robot::fits`) and the total distance
//! stays within [`MAX_PRICE`] of the search's plan (with `makespan`, the longest route no longer
//! than the search's either), and only the paths of the routes it changes are rebuilt, from a
//! cache of legs (`legs`). It stops at a local optimum, after `max_passes` passes over the sites,
//! at the deadline or when the stop flag is set; with no deadline it is deterministic.

mod legs;
mod moves;
mod state;
#[cfg(test)]
mod tests;

use crate::graph::Occupancy;
use crate::model::{Instance, Robot};
use crate::plan::{Plan, Route};
use state::State;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// The most the phase may add to the search's total distance, as a fraction of it (2%).
pub const MAX_PRICE: f64 = 0.02;

/// Nearest sites of each site whose places the moves try.
const NEIGHBOURS: usize = 30;

/// Random admissible moves per kick.
const KICK: usize = 3;

/// How far the phase may go.
#[derive(Clone, Debug)]
pub struct Settings {
    /// Total distance at most `(1 + max_price)` times the plan's.
    pub max_price: f64,
    /// Keep the longest route no longer than the plan's.
    pub makespan: bool,
    pub deadline: Option<Instant>,
    pub stop: Option<Arc<AtomicBool>>,
    /// At most this many passes over the sites per descent.
    pub max_passes: usize,
    /// At most this many kicks (random admissible moves, then a new descent from the best plan);
    /// the phase is deterministic for a given seed when it ends by this limit.
    pub kicks: usize,
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_price: MAX_PRICE,
            makespan: false,
            deadline: None,
            stop: None,
            max_passes: 50,
            kicks: 20,
            seed: 1,
        }
    }
}

/// The nearest `k` sites of each site (by distance there and back), nearest first.
fn neighbours(inst: &Instance, k: usize) -> Vec<Vec<usize>> {
    let n = inst.n_sites();
    let mut out = vec![Vec::new()];
    for u in 1..=n {
        let mut near: Vec<(f64, usize)> = (1..=n)
            .filter(|&v| v != u)
            .map(|v| (inst.d(u, v) + inst.d(v, u), v))
            .filter(|(d, _)| d.is_finite())
            .collect();
        let k = k.min(near.len());
        if k > 0 && k < near.len() {
            near.select_nth_unstable_by(k - 1, |x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        }
        near.truncate(k);
        near.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        out.push(near.into_iter().map(|(_, v)| v).collect());
    }
    out
}

/// `plan` with fewer conflicts between the robots' paths, at most `settings.max_price` longer
/// in total; `plan` itself off a network or when no move helps.
///
/// ```
/// use roboroute::graph::{Cell, Connectivity, Grid};
/// use roboroute::model::{Fleet, Id, Node, Robot};
/// use roboroute::{conflicts, formats::mission::on_network, plan::{Plan, Report}};
/// // Two aisles (rows 0 and 4) joined at both ends; the depot halfway down the left end.
/// let mut grid = Grid::new(13, 5, vec![Cell::Free; 65]);
/// (1..12).for_each(|x| (1..4).for_each(|y| grid.set(x, y, Cell::Obstacle)));
/// let g = grid.network(Connectivity::Four);
/// let node_of: Vec<u32> = [(0, 2), (6, 0), (12, 0), (6, 4), (12, 4)]
///     .iter().map(|&(x, y)| g.node(x, y).unwrap()).collect();
/// let nodes = node_of.iter().enumerate().map(|(i, &v)| Node {
///     id: Id::Num(i as u64), pos: Some(g.network.pos(v)), task_energy: 0.0 }).collect();
/// let robot = |k| Robot { max_sites: Some(2), ..Robot::new(Id::Num(k), 100.0, 1.0) };
/// let fleet = Fleet::fixed(vec![robot(1), robot(2)]);
/// let inst = on_network("aisles".into(), nodes, fleet, std::sync::Arc::new(g.network), node_of);
/// // Each robot serves a site on each aisle: both drive the whole loop.
/// let tangled = Plan::from_routes(vec![vec![1, 4], vec![3, 2]]);
/// assert_eq!(Report::new(&inst, &tangled).shared_nodes, Some(31));
/// let plan = conflicts::improve(&inst, &tangled, &Default::default());
/// let report = Report::new(&inst, &plan);
/// assert_eq!((report.crossings, report.shared_nodes), (Some(0), Some(0)));
/// assert_eq!(report.total_distance, 56.0);
/// ```
pub fn improve(inst: &Instance, plan: &Plan, settings: &Settings) -> Plan {
    let Some(e) = &inst.network else {
        return plan.clone();
    };
    let robots: Option<Vec<Robot>> = plan
        .routes
        .iter()
        .map(|r| inst.fleet.robot(r.robot))
        .collect();
    let Some(robots) = robots else {
        return plan.clone();
    };
    let routes: Vec<Vec<usize>> = plan.routes.iter().map(|r| r.sites.clone()).collect();
    let dist: Vec<f64> = routes.iter().map(|s| inst.route_distance(s)).collect();
    let m = routes.len();
    let mut st = State {
        inst,
        robots,
        occ: Occupancy::new(&e.network, e.node_of[0], m),
        legs: legs::Legs::new(e),
        troubled: Vec::new(),
        bound: dist.iter().sum::<f64>() * (1.0 + settings.max_price),
        longest: dist.iter().copied().fold(0.0, f64::max),
        makespan: settings.makespan,
        routes: vec![Vec::new(); m],
        dist: vec![0.0; m],
    };
    st.load(&routes);
    let out_of_time = || {
        settings.deadline.is_some_and(|d| Instant::now() >= d)
            || settings
                .stop
                .as_ref()
                .is_some_and(|s| s.load(Ordering::Relaxed))
    };
    let near = neighbours(inst, NEIGHBOURS);
    let n = inst.n_sites();
    let mut at = vec![(usize::MAX, 0); n + 1];
    let mut best = (st.routes.clone(), st.key());
    let mut rng = state::Rng(settings.seed);
    // The order in which a pass visits the sites (those of crossing routes first, see
    // `descend`): a shuffle, the same for a seed. A pass that the deadline cuts short then
    // spreads over the whole map whatever the sites' numbering; in the order of `solve`'s
    // Hilbert curve one region got the time (the 3000-site warehouse mission of
    // `docs/performance.md`, `--time-limit 10`, seeds 1 and 2: 486 and 469 crossings against
    // 350 and 362 in the input's order).
    let mut visit: Vec<usize> = (1..=n).collect();
    for i in (1..visit.len()).rev() {
        visit.swap(i, rng.below(i + 1));
    }
    let mut kicks = 0;
    // The first descent tries every site; after a kick, the sites of the routes it changed
    // (and of those that later moves change).
    let mut focus = vec![true; m];
    loop {
        let finished = descend(
            &mut st,
            &near,
            &visit,
            settings.max_passes,
            &out_of_time,
            &mut focus,
        );
        if state::better(st.key(), best.1) {
            best = (st.routes.clone(), st.key());
        }
        if !finished || kicks >= settings.kicks || (best.1.0, best.1.1) == (0, 0) || out_of_time() {
            break;
        }
        st.load(&best.0);
        at = places(&st.routes, at);
        focus.iter_mut().for_each(|f| *f = false);
        for _ in 0..KICK {
            st.kick(&near, &at, &mut rng, &mut focus);
            at = places(&st.routes, at);
        }
        kicks += 1;
    }
    let mut out = plan.clone();
    out.routes = plan
        .routes
        .iter()
        .zip(best.0)
        .filter(|(_, s)| !s.is_empty())
        .map(|(r, sites)| Route {
            robot: r.robot,
            sites,
        })
        .collect();
    out
}

/// First-improvement passes over the sites of the routes in `focus`, in the order of `visit`
/// (every site once), until none improves (returns `true`), `passes` passes are done (`true`)
/// or time is out (`false`); routes that a move changes join the focus.
fn descend(
    st: &mut State,
    near: &[Vec<usize>],
    visit: &[usize],
    passes: usize,
    out_of_time: &dyn Fn() -> bool,
    focus: &mut [bool],
) -> bool {
    let n = near.len() - 1;
    let mut at = vec![(usize::MAX, 0); n + 1];
    for _ in 0..passes {
        if (st.occ.crossings(), st.occ.shared_nodes()) == (0, 0) {
            return true;
        }
        let mut improved = false;
        at = places(&st.routes, at);
        // Sites of routes that cross another first: on large plans a pass may not end in time.
        let crossing: Vec<bool> = (0..st.routes.len())
            .map(|r| st.occ.crossings_of(r) > 0)
            .collect();
        let mut order: Vec<usize> = visit
            .iter()
            .copied()
            .filter(|&u| at[u].0 != usize::MAX)
            .collect();
        order.sort_by_key(|&u| !crossing[at[u].0]);
        for u in order {
            if at[u].0 == usize::MAX || !focus[at[u].0] {
                continue;
            }
            for &v in &near[u] {
                if at[v].0 == usize::MAX {
                    continue;
                }
                for m in moves::moves(&st.routes, &at, u, v) {
                    if out_of_time() {
                        return false;
                    }
                    if st.attempt(&m) {
                        m.iter().for_each(|(r, _)| focus[*r] = true);
                        improved = true;
                        at = places(&st.routes, at);
                        break;
                    }
                }
            }
        }
        if !improved {
            return true;
        }
    }
    true
}

/// Where each site is on `routes`, reusing `at`.
fn places(routes: &[Vec<usize>], mut at: Vec<(usize, usize)>) -> Vec<(usize, usize)> {
    at.iter_mut().for_each(|p| *p = (usize::MAX, 0));
    for (r, sites) in routes.iter().enumerate() {
        for (k, &s) in sites.iter().enumerate() {
            at[s] = (r, k);
        }
    }
    at
}
