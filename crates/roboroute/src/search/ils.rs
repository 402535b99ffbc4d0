//! Iterated local search by ruin and recreate, the search for large instances: each step
//! removes strings of sites from routes near a random site (SISR's adjacent string removal,
//! Christiaens and Vanden Berghe 2020, Section 3.1), reinserts them greedily at their cheapest
//! granular positions with blinks (Section 3.2), runs the granular local search only on what
//! changed (as FILO, Accorsi and Vigo 2021, does at scale), and accepts the result by simulated
//! annealing (SISR Section 4, a temperature falling geometrically over the budget). Under
//! `Crossings::Allow`, with robots alike (an unlimited fleet, or a fixed fleet of identical
//! robots) and 150 sites or more, the number of routes never rises above that of the best
//! feasible plan found (the route ceiling; see `anneal`).
//!
//! A step (`step::Step`) costs about the ruined area rather than the instance, so the search gets
//! thousands of steps a second where the genetic search gets tens of offspring on a thousand
//! sites.

use super::clock::Clock;
use super::data::{Data, Penalty, adapt};
use super::hgs::Sink;
use super::individual::Indiv;
use super::ls::{EPS, Ls};
use super::rng::Rng;
use super::step::{CLEAN_RUIN_FROM, Step};

/// Start and final temperature, in mean edge costs of the start solution.
const T_START: f64 = 0.5;
const T_END: f64 = 0.005;
/// Factor of both temperatures in the crossing-free search (under the guard) below
/// `CLEAN_RUIN_FROM` sites, where the guard refuses many moves. `bench X10 --time-limit 30
/// --crossings avoid` (the ten X instances of docs/performance.md, one run per core side by
/// side): 4.76% above `allow` over seeds 1-7 (4.59-5.11%) against 4.89% over seeds 1-6
/// (4.66-5.04%), most of it on X-n801-k40 (77353-78319 in all seven runs against
/// 77945-79487); a factor of 4 gave 4.74% (seed 1). The E and A sets at 2 s are level (E 1.02%
/// and 1.04% above `allow` against 1.09% and 1.01%, A 2.42% and 2.39% against 2.37% and 2.53%).
/// On the XXL instances, where the search starts from nested routes, it lost (7 of 10 longer at
/// 60 s, Ghent2 281971 against 279184).
const CROSSFREE_HEAT: f64 = 2.0;
/// Steps between penalty updates (at most), and the targeted fraction of feasible current
/// solutions.
const PENALTY_EVERY: u64 = 100;
const TARGET_FEASIBLE: f64 = 0.5;

/// Under the crossing guard, the current solution goes back to the last one that kept every
/// limit once it has broken them for this many penalty updates in a row (see `anneal`).
const STUCK_UPDATES: u64 = 20;

/// Least number of sites for the route ceiling (see `anneal`). On the E instances of 100 sites
/// it cost more than it gave at 1 s: `bench --time-limit 1 --crossings allow`, seeds 1-24,
/// E-n101-k14 1070.2 on average (17 of 24 above the best-known 1067) against 1068.1 (14),
/// E-n101-k8 816.0 against 815.8; at 2 s (seeds 1-8) both were level.
const CEILING_MIN: usize = 150;

/// Steps between penalty updates on `sites` sites: `PENALTY_EVERY` up to 2000 sites, fewer
/// beyond (down to 10 from 20,000), where steps are slow. With 100 the crossing-free search on
/// Ghent1 (10,000 sites, about 25 steps a second) adapted its penalties four times in 30 s and
/// spent most of its steps on plans that break the limits: `solve --time-limit 30` ended at
/// 803777 with 100 steps, 781360 with 20.
fn penalty_every(sites: usize) -> u64 {
    (200_000 / sites.max(1)).clamp(10, PENALTY_EVERY as usize) as u64
}

