//! The records of the local search's linked routes: a node (a site or a route's depot end) with
//! its cached prefix data (HGS-CVRP's, Vidal 2022, Section 4: distance, task energy, reversal
//! cost, position), a route with its totals and penalised cost, and a route's polar sector
//! (HGS-CVRP's `CircleSector`, for SWAP*'s pairs of routes).

#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Node {
    /// Instance node (0 for a depot).
    pub site: u32,
    pub next: u32,
    pub prev: u32,
    pub route: u32,
    /// Number of sites up to and including this node (0 at the start depot).
    pub pos: u32,
    pub cum_task: f64,
    pub cum_dist: i64,
    /// Extra cost of driving the path from the start depot to this node backwards.
    pub cum_rev: i64,
    /// Value of the move counter when the node was last tested as `u`.
    pub tested: u64,
    /// Distance change of removing this node (SWAP*).
    pub removal: i64,
}

/// A polar sector [start, end] of angles in [0, 65536) (HGS-CVRP's `CircleSector`).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Sector {
    pub start: i32,
    pub end: i32,
}

#[inline]
fn pmod(i: i32) -> i32 {
    i.rem_euclid(65536)
}

impl Sector {
    pub(super) fn enclosed(&self, a: i32) -> bool {
        pmod(a - self.start) <= pmod(self.end - self.start)
    }
    pub(super) fn extend(&mut self, a: i32) {
        if !self.enclosed(a) {
            if pmod(a - self.end) <= pmod(self.start - a) {
                self.end = a;
            } else {
                self.start = a;
            }
        }
    }
    pub(crate) fn overlap(&self, o: &Sector) -> bool {
        pmod(o.start - self.start) <= pmod(self.end - self.start)
            || pmod(self.start - o.start) <= pmod(o.end - o.start)
    }
}

#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Route {
    pub start: u32,
    pub end: u32,
    pub sites: usize,
    pub dist: i64,
    pub task: f64,
    /// Penalised cost of the route.
    pub pcost: f64,
    /// Penalty part of `pcost` (what the route would save by becoming feasible).
    pub penalty: f64,
    pub modified: u64,
    pub tested_swapstar: u64,
    pub sector: Sector,
    /// The most a move of this route can earn by removing crossings (`Ls::crossing_value`
    /// times the route's crossings; 0 without the guard). Kept here, beside `pcost`, so that
    /// the move filters read no other cache line.
    pub credit: f64,
}
