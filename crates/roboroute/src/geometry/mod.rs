//! Plane geometry for plans: polar angles around the depot (the sweep) and crossings between the
//! routes of different robots (the seed paper's non-intersecting routes), and the order of sites
//! along a Hilbert curve (`hilbert`) in which the search numbers a large instance's sites, and
//! points for nodes known by their distances alone (`fastmap`).

mod cells;
mod cone;
mod crossing;
mod fan;
mod fastmap;
mod hilbert;
mod near;

pub(crate) use cone::{Cone, SLACK as CONE_SLACK};
pub use crossing::{count_crossings, crosses, for_each_crossing, segments_cross};
pub use fan::fanned_apart;
pub use fastmap::fastmap;
pub use hilbert::hilbert_order;
pub(crate) use near::neighbours;

use crate::model::Point;

/// An axis-aligned bounding box `[min x, min y, max x, max y]`.
pub(crate) type Bbox = [f64; 4];

/// The bounding box of segment `p`-`q`.
#[inline]
pub(crate) fn segment_box(p: Point, q: Point) -> Bbox {
    [p.x.min(q.x), p.y.min(q.y), p.x.max(q.x), p.y.max(q.y)]
}

/// Whether two closed boxes share a point.
#[inline]
pub(crate) fn overlap(a: &Bbox, b: &Bbox) -> bool {
    a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3]
}

/// Polar angle of `p` around `origin`, counter-clockwise from the +x axis (y up), in `[0, 2 pi)`.
pub fn polar_angle(origin: Point, p: Point) -> f64 {
    let a = (p.y - origin.y).atan2(p.x - origin.x);
    if a < 0.0 {
        a + std::f64::consts::TAU
    } else {
        a
    }
}

/// Test routes: each list of grid points as a polyline from `depot` to `depot`.
#[cfg(test)]
pub(crate) fn closed_lines(depot: Point, routes: &[Vec<(u8, u8)>]) -> Vec<Vec<Point>> {
    routes
        .iter()
        .map(|r| {
            std::iter::once(depot)
                .chain(r.iter().map(|&(x, y)| Point::new(x as f64, y as f64)))
                .chain([depot])
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_run_counter_clockwise_from_east() {
        let o = Point::new(1.0, 1.0);
        assert_eq!(polar_angle(o, Point::new(2.0, 1.0)), 0.0);
        assert!((polar_angle(o, Point::new(1.0, 2.0)) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((polar_angle(o, Point::new(1.0, 0.0)) - 1.5 * std::f64::consts::PI).abs() < 1e-12);
    }
}
