//! The order of points along a Hilbert curve (Hilbert 1891; the iterative index of Warren,
//! *Hacker's Delight*, 2nd ed., section 16-2): points near one another on the plane get
//! indices near one another, mostly. The search renumbers the sites of a large instance in this
//! order (`solve`), so that a route's sites, which lie near one another, sit near one another in
//! its distance matrix and node arrays and share cache lines.
//!
//! Written by hand: no well-kept crate gives the index of a point of `f64` coordinates, and the
//! whole of it is the ten lines of `index`.

use crate::model::Point;

/// Cells per side of the grid the points are snapped to: 2^16, finer than any instance needs.
const SIDE: u32 = 1 << 16;

/// Position of cell `(x, y)` (each below `SIDE`) along the Hilbert curve that fills the grid.
fn index(mut x: u32, mut y: u32) -> u64 {
    let mut d = 0u64;
    let mut s = SIDE / 2;
    while s > 0 {
        let rx = u32::from(x & s > 0);
        let ry = u32::from(y & s > 0);
        d += u64::from(s) * u64::from(s) * u64::from((3 * rx) ^ ry);
        // Rotate the quadrant so that the curve inside it runs as the whole curve does.
        if ry == 0 {
            if rx == 1 {
                x = SIDE - 1 - x;
                y = SIDE - 1 - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s /= 2;
    }
    d
}

/// The indices of `points` in the order of a Hilbert curve over their bounding square; points
/// in one cell of the curve's grid, and non-finite points, keep their input order among
/// themselves (at the curve's start for the latter).
///
/// ```
/// use roboroute::geometry::hilbert_order;
/// use roboroute::model::Point;
/// // The four corners of a square, given crosswise, come back in the curve's order: one walk
/// // around the square, from the lower left.
/// let p = [(0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (1.0, 0.0)].map(|(x, y)| Point::new(x, y));
/// assert_eq!(hilbert_order(&p), vec![0, 2, 1, 3]);
/// ```
pub fn hilbert_order(points: &[Point]) -> Vec<usize> {
    let finite = |p: &&Point| p.x.is_finite() && p.y.is_finite();
    let (mut lo_x, mut lo_y, mut span) = (f64::MAX, f64::MAX, 0.0f64);
    for p in points.iter().filter(finite) {
        lo_x = lo_x.min(p.x);
        lo_y = lo_y.min(p.y);
    }
    for p in points.iter().filter(finite) {
        span = span.max(p.x - lo_x).max(p.y - lo_y);
    }
    let cell = |v: f64| {
        if span > 0.0 {
            // `as` saturates: a point on the far edge falls in the last cell.
            ((v / span) * f64::from(SIDE - 1)).round() as u32
        } else {
            0
        }
    };
    let key = |p: &Point| {
        if p.x.is_finite() && p.y.is_finite() {
            1 + index(cell(p.x - lo_x), cell(p.y - lo_y))
        } else {
            0
        }
    };
    let mut order: Vec<usize> = (0..points.len()).collect();
    // Stable: ties keep the input order, so the same points give the same order.
    order.sort_by_key(|&i| key(&points[i]));
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn the_curve_visits_every_cell_once_moving_to_a_neighbour_each_step() {
        // On a grid of 8 x 8 cells (the top three bits of each coordinate), the curve is a
        // path through all 64 cells in steps of one cell.
        let shift = SIDE / 8;
        let mut at = vec![None; 64];
        for x in 0..8u32 {
            for y in 0..8u32 {
                let d = (index(x * shift, y * shift) / u64::from(shift * shift)) as usize;
                assert!(at[d].is_none(), "two cells at {d}");
                at[d] = Some((x as i64, y as i64));
            }
        }
        let cells: Vec<(i64, i64)> = at.into_iter().map(Option::unwrap).collect();
        assert_eq!(cells[0], (0, 0));
        for w in cells.windows(2) {
            assert_eq!(
                (w[0].0 - w[1].0).abs() + (w[0].1 - w[1].1).abs(),
                1,
                "{w:?}"
            );
        }
    }

    #[test]
    fn degenerate_inputs_keep_their_order() {
        assert!(hilbert_order(&[]).is_empty());
        let same = vec![Point::new(2.0, 3.0); 4];
        assert_eq!(hilbert_order(&same), vec![0, 1, 2, 3]);
        let odd = [
            Point::new(1.0, 1.0),
            Point::new(f64::NAN, 0.0),
            Point::new(0.0, 0.0),
        ];
        assert_eq!(hilbert_order(&odd), vec![1, 2, 0]);
    }

    proptest! {
        /// A permutation of the indices, and the same one for points moved and scaled alike (by
        /// integers, so that every coordinate stays exact).
        #[test]
        fn the_order_is_a_permutation_that_moving_and_scaling_keep(
            pts in prop::collection::vec((0u16..1000, 0u16..1000), 0..60),
            dx in -1_000_000i32..1_000_000, scale in 1u32..1000,
        ) {
            let p: Vec<Point> =
                pts.iter().map(|&(x, y)| Point::new(f64::from(x), f64::from(y))).collect();
            let order = hilbert_order(&p);
            let mut sorted = order.clone();
            sorted.sort_unstable();
            prop_assert_eq!(sorted, (0..p.len()).collect::<Vec<_>>());
            let (s, dx) = (f64::from(scale), f64::from(dx));
            let moved: Vec<Point> = p.iter().map(|q| Point::new(q.x * s + dx, q.y * s + dx)).collect();
            prop_assert_eq!(hilbert_order(&moved), order);
        }
    }
}
