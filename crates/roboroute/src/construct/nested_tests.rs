use super::*;
use crate::formats::load_text;
use crate::generate::SplitMix64;
use crate::plan::Report;

/// `n` sites on a square of side 2000 around a central depot (tasks 1-3), `robots` robots of
/// capacity `capacity` and travel-energy rate `alpha`.
fn instance(seed: u64, n: usize, robots: usize, capacity: u32, alpha: f64) -> Instance {
    let mut rng = SplitMix64::new(seed);
    let sites: Vec<(i32, i32, u32)> = (0..n)
        .map(|_| {
            let x = rng.below(2001) as i32 - 1000;
            let y = rng.below(2001) as i32 - 1000;
            (x, y, 1 + rng.below(3) as u32)
        })
        .collect();
    let text = format!(
        r#"{{"depot": {{"id": 0, "x": 0, "y": 0}}, "sites": [{}],
            "robots": [{{"count": {robots}, "capacity": {capacity}, "travel_energy_rate": {alpha}}}]}}"#,
        crate::testdata::sites_json(&sites)
    );
    load_text(&text, "m.json", None, &Default::default()).unwrap()
}

fn distance(inst: &Instance, plan: &Plan) -> f64 {
    plan.routes
        .iter()
        .map(|r| inst.route_distance(&r.sites))
        .sum()
}

/// Every site once, every route within its robot's limits, no crossing.
fn assert_sound(inst: &Instance, plan: &Plan) {
    let mut seen: Vec<usize> = plan.routes.iter().flat_map(|r| r.sites.clone()).collect();
    seen.sort_unstable();
    assert_eq!(seen, (1..=inst.n_sites()).collect::<Vec<_>>());
    assert!(plan.unassigned.is_empty());
    let report = Report::new(inst, plan);
    assert!(report.feasible);
    assert_eq!(report.crossings, Some(0));
}

#[test]
fn nested_plans_visit_every_site_once_within_the_limits_and_cross_nothing() {
    for seed in 1..=3 {
        let inst = instance(seed, 600, 400, 20, 0.0);
        for bands in 1..=8 {
            let plan = nested(&inst, bands).unwrap();
            assert_sound(&inst, &plan);
        }
    }
}

#[test]
fn travel_energy_is_kept() {
    // A route of 12 sites far out spends about as much on travel as on its tasks.
    let inst = instance(4, 400, 400, 40, 0.004);
    for bands in [2, 4, 6] {
        let plan = nested(&inst, bands).unwrap();
        assert_sound(&inst, &plan);
    }
}

#[test]
fn with_many_robots_nested_routes_are_shorter_than_the_sweep() {
    // About 200 routes of 15 sites on a square around the depot: the sweep's sectors reach
    // from the depot to the edge (455648), nested routes with 8 robots to a wedge give 429089.
    let inst = instance(5, 3000, 2000, 30, 0.0);
    let sweep = distance(&inst, &crate::construct::sweep(&inst));
    let nested = distance(&inst, &nested(&inst, 8).unwrap());
    assert!(nested < 0.96 * sweep, "nested {nested}, sweep {sweep}");
}

#[test]
fn a_fleet_too_small_or_a_site_too_large_gives_no_plan() {
    let inst = instance(6, 300, 10, 20, 0.0);
    assert!(nested(&inst, 4).is_none());
    // Tasks of 1-3 against a capacity of 2: a site of 3 fits no robot.
    let inst = instance(6, 50, 400, 2, 0.0);
    assert!(nested(&inst, 4).is_none());
}

/// The plan for a fleet of exactly the robots it uses is the plan for a larger fleet; one
/// robot fewer gives none (the plan stops as soon as the routes built and the fewest the
/// sites left need are too many, never earlier).
#[test]
fn a_fleet_of_the_routes_it_needs_gets_the_same_plan_and_one_robot_fewer_none() {
    for (seed, bands) in [(7, 1), (8, 3), (9, 6)] {
        let plan = nested(&instance(seed, 600, 400, 20, 0.0), bands).unwrap();
        let used = plan.routes.len();
        let exact = nested(&instance(seed, 600, used, 20, 0.0), bands);
        assert_eq!(exact.map(|p| p.routes), Some(plan.routes));
        assert!(nested(&instance(seed, 600, used - 1, 20, 0.0), bands).is_none());
    }
}

