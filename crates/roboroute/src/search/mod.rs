//! The improvement search behind `--method best` on the seed paper's energy model: from 100
//! sites (`ILS_MIN`) an iterated local search by ruin and recreate (`ils`: SISR's removal,
//! simulated annealing, the granular local search on what changed), below that and for the
//! makespan objective a hybrid genetic search in the family of HGS-CVRP (Vidal 2022). Both
//! share the local search of HGS-CVRP.
//!
//! The search minimises `sum_k alpha_k * d_k` (total energy less the constant task energy; pure
//! distance when every robot has the same rate), or under `Objective::Makespan` the longest route
//! first. Every robot's limits (energy with reserve, sites, distance) are penalised during the
//! search with adaptive weights, and the returned plan keeps them whenever a plan that keeps them
//! was found; a fixed fleet that cannot serve every site leaves the rest unassigned
//! (`Reason::FleetFull`). With `Crossings::Avoid` the cheapest crossing-free plan found is
//! returned whenever one was found (see `uncross`).
//!
//! Modules: `data` (fixed-point distances, neighbours, slots), `split`, `individual`, `ls` with
//! `moves` and `swapstar` (the local search), `population`, `hgs` (the genetic loop), `ils`
//! (ruin and recreate), `uncross`
//! (crossing-free plans), `repair` (limits on exact measures), `clock` (budget and status).
//!
//! Budget: `time_limit` and/or `iterations` (offspring after the initial population, or ruin and
//! recreate steps of `ils`); with
//! neither, `default_time_limit` (one second per 50 sites, between 1 and 60 seconds).

mod clock;
mod data;
mod grid;
mod hgs;
mod ils;
mod individual;
mod ls;
mod moves;
mod population;
mod repair;
mod rng;
mod split;
mod step;
mod swapstar;
#[cfg(test)]
mod tests;
mod uncross;

use crate::model::{Instance, Point};
use crate::plan::{Plan, Route};
use individual::Indiv;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// Whether the returned plan must avoid crossings between robots' routes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crossings {
    Avoid,
    Allow,
}

/// What the search minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Objective {
    /// Total energy.
    Energy,
    /// The longest route first, then total energy.
    Makespan,
}

/// Limits and settings of one search run.
#[derive(Clone, Debug)]
pub struct Params {
    pub seed: u64,
    pub time_limit: Option<std::time::Duration>,
    pub iterations: Option<u64>,
    pub crossings: Crossings,
    pub objective: Objective,
    pub stop: Option<Arc<AtomicBool>>,
}

/// How a search is going, for progress displays.
#[derive(Clone, Debug)]
pub struct Status {
    pub elapsed: Duration,
    pub iterations: u64,
    /// Fraction of the budget (time or iterations) spent, in `[0, 1]`.
    pub fraction: f64,
    /// Cost of the best feasible plan so far (total energy; total distance when no robot spends
    /// travel energy).
    pub best: Option<f64>,
}

/// Share of a time limit that the genetic search gets under `Crossings::Avoid`: half up to 300
/// sites, rising to 85% at 1000 sites (large instances need the genetic search's time more).
fn avoid_search_share(sites: usize) -> f64 {
    (0.5 + 0.35 * (sites as f64 - 300.0) / 700.0).clamp(0.5, 0.85)
}

/// Share of the budget that the iterated local search gets under `Crossings::Avoid` before it
/// goes on among crossing-free plans only. Small: on large instances the best plans found with
/// crossings are too tangled to repair (hundreds of crossings on X-n1001-k43), and the
/// crossing-free ruin and recreate gains more from the time. Measured at 30 s on X-n153-k22,
/// X-n303-k21, X-n401-k29 and X-n701-k44 (`bench --crossings avoid`): mean gap 6.97% with
/// shares (0.3, 0.45), 5.77% with (0.1, 0.15), 5.45% with (0.02, 0.03).
const AVOID_ILS_SHARE: f64 = 0.05;

/// Under `Crossings::Avoid` on large instances, the fraction of the budget by which the repair
/// of the best plans ends.
const AVOID_REPAIR_UNTIL: f64 = 0.08;

