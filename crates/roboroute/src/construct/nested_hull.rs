//! The plane geometry of the nested routes' peeling (`nested`): the convex hull of a wedge's
//! sites left and the depot (Andrew's monotone chain, collinear points kept), kept up to date
//! as vertices leave it (`hull_without`), and whether a site lies in the dent a new hull vertex
//! makes in a route (`dented`).

use super::Polar;

impl Polar {
    /// `sites` and the depot (0) in the order of `hull`: by x, then y, then index.
    pub(super) fn by_xy(&self, sites: &[usize]) -> Vec<usize> {
        let mut pts: Vec<usize> = sites.iter().copied().chain([0]).collect();
        pts.sort_by(|&a, &b| {
            let (p, q) = (self.pos[a], self.pos[b]);
            p.x.total_cmp(&q.x)
                .then(p.y.total_cmp(&q.y))
                .then(a.cmp(&b))
        });
        pts
    }

    /// The vertices of the convex hull of `pts` (sites and the depot in the order of `by_xy`),
    /// the depot excepted, with the sites on its edges (Andrew's monotone chain, collinear
    /// points kept).
    pub(super) fn hull(&self, pts: &[usize], out: &mut Vec<usize>) {
        out.clear();
        if pts.len() <= 3 {
            out.extend(pts.iter().copied().filter(|&s| s != 0));
            return;
        }
        let mut chain = self.chain(pts).0;
        chain.sort_unstable();
        chain.dedup();
        out.extend(chain.into_iter().filter(|&s| s != 0));
    }

    /// Andrew's monotone chain over `pts` (in the order of `by_xy`), collinear points kept: the
    /// lower chain left to right, then the upper chain right to left, and where the upper one
    /// starts.
    fn chain(&self, pts: &[usize]) -> (Vec<usize>, usize) {
        let mut chain: Vec<usize> = Vec::with_capacity(2 * pts.len());
        let push = |chain: &mut Vec<usize>, base: usize, p: usize| {
            while chain.len() >= base + 2
                && self.orient(chain[chain.len() - 2], chain[chain.len() - 1], p) < 0.0
            {
                chain.pop();
            }
            chain.push(p);
        };
        for &p in pts {
            push(&mut chain, 0, p);
        }
        let base = chain.len();
        for &p in pts.iter().rev() {
            push(&mut chain, base, p);
        }
        (chain, base)
    }

    /// The convex hull of `pts` (sites and the depot in the order of `by_xy`) as a cycle,
    /// counter-clockwise, with the points on its edges, into `out`; false (and `out` unusable)
    /// where it visits a point twice: all points on one line, or a position repeated at an end
    /// of the chains.
    pub(super) fn hull_cycle(&self, pts: &[usize], out: &mut Vec<usize>) -> bool {
        out.clear();
        if pts.len() < 3 {
            return false;
        }
        let (chain, base) = self.chain(pts);
        // The upper chain starts where the lower one ends, and ends where it starts.
        out.extend_from_slice(&chain[..base]);
        out.extend_from_slice(&chain[base + 1..chain.len() - 1]);
        let mut seen = out.clone();
        seen.sort_unstable();
        seen.dedup();
        seen.len() == out.len() && out.len() >= 3
    }

    /// `cycle`, the `hull_cycle` of `xy` and `q`, made that of `xy` (sites left and the depot,
    /// in the order of `by_xy`) once vertex `q` has left it: the points of the closed triangle
    /// of `q` and its two neighbours on the cycle, `a` and `b`, are all that may join it, so
    /// the cycle's stretch from `a` to `b` becomes that of their own hull, which faces where `q`
    /// was. False (and `cycle` unusable) where it cannot tell: a flat triangle, or a hull of
    /// the triangle's points that visits a point twice. Renewing a wedge's whole hull after
    /// each vertex a route took was a fifth of `solve Flanders2.vrp --method nested`.
    pub(super) fn hull_without(&self, xy: &[usize], cycle: &mut Vec<usize>, q: usize) -> bool {
        let n = cycle.len();
        let Some(k) = cycle.iter().position(|&s| s == q) else {
            return false;
        };
        let (a, b) = (cycle[(k + n - 1) % n], cycle[(k + 1) % n]);
        if n < 3 || self.orient(a, q, b) <= 0.0 {
            return false;
        }
        let inside: Vec<usize> = self
            .in_x_range(xy, a, q, b)
            .filter(|&s| s == a || s == b || self.in_triangle(s, a, q, b))
            .collect();
        if inside.len() == 2 {
            // No point in the triangle but `a` and `b`: the cycle goes from one to the other.
            cycle.remove(k);
            return true;
        }
        let mut around = Vec::new();
        if !self.hull_cycle(&inside, &mut around) {
            return false;
        }
        // Counter-clockwise from `a`, the triangle's hull goes by where `q` was to `b`.
        let Some(at_a) = around.iter().position(|&s| s == a) else {
            return false;
        };
        around.rotate_left(at_a);
        let Some(at_b) = around.iter().position(|&s| s == b) else {
            return false;
        };
        cycle.splice(k..=k, around[1..at_b].iter().copied());
        true
    }

