//! The tour improvement of the nested routes (`nested`): 2-opt and Or-opt moves within each
//! route of a wedge, first improvement, taking only moves whose new segments cross no other
//! route of the wedge. `improve_tour` improves a tour alone; here the other routes fence it in
//! (`Fence`: their segments by the polar angles they cover, so that a new segment is tested
//! only against those that share a direction from the depot with it). Each route is improved
//! in local numbers, with its distances in a table (`TABLE_MAX`); in long routes Or-opt moves a
//! chain only next to the nearest sites of its ends (`Near`, the neighbour lists of Or-opt in
//! the manner of Bentley 1992, "Fast algorithms for geometric traveling salesman problems").

use crate::geometry::{Bbox, overlap, segment_box, segments_cross};
use crate::model::{Instance, Point};

/// Most passes of 2-opt and Or-opt over one tour.
const IMPROVE_ROUNDS: usize = 100;

/// Least gain of a move.
const EPS: f64 = 1e-9;

/// Improves each tour of `routes` by 2-opt (symmetric distances only) and Or-opt (chains of
/// 1-3 sites, direction kept), first improvement, taking only moves whose new segments cross
/// no other route of `routes`. Written here rather than with `improve_tour`, which knows
/// nothing of other routes: a peeled route's polar order zig-zags, and an improved tour
/// taken whole most often crosses the routes nested inside it.
pub(super) fn improve(pos: &[Point], angle: &[f64], inst: &Instance, routes: &mut [Vec<usize>]) {
    let symmetric = inst.dist.is_symmetric();
    let mut fence = Fence::new(pos, angle, routes);
    let mut table = Vec::new();
    for k in 0..routes.len() {
        fence.around(routes, k);
        // The tour in local numbers: 0 the depot, `i` the route's `i`-th site.
        let nodes: Vec<usize> = std::iter::once(0)
            .chain(routes[k].iter().copied())
            .collect();
        let clear = |a: usize, b: usize| fence.clear(nodes[a], nodes[b]);
        let m = nodes.len();
        let mut t: Vec<usize> = (0..m).chain([0]).collect();
        if m <= TABLE_MAX {
            // The route's distances in a table: a look-up instead of a square root, and its
            // own exact lower bound.
            table.clear();
            table.resize(m * m, 0.0);
            for a in 0..m {
                // Symmetric distances are computed once a pair (the same number either way).
                for b in if symmetric { a..m } else { 0..m } {
                    table[a * m + b] = inst.d(nodes[a], nodes[b]);
                    if symmetric {
                        table[b * m + a] = table[a * m + b];
                    }
                }
            }
            debug_assert!((0..m * m).all(|x| table[x] == inst.d(nodes[x / m], nodes[x % m])));
            let d = |a: usize, b: usize| table[a * m + b];
            improve_fenced(&mut t, (&d, &d), symmetric, &clear);
        } else {
            let d = |a: usize, b: usize| inst.d(nodes[a], nodes[b]);
            let lb = |a: usize, b: usize| inst.dist.lower_bound(nodes[a], nodes[b]);
            improve_fenced(&mut t, (&d, &lb), symmetric, &clear);
        }
        routes[k] = t[1..t.len() - 1].iter().map(|&a| nodes[a]).collect();
    }
}

/// Most nodes of a route (its sites and the depot) whose distances `improve` puts in a table
/// (8 bytes each: 18 MB at most).
const TABLE_MAX: usize = 1500;

/// 2-opt (symmetric distances only) and Or-opt on tour `t` in local numbers (0 the depot at
/// both ends, 1 to `t.len() - 2` the sites) until neither gains or `IMPROVE_ROUNDS` passes.
fn improve_fenced(
    t: &mut Vec<usize>,
    (d, lb): (&impl Fn(usize, usize) -> f64, &impl Fn(usize, usize) -> f64),
    symmetric: bool,
    clear: &impl Fn(usize, usize) -> bool,
) {
    let near = Near::new(t.len() - 2, d, symmetric);
    for _ in 0..IMPROVE_ROUNDS {
        let reversed = symmetric && two_opt(t, (d, lb), clear);
        if !or_opt(t, (d, lb), &near, clear) && !reversed {
            break;
        }
    }
}

