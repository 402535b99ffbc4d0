//! Load test of the planning service, on loopback only: starts the service in this process on
//! 127.0.0.1 (or targets `--url http://127.0.0.1:PORT` of a running `roboroute serve`), runs N
//! client threads for T seconds (and at most `--max-requests` requests in all), each posting an
//! example mission to `/plan` again and again, and reports requests served, refusals (503; a
//! refused client waits the 1 s of Retry-After), errors, latency percentiles of the plans, the
//! resident memory over time and the service's own counters. It fails (exit 1) when a request got
//! no answer, an answer was an error other than 503, or the service's count of finished solves
//! disagrees with the answers.
//!
//! ```text
//! cargo run --release -p roboroute-server --example load -- --clients 8 --seconds 20
//! ```

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

struct Args {
    clients: usize,
    seconds: f64,
    max_requests: u64,
    method: String,
    time_limit: f64,
    example: String,
    url: Option<String>,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        clients: 8,
        seconds: 10.0,
        max_requests: 1_000_000,
        method: "sweep".into(),
        time_limit: 0.2,
        example: "inspection-plane.json".into(),
        url: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut val = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--clients" => a.clients = val()?.parse().map_err(|e| format!("--clients: {e}"))?,
            "--seconds" => a.seconds = val()?.parse().map_err(|e| format!("--seconds: {e}"))?,
            "--max-requests" => {
                a.max_requests = val()?.parse().map_err(|e| format!("--max-requests: {e}"))?
            }
            "--method" => a.method = val()?,
            "--time-limit" => {
                a.time_limit = val()?.parse().map_err(|e| format!("--time-limit: {e}"))?
            }
            "--example" => a.example = val()?,
            "--url" => a.url = Some(val()?),
            other => return Err(format!("unknown argument {other}")),
        }
    }
    if let Some(u) = &a.url {
        let host = u
            .trim_start_matches("http://")
            .split(['/', ':'])
            .next()
            .unwrap_or("");
        if !(host == "localhost" || host == "[::1]" || host.starts_with("127.")) {
            return Err(format!(
                "--url {u}: only loopback addresses may be load-tested"
            ));
        }
    }
    if !(a.seconds > 0.0 && a.seconds <= 600.0) || a.clients == 0 || a.clients > 256 {
        return Err("--seconds must be in (0, 600] and --clients in 1..=256".into());
    }
    Ok(a)
}

/// Resident memory of this process in KiB (Linux), 0 elsewhere.
fn rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

fn percentile(sorted: &[Duration], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let k = ((p / 100.0) * (sorted.len() - 1) as f64).round() as usize;
    sorted[k].as_secs_f64() * 1000.0
}

#[derive(Default)]
struct Tally {
    sent: AtomicU64,
    ok: AtomicU64,
    refused: AtomicU64,
    errors: AtomicU64,
    latencies: Mutex<Vec<Duration>>,
    first_error: Mutex<Option<String>>,
}

