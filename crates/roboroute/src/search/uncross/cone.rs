//! Cones around the depot: a filter for the crossing guard that axis-aligned boxes cannot be on
//! fans of routes.
//!
//! Crossing-free plans are fans of thin sectors around the depot, and the boxes of thin sectors
//! that point along a diagonal cover much of the plane, so that a move's window meets the boxes
//! of routes far away in angle. A route's cone is the smallest set of directions from the depot
//! (a range of polar angles) that holds its sites. When it spans less than half a turn, the
//! route's segments (between its sites, or from a site to the depot) lie inside it, and two
//! routes in disjoint cones meet at the depot only, which is no crossing (`segments_cross`). So
//! a window whose cone misses a route's cone crosses nothing of that route. Cones of half a turn
//! or more, and sites at the depot's position, are not filtered. `ConeIndex` keeps routes in
//! buckets of polar angle, so that the routes a cone may meet are found without visiting all.

use std::f64::consts::{PI, TAU};

/// Slack added to both sides of a cone, so that rounding in the polar angles of sites on one ray
/// never hides a touching segment.
const SLACK: f64 = 1e-9;

/// The smallest cone holding a set of polar angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Cone {
    /// The cone of no site: it meets nothing.
    Empty,
    /// A cone that cannot filter (half a turn or more, or a site at the depot's position).
    All,
    /// From `start`, counter-clockwise over `span` radians (less than half a turn).
    Range { start: f64, span: f64 },
}

impl Cone {
    /// The cone of `angles` (each in `[0, 2 pi)`, or NaN for a site at the depot's position);
    /// `scratch` is reused to sort them.
    pub(super) fn of(angles: impl Iterator<Item = f64>, scratch: &mut Vec<f64>) -> Cone {
        scratch.clear();
        scratch.extend(angles);
        if scratch.is_empty() {
            return Cone::Empty;
        }
        if scratch.iter().any(|a| a.is_nan()) {
            return Cone::All;
        }
        // Most sets (a route or a move's window in a fan of thin sectors) lie within a half turn
        // of their first angle: their cone is from the least to the greatest offset from it,
        // found without sorting (the sort took about 3% of the crossing-free search on Ghent1).
        let a0 = scratch[0];
        let (mut lo, mut hi, mut start) = (0.0f64, 0.0f64, a0);
        for &a in scratch.iter() {
            let d = a - a0;
            let d = if d > PI {
                d - TAU
            } else if d <= -PI {
                d + TAU
            } else {
                d
            };
            if d < lo {
                (lo, start) = (d, a);
            }
            hi = hi.max(d);
        }
        if hi - lo + 2.0 * SLACK < PI {
            return Cone::Range {
                start: start - SLACK,
                span: hi - lo + 2.0 * SLACK,
            };
        }
        Self::of_sorted(scratch)
    }

    /// `of` by sorting the angles (`scratch`, not empty, no NaN): the turn less the largest gap
    /// between neighbouring angles, whatever their spread.
    fn of_sorted(scratch: &mut [f64]) -> Cone {
        scratch.sort_unstable_by(f64::total_cmp);
        // The cone is the turn less its largest gap between neighbouring angles.
        let n = scratch.len();
        let (mut gap, mut after) = (scratch[0] + TAU - scratch[n - 1], 0);
        for i in 1..n {
            let g = scratch[i] - scratch[i - 1];
            if g > gap {
                (gap, after) = (g, i);
            }
        }
        let span = TAU - gap;
        if span + 2.0 * SLACK >= PI {
            return Cone::All;
        }
        Cone::Range {
            start: scratch[after] - SLACK,
            span: span + 2.0 * SLACK,
        }
    }

    /// Whether the two cones may share a direction (always, when either cannot filter).
    pub(crate) fn meets(&self, other: &Cone) -> bool {
        match (*self, *other) {
            (Cone::Empty, _) | (_, Cone::Empty) => false,
            (Cone::All, _) | (_, Cone::All) => true,
            (Cone::Range { start: s, span: a }, Cone::Range { start: t, span: b }) => {
                // The start of either lies within the other. Starts lie in [-SLACK, 2 pi), so
                // one turn added or taken brings a difference into [-SLACK, 2 pi): a difference
                // just below zero counts as meeting, which costs a count and never hides one
                // (`rem_euclid`'s division took a twentieth of the crossing-free search on
                // Ghent1).
                let within = |x: f64, start: f64, span: f64| {
                    let d = x - start;
                    let d = if d < 0.0 { d + TAU } else { d };
                    (if d >= TAU { d - TAU } else { d }) <= span
                };
                within(t, s, a) || within(s, t, b)
            }
        }
    }
}

