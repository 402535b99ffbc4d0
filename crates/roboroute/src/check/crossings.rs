//! The checker's own count of crossings between robots' routes, written apart from
//! `geometry::count_crossings` so that the two can catch each other's mistakes.
//!
//! Rule (issue "core", Outputs): two segments of different robots' routes cross when they share
//! any point (proper crossing, touching, collinear overlap), unless the only point they share is
//! the depot. Zero-length segments (two stops at the same place) are no segments. Up to
//! `ALL_PAIRS` segments every pair is tested; above, segments are bucketed on a uniform grid and
//! a pair is tested only in the cell that holds the lower-left corner of the intersection of
//! their bounding boxes, so that each pair is counted once.

use crate::model::Point;

/// Above this many segments the grid replaces the all-pairs test.
const ALL_PAIRS: usize = 20_000;

#[derive(Clone, Copy)]
struct Seg {
    route: usize,
    a: Point,
    b: Point,
    lo: Point,
    hi: Point,
}

impl Seg {
    fn new(route: usize, a: Point, b: Point) -> Seg {
        let lo = Point::new(a.x.min(b.x), a.y.min(b.y));
        let hi = Point::new(a.x.max(b.x), a.y.max(b.y));
        Seg {
            route,
            a,
            b,
            lo,
            hi,
        }
    }

    fn boxes_meet(&self, o: &Seg) -> bool {
        self.lo.x <= o.hi.x && o.lo.x <= self.hi.x && self.lo.y <= o.hi.y && o.lo.y <= self.hi.y
    }
}

/// Twice the signed area of triangle `p q r`: > 0 when `r` is left of `p -> q`.
fn cross(p: Point, q: Point, r: Point) -> f64 {
    (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x)
}

/// Whether `r`, collinear with `s`, lies within `s`'s bounding box (hence on `s`).
fn within(s: &Seg, r: Point) -> bool {
    s.lo.x <= r.x && r.x <= s.hi.x && s.lo.y <= r.y && r.y <= s.hi.y
}

/// Whether closed segments `s` and `t` share a point other than `depot`.
fn meet(s: &Seg, t: &Seg, depot: Point) -> bool {
    let (sa, sb) = (cross(t.a, t.b, s.a), cross(t.a, t.b, s.b));
    let (ta, tb) = (cross(s.a, s.b, t.a), cross(s.a, s.b, t.b));
    let opposite = |u: f64, v: f64| (u < 0.0 && v > 0.0) || (u > 0.0 && v < 0.0);
    if opposite(sa, sb) && opposite(ta, tb) {
        return true; // they cross at a point interior to both
    }
    // Otherwise any shared point is an end of one segment lying on the other.
    let ends = [(sa, s.a, t), (sb, s.b, t), (ta, t.a, s), (tb, t.b, s)];
    ends.iter()
        .any(|&(o, p, other)| o == 0.0 && within(other, p) && p != depot)
}

/// Segments of `routes` (polylines), without zero-length ones.
fn segments(routes: &[Vec<Point>]) -> Vec<Seg> {
    let mut out = Vec::new();
    for (k, line) in routes.iter().enumerate() {
        for w in line.windows(2) {
            if w[0] != w[1] {
                out.push(Seg::new(k, w[0], w[1]));
            }
        }
    }
    out
}

fn all_pairs(segs: &[Seg], depot: Point) -> usize {
    let mut n = 0;
    for (i, s) in segs.iter().enumerate() {
        for t in &segs[i + 1..] {
            if s.route != t.route && s.boxes_meet(t) && meet(s, t, depot) {
                n += 1;
            }
        }
    }
    n
}

/// The smallest box around every segment, and the cell of a point on a `side x side` grid of it.
struct Grid {
    lo: Point,
    w: f64,
    h: f64,
    side: usize,
}

impl Grid {
    fn new(segs: &[Seg], side: usize) -> Grid {
        let origin = Point::new(0.0, 0.0);
        let (mut lo, mut hi) = segs.first().map_or((origin, origin), |s| (s.lo, s.hi));
        for s in segs {
            lo = Point::new(lo.x.min(s.lo.x), lo.y.min(s.lo.y));
            hi = Point::new(hi.x.max(s.hi.x), hi.y.max(s.hi.y));
        }
        let (w, h) = (
            (hi.x - lo.x).max(f64::MIN_POSITIVE),
            (hi.y - lo.y).max(f64::MIN_POSITIVE),
        );
        Grid {
            lo,
            w,
            h,
            side: side.max(1),
        }
    }

    fn cell(&self, p: Point) -> (usize, usize) {
        let side = self.side;
        let cx = (((p.x - self.lo.x) / self.w) * side as f64) as usize;
        let cy = (((p.y - self.lo.y) / self.h) * side as f64) as usize;
        (cx.min(side - 1), cy.min(side - 1))
    }

    /// Bucket entries of the segments (a segment is in every cell its box covers).
    fn entries(&self, segs: &[Seg]) -> usize {
        segs.iter()
            .map(|s| {
                let ((x0, y0), (x1, y1)) = (self.cell(s.lo), self.cell(s.hi));
                (x1 - x0 + 1) * (y1 - y0 + 1)
            })
            .sum()
    }
}

/// The finest grid (at most sqrt(n) cells a side) whose buckets hold at most 4n entries (long
/// segments are in many cells); on 1 x 1 this is the all-pairs test.
fn on_grid(segs: &[Seg], depot: Point) -> usize {
    let mut grid = Grid::new(segs, ((segs.len() as f64).sqrt() as usize).clamp(1, 1024));
    while grid.side > 1 && grid.entries(segs) > 4 * segs.len() {
        grid.side /= 2;
    }
    in_cells(segs, depot, &grid)
}

