//! SWAP*'s kept moves for a pair of routes (`swapstar`): the best few found by its scan, best
//! first, in a fixed array (no allocation inside the local search). Without the crossing guard
//! only the best is kept, as in HGS-CVRP (Vidal 2022, Section 5); under the guard the next
//! best are there for when the guard refuses the best.

/// A move found for a pair of routes `a` and `b`: exchange (`u` of `a`, `v` of `b`; `v` goes
/// into `a` after `pos_v`, `u` into `b` after `pos_u`) or relocation (`v` or `u` is 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PairMove {
    pub delta: f64,
    pub u: u32,
    pub v: u32,
    pub pos_v: u32,
    pub pos_u: u32,
}

/// The best moves found so far, best first: at most `N` of those below `floor`, the earliest
/// first among moves of equal delta, as a stable sort of every offered move would keep them.
pub(crate) struct Top<const N: usize> {
    list: [PairMove; N],
    len: usize,
    floor: f64,
}

impl<const N: usize> Top<N> {
    /// No moves yet (`N` must be at least 1).
    pub(crate) fn new(floor: f64) -> Self {
        const { assert!(N > 0, "Top keeps at least one move") };
        let none = PairMove {
            delta: 0.0,
            u: 0,
            v: 0,
            pos_v: 0,
            pos_u: 0,
        };
        Top {
            list: [none; N],
            len: 0,
            floor,
        }
    }

    /// The delta a move must be below to be kept: `floor` while fewer than `N` are kept, then
    /// the worst kept move's.
    #[inline]
    pub(crate) fn bar(&self) -> f64 {
        if self.len < N {
            self.floor
        } else {
            self.list[self.len - 1].delta
        }
    }

    /// Keeps `m`, whose delta is below `bar()`, after the kept moves of equal delta (the worst
    /// kept move makes room when `N` are kept).
    pub(crate) fn offer(&mut self, m: PairMove) {
        debug_assert!(m.delta < self.bar(), "an offered move must beat the bar");
        let mut i = if self.len < N {
            self.len += 1;
            self.len - 1
        } else {
            N - 1
        };
        while i > 0 && self.list[i - 1].delta > m.delta {
            self.list[i] = self.list[i - 1];
            i -= 1;
        }
        self.list[i] = m;
    }

    /// The kept moves, best first.
    pub(crate) fn moves(&self) -> impl Iterator<Item = PairMove> + '_ {
        self.list[..self.len].iter().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::{PairMove, Top};
    use crate::search::rng::Rng;

    /// `N` moves kept from random offers, against a stable sort of the offers below the floor
    /// cut to `N`.
    fn check<const N: usize>(rng: &mut Rng) {
        for _ in 0..200 {
            let mut top = Top::<N>::new(-0.5);
            let mut all = Vec::new();
            for u in 0..rng.below(40) as u32 {
                let m = PairMove {
                    delta: rng.below(12) as f64 - 10.0,
                    u,
                    v: 0,
                    pos_v: 0,
                    pos_u: 0,
                };
                all.push(m);
                if m.delta < top.bar() {
                    top.offer(m);
                }
            }
            all.retain(|m| m.delta < -0.5);
            all.sort_by(|x, y| x.delta.total_cmp(&y.delta));
            all.truncate(N);
            assert_eq!(top.moves().collect::<Vec<_>>(), all, "N = {N}");
        }
    }

    /// `Top` keeps what a stable sort of the offers keeps; with `N` 1 that is the first of the
    /// least deltas, the move SWAP* applies without the guard.
    #[test]
    fn top_keeps_the_least_deltas_earliest_first() {
        let mut rng = Rng::new(7);
        check::<1>(&mut rng);
        check::<2>(&mut rng);
        check::<5>(&mut rng);
        check::<16>(&mut rng);
    }
}
