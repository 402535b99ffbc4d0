//! The local search's crossing guard (`Crossings::Avoid`): a move may not add crossings between
//! the routes it touches and the rest, so a local search started from a crossing-free plan stays
//! crossing free while it lowers the cost.
//!
//! A move rewrites one window of each route it touches (the sites between the common prefix and
//! the common suffix of the old and new route). Against every other route only the segments of
//! these windows change, so the guard counts the crossings of the old and new windows with the
//! other routes (linear in the number of sites, not in the number of segment pairs), and those
//! of the two touched routes with each other (up to the first when neither crosses anything:
//! three in four refused moves are refused for that crossing).
//!
//! The guard keeps, for each route, the routes it crosses and how often. A move's old windows
//! can only cross the routes its routes cross now, so the crossings it removes are counted
//! against those few routes first. That count is the budget of crossings the new windows may
//! add; counting them stops as soon as the budget is exceeded, and from a crossing-free plan the
//! first crossing found settles a move. The counts follow each allowed move from the move's own
//! counts, and are recounted only for routes changed behind the guard's back (against the
//! routes their cones meet, or with one sweep when many changed).
//!
//! Only routes whose box and cone around the depot (`cone`) meet a window's are counted against
//! it, and the index of the routes by their cones (`ConeIndex`) finds those without visiting
//! every route.

use super::super::ls::Ls;
use super::windows::Windowed;
use super::{Bbox, Geo, overlap};
use super::{Cone, ConeIndex};
use crate::geometry::for_each_crossing;
use crate::model::Point;

/// Number of changed routes (and quarter of the routes) from which the guard recounts every
/// pair with a sweep rather than the changed routes against the others: a new plan loaded into
/// the local search has every route changed, and on Ghent1 (10,000 sites, 600 routes whose
/// boxes all hold the depot) the pairs took a tenth of a 30 s run; the few routes a
/// ruin-and-recreate step changes are cheaper to count against the routes their cones meet
/// (with 16, the sweep after every step took a quarter of the run).
pub(super) const SWEEP_FROM: usize = 16;

/// The guard's positions, a copy of every route (sites and bounding box), refreshed when the
/// route's modification stamp changes, and the crossings between the routes.
pub(crate) struct Guard {
    geo: Geo,
    seqs: Vec<Vec<u32>>,
    /// The points of each route, depot to depot (what the counts read).
    pts: Vec<Vec<Point>>,
    boxes: Vec<Bbox>,
    /// The cone of each route's sites (see `cone`), and the routes by their cones; the scratch
    /// of its queries.
    index: ConeIndex,
    near: Vec<u32>,
    /// Scratch of the cones' computation.
    angles: Vec<f64>,
    stamps: Vec<u64>,
    /// For each route, the routes it crosses and how often (symmetric; short lists, empty in a
    /// crossing-free plan, where a matrix would take the square of the number of routes).
    cross: Vec<Vec<(u32, u32)>>,
    /// A checked move's changes `(route, other route, change)` of the crossings of its routes
    /// with the others.
    dk: Vec<(usize, usize, i64)>,
    /// The routes of the move last allowed and the stamp they get when it is applied.
    expect: (usize, usize, u64),
    /// Scratch: the routes whose crossings must be recounted.
    stale: Vec<usize>,
    /// The local search's move count at the last refresh.
    seen: u64,
}

impl Guard {
    pub(crate) fn new(geo: Geo) -> Self {
        Guard {
            geo,
            seqs: Vec::new(),
            pts: Vec::new(),
            boxes: Vec::new(),
            index: ConeIndex::default(),
            near: Vec::new(),
            angles: Vec::new(),
            stamps: Vec::new(),
            cross: Vec::new(),
            dk: Vec::new(),
            expect: (0, 0, u64::MAX),
            stale: Vec::new(),
            seen: u64::MAX,
        }
    }
}

