//! The service under load and misbehaving clients: the solve queue's bounds (503 when full),
//! cancellation when a client disconnects, read timeouts, and many concurrent requests.

use crate::common::{call_json, example};
use roboroute::solve::{self, Method, Options};
use roboroute_server::{Limits, Service, Solver, router, router_for};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// A solver that holds its slot until released, recording the options it was given.
fn holding_solver(release: Arc<AtomicBool>, seen: Arc<Mutex<Vec<Options>>>) -> Solver {
    Arc::new(move |inst, opts, _| {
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
