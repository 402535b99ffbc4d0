//! `--threads`: independent searches at once, the best plan returned, the same plan on every
//! run under an iteration limit.

use super::{fixture, json, rr, tmp};
use roboroute::search::thread_seed;

/// A `.vrp` of 120 sites at pseudo-random places, large enough that seeds end apart after a few
/// iterations.
pub(super) fn scattered() -> String {
    let mut x = 12345u64;
    let mut next = || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 33) % 1000
    };
    let n = 121;
    let coords: String = (1..=n)
        .map(|i| format!("{i} {} {}\n", next(), next()))
        .collect();
    let demands: String = (1..=n)
        .map(|i| format!("{i} {}\n", if i == 1 { 0 } else { 1 + next() % 20 }))
        .collect();
    let text = format!(
        "NAME : scattered\nTYPE : CVRP\nDIMENSION : {n}\nEDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 100\n\
         NODE_COORD_SECTION\n{coords}DEMAND_SECTION\n{demands}DEPOT_SECTION\n1\n-1\nEOF\n"
    );
    // Tests run at once and each writes the file: written aside and renamed (atomic), so that
    // none reads it half written.
    static WRITES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = WRITES.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let (f, aside) = (tmp("scattered.vrp"), tmp(&format!("scattered.vrp.{n}")));
    std::fs::write(&aside, text).unwrap();
    std::fs::rename(&aside, &f).unwrap();
    f.display().to_string()
}

fn distance(file: &str, seed: u64, threads: &str) -> (f64, serde_json::Value) {
    let seed = seed.to_string();
    let out = rr(&[
        "solve",
        file,
        "--iterations",
        "30",
        "--crossings",
        "allow",
        "--seed",
        &seed,
        "--threads",
        threads,
        "--json",
        "-",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let p = json(&out);
    (p["total_distance"].as_f64().unwrap(), p["routes"].clone())
}

#[test]
fn threads_return_the_best_of_their_seeds_and_repeat_under_an_iteration_limit() {
    let file = scattered();
    let mut apart = 0;
    for seed in [1, 2, 3] {
        let (all, routes) = distance(&file, seed, "3");
        assert_eq!((all, routes), distance(&file, seed, "3"), "seed {seed}");
        let alone: Vec<f64> = (0..3)
            .map(|i| distance(&file, thread_seed(seed, i), "1").0)
            .collect();
        assert_eq!(all, alone.iter().copied().fold(f64::INFINITY, f64::min));
        apart += usize::from(alone.iter().any(|&c| c != alone[0]));
    }
    assert!(
        apart > 0,
        "the seeds never ended apart: the test tells nothing"
    );
}

#[test]
fn too_many_threads_are_refused() {
    let out = rr(&["solve", &fixture("E-n22-k4.vrp"), "--threads", "100000"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("at most 256"));
}
