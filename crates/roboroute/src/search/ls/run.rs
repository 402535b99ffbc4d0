//! The loop of the local search (HGS-CVRP, Vidal 2022, Section 4): sites in random order, each
//! with its granular neighbours, every move tried in turn with first improvement, SWAP* between
//! routes of overlapping sectors, until a pass applies no move; after a ruin and recreate only
//! the pairs in changed routes are tested (and beyond 2000 sites only the sites near them are
//! visited, see `SPARSE_FROM`).

use super::super::data::Penalty;
use super::super::rng::Rng;
use super::{Ls, MAX_LOOPS};

/// Number of sites from which an incremental run of the local search (after a ruin and
/// recreate) visits only the sites it must test instead of scanning all of them in a new
/// random order, whose cost grows with the sites while a step changes a few routes: `solve
/// Ghent1.vrp --iterations 8000` (10,000 sites) takes 13.0 s against 14.9 s. Below, the order
/// of every run is HGS-CVRP's.
pub(crate) const SPARSE_FROM: usize = 2000;

/// Moves applied by the local search after which it asks its stop, whatever the visits since.
const STOP_MOVES: u64 = 8;

impl Ls<'_> {
    /// Runs the local search to a local optimum (or until `stop` says so) under `pen`.
    pub(crate) fn run(&mut self, rng: &mut Rng, pen: Penalty, stop: &mut dyn FnMut() -> bool) {
        self.run_from(rng, pen, true, stop);
    }

    /// Repairs routes beyond their limits, as HGS-CVRP does: local searches under `pen` times
    /// each of `factors` in turn, until the routes are feasible or `stop` says so. The
    /// penalties are `pen` afterwards.
    pub(crate) fn repair(
        &mut self,
        rng: &mut Rng,
        pen: Penalty,
        factors: &[f64],
        stop: &mut dyn FnMut() -> bool,
    ) {
        for &f in factors {
            if self.feasible() || stop() {
                break;
            }
            self.run(rng, pen.times(f), stop);
        }
        self.set_penalty(pen);
    }

    /// The local search; with `full` false, even its first loop tests only pairs in routes
    /// changed since the site was last tested (after a ruin and recreate of a local optimum).
    pub(crate) fn run_from(
        &mut self,
        rng: &mut Rng,
        pen: Penalty,
        full: bool,
        stop: &mut dyn FnMut() -> bool,
    ) {
        self.set_penalty(pen);
        // On large instances an incremental run visits only the stamped sites, in an order
        // shuffled per loop, instead of shuffling and scanning every site (see `SPARSE_FROM`).
        let sparse = !full && self.order.len() >= SPARSE_FROM;
        if !sparse {
            rng.shuffle(&mut self.order);
        }
        rng.shuffle(&mut self.route_order);
        for (i, &k) in self.route_order.iter().enumerate() {
            self.route_pos[k as usize] = i as u32;
        }
        if !sparse {
            for i in 1..self.near.len() {
                if rng.below(20) == 0 {
                    self.shuffle_near(rng, i);
                }
            }
        }
        let mut loop_id = if full { 0 } else { 1 };
        let mut done = false;
        let mut ticks = 0u32;
        let mut checked = self.moves;
        let mut since = self.settled;
        while !done {
            // Every applied move lowers the penalised cost by more than `eps`, so the loops end;
            // the bound guards against a cycle should a guard's crossing credit ever disagree
            // with the counts (debug builds assert that it is never reached).
            done = loop_id > 1;
            self.improved = false;
            if !full {
                // Only sites in or near a route changed since the last loop can have a move
                // to test (neighbour lists are symmetric).
                self.mark_changed(since);
                since = self.moves;
            }
            if sparse {
                let mut active = std::mem::take(&mut self.active);
                rng.shuffle(&mut active);
                // Every visited site's neighbours in a new order. The scan of every site
                // shuffles one list in twenty at each run (above), which renews a list between
                // two visits of its site almost always; one in twenty of the visited sites'
                // lists would keep most of them as they were (XXL at 60 s, seeds 1 and 2:
                // 14.45% and 14.23% above the best-known costs, against 13.95% and 14.29%).
                if loop_id == 1 {
                    for &u in &active {
                        self.shuffle_near(rng, u as usize);
                    }
                }
                self.active = active;
            }
            let visits = if sparse {
                self.active.len()
            } else {
                self.order.len()
            };
            for oi in 0..visits {
                let u = if sparse {
                    self.active[oi]
                } else {
                    self.order[oi]
                };
                if !full && self.stamp[u as usize] != self.stamp_id {
                    continue;
                }
                // `stop` every 64 visits, or sooner after `STOP_MOVES` applied moves: a move
                // rewrites its routes, and on a plan beyond the limits with a route of 20,000
                // sites (`solve Flanders2.vrp --robots 50 --objective makespan`, whose start
                // put the sweep's unserved sites on one route) 64 visits applied 1,900 moves
                // in 0.5 s.
                ticks += 1;
                if ticks.is_multiple_of(64) || self.moves >= checked + STOP_MOVES {
                    checked = self.moves;
                    if stop() {
                        return;
                    }
                }
                let last = self.nodes[u as usize].tested;
                self.nodes[u as usize].tested = self.moves;
                let nl = self.near[u as usize].len();
                let mut rm = self.removal_of(u);
                for vi in 0..nl {
                    let v = self.near[u as usize][vi];
                    let (ru, rv) = (
                        self.nodes[u as usize].route as usize,
                        self.nodes[v as usize].route as usize,
                    );
                    if loop_id == 0 || self.routes[ru].modified.max(self.routes[rv].modified) > last
                    {
                        self.evaluated += 1;
                        if self.pair_moves(&rm, v) {
                            rm = self.removal_of(u);
                            continue;
                        }
                        let pv = self.nodes[v as usize].prev;
                        if pv == self.routes[rv].start && self.depot_moves(&rm, pv) {
                            rm = self.removal_of(u);
                            continue;
                        }
                    }
                }
                if loop_id > 0
                    && let Some(e) = self.first_empty()
                {
                    let depot = self.routes[e].start;
                    self.empty_moves(&rm, depot);
                }
            }
            for ri in 0..self.route_order.len() {
                if ri.is_multiple_of(16) && stop() {
                    return;
                }
                let a = self.route_order[ri] as usize;
                let last = self.routes[a].tested_swapstar;
                self.routes[a].tested_swapstar = self.moves;
                if self.swap_star_pairs(a, last, loop_id == 0, stop) {
                    // Stopped among `a`'s pairs: `a` is not tested since `last`.
                    self.routes[a].tested_swapstar = last;
                    return;
                }
            }
            debug_assert!(
                !self.improved || loop_id < MAX_LOOPS,
                "the local search cycles"
            );
            if self.improved && loop_id < MAX_LOOPS {
                done = false;
            }
            loop_id += 1;
        }
        self.settled = self.moves;
    }

    /// SWAP* between route `a`, last tested at move count `last`, and the routes after it in
    /// `route_order` order: every pair when `all` or once `a` is modified after `last`, else
    /// only the routes modified after `last` (the others cannot pass the test), found from the
    /// routes by last modification. The same pairs in the same order as testing every pair.
    /// `stop` is asked before each pair it tests, and whether it said stop is returned: on long
    /// routes one route's pairs took more than a second (Ghent1 with 50 robots, whose plans
    /// beyond the limits have routes of hundreds of sites, ended 1.4 s after a 5 s limit).
    fn swap_star_pairs(
        &mut self,
        a: usize,
        last: u64,
        all: bool,
        stop: &mut dyn FnMut() -> bool,
    ) -> bool {
        let m = self.route_order.len();
        // Whether `stop` said stop before the pair (a, b) was tested.
        let mut test = |ls: &mut Self, b: usize| {
            let (ra, rb) = (&ls.routes[a], &ls.routes[b]);
            if ra.sites > 0
                && rb.sites > 0
                && a < b
                && (all || ra.modified.max(rb.modified) > last)
                && ra.sector.overlap(&rb.sector)
            {
                if stop() {
                    return true;
                }
                ls.swap_star(a, b);
            }
            false
        };
        let mut from = 0;
        if !all && self.routes[a].modified <= last {
            let mut pairs = std::mem::take(&mut self.pairs);
            pairs.clear();
            pairs.extend(self.recent.since(&self.routes, last).map(|b| b as u32));
            debug_assert_eq!(
                pairs.len(),
                (0..m).filter(|&b| self.routes[b].modified > last).count(),
                "the routes by last modification miss a route"
            );
            pairs.sort_unstable_by_key(|&b| self.route_pos[b as usize]);
            let mut i = 0;
            // Until `a` is modified (by a SWAP* move with a listed route), only listed routes.
            while i < pairs.len() && self.routes[a].modified <= last {
                let b = pairs[i] as usize;
                from = self.route_pos[b] as usize + 1;
                if test(self, b) {
                    self.pairs = pairs;
                    return true;
                }
                i += 1;
            }
            let done = self.routes[a].modified <= last;
            self.pairs = pairs;
            if done {
                return false;
            }
        }
        for rj in from..m {
            let b = self.route_order[rj] as usize;
            if test(self, b) {
                return true;
            }
        }
        false
    }

    /// Stamps the sites of routes modified after move count `since` and their neighbours, and
    /// lists them in `active`.
    pub(super) fn mark_changed(&mut self, since: u64) {
        self.stamp_id += 1;
        self.active.clear();
        for k in self.recent.since(&self.routes, since) {
            let mut v = self.nodes[self.routes[k].start as usize].next;
            while v != self.routes[k].end {
                for w in std::iter::once(v).chain(self.near[v as usize].iter().copied()) {
                    if self.stamp[w as usize] != self.stamp_id {
                        self.stamp[w as usize] = self.stamp_id;
                        self.active.push(w);
                    }
                }
                v = self.nodes[v as usize].next;
            }
        }
    }

    /// Shuffles site `u`'s neighbour list (HGS-CVRP's variety of move order from run to run).
    fn shuffle_near(&mut self, rng: &mut Rng, u: usize) {
        let mut l = std::mem::take(&mut self.near[u]);
        rng.shuffle(&mut l);
        self.near[u] = l;
    }
}