fn in_cells(segs: &[Seg], depot: Point, grid: &Grid) -> usize {
    let side = grid.side;
    let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); side * side];
    for (i, s) in segs.iter().enumerate() {
        let ((x0, y0), (x1, y1)) = (grid.cell(s.lo), grid.cell(s.hi));
        for cy in y0..=y1 {
            for cx in x0..=x1 {
                buckets[cy * side + cx].push(i as u32);
            }
        }
    }
    let mut n = 0;
    for (c, bucket) in buckets.iter().enumerate() {
        for (k, &i) in bucket.iter().enumerate() {
            let s = &segs[i as usize];
            for &j in &bucket[k + 1..] {
                let t = &segs[j as usize];
                if s.route == t.route || !s.boxes_meet(t) {
                    continue;
                }
                // Count the pair only in the cell of the lower-left corner of the boxes' overlap.
                let corner = Point::new(s.lo.x.max(t.lo.x), s.lo.y.max(t.lo.y));
                let (cx, cy) = grid.cell(corner);
                if cy * side + cx == c && meet(s, t, depot) {
                    n += 1;
                }
            }
        }
    }
    n
}

/// Number of pairs of segments of different routes that meet elsewhere than only at `depot`.
pub fn count(depot: Point, routes: &[Vec<Point>]) -> usize {
    let segs = segments(routes);
    if segs.len() <= ALL_PAIRS {
        all_pairs(&segs, depot)
    } else {
        on_grid(&segs, depot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn no_segments_no_crossings() {
        let o = p(1.0, 1.0);
        assert_eq!(count(o, &[vec![o, o], vec![o, o]]), 0);
        assert_eq!(in_cells(&[], o, &Grid::new(&[], 4)), 0);
    }

    #[test]
    fn kinds_of_meeting() {
        let o = p(0.0, 0.0);
        let tri = |a: Point, b: Point| vec![o, a, b, o];
        // Only the depot in common.
        assert_eq!(
            count(
                o,
                &[
                    tri(p(1.0, 1.0), p(2.0, 0.0)),
                    tri(p(-1.0, 1.0), p(-2.0, 0.0))
                ]
            ),
            0
        );
        // A vertical segment through the other route's corner (1,1) touches both its edges there.
        assert_eq!(
            count(
                o,
                &[tri(p(1.0, 1.0), p(2.0, 0.0)), tri(p(1.0, 2.0), p(1.0, 0.1))]
            ),
            2
        );
        // A site on another robot's segment: the two segments ending there both count.
        assert_eq!(
            count(
                o,
                &[
                    vec![o, p(4.0, 0.0), p(4.0, 4.0), o],
                    vec![o, p(-1.0, 2.0), p(2.0, 2.0), o]
                ]
            ),
            2
        );
        // A proper crossing away from any stop.
        assert_eq!(
            count(
                o,
                &[
                    vec![o, p(2.0, 2.0), p(2.0, 0.0), o],
                    vec![o, p(0.0, 1.0), p(3.0, 1.0), o]
                ]
            ),
            3
        );
        // Collinear overlap leaving the depot along the same ray.
        assert_eq!(
            count(o, &[vec![o, p(2.0, 0.0), o], vec![o, p(1.0, 0.0), o]]),
            4
        );
        // A segment passing through the depot and one ending there.
        assert_eq!(
            count(o, &[vec![p(-1.0, 0.0), p(1.0, 0.0)], vec![o, p(0.0, 1.0)]]),
            0
        );
    }

    fn brute(depot: Point, routes: &[Vec<Point>]) -> usize {
        all_pairs(&segments(routes), depot)
    }

    #[test]
    fn grid_counts_like_all_pairs_above_the_threshold() {
        // 21 000 segments: 700 routes wandering in short steps from random starts, so that the
        // grid is fine, plus their legs to and from the depot.
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = |m: u64| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % m) as f64
        };
        let depot = p(500.0, 500.0);
        let routes: Vec<Vec<Point>> = (0..700)
            .map(|_| {
                let mut at = p(next(1000), next(1000));
                let mut r = vec![depot, at];
                for _ in 0..28 {
                    at = p(at.x + next(21) - 10.0, at.y + next(21) - 10.0);
                    r.push(at);
                }
                r.push(depot);
                r
            })
            .collect();
        let segs = segments(&routes);
        assert!(segs.len() > ALL_PAIRS);
        assert_eq!(count(depot, &routes), all_pairs(&segs, depot));
    }

    proptest! {
        #[test]
        fn grid_counts_like_all_pairs(
            pts in proptest::collection::vec((0u8..12, 0u8..12), 4..60),
            cut in 1usize..6,
        ) {
            let depot = p(6.0, 6.0);
            let mut routes = vec![vec![depot]; cut];
            for (k, &(x, y)) in pts.iter().enumerate() {
                routes[k % cut].push(p(x as f64, y as f64));
            }
            routes.iter_mut().for_each(|r| r.push(depot));
            let segs = segments(&routes);
            let want = brute(depot, &routes);
            prop_assert_eq!(on_grid(&segs, depot), want);
            for side in 2..8 {
                prop_assert_eq!(in_cells(&segs, depot, &Grid::new(&segs, side)), want);
            }
        }
    }
}
