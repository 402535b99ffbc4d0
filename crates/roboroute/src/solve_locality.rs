//! The numbering of a large instance's sites for the search (`locality_order`): along a
//! Hilbert curve through their positions (`geometry::hilbert_order`), or, for an instance
//! without positions (explicit distances), along a nearest-neighbour chain from the depot. The
//! search then reads a route's sites, which lie near one another, from nearby memory: the rows
//! of its distance matrix and its nodes. `solve` maps the plan back to the input's numbering.

use crate::geometry::hilbert_order;
use crate::model::Instance;

/// Number of sites beyond which `--method best` renumbers the sites (`locality_order`).
/// `solve NAME --iterations 20000 --seed 1 --crossings allow`, one thread, beside the search
/// in the input's numbering (CPU time): X-n701-k44 51.3 s against 64.7 s, X-n1001-k43 86.8 s
/// against 101.3 s, the costs level (82450 and 82527, 73146 and 72985); X-n502-k39, renumbered
/// by hand, 27.3 s against 27.4 s. The 3000-site warehouse mission of `docs/performance.md`
/// (`--iterations 3000`): 180 s against 281 s, 17172 against 17292.
pub(super) const LOCALITY_MIN: usize = 600;

/// Puts the sites of `keep` (node indices, the depot first) in an order where sites near one
/// another come near one another, from `LOCALITY_MIN` sites: along a Hilbert curve through
/// their positions, or where a site has no position, along `nearest_chain`. Up to
/// `LOCALITY_MIN` sites `keep` stays as it is.
///
/// ```
/// use roboroute::model::{Distances, Fleet, Id, Instance, Node, Robot};
/// use roboroute::solve::locality_order;
///
/// // 800 sites on a line, listed out of order, known by their distances alone; the depot at 0.
/// let n = 801;
/// let x: Vec<f64> = (0..n).map(|i| (i * 337 % n) as f64).collect();
/// let inst = Instance {
///     name: "line".into(),
///     nodes: (0..n)
///         .map(|i| Node { id: Id::Num(i as u64), pos: None, task_energy: 1.0 })
///         .collect(),
///     fleet: Fleet::unlimited(Robot::new(Id::Num(1), 10.0, 0.0)),
///     dist: Distances::Matrix { n, d: (0..n * n).map(|k| (x[k / n] - x[k % n]).abs()).collect() },
///     excluded: Vec::new(),
///     network: None,
/// };
/// let mut keep: Vec<usize> = (0..n).collect();
/// locality_order(&inst, &mut keep);
/// // The chain walks the line from the depot: the sites in the order of their places.
/// assert_eq!(keep[0], 0);
/// assert!(keep.windows(2).all(|w| x[w[0]] < x[w[1]]));
/// ```
pub fn locality_order(inst: &Instance, keep: &mut Vec<usize>) {
    if keep.len() <= LOCALITY_MIN + 1 {
        return;
    }
    let sites = match keep[1..]
        .iter()
        .map(|&i| inst.nodes[i].pos)
        .collect::<Option<Vec<_>>>()
    {
        Some(pos) => hilbert_order(&pos).iter().map(|&k| keep[1 + k]).collect(),
        None => nearest_chain(inst, keep),
    };
    keep.truncate(1);
    keep.extend(sites);
}

/// The sites of `keep[1..]` in the order of a nearest-neighbour chain: from `keep[0]` (the
/// depot) to the site nearest it, then on to the nearest site not yet in the chain. Nearness is
/// the distance there and back, so that one-way arcs count both ways; of equally near sites the
/// first in `keep` comes first. O(n^2) distance reads: 10^6 for 1000 sites, a few milliseconds,
/// against a search that reads the matrix millions of times (without positions there is no
/// spatial index to do better with).
fn nearest_chain(inst: &Instance, keep: &[usize]) -> Vec<usize> {
    let mut left = keep[1..].to_vec();
    let mut chain = Vec::with_capacity(left.len());
    let mut at = keep[0];
    while !left.is_empty() {
        let near = |j: usize| inst.d(at, j) + inst.d(j, at);
        let (mut best, mut best_near) = (0, near(left[0]));
        for (k, &j) in left.iter().enumerate().skip(1) {
            let d = near(j);
            if d < best_near {
                (best, best_near) = (k, d);
            }
        }
        // `remove`, not `swap_remove`, keeps the sites left in their order, for the ties.
        at = left.remove(best);
        chain.push(at);
    }
    chain
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Distances, Fleet, Id, Node, Robot};

    /// An instance without positions over the matrix `d` (`n` nodes, the depot first).
    fn matrix(n: usize, d: Vec<f64>) -> Instance {
        Instance {
            name: "matrix".into(),
            nodes: (0..n)
                .map(|i| Node {
                    id: Id::Num(i as u64),
                    pos: None,
                    task_energy: 1.0,
                })
                .collect(),
            fleet: Fleet::unlimited(Robot::new(Id::Num(1), 10.0, 0.0)),
            dist: Distances::Matrix { n, d },
            excluded: Vec::new(),
            network: None,
        }
    }

    #[test]
    fn the_chain_walks_sites_on_a_line_in_order_from_the_depot() {
        // The depot at 0, the sites at these places on a line, listed out of order.
        let x = [0.0, 7.0, 2.0, 9.0, 1.0, 4.0, 8.0];
        let n = x.len();
        let d = (0..n * n).map(|k| f64::abs(x[k / n] - x[k % n])).collect();
        let inst = matrix(n, d);
        let keep: Vec<usize> = (0..n).collect();
        assert_eq!(nearest_chain(&inst, &keep), vec![4, 2, 5, 1, 6, 3]);
        // Of a subset, only its sites, from its first node.
        assert_eq!(nearest_chain(&inst, &[0, 3, 2, 6]), vec![2, 6, 3]);
    }

    #[test]
    fn one_way_arcs_count_both_ways_and_ties_keep_the_given_order() {
        // Site 1 is 1 from the depot but 10 back; site 2 is 2 each way; site 3 is as near
        // site 2 as site 4 is, and listed first.
        let inf = f64::INFINITY;
        #[rustfmt::skip]
        let d = vec![
            0.0, 1.0, 2.0, 5.0, 5.0,
            10.0, 0.0, 3.0, 3.0, 3.0,
            2.0, 3.0, 0.0, 1.0, 1.0,
            5.0, inf, 1.0, 0.0, 2.0,
            5.0, 3.0, 1.0, 2.0, 0.0,
        ];
        let inst = matrix(5, d);
        // From the depot: site 2 (4 there and back) before site 1 (11); from site 2, site 3
        // and site 4 tie at 2, and 3 comes first; from 3, site 4 (4) before site 1 (no way
        // back from 3 to 1's side: infinite).
        assert_eq!(nearest_chain(&inst, &[0, 1, 2, 3, 4]), vec![2, 3, 4, 1]);
        assert_eq!(nearest_chain(&inst, &[0, 1, 2, 4, 3]), vec![2, 4, 3, 1]);
    }
}
