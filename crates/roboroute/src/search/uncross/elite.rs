//! Crossing-free plans as first-class members of the search under `Crossings::Avoid`.
//!
//! `Elite` keeps the cheapest distinct crossing-free solutions found. During the genetic search
//! every feasible local optimum cheaper than the elite's worst member is untangled
//! (`untangle`) and improved by the local search under the crossing `Guard`, and joins the elite
//! when it comes out crossing free. `finish` then spends the rest of the budget on a small
//! genetic search over the elite itself: ordered crossover of two members' giant tours, Split,
//! the penalised local search, untangling and the guarded local search (the scheme of HGS-CVRP,
//! Vidal 2022, restricted to crossing-free parents).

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

/// Largest share of the time (under a time limit) spent on repairs during the genetic search.
const REPAIR_SHARE: f64 = 0.3;

/// Offspring of the final crossing-free search per offspring of the genetic search, under an
/// iteration limit (a time limit gives it the rest of the time instead).
const FINISH_SHARE: f64 = 0.15 / 0.85;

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
    pub stop: Option<Arc<AtomicBool>>,
    /// When the elite was made, and the time its repairs took.
    born: Instant,
    spent: Duration,
    /// Repairs tried and repairs that gave a crossing-free solution.
    pub tried: u64,
    pub gained: u64,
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
            stop: None,
            born: Instant::now(),
            spent: Duration::ZERO,
            tried: 0,
            gained: 0,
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

    /// Crossings between the routes.
    fn crossings(&self, routes: &[Vec<u32>]) -> usize {
        let mut n = 0;
        for a in 0..routes.len() {
            for b in a + 1..routes.len() {
                n += self.geo.pair(&routes[a], &routes[b]);
            }
        }
        n
    }

    /// Offers a solution of the search: a feasible one that could join the elite is untangled
    /// and improved under the guard. Returns the cheapest member when it changed.
    pub(crate) fn offer(&mut self, indiv: &Indiv) -> Option<Indiv> {
        if !indiv.cost.feasible || !self.admits(indiv.cost.objective) {
            return None;
        }
        let before = self.best().map(|b| b.cost.objective);
        if std::env::var_os("RR_DEBUG2").is_some() {
            eprintln!(
                "offer {} x{}",
                indiv.cost.objective,
                self.crossings(&indiv.routes)
            );
        }
        if self.crossings(&indiv.routes) == 0 {
            self.insert(indiv.clone());
        } else if !self.out_of_time()
            && (self.deadline.is_none()
                || self.spent.as_secs_f64() <= REPAIR_SHARE * self.born.elapsed().as_secs_f64())
        {
            let t = Instant::now();
            let mut routes = indiv.routes.clone();
            self.repair(&mut routes);
            self.spent += t.elapsed();
        }
        let after = self.best()?;
        (before != Some(after.cost.objective)).then(|| after.clone())
    }

    /// Untangles feasible `routes` and improves them under the guard; true when the result
    /// joined the elite.
    fn repair(&mut self, routes: &mut [Vec<u32>]) -> bool {
        self.tried += 1;
        let deadline = self.deadline;
        let flag = self.stop.clone();
        let mut stop = || {
            flag.as_ref().is_some_and(|s| s.load(Ordering::Relaxed))
                || deadline.is_some_and(|d| Instant::now() >= d)
        };
        let t0 = Instant::now();
        let x0 = self.crossings(routes);
        let l1 = untangle(&self.geo, self.data, routes, &mut stop);
        let t1 = t0.elapsed();
        if std::env::var_os("RR_DEBUG3").is_some() {
            eprintln!("untangle {x0} -> {l1} in {t1:?}");
        }
        if l1 > 0 && untangle_with(&self.geo, self.data, routes, Some(&self.strict), &mut stop) > 0
        {
            return false;
        }
        self.ls.load(routes);
        let t2 = Instant::now();
        let (ap, ev) = (self.ls.applied, self.ls.evaluated);
        self.ls.run(&mut self.rng, self.strict, &mut stop);
        if std::env::var_os("RR_DEBUG3").is_some() {
            eprintln!(
                "   total untangle {:?} ls {:?} applied {} evaluated {} guard {:?}",
                t2 - t0,
                t2.elapsed(),
                self.ls.applied - ap,
                self.ls.evaluated - ev,
                self.ls.guard.as_ref().map(|g| (g.calls, g.refused))
            );
        }
        let mut out = Indiv::new(self.data, &self.strict, self.ls.export(), self.makespan);
        if !out.cost.feasible {
            out = Indiv::new(self.data, &self.strict, routes.to_vec(), self.makespan);
        }
        if !out.cost.feasible || self.crossings(&out.routes) > 0 || !self.admits(out.cost.objective)
        {
            return false;
        }
        self.gained += 1;
        self.insert(out);
        true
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
        let deadline = self.deadline;
        let flag = self.stop.clone();
        let mut stop = || {
            flag.as_ref().is_some_and(|s| s.load(Ordering::Relaxed))
                || deadline.is_some_and(|d| Instant::now() >= d)
        };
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
            if self.crossings(&routes) == 0 {
                let indiv = Indiv::new(self.data, &self.strict, routes, self.makespan);
                self.insert(indiv);
            } else {
                self.repair(&mut routes);
            }
        }
    }
}

/// The solution to return under `Crossings::Avoid`: the cheapest crossing-free one after
/// untangling and guarded improvement of the best plans found and a genetic search over the
/// crossing-free elite for the rest of the budget.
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
        .is_some_and(|b| elite.crossings(&b.routes) == 0)
    {
        return keep.best.clone();
    }
    elite.deadline = clock.deadline();
    if std::env::var_os("RR_DEBUG").is_some() {
        eprintln!(
            "before finish: tried {} gained {} best {:?}",
            elite.tried,
            elite.gained,
            elite.best().map(|b| b.cost.objective)
        );
    }
    for indiv in keep.best.iter().chain(keep.crossfree.iter()) {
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
        if elite.out_of_time() || spent || (budget.is_none() && clock.limit.is_none()) {
            break;
        }
        elite.offspring(pen);
        done += 1;
        clock.report(false);
    }
    if std::env::var_os("RR_DEBUG").is_some() {
        eprintln!(
            "elite tried {} gained {} offspring {} members {:?} best {:?}",
            elite.tried,
            elite.gained,
            done,
            elite
                .members
                .iter()
                .map(|m| m.cost.objective)
                .collect::<Vec<_>>(),
            keep.best.as_ref().map(|b| b.cost.objective)
        );
    }
    if let Some(b) = elite.best()
        && keep
            .crossfree
            .as_ref()
            .is_none_or(|c| b.cost.objective < c.cost.objective)
    {
        keep.crossfree = Some(b.clone());
    }
    keep.crossfree.clone().or_else(|| keep.best.clone())
}
