//! Networks: sparse graphs of nodes and arcs (two-way, one-way or closed) on which robots drive,
//! and the shortest paths between the depot and the sites on them (the seed paper's Section 2:
//! Dijkstra's algorithm turns a sparse network into a complete, possibly asymmetric, distance
//! matrix).

mod dijkstra;
mod network;

pub use dijkstra::{ShortestPaths, dijkstra};
pub use network::{Arc, ArcStatus, Embedding, Network};
