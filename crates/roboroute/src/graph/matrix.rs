//! Distances between terminals (the depot and the sites) on a network, and the paths of the legs
//! a plan uses (seed paper, Section 2: Dijkstra turns the sparse network into a complete distance
//! matrix).
//!
//! One Dijkstra per terminal, in parallel on all cores; each stops as soon as every terminal is
//! settled, and only the terminal-by-terminal matrix is kept. A [`Search`] owns its buffers
//! (distances, predecessors, a radix heap) and resets only the nodes it touched, so the many
//! short searches that rebuild a plan's legs cost what they explore, not the network's size.
//!
//! Every search from a node settles nodes in the same order whatever its stopping rule, so the
//! distance a leg's path adds up to is bit for bit the matrix entry.
//!
//! ```
//! use roboroute::graph::{distance_matrix, Arc, ArcStatus, Network, Search};
//! use roboroute::model::{Id, Point};
//! let pos: Vec<Point> = (0..3).map(|i| Point::new(i as f64, 0.)).collect();
//! let arcs = [
//!     Arc { from: 0, to: 1, length: 1.0, status: ArcStatus::TwoWay },
//!     Arc { from: 1, to: 2, length: 2.0, status: ArcStatus::OneWay },
//! ];
//! let net = Network::new((0..3).map(Id::Num).collect(), pos, &arcs);
//! let d = distance_matrix(&net, &[0, 2]);
//! assert_eq!(d, vec![0.0, 3.0, f64::INFINITY, 0.0]);
//! let mut s = Search::new(net.len());
//! assert_eq!(s.path(&net, 0, 2), Some(vec![0, 1, 2]));
//! ```

use super::{Network, RadixHeap};
use rayon::prelude::*;

/// A reusable single-source shortest-path search.
#[derive(Clone, Debug)]
pub struct Search {
    dist: Vec<f64>,
    pred: Vec<u32>,
    touched: Vec<u32>,
    heap: RadixHeap,
}

impl Search {
    /// A search for networks of up to `n` nodes.
    pub fn new(n: usize) -> Search {
        Search {
            dist: vec![f64::INFINITY; n],
            pred: vec![u32::MAX; n],
            touched: Vec::new(),
            heap: RadixHeap::default(),
        }
    }

    fn reset(&mut self) {
        for &v in &self.touched {
            self.dist[v as usize] = f64::INFINITY;
            self.pred[v as usize] = u32::MAX;
        }
        self.touched.clear();
        self.heap.clear();
    }

    /// Runs Dijkstra from `source`, calling `settled(v)` as each node is settled, until it
    /// returns `true` or every reachable node is settled. Afterwards [`Search::dist`] holds the
    /// exact distance of every settled node (upper bounds elsewhere).
    pub fn run(&mut self, net: &Network, source: u32, mut settled: impl FnMut(u32) -> bool) {
        self.reset();
        self.dist[source as usize] = 0.0;
        self.touched.push(source);
        self.heap.push(0f64.to_bits(), source);
        while let Some((bits, v)) = self.heap.pop() {
            let dv = f64::from_bits(bits);
            if dv > self.dist[v as usize] {
                continue; // a stale entry: v was reached more cheaply since
            }
            if settled(v) {
                return;
            }
            for (w, len) in net.out(v) {
                let nd = dv + len;
                let dw = &mut self.dist[w as usize];
                if nd < *dw {
                    if *dw == f64::INFINITY {
                        self.touched.push(w);
                    }
                    *dw = nd;
                    self.pred[w as usize] = v;
                    self.heap.push(nd.to_bits(), w);
                }
            }
        }
    }

    /// Distance of `v` from the last search's source (`INFINITY` if not reached).
    #[inline]
    pub fn dist(&self, v: u32) -> f64 {
        self.dist[v as usize]
    }

