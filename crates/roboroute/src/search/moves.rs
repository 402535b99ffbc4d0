//! The moves of the granular local search (HGS-CVRP's `move1` to `move9`), each evaluated in
//! O(1) from the routes' prefix data and applied by rewriting the routes it touches. With
//! `u` a site, `x` its successor, `v` a site or a start depot and `y` its successor:
//! relocate `u` (1), `(u, x)` (2) or `(x, u)` (3) after `v`; swap `u` and `v` (4), `(u, x)` and
//! `v` (5), `(u, x)` and `(v, y)` (6); 2-opt within a route (7); 2-opt* joining `u` to `v` with
//! both pieces reversed (8) or `u` to `y` and `v` to `x` (9). Reversals are priced with the
//! cached reversal cost, so the moves stay exact on asymmetric distances.

use super::ls::{Ls, Removal};

impl Ls<'_> {
    /// Moves between site `u` and its neighbour site `v`; true when one was applied.
    pub(crate) fn pair_moves(&mut self, rm: &Removal, v: u32) -> bool {
        let u = rm.u;
        debug_assert_eq!(*rm, self.removal_of(u), "stale removal data");
        let intra = self.nodes[u as usize].route == self.nodes[v as usize].route;
        self.relocate(rm, v)
            || (u <= v && self.swap11(rm, v))
            || self.swap21(rm, v)
            || (u <= v && self.swap22(rm, v))
            || (intra && self.two_opt(u, v))
            || (!intra && (self.two_opt_star_rev(u, v) || self.two_opt_star(u, v)))
    }

    /// Moves that put `u` right after the start depot `depot` of a neighbour's route.
    pub(crate) fn depot_moves(&mut self, rm: &Removal, depot: u32) -> bool {
        let u = rm.u;
        debug_assert_eq!(*rm, self.removal_of(u), "stale removal data");
        let intra = self.nodes[u as usize].route == self.nodes[depot as usize].route;
        self.relocate(rm, depot) || (!intra && self.two_opt_star_rev(u, depot))
    }

    /// Moves of `u` into the empty route starting at `depot`.
    pub(crate) fn empty_moves(&mut self, rm: &Removal, depot: u32) -> bool {
        let u = rm.u;
        debug_assert_eq!(*rm, self.removal_of(u), "stale removal data");
        self.relocate(rm, depot) || self.two_opt_star(u, depot)
    }

    /// Relocates `u` (kind 1), `(u, x)` (2) or `(x, u)` (3) after `v`, the first of the three
    /// that improves. One function for the three kinds, which share their reads of `v`'s side
    /// and their distances (`d(v, y)` in all three, `d(v, u)` in 1 and 2, `d(u, y)` in 1 and 3).
    fn relocate(&mut self, rm: &Removal, v: u32) -> bool {
        let u = rm.u;
        let nv = self.nodes[v as usize];
        let y = nv.next;
        if u == y {
            return false;
        }
        let (ru, rv) = (self.nodes[u as usize].route as usize, nv.route as usize);
        let (dvy, dvu, duy) = (self.dd(v, y), self.dd(v, u), self.dd(u, y));
        if self.relocate_kind(rm, v, (ru, rv), 1, rm.rem1, dvu + duy - dvy) {
            return true;
        }
        let x = rm.x;
        if self.is_depot(x) || v == x {
            return false;
        }
        let ins2 = dvu + rm.dux + self.dd(x, y) - dvy;
        self.relocate_kind(rm, v, (ru, rv), 2, rm.rem2, ins2)
            || self.relocate_kind(
                rm,
                v,
                (ru, rv),
                3,
                rm.rem2,
                self.dd(v, x) + rm.dxu + duy - dvy,
            )
    }

    /// Relocate of kind `kind` from route `ru` into `rv` (after `v`), which changes their
    /// distances by `rem` and `ins`: applied when it improves.
    #[inline(always)]
    fn relocate_kind(
        &mut self,
        rm: &Removal,
        v: u32,
        (ru, rv): (usize, usize),
        kind: u8,
        rem: i64,
        ins: i64,
    ) -> bool {
        if self.hopeless(ru, rem, rv, ins) {
            return false;
        }
        let (len, tseg) = if kind == 1 { (1, rm.t1) } else { (2, rm.t2) };
        let (a, b) = (&self.routes[ru], &self.routes[rv]);
        let delta = if ru != rv {
            self.delta2(
                ru,
                (a.dist + rem, a.task - tseg, a.sites - len),
                rv,
                (b.dist + ins, b.task + tseg, b.sites + len),
            )
        } else {
            self.delta1(ru, (a.dist + rem + ins, a.task, a.sites))
        };
        if self.worse(delta, ru, rv) {
            return false;
        }
        self.apply_relocate(rm, v, kind, delta)
    }

    /// Applies the relocate of kind `kind` of `u`'s side after `v`, of cost change `delta`.
    #[inline(never)]
    fn apply_relocate(&mut self, rm: &Removal, v: u32, kind: u8, delta: f64) -> bool {
        let (u, x) = (rm.u, rm.x);
        let (nu, nv) = (self.nodes[u as usize], self.nodes[v as usize]);
        let (ru, rv) = (nu.route as usize, nv.route as usize);
        let len = if kind == 1 { 1 } else { 2 };
        let iu = nu.pos as usize - 1;
        let seg: [u32; 2] = if kind == 3 { [x, u] } else { [u, x] };
        let mut ba = std::mem::take(&mut self.ba);
        self.collect(ru, &mut ba);
        ba.drain(iu..iu + len);
        if ru != rv {
            let mut bb = std::mem::take(&mut self.bb);
            self.collect(rv, &mut bb);
            let at = nv.pos as usize;
            for (k, &s) in seg[..len].iter().enumerate() {
                bb.insert(at + k, s);
            }
            self.bb = bb;
        } else {
            let mut at = nv.pos as usize;
            if nv.pos > nu.pos {
                at -= len;
            }
            for (k, &s) in seg[..len].iter().enumerate() {
                ba.insert(at + k, s);
            }
        }
        self.ba = ba;
        self.commit(ru, rv, delta, "relocate")
    }

    /// Swaps sites `u` and `v`.
    fn swap11(&mut self, rm: &Removal, v: u32) -> bool {
        let u = rm.u;
        let (nu, nv) = (self.nodes[u as usize], self.nodes[v as usize]);
        let (x, y, pu, pv) = (rm.x, nv.next, rm.pu, nv.prev);
        if u == pv || u == y {
            return false;
        }
        let (ru, rv) = (nu.route as usize, nv.route as usize);
        let ddu = self.dd(pu, v) + self.dd(v, x) - rm.around1;
        let ddv = self.dd(pv, u) + self.dd(u, y) - self.dd(pv, v) - self.dd(v, y);
        if self.hopeless(ru, ddu, rv, ddv) {
            return false;
        }
        let (a, b) = (&self.routes[ru], &self.routes[rv]);
        let (tu, tv) = (rm.t1, self.t(v));
        let delta = if ru != rv {
            self.delta2(
                ru,
                (a.dist + ddu, a.task - tu + tv, a.sites),
                rv,
                (b.dist + ddv, b.task - tv + tu, b.sites),
            )
        } else {
            self.delta1(ru, (a.dist + ddu + ddv, a.task, a.sites))
        };
        if self.worse(delta, ru, rv) {
            return false;
        }
        let (iu, iv) = (nu.pos as usize - 1, nv.pos as usize - 1);
        let mut ba = std::mem::take(&mut self.ba);
        self.collect(ru, &mut ba);
        if ru != rv {
            let mut bb = std::mem::take(&mut self.bb);
            self.collect(rv, &mut bb);
            ba[iu] = v;
            bb[iv] = u;
            self.bb = bb;
        } else {
            ba.swap(iu, iv);
        }
        self.ba = ba;
        self.commit(ru, rv, delta, "swap11")
    }

    /// Swaps `(u, x)` with `v`.
    fn swap21(&mut self, rm: &Removal, v: u32) -> bool {
        let u = rm.u;
        let (nu, nv) = (self.nodes[u as usize], self.nodes[v as usize]);
        let (x, y, pu, pv) = (rm.x, nv.next, rm.pu, nv.prev);
        if self.is_depot(x) || u == pv || x == pv || u == y {
            return false;
        }
        let nx = rm.nx;
        let (ru, rv) = (nu.route as usize, nv.route as usize);
        let ux = rm.dux;
        let ddu = self.dd(pu, v) + self.dd(v, nx) - rm.around2;
        let ddv = self.dd(pv, u) + ux + self.dd(x, y) - self.dd(pv, v) - self.dd(v, y);
        if self.hopeless(ru, ddu, rv, ddv) {
            return false;
        }
        let (a, b) = (&self.routes[ru], &self.routes[rv]);
        let (tp, tv) = (rm.t2, self.t(v));
        let delta = if ru != rv {
            self.delta2(
                ru,
                (a.dist + ddu, a.task - tp + tv, a.sites - 1),
                rv,
                (b.dist + ddv, b.task - tv + tp, b.sites + 1),
            )
        } else {
            self.delta1(ru, (a.dist + ddu + ddv, a.task, a.sites))
        };
        if self.worse(delta, ru, rv) {
            return false;
        }
        let mut ba = std::mem::take(&mut self.ba);
        if ru != rv {
            self.collect(ru, &mut ba);
            let mut bb = std::mem::take(&mut self.bb);
            self.collect(rv, &mut bb);
            let (iu, iv) = (nu.pos as usize - 1, nv.pos as usize - 1);
            ba[iu] = v;
            ba.remove(iu + 1);
            bb[iv] = u;
            bb.insert(iv + 1, x);
            self.bb = bb;
        } else {
            let mut bc = std::mem::take(&mut self.bc);
            self.collect(ru, &mut bc);
            ba.clear();
            for &e in &bc {
                if e == u {
                    ba.push(v);
                } else if e == x {
                } else if e == v {
                    ba.push(u);
                    ba.push(x);
                } else {
                    ba.push(e);
                }
            }
            self.bc = bc;
        }
        self.ba = ba;
        self.commit(ru, rv, delta, "swap21")
    }

    /// Swaps `(u, x)` with `(v, y)`.
    fn swap22(&mut self, rm: &Removal, v: u32) -> bool {
        let u = rm.u;
        let (nu, nv) = (self.nodes[u as usize], self.nodes[v as usize]);
        let (x, y, pu, pv) = (rm.x, nv.next, rm.pu, nv.prev);
        if self.is_depot(x) || self.is_depot(y) || y == pu || u == y || x == v {
            return false;
        }
        let (nx, ny) = (rm.nx, self.nodes[y as usize].next);
        if v == nx {
            return false;
        }
        let (ru, rv) = (nu.route as usize, nv.route as usize);
        let (ux, vy) = (rm.dux, self.dd(v, y));
        let ddu = self.dd(pu, v) + vy + self.dd(y, nx) - rm.around2;
        let ddv = self.dd(pv, u) + ux + self.dd(x, ny) - self.dd(pv, v) - vy - self.dd(y, ny);
        if self.hopeless(ru, ddu, rv, ddv) {
            return false;
        }
        let (a, b) = (&self.routes[ru], &self.routes[rv]);
        let (tp, tq) = (rm.t2, self.t(v) + self.t(y));
        let delta = if ru != rv {
            self.delta2(
                ru,
                (a.dist + ddu, a.task - tp + tq, a.sites),
                rv,
                (b.dist + ddv, b.task - tq + tp, b.sites),
            )
        } else {
            self.delta1(ru, (a.dist + ddu + ddv, a.task, a.sites))
        };
        if self.worse(delta, ru, rv) {
            return false;
        }
        let (iu, iv) = (nu.pos as usize - 1, nv.pos as usize - 1);
        let mut ba = std::mem::take(&mut self.ba);
        self.collect(ru, &mut ba);
        if ru != rv {
            let mut bb = std::mem::take(&mut self.bb);
            self.collect(rv, &mut bb);
            (ba[iu], ba[iu + 1], bb[iv], bb[iv + 1]) = (v, y, u, x);
            self.bb = bb;
        } else {
            ba.swap(iu, iv);
            ba.swap(iu + 1, iv + 1);
        }
        self.ba = ba;
        self.commit(ru, rv, delta, "swap22")
    }

    /// 2-opt within one route: reverses the path from `x` to `v`.
    fn two_opt(&mut self, u: u32, v: u32) -> bool {
        let (nu, nv) = (self.nodes[u as usize], self.nodes[v as usize]);
        let (x, y) = (nu.next, nv.next);
        if nu.pos > nv.pos || x == v {
            return false;
        }
        let r = nu.route as usize;
        let rev = nv.cum_rev - self.nodes[x as usize].cum_rev;
        let dd = self.dd(u, v) + self.dd(x, y) - self.dd(u, x) - self.dd(v, y) + rev;
        if self.hopeless(r, dd, r, 0) {
            return false;
        }
        let a = &self.routes[r];
        let delta = self.delta1(r, (a.dist + dd, a.task, a.sites));
        if self.worse(delta, r, r) {
            return false;
        }
        let mut ba = std::mem::take(&mut self.ba);
        self.collect(r, &mut ba);
        ba[nu.pos as usize..nv.pos as usize].reverse();
        self.ba = ba;
        self.commit(r, r, delta, "two_opt")
    }

    /// 2-opt* joining `u` to `v`: routes become `start..u, v..start` reversed and
    /// `end..x` reversed then `y..end`.
    fn two_opt_star_rev(&mut self, u: u32, v: u32) -> bool {
        let (nu, nv) = (self.nodes[u as usize], self.nodes[v as usize]);
        let (x, y) = (nu.next, nv.next);
        let (nx, ny) = (self.nodes[x as usize], self.nodes[y as usize]);
        let (ru, rv) = (nu.route as usize, nv.route as usize);
        let (a, b) = (&self.routes[ru], &self.routes[rv]);
        let rev_u = self.nodes[a.end as usize].cum_rev;
        let da = nu.cum_dist + self.dd(u, v) + nv.cum_dist + nv.cum_rev;
        let db =
            (a.dist - nx.cum_dist) + (rev_u - nx.cum_rev) + self.dd(x, y) + (b.dist - ny.cum_dist);
        let sa = (nu.pos + nv.pos) as usize;
        let sb = a.sites + b.sites - sa;
        let db = if sb == 0 { 0 } else { db };
        if self.hopeless(ru, da - a.dist, rv, db - b.dist) {
            return false;
        }
        let ta = nu.cum_task + nv.cum_task;
        let delta = self.delta2(ru, (da, ta, sa), rv, (db, a.task + b.task - ta, sb));
        if self.worse(delta, ru, rv) {
            return false;
        }
        let mut ba = std::mem::take(&mut self.ba);
        let mut bb = std::mem::take(&mut self.bb);
        let mut bc = std::mem::take(&mut self.bc);
        self.collect(ru, &mut bc);
        self.collect(rv, &mut bb);
        ba.clear();
        ba.extend_from_slice(&bc[..nu.pos as usize]);
        ba.extend(bb[..nv.pos as usize].iter().rev());
        bb.drain(..nv.pos as usize);
        let tail = &bc[nu.pos as usize..];
        for (k, &s) in tail.iter().rev().enumerate() {
            bb.insert(k, s);
        }
        (self.ba, self.bb, self.bc) = (ba, bb, bc);
        self.commit(ru, rv, delta, "two_opt_star_rev")
    }

    /// 2-opt* joining `u` to `y` and `v` to `x`.
    fn two_opt_star(&mut self, u: u32, v: u32) -> bool {
        let (nu, nv) = (self.nodes[u as usize], self.nodes[v as usize]);
        let (x, y) = (nu.next, nv.next);
        let (nx, ny) = (self.nodes[x as usize], self.nodes[y as usize]);
        let (ru, rv) = (nu.route as usize, nv.route as usize);
        let (a, b) = (&self.routes[ru], &self.routes[rv]);
        let sa = nu.pos as usize + b.sites - nv.pos as usize;
        let sb = nv.pos as usize + a.sites - nu.pos as usize;
        let da = nu.cum_dist + self.dd(u, y) + b.dist - ny.cum_dist;
        let db = if sb == 0 {
            0
        } else {
            nv.cum_dist + self.dd(v, x) + a.dist - nx.cum_dist
        };
        if self.hopeless(ru, da - a.dist, rv, db - b.dist) {
            return false;
        }
        let ta = nu.cum_task + b.task - nv.cum_task;
        let delta = self.delta2(ru, (da, ta, sa), rv, (db, a.task + b.task - ta, sb));
        if self.worse(delta, ru, rv) {
            return false;
        }
        let mut ba = std::mem::take(&mut self.ba);
        let mut bb = std::mem::take(&mut self.bb);
        let mut bc = std::mem::take(&mut self.bc);
        self.collect(ru, &mut bc);
        self.collect(rv, &mut bb);
        ba.clear();
        ba.extend_from_slice(&bc[..nu.pos as usize]);
        ba.extend_from_slice(&bb[nv.pos as usize..]);
        bb.truncate(nv.pos as usize);
        bb.extend_from_slice(&bc[nu.pos as usize..]);
        (self.ba, self.bb, self.bc) = (ba, bb, bc);
        self.commit(ru, rv, delta, "two_opt_star")
    }
}
