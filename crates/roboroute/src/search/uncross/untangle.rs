//! Greedy removal of crossings between routes (the seed paper's non-intersecting routes).
//!
//! For crossings of two edges (route `a`, edge `i`; route `b`, edge `j`) it tries the moves that
//! undo them: both 2-opt* reconnections (which in the plane always shorten the two routes),
//! relocating an end of either edge to its cheapest position in the other route, and swapping
//! an end of one edge with an end of the other. It applies the move of least cost increase per
//! crossing removed, and repeats until no crossing is left or no move removes one.
//!
//! `untangle` keeps every limit; `untangle_with` a penalty lets moves break limits at the price
//! of `Slot::cost`, for a guarded local search under strict penalties to restore them.

use super::super::data::{Data, Penalty};
use super::Geo;
use crate::geometry::for_each_crossing;
use crate::model::Point;

/// Crossings looked at per step.
const FOUND_MAX: usize = 24;

/// A repair: (cost per crossing removed, change of crossings, route a, its new sites, route b,
/// its new sites).
type Candidate = (f64, i64, usize, Vec<u32>, usize, Vec<u32>);

/// A move before its crossings are counted: (lower bound of its score, change of cost, route
/// a, its new sites, route b, its new sites).
type Priced = (f64, f64, usize, Vec<u32>, usize, Vec<u32>);

/// Distance and task energy of route `r`.
fn measure(data: &Data, r: &[u32]) -> (i64, f64) {
    let (mut dist, mut task, mut prev) = (0i64, 0.0, 0usize);
    for &s in r {
        dist += data.d(prev, s as usize);
        task += data.task[s as usize];
        prev = s as usize;
    }
    if r.is_empty() {
        return (0, 0.0);
    }
    (dist + data.d(prev, 0), task)
}

/// Cost of route `r` in slot `k`: its objective term, or `None` when it breaks a limit and no
/// penalty is given; with a penalty, the penalised cost.
fn cost(data: &Data, pen: Option<&Penalty>, k: usize, r: &[u32]) -> Option<f64> {
    if r.is_empty() {
        return Some(0.0);
    }
    let (dist, task) = measure(data, r);
    let slot = &data.slots[k];
    match pen {
        Some(p) => Some(slot.cost(p, dist, task, r.len())),
        None => slot
            .excess(dist, task, r.len())
            .none()
            .then_some((slot.weight * dist) as f64),
    }
}

/// Cheapest insertion of `s` into `r`.
fn insert_best(data: &Data, r: &[u32], s: u32) -> Vec<u32> {
    let mut best = (i64::MAX, 0);
    for i in 0..=r.len() {
        let a = if i == 0 { 0 } else { r[i - 1] as usize };
        let b = r.get(i).map_or(0, |&x| x as usize);
        let g = data.d(a, s as usize) + data.d(s as usize, b) - data.d(a, b);
        if g < best.0 {
            best = (g, i);
        }
    }
    let mut out = r.to_vec();
    out.insert(best.1, s);
    out
}

/// Up to `FOUND_MAX` crossings (route, edge, route, edge), looking at route pairs from route
/// `from` on so that successive steps see different crossings: the first in the order of (the
/// route met first in the rotated order, the other route, edge, edge).
///
/// The crossings come from the sweep of `geometry::for_each_crossing`, not from comparing every
/// pair of routes: on 20,000 sites and 829 sector-shaped routes, whose boxes all hold the depot,
/// the pairs took 3.5 s for a plan without a crossing.
pub(super) fn crossings(
    geo: &Geo,
    routes: &[Vec<u32>],
    from: usize,
) -> Vec<(usize, usize, usize, usize)> {
    let m = routes.len();
    // Segment `i` of a route joins its points `i` and `i + 1`, as `Geo::seg`'s edge `i`.
    let lines: Vec<Vec<Point>> = routes
        .iter()
        .map(|r| {
            (0..=r.len())
                .map(|i| geo.seg(r, i).0)
                .chain([geo.pos[0]])
                .collect()
        })
        .collect();
    let rot = |r: usize| (r + m - from) % m;
    // (rotated index of the route met first, that route, its edge, the other route, its edge)
    let mut found: Vec<(usize, usize, usize, usize, usize)> = Vec::new();
    for_each_crossing(geo.pos[0], &lines, |(ra, i), (rb, j)| {
        found.push(if rot(ra) < rot(rb) {
            (rot(ra), ra, i, rb, j)
        } else {
            (rot(rb), rb, j, ra, i)
        });
    });
    found.sort_unstable_by_key(|&(ra, _, i, b, j)| (ra, b, i, j));
    found.truncate(FOUND_MAX);
    found
        .into_iter()
        .map(|(_, a, i, b, j)| (a, i, b, j))
        .collect()
}

