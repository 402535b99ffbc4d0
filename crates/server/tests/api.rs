//! The endpoints end to end through the router: answers, error statuses and messages, limits.

mod common;

use common::{call, call_json, example};
use roboroute::formats::{self, plan_json};
use roboroute::plan::Report;
use roboroute::solve::{self, Method, Options};
use roboroute_server::{Limits, Service, Solver, router, router_for};
use serde_json::{Value, json};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

fn app() -> axum::Router {
    router(Limits::default())
}

#[tokio::test]
async fn health_answers_ok_with_limits() {
    let (status, v) = call_json(&app(), "GET", "/health", "").await;
    assert_eq!(status, 200);
    assert_eq!(v["status"], "ok");
    assert_eq!(v["solvers"]["running"], 0);
    assert_eq!(v["limits"]["max_sites"], 2000);
}

#[tokio::test]
async fn plans_a_bare_example_mission_as_the_library_does() {
    let text = example("inspection-plane.json");
    let (status, _, body) = call(&app(), "POST", "/plan?method=sweep", text.clone()).await;
    assert_eq!(status, 200, "{body}");
    let inst = formats::load_text(&text, "mission", None, &Default::default()).unwrap();
    let plan = solve::solve(&inst, &Options::method(Method::Sweep)).unwrap();
    let want = plan_json::write(&inst, &Report::new(&inst, &plan), "sweep");
    assert_eq!(body, want);
    let v: Value = serde_json::from_str(&body).unwrap();
    assert!(!v["routes"].as_array().unwrap().is_empty());
}

#[tokio::test]
async fn wrapped_options_and_query_parameters() {
    let mission: Value = serde_json::from_str(&example("inspection-plane.json")).unwrap();
    let body = json!({"mission": mission, "options": {"method": "savings"}}).to_string();
    let (status, v) = call_json(&app(), "POST", "/plan", body.clone()).await;
    assert_eq!(
        (status.as_u16(), v["method"].as_str()),
        (200, Some("savings"))
    );
    let (status, v) = call_json(&app(), "POST", "/plan?method=paper", body).await;
    assert_eq!(
        (status.as_u16(), v["method"].as_str()),
        (200, Some("paper"))
    );
    let (_, v) = call_json(&app(), "POST", "/plan", example("network-aisles.json")).await;
    assert_eq!(v["method"], "best");
    assert!(v["routes"][0]["path"].is_array(), "{v}");
    assert_eq!(v["unassigned"][0]["site"], "island");
}

#[tokio::test]
async fn bad_input_is_400_and_names_the_field() {
    let cases = [
        ("/plan", "{\"sites\": 3", "body: invalid JSON"),
        ("/plan", "", "body: empty"),
        (
            "/plan",
            "{\"depot\": {\"id\": 0, \"x\": 0, \"y\": 0}, \"sites\": [], \"robots\": [], \"colour\": 1}",
            "colour",
        ),
        (
            "/plan",
            "{\"depot\": {\"id\": 0, \"x\": 0, \"y\": 0},\n \"sites\": [{\"id\": 1, \"x\": \"a\", \"y\": 0}], \"robots\": [{\"capacity\": 1}]}",
            "mission:2:",
        ),
        ("/plan?method=fastest", "{}", "query.method"),
        ("/plan?time_limit=-2", "{}", "time_limit"),
        (
            "/plan",
            "{\"mission\": {}, \"options\": {\"seeds\": 1}}",
            "options",
        ),
        ("/vroom", "[1, 2]", "body"),
        (
            "/vroom",
            "{\"vehicles\": [{\"id\": 1}], \"jobs\": []}",
            "vehicles[0].start",
        ),
    ];
    for (uri, body, want) in cases {
        let (status, v) = call_json(&app(), "POST", uri, body).await;
        assert_eq!(status, 400, "{uri} {body}: {v}");
        let msg = v["error"].as_str().unwrap();
        assert!(msg.contains(want), "{uri} {body}: {msg}");
    }
    let (status, v) = call_json(&app(), "POST", "/plan", vec![0xff_u8, 0xfe]).await;
    assert_eq!(status, 400);
    assert!(v["error"].as_str().unwrap().contains("UTF-8"));
}

