//! The crossing pairs of `crossing`'s sweep found from a uniform grid instead: every segment is
//! listed in the cells it passes through (a conservative walk column by column, widened by a
//! margin far above rounding), two segments that share a point share a cell, and only pairs of
//! segments of different routes within a cell are tested. The x-sweep compares each segment
//! with every earlier one whose x-extent reaches it, and long segments keep that list full: the
//! first plan of the search on Flanders2 (30,000 sites, the polar tour split into 305 routes,
//! each visiting its thin sector in polar order, in and out) has 30,265 segments, and each count
//! took 1.0 s; from the grid (649,422 cell entries, at most 908 in a cell) 0.4 s. Plans with
//! improved tours are quick either way (`roboroute check` of `allow` plans of Flanders1, Ghent1
//! and Brussels1, 14,000-16,000 crossings each: 0.1-0.2 s with either).
//!
//! Legs, the segments with an end at the depot, are paired in the cells only with other
//! segments, and with each other by direction (two legs share a point but the depot only when
//! collinear).
//!
//! The pairs come out in the sweep's order, so that its callers see the same sequence: the later
//! segment of a pair in the x-order (`rank`) first, by that segment, then by the other.

use super::segments_cross;
use crate::model::Point;
use std::ops::ControlFlow;

/// A segment of a route; its index in the sweep's order (by least x, stably) is its rank.
pub(super) struct Seg {
    pub(super) route: usize,
    pub(super) index: usize,
    pub(super) a: Point,
    pub(super) b: Point,
    pub(super) xmin: f64,
    pub(super) xmax: f64,
}

/// Most cells on a side of the grid.
const MAX_SIDE: usize = 2048;

/// Most cell entries per segment (and a floor) before the grid gives way to the sweep: a
/// pathological plan (a few very long segments over very many short ones) costs no more than
/// the sweep it replaces.
const MAX_ENTRIES_PER_SEGMENT: usize = 64;

/// Angle (radians) between the directions of two legs beyond which they share no point but the
/// depot: far above the rounding of `atan2` and of `segments_cross`'s orientation tests, which
/// are exactly zero only for collinear points.
const LEGS_APART: f64 = 1e-9;

/// The grid over the segments' end points.
struct Grid {
    x0: f64,
    y0: f64,
    w: f64,
    side: usize,
    /// Margin by which a segment's cells are widened: far above the rounding of the walk.
    margin: f64,
}

impl Grid {
    fn new(segs: &[Seg]) -> Option<Grid> {
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for s in segs {
            for p in [s.a, s.b] {
                (x0, y0, x1, y1) = (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y));
            }
        }
        let extent = (x1 - x0).max(y1 - y0);
        let side = ((segs.len() as f64).sqrt().ceil() as usize).clamp(1, MAX_SIDE);
        let w = extent / side as f64;
        let scale = x0.abs().max(x1.abs()).max(y0.abs()).max(y1.abs());
        let margin = 1e-6 * w + 1e-12 * scale;
        (extent.is_finite() && w > 0.0 && w.is_finite() && margin.is_finite()).then_some(Grid {
            x0,
            y0,
            w,
            side,
            margin,
        })
    }

    /// The column (or row, from `y0`) of coordinate `v`, clamped to the grid.
    fn cell(&self, v: f64, origin: f64) -> usize {
        (((v - origin) / self.w).floor().max(0.0) as usize).min(self.side - 1)
    }

    /// Calls `f` with every cell segment `s` passes through, and some next to them.
    fn each_cell(&self, s: &Seg, mut f: impl FnMut(usize)) {
        let (a, b) = (s.a, s.b);
        let (ymin, ymax) = (a.y.min(b.y), a.y.max(b.y));
        let m = self.margin;
        let (c0, c1) = (
            self.cell(s.xmin - m, self.x0),
            self.cell(s.xmax + m, self.x0),
        );
        for cx in c0..=c1 {
            // The segment's y-range over the column's x-range (widened), both clipped to it.
            let left = (self.x0 + cx as f64 * self.w - m).max(s.xmin);
            let right = (self.x0 + (cx + 1) as f64 * self.w + m).min(s.xmax);
            let (lo, hi) = if b.x != a.x && left <= right {
                let at = |x: f64| a.y + (x - a.x) * (b.y - a.y) / (b.x - a.x);
                let (p, q) = (at(left), at(right));
                (p.min(q).max(ymin), p.max(q).min(ymax))
            } else {
                (ymin, ymax)
            };
            let (r0, r1) = (self.cell(lo - m, self.y0), self.cell(hi + m, self.y0));
            for cy in r0..=r1 {
                f(cy * self.side + cx);
            }
        }
    }
}

