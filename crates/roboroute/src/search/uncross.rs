//! Crossing-free plans for `Crossings::Avoid` (the seed paper's non-intersecting routes).
//!
//! Two segments of different routes cross when they share a point other than the depot
//! (`geometry::segments_cross`, the measure of `plan::Report`). Three tools:
//! - `Guard`: makes the local search refuse any move that adds crossings between the routes it
//!   touches and the rest, so a local search started from a crossing-free plan stays crossing
//!   free while it lowers the cost;
//! - `untangle`: a greedy repair that, for the crossings of a plan, tries the moves that undo a
//!   crossing of two edges (both 2-opt* reconnections, which in the plane always shorten the
//!   two routes; relocating an end of either edge into the other route) and applies the one that
//!   removes most crossings at least cost, keeping every limit;
//! - `finish`: after the genetic search, untangles the cheapest plans found, improves them under
//!   the guard, and returns the cheapest crossing-free plan found (the sweep seed is one).

use super::Keeper;
use super::clock::Clock;
use super::data::{Data, Penalty};
use super::individual::Indiv;
use super::ls::Ls;
use super::rng::Rng;
use crate::geometry::{count_crossings, segments_cross};
use crate::model::{Instance, Point};

/// Crossings between the routes (site lists) on the plane.
pub(crate) fn count(inst: &Instance, routes: &[Vec<u32>]) -> usize {
    let pos = |i: usize| inst.nodes[i].pos.unwrap_or(Point::new(0.0, 0.0));
    let lines: Vec<Vec<Point>> = routes
        .iter()
        .filter(|r| !r.is_empty())
        .map(|r| {
            std::iter::once(0)
                .chain(r.iter().map(|&s| s as usize))
                .chain([0])
                .map(pos)
                .collect()
        })
        .collect();
    count_crossings(pos(0), &lines)
}

type Bbox = [f64; 4];

/// A repair: (change of crossings, change of cost, route a, its new sites, route b, its new sites).
type Candidate = (i64, i64, usize, Vec<u32>, usize, Vec<u32>);

fn overlap(a: &Bbox, b: &Bbox) -> bool {
    a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3]
}

/// Positions of the nodes (depot first).
#[derive(Clone, Debug)]
pub(crate) struct Geo {
    pos: Vec<Point>,
}

impl Geo {
    pub(crate) fn new(inst: &Instance) -> Option<Geo> {
        inst.has_positions().then(|| Geo {
            pos: inst
                .nodes
                .iter()
                .map(|n| n.pos.unwrap_or(Point::new(0.0, 0.0)))
                .collect(),
        })
    }

    /// Position of node `s`.
    #[inline]
    pub(crate) fn p(&self, s: u32) -> Point {
        self.pos[s as usize]
    }

    /// End points of segment `i` (0..=len) of the route depot-`r`-depot.
    #[inline]
    fn seg(&self, r: &[u32], i: usize) -> (Point, Point) {
        let a = if i == 0 { 0 } else { r[i - 1] };
        let b = if i == r.len() { 0 } else { r[i] };
        (self.p(a), self.p(b))
    }

    fn bbox(&self, r: &[u32]) -> Bbox {
        let d = self.pos[0];
        let mut b = [d.x, d.y, d.x, d.y];
        for &s in r {
            let p = self.p(s);
            b = [b[0].min(p.x), b[1].min(p.y), b[2].max(p.x), b[3].max(p.y)];
        }
        b
    }

    /// Crossings between two routes.
    pub(crate) fn pair(&self, a: &[u32], b: &[u32]) -> usize {
        if a.is_empty() || b.is_empty() || !overlap(&self.bbox(a), &self.bbox(b)) {
            return 0;
        }
        let bb = self.bbox(b);
        let depot = self.pos[0];
        let mut n = 0;
        for i in 0..=a.len() {
            let (p, q) = self.seg(a, i);
            if p == q {
                continue;
            }
            let sb = [p.x.min(q.x), p.y.min(q.y), p.x.max(q.x), p.y.max(q.y)];
            if !overlap(&sb, &bb) {
                continue;
            }
            for j in 0..=b.len() {
                let (r, s) = self.seg(b, j);
                if r == s
                    || r.x.max(s.x) < sb[0]
                    || r.x.min(s.x) > sb[2]
                    || r.y.max(s.y) < sb[1]
                    || r.y.min(s.y) > sb[3]
                {
                    continue;
                }
                n += segments_cross(p, q, r, s, depot) as usize;
            }
        }
        n
    }