impl Guard {
    /// Brings the copies of the routes and the crossings of the routes that changed up to
    /// date; the routes of the move last allowed keep the counts `apply` gave them.
    fn refresh(&mut self, ls: &Ls) {
        let m = ls.routes.len();
        // Every change of a route follows a new move count (see `Ls::rewrite`'s callers).
        if self.seen == ls.moves && self.expect.2 == u64::MAX && self.seqs.len() == m {
            return;
        }
        self.seen = ls.moves;
        if self.seqs.len() != m {
            self.seqs = vec![Vec::new(); m];
            self.pts = vec![Vec::new(); m];
            self.boxes = vec![[0.0; 4]; m];
            self.index = ConeIndex::new(m, m.clamp(16, 1024));
            self.stamps = vec![u64::MAX; m];
            self.cross = vec![Vec::new(); m];
        }
        let (ea, eb, stamp) = self.expect;
        self.stale.clear();
        for k in 0..m {
            let now = ls.routes[k].modified;
            let expected = stamp != u64::MAX && (k == ea || k == eb);
            if self.stamps[k] != now {
                ls.collect(k, &mut self.seqs[k]);
                self.boxes[k] = self.geo.bbox(&self.seqs[k]);
                let cone = self.geo.cone(&self.seqs[k], &mut self.angles);
                self.index.set(k, cone);
                self.geo.polyline(&self.seqs[k], &mut self.pts[k]);
                self.stamps[k] = now;
                if !(expected && now == stamp) {
                    self.stale.push(k);
                }
            } else if expected {
                // The move allowed last was not applied: its counts are not the routes'.
                self.stale.push(k);
            }
        }
        if self.stale.len() > SWEEP_FROM.max(m / 4) {
            self.recount_all();
        } else {
            let stale = std::mem::take(&mut self.stale);
            for &k in &stale {
                self.recount(k);
            }
            self.stale = stale;
        }
        self.expect.2 = u64::MAX;
    }

    /// Recounts the crossings of every pair of routes, with the sweep of
    /// `geometry::for_each_crossing`.
    fn recount_all(&mut self) {
        for list in &mut self.cross {
            list.clear();
        }
        let cross = &mut self.cross;
        for_each_crossing(self.geo.p(0), &self.pts, |(i, _), (j, _)| {
            for (r, o) in [(i, j), (j, i)] {
                match cross[r].iter_mut().find(|e| e.0 as usize == o) {
                    Some(e) => e.1 += 1,
                    None => cross[r].push((o as u32, 1)),
                }
            }
        });
    }

    /// Recounts the crossings of route `k` with every other route.
    fn recount(&mut self, k: usize) {
        let seq = std::mem::take(&mut self.seqs[k]);
        let all = (0, seq.len() + 1);
        for j in 0..self.seqs.len() {
            if j != k {
                let meet = !seq.is_empty()
                    && overlap(&self.boxes[k], &self.boxes[j])
                    && self.index.cone(k).meets(self.index.cone(j));
                let n = if meet {
                    self.geo
                        .points_count(&seq, all, &self.pts[j], &self.boxes[j], usize::MAX)
                        as i64
                } else {
                    0
                };
                self.set_pair(k, j, n);
            }
        }
        self.seqs[k] = seq;
    }

    /// Crossings of route `k` with all the others.
    fn crossings_of(&self, k: usize) -> i64 {
        self.cross[k].iter().map(|e| e.1 as i64).sum()
    }

    /// Crossings of routes `i` and `j`.
    fn pair_count(&self, i: usize, j: usize) -> i64 {
        self.cross[i]
            .iter()
            .find(|e| e.0 as usize == j)
            .map_or(0, |e| e.1 as i64)
    }

    /// Sets the crossings of routes `i` and `j` to `n`.
    fn set_pair(&mut self, i: usize, j: usize, n: i64) {
        let old = self.pair_count(i, j);
        if old != n {
            debug_assert!(n >= 0, "negative crossing count");
            for (r, o) in [(i, j), (j, i)] {
                let list = &mut self.cross[r];
                match list.iter().position(|e| e.0 as usize == o) {
                    Some(p) if n == 0 => {
                        list.swap_remove(p);
                    }
                    Some(p) => list[p].1 = n as u32,
                    None => list.push((o as u32, n as u32)),
                }
            }
        }
    }

    /// The change of crossings of a prepared move of routes `a` and `b` (`pair`: between the
    /// two), with the changes against the other routes in `dk`; `None` as soon as the move is
    /// known to add crossings.
    fn count_change(
        &self,
        (a, b, pair): (usize, usize, i64),
        changes: &[Option<Windowed>; 2],
        cones: &[(Cone, Cone); 2],
        (dk, near): (&mut Vec<(usize, usize, i64)>, &mut Vec<u32>),
    ) -> Option<i64> {
        dk.clear();
        let mut removed = 0;
        for (r, c, (ao, _)) in [(a, &changes[0], &cones[0]), (b, &changes[1], &cones[1])] {
            let Some((old, _, ro, _, bo, _)) = c else {
                continue;
            };
            for &(k, _) in &self.cross[r] {
                let k = k as usize;
                let (other, bx) = (&self.pts[k], &self.boxes[k]);
                if k != a && k != b && overlap(bo, bx) && ao.meets(self.index.cone(k)) {
                    let n = self.geo.points_count(old, *ro, other, bx, usize::MAX) as i64;
                    if n > 0 {
                        dk.push((r, k, -n));
                        removed += n;
                    }
                }
            }
        }
        // What the new windows may add without the move adding crossings.
        let budget = removed - pair;
        if budget < 0 {
            return None;
        }
        let mut added = 0;
        for (r, c, (_, an)) in [(a, &changes[0], &cones[0]), (b, &changes[1], &cones[1])] {
            let Some((_, new, _, rn, _, bn)) = c else {
                continue;
            };
            // The routes whose cones may meet the window's (all when it cannot filter).
            if !self.index.candidates(an, near) {
                near.clear();
                near.extend(0..self.pts.len() as u32);
            }
            for &k in near.iter() {
                let k = k as usize;
                let (other, bx) = (&self.pts[k], &self.boxes[k]);
                if k != a
                    && k != b
                    && other.len() > 2
                    && overlap(bn, bx)
                    && an.meets(self.index.cone(k))
                {
                    let limit = (budget - added + 1) as usize;
                    let n = self.geo.points_count(new, *rn, other, bx, limit) as i64;
                    if n > 0 {
                        dk.push((r, k, n));
                        added += n;
                        if added > budget {
                            return None;
                        }
                    }
                }
            }
        }
        Some(pair + added - removed)
    }

