//! Tests of the search's distances: dense matrices as narrow as their entries allow, equal to
//! the distances from coordinates or from the instance's matrix in each direction.

use super::*;
use crate::model::{Convention, Id, Robot};

/// Which kind of distances `Data` keeps for `n` sites on a grid of `spread` units, and
/// whether they equal the distances from coordinates.
fn kind(n: usize, spread: f64, conv: Convention) -> &'static str {
    let pts: Vec<(f64, f64, f64)> = (0..n)
        .map(|i| {
            let (a, b) = ((i * 7919 % 1009) as f64, (i * 104729 % 1013) as f64);
            (a * spread / 1009.0, b * spread / 1013.0, 1.0)
        })
        .collect();
    let robot = Robot::new(Id::Num(1), 1e9, 0.0);
    let inst = crate::search::tests::instance(&pts, vec![robot], true, conv);
    let data = Data::new(&inst, 1, 0);
    let Distances::Euclidean { pos, .. } = &inst.dist else {
        unreachable!()
    };
    let coords = Dist::Coords {
        pos: pos.clone(),
        scale: data.scale,
        rounded: conv == Convention::Rounded,
    };
    for i in 0..data.nodes {
        for j in (0..data.nodes).step_by(7) {
            assert_eq!(data.d(i, j), coords.get(i, j), "{i} {j}");
        }
    }
    name(&data.dist)
}

/// The name of the kind of `dist`.
fn name(dist: &Dist) -> &'static str {
    match dist {
        Dist::Dense { .. } => "dense64",
        Dist::Dense32 { .. } => "dense32",
        Dist::Coords { .. } => "coords",
    }
}

#[test]
fn matrices_are_as_narrow_as_their_entries_allow_and_equal_the_coordinates() {
    assert_eq!(kind(50, 1000.0, Convention::Rounded), "dense32");
    assert_eq!(kind(900, 1000.0, Convention::Rounded), "dense32");
    assert_eq!(kind(1200, 1000.0, Convention::Rounded), "coords");
    assert_eq!(kind(50, 1000.0, Convention::Exact), "dense32");
    // Entries beyond 32 bits: 64-bit entries up to `DENSE_MAX` nodes, coordinates beyond.
    assert_eq!(kind(50, 3e9, Convention::Rounded), "dense64");
    assert_eq!(kind(900, 3e9, Convention::Rounded), "coords");
}

#[test]
fn asymmetric_matrices_keep_each_direction_in_32_and_64_bits() {
    let pts: Vec<(f64, f64, f64)> = (0..9).map(|i| (i as f64, 0.0, 1.0)).collect();
    let robot = Robot::new(Id::Num(1), 1e9, 0.0);
    let mut inst = crate::search::tests::instance(&pts, vec![robot], true, Convention::Exact);
    let n = inst.nodes.len();
    for (big, want) in [(1.0, "dense32"), (1e10, "dense64")] {
        let d: Vec<f64> = (0..n * n)
            .map(|k| (k / n * 31 + k % n * 7) as f64 * big)
            .collect();
        inst.dist = Distances::Matrix { n, d: d.clone() };
        let data = Data::new(&inst, 1, 0);
        for (k, v) in d.iter().enumerate() {
            let want = (v * data.scale).round() as i64;
            assert_eq!(data.d(k / n, k % n), want, "entry {k}");
        }
        assert_eq!(name(&data.dist), want);
    }
}

