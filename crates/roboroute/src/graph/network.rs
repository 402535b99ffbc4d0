//! A compact network: nodes with positions and directed arcs in CSR form (u32 ids, offsets per
//! node), built from two-way, one-way and closed arcs.

use crate::model::{Id, Point};
use std::sync::Arc as Shared;

/// How an arc may be driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArcStatus {
    /// Both directions.
    TwoWay,
    /// From `from` to `to` only.
    OneWay,
    /// Not at all.
    Closed,
}

/// An arc between two network nodes (by index).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    pub from: u32,
    pub to: u32,
    pub length: f64,
    pub status: ArcStatus,
}

/// Nodes and directed arcs, in compressed sparse row form.
#[derive(Clone, Debug)]
pub struct Network {
    ids: Vec<Id>,
    pos: Vec<Point>,
    offsets: Vec<u32>,
    targets: Vec<u32>,
    lengths: Vec<f64>,
}

impl Network {
    /// A network of nodes `ids` at `pos` with the given arcs (closed arcs are dropped, two-way arcs
    /// give one directed arc each way). Arcs are kept in input order per node, so shortest paths
    /// are the same on every run.
    pub fn new(ids: Vec<Id>, pos: Vec<Point>, arcs: &[Arc]) -> Self {
        let n = ids.len();
        let mut degree = vec![0u32; n + 1];
        let directed = || {
            arcs.iter().flat_map(|a| {
                let fwd = (a.status != ArcStatus::Closed).then_some((a.from, a.to, a.length));
                let back = (a.status == ArcStatus::TwoWay).then_some((a.to, a.from, a.length));
                fwd.into_iter().chain(back)
            })
        };
        for (f, _, _) in directed() {
            degree[f as usize + 1] += 1;
        }
        for i in 0..n {
            degree[i + 1] += degree[i];
        }
        let offsets = degree.clone();
        let mut fill = degree;
        let m = offsets[n] as usize;
        let mut targets = vec![0u32; m];
        let mut lengths = vec![0f64; m];
        for (f, t, l) in directed() {
            let slot = fill[f as usize] as usize;
            targets[slot] = t;
            lengths[slot] = l;
            fill[f as usize] += 1;
        }
        Network {
            ids,
            pos,
            offsets,
            targets,
            lengths,
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Whether the network has no node.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// Number of directed arcs.
    pub fn arc_count(&self) -> usize {
        self.targets.len()
    }

    /// The id of node `v`.
    pub fn id(&self, v: u32) -> &Id {
        &self.ids[v as usize]
    }

    /// The position of node `v`.
    pub fn pos(&self, v: u32) -> Point {
        self.pos[v as usize]
    }

    /// The arcs leaving `v`: `(target, length)`.
    #[inline]
    pub fn out(&self, v: u32) -> impl Iterator<Item = (u32, f64)> + '_ {
        let (a, b) = (
            self.offsets[v as usize] as usize,
            self.offsets[v as usize + 1] as usize,
        );
        self.targets[a..b]
            .iter()
            .copied()
            .zip(self.lengths[a..b].iter().copied())
    }

    /// Every directed arc `(from, to, length)`.
    pub fn arcs(&self) -> impl Iterator<Item = (u32, u32, f64)> + '_ {
        (0..self.len() as u32).flat_map(move |v| self.out(v).map(move |(t, l)| (v, t, l)))
    }
}

/// An instance placed on a network: which network node each instance node stands on.
#[derive(Clone, Debug)]
pub struct Embedding {
    pub network: Shared<Network>,
    /// `node_of[i]` is the network node of instance node `i` (depot first).
    pub node_of: Vec<u32>,
    /// The grid map behind the network, when the instance is on one (for pictures).
    pub grid: Option<Shared<super::Grid>>,
}

impl Embedding {
    /// The embedding restricted to instance nodes `keep`.
    pub fn subset(&self, keep: &[usize]) -> Embedding {
        Embedding {
            network: self.network.clone(),
            node_of: keep.iter().map(|&i| self.node_of[i]).collect(),
            grid: self.grid.clone(),
        }
    }

    /// The network path (node indices, both ends included) a robot drives from instance node `i`
    /// to instance node `j`; `None` when there is none. Its arcs add up to the distance matrix's
    /// entry exactly (see [`super::distance_matrix`]).
    pub fn leg(&self, i: usize, j: usize) -> Option<Vec<u32>> {
        super::Search::new(&self.network).path(
            &self.network,
            self.node_of[i],
            self.node_of[j],
        )
    }

    /// The legs of a route through instance nodes `stops` (usually depot, sites, depot): one path
    /// per consecutive pair, empty where there is none. One search with early exit per leg,
    /// reusing its buffers, so a leg costs what it explores.
    pub fn legs(&self, stops: &[usize]) -> Vec<Vec<u32>> {
        let mut search = super::Search::new(&self.network);
        stops
            .windows(2)
            .map(|w| {
                search
                    .path(&self.network, self.node_of[w[0]], self.node_of[w[1]])
                    .unwrap_or_default()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_give_directed_arcs() {
        let ids = (0..3).map(Id::Num).collect();
        let pos = vec![Point::new(0.0, 0.0); 3];
        let arcs = [
            Arc {
                from: 0,
                to: 1,
                length: 1.0,
                status: ArcStatus::TwoWay,
            },
            Arc {
                from: 1,
                to: 2,
                length: 1.0,
                status: ArcStatus::OneWay,
            },
            Arc {
                from: 2,
                to: 0,
                length: 1.0,
                status: ArcStatus::Closed,
            },
        ];
        let net = Network::new(ids, pos, &arcs);
        assert_eq!(net.arc_count(), 3);
        assert_eq!(net.out(1).collect::<Vec<_>>(), vec![(0, 1.0), (2, 1.0)]);
        assert_eq!(net.out(2).count(), 0);
    }
}
