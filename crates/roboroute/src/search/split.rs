//! Split (Prins 2004; Vidal 2016, "Split algorithm in O(n) for the capacitated vehicle routing
//! problem"): the optimal cutting of a giant tour into routes, as a shortest path over the tour's
//! prefixes. The route cost is the slot's penalised cost (`Slot::cost`), which on this energy
//! model is not linear in the load (travel energy depends on distance), so the Bellman form is
//! used with routes cut at 1.5 times the usable energy, as HGS-CVRP's simple split; with a
//! limited number of route slots the layered form of the same recursion.

use super::data::{Data, Penalty};

/// Cuts `tour` (sites) into at most `slots` routes (route `k` for slot `k`) at least penalised
/// cost; `slots` is a bound, never exceeded.
pub(crate) fn split(data: &Data, pen: &Penalty, tour: &[u32], slots: usize) -> Vec<Vec<u32>> {
    let n = tour.len();
    let mut routes = vec![Vec::new(); slots];
    if n == 0 || slots == 0 {
        return routes;
    }
    if data.unlimited {
        let (cuts, used) = unlimited(data, pen, tour);
        if used <= slots {
            for (k, w) in cuts.windows(2).enumerate() {
                routes[k] = tour[w[0]..w[1]].to_vec();
            }
            return routes;
        }
    }
    if slots.saturating_mul(n) > 30_000_000 {
        // Too large for the layered table: cut evenly (the search repairs it).
        let per = n.div_ceil(slots);
        for (k, chunk) in tour.chunks(per).enumerate() {
            routes[k] = chunk.to_vec();
        }
        return routes;
    }
    layered(data, pen, tour, &mut routes);
    routes
}

/// Candidate routes `tour[i..j]` for `j` beyond `i`, with their penalised cost in slot `s`,
/// until the route is well over its limits.
#[inline]
fn extend(
    data: &Data,
    pen: &Penalty,
    tour: &[u32],
    i: usize,
    s: usize,
    mut f: impl FnMut(usize, f64),
) {
    let slot = &data.slots[s];
    let (mut dist, mut task, mut prev) = (0i64, 0.0f64, 0usize);
    for (j, &node) in tour.iter().enumerate().skip(i) {
        let node = node as usize;
        dist += data.d(prev, node);
        task += data.task[node];
        let sites = j + 1 - i;
        let closed = dist + data.d(node, 0);
        f(j + 1, slot.cost(pen, closed, task, sites));
        prev = node;
        let energy = task + slot.alpha * closed as f64;
        let over = energy > 1.5 * slot.usable
            || sites as f64 > 1.5 * slot.max_sites as f64
            || closed as f64 > 1.5 * slot.max_dist as f64;
        if over {
            break;
        }
    }
}

/// Unlimited routes: the cut positions (0, ..., n) and the number of routes.
fn unlimited(data: &Data, pen: &Penalty, tour: &[u32]) -> (Vec<usize>, usize) {
    let n = tour.len();
    let mut pot = vec![f64::INFINITY; n + 1];
    let mut pred = vec![0usize; n + 1];
    pot[0] = 0.0;
    for i in 0..n {
        if !pot[i].is_finite() {
            continue;
        }
        let base = pot[i];
        extend(data, pen, tour, i, 0, |j, c| {
            if base + c < pot[j] {
                pot[j] = base + c;
                pred[j] = i;
            }
        });
    }
    let mut cuts = vec![n];
    let mut j = n;
    while j > 0 {
        j = pred[j];
        cuts.push(j);
    }
    cuts.reverse();
    let used = cuts.len() - 1;
    (cuts, used)
}

/// At most `routes.len()` routes, route `k` in slot `k`.
fn layered(data: &Data, pen: &Penalty, tour: &[u32], routes: &mut [Vec<u32>]) {
    let (n, m) = (tour.len(), routes.len());
    let w = n + 1;
    let mut pot = vec![f64::INFINITY; (m + 1) * w];
    let mut pred = vec![0usize; (m + 1) * w];
    pot[0] = 0.0;
    for k in 0..m {
        for i in k..n {
            let base = pot[k * w + i];
            if !base.is_finite() {
                continue;
            }
            extend(data, pen, tour, i, k, |j, c| {
                let at = (k + 1) * w + j;
                if base + c < pot[at] {
                    pot[at] = base + c;
                    pred[at] = i;
                }
            });
        }
    }
    // Routes cut at 1.5 times the limits may not reach the end with few slots: fall back to
    // putting the rest on the last route.
    let best = (1..=m)
        .filter(|&k| pot[k * w + n].is_finite())
        .min_by(|&a, &b| pot[a * w + n].total_cmp(&pot[b * w + n]));
    let Some(mut k) = best else {
        let per = n.div_ceil(m);
        for (r, chunk) in tour.chunks(per).enumerate() {
            routes[r] = chunk.to_vec();
        }
        return;
    };
    let mut j = n;
    while k > 0 {
        let i = pred[k * w + j];
        routes[k - 1] = tour[i..j].to_vec();
        j = i;
        k -= 1;
    }
}
