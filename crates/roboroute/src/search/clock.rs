//! The search's budget: time limit, iteration limit and stop flag, and the periodic status for
//! progress displays. Under an iteration limit nothing depends on time, so that the same seed
//! gives the same plan on every machine: a time limit given with it is a hard stop (`hard`)
//! that ends the run early but shapes none of its phases.

use super::Status;
use super::hgs::Sink;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// How often the observer hears from the search.
const REPORT_EVERY: Duration = Duration::from_millis(250);

/// Budget and progress of one run.
pub(crate) struct Clock<'o> {
    start: Instant,
    pub limit: Option<Duration>,
    pub iterations: Option<u64>,
    /// A deadline that only stops the search (a time limit given with an iteration limit).
    pub hard: Option<Instant>,
    stop: Option<Arc<AtomicBool>>,
    observer: &'o mut dyn FnMut(&Status),
    last: Duration,
    /// Offspring generated so far.
    pub iteration: u64,
    /// Cost of the plan the search would return now (in the caller's units).
    pub best: Option<f64>,
    /// The sink's change count when `best` was read (see `follow`).
    seen: u64,
}

impl<'o> Clock<'o> {
    pub(crate) fn new(
        limit: Option<Duration>,
        iterations: Option<u64>,
        stop: Option<Arc<AtomicBool>>,
        observer: &'o mut dyn FnMut(&Status),
    ) -> Self {
        Clock {
            start: Instant::now(),
            limit,
            iterations,
            hard: None,
            stop,
            observer,
            last: Duration::ZERO,
            iteration: 0,
            best: None,
            seen: 0,
        }
    }

    /// Whether the time is up or a stop was asked for (never true by time under an iteration
    /// limit alone).
    pub(crate) fn out_of_time(&self) -> bool {
        if self
            .stop
            .as_ref()
            .is_some_and(|s| s.load(Ordering::Relaxed))
        {
            return true;
        }
        self.limit.is_some_and(|l| self.start.elapsed() >= l)
            || self.hard.is_some_and(|h| Instant::now() >= h)
    }

    /// Takes the status's cost from `sink` when the plan it would return has changed.
    pub(crate) fn follow(&mut self, sink: &dyn Sink) {
        if sink.changes() != self.seen {
            self.seen = sink.changes();
            self.best = sink.best_cost();
        }
    }

    /// `out_of_time` after a `report`: the stop test of long steps outside the search loops.
    pub(crate) fn reported_out(&mut self) -> bool {
        self.report(false);
        self.out_of_time()
    }

    /// When the time limit or the hard stop ends the run, if either does (and can be
    /// represented).
    pub(crate) fn deadline(&self) -> Option<Instant> {
        let limit = self.limit.and_then(|l| self.start.checked_add(l));
        limit.into_iter().chain(self.hard).min()
    }

    /// Whether the search must stop.
    pub(crate) fn done(&self) -> bool {
        self.iterations.is_some_and(|n| self.iteration >= n) || self.out_of_time()
    }

    /// Fraction of the budget spent, in `[0, 1]`.
    pub(crate) fn fraction(&self) -> f64 {
        let by_time = self
            .limit
            .map(|l| self.start.elapsed().as_secs_f64() / l.as_secs_f64().max(1e-9));
        let by_iter = self
            .iterations
            .map(|n| self.iteration as f64 / (n.max(1)) as f64);
        by_time
            .into_iter()
            .chain(by_iter)
            .fold(0.0f64, f64::max)
            .min(1.0)
    }

    /// Tells the observer how things go, at most every 250 ms (or at once with `force`).
    pub(crate) fn report(&mut self, force: bool) {
        let now = self.start.elapsed();
        if force || now >= self.last + REPORT_EVERY {
            self.last = now;
            let s = Status {
                elapsed: now,
                iterations: self.iteration,
                fraction: self.fraction(),
                best: self.best,
                proof: None,
            };
            (self.observer)(&s);
        }
    }
}
