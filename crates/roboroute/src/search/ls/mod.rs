//! The local search of HGS-CVRP (Vidal 2022, Section 4): granular neighbourhoods over each site's
//! nearest sites, first-improvement moves (relocate of one or two sites, also reversed; swaps
//! 1-1, 2-1, 2-2; 2-opt; 2-opt* in both forms; SWAP* between routes of overlapping polar sectors),
//! evaluated in O(1) from cached prefix data of each route (distance, task energy, reversal
//! cost, position), on the penalised cost of `Slot::cost`.
//!
//! Routes are doubly linked lists of nodes: sites keep their instance index, route `r` has a
//! start depot node `n + r` and an end depot node `n + R + r`. An applied move rewrites the one
//! or two routes it touches from scratch buffers (linear in their length, like the route update
//! that follows every move in HGS-CVRP), and `debug_assert`s that the predicted change of cost
//! equals the recomputed one.

use super::data::{Data, Penalty};

mod cost;
mod removal;
mod route;
mod run;

pub(crate) use removal::Removal;
pub(crate) use route::{ByChange, Node, Route, Sector};
#[cfg(test)]
pub(crate) use run::SPARSE_FROM;

/// Largest slots times nodes for which SWAP*'s insertion positions are cached.
pub(crate) const CACHE_MAX: usize = 1 << 22;

/// Most passes over the sites in one run of the local search.
const MAX_LOOPS: usize = 1000;

/// Moves must gain more than this to be applied (costs are integers or fixed point).
pub(crate) const EPS: f64 = 1e-5;

/// The local search's state, reused across calls (no allocation inside a call once warm).
pub(crate) struct Ls<'a> {
    pub d: &'a Data,
    pub pen: Penalty,
    pub makespan: bool,
    pub nodes: Vec<Node>,
    pub routes: Vec<Route>,
    near: Vec<Vec<u32>>,
    order: Vec<u32>,
    route_order: Vec<u32>,
    /// Each route's index in `route_order` (set at each run).
    route_pos: Vec<u32>,
    /// The routes from the last changed on (SWAP*'s pairs and `mark_changed` take the routes
    /// changed since a move count from it).
    recent: ByChange,
    /// SWAP* scratch: the routes a route must be paired with.
    pairs: Vec<u32>,
    pub moves: u64,
    pub(crate) improved: bool,
    empty_hint: usize,
    /// Routes with at least one site, and the most that moves and insertions may open up to
    /// (`usize::MAX`: no ceiling; see `ils`, which sets it for robots alike).
    used: usize,
    pub(crate) open_limit: usize,
    pub ba: Vec<u32>,
    pub bb: Vec<u32>,
    pub bc: Vec<u32>,
    /// Largest three route objectives (objective, route), for the makespan objective.
    top: [(f64, u32); 3],
    /// SWAP*'s three best insertion positions of each site into the other route.
    pub(crate) ins: Vec<[(i64, u32); 3]>,
    /// Cache of `ins` per (route, site), with the move count when computed (empty: no cache).
    pub(crate) cache: Vec<[(i64, u32); 3]>,
    pub(crate) cache_when: Vec<u64>,
    /// SWAP* scratch: the route inserted into as flat arrays.
    pub(crate) pb: super::swapstar::Flat,
    /// With `Crossings::Avoid`: moves may not add crossings between routes.
    pub(crate) guard: Option<super::uncross::Guard>,
    /// Incremental runs: the move count when the last run ended, and the loop stamp of the
    /// sites whose neighbourhood touches a route changed since the loop before.
    settled: u64,
    stamp: Vec<u64>,
    stamp_id: u64,
    /// The sites stamped by the last `mark_changed`.
    active: Vec<u32>,
    /// Under the guard, what removing a crossing is worth (0: nothing; see `Route::credit`).
    pub(crate) crossing_value: f64,
    /// Applied moves (for tests and benchmarks).
    pub applied: u64,
    /// Evaluated (u, v) pairs.
    pub evaluated: u64,
    /// Least gain that counts as an improvement: `EPS`, or more when the route costs are so
    /// large that rounding in a delta's sum exceeds it (see `refresh_eps`).
    pub(crate) eps: f64,
}