#[tokio::test]
async fn too_large_is_413_and_too_many_sites_422() {
    let small = router(Limits {
        max_body: 100,
        max_sites: 3,
        ..Limits::default()
    });
    let (status, v) = call_json(&small, "POST", "/plan", "x".repeat(101)).await;
    assert_eq!(status, 413, "{v}");
    assert!(v["error"].as_str().unwrap().contains("100 bytes"));
    let sites: Vec<Value> = (1..=4).map(|i| json!({"id": i, "x": i, "y": 0})).collect();
    let big =
        json!({"depot": {"id": 0, "x": 0, "y": 0}, "sites": sites, "robots": [{"capacity": 9}]});
    let roomy = router(Limits {
        max_sites: 3,
        ..Limits::default()
    });
    let (status, v) = call_json(&roomy, "POST", "/plan", big.to_string()).await;
    assert_eq!(status, 422, "{v}");
    assert!(v["error"].as_str().unwrap().starts_with("sites:"));
}

/// A `.vrp` with an explicit matrix has no coordinates: the paper's sweep cannot run (422),
/// savings can.
#[tokio::test]
async fn an_impossible_request_is_422() {
    let vrp = "NAME: m\nTYPE: CVRP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\nCAPACITY: 10\nEDGE_WEIGHT_SECTION\n0 2 3\n2 0 4\n3 4 0\nDEMAND_SECTION\n1 0\n2 3\n3 4\nDEPOT_SECTION\n1\n-1\nEOF\n";
    let (status, v) = call_json(&app(), "POST", "/plan?method=paper", vrp).await;
    assert_eq!(status, 422, "{v}");
    assert!(v["error"].as_str().unwrap().contains("coordinates"));
    let (status, v) = call_json(&app(), "POST", "/plan?method=savings", vrp).await;
    assert_eq!(status, 200, "{v}");
    assert_eq!(v["total_distance"], 9.0);
}

