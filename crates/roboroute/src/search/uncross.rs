//! Crossing-free plans for `Crossings::Avoid`: crossings between the routes of a solution
//! (`geometry::count_crossings` on depot-sites-depot polylines), and the final choice of the
//! cheapest crossing-free solution found.

use super::Keeper;
use super::clock::Clock;
use super::data::Data;
use super::individual::Indiv;
use crate::geometry::count_crossings;
use crate::model::{Instance, Point};

/// Crossings between the routes (site lists) on the plane.
pub(crate) fn count(inst: &Instance, routes: &[Vec<u32>]) -> usize {
    let pos = |i: usize| inst.nodes[i].pos.unwrap_or(Point::new(0.0, 0.0));
    let lines: Vec<Vec<Point>> = routes
        .iter()
        .filter(|r| !r.is_empty())
        .map(|r| std::iter::once(0).chain(r.iter().map(|&s| s as usize)).chain([0]).map(pos).collect())
        .collect();
    count_crossings(pos(0), &lines)
}

/// The solution to return under `Crossings::Avoid`.
pub(crate) fn finish(_inst: &Instance, _data: &Data, keep: &mut Keeper, _clock: &mut Clock) -> Option<Indiv> {
    keep.crossfree.clone().or_else(|| keep.best.clone())
}
