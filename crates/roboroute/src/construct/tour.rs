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
    improve_tour_bounded(tour, d, |_, _| f64::NEG_INFINITY, symmetric)
}

/// `improve_tour` with `lb`, a lower bound on `d` without a square root
/// (`Distances::lower_bound`): a move whose bound cannot gain is skipped unpriced, so the moves
/// are the same as `improve_tour`'s (the sweep's, see `sweep::cheapest`).
pub(crate) fn improve_tour_bounded(
    tour: &mut [usize],
    d: impl Fn(usize, usize) -> f64,
    lb: impl Fn(usize, usize) -> f64,
    symmetric: bool,
) -> f64 {
    let before = length(tour, &d);
    let node = |t: &[usize], k: usize| if k == 0 || k > t.len() { 0 } else { t[k - 1] };
    // `edge[k]`: d(node k, node k + 1) of the extended tour (0, tour.., 0), renewed after each
    // move.
    let mut edge: Vec<f64> = Vec::with_capacity(tour.len() + 1);
    let edges = |t: &[usize], edge: &mut Vec<f64>| {
        edge.clear();
        edge.extend((0..=t.len()).map(|k| d(node(t, k), node(t, k + 1))));
    };
    edges(tour, &mut edge);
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
                    if edge[i - 1] + edge[j] - lb(a, c) - lb(b, e) <= EPS {
                        continue;
                    }
                    edge[i - 1] + edge[j] - d(a, c) - d(b, e)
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
                    edges(tour, &mut edge);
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
                    if removal - (lb(a, f) + lb(l, b) - edge[q]) <= EPS {
                        continue;
                    }
                    let gain = removal - (d(a, f) + d(l, b) - edge[q]);
                    if gain > EPS {
                        if q < i {
                            tour[q..i + len].rotate_right(len);
                        } else {
                            tour[i..q].rotate_left(len);
                        }
                        edges(tour, &mut edge);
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

/// `improve_tour` on a copy of the tour's distances, `d` read once for each ordered pair of
/// its nodes (the depot and `tour`'s sites): the same moves and gain, where reading `d` itself
/// is slow. A network's distance matrix of 3000 sites (72 MB) misses the cache on nearly every
/// read; the sweep of such a mission (tours of about 80 sites) took 7.6 s, most of it here.
pub(crate) fn improve_tour_copied(
    tour: &mut [usize],
    d: impl Fn(usize, usize) -> f64,
    symmetric: bool,
) -> f64 {
    let nodes: Vec<usize> = std::iter::once(0).chain(tour.iter().copied()).collect();
    let k = nodes.len();
    let table: Vec<f64> = (0..k * k).map(|x| d(nodes[x / k], nodes[x % k])).collect();
    let mut local: Vec<usize> = (1..k).collect();
    let gain = improve_tour(&mut local, |i, j| table[i * k + j], symmetric);
    for (s, &i) in tour.iter_mut().zip(&local) {
        *s = nodes[i];
    }
    gain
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

        /// With the distances' lower bound the moves are those of pricing every one: the same
        /// tour, on rounded and exact distances (ties and collinear points abound on the grid).
        #[test]
        fn the_bound_changes_no_move(
            pts in prop::collection::vec((0i32..30, 0i32..30), 2..40),
            rounded in any::<bool>(),
        ) {
            use crate::model::{Convention, Distances, Point};
            let dist = Distances::Euclidean {
                pos: pts.iter().map(|&(x, y)| Point::new(x as f64, y as f64)).collect(),
                convention: if rounded { Convention::Rounded } else { Convention::Exact },
            };
            let d = |i: usize, j: usize| dist.get(i, j);
            let start: Vec<usize> = (1..pts.len()).collect();
            let (mut plain, mut bounded) = (start.clone(), start);
            let g1 = improve_tour(&mut plain, d, true);
            let g2 = improve_tour_bounded(&mut bounded, d, |i, j| dist.lower_bound(i, j), true);
            prop_assert_eq!(&plain, &bounded);
            prop_assert_eq!(g1, g2);
        }

        /// On a copy of the distances the moves are the same, on a shuffled tour of sites in
        /// any order of their indices, symmetric or not.
        #[test]
        fn the_copy_changes_no_move(
            pts in prop::collection::vec((0i32..30, 0i32..30), 2..40),
            order in prop::collection::vec(any::<u32>(), 40),
            symmetric in any::<bool>(),
        ) {
            // One-way: going right costs a third more.
            let d = |i: usize, j: usize| {
                let (p, q) = (pts[i], pts[j]);
                let e = f64::from(p.0 - q.0).hypot(f64::from(p.1 - q.1));
                if symmetric || q.0 <= p.0 { e } else { e * 4.0 / 3.0 }
            };
            let mut start: Vec<usize> = (1..pts.len()).collect();
            start.sort_by_key(|&s| order[s]);
            let (mut plain, mut copied) = (start.clone(), start);
            let g1 = improve_tour(&mut plain, d, symmetric);
            let g2 = improve_tour_copied(&mut copied, d, symmetric);
            prop_assert_eq!(&plain, &copied);
            prop_assert_eq!(g1, g2);
        }
    }
}