/// Runs the search from the best of `seeds` after a local search, until the clock says stop;
/// with the route ceiling (see `anneal`) when `ceiling` (crossings allowed).
pub(crate) fn run(
    data: &Data,
    seeds: &[Vec<Vec<u32>>],
    clock: &mut Clock,
    sink: &mut dyn Sink,
    seed: u64,
    ceiling: bool,
    makespan: bool,
) {
    let n = data.sites();
    if n == 0 || seeds.is_empty() {
        return;
    }
    let mut rng = Rng::new(seed);
    let mut ls = Ls::new(data, makespan);
    let pen = data.first_penalty(makespan);
    // The repairs below run on a local search and a random stream of their own, so that the
    // annealing is the same as without them.
    let mut side = Rng::new(seed ^ 0x5e_ed5);
    let mut fixer: Option<Ls> = None;
    let mut start: Option<(f64, Vec<Vec<u32>>)> = None;
    for s in seeds {
        if clock.out_of_time() {
            break;
        }
        ls.load(s);
        ls.run(&mut rng, pen, &mut || clock.reported_out());
        let total = ls.total();
        let routes = ls.export();
        // Out of time, a repair would not start: the plan is offered as it is, without
        // making the repair's local search (about 30 ms on Flanders2, whose 30,000 sites
        // and 50 robots under the makespan objective leave the whole time limit to the
        // start's local search).
        if ls.feasible() || clock.out_of_time() {
            offer(data, &mut ls, sink, clock);
        } else {
            // Under the first penalties the local search may end beyond the limits: on
            // X-n101-k25 every start did, and with an iteration limit of 1000 steps or fewer
            // the annealing found no feasible plan and the run returned the sweep (35551
            // against 28986 for savings). A repaired copy gives a feasible plan to keep; the
            // annealing still starts from the unrepaired one, as its measurements did.
            let f = fixer.get_or_insert_with(|| Ls::new(data, makespan));
            f.load(&routes);
            f.repair(&mut side, pen, &[10.0, 100.0], &mut || clock.reported_out());
            offer(data, f, sink, clock);
        }
        if start.as_ref().is_none_or(|b| total < b.0) {
            start = Some((total, routes));
        }
    }
    let Some((_, cur)) = start else { return };
    let mut step = Step::new(data, &mut ls, cur);
    anneal(&mut step, clock, sink, &mut rng, pen, ceiling);
}

