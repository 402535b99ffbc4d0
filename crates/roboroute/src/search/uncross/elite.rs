//! Crossing-free plans as first-class members of the search under `Crossings::Avoid`.
//!
//! `Elite` keeps the cheapest distinct crossing-free solutions found. During the genetic search
//! feasible local optima that could join the elite are repaired (within a share of the time):
//! a local search under the crossing `Guard` that is also paid for each crossing it removes
//! (`Ls::set_crossing_value`), `untangle` (keeping the limits, then under strict penalties),
//! and the plain guarded local search; a crossing-free result joins the elite. `finish` then
//! spends the rest of the budget inside the crossing-free plans: mostly ruin and recreate of
//! members (`ruin`) followed by the guarded local search, sometimes an offspring of two
//! members (ordered crossover of their giant tours, Split and the penalised local search, as
//! HGS-CVRP, Vidal 2022) that is then repaired.

use super::super::Keeper;
use super::super::clock::Clock;
use super::super::data::{Data, Penalty};
use super::super::hgs::ox;
use super::super::individual::Indiv;
use super::super::ls::Ls;
use super::super::rng::Rng;
use super::super::split::split;
use super::{Geo, Guard, untangle, untangle_with};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Number of crossing-free solutions kept.
const ELITE_SIZE: usize = 10;

/// Share of the final steps that ruin and recreate a member (the others cross two members).
const PERTURB_SHARE: usize = 90;

/// Largest share of the time (under a time limit) spent on repairs during the genetic search.
const REPAIR_SHARE: f64 = 0.3;

/// What removing a crossing is worth to the first local search of a repair, in average edge
/// costs of the solution.
const CROSSING_VALUE: f64 = 3.0;

/// Steps of the final crossing-free search per offspring of the genetic search, under an
/// iteration limit (a time limit gives it the rest of the time instead).
const FINISH_SHARE: f64 = 1.0;
/// Most sites at which an iteration-limited run repairs the plans with crossings that the
/// iterated local search offers (`sparse`). Beyond, such a repair of a plan with hundreds of
/// crossings took most of the run for little: `solve NAME.vrp --iterations N --seed 1`
/// (`avoid`), Leuven1 (3000 sites, N = 6000) 41.5 s of CPU and 236312 with them against 12.6 s
/// and 232732 without, Ghent1 (10,000 sites, N = 12000) 385 s and 607612 against 89 s and
/// 613522 (a 60 s time limit gives 587000-591000).
pub(crate) const SPARSE_MAX_SITES: usize = 2000;

/// The crossing-free elite and the tools to grow it.
pub(crate) struct Elite<'a> {
    data: &'a Data,
    geo: Geo,
    ls: Ls<'a>,
    /// The guard, kept here while the local search runs without it.
    guard: Option<Guard>,
    rng: Rng,
    strict: Penalty,
    makespan: bool,
    /// Members, cheapest first.
    pub members: Vec<Indiv>,
    /// Time after which repairs stop (with the stop flag).
    pub deadline: Option<Instant>,
    /// Whether a time limit shapes the run (else the deadline, if any, is only a hard stop of
    /// an iteration-limited run, and nothing may depend on time).
    pub timed: bool,
    pub stop: Option<Arc<AtomicBool>>,
    /// When the elite was made, and the time its repairs took.
    born: Instant,
    spent: Duration,
    /// Repairs tried and repairs that gave a crossing-free solution.
    pub tried: u64,
    pub gained: u64,
    /// Without a deadline, repair only the 1st, 2nd, 4th, 8th... solution with crossings
    /// offered (`offered` counts them): a bound that keeps iteration-limited runs deterministic.
    /// Set for the iterated local search, whose steps each improve on a large instance early
    /// on, and each repair costs about a second on X-n801-k40.
    pub sparse: bool,
    offered: u64,
}