/// Nearest sites of each site of a route kept for Or-opt's insertion points.
const OR_NEAR: usize = 10;

/// Fewest sites of a route for which Or-opt keeps to the nearest sites; in shorter routes it
/// tries every position (on Flanders1, 28 sites to a route, the lists cost more than they
/// saved: 1.09-1.53 s against 0.85-1.26 s for `solve --method nested`).
const NEAR_FROM: usize = 4 * OR_NEAR;

/// For each site of a tour in local numbers (1 to `sites`; 0 the depot), its `OR_NEAR` nearest
/// other sites in each direction: those it is nearest to be reached from (`into`) and to
/// reach (`out`, none where distances are symmetric: `into` serves both); none below
/// `NEAR_FROM` sites (`k` 0: every position is tried). Or-opt moves a chain only next to a
/// site near one of its ends, or next to the depot: a scan of every position was most of
/// `solve Flanders2.vrp --method nested`.
struct Near {
    k: usize,
    into: Vec<usize>,
    out: Option<Vec<usize>>,
}

impl Near {
    fn new(sites: usize, d: &impl Fn(usize, usize) -> f64, symmetric: bool) -> Near {
        let k = if sites < NEAR_FROM { 0 } else { OR_NEAR };
        let mut by: Vec<(f64, usize)> = Vec::with_capacity(sites);
        let mut list = |inward: bool| {
            let mut list = vec![0; (sites + 1) * k];
            for a in (1..=sites).filter(|_| k > 0) {
                by.clear();
                by.extend((1..=sites).filter(|&v| v != a).map(|v| {
                    let dist = if inward { d(v, a) } else { d(a, v) };
                    (dist, v)
                }));
                by.select_nth_unstable_by(k, |x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
                for (slot, &(_, v)) in list[a * k..(a + 1) * k].iter_mut().zip(&by) {
                    *slot = v;
                }
            }
            list
        };
        let into = list(true);
        let out = (!symmetric).then(|| list(false));
        Near { k, into, out }
    }

    /// The sites nearest to be reached from, or to reach, site `a`.
    fn of(&self, a: usize, inward: bool) -> &[usize] {
        let list = match &self.out {
            Some(out) if !inward => out,
            _ => &self.into,
        };
        &list[a * self.k..(a + 1) * self.k]
    }
}

/// Slack on polar angles, so that rounding never hides a segment that touches on one ray.
const ANGLE_SLACK: f64 = 1e-9;

/// A segment of another route: its ends, its bounding box and the polar angles it covers.
#[derive(Clone, Copy)]
struct Seg {
    p: Point,
    q: Point,
    bbox: Bbox,
    lo: f64,
    hi: f64,
}

/// The segments of the routes of a wedge other than the one improved. Two segments that cross
/// away from the depot share a direction from it, so in a wedge of less than half a turn the
/// segments a new segment may cross are those whose polar angles meet its own: ordered by
/// their least angle, they are found by a search instead of a scan (on Flanders2, 113 sites to
/// a route and up to 16 routes to a wedge, the scan was most of the construction). Wider
/// wedges, or a site at the depot's position, test every segment.
struct Fence<'a> {
    pos: &'a [Point],
    angle: &'a [f64],
    segs: Vec<Seg>,
    /// The widest range of angles of a segment.
    width: f64,
    angular: bool,
}

impl<'a> Fence<'a> {
    fn new(pos: &'a [Point], angle: &'a [f64], routes: &[Vec<usize>]) -> Self {
        let sites = || routes.iter().flatten().map(|&s| angle[s]);
        let span =
            sites().fold(f64::NEG_INFINITY, f64::max) - sites().fold(f64::INFINITY, f64::min);
        let at_depot = routes.iter().flatten().any(|&s| pos[s] == pos[0]);
        Fence {
            pos,
            angle,
            segs: Vec::new(),
            width: 0.0,
            angular: span + 2.0 * ANGLE_SLACK < std::f64::consts::PI && !at_depot,
        }
    }