    /// A shortest path from `s` to `t`, both included (`[s]` when `s == t`); `None` if there is
    /// none. Stops as soon as `t` is settled.
    pub fn path(&mut self, net: &Network, s: u32, t: u32) -> Option<Vec<u32>> {
        self.run(net, s, |v| v == t);
        if !self.dist[t as usize].is_finite() {
            return None;
        }
        let mut path = vec![t];
        let mut v = t;
        while v != s {
            v = self.pred[v as usize];
            path.push(v);
        }
        path.reverse();
        Some(path)
    }
}

/// The `t x t` row-major matrix of shortest-path distances between the `terminals` (network
/// nodes; repeats allowed), `INFINITY` where there is no path.
pub fn distance_matrix(net: &Network, terminals: &[u32]) -> Vec<f64> {
    let mut mark = vec![false; net.len()];
    let mut distinct = 0usize;
    for &v in terminals {
        if !std::mem::replace(&mut mark[v as usize], true) {
            distinct += 1;
        }
    }
    let rows: Vec<Vec<f64>> = terminals
        .par_iter()
        .map_init(
            || Search::new(net.len()),
            |search, &s| {
                let mut left = distinct;
                search.run(net, s, |v| {
                    if mark[v as usize] {
                        left -= 1;
                    }
                    left == 0
                });
                terminals.iter().map(|&v| search.dist(v)).collect()
            },
        )
        .collect();
    rows.concat()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::{Cell, Connectivity, Grid, dijkstra};

    /// A 30 x 20 grid with a few walls, and some terminals on it.
    fn maze() -> (Network, Vec<u32>) {
        let (w, h) = (30usize, 20usize);
        let mut grid = Grid::new(w, h, vec![Cell::Free; w * h]);
        for y in 0..h - 3 {
            grid.set(7, y, Cell::Obstacle);
            grid.set(19, h - 1 - y, Cell::Obstacle);
        }
        let g = grid.network(Connectivity::Eight);
        let terminals = [(0, 0), (29, 19), (8, 3), (20, 10), (8, 3), (3, 18)]
            .iter()
            .map(|&(x, y)| g.node(x, y).unwrap())
            .collect();
        (g.network, terminals)
    }

    #[test]
    fn matrix_equals_full_dijkstra() {
        let (net, t) = maze();
        let d = distance_matrix(&net, &t);
        for (i, &s) in t.iter().enumerate() {
            let full = dijkstra(&net, s, None);
            for (j, &v) in t.iter().enumerate() {
                let want = full.dist[v as usize];
                assert!((d[i * t.len() + j] - want).abs() < 1e-9, "{i} -> {j}");
            }
        }
        assert!(d[1] > 30.0); // around both walls
    }

    #[test]
    fn a_legs_path_adds_up_to_the_matrix_entry_exactly() {
        let (net, t) = maze();
        let d = distance_matrix(&net, &t);
        let mut search = Search::new(net.len());
        for (i, &s) in t.iter().enumerate() {
            for (j, &v) in t.iter().enumerate() {
                let path = search.path(&net, s, v).unwrap();
                let mut length = 0.0;
                for w in path.windows(2) {
                    length += net.out(w[0]).find(|&(x, _)| x == w[1]).unwrap().1;
                }
                assert_eq!(length, d[i * t.len() + j], "{i} -> {j}");
                assert_eq!((path[0], *path.last().unwrap()), (s, v));
            }
        }
    }

    #[test]
    fn unreachable_is_infinite_and_no_path() {
        let mut grid = Grid::new(3, 1, vec![Cell::Free; 3]);
        grid.set(1, 0, Cell::Obstacle);
        let g = grid.network(Connectivity::Four);
        let (a, b) = (g.node(0, 0).unwrap(), g.node(2, 0).unwrap());
        assert_eq!(distance_matrix(&g.network, &[a, b])[1], f64::INFINITY);
        assert_eq!(Search::new(2).path(&g.network, a, b), None);
    }
}
