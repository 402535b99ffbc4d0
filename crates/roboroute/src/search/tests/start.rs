//! Tests of the starting plan: the polar tour split into sectors crosses only where sites sit
//! at equal angles, and a fleet far larger than the sites keeps one slot per site and robot kind.

use super::{assert_valid, instance, params};
use crate::model::{Convention, Id, Robot};
use crate::search::start::{polar_tour, slot_robots};
use crate::search::{Crossings, Objective, data, rng, run, split, uncross};

#[test]
fn the_polar_seed_crosses_only_at_equal_angles_and_untangles() {
    let mut rng = rng::Rng::new(9);
    let pts: Vec<(f64, f64, f64)> = (0..3000)
        .map(|_| {
            (
                rng.below(1000) as f64,
                rng.below(1000) as f64,
                1.0 + rng.below(9) as f64,
            )
        })
        .collect();
    let inst = instance(
        &pts,
        vec![Robot::new(Id::Num(1), 60.0, 0.0)],
        true,
        Convention::Rounded,
    );
    let data = data::Data::new(&inst, 1000, 0);
    let tour = polar_tour(&inst);
    let mut routes = split::split(&data, &data.initial_penalty().times(1e6), &tour, 1000);
    // Sites at equal angles around the depot make a few crossings (routes cut between sites on
    // one ray); untangling removes some of them, keeping every limit.
    let before = uncross::count(&inst, &routes);
    assert!(
        before < 20,
        "a sector split crosses only at equal angles: {before}"
    );
    let geo = uncross::Geo::new(&inst).unwrap();
    let left = uncross::untangle(&geo, &data, &mut routes, &mut || false);
    assert_eq!(uncross::count(&inst, &routes), left);
    assert!(
        left < before,
        "untangling removes crossings: {before} -> {left}"
    );
    assert!(routes.iter().enumerate().all(|(k, r)| {
        data.slots[k]
            .excess(
                route_dist(&data, r),
                r.iter().map(|&s| data.task[s as usize]).sum(),
                r.len(),
            )
            .none()
    }));
}

fn route_dist(data: &data::Data, r: &[u32]) -> i64 {
    let mut prev = 0usize;
    let mut d = 0;
    for &s in r {
        d += data.d(prev, s as usize);
        prev = s as usize;
    }
    if r.is_empty() { 0 } else { d + data.d(prev, 0) }
}

#[test]
fn a_fleet_far_larger_than_the_sites_keeps_one_slot_per_site_and_kind() {
    // 12 sites; 300 robots of capacity 10, then 300 of capacity 30, then one of capacity 20.
    let pts: Vec<(f64, f64, f64)> = (0..12)
        .map(|i| ((i * 37 % 97) as f64, (i * 53 % 89) as f64, 4.0))
        .collect();
    let mut robots: Vec<Robot> = (0..601)
        .map(|k| {
            let cap = if k < 300 { 10.0 } else { 30.0 };
            Robot::new(Id::Num(k as u64 + 1), cap, 0.0)
        })
        .collect();
    robots[600].capacity = 20.0;
    let inst = instance(&pts, robots, false, Convention::Exact);
    let probe = data::Data::new(&inst, 1, 0);
    let kept = slot_robots(&inst, &probe, &polar_tour(&inst));
    let expected: Vec<usize> = (0..12).chain(300..312).chain([600]).collect();
    assert_eq!(
        kept, expected,
        "the first robots of each kind, in fleet order"
    );
    for cr in [Crossings::Allow, Crossings::Avoid] {
        let plan = run(
            &inst,
            &params(2, 200, cr, Objective::Energy),
            None,
            &mut |_| {},
        );
        assert_valid(&inst, &plan);
        assert!(plan.unassigned.is_empty());
        // Robots of capacity 30 carry 7 sites each: two of them serve all 12.
        assert!(plan.routes.len() <= 3, "{plan:?}");
    }
}
