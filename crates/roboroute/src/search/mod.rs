//! The improvement search behind `--method best` on the seed paper's energy model: from 101
//! sites (`ILS_MIN`) an iterated local search by ruin and recreate (`ils`: SISR's removal,
//! simulated annealing, the granular local search on what changed), below that a hybrid
//! genetic search in the family of HGS-CVRP (Vidal 2022), under either objective. Both
//! share the local search of HGS-CVRP.
//!
//! The search minimises `sum_k alpha_k * d_k` (total energy less the constant task energy; pure
//! distance when every robot has the same rate), or under `Objective::Makespan` the longest route
//! first. Every robot's limits (energy with reserve, sites, distance) are penalised during the
//! search with adaptive weights, and the returned plan keeps them whenever a plan that keeps them
//! was found; a fixed fleet that cannot serve every site leaves the rest unassigned
//! (`Reason::FleetFull`). With `Crossings::Avoid` the cheapest crossing-free plan found is
//! returned whenever one was found (see `uncross`), and otherwise, when a fixed fleet is too
//! small for the crossing-free plans the search knows, the feasible plan with the fewest
//! crossings it reached (see `crossfree`).
//!
//! Modules: `params` (what a run is given and reports), `data` (neighbours, slots, penalties)
//! over `fixed` (fixed-point distances), `start`
//! (polar tour, nested routes as a start, slots' robots, plan conversions), `split`,
//! `individual`, `ls` with `moves` and `swapstar` (the local search; `top`: SWAP*'s kept
//! moves), `population`, `hgs` (the genetic loop), `ils` with `step` (ruin and recreate),
//! `uncross` (crossing-free plans), `avoid` (the phases of a crossing-free run after the search
//! with crossings), `crossfree` (its last, the crossing-free ruin and recreate),
//! `keeper` (the best solutions found), `repair` (limits on exact measures), `clock` (budget and
//! status), `bench` (the local search alone, for benchmarks).
//!
//! Budget: `time_limit` and/or `iterations` (offspring after the initial population, or ruin and
//! recreate steps of `ils`); with both, the iterations shape the run and the time limit only
//! stops it early; with neither, `default_time_limit` (one second per 50 sites, between 1 and 60
//! seconds).

mod avoid;
mod bench;
mod clock;
mod crossfree;
mod data;
mod fixed;
mod hgs;
mod ils;
mod individual;
mod keeper;
mod ls;
mod moves;
mod params;
mod population;
mod repair;
mod rng;
mod split;
mod start;
mod step;
mod swapstar;
#[cfg(test)]
mod tests;
mod threads;
mod top;
mod uncross;

use crate::model::Instance;
use crate::plan::Plan;
pub use bench::{LocalSearchBench, LocalSearchStats};
use individual::Indiv;
use keeper::Keeper;
pub use params::{Crossings, Objective, Params, Status};
use start::{fans_out, from_plan, nested_until, polar_tour, slot_robots, to_plan};
use std::time::Duration;
pub use threads::{run_threads, thread_seed};

/// Largest number of sites for which the search also starts from the savings and sweep plans
/// (beyond, savings under `Crossings::Allow` for some budgets, `SAVINGS_SECONDS_PER_SITE`).
pub(crate) const SAVINGS_MAX: usize = 2000;

/// Beyond `SAVINGS_MAX` sites, the least time limit per site for which `Crossings::Avoid` makes
/// the whole Gillett-Miller sweep (it takes about 3.5 s of the search's one thread on
/// Flanders2's 30,000 sites, whose limit must then be 15 s or more, 1.6 s on Brussels2's 16,000)
/// and lets the elite repair its crossings as long as it needs (220 on Ghent2: 3.4 s).
const SWEEP_SECONDS_PER_SITE: f64 = 0.0005;

