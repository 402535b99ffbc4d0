//! Golden tests: a fixed seed and iteration limit reproduce exact costs on CVRPLIB instances
//! (read from `shared/data/cvrplib` beside the repository; skipped with a message without it).

use super::{assert_valid, params};
use crate::model::Instance;
use crate::plan::Plan;
use crate::search::{Crossings, Objective, run};
use std::path::PathBuf;

/// CVRPLIB instance `name` (`robots` fixing the fleet) and the path of its best-known plan;
/// `None` without the data.
fn cvrplib(name: &str, robots: Option<usize>) -> Option<(Instance, PathBuf)> {
    let lib = crate::testdata::cvrplib_or_skip()?;
    let set = lib.join(name.split('-').next().unwrap());
    let o = crate::formats::Overrides {
        robots,
        ..Default::default()
    };
    let inst =
        crate::formats::load(&set.join("Instances").join(format!("{name}.vrp")), &o).unwrap();
    Some((inst, set.join("Solutions").join(format!("{name}.sol"))))
}

/// Total distance of `plan`'s routes.
fn distance(inst: &Instance, plan: &Plan) -> f64 {
    plan.routes
        .iter()
        .map(|r| inst.route_distance(&r.sites))
        .sum()
}

/// The distance of the plan `run` gives for CVRPLIB instance `name` (seed 1, `iterations`,
/// `robots` fixing the fleet); `None` without the data.
fn golden(name: &str, robots: Option<usize>, iterations: u64) -> Option<f64> {
    let (inst, plan) = golden_plan(name, robots, iterations)?;
    Some(distance(&inst, &plan))
}

/// The instance and the valid plan, serving every site, behind `golden`.
fn golden_plan(name: &str, robots: Option<usize>, iterations: u64) -> Option<(Instance, Plan)> {
    let (inst, _) = cvrplib(name, robots)?;
    let plan = run(
        &inst,
        &params(1, iterations, Crossings::Allow, Objective::Energy),
        None,
        &mut |_| {},
    );
    assert_valid(&inst, &plan);
    assert!(plan.unassigned.is_empty());
    Some((inst, plan))
}

#[test]
fn golden_e_n22_k4_with_four_robots_reaches_375() {
    if let Some(cost) = golden("E-n22-k4", Some(4), 200) {
        assert_eq!(cost, 375.0);
    }
}

#[test]
fn golden_a_n32_k5_reaches_784() {
    if let Some(cost) = golden("A-n32-k5", None, 300) {
        assert_eq!(cost, 784.0);
    }
}

#[test]
fn golden_e_n30_k3_unlimited_reaches_503() {
    if let Some(cost) = golden("E-n30-k3", None, 300) {
        assert_eq!(cost, 503.0);
    }
}

/// The genetic search on 100 sites (see `ILS_MIN`) with a fixed fleet: 815 is the best-known
/// cost (CVRPLIB).
#[test]
fn golden_e_n101_k8_with_eight_robots_reaches_815() {
    if let Some(cost) = golden("E-n101-k8", Some(8), 3000) {
        assert_eq!(cost, 815.0);
    }
}

/// From the best-known plan of X-n125-k30 (55539, the iterated local search's size) a short
/// run returns a plan no worse: the caller's plan is kept as given. Before, the local search
/// under the first penalties left the capacity and the run returned the sweep (35551 on
/// X-n101-k25); here, without the given plan kept, 0 iterations give 56869.
#[test]
fn from_the_best_known_plan_a_short_run_returns_no_worse() {
    let Some((inst, sol)) = cvrplib("X-n125-k30", None) else {
        return;
    };
    let sol = crate::formats::read_plan(&sol).unwrap();
    let initial = crate::formats::to_plan(&inst, &sol).unwrap();
    assert_eq!(distance(&inst, &initial), 55539.0);
    for iterations in [0, 1, 200] {
        let p = params(1, iterations, Crossings::Allow, Objective::Energy);
        let plan = run(&inst, &p, Some(&initial), &mut |_| {});
        assert_valid(&inst, &plan);
        assert_eq!(distance(&inst, &plan), 55539.0, "{iterations} iterations");
    }
}

/// Without a plan to start from, a short run ends below the savings plan it starts from: the
/// start's local search is repaired back within the capacity. Before, every start broke the
/// capacity and 1000 steps returned the sweep's 35551 against 28986 for savings (X-n101-k25,
/// then the iterated local search's). Here without the repair: 71483 against 59659.
#[test]
fn a_short_run_of_the_iterated_local_search_beats_savings() {
    let Some((inst, _)) = cvrplib("X-n125-k30", None) else {
        return;
    };
    let savings = crate::construct::savings(&inst);
    let p = params(1, 0, Crossings::Allow, Objective::Energy);
    let plan = run(&inst, &p, None, &mut |_| {});
    assert_valid(&inst, &plan);
    assert!(
        distance(&inst, &plan) < distance(&inst, &savings),
        "{}",
        distance(&inst, &plan)
    );
}

