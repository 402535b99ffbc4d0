//! Dijkstra's shortest paths from one node, with predecessors (seed paper, Section 2).
//!
//! Written by hand rather than taken from a crate because it runs once per terminal on networks
//! of tens of thousands of nodes: distances are keyed in the heap by the bits of a non-negative
//! `f64` (whose order equals the numeric order), ties break on the node index so that paths are
//! the same on every run, and the search can stop as soon as a target is settled.
//!
//! ```
//! use roboroute::graph::{dijkstra, Arc, ArcStatus, Network};
//! use roboroute::model::{Id, Point};
//! let pos = vec![Point::new(0., 0.), Point::new(1., 0.), Point::new(2., 0.)];
//! let arcs = [
//!     Arc { from: 0, to: 1, length: 1.0, status: ArcStatus::OneWay },
//!     Arc { from: 1, to: 2, length: 1.0, status: ArcStatus::OneWay },
//!     Arc { from: 0, to: 2, length: 5.0, status: ArcStatus::TwoWay },
//! ];
//! let net = Network::new((0..3).map(Id::Num).collect(), pos, &arcs);
//! let sp = dijkstra(&net, 0, None);
//! assert_eq!(sp.dist[2], 2.0);
//! assert_eq!(sp.path_to(2), Some(vec![0, 1, 2]));
//! assert_eq!(dijkstra(&net, 2, None).dist[1], 6.0); // back through the two-way arc only
//! ```

use super::Network;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Distances and predecessors from one source.
#[derive(Clone, Debug)]
pub struct ShortestPaths {
    pub source: u32,
    /// `f64::INFINITY` where unreachable.
    pub dist: Vec<f64>,
    /// `u32::MAX` for the source and unreachable nodes.
    pub pred: Vec<u32>,
}

impl ShortestPaths {
    /// The path from the source to `t`, both included; `None` when `t` is unreachable.
    pub fn path_to(&self, t: u32) -> Option<Vec<u32>> {
        if !self.dist[t as usize].is_finite() {
            return None;
        }
        let mut path = vec![t];
        let mut v = t;
        while v != self.source {
            v = self.pred[v as usize];
            path.push(v);
        }
        path.reverse();
        Some(path)
    }
}

/// Shortest paths from `source`; with `target`, stops once `target` is settled (distances of
/// unsettled nodes are then upper bounds).
pub fn dijkstra(net: &Network, source: u32, target: Option<u32>) -> ShortestPaths {
    let n = net.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut pred = vec![u32::MAX; n];
    let mut done = vec![false; n];
    let mut heap = BinaryHeap::new();
    dist[source as usize] = 0.0;
    heap.push(Reverse((0f64.to_bits(), source)));
    while let Some(Reverse((bits, v))) = heap.pop() {
        if done[v as usize] {
            continue;
        }
        done[v as usize] = true;
        if Some(v) == target {
            break;
        }
        let dv = f64::from_bits(bits);
        for (w, len) in net.out(v) {
            let nd = dv + len;
            if nd < dist[w as usize] {
                dist[w as usize] = nd;
                pred[w as usize] = v;
                heap.push(Reverse((nd.to_bits(), w)));
            }
        }
    }
    ShortestPaths { source, dist, pred }
}
