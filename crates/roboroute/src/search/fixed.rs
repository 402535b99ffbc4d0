//! Fixed-point distances of the search (`Dist`): a dense matrix of 32- or 64-bit entries, or
//! distances computed from coordinates, and the power-of-ten scale that keeps every distance
//! within `MAX_FIXED` units whatever the instance's units.

use crate::model::Point;

/// Fixed-point distances.
#[derive(Clone, Debug)]
pub(crate) enum Dist {
    Dense {
        n: usize,
        d: Vec<i64>,
    },
    /// A dense matrix whose entries fit in 32 bits: half the memory, so that twice the nodes
    /// stay in cache.
    Dense32 {
        n: usize,
        d: Vec<i32>,
    },
    Coords {
        pos: Vec<Point>,
        scale: f64,
        rounded: bool,
    },
}

impl Dist {
    /// Distance from node `i` to node `j` in fixed point.
    #[inline(always)]
    pub(crate) fn get(&self, i: usize, j: usize) -> i64 {
        match self {
            Dist::Dense { n, d } => d[i * n + j],
            Dist::Dense32 { n, d } => d[i * n + j] as i64,
            Dist::Coords {
                pos,
                scale,
                rounded,
            } => coord_dist(pos[i], pos[j], *scale, *rounded),
        }
    }
}

/// Distances from `p` to the points `(xs[i], ys[i])` into `out`, each as `coord_dist` gives it,
/// with `roots` as scratch: the square roots in one pass over flat arrays, which the compiler
/// vectorises, then the conversions to fixed point (whose saturating casts keep a loop scalar).
/// SWAP*'s scan of a route's insertion positions from coordinates.
pub(super) fn coord_row(
    p: Point,
    (xs, ys): (&[f64], &[f64]),
    (scale, rounded): (f64, bool),
    roots: &mut Vec<f64>,
    out: &mut Vec<i64>,
) {
    let n = xs.len().min(ys.len());
    roots.clear();
    roots.resize(n, 0.0);
    for ((r, &x), &y) in roots.iter_mut().zip(&xs[..n]).zip(&ys[..n]) {
        *r = ((p.x - x) * (p.x - x) + (p.y - y) * (p.y - y)).sqrt();
    }
    out.clear();
    if rounded {
        out.extend(roots.iter().map(|&d| (d + 0.5) as i64));
    } else {
        out.extend(roots.iter().map(|&d| (d * scale + 0.5) as i64));
    }
}

#[inline(always)]
pub(super) fn coord_dist(a: Point, b: Point, scale: f64, rounded: bool) -> i64 {
    let d = ((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y)).sqrt();
    // `d >= 0`, so truncation is `floor`: `f64::floor`/`round` are library calls without
    // SSE4.1 and cost a fifth of the search's time on X-n1001-k43 (perf).
    if rounded {
        (d + 0.5) as i64
    } else {
        (d * scale + 0.5) as i64
    }
}

/// Largest fixed-point distance the scale allows, so that sums over routes and penalised costs
/// stay far inside `i64`.
pub(super) const MAX_FIXED: f64 = 1e12;

/// Fixed-point scale for values up to `max`: 1 when every value is integral, else the largest
/// power of ten (at most 10^6, or more while `max * scale` stays below 10^6: coordinates in
/// degrees or kilometres) that keeps `max * scale` below `MAX_FIXED`; below 1 (a power of ten)
/// when `max` itself is above it (coordinates of 1e12 and more), so that the search works on
/// coarser distances instead of overflowing.
pub(super) fn scale_for(max: f64, integral: bool) -> f64 {
    let mut s = 1.0;
    if !(max.is_finite() && max > 0.0) {
        return s;
    }
    while max * s > MAX_FIXED {
        s /= 10.0;
    }
    if integral {
        return s;
    }
    while max * s * 10.0 <= MAX_FIXED && (s < 1e6 || max * s * 10.0 <= 1e6) {
        s *= 10.0;
    }
    s
}

/// The dense matrix of `n` nodes whose entry `k` (row-major) is `at(k)`, with 32-bit entries;
/// `None` when one does not fit (checked first, so that no wider copy is ever held).
pub(super) fn dense32(n: usize, at: impl Fn(usize) -> i64) -> Option<Dist> {
    (0..n * n)
        .all(|k| i32::try_from(at(k)).is_ok())
        .then(|| Dist::Dense32 {
            n,
            d: (0..n * n).map(|k| at(k) as i32).collect(),
        })
}

/// The same with 64-bit entries.
pub(super) fn dense64(n: usize, at: impl Fn(usize) -> i64) -> Dist {
    Dist::Dense {
        n,
        d: (0..n * n).map(at).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_of_distances_equals_the_distances_one_by_one() {
        let pts: Vec<Point> = (0..37u64)
            .map(|i| {
                let h = (i + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15);
                Point::new(
                    (h % 100_000) as f64 / 7.0,
                    (h / 100_000 % 100_000) as f64 / 3.0,
                )
            })
            .collect();
        let xs: Vec<f64> = pts.iter().map(|p| p.x).collect();
        let ys: Vec<f64> = pts.iter().map(|p| p.y).collect();
        let (mut roots, mut row) = (Vec::new(), Vec::new());
        for (scale, rounded) in [(1.0, true), (1e6, false), (0.1, false)] {
            for &p in &pts[..5] {
                coord_row(p, (&xs, &ys), (scale, rounded), &mut roots, &mut row);
                let want: Vec<i64> = pts
                    .iter()
                    .map(|&q| coord_dist(p, q, scale, rounded))
                    .collect();
                assert_eq!(row, want, "scale {scale}, rounded {rounded}");
            }
        }
    }
}
