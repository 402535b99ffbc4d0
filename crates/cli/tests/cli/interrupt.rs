//! Ctrl-C during `solve`: the search stops, the best plan so far is written and checks valid,
//! and the exit status is 130.

use super::threads::scattered;
use super::tmp;
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn ctrl_c_writes_the_plan_so_far_and_exits_130() {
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
    let mut line = String::new();
    while stderr.read_line(&mut line).expect("reads") > 0 && !line.contains("search:") {
        line.clear();
    }
    assert!(line.contains("search:"), "no status line before the end");
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(kill.success());
    // Drain standard error so that the child never blocks on it.
    let rest = std::thread::spawn(move || {
        let mut all = String::new();
        while stderr.read_line(&mut all).unwrap_or(0) > 0 {}
        all
    });
    let sent = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waits") {
            break s;
        }
        if sent.elapsed() > Duration::from_secs(60) {
            child.kill().ok();
            panic!("solve did not stop within 60 s of Ctrl-C");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let told = rest.join().unwrap();
    assert_eq!(status.code(), Some(130), "{told}");
    assert!(told.contains("interrupted"), "{told}");
    let check = super::rr(&["check", &vrp, &plan.display().to_string()]);
    assert_eq!(
        check.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
}
