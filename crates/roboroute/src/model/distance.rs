//! Distances between the nodes of an instance.
//!
//! Two conventions for coordinates: `Rounded` is TSPLIB's `nint` of the Euclidean distance (the
//! convention behind CVRPLIB's best-known costs), `Exact` the unrounded Euclidean distance (the
//! seed paper's). Distances are either computed on the fly from coordinates, which keeps memory
//! linear for instances of tens of thousands of sites, or read from a flat row-major matrix
//! (explicit TSPLIB weights, shortest paths on a network), which may be asymmetric.

use super::Point;

/// How Euclidean distances are computed from coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// TSPLIB `nint(sqrt(dx^2 + dy^2))`.
    Rounded,
    /// Unrounded, in double precision.
    Exact,
}

/// The distance function of an instance.
#[derive(Clone, Debug)]
pub enum Distances {
    /// From coordinates, on the fly.
    Euclidean {
        pos: Vec<Point>,
        convention: Convention,
    },
    /// A flat row-major `n x n` matrix (`n` nodes, depot first).
    Matrix { n: usize, d: Vec<f64> },
}

impl Distances {
    /// Distance from node `i` to node `j`.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        match self {
            Distances::Euclidean { pos, convention } => {
                let d = pos[i].dist(&pos[j]);
                match convention {
                    Convention::Exact => d,
                    // nint of a non-negative number: truncation of d + 0.5 (a cast is much
                    // faster than `floor`, which is a library call on baseline x86-64). From
                    // 2^53 every f64 is an integer already (and a cast would saturate at 2^64).
                    Convention::Rounded if d < 9.0e15 => (d + 0.5) as u64 as f64,
                    Convention::Rounded => d,
                }
            }
            Distances::Matrix { n, d } => d[i * n + j],
        }
    }

    /// A lower bound on `get(i, j)` without a square root, for loops that skip what cannot
    /// gain: from coordinates the larger of the two coordinate differences (a relative 1e-12
    /// below it for the rounding of the square root, and half a unit below when distances are
    /// rounded); from a matrix the distance itself.
    #[inline]
    pub fn lower_bound(&self, i: usize, j: usize) -> f64 {
        match self {
            Distances::Euclidean { pos, convention } => {
                let (p, q) = (pos[i], pos[j]);
                let c = (p.x - q.x).abs().max((p.y - q.y).abs()) * (1.0 - 1e-12);
                match convention {
                    Convention::Exact => c,
                    Convention::Rounded => c - 0.5,
                }
            }
            Distances::Matrix { n, d } => d[i * n + j],
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        match self {
            Distances::Euclidean { pos, .. } => pos.len(),
            Distances::Matrix { n, .. } => *n,
        }
    }

    /// Whether there are no nodes at all.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether `get(i, j) == get(j, i)` for all pairs (always true on coordinates).
    pub fn is_symmetric(&self) -> bool {
        match self {
            Distances::Euclidean { .. } => true,
            Distances::Matrix { n, d } => {
                (0..*n).all(|i| (0..i).all(|j| d[i * n + j] == d[j * n + i]))
            }
        }
    }

    /// The distances restricted to the nodes `keep` (in that order).
    pub fn subset(&self, keep: &[usize]) -> Distances {
        match self {
            Distances::Euclidean { pos, convention } => Distances::Euclidean {
                pos: keep.iter().map(|&i| pos[i]).collect(),
                convention: *convention,
            },
            Distances::Matrix { n, d } => {
                let m = keep.len();
                let mut out = Vec::with_capacity(m * m);
                for &i in keep {
                    for &j in keep {
                        out.push(d[i * n + j]);
                    }
                }
                Distances::Matrix { n: m, d: out }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounded_is_tsplib_nint() {
        let pos = vec![
            Point::new(0.0, 0.0),
            Point::new(3.0, 4.0),
            Point::new(1.0, 1.0),
        ];
        let d = Distances::Euclidean {
            pos,
            convention: Convention::Rounded,
        };
        assert_eq!(d.get(0, 1), 5.0);
        assert_eq!(d.get(0, 2), 1.0); // sqrt 2 = 1.414 -> 1
        assert_eq!(d.get(1, 2), 4.0); // sqrt 13 = 3.606 -> 4
    }

    #[test]
    fn the_lower_bound_is_never_above_the_distance() {
        let mut next = crate::testdata::draws(5);
        // Coordinates from a unit to a billion, some on one axis, some repeated.
        let mut pos: Vec<Point> = (0..200)
            .map(|k| {
                let scale = 10f64.powi((next() * 9.0) as i32);
                let (x, y) = (next() * scale, next() * scale);
                match k % 10 {
                    0 => Point::new(x, 0.0),
                    1 => Point::new(0.0, y),
                    _ => Point::new(x, y),
                }
            })
            .collect();
        pos.push(pos[7]);
        for convention in [Convention::Exact, Convention::Rounded] {
            let d = Distances::Euclidean {
                pos: pos.clone(),
                convention,
            };
            let mut tight = 0;
            for i in 0..pos.len() {
                for j in 0..pos.len() {
                    let (lb, dij) = (d.lower_bound(i, j), d.get(i, j));
                    assert!(lb <= dij, "{convention:?} {i} {j}: {lb} above {dij}");
                    tight += usize::from(lb >= 0.7 * dij);
                }
            }
            // A bound worth having: within 30% of the distance for most pairs.
            assert!(tight > pos.len() * pos.len() / 2, "{convention:?}: {tight}");
        }
        let m = Distances::Matrix {
            n: 2,
            d: vec![0., 3., 4., 0.],
        };
        assert_eq!((m.lower_bound(0, 1), m.lower_bound(1, 0)), (3.0, 4.0));
    }

    #[test]
    fn subset_of_a_matrix_keeps_asymmetry() {
        let d = Distances::Matrix {
            n: 3,
            d: vec![0., 1., 2., 3., 0., 4., 5., 6., 0.],
        };
        let s = d.subset(&[0, 2]);
        assert_eq!((s.get(0, 1), s.get(1, 0)), (2.0, 5.0));
        assert!(!s.is_symmetric());
    }
}