    /// `kept` made the hull of `xy` (sites left and the depot, in the order of `by_xy`) once
    /// vertex `left` has left it (`None`: renewed whole), its vertices but the depot in
    /// `kept.vertices`: kept up to date by `hull_without` where orientations are exact
    /// (`Polar::exact`) and the cycle could be kept, else renewed whole. Whether it was kept up
    /// to date.
    pub(super) fn renew_hull(
        &self,
        xy: &[usize],
        kept: &mut KeptHull,
        left: Option<usize>,
    ) -> bool {
        let updated = self.exact
            && kept.cycled
            && left.is_some_and(|q| self.hull_without(xy, &mut kept.cycle, q));
        kept.cycled = updated || (self.exact && self.hull_cycle(xy, &mut kept.cycle));
        kept.vertices.clear();
        if kept.cycled {
            kept.vertices
                .extend(kept.cycle.iter().copied().filter(|&s| s != 0));
        } else {
            self.hull(xy, &mut kept.vertices);
        }
        debug_assert!(
            self.same_hull(xy, &kept.vertices),
            "{left:?} {:?} {:?} {xy:?}",
            kept.cycle,
            kept.vertices
        );
        updated
    }

    /// Whether `vertices` are those of the hull of `xy` that `hull` gives, in any order.
    pub(super) fn same_hull(&self, xy: &[usize], vertices: &[usize]) -> bool {
        let (mut want, mut got) = (Vec::new(), vertices.to_vec());
        self.hull(xy, &mut want);
        want.sort_unstable();
        got.sort_unstable();
        got == want
    }

    fn orient(&self, a: usize, b: usize, c: usize) -> f64 {
        let (a, b, c) = (self.pos[a], self.pos[b], self.pos[c]);
        (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
    }

    /// Whether a site of `xy` (sites and the depot in the order of `by_xy`) other than `b` lies
    /// in the closed triangle `a b c`, the dent that `b` would make between `a` and `c`. Only
    /// the sites within the triangle's range of x are tested (a scan of every site left was a
    /// sixth of `solve Flanders2.vrp --method nested`); all of them where the triangle is flat,
    /// whose closed "inside" is its whole line.
    pub(super) fn dented(&self, xy: &[usize], a: usize, b: usize, c: usize) -> bool {
        let dent = |x: usize| x != 0 && x != b && self.in_triangle(x, a, b, c);
        if self.orient(a, b, c) == 0.0 {
            return xy.iter().any(|&x| dent(x));
        }
        self.in_x_range(xy, a, b, c).any(dent)
    }

    /// The points of `xy` (in the order of `by_xy`) within the range of x of `a`, `b` and `c`.
    fn in_x_range(
        &self,
        xy: &[usize],
        a: usize,
        b: usize,
        c: usize,
    ) -> impl Iterator<Item = usize> {
        let x = |s: usize| self.pos[s].x;
        let (lo, hi) = (x(a).min(x(b)).min(x(c)), x(a).max(x(b)).max(x(c)));
        let from = xy.partition_point(|&s| x(s) < lo);
        xy[from..].iter().copied().take_while(move |&s| x(s) <= hi)
    }

    /// Whether site `x` lies in the closed triangle `a b c`.
    pub(super) fn in_triangle(&self, x: usize, a: usize, b: usize, c: usize) -> bool {
        let (d1, d2, d3) = (
            self.orient(a, b, x),
            self.orient(b, c, x),
            self.orient(c, a, x),
        );
        let neg = d1 < 0.0 || d2 < 0.0 || d3 < 0.0;
        let pos = d1 > 0.0 || d2 > 0.0 || d3 > 0.0;
        !(neg && pos)
    }
}

/// The hull of a wedge's sites left as the peeling keeps it (`Polar::renew_hull`): its
/// vertices, and while it can be kept up to date, their cycle.
#[derive(Default)]
pub(super) struct KeptHull {
    /// The vertices, the depot excepted, in no particular order.
    pub(super) vertices: Vec<usize>,
    cycle: Vec<usize>,
    /// Whether `cycle` is the hull's.
    cycled: bool,
}
