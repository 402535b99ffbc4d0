//! SWAP* (Vidal 2022, Section 5): exchanges a site `u` of route `a` with a site `v` of route
//! `b`, each inserted at its best position in the other route rather than in the other's place.
//! Each site's three best insertion positions into the other route are computed once per pair of
//! routes; the best position with the partner removed is then among those three or the partner's
//! place (Vidal's Theorem 1). Relocations of one site between the two routes are evaluated on the
//! way, as in HGS-CVRP, and the best move is applied; under the crossing guard the best few are
//! offered to the guard in turn (`GUARD_TRIES`). The insertion positions of a site into a route
//! are cached until the route changes (when slots times nodes stays below `CACHE_MAX`).
//! The scan reads the other route as flat arrays (`Flat`); from coordinates, the distances from
//! a site to all its stops come in one vectorised pass (`fixed::coord_row`): on Brussels1
//! (15,000 sites) `--iterations 1500 --crossings allow` takes 23.1 s of CPU against 25.3 s, the
//! same plan.

use super::fixed::{Dist, coord_row};
use super::ls::Ls;
use super::top::{PairMove, Top};

/// A route as flat arrays for SWAP*'s scan: its stops with the depot at both ends, its edge
/// lengths, the stops' coordinates (distances from coordinates), and the distances from the
/// site being placed to each stop.
#[derive(Default)]
pub(crate) struct Flat {
    stops: Vec<u32>,
    edges: Vec<i64>,
    xs: Vec<f64>,
    ys: Vec<f64>,
    roots: Vec<f64>,
    row: Vec<i64>,
    /// From coordinates without the insertion cache: the rows of every site of route `a`
    /// (side 0: `preprocess(a, b)`) and of route `b` (side 1), `width[side]` entries each,
    /// in route order; empty otherwise.
    rows: [Vec<i64>; 2],
    width: [usize; 2],
    /// d(prev, next) around each site, from its last `preprocess`.
    skip: Vec<i64>,
}

impl Flat {
    /// Site `u`'s row of distances to the stops of the other route, when kept: `u` at route
    /// position `pos` (from 1) on `side`.
    #[inline]
    fn row_of(&self, side: usize, pos: u32) -> Option<&[i64]> {
        let w = self.width[side];
        let at = (pos as usize - 1) * w;
        self.rows[side].get(at..at + w)
    }
}

/// How many of a pair's best moves SWAP* offers the crossing guard, best first, until one is
/// allowed. The guard refuses most moves: on Ghent1 and Flanders2 it allowed 2% of the pairs'
/// best moves, so offering only the best wasted 98% of the scans that found a move. `bench
/// XXL/Instances --time-limit 60` (seed 1, side by side): 12.05% above the best-known costs with
/// 64, 12.52% with 32, 12.41% with 16, 14.05% with the best alone; seed 2: 12.31% with 64,
/// 12.36% with 256.
const GUARD_TRIES: usize = 64;

