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
//! distance a leg's path adds up to is the matrix entry (bit for bit on a one-way network; on a
//! symmetric one, where entries are mirrored, to the last bit of the opposite summation).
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
//! let mut s = Search::new(&net);
//! assert_eq!(s.path(&net, 0, 2), Some(vec![0, 1, 2]));
//! ```

use super::{Network, RadixHeap};
use rayon::prelude::*;

/// At most this many distinct arc lengths get one FIFO queue each (see [`Search`]).
const MAX_CLASSES: usize = 4;

/// A queue of `(key, node)` pairs pushed in non-decreasing key order.
#[derive(Clone, Debug, Default)]
struct Fifo {
    items: Vec<(f64, u32)>,
    head: usize,
}

/// The queue of nodes to settle.
#[derive(Clone, Debug)]
enum Frontier {
    /// Arbitrary lengths: a radix heap on the bits of the distances.
    Heap(RadixHeap),
    /// Few distinct lengths (a grid has two: 1 and sqrt 2): one FIFO queue per length. Nodes
    /// are settled in non-decreasing distance and rounding is monotone, so a node reached over
    /// an arc of length `l` gets a key no smaller than the last one in the queue of `l`: every
    /// queue stays sorted and the smallest key is at one of the fronts (Dijkstra with few
    /// distinct arc lengths in O(m + n k) for k lengths, no heap at all).
    Fifos {
        lengths: Vec<f64>,
        queues: Vec<Fifo>,
    },
}

/// A reusable single-source shortest-path search on one network.
///
/// Written by hand because it is the hot loop of every distance matrix: buffers are kept
/// between searches and only the touched nodes reset, and on networks with at most 4 distinct
/// arc lengths (grid maps) the priority queue is a few FIFO queues instead of a heap
/// (`benches/maps.rs` measures both).
#[derive(Clone, Debug)]
pub struct Search {
    dist: Vec<f64>,
    pred: Vec<u32>,
    touched: Vec<u32>,
    frontier: Frontier,
}

/// Lowers the distance of `w` to `nd`, reached from `v`, when that is shorter (Dijkstra's
/// relaxation; `touched` lists the nodes whose distance is no longer infinite). Whether it did.
#[inline]
fn lower(
    dist: &mut [f64],
    pred: &mut [u32],
    touched: &mut Vec<u32>,
    v: u32,
    w: u32,
    nd: f64,
) -> bool {
    let dw = &mut dist[w as usize];
    let shorter = nd < *dw;
    if shorter {
        if *dw == f64::INFINITY {
            touched.push(w);
        }
        *dw = nd;
        pred[w as usize] = v;
    }
    shorter
}

impl Search {
    /// A search on `net` (or any network with the same nodes and arc lengths).
    pub fn new(net: &Network) -> Search {
        let mut lengths: Vec<f64> = Vec::new();
        for (_, _, l) in net.arcs() {
            if !lengths.contains(&l) {
                lengths.push(l);
                if lengths.len() > MAX_CLASSES {
                    break;
                }
            }
        }
        let frontier = if lengths.len() <= MAX_CLASSES {
            let queues = vec![Fifo::default(); lengths.len()];
            Frontier::Fifos { lengths, queues }
        } else {
            Frontier::Heap(RadixHeap::default())
        };
        Search::with(net.len(), frontier)
    }

    /// A search on `net` that always uses the radix heap (for comparisons).
    pub fn with_heap(net: &Network) -> Search {
        Search::with(net.len(), Frontier::Heap(RadixHeap::default()))
    }

    fn with(n: usize, frontier: Frontier) -> Search {
        Search {
            dist: vec![f64::INFINITY; n],
            pred: vec![u32::MAX; n],
            touched: Vec::new(),
            frontier,
        }
    }

    fn reset(&mut self) {
        for &v in &self.touched {
            self.dist[v as usize] = f64::INFINITY;
            self.pred[v as usize] = u32::MAX;
        }
        self.touched.clear();
        match &mut self.frontier {
            Frontier::Heap(h) => h.clear(),
            Frontier::Fifos { queues, .. } => queues.iter_mut().for_each(|q| {
                q.items.clear();
                q.head = 0;
            }),
        }
    }

