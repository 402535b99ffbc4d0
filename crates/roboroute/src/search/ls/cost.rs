//! The cost side of the local search: the change of penalised cost of a move on one or two
//! routes, evaluated in O(1) from the routes' new (distance, task energy, sites), with the
//! makespan term (the three longest routes kept), and the pruning tests that skip moves that
//! surely do not improve (HGS-CVRP's, Vidal 2022, Section 4); and the recomputation of every
//! route's cached data that debug builds run after each move.

use super::super::individual::MAKESPAN_WEIGHT;
use super::Ls;

impl Ls<'_> {
    /// Checks every route's cached data against a recomputation (debug builds, tests).
    pub(crate) fn check(&self) {
        for (k, r) in self.routes.iter().enumerate() {
            let seq = self.route_sites(k);
            assert_eq!(seq.len(), r.sites, "route {k} length");
            let mut prev = 0usize;
            let mut dist = 0;
            for &s in &seq {
                assert_eq!(self.nodes[s as usize].route as usize, k, "site {s} route");
                dist += self.d.d(prev, s as usize);
                prev = s as usize;
            }
            if !seq.is_empty() {
                dist += self.d.d(prev, 0);
            }
            assert_eq!(dist, r.dist, "route {k} distance");
        }
    }

    /// Recomputes the three longest routes (the makespan objective only).
    pub(crate) fn update_top(&mut self) {
        if !self.makespan {
            return;
        }
        self.top = [(0.0, u32::MAX); 3];
        for (k, r) in self.routes.iter().enumerate() {
            let obj = (self.d.slots[k].weight * r.dist) as f64;
            let mut item = (obj, k as u32);
            for t in self.top.iter_mut() {
                if item.0 > t.0 {
                    std::mem::swap(&mut item, t);
                }
            }
        }
    }

    /// Change of the objective term of the longest route when routes `a` and `b` get objective
    /// values `oa` and `ob` (`b == a` for a move within one route).
    #[inline]
    pub(super) fn makespan_delta(&self, a: usize, oa: f64, b: usize, ob: f64) -> f64 {
        let other = self
            .top
            .iter()
            .find(|t| t.1 as usize != a && t.1 as usize != b)
            .map_or(0.0, |t| t.0);
        MAKESPAN_WEIGHT * (other.max(oa).max(ob) - self.top[0].0)
    }

    /// Cost change when route `a` becomes (dist, task, sites) `na` and route `b` becomes `nb`.
    #[inline(always)]
    pub(crate) fn delta2(
        &self,
        a: usize,
        na: (i64, f64, usize),
        b: usize,
        nb: (i64, f64, usize),
    ) -> f64 {
        let (sa, sb) = (&self.d.slots[a], &self.d.slots[b]);
        let ca = sa.cost(&self.pen, na.0, na.1, na.2);
        let cb = sb.cost(&self.pen, nb.0, nb.1, nb.2);
        let mut delta = ca - self.routes[a].pcost + cb - self.routes[b].pcost;
        if self.makespan {
            let oa = if na.2 == 0 {
                0.0
            } else {
                (sa.weight * na.0) as f64
            };
            let ob = if nb.2 == 0 {
                0.0
            } else {
                (sb.weight * nb.0) as f64
            };
            delta += self.makespan_delta(a, oa, b, ob);
        }
        delta
    }

    /// Cost change when route `a` alone becomes `na`.
    #[inline(always)]
    pub(crate) fn delta1(&self, a: usize, na: (i64, f64, usize)) -> f64 {
        let sa = &self.d.slots[a];
        let mut delta = sa.cost(&self.pen, na.0, na.1, na.2) - self.routes[a].pcost;
        if self.makespan {
            delta +=
                self.makespan_delta(a, (sa.weight * na.0) as f64, a, (sa.weight * na.0) as f64);
        }
        delta
    }

    /// Whether a move changing route distances by `dda` and `ddb` surely does not improve
    /// (penalties can at most vanish); never prunes under the makespan objective.
    #[inline(always)]
    pub(crate) fn hopeless(&self, a: usize, dda: i64, b: usize, ddb: i64) -> bool {
        if self.makespan {
            return false;
        }
        let w = (self.d.slots[a].weight * dda + self.d.slots[b].weight * ddb) as f64;
        let pens = if a == b {
            self.routes[a].penalty
        } else {
            self.routes[a].penalty + self.routes[b].penalty
        };
        w - pens - self.routes[a].credit - self.routes[b].credit > -self.eps
    }

    /// Whether a move of cost change `delta` on routes `a` and `b` surely does not improve
    /// (under the guard a move may also earn what the crossings it removes are worth).
    #[inline(always)]
    pub(crate) fn worse(&self, delta: f64, a: usize, b: usize) -> bool {
        delta > self.routes[a].credit + self.routes[b].credit - self.eps
    }

    /// Whether every route keeps every limit of its slot.
    pub(crate) fn feasible(&self) -> bool {
        self.routes.iter().all(|r| r.penalty <= 0.0)
    }

    /// Total penalised cost of the current routes (with the makespan term).
    pub(crate) fn total(&self) -> f64 {
        let sum: f64 = self.routes.iter().map(|r| r.pcost).sum();
        sum + self.makespan_term()
    }

    /// The makespan term of `total`: `MAKESPAN_WEIGHT` times the longest route's objective
    /// under the makespan objective, 0 otherwise.
    pub(crate) fn makespan_term(&self) -> f64 {
        if self.makespan {
            MAKESPAN_WEIGHT * self.top[0].0
        } else {
            0.0
        }
    }
}