    /// Updates the crossings for an allowed move of routes `a` and `b` (see `count_change`).
    fn apply(&mut self, a: usize, b: usize, pair: i64) {
        if b != a {
            self.set_pair(a, b, self.pair_count(a, b) + pair);
        }
        for i in 0..self.dk.len() {
            let (r, k, d) = self.dk[i];
            self.set_pair(r, k, self.pair_count(r, k) + d);
        }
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
        self.set_credits(&g);
        self.guard = Some(g);
    }

    /// Sets each route's credit from its crossings (see `Route::credit`).
    fn set_credits(&mut self, g: &Guard) {
        for (k, r) in self.routes.iter_mut().enumerate() {
            r.credit = self.crossing_value * g.crossings_of(k) as f64;
        }
    }

    /// Whether rewriting route `a` as `ba` (and `b` as `bb`), at cost change `delta`, adds no
    /// crossing and gains, counting what the crossings it removes are worth.
    pub(crate) fn guard_allows(&mut self, a: usize, b: usize, cost: f64) -> bool {
        let Some(mut g) = self.guard.take() else {
            return true;
        };
        g.refresh(self);
        let value = self.crossing_value;
        let empty: [u32; 0] = [];
        let nb: &[u32] = if b != a { &self.bb } else { &empty };
        let na: &[u32] = &self.ba;
        let mut dk = std::mem::take(&mut g.dk);
        let mut near = std::mem::take(&mut g.near);
        let (pair, delta) = {
            let ob: &[u32] = if b != a { &g.seqs[b] } else { &empty };
            // When neither route crosses any other, the move removes nothing: its first
            // crossing between the two (the usual reason for refusing a move) settles it.
            let clean = g.cross[a].is_empty() && g.cross[b].is_empty();
            let limit = clean.then_some(1);
            let (pair, changes) = g.geo.prepare_upto((&g.seqs[a], na), (ob, nb), limit);
            if clean && pair > 0 {
                // The move adds a crossing and removes none (`prepare_upto` left out the
                // windows, whose cones would be computed for nothing).
                (pair, None)
            } else {
                let mut angles = std::mem::take(&mut g.angles);
                let mut cones = [(Cone::Empty, Cone::Empty); 2];
                for (cone, c) in cones.iter_mut().zip(&changes) {
                    if let Some((old, new, ro, rn, _, _)) = c {
                        *cone = (
                            g.geo.window_cone(old, *ro, &mut angles),
                            g.geo.window_cone(new, *rn, &mut angles),
                        );
                    }
                }
                g.angles = angles;
                (
                    pair,
                    g.count_change((a, b, pair), &changes, &cones, (&mut dk, &mut near)),
                )
            }
        };
        g.dk = dk;
        g.near = near;
        if cfg!(debug_assertions) {
            g.check(&self.export(), (a, na), (b, nb), delta);
        }
        let allowed = delta.is_some_and(|d| d <= 0 && cost + value * d as f64 <= -self.eps);
        if allowed {
            // Applying the move gives routes `a` and `b` this stamp (see `Ls::commit`).
            g.expect = (a, b, self.moves + 1);
            g.apply(a, b, pair);
            if value > 0.0 {
                self.set_credits(&g);
            }
        }
        self.guard = Some(g);
        allowed
    }
}

impl Ls<'_> {
    /// Crossings between the routes, as the guard counts them (`None` without the guard).
    pub(crate) fn guard_crossings(&mut self) -> Option<usize> {
        let mut g = self.guard.take()?;
        g.refresh(self);
        let n = (0..g.cross.len()).map(|k| g.crossings_of(k)).sum::<i64>() as usize / 2;
        debug_assert_eq!(n, g.geo.total(&g.seqs), "guard's crossings");
        self.guard = Some(g);
        Some(n)
    }
}

#[path = "guard_check.rs"]
mod check;
