//! Iterated local search by ruin and recreate, the search for large instances: each step
//! removes strings of sites from routes near a random site (SISR's adjacent string removal,
//! Christiaens and Vanden Berghe 2020, Section 3.1), reinserts them greedily at their cheapest
//! granular positions with blinks (Section 3.2), runs the granular local search only on what
//! changed (as FILO, Accorsi and Vigo 2021, does at scale), and accepts the result by simulated
//! annealing (SISR Section 4, a temperature falling geometrically over the budget).
//!
//! A step costs about the ruined area rather than the instance, so the search gets thousands of
//! steps a second where the genetic search gets tens of offspring on a thousand sites.

use super::clock::Clock;
use super::data::{Data, Penalty, adapt};
use super::hgs::Sink;
use super::individual::Indiv;
use super::ls::{EPS, Ls};
use super::rng::Rng;
use super::uncross::{Geo, Guard};
use crate::geometry::segments_cross;

/// Mean number of sites a ruin removes (SISR's c-bar).
const MEAN_REMOVED: f64 = 10.0;
/// Longest string removed from one route (SISR's L-max).
const MAX_STRING: usize = 10;
/// Probability of skipping an insertion position (SISR's blink rate).
const BLINK: usize = 100;
/// Start and final temperature, in mean edge costs of the start solution.
const T_START: f64 = 0.5;
const T_END: f64 = 0.005;
/// Steps between penalty updates, and the targeted fraction of feasible current solutions.
const PENALTY_EVERY: u64 = 100;
const TARGET_FEASIBLE: f64 = 0.5;

/// Runs the search from the best of `seeds` after a local search, until the clock says stop.
pub(crate) fn run(
    data: &Data,
    seeds: &[Vec<Vec<u32>>],
    clock: &mut Clock,
    sink: &mut dyn Sink,
    seed: u64,
) {
    let n = data.sites();
    if n == 0 || seeds.is_empty() {
        return;
    }
    let mut rng = Rng::new(seed);
    let mut ls = Ls::new(data, false);
    let pen = data.initial_penalty();
    let mut start: Option<(f64, Vec<Vec<u32>>)> = None;
    for s in seeds {
        if clock.out_of_time() {
            break;
        }
        ls.load(s);
        ls.run(&mut rng, pen, &mut || {
            clock.report(false);
            clock.out_of_time()
        });
        let total = ls.total();
        offer(data, &ls, sink, clock);
        if start.as_ref().is_none_or(|b| total < b.0) {
            start = Some((total, ls.export()));
        }
    }
    let Some((_, cur)) = start else { return };
    let mut step = Step::new(data, &mut ls, cur);
    anneal(&mut step, clock, sink, &mut rng, pen);
}

/// Runs the search from `start`, a crossing-free solution, keeping every accepted solution
/// crossing free: the local search runs under the crossing guard, and a step whose routes
/// cross others is undone.
pub(crate) fn run_crossfree(
    data: &Data,
    geo: &Geo,
    start: Vec<Vec<u32>>,
    clock: &mut Clock,
    sink: &mut dyn Sink,
    seed: u64,
) {
    if data.sites() == 0 {
        return;
    }
    let mut rng = Rng::new(seed ^ 0xc505_f4ee);
    let mut ls = Ls::new(data, false);
    ls.guard = Some(Guard::new(geo.clone()));
    let pen = data.initial_penalty();
    ls.set_penalty(pen);
    let mut step = Step::new(data, &mut ls, start);
    step.geo = Some(geo.clone());
    anneal(&mut step, clock, sink, &mut rng, pen);
}

