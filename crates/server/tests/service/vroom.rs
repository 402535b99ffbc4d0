//! `POST /vroom`: VROOM problems in, VROOM solutions out.

use crate::common::call_json;
use roboroute_server::{Limits, router};
use serde_json::{Value, json};

fn app() -> axum::Router {
    router(Limits::default())
}

/// Every job appears once, in a job step or in `unassigned`; routes start and end at the depot.
fn assert_covers(sol: &Value, jobs: &[u64]) {
    let mut seen: Vec<u64> = Vec::new();
    for r in sol["routes"].as_array().unwrap() {
        let steps = r["steps"].as_array().unwrap();
        assert_eq!(steps.first().unwrap()["type"], "start");
        assert_eq!(steps.last().unwrap()["type"], "end");
        for s in &steps[1..steps.len() - 1] {
            assert_eq!(s["type"], "job");
            assert_eq!(s["id"], s["job"]);
            seen.push(s["id"].as_u64().unwrap());
        }
    }
    seen.extend(
        sol["unassigned"]
            .as_array()
            .unwrap()
            .iter()
            .map(|u| u["id"].as_u64().unwrap()),
    );
    seen.sort();
    assert_eq!(seen, jobs);
}

#[tokio::test]
async fn a_matrix_problem_is_solved_in_vroom_shape() {
    // Depot at index 0; four jobs; two vehicles of capacity 5; jobs of 2 or 3 units.
    let m = [
        [0, 10, 10, 14, 20],
        [10, 0, 14, 10, 22],
        [10, 14, 0, 10, 22],
        [14, 10, 10, 0, 10],
        [20, 22, 22, 10, 0],
    ];
    let problem = json!({
        "vehicles": [
            {"id": 11, "start_index": 0, "end_index": 0, "capacity": [5], "description": "van"},
            {"id": 12, "start_index": 0, "end_index": 0, "capacity": [5]}
        ],
        "jobs": [
            {"id": 1, "location_index": 1, "delivery": [2], "service": 60},
            {"id": 2, "location_index": 2, "delivery": [3]},
            {"id": 3, "location_index": 3, "delivery": [2], "description": "dock 3"},
            {"id": 4, "location_index": 4, "delivery": [3]}
        ],
        "matrices": {"car": {"durations": m}}
    });
    let (status, sol) =
        call_json(&app(), "POST", "/vroom?method=savings", problem.to_string()).await;
    assert_eq!(status, 200, "{sol}");
    assert_eq!(sol["code"], 0);
    assert_covers(&sol, &[1, 2, 3, 4]);
    let routes = sol["routes"].as_array().unwrap();
    assert_eq!(sol["summary"]["routes"], routes.len());
    let mut total = 0;
    for r in routes {
        // The cost is the sum of the matrix along the steps; loads fall by each delivery.
        let steps = r["steps"].as_array().unwrap();
        let idx: Vec<usize> = steps
            .iter()
            .map(|s| s["location_index"].as_u64().unwrap() as usize)
            .collect();
        let cost: i64 = idx.windows(2).map(|w| m[w[0]][w[1]]).sum();
        assert_eq!(r["cost"], cost, "{r}");
        assert_eq!(r["duration"], cost);
        assert_eq!(steps.last().unwrap()["duration"], cost);
        assert!(r["delivery"][0].as_i64().unwrap() <= 5);
        assert_eq!(steps[0]["load"], r["delivery"]);
        assert_eq!(steps.last().unwrap()["load"], json!([0]));
        total += cost;
    }
    assert_eq!(sol["summary"]["cost"], total);
    assert_eq!(sol["summary"]["delivery"], json!([10]));
    assert_eq!(sol["summary"]["service"], 60);
    assert_eq!(sol["summary"]["unassigned"], 0);
}

#[tokio::test]
async fn locations_without_a_matrix_use_great_circles() {
    let problem = json!({
        "vehicles": [{"id": 1, "start": [2.35, 48.85], "end": [2.35, 48.85], "capacity": [4], "max_tasks": 2}],
        "jobs": [
            {"id": 10, "location": [2.36, 48.86], "amount": [1]},
            {"id": 20, "location": [2.30, 48.80], "amount": [1]},
            {"id": 30, "location": [2.40, 48.90], "amount": [9]}
        ],
        "options": {"g": false}
    });
    let (status, sol) = call_json(&app(), "POST", "/vroom?method=sweep", problem.to_string()).await;
    assert_eq!(status, 200, "{sol}");
    assert_covers(&sol, &[10, 20, 30]);
    assert_eq!(sol["unassigned"][0]["id"], 30);
    assert_eq!(sol["unassigned"][0]["type"], "job");
    assert_eq!(sol["unassigned"][0]["location"], json!([2.4, 48.9]));
    let r = &sol["routes"][0];
    assert!(r["distance"].as_i64().unwrap() > 1000, "{r}");
    assert_eq!(r["cost"], r["distance"]);
    assert_eq!(r["steps"][0]["location"], json!([2.35, 48.85]));
}

#[tokio::test]
async fn unsupported_features_are_refused_in_vroom_shape() {
    let veh = json!({"id": 1, "start": [2.0, 48.0], "end": [2.0, 48.0]});
    let cases = [
        (
            json!({"vehicles": [veh], "jobs": [{"id": 1, "location": [2.1, 48.1], "time_windows": [[0, 100]]}]}),
            "jobs[0].time_windows",
        ),
        (
            json!({"vehicles": [veh], "jobs": [], "shipments": [{"pickup": {}, "delivery": {}}]}),
            "shipments",
        ),
        (
            json!({"vehicles": [veh, {"id": 2, "start": [3.0, 48.0], "end": [3.0, 48.0]}], "jobs": []}),
            "vehicles[1].start",
        ),
        (
            json!({"vehicles": [veh], "jobs": [{"id": 1, "location": [2.1, 48.1], "colour": 3}]}),
            "colour",
        ),
        (json!({"vehicles": [], "jobs": []}), "vehicles"),
        (
            json!({"vehicles": [{"id": 1, "start_index": 0, "end_index": 0}], "jobs": [{"id": 1, "location_index": 5}], "matrix": [[0, 1], [1, 0]]}),
            "jobs[0].location_index",
        ),
        (
            json!({"vehicles": [{"id": 1, "start_index": 0, "end_index": 0}], "jobs": [], "matrix": [[0, 1], [1]]}),
            "matrices",
        ),
    ];
    for (p, field) in cases {
        let (status, sol) = call_json(&app(), "POST", "/vroom", p.to_string()).await;
        assert_eq!(status, 400, "{p}: {sol}");
        assert_eq!(sol["code"], 2);
        let msg = sol["error"].as_str().unwrap();
        assert!(msg.contains(field), "{field}: {msg}");
    }
}

/// A body over the limit is refused in VROOM's shape too (the body is read by the endpoint).
#[tokio::test]
async fn a_body_over_the_limit_is_refused_in_vroom_shape() {
    let small = router(Limits {
        max_body: 100,
        ..Limits::default()
    });
    let big = json!({"vehicles": [], "jobs": [], "pad": "x".repeat(200)}).to_string();
    let (status, sol) = call_json(&small, "POST", "/vroom", big).await;
    assert_eq!(status, 413, "{sol}");
    assert_eq!(sol["code"], 2, "{sol}");
    assert!(
        sol["error"].as_str().unwrap().contains("100 bytes"),
        "{sol}"
    );
}
