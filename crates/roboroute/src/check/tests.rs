//! Small fixtures, one or more per kind of violation (a plan's stated figures and the plan
//! writers' round trips: `written_tests`; network plans: `network_tests`).

use super::*;
use crate::formats::{Overrides, load_text, plan_json, sol};
use crate::model::{Distances, Fleet, Node};

/// Four sites on a square around the depot, demand 1 each, capacity 3.
pub(super) const VRP: &str = "NAME : sq\nDIMENSION : 5\nEDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 3\nNODE_COORD_SECTION\n\
    1 0 0\n2 10 0\n3 10 10\n4 -10 10\n5 -10 0\nDEMAND_SECTION\n1 0\n2 1\n3 1\n4 1\n5 1\nDEPOT_SECTION\n1\n-1\nEOF\n";

/// Two robots of different capacity and limits, three sites.
pub(super) const MISSION: &str = r#"{"name": "m", "depot": {"id": "D", "x": 0, "y": 0},
  "sites": [{"id": "a", "x": 3, "y": 4, "task_energy": 5},
            {"id": "b", "x": -3, "y": 4, "task_energy": 5},
            {"id": "c", "x": 0, "y": -5, "task_energy": 5}],
  "travel_energy_rate": 1,
  "robots": [{"id": "r1", "capacity": 40, "reserve": 10, "max_sites": 2},
             {"id": "r2", "capacity": 100, "max_distance": 12}]}"#;

pub(super) fn load(text: &str, file: &str) -> Instance {
    load_text(text, file, None, &Overrides::default()).unwrap()
}

pub(super) fn sol_check(inst: &Instance, text: &str) -> CheckReport {
    check(inst, &sol::read(text, "p.sol").unwrap())
}

pub(super) fn json_check(inst: &Instance, text: &str) -> CheckReport {
    check(inst, &plan_json::read(text, "p.json").unwrap())
}

pub(super) fn texts(r: &CheckReport) -> Vec<String> {
    r.violations.iter().map(|v| v.to_string()).collect()
}

#[test]
fn a_good_sol_is_valid_and_complete() {
    let inst = load(VRP, "sq.vrp");
    let r = sol_check(&inst, "Route #1: 1 2\nRoute #2: 3 4\nCost 68\n");
    assert!(r.is_complete(), "{:?}", texts(&r));
    assert_eq!(r.total_distance, 68.0); // 10 + 10 + 14, twice
    assert_eq!(r.crossings, Some(0));
    assert!(r.feasible);
}

#[test]
fn visited_twice_missing_and_unknown_sites() {
    let inst = load(VRP, "sq.vrp");
    let r = sol_check(&inst, "Route #1: 1 2\nRoute #2: 2 4 9\n");
    assert_eq!(r.violations.len(), 3, "{:?}", texts(&r));
    assert!(matches!(
        &r.violations[0],
        Violation::UnknownSite {
            site: Id::Num(9),
            ..
        }
    ));
    assert!(
        matches!(&r.violations[1], Violation::VisitedTwice { site: Id::Num(2), routes } if routes.len() == 2)
    );
    assert_eq!(r.violations[2], Violation::Missing { site: Id::Num(3) });
    assert_eq!(
        texts(&r)[1],
        "site 2 is visited 2 times (line 1 (Route #1), line 2 (Route #2))"
    );
    assert!(!r.feasible);
}

#[test]
fn the_depot_inside_a_route() {
    let inst = load(VRP, "sq.vrp");
    let r = sol_check(&inst, "Route #1: 1 0 2\nRoute #2: 3 4\n");
    assert_eq!(
        r.violations,
        vec![Violation::DepotInRoute {
            route: "line 1 (Route #1)".into()
        }]
    );
}

