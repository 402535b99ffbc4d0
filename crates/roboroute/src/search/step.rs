//! One ruin-and-recreate step of the iterated local search (`ils`): SISR's adjacent string
//! removal (Christiaens and Vanden Berghe 2020, Section 3.1) around a random site, and greedy
//! reinsertion at the cheapest granular position with blinks (Section 3.2). With positions
//! (the crossing-free search) an insertion whose two new segments cross no other route is
//! preferred. The step keeps the current solution so that a rejected step can be undone.

use super::data::Data;
use super::ls::Ls;
use super::rng::Rng;
use super::uncross::{Cone, ConeIndex, Geo};
use crate::geometry::segments_cross;
use crate::model::Point;

/// Mean number of sites a ruin removes (SISR's c-bar).
const MEAN_REMOVED: f64 = 10.0;
/// Longest string removed from one route (SISR's L-max).
const MAX_STRING: usize = 10;
/// Probability of skipping an insertion position (SISR's blink rate).
const BLINK: usize = 100;
/// Least number of routes for which the crossing-free recreate finds the routes an insertion
/// may cross from an index of their cones rather than by testing every route's box: on Ghent1
/// (600 routes) 38266 steps in 55 s against 37213, on X-n401-k29 (29 routes) 1-2% slower.
const INDEX_FROM: usize = 64;

/// An insertion's two new segments a-s-b: their points, box and cone.
struct Insertion {
    points: [Point; 3],
    bbox: [f64; 4],
    cone: Cone,
}

impl Insertion {
    /// The insertion of `s` between the sites (or depot) `a` and `b`; `scratch` for the cone.
    fn new(geo: &Geo, [a, s, b]: [u32; 3], scratch: &mut Vec<f64>) -> Self {
        let (pa, ps, pb) = (geo.p(a), geo.p(s), geo.p(b));
        let cone = geo.cone_of([a, s, b].into_iter(), scratch);
        Insertion {
            points: [pa, ps, pb],
            bbox: [
                pa.x.min(ps.x).min(pb.x),
                pa.y.min(ps.y).min(pb.y),
                pa.x.max(ps.x).max(pb.x),
                pa.y.max(ps.y).max(pb.y),
            ],
            cone,
        }
    }
}

/// The current solution and the scratch of one ruin-and-recreate step.
pub(super) struct Step<'l, 'a> {
    pub(super) ls: &'l mut Ls<'a>,
    /// The current (accepted) solution, per slot, and its penalised cost.
    pub(super) cur: Vec<Vec<u32>>,
    pub(super) cur_total: f64,
    /// Move counter before the step: routes modified after it changed in the step.
    mark: u64,
    removed: Vec<u32>,
    gone: Vec<bool>,
    ruined: Vec<u32>,
    buf: Vec<u32>,
    /// Mean number of sites per non-empty route, for string lengths.
    per_route: f64,
    /// With positions: insertions that add no crossing come first.
    pub(super) geo: Option<Geo>,
    /// Bounding box and cone (around the depot) of each route, with the route's `modified` stamp when
    /// computed.
    boxes: Vec<(u64, [f64; 4], Cone)>,
    /// The routes by their cones (as in `boxes`), with `INDEX_FROM` routes or more; `boxes` and
    /// the index are current for the changes up to move count `seen`.
    index: ConeIndex,
    seen: u64,
    /// Scratch of the index's answers.
    meeting: Vec<u32>,
    /// Scratch of the cones.
    angles: Vec<f64>,
    /// Insertion candidates (cost, route, node before, node after).
    cands: Vec<(f64, usize, u32, u32)>,
}

impl<'l, 'a> Step<'l, 'a> {
    pub(super) fn new(data: &Data, ls: &'l mut Ls<'a>, cur: Vec<Vec<u32>>) -> Self {
        ls.load(&cur);
        let used = cur.iter().filter(|r| !r.is_empty()).count().max(1);
        let cur_total = ls.total();
        Step {
            ls,
            cur,
            cur_total,
            mark: 0,
            removed: Vec::new(),
            gone: vec![false; data.nodes],
            ruined: Vec::new(),
            buf: Vec::new(),
            per_route: data.sites() as f64 / used as f64,
            geo: None,
            boxes: vec![(u64::MAX, [0.0; 4], Cone::Empty); data.slots.len()],
            index: ConeIndex::new(data.slots.len(), data.slots.len().clamp(16, 1024)),
            seen: 0,
            meeting: Vec::new(),
            angles: Vec::new(),
            cands: Vec::new(),
        }
    }

