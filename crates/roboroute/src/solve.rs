//! The planner's entry point: screens out sites no robot can serve, runs the chosen method on the
//! rest, and maps the plan back to the instance.

use crate::conflicts;
use crate::construct;
use crate::model::{Instance, Reason};
use crate::plan::Plan;
use crate::search;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

pub use search::{Crossings, Objective, Status};

#[path = "solve_net.rs"]
mod net;
use net::{constructions, safety_net};

#[path = "solve_locality.rs"]
mod locality;
#[cfg(test)]
use locality::LOCALITY_MIN;
pub use locality::locality_order;

/// Share of the time limit that the conflict phase gets after the search on a network under
/// `Crossings::Avoid` (the search gets the rest).
pub const CONFLICT_SHARE: f64 = 0.4;

/// Share of the time limit by which a fixed fleet's safety net (`solve_net`) stops making
/// constructions, before the search: the sweep's trials end there, and the paper's method is
/// left out once it has passed.
const NET_SHARE: f64 = 0.25;

/// A planning method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The seed paper's sweep + Ballou insertion savings, exactly (`construct::paper`).
    Paper,
    /// Gillett-Miller sweep clustering, then a good tour per cluster (`construct::sweep`).
    Sweep,
    /// Clarke-Wright parallel savings (`construct::savings`).
    Savings,
    /// Crossing-free nested routes for many robots (`construct::nested_cheapest`); the
    /// Gillett-Miller sweep where they cannot be made (robots that differ, a fleet too small).
    Nested,
    /// The improvement search (`search`), started from the best construction.
    Best,
    /// A proven optimal plan for at most `exact::MAX_SITES` sites and identical robots
    /// (`exact`); the observer's last status tells what was proved.
    Exact,
}

impl Method {
    /// The method's name as `--method` spells it.
    pub fn name(self) -> &'static str {
        match self {
            Method::Paper => "paper",
            Method::Sweep => "sweep",
            Method::Savings => "savings",
            Method::Nested => "nested",
            Method::Best => "best",
            Method::Exact => "exact",
        }
    }
}

/// What to plan and how.
#[derive(Clone, Debug)]
pub struct Options {
    pub method: Method,
    /// Seed of every random choice; the same seed and iteration limit give the same plan.
    pub seed: u64,
    /// Stop the search after this long (with the best plan so far), counted from the call:
    /// the instance is read by then. For a fixed fleet the constructions of the safety net
    /// (`solve_net`) are made first, by a quarter of it (`NET_SHARE`).
    pub time_limit: Option<Duration>,
    /// Stop the search after this many iterations (`Method::Exact`: the iterations of the
    /// search that gives its starting plan).
    pub iterations: Option<u64>,
    pub crossings: Crossings,
    pub objective: Objective,
    /// A plan to start the search from.
    pub initial: Option<Plan>,
    /// Set to `true` to stop the search early (it returns the best plan so far).
    pub stop: Option<Arc<AtomicBool>>,
    /// Independent searches run at once by `Method::Best`, each with its own seed
    /// (`search::thread_seed`) and the whole budget; the best plan is returned. 0 and 1 mean
    /// one search, the plain one.
    pub threads: usize,
}

impl Options {
    /// Defaults for `method`: seed 1, no limits, crossings avoided, energy objective.
    pub fn method(method: Method) -> Self {
        Options {
            method,
            seed: 1,
            time_limit: None,
            iterations: None,
            crossings: Crossings::Avoid,
            objective: Objective::Energy,
            initial: None,
            stop: None,
            threads: 1,
        }
    }
}

/// Plans `inst` with `opts`.
pub fn solve(inst: &Instance, opts: &Options) -> crate::Result<Plan> {
    solve_observed(inst, opts, &mut |_| {})
}

