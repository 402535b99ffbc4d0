//! Tests of the fenced tour improvement: the fence by angles, 2-opt and Or-opt under it, the
//! nearest sites Or-opt keeps to in long routes, and the table of a route's distances.

use super::*;

/// The depot and three sites at the corners of a square, toured along both diagonals.
const SQUARE: [(f64, f64); 4] = [(0.0, 0.0), (0.0, 10.0), (10.0, 0.0), (10.0, 10.0)];

fn d(a: usize, b: usize) -> f64 {
    let (p, q) = (SQUARE[a], SQUARE[b]);
    (p.0 - q.0).hypot(p.1 - q.1)
}

#[test]
fn the_fence_by_angles_answers_as_a_scan_of_every_segment() {
    // Sites in a wedge of 2.5 radians around a depot at (5, 5), some on one ray, cut into
    // routes of three to seven sites.
    let mut next = crate::testdata::draws(3);
    let depot = Point::new(5.0, 5.0);
    let mut pos = vec![depot];
    for k in 0..60 {
        let a = if k % 10 == 0 { 0.7 } else { 0.3 + 2.5 * next() };
        let r = 1.0 + 20.0 * next();
        pos.push(Point::new(depot.x + r * a.cos(), depot.y + r * a.sin()));
    }
    let angle: Vec<f64> = pos
        .iter()
        .map(|&p| crate::geometry::polar_angle(depot, p))
        .collect();
    let mut routes = Vec::new();
    let mut s = 1;
    while s < pos.len() {
        let len = (3 + (next() * 5.0) as usize).min(pos.len() - s);
        routes.push((s..s + len).collect::<Vec<usize>>());
        s += len;
    }
    let mut fence = Fence::new(&pos, &angle, &routes);
    assert!(fence.angular);
    let (mut crossing, mut free) = (0, 0);
    for k in 0..routes.len() {
        fence.around(&routes, k);
        for a in 0..pos.len() {
            for b in 0..pos.len() {
                let want = fence.clear_scan(a, b);
                assert_eq!(fence.clear(a, b), want, "route {k}, segment {a}-{b}");
                if want { free += 1 } else { crossing += 1 }
            }
        }
    }
    assert!(
        crossing > 1000 && free > 40,
        "{crossing} crossing, {free} free"
    );
}

#[test]
fn two_opt_untangles_a_tour_unless_a_new_segment_is_fenced() {
    let mut t = vec![0, 1, 2, 3, 0];
    assert!(two_opt(&mut t, (&d, &d), &|_, _| true));
    assert_eq!(t, [0, 1, 3, 2, 0]);
    let mut t = vec![0, 1, 2, 3, 0];
    assert!(!two_opt(&mut t, (&d, &d), &|a, b| (a, b) != (1, 3)));
    assert_eq!(t, [0, 1, 2, 3, 0]);
}

#[test]
fn or_opt_moves_a_site_unless_a_new_segment_is_fenced() {
    let mut t = vec![0, 1, 2, 3, 0];
    assert!(or_opt(
        &mut t,
        (&d, &d),
        &Near::new(3, &d, true),
        &|_, _| true
    ));
    // Site 1 moved to the end: the square's perimeter, the other way round.
    assert_eq!(t, [0, 2, 3, 1, 0]);
    assert_eq!(t.windows(2).map(|w| d(w[0], w[1])).sum::<f64>(), 40.0);
    let mut t = vec![0, 1, 2, 3, 0];
    assert!(!or_opt(
        &mut t,
        (&d, &d),
        &Near::new(3, &d, true),
        &|_, _| false
    ));
    assert_eq!(t, [0, 1, 2, 3, 0]);
}

/// 80 random points (the depot first) and their distances.
fn random_points(seed: u64) -> impl Fn(usize, usize) -> f64 {
    let mut next = crate::testdata::draws(seed);
    let pts: Vec<(f64, f64)> = (0..80).map(|_| (100.0 * next(), 100.0 * next())).collect();
    move |a, b| (pts[a].0 - pts[b].0).hypot(pts[a].1 - pts[b].1)
}

#[test]
fn the_nearest_sites_are_the_nearest_in_each_direction() {
    // Asymmetric: reaching a site costs its number more.
    let sym = random_points(5);
    let d = |a: usize, b: usize| sym(a, b) + b as f64;
    let near = Near::new(60, &d, false);
    assert_eq!(near.k, OR_NEAR);
    for a in 1..=60 {
        let mut others: Vec<usize> = (1..=60).filter(|&v| v != a).collect();
        for (inward, key) in [(true, 0), (false, 1)] {
            let dist = |v: usize| if key == 0 { d(v, a) } else { d(a, v) };
            others.sort_by(|&x, &y| dist(x).total_cmp(&dist(y)).then(x.cmp(&y)));
            let mut got = near.of(a, inward).to_vec();
            got.sort_by(|&x, &y| dist(x).total_cmp(&dist(y)).then(x.cmp(&y)));
            assert_eq!(got, others[..OR_NEAR], "site {a}, inward {inward}");
        }
    }
    assert_eq!(
        Near::new(NEAR_FROM - 1, &d, false).k,
        0,
        "short routes try every position"
    );
    // With symmetric distances one list serves both directions.
    let (one, two) = (Near::new(60, &sym, true), Near::new(60, &sym, false));
    assert!(one.out.is_none());
    for a in 1..=60 {
        for inward in [true, false] {
            assert_eq!(one.of(a, inward), two.of(a, inward), "site {a}");
        }
    }
}

#[test]
fn or_opt_on_the_nearest_sites_shortens_a_long_tour_and_keeps_its_sites() {
    let d = random_points(9);
    let len = |t: &[usize]| t.windows(2).map(|w| d(w[0], w[1])).sum::<f64>();
    let mut t: Vec<usize> = std::iter::once(0).chain(1..80).chain([0]).collect();
    let before = len(&t);
    let near = Near::new(79, &d, true);
    let mut passes = 0;
    while or_opt(&mut t, (&d, &d), &near, &|_, _| true) {
        passes += 1;
        assert!(passes < 100);
    }
    assert!(len(&t) < 0.6 * before, "{} against {before}", len(&t));
    let mut sites = t[1..t.len() - 1].to_vec();
    sites.sort_unstable();
    assert_eq!(sites, (1..80).collect::<Vec<_>>());
    assert_eq!((t[0], t[t.len() - 1]), (0, 0));
}

#[test]
fn the_table_of_distances_and_the_lower_bound_give_the_same_tour() {
    // The lower bound only skips moves that cannot gain: with the exact distances as their
    // own bound, or with a bound of minus infinity, the tour is the same.
    let d = random_points(11);
    let none = |_: usize, _: usize| f64::NEG_INFINITY;
    let fence = |a: usize, b: usize| !(a + b).is_multiple_of(7);
    let start: Vec<usize> = std::iter::once(0).chain(1..80).chain([0]).collect();
    let (mut t1, mut t2) = (start.clone(), start);
    improve_fenced(&mut t1, (&d, &d), true, &fence);
    improve_fenced(&mut t2, (&d, &none), true, &fence);
    assert_eq!(t1, t2);
}
