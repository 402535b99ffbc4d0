//! The seed paper's method (Section 3, "Proposed Algorithm"), exactly as
//! `shared/paper/reproduction.md` pins it down:
//!
//! 1. Sweep: sites sorted by polar angle around the depot, counter-clockwise from the +x axis,
//!    equal angles nearer the depot first (then input order).
//! 2. For robot k = 1, 2, ...: take the next site `c` of the sweep; rebuild the robot's tour over
//!    its sites plus `c` with Ballou's insertion savings (a full rebuild per candidate); if the
//!    energy `task + alpha * length` stays strictly below the capacity (less reserve) and every
//!    other limit holds (`<=`), `c` joins; otherwise robot k closes and `c` starts robot k+1.
//! 3. Sites left when the fleet is exhausted are unassigned (every robot full).
//!
//! A site that does not fit an empty robot of an unlimited fleet is unassigned with the limit it
//! breaks, instead of opening robots for ever.

use super::ballou;
use crate::geometry::polar_angle;
use crate::model::{Instance, LimitBroken, Point, Reason, Robot};
use crate::plan::{Plan, Route};

/// The sweep order of the sites: angle ascending, then distance from the depot, then index.
pub fn sweep_order(inst: &Instance) -> Vec<usize> {
    let pos = |i: usize| inst.nodes[i].pos.unwrap_or(Point::new(0.0, 0.0));
    let depot = pos(0);
    let mut order: Vec<(f64, f64, usize)> = (1..inst.nodes.len())
        .map(|i| (polar_angle(depot, pos(i)), depot.dist(&pos(i)), i))
        .collect();
    order.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(a.2.cmp(&b.2))
    });
    order.into_iter().map(|o| o.2).collect()
}

/// `sweep_order` rotated to start after the widest empty angle between two sites that follow
/// each other (the first of equal ones, counting the angle that closes the turn first), so that
/// no cut of the order into consecutive runs wraps around it. The search's polar tour and the
/// nested routes' wedges follow it.
pub fn polar_order(inst: &Instance) -> Vec<usize> {
    let mut order = sweep_order(inst);
    let n = order.len();
    let pos = |i: usize| inst.nodes[i].pos.unwrap_or(Point::new(0.0, 0.0));
    let angle = |i: usize| polar_angle(pos(0), pos(i));
    let (mut start, mut widest) = (0, -1.0);
    for k in 0..n {
        let prev = if k == 0 {
            angle(order[n - 1]) - std::f64::consts::TAU
        } else {
            angle(order[k - 1])
        };
        if angle(order[k]) - prev > widest {
            widest = angle(order[k]) - prev;
            start = k;
        }
    }
    order.rotate_left(start);
    order
}

/// Whether a route with these measures may be taken by `robot` under the paper's rule: energy
/// strictly below the usable capacity, the other limits as usual.
fn paper_fits(robot: &Robot, sites: usize, task: f64, distance: f64) -> bool {
    if robot.energy(task, distance) >= robot.usable() {
        return false;
    }
    !matches!(
        robot.broken(sites, task, distance),
        Some(LimitBroken::Sites { .. } | LimitBroken::Distance { .. })
    )
}

/// Plans `inst` with the paper's sweep + Ballou method. Needs site positions.
pub fn paper(inst: &Instance) -> Plan {
    let order = sweep_order(inst);
    let d = |i: usize, j: usize| inst.d(i, j);
    let mut plan = Plan::default();
    let mut next = 0;
    let mut k = 0;
    while next < order.len() {
        let Some(robot) = inst.fleet.robot(k) else {
            plan.unassigned
                .extend(order[next..].iter().map(|&s| (s, Reason::FleetFull)));
            break;
        };
        let mut sites: Vec<usize> = Vec::new();
        let mut tour: Vec<usize> = Vec::new();
        let mut task = 0.0;
        while next < order.len() {
            let c = order[next];
            sites.push(c);
            let candidate = ballou(&sites, d);
            let t = task + inst.task(c);
            if paper_fits(&robot, sites.len(), t, inst.route_distance(&candidate)) {
                tour = candidate;
                task = t;
                next += 1;
            } else {
                sites.pop();
                break;
            }
        }
        if tour.is_empty() && inst.fleet.is_unlimited() {
            // `c` does not fit an empty robot, and every further robot is the same.
            let c = order[next];
            let dist = inst.d(0, c) + inst.d(c, 0);
            let why = robot.broken(1, inst.task(c), dist).map_or_else(
                || "energy not strictly below the capacity".to_string(),
                |b| b.to_string(),
            );
            plan.unassigned.push((c, Reason::NoRobotCanServe(why)));
            next += 1;
            continue;
        }
        if !tour.is_empty() {
            plan.routes.push(Route {
                robot: k,
                sites: tour,
            });
        }
        k += 1;
    }
    plan
}
