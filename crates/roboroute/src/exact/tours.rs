//! Held-Karp tables (Held and Karp 1962) over the admissible subsets of the sites (those one
//! robot might serve by their size and task energy): the shortest path from the depot through a
//! subset to each of its sites, the shortest path from each site of a subset through the rest
//! back to the depot, and from them the shortest tour of every subset. The tables also enumerate
//! every tour of a subset within a length budget, pruned by the exact length of the cheapest
//! completion, so the enumeration only walks into prefixes that lead to at least one tour within
//! the budget.
//!
//! Distances may be asymmetric: every path is read in its direction of travel.

/// No index: the subset is not admissible.
const NONE: u32 = u32::MAX;

/// Distances and shortest paths over the admissible subsets of `n` sites (site `i` is node
/// `i + 1`). Admissible subsets are those that one robot might serve by their size and task
/// energy alone; every subset of an admissible one is admissible, so the tables close under
/// removing a site. They are numbered in increasing order of their masks.
pub(super) struct Tables {
    n: usize,
    /// `d[a * (n + 1) + b]`: distance from node `a` to node `b` (node 0 is the depot).
    d: Vec<f64>,
    /// `index[mask]`: the admissible subset's number, or `NONE`.
    index: Vec<u32>,
    /// `fwd[k * n + j]`: shortest path from the depot through every site of subset `k`, ending
    /// at its site `j` (infinite when `j` is not in it).
    fwd: Vec<f64>,
    /// `back[k * n + j]`: shortest path from site `j` of subset `k` through the rest of it to
    /// the depot.
    back: Vec<f64>,
    /// `len[k]`: the shortest tour of subset `k`.
    len: Vec<f64>,
}

impl Tables {
    /// The tables of `n` sites whose distances are `d(a, b)` between nodes (0 the depot), over
    /// the subsets for which `admissible` holds (it must hold for every subset of a subset it
    /// holds for). `None` when they would hold more than `max_entries` path lengths.
    pub fn new(
        n: usize,
        d: impl Fn(usize, usize) -> f64,
        admissible: impl Fn(usize) -> bool,
        max_entries: usize,
    ) -> Option<Tables> {
        let m = n + 1;
        let mut dist = vec![0.0; m * m];
        for a in 0..m {
            for b in 0..m {
                dist[a * m + b] = d(a, b);
            }
        }
        let size = 1usize << n;
        let mut index = vec![NONE; size];
        let mut count = 0usize;
        for mask in 1..size {
            // Closed under removal: the subset without its lowest site comes first.
            let parent = mask & (mask - 1);
            if (parent == 0 || index[parent] != NONE) && admissible(mask) {
                if (count + 1) * n > max_entries {
                    return None;
                }
                index[mask] = count as u32;
                count += 1;
            }
        }
        let mut fwd = vec![f64::INFINITY; count * n];
        let mut back = vec![f64::INFINITY; count * n];
        let mut len = vec![f64::INFINITY; count];
        let dd = |a: usize, b: usize| dist[a * m + b];
        // Increasing masks: every subset comes before its supersets.
        for mask in 1..size {
            let k = index[mask];
            if k == NONE {
                continue;
            }
            let k = k as usize;
            let mut shortest = f64::INFINITY;
            for j in ones(mask) {
                let prev = mask & !(1 << j);
                let (f, b) = if prev == 0 {
                    (dd(0, j + 1), dd(j + 1, 0))
                } else {
                    let p = index[prev] as usize;
                    let mut f = f64::INFINITY;
                    let mut b = f64::INFINITY;
                    for i in ones(prev) {
                        f = f.min(fwd[p * n + i] + dd(i + 1, j + 1));
                        b = b.min(dd(j + 1, i + 1) + back[p * n + i]);
                    }
                    (f, b)
                };
                fwd[k * n + j] = f;
                back[k * n + j] = b;
                shortest = shortest.min(f + dd(j + 1, 0));
            }
            len[k] = shortest;
        }
        Some(Tables {
            n,
            d: dist,
            index,
            fwd,
            back,
            len,
        })
    }

    /// Number of sites.
    pub fn sites(&self) -> usize {
        self.n
    }

    /// The number of subset `mask`, when it is admissible.
    #[inline]
    pub fn index(&self, mask: usize) -> Option<usize> {
        let k = self.index[mask];
        (k != NONE).then_some(k as usize)
    }

    /// Number of admissible subsets.
    pub fn count(&self) -> usize {
        self.len.len()
    }

    /// The shortest tour of subset `mask` (0 for the empty set, infinite when not admissible).
    #[inline]
    pub fn tsp(&self, mask: usize) -> f64 {
        match mask {
            0 => 0.0,
            _ => self.index(mask).map_or(f64::INFINITY, |k| self.len[k]),
        }
    }

    /// Calls `f` with every admissible subset made of `low` and sites of `within` (`low` an
    /// admissible subset disjoint from `within`), `low` itself first, and with its number. Grows
    /// subsets a site at a time in increasing order, so each comes once and no inadmissible one
    /// is walked past.
    pub fn for_each_subset(&self, low: usize, within: usize, f: &mut impl FnMut(usize, usize)) {
        if let Some(k) = self.index(low) {
            self.grow(low, k, within, f);
        }
    }

