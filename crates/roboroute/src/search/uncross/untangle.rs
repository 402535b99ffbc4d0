//! Greedy removal of crossings between routes (the seed paper's non-intersecting routes).
//!
//! For crossings of two edges (route `a`, edge `i`; route `b`, edge `j`) it tries the moves that
//! undo them: both 2-opt* reconnections (which in the plane always shorten the two routes),
//! relocating an end of either edge to its cheapest position in the other route, and swapping
//! an end of one edge with an end of the other. It applies the move of least cost increase per
//! crossing removed, and repeats until no crossing is left or no move removes one. The
//! crossings come from one sweep of the plan, then are kept up to date for the two routes each
//! move rewrites (`Tangle`).
//!
//! `untangle` keeps every limit; `untangle_with` a penalty lets moves break limits at the price
//! of `Slot::cost`, for a guarded local search under strict penalties to restore them.

use super::super::data::{Data, Penalty};
use super::{Bbox, Geo};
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

/// A crossing: (route, edge, other route, its edge).
type Crossing = (usize, usize, usize, usize);

/// Every crossing of a plan, kept up to date while the untangling rewrites two routes at a
/// time: only the crossings of the two rewritten routes are counted again (against each route
/// whose box meets theirs), not the whole plan swept again, which on 10,000 sites and a few
/// hundred crossings took most of a repair.
pub(super) struct Tangle {
    all: Vec<Crossing>,
    boxes: Vec<Bbox>,
}

impl Tangle {
    /// The crossings of `routes`, from the sweep of `geometry::for_each_crossing` rather than a
    /// comparison of every pair of routes: on 20,000 sites and 829 sector-shaped routes, whose
    /// boxes all hold the depot, the pairs took 3.5 s for a plan without a crossing.
    pub(super) fn new(geo: &Geo, routes: &[Vec<u32>]) -> Self {
        // Segment `i` of a route joins its points `i` and `i + 1`, as `Geo::seg`'s edge `i`.
        let lines: Vec<Vec<Point>> = routes
            .iter()
            .map(|r| {
                let mut line = Vec::new();
                geo.polyline(r, &mut line);
                line
            })
            .collect();
        let mut all = Vec::new();
        for_each_crossing(geo.pos[0], &lines, |(ra, i), (rb, j)| {
            all.push((ra, i, rb, j))
        });
        let boxes = routes.iter().map(|r| geo.bbox(r)).collect();
        Tangle { all, boxes }
    }

    /// Number of crossings.
    pub(super) fn len(&self) -> usize {
        self.all.len()
    }

    /// Up to `FOUND_MAX` crossings, looking at route pairs from route `from` on (of `m`) so
    /// that successive steps see different crossings: the first in the order of (the route met
    /// first in the rotated order, the other route, edge, edge).
    pub(super) fn first(&self, from: usize, m: usize) -> Vec<Crossing> {
        let rot = |r: usize| (r + m - from) % m;
        let key = |&(ra, i, rb, j): &Crossing| {
            if rot(ra) < rot(rb) {
                (rot(ra), rb, i, j, ra)
            } else {
                (rot(rb), ra, j, i, rb)
            }
        };
        let mut keys: Vec<_> = self.all.iter().map(key).collect();
        if keys.len() > FOUND_MAX {
            keys.select_nth_unstable(FOUND_MAX);
            keys.truncate(FOUND_MAX);
        }
        keys.sort_unstable();
        keys.into_iter()
            .map(|(_, b, i, j, a)| (a, i, b, j))
            .collect()
    }

    /// Crossings of route `a` or route `b` (with each other or with any other route).
    fn touching(&self, a: usize, b: usize) -> usize {
        let on = |r: usize| r == a || r == b;
        self.all.iter().filter(|c| on(c.0) || on(c.2)).count()
    }

    /// Counts again the crossings of routes `a` and `b`, rewritten in `routes`.
    fn update(&mut self, geo: &Geo, routes: &[Vec<u32>], a: usize, b: usize) {
        let on = |r: usize| r == a || r == b;
        self.all.retain(|c| !on(c.0) && !on(c.2));
        for r in [a, b] {
            self.boxes[r] = geo.bbox(&routes[r]);
        }
        // The moves of the untangling rewrite two different routes.
        debug_assert_ne!(a, b);
        for (r, done) in [(a, None), (b, Some(a))] {
            for k in 0..routes.len() {
                // The crossings of `a` and `b` are counted with `a`'s.
                if k == r || Some(k) == done || routes[r].is_empty() || routes[k].is_empty() {
                    continue;
                }
                if super::overlap(&self.boxes[r], &self.boxes[k]) {
                    let all = &mut self.all;
                    geo.each_crossing(&routes[r], &routes[k], |i, j| all.push((r, i, k, j)));
                }
            }
        }
        debug_assert_eq!(
            self.sorted(),
            Tangle::new(geo, routes).sorted(),
            "the untangling's crossings"
        );
    }

    /// The crossings in a canonical order (the route of lower index first), for checks.
    fn sorted(&self) -> Vec<Crossing> {
        let mut v: Vec<Crossing> = self
            .all
            .iter()
            .map(|&(a, i, b, j)| if a < b { (a, i, b, j) } else { (b, j, a, i) })
            .collect();
        v.sort_unstable();
        v
    }
}

/// Up to `FOUND_MAX` crossings of `routes`, from route `from` on (see `Tangle::first`).
#[cfg(test)]
pub(super) fn crossings(geo: &Geo, routes: &[Vec<u32>], from: usize) -> Vec<Crossing> {
    Tangle::new(geo, routes).first(from, routes.len())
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
    let mut tangle = Tangle::new(geo, routes);
    for step in 0..4 * n + 10 {
        if stop() {
            break;
        }
        let found = tangle.first(step % routes.len().max(1), routes.len());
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
            let old_x = tangle.touching(a, b) as i64;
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
        tangle.update(geo, routes, a, b);
    }
    tangle.len()
}
