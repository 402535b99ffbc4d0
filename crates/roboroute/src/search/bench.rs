//! One local search, for criterion benchmarks of the search's speed
//! (`cargo bench -p roboroute --bench search`).

use super::start::{polar_tour, slot_robots};
use super::{GRANULAR, data, ls, rng, split, uncross};
use crate::model::Instance;

/// What one local search did (see `LocalSearchBench`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalSearchStats {
    /// Pairs (site, neighbour) whose moves were evaluated.
    pub evaluated: u64,
    /// Moves applied.
    pub applied: u64,
    /// Total distance at the local optimum (fixed point).
    pub distance: i64,
}

/// One local search from a random giant tour, for benchmarks of the search's speed: the
/// instance's search data are built once by `new`, `run` is what is timed.
pub struct LocalSearchBench {
    data: data::Data,
    geo: Option<uncross::Geo>,
    polar: Vec<u32>,
}

impl LocalSearchBench {
    /// Prepares `inst` (fixed-point distances, neighbours, route slots).
    pub fn new(inst: &Instance) -> Self {
        let probe = data::Data::new(inst, 1, 0);
        let polar = polar_tour(inst);
        let robots = slot_robots(inst, &probe, &polar);
        LocalSearchBench {
            data: data::Data::for_robots(inst, &robots, GRANULAR),
            geo: uncross::Geo::new(inst),
            polar,
        }
    }

    /// The local search under the crossing guard (`Crossings::Avoid`) from the untangled
    /// polar split, a crossing-free plan, to a local optimum; `None` without positions.
    pub fn run_guarded(&self, seed: u64) -> Option<LocalSearchStats> {
        let (d, geo) = (&self.data, self.geo.as_ref()?);
        let mut rng = rng::Rng::new(seed);
        let pen = d.initial_penalty();
        let mut routes = split::split(d, &pen.times(1e6), &self.polar, d.slots.len());
        uncross::untangle(geo, d, &mut routes, &mut || false);
        let mut ls = ls::Ls::new(d, false);
        ls.guard = Some(uncross::Guard::new(geo.clone()));
        ls.load(&routes);
        ls.run(&mut rng, pen, &mut || false);
        let distance = ls.routes.iter().map(|r| r.dist).sum();
        Some(LocalSearchStats {
            evaluated: ls.evaluated,
            applied: ls.applied,
            distance,
        })
    }

    /// Splits a random giant tour (from `seed`) and runs the local search to a local optimum.
    pub fn run(&self, seed: u64) -> LocalSearchStats {
        let d = &self.data;
        let mut rng = rng::Rng::new(seed);
        let mut tour: Vec<u32> = (1..d.nodes as u32).collect();
        rng.shuffle(&mut tour);
        let pen = d.initial_penalty();
        let routes = split::split(d, &pen, &tour, d.slots.len());
        let mut ls = ls::Ls::new(d, false);
        ls.load(&routes);
        ls.run(&mut rng, pen, &mut || false);
        let distance = ls.routes.iter().map(|r| r.dist).sum();
        LocalSearchStats {
            evaluated: ls.evaluated,
            applied: ls.applied,
            distance,
        }
    }
}