/// Plans `inst` with `opts`, telling `observer` how a long search is going.
pub fn solve_observed(
    inst: &Instance,
    opts: &Options,
    observer: &mut dyn FnMut(&Status),
) -> crate::Result<Plan> {
    if matches!(opts.method, Method::Paper | Method::Sweep | Method::Nested)
        && !inst.has_positions()
    {
        return Err(crate::Error::Invalid(format!(
            "method {} sweeps around the depot and needs site coordinates; {} has none (use savings or best)",
            opts.method.name(),
            inst.name
        )));
    }
    let dropped = screen(inst);
    let mut keep: Vec<usize> = {
        let mut gone = vec![false; inst.nodes.len()];
        dropped.iter().for_each(|(i, _)| gone[*i] = true);
        (0..inst.nodes.len()).filter(|&i| !gone[i]).collect()
    };
    if opts.method == Method::Best {
        locality_order(inst, &mut keep);
    }
    let sub = inst.subset(&keep, &dropped);
    let initial = opts.initial.as_ref().map(|p| restrict(p, &keep));
    let mut plan = if sub.n_sites() == 0 {
        Plan::default()
    } else {
        match opts.method {
            Method::Paper => construct::paper(&sub),
            Method::Sweep => construct::sweep(&sub),
            Method::Savings => construct::savings(&sub),
            Method::Nested => {
                construct::nested_cheapest(&sub).unwrap_or_else(|| construct::sweep(&sub))
            }
            Method::Exact => exact(&sub, opts, initial, observer)?,
            Method::Best => {
                // On a network the search's crossings (of straight chords between stops) say
                // little of the paths: it plans for distance and the conflict phase follows.
                let paths = opts.crossings == Crossings::Avoid && sub.network.is_some();
                let started = std::time::Instant::now();
                let limit = match (opts.time_limit, opts.iterations) {
                    (None, None) => Some(search::default_time_limit(sub.n_sites())),
                    (t, _) => t,
                };
                // Only a fixed fleet can leave sites unserved (the others are screened out),
                // so only there are the safety net's constructions needed. They are made
                // first, and the search gets what is left of the budget.
                let others = if sub.fleet.size().is_some() {
                    // A run shaped by its iterations makes every construction, whatever the
                    // machine's speed.
                    let until = match opts.iterations {
                        None => limit.and_then(|l| started.checked_add(l.mul_f64(NET_SHARE))),
                        Some(_) => None,
                    };
                    constructions(&sub, opts, until)
                } else {
                    Vec::new()
                };
                let params = search::Params {
                    seed: opts.seed,
                    time_limit: limit.map(|l| {
                        let search = if paths {
                            l.mul_f64(1.0 - CONFLICT_SHARE)
                        } else {
                            l
                        };
                        search.saturating_sub(started.elapsed())
                    }),
                    iterations: opts.iterations,
                    crossings: if paths {
                        Crossings::Allow
                    } else {
                        opts.crossings
                    },
                    objective: opts.objective,
                    stop: opts.stop.clone(),
                };
                // On a network beyond `search::SAVINGS_MAX` sites the search starts from nested
                // routes alone; the best construction that serves every site starts it there
                // instead (see `net::start`).
                let start = match &initial {
                    None if sub.network.is_some() && sub.n_sites() > search::SAVINGS_MAX => {
                        net::start(&others)
                    }
                    given => given.as_ref(),
                };
                let searched = search::run_threads(&sub, &params, opts.threads, start, observer);
                let best = safety_net(&sub, opts, searched, others);
                if paths {
                    let settings = conflicts::Settings {
                        makespan: opts.objective == Objective::Makespan,
                        deadline: limit.and_then(|l| started.checked_add(l)),
                        stop: opts.stop.clone(),
                        // Kicks until the deadline; a fixed number for a run bounded by
                        // iterations (as the search is), which repeats exactly when the time
                        // limit does not cut it.
                        kicks: if opts.iterations.is_none() {
                            usize::MAX
                        } else {
                            conflicts::Settings::default().kicks
                        },
                        seed: opts.seed,
                        ..Default::default()
                    };
                    conflicts::improve(&sub, &best, &settings)
                } else {
                    best
                }
            }
        }
    };
    for r in &mut plan.routes {
        r.sites.iter_mut().for_each(|s| *s = keep[*s]);
    }
    plan.unassigned.iter_mut().for_each(|(s, _)| *s = keep[*s]);
    plan.unassigned.extend(dropped);
    plan.unassigned.sort_by_key(|(s, _)| *s);
    Ok(plan)
}

