//! The improvement search behind `--method best`.
//! (Under construction: a placeholder that returns the savings construction.)

use crate::model::Instance;
use crate::plan::Plan;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// Whether the returned plan must avoid crossings between robots' routes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crossings {
    Avoid,
    Allow,
}

/// What the search minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Objective {
    /// Total energy.
    Energy,
    /// The longest route first, then total energy.
    Makespan,
}

/// Limits and settings of one search run.
#[derive(Clone, Debug)]
pub struct Params {
    pub seed: u64,
    pub time_limit: Option<std::time::Duration>,
    pub iterations: Option<u64>,
    pub crossings: Crossings,
    pub objective: Objective,
    pub stop: Option<Arc<AtomicBool>>,
}

/// How a search is going, for progress displays.
#[derive(Clone, Debug)]
pub struct Status {
    pub elapsed: Duration,
    pub iterations: u64,
    /// Fraction of the budget (time or iterations) spent, in `[0, 1]`.
    pub fraction: f64,
    /// Cost of the best feasible plan so far.
    pub best: Option<f64>,
}

/// Runs the search on `inst`, from `initial` when given.
pub fn run(
    inst: &Instance,
    _params: &Params,
    initial: Option<&Plan>,
    _observer: &mut dyn FnMut(&Status),
) -> Plan {
    initial
        .cloned()
        .unwrap_or_else(|| crate::construct::savings(inst))
}
