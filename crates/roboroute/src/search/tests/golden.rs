//! Golden tests: a fixed seed and iteration limit reproduce exact costs on CVRPLIB instances
//! (read from `shared/data/cvrplib` beside the repository; skipped with a message without it).

use super::{assert_valid, params};
use crate::search::{Crossings, Objective, run};

/// The distance of the plan `run` gives for CVRPLIB instance `name` (seed 1, `iterations`,
/// `robots` fixing the fleet); `None` without the data.
pub(in crate::search) fn golden(name: &str, robots: Option<usize>, iterations: u64) -> Option<f64> {
    let lib = crate::testdata::cvrplib_or_skip()?;
    let set = name.split('-').next().unwrap();
    let o = crate::formats::Overrides {
        robots,
        ..Default::default()
    };
    let inst = crate::formats::load(
        &lib.join(set).join("Instances").join(format!("{name}.vrp")),
        &o,
    )
    .unwrap();
    let plan = run(
        &inst,
        &params(1, iterations, Crossings::Allow, Objective::Energy),
        None,
        &mut |_| {},
    );
    assert_valid(&inst, &plan);
    assert!(plan.unassigned.is_empty());
    Some(
        plan.routes
            .iter()
            .map(|r| inst.route_distance(&r.sites))
            .sum(),
    )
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
