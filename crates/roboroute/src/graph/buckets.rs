//! Buckets of space for the arcs of robots' paths (`conflicts::Occupancy`): a uniform grid over
//! the network's bounding box whose cells are about an arc long, so that the arcs that may cross
//! one arc between nodes are found in the few cells its box covers.

use super::Network;
use crate::model::Point;

/// A uniform grid of buckets over the network's bounding box, for the arcs of the paths.
#[derive(Clone, Debug)]
pub(super) struct Buckets {
    lo: Point,
    size: f64,
    pub(super) nx: usize,
    ny: usize,
    /// `(route, index)` of each arc `path[index] -> path[index + 1]` in the bucket.
    pub(super) items: Vec<Vec<(u32, u32)>>,
    /// Whether every node is on integer coordinates and every arc joins neighbouring lattice
    /// points (a grid map): then only diagonal arcs can cross between nodes (an orthogonal unit
    /// arc lies on a lattice line, a diagonal's interior on none), and only they are kept.
    lattice: bool,
}

impl Buckets {
    pub(super) fn new(net: &Network) -> Buckets {
        let origin = Point::new(0.0, 0.0);
        let (mut lo, mut hi) = (0..net.len() as u32)
            .next()
            .map_or((origin, origin), |v| (net.pos(v), net.pos(v)));
        for v in 0..net.len() as u32 {
            let p = net.pos(v);
            lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        let (mut total, mut count) = (0.0, 0usize);
        let mut lattice = true;
        for (u, v, _) in net.arcs() {
            let (a, b) = (net.pos(u), net.pos(v));
            total += a.dist(&b);
            count += 1;
            lattice &= a.x.fract() == 0.0
                && a.y.fract() == 0.0
                && (a.x - b.x).abs() <= 1.0
                && (a.y - b.y).abs() <= 1.0;
        }
        let (w, h) = (hi.x - lo.x, hi.y - lo.y);
        let area = w.max(1e-9) * h.max(1e-9);
        let mean = if count > 0 { total / count as f64 } else { 1.0 };
        // At most about 4 cells per node along each side and over the area, so that a long
        // thin box (one node far along one axis) cannot ask for billions of cells.
        let cells = 4.0 * net.len().max(1) as f64;
        let size = mean
            .max((area / cells).sqrt())
            .max(w.max(h) / cells)
            .max(1e-9);
        let nx = ((hi.x - lo.x) / size) as usize + 1;
        let ny = ((hi.y - lo.y) / size) as usize + 1;
        Buckets {
            lo,
            size,
            nx,
            ny,
            items: vec![Vec::new(); nx * ny],
            lattice,
        }
    }

    /// Whether arc `a-b` may cross another between nodes (see `lattice`).
    pub(super) fn may_cross(&self, a: Point, b: Point) -> bool {
        !self.lattice || (a.x != b.x && a.y != b.y)
    }

    pub(super) fn cell(&self, p: Point) -> (usize, usize) {
        let x = ((p.x - self.lo.x) / self.size).max(0.0) as usize;
        let y = ((p.y - self.lo.y) / self.size).max(0.0) as usize;
        (x.min(self.nx - 1), y.min(self.ny - 1))
    }

    /// The range of cells covered by the box of `a-b`.
    pub(super) fn span(&self, a: Point, b: Point) -> ((usize, usize), (usize, usize)) {
        let lo = self.cell(Point::new(a.x.min(b.x), a.y.min(b.y)));
        let hi = self.cell(Point::new(a.x.max(b.x), a.y.max(b.y)));
        (lo, hi)
    }

    /// Applies `f` to every bucket the box of arc `a-b` covers, when the arc may cross another.
    pub(super) fn each_covering(
        &mut self,
        a: Point,
        b: Point,
        mut f: impl FnMut(&mut Vec<(u32, u32)>),
    ) {
        if !self.may_cross(a, b) {
            return;
        }
        let ((x0, y0), (x1, y1)) = self.span(a, b);
        for y in y0..=y1 {
            for x in x0..=x1 {
                f(&mut self.items[y * self.nx + x]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::{Arc, ArcStatus};
    use crate::model::Id;

    #[test]
    fn a_far_node_keeps_the_grid_small() {
        // A 10 x 3 ladder of unit arcs and one node 1e20 along x (a typo in a mission): the
        // box is long and thin, and the cells stay about 4 per node.
        let mut pos: Vec<Point> = (0..30)
            .map(|i| Point::new((i % 10) as f64, (i / 10) as f64))
            .collect();
        pos.push(Point::new(1e20, 0.0));
        let mut arcs: Vec<Arc> = (0..29)
            .filter(|i| i % 10 != 9)
            .map(|i| Arc {
                from: i,
                to: i + 1,
                length: 1.0,
                status: ArcStatus::TwoWay,
            })
            .collect();
        arcs.push(Arc {
            from: 9,
            to: 30,
            length: 1e20,
            status: ArcStatus::TwoWay,
        });
        let ids = (0..pos.len() as u64).map(Id::Num).collect();
        let b = Buckets::new(&Network::new(ids, pos, &arcs));
        assert!(b.items.len() <= 3 * 4 * 31 + 1, "{} cells", b.items.len());
        assert_eq!(b.cell(Point::new(1e20, 0.0)), (b.nx - 1, 0));
    }
}
