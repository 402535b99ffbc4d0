//! Split (Prins 2004; Vidal 2016, "Split algorithm in O(n) for the capacitated vehicle routing
//! problem"): the optimal cutting of a giant tour into routes, as a shortest path over the tour's
//! prefixes. The route cost is the slot's penalised cost (`Slot::cost`), which on this energy
//! model is not linear in the load (travel energy depends on distance), so the Bellman form is
//! used with routes cut at 1.5 times the usable energy, as HGS-CVRP's simple split; with a
//! limited number of route slots the layered form of the same recursion, unless the slots are
//! alike and the simple split keeps their number (then it is the layered one's optimum too), or
//! the layered table would be too large (then the next fit: each route as long as it can be).

use super::data::{Data, Penalty};

/// Cuts `tour` (sites) into at most `slots` routes (route `k` for slot `k`) at least penalised
/// cost; `slots` is a bound, never exceeded.
pub(crate) fn split(data: &Data, pen: &Penalty, tour: &[u32], slots: usize) -> Vec<Vec<u32>> {
    let n = tour.len();
    let mut routes = vec![Vec::new(); slots];
    if n == 0 || slots == 0 {
        return routes;
    }
    // Where every slot is alike (an unlimited fleet, or robots alike but for their ids), the
    // cutting without a bound on the routes is optimal whenever it keeps the bound: the
    // layered table, about `slots` times the work, only when it does not.
    if data.alike {
        let (cuts, used) = unlimited(data, pen, tour);
        if used <= slots {
            for (k, w) in cuts.windows(2).enumerate() {
                routes[k] = tour[w[0]..w[1]].to_vec();
            }
            return routes;
        }
        // The layered table extends every route of every slot: about `slots * n` times 1.5
        // routes' sites, 14 s of one thread on Flanders2 with 260 robots.
        let per_route = n.div_ceil(used);
        let steps = slots
            .saturating_mul(n)
            .saturating_mul(per_route + per_route / 2);
        if steps > LAYERED_MAX_STEPS {
            next_fit(data, tour, &mut routes);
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

/// Most steps of the layered table for slots alike (about a second of one thread); beyond,
/// `next_fit`.
const LAYERED_MAX_STEPS: usize = 100_000_000;

/// The tour cut in its order, each route as long as its slot's limits allow (the fewest routes
/// for this order); what the slots cannot take goes on the last route.
fn next_fit(data: &Data, tour: &[u32], routes: &mut [Vec<u32>]) {
    let (mut k, mut dist, mut task, mut prev) = (0usize, 0i64, 0.0f64, 0usize);
    for &node in tour {
        let v = node as usize;
        let slot = &data.slots[k];
        let open = dist + data.d(prev, v);
        let closed = open + data.d(v, 0);
        let sites = routes[k].len() + 1;
        let fits = task + data.task[v] + slot.alpha * closed as f64 <= slot.usable
            && closed <= slot.max_dist
            && sites <= slot.max_sites;
        if fits || routes[k].is_empty() || k + 1 == routes.len() {
            (dist, task) = (open, task + data.task[v]);
        } else {
            k += 1;
            (dist, task) = (data.d(0, v), data.task[v]);
        }
        routes[k].push(node);
        prev = v;
    }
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

/// Unlimited routes, each in slot 0's terms: the cut positions (0, ..., n) and the number of
/// routes.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Convention, Id, Robot};
    use crate::search::individual::Indiv;
    use crate::search::tests::{instance, scattered};

    /// The penalised cost of `routes`, route `k` in slot `k`, and whether they keep the limits.
    fn cost(data: &Data, pen: &Penalty, routes: &[Vec<u32>]) -> (f64, bool) {
        let c = Indiv::new(data, pen, routes.to_vec(), false).cost;
        (c.penalised, c.feasible)
    }

    /// Robots alike: the unbounded cutting, where it keeps the bound, costs what the layered
    /// table gives; where it does not, the layered table (small) or the next fit (too large)
    /// keeps the bound, and the next fit keeps every limit when the order allows it.
    #[test]
    fn robots_alike_are_cut_unbounded_when_that_keeps_the_bound() {
        let robots = vec![Robot::new(Id::Num(1), 30.0, 0.0); 40];
        let inst = instance(&scattered(120), robots, false, Convention::Rounded);
        let data = Data::new(&inst, 40, 10);
        assert!(data.alike && !data.unlimited);
        let pen = data.initial_penalty().times(1e6);
        let tour: Vec<u32> = (1..=120).collect();
        let fast = split(&data, &pen, &tour, 40);
        let mut table = vec![Vec::new(); 40];
        layered(&data, &pen, &tour, &mut table);
        let (a, b) = (cost(&data, &pen, &fast).0, cost(&data, &pen, &table).0);
        assert!((a - b).abs() <= 1e-9 * b.abs(), "{a} against {b}");
        // Fewer slots than the unbounded cutting uses.
        let (_, used) = unlimited(&data, &pen, &tour);
        let few = used - 1;
        let bounded = split(&data, &pen, &tour, few);
        assert_eq!(bounded.len(), few);
        assert_eq!(bounded.concat(), tour, "every site once, in order");
        let mut fit = vec![Vec::new(); used];
        next_fit(&data, &tour, &mut fit);
        assert_eq!(fit.concat(), tour);
        assert!(cost(&data, &pen, &fit).1, "the next fit keeps the limits");
        let mut short = vec![Vec::new(); few];
        next_fit(&data, &tour, &mut short);
        assert_eq!(short.concat(), tour, "the last route takes the rest");
    }
}