    /// Removes strings of sites from the routes nearest a random site (SISR).
    pub(super) fn ruin(&mut self, rng: &mut Rng) {
        let d = self.ls.d;
        self.mark = self.ls.moves;
        self.ls.moves += 1;
        self.removed.clear();
        self.ruined.clear();
        let l_max = (MAX_STRING as f64).min(self.per_route).max(1.0);
        let k_max = (4.0 * MEAN_REMOVED / (1.0 + l_max) - 1.0).max(1.0);
        let strings = 1 + rng.below(k_max as usize);
        let c = 1 + rng.below(d.sites()) as u32;
        let near = &d.near[c as usize];
        for i in 0..=near.len() {
            if self.ruined.len() >= strings {
                break;
            }
            let v = if i == 0 { c } else { near[i - 1] };
            if self.gone[v as usize] {
                continue;
            }
            let k = self.ls.nodes[v as usize].route;
            if self.ruined.contains(&k) {
                continue;
            }
            self.ruined.push(k);
            let k = k as usize;
            self.ls.collect(k, &mut self.buf);
            let len = self.buf.len();
            let l = 1 + rng.below((l_max as usize).min(len));
            let at = self.ls.nodes[v as usize].pos as usize - 1;
            // A string of `l` sites containing position `at`.
            let lo = at.saturating_sub(l - 1);
            let hi = at.min(len - l);
            let from = lo + rng.below(hi - lo + 1);
            for &s in &self.buf[from..from + l] {
                self.gone[s as usize] = true;
                self.removed.push(s);
            }
            self.buf.drain(from..from + l);
            let buf = std::mem::take(&mut self.buf);
            self.rewrite(k, &buf);
            self.buf = buf;
        }
    }

    /// Reinserts the removed sites, each at its cheapest position next to a granular neighbour
    /// (or in an empty route), in one of SISR's orders.
    pub(super) fn recreate(&mut self, rng: &mut Rng) {
        let d = self.ls.d;
        let mut removed = std::mem::take(&mut self.removed);
        match rng.below(11) {
            0..=3 => rng.shuffle(&mut removed),
            4..=7 => removed.sort_by(|&a, &b| d.task[b as usize].total_cmp(&d.task[a as usize])),
            8..=9 => removed.sort_by_key(|&s| std::cmp::Reverse(d.d(0, s as usize))),
            _ => removed.sort_by_key(|&s| d.d(0, s as usize)),
        }
        for &s in &removed {
            let (k, after) = self.best_position(s, rng);
            self.ls.collect(k, &mut self.buf);
            let at = if self.ls.is_depot(after) {
                0
            } else {
                self.ls.nodes[after as usize].pos as usize
            };
            self.buf.insert(at, s);
            self.gone[s as usize] = false;
            let buf = std::mem::take(&mut self.buf);
            self.rewrite(k, &buf);
            self.buf = buf;
        }
        removed.clear();
        self.removed = removed;
    }

    /// The route and the node after which `s` is cheapest to insert; with positions, the
    /// cheapest insertion whose two new segments cross no other route, if any.
    fn best_position(&mut self, s: u32, rng: &mut Rng) -> (usize, u32) {
        let mut cands = std::mem::take(&mut self.cands);
        cands.clear();
        let empty = self.ls.first_empty();
        {
            let ls = &*self.ls;
            let d = ls.d;
            let consider = |cands: &mut Vec<(f64, usize, u32, u32)>, a: u32, b: u32| {
                let k = ls.nodes[a as usize].route as usize;
                let r = &ls.routes[k];
                let (sa, sb) = (ls.site(a), ls.site(b));
                let dist = r.dist + d.d(sa, s as usize) + d.d(s as usize, sb) - d.d(sa, sb);
                let task = r.task + d.task[s as usize];
                let cost = d.slots[k].cost(&ls.pen, dist, task, r.sites + 1) - r.pcost;
                cands.push((cost, k, a, b));
            };
            for &v in &d.near[s as usize] {
                if self.gone[v as usize] || rng.below(BLINK) == 0 {
                    continue;
                }
                let nd = ls.nodes[v as usize];
                consider(&mut cands, nd.prev, v);
                consider(&mut cands, v, nd.next);
            }
            if let Some(e) = empty {
                consider(&mut cands, ls.routes[e].start, ls.routes[e].end);
            }
            if cands.is_empty() {
                // Every neighbour is out and no empty route may open: try every position.
                for k in 0..ls.routes.len() {
                    let mut a = ls.routes[k].start;
                    while a != ls.routes[k].end {
                        let b = ls.nodes[a as usize].next;
                        consider(&mut cands, a, b);
                        a = b;
                    }
                }
            }
        }
        let cheapest = |c: &[(f64, usize, u32, u32)]| {
            c.iter()
                .copied()
                .fold(None, |m: Option<(f64, usize, u32, u32)>, x| match m {
                    Some(m) if m.0 <= x.0 => Some(m),
                    _ => Some(x),
                })
        };
        let mut pick = cheapest(&cands);
        if self.geo.is_some() {
            cands.sort_by(|x, y| x.0.total_cmp(&y.0));
            if let Some(&c) = cands
                .iter()
                .find(|c| !self.insertion_crosses(s, c.1, c.2, c.3))
            {
                pick = Some(c);
            }
        }
        self.cands = cands;
        pick.map_or((0, self.ls.routes[0].start), |c| (c.1, c.2))
    }

