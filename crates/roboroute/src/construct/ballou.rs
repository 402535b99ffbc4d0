//! Ballou's insertion savings (seed paper, Section 2): build one robot's tour over a set of sites
//! by starting from the pair with the largest Clarke-Wright saving and repeatedly inserting the
//! site whose insertion saving `s = d(0,c) + d(c,0) + d(A,B) - d(A,c) - d(c,B)` is largest,
//! between its best consecutive pair `(A, B)` of `0 - tour - 0`.
//!
//! Tie rules (`shared/paper/reproduction.md`): pairs `(a, b)` with `a` before `b` in the order
//! the sites were added, candidates in that order, positions from the depot's first edge onward;
//! the first maximum found wins.
//!
//! Two implementations: [`ballou_reference`] is the paper's O(k^3) loop, written to be obviously
//! right; [`ballou`] keeps each candidate's best position and rescans only the candidates whose
//! best edge was just broken, O(k^2) in practice. A property test shows they give the same tours.
//!
//! ```
//! use roboroute::construct::{ballou, ballou_reference};
//! // Four sites on a line east of the depot and one north: d is any distance function.
//! let pts: [(f64, f64); 5] = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (0.0, 2.0)];
//! let d = |i: usize, j: usize| {
//!     let (a, b) = (pts[i], pts[j]);
//!     ((a.0 - b.0) * (a.0 - b.0) + (a.1 - b.1) * (a.1 - b.1)).sqrt()
//! };
//! let tour = ballou(&[1, 2, 3, 4], d);
//! assert_eq!(tour, ballou_reference(&[1, 2, 3, 4], d));
//! assert_eq!(tour.len(), 4);
//! ```

/// The saving of inserting `c` between `a` and `b` (node 0 is the depot).
#[inline]
fn insertion_saving(d: &impl Fn(usize, usize) -> f64, c: usize, a: usize, b: usize) -> f64 {
    d(0, c) + d(c, 0) + d(a, b) - d(a, c) - d(c, b)
}

/// The starting pair: the largest `d(0,a) + d(0,b) - d(a,b)`, first maximum in `sites` order.
fn start_pair(sites: &[usize], d: &impl Fn(usize, usize) -> f64) -> (usize, usize) {
    let mut best = (f64::NEG_INFINITY, 0, 1);
    for x in 0..sites.len() {
        for y in x + 1..sites.len() {
            let (a, b) = (sites[x], sites[y]);
            let s = d(0, a) + d(0, b) - d(a, b);
            if s > best.0 {
                best = (s, x, y);
            }
        }
    }
    (best.1, best.2)
}

/// The paper's method as written: for every insertion, every remaining candidate at every
/// position. `sites` in the order they were added; returns the tour (depot excluded).
pub fn ballou_reference(sites: &[usize], d: impl Fn(usize, usize) -> f64) -> Vec<usize> {
    match sites.len() {
        0 => return Vec::new(),
        1 => return vec![sites[0]],
        _ => {}
    }
    let (x, y) = start_pair(sites, &d);
    let mut tour = vec![sites[x], sites[y]];
    let mut rest: Vec<usize> = sites
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != x && *k != y)
        .map(|(_, &s)| s)
        .collect();
    while !rest.is_empty() {
        let mut best = (f64::NEG_INFINITY, 0, 0);
        for (ci, &c) in rest.iter().enumerate() {
            for pos in 0..=tour.len() {
                let a = if pos == 0 { 0 } else { tour[pos - 1] };
                let b = if pos == tour.len() { 0 } else { tour[pos] };
                let s = insertion_saving(&d, c, a, b);
                if s > best.0 {
                    best = (s, ci, pos);
                }
            }
        }
        let c = rest.remove(best.1);
        tour.insert(best.2, c);
    }
    tour
}

