//! Property tests of the search on instances given by a distance matrix alone, as an `EXPLICIT`
//! `.vrp` or a VROOM problem of matrices gives them: no positions, so the polar angles of SWAP*
//! and of the genetic search come from FastMap (`geometry::fastmap`), and the distances are
//! asymmetric (one-way surcharges). Plans keep every limit under both crossings settings and
//! both objectives, and the same seed and iteration limit give the same plan.

use super::*;

/// A matrix-only instance: the plane distances between the depot (50, 50) and the sites `pts`
/// (x, y, task energy), each arc `k` lengthened by `surcharge[k % len]` of itself (one-way).
fn matrix_instance(pts: &[(f64, f64, f64)], surcharge: &[f64], fleet: Fleet) -> Instance {
    let all: Vec<(f64, f64, f64)> = std::iter::once((50.0, 50.0, 0.0))
        .chain(pts.iter().copied())
        .collect();
    let n = all.len();
    let d = (0..n * n)
        .map(|k| {
            let (a, b) = (all[k / n], all[k % n]);
            let plane = ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
            (plane * (1.0 + surcharge[k % surcharge.len()])).round()
        })
        .collect();
    let nodes = all
        .iter()
        .enumerate()
        .map(|(i, &(_, _, t))| Node {
            id: Id::Num(i as u64),
            pos: None,
            task_energy: t,
        })
        .collect();
    Instance {
        name: "matrix".into(),
        nodes,
        fleet,
        dist: Distances::Matrix { n, d },
        excluded: vec![],
        network: None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn plans_of_matrix_instances_keep_every_limit_and_repeat(
        pts in proptest::collection::vec((0.0..100.0f64, 0.0..100.0f64, 1.0..10.0f64), 2..30),
        surcharge in proptest::collection::vec(prop_oneof![Just(0.0), 0.0..0.6f64], 1..40),
        cap in 10.0..40.0f64,
        alpha in prop_oneof![Just(0.0), 0.0..0.2f64],
        max_sites in proptest::option::of(2..6usize),
        fixed in proptest::option::of(2..6usize),
        avoid in any::<bool>(),
        makespan in any::<bool>(),
        seed in 0..1000u64,
    ) {
        let mut inst = matrix_instance(&pts, &surcharge, Fleet::unlimited(Robot::new(Id::Num(1), 1.0, 0.0)));
        // Every robot can serve any one site alone, so no site is screened out.
        let trip = (1..inst.nodes.len())
            .map(|i| inst.d(0, i) + inst.d(i, 0))
            .fold(0.0, f64::max);
        let robot = |k: u64| {
            let mut r = Robot::new(Id::Num(k), cap + alpha * trip, alpha);
            r.max_sites = max_sites;
            r.max_distance = Some(trip.max(1.0) * 3.0);
            r
        };
        inst.fleet = match fixed {
            Some(m) => Fleet::fixed((1..=m as u64).map(robot).collect()),
            None => Fleet::unlimited(robot(1)),
        };
        prop_assert!(!inst.has_positions());
        let cr = if avoid { Crossings::Avoid } else { Crossings::Allow };
        let ob = if makespan { Objective::Makespan } else { Objective::Energy };
        let plan = run(&inst, &params(seed, 40, cr, ob), None, &mut |_| {});
        assert_valid(&inst, &plan);
        if fixed.is_none() {
            prop_assert!(plan.unassigned.is_empty(), "an unlimited fleet serves every site");
        }
        let again = run(&inst, &params(seed, 40, cr, ob), None, &mut |_| {});
        prop_assert_eq!(again, plan);
    }
}
