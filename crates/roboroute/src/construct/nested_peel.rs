//! The peeling of a wedge's sites into nested routes (`nested`, see its module header): each
//! route takes the convex hull of the sites left, then the farthest hull vertices that fit and
//! make no dent with a site in it.

use super::hull::KeptHull;
use super::{Polar, fits, task};
use crate::model::{Instance, Robot};

impl Polar {
    /// The wedge's routes, peeled from the outside in (see the module header), or `None` where
    /// a hull takes more than a robot may or a route breaks a limit.
    pub(super) fn peel(
        &self,
        inst: &Instance,
        robot: &Robot,
        wedge: &[usize],
    ) -> Option<Vec<Vec<usize>>> {
        let mut rest: Vec<usize> = wedge.to_vec();
        // The sites left and the depot in the hull's order, kept sorted as sites leave (a sort
        // for every hull took a quarter of the construction on Flanders2), and the hull of the
        // sites left, renewed only when a site leaves, and then only near it where the cycle of
        // its vertices can be kept (`hull_without`).
        let mut xy = self.by_xy(&rest);
        let mut routes = Vec::new();
        let (mut hull, mut full) = (Vec::new(), KeptHull::default());
        let mut tried = Vec::new();
        while !rest.is_empty() {
            if fits(inst, robot, &rest) {
                routes.push(rest);
                break;
            }
            self.hull(&xy, &mut hull);
            let mut chain: Vec<usize> = hull.clone();
            chain.sort_by_key(|&s| self.rank[s]);
            let mut load = task(inst, &chain);
            if load > robot.usable() {
                return None;
            }
            let taken = |s: usize| {
                chain
                    .binary_search_by_key(&self.rank[s], |&c| self.rank[c])
                    .is_ok()
            };
            rest.retain(|&s| !taken(s));
            xy.retain(|&s| s == 0 || !taken(s));
            tried.clear();
            let mut renew = true;
            // The vertex that left the hull last; none when the route took its whole hull.
            let mut left: Option<usize> = None;
            loop {
                if renew {
                    self.renew_hull(&xy, &mut full, left);
                    renew = false;
                }
                hull.clear();
                hull.extend(
                    full.vertices
                        .iter()
                        .copied()
                        .filter(|s| !tried.contains(s) && load + inst.task(*s) <= robot.usable()),
                );
                let Some(&q) = hull
                    .iter()
                    .max_by(|&&a, &&b| self.radius[a].total_cmp(&self.radius[b]).then(b.cmp(&a)))
                else {
                    break;
                };
                tried.push(q);
                let k = chain.partition_point(|&c| self.rank[c] < self.rank[q]);
                let u = if k == 0 { 0 } else { chain[k - 1] };
                let v = chain.get(k).copied().unwrap_or(0);
                if self.dented(&xy, u, q, v) {
                    continue;
                }
                chain.insert(k, q);
                load += inst.task(q);
                rest.retain(|&x| x != q);
                xy.retain(|&x| x != q);
                tried.clear();
                renew = true;
                left = Some(q);
            }
            if !fits(inst, robot, &chain) {
                return None;
            }
            routes.push(chain);
        }
        Some(routes)
    }
}