/// A solver that holds its slot until released, recording the options it was given.
fn holding_solver(release: Arc<AtomicBool>, seen: Arc<Mutex<Vec<Options>>>) -> Solver {
    Arc::new(move |inst, opts| {
        seen.lock().unwrap().push(opts.clone());
        let stop = opts.stop.clone().unwrap();
        while !release.load(Ordering::SeqCst) && !stop.load(Ordering::SeqCst) {
            std::thread::sleep(Duration::from_millis(2));
        }
        solve::solve(inst, &Options::method(Method::Savings))
    })
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn busy_is_503_and_nothing_is_dropped() {
    let release = Arc::new(AtomicBool::new(false));
    let seen = Arc::new(Mutex::new(Vec::new()));
    let limits = Limits {
        max_solves: 1,
        max_waiting: 1,
        queue_wait: Duration::from_secs(5),
        max_time: Duration::from_secs(3),
        ..Limits::default()
    };
    let service = Arc::new(Service::with_solver(
        limits,
        holding_solver(release.clone(), seen.clone()),
    ));
    let app = router_for(service.clone());
    let mission = example("inspection-plane.json");
    let first = tokio::spawn({
        let (app, m) = (app.clone(), mission.clone());
        async move { call_json(&app, "POST", "/plan?time_limit=1000", m).await }
    });
    while service.gate.stats().running == 0 {
        tokio::time::sleep(Duration::from_millis(2)).await;
    }
    let second = tokio::spawn({
        let (app, m) = (app.clone(), mission.clone());
        async move { call_json(&app, "POST", "/plan", m).await }
    });
    while service.gate.stats().waiting == 0 {
        tokio::time::sleep(Duration::from_millis(2)).await;
    }
    let (status, v) = call_json(&app, "POST", "/plan", mission.clone()).await;
    assert_eq!(status, 503, "{v}");
    assert!(v["error"].as_str().unwrap().starts_with("busy"));
    release.store(true, Ordering::SeqCst);
    assert_eq!(first.await.unwrap().0, 200);
    assert_eq!(second.await.unwrap().0, 200);
    let s = service.gate.stats();
    assert_eq!((s.finished, s.refused, s.running, s.waiting), (2, 1, 0, 0));
    // The time limit asked for (1000 s) was capped at the service's 3 s.
    let limits: Vec<_> = seen.lock().unwrap().iter().map(|o| o.time_limit).collect();
    assert_eq!(
        limits,
        vec![Some(Duration::from_secs(3)), Some(Duration::from_secs(2))]
    );
}

/// A client that closes its connection stops its solve.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_disconnects_cancels_its_solve() {
    use tokio::io::AsyncWriteExt;
    let release = Arc::new(AtomicBool::new(false));
    let seen = Arc::new(Mutex::new(Vec::new()));
    let service = Arc::new(Service::with_solver(
        Limits::default(),
        holding_solver(release, seen),
    ));
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let app = router_for(service.clone());
    let (tx, rx) = tokio::sync::oneshot::channel::<()>();
    let server = tokio::spawn(roboroute_server::serve(
        listener,
        app,
        Duration::from_secs(30),
        async {
            rx.await.ok();
        },
    ));
    let body = example("inspection-plane.json");
    let mut sock = tokio::net::TcpStream::connect(addr).await.unwrap();
    let head = format!(
        "POST /plan HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\ncontent-length: {}\r\n\r\n",
        body.len()
    );
    sock.write_all(head.as_bytes()).await.unwrap();
    sock.write_all(body.as_bytes()).await.unwrap();
    while service.gate.stats().running == 0 {
        tokio::time::sleep(Duration::from_millis(2)).await;
    }
    drop(sock);
    let mut stopped = false;
    for _ in 0..500 {
        let s = service.gate.stats();
        if s.running == 0 && s.finished == 1 {
            stopped = true;
            break;
        }
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    assert!(
        stopped,
        "the solve did not stop: {:?}",
        service.gate.stats()
    );
    assert_eq!(service.gate.stats().cancelled, 1);
    tx.send(()).unwrap();
    server.await.unwrap().unwrap();
}

/// What a client reads on a raw connection to `addr` after sending `sent`, until the service
/// closes it (`None` when it is still open after 5 s).
async fn answer_to(addr: std::net::SocketAddr, sent: &str) -> Option<String> {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let mut sock = tokio::net::TcpStream::connect(addr).await.unwrap();
    sock.write_all(sent.as_bytes()).await.unwrap();
    let mut got = Vec::new();
    let read = tokio::time::timeout(Duration::from_secs(5), sock.read_to_end(&mut got)).await;
    // A reset after the answer also ends the connection.
    read.ok()
        .map(|_| String::from_utf8_lossy(&got).into_owned())
}

/// Clients that send nothing, stop in their headers, or stop in their body do not hold a
/// connection beyond the read timeout; a late body is answered 408.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn slow_clients_are_cut_off_at_the_read_timeout() {
    let limits = Limits {
        read_timeout: Duration::from_millis(300),
        ..Limits::default()
    };
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (tx, rx) = tokio::sync::oneshot::channel::<()>();
    let server = tokio::spawn(roboroute_server::serve(
        listener,
        router(limits),
        Duration::from_millis(300),
        async {
            rx.await.ok();
        },
    ));
    let start = std::time::Instant::now();
    assert_eq!(
        answer_to(addr, "").await.as_deref(),
        Some(""),
        "nothing sent"
    );
    let partial = "POST /plan HTTP/1.1\r\nhost: x\r\ncontent-le";
    assert_eq!(
        answer_to(addr, partial).await.as_deref(),
        Some(""),
        "headers cut"
    );
    let late = "POST /plan HTTP/1.1\r\nhost: x\r\ncontent-length: 1000\r\n\r\n{\"sites\":";
    let got = answer_to(addr, late)
        .await
        .expect("an answer, then the end");
    assert!(got.starts_with("HTTP/1.1 408"), "{got}");
    assert!(got.contains("read timeout of 0.3 s"), "{got}");
    assert!(
        start.elapsed() < Duration::from_secs(4),
        "{:?}",
        start.elapsed()
    );
    // A request sent in time is answered as usual; the connection, kept alive, is closed once
    // it has been idle for the read timeout.
    let ok = answer_to(addr, "GET /health HTTP/1.1\r\nhost: x\r\n\r\n").await;
    assert!(
        ok.expect("answer, then the end")
            .starts_with("HTTP/1.1 200")
    );
    tx.send(()).unwrap();
    server.await.unwrap().unwrap();
}