/// The exact method's plan, from `initial` (the caller's plan on the screened instance) among
/// others; the observer hears once, at the end, what was proved.
fn exact(
    inst: &Instance,
    opts: &Options,
    initial: Option<Plan>,
    observer: &mut dyn FnMut(&Status),
) -> crate::Result<Plan> {
    if opts.objective != Objective::Energy {
        return Err(crate::Error::Invalid(
            "the exact method minimises energy only (use --method best for the makespan)".into(),
        ));
    }
    let started = std::time::Instant::now();
    let settings = crate::exact::Settings {
        crossings: opts.crossings,
        time_limit: opts.time_limit,
        seed: opts.seed,
        start_iterations: opts.iterations.unwrap_or(crate::exact::START_ITERATIONS),
        stop: opts.stop.clone(),
        fence: Vec::new(),
        initial,
    };
    let out = crate::exact::solve(inst, &settings)?;
    let report = crate::plan::Report::new(inst, &out.plan);
    observer(&Status {
        elapsed: started.elapsed(),
        iterations: out.steps,
        fraction: 1.0,
        best: report.unassigned.is_empty().then_some(report.cost()),
        with_crossings: out.with_crossings,
        proof: Some(out.proof),
    });
    Ok(out.plan)
}

/// Sites that no robot can serve even alone on a route, with the limit that stops the first
/// robot.
fn screen(inst: &Instance) -> Vec<(usize, Reason)> {
    let robots = inst.fleet.listed();
    let mut out = Vec::new();
    for i in 1..inst.nodes.len() {
        let (task, dist) = (inst.task(i), inst.d(0, i) + inst.d(i, 0));
        if robots.iter().any(|r| r.fits(1, task, dist)) {
            continue;
        }
        let why = robots
            .first()
            .and_then(|r| r.broken(1, task, dist))
            .map(|b| b.to_string())
            .unwrap_or_else(|| "the fleet is empty".into());
        out.push((i, Reason::NoRobotCanServe(why)));
    }
    out
}

/// `plan` (on the full instance) restricted to the kept nodes, re-indexed.
fn restrict(plan: &Plan, keep: &[usize]) -> Plan {
    let mut pos = std::collections::HashMap::new();
    keep.iter().enumerate().for_each(|(k, &i)| {
        pos.insert(i, k);
    });
    let mut out = plan.clone();
    for r in &mut out.routes {
        r.sites = r.sites.iter().filter_map(|s| pos.get(s).copied()).collect();
    }
    out.routes.retain(|r| !r.sites.is_empty());
    out.unassigned.clear();
    out
}

#[cfg(test)]
#[path = "solve_mutation_tests.rs"]
mod mutation_tests;

