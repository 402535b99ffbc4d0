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
    /// Cost of the cheapest plan, crossings or not (`Status::with_crossings`).
    pub with_crossings: Option<f64>,
    /// The whole run's time and iteration limits. The phases of a run narrow `limit` and
    /// `iterations` to their shares (`fraction` follows them), while the status reports the
    /// fraction of the whole run, so that a progress bar never runs back.
    whole: (Option<Duration>, Option<u64>),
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
            with_crossings: None,
            seen: 0,
            whole: (limit, iterations),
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
            self.with_crossings = sink.with_crossings_cost();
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

    /// Fraction of the budget (of the current phase) spent, in `[0, 1]`.
    pub(crate) fn fraction(&self) -> f64 {
        self.fraction_of(self.limit, self.iterations)
    }

    /// Fraction of the time limit `limit` or of the iteration limit `iterations` spent, the
    /// larger, in `[0, 1]`.
    fn fraction_of(&self, limit: Option<Duration>, iterations: Option<u64>) -> f64 {
        let by_time = limit.map(|l| self.start.elapsed().as_secs_f64() / l.as_secs_f64().max(1e-9));
        let by_iter = iterations.map(|n| self.iteration as f64 / (n.max(1)) as f64);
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
                fraction: self.fraction_of(self.whole.0, self.whole.1),
                best: self.best,
                with_crossings: self.with_crossings,
                proof: None,
            };
            (self.observer)(&s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_status_reports_the_whole_run_while_a_phase_has_a_share() {
        let mut seen = Vec::new();
        let mut observer = |s: &Status| seen.push(s.fraction);
        let mut clock = Clock::new(None, Some(100), None, &mut observer);
        // A phase with a tenth of the iterations, eight of them done.
        clock.iterations = Some(10);
        clock.iteration = 8;
        assert!(
            (clock.fraction() - 0.8).abs() < 1e-12,
            "the phase's fraction"
        );
        assert!(!clock.done());
        clock.report(true);
        // The phase is over; the next phase has the whole budget.
        clock.iteration = 10;
        assert!(clock.done());
        clock.iterations = Some(100);
        clock.report(true);
        clock.iteration = 55;
        clock.report(true);
        assert_eq!(seen, vec![0.08, 0.1, 0.55]);
    }
}
