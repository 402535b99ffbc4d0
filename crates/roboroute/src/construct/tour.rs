//! Improvement of one robot's tour: 2-opt (segment reversal, on symmetric distances only) and
//! Or-opt (moving a chain of 1-3 consecutive sites elsewhere in the tour, kept in direction),
//! first improvement, until no move gains. Used by the sweep baseline for its per-cluster tours.
//!
//! ```
//! use roboroute::construct::improve_tour;
//! let pts: [(f64, f64); 5] = [(0.0, 0.0), (1.0, 1.0), (1.0, -1.0), (2.0, 1.0), (2.0, -1.0)];
//! let d = |i: usize, j: usize| (pts[i].0 - pts[j].0).hypot(pts[i].1 - pts[j].1);
//! let mut tour = vec![1, 2, 3, 4]; // zig-zag: 0-1-2-3-4-0
//! let gain = improve_tour(&mut tour, d, true);
//! assert!(gain > 0.0);
//! assert_eq!(tour, vec![1, 3, 4, 2]); // around the square: 4 + 2 * sqrt 2
//! ```

const EPS: f64 = 1e-9;

fn length(tour: &[usize], d: &impl Fn(usize, usize) -> f64) -> f64 {
    let mut prev = 0;
    let mut total = 0.0;
    for &s in tour {
        total += d(prev, s);
        prev = s;
    }
    total + if tour.is_empty() { 0.0 } else { d(prev, 0) }
}

/// Improves `tour` (depot excluded, the depot at both ends implied) in place; returns the gain.
/// With `symmetric = false`, 2-opt moves are evaluated on the reversed segment's real cost.
pub fn improve_tour(tour: &mut [usize], d: impl Fn(usize, usize) -> f64, symmetric: bool) -> f64 {
    let before = length(tour, &d);
    let node = |t: &[usize], k: usize| if k == 0 || k > t.len() { 0 } else { t[k - 1] };
    let mut improved = true;
    let mut rounds = 0;
    while improved && rounds < 1000 {
        improved = false;
        rounds += 1;
        let n = tour.len();
        // 2-opt: reverse tour[i..=j] (positions 1-based in the extended tour 0, t.., 0). Moves
        // are applied as found and the pass goes on; passes repeat until none gains.
        for i in 1..=n {
            for j in i + 1..=n {
                let (a, b, c, e) = (
                    node(tour, i - 1),
                    node(tour, i),
                    node(tour, j),
                    node(tour, j + 1),
                );
                let gain = if symmetric {
                    d(a, b) + d(c, e) - d(a, c) - d(b, e)
                } else {
                    let old: f64 = d(a, b)
                        + d(c, e)
                        + (i..j)
                            .map(|k| d(node(tour, k), node(tour, k + 1)))
                            .sum::<f64>();
                    let new: f64 = d(a, c)
                        + d(b, e)
                        + (i..j)
                            .map(|k| d(node(tour, k + 1), node(tour, k)))
                            .sum::<f64>();
                    old - new
                };
                if gain > EPS {
                    tour[i - 1..j].reverse();
                    improved = true;
                }
            }
        }
        // Or-opt: move the chain tour[i..i+len] into the edge (tour[q-1], tour[q]) of the tour
        // (positions in the extended tour 0, t.., 0), keeping its direction; no allocation.
        for len in 1..=3.min(n.saturating_sub(1)) {
            'chain: for i in 0..=n - len {
                let (p, f, l, s) = (
                    node(tour, i),
                    tour[i],
                    tour[i + len - 1],
                    node(tour, i + len + 1),
                );
                let removal = d(p, f) + d(l, s) - d(p, s);
                for q in 0..=n {
                    // Edge q joins extended positions q and q + 1; skip the chain's own edges.
                    if q + 1 > i && q <= i + len {
                        continue;
                    }
                    let (a, b) = (node(tour, q), node(tour, q + 1));
                    let gain = removal - (d(a, f) + d(l, b) - d(a, b));
                    if gain > EPS {
                        if q < i {
                            tour[q..i + len].rotate_right(len);
                        } else {
                            tour[i..q].rotate_left(len);
                        }
                        improved = true;
                        continue 'chain;
                    }
                }
            }
        }
    }
    let after = length(tour, &d);
    debug_assert!(after <= before + EPS * before.max(1.0));
    before - after
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn never_worse_and_a_permutation(pts in prop::collection::vec((0i32..50, 0i32..50), 2..20)) {
            let p: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x as f64, y as f64)).collect();
            let d = |i: usize, j: usize| (p[i].0 - p[j].0).hypot(p[i].1 - p[j].1);
            let mut t: Vec<usize> = (1..p.len()).collect();
            let before = length(&t, &d);
            let gain = improve_tour(&mut t, d, true);
            prop_assert!((before - gain - length(&t, &d)).abs() < 1e-6);
            let mut s = t.clone();
            s.sort();
            prop_assert_eq!(s, (1..p.len()).collect::<Vec<_>>());
        }
    }
}