/// The crossing pairs of `segs` (sorted by least x, stably) as the sweep finds them, each pair
/// once: in the sweep's order when `ordered`, else as found (for a caller that stops at the
/// first). `None` when the grid does not apply (all points at one place, coordinates beyond
/// the floating-point range, or too many cell entries), for the sweep to do it.
pub(super) fn crossing_pairs<B>(
    depot: Point,
    segs: &[Seg],
    ordered: bool,
    f: &mut impl FnMut((usize, usize), (usize, usize)) -> ControlFlow<B>,
) -> Option<ControlFlow<B>> {
    let grid = Grid::new(segs)?;
    let cells = grid.side * grid.side;
    // The segments of each cell in rank order, as one flat array (counted, then filled).
    let mut start = vec![0u32; cells + 1];
    let limit = (MAX_ENTRIES_PER_SEGMENT * segs.len()).max(1 << 20);
    let mut entries = 0usize;
    for s in segs {
        grid.each_cell(s, |c| {
            start[c + 1] += 1;
            entries += 1;
        });
        if entries > limit {
            return None;
        }
    }
    for c in 0..cells {
        start[c + 1] += start[c];
    }
    // Each cell's segments grouped by route (filled route by route by a stable sort, in rank order within a
    // route), so that a segment meets only those of other routes: a route that zig-zags
    // through a cell would otherwise be compared with itself there.
    let mut by_route: Vec<u32> = (0..segs.len() as u32).collect();
    by_route.sort_by_key(|&r| segs[r as usize].route);
    let mut fill: Vec<u32> = start[..cells].to_vec();
    let mut items = vec![0u32; entries];
    for &rank in &by_route {
        grid.each_cell(&segs[rank as usize], |c| {
            items[fill[c] as usize] = rank;
            fill[c] += 1;
        });
    }
    // Legs (segments with an end at the depot) all share the depot, so two of them cross only
    // where they are collinear and overlap. Thousands of routes put thousands of legs in the
    // cells by the depot, and there the tests of their pairs took most of a count. So the
    // cells pair legs only with other segments, and legs are paired with legs of nearly the
    // same direction, found by sorting them by direction (`cargo bench --bench construct --
    // count_crossings`: the nested plan of 60,000 random sites, 6412 routes, 0.49 s a count
    // against 3.25 s; Ghent1's, 509 routes, 13.3 ms against 24.7 ms).
    let leg: Vec<Option<f64>> = segs
        .iter()
        .map(|s| {
            let far = if s.a == depot {
                s.b
            } else if s.b == depot {
                s.a
            } else {
                return None;
            };
            Some((far.y - depot.y).atan2(far.x - depot.x))
        })
        .collect();
    let ends = |later: usize, earlier: usize| {
        let (s, t) = (&segs[later], &segs[earlier]);
        ((s.route, s.index), (t.route, t.index))
    };
    let mut found: Vec<u64> = Vec::new();
    // Tests the pair of ranks `e` and `o` (of different routes): a crossing is kept in
    // `found` (`ordered`) or handed to `f` at once.
    let mut test = |e: u32, o: u32, found: &mut Vec<u64>| {
        let (j, i) = (e.max(o), e.min(o));
        let (s, t) = (&segs[j as usize], &segs[i as usize]);
        // The sweep's tests, in its order of arguments (the later segment first).
        if t.xmax < s.xmin
            || t.a.y.max(t.b.y) < s.a.y.min(s.b.y)
            || t.a.y.min(t.b.y) > s.a.y.max(s.b.y)
            || !segments_cross(s.a, s.b, t.a, t.b, depot)
        {
            return ControlFlow::Continue(());
        }
        if ordered {
            found.push(((j as u64) << 32) | i as u64);
            ControlFlow::Continue(())
        } else {
            let (x, y) = ends(j as usize, i as usize);
            f(x, y)
        }
    };
    let (mut others, mut legs) = (Vec::new(), Vec::new());
    for c in 0..cells {
        let list = &items[start[c] as usize..start[c + 1] as usize];
        others.clear();
        legs.clear();
        for &e in list {
            if leg[e as usize].is_some() {
                legs.push(e);
            } else {
                others.push(e);
            }
        }
        // `others[..group]`: the segments of the routes before the current one.
        let mut group = 0;
        for (k, &e) in others.iter().enumerate() {
            if k > 0 && segs[others[k - 1] as usize].route != segs[e as usize].route {
                group = k;
            }
            for &o in &others[..group] {
                if let ControlFlow::Break(b) = test(e, o, &mut found) {
                    return Some(ControlFlow::Break(b));
                }
            }
        }
        for &e in &legs {
            for &o in &others {
                if segs[e as usize].route != segs[o as usize].route
                    && let ControlFlow::Break(b) = test(e, o, &mut found)
                {
                    return Some(ControlFlow::Break(b));
                }
            }
        }
    }
    // Legs by direction: a pair that shares a point but the depot is collinear, so its two
    // directions are equal up to the rounding of `atan2` (far below `LEGS_APART`), also across
    // the turn's end at -pi and pi. The directions are finite: the grid applies only where
    // every coordinate difference is.
    let mut by_angle: Vec<(f64, u32)> = (0..segs.len())
        .filter_map(|r| leg[r].map(|a| (a, r as u32)))
        .collect();
    by_angle.sort_unstable_by(|p, q| p.0.total_cmp(&q.0));
    let m = by_angle.len();
    for a in 0..m {
        let (angle, e) = by_angle[a];
        for step in 1..m {
            let (other, o) = by_angle[(a + step) % m];
            let gap = if a + step >= m {
                other + std::f64::consts::TAU - angle
            } else {
                other - angle
            };
            if gap > LEGS_APART {
                break;
            }
            if segs[e as usize].route != segs[o as usize].route
                && let ControlFlow::Break(b) = test(e, o, &mut found)
            {
                return Some(ControlFlow::Break(b));
            }
        }
    }
    // A pair that shares several cells was found in each.
    found.sort_unstable();
    found.dedup();
    for key in found {
        let (x, y) = ends((key >> 32) as usize, (key & 0xffff_ffff) as usize);
        if let ControlFlow::Break(b) = f(x, y) {
            return Some(ControlFlow::Break(b));
        }
    }
    Some(ControlFlow::Continue(()))
}
