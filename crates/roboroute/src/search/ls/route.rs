//! The records of the local search's linked routes: a node (a site or a route's depot end) with
//! its cached prefix data (HGS-CVRP's, Vidal 2022, Section 4: distance, task energy, reversal
//! cost, position), a route with its totals and penalised cost, a route's polar sector
//! (HGS-CVRP's `CircleSector`, for SWAP*'s pairs of routes), and the routes in order of their
//! last change.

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

/// The end of `ByChange`'s list.
const NONE: u32 = u32::MAX;

/// The routes from the last changed on, as a doubly linked list over route indices: the local
/// search finds the routes changed since a move count without a scan of every route slot (900
/// of them on 20,000 sites).
#[derive(Clone, Debug)]
pub(crate) struct ByChange {
    next: Vec<u32>,
    prev: Vec<u32>,
    first: u32,
}

impl ByChange {
    /// Routes `0..m`, in index order.
    pub(super) fn new(m: usize) -> Self {
        let m32 = m as u32;
        ByChange {
            next: (1..=m32).map(|k| if k == m32 { NONE } else { k }).collect(),
            prev: (0..m32).map(|k| k.checked_sub(1).unwrap_or(NONE)).collect(),
            first: if m == 0 { NONE } else { 0 },
        }
    }

    /// Route `k` was just changed: to the front.
    pub(super) fn touch(&mut self, k: usize) {
        let k32 = k as u32;
        if self.first == k32 {
            return;
        }
        let (n, p) = (self.next[k], self.prev[k]);
        if p != NONE {
            self.next[p as usize] = n;
        }
        if n != NONE {
            self.prev[n as usize] = p;
        }
        self.next[k] = self.first;
        self.prev[k] = NONE;
        if self.first != NONE {
            self.prev[self.first as usize] = k32;
        }
        self.first = k32;
    }

    /// The routes of `routes` modified after move count `since`, the last changed first (their
    /// `modified` stamps fall along the list, since every change moves its route to the front).
    pub(super) fn since<'r>(
        &'r self,
        routes: &'r [Route],
        since: u64,
    ) -> impl Iterator<Item = usize> + 'r {
        let mut k = self.first;
        std::iter::from_fn(move || {
            (k != NONE && routes[k as usize].modified > since).then(|| {
                let at = k as usize;
                k = self.next[at];
                at
            })
        })
    }
}