#[test]
fn sites_on_one_ray_and_at_one_point_stay_crossing_free() {
    // 60 rays from the depot with three sites each, one of them twice: a ray's sites fit one
    // robot, and a wedge is never cut inside a ray.
    let mut sites = Vec::new();
    for k in 1..=60 {
        let (dx, dy) = ((k % 11) - 5, (k * 7 % 13) - 6);
        for m in 1..=3 {
            sites.push((dx * m * 40 + k, dy * m * 40, 1));
        }
        sites.push((dx * 80 + k, dy * 80, 1));
    }
    let text = format!(
        r#"{{"depot": {{"id": 0, "x": 0, "y": 0}}, "sites": [{}],
            "robots": [{{"count": 100, "capacity": 12}}]}}"#,
        crate::testdata::sites_json(&sites)
    );
    let inst = load_text(&text, "m.json", None, &Default::default()).unwrap();
    for bands in 1..=5 {
        let plan = nested(&inst, bands).unwrap();
        assert_sound(&inst, &plan);
    }
}

#[test]
fn extreme_coordinates_end_in_a_plan() {
    // Sites 4e9 units out, a few units apart: the rounding of the distances must not make two
    // moves of the tour improvement undo each other for ever.
    let sites: Vec<(i32, i32, u32)> = (0..200)
        .map(|k| {
            (
                2_000_000_000 - (k % 13) * 7,
                -2_000_000_000 + (k * 7 % 17) * 3,
                1,
            )
        })
        .collect();
    let text = format!(
        r#"{{"depot": {{"id": 0, "x": -2000000000, "y": 2000000000}}, "sites": [{}],
            "robots": [{{"count": 200, "capacity": 9}}]}}"#,
        crate::testdata::sites_json(&sites)
    );
    let inst = load_text(&text, "m.json", None, &Default::default()).unwrap();
    for bands in [1, 3, 8] {
        let plan = nested(&inst, bands).unwrap();
        let mut seen: Vec<usize> = plan.routes.iter().flat_map(|r| r.sites.clone()).collect();
        seen.sort_unstable();
        assert_eq!(seen, (1..=200).collect::<Vec<_>>());
    }
}

#[test]
fn the_cheapest_is_the_shortest_crossing_free_plan_of_the_numbers_of_bands() {
    // The first of equal lengths, as the numbers of bands come. Fixed fleets of 52 and 51
    // robots leave one number (8) and all numbers but 16 without a plan.
    for (seed, robots) in [(5, 400), (6, 400), (7, 52), (7, 51)] {
        let inst = instance(seed, 500, robots, 20, 0.0);
        let mut best: Option<(f64, Plan)> = None;
        for bands in NESTED_BANDS {
            let Some(plan) = nested(&inst, bands) else {
                continue;
            };
            let length = distance(&inst, &plan);
            if Report::new(&inst, &plan).crossings == Some(0)
                && best.as_ref().is_none_or(|b| length < b.0)
            {
                best = Some((length, plan));
            }
        }
        let cheapest = nested_cheapest(&inst);
        assert_eq!(
            cheapest.map(|p| p.routes),
            best.map(|b| b.1.routes),
            "seed {seed}"
        );
    }
}

#[test]
fn the_hull_kept_as_vertices_leave_is_the_hull_renewed() {
    // Sites at distinct points of a grid of 13 by 13 around the depot (many on one line), and
    // at random; the vertex farthest from the depot leaves, one after another.
    for (seed, grid) in [(1, true), (2, false), (3, true), (4, false)] {
        let mut rng = SplitMix64::new(seed);
        let sites: Vec<(i32, i32, u32)> = (0..130u64)
            .map(|k| (k * 37 + seed * 11) % 169)
            .filter(|&p| p != 84)
            .take(120)
            .map(|p| {
                let (x, y) = if grid {
                    ((p % 13) as i32 * 10 - 60, (p / 13) as i32 * 10 - 60)
                } else {
                    (rng.below(2001) as i32 - 1000, rng.below(2001) as i32 - 1000)
                };
                (x, y, 1)
            })
            .collect();
        let text = format!(
            r#"{{"depot": {{"id": 0, "x": 0, "y": 0}}, "sites": [{}],
                "robots": [{{"count": 9, "capacity": 100}}]}}"#,
            crate::testdata::sites_json(&sites)
        );
        let inst = load_text(&text, "m.json", None, &Default::default()).unwrap();
        let polar = Polar::new(&inst);
        let mut xy = polar.by_xy(&(1..=120).collect::<Vec<_>>());
        let mut hull = hull::KeptHull::default();
        let (mut kept, mut renewed) = (0, 0);
        let mut left = None;
        while xy.len() > 1 {
            if polar.renew_hull(&xy, &mut hull, left) {
                kept += 1;
            } else {
                renewed += 1;
            }
            assert!(
                polar.same_hull(&xy, &hull.vertices),
                "seed {seed}, {} sites left",
                xy.len() - 1
            );
            let Some(&q) = hull
                .vertices
                .iter()
                .max_by(|&&a, &&b| polar.radius[a].total_cmp(&polar.radius[b]).then(b.cmp(&a)))
            else {
                break;
            };
            xy.retain(|&s| s != q);
            left = Some(q);
        }
        assert!(kept > 60, "seed {seed}: {kept} kept, {renewed} renewed");
    }
}