/// The iterated local search's route ceiling: 5000 steps on X-n153-k22 end at 21257 with 23
/// routes (the best-known plan: 21220 with 23). Without the ceiling the same steps gave 21354
/// with 24 routes.
#[test]
fn golden_x_n153_k22_closes_a_route_and_reaches_21257() {
    let Some((inst, plan)) = golden_plan("X-n153-k22", None, 5000) else {
        return;
    };
    assert_eq!((distance(&inst, &plan), plan.routes.len()), (21257.0, 23));
}

#[test]
fn golden_x_n153_k22_with_40_identical_robots_closes_a_route_and_reaches_21267() {
    // The route ceiling holds for a fixed fleet of identical robots too: without it, 21385 with
    // 24 routes.
    let Some((inst, plan)) = golden_plan("X-n153-k22", Some(40), 5000) else {
        return;
    };
    assert_eq!((distance(&inst, &plan), plan.routes.len()), (21267.0, 23));
}

/// E-n22-k4 (the repository's copy) with every coordinate times `k` (exact distances below 1).
fn e22_times(k: f64) -> Instance {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/E-n22-k4.vrp");
    let text = std::fs::read_to_string(path).unwrap();
    let (head, rest) = text.split_once("NODE_COORD_SECTION\n").unwrap();
    let (coords, tail) = rest.split_once("DEMAND_SECTION").unwrap();
    let scaled: String = coords
        .lines()
        .map(|l| {
            let f: Vec<f64> = l.split_whitespace().map(|v| v.parse().unwrap()).collect();
            format!("{} {} {}\n", f[0], f[1] * k, f[2] * k)
        })
        .collect();
    let text = format!("{head}NODE_COORD_SECTION\n{scaled}DEMAND_SECTION{tail}");
    let o = crate::formats::Overrides {
        distance: (k < 1.0).then_some(crate::model::Convention::Exact),
        ..Default::default()
    };
    crate::formats::load_text(&text, "e22.vrp", None, &o).unwrap()
}

#[test]
fn every_distance_scale_reaches_the_same_plans() {
    // Coordinates up to 3e21: penalties that make the capacity bind, and a fixed point coarser
    // than the units beyond 1e12 (the search stayed over capacity from 1e11 on, and from 1e17
    // the distances overflowed); down to 3e-7: a finer fixed point (all distances were 0).
    for k in [1e-9, 1e-6, 1e11, 1e15, 1e19] {
        let inst = e22_times(k);
        for (crossings, want) in [(Crossings::Allow, 375.2798), (Crossings::Avoid, 383.5168)] {
            let p = params(1, 200, crossings, Objective::Energy);
            let plan = run(&inst, &p, None, &mut |_| {});
            assert_valid(&inst, &plan);
            let got = distance(&inst, &plan) / k;
            assert!((got - want).abs() < 1e-3, "{k} {crossings:?}: {got}");
        }
    }
}

/// Where no crossing-free plan exists (P-n23-k8 with its 8 robots; `--method exact` proves
/// it for P-n22-k8), `avoid` returns the plan with the fewest crossings the search reached.
/// With an iteration limit below 101 sites that is the cheapest plan with its crossings
/// brought down: 7, against 23 for the plan of `allow` (`avoid` returned the cheapest plan it
/// found before, with 19).
#[test]
fn a_fleet_too_small_for_crossing_free_routes_gets_the_fewest_crossings_found() {
    // (instance, iterations, objective): under the makespan objective too.
    for (name, iterations, objective) in [
        ("P-n23-k8", 200, Objective::Energy),
        ("P-n22-k8", 300, Objective::Makespan),
    ] {
        let Some((inst, _)) = cvrplib(name, Some(8)) else {
            return;
        };
        let plan = |cr| {
            run(
                &inst,
                &params(1, iterations, cr, objective),
                None,
                &mut |_| {},
            )
        };
        let (allow, avoid) = (plan(Crossings::Allow), plan(Crossings::Avoid));
        assert_valid(&inst, &avoid);
        assert!(avoid.unassigned.is_empty(), "{name}");
        let crossings = |p: &Plan| crate::plan::Report::new(&inst, p).crossings.unwrap();
        let (with, fewest) = (crossings(&allow), crossings(&avoid));
        assert!(
            2 * fewest <= with,
            "{name}: {fewest} crossings against {with}"
        );
    }
}