/// Under `Crossings::Avoid` below `ILS_MIN` sites (energy objective), the fraction of the budget
/// by which the crossing-free elite's search ends; the crossing-free ruin and recreate gets the
/// rest. Measured at 2 s (`bench --crossings avoid`, seeds 1-3): the price of crossing-free
/// plans on the E instances below 100 sites fell from 1.06% to 0.95% on average, on A (seed 1)
/// from 2.71% to 2.57%.
const AVOID_FINISH_UNTIL: f64 = 0.6;

/// Largest number of sites for which the search also starts from the savings and sweep plans.
const SAVINGS_MAX: usize = 2000;

/// Number of sites from which the search is the iterated local search (`ils`) rather than the
/// genetic search (under the energy objective). Measured at 30 s on X-n153-k22 .. X-n1001-k43
/// (`bench`), the iterated local search is ahead from here on; below, on the A and E sets at
/// 1-2 s, the two are level.
const ILS_MIN: usize = 100;

/// Number of granular neighbours of each site.
const GRANULAR: usize = 20;

/// The time limit used when neither a time nor an iteration limit is given: one second per 50
/// sites, at least 1 and at most 60 seconds.
pub fn default_time_limit(sites: usize) -> Duration {
    Duration::from_secs_f64((sites as f64 / 50.0).clamp(1.0, 60.0))
}

/// Runs the search on `inst`, from `initial` when given.
///
/// ```
/// use roboroute::{formats, search};
/// let text = r#"{"depot": {"id": 0, "x": 0, "y": 0},
///   "sites": [{"id": 1, "x": 3, "y": 4, "task_energy": 5}, {"id": 2, "x": -3, "y": 4, "task_energy": 5},
///             {"id": 3, "x": 3, "y": -4, "task_energy": 5}],
///   "robots": [{"capacity": 100}]}"#;
/// let inst = formats::load_text(text, "m.json", None, &Default::default()).unwrap();
/// let params = search::Params { seed: 1, time_limit: None, iterations: Some(50),
///     crossings: search::Crossings::Avoid, objective: search::Objective::Energy, stop: None };
/// let plan = search::run(&inst, &params, None, &mut |_| {});
/// assert!(roboroute::plan::Report::new(&inst, &plan).feasible);
/// ```
pub fn run(
    inst: &Instance,
    params: &Params,
    initial: Option<&Plan>,
    observer: &mut dyn FnMut(&Status),
) -> Plan {
    let n = inst.n_sites();
    if n == 0 {
        return Plan::default();
    }
    let limit = match (params.time_limit, params.iterations) {
        (None, None) => Some(default_time_limit(n)),
        (t, _) => t,
    };
    let mut clock = clock::Clock::new(limit, params.iterations, params.stop.clone(), observer);
    let probe = data::Data::new(inst, 1, 0);
    let polar = polar_tour(inst);
    let slots = slot_count(inst, &probe, &polar);
    let data = data::Data::new(inst, slots, GRANULAR);
    let makespan = params.objective == Objective::Makespan;
    let pen = data.initial_penalty();
    let mut seeds = Vec::new();
    if let Some(p) = initial {
        seeds.push(from_plan(&data, p));
    }
    // The sweep seed with prohibitive penalties: feasible whenever the slots allow it. Its routes
    // lie in disjoint sectors, so crossings come only from sites at equal angles, which the
    // untangling removes.
    let mut sweep = split::split(&data, &pen.times(1e6), &polar, slots);
    let avoid = params.crossings == Crossings::Avoid && inst.has_positions();
    if avoid && let Some(geo) = uncross::Geo::new(inst) {
        uncross::untangle(&geo, &data, &mut sweep, &mut || clock.out_of_time());
    }
    seeds.push(sweep.clone());
    let mut keep = Keeper::new(inst, &data, avoid, makespan);
    if avoid && let Some(geo) = uncross::Geo::new(inst) {
        let mut elite = uncross::Elite::new(&data, geo, makespan, params.seed);
        (elite.deadline, elite.stop) = (clock.deadline(), params.stop.clone());
        keep.elite = Some(elite);
    }
    use hgs::Sink;
    keep.offer(&Indiv::new(&data, &pen, sweep, makespan));
    // Clarke-Wright savings: a better start than random tours on large instances.
    if n <= SAVINGS_MAX {
        seeds.push(from_plan(&data, &crate::construct::savings(inst)));
    }
    // Gillett-Miller sweep: crossing-free on the plane, the fallback of `Crossings::Avoid`.
    if avoid && n <= SAVINGS_MAX {
        let routes = from_plan(&data, &crate::construct::sweep(inst));
        keep.offer(&Indiv::new(&data, &pen, routes.clone(), makespan));
        seeds.push(routes);
    }
    let settings = hgs::Settings {
        sizes: Default::default(),
        makespan,
    };
    let large = n >= ILS_MIN && !makespan;
    if avoid {
        // The search gets a share of the budget; the crossing-free finish the rest.
        let share = if large {
            AVOID_ILS_SHARE
        } else {
            avoid_search_share(n)
        };
        clock.limit = limit.map(|l| l.mul_f64(share));
        if large {
            clock.iterations = params.iterations.map(|i| (i as f64 * share) as u64);
        }
        if let Some(e) = keep.elite.as_mut() {
            (e.deadline, e.stop) = (clock.deadline(), params.stop.clone());
        }
    }
    if large {
        ils::run(&data, &seeds, &mut clock, &mut keep, params.seed);
    } else {
        hgs::run(&data, &settings, &seeds, &mut clock, &mut keep, params.seed);
    }
    clock.limit = limit;
    clock.iterations = params.iterations;
    let chosen = if avoid {
        // The repair of the best plans and the crossing-free elite get time up to
        // `AVOID_REPAIR_UNTIL` (large instances) or `AVOID_FINISH_UNTIL`, the crossing-free ruin
        // and recreate the rest (energy objective; with only an iteration limit below
        // `ILS_MIN` sites the elite's finish uses the iterations, deterministically).
        let until = if large {
            AVOID_REPAIR_UNTIL
        } else {
            AVOID_FINISH_UNTIL
        };
        if !makespan {
            clock.limit = limit.map(|l| l.mul_f64(until));
        }
        let finish_iterations = if large { None } else { params.iterations };
        let mut chosen = uncross::finish(&data, &mut keep, &mut clock, finish_iterations);
        clock.limit = limit;
        if !makespan
            && (large || limit.is_some())
            && let (Some(geo), Some(start)) = (uncross::Geo::new(inst), keep.crossfree.clone())
        {
            // Ruin and recreate among crossing-free plans, from the cheapest one found.
            ils::run_crossfree(
                &data,
                &geo,
                start.routes,
                &mut clock,
                &mut keep,
                params.seed,
            );
            chosen = keep.crossfree.clone();
        }
        chosen
    } else {
        keep.best.clone()
    };
    let chosen = chosen
        .or_else(|| keep.best.clone())
        .or_else(|| keep.any.clone());
    clock.report(true);
    to_plan(inst, &data, chosen)
}

