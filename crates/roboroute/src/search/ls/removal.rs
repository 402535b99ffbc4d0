//! Site `u`'s side of the local search's moves (its neighbours, the edges around it, what
//! removing `u` or `(u, x)` changes), computed once per site of the loop and again after each
//! applied move, instead of once per neighbour and move (HGS-CVRP keeps the same per-site data
//! in its loop, Vidal 2022, Section 4). `moves` reads it; debug builds assert that it is never
//! stale.

use super::Ls;

/// The data of site `u`'s side of a move (its removal and the edges around it), the same for
/// every neighbour `v` until a move is applied (`Ls::removal_of` after each).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Removal {
    pub(crate) u: u32,
    /// `u`'s predecessor and successor, and the successor's successor (`x` when `x` is a
    /// depot).
    pub(crate) pu: u32,
    pub(crate) x: u32,
    pub(crate) nx: u32,
    /// Distances `u` to `x` and back.
    pub(crate) dux: i64,
    pub(crate) dxu: i64,
    /// Length of the edges into and out of `u`, and of `(u, x)` with the edges around it (0
    /// when `x` is a depot).
    pub(crate) around1: i64,
    pub(crate) around2: i64,
    /// Distance change of removing `u`, and `(u, x)` (0 when `x` is a depot).
    pub(crate) rem1: i64,
    pub(crate) rem2: i64,
    /// Task energy of `u`, and of `u` and `x` (of `u` when `x` is a depot).
    pub(crate) t1: f64,
    pub(crate) t2: f64,
}

impl Ls<'_> {
    /// `u`'s side of a move in the current routes.
    #[inline]
    pub(crate) fn removal_of(&self, u: u32) -> Removal {
        let nu = self.nodes[u as usize];
        let (x, pu) = (nu.next, nu.prev);
        let (dux, dxu) = (self.dd(u, x), self.dd(x, u));
        let dpu = self.dd(pu, u);
        let t1 = self.t(u);
        let mut r = Removal {
            u,
            pu,
            x,
            nx: x,
            dux,
            dxu,
            around1: dpu + dux,
            around2: 0,
            rem1: self.dd(pu, x) - dpu - dux,
            rem2: 0,
            t1,
            t2: t1,
        };
        if !self.is_depot(x) {
            r.nx = self.nodes[x as usize].next;
            r.around2 = dpu + dux + self.dd(x, r.nx);
            r.rem2 = self.dd(pu, r.nx) - r.around2;
            r.t2 = t1 + self.t(x);
        }
        r
    }
}
