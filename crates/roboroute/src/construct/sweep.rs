//! Gillett-Miller sweep (Gillett & Miller 1974): sites in polar-angle order around the depot are
//! cut into clusters, one per robot, each as large as the robot's limits allow; each cluster's
//! tour is built by cheapest insertion and improved by 2-opt and Or-opt (`tour`). As in
//! Gillett-Miller, every starting site of the sweep (64 evenly spaced ones above 64 sites) and
//! both directions are tried; the tours of the most promising trials (all up to 1000 sites, the
//! best 4 above) are improved, and the best plan wins: fewest unassigned sites, then least
//! energy, then least distance, then the earliest trial. Trials run in parallel; the winner
//! does not depend on the number of threads. `sweep_until` may stop early: its trials come in
//! groups spread around the turn, and once told to stop it improves the best trial so far.
//!
//! A cluster spans less than half a turn and never ends inside a ray of sites at one angle, so
//! that no two routes cross on the plane; where that cut a cluster short, the trials are made
//! again with clusters of any span, whose plan is kept when it serves more sites (a fixed fleet
//! too small otherwise), or as many for less energy and with no crossing. A route's first or
//! last site on a ray that another route's sites share nearer the depot moves between two of
//! its sites (`sweep_rays`), so that its leg to the depot does not run over them.

use super::fenced_tour::closed;
use super::paper::sweep_order;
use super::sweep_rays::{clear_shared_rays, rays};
use super::tour::{improve_tour_bounded, improve_tour_copied};
use crate::geometry::{crosses, polar_angle};
use crate::model::{Distances, Instance, Point, Reason};
use crate::plan::{Plan, Route};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Cheapest insertion of `c` into `tour`, whose edges (depot to depot) have lengths `edges`:
/// (added length, position). A position whose bound (`Distances::lower_bound`) adds no less
/// than the best so far is skipped unpriced, which picks the same position as pricing every one.
/// With the same bound in the tours' improvement (`improve`), `solve Flanders2.vrp --method
/// sweep` (30,000 sites, about 117 to a cluster) takes 2.6 s of CPU against 5.6 s, the same plan.
fn cheapest(inst: &Instance, tour: &[usize], edges: &[f64], c: usize) -> (f64, usize) {
    debug_assert_eq!(
        edges.len(),
        tour.len() + 1,
        "edges out of step with the tour"
    );
    let mut best = (f64::INFINITY, 0);
    for (pos, &e) in edges.iter().enumerate() {
        let a = if pos == 0 { 0 } else { tour[pos - 1] };
        let b = if pos == tour.len() { 0 } else { tour[pos] };
        if inst.dist.lower_bound(a, c) + inst.dist.lower_bound(c, b) - e >= best.0 {
            continue;
        }
        let add = inst.d(a, c) + inst.d(c, b) - e;
        if add < best.0 {
            best = (add, pos);
        }
    }
    best
}

/// `tour` improved by 2-opt and Or-opt (`improve_tour`, with the distances' lower bound; on a
/// distance matrix, on a copy of the tour's distances, whose reads miss the cache where
/// coordinates' do not, and whose bound is the distance itself).
fn improve(inst: &Instance, tour: &mut [usize], symmetric: bool) {
    if matches!(inst.dist, Distances::Matrix { .. }) {
        improve_tour_copied(tour, |i, j| inst.d(i, j), symmetric);
        return;
    }
    let lb = |i, j| inst.dist.lower_bound(i, j);
    improve_tour_bounded(tour, |i, j| inst.d(i, j), lb, symmetric);
}

/// The lengths of the edges of the tour depot -> `tour` -> depot, into `out`.
fn tour_edges(inst: &Instance, tour: &[usize], out: &mut Vec<f64>) {
    out.clear();
    let mut prev = 0;
    for &s in tour.iter().chain([&0]) {
        out.push(inst.d(prev, s));
        prev = s;
    }
}