#[cfg(test)]
#[path = "solve_locality_tests.rs"]
mod locality_tests;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formats::{Overrides, load_text, plan_json};
    use crate::plan::Report;
    use proptest::prelude::*;

    /// A robot: capacity, alpha * 4, max_sites, max_distance, reserve.
    type RobotSpec = (u32, u32, Option<usize>, Option<u32>, u32);

    /// A random mission: sites on a grid, robots that differ in every limit.
    fn mission(sites: &[(i32, i32, u32)], robots: &[RobotSpec]) -> String {
        let s = crate::testdata::sites_json(sites);
        let r: Vec<String> = robots
            .iter()
            .map(|(cap, alpha, ms, md, reserve)| {
                let mut f = vec![
                    format!(r#""capacity": {cap}"#),
                    format!(r#""travel_energy_rate": {}"#, *alpha as f64 / 4.0),
                ];
                if let Some(m) = ms {
                    f.push(format!(r#""max_sites": {m}"#));
                }
                if let Some(d) = md {
                    f.push(format!(r#""max_distance": {d}"#));
                }
                f.push(format!(r#""reserve": {reserve}"#));
                format!("{{{}}}", f.join(", "))
            })
            .collect();
        format!(
            r#"{{"depot": {{"id": 0, "x": 50, "y": 50}}, "sites": [{}], "robots": [{}]}}"#,
            s,
            r.join(", ")
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn every_method_passes_the_checker_under_random_limits(
            sites in prop::collection::vec((0i32..100, 0i32..100, 0u32..30), 1..25),
            robots in prop::collection::vec((40u32..300, 0u32..4, prop::option::of(1usize..8), prop::option::of(60u32..300), 0u32..20), 1..5),
        ) {
            let text = mission(&sites, &robots);
            let inst = load_text(&text, "random.json", None, &Overrides::default()).unwrap();
            for m in [Method::Paper, Method::Sweep, Method::Savings, Method::Nested, Method::Best] {
                let mut o = Options::method(m);
                o.iterations = Some(50);
                let plan = solve(&inst, &o).unwrap();
                let report = Report::new(&inst, &plan);
                let written = plan_json::write(&inst, &report, "test");
                let sub = plan_json::read(&written, "plan.json").unwrap();
                let verdict = crate::check::check(&inst, &sub);
                prop_assert!(verdict.is_valid(), "{m:?}: {:?}\n{text}", verdict.violations);
                // Every site is on a route or unassigned with a reason.
                let served: usize = report.routes.iter().map(|r| r.sites.len()).sum();
                prop_assert_eq!(served + report.unassigned.len(), sites.len());
                // Same input, same routes.
                prop_assert_eq!(solve(&inst, &o).unwrap(), plan);
            }
        }
    }

    #[test]
    fn the_longest_time_limit_has_a_deadline() {
        // `Duration::MAX` would overflow every deadline; an iteration limit ends these runs.
        let e22 = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/E-n22-k4.vrp");
        let aisles = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/network-aisles.json"
        );
        for path in [e22, aisles] {
            let inst =
                crate::formats::load(std::path::Path::new(path), &Overrides::default()).unwrap();
            let mut o = Options::method(Method::Best);
            o.iterations = Some(20);
            o.time_limit = Some(Duration::MAX);
            assert!(!solve(&inst, &o).unwrap().routes.is_empty(), "{path}");
            if path == aisles {
                // Eight sites: the proof is quick.
                o.method = Method::Exact;
                o.crossings = Crossings::Allow;
                assert!(!solve(&inst, &o).unwrap().routes.is_empty());
            }
        }
    }

    #[test]
    fn sweeping_methods_refuse_an_instance_without_positions_by_their_names() {
        let text = "NAME : M-n3\nTYPE : CVRP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EXPLICIT\n\
                    EDGE_WEIGHT_FORMAT : FULL_MATRIX\nCAPACITY : 2\nEDGE_WEIGHT_SECTION\n\
                    0 1 2\n1 0 1\n2 1 0\nDEMAND_SECTION\n1 0\n2 1\n3 1\n\
                    DEPOT_SECTION\n1\n-1\nEOF\n";
        let inst = load_text(text, "m.vrp", None, &Overrides::default()).unwrap();
        for (method, name) in [
            (Method::Paper, "paper"),
            (Method::Sweep, "sweep"),
            (Method::Nested, "nested"),
        ] {
            let err = solve(&inst, &Options::method(method))
                .unwrap_err()
                .to_string();
            assert!(err.contains(&format!("method {name} sweeps")), "{err}");
        }
        for method in [Method::Savings, Method::Best, Method::Exact] {
            let plan = solve(&inst, &Options::method(method)).unwrap();
            assert_eq!(plan.routes.len(), 1, "{method:?}");
        }
    }
}