    /// Crossings of routes `na` and `nb` (replacing routes `a` and `b` of `routes`) with each
    /// other and with the other routes.
    fn involving(&self, routes: &[Vec<u32>], a: usize, na: &[u32], b: usize, nb: &[u32]) -> usize {
        let bx = {
            let (x, y) = (self.bbox(na), self.bbox(nb));
            [
                x[0].min(y[0]),
                x[1].min(y[1]),
                x[2].max(y[2]),
                x[3].max(y[3]),
            ]
        };
        let mut n = if a != b { self.pair(na, nb) } else { 0 };
        for (k, r) in routes.iter().enumerate() {
            if k == a || k == b || r.is_empty() || !overlap(&self.bbox(r), &bx) {
                continue;
            }
            n += self.pair(na, r) + self.pair(nb, r);
        }
        n
    }
}

/// The local search's crossing guard: scratch buffers and positions.
pub(crate) struct Guard {
    geo: Geo,
    oa: Vec<u32>,
    ob: Vec<u32>,
    other: Vec<u32>,
}

impl Guard {
    pub(crate) fn new(geo: Geo) -> Self {
        Guard {
            geo,
            oa: Vec::new(),
            ob: Vec::new(),
            other: Vec::new(),
        }
    }
}

impl Ls<'_> {
    /// Whether rewriting route `a` as `ba` (and `b` as `bb`) adds no crossing.
    pub(crate) fn guard_allows(&mut self, a: usize, b: usize) -> bool {
        let Some(mut g) = self.guard.take() else {
            return true;
        };
        self.collect(a, &mut g.oa);
        if b != a {
            self.collect(b, &mut g.ob);
        } else {
            g.ob.clear();
        }
        let empty: [u32; 0] = [];
        let nb: &[u32] = if b != a { &self.bb } else { &empty };
        let na: &[u32] = &self.ba;
        let (mut old, mut new) = if b != a {
            (g.geo.pair(&g.oa, &g.ob), g.geo.pair(na, nb))
        } else {
            (0, 0)
        };
        let union = |x: Bbox, y: Bbox| {
            [
                x[0].min(y[0]),
                x[1].min(y[1]),
                x[2].max(y[2]),
                x[3].max(y[3]),
            ]
        };
        let bo = union(g.geo.bbox(&g.oa), g.geo.bbox(&g.ob));
        let bn = union(g.geo.bbox(na), g.geo.bbox(nb));
        for k in 0..self.routes.len() {
            if k == a || k == b || self.routes[k].sites == 0 {
                continue;
            }
            self.collect(k, &mut g.other);
            let bx = g.geo.bbox(&g.other);
            if overlap(&bx, &bo) {
                old += g.geo.pair(&g.oa, &g.other) + g.geo.pair(&g.ob, &g.other);
            }
            if overlap(&bx, &bn) {
                new += g.geo.pair(na, &g.other) + g.geo.pair(nb, &g.other);
            }
        }
        self.guard = Some(g);
        new <= old
    }
}

/// Whether route `r` in slot `k` keeps every limit (in the search's units).
fn keeps(data: &Data, k: usize, r: &[u32]) -> bool {
    let (mut dist, mut task, mut prev) = (0i64, 0.0, 0usize);
    for &s in r {
        dist += data.d(prev, s as usize);
        task += data.task[s as usize];
        prev = s as usize;
    }
    if r.is_empty() {
        return true;
    }
    dist += data.d(prev, 0);
    data.slots[k].excess(dist, task, r.len()).none()
}