/// The same tours as [`ballou_reference`], faster: each candidate remembers its best saving and
/// position (the edge before tour position `pos`, `pos = 0` being the depot's first edge).
/// Inserting `c` at `p` replaces edge `p` by edges `p` and `p + 1`; candidates whose best was edge
/// `p` rescan, the others shift and compare with the two new edges, keeping the earliest position
/// among equal savings, as the reference scan does.
pub fn ballou(sites: &[usize], d: impl Fn(usize, usize) -> f64) -> Vec<usize> {
    match sites.len() {
        0 => return Vec::new(),
        1 => return vec![sites[0]],
        _ => {}
    }
    let (x, y) = start_pair(sites, &d);
    let mut tour = vec![sites[x], sites[y]];
    // Remaining candidates in added order, with (saving, position).
    let mut rest: Vec<(usize, f64, usize)> = Vec::with_capacity(sites.len());
    let edge = |tour: &[usize], pos: usize| {
        (
            if pos == 0 { 0 } else { tour[pos - 1] },
            if pos == tour.len() { 0 } else { tour[pos] },
        )
    };
    let scan = |tour: &[usize], c: usize| {
        let mut best = (f64::NEG_INFINITY, 0);
        for pos in 0..=tour.len() {
            let (a, b) = edge(tour, pos);
            let s = insertion_saving(&d, c, a, b);
            if s > best.0 {
                best = (s, pos);
            }
        }
        best
    };
    for (k, &c) in sites.iter().enumerate() {
        if k != x && k != y {
            let (s, pos) = scan(&tour, c);
            rest.push((c, s, pos));
        }
    }
    while !rest.is_empty() {
        let mut pick = 0;
        for k in 1..rest.len() {
            if rest[k].1 > rest[pick].1 {
                pick = k;
            }
        }
        let (c, _, p) = rest.remove(pick);
        tour.insert(p, c);
        for cand in rest.iter_mut() {
            if cand.2 == p {
                let (s, pos) = scan(&tour, cand.0);
                cand.1 = s;
                cand.2 = pos;
                continue;
            }
            if cand.2 > p {
                cand.2 += 1;
            }
            for q in [p, p + 1] {
                let (a, b) = edge(&tour, q);
                let s = insertion_saving(&d, cand.0, a, b);
                if s > cand.1 || (s == cand.1 && q < cand.2) {
                    cand.1 = s;
                    cand.2 = q;
                }
            }
        }
    }
    tour
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn euclid(pts: &[(f64, f64)]) -> impl Fn(usize, usize) -> f64 + '_ {
        move |i, j| ((pts[i].0 - pts[j].0).powi(2) + (pts[i].1 - pts[j].1).powi(2)).sqrt()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        #[test]
        fn fast_equals_reference_on_random_points(
            pts in prop::collection::vec((0i32..60, 0i32..60), 2..40),
            rounded in any::<bool>(),
        ) {
            // Integer grids produce many exact ties, the hard case for the fast version.
            let pts: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x as f64, y as f64)).collect();
            let e = euclid(&pts);
            let d = |i: usize, j: usize| if rounded { (e(i, j) + 0.5).floor() } else { e(i, j) };
            let sites: Vec<usize> = (1..pts.len()).collect();
            for k in 1..=sites.len() {
                prop_assert_eq!(ballou(&sites[..k], d), ballou_reference(&sites[..k], d));
            }
        }

        #[test]
        fn fast_equals_reference_on_asymmetric_matrices(
            n in 2usize..25, w in prop::collection::vec(1u32..30, 625),
        ) {
            let d = |i: usize, j: usize| if i == j { 0.0 } else { w[i * 25 + j] as f64 };
            let sites: Vec<usize> = (1..n).rev().collect();
            prop_assert_eq!(ballou(&sites, d), ballou_reference(&sites, d));
        }
    }

    #[test]
    fn every_site_once() {
        let pts = [
            (0.0, 0.0),
            (5.0, 1.0),
            (1.0, 5.0),
            (-4.0, 2.0),
            (3.0, -3.0),
            (6.0, 6.0),
        ];
        let mut t = ballou(&[1, 2, 3, 4, 5], euclid(&pts));
        t.sort();
        assert_eq!(t, vec![1, 2, 3, 4, 5]);
    }
}
