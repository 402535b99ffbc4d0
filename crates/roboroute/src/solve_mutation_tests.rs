//! Mutated inputs: small edits of a `.vrp` file (coordinates, explicit weights) and of a mission
//! on a one-way network (numbers replaced by extreme ones, lines dropped, doubled or swapped,
//! characters changed) either fail to load with an error or are planned by every method into a
//! plan that the checker accepts, without a panic. Each kind of edit here once found a panic
//! (a site at 4294967297, a node 1e20 away, a site too heavy for any robot on the network) or a
//! plan the checker refused (a robot listed twice).

use super::*;
use crate::formats::{Overrides, load_text, plan_json};
use crate::plan::Report;
use proptest::prelude::*;

const E22: &str = include_str!("../fixtures/E-n22-k4.vrp");
const AISLES: &str = include_str!("../../../examples/network-aisles.json");
const EXPLICIT: &str = "NAME : ex7\nTYPE : CVRP\nDIMENSION : 7\nEDGE_WEIGHT_TYPE : EXPLICIT
EDGE_WEIGHT_FORMAT : LOWER_ROW\nCAPACITY : 10\nEDGE_WEIGHT_SECTION\n5\n7 3\n9 6 4\n4 8 9 5
6 2 7 8 3\n8 9 3 2 6 5\nDEMAND_SECTION\n1 0\n2 3\n3 4\n4 2\n5 5\n6 3\n7 4\nDEPOT_SECTION\n1\n-1
EOF\n";

/// What a number may become.
const VALUES: [&str; 16] = [
    "-1",
    "0",
    "1e308",
    "1e20",
    "4294967297",
    "18446744073709551616",
    "1e-320",
    "0.5",
    "-0",
    "NaN",
    "",
    "x",
    "null",
    "[]",
    "3",
    "99999",
];

/// Applies edit `(at, kind, value)` to `text`.
fn edit(text: &str, (at, kind, value): (usize, u8, usize)) -> String {
    let lines: Vec<&str> = text.lines().collect();
    match kind % 4 {
        0 => {
            // The `at`-th number (a run of digits, sign and dot) becomes a value.
            let bytes = text.as_bytes();
            let is_num = |b: u8| b.is_ascii_digit() || b == b'.' || b == b'-';
            let starts: Vec<usize> = (0..bytes.len())
                .filter(|&i| is_num(bytes[i]) && (i == 0 || !is_num(bytes[i - 1])))
                .collect();
            let Some(&s) = starts.get(at % starts.len().max(1)) else {
                return text.to_string();
            };
            let e = (s..bytes.len())
                .find(|&i| !is_num(bytes[i]))
                .unwrap_or(bytes.len());
            format!(
                "{}{}{}",
                &text[..s],
                VALUES[value % VALUES.len()],
                &text[e..]
            )
        }
        1 => {
            let drop = at % lines.len().max(1);
            let kept: Vec<&str> = (0..lines.len())
                .filter(|&i| i != drop)
                .map(|i| lines[i])
                .collect();
            kept.join("\n")
        }
        2 => {
            let mut l = lines.clone();
            if !l.is_empty() {
                l.insert(at % l.len(), lines[value % lines.len()]);
            }
            l.join("\n")
        }
        _ => {
            let mut l = lines.clone();
            if !l.is_empty() {
                let (i, j) = (at % l.len(), value % l.len());
                l.swap(i, j);
            }
            l.join("\n")
        }
    }
}

/// Loads `text` and, when it loads, plans it with every method and checks each plan.
fn plan_every_way(text: &str, name: &str) -> Result<(), TestCaseError> {
    let Ok(inst) = load_text(text, name, None, &Overrides::default()) else {
        return Ok(());
    };
    for m in [
        Method::Paper,
        Method::Sweep,
        Method::Savings,
        Method::Nested,
        Method::Best,
    ] {
        let mut o = Options::method(m);
        o.iterations = Some(10);
        let Ok(plan) = solve(&inst, &o) else {
            continue;
        };
        let report = Report::new(&inst, &plan);
        let written = plan_json::write(&inst, &report, "mutated");
        let read = plan_json::read(&written, "plan.json");
        prop_assert!(read.is_ok(), "{m:?}: {:?}\n{text}", read.err());
        let verdict = crate::check::check(&inst, &read.unwrap());
        prop_assert!(
            verdict.is_valid(),
            "{m:?}: {:?}\n{text}",
            verdict.violations
        );
    }
    Ok(())
}

fn edits() -> impl Strategy<Value = Vec<(usize, u8, usize)>> {
    prop::collection::vec((0usize..10_000, 0u8..4, 0usize..100), 1..4)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    #[test]
    fn mutated_vrp_files_load_or_fail_cleanly(e in edits(), explicit in any::<bool>()) {
        let base = if explicit { EXPLICIT } else { E22 };
        let text = e.iter().fold(base.to_string(), |t, &x| edit(&t, x));
        plan_every_way(&text, "mutated.vrp")?;
    }

    #[test]
    fn mutated_network_missions_load_or_fail_cleanly(e in edits()) {
        let text = e.iter().fold(AISLES.to_string(), |t, &x| edit(&t, x));
        plan_every_way(&text, "mutated.json")?;
    }
}

#[test]
fn the_edits_that_once_panicked_plan_cleanly() {
    let far_site = E22.replace("\n5 128 252\n", "\n5 128 4294967297\n");
    let far_node = AISLES.replace(r#""island", "x": 70,"#, r#""island", "x": 1e20,"#);
    let heavy = AISLES.replace(r#""task_energy": 30}"#, r#""task_energy": 4294967297}"#);
    for (text, name) in [
        (far_site, "far.vrp"),
        (far_node, "far.json"),
        (heavy, "heavy.json"),
    ] {
        assert!(text != E22 && text != AISLES, "{name}: no edit");
        assert!(
            load_text(&text, name, None, &Overrides::default()).is_ok(),
            "{name}"
        );
        plan_every_way(&text, name).unwrap();
    }
    // A robot listed twice: the paper's method planned a route for each copy, and the checker
    // refused the robot used twice. Two robots may not share an id now.
    let twin = AISLES.replacen(
        r#"{"id": "r1", "capacity": 400},"#,
        r#"{"id": "r1", "capacity": 400}, {"id": "r1", "capacity": 400},"#,
        1,
    );
    assert_ne!(twin, AISLES, "no twin");
    let e = load_text(&twin, "twin.json", None, &Overrides::default()).unwrap_err();
    assert!(e.to_string().contains("is also robots[0]"), "{e}");
    // A negative edge weight made a route's length negative, and the search's excess over the
    // distance limit overflowed: it is refused at load now.
    let negative = edit(EXPLICIT, (7123, 0, 16));
    assert!(negative.contains("-1"), "no negative weight");
    let e = load_text(&negative, "neg.vrp", None, &Overrides::default()).unwrap_err();
    assert!(e.to_string().contains("is negative"), "{e}");
}