    /// The polar angles segment `a`-`b` covers (a leg covers its site's; `None` for the depot
    /// alone).
    fn range(&self, a: usize, b: usize) -> Option<(f64, f64)> {
        match (a == 0, b == 0) {
            (true, true) => None,
            (true, false) => Some((self.angle[b], self.angle[b])),
            (false, true) => Some((self.angle[a], self.angle[a])),
            _ => Some((
                self.angle[a].min(self.angle[b]),
                self.angle[a].max(self.angle[b]),
            )),
        }
    }

    /// The segments of every route of `routes` but route `k`.
    fn around(&mut self, routes: &[Vec<usize>], k: usize) {
        self.segs.clear();
        for (j, r) in routes.iter().enumerate() {
            if j == k {
                continue;
            }
            for w in closed(r).windows(2) {
                let (p, q) = (self.pos[w[0]], self.pos[w[1]]);
                // The depot alone crosses nothing (crossings at the depot do not count).
                let Some((lo, hi)) = self.range(w[0], w[1]) else {
                    continue;
                };
                self.segs.push(Seg {
                    p,
                    q,
                    bbox: segment_box(p, q),
                    lo,
                    hi,
                });
            }
        }
        self.segs.sort_by(|x, y| x.lo.total_cmp(&y.lo));
        self.width = self.segs.iter().map(|g| g.hi - g.lo).fold(0.0, f64::max);
    }

    /// Whether segment `a`-`b` crosses none of the segments.
    fn clear(&self, a: usize, b: usize) -> bool {
        let (p, q) = (self.pos[a], self.pos[b]);
        let s = segment_box(p, q);
        let depot = self.pos[0];
        let meets = |g: &Seg| overlap(&g.bbox, &s) && segments_cross(p, q, g.p, g.q, depot);
        if !self.angular {
            return !self.segs.iter().any(meets);
        }
        let Some((lo, hi)) = self.range(a, b) else {
            return true;
        };
        let from = self
            .segs
            .partition_point(|g| g.lo < lo - self.width - ANGLE_SLACK);
        !self.segs[from..]
            .iter()
            .take_while(|g| g.lo <= hi + ANGLE_SLACK)
            .any(|g| g.hi >= lo - ANGLE_SLACK && meets(g))
    }

    /// `clear` by testing every segment (for the tests).
    #[cfg(test)]
    fn clear_scan(&self, a: usize, b: usize) -> bool {
        let (p, q) = (self.pos[a], self.pos[b]);
        !self
            .segs
            .iter()
            .any(|g| segments_cross(p, q, g.p, g.q, self.pos[0]))
    }
}

/// Route `r` closed at the depot: the depot, its sites, the depot.
pub(super) fn closed(r: &[usize]) -> Vec<usize> {
    std::iter::once(0)
        .chain(r.iter().copied())
        .chain([0])
        .collect()
}

/// One pass of 2-opt over `t` (the depot at both ends), first improvement, under `clear` for
/// the two new segments; whether it gained. `lb` is a lower bound on `d` without a square root
/// (`Distances::lower_bound`): a move whose bound cannot gain is skipped unpriced, the same
/// moves as pricing every one (`solve Flanders2.vrp --method nested`, 30,000 sites, about 117 to
/// a route: 3.1 s against 4.9 s, the same plan).
fn two_opt(
    t: &mut [usize],
    (d, lb): (&impl Fn(usize, usize) -> f64, &impl Fn(usize, usize) -> f64),
    clear: &impl Fn(usize, usize) -> bool,
) -> bool {
    let mut gained = false;
    let m = t.len();
    // The tour's edge lengths, kept up to date after each move (distances may come from
    // coordinates, a square root each).
    let mut edge = edges(t, d);
    for i in 0..m.saturating_sub(3) {
        for j in i + 2..m - 1 {
            if lb(t[i], t[j]) + lb(t[i + 1], t[j + 1]) - edge[i] - edge[j] >= -EPS {
                continue;
            }
            let delta = d(t[i], t[j]) + d(t[i + 1], t[j + 1]) - edge[i] - edge[j];
            if delta < -EPS && clear(t[i], t[j]) && clear(t[i + 1], t[j + 1]) {
                t[i + 1..=j].reverse();
                // The edges inside the reversed stretch keep their lengths, bit for bit
                // (2-opt runs on symmetric distances only); the two new ones are priced.
                edge[i + 1..j].reverse();
                edge[i] = d(t[i], t[i + 1]);
                edge[j] = d(t[j], t[j + 1]);
                debug_assert_eq!(edge, edges(t, d));
                gained = true;
            }
        }
    }
    gained
}