/// Ruin and recreate steps from the step's current solution until the clock says stop, the
/// temperature falling over what is left of the budget; under the crossing guard, steps that
/// leave more crossings between routes than the current solution has are undone (crossing free
/// from a crossing-free start), and a step that leaves fewer and keeps every limit is accepted
/// whatever its cost.
///
/// The route ceiling (when `ceiling`, from `CEILING_MIN` sites, with slots alike: an unlimited
/// fleet, or a fixed fleet of identical robots, where a route in another slot is the same
/// route): the annealing opens no route beyond the number of routes of its best feasible plan so
/// far, so that once it has one, the number of routes only falls. Without the ceiling the search
/// spends its steps on plans with more routes than the best-known ones, which are then hard to
/// close: on the eight X instances whose 2.4 n s plans had more routes than the best-known plan
/// (X-n351-k40 .. X-n936-k151), `bench --time-limit 60 --crossings allow` gives 0.328% with the
/// ceiling against 0.764% without it (X-n936-k151: 133401 with 161 routes against 136416 with
/// 167). A ceiling one route above the best's gave 134431 there, and the crossing-free search
/// does better without one (`bench --time-limit 30` on the ten X instances: 5.34% above the
/// best-known costs with it against 5.21%; X-n801-k40 9.9% with 40 routes against 6.6% with 42).
/// Under `Crossings::Avoid` the search with crossings keeps none either: with it, the ten gave
/// 5.22% against 5.02%, side by side (X-n801-k40 7.9% with 45 routes against 6.1% with 41).
/// A fixed fleet larger than the plan needs gains as much: `solve X-n936-k151.vrp --time-limit
/// 60 --crossings allow --robots 170` gives 133243 with 160 routes against 135814 with 165.
pub(super) fn anneal(
    step: &mut Step,
    clock: &mut Clock,
    sink: &mut dyn Sink,
    rng: &mut Rng,
    mut pen: Penalty,
    ceiling: bool,
) {
    let data = step.ls.d;
    let used = step.cur.iter().filter(|r| !r.is_empty()).count();
    // In distance: the makespan term, a thousand times the longest route, would make every
    // step acceptable.
    let edge = (step.cur_total - step.ls.makespan_term()) / (data.sites() + used) as f64;
    let f0 = clock.fraction();
    let mut feasible = 0u64;
    let mut steps = 0u64;
    let every = penalty_every(data.sites());
    // The route ceiling (see the function's documentation), from the best feasible plan
    // accepted so far.
    let ceiling = ceiling && data.alike && data.sites() >= CEILING_MIN;
    let mut best = f64::INFINITY;
    // Steps in a row whose current solution breaks a limit; see `STUCK_UPDATES`.
    let mut broken = 0u64;
    let guarded = step.geo.is_some();
    let heat = if guarded && data.sites() < CLEAN_RUIN_FROM {
        CROSSFREE_HEAT
    } else {
        1.0
    };
    // Crossings of the current solution (0 but from a start with crossings, see `crossfree`).
    let mut cur_x = step.ls.guard_crossings().unwrap_or(0);
    while !clock.done() {
        clock.iteration += 1;
        steps += 1;
        let f = ((clock.fraction() - f0) / (1.0 - f0).max(1e-9)).clamp(0.0, 1.0);
        let t = heat * edge * T_START * (T_END / T_START).powf(f);
        // Accept when the new cost is below the current one plus T * (-ln U), U in (0, 1].
        let u = (rng.below(1 << 30) as f64 + 1.0) / (1u64 << 30) as f64;
        let bound = step.cur_total - t * u.ln();
        step.ruin(rng);
        step.recreate(rng);
        // Under the guard (crossing-free search), a step whose ruin and recreate leave crossings
        // (a shortcut of the ruin, or a site with no crossing-free position) is undone before
        // its local search, which cannot add any. The guard lets that search remove crossings,
        // but it was slow there and seldom ended crossing free and accepted (5% of
        // such steps on Ghent1, where they were half of all steps, against 64% of the others).
        // Undone at once, they leave the time to the others: Ghent1 at 30 s made 16503 steps
        // against 5402, and the five XXL instances at 60 s ended 22.95% and 22.51% above the
        // best-known costs (seeds 1, 2) against 24.38% and 24.05% (docs/performance.md).
        let left = step.ls.guard_crossings();
        let clean = left.is_none_or(|n| n <= cur_x);
        let mut fewer = false;
        if clean {
            step.ls
                .run_from(rng, pen, false, &mut || clock.out_of_time());
            // The guard keeps a local search from adding crossings.
            debug_assert!(
                step.ls.guard_crossings() <= left,
                "the local search added crossings"
            );
            fewer = cur_x > 0
                && step.ls.feasible()
                && step.ls.guard_crossings().is_some_and(|n| n < cur_x);
        }
        let total = step.ls.total();
        if clean && (total < bound || fewer) {
            step.accept(total);
            if cur_x > 0 {
                cur_x = step.ls.guard_crossings().unwrap_or(0);
            }
            if ceiling && total < best && step.ls.feasible() {
                best = total;
                step.ls.open_limit = step.ls.used();
            }
            offer(data, step.ls, sink, clock);
        } else {
            step.reject();
        }
        if step.ls.feasible() {
            feasible += 1;
            broken = 0;
            if guarded {
                step.keep_safe();
            }
        } else {
            broken += 1;
            // Under the guard a current solution beyond a limit may find no crossing-free way
            // back: on Flanders1 (60 s) it stayed 1 unit over for thousands of steps, its
            // penalties at their cap and its cost a million above the best, while the
            // annealing accepted three steps in four. It goes back to the last solution within
            // the limits instead.
            if guarded && broken >= STUCK_UPDATES * every {
                step.restore_safe();
                cur_x = step.ls.guard_crossings().unwrap_or(0);
                broken = 0;
            }
        }
        if steps.is_multiple_of(every) {
            let frac = feasible as f64 / every as f64;
            let step_to = |w: f64, cap: f64| adapt(w, frac, TARGET_FEASIBLE, cap).clamp(0.1, cap);
            let cap = data.pen_cap();
            pen = Penalty {
                energy: step_to(pen.energy, cap.energy),
                dist: step_to(pen.dist, cap.dist),
                sites: step_to(pen.sites, cap.sites),
            };
            step.ls.set_penalty(pen);
            step.cur_total = step.ls.total();
            feasible = 0;
        }
        clock.report(false);
    }
}