/// `GET /maps/NAME` gives the service's map of that file name, its obstacles as runs that cover
/// exactly the map's obstacle cells; any other name is 404.
#[tokio::test]
async fn maps_give_their_obstacles_as_runs_and_nothing_else_is_served() {
    use roboroute::graph::Cell;
    let name = "warehouse-20-40-10-2-1.map";
    let (status, v) = call_json(&app(), "GET", &format!("/maps/{name}"), "").await;
    assert_eq!(status, 200, "{v}");
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../maps")
        .join(name);
    let grid = roboroute::formats::grid_map::load(&file).unwrap();
    assert_eq!(
        (
            v["name"].as_str(),
            v["width"].as_u64(),
            v["height"].as_u64()
        ),
        (
            Some(name),
            Some(grid.width() as u64),
            Some(grid.height() as u64)
        )
    );
    let mut covered = vec![false; grid.width() * grid.height()];
    for r in v["obstacles"].as_array().unwrap() {
        let [x, y, len] = [0, 1, 2].map(|i| r[i].as_u64().unwrap() as usize);
        assert!(
            len > 0 && x + len <= grid.width() && y < grid.height(),
            "{r}"
        );
        for c in x..x + len {
            assert!(
                !covered[y * grid.width() + c],
                "cell ({c}, {y}) in two runs"
            );
            covered[y * grid.width() + c] = true;
        }
    }
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            let obstacle = grid.get(x as i64, y as i64) == Some(Cell::Obstacle);
            assert_eq!(covered[y * grid.width() + x], obstacle, "cell ({x}, {y})");
        }
    }
    for bad in ["nope.map", "..%2FCargo.toml", "%2Fetc%2Fpasswd", ".hidden"] {
        let (status, v) = call_json(&app(), "GET", &format!("/maps/{bad}"), "").await;
        assert_eq!(status, 404, "{bad}: {v}");
        assert!(
            v["error"].as_str().unwrap().starts_with("maps: no map"),
            "{v}"
        );
    }
}

#[tokio::test]
async fn viewer_page_assets_and_examples() {
    let (status, kind, body) = call(&app(), "GET", "/", "").await;
    assert_eq!(status, 200);
    assert!(kind.starts_with("text/html") && body.contains("<html"));
    for (path, kind_want) in [
        ("/viewer.js", "text/javascript"),
        ("/viewer.css", "text/css"),
    ] {
        let (status, kind, _) = call(&app(), "GET", path, "").await;
        assert_eq!(
            (status.as_u16(), kind.starts_with(kind_want)),
            (200, true),
            "{path}"
        );
    }
    let (_, v) = call_json(&app(), "GET", "/examples", "").await;
    assert_eq!(v[0], "inspection-plane.json");
    assert_eq!(v.as_array().unwrap().len(), 7);
    let (status, _, text) = call(&app(), "GET", "/examples/network-aisles.json", "").await;
    assert_eq!(
        (status.as_u16(), text),
        (200, example("network-aisles.json"))
    );
    let (status, v) = call_json(&app(), "GET", "/examples/nope.json", "").await;
    assert_eq!(status, 404);
    assert!(v["error"].as_str().unwrap().contains("nope.json"));
    let (status, v) = call_json(&app(), "GET", "/nowhere", "").await;
    assert_eq!(status, 404);
    assert!(v["error"].as_str().unwrap().contains("/nowhere"));
}

#[tokio::test]
async fn checks_a_plan_and_finds_a_tampered_one() {
    let mission: Value = serde_json::from_str(&example("inspection-plane.json")).unwrap();
    let (_, plan) = call_json(&app(), "POST", "/plan?method=sweep", mission.to_string()).await;
    let body = json!({"mission": mission, "plan": plan}).to_string();
    let (status, v) = call_json(&app(), "POST", "/check", body).await;
    assert_eq!(status, 200, "{v}");
    assert_eq!(
        (v["valid"].as_bool(), v["complete"].as_bool()),
        (Some(true), Some(true)),
        "{v}"
    );
    assert_eq!(
        v["routes"].as_array().unwrap().len(),
        plan["routes"].as_array().unwrap().len()
    );
    let mut bad = plan.clone();
    bad["total_distance"] = json!(1.0);
    let moved = bad["routes"][0]["sites"]
        .as_array_mut()
        .unwrap()
        .pop()
        .unwrap();
    bad["routes"][1]["sites"]
        .as_array_mut()
        .unwrap()
        .push(moved.clone());
    bad["routes"][1]["sites"]
        .as_array_mut()
        .unwrap()
        .push(moved);
    let (status, v) = call_json(
        &app(),
        "POST",
        "/check",
        json!({"mission": mission, "plan": bad}).to_string(),
    )
    .await;
    assert_eq!(status, 200, "{v}");
    assert_eq!(v["valid"], false);
    let violations: Vec<&str> = v["violations"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|x| x.as_str())
        .collect();
    assert!(
        violations
            .iter()
            .any(|m| m.contains("total_distance") || m.contains("total distance")),
        "{violations:?}"
    );
    assert!(violations.len() >= 2, "{violations:?}");
}

