//! Tests of the conflict measure on hand-made paths on small grids.

use super::*;
use crate::graph::{Cell, Connectivity, Grid, GridNetwork};
use proptest::prelude::*;

fn grid(w: usize, h: usize, c: Connectivity) -> GridNetwork {
    Grid::new(w, h, vec![Cell::Free; w * h]).network(c)
}

fn path(g: &GridNetwork, cells: &[(i64, i64)]) -> Vec<u32> {
    cells.iter().map(|&(x, y)| g.node(x, y).unwrap()).collect()
}

/// Crossings and shared nodes of two paths given as cells, the depot at (0, 0).
fn measure(g: &GridNetwork, p: &[(i64, i64)], q: &[(i64, i64)]) -> (usize, usize) {
    let depot = g.node(0, 0).unwrap();
    conflicts(&g.network, depot, &[path(g, p), path(g, q)])
}

#[test]
fn a_single_crossing_counts_one() {
    let g = grid(6, 6, Connectivity::Four);
    let row = [(1, 2), (2, 2), (3, 2), (4, 2)];
    let column = [(3, 0), (3, 1), (3, 2), (3, 3), (3, 4)];
    assert_eq!(measure(&g, &row, &column), (1, 1));
    // Either way round.
    assert_eq!(measure(&g, &column, &row), (1, 1));
}

#[test]
fn sharing_an_aisle_without_crossing_counts_none() {
    let g = grid(8, 6, Connectivity::Four);
    // Both come down into row 2, drive along it together and leave it upwards again.
    let p = [
        (1, 0),
        (1, 1),
        (1, 2),
        (2, 2),
        (3, 2),
        (4, 2),
        (5, 2),
        (5, 1),
        (5, 0),
    ];
    let q = [(2, 0), (2, 1), (2, 2), (3, 2), (4, 2), (4, 1), (4, 0)];
    assert_eq!(measure(&g, &p, &q), (0, 3));
    // The same, q driving the stretch the other way.
    let q_back: Vec<(i64, i64)> = q.iter().rev().copied().collect();
    assert_eq!(measure(&g, &p, &q_back), (0, 3));
}

#[test]
fn leaving_a_shared_stretch_on_the_other_side_is_one_crossing() {
    let g = grid(8, 6, Connectivity::Four);
    let p = [
        (1, 0),
        (1, 1),
        (1, 2),
        (2, 2),
        (3, 2),
        (4, 2),
        (5, 2),
        (6, 2),
    ];
    // q comes from above, drives with p along row 2 and leaves downwards.
    let q = [(2, 0), (2, 1), (2, 2), (3, 2), (4, 2), (4, 3), (4, 4)];
    assert_eq!(measure(&g, &p, &q), (1, 3));
    let q_back: Vec<(i64, i64)> = q.iter().rev().copied().collect();
    assert_eq!(measure(&g, &p, &q_back), (1, 3));
    // Going down through p's row and back up again crosses twice.
    let there_and_back = [
        (3, 0),
        (3, 1),
        (3, 2),
        (3, 3),
        (3, 4),
        (2, 4),
        (2, 3),
        (2, 2),
    ];
    let back_up = [&there_and_back[..], &[(2, 1), (2, 0)]].concat();
    assert_eq!(measure(&g, &p, &back_up), (2, 2));
}

#[test]
fn touching_at_a_node_is_no_crossing() {
    let g = grid(6, 6, Connectivity::Four);
    let row = [(1, 2), (2, 2), (3, 2), (4, 2)];
    let touch = [(2, 0), (2, 1), (3, 1), (3, 2), (3, 1), (4, 1), (4, 0)];
    assert_eq!(measure(&g, &row, &touch), (0, 1));
}

#[test]
fn diagonals_of_one_block_cross_without_a_shared_node() {
    let g = grid(4, 4, Connectivity::Eight);
    let a = [(1, 1), (2, 2), (3, 3)];
    let b = [(2, 1), (1, 2), (0, 3)];
    assert_eq!(measure(&g, &a, &b), (1, 0));
    // Parallel diagonals do not.
    let c = [(2, 1), (3, 2)];
    assert_eq!(measure(&g, &a, &c), (0, 0));
}

