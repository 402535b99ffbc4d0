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
