//! Held-Karp tables (Held and Karp 1962) over every subset of at most `MAX_SITES` sites: the
//! shortest path from the depot through a subset to each of its sites, the shortest path from each
//! site of a subset through the rest back to the depot, and from them the shortest tour of every
//! subset. The tables also enumerate every tour of a subset within a length budget, pruned by the
//! exact length of the cheapest completion, so the enumeration only walks into prefixes that lead
//! to at least one tour within the budget.
//!
//! Distances may be asymmetric: every path is read in its direction of travel.

/// Distances and shortest paths over subsets of `n` sites (site `i` is node `i + 1`).
pub(super) struct Tables {
    n: usize,
    /// `d[a * (n + 1) + b]`: distance from node `a` to node `b` (node 0 is the depot).
    d: Vec<f64>,
    /// `fwd[mask * n + j]`: shortest path from the depot through every site of `mask`, ending
    /// at site `j` of `mask` (infinite when `j` is not in `mask`).
    fwd: Vec<f64>,
    /// `back[mask * n + j]`: shortest path from site `j` of `mask` through the rest of `mask`
    /// to the depot.
    back: Vec<f64>,
    /// `tsp[mask]`: the shortest tour of `mask` (0 for the empty set).
    pub tsp: Vec<f64>,
}

impl Tables {
    /// The tables of `n` sites whose distances are `d(a, b)` between nodes (0 the depot). Only
    /// subsets of at most `max_len` sites get paths; larger ones keep infinite lengths.
    pub fn new(n: usize, max_len: usize, d: impl Fn(usize, usize) -> f64) -> Tables {
        let m = n + 1;
        let mut dist = vec![0.0; m * m];
        for a in 0..m {
            for b in 0..m {
                dist[a * m + b] = d(a, b);
            }
        }
        let size = 1usize << n;
        let mut fwd = vec![f64::INFINITY; size * n];
        let mut back = vec![f64::INFINITY; size * n];
        let mut tsp = vec![f64::INFINITY; size];
        tsp[0] = 0.0;
        let dd = |a: usize, b: usize| dist[a * m + b];
        // Increasing masks: every subset comes before its supersets.
        for mask in 1..size {
            if mask.count_ones() as usize > max_len {
                continue;
            }
            let mut shortest = f64::INFINITY;
            for j in ones(mask) {
                let prev = mask & !(1 << j);
                let (f, b) = if prev == 0 {
                    (dd(0, j + 1), dd(j + 1, 0))
                } else {
                    let mut f = f64::INFINITY;
                    let mut b = f64::INFINITY;
                    for i in ones(prev) {
                        f = f.min(fwd[prev * n + i] + dd(i + 1, j + 1));
                        b = b.min(dd(j + 1, i + 1) + back[prev * n + i]);
                    }
                    (f, b)
                };
                fwd[mask * n + j] = f;
                back[mask * n + j] = b;
                shortest = shortest.min(f + dd(j + 1, 0));
            }
            tsp[mask] = shortest;
        }
        Tables {
            n,
            d: dist,
            fwd,
            back,
            tsp,
        }
    }

    /// Distance from node `a` to node `b`.
    #[inline]
    pub fn dist(&self, a: usize, b: usize) -> f64 {
        self.d[a * (self.n + 1) + b]
    }

    /// A shortest tour of `mask` (sites `0..n`, in visiting order), read back from `fwd`.
    pub fn shortest_tour(&self, mask: usize) -> Vec<usize> {
        let n = self.n;
        let mut tour = Vec::with_capacity(mask.count_ones() as usize);
        let mut rest = mask;
        // The last site: the one whose path plus the way home is the tour's length.
        let mut next = 0; // node after the current site (the depot at first)
        let mut target = self.tsp[mask];
        while rest != 0 {
            let j = ones(rest)
                .min_by(|&a, &b| {
                    let la = self.fwd[rest * n + a] + self.dist(a + 1, next);
                    let lb = self.fwd[rest * n + b] + self.dist(b + 1, next);
                    (la - target).abs().total_cmp(&(lb - target).abs())
                })
                .expect("rest is not empty");
            tour.push(j);
            target = self.fwd[rest * n + j];
            rest &= !(1 << j);
            next = j + 1;
        }
        tour.reverse();
        tour
    }