/// Ruin and recreate steps from the step's current solution until the clock says stop, the
/// temperature falling over what is left of the budget; under the crossing guard, steps that
/// leave crossings between routes are undone.
fn anneal(
    step: &mut Step,
    clock: &mut Clock,
    sink: &mut dyn Sink,
    rng: &mut Rng,
    mut pen: Penalty,
) {
    let data = step.ls.d;
    let used = step.cur.iter().filter(|r| !r.is_empty()).count();
    let edge = step.cur_total / (data.sites() + used) as f64;
    let f0 = clock.fraction();
    let mut feasible = 0u64;
    let mut steps = 0u64;
    while !clock.done() {
        clock.iteration += 1;
        steps += 1;
        let f = ((clock.fraction() - f0) / (1.0 - f0).max(1e-9)).clamp(0.0, 1.0);
        let t = edge * T_START * (T_END / T_START).powf(f);
        // Accept when the new cost is below the current one plus T * (-ln U), U in (0, 1].
        let u = (rng.below(1 << 30) as f64 + 1.0) / (1u64 << 30) as f64;
        let bound = step.cur_total - t * u.ln();
        step.ruin(rng);
        step.recreate(rng);
        step.ls
            .run_from(rng, pen, false, &mut || clock.out_of_time());
        let total = step.ls.total();
        // Under the guard (crossing-free search), a step that leaves crossings is undone.
        if total < bound && step.ls.guard_crossings().is_none_or(|n| n == 0) {
            step.accept(total);
            offer(data, step.ls, sink, clock);
        } else {
            step.reject();
        }
        if step.ls.feasible() {
            feasible += 1;
        }
        if steps.is_multiple_of(PENALTY_EVERY) {
            let frac = feasible as f64 / PENALTY_EVERY as f64;
            let step_to = |w: f64| adapt(w, frac, TARGET_FEASIBLE).clamp(0.1, 1e6);
            pen = Penalty {
                energy: step_to(pen.energy),
                dist: step_to(pen.dist),
                sites: step_to(pen.sites),
            };
            step.ls.set_penalty(pen);
            step.cur_total = step.ls.total();
            feasible = 0;
        }
        clock.report(false);
    }
}

/// Offers the local search's current routes when they are feasible and the sink wants them.
fn offer(data: &Data, ls: &Ls, sink: &mut dyn Sink, clock: &mut Clock) {
    if !ls.feasible() {
        // An infeasible start is still worth keeping as a fallback.
        if sink.best_cost().is_none() {
            sink.offer(&Indiv::new(data, &ls.pen, ls.export(), false));
        }
        return;
    }
    if sink.wants(ls.total() + EPS) {
        let indiv = Indiv::new(data, &ls.pen, ls.export(), false);
        if sink.offer(&indiv) {
            clock.best = sink.best_cost();
        }
    }
}

/// The current solution and the scratch of one ruin-and-recreate step.
struct Step<'l, 'a> {
    ls: &'l mut Ls<'a>,
    /// The current (accepted) solution, per slot, and its penalised cost.
    cur: Vec<Vec<u32>>,
    cur_total: f64,
    /// Move counter before the step: routes modified after it changed in the step.
    mark: u64,
    removed: Vec<u32>,
    gone: Vec<bool>,
    ruined: Vec<u32>,
    buf: Vec<u32>,
    /// Mean number of sites per non-empty route, for string lengths.
    per_route: f64,
    /// With positions: insertions that add no crossing come first.
    geo: Option<Geo>,
    /// Bounding box of each route, with the route's `modified` stamp when computed.
    boxes: Vec<(u64, [f64; 4])>,
    /// Insertion candidates (cost, route, node before, node after).
    cands: Vec<(f64, usize, u32, u32)>,
}