    /// Whether the segments a-s and s-b (in route `k`) cross a route other than `k`. With many
    /// routes (`INDEX_FROM`), tested only against those whose cones meet the insertion's (debug
    /// builds also test every other route and check that none is crossed).
    fn insertion_crosses(&mut self, s: u32, k: usize, a: u32, b: u32) -> bool {
        let Some(geo) = self.geo.as_ref() else {
            return false;
        };
        let ls = &*self.ls;
        // Boxes and cones (and, with many routes, the index) of the routes changed since the
        // last test.
        let indexed = ls.routes.len() >= INDEX_FROM;
        for j in ls.changed_since(self.seen) {
            let r = &ls.routes[j];
            if self.boxes[j].0 == r.modified {
                continue;
            }
            let depot = geo.p(0);
            let mut bx = [depot.x, depot.y, depot.x, depot.y];
            let sites = std::iter::successors(Some(ls.nodes[r.start as usize].next), |&v| {
                Some(ls.nodes[v as usize].next)
            })
            .take_while(|&v| v != r.end)
            .inspect(|&v| {
                let p = geo.p(v);
                bx = [
                    bx[0].min(p.x),
                    bx[1].min(p.y),
                    bx[2].max(p.x),
                    bx[3].max(p.y),
                ];
            });
            let own = geo.cone_of(sites, &mut self.angles);
            self.boxes[j] = (r.modified, bx, own);
            if indexed {
                self.index.set(j, own);
            }
        }
        self.seen = ls.moves;
        let ends = [ls.site(a) as u32, s, ls.site(b) as u32];
        let ins = Insertion::new(geo, ends, &mut self.angles);
        let mut meeting = std::mem::take(&mut self.meeting);
        let every = |step: &Self| (0..ls.routes.len()).any(|j| step.route_crossed(j, k, &ins));
        let crosses = if indexed && self.index.candidates(&ins.cone, &mut meeting) {
            let hit = meeting
                .iter()
                .any(|&j| self.route_crossed(j as usize, k, &ins));
            debug_assert!(
                hit || !every(self),
                "an insertion crosses a route whose cone it misses"
            );
            hit
        } else {
            every(self)
        };
        self.meeting = meeting;
        crosses
    }

    /// Whether insertion `ins` into route `k` crosses route `j` (another route, non-empty).
    fn route_crossed(&self, j: usize, k: usize, ins: &Insertion) -> bool {
        let ls = &*self.ls;
        let r = &ls.routes[j];
        if j == k || r.sites == 0 {
            return false;
        }
        let (stamp, bx, cone) = &self.boxes[j];
        debug_assert_eq!(*stamp, r.modified, "a stale box");
        let sb = &ins.bbox;
        if bx[0] > sb[2] || sb[0] > bx[2] || bx[1] > sb[3] || sb[1] > bx[3] {
            return false;
        }
        // Disjoint cones meet only at the depot (see `uncross::cone`); debug builds check it.
        let apart = !ins.cone.meets(cone);
        if apart && !cfg!(debug_assertions) {
            return false;
        }
        let Some(geo) = self.geo.as_ref() else {
            return false;
        };
        let [pa, ps, pb] = ins.points;
        let depot = geo.p(0);
        let mut u = r.start;
        while u != r.end {
            let w = ls.nodes[u as usize].next;
            let (pu, pw) = (geo.p(ls.site(u) as u32), geo.p(ls.site(w) as u32));
            if segments_cross(pa, ps, pu, pw, depot) || segments_cross(ps, pb, pu, pw, depot) {
                debug_assert!(!apart, "an insertion crosses a route whose cone it misses");
                return true;
            }
            u = w;
        }
        false
    }

    /// Rewrites route `k` under a fresh move count, so that no cached SWAP* insertion of the
    /// route's earlier content passes for current.
    fn rewrite(&mut self, k: usize, seq: &[u32]) {
        self.ls.moves += 1;
        self.ls.rewrite(k, seq);
    }

    /// Keeps the step's routes as the current solution.
    pub(super) fn accept(&mut self, total: f64) {
        self.cur_total = total;
        for k in 0..self.cur.len() {
            if self.ls.routes[k].modified > self.mark {
                self.ls.collect(k, &mut self.cur[k]);
            }
        }
    }

    /// Restores the current solution's routes that the step changed.
    pub(super) fn reject(&mut self) {
        for k in 0..self.cur.len() {
            if self.ls.routes[k].modified > self.mark {
                let r = std::mem::take(&mut self.cur[k]);
                self.rewrite(k, &r);
                self.cur[k] = r;
            }
        }
        debug_assert!((self.ls.total() - self.cur_total).abs() <= 1e-6 * self.cur_total.max(1.0));
    }
}
