//! A mission's network (`network.nodes`, `network.arcs`) and the instance whose distances are
//! shortest paths on it (seed paper, Section 3, initialisation step iii).

use super::{IdSpec, NetworkSpec, StatusSpec, finite, nonneg};
use crate::error::{Error, Result};
use crate::graph::{Arc, ArcStatus, Embedding, Network};
use crate::model::{Distances, Excluded, Fleet, Id, Instance, Node, Point, Reason};
use std::collections::HashMap;
use std::sync::Arc as Shared;

/// The network of a mission, and the index of its nodes by id; errors name the field.
pub(super) fn build_network(net: &NetworkSpec, file: &str) -> Result<(Network, HashMap<Id, u32>)> {
    let mut index = HashMap::new();
    let mut ids = Vec::new();
    let mut pos = Vec::new();
    for (k, n) in net.nodes.iter().enumerate() {
        let id = Id::from(&n.id);
        if index.insert(id.clone(), k as u32).is_some() {
            return Err(Error::input(
                file,
                format!("network.nodes[{k}].id: `{id}` is used twice"),
            ));
        }
        ids.push(id);
        pos.push(Point::new(
            finite(file, format!("network.nodes[{k}].x"), n.x)?,
            finite(file, format!("network.nodes[{k}].y"), n.y)?,
        ));
    }
    let mut arcs = Vec::new();
    for (k, a) in net.arcs.iter().enumerate() {
        let end = |f: &str, id: &IdSpec| -> Result<u32> {
            let id = Id::from(id);
            index.get(&id).copied().ok_or_else(|| {
                Error::input(file, format!("network.arcs[{k}].{f}: `{id}` is not a node"))
            })
        };
        let (from, to) = (end("from", &a.from)?, end("to", &a.to)?);
        let length = match a.length {
            Some(l) => nonneg(file, format!("network.arcs[{k}].length"), l)?,
            None => pos[from as usize].dist(&pos[to as usize]),
        };
        let status = match a.status {
            StatusSpec::TwoWay => ArcStatus::TwoWay,
            StatusSpec::OneWay => ArcStatus::OneWay,
            StatusSpec::Closed => ArcStatus::Closed,
        };
        arcs.push(Arc {
            from,
            to,
            length,
            status,
        });
    }
    Ok((Network::new(ids, pos, &arcs), index))
}

/// An instance whose distances are shortest paths on `network` between the instance nodes
/// (`node_of[i]` is the network node of instance node `i`, the depot first). One Dijkstra per
/// terminal, in parallel; sites that cannot be reached from the depot and back are excluded.
pub fn on_network(
    name: String,
    nodes: Vec<Node>,
    fleet: Fleet,
    network: Shared<Network>,
    node_of: Vec<u32>,
) -> Instance {
    let t = node_of.len();
    let d = crate::graph::distance_matrix(&network, &node_of);
    let full = Instance {
        name,
        nodes,
        fleet,
        dist: Distances::Matrix { n: t, d },
        excluded: Vec::<Excluded>::new(),
        network: Some(Embedding {
            network,
            node_of,
            grid: None,
        }),
    };
    let unreachable: Vec<(usize, Reason)> = (1..t)
        .filter(|&i| !(full.d(0, i).is_finite() && full.d(i, 0).is_finite()))
        .map(|i| (i, Reason::Unreachable))
        .collect();
    full.without(&unreachable)
}