/// Sites in polar order around the depot, starting after the widest empty angle (index order
/// without positions).
fn polar_tour(inst: &Instance) -> Vec<u32> {
    let n = inst.n_sites();
    if !inst.has_positions() {
        return (1..=n as u32).collect();
    }
    let o = inst.nodes[0].pos.unwrap_or(Point::new(0.0, 0.0));
    let mut a: Vec<(f64, f64, u32)> = (1..=n)
        .map(|i| {
            let p = inst.nodes[i].pos.unwrap_or(o);
            (crate::geometry::polar_angle(o, p), o.dist(&p), i as u32)
        })
        .collect();
    a.sort_by(|x, y| {
        x.0.total_cmp(&y.0)
            .then(x.1.total_cmp(&y.1))
            .then(x.2.cmp(&y.2))
    });
    let mut start = 0;
    let mut widest = -1.0;
    for i in 0..n {
        let prev = if i == 0 {
            a[n - 1].0 - std::f64::consts::TAU
        } else {
            a[i - 1].0
        };
        if a[i].0 - prev > widest {
            widest = a[i].0 - prev;
            start = i;
        }
    }
    a.rotate_left(start);
    a.into_iter().map(|x| x.2).collect()
}

/// Route slots: the fleet's size, or for an unlimited fleet enough for any sensible plan.
fn slot_count(inst: &Instance, probe: &data::Data, polar: &[u32]) -> usize {
    let n = inst.n_sites();
    if let Some(m) = inst.fleet.size() {
        return m.max(1);
    }
    let r = &inst.fleet.listed()[0];
    let total: f64 = (1..=n).map(|i| inst.task(i)).sum();
    let by_energy = if r.usable() > 0.0 {
        (total / r.usable()).ceil() as usize
    } else {
        n
    };
    let by_sites = r.max_sites.map_or(1, |m| n.div_ceil(m.max(1)));
    let lb = by_energy.max(by_sites).max(1);
    let greedy = split::split(probe, &probe.initial_penalty().times(1e6), polar, n)
        .iter()
        .filter(|r| !r.is_empty())
        .count();
    (lb * 13 / 10 + 3).max(greedy + 2).min(n)
}

