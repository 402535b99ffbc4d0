//! Polar arcs around the depot: a filter for the crossing guard that axis-aligned boxes cannot
//! be on fans of routes.
//!
//! Crossing-free plans are fans of thin sectors around the depot, and the boxes of thin sectors
//! that point along a diagonal cover much of the plane, so that a move's window meets the boxes
//! of routes far away in angle. Seen from the depot, the points of a route lie within the
//! smallest arc holding its sites' polar angles; when that arc is under half a turn, the route's
//! segments (between its sites, or from a site to the depot) lie in the cone of the arc, and two
//! routes in disjoint cones meet at the depot only, which is no crossing (`segments_cross`). So a
//! window whose arc misses a route's arc crosses nothing of that route. Arcs of half a turn or
//! more, and sites at the depot's position, are not filtered.

use std::f64::consts::{PI, TAU};

/// Slack added to both ends of an arc, so that rounding in the polar angles of sites on one ray
/// never hides a touching segment.
const SLACK: f64 = 1e-9;

/// The smallest arc holding a set of polar angles: from `start`, counter-clockwise over `span`
/// radians; `span` is `None` for an arc that cannot filter (half a turn or more, or a site at
/// the depot's position), and the arc of no site is empty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Arc {
    start: f64,
    span: Option<f64>,
    empty: bool,
}

impl Arc {
    /// The arc of no site.
    pub(crate) const EMPTY: Arc = Arc {
        start: 0.0,
        span: Some(0.0),
        empty: true,
    };

    /// The arc of `angles` (each in `[0, 2 pi)`, or NaN for a site at the depot's position);
    /// `scratch` is reused to sort them.
    pub(super) fn of(angles: impl Iterator<Item = f64>, scratch: &mut Vec<f64>) -> Arc {
        scratch.clear();
        scratch.extend(angles);
        if scratch.is_empty() {
            return Arc::EMPTY;
        }
        let full = Arc {
            start: 0.0,
            span: None,
            empty: false,
        };
        if scratch.iter().any(|a| a.is_nan()) {
            return full;
        }
        scratch.sort_unstable_by(f64::total_cmp);
        // The arc is the turn less its largest gap between neighbouring angles.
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
            return full;
        }
        Arc {
            start: scratch[after] - SLACK,
            span: Some(span + 2.0 * SLACK),
            empty: false,
        }
    }

    /// Whether the two arcs may share a direction (always, when either cannot filter).
    pub(crate) fn meets(&self, other: &Arc) -> bool {
        if self.empty || other.empty {
            return false;
        }
        let (Some(a), Some(b)) = (self.span, other.span) else {
            return true;
        };
        // The start of either lies within the other.
        let within = |x: f64, start: f64, span: f64| (x - start).rem_euclid(TAU) <= span;
        within(other.start, self.start, a) || within(self.start, other.start, b)
    }
}

impl super::Geo {
    /// The arc of the sites of route `r`.
    pub(super) fn arc(&self, r: &[u32], scratch: &mut Vec<f64>) -> Arc {
        self.arc_of(r.iter().copied(), scratch)
    }

    /// The arc of `sites` (the depot, 0, left out).
    pub(crate) fn arc_of(&self, sites: impl Iterator<Item = u32>, scratch: &mut Vec<f64>) -> Arc {
        Arc::of(
            sites.filter(|&s| s != 0).map(|s| self.angle[s as usize]),
            scratch,
        )
    }

    /// The arc of the sites at the ends of segments `lo..hi` of route `r` (see `Geo::seg`).
    pub(super) fn window_arc(
        &self,
        r: &[u32],
        (lo, hi): (usize, usize),
        scratch: &mut Vec<f64>,
    ) -> Arc {
        let (from, to) = (lo.saturating_sub(1), hi.min(r.len()));
        self.arc(&r[from.min(to)..to], scratch)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arc(angles: &[f64]) -> Arc {
        Arc::of(angles.iter().copied(), &mut Vec::new())
    }

    #[test]
    fn arcs_meet_when_they_share_a_direction() {
        let east = arc(&[0.1, TAU - 0.1]);
        let north = arc(&[PI / 2.0 - 0.2, PI / 2.0 + 0.2]);
        let north_east = arc(&[0.05, 1.5]);
        assert!(!east.meets(&north) && !north.meets(&east));
        assert!(east.meets(&north_east) && north_east.meets(&east));
        assert!(north.meets(&north_east));
        // Arcs that only touch on one ray meet.
        assert!(arc(&[1.0, 1.2]).meets(&arc(&[1.2, 1.4])));
        // Half a turn or more, or a site on the depot, meets everything; no site meets nothing.
        let wide = arc(&[0.0, 2.0, 4.0]);
        assert!(wide.meets(&north) && north.meets(&wide));
        assert!(arc(&[f64::NAN, 0.1]).meets(&north));
        assert!(!arc(&[]).meets(&north) && !wide.meets(&arc(&[])));
    }
}
