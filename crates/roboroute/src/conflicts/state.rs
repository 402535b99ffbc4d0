//! The plan the conflict phase improves: routes, their distances and paths (in a
//! `graph::Occupancy`), the moves' test (limits, price bound, key) and the kicks between
//! descents.

use super::{legs::Legs, moves};
use crate::graph::Occupancy;
use crate::model::{Instance, Robot};

/// Crossings, shared nodes and total distance of a plan: less is better, in this order.
pub(super) type Key = (usize, usize, f64);

/// Whether `a` is better than `b`.
pub(super) fn better(a: Key, b: Key) -> bool {
    (a.0, a.1) < (b.0, b.1) || ((a.0, a.1) == (b.0, b.1) && a.2 < b.2 - 1e-9 * b.2.max(1.0))
}

/// A small deterministic generator (splitmix64) for the kicks.
pub(super) struct Rng(pub u64);

impl Rng {
    pub(super) fn below(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) % n.max(1) as u64) as usize
    }
}

/// The plan being improved.
pub(super) struct State<'a> {
    pub inst: &'a Instance,
    pub robots: Vec<Robot>,
    pub routes: Vec<Vec<usize>>,
    pub dist: Vec<f64>,
    pub occ: Occupancy<'a>,
    pub legs: Legs<'a>,
    /// Whether each route crosses or shares a node with another.
    pub troubled: Vec<bool>,
    /// Most total distance allowed.
    pub bound: f64,
    /// With `makespan`: most distance of one route allowed.
    pub longest: f64,
    pub makespan: bool,
}

impl State<'_> {
    pub(super) fn total(&self) -> f64 {
        self.dist.iter().sum()
    }

    pub(super) fn key(&self) -> Key {
        (self.occ.crossings(), self.occ.shared_nodes(), self.total())
    }

    fn refresh(&mut self) {
        self.troubled = (0..self.routes.len())
            .map(|r| self.occ.in_conflict(r))
            .collect();
    }

    /// Makes `routes` the plan.
    pub(super) fn load(&mut self, routes: &[Vec<usize>]) {
        for (r, sites) in routes.iter().enumerate() {
            if self.routes[r] != *sites || self.occ.path(r).is_empty() != sites.is_empty() {
                let path = self.legs.route(sites);
                self.occ.set(r, path);
                self.dist[r] = self.inst.route_distance(sites);
                self.routes[r] = sites.clone();
            }
        }
        self.refresh();
    }

    /// The new total distance of `m` when every route it changes keeps its robot's limits (and
    /// the makespan bound) and the total keeps the price bound.
    fn admissible(&self, m: &moves::Move) -> Option<f64> {
        let mut total = self.total();
        for (r, sites) in m {
            let d = self.inst.route_distance(sites);
            let task = self.inst.route_task(sites);
            if !self.robots[*r].fits(sites.len(), task, d) || (self.makespan && d > self.longest) {
                return None;
            }
            total += d - self.dist[*r];
        }
        (total <= self.bound).then_some(total)
    }

    fn apply(&mut self, m: &moves::Move) {
        for (r, sites) in m {
            let path = self.legs.route(sites);
            self.occ.set(*r, path);
            self.dist[*r] = self.inst.route_distance(sites);
        }
    }

    /// Applies `m` if it is admissible and lowers the key; returns whether.
    pub(super) fn attempt(&mut self, m: &moves::Move) -> bool {
        let Some(total) = self.admissible(m) else {
            return false;
        };
        let before = self.key();
        // Routes in no conflict can only gain some: only a shorter plan may then be better.
        if total >= before.2 && !m.iter().any(|(r, _)| self.troubled[*r]) {
            return false;
        }
        let old: Vec<(crate::graph::Saved, f64)> = m
            .iter()
            .map(|(r, _)| (self.occ.save(*r), self.dist[*r]))
            .collect();
        self.apply(m);
        if better(self.key(), before) {
            for (r, sites) in m {
                self.routes[*r] = sites.clone();
            }
            self.refresh();
            return true;
        }
        for ((saved, d), (r, _)) in old.into_iter().zip(m) {
            self.occ.restore(saved);
            self.dist[*r] = d;
        }
        false
    }

    /// Applies one admissible move, whatever it does to the key, for a site of a route that
    /// crosses another (or else is in conflict) and one of its `near` sites; returns whether one
    /// was found, marking the routes it changes in `focus`.
    pub(super) fn kick(
        &mut self,
        near: &[Vec<usize>],
        at: &moves::Places,
        rng: &mut Rng,
        focus: &mut [bool],
    ) -> bool {
        // Routes that cross another first: crossings weigh most.
        let mut troubled: Vec<usize> = (0..self.routes.len())
            .filter(|&r| self.occ.crossings_of(r) > 0 && !self.routes[r].is_empty())
            .collect();
        if troubled.is_empty() {
            troubled = (0..self.routes.len())
                .filter(|&r| self.troubled[r] && !self.routes[r].is_empty())
                .collect();
        }
        for _ in 0..20 {
            let Some(&r) = troubled.get(rng.below(troubled.len())) else {
                return false;
            };
            let u = self.routes[r][rng.below(self.routes[r].len())];
            // `v` may be a site on no route (unassigned), which no move can take.
            let Some(&v) = near[u]
                .get(rng.below(near[u].len()))
                .filter(|&&v| at[v].0 != usize::MAX)
            else {
                continue;
            };
            let all = moves::moves(&self.routes, at, u, v);
            let Some(m) = all.get(rng.below(all.len())) else {
                continue;
            };
            if self.admissible(m).is_some() {
                self.apply(m);
                for (r, sites) in m {
                    self.routes[*r] = sites.clone();
                    focus[*r] = true;
                }
                self.refresh();
                return true;
            }
        }
        false
    }
}
