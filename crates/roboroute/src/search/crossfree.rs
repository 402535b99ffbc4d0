//! The crossing-free ruin and recreate of `Crossings::Avoid` (the last phase of the search):
//! the annealing of `ils` with the local search under the crossing `Guard`, from the cheapest
//! crossing-free plan found. Where the search found none (a fixed fleet too small for the
//! crossing-free plans it knows), it starts from the cheapest plan with crossings and brings
//! them down instead: first the guarded local search paid for each crossing it removes and
//! the greedy untangling that keep every limit (`uncross::fewer_crossings`, the elite's repair
//! begins with it), then
//! the annealing, whose steps may not add crossings and are accepted whatever their cost when
//! they remove some within the limits; the keeper keeps the plan with the fewest crossings
//! (`Keeper::fewest`); under the makespan objective too, where the annealing's temperatures
//! are set in distance, without the makespan term (a thousand times the longest route's). The
//! annealing's local search is not paid for crossings: paid, the guard
//! counts the crossings of nearly every move it is offered, and on X-n1001-k43 with 43 robots
//! (`solve --robots 43 --time-limit 20`, seeds 2-5) the plans kept 93, 64, 90 and 127 crossings
//! (79390, 78738, 79101, 78675) against 18, 21, 31 and 15 (77208, 77456, 77822, 76867).

use super::clock::Clock;
use super::data::Data;
use super::hgs::Sink;
use super::ils::{anneal, offer};
use super::ls::Ls;
use super::rng::Rng;
use super::step::Step;
use super::uncross::{Geo, Guard, fewer_crossings};

/// Runs the crossing-free ruin and recreate from `start` (feasible) until the clock says stop;
/// every solution it accepts has no more crossings than the one before (none from a
/// crossing-free start).
pub(crate) fn run_crossfree(
    data: &Data,
    geo: &Geo,
    mut start: Vec<Vec<u32>>,
    clock: &mut Clock,
    sink: &mut dyn Sink,
    seed: u64,
    makespan: bool,
) {
    // Out of time at its start, it returns at once: its guard and first count of crossings
    // took 0.2 s past Brussels1's 1 s with `--robots 514`, for no plan.
    if data.sites() == 0 || clock.out_of_time() {
        return;
    }
    let mut rng = Rng::new(seed ^ 0xc505_f4ee);
    let mut ls = Ls::new(data, makespan);
    ls.guard = Some(Guard::new(geo.clone()));
    let pen = data.first_penalty(makespan);
    ls.set_penalty(pen);
    let crossed = !geo.crossing_free(&start);
    if crossed {
        let strict = pen.times(1e4);
        fewer_crossings(geo, &mut ls, &mut start, strict, &mut rng, &mut || {
            clock.out_of_time()
        });
        ls.set_penalty(pen);
    }
    let mut step = Step::new(data, &mut ls, start);
    step.geo = Some(geo.clone());
    if crossed {
        offer(data, step.ls, sink, clock);
    }
    anneal(&mut step, clock, sink, &mut rng, pen, false);
}
