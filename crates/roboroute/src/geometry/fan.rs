//! Routes fanned apart around the depot: a proof without a count that no two routes cross.
//!
//! A route's cone (`Cone`) is the smallest range of polar angles around the depot that holds
//! its points (the depot's own position left out). A cone of less than half a turn is convex,
//! so every segment between two of the route's points lies in it. Two routes in cones that share no
//! direction then meet at the depot alone, which is no crossing (`segments_cross`). Plans of
//! sector routes (the sweep's, the polar split's) are such fans, and on them the sweep over
//! every segment was the dear part of a count: on Flanders2 with a fixed fleet, whose sector
//! routes run from the depot to the edge of the plane, it took 0.6 s of a 1 s budget to find no
//! crossing. Cones are widened by a little slack on both sides, so that rounding in the polar
//! angles of points on one ray never hides a touching segment; routes that share a ray are
//! left to the count.

use super::{Cone, polar_angle};
use crate::model::Point;

/// Whether the routes (polylines of points) lie in pairwise disjoint cones around `depot`, each
/// of less than half a turn, so that no two cross. False says nothing: the routes may still
/// not cross.
///
/// ```
/// use roboroute::geometry::fanned_apart;
/// use roboroute::model::Point;
/// let p = |x, y| Point::new(x, y);
/// let depot = p(0.0, 0.0);
/// let east = vec![depot, p(5.0, 1.0), p(4.0, -1.0), depot];
/// let north = vec![depot, p(1.0, 5.0), p(-1.0, 4.0), depot];
/// assert!(fanned_apart(depot, &[east.clone(), north]));
/// // A route that wraps around the depot covers half a turn or more.
/// let around = vec![depot, p(1.0, -5.0), p(-5.0, 0.0), p(1.0, 5.0), depot];
/// assert!(!fanned_apart(depot, &[east.clone(), around]));
/// // Two routes on one ray from the depot are left to the count.
/// let ray = vec![depot, p(10.0, 2.0), depot];
/// assert!(!fanned_apart(depot, &[east, ray]));
/// ```
pub fn fanned_apart(depot: Point, routes: &[Vec<Point>]) -> bool {
    let mut scratch = Vec::new();
    // The routes' cones with their starts.
    let mut cones: Vec<(f64, Cone)> = Vec::with_capacity(routes.len());
    for r in routes {
        let angles = r
            .iter()
            .filter(|&&p| p != depot)
            .map(|&p| polar_angle(depot, p));
        match Cone::of(angles, &mut scratch) {
            Cone::Empty => {}
            Cone::All => return false,
            cone @ Cone::Range { start, .. } => cones.push((start, cone)),
        }
    }
    cones.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Sorted by their starts, cones are pairwise disjoint when each misses the next, and the
    // last misses the first across the turn.
    cones.windows(2).all(|w| !w[0].1.meets(&w[1].1))
        && (cones.len() < 2 || !cones[cones.len() - 1].1.meets(&cones[0].1))
}

#[cfg(test)]
mod tests {
    use super::super::segments_cross;
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::TAU;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    /// Crossings by every pair of segments of different routes (the count itself asks
    /// `fanned_apart` first).
    fn pairwise(depot: Point, routes: &[Vec<Point>]) -> usize {
        let segs = |r: &Vec<Point>| -> Vec<(Point, Point)> {
            r.windows(2)
                .filter(|w| w[0] != w[1])
                .map(|w| (w[0], w[1]))
                .collect()
        };
        let mut n = 0;
        for (i, a) in routes.iter().enumerate() {
            for b in &routes[i + 1..] {
                for &(p, q) in &segs(a) {
                    for &(r, s) in &segs(b) {
                        n += usize::from(segments_cross(p, q, r, s, depot));
                    }
                }
            }
        }
        n
    }

    proptest! {
        /// Routes fanned apart never cross, on routes of up to five points on a 9 x 9 grid
        /// around the depot (points on one ray and touching cases abound).
        #[test]
        fn fanned_apart_routes_do_not_cross(
            routes in prop::collection::vec(prop::collection::vec((0u8..9, 0u8..9), 1..5), 1..6)
        ) {
            let depot = p(4.0, 4.0);
            let lines = super::super::closed_lines(depot, &routes);
            if fanned_apart(depot, &lines) {
                prop_assert_eq!(pairwise(depot, &lines), 0);
            }
        }
    }

    #[test]
    fn a_fan_of_sectors_is_apart_and_one_that_shares_a_ray_is_not() {
        let depot = p(0.0, 0.0);
        // Twelve sectors around the depot, the last one closing the turn.
        let sector = |k: usize| {
            let a = |t: f64| (k as f64 + t) * TAU / 12.0;
            let pt = |t: f64, r: f64| p(r * a(t).cos(), r * a(t).sin());
            vec![depot, pt(0.1, 3.0), pt(0.5, 9.0), pt(0.9, 4.0), depot]
        };
        let fan: Vec<Vec<Point>> = (0..12)
            .collect::<Vec<_>>()
            .iter()
            .map(|&k| sector(k))
            .collect();
        assert!(fanned_apart(depot, &fan));
        assert_eq!(pairwise(depot, &fan), 0);
        // A route at the depot alone has no cone.
        let mut with_idle = fan.clone();
        with_idle.push(vec![depot, depot]);
        assert!(fanned_apart(depot, &with_idle));
        // A thirteenth route inside the first sector's directions.
        let mut shared = fan.clone();
        let a = 0.3 * TAU / 12.0;
        shared.push(vec![depot, p(20.0 * a.cos(), 20.0 * a.sin()), depot]);
        assert!(!fanned_apart(depot, &shared));
        // Two routes meeting on one ray (one's last direction, the other's first).
        let a = TAU / 12.0;
        let ray = p(5.0 * a.cos(), 5.0 * a.sin());
        let mut touching = fan;
        touching[0].insert(1, ray);
        touching[1].insert(1, p(2.0 * ray.x, 2.0 * ray.y));
        assert!(!fanned_apart(depot, &touching));
    }
}
