//! Beyond 2000 sites: an iteration-limited crossing-free run, which goes to the crossing-free
//! search at once (its plan serves every site, crosses nothing and is the same for the same
//! seed), and the incremental local search, which visits only the sites it must test; the
//! ruin and recreate's return to its last solution within the limits; and nested routes as the
//! start of a run with crossings, and of a run too short for the sweep.

use super::*;
use crate::search::start::nested_start;

#[test]
fn an_iteration_limited_avoid_run_beyond_the_sparse_threshold_is_crossing_free_and_repeatable() {
    let n = uncross::SPARSE_MAX_SITES + 50;
    let inst = scattered_fleet(n, 40.0);
    let p = params(3, 4, Crossings::Avoid, Objective::Energy);
    let mut last = None;
    let a = run(&inst, &p, None, &mut |s| last = Some(s.iterations));
    assert_eq!(last, Some(4), "the run spends its iterations");
    assert_valid(&inst, &a);
    assert_eq!(crate::plan::Report::new(&inst, &a).crossings, Some(0));
    assert_eq!(a, run(&inst, &p, None, &mut |_| {}));
}

/// After ruins and recreates of a local optimum, the incremental local search (which from
/// `ls::SPARSE_FROM` sites visits only the sites near changed routes) ends at a local optimum: a full run
/// from its routes applies no move. Below the threshold the same holds of the scan of every site.
#[test]
fn an_incremental_local_search_ends_where_a_full_one_finds_no_move() {
    for n in [300, ls::SPARSE_FROM + 100] {
        let inst = scattered_fleet(n, 40.0);
        let data = data::Data::new(&inst, 20, 10);
        let pen = data.initial_penalty();
        let tour = polar_tour(&inst);
        let routes = split::split(&data, &pen.times(1e6), &tour, data.slots.len());
        let mut ls = ls::Ls::new(&data, false);
        let mut rng = rng::Rng::new(5);
        let mut step = step::Step::new(&data, &mut ls, routes);
        step.ls.run(&mut rng, pen, &mut || false);
        for _ in 0..30 {
            step.ruin(&mut rng);
            step.recreate(&mut rng);
            step.ls.run_from(&mut rng, pen, false, &mut || false);
            step.ls.check();
            let applied = step.ls.applied;
            step.ls.run(&mut rng, pen, &mut || false);
            assert_eq!(
                step.ls.applied, applied,
                "{n} sites: a full run found a move"
            );
        }
    }
}

/// A step's solution goes back to the one of its last `keep_safe` (the start at first), however
/// many steps were accepted since, with its cost.
#[test]
fn a_step_goes_back_to_its_last_safe_solution() {
    let inst = scattered_fleet(300, 40.0);
    let data = data::Data::new(&inst, 20, 10);
    let pen = data.initial_penalty();
    let routes = split::split(&data, &pen.times(1e6), &polar_tour(&inst), data.slots.len());
    let mut ls = ls::Ls::new(&data, false);
    let mut rng = rng::Rng::new(9);
    let mut step = step::Step::new(&data, &mut ls, routes.clone());
    let steps = |step: &mut step::Step, rng: &mut rng::Rng| {
        for _ in 0..5 {
            step.ruin(rng);
            step.recreate(rng);
            step.ls.run_from(rng, pen, false, &mut || false);
            let total = step.ls.total();
            step.accept(total);
        }
    };
    for kept in [false, true] {
        steps(&mut step, &mut rng);
        let safe = if kept {
            step.keep_safe();
            step.ls.export()
        } else {
            routes.clone()
        };
        steps(&mut step, &mut rng);
        assert_ne!(step.ls.export(), safe, "the steps changed nothing");
        step.restore_safe();
        step.ls.check();
        assert_eq!(step.ls.export(), safe);
        assert_eq!(step.cur_total, step.ls.total());
    }
}

