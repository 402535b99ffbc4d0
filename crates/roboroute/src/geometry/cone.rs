//! Cones around the depot. A route's cone is the smallest set of directions from the depot (a
//! range of polar angles) that holds its points. When it spans less than half a turn, the
//! route's segments (between its points, or from a point to the depot) lie inside it, and two
//! routes in disjoint cones meet at the depot only, which is no crossing (`segments_cross`).
//! Cones of half a turn or more, and points at the depot's position (a NaN angle), cannot tell
//! anything. The crossing guard of the search filters moves by them (`search::uncross`), and
//! `fan` tells whole plans crossing free by them.

use std::f64::consts::{PI, TAU};

/// Slack added to both sides of a cone, so that rounding in the polar angles of sites on one ray
/// never hides a touching segment.
pub(crate) const SLACK: f64 = 1e-9;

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
    pub(crate) fn of(angles: impl Iterator<Item = f64>, scratch: &mut Vec<f64>) -> Cone {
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
}
