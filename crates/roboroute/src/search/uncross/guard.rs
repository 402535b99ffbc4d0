//! The local search's crossing guard (`Crossings::Avoid`): a move may not add crossings between
//! the routes it touches and the rest, so a local search started from a crossing-free plan stays
//! crossing free while it lowers the cost.
//!
//! A move rewrites one window of each route it touches (the sites between the common prefix and
//! the common suffix of the old and new route). Against every other route only the segments of
//! these windows change, so the guard counts the crossings of the old and new windows with the
//! other routes (linear in the number of sites, not in the number of segment pairs), and those
//! of the two touched routes with each other in full.
//!
//! When the touched routes cross no route (known per route, recomputed only after changes the
//! guard did not allow itself) and no crossing credit is paid, a move cannot remove crossings, so
//! it is allowed exactly when its new windows cross nothing: the guard stops at the first
//! crossing found. This fast path made the crossing-free ruin and recreate about five times
//! faster on X-n401-k29.

use super::super::ls::Ls;
use super::{Bbox, Geo, overlap};
use crate::geometry::segments_cross;

/// The guard's positions and a copy of every route (sites and bounding box), refreshed when
/// the route's modification stamp changes.
pub(crate) struct Guard {
    geo: Geo,
    seqs: Vec<Vec<u32>>,
    boxes: Vec<Bbox>,
    stamps: Vec<u64>,
    /// Crossings of each route with the others, and a move's change of them (while
    /// `Ls::crossing_value` is positive).
    xc: Vec<i64>,
    dk: Vec<i64>,
    /// Whether each route crosses no other route (`None`: not known since the last change the
    /// guard did not allow itself).
    clean: Vec<Option<bool>>,
    /// The routes of the move last allowed and the stamp they get when it is applied.
    expect: (usize, usize, u64),
}

