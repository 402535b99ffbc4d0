//! The search's numbering of a large instance's sites along a Hilbert curve, or a
//! nearest-neighbour chain without positions (`locality_order`): it numbers them by place, and
//! the plan comes back in the input's numbering.

use super::*;
use crate::formats::{Overrides, plan_json};
use crate::plan::Report;

/// X-n701-k44 (700 sites, above `LOCALITY_MIN`), from the shared CVRPLIB data.
fn x701() -> Option<Instance> {
    let dir = crate::testdata::cvrplib_or_skip()?;
    let path = dir.join("X/Instances/X-n701-k44.vrp");
    Some(crate::formats::load(&path, &Overrides::default()).unwrap())
}

/// `inst` with its distances as a matrix and no positions, as an explicit `.vrp` gives it.
fn without_positions(inst: &Instance) -> Instance {
    let n = inst.nodes.len();
    let mut out = inst.clone();
    out.dist = crate::model::Distances::Matrix {
        n,
        d: (0..n * n).map(|k| inst.d(k / n, k % n)).collect(),
    };
    out.nodes.iter_mut().for_each(|v| v.pos = None);
    out
}

/// Total distance between sites that follow one another in `order`.
fn walk(inst: &Instance, order: &[usize]) -> f64 {
    order[1..].windows(2).map(|w| inst.d(w[0], w[1])).sum()
}

#[test]
fn a_large_instance_is_numbered_by_place_and_a_smaller_one_as_given() {
    let Some(inst) = x701() else { return };
    numbered_by_place(&inst);
    numbered_by_place(&without_positions(&inst));
}

fn numbered_by_place(inst: &Instance) {
    let given: Vec<usize> = (0..inst.nodes.len()).collect();
    let mut keep = given.clone();
    locality_order(inst, &mut keep);
    assert_eq!(keep[0], 0, "the depot stays first");
    let mut sorted = keep.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, given, "a permutation of the nodes");
    // X-n701-k44's sites are in no spatial order: one after another in the curve's (or the
    // chain's) order they lie far closer together.
    let (along, input) = (walk(inst, &keep), walk(inst, &given));
    assert!(along < 0.2 * input, "{along} against {input}");
    // Up to `LOCALITY_MIN` sites the numbering stays the input's.
    let mut small: Vec<usize> = (0..=LOCALITY_MIN).collect();
    locality_order(inst, &mut small);
    assert_eq!(small, (0..=LOCALITY_MIN).collect::<Vec<_>>());
}

#[test]
fn the_plan_of_a_renumbered_instance_is_told_in_the_input_numbering() {
    let Some(inst) = x701() else { return };
    told_in_the_input_numbering(&inst);
    told_in_the_input_numbering(&without_positions(&inst));
}

fn told_in_the_input_numbering(inst: &Instance) {
    let mut o = Options::method(Method::Best);
    o.iterations = Some(3);
    o.crossings = Crossings::Allow;
    let mut best = None;
    let plan = solve_observed(inst, &o, &mut |s| best = s.best.or(best)).unwrap();
    let report = Report::new(inst, &plan);
    assert!(report.feasible);
    let written = plan_json::write(inst, &report, "test");
    let told = plan_json::read(&written, "plan.json").unwrap();
    assert!(crate::check::check(inst, &told).is_valid());
    // The search measured its plan on the renumbered instance; measured on the input's, the
    // plan told back costs the same.
    let best = best.expect("the search reports its best plan");
    assert!(
        (report.total_distance - best).abs() < 1e-6,
        "{} against the search's {best}",
        report.total_distance
    );
}

#[test]
fn a_plan_to_start_from_is_read_in_the_input_numbering() {
    let Some(inst) = x701() else { return };
    let Some(dir) = crate::testdata::cvrplib_or_skip() else {
        return;
    };
    let sol = crate::formats::read_plan(&dir.join("X/Solutions/X-n701-k44.sol")).unwrap();
    let best_known = crate::formats::to_plan(&inst, &sol).unwrap();
    assert_eq!(Report::new(&inst, &best_known).total_distance, 81923.0);
    // The search never returns a plan worse than the one it is given: read in the wrong
    // numbering, that plan would cost several times as much.
    let mut o = Options::method(Method::Best);
    o.iterations = Some(1);
    o.crossings = Crossings::Allow;
    o.initial = Some(best_known);
    let plan = solve(&inst, &o).unwrap();
    assert!(Report::new(&inst, &plan).total_distance <= 81923.0);
}
