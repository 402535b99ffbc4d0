//! Candidate moves of the conflict phase for a site `u` and a neighbouring site `v`: relocate
//! `u` before or after `v`, swap them, exchange the routes' tails (2-opt*, both ways) when they
//! are on different routes; move `u` after `v` or reverse the stretch between them (2-opt) on
//! one route. Each move is the list of routes it rewrites, as `(route, new sites)`.

/// Where each site is: `(route, position)`.
pub(super) type Places = [(usize, usize)];

/// A move: the routes it changes and their new site lists.
pub(super) type Move = Vec<(usize, Vec<usize>)>;

/// The moves for `u` and `v` on `routes` (both on a route).
pub(super) fn moves(routes: &[Vec<usize>], at: &Places, u: usize, v: usize) -> Vec<Move> {
    debug_assert!(
        at[u].0 != usize::MAX && at[v].0 != usize::MAX,
        "a site on no route"
    );
    let ((a, i), (b, j)) = (at[u], at[v]);
    let (ra, rb) = (&routes[a], &routes[b]);
    let mut out: Vec<Move> = Vec::new();
    if a != b {
        let mut without_u = ra.clone();
        without_u.remove(i);
        for at in [j + 1, j] {
            let mut with_u = rb.clone();
            with_u.insert(at, u);
            out.push(vec![(a, without_u.clone()), (b, with_u)]);
        }
        let (mut sa, mut sb) = (ra.clone(), rb.clone());
        sa[i] = v;
        sb[j] = u;
        out.push(vec![(a, sa), (b, sb)]);
        // Tails after u and v exchanged: u is followed by v's successor and v by u's.
        let na = [&ra[..=i], &rb[j + 1..]].concat();
        let nb = [&rb[..=j], &ra[i + 1..]].concat();
        out.push(vec![(a, na), (b, nb)]);
        // Tails from u and v exchanged: u's predecessor is followed by v and v's by u.
        let na = [&ra[..i], &rb[j..]].concat();
        let nb = [&rb[..j], &ra[i..]].concat();
        out.push(vec![(a, na), (b, nb)]);
    } else if i != j {
        let mut moved = ra.clone();
        moved.remove(i);
        let to = if j > i { j } else { j + 1 };
        moved.insert(to, u);
        if moved != *ra {
            out.push(vec![(a, moved)]);
        }
        let (lo, hi) = (i.min(j), i.max(j));
        if hi > lo + 1 {
            let mut reversed = ra.clone();
            reversed[lo + 1..=hi].reverse();
            out.push(vec![(a, reversed)]);
        }
    }
    out.retain(|m| m.iter().any(|(r, sites)| *sites != routes[*r]));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn places(routes: &[Vec<usize>], n: usize) -> Vec<(usize, usize)> {
        let mut at = vec![(usize::MAX, 0); n + 1];
        for (r, sites) in routes.iter().enumerate() {
            for (k, &s) in sites.iter().enumerate() {
                at[s] = (r, k);
            }
        }
        at
    }

    #[test]
    fn every_move_keeps_every_site_once() {
        let routes = vec![vec![1, 2, 3, 4], vec![5, 6, 7]];
        let at = places(&routes, 7);
        let mut kinds = 0;
        for u in 1..=7 {
            for v in 1..=7 {
                if u == v {
                    continue;
                }
                for m in moves(&routes, &at, u, v) {
                    let mut after = routes.clone();
                    for (r, sites) in m {
                        after[r] = sites;
                    }
                    assert_ne!(after, routes, "{u} {v}");
                    let mut all: Vec<usize> = after.concat();
                    all.sort_unstable();
                    assert_eq!(all, (1..=7).collect::<Vec<_>>(), "{u} {v}");
                    kinds += 1;
                }
            }
        }
        assert!(kinds > 100);
        // 2-opt* after 2 and 6: [1, 2, 7] and [5, 6, 3, 4].
        let m = moves(&routes, &at, 2, 6);
        assert!(m.contains(&vec![(0, vec![1, 2, 7]), (1, vec![5, 6, 3, 4])]));
    }
}
