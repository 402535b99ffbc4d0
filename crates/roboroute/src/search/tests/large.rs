//! An iteration-limited crossing-free run beyond `uncross::SPARSE_MAX_SITES` sites, which goes
//! to the crossing-free search at once: its plan serves every site, crosses nothing and is the
//! same for the same seed.

use super::*;
use crate::model::{Convention, Id, Robot};

#[test]
fn an_iteration_limited_avoid_run_beyond_the_sparse_threshold_is_crossing_free_and_repeatable() {
    let n = uncross::SPARSE_MAX_SITES + 50;
    let pts: Vec<(f64, f64, f64)> = (0..n as u64)
        .map(|i| {
            let h = (i + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15);
            (
                (h % 10_000) as f64 / 100.0,
                (h / 10_000 % 10_000) as f64 / 100.0,
                1.0 + (h / 100_000_000 % 3) as f64,
            )
        })
        .collect();
    let inst = instance(
        &pts,
        vec![Robot::new(Id::Num(1), 40.0, 0.0)],
        true,
        Convention::Rounded,
    );
    let p = params(3, 4, Crossings::Avoid, Objective::Energy);
    let mut last = None;
    let a = run(&inst, &p, None, &mut |s| last = Some(s.iterations));
    assert_eq!(last, Some(4), "the run spends its iterations");
    assert_valid(&inst, &a);
    assert_eq!(crate::plan::Report::new(&inst, &a).crossings, Some(0));
    assert_eq!(a, run(&inst, &p, None, &mut |_| {}));
}
