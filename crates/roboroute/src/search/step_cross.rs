//! The crossing tests of the crossing-free ruin and recreate (`step`): whether a string's
//! shortcut or a site's insertion would cross another route, from boxes and cones around the
//! depot kept for the routes a step changed, and with many routes an index of the cones.

use super::Step;
use crate::geometry::segments_cross;
use crate::model::Point;
use crate::search::uncross::{Cone, Geo};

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

impl Step<'_, '_> {
    /// Whether the segments a-s and s-b (in route `k`) cross a route other than `k`. With many
    /// routes (`INDEX_FROM`), tested only against those whose cones meet the insertion's (debug
    /// builds also test every other route and check that none is crossed).
    pub(super) fn insertion_crosses(&mut self, s: u32, k: usize, a: u32, b: u32) -> bool {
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
}
