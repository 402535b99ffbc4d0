//! Hybrid genetic search (Vidal 2022, "Hybrid genetic search for the CVRP: open-source
//! implementation and SWAP* neighborhood", Algorithm 1): parents by binary tournament, ordered
//! crossover (OX) of their giant tours, Split, local search under penalties, repair of half the
//! infeasible offspring with tenfold penalties, penalties adapted every 100 offspring towards 20%
//! feasible offspring, and a restart after 20000 offspring without improvement.

use super::clock::Clock;
use super::data::{Data, Penalty, adapt};
use super::individual::Indiv;
use super::ls::Ls;
use super::population::{Population, Sizes};
use super::rng::Rng;
use super::split::split;

/// Offspring between penalty updates.
const PENALTY_EVERY: u64 = 100;
/// Target fraction of feasible offspring.
const TARGET_FEASIBLE: f64 = 0.2;
/// Offspring without improvement before a restart.
const RESTART_AFTER: u64 = 20_000;

/// Receives every solution the search produces (to keep the best ones).
pub(crate) trait Sink {
    /// Offers a solution; returns true when it improves the best feasible one.
    fn offer(&mut self, indiv: &Indiv) -> bool;
    /// `offer` for a solution known to have no crossing between its routes (the crossing-free
    /// search's, whose guard counted them), so that they need not be counted again.
    fn offer_crossing_free(&mut self, indiv: &Indiv) -> bool {
        self.offer(indiv)
    }
    /// `offer` for a feasible solution whose routes cross `crossings` times (> 0), from the
    /// crossing-free search started where no crossing-free plan was found: kept when it has
    /// the fewest crossings so far (the cheaper among equals).
    fn offer_crossings(&mut self, indiv: &Indiv, crossings: usize) -> bool {
        let _ = crossings;
        self.offer(indiv)
    }
    /// Whether a feasible solution with `crossings` crossings (> 0) and objective `objective`
    /// would be kept by `offer_crossings`.
    fn wants_fewer(&self, crossings: usize, objective: f64) -> bool {
        let _ = crossings;
        self.wants(objective)
    }
    /// Cost of the plan the search would return now, for the status: the best feasible
    /// solution, or under `Crossings::Avoid` the best crossing-free one when there is one.
    fn best_cost(&self) -> Option<f64>;
    /// Under `Crossings::Avoid`, the cost (as `best_cost`) of the cheapest feasible solution,
    /// crossings or not (see `Status::with_crossings`).
    fn with_crossings_cost(&self) -> Option<f64> {
        None
    }
    /// How many times the plan the search would return has changed (the status follows it).
    fn changes(&self) -> u64;
    /// Whether a feasible solution of objective `objective` (search units) would be kept.
    fn wants(&self, objective: f64) -> bool;
}

/// The genetic search's settings.
pub(crate) struct Settings {
    pub sizes: Sizes,
    pub makespan: bool,
}

struct Run<'a, 'c, 'o> {
    data: &'a Data,
    ls: Ls<'a>,
    pen: Penalty,
    pop: Population,
    rng: Rng,
    clock: &'c mut Clock<'o>,
    makespan: bool,
    /// Feasibility (energy, distance, sites) of the last offspring.
    hist: Vec<[bool; 3]>,
}

/// Runs the genetic search from the `seeds` (site lists per slot) until the clock says stop.
pub(crate) fn run(
    data: &Data,
    settings: &Settings,
    seeds: &[Vec<Vec<u32>>],
    clock: &mut Clock,
    sink: &mut dyn Sink,
    seed: u64,
) {
    let mut r = Run {
        data,
        ls: Ls::new(data, settings.makespan),
        pen: data.first_penalty(settings.makespan),
        pop: Population::new(settings.sizes),
        rng: Rng::new(seed),
        clock,
        makespan: settings.makespan,
        hist: Vec::with_capacity(PENALTY_EVERY as usize),
    };
    let n = data.sites();
    if n == 0 {
        return;
    }
    for s in seeds {
        if r.clock.out_of_time() {
            return;
        }
        r.educate(s, sink);
    }
    r.initial(sink);
    let mut since = 0u64;
    while !r.clock.done() {
        r.clock.iteration += 1;
        let child = {
            let a = r.pop.tournament(&mut r.rng).tour.clone();
            let b = r.pop.tournament(&mut r.rng).tour.clone();
            ox(&a, &b, &mut r.rng)
        };
        let routes = split(data, &r.pen, &child, data.slots.len());
        since = if r.educate(&routes, sink) {
            0
        } else {
            since + 1
        };
        if r.clock.iteration.is_multiple_of(PENALTY_EVERY) {
            r.manage_penalties();
        }
        if since >= RESTART_AFTER {
            r.pop.clear();
            r.initial(sink);
            since = 0;
        }
        r.clock.report(false);
    }
}

