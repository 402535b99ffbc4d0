//! The crossing-free end of a `Crossings::Avoid` run. The search with crossings first gets a
//! share of the budget (`search_share`); then the repair of the best plans and the
//! crossing-free elite (`uncross::finish`), the search with crossings again where no plan
//! keeps the limits yet (a fixed fleet near the least it can be), and the crossing-free ruin
//! and recreate (`crossfree`), from the cheapest crossing-free plan found or, where none was
//! found, among plans of ever fewer crossings.

use super::clock::Clock;
use super::data::Data;
use super::individual::Indiv;
use super::keeper::Keeper;
use super::{Params, crossfree, hgs, ils, uncross};
use crate::model::Instance;
use std::time::Duration;

/// Share of a time limit that the genetic search gets under `Crossings::Avoid`: half up to 300
/// sites, rising to 85% at 1000 sites (large instances need the genetic search's time more).
fn genetic_share(sites: usize) -> f64 {
    (0.5 + 0.35 * (sites as f64 - 300.0) / 700.0).clamp(0.5, 0.85)
}

/// Share of the budget that the iterated local search gets under `Crossings::Avoid` before it
/// goes on among crossing-free plans only. Small: on large instances the best plans found with
/// crossings are too tangled to repair (hundreds of crossings on X-n1001-k43), and the
/// crossing-free ruin and recreate gains more from the time. Measured at 30 s on X-n153-k22,
/// X-n303-k21, X-n401-k29 and X-n701-k44 (`bench --crossings avoid`): mean gap 6.97% with
/// shares (0.3, 0.45), 5.77% with (0.1, 0.15), 5.45% with (0.02, 0.03).
const ILS_SHARE: f64 = 0.05;

/// Under `Crossings::Avoid` on large instances, the fraction of the budget by which the repair
/// of the best plans ends.
const REPAIR_UNTIL: f64 = 0.08;

/// Under `Crossings::Avoid` below `ILS_MIN` sites (energy objective), the fraction of the budget
/// by which the crossing-free elite's search ends; the crossing-free ruin and recreate gets the
/// rest. Measured at 2 s (`bench --crossings avoid`, seeds 1-3): the price of crossing-free
/// plans on the E instances below 100 sites fell from 1.06% to 0.95% on average, on A (seed 1)
/// from 2.71% to 2.57%.
const FINISH_UNTIL: f64 = 0.6;

/// Share of the budget that the search with crossings gets (the genetic search below
/// `ILS_MIN` sites, the iterated local search from there).
pub(super) fn search_share(sites: usize, large: bool) -> f64 {
    if large {
        ILS_SHARE
    } else {
        genetic_share(sites)
    }
}

/// What the crossing-free end of a run works with.
pub(super) struct Phase<'a> {
    pub data: &'a Data,
    pub inst: &'a Instance,
    pub settings: &'a hgs::Settings,
    pub params: &'a Params,
    /// The run's time limit (none under an iteration limit).
    pub limit: Option<Duration>,
    /// Whether the run is the iterated local search's (from `ILS_MIN` sites).
    pub large: bool,
}

/// Runs the crossing-free end of the run and returns the plan it chooses: the cheapest
/// crossing-free one, else the one with the fewest crossings.
pub(super) fn finish(phase: &Phase, keep: &mut Keeper, clock: &mut Clock) -> Option<Indiv> {
    let (limit, large, makespan) = (phase.limit, phase.large, phase.settings.makespan);
    // The repair of the best plans and the crossing-free elite get time up to
    // `REPAIR_UNTIL` (large instances) or `FINISH_UNTIL`, the crossing-free ruin
    // and recreate the rest (with only an iteration limit below `ILS_MIN` sites the
    // elite's finish uses the iterations, deterministically).
    let until = if large { REPAIR_UNTIL } else { FINISH_UNTIL };
    // Under the makespan objective below `ILS_MIN` sites the finish keeps the whole budget:
    // with the crossing-free ruin and recreate after it, as under the energy objective,
    // the E and A sets at 2 s (unlimited fleet, side by side) gave one longer route
    // (E-n76-k8 87 against 86) and distances level (A-n80-k10 2028 against 2040, E-n76-k14
    // 1260 against 1248; the other 33 the same).
    if !makespan || large {
        clock.limit = limit.map(|l| l.mul_f64(until));
    }
    let finish_iterations = if large { None } else { phase.params.iterations };
    let mut chosen = uncross::finish(phase.data, keep, clock, finish_iterations);
    clock.limit = limit;
    // No plan within the limits yet (a fixed fleet near the least it can be): the search
    // with crossings goes on from the least penalised plan, for half of what is left, and
    // for the rest when it still found none (a plan that serves more sites).
    if let Some(l) = limit {
        for last in [false, true] {
            let Some(any) = keep.any.clone().filter(|_| keep.best.is_none()) else {
                break;
            };
            let f = clock.fraction();
            clock.limit = Some(if last {
                l
            } else {
                l.mul_f64(f + (1.0 - f) / 2.0)
            });
            let from = [any.routes];
            if large {
                ils::run(
                    phase.data,
                    &from,
                    clock,
                    keep,
                    phase.params.seed,
                    false,
                    makespan,
                );
            } else {
                hgs::run(
                    phase.data,
                    phase.settings,
                    &from,
                    clock,
                    keep,
                    phase.params.seed,
                );
            }
            clock.limit = limit;
        }
    }
    // Where no crossing-free plan was found, from the cheapest feasible one, whose crossings
    // it brings down (with only an iteration limit below `ILS_MIN` sites, where the elite's
    // finish used them all, that reduction alone). Below `ILS_MIN` sites a time-limited
    // makespan run found a crossing-free plan in the finish, which had the whole budget.
    let start = keep.crossfree.clone().or_else(|| keep.best.clone());
    if (large || keep.crossfree.is_none() || (limit.is_some() && !makespan))
        && let (Some(geo), Some(start)) = (uncross::Geo::new(phase.inst), start)
    {
        // Ruin and recreate among crossing-free plans, from the cheapest one found (or
        // among plans of ever fewer crossings).
        crossfree::run_crossfree(
            phase.data,
            &geo,
            start.routes,
            clock,
            keep,
            phase.params.seed,
            makespan,
        );
        chosen = keep.crossfree.clone();
    }
    chosen.or_else(|| keep.fewest.as_ref().map(|f| f.1.clone()))
}
