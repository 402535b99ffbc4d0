//! The planning model: the depot, the sites, the fleet of robots and the distances between them.
//!
//! Node index 0 is always the depot; indices `1..=n` are the sites, in input order. Every solver,
//! the checker and every format speak of nodes by these indices and translate to the input's own
//! ids (`Id`) only at the edges. The energy model is the seed paper's (Section 3): a robot that
//! visits sites `S` along a route of length `d` spends `sum(E_i, i in S) + alpha * d`.

mod distance;
mod fleet;

pub use distance::{Convention, Distances};
pub use fleet::{Fleet, LimitBroken, MAX_ROBOTS, Robot, TOLERANCE};

use std::fmt;

/// A point on the plane (map or instance coordinates).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

impl Point {
    pub fn new(x: f64, y: f64) -> Self {
        Point { x, y }
    }

    /// Euclidean distance to `other`.
    pub fn dist(&self, other: &Point) -> f64 {
        ((self.x - other.x).powi(2) + (self.y - other.y).powi(2)).sqrt()
    }
}

/// The id of a depot, site, robot or network node as the input spells it: a number (CVRPLIB node
/// numbers, JSON numbers) or a name (JSON strings).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Id {
    Num(u64),
    Name(String),
}

impl fmt::Display for Id {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Id::Num(n) => write!(f, "{n}"),
            Id::Name(s) => f.write_str(s),
        }
    }
}

/// A depot or a site.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub id: Id,
    /// Position on the plane, when the input gives one (explicit-matrix instances may not).
    pub pos: Option<Point>,
    /// Task energy `E_i` spent at the node (0 for the depot).
    pub task_energy: f64,
}

/// Why a site is left out of a plan.
#[derive(Clone, Debug, PartialEq)]
pub enum Reason {
    /// No path leads from the depot to the site and back.
    Unreachable,
    /// Even alone on a route no robot can serve the site; the text names the limit.
    NoRobotCanServe(String),
    /// Every robot of a fixed fleet is full.
    FleetFull,
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::Unreachable => f.write_str("unreachable"),
            Reason::NoRobotCanServe(why) => write!(f, "no robot can serve it: {why}"),
            Reason::FleetFull => f.write_str("every robot is full"),
        }
    }
}

/// A site of the input that the instance does not plan, with the reason.
#[derive(Clone, Debug, PartialEq)]
pub struct Excluded {
    pub id: Id,
    pub reason: Reason,
}

/// A planning instance: depot (node 0), sites (nodes 1..=n), fleet and distances.
#[derive(Clone, Debug)]
pub struct Instance {
    pub name: String,
    /// `nodes[0]` is the depot.
    pub nodes: Vec<Node>,
    pub fleet: Fleet,
    pub dist: Distances,
    /// Input sites that cannot be planned at all (for example unreachable on the network).
    pub excluded: Vec<Excluded>,
    /// For instances on a network: the network node behind each instance node, and the network,
    /// so that a route can be expanded to the arcs a robot drives.
    pub network: Option<crate::graph::Embedding>,
}

impl Instance {
    /// Number of sites (the depot excluded).
    pub fn n_sites(&self) -> usize {
        self.nodes.len() - 1
    }

    /// Distance from node `i` to node `j`.
    #[inline]
    pub fn d(&self, i: usize, j: usize) -> f64 {
        self.dist.get(i, j)
    }

    /// Task energy of node `i`.
    #[inline]
    pub fn task(&self, i: usize) -> f64 {
        self.nodes[i].task_energy
    }

    /// Whether every node has a position (crossings and pictures need one).
    pub fn has_positions(&self) -> bool {
        self.nodes.iter().all(|n| n.pos.is_some())
    }

    /// Length of the route depot -> `sites` -> depot.
    pub fn route_distance(&self, sites: &[usize]) -> f64 {
        let mut prev = 0;
        let mut total = 0.0;
        for &s in sites {
            total += self.d(prev, s);
            prev = s;
        }
        if sites.is_empty() {
            0.0
        } else {
            total + self.d(prev, 0)
        }
    }

    /// Sum of the task energy over `sites`.
    pub fn route_task(&self, sites: &[usize]) -> f64 {
        sites.iter().map(|&s| self.task(s)).sum()
    }

    /// A copy of the instance without the sites whose node indices are in `drop` (sorted or not);
    /// they move to `excluded` with the given reasons.
    pub fn without(&self, drop: &[(usize, Reason)]) -> Instance {
        if drop.is_empty() {
            return self.clone();
        }
        let mut gone = vec![false; self.nodes.len()];
        drop.iter().for_each(|(i, _)| gone[*i] = true);
        let keep: Vec<usize> = (0..self.nodes.len()).filter(|&i| !gone[i]).collect();
        self.subset(&keep, drop)
    }

    /// A copy of the instance with the nodes `keep` only, in that order (`keep[0]` becomes the
    /// depot, so it should be 0): node `k` of the copy is node `keep[k]` of this one. The sites
    /// of `drop` move to `excluded` with the given reasons.
    pub fn subset(&self, keep: &[usize], drop: &[(usize, Reason)]) -> Instance {
        let mut excluded = self.excluded.clone();
        excluded.extend(drop.iter().map(|(i, reason)| Excluded {
            id: self.nodes[*i].id.clone(),
            reason: reason.clone(),
        }));
        Instance {
            name: self.name.clone(),
            nodes: keep.iter().map(|&i| self.nodes[i].clone()).collect(),
            fleet: self.fleet.clone(),
            dist: self.dist.subset(keep),
            excluded,
            network: self.network.as_ref().map(|e| e.subset(keep)),
        }
    }

    /// Index of the node with input id `id`.
    pub fn index_of(&self, id: &Id) -> Option<usize> {
        self.nodes.iter().position(|n| &n.id == id)
    }
}