/// Beyond `SAVINGS_MAX` sites, the least time limit per site for which `Crossings::Allow` seeds
/// the search with savings too (1.6 s of one thread on Flanders2's 30,000 sites, whose limit
/// must then be 30 s or more), and the most (`SAVINGS_SEED_UP_TO`): the search ends lower from
/// it where its budget is short for its size, not where it has more. `bench XXL/Instances
/// --time-limit 60 --crossings allow --seed 1`, with savings as a second seed on all ten,
/// beside the search without (`XXL-60s-allow-savings-*.csv`): the four of 15,000 sites and more
/// (4 ms a site or less) gained, Flanders2 7.13% above the best-known cost against 9.24%,
/// Brussels2 8.14% against 9.23%, Flanders1 2.33% against 2.81%, Brussels1 3.02% against 3.58%;
/// the six smaller ones lost or were level (Leuven2 5.79% against 3.42%, Ghent2 7.29% against
/// 5.59%, Antwerp2 4.23% against 3.80%; Ghent1, Leuven1 and Antwerp1 within 0.05 points).
/// Seed 2 on the four: Brussels1 3.00% against 4.04%, Brussels2 8.57% against 9.37%, Flanders1
/// 2.05% against 3.09%, Flanders2 7.09% against 9.02%. Over the ten at seed 1 that is 3.71%
/// against 4.14% (the six smaller ones as without the seed). Iteration-limited runs get no
/// such seed, so their plans are as before.
const SAVINGS_SECONDS_PER_SITE: f64 = 0.001;
/// See `SAVINGS_SECONDS_PER_SITE`.
const SAVINGS_SEED_UP_TO: f64 = 0.004;

/// Under a shorter limit, the share of it within which the sweep makes its trials
/// (`construct::sweep_until`); its plan is then kept only when it crosses nothing. `bench
/// XXL/Instances --time-limit 5 --crossings avoid`, beside the search that made no sweep there:
/// 22.4% above the best-known costs against 28.5% (Brussels2 431080 against 664373; Ghent2,
/// whose sweep crosses, 376631 against 368038), at 2 s 40.0% against 88.5%. Letting the elite
/// repair Ghent2's sweep within the share gave 391186 at 5 s, beyond it 2961977.
const SWEEP_SHARE: f64 = 0.25;

/// Under `Crossings::Avoid`, where nested routes are a floor (the sites need fewer than
/// `start::NESTED_MIN_ROUTES` robots), the fraction of the budget by which they are made
/// (their first plan whatever the budget, the next while it fits): made first, with the whole
/// budget, they left Brussels2's sweep no time (`solve --time-limit 2`: 476002, the nested
/// routes, against 437250 made after the sweep within half the budget).
const NESTED_FLOOR_UNTIL: f64 = 0.5;

/// Where nested routes are a seed (beyond `SAVINGS_MAX` sites), the fraction of the budget by
/// which they are made (their first plan whatever the budget, the next while it fits). With the
/// whole budget the six plans of Flanders2 (30,000 sites, 0.7 s each) left a 5 s run 0.7 s of
/// search: `bench XXL/Instances --time-limit 5`, seeds 1 and 2 side by side, Flanders2 5306310
/// and 5298185 against 5453750 and 5548230; the nine others level (-1.1% to +1.7%, +0.07% on
/// average). From about 9 s the budget was no bound there; since the nested routes' faster
/// tours and hulls (3febbfb) the six plans take 1.1 s, within the share from about 2.2 s.
const NESTED_SEED_UNTIL: f64 = 0.5;

/// Under `Crossings::Avoid`, the fraction of the budget by which the elite's repair of the
/// polar split's crossings (where a fixed fleet leaves some) stops: with the whole budget it
/// took 4 of Brussels2's 5 s with `--robots 190`, and the run returned its nested routes
/// (472793); within a quarter, 422846 (Brussels1 `--robots 520` 716489 against 760877; at
/// 20 s the four XXL instances below 200 robots with fleets of their nested routes' size or
/// a little more are level, from -0.1% to +0.2%).
const SPLIT_REPAIR_UNTIL: f64 = 0.25;

/// Number of sites from which the search is the iterated local search (`ils`) rather than the
/// genetic search. Measured at 30 s on X-n153-k22 .. X-n1001-k43
/// (`bench`), the iterated local search is ahead from 153 sites; below, on the A and E sets at
/// 1-2 s, the two are level, and on the eleven X instances of 100-147 sites at 2 s and 10 s
/// (at 2.4 n s the iterated local search is ahead there: 0.000% against 0.010%). On
/// the two E instances of 100 sites the genetic search is ahead at 2 s (`solve --time-limit 2
/// --crossings allow`, seeds 1-80, one per core, side by side): both at their best-known costs
/// with 47 seeds against 29 (E-n101-k14 at 1067 in 52 against 40, E-n101-k8 at 815 in 70 against
/// 58), and level under `avoid` (seeds 1-16: 1100.1 and 817.1 against 1099.1 and 817.9).
/// Under the makespan objective too: on the ten X instances at 10 s (seed 1) it gives the same
/// or shorter longest routes and less distance, with an unlimited fleet (X-n1001-k43 75694
/// against 77803 with crossings, 80875 against 88217 without) and with the fleets of their
/// names, where `avoid` leaves far fewer crossings (X-n701-k44 5 against 99) and more sites
/// served (X-n200-k36 every one, against two unassigned).
const ILS_MIN: usize = 101;

