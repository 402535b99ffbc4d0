//! Ctrl-C during `solve` and `bench`: the search stops, what was found so far is written (the
//! plan, which checks valid; the rows of the instances done), and the exit status is 130.

use super::threads::scattered;
use super::{rr, tmp};
use std::io::{BufRead, BufReader, Read};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// Reads lines from `from` until one contains `what` (false at the end of the stream first).
fn wait_for_line(from: &mut impl BufRead, what: &str) -> bool {
    let mut line = String::new();
    while from.read_line(&mut line).expect("reads") > 0 {
        if line.contains(what) {
            return true;
        }
        line.clear();
    }
    false
}

/// Sends SIGINT to `child`, then waits for it (at most 60 s); the rest of `output` comes back.
fn interrupt(child: &mut Child, mut output: impl Read + Send + 'static) -> (ExitStatus, String) {
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(kill.success());
    // Drain the output so that the child never blocks on it.
    let rest = std::thread::spawn(move || {
        let mut all = String::new();
        output.read_to_string(&mut all).ok();
        all
    });
    let sent = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waits") {
            break s;
        }
        if sent.elapsed() > Duration::from_secs(60) {
            child.kill().ok();
            panic!("the command did not stop within 60 s of Ctrl-C");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    (status, rest.join().unwrap())
}

#[test]
fn ctrl_c_stops_solve_which_writes_the_plan_so_far_and_exits_130() {
    let vrp = scattered();
    let plan = tmp("interrupted.json");
    let _ = std::fs::remove_file(&plan);
    let mut child = Command::new(env!("CARGO_BIN_EXE_roboroute"))
        .args(["solve", &vrp, "--time-limit", "600", "--json"])
        .arg(&plan)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    // The first status line comes from the search, so the handler is in place by then.
    let mut stderr = BufReader::new(child.stderr.take().unwrap());
    assert!(wait_for_line(&mut stderr, "search:"), "no status line");
    let (status, told) = interrupt(&mut child, stderr);
    assert_eq!(status.code(), Some(130), "{told}");
    assert!(told.contains("interrupted"), "{told}");
    let check = rr(&["check", &vrp, &plan.display().to_string()]);
    let out = String::from_utf8_lossy(&check.stdout);
    assert_eq!(check.status.code(), Some(0), "{out}");
}

#[test]
fn ctrl_c_stops_bench_which_keeps_the_rows_done_and_exits_130() {
    let dir = tmp("bench-interrupted");
    std::fs::create_dir_all(&dir).unwrap();
    let vrp = scattered();
    for name in ["a", "b", "c"] {
        std::fs::copy(&vrp, dir.join(format!("{name}.vrp"))).unwrap();
    }
    let csv = tmp("bench-interrupted.csv");
    let _ = std::fs::remove_file(&csv);
    let mut child = Command::new(env!("CARGO_BIN_EXE_roboroute"))
        .arg("bench")
        .arg(&dir)
        .args(["--time-limit", "2", "--csv"])
        .arg(&csv)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("runs");
    // The first row is printed (and written to the CSV) once `a` is planned; `b` is running.
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    assert!(wait_for_line(&mut stdout, "valid"), "no row");
    let rows = std::fs::read_to_string(&csv).expect("the CSV is written row by row");
    assert_eq!(rows.lines().count(), 2, "{rows}");
    let (status, told) = interrupt(&mut child, stdout);
    assert_eq!(status.code(), Some(130), "{told}");
    assert!(
        told.contains("interrupted: 1 of 3 instances planned"),
        "{told}"
    );
    // The run cut short is not a row.
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(rows.lines().count(), 2, "{rows}");
    assert!(rows.lines().nth(1).unwrap().starts_with("a,"), "{rows}");
}