    fn grow(&self, set: usize, k: usize, within: usize, f: &mut impl FnMut(usize, usize)) {
        f(set, k);
        let mut rest = within;
        while rest != 0 {
            let bit = rest & rest.wrapping_neg();
            rest ^= bit;
            if let Some(kb) = self.index(set | bit) {
                self.grow(set | bit, kb, rest, f);
            }
        }
    }

    /// Distance from node `a` to node `b`.
    #[inline]
    pub fn dist(&self, a: usize, b: usize) -> f64 {
        self.d[a * (self.n + 1) + b]
    }

    /// A shortest tour of the admissible subset `mask` (sites `0..n`, in visiting order), read
    /// back from `fwd`.
    pub fn shortest_tour(&self, mask: usize) -> Vec<usize> {
        let n = self.n;
        let mut tour = Vec::with_capacity(mask.count_ones() as usize);
        let mut rest = mask;
        // The last site: the one whose path plus the way home is the tour's length.
        let mut next = 0; // node after the current site (the depot at first)
        let mut target = self.tsp(mask);
        while let Some(k) = self.index(rest) {
            let j = ones(rest)
                .min_by(|&a, &b| {
                    let la = self.fwd[k * n + a] + self.dist(a + 1, next);
                    let lb = self.fwd[k * n + b] + self.dist(b + 1, next);
                    (la - target).abs().total_cmp(&(lb - target).abs())
                })
                .expect("rest is not empty");
            tour.push(j);
            target = self.fwd[k * n + j];
            rest &= !(1 << j);
            next = j + 1;
        }
        tour.reverse();
        tour
    }

    /// Every tour of the admissible subset `mask` no longer than `budget`, with its length, into
    /// `out` (cleared first). With `symmetric` distances a tour and its reverse are the same
    /// route and only the one whose first site is the smaller is given. Stops and returns `false`
    /// once `out` would pass `cap` tours.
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
        let k = self
            .index(rest)
            .expect("subsets of admissible subsets are admissible");
        for v in ones(rest) {
            let to = len + self.dist(at, v + 1);
            // The cheapest way on through `rest` from `v` is exact: prune only what cannot fit.
            if to + self.back[k * self.n + v] > budget {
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
        let t = Tables::new(3, line, |_| true, usize::MAX).unwrap();
        // Out along the line, back at double cost: 4 + 8.
        assert_eq!(t.tsp(0b111), 12.0);
        assert_eq!(length(&t, &t.shortest_tour(0b111)), 12.0);
        // Against the grain first: 2 + 2 (back at double cost) + 3 + 8.
        assert_eq!(length(&t, &[1, 0, 2]), 15.0);
        assert_eq!(t.tsp(0b101), 12.0);
        assert_eq!(length(&t, &t.shortest_tour(0b110)), t.tsp(0b110));
    }

    #[test]
    fn tours_within_a_budget_are_all_the_permutations_that_fit() {
        let t = Tables::new(3, line, |_| true, usize::MAX).unwrap();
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
        // Too many path lengths for the tables: none.
        assert!(Tables::new(3, line, |_| true, 20).is_none());
    }

    #[test]
    fn subsets_grow_only_through_admissible_ones() {
        // Admissible: at most two sites, and never sites 0 and 2 together.
        let ok = |m: usize| m.count_ones() <= 2 && m & 0b101 != 0b101;
        let t = Tables::new(3, line, ok, usize::MAX).unwrap();
        assert_eq!(t.count(), 5);
        let mut seen = Vec::new();
        t.for_each_subset(0b001, 0b110, &mut |s, k| seen.push((s, k)));
        // Numbered by increasing mask: 001, 010, 011, 100, 110.
        assert_eq!(seen, vec![(0b001, 0), (0b011, 2)]);
        seen.clear();
        t.for_each_subset(0b010, 0b101, &mut |s, k| seen.push((s, k)));
        assert_eq!(seen, vec![(0b010, 1), (0b011, 2), (0b110, 4)]);
        assert!(t.index(0b111).is_none() && t.tsp(0b101).is_infinite());
    }

    #[test]
    fn symmetric_tours_come_once_per_direction_pair() {
        let pts = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let d = |a: usize, b: usize| {
            let (p, q): ((f64, f64), (f64, f64)) = (pts[a], pts[b]);
            ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt()
        };
        let t = Tables::new(3, d, |m: usize| m.count_ones() <= 2, usize::MAX).unwrap();
        let mut out = Vec::new();
        t.tours(0b011, f64::INFINITY, true, usize::MAX, &mut out);
        assert_eq!(out.len(), 1);
        // Subsets above `max_len` sites have no tour.
        assert!(t.tsp(0b111).is_infinite());
        assert!((t.tsp(0b101) - (1.0 + 2f64.sqrt() + 1.0)).abs() < 1e-12);
    }
}
