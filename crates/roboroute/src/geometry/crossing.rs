//! Crossings between robots' routes: the number of pairs of segments of different robots that
//! meet, where meeting only at the depot does not count.
//!
//! Two segments cross when they share any point (a proper crossing, a site lying on another
//! robot's segment, or collinear overlap), unless the only shared point is the depot. Candidate
//! pairs come from a uniform grid over the plane (`cells`), which keeps the count near-linear
//! for plans of tens of thousands of sites, or where the grid does not apply from a sweep over
//! the segments' x-extents; both give the same pairs in the same order. Routes fanned apart
//! around the depot (`fan`) cross nothing, which is told without either.
//!
//! ```
//! use roboroute::geometry::count_crossings;
//! use roboroute::model::Point;
//! let p = |x, y| Point::new(x, y);
//! let depot = p(0.0, 0.0);
//! // Two triangles that share only the depot: no crossing.
//! let a = vec![depot, p(1.0, 1.0), p(2.0, 0.0), depot];
//! let b = vec![depot, p(-1.0, 1.0), p(-2.0, 0.0), depot];
//! assert_eq!(count_crossings(depot, &[a.clone(), b]), 0);
//! // One that cuts through the first: its segment (1,0)-(1,2) meets two of a's segments.
//! let c = vec![depot, p(1.0, 2.0), p(1.0, 0.1), depot];
//! assert_eq!(count_crossings(depot, &[a, c]), 2);
//! ```

use super::cells::{Seg, crossing_pairs};
use super::fan::fanned_apart;
use crate::model::Point;
use std::ops::ControlFlow;

fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

fn on_segment(a: Point, b: Point, p: Point) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether closed segments `a-b` and `c-d` share a point other than `depot`.
pub fn segments_cross(a: Point, b: Point, c: Point, d: Point, depot: Point) -> bool {
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    let proper = ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0));
    if proper {
        return true;
    }
    // Touching or collinear cases: an endpoint of one segment on the other, other than the depot.
    (o1 == 0.0 && c != depot && on_segment(a, b, c))
        || (o2 == 0.0 && d != depot && on_segment(a, b, d))
        || (o3 == 0.0 && a != depot && on_segment(c, d, a))
        || (o4 == 0.0 && b != depot && on_segment(c, d, b))
}

/// Number of pairs of segments from different routes that cross; each route is a polyline of
/// points (the depot at both ends for a plain route, every map point for an expanded path).
pub fn count_crossings(depot: Point, routes: &[Vec<Point>]) -> usize {
    let mut count = 0;
    for_each_crossing(depot, routes, |_, _| count += 1);
    count
}

/// Whether any two segments of different routes cross: the sweep of `for_each_crossing`,
/// stopped at the first crossing (a plan with crossings is told apart after a few segments where
/// counting them all sweeps every one).
///
/// ```
/// use roboroute::geometry::crosses;
/// use roboroute::model::Point;
/// let p = |x, y| Point::new(x, y);
/// let depot = p(0.0, 0.0);
/// let a = vec![depot, p(1.0, 1.0), p(2.0, 0.0), depot];
/// let b = vec![depot, p(-1.0, 1.0), p(-2.0, 0.0), depot];
/// assert!(!crosses(depot, &[a.clone(), b]));
/// let c = vec![depot, p(1.0, 2.0), p(1.0, 0.1), depot];
/// assert!(crosses(depot, &[a, c]));
/// ```
pub fn crosses(depot: Point, routes: &[Vec<Point>]) -> bool {
    sweep(depot, routes, false, |_, _| ControlFlow::Break(())).is_break()
}

/// Calls `f` with `(route, segment)` of both sides of every pair of segments from different
/// routes that cross (segment `i` of a route joins its points `i` and `i + 1`), each pair once,
/// in the order of the sweep. Segments that are a point are left out.
pub fn for_each_crossing(
    depot: Point,
    routes: &[Vec<Point>],
    mut f: impl FnMut((usize, usize), (usize, usize)),
) {
    let _ = sweep(depot, routes, true, |a, b| {
        f(a, b);
        ControlFlow::<()>::Continue(())
    });
}