impl<'l, 'a> Step<'l, 'a> {
    fn new(data: &Data, ls: &'l mut Ls<'a>, cur: Vec<Vec<u32>>) -> Self {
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
            boxes: vec![(u64::MAX, [0.0; 4]); data.slots.len()],
            cands: Vec::new(),
        }
    }

    /// Removes strings of sites from the routes nearest a random site (SISR).
    fn ruin(&mut self, rng: &mut Rng) {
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
    fn recreate(&mut self, rng: &mut Rng) {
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
            if let Some(e) = (0..ls.routes.len()).find(|&k| ls.routes[k].sites == 0) {
                consider(&mut cands, ls.routes[e].start, ls.routes[e].end);
            }
            if cands.is_empty() {
                // Every neighbour is out and no route is empty: try every position.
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

    /// Whether the segments a-s and s-b (in route `k`) cross a route other than `k`.
    fn insertion_crosses(&mut self, s: u32, k: usize, a: u32, b: u32) -> bool {
        let Some(geo) = self.geo.as_ref() else {
            return false;
        };
        let ls = &*self.ls;
        let (pa, ps, pb) = (geo.p(ls.site(a) as u32), geo.p(s), geo.p(ls.site(b) as u32));
        let depot = geo.p(0);
        let sb = [
            pa.x.min(ps.x).min(pb.x),
            pa.y.min(ps.y).min(pb.y),
            pa.x.max(ps.x).max(pb.x),
            pa.y.max(ps.y).max(pb.y),
        ];
        for j in 0..ls.routes.len() {
            let r = &ls.routes[j];
            if j == k || r.sites == 0 {
                continue;
            }
            if self.boxes[j].0 != r.modified {
                let mut bx = [depot.x, depot.y, depot.x, depot.y];
                let mut v = ls.nodes[r.start as usize].next;
                while v != r.end {
                    let p = geo.p(v);
                    bx = [
                        bx[0].min(p.x),
                        bx[1].min(p.y),
                        bx[2].max(p.x),
                        bx[3].max(p.y),
                    ];
                    v = ls.nodes[v as usize].next;
                }
                self.boxes[j] = (r.modified, bx);
            }
            let bx = self.boxes[j].1;
            if bx[0] > sb[2] || sb[0] > bx[2] || bx[1] > sb[3] || sb[1] > bx[3] {
                continue;
            }
            let mut u = r.start;
            while u != r.end {
                let w = ls.nodes[u as usize].next;
                let (pu, pw) = (geo.p(ls.site(u) as u32), geo.p(ls.site(w) as u32));
                if segments_cross(pa, ps, pu, pw, depot) || segments_cross(ps, pb, pu, pw, depot) {
                    return true;
                }
                u = w;
            }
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
    fn accept(&mut self, total: f64) {
        self.cur_total = total;
        for k in 0..self.cur.len() {
            if self.ls.routes[k].modified > self.mark {
                self.ls.collect(k, &mut self.cur[k]);
            }
        }
    }

    /// Restores the current solution's routes that the step changed.
    fn reject(&mut self) {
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

#[cfg(test)]
mod tests {
    use super::super::tests::{assert_valid, golden, instance, params};
    use super::super::{Crossings, Objective, run};
    use crate::model::{Convention, Id, Robot};
    use proptest::prelude::*;

    /// `n` sites on a pseudo-random pattern in the square [0, 100]^2.
    fn points(n: usize, salt: u64) -> Vec<(f64, f64, f64)> {
        (0..n as u64)
            .map(|i| {
                let h = (i + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ salt;
                (
                    (h % 1000) as f64 / 10.0,
                    (h / 1000 % 1000) as f64 / 10.0,
                    1.0 + (h / 1_000_000 % 9) as f64,
                )
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(6))]

        /// Plans of the iterated local search (100 sites and more) keep every limit of fixed,
        /// heterogeneous and unlimited fleets.
        #[test]
        fn plans_keep_every_limit(
            n in 100..130usize,
            salt in any::<u64>(),
            cap in 60.0..150.0f64,
            alpha in prop_oneof![Just(0.0), 0.0..0.2f64],
            max_sites in proptest::option::of(8..15usize),
            fixed in proptest::option::of(12..20usize),
            avoid in any::<bool>(),
            seed in 0..100u64,
        ) {
            let robots: Vec<Robot> = (0..fixed.unwrap_or(1)).map(|k| {
                let mut r = Robot::new(Id::Num(k as u64 + 1), cap + 150.0 * alpha + k as f64, alpha);
                r.max_sites = max_sites;
                r
            }).collect();
            let inst = instance(&points(n, salt), robots, fixed.is_none(), Convention::Exact);
            let cr = if avoid { Crossings::Avoid } else { Crossings::Allow };
            let plan = run(&inst, &params(seed, 60, cr, Objective::Energy), None, &mut |_| {});
            assert_valid(&inst, &plan);
            if fixed.is_none() {
                prop_assert!(plan.unassigned.is_empty());
                if avoid {
                    // The untangled sweep is crossing free, so the plan must be.
                    let r = crate::plan::Report::new(&inst, &plan);
                    prop_assert_eq!(r.crossings, Some(0));
                }
            }
        }
    }

    #[test]
    fn same_seed_and_iterations_give_the_same_plan() {
        let inst = instance(
            &points(120, 7),
            vec![Robot::new(Id::Num(1), 60.0, 0.0)],
            true,
            Convention::Rounded,
        );
        let p = params(3, 300, Crossings::Allow, Objective::Energy);
        let a = run(&inst, &p, None, &mut |_| {});
        assert_eq!(a, run(&inst, &p, None, &mut |_| {}));
        assert_valid(&inst, &a);
        let other = run(
            &inst,
            &params(4, 300, Crossings::Allow, Objective::Energy),
            None,
            &mut |_| {},
        );
        assert_valid(&inst, &other);
    }

    #[test]
    fn golden_e_n101_k8_with_eight_robots_reaches_815() {
        // 815 is the best-known cost (CVRPLIB).
        assert_eq!(golden("E-n101-k8", Some(8), 3000), 815.0);
    }
}