impl Guard {
    pub(crate) fn new(geo: Geo) -> Self {
        Guard {
            geo,
            seqs: Vec::new(),
            boxes: Vec::new(),
            stamps: Vec::new(),
            xc: Vec::new(),
            dk: Vec::new(),
            clean: Vec::new(),
            expect: (0, 0, u64::MAX),
        }
    }
}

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
        (olo, ohi): (usize, usize),
    ) -> usize {
        if olo >= ohi {
            return 0;
        }
        let ob = self.window_bbox(other, olo, ohi);
        self.range_count(r, w, other, (olo, ohi), &ob, usize::MAX)
    }

    /// `range_cross` with the bounding box `ob` of the other range, counting up to `limit`.
    fn range_count(
        &self,
        r: &[u32],
        (lo, hi): (usize, usize),
        other: &[u32],
        (olo, ohi): (usize, usize),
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
            let sb = [p.x.min(q.x), p.y.min(q.y), p.x.max(q.x), p.y.max(q.y)];
            if !overlap(&sb, &ob) {
                continue;
            }
            for j in olo..ohi {
                let (u, v) = self.seg(other, j);
                if u == v
                    || u.x.max(v.x) < sb[0]
                    || u.x.min(v.x) > sb[2]
                    || u.y.max(v.y) < sb[1]
                    || u.y.min(v.y) > sb[3]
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

    /// A move that changes routes `a` and `b` (`ca`, `cb`: before and after; `cb` may be an
    /// empty change): the change of crossings between the two, and what `against` needs.
    pub(super) fn prepare<'r>(
        &self,
        ca: (&'r [u32], &'r [u32]),
        cb: (&'r [u32], &'r [u32]),
    ) -> (i64, [Option<Windowed<'r>>; 2]) {
        let wa = window(ca.0, ca.1);
        let wb = window(cb.0, cb.1);
        let d = self.pair_delta((ca.0, ca.1, wa), (cb.0, cb.1, wb));
        let mut changes: [Option<Windowed>; 2] = [None, None];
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
        self.against_boxed(changes, other, &self.bbox(other))
    }

    /// `against`, with the bounding box `bx` of `other`.
    fn against_boxed(&self, changes: &[Option<Windowed>; 2], other: &[u32], bx: &Bbox) -> i64 {
        if other.is_empty() {
            return 0;
        }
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

impl Geo {
    /// Whether the new windows of a prepared move cross route `other` (bounding box `bx`).
    fn new_windows_cross(&self, changes: &[Option<Windowed>; 2], other: &[u32], bx: &Bbox) -> bool {
        let all = (0, other.len() + 1);
        !other.is_empty()
            && changes.iter().flatten().any(|&(_, new, _, rn, _, bn)| {
                overlap(&bn, bx) && self.range_count(new, rn, other, all, bx, 1) > 0
            })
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

impl Guard {
    /// Brings the copies of the routes up to date.
    fn refresh(&mut self, ls: &Ls) {
        let m = ls.routes.len();
        if self.seqs.len() != m {
            self.seqs = vec![Vec::new(); m];
            self.boxes = vec![[0.0; 4]; m];
            self.stamps = vec![u64::MAX; m];
            self.xc = vec![0; m];
            self.dk = vec![0; m];
            self.clean = vec![None; m];
        }
        let (ea, eb, stamp) = self.expect;
        let mut unexpected = false;
        for k in 0..m {
            if self.stamps[k] != ls.routes[k].modified {
                ls.collect(k, &mut self.seqs[k]);
                self.boxes[k] = self.geo.bbox(&self.seqs[k]);
                self.stamps[k] = ls.routes[k].modified;
                unexpected |= !((k == ea || k == eb) && self.stamps[k] == stamp);
            }
        }
        if unexpected {
            self.clean.fill(None);
        }
        self.expect.2 = u64::MAX;
    }

    /// Whether route `k` crosses no other route (computed when not known).
    fn is_clean(&mut self, k: usize) -> bool {
        if self.clean[k].is_none() {
            self.clean[k] = Some(self.with_others(&self.seqs[k], k, k) == 0);
        }
        self.clean[k] == Some(true)
    }

    /// Crossings of `r` (in place of routes `a` and `b`) with the routes other than `a`, `b`.
    fn with_others(&self, r: &[u32], a: usize, b: usize) -> i64 {
        let bx = self.geo.bbox(r);
        let mut n = 0;
        for k in 0..self.seqs.len() {
            if k != a && k != b && overlap(&bx, &self.boxes[k]) {
                n += self.geo.pair(r, &self.seqs[k]) as i64;
            }
        }
        n
    }
}

impl Ls<'_> {
    /// Sets what removing a crossing is worth to the guarded local search, and the routes'
    /// credits (see `Ls::worse`).
    pub(crate) fn set_crossing_value(&mut self, value: f64) {
        self.crossing_value = value;
        let Some(mut g) = self.guard.take() else {
            return;
        };
        g.refresh(self);
        for k in 0..self.routes.len() {
            g.xc[k] = g.with_others(&g.seqs[k], k, k);
            self.routes[k].credit = value * g.xc[k] as f64;
        }
        self.guard = Some(g);
    }

    /// Whether rewriting route `a` as `ba` (and `b` as `bb`), at cost change `delta`, adds no
    /// crossing and gains, counting what the crossings it removes are worth.
    pub(crate) fn guard_allows(&mut self, a: usize, b: usize, cost: f64) -> bool {
        let Some(mut g) = self.guard.take() else {
            return true;
        };
        let m = self.routes.len();
        g.refresh(self);
        let value = self.crossing_value;
        // Fast path, without credit and with routes `a` and `b` crossing nothing: the move
        // removes no crossing, so it is allowed exactly when its new windows cross nothing,
        // and the first crossing found settles it.
        let fast = value == 0.0 && g.is_clean(a) && (b == a || g.is_clean(b));
        let empty: [u32; 0] = [];
        let (oa, ob): (&[u32], &[u32]) = (&g.seqs[a], if b != a { &g.seqs[b] } else { &empty });
        let nb: &[u32] = if b != a { &self.bb } else { &empty };
        let na: &[u32] = &self.ba;
        let (pair, changes) = g.geo.prepare((oa, na), (ob, nb));
        let changed = changes.iter().any(|c| c.is_some());
        let mut delta = pair;
        if fast {
            if pair == 0 && changed {
                let crossed = (0..m).any(|k| {
                    k != a && k != b && g.geo.new_windows_cross(&changes, &g.seqs[k], &g.boxes[k])
                });
                delta = crossed as i64;
            }
        } else if changed {
            for k in 0..m {
                if k != a && k != b {
                    g.dk[k] = g.geo.against_boxed(&changes, &g.seqs[k], &g.boxes[k]);
                    delta += g.dk[k];
                }
            }
        }
        if cfg!(debug_assertions) {
            // The full recount: every pair of routes before and after the move.
            let old_routes = self.export();
            let mut new_routes = old_routes.clone();
            new_routes[a] = na.to_vec();
            if b != a {
                new_routes[b] = nb.to_vec();
            }
            let total = |rs: &[Vec<u32>]| {
                let mut n = 0i64;
                for i in 0..rs.len() {
                    for j in i + 1..rs.len() {
                        n += g.geo.pair(&rs[i], &rs[j]) as i64;
                    }
                }
                n
            };
            let full = total(&new_routes) - total(&old_routes);
            if fast {
                debug_assert_eq!(delta > 0, full > 0, "guard's fast path");
            } else {
                debug_assert_eq!(delta, full, "guard's window count");
            }
            debug_assert_eq!(old_routes, g.seqs, "guard's copy of the routes");
        }
        let allowed = delta <= 0 && cost + value * delta as f64 <= -self.eps;
        if allowed {
            // Applying the move gives routes `a` and `b` this stamp (see `Ls::commit`).
            g.expect = (a, b, self.moves + 1);
            if !fast {
                g.clean.fill(None);
            }
        }
        if allowed && value > 0.0 {
            for k in 0..m {
                if k != a && k != b && changed {
                    g.xc[k] += g.dk[k];
                    self.routes[k].credit = value * g.xc[k] as f64;
                }
            }
            let ab = if b != a { g.geo.pair(na, nb) as i64 } else { 0 };
            g.xc[a] = g.with_others(na, a, b) + ab;
            self.routes[a].credit = value * g.xc[a] as f64;
            if b != a {
                g.xc[b] = g.with_others(nb, a, b) + ab;
                self.routes[b].credit = value * g.xc[b] as f64;
            }
        }
        self.guard = Some(g);
        allowed
    }
}
