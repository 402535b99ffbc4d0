//! Crossings a move changes, counted over the windows it rewrites (the sites between the common
//! prefix and the common suffix of each route before and after): against any other route only
//! the segments of the windows change, so the change costs the windows' length times the other
//! route's, not the routes' lengths squared. Used by the local search's crossing guard, the
//! untangling moves and the crossing-free ruin and recreate.

use super::{Bbox, Geo, overlap};
use crate::geometry::{segment_box, segments_cross};
use crate::model::Point;

/// The changed segments of a route going from `old` to `new`: segments `lo..=hi_old` of `old`
/// became segments `lo..=hi_new` of `new` (segment `i` ends at site `i`, see `Geo::seg`); `None`
/// when nothing changed.
fn window(old: &[u32], new: &[u32]) -> Option<(usize, usize, usize)> {
    if old == new {
        return None;
    }
    let m = old.len().min(new.len());
    let mut p = 0;
    while p < m && old[p] == new[p] {
        p += 1;
    }
    let mut s = 0;
    while s < m - p && old[old.len() - 1 - s] == new[new.len() - 1 - s] {
        s += 1;
    }
    Some((p, old.len() - s, new.len() - s))
}

impl Geo {
    /// Bounding box of segments `lo..hi` of route `r` (`lo < hi`).
    fn window_bbox(&self, r: &[u32], lo: usize, hi: usize) -> Bbox {
        let first = if lo == 0 { 0 } else { r[lo - 1] };
        let p = self.p(first);
        let mut b = [p.x, p.y, p.x, p.y];
        for i in lo..hi {
            let q = self.p(if i == r.len() { 0 } else { r[i] });
            b = [b[0].min(q.x), b[1].min(q.y), b[2].max(q.x), b[3].max(q.y)];
        }
        b
    }

    /// Crossings of segments `lo..hi` of route `r` with segments `olo..ohi` of route `other`
    /// (`Geo::pair` for whole routes).
    pub(super) fn range_cross(
        &self,
        r: &[u32],
        w: (usize, usize),
        other: &[u32],
        ow: (usize, usize),
    ) -> usize {
        self.range_upto(r, w, other, ow, usize::MAX)
    }

    /// `range_cross`, counting up to `limit`.
    fn range_upto(
        &self,
        r: &[u32],
        w: (usize, usize),
        other: &[u32],
        (olo, ohi): (usize, usize),
        limit: usize,
    ) -> usize {
        if olo >= ohi {
            return 0;
        }
        let ob = self.window_bbox(other, olo, ohi);
        self.range_count(r, w, other, (olo, ohi), &ob, limit)
    }

    /// `range_cross` with the bounding box `ob` of the other range, counting up to `limit`.
    pub(super) fn range_count(
        &self,
        r: &[u32],
        (lo, hi): (usize, usize),
        other: &[u32],
        (olo, ohi): (usize, usize),
        ob: &Bbox,
        limit: usize,
    ) -> usize {
        // Segment `j` of `other` runs from the point of node `j - 1` to that of node `j`.
        let points = || {
            let first = if olo == 0 { 0 } else { other[olo - 1] };
            std::iter::once(first)
                .chain((olo..ohi).map(|j| other.get(j).copied().unwrap_or(0)))
                .map(|s| self.p(s))
        };
        self.count_run(r, (lo, hi), points, ob, limit)
    }

    /// `range_count` against a whole route given as its points, depot to depot (the guard's
    /// copies: a contiguous run instead of a lookup of every node's position).
    pub(super) fn points_count(
        &self,
        r: &[u32],
        w: (usize, usize),
        other: &[Point],
        ob: &Bbox,
        limit: usize,
    ) -> usize {
        self.count_run(r, w, || other.iter().copied(), ob, limit)
    }

    /// Crossings of segments `lo..hi` of route `r` with the polyline `points` yields (each
    /// call the same points), whose bounding box is `ob`, counting up to `limit`.
    #[inline]
    fn count_run<I: Iterator<Item = Point>>(
        &self,
        r: &[u32],
        (lo, hi): (usize, usize),
        points: impl Fn() -> I,
        ob: &Bbox,
        limit: usize,
    ) -> usize {
        let ob = *ob;
        let depot = self.pos[0];
        let mut n = 0;
        for i in lo..hi {
            let (p, q) = self.seg(r, i);
            if p == q {
                continue;
            }
            let sb = segment_box(p, q);
            if !overlap(&sb, &ob) {
                continue;
            }
            let mut run = points();
            let Some(mut v) = run.next() else {
                continue;
            };
            // Each end point is read once.
            for next in run {
                let u = v;
                v = next;
                // The boxes first: most segments are far, and the test is cheaper than `==`.
                if u.x.max(v.x) < sb[0]
                    || u.x.min(v.x) > sb[2]
                    || u.y.max(v.y) < sb[1]
                    || u.y.min(v.y) > sb[3]
                    || u == v
                {
                    continue;
                }
                n += segments_cross(p, q, u, v, depot) as usize;
                if n >= limit {
                    return n;
                }
            }
        }
        n
    }

    /// Calls `f(i, j)` for every crossing of segment `i` of route `r` with segment `j` of route
    /// `other` (segments that are a point are left out, as in `geometry::for_each_crossing`).
    pub(super) fn each_crossing(&self, r: &[u32], other: &[u32], mut f: impl FnMut(usize, usize)) {
        let rb = self.bbox(r);
        let depot = self.pos[0];
        for j in 0..=other.len() {
            let (u, v) = self.seg(other, j);
            let ob = segment_box(u, v);
            if u == v || !overlap(&ob, &rb) {
                continue;
            }
            for i in 0..=r.len() {
                let (p, q) = self.seg(r, i);
                let sb = segment_box(p, q);
                if p != q && overlap(&sb, &ob) && segments_cross(p, q, u, v, depot) {
                    f(i, j);
                }
            }
        }
    }

