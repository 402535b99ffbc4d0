//! Independent searches on several threads: a portfolio of seeds, one search per thread, the
//! best plan kept by the caller (`solve`). No search shares anything with another while it
//! runs; the progress of all of them reaches the caller's observer from the calling thread.
//!
//! Written with `std::thread::scope` rather than rayon: the searches are a few long tasks that
//! must all run at once (each has the whole time limit), and rayon's pool would run no more of
//! them at a time than it has threads.

use super::{Params, Status, run};
use crate::model::Instance;
use crate::plan::Plan;
use std::sync::mpsc;

/// The seed of thread `i`: `seed` itself for the first thread (so one thread is the plain
/// search), a splitmix64 mix of `seed` and `i` for the others.
///
/// ```
/// use roboroute::search::thread_seed;
/// assert_eq!(thread_seed(7, 0), 7);
/// assert_ne!(thread_seed(7, 1), thread_seed(7, 2));
/// assert_ne!(thread_seed(7, 1), thread_seed(8, 1));
/// ```
pub fn thread_seed(seed: u64, i: usize) -> u64 {
    if i == 0 {
        return seed;
    }
    let mut z = seed ^ (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Runs `threads` searches of `params` at once (at least one), thread `i` with
/// `thread_seed(params.seed, i)`, and returns their plans in thread order. Each search runs on
/// one thread of its own, its constructions' parallel parts included (`run` alone uses the
/// caller's rayon pool for them). Each search has the whole time limit and the whole iteration
/// limit; a stop flag stops them all. The observer
/// hears, at most every 250 ms per search, the elapsed time and fraction of the furthest and
/// least advanced search, the iterations of all, and the best cost any has found.
///
/// With an iteration limit each plan depends only on its seed, so the plans are the same on
/// every run and every machine, whatever the number of cores.
pub fn run_threads(
    inst: &Instance,
    params: &Params,
    threads: usize,
    initial: Option<&Plan>,
    observer: &mut dyn FnMut(&Status),
) -> Vec<Plan> {
    let threads = threads.max(1);
    let (tx, rx) = mpsc::channel::<(usize, Status)>();
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|i| {
                let tx = tx.clone();
                let params = Params {
                    seed: thread_seed(params.seed, i),
                    ..params.clone()
                };
                scope.spawn(move || {
                    on_one_thread(move || {
                        run(inst, &params, initial, &mut |s| {
                            // The caller may have stopped listening; the search goes on
                            // regardless.
                            let _ = tx.send((i, s.clone()));
                        })
                    })
                })
            })
            .collect();
        drop(tx);
        let mut last: Vec<Option<Status>> = vec![None; threads];
        for (i, s) in rx {
            last[i] = Some(s);
            observer(&combined(&last));
        }
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    })
}

/// Runs `f` on a rayon pool of one thread of its own, so that what a search runs in parallel
/// (the sweep's trials, the savings) stays on the search's thread: one search is one thread, as
/// the benchmarks of one thread assume. On the calling thread's pool if no pool can be made.
fn on_one_thread<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    // The stack of a main thread, which the search had before it ran on a thread of its own.
    match rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .stack_size(8 << 20)
        .build()
    {
        Ok(pool) => pool.install(f),
        Err(_) => f(),
    }
}

