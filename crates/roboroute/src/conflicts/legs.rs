//! The network paths of routes for the conflict phase: legs between consecutive stops from a
//! cache keyed by `(from, to)` instance node, each computed once by a shortest-path search with
//! early exit (the same search, hence the same path, as `graph::Embedding::legs`, which the plan's
//! report and the checker use).

use crate::graph::{Embedding, Search};
use std::collections::HashMap;

/// Legs by `(from, to)` instance node, computed on first use.
pub(super) struct Legs<'a> {
    e: &'a Embedding,
    search: Search,
    cache: HashMap<(u32, u32), Vec<u32>>,
}

impl<'a> Legs<'a> {
    pub(super) fn new(e: &'a Embedding) -> Legs<'a> {
        Legs {
            e,
            search: Search::new(&e.network),
            cache: HashMap::new(),
        }
    }

    /// The path of the route depot -> `sites` -> depot (empty for no sites): its legs joined
    /// without repeating the node where they meet.
    pub(super) fn route(&mut self, sites: &[usize]) -> Vec<u32> {
        if sites.is_empty() {
            return Vec::new();
        }
        let mut path = vec![self.e.node_of[0]];
        let mut prev = 0;
        for &s in sites.iter().chain([&0]) {
            let leg = self.leg(prev, s);
            let skip = usize::from(leg.first() == path.last());
            path.extend_from_slice(&leg[skip.min(leg.len())..]);
            prev = s;
        }
        path
    }

    fn leg(&mut self, i: usize, j: usize) -> &[u32] {
        let (e, search) = (self.e, &mut self.search);
        self.cache.entry((i as u32, j as u32)).or_insert_with(|| {
            search
                .path(&e.network, e.node_of[i], e.node_of[j])
                .unwrap_or_default()
        })
    }
}