fn main() {
    let a = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("load: {e}");
            std::process::exit(2);
        }
    };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mission = std::fs::read_to_string(dir.join(&a.example)).expect("example mission");
    let base = match &a.url {
        Some(u) => u.trim_end_matches('/').to_string(),
        None => {
            let (tx, rx) = std::sync::mpsc::channel();
            std::thread::spawn(move || {
                let addr = "127.0.0.1:0".parse().unwrap();
                roboroute_server::serve_blocking(addr, Default::default(), |at| {
                    tx.send(at).unwrap();
                })
                .unwrap();
            });
            format!("http://{}", rx.recv().unwrap())
        }
    };
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(120)))
        .build()
        .into();
    let health = |agent: &ureq::Agent| -> serde_json::Value {
        let mut r = agent
            .get(format!("{base}/health"))
            .call()
            .expect("GET /health");
        serde_json::from_str(&r.body_mut().read_to_string().unwrap()).unwrap()
    };
    let before = health(&agent)["solvers"].clone();
    let url = format!(
        "{base}/plan?method={}&time_limit={}",
        a.method, a.time_limit
    );
    let tally = Arc::new(Tally::default());
    let deadline = Instant::now() + Duration::from_secs_f64(a.seconds);
    let rss: Arc<Mutex<Vec<(f64, u64)>>> = Arc::new(Mutex::new(vec![(0.0, rss_kib())]));
    let started = Instant::now();
    let sampler = {
        let rss = rss.clone();
        std::thread::spawn(move || {
            while Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(500));
                rss.lock()
                    .unwrap()
                    .push((started.elapsed().as_secs_f64(), rss_kib()));
            }
        })
    };
    let clients: Vec<_> = (0..a.clients)
        .map(|_| {
            let (agent, url, mission, tally) =
                (agent.clone(), url.clone(), mission.clone(), tally.clone());
            let max = a.max_requests;
            std::thread::spawn(move || {
                while Instant::now() < deadline && tally.sent.fetch_add(1, Ordering::SeqCst) < max {
                    let t = Instant::now();
                    let res = agent
                        .post(&url)
                        .header("content-type", "application/json")
                        .send(&mission);
                    let outcome = res.and_then(|mut r| {
                        let status = r.status().as_u16();
                        let body = r.body_mut().read_to_string()?;
                        Ok((status, body))
                    });
                    let took = t.elapsed();
                    match outcome {
                        Ok((200, body)) if body.contains("\"routes\"") => {
                            tally.ok.fetch_add(1, Ordering::SeqCst);
                            tally.latencies.lock().unwrap().push(took);
                        }
                        Ok((503, _)) => {
                            // As a well-behaved client does: wait for the Retry-After second.
                            tally.refused.fetch_add(1, Ordering::SeqCst);
                            std::thread::sleep(Duration::from_secs(1));
                        }
                        other => {
                            tally.errors.fetch_add(1, Ordering::SeqCst);
                            let mut e = tally.first_error.lock().unwrap();
                            if e.is_none() {
                                *e = Some(format!("{other:?}").chars().take(300).collect());
                            }
                        }
                    }
                }
            })
        })
        .collect();
    clients.into_iter().for_each(|c| c.join().unwrap());
    let wall = started.elapsed().as_secs_f64();
    sampler.join().unwrap();
    let after = health(&agent)["solvers"].clone();
    // Each increment below the cap is one request sent; increments past it sent nothing.
    let sent = tally.sent.load(Ordering::SeqCst).min(a.max_requests);
    let (ok, refused, errors) = (
        tally.ok.load(Ordering::SeqCst),
        tally.refused.load(Ordering::SeqCst),
        tally.errors.load(Ordering::SeqCst),
    );
    let answered = ok + refused + errors;
    let mut lat = tally.latencies.lock().unwrap().clone();
    lat.sort();
    let finished =
        after["finished"].as_u64().unwrap_or(0) - before["finished"].as_u64().unwrap_or(0);
    let rss = rss.lock().unwrap().clone();
    let half = &rss[rss.len() / 2..];
    let (lo, hi) = half
        .iter()
        .fold((u64::MAX, 0), |(lo, hi), &(_, r)| (lo.min(r), hi.max(r)));
    println!(
        "load: {} clients for {:.1} s against {url}",
        a.clients, wall
    );
    println!(
        "requests: {answered} answered of {sent} sent; {ok} planned (200), {refused} refused (503), {errors} errors"
    );
    println!("throughput: {:.1} plans/s", ok as f64 / wall);
    println!(
        "latency ms: p50 {:.1}, p95 {:.1}, p99 {:.1}, max {:.1}",
        percentile(&lat, 50.0),
        percentile(&lat, 95.0),
        percentile(&lat, 99.0),
        percentile(&lat, 100.0)
    );
    if a.url.is_none() {
        println!(
            "memory (RSS, this process): start {} KiB, second half {lo}..{hi} KiB, end {} KiB",
            rss[0].1,
            rss.last().map_or(0, |r| r.1)
        );
    }
    println!("service counters: finished {finished}, after: {after}");
    if let Some(e) = tally.first_error.lock().unwrap().as_ref() {
        println!("first error: {e}");
    }
    let lost = sent.saturating_sub(answered);
    let agree = a.url.is_some() || finished >= ok;
    println!("lost: {lost}");
    if lost > 0 || errors > 0 || !agree {
        println!("load: FAILED");
        std::process::exit(1);
    }
    println!("load: 1 passed, 0 failed");
}