/// One sweep trial over `order` (by decreasing polar angle when `backward`); returns the plan
/// and its (unassigned, energy, distance), and whether a cluster ended for spanning half a turn
/// (with `half_turn` clusters span less, see below).
///
/// A cluster never ends inside a group of sites at the same polar angle (`angle`, by node)
/// when it holds other sites: a ray from the depot shared by two clusters makes their routes
/// cross, since the farther cluster's route passes by the nearer's sites (Ghent1's integer
/// coordinates gave 28 crossings). Nor does it span half a turn or more: its route would leave
/// its wedge around the depot and cross those of the wedges it then holds (on Ghent2, whose
/// depot is off-centre, one cluster of the sparse side spanned 187 degrees and crossed 110
/// routes twice each). So the clusters' routes never cross.
fn trial(
    inst: &Instance,
    order: &[usize],
    angle: &[f64],
    backward: bool,
    half_turn: bool,
    symmetric: bool,
) -> (Plan, Score, bool) {
    let mut plan = Plan::default();
    let mut cut = false;
    let mut next = 0;
    let mut k = 0;
    let (mut energy, mut distance) = (0.0, 0.0);
    while next < order.len() {
        let Some(robot) = inst.fleet.robot(k) else {
            plan.unassigned
                .extend(order[next..].iter().map(|&s| (s, Reason::FleetFull)));
            break;
        };
        let mut tour: Vec<usize> = Vec::new();
        let mut edges = vec![inst.d(0, 0)];
        let (mut task, mut len) = (0.0, 0.0);
        let distance_bound = robot.travel_energy_rate > 0.0 || robot.max_distance.is_some();
        // The angle the cluster spans so far (under `half_turn`), from the turn between
        // consecutive sites.
        let mut span = 0.0;
        while next < order.len() {
            let c = order[next];
            let turn = match (half_turn && !tour.is_empty(), backward) {
                (false, _) => 0.0,
                (true, false) => (angle[c] - angle[order[next - 1]]).rem_euclid(2.0 * PI),
                (true, true) => (angle[order[next - 1]] - angle[c]).rem_euclid(2.0 * PI),
            };
            if span + turn >= PI {
                cut = true;
                break;
            }
            let (add, pos) = cheapest(inst, &tour, &edges, c);
            if !robot.fits(tour.len() + 1, task + inst.task(c), len + add) {
                if !distance_bound {
                    break;
                }
                // The limit depends on the distance: try a better tour before giving up on `c`.
                let mut t = tour.clone();
                t.insert(pos, c);
                improve(inst, &mut t, symmetric);
                let l = inst.route_distance(&t);
                if robot.fits(t.len(), task + inst.task(c), l) {
                    tour = t;
                    tour_edges(inst, &tour, &mut edges);
                    task += inst.task(c);
                    len = l;
                    span += turn;
                    next += 1;
                    continue;
                }
                break;
            }
            let (a, b) = (
                if pos == 0 { 0 } else { tour[pos - 1] },
                tour.get(pos).copied().unwrap_or(0),
            );
            edges[pos] = inst.d(a, c);
            edges.insert(pos + 1, inst.d(c, b));
            tour.insert(pos, c);
            task += inst.task(c);
            len += add;
            span += turn;
            next += 1;
        }
        // The cluster is full at `order[next]`: it gives the sites it took on the same ray
        // from the depot to the next cluster, unless they are all it has.
        if next < order.len() {
            let ray = angle[order[next]];
            let on_ray = order[..next]
                .iter()
                .rev()
                .take_while(|&&s| angle[s] == ray)
                .take(tour.len())
                .count();
            if on_ray > 0 {
                let given = &order[next - on_ray..next];
                let kept: Vec<usize> = tour
                    .iter()
                    .copied()
                    .filter(|s| !given.contains(s))
                    .collect();
                let rest = inst.route_task(&kept);
                // (Without the triangle inequality a shorter tour may be longer.)
                if !kept.is_empty() && robot.fits(kept.len(), rest, inst.route_distance(&kept)) {
                    tour = kept;
                    next -= on_ray;
                }
            }
        }
        if tour.is_empty() {
            if inst.fleet.is_unlimited() {
                plan.unassigned.push((order[next], Reason::FleetFull));
                next += 1;
                continue;
            }
        } else {
            let l = inst.route_distance(&tour);
            energy += robot.energy(task, l);
            distance += l;
            plan.routes.push(Route {
                robot: k,
                sites: tour,
            });
        }
        k += 1;
    }
    let score = (plan.unassigned.len(), energy, distance);
    (plan, score, cut)
}

/// A plan's score: unassigned sites, energy, distance (see `better`).
type Score = (usize, f64, f64);

/// Whether score `a` beats `b`: fewer unassigned, then less energy, then less distance (with a
/// relative tolerance, so that summation order does not decide).
fn better(a: Score, b: Score) -> bool {
    let less = |x: f64, y: f64| x < y - 1e-9 * y.abs().max(1.0);
    a.0 < b.0 || (a.0 == b.0 && (less(a.1, b.1) || (!less(b.1, a.1) && less(a.2, b.2))))
}