impl Run<'_, '_, '_> {
    /// Initial solutions, split and improved: 4 mu random giant tours (HGS-CVRP) up to 100
    /// sites; beyond, fewer (down to 10 at 1000 sites and more) so that short budgets on large
    /// instances reach the genetic phase, and from 300 sites polar tours with random jitter
    /// (their local search is several times cheaper than from a random tour).
    fn initial(&mut self, sink: &mut dyn Sink) {
        let n = self.data.sites();
        let mu = self.pop.sizes.mu;
        let count = (4 * mu * 100 / n.max(1)).clamp(10.min(4 * mu), 4 * mu);
        let mut tour: Vec<u32> = (1..=n as u32).collect();
        let routes_guess = (self.data.slots.len() as f64 / 1.3).max(1.0);
        for _ in 0..count {
            if self.clock.done() {
                return;
            }
            if n >= 300 {
                let angle = &self.data.angle;
                let w = self.rng.below(1000) as f64 / 1000.0 * 65536.0 / routes_guess;
                let rot = self.rng.below(65536) as f64;
                let mut keys: Vec<(f64, u32)> = (1..=n as u32)
                    .map(|s| {
                        let jitter = (self.rng.below(2001) as f64 / 1000.0 - 1.0) * w;
                        (
                            (angle[s as usize] as f64 + rot + jitter).rem_euclid(65536.0),
                            s,
                        )
                    })
                    .collect();
                keys.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                tour = keys.into_iter().map(|k| k.1).collect();
            } else {
                self.rng.shuffle(&mut tour);
            }
            let routes = split(self.data, &self.pen, &tour, self.data.slots.len());
            self.educate(&routes, sink);
            self.clock.report(false);
        }
    }

    /// Local search, population insertion and repair of `routes`; true when the best feasible
    /// solution improved.
    fn educate(&mut self, routes: &[Vec<u32>], sink: &mut dyn Sink) -> bool {
        self.ls.load(routes);
        let clock = &mut *self.clock;
        self.ls
            .run(&mut self.rng, self.pen, &mut || clock.reported_out());
        let indiv = Indiv::new(self.data, &self.pen, self.ls.export(), self.makespan);
        if self.hist.len() < PENALTY_EVERY as usize {
            self.hist.push(indiv.cost.kept);
        }
        let mut better = sink.offer(&indiv);
        let feasible = indiv.cost.feasible;
        self.pop.add(indiv);
        if !feasible && self.rng.below(2) == 0 && !self.clock.out_of_time() {
            let clock = &mut *self.clock;
            self.ls.repair(&mut self.rng, self.pen, &[10.0], &mut || {
                clock.reported_out()
            });
            let fixed = Indiv::new(self.data, &self.pen, self.ls.export(), self.makespan);
            if fixed.cost.feasible {
                better |= sink.offer(&fixed);
                self.pop.add(fixed);
            }
        }
        self.clock.follow(sink);
        better
    }

    /// Moves each penalty towards `TARGET_FEASIBLE` feasible offspring.
    fn manage_penalties(&mut self) {
        let n = self.hist.len().max(1) as f64;
        let mut pen = self.pen;
        let cap = self.data.pen_cap();
        let slots = [
            (&mut pen.energy, cap.energy),
            (&mut pen.dist, cap.dist),
            (&mut pen.sites, cap.sites),
        ];
        for (k, (p, cap)) in slots.into_iter().enumerate() {
            let frac = self.hist.iter().filter(|h| h[k]).count() as f64 / n;
            *p = adapt(*p, frac, TARGET_FEASIBLE, cap);
        }
        self.hist.clear();
        if pen != self.pen {
            self.pen = pen;
            self.pop.reprice(self.data, &self.pen, self.makespan);
        }
    }
}

/// Ordered crossover: a random slice of `a`, then the other sites in `b`'s order.
pub(crate) fn ox(a: &[u32], b: &[u32], rng: &mut Rng) -> Vec<u32> {
    let n = a.len();
    if n < 2 {
        return a.to_vec();
    }
    let start = rng.below(n);
    let mut end = rng.below(n);
    while end == start {
        end = rng.below(n);
    }
    let mut taken = vec![false; n + 1];
    let mut out = vec![0u32; n];
    // The slice start..=end (cyclically), never empty.
    let len = (end + n - start) % n + 1;
    let mut j = start;
    for _ in 0..len {
        out[j % n] = a[j % n];
        taken[a[j % n] as usize] = true;
        j += 1;
    }
    for i in 1..=n {
        let s = b[(end + i) % n];
        if !taken[s as usize] {
            out[j % n] = s;
            j += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ox_gives_a_permutation_keeping_a_slice_of_the_first_parent() {
        let mut rng = Rng::new(3);
        let a: Vec<u32> = (1..=9).collect();
        let b: Vec<u32> = (1..=9).rev().collect();
        for _ in 0..50 {
            let c = ox(&a, &b, &mut rng);
            let mut s = c.clone();
            s.sort();
            assert_eq!(s, a);
            assert!(c.iter().zip(&a).filter(|(x, y)| x == y).count() >= 2);
        }
    }
}