impl super::Geo {
    /// The cone of the sites of route `r`.
    pub(super) fn cone(&self, r: &[u32], scratch: &mut Vec<f64>) -> Cone {
        self.cone_of(r.iter().copied(), scratch)
    }

    /// The cone of `sites` (the depot, 0, left out).
    pub(crate) fn cone_of(&self, sites: impl Iterator<Item = u32>, scratch: &mut Vec<f64>) -> Cone {
        Cone::of(
            sites.filter(|&s| s != 0).map(|s| self.angle[s as usize]),
            scratch,
        )
    }

    /// The cone of the sites at the ends of segments `lo..hi` of route `r` (see `Geo::seg`).
    pub(super) fn window_cone(
        &self,
        r: &[u32],
        (lo, hi): (usize, usize),
        scratch: &mut Vec<f64>,
    ) -> Cone {
        let (from, to) = (lo.saturating_sub(1), hi.min(r.len()));
        self.cone(&r[from.min(to)..to], scratch)
    }
}

/// Routes indexed by the directions their cones cover, in equal buckets of polar angle, so that
/// the routes whose cones may meet a given cone are found without visiting every route: on
/// Ghent1 (600 routes in thin sectors) a move's window meets the cones of a few.
#[derive(Clone, Debug, Default)]
pub(crate) struct ConeIndex {
    /// The routes whose cones cover some direction of each bucket.
    buckets: Vec<Vec<u32>>,
    /// The routes whose cones cannot filter (`Cone::All`).
    wide: Vec<u32>,
    /// The cone each route is indexed under.
    placed: Vec<Cone>,
}

impl ConeIndex {
    /// An index of `routes` routes, all empty, in `buckets` buckets (at least one).
    pub(crate) fn new(routes: usize, buckets: usize) -> Self {
        ConeIndex {
            buckets: vec![Vec::new(); buckets.max(1)],
            wide: Vec::new(),
            placed: vec![Cone::Empty; routes],
        }
    }

    /// The buckets of a cone of less than half a turn: `(first, count)`, wrapping around. The
    /// cone is widened by `SLACK` on both sides, so that rounding never leaves out a bucket where
    /// `Cone::meets` finds two cones touching.
    fn span(&self, start: f64, span: f64) -> (usize, usize) {
        let b = self.buckets.len();
        let w = TAU / b as f64;
        let s = (start - SLACK).rem_euclid(TAU);
        let first = ((s / w) as usize).min(b - 1);
        let last = ((s + span + 2.0 * SLACK) / w) as usize;
        (first, (last + 1).saturating_sub(first).clamp(1, b))
    }

    /// The cone route `k` is indexed under.
    #[inline]
    pub(crate) fn cone(&self, k: usize) -> &Cone {
        &self.placed[k]
    }

    /// Indexes route `k` under `cone` instead of its previous cone.
    pub(crate) fn set(&mut self, k: usize, cone: Cone) {
        let old = std::mem::replace(&mut self.placed[k], cone);
        if old == cone {
            return;
        }
        let k = k as u32;
        let drop = |list: &mut Vec<u32>| {
            if let Some(p) = list.iter().position(|&e| e == k) {
                list.swap_remove(p);
            }
        };
        match old {
            Cone::Empty => {}
            Cone::All => drop(&mut self.wide),
            Cone::Range { start, span } => {
                let (first, count) = self.span(start, span);
                let b = self.buckets.len();
                for i in 0..count {
                    drop(&mut self.buckets[(first + i) % b]);
                }
            }
        }
        match cone {
            Cone::Empty => {}
            Cone::All => self.wide.push(k),
            Cone::Range { start, span } => {
                let (first, count) = self.span(start, span);
                let b = self.buckets.len();
                for i in 0..count {
                    self.buckets[(first + i) % b].push(k);
                }
            }
        }
    }