impl<'a> Ls<'a> {
    /// A local search over `d`'s slots.
    pub(crate) fn new(d: &'a Data, makespan: bool) -> Self {
        let (n, r) = (d.nodes, d.slots.len());
        let mut nodes = vec![Node::default(); n + 2 * r];
        for k in 0..r {
            nodes[n + k].route = k as u32;
            nodes[n + r + k].route = k as u32;
        }
        let near = symmetric_near(d);
        Ls {
            d,
            pen: d.initial_penalty(),
            makespan,
            nodes,
            routes: vec![Route::default(); r],
            near,
            order: (1..n as u32).collect(),
            route_order: (0..r as u32).collect(),
            route_pos: (0..r as u32).collect(),
            recent: ByChange::new(r),
            pairs: Vec::with_capacity(r),
            moves: 1,
            improved: false,
            empty_hint: 0,
            used: 0,
            open_limit: usize::MAX,
            ba: Vec::with_capacity(n),
            bb: Vec::with_capacity(n),
            bc: Vec::with_capacity(n),
            top: [(0.0, u32::MAX); 3],
            ins: vec![[(0, 0); 3]; n],
            cache: if r * n <= CACHE_MAX {
                vec![[(0, 0); 3]; r * n]
            } else {
                Vec::new()
            },
            cache_when: if r * n <= CACHE_MAX {
                vec![0; r * n]
            } else {
                Vec::new()
            },
            guard: None,
            crossing_value: 0.0,
            pb: Default::default(),
            settled: 0,
            stamp: vec![0; n],
            stamp_id: 0,
            active: Vec::with_capacity(n),
            applied: 0,
            evaluated: 0,
            eps: EPS,
        }
    }

    /// Instance node of LS node `a` (depot nodes are 0).
    #[inline(always)]
    pub(crate) fn site(&self, a: u32) -> usize {
        if (a as usize) < self.d.nodes {
            a as usize
        } else {
            0
        }
    }

    /// Distance between LS nodes.
    #[inline(always)]
    pub(crate) fn dd(&self, a: u32, b: u32) -> i64 {
        self.d.d(self.site(a), self.site(b))
    }

    /// Task energy of LS node `a` (of its instance node).
    #[inline(always)]
    pub(crate) fn t(&self, a: u32) -> f64 {
        self.d.task[self.site(a)]
    }

    /// Whether LS node `a` is a depot.
    #[inline(always)]
    pub(crate) fn is_depot(&self, a: u32) -> bool {
        a as usize >= self.d.nodes
    }

    /// Loads `routes` (one per slot).
    pub(crate) fn load(&mut self, routes: &[Vec<u32>]) {
        // The move counter only grows, so that cached insertions of earlier calls are stale.
        self.moves += 1;
        self.empty_hint = 0;
        let n = self.d.nodes;
        for (k, r) in self.routes.iter_mut().enumerate() {
            r.start = (n + k) as u32;
            r.end = (n + self.d.slots.len() + k) as u32;
        }
        for k in 0..self.routes.len() {
            let seq = routes.get(k).map(|v| v.as_slice()).unwrap_or(&[]);
            self.rewrite(k, seq);
            self.routes[k].tested_swapstar = 0;
            self.routes[k].credit = 0.0;
        }
        for nd in self.nodes.iter_mut() {
            nd.tested = 0;
        }
        self.update_top();
        self.refresh_eps();
    }

    /// Sets `eps` from the current costs. A delta sums a handful of route costs; with strict
    /// penalties and the makespan term these reach 1e14, where one rounding step (1e-2) exceeds
    /// `EPS`, and two moves that undo each other could both seem to gain (a cycle). 1e-12 of the
    /// total is some hundred rounding steps of the largest term and still far below one unit of
    /// an integral distance while the total stays under 1e12.
    fn refresh_eps(&mut self) {
        self.eps = EPS.max(1e-12 * self.total().abs());
    }

    /// Routes as site lists, one per slot.
    pub(crate) fn export(&self) -> Vec<Vec<u32>> {
        (0..self.routes.len())
            .map(|k| self.route_sites(k))
            .collect()
    }

    /// Sites of route `k` in order.
    pub(crate) fn route_sites(&self, k: usize) -> Vec<u32> {
        let mut out = Vec::with_capacity(self.routes[k].sites);
        let mut v = self.nodes[self.routes[k].start as usize].next;
        while v != self.routes[k].end {
            out.push(v);
            v = self.nodes[v as usize].next;
        }
        out
    }

    /// Copies the sites of route `k` into `buf`.
    pub(crate) fn collect(&self, k: usize, buf: &mut Vec<u32>) {
        buf.clear();
        let mut v = self.nodes[self.routes[k].start as usize].next;
        while v != self.routes[k].end {
            buf.push(v);
            v = self.nodes[v as usize].next;
        }
    }