/// The lengths of the edges of tour `t`, from each stop to the next.
fn edges(t: &[usize], d: &impl Fn(usize, usize) -> f64) -> Vec<f64> {
    t.windows(2).map(|w| d(w[0], w[1])).collect()
}

/// One pass of Or-opt over `t` (a tour in local numbers, the depot 0 at both ends): chains of
/// 1-3 sites moved elsewhere, direction kept, first improvement, under `clear` for the three
/// new segments; whether it gained. A chain `f`..`l` goes only after a site of `near`'s
/// `into` list of `f`, before one of the `out` list of `l`, or next to the depot (anywhere in
/// short routes). `lb` as for `two_opt`.
fn or_opt(
    t: &mut Vec<usize>,
    (d, lb): (&impl Fn(usize, usize) -> f64, &impl Fn(usize, usize) -> f64),
    near: &Near,
    clear: &impl Fn(usize, usize) -> bool,
) -> bool {
    let mut gained = false;
    let mut edge = edges(t, d);
    // The place of each site in `t`, for the nearest sites' edges.
    let mut at = vec![0; t.len() - 1];
    let place = |t: &[usize], at: &mut [usize]| {
        for (p, &a) in t.iter().enumerate().take(t.len() - 1).skip(1) {
            at[a] = p;
        }
    };
    place(t, &mut at);
    // The edges `t[p]`-`t[p + 1]` a chain may go into: every one in short routes.
    let mut cands: Vec<usize> = (0..t.len() - 1).collect();
    for len in 1..=3 {
        let mut i = 1;
        while i + len < t.len() {
            let (a, f, l, b) = (t[i - 1], t[i], t[i + len - 1], t[i + len]);
            let cut = edge[i - 1] + edge[i + len - 1] - d(a, b);
            // Whether the chain's shortcut a-b crosses nothing, asked once per chain.
            let mut shortcut: Option<bool> = None;
            if near.k > 0 {
                cands.clear();
                cands.extend(near.of(f, true).iter().map(|&x| at[x]));
                cands.extend(near.of(l, false).iter().map(|&y| at[y] - 1));
                cands.extend([0, t.len() - 2]);
            }
            // One try per chain position and pass: with rounding at extreme coordinates two
            // moves could each seem to gain and undo each other.
            for &p in &cands {
                if p + 1 >= i && p < i + len {
                    continue;
                }
                let (x, y) = (t[p], t[p + 1]);
                if lb(x, f) + lb(l, y) - edge[p] - cut >= -EPS {
                    continue;
                }
                let delta = d(x, f) + d(l, y) - edge[p] - cut;
                if delta < -EPS
                    && *shortcut.get_or_insert_with(|| clear(a, b))
                    && clear(x, f)
                    && clear(l, y)
                {
                    let chain: Vec<usize> = t.drain(i..i + len).collect();
                    let to = if p < i { p + 1 } else { p + 1 - len };
                    t.splice(to..to, chain);
                    edge = edges(t, d);
                    place(t, &mut at);
                    gained = true;
                    break;
                }
            }
            i += 1;
        }
    }
    gained
}

#[cfg(test)]
#[path = "fenced_tour_tests.rs"]
mod tests;
