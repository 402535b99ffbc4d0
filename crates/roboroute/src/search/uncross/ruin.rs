//! Ruin and recreate inside the crossing-free plans (in the spirit of SISR, Christiaens and
//! Vanden Berghe 2020): remove a site and its nearest sites, then put them back one at a time
//! at the cheapest position that keeps every limit and adds no crossing. Started from a
//! crossing-free plan, the result is crossing free, so the guarded local search can go on from
//! it; this lets the search leave the local optima of the guard.

use super::super::data::Data;
use super::super::rng::Rng;
use super::Geo;

/// Insertion positions tried per site, cheapest first, for one that adds no crossing.
const TRIED: usize = 30;

/// Distance and task energy of route `r`.
fn measure(data: &Data, r: &[u32]) -> (i64, f64) {
    if r.is_empty() {
        return (0, 0.0);
    }
    let (mut dist, mut task, mut prev) = (0i64, 0.0, 0usize);
    for &s in r {
        dist += data.d(prev, s as usize);
        task += data.task[s as usize];
        prev = s as usize;
    }
    (dist + data.d(prev, 0), task)
}

/// Change of crossings when `old` (route `k` of `routes`) becomes `new`.
fn crossings_added(geo: &Geo, routes: &[Vec<u32>], k: usize, old: &[u32], new: &[u32]) -> i64 {
    let none: &[u32] = &[];
    let (mut d, changes) = geo.prepare((old, new), (none, none));
    for (j, r) in routes.iter().enumerate() {
        if j != k {
            d += geo.against(&changes, r);
        }
    }
    d
}

/// Removes up to `count` sites near a random site from crossing-free `routes` and reinserts
/// them; false (with `routes` unusable) when some site found no place.
pub(crate) fn ruin_recreate(
    geo: &Geo,
    data: &Data,
    routes: &mut [Vec<u32>],
    rng: &mut Rng,
    count: usize,
) -> bool {
    let n = data.sites();
    if n == 0 {
        return true;
    }
    let seed = 1 + rng.below(n) as u32;
    let mut removed = vec![seed];
    for &s in &data.near[seed as usize] {
        if removed.len() >= count {
            break;
        }
        if s != 0 && rng.below(3) != 0 {
            removed.push(s);
        }
    }
    for r in routes.iter_mut() {
        r.retain(|s| !removed.contains(s));
    }
    // Far sites first (they have the fewest good places), or at random.
    if rng.below(2) == 0 {
        removed.sort_by_key(|&s| std::cmp::Reverse(data.d(0, s as usize)));
    } else {
        rng.shuffle(&mut removed);
    }
    let mut cands: Vec<(i64, usize, usize)> = Vec::new();
    let mut trial: Vec<u32> = Vec::new();
    for &s in &removed {
        cands.clear();
        let mut empty_seen = false;
        for (k, r) in routes.iter().enumerate() {
            if r.is_empty() {
                // With slots alike (an unlimited fleet, or identical robots) the empty slots
                // are one option: one stands for all, so that its copies do not crowd the `TRIED`
                // candidates.
                if data.alike && empty_seen {
                    continue;
                }
                empty_seen = true;
            }
            let (dist, task) = measure(data, r);
            let slot = &data.slots[k];
            for i in 0..=r.len() {
                let a = if i == 0 { 0 } else { r[i - 1] as usize };
                let b = r.get(i).map_or(0, |&x| x as usize);
                let add = data.d(a, s as usize) + data.d(s as usize, b) - data.d(a, b);
                let nd = if r.is_empty() {
                    data.d(0, s as usize) + data.d(s as usize, 0)
                } else {
                    dist + add
                };
                if slot
                    .excess(nd, task + data.task[s as usize], r.len() + 1)
                    .none()
                {
                    cands.push((slot.weight * (nd - dist), k, i));
                }
            }
        }
        cands.sort_unstable();
        let mut placed = false;
        for &(_, k, i) in cands.iter().take(TRIED) {
            trial.clear();
            trial.extend_from_slice(&routes[k][..i]);
            trial.push(s);
            trial.extend_from_slice(&routes[k][i..]);
            if crossings_added(geo, routes, k, &routes[k], &trial) <= 0 {
                routes[k].clone_from(&trial);
                placed = true;
                break;
            }
        }
        if !placed {
            return false;
        }
    }
    true
}