/// One status for the searches that have reported so far.
fn combined(last: &[Option<Status>]) -> Status {
    let seen = last.iter().flatten();
    Status {
        elapsed: seen.clone().map(|s| s.elapsed).max().unwrap_or_default(),
        iterations: seen.clone().map(|s| s.iterations).sum(),
        fraction: if last.iter().all(Option::is_some) {
            seen.clone().map(|s| s.fraction).fold(1.0, f64::min)
        } else {
            0.0
        },
        best: seen.clone().filter_map(|s| s.best).min_by(f64::total_cmp),
        with_crossings: seen.filter_map(|s| s.with_crossings).min_by(f64::total_cmp),
        proof: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Convention, Id, Robot};
    use crate::search::{Crossings, Objective};

    fn params(seed: u64, iterations: u64) -> Params {
        super::super::tests::params(seed, iterations, Crossings::Avoid, Objective::Energy)
    }

    /// 120 sites on a pseudo-random pattern: seeds end apart after a few steps.
    fn scattered() -> Instance {
        let pts: Vec<(f64, f64, f64)> = (1..=120u64)
            .map(|i| {
                let h = i.wrapping_mul(0x9e37_79b9_7f4a_7c15);
                let (x, y, t) = (h % 1000, h / 1000 % 1000, h / 1_000_000 % 9);
                (x as f64 / 10.0, y as f64 / 10.0, 1.0 + t as f64)
            })
            .collect();
        let robot = Robot::new(Id::Num(1), 80.0, 0.0);
        super::super::tests::instance(&pts, vec![robot], true, Convention::Exact)
    }

    #[test]
    fn each_thread_gives_the_plan_of_its_seed_alone() {
        let inst = scattered();
        let mut statuses = 0;
        let plans = run_threads(&inst, &params(5, 40), 3, None, &mut |_| statuses += 1);
        assert_eq!(plans.len(), 3);
        for (i, p) in plans.iter().enumerate() {
            let alone = run(&inst, &params(thread_seed(5, i), 40), None, &mut |_| {});
            assert_eq!(p.routes, alone.routes, "thread {i}");
        }
        assert_ne!(
            plans[0].routes, plans[1].routes,
            "seeds that end alike tell nothing"
        );
        assert!(
            statuses >= 3,
            "every search reports at least its last status"
        );
    }

    #[test]
    fn one_search_runs_on_one_thread_and_gives_the_plan_of_run() {
        // On a pool of its own: rayon's global pool has a thread per core.
        assert_eq!(on_one_thread(rayon::current_num_threads), 1);
        assert_eq!(on_one_thread(rayon::current_thread_index), Some(0));
        let inst = scattered();
        let mut statuses = 0;
        let plans = run_threads(&inst, &params(3, 40), 1, None, &mut |_| statuses += 1);
        let alone = run(&inst, &params(3, 40), None, &mut |_| {});
        assert_eq!(plans.len(), 1);
        assert_eq!(plans[0].routes, alone.routes);
        assert!(statuses >= 1, "the search's status reaches the caller");
    }

    #[test]
    fn one_stop_flag_stops_every_search() {
        use std::sync::Arc;
        use std::sync::atomic::{AtomicBool, Ordering};
        let inst = scattered();
        let stop = Arc::new(AtomicBool::new(false));
        let p = Params {
            iterations: Some(u64::MAX),
            stop: Some(stop.clone()),
            ..params(1, 0)
        };
        // The first status (after at most 250 ms of a search) stops them all; without the flag
        // reaching each search this would not return.
        let plans = run_threads(&inst, &p, 2, None, &mut |_| {
            stop.store(true, Ordering::SeqCst)
        });
        assert_eq!(plans.len(), 2);
        for plan in &plans {
            assert!(
                plan.unassigned.is_empty(),
                "a stopped search still returns its best plan"
            );
        }
    }

    #[test]
    fn the_combined_status_follows_the_slowest_search_and_the_best_cost() {
        let s = |elapsed: u64, iterations, fraction, best| Status {
            elapsed: std::time::Duration::from_millis(elapsed),
            iterations,
            fraction,
            best,
            with_crossings: None,
            proof: None,
        };
        let c = combined(&[Some(s(300, 10, 0.5, Some(9.0))), None]);
        assert_eq!((c.iterations, c.fraction, c.best), (10, 0.0, Some(9.0)));
        let c = combined(&[
            Some(s(300, 10, 0.5, Some(9.0))),
            Some(s(500, 7, 0.25, Some(8.0))),
        ]);
        assert_eq!(c.elapsed.as_millis(), 500);
        assert_eq!((c.iterations, c.fraction, c.best), (17, 0.25, Some(8.0)));
        let c = combined(&[Some(s(1, 1, 1.0, None)), Some(s(1, 1, 1.0, None))]);
        assert_eq!((c.best, c.with_crossings), (None, None));
        // The cheapest plan with crossings of any search.
        let priced = |w| Status {
            with_crossings: w,
            ..s(1, 1, 1.0, Some(9.0))
        };
        let c = combined(&[Some(priced(Some(7.0))), Some(priced(None))]);
        assert_eq!(c.with_crossings, Some(7.0));
        let c = combined(&[Some(priced(Some(7.0))), Some(priced(Some(6.5)))]);
        assert_eq!(c.with_crossings, Some(6.5));
    }
}
