//! Tests of the distance matrix: its entries against a full Dijkstra, paths of legs that add
//! up to them, exact symmetry on symmetric networks, the heap and the FIFO frontiers agreeing,
//! and unreachable terminals.

use super::*;
use crate::graph::{Arc, ArcStatus, Cell, Connectivity, Grid, dijkstra};

/// A 30 x 20 grid with a few walls, and some terminals on it.
fn maze() -> (Network, Vec<u32>) {
    let (w, h) = (30usize, 20usize);
    let mut grid = Grid::new(w, h, vec![Cell::Free; w * h]);
    for y in 0..h - 3 {
        grid.set(7, y, Cell::Obstacle);
        grid.set(19, h - 1 - y, Cell::Obstacle);
    }
    let g = grid.network(Connectivity::Eight);
    let terminals = [(0, 0), (29, 19), (8, 3), (20, 10), (8, 3), (3, 18)]
        .iter()
        .map(|&(x, y)| g.node(x, y).unwrap())
        .collect();
    (g.network, terminals)
}

#[test]
fn matrix_equals_full_dijkstra() {
    let (net, t) = maze();
    let d = distance_matrix(&net, &t);
    for (i, &s) in t.iter().enumerate() {
        let full = dijkstra(&net, s, None);
        for (j, &v) in t.iter().enumerate() {
            let want = full.dist[v as usize];
            assert!((d[i * t.len() + j] - want).abs() < 1e-9, "{i} -> {j}");
        }
    }
    assert!(d[1] > 30.0); // around both walls
}

#[test]
fn a_legs_path_adds_up_to_the_matrix_entry() {
    let (net, t) = maze();
    let d = distance_matrix(&net, &t);
    let mut search = Search::new(&net);
    for (i, &s) in t.iter().enumerate() {
        for (j, &v) in t.iter().enumerate() {
            let path = search.path(&net, s, v).unwrap();
            let mut length = 0.0;
            for w in path.windows(2) {
                length += net.out(w[0]).find(|&(x, _)| x == w[1]).unwrap().1;
            }
            assert!((length - d[i * t.len() + j]).abs() < 1e-12, "{i} -> {j}");
            assert_eq!((path[0], *path.last().unwrap()), (s, v));
        }
    }
}

#[test]
fn symmetric_networks_give_exactly_symmetric_matrices() {
    let (net, t) = maze();
    assert!(is_symmetric(&net));
    let d = distance_matrix(&net, &t);
    let n = t.len();
    for i in 0..n {
        for j in 0..n {
            assert_eq!(d[i * n + j], d[j * n + i]);
        }
    }
    // One one-way arc makes the network asymmetric: every row is then searched.
    let mut arcs: Vec<Arc> = net
        .arcs()
        .filter(|&(u, v, _)| u < v)
        .map(|(from, to, length)| Arc {
            from,
            to,
            length,
            status: ArcStatus::TwoWay,
        })
        .collect();
    arcs[0].status = ArcStatus::OneWay;
    let pos = (0..net.len() as u32).map(|v| net.pos(v)).collect();
    let ids = (0..net.len() as u32).map(|v| net.id(v).clone()).collect();
    let one_way = Network::new(ids, pos, &arcs);
    assert!(!is_symmetric(&one_way));
    let e = distance_matrix(&one_way, &t);
    for k in 0..n * n {
        assert!((d[k] - e[k]).abs() < 1e-9, "{k}");
    }
}

#[test]
fn the_heap_and_the_queues_agree() {
    let (net, t) = maze();
    let (mut a, mut b) = (Search::new(&net), Search::with_heap(&net));
    for &s in &t {
        a.run(&net, s, |_| false);
        b.run(&net, s, |_| false);
        for v in 0..net.len() as u32 {
            assert!((a.dist(v) - b.dist(v)).abs() < 1e-9);
        }
    }
}

#[test]
fn unreachable_is_infinite_and_no_path() {
    let mut grid = Grid::new(3, 1, vec![Cell::Free; 3]);
    grid.set(1, 0, Cell::Obstacle);
    let g = grid.network(Connectivity::Four);
    let (a, b) = (g.node(0, 0).unwrap(), g.node(2, 0).unwrap());
    assert_eq!(distance_matrix(&g.network, &[a, b])[1], f64::INFINITY);
    assert_eq!(Search::new(&g.network).path(&g.network, a, b), None);
}
