//! The crossing guard's debug check (`debug_assertions` only): its pair counts and its copy of
//! the routes against a full recount, and each move's count against the full count of every pair
//! before and after the move.

use super::Guard;

impl Guard {
    /// Debug check: the pair counts and the copies against a full recount, and a move's count
    /// (`None`: adds crossings) against the full count of every pair before and after it.
    pub(super) fn check(
        &self,
        old: &[Vec<u32>],
        (a, na): (usize, &[u32]),
        (b, nb): (usize, &[u32]),
        delta: Option<i64>,
    ) {
        assert_eq!(old, self.seqs, "guard's copy of the routes");
        let m = old.len();
        let mut new = old.to_vec();
        new[a] = na.to_vec();
        if b != a {
            new[b] = nb.to_vec();
        }
        let (mut before, mut after) = (0, 0);
        for i in 0..m {
            let mut row = 0;
            for j in 0..m {
                if j != i {
                    let n = self.geo.pair(&old[i], &old[j]);
                    assert_eq!(
                        self.pair_count(i, j) as usize,
                        n,
                        "guard's crossings of {i} and {j}"
                    );
                    row += n as i64;
                    if j > i {
                        before += n as i64;
                        after += self.geo.pair(&new[i], &new[j]) as i64;
                    }
                }
            }
            assert_eq!(self.crossings_of(i), row, "guard's crossings of route {i}");
        }
        match delta {
            Some(d) => assert_eq!(d, after - before, "guard's window count"),
            None => assert!(after > before, "guard refused a move that adds no crossing"),
        }
    }
}