#[test]
fn contacts_at_the_depot_do_not_count() {
    let g = grid(6, 6, Connectivity::Four);
    // Both leave the depot (0, 0) along row 0, one turning down early and one late.
    let p = [(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2)];
    let q = [(0, 0), (1, 0), (1, 1), (1, 2)];
    assert_eq!(measure(&g, &p, &q), (0, 1));
    // Crossing straight through the depot's node is not counted either.
    let p = [(0, 1), (0, 0), (1, 0)];
    let q = [(1, 1), (0, 0)];
    assert_eq!(measure(&g, &p, &q), (0, 0));
}

#[test]
fn sides_of_a_turn() {
    let g = grid(3, 3, Connectivity::Eight);
    let n = |x, y| g.node(x, y).unwrap();
    let (w, o, e) = (n(0, 1), n(1, 1), n(2, 1));
    // Straight west to east: (1, 0) and (1, 2) on opposite sides; along the turn undefined.
    let up = side(&g.network, w, o, e, n(1, 0));
    let down = side(&g.network, w, o, e, n(1, 2));
    assert!(up.is_some() && down.is_some() && up != down);
    assert_eq!(side(&g.network, w, o, e, e), None);
    assert_eq!(side(&g.network, w, o, w, n(1, 0)), None);
    // A right-angle turn west -> centre -> north: the diagonal inside the turn is on the side
    // of the (0, 0) cell, and the outside cells on the other.
    let (north, inside) = (n(1, 0), n(0, 0));
    let s_in = side(&g.network, w, o, north, inside);
    assert_eq!(side(&g.network, w, o, north, n(2, 2)), s_in.map(|s| !s));
    assert_eq!(side(&g.network, w, o, north, e), s_in.map(|s| !s));
}

/// A random walk on a `w x h` 8-connected grid from `start` (one step per entry of `steps`,
/// steps off the grid skipped).
pub(crate) fn walk(steps: &[u8], start: (i64, i64), w: i64, h: i64) -> Vec<(i64, i64)> {
    let dirs = [
        (1, 0),
        (1, 1),
        (0, 1),
        (-1, 1),
        (-1, 0),
        (-1, -1),
        (0, -1),
        (1, -1),
    ];
    let mut at = start;
    let mut out = vec![at];
    for &s in steps {
        let (dx, dy) = dirs[s as usize % 8];
        let next = (at.0 + dx, at.1 + dy);
        if next.0 >= 0 && next.1 >= 0 && next.0 < w && next.1 < h && next != at {
            at = next;
            out.push(at);
        }
    }
    out
}

proptest! {
    #[test]
    fn changing_paths_one_by_one_counts_like_counting_afresh(
        walks in prop::collection::vec(
            ((0i64..7, 0i64..7), prop::collection::vec(0u8..8, 1..30)), 2..5),
        order in prop::collection::vec(0usize..4, 1..8),
    ) {
        let g = grid(7, 7, Connectivity::Eight);
        let depot = g.node(3, 3).unwrap();
        let paths: Vec<Vec<u32>> = walks
            .iter()
            .map(|(s, steps)| path(&g, &walk(steps, *s, 7, 7)))
            .collect();
        let m = paths.len();
        let mut occ = Occupancy::new(&g.network, depot, m);
        // Set them in a scrambled order, some twice, some reversed first.
        for &k in &order {
            let mut p = paths[k % m].clone();
            p.reverse();
            occ.set(k % m, p);
        }
        for (k, p) in paths.iter().enumerate() {
            occ.set(k, p.clone());
        }
        // Saved, changed and restored: as before.
        let saved = [occ.save(0), occ.save(1)];
        occ.set(0, paths[1].clone());
        occ.set(1, paths[m - 1].iter().rev().copied().collect());
        saved.into_iter().for_each(|s| occ.restore(s));
        prop_assert_eq!((occ.crossings(), occ.shared_nodes()), conflicts(&g.network, depot, &paths));
        let want_shared = {
            let mut users = std::collections::HashMap::<u32, std::collections::HashSet<usize>>::new();
            for (k, p) in paths.iter().enumerate() {
                for &v in p.iter().filter(|&&v| v != depot) {
                    users.entry(v).or_default().insert(k);
                }
            }
            users.values().filter(|u| u.len() > 1).count()
        };
        prop_assert_eq!(occ.shared_nodes(), want_shared);
    }
}
