//! A solution of the genetic search (HGS-CVRP's `Individual`, Vidal 2022, Section 3): routes per
//! slot, the giant tour they concatenate to, the penalised cost, and the neighbours of each site
//! used by the broken-pairs distance.

use super::data::{Data, Penalty};

/// Cost summary of a solution.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Cost {
    /// Penalised cost (objective plus penalties); equal to `objective` when feasible.
    pub penalised: f64,
    /// The objective without penalties: sum of weight times distance (plus the makespan term).
    pub objective: f64,
    /// Total fixed-point distance.
    pub distance: i64,
    /// Whether every route keeps every limit.
    pub feasible: bool,
    /// Whether each kind of limit is kept (energy, distance, sites), for penalty management.
    pub kept: [bool; 3],
    pub routes: usize,
}

/// A solution: one route per slot (possibly empty).
#[derive(Clone, Debug)]
pub(crate) struct Indiv {
    pub routes: Vec<Vec<u32>>,
    pub tour: Vec<u32>,
    pub cost: Cost,
    /// Successor and predecessor of every node (0 = depot).
    pub succ: Vec<u32>,
    pub pred: Vec<u32>,
}

/// Weight of the longest route in the makespan objective, against the sum of all routes.
pub(crate) const MAKESPAN_WEIGHT: f64 = 1000.0;

/// Penalised cost of `routes` under `pen`.
pub(crate) fn evaluate(data: &Data, pen: &Penalty, routes: &[Vec<u32>], makespan: bool) -> Cost {
    let mut c = Cost {
        feasible: true,
        kept: [true; 3],
        ..Default::default()
    };
    let mut longest = 0.0f64;
    for (k, r) in routes.iter().enumerate() {
        if r.is_empty() {
            continue;
        }
        let slot = &data.slots[k];
        let (mut dist, mut task, mut prev) = (0i64, 0.0, 0usize);
        for &s in r {
            dist += data.d(prev, s as usize);
            task += data.task[s as usize];
            prev = s as usize;
        }
        dist += data.d(prev, 0);
        let ex = slot.excess(dist, task, r.len());
        c.kept[0] &= ex.energy <= 0.0;
        c.kept[1] &= ex.dist <= 0;
        c.kept[2] &= ex.sites == 0;
        let pc = slot.cost(pen, dist, task, r.len());
        let obj = (slot.weight * dist) as f64;
        c.penalised += pc;
        c.objective += obj;
        c.distance += dist;
        c.routes += 1;
        longest = longest.max(obj);
    }
    c.feasible = c.kept.iter().all(|&k| k);
    if makespan {
        c.penalised += MAKESPAN_WEIGHT * longest;
        c.objective += MAKESPAN_WEIGHT * longest;
    }
    c
}

impl Indiv {
    /// A solution from routes (one per slot), its giant tour in polar order of the routes.
    pub(crate) fn new(data: &Data, pen: &Penalty, routes: Vec<Vec<u32>>, makespan: bool) -> Indiv {
        let cost = evaluate(data, pen, &routes, makespan);
        let n = data.nodes;
        let mut succ = vec![0u32; n];
        let mut pred = vec![0u32; n];
        for r in &routes {
            let mut prev = 0u32;
            for &s in r {
                pred[s as usize] = prev;
                if prev != 0 {
                    succ[prev as usize] = s;
                }
                prev = s;
            }
            if prev != 0 {
                succ[prev as usize] = 0;
            }
        }
        let mut order: Vec<(i64, usize)> = routes
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.is_empty())
            .map(|(k, r)| (barycentre_angle(data, r), k))
            .collect();
        order.sort_unstable();
        let tour = order
            .iter()
            .flat_map(|&(_, k)| routes[k].iter().copied())
            .collect();
        Indiv {
            routes,
            tour,
            cost,
            succ,
            pred,
        }
    }

    /// Re-evaluates the cost under new penalties.
    pub(crate) fn reprice(&mut self, data: &Data, pen: &Penalty, makespan: bool) {
        self.cost = evaluate(data, pen, &self.routes, makespan);
    }

    /// Broken-pairs distance to `other` in `[0, 1]` (HGS-CVRP).
    pub(crate) fn broken_pairs(&self, other: &Indiv) -> f64 {
        let n = self.succ.len();
        // Zipped slices rather than indexing: no bounds checks, and the loop vectorises (the
        // population computes this distance to every member for each offspring).
        let mine = self.succ[1..].iter().zip(&self.pred[1..]);
        let theirs = other.succ[1..].iter().zip(&other.pred[1..]);
        let diff: usize = mine
            .zip(theirs)
            .map(|((&s, &p), (&os, &op))| {
                usize::from(s != os && s != op) + usize::from(p == 0 && op != 0 && os != 0)
            })
            .sum();
        diff as f64 / (n - 1).max(1) as f64
    }
}

/// Polar angle (x 10^6, as an integer for a total order) of a route's barycentre.
fn barycentre_angle(data: &Data, r: &[u32]) -> i64 {
    let (mut sx, mut sy) = (0.0, 0.0);
    for &s in r {
        let t = data.angle[s as usize] as f64 / 65536.0 * std::f64::consts::TAU;
        sx += t.cos();
        sy += t.sin();
    }
    (sy.atan2(sx) * 1e6) as i64
}

#[cfg(test)]
mod tests {
    use super::super::tests::instance;
    use super::*;
    use crate::model::{Convention, Robot};

    /// Broken pairs count each site whose successor is neither of the other's neighbours, and
    /// each route start of one solution that is inside a route of the other (Vidal 2022).
    #[test]
    fn broken_pairs_counts_the_edges_not_shared() {
        let pts: Vec<(f64, f64, f64)> = (0..6).map(|i| (i as f64 * 10.0, 0.0, 1.0)).collect();
        let inst = instance(
            &pts,
            vec![Robot::new(crate::model::Id::Num(1), 100.0, 0.0)],
            true,
            Convention::Exact,
        );
        let data = Data::new(&inst, 5, 0);
        let pen = data.initial_penalty();
        let indiv = |r: Vec<Vec<u32>>| Indiv::new(&data, &pen, r, false);
        let a = indiv(vec![vec![1, 2, 3], vec![4, 5, 6]]);
        let reversed = indiv(vec![vec![3, 2, 1], vec![6, 5, 4]]);
        let b = indiv(vec![vec![1, 2], vec![3, 4, 5, 6]]);
        assert_eq!(a.broken_pairs(&a), 0.0);
        assert_eq!(a.broken_pairs(&reversed), 0.0);
        // From `a`: 2 -> 3 is broken (2 ends a route of `b`), and 4, which starts a route of
        // `a`, lies inside one of `b`. From `b`: 2 -> depot and 3 -> 4 are broken.
        assert_eq!(a.broken_pairs(&b), 2.0 / 6.0);
        assert_eq!(b.broken_pairs(&a), 2.0 / 6.0);
    }
}