/// A plan's routes as one site list per slot (robot `k` in slot `k` for a fixed fleet); sites it
/// leaves out go to the cheapest position.
fn from_plan(data: &data::Data, plan: &Plan) -> Vec<Vec<u32>> {
    let slots = data.slots.len();
    let mut routes = vec![Vec::new(); slots];
    let mut seen = vec![false; data.nodes];
    let mut next_free = 0;
    for r in &plan.routes {
        let mut k = if data.unlimited { usize::MAX } else { r.robot };
        if k >= slots || !routes[k].is_empty() {
            while next_free < slots && !routes[next_free].is_empty() {
                next_free += 1;
            }
            k = next_free.min(slots - 1);
        }
        for &s in &r.sites {
            if s > 0 && s < data.nodes && !seen[s] {
                seen[s] = true;
                routes[k].push(s as u32);
            }
        }
    }
    for (s, &served) in seen.iter().enumerate().skip(1) {
        if !served {
            let (mut best, mut at) = (i64::MAX, (0, 0));
            for (k, r) in routes.iter().enumerate() {
                for i in 0..=r.len() {
                    let a = if i == 0 { 0 } else { r[i - 1] as usize };
                    let b = r.get(i).map_or(0, |&x| x as usize);
                    let g = data.d(a, s) + data.d(s, b) - data.d(a, b);
                    if g < best {
                        (best, at) = (g, (k, i));
                    }
                }
            }
            routes[at.0].insert(at.1, s as u32);
        }
    }
    routes
}

/// The plan of a solution, made to keep every limit on exact measures.
fn to_plan(inst: &Instance, data: &data::Data, indiv: Option<Indiv>) -> Plan {
    let Some(indiv) = indiv else {
        return Plan::default();
    };
    let mut routes: Vec<(usize, Vec<usize>)> = indiv
        .routes
        .iter()
        .enumerate()
        .filter(|(_, r)| !r.is_empty())
        .map(|(k, r)| (data.slots[k].robot, r.iter().map(|&s| s as usize).collect()))
        .collect();
    let unassigned = repair::repair(inst, &mut routes);
    Plan {
        routes: routes
            .into_iter()
            .map(|(robot, sites)| Route { robot, sites })
            .collect(),
        unassigned,
    }
}

/// Keeps the best solutions the search produces.
pub(crate) struct Keeper<'a> {
    inst: &'a Instance,
    data: &'a data::Data,
    /// Cheapest feasible solution.
    pub best: Option<Indiv>,
    /// Least penalised infeasible solution (a fallback when nothing feasible is found).
    pub any: Option<Indiv>,
    /// Cheapest feasible solution without crossings (with `Crossings::Avoid`).
    pub crossfree: Option<Indiv>,
    /// The crossing-free elite that repairs what the search offers (with `Crossings::Avoid`).
    pub elite: Option<uncross::Elite<'a>>,
    avoid: bool,
    makespan: bool,
}

impl<'a> Keeper<'a> {
    fn new(inst: &'a Instance, data: &'a data::Data, avoid: bool, makespan: bool) -> Self {
        Keeper {
            inst,
            data,
            best: None,
            any: None,
            crossfree: None,
            elite: None,
            avoid,
            makespan,
        }
    }

    /// Number of crossings between the routes of `routes`.
    pub(crate) fn crossings(&self, routes: &[Vec<u32>]) -> usize {
        uncross::count(self.inst, routes)
    }
}