/// Trials made between two questions of `sweep_until`'s `stop`: 8 starting sites, both ways
/// (about 0.3 s of one thread on Flanders2's 30,000 sites).
const TRIAL_GROUP: usize = 16;

/// Plans `inst` with the sweep baseline. Needs site positions.
///
/// ```
/// use roboroute::{construct, formats, plan::Report};
/// let sites: Vec<String> = (1..=90)
///     .map(|i| {
///         let a = i as f64 * 0.7;
///         format!(r#"{{"id": {i}, "x": {:.3}, "y": {:.3}, "task_energy": 1}}"#,
///             (a.cos() * (1 + i % 7) as f64), (a.sin() * (1 + i % 7) as f64))
///     })
///     .collect();
/// let text = format!(r#"{{"depot": {{"id": 0, "x": 0, "y": 0}}, "sites": [{}],
///     "robots": [{{"capacity": 12, "count": 20}}]}}"#, sites.join(", "));
/// let inst = formats::load_text(&text, "m.json", None, &Default::default()).unwrap();
/// let all = construct::sweep(&inst);
/// assert!(Report::new(&inst, &all).feasible);
/// // Stopped after its first group of trials: a plan still, never a cheaper one.
/// let mut asked = 0;
/// let first = construct::sweep_until(&inst, &mut || { asked += 1; true });
/// assert_eq!(asked, 1);
/// let cost = |p: &roboroute::plan::Plan| Report::new(&inst, p).total_distance;
/// assert!(Report::new(&inst, &first).feasible && cost(&first) >= cost(&all) * (1.0 - 1e-9));
/// assert_eq!(construct::sweep_until(&inst, &mut || false), all);
/// ```
pub fn sweep(inst: &Instance) -> Plan {
    sweep_until(inst, &mut || false)
}

/// `sweep`, asking `stop` between groups of `TRIAL_GROUP` trials (groups spread around the
/// turn, by bit-reversed order of the starting sites): once it says stop, the trials made so
/// far decide, only the best of them gets its tours improved, and the trials with clusters of
/// any span are made only where those within half a turn leave a site unserved. Never
/// stopped, it is `sweep`.
pub fn sweep_until(inst: &Instance, stop: &mut dyn FnMut() -> bool) -> Plan {
    let base = sweep_order(inst);
    let n = base.len();
    if n == 0 {
        return Plan::default();
    }
    let symmetric = inst.dist.is_symmetric();
    let pos = |i: usize| inst.nodes[i].pos.unwrap_or(Point::new(0.0, 0.0));
    let angle: Vec<f64> = (0..inst.nodes.len())
        .map(|i| polar_angle(pos(0), pos(i)))
        .collect();
    let rays = rays(&base, &angle);
    let starts: Vec<usize> = if n <= 64 {
        (0..n).collect()
    } else {
        (0..64).map(|k| k * n / 64).collect()
    };
    // A sweep starts at the first site of a ray, not inside one (see `trial`).
    let mut starts: Vec<usize> = starts
        .into_iter()
        .map(|mut s| {
            while s > 0 && s < n && angle[base[s]] == angle[base[s - 1]] {
                s += 1;
            }
            s % n
        })
        .collect();
    starts.sort_unstable();
    starts.dedup();
    let trials: Vec<(usize, bool)> = starts
        .iter()
        .flat_map(|&s| [(s, false), (s, true)])
        .collect();
    // The starts in bit-reversed order, so that the trials of any first groups lie around the
    // whole turn; the results keep the trials' own order, which breaks ties as before.
    let mut by_spread: Vec<usize> = (0..starts.len()).collect();
    by_spread.sort_by_key(|&i| ((i as u32).reverse_bits(), i));
    let by_spread: Vec<usize> = by_spread.iter().flat_map(|&i| [2 * i, 2 * i + 1]).collect();
    let run = |half_turn: bool, stop: &mut dyn FnMut() -> bool| {
        let mut made: Vec<Option<(Plan, Score)>> = vec![None; trials.len()];
        let (mut stopped, mut cut) = (false, false);
        let groups = by_spread.len().div_ceil(TRIAL_GROUP);
        for (g, group) in by_spread.chunks(TRIAL_GROUP).enumerate() {
            let plans: Vec<(Plan, Score, bool)> = group
                .par_iter()
                .map(|&t| {
                    let (s, backward) = trials[t];
                    let mut order: Vec<usize> =
                        base[s..].iter().chain(&base[..s]).copied().collect();
                    if backward {
                        order.reverse();
                    }
                    trial(inst, &order, &angle, backward, half_turn, symmetric)
                })
                .collect();
            for (&t, (plan, score, h)) in group.iter().zip(plans) {
                made[t] = Some((plan, score));
                cut |= h;
            }
            if g + 1 < groups && stop() {
                stopped = true;
                break;
            }
        }
        let results: Vec<(Plan, Score)> = made.into_iter().flatten().collect();
        best_improved(inst, &results, &rays, stopped, symmetric).map(|b| (b, cut, stopped))
    };
    // Clusters within half a turn, so that no routes cross. Where that ended a cluster, the
    // clusters of any span get their chance too: the plan that serves more sites (P-n19-k2's
    // two robots serve every site only with two routes that cross), or, serving as many, the
    // cheaper when its routes cross nothing either (E-n23-k3: 569 against 589).
    // Once stopped, they get it only where a fixed fleet left sites unserved: on Flanders2
    // (`--robots 258`) the first group of trials takes 0.3 s.
    let Some((within, cut, stopped)) = run(true, stop) else {
        return Plan::default();
    };
    if !cut || (within.1.0 == 0 && (stopped || stop())) {
        return within.0;
    }
    let Some((any, ..)) = run(false, stop) else {
        return within.0;
    };
    let lines = |plan: &Plan| -> Vec<Vec<Point>> {
        let line = |r: &Route| closed(&r.sites).into_iter().map(pos).collect();
        plan.routes.iter().map(line).collect()
    };
    let serves_more = any.1.0 < within.1.0;
    let cheaper_uncrossed =
        any.1.0 == within.1.0 && better(any.1, within.1) && !crosses(pos(0), &lines(&any.0));
    if serves_more || cheaper_uncrossed {
        any.0
    } else {
        within.0
    }
}