#[test]
fn nested_routes_start_a_large_allow_run_for_any_fleet_and_an_avoid_run_from_200_robots() {
    // About 4100 units of task energy for robots of 40: some 103 robots, fewer than the 200 from
    // which nested routes start a crossing-free run.
    let inst = scattered_fleet(SAVINGS_MAX + 50, 40.0);
    let probe = data::Data::new(&inst, 1, 0);
    let robots = slot_robots(&inst, &probe, &polar_tour(&inst));
    let data = data::Data::for_robots(&inst, &robots, GRANULAR);
    assert!(!fans_out(&inst), "below the gate nested routes are no seed");
    assert!(fans_out(&scattered_fleet(SAVINGS_MAX + 50, 15.0)));
    let routes =
        nested_start(&inst, &data, false, &mut || false).expect("nested routes within the limits");
    // With no step to make, an `allow` run ends at the local optimum of its one seed, reached
    // as `ils::run` reaches it (its random stream from the run's seed, the first penalties).
    // From the polar split, the seed before, it ends elsewhere; the nested routes themselves,
    // which the run also keeps, cost more.
    let mut ls = ls::Ls::new(&data, false);
    ls.load(&routes);
    ls.run(&mut rng::Rng::new(1), data.initial_penalty(), &mut || false);
    assert!(ls.feasible());
    let length =
        |routes: &[Vec<usize>]| -> f64 { routes.iter().map(|r| inst.route_distance(r)).sum() };
    let widen = |routes: Vec<Vec<u32>>| -> Vec<Vec<usize>> {
        routes
            .into_iter()
            .map(|r| r.into_iter().map(|s| s as usize).collect())
            .collect()
    };
    let nested = length(&widen(routes));
    let searched = length(&widen(ls.export()));
    assert!(searched < nested, "{searched} against {nested}");
    let plan = run(
        &inst,
        &params(1, 0, Crossings::Allow, Objective::Energy),
        None,
        &mut |_| {},
    );
    assert_valid(&inst, &plan);
    let sites: Vec<Vec<usize>> = plan.routes.iter().map(|r| r.sites.clone()).collect();
    assert_eq!(
        length(&sites),
        searched,
        "the run starts from its nested routes"
    );
}

/// A crossing-free run of a millisecond on 2050 scattered sites for robots of `capacity`
/// (unlimited), checked valid and crossing free, against the plan `start` makes: it returns
/// no more than that plan.
fn a_millisecond_is_no_worse_than(capacity: f64, start: impl Fn(&Instance) -> Plan) {
    let inst = scattered_fleet(SAVINGS_MAX + 50, capacity);
    let length = |plan: &Plan| -> f64 {
        plan.routes
            .iter()
            .map(|r| inst.route_distance(&r.sites))
            .sum()
    };
    let first = start(&inst);
    let p = Params {
        time_limit: Some(Duration::from_millis(1)),
        iterations: None,
        ..params(1, 0, Crossings::Avoid, Objective::Energy)
    };
    let plan = run(&inst, &p, None, &mut |_| {});
    assert_valid(&inst, &plan);
    assert_eq!(crate::plan::Report::new(&inst, &plan).crossings, Some(0));
    assert!(
        length(&plan) <= length(&first) + 1e-6,
        "{} against the start's {}",
        length(&plan),
        length(&first)
    );
}

/// A budget too short for the sweep still gets nested routes (their first plan, three bands),
/// and the polar split is then not made: some 270 robots of 15 for 2050 sites, a millisecond.
/// The search that made nested routes only where the sweep fitted returned the split's plan
/// (44601 against 28805).
#[test]
fn a_run_too_short_for_the_sweep_still_starts_from_nested_routes() {
    a_millisecond_is_no_worse_than(15.0, |inst| {
        crate::construct::nested(inst, crate::construct::NESTED_BANDS[0])
            .expect("nested routes within the limits")
    });
}

/// Without nested routes (some 103 robots of 40, fewer than 200), a budget too short for the
/// whole sweep still gets the sweep's first trials, kept as they cross nothing: a millisecond
/// returns no more than their plan. The search that made no sweep there returned the polar
/// split's plan (35371 against 11758).
#[test]
fn a_run_too_short_for_the_whole_sweep_keeps_its_first_trials() {
    a_millisecond_is_no_worse_than(40.0, |inst| {
        let first = crate::construct::sweep_until(inst, &mut || true);
        assert_eq!(crate::plan::Report::new(inst, &first).crossings, Some(0));
        first
    });
}

/// Where the sites need fewer than 200 robots (some 103 of 40 here), nested routes are no seed
/// but a floor: a millisecond returns no more than their first plan (three bands). The search
/// that made them only from 200 robots returned the sweep's first trials (11758 against 11181).
#[test]
fn a_run_too_short_for_the_search_returns_no_more_than_nested_routes() {
    a_millisecond_is_no_worse_than(40.0, |inst| {
        crate::construct::nested(inst, crate::construct::NESTED_BANDS[0])
            .expect("nested routes within the limits")
    });
}