fn objective(data: &Data, k: usize, r: &[u32]) -> i64 {
    if r.is_empty() {
        return 0;
    }
    let mut prev = 0usize;
    let mut dist = 0;
    for &s in r {
        dist += data.d(prev, s as usize);
        prev = s as usize;
    }
    data.slots[k].weight * (dist + data.d(prev, 0))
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

/// Greedy removal of crossings from feasible `routes` (one per slot), keeping every limit;
/// returns the crossings left. Stops early when `stop` says so.
pub(crate) fn untangle(
    geo: &Geo,
    data: &Data,
    routes: &mut [Vec<u32>],
    stop: &mut dyn FnMut() -> bool,
) -> usize {
    let n = data.sites();
    for _ in 0..4 * n + 10 {
        if stop() {
            break;
        }
        // Up to 12 crossings (route, segment, route, segment).
        let mut found = Vec::new();
        let boxes: Vec<Bbox> = routes.iter().map(|r| geo.bbox(r)).collect();
        'outer: for a in 0..routes.len() {
            for b in a + 1..routes.len() {
                if routes[a].is_empty() || routes[b].is_empty() || !overlap(&boxes[a], &boxes[b]) {
                    continue;
                }
                for i in 0..=routes[a].len() {
                    let (p, q) = geo.seg(&routes[a], i);
                    for j in 0..=routes[b].len() {
                        let (r, s) = geo.seg(&routes[b], j);
                        if p != q && r != s && segments_cross(p, q, r, s, geo.pos[0]) {
                            found.push((a, i, b, j));
                            if found.len() >= 12 {
                                break 'outer;
                            }
                        }
                    }
                }
            }
        }
        if found.is_empty() {
            return 0;
        }
        let mut best: Option<Candidate> = None;
        for &(a, i, b, j) in &found {
            let (ra, rb) = (&routes[a], &routes[b]);
            let old_x = geo.involving(routes, a, ra, b, rb) as i64;
            let old_c = objective(data, a, ra) + objective(data, b, rb);
            let mut cands: Vec<(Vec<u32>, Vec<u32>)> = Vec::new();
            cands.push(([&ra[..i], &rb[j..]].concat(), [&rb[..j], &ra[i..]].concat()));
            if data.symmetric {
                let rev = |v: &[u32]| v.iter().rev().copied().collect::<Vec<u32>>();
                cands.push((
                    [&ra[..i], &rev(&rb[..j])[..]].concat(),
                    [&rev(&ra[i..])[..], &rb[j..]].concat(),
                ));
            }
            for &e in [i.checked_sub(1), (i < ra.len()).then_some(i)]
                .iter()
                .flatten()
            {
                let s = ra[e];
                let na: Vec<u32> = ra.iter().copied().filter(|&x| x != s).collect();
                cands.push((na, insert_best(data, rb, s)));
            }
            for &e in [j.checked_sub(1), (j < rb.len()).then_some(j)]
                .iter()
                .flatten()
            {
                let s = rb[e];
                let nb: Vec<u32> = rb.iter().copied().filter(|&x| x != s).collect();
                cands.push((insert_best(data, ra, s), nb));
            }
            for (na, nb) in cands {
                if !keeps(data, a, &na) || !keeps(data, b, &nb) {
                    continue;
                }
                let dx = geo.involving(routes, a, &na, b, &nb) as i64 - old_x;
                if dx >= 0 {
                    continue;
                }
                let dc = objective(data, a, &na) + objective(data, b, &nb) - old_c;
                if best.as_ref().is_none_or(|bst| (dx, dc) < (bst.0, bst.1)) {
                    best = Some((dx, dc, a, na, b, nb));
                }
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

/// The solution to return under `Crossings::Avoid`: the cheapest crossing-free one after
/// untangling and guarded improvement of the best plans found.
pub(crate) fn finish(
    inst: &Instance,
    data: &Data,
    keep: &mut Keeper,
    clock: &mut Clock,
    makespan: bool,
    seed: u64,
) -> Option<Indiv> {
    let Some(geo) = Geo::new(inst) else {
        return keep.best.clone();
    };
    if keep
        .best
        .as_ref()
        .is_some_and(|b| count(inst, &b.routes) == 0)
    {
        return keep.best.clone();
    }
    let mut cands: Vec<Vec<Vec<u32>>> = Vec::new();
    cands.extend(keep.best.iter().map(|b| b.routes.clone()));
    cands.extend(keep.crossfree.iter().map(|b| b.routes.clone()));
    let mut rng = Rng::new(seed ^ 0x5eed);
    let mut ls = Ls::new(data, makespan);
    ls.guard = Some(Guard::new(geo.clone()));
    let strict: Penalty = data.initial_penalty().times(1e4);
    for mut routes in cands {
        let mut stop = || clock.out_of_time();
        let left = untangle(&geo, data, &mut routes, &mut stop);
        ls.load(&routes);
        ls.run(&mut rng, strict, &mut stop);
        let mut improved = Indiv::new(data, &strict, ls.export(), makespan);
        if !improved.cost.feasible {
            improved = Indiv::new(data, &strict, routes, makespan);
        }
        let _ = left;
        if improved.cost.feasible
            && keep
                .crossfree
                .as_ref()
                .is_none_or(|c| improved.cost.objective < c.cost.objective)
            && count(inst, &improved.routes) == 0
        {
            keep.crossfree = Some(improved);
        }
    }
    keep.crossfree.clone().or_else(|| keep.best.clone())
}
