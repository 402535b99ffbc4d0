//! The tour improvement of the nested routes (`nested`): 2-opt and Or-opt moves within each
//! route of a wedge, first improvement, taking only moves whose new segments cross no other
//! route of the wedge. `improve_tour` improves a tour alone; here the other routes fence it in.

use crate::geometry::segments_cross;
use crate::model::{Instance, Point};

/// Most passes of 2-opt and Or-opt over one tour.
const IMPROVE_ROUNDS: usize = 100;

/// Least gain of a move.
const EPS: f64 = 1e-9;

/// Improves each tour of `routes` by 2-opt (symmetric distances only) and Or-opt (chains of
/// 1-3 sites, direction kept), first improvement, taking only moves whose new segments cross
/// no other route of `routes`. Written here rather than with `improve_tour`, which knows
/// nothing of other routes: a peeled route's polar order zig-zags, and an improved tour
/// taken whole most often crosses the routes nested inside it.
pub(super) fn improve(pos: &[Point], inst: &Instance, routes: &mut [Vec<usize>]) {
    let symmetric = inst.dist.is_symmetric();
    let d = |a: usize, b: usize| inst.d(a, b);
    // The other routes' segments with their bounding boxes: a box test first spares most
    // segment tests (on Flanders2, 110 sites to a route, they were a quarter of the
    // construction).
    let bbox = |p: Point, q: Point| [p.x.min(q.x), p.y.min(q.y), p.x.max(q.x), p.y.max(q.y)];
    let mut others: Vec<(Point, Point, [f64; 4])> = Vec::new();
    for k in 0..routes.len() {
        others.clear();
        for (j, r) in routes.iter().enumerate() {
            if j != k {
                let ext = closed(r);
                others.extend(ext.windows(2).map(|w| {
                    let (p, q) = (pos[w[0]], pos[w[1]]);
                    (p, q, bbox(p, q))
                }));
            }
        }
        let depot = pos[0];
        let clear = |a: usize, b: usize| {
            let (p, q) = (pos[a], pos[b]);
            let s = bbox(p, q);
            others.iter().all(|&(c, e, o)| {
                o[0] > s[2]
                    || o[2] < s[0]
                    || o[1] > s[3]
                    || o[3] < s[1]
                    || !segments_cross(p, q, c, e, depot)
            })
        };
        let mut t = closed(&routes[k]);
        for _ in 0..IMPROVE_ROUNDS {
            let reversed = symmetric && two_opt(&mut t, &d, &clear);
            if !or_opt(&mut t, &d, &clear) && !reversed {
                break;
            }
        }
        routes[k] = t[1..t.len() - 1].to_vec();
    }
}

/// Route `r` closed at the depot: the depot, its sites, the depot.
pub(super) fn closed(r: &[usize]) -> Vec<usize> {
    std::iter::once(0)
        .chain(r.iter().copied())
        .chain([0])
        .collect()
}

/// One pass of 2-opt over `t` (the depot at both ends), first improvement, under `clear` for
/// the two new segments; whether it gained.
fn two_opt(
    t: &mut [usize],
    d: &impl Fn(usize, usize) -> f64,
    clear: &impl Fn(usize, usize) -> bool,
) -> bool {
    let mut gained = false;
    let m = t.len();
    // The tour's edge lengths, renewed after each move (distances may come from coordinates,
    // a square root each).
    let mut edge = edges(t, d);
    for i in 0..m.saturating_sub(3) {
        for j in i + 2..m - 1 {
            let delta = d(t[i], t[j]) + d(t[i + 1], t[j + 1]) - edge[i] - edge[j];
            if delta < -EPS && clear(t[i], t[j]) && clear(t[i + 1], t[j + 1]) {
                t[i + 1..=j].reverse();
                edge = edges(t, d);
                gained = true;
            }
        }
    }
    gained
}

/// The lengths of the edges of tour `t`, from each stop to the next.
fn edges(t: &[usize], d: &impl Fn(usize, usize) -> f64) -> Vec<f64> {
    t.windows(2).map(|w| d(w[0], w[1])).collect()
}

/// One pass of Or-opt over `t` (the depot at both ends): chains of 1-3 sites moved elsewhere,
/// direction kept, first improvement, under `clear` for the three new segments; whether it
/// gained.
fn or_opt(
    t: &mut Vec<usize>,
    d: &impl Fn(usize, usize) -> f64,
    clear: &impl Fn(usize, usize) -> bool,
) -> bool {
    let mut gained = false;
    let mut edge = edges(t, d);
    for len in 1..=3 {
        let mut i = 1;
        while i + len < t.len() {
            let (a, f, l, b) = (t[i - 1], t[i], t[i + len - 1], t[i + len]);
            let cut = edge[i - 1] + edge[i + len - 1] - d(a, b);
            // Whether the chain's shortcut a-b crosses nothing, asked once per chain.
            let mut shortcut: Option<bool> = None;
            // One try per chain position and pass: with rounding at extreme coordinates two
            // moves could each seem to gain and undo each other.
            for p in 0..t.len() - 1 {
                if p + 1 >= i && p < i + len {
                    continue;
                }
                let (x, y) = (t[p], t[p + 1]);
                let delta = d(x, f) + d(l, y) - edge[p] - cut;
                if delta < -EPS
                    && *shortcut.get_or_insert_with(|| clear(a, b))
                    && clear(x, f)
                    && clear(l, y)
                {
                    let chain: Vec<usize> = t.drain(i..i + len).collect();
                    let at = if p < i { p + 1 } else { p + 1 - len };
                    t.splice(at..at, chain);
                    edge = edges(t, d);
                    gained = true;
                    break;
                }
            }
            i += 1;
        }
    }
    gained
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The depot and three sites at the corners of a square, toured along both diagonals.
    const SQUARE: [(f64, f64); 4] = [(0.0, 0.0), (0.0, 10.0), (10.0, 0.0), (10.0, 10.0)];

    fn d(a: usize, b: usize) -> f64 {
        let (p, q) = (SQUARE[a], SQUARE[b]);
        (p.0 - q.0).hypot(p.1 - q.1)
    }

    #[test]
    fn two_opt_untangles_a_tour_unless_a_new_segment_is_fenced() {
        let mut t = vec![0, 1, 2, 3, 0];
        assert!(two_opt(&mut t, &d, &|_, _| true));
        assert_eq!(t, [0, 1, 3, 2, 0]);
        let mut t = vec![0, 1, 2, 3, 0];
        assert!(!two_opt(&mut t, &d, &|a, b| (a, b) != (1, 3)));
        assert_eq!(t, [0, 1, 2, 3, 0]);
    }

    #[test]
    fn or_opt_moves_a_site_unless_a_new_segment_is_fenced() {
        let mut t = vec![0, 1, 2, 3, 0];
        assert!(or_opt(&mut t, &d, &|_, _| true));
        // Site 1 moved to the end: the square's perimeter, the other way round.
        assert_eq!(t, [0, 2, 3, 1, 0]);
        assert_eq!(t.windows(2).map(|w| d(w[0], w[1])).sum::<f64>(), 40.0);
        let mut t = vec![0, 1, 2, 3, 0];
        assert!(!or_opt(&mut t, &d, &|_, _| false));
        assert_eq!(t, [0, 1, 2, 3, 0]);
    }
}