/// The moves that undo the crossing of edge `i` of `ra` and edge `j` of `rb`.
fn moves(data: &Data, ra: &[u32], i: usize, rb: &[u32], j: usize) -> Vec<(Vec<u32>, Vec<u32>)> {
    let mut cands: Vec<(Vec<u32>, Vec<u32>)> = Vec::new();
    cands.push(([&ra[..i], &rb[j..]].concat(), [&rb[..j], &ra[i..]].concat()));
    if data.symmetric {
        let rev = |v: &[u32]| v.iter().rev().copied().collect::<Vec<u32>>();
        cands.push((
            [&ra[..i], &rev(&rb[..j])[..]].concat(),
            [&rev(&ra[i..])[..], &rb[j..]].concat(),
        ));
    }
    let ends_a: Vec<usize> = [i.checked_sub(1), (i < ra.len()).then_some(i)]
        .into_iter()
        .flatten()
        .collect();
    let ends_b: Vec<usize> = [j.checked_sub(1), (j < rb.len()).then_some(j)]
        .into_iter()
        .flatten()
        .collect();
    for &e in &ends_a {
        let s = ra[e];
        let na: Vec<u32> = ra.iter().copied().filter(|&x| x != s).collect();
        cands.push((na, insert_best(data, rb, s)));
    }
    for &f in &ends_b {
        let s = rb[f];
        let nb: Vec<u32> = rb.iter().copied().filter(|&x| x != s).collect();
        cands.push((insert_best(data, ra, s), nb));
    }
    for &e in &ends_a {
        for &f in &ends_b {
            let (mut na, mut nb) = (ra.to_vec(), rb.to_vec());
            std::mem::swap(&mut na[e], &mut nb[f]);
            cands.push((na, nb));
        }
    }
    cands
}

/// Greedy removal of crossings from feasible `routes` (one per slot), keeping every limit;
/// returns the crossings left. Stops early when `stop` says so.
pub(crate) fn untangle(
    geo: &Geo,
    data: &Data,
    routes: &mut [Vec<u32>],
    stop: &mut dyn FnMut() -> bool,
) -> usize {
    untangle_with(geo, data, routes, None, stop)
}

/// `untangle`, with limits kept (`pen` is `None`) or penalised by `pen`.
pub(crate) fn untangle_with(
    geo: &Geo,
    data: &Data,
    routes: &mut [Vec<u32>],
    pen: Option<&Penalty>,
    stop: &mut dyn FnMut() -> bool,
) -> usize {
    let n = data.sites();
    for step in 0..4 * n + 10 {
        if stop() {
            break;
        }
        let found = crossings(geo, routes, step % routes.len().max(1));
        if found.is_empty() {
            return 0;
        }
        // Every move with its cost change; the crossings (the dear part) are counted only for
        // moves whose cost change could still beat the best score (a move removes at most the
        // crossings its two routes have).
        let mut cands: Vec<Priced> = Vec::new();
        for &(a, i, b, j) in &found {
            let (ra, rb) = (&routes[a], &routes[b]);
            let (Some(ca), Some(cb)) = (cost(data, pen, a, ra), cost(data, pen, b, rb)) else {
                continue;
            };
            let old_x = geo.involving(routes, a, ra, b, rb) as i64;
            for (na, nb) in moves(data, ra, i, rb, j) {
                let (Some(na_c), Some(nb_c)) = (cost(data, pen, a, &na), cost(data, pen, b, &nb))
                else {
                    continue;
                };
                let dc = na_c + nb_c - ca - cb;
                let bound = if dc < 0.0 { dc } else { dc / old_x as f64 };
                cands.push((bound, dc, a, na, b, nb));
            }
        }
        cands.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut best: Option<Candidate> = None;
        for (bound, dc, a, na, b, nb) in cands {
            if best.as_ref().is_some_and(|bst| bound >= bst.0) {
                break;
            }
            let (mut dx, changes) = geo.prepare((&routes[a], &na), (&routes[b], &nb));
            for (k, r) in routes.iter().enumerate() {
                if k != a && k != b {
                    dx += geo.against(&changes, r);
                }
            }
            if dx >= 0 {
                continue;
            }
            let score = dc / (-dx) as f64;
            if best.as_ref().is_none_or(|bst| (score, dx) < (bst.0, bst.1)) {
                best = Some((score, dx, a, na, b, nb));
            }
        }
        let Some((_, _, a, na, b, nb)) = best else {
            break;
        };
        routes[a] = na;
        routes[b] = nb;
    }
    let mut left = 0;
    for a in 0..routes.len() {
        for b in a + 1..routes.len() {
            left += geo.pair(&routes[a], &routes[b]);
        }
    }
    left
}
