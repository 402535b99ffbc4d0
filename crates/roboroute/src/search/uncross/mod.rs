//! Crossing-free plans for `Crossings::Avoid` (the seed paper's non-intersecting routes).
//!
//! Two segments of different routes cross when they share a point other than the depot
//! (`geometry::segments_cross`, the measure of `plan::Report`). This module holds the positions
//! (`Geo`) and the crossing counts; its parts:
//! - `cone`: polar cones around the depot, which tell routes that cannot cross apart;
//! - `windows`: the change of crossings a move makes, counted over the segments it rewrites;
//! - `guard`: makes the local search refuse any move that adds crossings, and optionally pay it
//!   for those it removes, counting only the segments a move changes;
//! - `untangle`: greedy removal of crossings by the moves that undo a crossing of two edges;
//! - `ruin`: ruin and recreate that keeps a plan crossing free;
//! - `elite`: the crossing-free solutions kept during the search, their repair, and `finish`,
//!   the search inside the crossing-free plans that returns the cheapest one found (the sweep
//!   seed is one).

use crate::geometry::{count_crossings, crosses, polar_angle};
use crate::model::{Instance, Point};

mod cone;
mod elite;
mod guard;
mod ruin;
#[cfg(test)]
mod tests;
mod untangle;
mod windows;
pub(crate) use crate::geometry::Cone;
pub(crate) use cone::ConeIndex;
pub(crate) use elite::{Elite, SPARSE_MAX_SITES, fewer_crossings, finish};
pub(crate) use guard::Guard;
pub(crate) use untangle::{untangle, untangle_with};

/// Crossings between the routes (site lists) on the plane.
pub(crate) fn count(inst: &Instance, routes: &[Vec<u32>]) -> usize {
    let pos = |s: u32| inst.nodes[s as usize].pos.unwrap_or(Point::new(0.0, 0.0));
    count_crossings(pos(0), &lines(pos, routes))
}

/// Whether no two routes (site lists) cross on the plane: `count` is 0, told without counting.
pub(crate) fn crossing_free(inst: &Instance, routes: &[Vec<u32>]) -> bool {
    let pos = |s: u32| inst.nodes[s as usize].pos.unwrap_or(Point::new(0.0, 0.0));
    !crosses(pos(0), &lines(pos, routes))
}

/// The non-empty routes as polylines from the depot to the depot.
fn lines(pos: impl Fn(u32) -> Point, routes: &[Vec<u32>]) -> Vec<Vec<Point>> {
    routes
        .iter()
        .filter(|r| !r.is_empty())
        .map(|r| {
            let mut line = Vec::new();
            polyline(&pos, r, &mut line);
            line
        })
        .collect()
}

/// Route `r` as its points from the depot to the depot, into `out` (point `i` ends `Geo::seg`'s
/// segment `i - 1`).
fn polyline(pos: impl Fn(u32) -> Point, r: &[u32], out: &mut Vec<Point>) {
    out.clear();
    out.extend(
        std::iter::once(0)
            .chain(r.iter().copied())
            .chain([0])
            .map(pos),
    );
}

pub(super) use crate::geometry::{Bbox, overlap};

/// Positions of the nodes (depot first).
#[derive(Clone, Debug)]
pub(crate) struct Geo {
    pub(super) pos: Vec<Point>,
    /// Polar angle of each node around the depot (NaN at the depot's position).
    pub(super) angle: Vec<f64>,
}

impl Geo {
    pub(crate) fn new(inst: &Instance) -> Option<Geo> {
        if !inst.has_positions() || inst.nodes.is_empty() {
            return None;
        }
        let pos: Vec<Point> = inst
            .nodes
            .iter()
            .map(|n| n.pos.unwrap_or(Point::new(0.0, 0.0)))
            .collect();
        // Sites at the depot's position have no direction (see `cone`).
        let depot = pos[0];
        let angle = pos
            .iter()
            .map(|&p| {
                if p == depot {
                    f64::NAN
                } else {
                    polar_angle(depot, p)
                }
            })
            .collect();
        Some(Geo { pos, angle })
    }

    /// Route `r` as its points from the depot to the depot, into `out`.
    pub(super) fn polyline(&self, r: &[u32], out: &mut Vec<Point>) {
        polyline(|s| self.p(s), r, out);
    }

    #[inline]
    pub(crate) fn p(&self, s: u32) -> Point {
        self.pos[s as usize]
    }

    /// End points of segment `i` (0..=len) of the route depot-`r`-depot.
    #[inline]
    pub(super) fn seg(&self, r: &[u32], i: usize) -> (Point, Point) {
        let a = if i == 0 { 0 } else { r[i - 1] };
        let b = if i == r.len() { 0 } else { r[i] };
        (self.p(a), self.p(b))
    }

    pub(super) fn bbox(&self, r: &[u32]) -> Bbox {
        let d = self.pos[0];
        let mut b = [d.x, d.y, d.x, d.y];
        for &s in r {
            let p = self.p(s);
            b = [b[0].min(p.x), b[1].min(p.y), b[2].max(p.x), b[3].max(p.y)];
        }
        b
    }

    /// Crossings between two routes.
    pub(crate) fn pair(&self, a: &[u32], b: &[u32]) -> usize {
        if a.is_empty() || b.is_empty() || !overlap(&self.bbox(a), &self.bbox(b)) {
            return 0;
        }
        self.range_cross(a, (0, a.len() + 1), b, (0, b.len() + 1))
    }

    /// Crossings between all the routes: a comparison of every pair of routes for a few
    /// routes, the sweep of `geometry::for_each_crossing` for more (see `guard::SWEEP_FROM`).
    pub(super) fn total(&self, routes: &[Vec<u32>]) -> usize {
        if routes.len() > guard::SWEEP_FROM {
            return count_crossings(self.pos[0], &lines(|s| self.p(s), routes));
        }
        let mut n = 0;
        for (i, r) in routes.iter().enumerate() {
            n += routes[i + 1..]
                .iter()
                .map(|o| self.pair(r, o))
                .sum::<usize>();
        }
        n
    }

    /// Whether no two routes cross (`total` is 0), stopping at the first pair that does.
    pub(super) fn crossing_free(&self, routes: &[Vec<u32>]) -> bool {
        if routes.len() > guard::SWEEP_FROM {
            return !crosses(self.pos[0], &lines(|s| self.p(s), routes));
        }
        routes
            .iter()
            .enumerate()
            .all(|(i, r)| routes[i + 1..].iter().all(|o| self.pair(r, o) == 0))
    }
}