/// The best of `results` once their tours are improved: those of the most promising trials
/// only (all of them up to 1000 sites, the best alone when the trials were `stopped`).
fn best_improved(
    inst: &Instance,
    results: &[(Plan, Score)],
    rays: &[Vec<usize>],
    stopped: bool,
    symmetric: bool,
) -> Option<(Plan, Score)> {
    // By the exact scores: `better`'s tolerance is not transitive, so it is no order to sort
    // by (the sort may panic on one that is not total, as on coordinates of 4e9).
    let mut rank: Vec<usize> = (0..results.len()).collect();
    rank.sort_by(|&a, &b| {
        let (x, y) = (results[a].1, results[b].1);
        x.0.cmp(&y.0)
            .then(x.1.total_cmp(&y.1))
            .then(x.2.total_cmp(&y.2))
            .then(a.cmp(&b))
    });
    let keep = if stopped {
        1
    } else if inst.n_sites() <= 1000 {
        rank.len()
    } else {
        4
    };
    let improved: Vec<(Plan, Score)> = rank[..keep.min(rank.len())]
        .par_iter()
        .map(|&k| improve_plan(inst, &results[k].0, rays, symmetric))
        .collect();
    let mut best = 0;
    for (k, r) in improved.iter().enumerate() {
        if better(r.1, improved[best].1) {
            best = k;
        }
    }
    improved.into_iter().nth(best)
}

/// `plan` with every tour improved and kept off the rays it shares with other routes
/// (`clear_shared_rays`), and its new score.
fn improve_plan(
    inst: &Instance,
    plan: &Plan,
    rays: &[Vec<usize>],
    symmetric: bool,
) -> (Plan, Score) {
    let mut plan = plan.clone();
    for r in &mut plan.routes {
        improve(inst, &mut r.sites, symmetric);
    }
    clear_shared_rays(inst, rays, &mut plan);
    let (mut energy, mut distance) = (0.0, 0.0);
    for r in &plan.routes {
        let l = inst.route_distance(&r.sites);
        let alpha = inst
            .fleet
            .robot(r.robot)
            .map_or(0.0, |rb| rb.travel_energy_rate);
        energy += inst.route_task(&r.sites) + alpha * l;
        distance += l;
    }
    let score = (plan.unassigned.len(), energy, distance);
    (plan, score)
}

#[cfg(test)]
#[path = "sweep_tests.rs"]
mod tests;
