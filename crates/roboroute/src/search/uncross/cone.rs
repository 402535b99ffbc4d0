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
//! or more, and sites at the depot's position, are not filtered.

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
                // The start of either lies within the other.
                let within = |x: f64, start: f64, span: f64| (x - start).rem_euclid(TAU) <= span;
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