    /// Makes route `k` visit `seq` and recomputes its cached data.
    pub(crate) fn rewrite(&mut self, k: usize, seq: &[u32]) {
        let (start, end) = (self.routes[k].start, self.routes[k].end);
        let mut prev = start;
        let (mut dist, mut task, mut rev) = (0i64, 0.0f64, 0i64);
        let mut sector = Sector::default();
        self.nodes[start as usize] = Node {
            site: 0,
            route: k as u32,
            tested: self.nodes[start as usize].tested,
            ..Default::default()
        };
        for (i, &s) in seq.iter().enumerate() {
            let (a, b) = (self.nodes[prev as usize].site as usize, s as usize);
            dist += self.d.d(a, b);
            rev += self.d.d(b, a) - self.d.d(a, b);
            task += self.d.task[b];
            let nd = &mut self.nodes[s as usize];
            nd.site = s;
            nd.prev = prev;
            nd.route = k as u32;
            nd.pos = i as u32 + 1;
            nd.cum_dist = dist;
            nd.cum_task = task;
            nd.cum_rev = rev;
            self.nodes[prev as usize].next = s;
            let ang = self.d.angle[b];
            if i == 0 {
                sector = Sector {
                    start: ang,
                    end: ang,
                };
            } else {
                sector.extend(ang);
            }
            prev = s;
        }
        let last = self.nodes[prev as usize].site as usize;
        dist += self.d.d(last, 0);
        rev += self.d.d(0, last) - self.d.d(last, 0);
        self.nodes[prev as usize].next = end;
        let e = &mut self.nodes[end as usize];
        *e = Node {
            site: 0,
            prev,
            route: k as u32,
            pos: seq.len() as u32 + 1,
            cum_dist: dist,
            cum_task: task,
            cum_rev: rev,
            ..Default::default()
        };
        if seq.is_empty() {
            self.nodes[start as usize].next = end;
            self.nodes[end as usize] = Node {
                prev: start,
                route: k as u32,
                pos: 1,
                ..Default::default()
            };
            dist = 0;
            self.empty_hint = self.empty_hint.min(k);
        }
        let slot = &self.d.slots[k];
        let pcost = slot.cost(&self.pen, dist, task, seq.len());
        let r = &mut self.routes[k];
        self.used = self.used + usize::from(!seq.is_empty()) - usize::from(r.sites > 0);
        r.sites = seq.len();
        r.dist = dist;
        r.task = task;
        r.pcost = pcost;
        r.penalty = pcost - (slot.weight * dist) as f64;
        r.modified = self.moves;
        r.sector = sector;
        self.recent.touch(k);
    }

    /// The routes modified after move count `since`, the last changed first.
    pub(crate) fn changed_since(&self, since: u64) -> impl Iterator<Item = usize> + '_ {
        self.recent.since(&self.routes, since)
    }

    /// Number of routes with at least one site.
    pub(crate) fn used(&self) -> usize {
        self.used
    }

    /// The first empty route, if any and if the routes used are below `open_limit` (so that
    /// no move or insertion opens a route beyond the ceiling).
    pub(crate) fn first_empty(&mut self) -> Option<usize> {
        if self.used >= self.open_limit {
            return None;
        }
        while self.empty_hint < self.routes.len() {
            if self.routes[self.empty_hint].sites == 0 {
                return Some(self.empty_hint);
            }
            self.empty_hint += 1;
        }
        None
    }

    /// Rewrites routes `a` (from `ba`) and `b` (from `bb`, when `b != a`) and checks the
    /// predicted change `delta`.
    pub(crate) fn commit(&mut self, a: usize, b: usize, delta: f64, what: &str) -> bool {
        if self.guard.is_some() && !self.guard_allows(a, b, delta) {
            return false;
        }
        let before = if cfg!(debug_assertions) {
            self.total()
        } else {
            0.0
        };
        self.moves += 1;
        self.applied += 1;
        self.improved = true;
        let ba = std::mem::take(&mut self.ba);
        self.rewrite(a, &ba);
        self.ba = ba;
        if b != a {
            let bb = std::mem::take(&mut self.bb);
            self.rewrite(b, &bb);
            self.bb = bb;
        }
        self.update_top();
        if cfg!(debug_assertions) {
            self.check();
            let after = self.total();
            let tol = 1e-6 * before.abs().max(1.0);
            debug_assert!(
                (after - before - delta).abs() <= tol,
                "{what}: delta {delta} but cost went {before} -> {after}"
            );
        }
        let _ = (delta, what);
        true
    }

    /// Prices every route under `pen`.
    pub(crate) fn set_penalty(&mut self, pen: Penalty) {
        if self.pen != pen {
            self.pen = pen;
            for k in 0..self.routes.len() {
                let r = self.routes[k];
                let slot = &self.d.slots[k];
                let pc = slot.cost(&pen, r.dist, r.task, r.sites);
                self.routes[k].pcost = pc;
                self.routes[k].penalty = pc - (slot.weight * r.dist) as f64;
            }
            self.refresh_eps();
        }
    }
}

/// Each site's neighbours, made symmetric (if `j` is near `i`, `i` is near `j`), as HGS-CVRP.
fn symmetric_near(d: &Data) -> Vec<Vec<u32>> {
    let mut out: Vec<Vec<u32>> = d.near.clone();
    for (i, l) in d.near.iter().enumerate() {
        for &j in l {
            out[j as usize].push(i as u32);
        }
    }
    for l in out.iter_mut() {
        l.sort_unstable();
        l.dedup();
    }
    out
}