    /// Runs Dijkstra from `source`, calling `settled(v)` as each node is settled, until it
    /// returns `true` or every reachable node is settled. Afterwards [`Search::dist`] holds the
    /// exact distance of every settled node (upper bounds elsewhere).
    pub fn run(&mut self, net: &Network, source: u32, mut settled: impl FnMut(u32) -> bool) {
        self.reset();
        self.dist[source as usize] = 0.0;
        self.touched.push(source);
        match &mut self.frontier {
            Frontier::Heap(heap) => {
                heap.push(0f64.to_bits(), source);
                while let Some((bits, v)) = heap.pop() {
                    let dv = f64::from_bits(bits);
                    if dv > self.dist[v as usize] {
                        continue; // a stale entry: v was reached more cheaply since
                    }
                    if settled(v) {
                        return;
                    }
                    for (w, len) in net.out(v) {
                        let nd = dv + len;
                        if lower(&mut self.dist, &mut self.pred, &mut self.touched, v, w, nd) {
                            heap.push(nd.to_bits(), w);
                        }
                    }
                }
            }
            Frontier::Fifos { lengths, queues } => {
                let mut next = Some((0.0, source));
                while let Some((dv, v)) = next {
                    if dv <= self.dist[v as usize] {
                        if settled(v) {
                            return;
                        }
                        for (w, len) in net.out(v) {
                            let nd = dv + len;
                            if lower(&mut self.dist, &mut self.pred, &mut self.touched, v, w, nd) {
                                let k = lengths.iter().position(|&l| l == len).unwrap_or(0);
                                queues[k].items.push((nd, w));
                            }
                        }
                    }
                    // The smallest front (the first queue on ties, so runs repeat exactly).
                    let mut best: Option<(usize, f64)> = None;
                    for (k, q) in queues.iter().enumerate() {
                        if let Some(&(key, _)) = q.items.get(q.head)
                            && best.is_none_or(|(_, b)| key < b)
                        {
                            best = Some((k, key));
                        }
                    }
                    next = best.map(|(k, _)| {
                        let q = &mut queues[k];
                        q.head += 1;
                        q.items[q.head - 1]
                    });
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

/// Whether every arc has a reverse arc of the same length (grids, two-way roadmaps).
pub fn is_symmetric(net: &Network) -> bool {
    net.arcs()
        .all(|(u, v, l)| net.out(v).any(|(w, m)| w == u && m == l))
}

/// The `t x t` row-major matrix of shortest-path distances between the `terminals` (network
/// nodes; repeats allowed), `INFINITY` where there is no path.
///
/// On a symmetric network (see [`is_symmetric`]) each distance is computed once and mirrored,
/// so the matrix is exactly symmetric (summing the same arcs in the opposite order could differ
/// in the last bit); the terminals are then taken from the outside in (by distance from their
/// centroid), and each search stops once the terminals not yet taken are settled, so that the
/// searches from the middle explore only the middle.
pub fn distance_matrix(net: &Network, terminals: &[u32]) -> Vec<f64> {
    let t = terminals.len();
    if !is_symmetric(net) {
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
                || Search::new(net),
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
        return rows.concat();
    }
    // Outside in: order[r] is the terminal taken r-th; it needs the terminals after it.
    let (cx, cy) = terminals.iter().fold((0.0, 0.0), |(x, y), &v| {
        let p = net.pos(v);
        (x + p.x / t as f64, y + p.y / t as f64)
    });
    let centre = crate::model::Point::new(cx, cy);
    let mut order: Vec<usize> = (0..t).collect();
    let away = |i: usize| net.pos(terminals[i]).dist(&centre);
    order.sort_by(|&a, &b| away(b).total_cmp(&away(a)).then(a.cmp(&b)));
    // last[v]: the last rank of a terminal on node v; needed by searches of rank < last[v].
    let mut last = vec![usize::MAX; net.len()];
    for (r, &i) in order.iter().enumerate() {
        last[terminals[i] as usize] = r;
    }
    let mut lasts: Vec<usize> = last.iter().copied().filter(|&r| r != usize::MAX).collect();
    lasts.sort_unstable();
    let parts: Vec<Vec<f64>> = (0..t)
        .into_par_iter()
        .map_init(
            || Search::new(net),
            |search, r| {
                // Distinct nodes still needed: those whose last rank is after r.
                let mut left = lasts.len() - lasts.partition_point(|&x| x <= r);
                if left > 0 {
                    search.run(net, terminals[order[r]], |v| {
                        let l = last[v as usize];
                        if l != usize::MAX && l > r {
                            left -= 1;
                        }
                        left == 0
                    });
                }
                order[r + 1..]
                    .iter()
                    .map(|&j| search.dist(terminals[j]))
                    .collect()
            },
        )
        .collect();
    let mut d = vec![0.0; t * t];
    for (r, row) in parts.iter().enumerate() {
        let i = order[r];
        for (&j, &x) in order[r + 1..].iter().zip(row) {
            d[i * t + j] = x;
            d[j * t + i] = x;
        }
    }
    d
}

#[cfg(test)]
#[path = "matrix_tests.rs"]
mod tests;