#[tokio::test]
async fn check_errors_name_the_field() {
    let mission: Value = serde_json::from_str(&example("inspection-plane.json")).unwrap();
    let body =
        format!("{{\"mission\": {mission},\n\"plan\": {{\"routes\": [{{\"sites\": [true]}}]}}}}");
    let (status, v) = call_json(&app(), "POST", "/check", body).await;
    assert_eq!(status, 400, "{v}");
    let msg = v["error"].as_str().unwrap();
    assert!(
        msg.starts_with("plan:2:") && msg.contains("routes[0].sites[0]"),
        "{msg}"
    );
    let (status, v) = call_json(&app(), "POST", "/check", json!({"plan": {}}).to_string()).await;
    assert_eq!(status, 400);
    assert!(v["error"].as_str().unwrap().contains("mission"), "{v}");
}

/// A mission on a map names a file: only maps of the service's map folder (by default the
/// embedded ones) are read, whatever the path says.
#[tokio::test]
async fn map_files_come_only_from_the_map_folder() {
    let mission = |file: &str| {
        json!({"map": {"file": file}, "depot": {"id": "D", "cell": [1, 1]},
               "sites": [{"id": "a", "cell": [3, 1], "task_energy": 1}],
               "robots": [{"capacity": 100}]})
        .to_string()
    };
    for good in [
        "warehouse-20-40-10-2-1.map",
        "../maps/warehouse-20-40-10-2-1.map",
    ] {
        let (status, v) = call_json(&app(), "POST", "/plan?method=savings", mission(good)).await;
        assert_eq!(status, 200, "{good}: {v}");
        assert_eq!(v["routes"][0]["sites"], json!(["a"]));
    }
    let (status, v) = call_json(
        &app(),
        "POST",
        "/plan?method=savings",
        example("warehouse-1-50.json"),
    )
    .await;
    assert_eq!(status, 200, "{v}");
    let empty = std::env::temp_dir().join(format!("roboroute-no-maps-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    let own = router(Limits {
        map_dir: Some(empty),
        ..Limits::default()
    });
    for (app, bad) in [
        (&app(), "/etc/passwd"),
        (&app(), "../Cargo.toml"),
        (&app(), "nope.map"),
        (&app(), ""),
        (&own, "warehouse-20-40-10-2-1.map"),
    ] {
        let (status, v) = call_json(app, "POST", "/plan?method=savings", mission(bad)).await;
        assert_eq!(status, 400, "{bad}: {v}");
        assert!(
            v["error"].as_str().unwrap().starts_with("map.file"),
            "{bad}: {v}"
        );
    }
}

/// Many concurrent requests within the queue bound: every one is planned, none lost.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn concurrent_requests_are_all_answered() {
    let service = Arc::new(Service::new(Limits {
        max_solves: 2,
        max_waiting: 100,
        ..Limits::default()
    }));
    let app = router_for(service.clone());
    let mission = example("inspection-plane.json");
    let tasks: Vec<_> = (0..64)
        .map(|_| {
            let (app, m) = (app.clone(), mission.clone());
            tokio::spawn(async move { call_json(&app, "POST", "/plan?method=sweep", m).await.0 })
        })
        .collect();
    for t in tasks {
        assert_eq!(t.await.unwrap(), 200);
    }
    let s = service.gate.stats();
    assert_eq!((s.finished, s.refused, s.running, s.waiting), (64, 0, 0, 0));
}
