//! A monotone radix heap (Ahuja, Mehlhorn, Orlin and Tarjan, "Faster algorithms for the shortest
//! path problem", 1990) on `u64` keys: the priority queue of Dijkstra's algorithm.
//!
//! Written by hand because it is the hot loop of every distance matrix: Dijkstra only ever pushes
//! keys no smaller than the last one popped, so keys can be filed in 65 buckets by the highest bit
//! in which they differ from the last minimum; each key moves down at most 64 times, and pushing
//! costs one `Vec::push`. Distances are non-negative `f64`s whose bit patterns order like the
//! numbers, so their bits serve as keys and no precision is lost (`benches/maps.rs` compares it
//! with `std::collections::BinaryHeap`).
//!
//! ```
//! use roboroute::graph::RadixHeap;
//! let mut h = RadixHeap::default();
//! h.push(5, 50);
//! h.push(3, 30);
//! assert_eq!(h.pop(), Some((3, 30)));
//! h.push(4, 40); // not below the last minimum (3)
//! assert_eq!(h.pop(), Some((4, 40)));
//! assert_eq!(h.pop(), Some((5, 50)));
//! assert_eq!(h.pop(), None);
//! ```

/// A monotone min-queue of `(key, value)` pairs.
#[derive(Clone, Debug)]
pub struct RadixHeap {
    last: u64,
    len: usize,
    buckets: Vec<Vec<(u64, u32)>>,
}

impl Default for RadixHeap {
    fn default() -> Self {
        RadixHeap {
            last: 0,
            len: 0,
            buckets: vec![Vec::new(); 65],
        }
    }
}

impl RadixHeap {
    #[inline]
    fn bucket(&self, key: u64) -> usize {
        (64 - (key ^ self.last).leading_zeros()) as usize
    }

    /// Adds `value` with `key`, which must be at least the last key popped.
    #[inline]
    pub fn push(&mut self, key: u64, value: u32) {
        debug_assert!(key >= self.last, "radix heap keys must not decrease");
        let b = self.bucket(key);
        self.buckets[b].push((key, value));
        self.len += 1;
    }

    /// Removes a pair with the smallest key.
    #[inline]
    pub fn pop(&mut self) -> Option<(u64, u32)> {
        if self.buckets[0].is_empty() {
            let i = self.buckets.iter().position(|b| !b.is_empty())?;
            let moved = std::mem::take(&mut self.buckets[i]);
            self.last = moved.iter().map(|e| e.0).min().unwrap_or(self.last);
            for &(k, v) in &moved {
                let b = self.bucket(k);
                self.buckets[b].push((k, v));
            }
            // Give the emptied bucket its allocation back for later pushes.
            let mut moved = moved;
            moved.clear();
            if self.buckets[i].is_empty() {
                self.buckets[i] = moved;
            }
        }
        self.len -= 1;
        self.buckets[0].pop()
    }

    /// Number of pairs held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the heap is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Empties the heap (keeping its memory) and allows any key again.
    pub fn clear(&mut self) {
        self.buckets.iter_mut().for_each(Vec::clear);
        self.last = 0;
        self.len = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Interleaved pushes (never below the last minimum) and pops come out sorted, like a
        /// binary heap would give them.
        #[test]
        fn pops_in_key_order(steps in proptest::collection::vec((0u64..1000, any::<bool>()), 1..200)) {
            let mut h = RadixHeap::default();
            let mut reference = std::collections::BinaryHeap::new();
            let mut last = 0;
            for (k, pop) in steps {
                if pop {
                    let got = h.pop().map(|e| e.0);
                    let want = reference.pop().map(|std::cmp::Reverse(k)| k);
                    prop_assert_eq!(got, want);
                    if let Some(k) = got { last = k; }
                } else {
                    h.push(last + k, 0);
                    reference.push(std::cmp::Reverse(last + k));
                }
                prop_assert_eq!(h.len(), reference.len());
            }
        }
    }

    #[test]
    fn f64_bits_order_like_the_numbers() {
        let xs = [0.0, 1e-300, 0.5, 1.0, std::f64::consts::SQRT_2, 2.0, 1e10];
        for w in xs.windows(2) {
            assert!(w[0].to_bits() < w[1].to_bits());
        }
    }
}
