//! Shared rays in the sweep's plans (`sweep`). Where the sites on one ray from the depot need
//! more than one robot, one cluster may hold the ray's inner sites alone and the next start
//! (or end) with an outer one. That route's leg to the depot then runs along the ray over the
//! inner route, which the checker counts as crossings (P-n55-k15: three sites on one ray, 73
//! units of demand against a capacity of 70, and 3 crossings). Here such an outer site moves
//! to its cheapest position between two sites of its own route, off the ray, where both its
//! segments meet the ray at the site alone.

use crate::model::Instance;
use crate::plan::Plan;

/// The groups of two or more sites at one polar angle from the depot, from `order` (the sweep
/// order: by angle, then distance from the depot).
pub(super) fn rays(order: &[usize], angle: &[f64]) -> Vec<Vec<usize>> {
    order
        .chunk_by(|&a, &b| angle[a] == angle[b])
        .filter(|g| g.len() > 1)
        .map(<[usize]>::to_vec)
        .collect()
}

/// Moves each first or last site of a route of `plan` that lies on one of `rays` (see `rays`)
/// beyond a site of another route to its cheapest position between two sites of its route
/// that are off that ray, where the robot's limits still hold; a route with no such position
/// keeps its tour.
pub(super) fn clear_shared_rays(inst: &Instance, rays: &[Vec<usize>], plan: &mut Plan) {
    if rays.is_empty() {
        return;
    }
    let mut route_of = vec![usize::MAX; inst.nodes.len()];
    for (k, r) in plan.routes.iter().enumerate() {
        for &s in &r.sites {
            route_of[s] = k;
        }
    }
    for ray in rays {
        // The ray's sites by distance from the depot: one beyond a site of another route.
        for (i, &s) in ray.iter().enumerate() {
            let k = route_of[s];
            if k == usize::MAX
                || !ray[..i]
                    .iter()
                    .any(|&g| route_of[g] != k && route_of[g] != usize::MAX)
            {
                continue;
            }
            let route = &plan.routes[k];
            let at_end = route.sites.first() == Some(&s) || route.sites.last() == Some(&s);
            if !at_end {
                continue;
            }
            if let Some(sites) = moved_off(inst, route.robot, &route.sites, s, ray) {
                plan.routes[k].sites = sites;
            }
        }
    }
}

/// `tour` with `s` moved to its cheapest position between two sites not on `ray`, if one
/// keeps the limits of robot `robot`.
fn moved_off(
    inst: &Instance,
    robot: usize,
    tour: &[usize],
    s: usize,
    ray: &[usize],
) -> Option<Vec<usize>> {
    let rest: Vec<usize> = tour.iter().copied().filter(|&t| t != s).collect();
    let best = (1..rest.len())
        .filter(|&p| !ray.contains(&rest[p - 1]) && !ray.contains(&rest[p]))
        .map(|p| {
            let (a, b) = (rest[p - 1], rest[p]);
            (inst.d(a, s) + inst.d(s, b) - inst.d(a, b), p)
        })
        .min_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)))?;
    let mut t = rest;
    t.insert(best.1, s);
    let robot = inst.fleet.robot(robot)?;
    let fits = robot.fits(t.len(), inst.route_task(&t), inst.route_distance(&t));
    fits.then_some(t)
}