/// The crossing pairs behind `for_each_crossing`, in its order (or, unless `ordered`, as found),
/// until `f` breaks: none where the routes are fanned apart (`fanned_apart`), else from the
/// grid of `cells`, or where it does not apply from `x_sweep`.
fn sweep<B>(
    depot: Point,
    routes: &[Vec<Point>],
    ordered: bool,
    mut f: impl FnMut((usize, usize), (usize, usize)) -> ControlFlow<B>,
) -> ControlFlow<B> {
    // Routes fanned apart cross nothing, told in one pass over the points (`fan`).
    if fanned_apart(depot, routes) {
        return ControlFlow::Continue(());
    }
    let segs = segments(routes);
    match crossing_pairs(depot, &segs, ordered, &mut f) {
        Some(flow) => flow,
        None => x_sweep(depot, &segs, f),
    }
}

/// The segments of `routes` that are not a point, sorted by least x (stably): the order of the
/// sweep.
fn segments(routes: &[Vec<Point>]) -> Vec<Seg> {
    let mut segs: Vec<Seg> = Vec::new();
    for (r, pts) in routes.iter().enumerate() {
        for (i, w) in pts.windows(2).enumerate() {
            if w[0] == w[1] {
                continue;
            }
            segs.push(Seg {
                route: r,
                index: i,
                a: w[0],
                b: w[1],
                xmin: w[0].x.min(w[1].x),
                xmax: w[0].x.max(w[1].x),
            });
        }
    }
    segs.sort_by(|s, t| s.xmin.total_cmp(&t.xmin));
    segs
}