#[test]
fn cost_line_against_the_routes() {
    let inst = load(VRP, "sq.vrp");
    let r = sol_check(&inst, "Route #1: 1 2\nRoute #2: 3 4\nCost 67\n");
    assert_eq!(
        r.violations,
        vec![Violation::CostMismatch {
            claimed: 67.0,
            actual: 68.0
        }]
    );
    assert_eq!(
        texts(&r)[0],
        "Cost: the plan says 67 but its routes cost 68"
    );
    // Exact distances: a cost written with two decimals agrees to its last decimal.
    let exact = load_text(
        VRP,
        "sq.vrp",
        None,
        &Overrides {
            distance: Some(crate::model::Convention::Exact),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(sol_check(&exact, "Route #1: 1 2\nRoute #2: 3 4\nCost 68.28\n").is_valid());
    assert!(!sol_check(&exact, "Route #1: 1 2\nRoute #2: 3 4\nCost 68.30\n").is_valid());
}

#[test]
fn capacity_and_fleet_size() {
    let inst = load(VRP, "sq.vrp");
    let r = sol_check(&inst, "Route #1: 1 2 3 4\n");
    assert_eq!(
        texts(&r),
        vec!["line 1 (Route #1): robot 1 breaks its energy: spends 4, above its capacity 3"]
    );
    let fixed = load_text(
        VRP,
        "sq.vrp",
        None,
        &Overrides {
            robots: Some(1),
            capacity: Some(9.0),
            ..Default::default()
        },
    )
    .unwrap();
    let r = sol_check(&fixed, "Route #1: 1 2\nRoute #2: 3 4\n");
    assert_eq!(
        r.violations,
        vec![Violation::TooManyRoutes {
            routes: 2,
            robots: 1
        }]
    );
    // An unlimited fleet takes any number of routes.
    assert!(
        sol_check(
            &inst,
            "Route #1: 1\nRoute #2: 2\nRoute #3: 3\nRoute #4: 4\n"
        )
        .is_valid()
    );
}

#[test]
fn every_limit_is_named_with_its_robot() {
    let inst = load(MISSION, "m.json");
    // r1: three sites (max 2), energy 15 + 20 = 35 > 40 - 10; r2 unused.
    let r = json_check(
        &inst,
        r#"{"routes": [{"robot": "r1", "sites": ["a", "b", "c"]}]}"#,
    );
    let t = texts(&r);
    assert_eq!(t.len(), 2, "{t:?}");
    assert!(
        t[0].contains("robot r1 breaks its energy") && t[0].contains("capacity 40 less reserve 10"),
        "{t:?}"
    );
    assert_eq!(
        t[1],
        "routes[0]: robot r1 breaks its max_sites: visits 3 sites, more than 2"
    );
    // r2 may drive at most 12: a and b cost 5 + 6 + 5 = 16.
    let r = json_check(
        &inst,
        r#"{"routes": [{"robot": "r1", "sites": ["c"]}, {"robot": "r2", "sites": ["a", "b"]}]}"#,
    );
    assert!(
        matches!(&r.violations[..], [Violation::LimitBroken { robot: Id::Name(n), limit: Limit::Distance { .. }, .. }] if n == "r2")
    );
}

#[test]
fn robots_unknown_reused_or_taken_in_order() {
    let inst = load(MISSION, "m.json");
    let r = json_check(
        &inst,
        r#"{"routes": [{"robot": "r9", "sites": ["a"]}, {"robot": "r2", "sites": ["b"]}, {"robot": "r2", "sites": ["c"]}]}"#,
    );
    let t = texts(&r);
    assert!(
        t.contains(&"robot r2 drives 2 routes (routes[1], routes[2])".to_string()),
        "{t:?}"
    );
    assert!(
        t.contains(&"routes[0]: robot r9 is not in the fleet".to_string()),
        "{t:?}"
    );
    assert!(
        t.contains(&"3 routes but the fleet has only 2 robots".to_string()),
        "{t:?}"
    );
    // Unnamed routes take the robots no route names, in fleet order.
    let r = json_check(
        &inst,
        r#"{"routes": [{"sites": ["a", "b"]}, {"robot": "r1", "sites": ["c"]}]}"#,
    );
    assert_eq!(
        r.routes[0].robot.as_ref().map(|x| x.id.clone()),
        Some(Id::Name("r2".into()))
    );
    assert!(matches!(
        &r.violations[..],
        [Violation::LimitBroken {
            limit: Limit::Distance { .. },
            ..
        }]
    ));
}

#[test]
fn unassigned_sites_make_a_plan_incomplete_not_wrong() {
    let inst = load(MISSION, "m.json");
    let r = json_check(
        &inst,
        r#"{"routes": [{"robot": "r2", "sites": ["c"]}], "unassigned": [{"site": "a", "reason": "x"}, "b"]}"#,
    );
    assert!(
        r.is_valid() && !r.is_complete() && !r.feasible,
        "{:?}",
        texts(&r)
    );
    assert_eq!(r.unassigned.len(), 2);
    let r = json_check(
        &inst,
        r#"{"routes": [{"robot": "r2", "sites": ["c"]}, {"robot": "r1", "sites": ["a", "b"]}],
        "unassigned": [{"site": "a", "reason": "x"}, {"site": "zz", "reason": "y"}, {"site": "D", "reason": "y"}]}"#,
    );
    let t = texts(&r);
    assert_eq!(
        t,
        vec![
            "site a is listed unassigned but visited on routes[1]",
            "unassigned: zz is not a site of the instance",
            "unassigned: D is not a site of the instance",
        ]
    );
    let r = json_check(
        &inst,
        r#"{"routes": [{"robot": "r2", "sites": ["c"]}], "unassigned": ["a", "a", "b"]}"#,
    );
    assert_eq!(
        r.violations,
        vec![Violation::UnassignedTwice {
            site: Id::Name("a".into())
        }]
    );
}

#[test]
fn crossings_are_counted_and_null_without_coordinates() {
    let inst = load(VRP, "sq.vrp");
    // 1 -> 3 and 2 -> 4 are the square's diagonals from (10,0) to (-10,10)... they cross.
    let r = sol_check(&inst, "Route #1: 1 3\nRoute #2: 2 4\n");
    assert!(r.crossings.unwrap() > 0);
    let r = json_check(
        &inst,
        r#"{"crossings": 0, "routes": [{"sites": [2, 4]}, {"sites": [3, 5]}]}"#,
    );
    assert!(
        matches!(&r.violations[..], [Violation::Mismatch { what, .. }] if what == "crossings"),
        "{:?}",
        texts(&r)
    );
    // Without coordinates, crossings are null.
    let mut blind = inst.clone();
    blind.nodes.iter_mut().for_each(|n| n.pos = None);
    let r = json_check(
        &blind,
        r#"{"crossings": null, "routes": [{"sites": [2, 3]}, {"sites": [4, 5]}]}"#,
    );
    assert!(r.is_valid() && r.crossings.is_none(), "{:?}", texts(&r));
    let r = json_check(
        &blind,
        r#"{"crossings": 0, "routes": [{"sites": [2, 3]}, {"sites": [4, 5]}]}"#,
    );
    assert_eq!(
        texts(&r),
        vec!["crossings: the plan says 0, recomputed null"]
    );
}

#[test]
fn no_path_between_stops() {
    let nodes = (0..3)
        .map(|i| Node {
            id: Id::Num(i),
            pos: None,
            task_energy: 1.0,
        })
        .collect();
    let inf = f64::INFINITY;
    let inst = Instance {
        name: "x".into(),
        nodes,
        fleet: Fleet::unlimited(Robot::new(Id::Num(1), 10.0, 0.0)),
        dist: Distances::Matrix {
            n: 3,
            d: vec![0., 1., 1., 1., 0., inf, 1., 1., 0.],
        },
        excluded: Vec::new(),
        network: None,
    };
    let r = sol_check(&inst, "Route #1: 1 2\n");
    assert_eq!(
        texts(&r),
        vec!["line 1 (Route #1): no path from site 1 to site 2"]
    );
    assert!(sol_check(&inst, "Route #1: 2 1\n").is_valid());
}

proptest::proptest! {
    /// Random `.sol` routes over numbers 0..8 on the square (sites 1..=4, capacity 3): the
    /// checker never panics and judges valid exactly the plans that visit each site once, stay
    /// off the depot and unknown numbers, and load no robot with more than 3 sites.
    #[test]
    fn random_sol_plans_are_judged_by_coverage_and_capacity(
        routes in proptest::collection::vec(proptest::collection::vec(0u64..8, 0..5), 0..5)
    ) {
        let inst = load(VRP, "sq.vrp");
        let mut text = String::new();
        for (k, r) in routes.iter().enumerate() {
            let sites: Vec<String> = r.iter().map(|s| s.to_string()).collect();
            text.push_str(&format!("Route #{}: {}\n", k + 1, sites.join(" ")));
        }
        let plan = sol::read(&text, "p.sol");
        let Ok(plan) = plan else {
            proptest::prop_assert!(routes.is_empty());
            return Ok(());
        };
        let r = check(&inst, &plan);
        let mut seen = [0usize; 8];
        routes.iter().flatten().for_each(|&s| seen[s as usize] += 1);
        let expect = (1..=4).all(|s| seen[s] == 1)
            && seen[0] == 0
            && seen[5..].iter().all(|&c| c == 0)
            && routes.iter().all(|r| r.len() <= 3);
        proptest::prop_assert_eq!(r.is_valid(), expect, "{:?}", texts(&r));
    }
}
