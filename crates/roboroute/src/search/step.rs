//! One ruin-and-recreate step of the iterated local search (`ils`): SISR's adjacent string
//! removal (Christiaens and Vanden Berghe 2020, Section 3.1) around a random site, and greedy
//! reinsertion at the cheapest granular position with blinks (Section 3.2). With positions
//! (the crossing-free search) an insertion whose two new segments cross no other route is
//! preferred; on large instances a string is removed only where the route's shortcut over it
//! crosses no other route, and a site with no crossing-free insertion waits for the others.
//! The step keeps the current solution so that a rejected step can be undone.

use super::data::Data;
use super::ls::Ls;
use super::rng::Rng;
use super::uncross::{Cone, ConeIndex, Geo};

#[path = "step_cross.rs"]
mod cross;

/// Mean number of sites a ruin removes (SISR's c-bar).
const MEAN_REMOVED: f64 = 10.0;
/// Longest string removed from one route (SISR's L-max).
const MAX_STRING: usize = 10;
/// Probability of skipping an insertion position (SISR's blink rate).
const BLINK: usize = 100;
/// Least number of sites for which the crossing-free ruin removes a string only where the
/// route's shortcut over it (the segment that joins the string's two neighbours) crosses no
/// other route, in at most `RUIN_TRIES` draws before it leaves the route alone, and the
/// recreate lets a site with no crossing-free insertion wait (see `recreate`). Steps that leave
/// crossings are undone before their local search: on Ghent1 54% of all steps, 25% with the
/// two. The ten XXL instances gain (17.16% above the best-known costs at 60 s against 18.05%);
/// smaller ones, whose recreate mends many such shortcuts, do not (the A set at 2 s 2.54%
/// against 2.43%; docs/performance.md).
pub(super) const CLEAN_RUIN_FROM: usize = 2000;
const RUIN_TRIES: usize = 4;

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
    /// Removed sites that found no crossing-free insertion at their turn (see `recreate`).
    waiting: Vec<u32>,
    /// The last current solution that kept every limit, per slot, current for the routes
    /// modified up to move count `safe_mark` (see `keep_safe`).
    safe: Vec<Vec<u32>>,
    safe_mark: u64,
}

impl<'l, 'a> Step<'l, 'a> {
    pub(super) fn new(data: &Data, ls: &'l mut Ls<'a>, cur: Vec<Vec<u32>>) -> Self {
        ls.load(&cur);
        let used = cur.iter().filter(|r| !r.is_empty()).count().max(1);
        let cur_total = ls.total();
        let safe_mark = ls.moves;
        Step {
            ls,
            safe: cur.clone(),
            safe_mark,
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
            waiting: Vec::new(),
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
            let Some(from) = self.string_start(k, (lo, hi), l, rng) else {
                continue;
            };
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

    /// The first position of a string of `l` sites of route `k` (in `self.buf`) that starts from
    /// `lo..=hi`, drawn at random; with positions and `CLEAN_RUIN_FROM` sites, one whose
    /// shortcut crosses no other route, in at most `RUIN_TRIES` draws, or `None`.
    fn string_start(
        &mut self,
        k: usize,
        (lo, hi): (usize, usize),
        l: usize,
        rng: &mut Rng,
    ) -> Option<usize> {
        let mut draw = || lo + rng.below(hi - lo + 1);
        if self.geo.is_none() || self.ls.d.sites() < CLEAN_RUIN_FROM {
            return Some(draw());
        }
        for _ in 0..RUIN_TRIES {
            let from = draw();
            let r = &self.ls.routes[k];
            let a = if from == 0 {
                r.start
            } else {
                self.buf[from - 1]
            };
            let b = self.buf.get(from + l).copied().unwrap_or(r.end);
            // The shortcut a-b is the insertion of `a` itself between a and b, whose first
            // segment is a point.
            if !self.insertion_crosses(self.ls.site(a) as u32, k, a, b) {
                return Some(from);
            }
        }
        None
    }

    /// Reinserts the removed sites, each at its cheapest position next to a granular neighbour
    /// (or in an empty route), in one of SISR's orders. With positions and `CLEAN_RUIN_FROM`
    /// sites, a site with no crossing-free insertion at its turn waits until the others are in,
    /// whose new segments may give it one (on Ghent1, with the ruin's check, 25% of the steps
    /// are undone for crossings left against 30% without the wait).
    pub(super) fn recreate(&mut self, rng: &mut Rng) {
        let d = self.ls.d;
        let mut removed = std::mem::take(&mut self.removed);
        match rng.below(11) {
            0..=3 => rng.shuffle(&mut removed),
            4..=7 => removed.sort_by(|&a, &b| d.task[b as usize].total_cmp(&d.task[a as usize])),
            8..=9 => removed.sort_by_key(|&s| std::cmp::Reverse(d.d(0, s as usize))),
            _ => removed.sort_by_key(|&s| d.d(0, s as usize)),
        }
        let mut waiting = std::mem::take(&mut self.waiting);
        let may_wait = d.sites() >= CLEAN_RUIN_FROM;
        for &s in &removed {
            if !self.insert(s, rng, may_wait) {
                waiting.push(s);
            }
        }
        for &s in &waiting {
            self.insert(s, rng, false);
        }
        waiting.clear();
        self.waiting = waiting;
        removed.clear();
        self.removed = removed;
    }

    /// Inserts `s` at its best position (see `best_position`), unless `may_wait` and it has no
    /// crossing-free one; whether it inserted `s`.
    fn insert(&mut self, s: u32, rng: &mut Rng, may_wait: bool) -> bool {
        let (k, after, clean) = self.best_position(s, rng);
        if may_wait && !clean {
            return false;
        }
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
        true
    }

    /// The route and the node after which `s` is cheapest to insert; with positions, the
    /// cheapest insertion whose two new segments cross no other route, if any. The flag tells
    /// whether the insertion crosses no route (always, without positions).
    fn best_position(&mut self, s: u32, rng: &mut Rng) -> (usize, u32, bool) {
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
        let mut clean = true;
        if self.geo.is_some() {
            cands.sort_by(|x, y| x.0.total_cmp(&y.0));
            let free = cands
                .iter()
                .find(|c| !self.insertion_crosses(s, c.1, c.2, c.3));
            clean = free.is_some();
            pick = free.copied().or(pick);
        }
        self.cands = cands;
        pick.map_or((0, self.ls.routes[0].start, clean), |c| (c.1, c.2, clean))
    }

    /// Rewrites route `k` under a fresh move count, so that no cached SWAP* insertion of the
    /// route's earlier content passes for current; under the makespan objective the longest
    /// routes, which the local search's deltas read, follow.
    fn rewrite(&mut self, k: usize, seq: &[u32]) {
        self.ls.moves += 1;
        self.ls.rewrite(k, seq);
        self.ls.update_top();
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

    /// Takes the current solution, which keeps every limit, as the one `restore_safe` returns to.
    pub(super) fn keep_safe(&mut self) {
        for k in 0..self.cur.len() {
            if self.ls.routes[k].modified > self.safe_mark {
                self.safe[k].clone_from(&self.cur[k]);
            }
        }
        self.safe_mark = self.ls.moves;
    }

    /// Makes the solution of the last `keep_safe` the current one again.
    pub(super) fn restore_safe(&mut self) {
        for k in 0..self.cur.len() {
            if self.cur[k] != self.safe[k] {
                let r = self.safe[k].clone();
                self.rewrite(k, &r);
                self.cur[k] = r;
            }
        }
        self.cur_total = self.ls.total();
        self.safe_mark = self.ls.moves;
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
