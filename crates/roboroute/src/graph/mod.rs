//! Networks: sparse graphs of nodes and arcs (two-way, one-way or closed) on which robots drive,
//! grid maps turned into networks, and the shortest paths between the depot and the sites on
//! them (the seed paper's Section 2: Dijkstra's algorithm turns a sparse network into a
//! complete, possibly asymmetric, distance matrix).

mod buckets;
mod conflicts;
mod dijkstra;
mod grid;
mod matrix;
mod network;
mod radix_heap;
mod turns;

/// Random walks on grids, for tests of the planner's and the checker's conflict counts.
#[cfg(test)]
pub(crate) use conflicts::tests::walk as random_walk;
pub use conflicts::{Occupancy, Saved, conflicts};
pub use dijkstra::{ShortestPaths, dijkstra};
pub use grid::{Cell, Connectivity, Grid, GridNetwork, cell_id};
pub use matrix::{Search, distance_matrix, is_symmetric};
pub use network::{Arc, ArcStatus, Embedding, Network};
pub use radix_heap::RadixHeap;
pub use turns::{arcs_cross, side};