    /// Change of the crossings between routes `a` and `b` when `oa` becomes `na` with window
    /// `wa` and `ob` becomes `nb` with window `wb` (see `window`).
    fn pair_delta(&self, (oa, na, wa): Change, (ob, nb, wb): Change) -> i64 {
        let all = |r: &[u32]| (0, r.len() + 1);
        // A = U + W before, U + W' after: X(A', B') - X(A, B) = X(W', B') - X(W, B)
        // + X(U, W'_b) - X(U, W_b), with U the unchanged segments of A.
        let (wo, wn) = match wa {
            Some(w) => ((w.0, w.1 + 1), (w.0, w.2 + 1)),
            None => ((0, 0), (0, 0)),
        };
        let mut d = self.range_cross(na, wn, nb, all(nb)) as i64
            - self.range_cross(oa, wo, ob, all(ob)) as i64;
        if let Some(w) = wb {
            let (bo, bn) = ((w.0, w.1 + 1), (w.0, w.2 + 1));
            let unchanged = match wa {
                Some(x) => [(0, x.0), (x.1 + 1, oa.len() + 1)],
                None => [(0, oa.len() + 1), (0, 0)],
            };
            for u in unchanged {
                d +=
                    self.range_cross(oa, u, nb, bn) as i64 - self.range_cross(oa, u, ob, bo) as i64;
            }
        }
        d
    }

    /// Crossings between routes `a` and `b` after a move when the two crossed nothing before:
    /// `X(W', B') + X(U, W'_b)` of `pair_delta`, counted up to `limit`.
    fn pair_after(&self, (oa, na, wa): Change, (_, nb, wb): Change, limit: usize) -> i64 {
        let wn = wa.map_or((0, 0), |w| (w.0, w.2 + 1));
        let mut n = self.range_upto(na, wn, nb, (0, nb.len() + 1), limit);
        if let Some(w) = wb {
            let unchanged = match wa {
                Some(x) => [(0, x.0), (x.1 + 1, oa.len() + 1)],
                None => [(0, oa.len() + 1), (0, 0)],
            };
            for u in unchanged {
                if n >= limit {
                    break;
                }
                n += self.range_upto(oa, u, nb, (w.0, w.2 + 1), limit - n);
            }
        }
        n as i64
    }

    /// A move that changes routes `a` and `b` (`ca`, `cb`: before and after; `cb` may be an
    /// empty change): the change of crossings between the two, and what `against` needs.
    pub(super) fn prepare<'r>(
        &self,
        ca: (&'r [u32], &'r [u32]),
        cb: (&'r [u32], &'r [u32]),
    ) -> (i64, [Option<Windowed<'r>>; 2]) {
        self.prepare_upto(ca, cb, None)
    }

    /// `prepare`; with `Some(limit)`, for routes `a` and `b` that cross nothing before the
    /// move, their crossings after it are counted up to `limit` only, and when they reach it
    /// the changes are left out (the move is refused for them: see `Ls::guard_allows`).
    pub(super) fn prepare_upto<'r>(
        &self,
        ca: (&'r [u32], &'r [u32]),
        cb: (&'r [u32], &'r [u32]),
        limit: Option<usize>,
    ) -> (i64, [Option<Windowed<'r>>; 2]) {
        let wa = window(ca.0, ca.1);
        let wb = window(cb.0, cb.1);
        let (a, b) = ((ca.0, ca.1, wa), (cb.0, cb.1, wb));
        let d = match limit {
            Some(limit) => self.pair_after(a, b, limit),
            None => self.pair_delta(a, b),
        };
        let mut changes: [Option<Windowed>; 2] = [None, None];
        if limit.is_some_and(|l| d >= l as i64) {
            return (d, changes);
        }
        for (c, (old, new, w)) in changes.iter_mut().zip([(ca.0, ca.1, wa), (cb.0, cb.1, wb)]) {
            if let Some(w) = w {
                let (ro, rn) = ((w.0, w.1 + 1), (w.0, w.2 + 1));
                let bo = self.window_bbox(old, ro.0, ro.1);
                let bn = self.window_bbox(new, rn.0, rn.1);
                *c = Some((old, new, ro, rn, bo, bn));
            }
        }
        (d, changes)
    }

    /// Change of the crossings of a prepared move with route `other`.
    pub(super) fn against(&self, changes: &[Option<Windowed>; 2], other: &[u32]) -> i64 {
        if other.is_empty() {
            return 0;
        }
        let bx = &self.bbox(other);
        let all = (0, other.len() + 1);
        let mut d = 0;
        for &(old, new, ro, rn, bo, bn) in changes.iter().flatten() {
            if overlap(&bn, bx) {
                d += self.range_count(new, rn, other, all, bx, usize::MAX) as i64;
            }
            if overlap(&bo, bx) {
                d -= self.range_count(old, ro, other, all, bx, usize::MAX) as i64;
            }
        }
        d
    }
}

/// A route before and after a move, with its window.
type Change<'r> = (&'r [u32], &'r [u32], Option<(usize, usize, usize)>);

/// A changed route: before, after, old and new segment ranges, their bounding boxes.
pub(super) type Windowed<'r> = (
    &'r [u32],
    &'r [u32],
    (usize, usize),
    (usize, usize),
    Bbox,
    Bbox,
);