/// Offers the local search's current routes when they are feasible and the sink wants them.
pub(super) fn offer(data: &Data, ls: &mut Ls, sink: &mut dyn Sink, clock: &mut Clock) {
    if !ls.feasible() {
        // An infeasible start is still worth keeping as a fallback.
        if sink.best_cost().is_none() {
            sink.offer(&Indiv::new(data, &ls.pen, ls.export(), ls.makespan));
        }
        return;
    }
    // Under the guard (crossing-free search) the guard has counted the crossings.
    let crossings = ls.guard_crossings();
    let wanted = match crossings {
        Some(n) if n > 0 => sink.wants_fewer(n, ls.total() + EPS),
        _ => sink.wants(ls.total() + EPS),
    };
    if wanted {
        let indiv = Indiv::new(data, &ls.pen, ls.export(), ls.makespan);
        match crossings {
            Some(0) => sink.offer_crossing_free(&indiv),
            Some(n) => sink.offer_crossings(&indiv, n),
            None => sink.offer(&indiv),
        };
        clock.follow(sink);
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{assert_valid, instance, params};
    use super::super::{Crossings, Objective, Params, run};
    use crate::model::{Convention, Id, Robot};
    use proptest::prelude::*;

    /// `n` sites on a pseudo-random pattern in the square [0, 100]^2.
    fn points(n: usize, salt: u64) -> Vec<(f64, f64, f64)> {
        (0..n as u64)
            .map(|i| {
                let h = (i + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ salt;
                (
                    (h % 1000) as f64 / 10.0,
                    (h / 1000 % 1000) as f64 / 10.0,
                    1.0 + (h / 1_000_000 % 9) as f64,
                )
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(6))]

        /// Plans of the iterated local search (101 sites and more) keep every limit of fixed,
        /// heterogeneous and unlimited fleets.
        #[test]
        fn plans_keep_every_limit(
            n in 101..130usize,
            salt in any::<u64>(),
            cap in 60.0..150.0f64,
            alpha in prop_oneof![Just(0.0), 0.0..0.2f64],
            max_sites in proptest::option::of(8..15usize),
            fixed in proptest::option::of(12..20usize),
            avoid in any::<bool>(),
            seed in 0..100u64,
        ) {
            let robots: Vec<Robot> = (0..fixed.unwrap_or(1)).map(|k| {
                let mut r = Robot::new(Id::Num(k as u64 + 1), cap + 150.0 * alpha + k as f64, alpha);
                r.max_sites = max_sites;
                r
            }).collect();
            let inst = instance(&points(n, salt), robots, fixed.is_none(), Convention::Exact);
            let cr = if avoid { Crossings::Avoid } else { Crossings::Allow };
            let plan = run(&inst, &params(seed, 60, cr, Objective::Energy), None, &mut |_| {});
            assert_valid(&inst, &plan);
            if fixed.is_none() {
                prop_assert!(plan.unassigned.is_empty());
                if avoid {
                    // The untangled sweep is crossing free, so the plan must be.
                    let r = crate::plan::Report::new(&inst, &plan);
                    prop_assert_eq!(r.crossings, Some(0));
                }
            }
        }
    }

    #[test]
    fn the_last_status_gives_the_cost_of_the_plan_returned() {
        // 60 sites: the genetic search; 120: the iterated local search. With travel energy
        // (alpha 0.1) the cost is the total energy, without it the total distance.
        for (n, alpha) in [(60, 0.0), (120, 0.1)] {
            let robot = Robot::new(Id::Num(1), 60.0 + 40.0 * alpha, alpha);
            let inst = instance(&points(n, 11), vec![robot], true, Convention::Exact);
            for cr in [Crossings::Avoid, Crossings::Allow] {
                let mut last = None;
                let p = params(5, 150, cr, Objective::Energy);
                let plan = run(&inst, &p, None, &mut |s| last = s.best);
                let r = crate::plan::Report::new(&inst, &plan);
                let cost = if alpha > 0.0 {
                    r.total_energy
                } else {
                    r.total_distance
                };
                let shown = last.expect("a cost in the last status");
                assert!(
                    (shown - cost).abs() < 1e-6,
                    "{n} sites, {cr:?}: {shown} shown, {cost}"
                );
            }
        }
    }

    #[test]
    fn same_seed_and_iterations_give_the_same_plan() {
        let inst = instance(
            &points(120, 7),
            vec![Robot::new(Id::Num(1), 60.0, 0.0)],
            true,
            Convention::Rounded,
        );
        let p = params(3, 300, Crossings::Allow, Objective::Energy);
        let a = run(&inst, &p, None, &mut |_| {});
        assert_eq!(a, run(&inst, &p, None, &mut |_| {}));
        assert_valid(&inst, &a);
        let other = run(
            &inst,
            &params(4, 300, Crossings::Allow, Objective::Energy),
            None,
            &mut |_| {},
        );
        assert_valid(&inst, &other);
    }

    #[test]
    fn a_time_limit_beside_an_iteration_limit_changes_no_plan() {
        // 60 sites: the genetic search; 120: the iterated local search; under `avoid` the
        // crossing-free phases too, whose shares a time limit alone would set.
        for (n, cr) in [
            (60, Crossings::Avoid),
            (120, Crossings::Avoid),
            (120, Crossings::Allow),
        ] {
            let robot = Robot::new(Id::Num(1), 60.0, 0.0);
            let inst = instance(&points(n, 11), vec![robot], true, Convention::Exact);
            let p = params(2, 40, cr, Objective::Energy);
            let timed = Params {
                time_limit: Some(std::time::Duration::from_secs(1000)),
                ..p.clone()
            };
            let a = run(&inst, &p, None, &mut |_| {});
            assert_eq!(
                a,
                run(&inst, &timed, None, &mut |_| {}),
                "{n} sites, {cr:?}"
            );
        }
    }
}
