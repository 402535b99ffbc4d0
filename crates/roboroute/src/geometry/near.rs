//! Nearest neighbours of every site on large Euclidean instances, from a uniform grid over the
//! positions (about two sites per cell), searched ring by ring; near-linear instead of the
//! quadratic scan, so that tens of thousands of sites get their lists in well under a second
//! (the search's granular neighbourhoods, the pairs of savings).

use crate::model::{Instance, Point};

/// The `k` nearest sites (Euclidean) of every site; index 0 (the depot) gets an empty list.
pub(crate) fn neighbours(inst: &Instance, k: usize) -> Vec<Vec<u32>> {
    let nodes = inst.nodes.len();
    let pos: Vec<Point> = inst
        .nodes
        .iter()
        .map(|n| n.pos.unwrap_or(Point::new(0.0, 0.0)))
        .collect();
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in &pos[1..] {
        (x0, y0, x1, y1) = (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y));
    }
    let side = ((nodes as f64 / 2.0).sqrt().ceil() as usize).max(1);
    let w = ((x1 - x0).max(y1 - y0) / side as f64).max(1e-9);
    let cell = |p: Point| {
        let cx = (((p.x - x0) / w) as usize).min(side - 1);
        let cy = (((p.y - y0) / w) as usize).min(side - 1);
        (cx, cy)
    };
    let mut start = vec![0usize; side * side + 1];
    for p in &pos[1..] {
        let (cx, cy) = cell(*p);
        start[cy * side + cx + 1] += 1;
    }
    for c in 0..side * side {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut items = vec![0u32; nodes - 1];
    for (i, p) in pos.iter().enumerate().skip(1) {
        let (cx, cy) = cell(*p);
        items[fill[cy * side + cx]] = i as u32;
        fill[cy * side + cx] += 1;
    }
    let mut near = vec![Vec::new(); nodes];
    let mut cand: Vec<(f64, u32)> = Vec::new();
    for i in 1..nodes {
        let p = pos[i];
        let (cx, cy) = cell(p);
        cand.clear();
        let mut ring = 0usize;
        loop {
            let (lx, hx) = (cx.saturating_sub(ring), (cx + ring).min(side - 1));
            let (ly, hy) = (cy.saturating_sub(ring), (cy + ring).min(side - 1));
            for gy in ly..=hy {
                for gx in lx..=hx {
                    let on_ring =
                        gx + ring == cx || gx == cx + ring || gy + ring == cy || gy == cy + ring;
                    if !on_ring {
                        continue;
                    }
                    for &j in &items[start[gy * side + gx]..start[gy * side + gx + 1]] {
                        if j as usize != i {
                            cand.push((p.dist(&pos[j as usize]), j));
                        }
                    }
                }
            }
            // Every site within `ring * w` of p has been seen once k candidates lie that close.
            let covered = ring as f64 * w;
            let enough = cand.iter().filter(|c| c.0 <= covered).count() >= k;
            let whole = lx == 0 && ly == 0 && hx == side - 1 && hy == side - 1;
            if enough || whole {
                break;
            }
            ring += 1;
        }
        // The `k` nearest first, then only they in order (a sort of every candidate was a
        // fifth of this function on Flanders2's 30,000 sites); the order is total, so the
        // lists are those of a whole sort.
        let by = |a: &(f64, u32), b: &(f64, u32)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        if cand.len() > k && k > 0 {
            cand.select_nth_unstable_by(k - 1, by);
            cand.truncate(k);
        }
        cand.sort_unstable_by(by);
        near[i] = cand.iter().take(k).map(|c| c.1).collect();
    }
    near
}