    /// The routes whose cones may meet `cone`, in increasing order, into `out`; `false` when
    /// `cone` cannot filter (every route may meet it) and `out` is left empty.
    pub(crate) fn candidates(&self, cone: &Cone, out: &mut Vec<u32>) -> bool {
        out.clear();
        match *cone {
            Cone::Empty => {}
            Cone::All => return false,
            Cone::Range { start, span } => {
                out.extend_from_slice(&self.wide);
                let (first, count) = self.span(start, span);
                let b = self.buckets.len();
                for i in 0..count {
                    out.extend_from_slice(&self.buckets[(first + i) % b]);
                }
                out.sort_unstable();
                out.dedup();
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testdata::draws;

    fn cone(angles: &[f64]) -> Cone {
        Cone::of(angles.iter().copied(), &mut Vec::new())
    }

    #[test]
    fn cones_meet_when_they_share_a_direction() {
        let east = cone(&[0.1, TAU - 0.1]);
        let north = cone(&[PI / 2.0 - 0.2, PI / 2.0 + 0.2]);
        let north_east = cone(&[0.05, 1.5]);
        assert!(!east.meets(&north) && !north.meets(&east));
        assert!(east.meets(&north_east) && north_east.meets(&east));
        assert!(north.meets(&north_east));
        // Cones that only touch on one ray meet.
        assert!(cone(&[1.0, 1.2]).meets(&cone(&[1.2, 1.4])));
        // Half a turn or more, or a site on the depot, meets everything; no site meets nothing.
        let wide = cone(&[0.0, 2.0, 4.0]);
        assert!(wide.meets(&north) && north.meets(&wide));
        assert!(cone(&[f64::NAN, 0.1]).meets(&north));
        assert!(!cone(&[]).meets(&north) && !wide.meets(&cone(&[])));
    }

    #[test]
    fn the_cone_without_sorting_is_the_cone_by_sorting() {
        let mut next = draws(11);
        let mut fast = 0;
        for round in 0..2000 {
            // Spreads from a hair to a whole turn, some across angle 0.
            let k = 1 + round % 7;
            let a = next() * TAU;
            let spread = [1e-6, 0.3, 1.5, 3.0, 3.2, 6.0][round % 6];
            let angles: Vec<f64> = (0..k)
                .map(|_| (a + next() * spread).rem_euclid(TAU))
                .collect();
            let got = cone(&angles);
            let want = Cone::of_sorted(&mut angles.clone());
            match (got, want) {
                (Cone::Range { start: s, span: a }, Cone::Range { start: t, span: b }) => {
                    let ds = (s - t).rem_euclid(TAU);
                    assert!(
                        ds.min(TAU - ds) < 1e-12 && (a - b).abs() < 1e-12,
                        "{angles:?}"
                    );
                    fast += 1;
                }
                _ => assert_eq!(got, want, "{angles:?}"),
            }
        }
        assert!(fast > 1000, "{fast} ranges");
    }

    #[test]
    fn the_index_finds_every_route_whose_cone_meets_a_query() {
        // Pseudo-random cones (some wide, some empty, some across angle 0), moved around.
        let mut next = draws(7);
        let random_cone = |next: &mut dyn FnMut() -> f64| {
            let k = (next() * 5.0) as usize;
            let a = next() * TAU;
            let angles: Vec<f64> = (0..k).map(|_| (a + next() * 2.5).rem_euclid(TAU)).collect();
            cone(&angles)
        };
        for buckets in [1, 3, 64] {
            let mut index = ConeIndex::new(40, buckets);
            let mut cones = vec![Cone::Empty; 40];
            let (mut out, mut visited, mut indexed) = (Vec::new(), 0, 0);
            for round in 0..400 {
                let k = round % 40;
                cones[k] = random_cone(&mut next);
                index.set(k, cones[k]);
                let q = random_cone(&mut next);
                let meeting: Vec<u32> = (0..40u32)
                    .filter(|&j| q.meets(&cones[j as usize]))
                    .collect();
                if index.candidates(&q, &mut out) {
                    // Every meeting route is a candidate; candidates are distinct and sorted.
                    assert!(meeting.iter().all(|j| out.contains(j)), "{q:?}: {out:?}");
                    assert!(out.windows(2).all(|w| w[0] < w[1]));
                    visited += out.len();
                    indexed += cones.iter().filter(|c| **c != Cone::Empty).count();
                } else {
                    assert_eq!(q, Cone::All);
                }
            }
            // With 64 buckets, queries visit fewer of the indexed routes.
            if buckets == 64 {
                assert!(visited * 2 < indexed, "{visited} visited of {indexed}");
            }
        }
    }
}
