//! Cones around the depot (`geometry::Cone`) as a filter for the crossing guard that
//! axis-aligned boxes cannot be on fans of routes.
//!
//! Crossing-free plans are fans of thin sectors around the depot, and the boxes of thin sectors
//! that point along a diagonal cover much of the plane, so that a move's window meets the boxes
//! of routes far away in angle. A window whose cone misses a route's cone crosses nothing of
//! that route. `ConeIndex` keeps routes in buckets of polar angle, so that the routes a cone
//! may meet are found without visiting all.

use crate::geometry::{CONE_SLACK as SLACK, Cone};
use std::f64::consts::TAU;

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

    #[test]
    fn the_index_finds_every_route_whose_cone_meets_a_query() {
        // Pseudo-random cones (some wide, some empty, some across angle 0), moved around.
        let mut next = draws(7);
        let random_cone = |next: &mut dyn FnMut() -> f64| {
            let k = (next() * 5.0) as usize;
            let a = next() * TAU;
            let angles = (0..k).map(|_| (a + next() * 2.5).rem_euclid(TAU));
            Cone::of(angles, &mut Vec::new())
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