/// The sweep over the x-extents of `segs` (from `segments`): each segment against those before
/// it whose x-extent reaches it, until `f` breaks.
fn x_sweep<B>(
    depot: Point,
    segs: &[Seg],
    mut f: impl FnMut((usize, usize), (usize, usize)) -> ControlFlow<B>,
) -> ControlFlow<B> {
    let mut active: Vec<usize> = Vec::new();
    for i in 0..segs.len() {
        let s = &segs[i];
        active.retain(|&j| segs[j].xmax >= s.xmin);
        for &j in &active {
            let t = &segs[j];
            if t.route == s.route {
                continue;
            }
            let (ymin_s, ymax_s) = (s.a.y.min(s.b.y), s.a.y.max(s.b.y));
            if t.a.y.max(t.b.y) < ymin_s || t.a.y.min(t.b.y) > ymax_s {
                continue;
            }
            if segments_cross(s.a, s.b, t.a, t.b, depot) {
                f((s.route, s.index), (t.route, t.index))?;
            }
        }
        active.push(i);
    }
    ControlFlow::Continue(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// `crosses` tells a plan with crossings from one without exactly as the count does, on
        /// routes of up to five points on a 6 x 6 grid (collinear and touching cases abound).
        #[test]
        fn crosses_agrees_with_the_count(
            routes in prop::collection::vec(prop::collection::vec((0u8..6, 0u8..6), 1..5), 1..6)
        ) {
            let depot = p(2.0, 3.0);
            let lines = super::super::closed_lines(depot, &routes);
            prop_assert_eq!(crosses(depot, &lines), count_crossings(depot, &lines) > 0);
        }
    }

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    /// Every crossing pair in order, from the grid (where it applies) and from the x-sweep.
    fn both(depot: Point, routes: &[Vec<Point>]) -> (Vec<[usize; 4]>, Vec<[usize; 4]>) {
        let mut grid = Vec::new();
        for_each_crossing(depot, routes, |(a, i), (b, j)| grid.push([a, i, b, j]));
        let mut swept = Vec::new();
        let _ = x_sweep(depot, &segments(routes), |(a, i), (b, j)| {
            swept.push([a, i, b, j]);
            ControlFlow::<()>::Continue(())
        });
        (grid, swept)
    }

    /// Routes from the depot through `pts` (cut into routes at each `None`) and back.
    fn routes_of(depot: Point, pts: &[Option<Point>]) -> Vec<Vec<Point>> {
        pts.split(|q| q.is_none())
            .filter(|r| !r.is_empty())
            .map(|r| {
                std::iter::once(depot)
                    .chain(r.iter().flatten().copied())
                    .chain([depot])
                    .collect()
            })
            .collect()
    }

    proptest! {
        /// The grid finds the sweep's pairs in the sweep's order: on a small lattice (collinear,
        /// touching and overlapping segments abound), far from the origin, and spread over many
        /// scales (long legs beside short segments).
        #[test]
        fn the_grid_gives_the_sweep_s_pairs(
            pts in prop::collection::vec(prop::option::weighted(0.8, (0u8..12, 0u8..12)), 1..160),
            kind in 0..3u8,
            depot_at in (0u8..12, 0u8..12),
        ) {
            let at = |(x, y): (u8, u8)| match kind {
                0 => p(x as f64, y as f64),
                1 => p(1e9 + x as f64 * 0.25, -3e8 + y as f64 * 0.25),
                _ => p((x as f64).powi(3) * 7.0, (y as f64 * 1.7).exp()),
            };
            let depot = at(depot_at);
            let routes = routes_of(depot, &pts.iter().map(|q| q.map(at)).collect::<Vec<_>>());
            let (grid, swept) = both(depot, &routes);
            prop_assert_eq!(&grid, &swept);
            prop_assert_eq!(crosses(depot, &routes), !swept.is_empty());
        }
    }

    #[test]
    fn the_sweep_takes_over_where_the_grid_cannot_apply() {
        // An extent beyond the floating-point range: the grid gives way to the x-sweep.
        let o = p(0.0, 0.0);
        let far = vec![
            vec![o, p(1e308, 1.0), p(1e308, -1.0), o],
            vec![o, p(-1e308, 0.0), p(9e307, 0.5), o],
        ];
        let segs = segments(&far);
        assert!(
            crossing_pairs(o, &segs, true, &mut |_, _| ControlFlow::<()>::Continue(())).is_none()
        );
        // The sweep's count there is that of every pair.
        assert_eq!(count_crossings(o, &far), all_pairs(o, &far));
        // Two small routes: the second's vertical segment crosses two of the first's.
        let two = vec![
            vec![o, p(4.0, 4.0), p(5.0, 3.0), o],
            vec![o, p(4.5, 2.0), p(4.5, 5.0), o],
        ];
        assert!(
            crossing_pairs(o, &segments(&two), true, &mut |_, _| {
                ControlFlow::<()>::Continue(())
            })
            .is_some()
        );
        let (grid, swept) = both(o, &two);
        assert_eq!(grid, swept);
        assert_eq!(grid.len(), 2);
    }

    #[test]
    fn meeting_at_the_depot_is_not_a_crossing() {
        let o = p(0.0, 0.0);
        assert!(!segments_cross(o, p(1.0, 0.0), o, p(0.0, 1.0), o));
        // Collinear overlap beyond the depot is.
        assert!(segments_cross(o, p(2.0, 0.0), o, p(1.0, 0.0), o));
    }

    #[test]
    fn a_site_on_another_robots_segment_counts() {
        let o = p(9.0, 9.0);
        assert!(segments_cross(
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(1.0, 0.0),
            p(1.0, 1.0),
            o
        ));
    }

    #[test]
    fn sweep_equals_all_pairs() {
        let o = p(0.0, 0.0);
        let routes = vec![
            vec![o, p(3.0, 1.0), p(1.0, 4.0), o],
            vec![o, p(4.0, 3.0), p(-1.0, 2.0), o],
            vec![o, p(-3.0, -1.0), p(2.0, -2.0), o],
        ];
        let brute = all_pairs(o, &routes);
        assert_eq!(count_crossings(o, &routes), brute);
        assert!(brute > 0);
    }

    /// Crossings counted over every pair of segments of different routes.
    fn all_pairs(depot: Point, routes: &[Vec<Point>]) -> usize {
        let mut n = 0;
        for r in 0..routes.len() {
            for s in r + 1..routes.len() {
                for a in routes[r].windows(2) {
                    for b in routes[s].windows(2) {
                        n += segments_cross(a[0], a[1], b[0], b[1], depot) as usize;
                    }
                }
            }
        }
        n
    }
}