#[test]
fn slots_are_alike_for_an_unlimited_fleet_and_for_identical_robots_only() {
    let pts = [(10.0, 10.0, 1.0), (20.0, 30.0, 2.0), (40.0, 5.0, 1.0)];
    let robot = |id: u64, cap: f64| Robot::new(Id::Num(id), cap, 0.1);
    let alike = |robots: Vec<Robot>, unlimited: bool| {
        let slots = if unlimited { 3 } else { robots.len() };
        let inst = crate::search::tests::instance(&pts, robots, unlimited, Convention::Exact);
        Data::new(&inst, slots, 2).alike
    };
    assert!(alike(vec![robot(1, 50.0)], true));
    assert!(alike(vec![robot(1, 50.0), robot(2, 50.0)], false));
    assert!(!alike(vec![robot(1, 50.0), robot(2, 60.0)], false));
    let mut slow = robot(2, 50.0);
    slow.travel_energy_rate = 0.2;
    assert!(!alike(vec![robot(1, 50.0), slow], false));
    let mut short = robot(2, 50.0);
    short.max_sites = Some(2);
    assert!(!alike(vec![robot(1, 50.0), short], false));
}

#[test]
fn scales_keep_fixed_point_distances_inside_the_range() {
    // Fractions: the largest power of ten up to 10^6 under `MAX_FIXED`.
    assert_eq!(scale_for(10.0, false), 1e6);
    assert_eq!(scale_for(3e9, false), 100.0);
    assert_eq!(scale_for(0.5, false), 1e6);
    // Tiny spans (degrees, kilometres): finer, up to 10^6 units.
    assert_eq!(scale_for(0.002, false), 1e8);
    assert_eq!(scale_for(2e-9, false), 1e14);
    // Integers are exact below `MAX_FIXED`; above it, a power of ten below 1.
    assert_eq!(scale_for(3e9, true), 1.0);
    assert_eq!(scale_for(5e14, true), 1e-3);
    assert_eq!(scale_for(5e14, false), 1e-3);
    for spread in [1e13, 1e18, 1e21] {
        let pts: Vec<(f64, f64, f64)> = (0..20)
            .map(|i| {
                (
                    (i * 37 % 20) as f64 * spread / 20.0,
                    i as f64 * spread / 20.0,
                    1.0,
                )
            })
            .collect();
        let robot = Robot::new(Id::Num(1), 1e9, 0.0);
        let inst = crate::search::tests::instance(&pts, vec![robot], true, Convention::Rounded);
        let data = Data::new(&inst, 1, 0);
        assert!(data.scale < 1.0, "{spread}");
        for i in 0..data.nodes {
            for j in 0..data.nodes {
                let want = inst.d(i, j) * data.scale;
                let got = data.d(i, j) as f64;
                assert!(
                    got <= MAX_FIXED && (got - want).abs() <= 1.0,
                    "{spread} {i} {j}"
                );
            }
        }
    }
}

#[test]
fn without_positions_the_angles_come_from_the_distances() {
    // Sites about a depot at (50, 50); the same instance as a matrix without positions.
    let pts: Vec<(f64, f64, f64)> = (0..60)
        .map(|i| ((i * 7919 % 1009) as f64, (i * 104729 % 1013) as f64, 1.0))
        .collect();
    let robot = Robot::new(Id::Num(1), 1e9, 0.0);
    let inst = crate::search::tests::instance(&pts, vec![robot], true, Convention::Exact);
    let n = inst.nodes.len();
    let mut bare = inst.clone();
    bare.dist = Distances::Matrix {
        n,
        d: (0..n * n).map(|k| inst.d(k / n, k % n)).collect(),
    };
    bare.nodes.iter_mut().for_each(|v| v.pos = None);
    let (given, found) = (Data::new(&inst, 1, 0).angle, Data::new(&bare, 1, 0).angle);
    // The picture is the plane's turned, and maybe mirrored: the turn from site 1 to each site
    // is the same, or the same the other way, up to the angles' rounding (65536 to a turn).
    let turn = |a: &[i32], i: usize| (a[i] - a[1]).rem_euclid(65536);
    let close = |x: i32, y: i32| (x - y).rem_euclid(65536).min((y - x).rem_euclid(65536)) <= 2;
    let same = (2..n).all(|i| close(turn(&found, i), turn(&given, i)));
    let mirrored = (2..n).all(|i| close(turn(&found, i), (65536 - turn(&given, i)) % 65536));
    assert!(same || mirrored, "{given:?}\n{found:?}");
}