impl<'a> Elite<'a> {
    pub(crate) fn new(data: &'a Data, geo: Geo, makespan: bool, seed: u64) -> Self {
        let mut ls = Ls::new(data, makespan);
        ls.guard = Some(Guard::new(geo.clone()));
        Elite {
            data,
            geo,
            ls,
            guard: None,
            rng: Rng::new(seed ^ 0x5eed),
            strict: data.initial_penalty().times(1e4),
            makespan,
            members: Vec::new(),
            deadline: None,
            timed: false,
            stop: None,
            born: Instant::now(),
            spent: Duration::ZERO,
            tried: 0,
            gained: 0,
            sparse: false,
            offered: 0,
        }
    }

    fn out_of_time(&self) -> bool {
        self.stop
            .as_ref()
            .is_some_and(|s| s.load(Ordering::Relaxed))
            || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether a solution of cost `objective` could join the elite.
    fn admits(&self, objective: f64) -> bool {
        self.members.len() < ELITE_SIZE
            || self
                .members
                .last()
                .is_some_and(|w| objective < w.cost.objective)
    }

    /// Adds a crossing-free feasible solution unless a member has the same cost.
    fn insert(&mut self, indiv: Indiv) {
        let c = indiv.cost.objective;
        if !self.admits(c) || self.members.iter().any(|m| m.cost.objective == c) {
            return;
        }
        let at = self.members.partition_point(|m| m.cost.objective < c);
        self.members.insert(at, indiv);
        self.members.truncate(ELITE_SIZE);
    }

    /// The cheapest member.
    pub(crate) fn best(&self) -> Option<&Indiv> {
        self.members.first()
    }

    /// Whether no two routes cross.
    fn crossing_free(&self, routes: &[Vec<u32>]) -> bool {
        self.geo.crossing_free(routes)
    }

    /// Offers a solution of the search: a feasible one that could join the elite is untangled
    /// and improved under the guard; `known`: whether the routes cross nothing, when the caller
    /// has asked already (it is not asked again). Returns the cheapest member when it changed.
    pub(crate) fn offer_known(&mut self, indiv: &Indiv, known: Option<bool>) -> Option<Indiv> {
        if !indiv.cost.feasible || !self.admits(indiv.cost.objective) {
            return None;
        }
        let before = self.best().map(|b| b.cost.objective);
        let free = known.unwrap_or_else(|| self.crossing_free(&indiv.routes));
        debug_assert_eq!(free, self.crossing_free(&indiv.routes), "known wrongly");
        if free {
            self.insert(indiv.clone());
        } else if !self.out_of_time() && self.repair_due() {
            let t = Instant::now();
            let mut routes = indiv.routes.clone();
            self.repair(&mut routes);
            self.spent += t.elapsed();
        }
        let after = self.best()?;
        (before != Some(after.cost.objective)).then(|| after.clone())
    }

    /// Takes its deadline from `clock`, and whether a time limit shapes the run.
    pub(crate) fn budget_from(&mut self, clock: &Clock) {
        (self.deadline, self.timed) = (clock.deadline(), clock.limit.is_some());
    }

    /// Whether the solution with crossings now offered is to be repaired: within the repairs'
    /// share of the time under a time limit; without one, every time, or with `sparse` the 1st,
    /// 2nd, 4th, 8th... time up to `SPARSE_MAX_SITES` sites and never beyond.
    fn repair_due(&mut self) -> bool {
        self.offered += 1;
        if self.timed {
            self.spent.as_secs_f64() <= REPAIR_SHARE * self.born.elapsed().as_secs_f64()
        } else if self.sparse {
            self.data.sites() <= SPARSE_MAX_SITES && self.offered.is_power_of_two()
        } else {
            true
        }
    }

    /// The stop test of the local search and the untangling: the deadline or the stop flag.
    fn stopper(&self) -> impl FnMut() -> bool + use<> {
        let (deadline, flag) = (self.deadline, self.stop.clone());
        move || {
            flag.as_ref().is_some_and(|s| s.load(Ordering::Relaxed))
                || deadline.is_some_and(|d| Instant::now() >= d)
        }
    }

    /// Untangles feasible `routes` and improves them under the guard; true when the result
    /// joined the elite.
    fn repair(&mut self, routes: &mut [Vec<u32>]) -> bool {
        self.tried += 1;
        let mut stop = self.stopper();
        let (geo, strict) = (&self.geo, self.strict);
        if fewer_crossings(geo, &mut self.ls, routes, strict, &mut self.rng, &mut stop) > 0
            && untangle_with(geo, self.data, routes, Some(&strict), &mut stop) > 0
        {
            return false;
        }
        self.ls.load(routes);
        self.ls.run(&mut self.rng, self.strict, &mut stop);
        let mut out = Indiv::new(self.data, &self.strict, self.ls.export(), self.makespan);
        if !out.cost.feasible {
            out = Indiv::new(self.data, &self.strict, routes.to_vec(), self.makespan);
        }
        if !out.cost.feasible
            || !self.crossing_free(&out.routes)
            || !self.admits(out.cost.objective)
        {
            return false;
        }
        self.gained += 1;
        self.insert(out);
        true
    }

    /// The guarded local search from crossing-free `routes`; the result joins the elite.
    fn improve(&mut self, routes: &mut [Vec<u32>]) {
        let mut stop = self.stopper();
        self.ls.load(routes);
        self.ls.run(&mut self.rng, self.strict, &mut stop);
        let out = Indiv::new(self.data, &self.strict, self.ls.export(), self.makespan);
        if out.cost.feasible && self.crossing_free(&out.routes) {
            self.insert(out);
        }
    }

    /// Ruin and recreate of a member (the cheaper of two drawn), then the guarded local search.
    fn perturb(&mut self) {
        let n = self.members.len();
        if n == 0 {
            return;
        }
        let i = self.rng.below(n).min(self.rng.below(n));
        let mut routes = self.members[i].routes.clone();
        let count = 5 + self.rng.below(11).min(self.data.sites() / 4);
        if !super::ruin::ruin_recreate(&self.geo, self.data, &mut routes, &mut self.rng, count) {
            return;
        }
        let mut stop = self.stopper();
        self.ls.load(&routes);
        self.ls.run(&mut self.rng, self.strict, &mut stop);
        let mut out = Indiv::new(self.data, &self.strict, self.ls.export(), self.makespan);
        if !out.cost.feasible {
            out = Indiv::new(self.data, &self.strict, routes, self.makespan);
        }
        if out.cost.feasible && self.crossing_free(&out.routes) {
            self.insert(out);
        }
    }

    /// One offspring of two members: crossover, Split, the penalised local search (and a
    /// stricter one when the result breaks a limit), then the repair.
    fn offspring(&mut self, pen: Penalty) {
        let n = self.members.len();
        if n == 0 {
            return;
        }
        let pick = |rng: &mut Rng| {
            let (a, b) = (rng.below(n), rng.below(n));
            a.min(b)
        };
        let (a, b) = (pick(&mut self.rng), pick(&mut self.rng));
        let child = ox(&self.members[a].tour, &self.members[b].tour, &mut self.rng);
        let routes = split(self.data, &pen, &child, self.data.slots.len());
        self.guard = self.ls.guard.take();
        let mut stop = self.stopper();
        self.ls.load(&routes);
        self.ls.run(&mut self.rng, pen, &mut stop);
        let mut routes = self.ls.export();
        let mut cost = Indiv::new(self.data, &pen, routes.clone(), self.makespan).cost;
        if !cost.feasible {
            self.ls.run(&mut self.rng, pen.times(10.0), &mut stop);
            routes = self.ls.export();
            cost = Indiv::new(self.data, &pen, routes.clone(), self.makespan).cost;
        }
        self.ls.guard = self.guard.take();
        if cost.feasible && self.admits(cost.objective) {
            if self.crossing_free(&routes) {
                let indiv = Indiv::new(self.data, &self.strict, routes, self.makespan);
                self.insert(indiv);
            } else {
                self.repair(&mut routes);
            }
        }
    }
}

/// Brings the crossings of feasible `routes` down, keeping every limit: the guarded local search
/// `ls` paid for each crossing it removes, under the `strict` penalties (its result kept when it
/// keeps the limits), then `untangle`. Returns the crossings left.
pub(crate) fn fewer_crossings(
    geo: &Geo,
    ls: &mut Ls,
    routes: &mut [Vec<u32>],
    strict: Penalty,
    rng: &mut Rng,
    stop: &mut dyn FnMut() -> bool,
) -> usize {
    let data = ls.d;
    let cost = Indiv::new(data, &strict, routes.to_vec(), ls.makespan).cost;
    let edge = cost.objective / (data.sites() + cost.routes).max(1) as f64;
    ls.load(routes);
    ls.set_crossing_value(CROSSING_VALUE * edge);
    ls.run(rng, strict, stop);
    ls.set_crossing_value(0.0);
    let paid = ls.export();
    if Indiv::new(data, &strict, paid.clone(), ls.makespan)
        .cost
        .feasible
    {
        routes.clone_from_slice(&paid);
    }
    untangle(geo, data, routes, stop)
}

/// The solution to return under `Crossings::Avoid`: the cheapest crossing-free one after the
/// repair of the best plans found and the search inside the crossing-free plans for the rest
/// of the budget.
pub(crate) fn finish(
    data: &Data,
    keep: &mut Keeper,
    clock: &mut Clock,
    iterations: Option<u64>,
) -> Option<Indiv> {
    let Some(mut elite) = keep.elite.take() else {
        return keep.best.clone();
    };
    if keep
        .best
        .as_ref()
        .is_some_and(|b| elite.crossing_free(&b.routes))
    {
        return keep.best.clone();
    }
    elite.budget_from(clock);
    // The cheapest crossing-free plan under the guarded local search first (on large instances
    // often all there is time for), then the repair of the cheapest plans found.
    if let Some(b) = elite.best() {
        let mut routes = b.routes.clone();
        elite.improve(&mut routes);
    }
    // Beyond `SPARSE_MAX_SITES` an iteration-limited run does not untangle the best plan with
    // crossings either: on Ghent1 that took 45 s and gave no plan below the sweep's.
    let untangle_best = elite.timed || data.sites() <= SPARSE_MAX_SITES;
    let best = keep.best.iter().filter(|_| untangle_best);
    for indiv in best.chain(keep.crossfree.iter()) {
        if indiv.cost.feasible {
            let mut routes = indiv.routes.clone();
            elite.repair(&mut routes);
        }
    }
    let budget = iterations.map(|n| (n as f64 * FINISH_SHARE).ceil() as u64);
    let pen = data.initial_penalty();
    let mut done = 0u64;
    loop {
        let spent = budget.is_some_and(|b| done >= b);
        // An elite still empty after the repairs stays empty (its steps start from members):
        // the time goes to what follows, the search for the fewest crossings.
        if elite.out_of_time()
            || spent
            || (budget.is_none() && clock.limit.is_none())
            || elite.members.is_empty()
        {
            break;
        }
        if elite.rng.below(100) < PERTURB_SHARE {
            elite.perturb();
        } else {
            elite.offspring(pen);
        }
        done += 1;
        take_best(&elite, keep);
        clock.follow(keep);
        clock.report(false);
    }
    take_best(&elite, keep);
    keep.crossfree.clone().or_else(|| keep.best.clone())
}

/// Makes the elite's cheapest member the keeper's crossing-free solution when it is cheaper.
fn take_best(elite: &Elite, keep: &mut Keeper) {
    if let Some(b) = elite.best()
        && keep
            .crossfree
            .as_ref()
            .is_none_or(|c| b.cost.objective < c.cost.objective)
    {
        keep.set_crossfree(b.clone());
    }
}
