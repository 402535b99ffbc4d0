//! Network paths for the checker: the path a route gives is checked to be a path of the network
//! (from the depot's node back to it, along arcs that may be driven in that direction, through the
//! route's sites in order, as long as the route's distance); a route without one is expanded leg
//! by leg with shortest paths (seed paper, Section 2). Also counts the network nodes that more
//! than one robot's path uses.

use super::violation::{Figure, Violation};
use crate::graph::{Embedding, Network};
use crate::model::Id;
use std::collections::{HashMap, HashSet};

/// The network nodes by id.
pub(super) fn index(net: &Network) -> HashMap<Id, u32> {
    (0..net.len() as u32)
        .map(|v| (net.id(v).clone(), v))
        .collect()
}

/// Length of the shortest arc from `u` to `v`, if any.
fn arc(net: &Network, u: u32, v: u32) -> Option<f64> {
    net.out(u)
        .filter(|&(t, _)| t == v)
        .map(|(_, l)| l)
        .reduce(f64::min)
}

/// What a route states about its path.
pub(super) struct Stated<'a> {
    pub path: Option<&'a [Id]>,
    pub length: Option<f64>,
}

/// Checks a stated path; returns the path and its length, or the problem with it.
fn validate(
    e: &Embedding,
    ids: &HashMap<Id, u32>,
    stops: &[usize],
    path: &[Id],
) -> Result<(Vec<u32>, f64), String> {
    let net = &e.network;
    let nodes = path
        .iter()
        .map(|id| {
            ids.get(id)
                .copied()
                .ok_or_else(|| format!("node {id} is not in the network"))
        })
        .collect::<Result<Vec<u32>, String>>()?;
    let depot = e.node_of[0];
    if nodes.first() != Some(&depot) || nodes.last() != Some(&depot) {
        return Err(format!(
            "does not start and end at the depot's node {}",
            net.id(depot)
        ));
    }
    let mut length = 0.0;
    for w in nodes.windows(2) {
        length += arc(net, w[0], w[1])
            .ok_or_else(|| format!("no arc from {} to {}", net.id(w[0]), net.id(w[1])))?;
    }
    let mut at = 0;
    for &s in stops {
        let target = e.node_of[s];
        match nodes[at..].iter().position(|&v| v == target) {
            Some(k) => at += k,
            None => {
                return Err(format!(
                    "does not pass through node {} of the route's sites in order",
                    net.id(target)
                ));
            }
        }
    }
    Ok((nodes, length))
}

/// Shortest-path expansion of the route through `stops` (instance nodes, depot excluded).
fn expand(e: &Embedding, stops: &[usize]) -> Vec<u32> {
    let all: Vec<usize> = std::iter::once(0)
        .chain(stops.iter().copied())
        .chain([0])
        .collect();
    let mut path: Vec<u32> = vec![e.node_of[0]];
    for leg in e.legs(&all) {
        path.extend(leg.iter().skip(1));
    }
    path
}

/// The network path of one route: the stated one when it is valid (problems are pushed to
/// `out`), the shortest-path expansion otherwise.
pub(super) fn route_path(
    e: &Embedding,
    ids: &HashMap<Id, u32>,
    label: &str,
    stops: &[usize],
    distance: f64,
    stated: Stated,
    out: &mut Vec<Violation>,
) -> Vec<u32> {
    let Some(path) = stated.path else {
        return expand(e, stops);
    };
    match validate(e, ids, stops, path) {
        Ok((nodes, length)) => {
            if let Some(claimed) = stated.length
                && !super::same(claimed, length)
            {
                out.push(Violation::Mismatch {
                    what: format!("{label}.path_length"),
                    claimed: Figure::Number(claimed),
                    actual: Figure::Number(length),
                });
            }
            if !super::same(length, distance) {
                out.push(Violation::BadPath {
                    route: label.to_string(),
                    problem: format!(
                        "its length {length} differs from the route's distance {distance}"
                    ),
                });
            }
            nodes
        }
        Err(problem) => {
            out.push(Violation::BadPath {
                route: label.to_string(),
                problem,
            });
            expand(e, stops)
        }
    }
}

/// Network nodes other than the depot's that the paths of more than one route use.
pub(super) fn shared_nodes(e: &Embedding, paths: &[Vec<u32>]) -> usize {
    let depot = e.node_of[0];
    let mut user: HashMap<u32, usize> = HashMap::new();
    let mut shared: HashSet<u32> = HashSet::new();
    for (k, p) in paths.iter().enumerate() {
        for &v in p.iter().filter(|&&v| v != depot) {
            match user.get(&v) {
                None => {
                    user.insert(v, k);
                }
                Some(&u) if u != k => {
                    shared.insert(v);
                }
                Some(_) => {}
            }
        }
    }
    shared.len()
}
