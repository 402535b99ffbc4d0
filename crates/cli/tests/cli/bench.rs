//! `bench`: rows for what it can plan, a line for what it skips, the same rows with `--jobs`.

use super::{fixture, rr, tmp};
use std::process::Output;

#[test]
fn bench_skips_what_the_method_cannot_plan_and_goes_on() {
    let dir = tmp("bench-skip");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(fixture("E-n22-k4.vrp"), dir.join("E-n22-k4.vrp")).unwrap();
    // Explicit distances, no coordinates: a sweep cannot plan it.
    std::fs::write(
        dir.join("M-n3.vrp"),
        "NAME : M-n3\nTYPE : CVRP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EXPLICIT\n\
         EDGE_WEIGHT_FORMAT : LOWER_ROW\nCAPACITY : 10\nEDGE_WEIGHT_SECTION\n4\n5 3\n\
         DEMAND_SECTION\n1 0\n2 4\n3 4\nDEPOT_SECTION\n1\n-1\nEOF\n",
    )
    .unwrap();
    let out = rr(&["bench", dir.to_str().unwrap(), "--method", "sweep"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("M-n3.vrp: skipped: method sweep"), "{text}");
    assert!(
        text.contains("over 1 instances; 1 plans valid; 1 skipped"),
        "{text}"
    );
    // Two at once: the same rows, in the same order (seconds aside).
    let rows = |out: &Output| -> Vec<Vec<String>> {
        let text = String::from_utf8_lossy(&out.stdout).to_string();
        let row = |l: &str| {
            let mut w: Vec<String> = l.split_whitespace().map(String::from).collect();
            // A row ends in its seconds and its check; the seconds vary.
            let n = w.len();
            if n >= 2 && (w[n - 1] == "valid" || w[n - 1] == "FAILED") {
                w.remove(n - 2);
            }
            w
        };
        text.lines().map(row).collect()
    };
    let two = rr(&[
        "bench",
        dir.to_str().unwrap(),
        "--method",
        "sweep",
        "--jobs",
        "2",
    ]);
    assert_eq!(two.status.code(), Some(0));
    assert_eq!(rows(&two), rows(&out));
    let zero = rr(&["bench", dir.to_str().unwrap(), "--jobs", "0"]);
    assert_eq!(zero.status.code(), Some(1));
}

#[test]
fn bench_tells_the_price_of_crossing_free_routes() {
    // E-n22-k4: 382 crossing free against 375 with crossings, both found within 300 offspring.
    let out = rr(&["bench", &fixture("E-n22-k4.vrp"), "--iterations", "300"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    let header = text.lines().next().unwrap();
    let row = text.lines().find(|l| l.starts_with("E-n22-k4")).unwrap();
    let at = header
        .split_whitespace()
        .position(|w| w == "price")
        .unwrap();
    // The header's "gap %" is two words, the row's gap one ("-": no best-known cost here).
    assert_eq!(row.split_whitespace().nth(at - 1), Some("1.867"), "{text}");
    assert!(
        text.contains("price of crossing-free routes 1.867% on average over 1 instances"),
        "{text}"
    );
    let allow = rr(&[
        "bench",
        &fixture("E-n22-k4.vrp"),
        "--iterations",
        "300",
        "--crossings",
        "allow",
    ]);
    let text = String::from_utf8_lossy(&allow.stdout);
    assert!(!text.contains("price of crossing-free routes"), "{text}");
}
