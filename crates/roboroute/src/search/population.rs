//! The population of the hybrid genetic search (Vidal 2022, Section 3; Vidal et al. 2012): a
//! feasible and an infeasible subpopulation, each kept sorted by penalised cost, survivors chosen
//! by biased fitness (cost rank plus diversity rank, the diversity of a solution being its mean
//! broken-pairs distance to its closest neighbours), clones removed first.

use super::data::{Data, Penalty};
use super::individual::Indiv;
use super::rng::Rng;

/// Sizes of the genetic search (HGS-CVRP's defaults).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sizes {
    /// Minimum subpopulation size (mu).
    pub mu: usize,
    /// Generation size (lambda): a subpopulation is culled when it reaches mu + lambda.
    pub lambda: usize,
    pub elite: usize,
    pub close: usize,
}

impl Default for Sizes {
    fn default() -> Self {
        Sizes {
            mu: 25,
            lambda: 40,
            elite: 4,
            close: 5,
        }
    }
}

struct Member {
    indiv: Indiv,
    id: u64,
    /// Distances to the other members of the subpopulation, ascending.
    close: Vec<(f64, u64)>,
    fitness: f64,
}

/// Feasible and infeasible subpopulations.
pub(crate) struct Population {
    sub: [Vec<Member>; 2],
    next_id: u64,
    pub sizes: Sizes,
}

impl Population {
    pub(crate) fn new(sizes: Sizes) -> Self {
        Population {
            sub: [Vec::new(), Vec::new()],
            next_id: 0,
            sizes,
        }
    }

    /// Number of members in both subpopulations.
    pub(crate) fn len(&self) -> usize {
        self.sub[0].len() + self.sub[1].len()
    }

    /// Empties both subpopulations (a restart).
    pub(crate) fn clear(&mut self) {
        self.sub = [Vec::new(), Vec::new()];
    }

    /// Adds a solution to its subpopulation, culling it to mu when it reaches mu + lambda.
    pub(crate) fn add(&mut self, indiv: Indiv) {
        let s = if indiv.cost.feasible { 0 } else { 1 };
        let id = self.next_id;
        self.next_id += 1;
        let mut m = Member {
            indiv,
            id,
            close: Vec::new(),
            fitness: 0.0,
        };
        for other in self.sub[s].iter_mut() {
            let dist = m.indiv.broken_pairs(&other.indiv);
            insert_sorted(&mut other.close, (dist, id));
            insert_sorted(&mut m.close, (dist, other.id));
        }
        let cost = m.indiv.cost.penalised;
        let at = self.sub[s].partition_point(|o| o.indiv.cost.penalised <= cost);
        self.sub[s].insert(at, m);
        if self.sub[s].len() >= self.sizes.mu + self.sizes.lambda {
            while self.sub[s].len() > self.sizes.mu {
                self.remove_worst(s);
            }
        }
    }

    fn remove_worst(&mut self, s: usize) {
        self.update_fitness(s);
        let mut worst = 1usize;
        let mut worst_clone = false;
        let mut worst_fit = f64::MIN;
        for (i, m) in self.sub[s].iter().enumerate().skip(1) {
            let clone = m.close.first().is_some_and(|c| c.0 < 1e-9);
            if (clone && !worst_clone) || (clone == worst_clone && m.fitness > worst_fit) {
                (worst, worst_clone, worst_fit) = (i, clone, m.fitness);
            }
        }
        let gone = self.sub[s].remove(worst);
        for m in self.sub[s].iter_mut() {
            if let Some(p) = m.close.iter().position(|c| c.1 == gone.id) {
                m.close.remove(p);
            }
        }
    }

    fn diversity(&self, m: &Member) -> f64 {
        let k = self.sizes.close.min(m.close.len());
        if k == 0 {
            return 0.0;
        }
        m.close[..k].iter().map(|c| c.0).sum::<f64>() / k as f64
    }

    fn update_fitness(&mut self, s: usize) {
        let n = self.sub[s].len();
        if n == 1 {
            self.sub[s][0].fitness = 0.0;
            return;
        }
        let mut rank: Vec<(f64, usize)> = self.sub[s]
            .iter()
            .enumerate()
            .map(|(i, m)| (-self.diversity(m), i))
            .collect();
        rank.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let elite = self.sizes.elite as f64;
        for (pos, &(_, i)) in rank.iter().enumerate() {
            let div_rank = pos as f64 / (n - 1) as f64;
            let fit_rank = i as f64 / (n - 1) as f64;
            self.sub[s][i].fitness = if n <= self.sizes.elite {
                fit_rank
            } else {
                fit_rank + (1.0 - elite / n as f64) * div_rank
            };
        }
    }

    /// A parent by binary tournament on biased fitness over both subpopulations.
    pub(crate) fn tournament(&mut self, rng: &mut Rng) -> &Indiv {
        self.update_fitness(0);
        self.update_fitness(1);
        let n = self.len();
        let pick = |i: usize| {
            if i < self.sub[0].len() {
                (0, i)
            } else {
                (1, i - self.sub[0].len())
            }
        };
        let (a, b) = (pick(rng.below(n)), pick(rng.below(n)));
        let (fa, fb) = (self.sub[a.0][a.1].fitness, self.sub[b.0][b.1].fitness);
        let w = if fa <= fb { a } else { b };
        &self.sub[w.0][w.1].indiv
    }

    /// Re-prices the infeasible subpopulation under new penalties and re-sorts it.
    pub(crate) fn reprice(&mut self, data: &Data, pen: &Penalty, makespan: bool) {
        for m in self.sub[1].iter_mut() {
            m.indiv.reprice(data, pen, makespan);
        }
        self.sub[1].sort_by(|a, b| a.indiv.cost.penalised.total_cmp(&b.indiv.cost.penalised));
    }
}

fn insert_sorted(v: &mut Vec<(f64, u64)>, item: (f64, u64)) {
    let at = v.partition_point(|c| c.0 < item.0 || (c.0 == item.0 && c.1 < item.1));
    v.insert(at, item);
}