    /// Every tour of `mask` no longer than `budget`, with its length, into `out` (cleared
    /// first). With `symmetric` distances a tour and its reverse are the same route and only
    /// the one whose first site is the smaller is given. Stops and returns `false` once `out`
    /// would pass `cap` tours.
    pub fn tours(
        &self,
        mask: usize,
        budget: f64,
        symmetric: bool,
        cap: usize,
        out: &mut Vec<(f64, Vec<usize>)>,
    ) -> bool {
        out.clear();
        let mut path = Vec::with_capacity(mask.count_ones() as usize);
        self.extend(mask, 0, 0.0, budget, symmetric, cap, &mut path, out)
    }

    #[allow(clippy::too_many_arguments)]
    fn extend(
        &self,
        rest: usize,
        at: usize,
        len: f64,
        budget: f64,
        symmetric: bool,
        cap: usize,
        path: &mut Vec<usize>,
        out: &mut Vec<(f64, Vec<usize>)>,
    ) -> bool {
        if rest == 0 {
            let whole = len + self.dist(at, 0);
            if !symmetric || path.len() < 2 || path[0] < path[path.len() - 1] {
                if out.len() == cap {
                    return false;
                }
                out.push((whole, path.clone()));
            }
            return true;
        }
        for v in ones(rest) {
            let to = len + self.dist(at, v + 1);
            // The cheapest way on through `rest` from `v` is exact: prune only what cannot fit.
            if to + self.back[rest * self.n + v] > budget {
                continue;
            }
            path.push(v);
            let more = self.extend(
                rest & !(1 << v),
                v + 1,
                to,
                budget,
                symmetric,
                cap,
                path,
                out,
            );
            path.pop();
            if !more {
                return false;
            }
        }
        true
    }
}

/// The set bits of `mask`, lowest first.
fn ones(mut mask: usize) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let j = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            j
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sites on a line at 1, 2, 4 from the depot at 0, one way twice as dear backwards.
    fn line(a: usize, b: usize) -> f64 {
        let x = [0.0, 1.0, 2.0, 4.0];
        let (p, q) = (x[a], x[b]);
        if q >= p { q - p } else { 2.0 * (p - q) }
    }

    /// The length of the tour `sites` (site indices) by the tables' distances.
    fn length(t: &Tables, sites: &[usize]) -> f64 {
        let mut prev = 0;
        let mut len = 0.0;
        for &s in sites {
            len += t.dist(prev, s + 1);
            prev = s + 1;
        }
        len + t.dist(prev, 0)
    }

    #[test]
    fn shortest_tours_follow_one_way_costs() {
        let t = Tables::new(3, 3, line);
        // Out along the line, back at double cost: 4 + 8.
        assert_eq!(t.tsp[0b111], 12.0);
        assert_eq!(length(&t, &t.shortest_tour(0b111)), 12.0);
        // Against the grain first: 2 + 2 (back at double cost) + 3 + 8.
        assert_eq!(length(&t, &[1, 0, 2]), 15.0);
        assert_eq!(t.tsp[0b101], 12.0);
        assert_eq!(length(&t, &t.shortest_tour(0b110)), t.tsp[0b110]);
    }

    #[test]
    fn tours_within_a_budget_are_all_the_permutations_that_fit() {
        let t = Tables::new(3, 3, line);
        let mut out = Vec::new();
        assert!(t.tours(0b111, f64::INFINITY, false, usize::MAX, &mut out));
        assert_eq!(out.len(), 6);
        for (len, tour) in &out {
            assert_eq!(*len, length(&t, tour));
        }
        let budget = 14.0;
        let fit = out.iter().filter(|(l, _)| *l <= budget).count();
        assert!(t.tours(0b111, budget, false, usize::MAX, &mut out));
        assert_eq!(out.len(), fit);
        assert!(out.iter().all(|(l, _)| *l <= budget));
        assert!(!t.tours(0b111, f64::INFINITY, false, 2, &mut out));
    }

    #[test]
    fn symmetric_tours_come_once_per_direction_pair() {
        let pts = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let d = |a: usize, b: usize| {
            let (p, q): ((f64, f64), (f64, f64)) = (pts[a], pts[b]);
            ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt()
        };
        let t = Tables::new(3, 2, d);
        let mut out = Vec::new();
        t.tours(0b011, f64::INFINITY, true, usize::MAX, &mut out);
        assert_eq!(out.len(), 1);
        // Subsets above `max_len` sites have no tour.
        assert!(t.tsp[0b111].is_infinite());
        assert!((t.tsp[0b101] - (1.0 + 2f64.sqrt() + 1.0)).abs() < 1e-12);
    }
}
