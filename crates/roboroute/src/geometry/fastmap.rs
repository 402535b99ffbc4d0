//! Points on the plane for nodes known only by their distances: FastMap (Faloutsos and Lin
//! 1995, Section 3). Each coordinate is the projection on the line through two far-apart pivot
//! nodes, by the cosine law on distances alone; the second coordinate does the same on the
//! distances left once the first is taken out. For nodes that lie on a plane the points are
//! theirs up to a rotation, a reflection and a shift; for road or map distances, a picture of
//! the map. The search takes polar angles from them where an instance gives no positions
//! (`search::Data`), so that SWAP* can pair routes by their sectors around the depot.
//!
//! Written by hand: no well-kept crate embeds a distance function, and the method is a few
//! passes over the nodes (about ten distance reads per node), where classical scaling (MDS)
//! would read the whole matrix several times over.

use crate::model::Point;

/// Rounds of the pivots' choice: from a start, the node farthest from it, then the node farthest
/// from that one, and so on (the paper's heuristic, which takes 5).
const PIVOT_ROUNDS: usize = 5;

/// Points for nodes `0..n` whose distances are `dist(i, j)` (symmetric, non-negative; an
/// asymmetric one is best averaged both ways first). Non-finite distances count as twice the
/// largest finite one, so that nodes no path joins lie far apart. The first pivot search starts
/// from node 0. A set of fewer than two nodes, or of nodes all at one place, maps to the origin.
///
/// ```
/// use roboroute::geometry::fastmap;
/// use roboroute::model::Point;
///
/// let given = [(0.0, 0.0), (3.0, 0.0), (3.0, 4.0), (-1.0, 2.0), (1.5, -2.5)]
///     .map(|(x, y)| Point::new(x, y));
/// let found = fastmap(given.len(), |i, j| given[i].dist(&given[j]));
/// // The distances between the points found are the given ones.
/// for i in 0..given.len() {
///     for j in 0..given.len() {
///         assert!((found[i].dist(&found[j]) - given[i].dist(&given[j])).abs() < 1e-9);
///     }
/// }
/// ```
pub fn fastmap(n: usize, dist: impl Fn(usize, usize) -> f64) -> Vec<Point> {
    if n < 2 {
        return vec![Point::new(0.0, 0.0); n];
    }
    let mut xy = vec![[0.0f64; 2]; n];
    let mut big = 0.0f64;
    for j in 1..n {
        for v in [dist(0, j), dist(j, 0)] {
            if v.is_finite() {
                big = big.max(v);
            }
        }
    }
    let big = 2.0 * big.max(1.0);
    let d = |i: usize, j: usize| {
        let v = dist(i, j);
        if v.is_finite() { v.max(0.0) } else { big }
    };
    for axis in 0..2 {
        // Squared distance left once the axes before `axis` are taken out (never below 0:
        // distances that are not a plane's may leave less than nothing).
        let left = |xy: &[[f64; 2]], i: usize, j: usize| {
            let taken: f64 = (0..axis).map(|k| (xy[i][k] - xy[j][k]).powi(2)).sum();
            (d(i, j).powi(2) - taken).max(0.0)
        };
        let farthest = |xy: &[[f64; 2]], from: usize| {
            let mut best = (from, 0.0);
            for j in 0..n {
                let v = left(xy, from, j);
                if v > best.1 {
                    best = (j, v);
                }
            }
            best.0
        };
        let (mut a, mut b) = (0, farthest(&xy, 0));
        for _ in 1..PIVOT_ROUNDS {
            let c = farthest(&xy, b);
            if c == a {
                break;
            }
            (a, b) = (b, c);
        }
        let ab = left(&xy, a, b);
        if ab <= 0.0 {
            break;
        }
        let along: Vec<f64> = (0..n)
            .map(|i| (left(&xy, a, i) + ab - left(&xy, b, i)) / (2.0 * ab.sqrt()))
            .collect();
        for (p, v) in xy.iter_mut().zip(along) {
            p[axis] = v;
        }
    }
    xy.into_iter().map(|[x, y]| Point::new(x, y)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn degenerate_sets_map_to_the_origin() {
        assert!(fastmap(0, |_, _| 1.0).is_empty());
        assert_eq!(fastmap(1, |_, _| 1.0), vec![Point::new(0.0, 0.0)]);
        let same = fastmap(3, |_, _| 0.0);
        assert!(same.iter().all(|p| p.x == 0.0 && p.y == 0.0));
    }

    #[test]
    fn points_on_a_line_stay_on_a_line_and_unreachable_ones_lie_far() {
        let x: [f64; 4] = [0.0, 4.0, 1.0, 9.0];
        let found = fastmap(4, |i, j| (x[i] - x[j]).abs());
        for i in 0..4 {
            assert!(found[i].y.abs() < 1e-9, "{found:?}");
            assert!((found[i].dist(&found[0]) - x[i]).abs() < 1e-9, "{found:?}");
        }
        // Node 2 has no path to or from the others: it lies far from each (at 2 x 9 from node
        // 0, the pivots' line), not at NaN.
        let far = fastmap(4, |i, j| match (i, j) {
            _ if i == j => 0.0,
            (2, _) | (_, 2) => f64::INFINITY,
            _ => (x[i] - x[j]).abs(),
        });
        assert!(
            far.iter().all(|p| p.x.is_finite() && p.y.is_finite()),
            "{far:?}"
        );
        assert!((far[2].dist(&far[0]) - 18.0).abs() < 1e-9, "{far:?}");
        assert!(
            [1, 3].iter().all(|&i| far[2].dist(&far[i]) > 9.0),
            "{far:?}"
        );
    }

    proptest! {
        /// Points of the plane come back at their distances, whatever their number.
        #[test]
        fn plane_points_come_back_at_their_distances(
            pts in prop::collection::vec((-1000i32..1000, -1000i32..1000), 2..40)
        ) {
            let given: Vec<Point> = pts.iter().map(|&(x, y)| Point::new(x as f64, y as f64)).collect();
            let found = fastmap(given.len(), |i, j| given[i].dist(&given[j]));
            for i in 0..given.len() {
                for j in 0..given.len() {
                    let (f, g) = (found[i].dist(&found[j]), given[i].dist(&given[j]));
                    prop_assert!((f - g).abs() < 1e-6 * (1.0 + g), "{} against {}", f, g);
                }
            }
        }
    }
}
