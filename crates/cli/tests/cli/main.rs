//! End-to-end tests of the `roboroute` command line: the contract scripts rely on (arguments,
//! outputs, exit codes) on small fixtures and, where present, CVRPLIB files from `shared/data`.

mod bench;
mod check;
mod interrupt;
mod threads;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn rr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roboroute"))
        .args(args)
        .output()
        .expect("runs")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fixture(name: &str) -> String {
    root()
        .join("crates/roboroute/fixtures")
        .join(name)
        .display()
        .to_string()
}

fn example(name: &str) -> String {
    root().join("examples").join(name).display().to_string()
}

fn json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}): {}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("roboroute-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn paper_method_reproduces_eil22_with_four_robots() {
    let e22 = fixture("E-n22-k4.vrp");
    let out = rr(&[
        "solve",
        &e22,
        "--method",
        "paper",
        "--robots",
        "4",
        "--capacity",
        "7000",
        "--travel-energy",
        "10",
        "--distance",
        "exact",
        "--json",
        "-",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let p = json(&out);
    assert!((p["total_energy"].as_f64().unwrap() - 26504.045229).abs() < 1e-3);
    assert!((p["max_route_distance"].as_f64().unwrap() - 123.659089).abs() < 1e-3);
    assert_eq!(p["crossings"], 0);
    assert_eq!(
        p["routes"][0]["sites"],
        serde_json::json!([13, 10, 8, 6, 3])
    );
}

#[test]
fn unassigned_sites_exit_3() {
    let e33 = fixture("E-n33-k4.vrp");
    let out = rr(&[
        "solve",
        &e33,
        "--method",
        "paper",
        "--robots",
        "4",
        "--capacity",
        "8500",
        "--distance",
        "exact",
        "--json",
        "-",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let p = json(&out);
    assert_eq!(p["unassigned"][0]["site"], 5);
    assert_eq!(p["feasible"], false);
    // The checker agrees: valid, but incomplete, hence 3 as well.
    let plan = std::env::temp_dir().join(format!("roboroute-e33-{}.json", std::process::id()));
    std::fs::write(&plan, &out.stdout).unwrap();
    let args = ["--robots", "4", "--capacity", "8500", "--distance", "exact"];
    let check = rr(&[&["check", &e33, plan.to_str().unwrap()], &args[..]].concat());
    let text = String::from_utf8_lossy(&check.stdout);
    assert_eq!(check.status.code(), Some(3), "{text}");
    assert!(
        text.contains("VALID (incomplete: 1 sites unassigned)"),
        "{text}"
    );
}

#[test]
fn every_method_plans_every_example_and_writes_every_format() {
    for ex in ["inspection-plane.json", "network-aisles.json"] {
        for m in ["paper", "sweep", "savings", "best"] {
            let (j, s, v) = (
                tmp(&format!("{ex}-{m}.json")),
                tmp(&format!("{ex}-{m}.sol")),
                tmp(&format!("{ex}-{m}.svg")),
            );
            let out = rr(&[
                "solve",
                &example(ex),
                "--method",
                m,
                "--iterations",
                "200",
                "--json",
                j.to_str().unwrap(),
                "--sol",
                s.to_str().unwrap(),
                "--svg",
                v.to_str().unwrap(),
            ]);
            let code = out.status.code();
            assert!(
                code == Some(0) || code == Some(3),
                "{ex} {m}: {code:?} {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let plan: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&j).unwrap()).unwrap();
            assert!(!plan["routes"].as_array().unwrap().is_empty());
            assert!(std::fs::read_to_string(&v).unwrap().contains("<svg"));
            assert!(
                String::from_utf8_lossy(&out.stdout).contains("total"),
                "summary on stdout"
            );
            if ex.starts_with("network") {
                // The island site has no arc: unreachable, reported, the rest planned.
                assert_eq!(code, Some(3));
                assert_eq!(plan["unassigned"][0]["reason"], "unreachable");
                assert!(
                    plan["routes"][0]["path"].as_array().unwrap().len()
                        > plan["routes"][0]["sites"].as_array().unwrap().len()
                );
            }
            let chk = rr(&["check", &example(ex), j.to_str().unwrap()]);
            // The checker exits as `solve` did: 0 complete, 3 valid but incomplete.
            assert_eq!(
                chk.status.code(),
                code,
                "{ex} {m}: {}",
                String::from_utf8_lossy(&chk.stdout)
            );
        }
    }
}

#[test]
fn bad_input_exits_1_with_a_message_naming_the_problem() {
    let src = std::fs::read_to_string(fixture("E-n22-k4.vrp")).unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        ("truncated.vrp", src[..300].to_string(), "truncated.vrp"),
        ("weight.vrp", src.replace("EUC_2D", "GEO_3D_WEIRD"), "GEO_3D_WEIRD"),
        ("nodepot.vrp", src.split("DEPOT_SECTION").next().unwrap().to_string(), "DEPOT_SECTION"),
        ("dim.vrp", src.replace("DIMENSION : 22", "DIMENSION : 25"), "DIMENSION"),
        ("abc.vrp", src.replace("\n5 128 252\n", "\n5 128 abc\n"), ":12:"),
        ("nan.vrp", src.replace("\n5 128 252\n", "\n5 NaN 252\n"), "not finite"),
        ("neg.vrp", src.replace("\n5 1400\n", "\n5 -1400\n"), "negative"),
        ("dup.vrp", src.replace("\n5 128 252\n", "\n4 128 252\n"), "twice"),
        ("zero.vrp", src.replace("CAPACITY : 6000", "CAPACITY : 0"), "capacity"),
        ("empty.vrp", String::new(), "DIMENSION"),
        ("types.json", r#"{"sites": 3}"#.to_string(), "sites"),
        ("unknown.json", r#"{"depot": {"id": 0, "x": 0, "y": 0}, "sites": [], "robots": [{"capacity": 1}], "bogus_field": 1}"#.to_string(), "bogus_field"),
        ("broken.json", r#"{"depot": {"id": 0, "x": 0, "y": 0}, "sites": [], "#.to_string(), "broken.json:1"),
        // A count that would need more memory than the machine has is refused before any robot is made.
        ("fleet.json", r#"{"depot": {"id": 0, "x": 0, "y": 0}, "sites": [], "robots": [{"capacity": 1, "count": 9000000000000000000}]}"#.to_string(), "robots: more than"),
        ("fleets.json", r#"{"depot": {"id": 0, "x": 0, "y": 0}, "sites": [], "robots": [{"capacity": 1, "count": 18446744073709551615}, {"capacity": 1}]}"#.to_string(), "robots: more than"),
    ];
    for (name, text, needle) in cases {
        let f = tmp(name);
        std::fs::write(&f, text).unwrap();
        let out = rr(&["solve", f.to_str().unwrap(), "--json", "-"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert!(
            err.contains(needle),
            "{name}: message `{err}` lacks `{needle}`"
        );
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(out.stdout.is_empty(), "{name}: a plan was written");
    }
    let out = rr(&[
        "solve",
        &fixture("E-n22-k4.vrp"),
        "--robots",
        "1000000000000",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("at most"));
    let bin = tmp("binary.vrp");
    std::fs::write(&bin, b"\x00\x01\x02garbage\xff\xfe").unwrap();
    assert_eq!(rr(&["solve", bin.to_str().unwrap()]).status.code(), Some(1));
    // Time limits no `Duration` holds are refused, not a panic.
    let e22 = fixture("E-n22-k4.vrp");
    for args in [
        vec!["solve", &e22, "--time-limit", "1e308"],
        vec!["solve", &e22, "--time-limit", "NaN"],
        vec!["bench", &e22, "--time-per-site", "1e308"],
        vec!["bench", &e22, "--time-per-site", "NaN"],
        vec!["serve", "--max-time-limit", "1e308"],
    ] {
        let out = rr(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("seconds >= 0"), "{args:?}: {err}");
    }
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(rr(&["solve"]).status.code(), Some(2));
    assert_eq!(
        rr(&["solve", "x.vrp", "--method", "magic"]).status.code(),
        Some(2)
    );
}

#[test]
fn a_site_heavier_than_every_robot_is_unassigned_with_that_reason() {
    let src = std::fs::read_to_string(fixture("E-n22-k4.vrp"))
        .unwrap()
        .replace("\n5 1400\n", "\n5 7000\n");
    let f = tmp("heavy.vrp");
    std::fs::write(&f, src).unwrap();
    for m in ["paper", "sweep", "savings", "best"] {
        let out = rr(&[
            "solve",
            f.to_str().unwrap(),
            "--method",
            m,
            "--iterations",
            "100",
            "--json",
            "-",
        ]);
        assert_eq!(out.status.code(), Some(3), "{m}");
        let p = json(&out);
        assert_eq!(p["unassigned"][0]["site"], 5, "{m}");
        assert!(
            p["unassigned"][0]["reason"]
                .as_str()
                .unwrap()
                .contains("capacity"),
            "{m}: {}",
            p["unassigned"][0]
        );
    }
}

#[test]
fn demo_writes_a_picture_per_scenario_and_the_paper_figures() {
    let out_dir = tmp("demo");
    let out = rr(&["demo", "--out", out_dir.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("288.2088") && text.contains("25382"));
    assert!(!text.contains(" NO "));
    let svgs = std::fs::read_dir(&out_dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "svg")
        })
        .count();
    assert!(svgs >= 8, "{svgs} pictures");
}

/// A mission of `n` sites on a spiral around the depot, three robots of capacity 40.
fn spiral_mission(n: usize) -> PathBuf {
    let sites: Vec<String> = (0..n)
        .map(|k| {
            let (a, r) = (k as f64 * 2.4, 10.0 + 3.0 * k as f64);
            format!(
                r#"{{"id": {}, "x": {:.1}, "y": {:.1}, "task_energy": {}}}"#,
                k + 1,
                r * a.cos(),
                r * a.sin(),
                5 + k % 4
            )
        })
        .collect();
    let text = format!(
        r#"{{"depot": {{"id": 0, "x": 0, "y": 0}}, "sites": [{}], "robots": [{{"capacity": 40, "count": 3}}]}}"#,
        sites.join(", ")
    );
    let path = tmp(&format!("spiral-{n}.json"));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn exact_method_proves_small_missions_and_refuses_large_ones() {
    let small = spiral_mission(10);
    let mut lengths = Vec::new();
    for crossings in ["allow", "avoid"] {
        let out = rr(&[
            "solve",
            small.to_str().unwrap(),
            "--method",
            "exact",
            "--crossings",
            crossings,
            "--json",
            "-",
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{err}");
        assert!(err.contains("exact: proven optimal"), "{err}");
        let p = json(&out);
        assert_eq!(p["method"], "exact");
        assert_eq!(p["proof"], "optimal");
        assert!(p["unassigned"].as_array().unwrap().is_empty());
        if crossings == "avoid" {
            assert_eq!(p["crossings"], 0);
        }
        lengths.push(p["total_distance"].as_f64().unwrap());
    }
    assert!(lengths[1] >= lengths[0] - 1e-9, "{lengths:?}");
    // The improvement search cannot beat the proof.
    let out = rr(&["solve", small.to_str().unwrap(), "--json", "-", "--quiet"]);
    assert!(json(&out)["total_distance"].as_f64().unwrap() >= lengths[1] - 1e-9);
    let large = spiral_mission(23);
    let out = rr(&["solve", large.to_str().unwrap(), "--method", "exact"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("at most 22 sites"));
}

#[test]
fn a_fleet_too_small_for_crossing_free_routes_is_told_and_gets_fewer_crossings() {
    // P-n23-k8 has no crossing-free plan with 8 robots (its cheapest plans cross about 20
    // times), and one with 9.
    let p23 = fixture("P-n23-k8.vrp");
    let solve = |robots: &str, crossings: &str| {
        let args = ["solve", &p23, "--robots", robots, "--iterations", "200"];
        let out = rr(&[&args[..], &["--crossings", crossings, "--json", "-"]].concat());
        assert_eq!(out.status.code(), Some(0));
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        (json(&out)["crossings"].as_u64().unwrap(), stderr)
    };
    let note = "no crossing-free plan";
    let (cheapest, told) = solve("8", "allow");
    assert!(!told.contains(note), "{told}");
    let (fewest, told) = solve("8", "avoid");
    assert!(told.contains(note), "{told}");
    assert!(
        fewest > 0 && 2 * fewest <= cheapest,
        "{fewest} against {cheapest}"
    );
    let (none, told) = solve("9", "avoid");
    assert_eq!(none, 0);
    assert!(!told.contains(note), "{told}");
}

#[test]
fn a_crossing_free_plan_tells_its_price_against_the_cheapest_plan_with_crossings() {
    // E-n22-k4: the optimum, 375, crosses twice; the crossing-free optimum is 382, and the
    // search finds both within 300 offspring.
    let e22 = fixture("E-n22-k4.vrp");
    let solve = |more: &[&str]| {
        let args = ["solve", &e22, "--iterations", "300", "--json", "-"];
        let out = rr(&[&args[..], more].concat());
        assert_eq!(out.status.code(), Some(0));
        (
            json(&out),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (plan, told) = solve(&[]);
    assert_eq!(plan["total_distance"].as_f64(), Some(382.0), "{told}");
    assert!(
        told.contains("price of crossing-free routes: 1.87% (382 against 375,"),
        "{told}"
    );
    let price = &plan["price"];
    assert_eq!(price["with_crossings"].as_f64(), Some(375.0));
    let percent = price["percent"].as_f64().unwrap();
    assert!((percent - 100.0 * 7.0 / 375.0).abs() < 1e-9, "{percent}");
    for other in [
        &["--crossings", "allow"][..],
        &["--objective", "makespan"],
        &["--quiet"],
    ] {
        let (plan, told) = solve(other);
        assert!(!told.contains("price"), "{other:?}: {told}");
        // `--quiet` silences standard error only.
        let quiet = other == ["--quiet"];
        assert_eq!(plan.get("price").is_some(), quiet, "{other:?}");
    }
    // The exact method proves both optima: P-n16-k8's is 450 with crossings, 466 without.
    let p16 = fixture("P-n16-k8.vrp");
    let out = rr(&["solve", &p16, "--method", "exact", "--json", "-"]);
    let told = String::from_utf8_lossy(&out.stderr);
    assert!(
        told.contains(
            "price of crossing-free routes: 3.56% (466 against 450, the optimum with crossings)"
        ),
        "{told}"
    );
    assert_eq!(json(&out)["price"]["with_crossings"].as_f64(), Some(450.0));
}