impl hgs::Sink for Keeper<'_> {
    fn offer(&mut self, indiv: &Indiv) -> bool {
        let _ = self.makespan;
        if !indiv.cost.feasible {
            if self.best.is_none()
                && self
                    .any
                    .as_ref()
                    .is_none_or(|a| indiv.cost.penalised < a.cost.penalised)
            {
                self.any = Some(indiv.clone());
            }
            return false;
        }
        if self.avoid
            && self
                .crossfree
                .as_ref()
                .is_none_or(|c| indiv.cost.objective < c.cost.objective)
            && self.crossings(&indiv.routes) == 0
        {
            self.crossfree = Some(indiv.clone());
        }
        if let Some(cf) = self.elite.as_mut().and_then(|e| e.offer(indiv))
            && self
                .crossfree
                .as_ref()
                .is_none_or(|c| cf.cost.objective < c.cost.objective)
        {
            self.crossfree = Some(cf);
        }
        if self
            .best
            .as_ref()
            .is_none_or(|b| indiv.cost.objective < b.cost.objective)
        {
            self.best = Some(indiv.clone());
            return true;
        }
        false
    }

    fn wants(&self, objective: f64) -> bool {
        let below = |i: &Option<Indiv>| i.as_ref().is_none_or(|b| objective < b.cost.objective);
        below(&self.best) || (self.avoid && below(&self.crossfree))
    }

    fn best_cost(&self) -> Option<f64> {
        let b = self.best.as_ref()?;
        let energy: f64 = b
            .routes
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.is_empty())
            .map(|(k, r)| {
                let task: f64 = r.iter().map(|&s| self.data.task[s as usize]).sum();
                let dist = self
                    .inst
                    .route_distance(&r.iter().map(|&s| s as usize).collect::<Vec<_>>());
                let alpha = self.data.slots[k].alpha * self.data.scale;
                if alpha > 0.0 {
                    task + alpha * dist
                } else {
                    dist
                }
            })
            .sum();
        Some(energy)
    }
}

/// What one local search did (see `LocalSearchBench`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalSearchStats {
    /// Pairs (site, neighbour) whose moves were evaluated.
    pub evaluated: u64,
    /// Moves applied.
    pub applied: u64,
    /// Total distance at the local optimum (fixed point).
    pub distance: i64,
}

/// One local search from a random giant tour, for benchmarks of the search's speed: the
/// instance's search data are built once by `new`, `run` is what is timed.
pub struct LocalSearchBench {
    data: data::Data,
    geo: Option<uncross::Geo>,
    polar: Vec<u32>,
}

impl LocalSearchBench {
    /// Prepares `inst` (fixed-point distances, neighbours, route slots).
    pub fn new(inst: &Instance) -> Self {
        let probe = data::Data::new(inst, 1, 0);
        let polar = polar_tour(inst);
        let slots = slot_count(inst, &probe, &polar);
        LocalSearchBench {
            data: data::Data::new(inst, slots, GRANULAR),
            geo: uncross::Geo::new(inst),
            polar,
        }
    }

    /// The local search under the crossing guard (`Crossings::Avoid`) from the untangled
    /// polar split, a crossing-free plan, to a local optimum; `None` without positions.
    pub fn run_guarded(&self, seed: u64) -> Option<LocalSearchStats> {
        let (d, geo) = (&self.data, self.geo.as_ref()?);
        let mut rng = rng::Rng::new(seed);
        let pen = d.initial_penalty();
        let mut routes = split::split(d, &pen.times(1e6), &self.polar, d.slots.len());
        uncross::untangle(geo, d, &mut routes, &mut || false);
        let mut ls = ls::Ls::new(d, false);
        ls.guard = Some(uncross::Guard::new(geo.clone()));
        ls.load(&routes);
        ls.run(&mut rng, pen, &mut || false);
        let distance = ls.routes.iter().map(|r| r.dist).sum();
        Some(LocalSearchStats {
            evaluated: ls.evaluated,
            applied: ls.applied,
            distance,
        })
    }

    /// Splits a random giant tour (from `seed`) and runs the local search to a local optimum.
    pub fn run(&self, seed: u64) -> LocalSearchStats {
        let d = &self.data;
        let mut rng = rng::Rng::new(seed);
        let mut tour: Vec<u32> = (1..d.nodes as u32).collect();
        rng.shuffle(&mut tour);
        let pen = d.initial_penalty();
        let routes = split::split(d, &pen, &tour, d.slots.len());
        let mut ls = ls::Ls::new(d, false);
        ls.load(&routes);
        ls.run(&mut rng, pen, &mut || false);
        let distance = ls.routes.iter().map(|r| r.dist).sum();
        LocalSearchStats {
            evaluated: ls.evaluated,
            applied: ls.applied,
            distance,
        }
    }
}
