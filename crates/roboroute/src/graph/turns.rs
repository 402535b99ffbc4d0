//! Turns and arcs on the plane, the two tests behind the conflicts between robots' paths
//! (`conflicts`): on which side of another path's turn a node lies, and whether two arcs cross
//! at a point interior to both.
//!
//! ```
//! use roboroute::graph::{Cell, Connectivity, Grid, arcs_cross, side};
//! use roboroute::model::Point;
//! let g = Grid::new(3, 3, vec![Cell::Free; 9]).network(Connectivity::Eight);
//! let at = |x, y| g.node(x, y).unwrap();
//! // A path turning straight through the centre, west to east: north and south lie on
//! // opposite sides, and a node in the direction of the turn's own arcs on neither.
//! let (w, o, e) = (at(0, 1), at(1, 1), at(2, 1));
//! let north = side(&g.network, w, o, e, at(1, 0));
//! assert!(north.is_some() && north == side(&g.network, w, o, e, at(1, 2)).map(|s| !s));
//! assert_eq!(side(&g.network, w, o, e, e), None);
//! // The two diagonals of a square cross; two sides meeting at a corner do not.
//! let p = |x, y| Point { x, y };
//! assert!(arcs_cross(p(0.0, 0.0), p(1.0, 1.0), p(1.0, 0.0), p(0.0, 1.0)));
//! assert!(!arcs_cross(p(0.0, 0.0), p(1.0, 0.0), p(1.0, 0.0), p(1.0, 1.0)));
//! ```

use super::Network;
use crate::model::Point;

/// `(b - o) x (c - o)`: > 0 when `c` is counter-clockwise of `b` seen from `o`.
#[inline]
fn cross(o: Point, b: Point, c: Point) -> f64 {
    (b.x - o.x) * (c.y - o.y) - (b.y - o.y) * (c.x - o.x)
}

/// Whether `b` and `c` lie in the same direction from `o`.
#[inline]
fn same_direction(o: Point, b: Point, c: Point) -> bool {
    cross(o, b, c) == 0.0 && (b.x - o.x) * (c.x - o.x) + (b.y - o.y) * (c.y - o.y) > 0.0
}

/// The side of `c` with respect to the turn `a -> v -> b` at `v`: `Some(true)` when `c` is in
/// the open sector swept counter-clockwise from `b` to `a`, `Some(false)` in the other one,
/// `None` when undefined (`c` in the direction of `a` or `b`, or `a` and `b` in one direction).
pub fn side(net: &Network, a: u32, v: u32, b: u32, c: u32) -> Option<bool> {
    let (pa, o, pb, pc) = (net.pos(a), net.pos(v), net.pos(b), net.pos(c));
    if [a, b].contains(&c)
        || a == b
        || same_direction(o, pa, pb)
        || same_direction(o, pc, pa)
        || same_direction(o, pc, pb)
    {
        return None;
    }
    let turn = cross(o, pb, pa);
    Some(if turn > 0.0 {
        cross(o, pb, pc) > 0.0 && cross(o, pc, pa) > 0.0
    } else if turn < 0.0 {
        !(cross(o, pa, pc) > 0.0 && cross(o, pc, pb) > 0.0)
    } else {
        cross(o, pb, pc) > 0.0
    })
}

/// Whether segments `a-b` and `c-d` cross at a point interior to both.
#[inline]
pub fn arcs_cross(a: Point, b: Point, c: Point, d: Point) -> bool {
    let opposite = |u: f64, v: f64| (u < 0.0 && v > 0.0) || (u > 0.0 && v < 0.0);
    opposite(cross(a, b, c), cross(a, b, d)) && opposite(cross(c, d, a), cross(c, d, b))
}