/// Number of granular neighbours of each site.
const GRANULAR: usize = 20;

/// The time limit used when neither a time nor an iteration limit is given: one second per 50
/// sites, at least 1 and at most 60 seconds.
pub fn default_time_limit(sites: usize) -> Duration {
    Duration::from_secs_f64((sites as f64 / 50.0).clamp(1.0, 60.0))
}

/// The Gillett-Miller sweep's plan as route slots, its trials until `clock` is out, untangled
/// beyond `SAVINGS_MAX` sites; and whether the untangling left no crossing (false where it was
/// not made).
fn sweep_start(
    inst: &Instance,
    data: &data::Data,
    clock: &mut clock::Clock,
) -> (Vec<Vec<u32>>, bool) {
    let plan = crate::construct::sweep_until(inst, &mut || clock.reported_out());
    let mut routes = from_plan(data, &plan);
    let mut untangled = false;
    if inst.n_sites() > SAVINGS_MAX
        && let Some(geo) = uncross::Geo::new(inst)
    {
        untangled = uncross::untangle(&geo, data, &mut routes, &mut || clock.reported_out()) == 0;
    }
    (routes, untangled)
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
    // With an iteration limit the iterations shape every phase and a time limit only stops
    // the run (`Clock::hard`), so that the plan is the same on every machine whenever the
    // iterations end first.
    let (limit, hard) = match (params.time_limit, params.iterations) {
        (None, None) => (Some(default_time_limit(n)), None),
        (Some(t), Some(_)) => (None, Some(t)),
        (t, _) => (t, None),
    };
    let mut clock = clock::Clock::new(limit, params.iterations, params.stop.clone(), observer);
    clock.hard = hard.and_then(|t| std::time::Instant::now().checked_add(t));
    let probe = data::Data::new(inst, 1, 0);
    let polar = polar_tour(inst);
    let robots = slot_robots(inst, &probe, &polar);
    let slots = robots.len();
    let data = data::Data::for_robots(inst, &robots, GRANULAR);
    let makespan = params.objective == Objective::Makespan;
    let pen = data.initial_penalty();
    let mut seeds = Vec::new();
    let given = initial.map(|p| from_plan(&data, p));
    let avoid = params.crossings == Crossings::Avoid && inst.has_positions();
    // Nested routes beyond `SAVINGS_MAX` sites (see below), first: where they are made, the
    // polar split is not (on Flanders2 its untangling and its count of crossings took 1.3 s).
    // Under `Crossings::Avoid` where the sites need fewer than `start::NESTED_MIN_ROUTES`
    // robots they are no seed (the search does better from the polar split and the sweep
    // given time) but a floor, made after the sweep (see below).
    let nested_seeds = !avoid || fans_out(inst);
    clock.limit = limit.map(|l| l.mul_f64(NESTED_SEED_UNTIL));
    let nested = (n > SAVINGS_MAX && nested_seeds)
        .then(|| nested_until(inst, &data, makespan, &mut clock))
        .flatten();
    clock.limit = limit;
    let nested_made = nested.is_some();
    // The polar split with prohibitive penalties: feasible whenever the slots allow it. Its
    // routes lie in disjoint sectors, so crossings come only from sites at equal angles, which
    // the untangling removes. Whether it left none is known from it: asking the keeper to
    // count again took 0.5 s of Flanders2's 2 s with `--robots 260`.
    let polar_split = (!nested_made).then(|| {
        let mut routes = split::split(&data, &pen.times(1e6), &polar, slots);
        let mut untangled = false;
        if avoid && let Some(geo) = uncross::Geo::new(inst) {
            untangled =
                uncross::untangle(&geo, &data, &mut routes, &mut || clock.reported_out()) == 0;
        }
        seeds.push(routes.clone());
        (routes, untangled)
    });
    let mut keep = Keeper::new(inst, &data, avoid, avoid && !makespan);
    if avoid && let Some(geo) = uncross::Geo::new(inst) {
        let mut elite = uncross::Elite::new(&data, geo, makespan, params.seed);
        elite.budget_from(&clock);
        elite.stop = params.stop.clone();
        keep.elite = Some(elite);
    }
    use hgs::Sink;
    // The caller's plan is kept as given, so that the search never returns a worse one: its
    // local search under the first penalties may leave the limits, and a short budget may end
    // before the search finds its way back.
    if let Some(routes) = given {
        keep.offer(&Indiv::new(&data, &pen, routes.clone(), makespan));
        seeds.insert(0, routes);
    }
    if let Some((routes, untangled)) = polar_split {
        // The elite's repair of the split's crossings (a fixed fleet's) within
        // `SPLIT_REPAIR_UNTIL` of the budget.
        clock.limit = limit.map(|l| l.mul_f64(SPLIT_REPAIR_UNTIL));
        if let Some(e) = keep.elite.as_mut() {
            e.budget_from(&clock);
        }
        clock.limit = limit;
        keep.offer_known(&Indiv::new(&data, &pen, routes, makespan), untangled);
        if let Some(e) = keep.elite.as_mut() {
            e.budget_from(&clock);
        }
    }
    // Clarke-Wright savings: a better start than random tours on large instances. Beyond
    // `SAVINGS_MAX` sites, under `Crossings::Allow`, a second seed beside the nested routes
    // where the time limit per site is in the range of `SAVINGS_SECONDS_PER_SITE`.
    let savings_seed = !avoid
        && limit.is_some_and(|l| {
            let per_site = l.as_secs_f64() / n as f64;
            (SAVINGS_SECONDS_PER_SITE..=SAVINGS_SEED_UP_TO).contains(&per_site)
        });
    if n <= SAVINGS_MAX || savings_seed {
        seeds.push(from_plan(&data, &crate::construct::savings(inst)));
    }
    // Gillett-Miller sweep: crossing-free on the plane (its clusters span less than half a
    // turn and no cluster ends inside a ray of sites at one angle) unless a fixed fleet is too
    // small for that, the fallback of `Crossings::Avoid`; a seed up to `SAVINGS_MAX` sites. Beyond, it is only a crossing-free
    // start (under a short budget, see `SWEEP_SHARE`); where nested routes are the seed
    // (beyond `SAVINGS_MAX` sites whatever the budget, under `Crossings::Avoid` from
    // `start::NESTED_MIN_ROUTES` robots), they are the search's first seed and the
    // crossing-free start instead: Flanders1's nested
    // routes (8512817) are cheaper than what the crossing-free search made of the sweep in a
    // minute (8955713), and the search with crossings, seeded with them, leaves the repair a
    // plan near a crossing-free one. There the sweep is not made: on the six XXL instances
    // that get nested routes it costs 13-27% more than they do (Flanders2 6293135 against
    // 5548230, Leuven1 288534 against 246394), and it took 3.5 s of Flanders2's minute.
    //
    // Under `Crossings::Allow` nested routes (for any number of robots) replace the polar split
    // as the seed beyond `SAVINGS_MAX` sites. There the first local search takes a large part
    // of the budget (18 s of a minute on Flanders2), and it ends lower from them: `bench
    // XXL/Instances --time-limit 60 --crossings allow`, beside the split seed, gave 4.12% above
    // the best-known costs against 5.03% over the ten instances (Flanders2 8.74% against
    // 13.03%, Antwerp2 3.84% against 5.48%, Flanders1 2.78% against 3.73%; Leuven2 4.44%
    // against 4.15%). The sweep's tours, 3.5 s on Flanders2, gave 5036882 there, above both.
    //
    // Nested routes are made under any budget (their first plan takes about 1.5 s on
    // Flanders2's 30,000 sites; before, only where the whole sweep fitted), and the polar split
    // is then not made:
    // its long sector routes make every count of crossings slow. `solve --time-limit 5 --seed
    // 1`, beside the search that made them only where the sweep fits and the split always:
    // Flanders2 5548230 against 81567278 (`avoid`, 5.7 s of wall time against 6.9) and 5179970
    // against 7676301 (`allow`), Brussels1 646885 against 763577 and 545140 against 553541.
    if let Some(routes) = nested {
        keep.offer(&Indiv::new(&data, &pen, routes.clone(), makespan));
        // The first seed, under `Crossings::Allow` the last (in the polar split's place: each
        // seed gets a whole local search).
        if avoid {
            seeds.insert(0, routes);
        } else {
            seeds.push(routes);
        }
    }
    let sweep_fits = n <= SAVINGS_MAX
        || limit.is_none_or(|l| l.as_secs_f64() >= n as f64 * SWEEP_SECONDS_PER_SITE);
    if avoid && !nested_made {
        if !sweep_fits {
            clock.limit = limit.map(|l| l.mul_f64(SWEEP_SHARE));
        }
        let (routes, untangled) = sweep_start(inst, &data, &mut clock);
        clock.limit = limit;
        // Beyond `SAVINGS_MAX` sites the untangling tells whether the plan crosses nothing (no
        // second count); where the sweep did not fit its budget, only such a plan is kept, and
        // only when it serves every site. One that leaves sites unserved (a fixed fleet too
        // small for its clusters) would be the least penalised plan where none keeps the limits
        // yet, and the sites it leaves would be the run's: Flanders1 with `--robots 686` at 1 s.
        let serves_all = routes.iter().map(Vec::len).sum::<usize>() == n;
        if (untangled && serves_all) || sweep_fits {
            keep.offer_known(
                &Indiv::new(&data, &pen, routes.clone(), makespan),
                untangled,
            );
        }
        if n <= SAVINGS_MAX {
            seeds.push(routes);
        }
    }
    // Where nested routes are no seed they are a floor: the keeper gets them, so that a
    // short run returns no longer plan, and the crossing-free search starts from them while
    // they are the cheapest. They are made within `NESTED_FLOOR_UNTIL` of the budget.
    if n > SAVINGS_MAX && !nested_seeds {
        clock.limit = limit.map(|l| l.mul_f64(NESTED_FLOOR_UNTIL));
        if let Some(routes) = nested_until(inst, &data, makespan, &mut clock) {
            keep.offer_crossing_free(&Indiv::new(&data, &pen, routes, makespan));
        }
        clock.limit = limit;
    }
    clock.follow(&keep);
    clock.report(false);
    let settings = hgs::Settings {
        sizes: Default::default(),
        makespan,
    };
    let large = n >= ILS_MIN;
    if avoid {
        // The search gets a share of the budget; the crossing-free finish the rest.
        let share = avoid::search_share(n, large);
        clock.limit = limit.map(|l| l.mul_f64(share));
        if large {
            clock.iterations = params.iterations.map(|i| (i as f64 * share) as u64);
        }
        if let Some(e) = keep.elite.as_mut() {
            e.budget_from(&clock);
        }
    }
    // Beyond `SPARSE_MAX_SITES` sites an iteration-limited crossing-free run uses nothing the
    // search with crossings finds: the elite repairs none of its plans there, and the finish
    // does not untangle its best one. So the run goes to the crossing-free search at once, with
    // every iteration: on Ghent1 (`--iterations 12000`) the search with crossings took 12 s of
    // 29 s for its 5% of the iterations.
    let crossfree_only = large && avoid && limit.is_none() && n > uncross::SPARSE_MAX_SITES;
    if !large {
        hgs::run(&data, &settings, &seeds, &mut clock, &mut keep, params.seed);
    } else if !crossfree_only {
        if let Some(e) = keep.elite.as_mut() {
            e.sparse = true;
        }
        ils::run(
            &data,
            &seeds,
            &mut clock,
            &mut keep,
            params.seed,
            !avoid && !makespan,
            makespan,
        );
    }
    clock.limit = limit;
    clock.iterations = params.iterations;
    let chosen = if avoid {
        let phase = avoid::Phase {
            data: &data,
            inst,
            settings: &settings,
            params,
            limit,
            large,
        };
        avoid::finish(&phase, &mut keep, &mut clock)
    } else {
        keep.best.clone()
    };
    let chosen = chosen
        .or_else(|| keep.best.clone())
        .or_else(|| keep.any.clone());
    clock.follow(&keep);
    clock.report(true);
    to_plan(inst, &data, chosen)
}
