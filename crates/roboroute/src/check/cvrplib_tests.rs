//! Every best-known CVRPLIB solution of sets A, B, E, P and X checks valid with its stated cost
//! (rounded distances, unlimited fleet), except three defective files whose defects the checker
//! must name. Reads `shared/data`, found by walking up from the crate's directory; skipped with a
//! message when it is absent.

use super::*;
use crate::formats::{Overrides, load, sol};

use crate::testdata::cvrplib_or_skip;

fn check_one(dir: &std::path::Path, set: &str, name: &str) -> CheckReport {
    let inst = load(
        &dir.join(set).join("Instances").join(format!("{name}.vrp")),
        &Overrides::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let path = dir.join(set).join("Solutions").join(format!("{name}.sol"));
    let text = std::fs::read_to_string(&path).unwrap();
    check(
        &inst,
        &sol::read(&text, &path.display().to_string()).unwrap_or_else(|e| panic!("{e}")),
    )
}

#[test]
fn every_best_known_solution_checks_and_the_three_defective_ones_are_caught() {
    let Some(dir) = cvrplib_or_skip() else {
        return;
    };
    let defective = ["B-n50-k8", "B-n57-k7", "E-n30-k3"];
    let (mut valid, mut caught, mut wrong) = (0, 0, Vec::new());
    for set in ["A", "B", "E", "P", "X"] {
        let mut names: Vec<String> = std::fs::read_dir(dir.join(set).join("Solutions"))
            .unwrap()
            .filter_map(|e| {
                e.ok()?
                    .file_name()
                    .to_str()?
                    .strip_suffix(".sol")
                    .map(String::from)
            })
            .collect();
        names.sort();
        for name in names {
            let r = check_one(&dir, set, &name);
            if defective.contains(&name.as_str()) {
                caught += usize::from(!r.is_valid());
                continue;
            }
            if r.is_complete() {
                valid += 1;
            } else {
                let first: Vec<String> =
                    r.violations.iter().take(3).map(|v| v.to_string()).collect();
                wrong.push(format!("{name}: {first:?}"));
            }
        }
    }
    eprintln!("{valid} best-known solutions valid, {caught} of 3 defective ones caught");
    assert!(wrong.is_empty(), "{wrong:#?}");
    assert_eq!(caught, 3);
    assert_eq!(valid, 184, "solutions found");
}

#[test]
fn the_defects_are_described() {
    let Some(dir) = cvrplib_or_skip() else {
        return;
    };
    let r = check_one(&dir, "B", "B-n50-k8");
    assert!(
        matches!(&r.violations[..], [Violation::VisitedTwice { site: Id::Num(2), routes }, Violation::Missing { site: Id::Num(3) }, Violation::CostMismatch { .. }] if routes.len() == 2),
        "{:?}",
        r.violations
    );
    let r = check_one(&dir, "B", "B-n57-k7");
    assert_eq!(
        r.violations,
        vec![Violation::CostMismatch {
            claimed: 1153.0,
            actual: 1155.0
        }]
    );
    let r = check_one(&dir, "E", "E-n30-k3");
    assert_eq!(
        r.violations,
        vec![Violation::CostMismatch {
            claimed: 534.0,
            actual: 537.0
        }]
    );
}
