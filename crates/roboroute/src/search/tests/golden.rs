//! Golden tests: a fixed seed and iteration limit reproduce exact costs on CVRPLIB instances
//! (read from `shared/data/cvrplib` beside the repository).

use super::{assert_valid, params};
use crate::search::{Crossings, Objective, run};

/// `shared/data/cvrplib`, found by walking up from the crate.
fn cvrplib() -> Option<std::path::PathBuf> {
    let mut d = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    loop {
        let c = d.join("shared/data/cvrplib");
        if c.is_dir() {
            return Some(c);
        }
        if !d.pop() {
            return None;
        }
    }
}

pub(in crate::search) fn golden(name: &str, robots: Option<usize>, iterations: u64) -> f64 {
    let lib = cvrplib().expect("shared/data/cvrplib beside the repository");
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
    plan.routes
        .iter()
        .map(|r| inst.route_distance(&r.sites))
        .sum()
}

#[test]
fn golden_e_n22_k4_with_four_robots_reaches_375() {
    assert_eq!(golden("E-n22-k4", Some(4), 200), 375.0);
}

#[test]
fn golden_a_n32_k5_reaches_784() {
    assert_eq!(golden("A-n32-k5", None, 300), 784.0);
}

#[test]
fn golden_e_n30_k3_unlimited_reaches_503() {
    assert_eq!(golden("E-n30-k3", None, 300), 503.0);
}