impl Ls<'_> {
    /// Removal gains of route `a`'s sites and their three best insertions into route `b`.
    fn preprocess(&mut self, a: usize, b: usize, side: usize) {
        let (ra, rb) = (self.routes[a], self.routes[b]);
        let cached = !self.cache_when.is_empty();
        let data = self.d;
        let sym = data.symmetric;
        let coords = match &data.dist {
            Dist::Coords {
                pos,
                scale,
                rounded,
            } => Some((pos, *scale, *rounded)),
            _ => None,
        };
        // Route b as flat arrays (stops with the depot at both ends, and edge lengths), so that
        // the inner loop reads memory in order instead of chasing links.
        let mut f = std::mem::take(&mut self.pb);
        f.stops.clear();
        f.edges.clear();
        f.stops.push(0u32);
        let mut p = self.nodes[rb.start as usize].next;
        while p != rb.end {
            f.stops.push(p);
            p = self.nodes[p as usize].next;
        }
        f.stops.push(0);
        for w in f.stops.windows(2) {
            f.edges.push(data.d(w[0] as usize, w[1] as usize));
        }
        if let Some((pos, _, _)) = coords {
            f.xs.clear();
            f.ys.clear();
            f.xs.extend(f.stops.iter().map(|&s| pos[s as usize].x));
            f.ys.extend(f.stops.iter().map(|&s| pos[s as usize].y));
        }
        // Every row is computed (none comes from the cache): keep them for the scan of pairs.
        let keep_rows = coords.is_some() && !cached;
        f.rows[side].clear();
        f.width[side] = f.stops.len();
        if f.skip.len() < data.nodes {
            f.skip.resize(data.nodes, 0);
        }
        let mut u = self.nodes[ra.start as usize].next;
        while u != ra.end {
            let nu = self.nodes[u as usize];
            let skip = self.dd(nu.prev, nu.next);
            f.skip[u as usize] = skip;
            self.nodes[u as usize].removal = skip - self.dd(nu.prev, u) - self.dd(u, nu.next);
            let at = b * data.nodes + u as usize;
            if cached && self.cache_when[at] >= rb.modified {
                self.ins[u as usize] = self.cache[at];
                u = nu.next;
                continue;
            }
            let su = u as usize;
            // `row[i]`: d(u, stop i), all at once from coordinates (symmetric), else read one
            // by one from the matrix.
            match coords {
                Some((pos, scale, rounded)) => {
                    coord_row(
                        pos[su],
                        (&f.xs, &f.ys),
                        (scale, rounded),
                        &mut f.roots,
                        &mut f.row,
                    );
                    debug_assert!(
                        f.stops
                            .iter()
                            .zip(&f.row)
                            .all(|(&q, &r)| r == data.d(su, q as usize)),
                        "SWAP*'s distances from coordinates differ from the search's"
                    );
                }
                None => {
                    f.row.clear();
                    f.row
                        .extend(f.stops.iter().map(|&q| data.d(su, q as usize)));
                }
            }
            if keep_rows {
                f.rows[side].extend_from_slice(&f.row);
            }
            let mut best = [(i64::MAX, 0u32); 3];
            for i in 0..f.edges.len() {
                let d_pu = if sym {
                    f.row[i]
                } else {
                    data.d(f.stops[i] as usize, su)
                };
                let c = d_pu + f.row[i + 1] - f.edges[i];
                if c < best[2].0 {
                    let node = if i == 0 { rb.start } else { f.stops[i] };
                    best[2] = (c, node);
                    if best[2].0 < best[1].0 {
                        best.swap(1, 2);
                        if best[1].0 < best[0].0 {
                            best.swap(0, 1);
                        }
                    }
                }
            }
            self.ins[u as usize] = best;
            if cached {
                self.cache[at] = best;
                self.cache_when[at] = self.moves;
            }
            u = nu.next;
        }
        self.pb = f;
    }

    /// Cheapest insertion of `v` (of the other route) into `u`'s route once `u` is removed:
    /// (distance change, node to insert after). `row`: `v`'s distances to the stops of `u`'s
    /// route when `preprocess` kept them, else the distances are computed.
    #[inline]
    fn insert_without(&self, v: u32, u: u32, row: Option<&[i64]>) -> (i64, u32) {
        let nu = self.nodes[u as usize];
        let mut best = (i64::MAX, 0);
        for &(c, p) in &self.ins[v as usize] {
            if c != i64::MAX && p != u && self.nodes[p as usize].next != u {
                best = (c, p);
                break;
            }
        }
        let computed = || self.dd(nu.prev, v) + self.dd(v, nu.next) - self.dd(nu.prev, nu.next);
        let place = match row {
            Some(r) => {
                let i = nu.pos as usize;
                let kept = r[i - 1] + r[i + 1] - self.pb.skip[u as usize];
                debug_assert_eq!(kept, computed(), "a kept row differs from the distances");
                kept
            }
            None => computed(),
        };
        if place < best.0 {
            best = (place, nu.prev);
        }
        best
    }

    /// Applies the best SWAP* (or relocation) between routes `a` and `b`; true when one was.
    /// Under the crossing guard the best `GUARD_TRIES` are tried in turn, best first, until
    /// the guard allows one.
    pub(crate) fn swap_star(&mut self, a: usize, b: usize) -> bool {
        if self.guard.is_some() {
            self.swap_star_of::<GUARD_TRIES>(a, b)
        } else {
            self.swap_star_of::<1>(a, b)
        }
    }

    /// SWAP* between routes `a` and `b`, trying the `N` best moves in turn.
    fn swap_star_of<const N: usize>(&mut self, a: usize, b: usize) -> bool {
        self.preprocess(a, b, 0);
        self.preprocess(b, a, 1);
        let (ra, rb) = (self.routes[a], self.routes[b]);
        let mut top = Top::<N>::new(-self.eps);
        let mut u = self.nodes[ra.start as usize].next;
        while u != ra.end {
            let (nu, tu) = (self.nodes[u as usize], self.d.task[u as usize]);
            let mut v = self.nodes[rb.start as usize].next;
            while v != rb.end {
                let (nv, tv) = (self.nodes[v as usize], self.d.task[v as usize]);
                let (ta, tb) = (ra.task - tu + tv, rb.task - tv + tu);
                let lb = self.delta2(
                    a,
                    (ra.dist + nu.removal, ta, ra.sites),
                    b,
                    (rb.dist + nv.removal, tb, rb.sites),
                );
                if lb < top.bar() {
                    let (row_u, row_v) = (self.pb.row_of(0, nu.pos), self.pb.row_of(1, nv.pos));
                    let (cv, pv) = self.insert_without(v, u, row_v);
                    let (cu, pu) = self.insert_without(u, v, row_u);
                    let delta = self.delta2(
                        a,
                        (ra.dist + nu.removal + cv, ta, ra.sites),
                        b,
                        (rb.dist + nv.removal + cu, tb, rb.sites),
                    );
                    if delta < top.bar() {
                        top.offer(PairMove {
                            delta,
                            u,
                            v,
                            pos_v: pv,
                            pos_u: pu,
                        });
                    }
                }
                v = nv.next;
            }
            // Relocation of u into b.
            let (c, p) = self.ins[u as usize][0];
            if c != i64::MAX {
                let delta = self.delta2(
                    a,
                    (ra.dist + nu.removal, ra.task - tu, ra.sites - 1),
                    b,
                    (rb.dist + c, rb.task + tu, rb.sites + 1),
                );
                if delta < top.bar() {
                    top.offer(PairMove {
                        delta,
                        u,
                        v: 0,
                        pos_v: 0,
                        pos_u: p,
                    });
                }
            }
            u = nu.next;
        }
        let mut v = self.nodes[rb.start as usize].next;
        while v != rb.end {
            let nv = self.nodes[v as usize];
            let tv = self.d.task[v as usize];
            let (c, p) = self.ins[v as usize][0];
            if c != i64::MAX {
                let delta = self.delta2(
                    a,
                    (ra.dist + c, ra.task + tv, ra.sites + 1),
                    b,
                    (rb.dist + nv.removal, rb.task - tv, rb.sites - 1),
                );
                if delta < top.bar() {
                    top.offer(PairMove {
                        delta,
                        u: 0,
                        v,
                        pos_v: p,
                        pos_u: 0,
                    });
                }
            }
            v = nv.next;
        }
        for best in top.moves() {
            let mut ba = std::mem::take(&mut self.ba);
            let mut bb = std::mem::take(&mut self.bb);
            self.splice(a, best.u, best.v, best.pos_v, &mut ba);
            self.splice(b, best.v, best.u, best.pos_u, &mut bb);
            (self.ba, self.bb) = (ba, bb);
            if self.commit(a, b, best.delta, "swap_star") {
                return true;
            }
        }
        false
    }

    /// Route `r` without `out` (0: none) and with `add` (0: none) after node `after`.
    fn splice(&self, r: usize, out: u32, add: u32, after: u32, buf: &mut Vec<u32>) {
        buf.clear();
        let route = self.routes[r];
        if add != 0 && after == route.start {
            buf.push(add);
        }
        let mut e = self.nodes[route.start as usize].next;
        while e != route.end {
            if e != out {
                buf.push(e);
            }
            if add != 0 && e == after {
                buf.push(add);
            }
            e = self.nodes[e as usize].next;
        }
    }
}
