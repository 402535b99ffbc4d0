//! The keeper of the best solutions the search produces: the cheapest feasible one, the least
//! penalised infeasible one (a fallback), and under `Crossings::Avoid` the cheapest
//! crossing-free one, with the crossing-free elite that repairs what the search offers.

use super::individual::Indiv;
use super::{data, hgs, uncross};
use crate::model::Instance;

/// Keeps the best solutions the search produces.
pub(crate) struct Keeper<'a> {
    inst: &'a Instance,
    data: &'a data::Data,
    /// Cheapest feasible solution.
    pub best: Option<Indiv>,
    /// Least penalised infeasible solution (a fallback when nothing feasible is found).
    pub any: Option<Indiv>,
    /// Cheapest feasible solution without crossings (with `Crossings::Avoid`).
    pub crossfree: Option<Indiv>,
    /// Where no crossing-free plan was found (with `Crossings::Avoid`): the feasible solution
    /// with the fewest crossings that the crossing-free search reached, with that number.
    pub fewest: Option<(usize, Indiv)>,
    /// The crossing-free elite that repairs what the search offers (with `Crossings::Avoid`).
    pub elite: Option<uncross::Elite<'a>>,
    avoid: bool,
    /// Whether the status tells the cost of the cheapest plan with crossings (under
    /// `Crossings::Avoid` and the energy objective: `Status::with_crossings`).
    price: bool,
    /// Times `best` or `crossfree` changed (see `Sink::changes`).
    changes: u64,
    /// `plan_cost` of `best`, of `crossfree` and of `fewest`, computed when they change: the
    /// status and the search ask for it at every step (an O(n) sum, 2% of a crossing-free run
    /// on Ghent1).
    costs: (Option<f64>, Option<f64>, Option<f64>),
}

impl<'a> Keeper<'a> {
    /// A keeper for `Crossings::Avoid` when `avoid`; `price`: see `Keeper::price`.
    pub(super) fn new(inst: &'a Instance, data: &'a data::Data, avoid: bool, price: bool) -> Self {
        Keeper {
            inst,
            data,
            best: None,
            any: None,
            crossfree: None,
            fewest: None,
            elite: None,
            avoid,
            price,
            changes: 0,
            costs: (None, None, None),
        }
    }

    /// Number of crossings between the routes of `routes`.
    pub(crate) fn crossings(&self, routes: &[Vec<u32>]) -> usize {
        uncross::count(self.inst, routes)
    }

    /// Total energy of `indiv` in the caller's units (total distance when no robot spends
    /// travel energy), for the status.
    pub(crate) fn plan_cost(&self, indiv: &Indiv) -> f64 {
        indiv
            .routes
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.is_empty())
            .map(|(k, r)| {
                let task: f64 = r.iter().map(|&s| self.data.task[s as usize]).sum();
                let dist = self
                    .inst
                    .route_distance(&r.iter().map(|&s| s as usize).collect::<Vec<_>>());
                let alpha = self.data.slots[k].alpha * self.data.scale;
                if alpha > 0.0 {
                    task + alpha * dist
                } else {
                    dist
                }
            })
            .sum()
    }
}

impl Keeper<'_> {
    /// `Sink::offer`; `crossing_free`: the routes are known to cross nothing.
    pub(super) fn offer_known(&mut self, indiv: &Indiv, crossing_free: bool) -> bool {
        if !indiv.cost.feasible {
            if self.best.is_none()
                && self
                    .any
                    .as_ref()
                    .is_none_or(|a| indiv.cost.penalised < a.cost.penalised)
            {
                self.any = Some(indiv.clone());
            }
            return false;
        }
        // Whether the routes cross nothing, when known: the elite need not ask again (on
        // Flanders2's first plans each asking took 0.4 s).
        let mut known = crossing_free.then_some(true);
        if self.avoid
            && self
                .crossfree
                .as_ref()
                .is_none_or(|c| indiv.cost.objective < c.cost.objective)
        {
            let free = crossing_free || uncross::crossing_free(self.inst, &indiv.routes);
            known = Some(free);
            if free {
                debug_assert_eq!(self.crossings(&indiv.routes), 0, "known crossing free");
                self.set_crossfree(indiv.clone());
            }
        }
        if let Some(cf) = self
            .elite
            .as_mut()
            .and_then(|e| e.offer_known(indiv, known))
            && self
                .crossfree
                .as_ref()
                .is_none_or(|c| cf.cost.objective < c.cost.objective)
        {
            self.set_crossfree(cf);
        }
        if self
            .best
            .as_ref()
            .is_none_or(|b| indiv.cost.objective < b.cost.objective)
        {
            self.costs.0 = Some(self.plan_cost(indiv));
            self.best = Some(indiv.clone());
            self.changes += 1;
            return true;
        }
        false
    }

    /// Makes `indiv` the cheapest crossing-free solution.
    pub(crate) fn set_crossfree(&mut self, indiv: Indiv) {
        self.costs.1 = Some(self.plan_cost(&indiv));
        self.crossfree = Some(indiv);
        self.changes += 1;
    }
}

impl hgs::Sink for Keeper<'_> {
    fn offer(&mut self, indiv: &Indiv) -> bool {
        self.offer_known(indiv, false)
    }

    fn offer_crossing_free(&mut self, indiv: &Indiv) -> bool {
        self.offer_known(indiv, true)
    }

    fn offer_crossings(&mut self, indiv: &Indiv, crossings: usize) -> bool {
        debug_assert!(crossings > 0 && indiv.cost.feasible);
        debug_assert_eq!(
            self.crossings(&indiv.routes),
            crossings,
            "the guard's count"
        );
        if !self.wants_fewer(crossings, indiv.cost.objective) {
            return false;
        }
        self.costs.2 = Some(self.plan_cost(indiv));
        self.fewest = Some((crossings, indiv.clone()));
        self.changes += 1;
        true
    }

    fn wants_fewer(&self, crossings: usize, objective: f64) -> bool {
        self.avoid
            && self.crossfree.is_none()
            && self
                .fewest
                .as_ref()
                .is_none_or(|(n, f)| (crossings, objective) < (*n, f.cost.objective))
    }

    fn wants(&self, objective: f64) -> bool {
        let below = |i: &Option<Indiv>| i.as_ref().is_none_or(|b| objective < b.cost.objective);
        below(&self.best) || (self.avoid && below(&self.crossfree))
    }

    fn changes(&self) -> u64 {
        self.changes
    }

    fn with_crossings_cost(&self) -> Option<f64> {
        self.costs.0.filter(|_| self.price)
    }

    fn best_cost(&self) -> Option<f64> {
        let cost = match self.costs {
            (_, Some(c), _) if self.avoid => c,
            (_, _, Some(f)) if self.avoid => f,
            (Some(b), _, _) => b,
            _ => return None,
        };
        debug_assert_eq!(
            Some(cost),
            match (&self.crossfree, &self.fewest, &self.best) {
                (Some(c), _, _) if self.avoid => Some(self.plan_cost(c)),
                (_, Some((_, f)), _) if self.avoid => Some(self.plan_cost(f)),
                (_, _, Some(b)) => Some(self.plan_cost(b)),
                _ => None,
            },
            "the cached cost is the plan's"
        );
        Some(cost)
    }
}
