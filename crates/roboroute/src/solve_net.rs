//! The safety net of `Method::Best` for fleets too small to serve every site: the plan that
//! serves the most sites among the searches' and the constructions' (savings, sweep, the
//! paper's), then the one with the fewest crossings, then the cheapest.

use super::{Crossings, Objective, Options};
use crate::construct;
use crate::model::Instance;
use crate::plan::Plan;
use crate::search;
use std::time::Instant;

/// The best of the searches' plans (one per thread, the first winning ties) and the plans of
/// `others` (the constructions, made before the search for a fixed fleet) on what matters
/// first: fewer unassigned sites, then (with `Crossings::Avoid`) fewer crossings, then the
/// objective. Where none were made (an unlimited fleet, whose sites the search always serves),
/// they are made and compared only when the best of the searches leaves sites unassigned. With
/// a fleet too small they often win: with `--robots 22` on
/// X-n153-k22 at 1 s the savings serve one site more than the search (5 against 6 left out),
/// and on E-n76-k14 with 13 robots as many with 19 crossings against 47 (with 21 robots on
/// X-n153-k22, 41 against 122).
///
/// Made after the search, they ran past its time limit: 1.4 s on Flanders2 (30,000 sites,
/// `--robots 50 --time-limit 5`), 0.3 s on X-n1001-k43 (sweep 0.24 s, savings 0.07 s, the
/// paper's 0.03 s).
///
/// Made before the search, they are compared with a plan that serves every site too: a search
/// short of time can end above them. On a warehouse map of 3000 sites with 40 robots
/// (`generate --sites 3000 --robots 40`), where the search beyond `search::SAVINGS_MAX` sites
/// starts from nested routes, `--time-limit 5` under load returned 19456-22028 units of
/// distance before the conflict phase against the sweep's 18754. Where the search started from
/// the savings and the sweep they seldom win: `bench A|B|E|P --time-limit 1` and the ten X
/// instances at 3 s, with the fleets in their names, compared them with the search's plan 13
/// times, when it left sites unassigned, and took a construction once, for fewer unassigned
/// sites (X-n153-k22).
///
/// On a network crossings are left to the conflict phase (`conflicts`), which keeps the price in
/// distance bounded: a construction would trade any distance for fewer crossings.
pub(super) fn safety_net(
    inst: &Instance,
    opts: &Options,
    searched: Vec<Plan>,
    others: Vec<Keyed>,
) -> Plan {
    let mut searched = searched.into_iter();
    let mut best = searched.next().unwrap_or_default();
    let rest: Vec<Plan> = searched.collect();
    // What `key` would find, without measuring the plan (expanding every path on a network,
    // counting the crossings of 60,000 sites' plan on the plane: 1 s past the time limit).
    let made = !others.is_empty();
    if !made && rest.is_empty() && best.unassigned.is_empty() && inst.excluded.is_empty() {
        return best;
    }
    let mut best_key = key(inst, opts, &best);
    for p in rest {
        let k = key(inst, opts, &p);
        if k < best_key {
            best = p;
            best_key = k;
        }
    }
    if best_key.0 == 0 && !made {
        return best;
    }
    let others = if made {
        others
    } else {
        constructions(inst, opts, None)
    };
    for Keyed(k, p) in others {
        if k < best_key {
            best = p;
            best_key = k;
        }
    }
    best
}

/// The best of `others` (the constructions, by the safety net's order) where it serves every
/// site: a start for the search on a network beyond `search::SAVINGS_MAX` sites, which would
/// start from nested routes alone. On a warehouse map of 3000 sites with 40 robots (`generate
/// --sites 3000 --robots 40`), `solve --crossings allow` from the sweep's plan (`--initial`)
/// gave 18069 at 5 s and 17898 at 10 s, against 18788 and 18552 from the nested routes.
pub(super) fn start(others: &[Keyed]) -> Option<&Plan> {
    let best = others
        .iter()
        .min_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal))?;
    (best.0.0 == 0).then_some(&best.1)
}

/// What the safety net compares, in order: unassigned sites, crossings (counted only with
/// `Crossings::Avoid` on the plane), the objective's first and second measure.
type Key = (usize, usize, f64, f64);

/// A construction with its key, measured when it is made (before the search for a fixed
/// fleet, within the time limit): measured after the search, the constructions' crossing
/// counts ran past the limit.
pub(super) struct Keyed(Key, Plan);

fn key(inst: &Instance, opts: &Options, p: &Plan) -> Key {
    let avoid = opts.crossings == Crossings::Avoid && inst.network.is_none();
    let r = crate::plan::Report::new(inst, p);
    let crossings = if avoid { r.crossings.unwrap_or(0) } else { 0 };
    let (first, second) = match opts.objective {
        Objective::Energy => (r.total_energy, r.total_distance),
        Objective::Makespan => (r.max_route_distance, r.total_energy),
    };
    (r.unassigned.len(), crossings, first, second)
}

/// The constructions that the safety net compares (savings, sweep, the paper's), measured.
/// Past `until` the sweep makes no more trials (`construct::sweep_until`) and the paper's
/// method is left out, so that the search keeps its budget: on a warehouse map of 3000 sites
/// with travel energy, whose sweep improves a tour each time a site does not fit, the whole
/// sweep took 7.6 s, and `--time-limit 2` and `10` left the search nothing and 1.5 s.
pub(super) fn constructions(inst: &Instance, opts: &Options, until: Option<Instant>) -> Vec<Keyed> {
    let out = || until.is_some_and(|t| Instant::now() >= t);
    // The paper's method rebuilds a tour per candidate site, so its time grows with the
    // routes' length: 0.03 s on X-n1001-k43, 3.7 s on Leuven2 (4000 sites), 46 s on
    // Flanders2 (30,000). Beyond `search::SAVINGS_MAX` sites it is left out.
    let mut others = vec![construct::savings(inst)];
    if inst.has_positions() {
        others.push(construct::sweep_until(inst, &mut || out()));
        if inst.n_sites() <= search::SAVINGS_MAX && !out() {
            others.push(construct::paper(inst));
        }
    }
    others
        .into_iter()
        .map(|p| Keyed(key(inst, opts, &p), p))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::{Method, solve};
    use super::*;
    use crate::formats::Overrides;
    use crate::model::Reason;
    use crate::plan::Report;

    /// The paper's Eil22, from the fixtures.
    fn e_n22_k4(o: &Overrides) -> Instance {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/E-n22-k4.vrp");
        crate::formats::load(std::path::Path::new(path), o).unwrap()
    }

    #[test]
    fn the_safety_net_serves_the_sites_a_search_left_and_keeps_a_plan_that_serves_all() {
        let inst = e_n22_k4(&Overrides::default());
        let o = Options::method(Method::Best);
        // A search that served nothing: a construction serves every site.
        let nothing = Plan {
            routes: Vec::new(),
            unassigned: (1..=inst.n_sites())
                .map(|s| (s, Reason::FleetFull))
                .collect(),
        };
        let served = safety_net(&inst, &o, vec![nothing], Vec::new());
        assert!(Report::new(&inst, &served).feasible);
        // A plan that serves every site is kept, crossings and all (the search has already
        // started from the constructions, whose sweep crosses nothing).
        let mut allow = o.clone();
        allow.crossings = Crossings::Allow;
        allow.iterations = Some(200);
        let crossing = solve(&inst, &allow).unwrap();
        let r = Report::new(&inst, &crossing);
        assert!(r.feasible && r.crossings.unwrap() > 0);
        let kept = safety_net(&inst, &o, vec![crossing.clone()], Vec::new());
        assert_eq!(kept, crossing);
    }

    #[test]
    fn past_their_time_the_constructions_stop_the_sweep_and_leave_the_paper_out() {
        let inst = e_n22_k4(&Overrides::default());
        let o = Options::method(Method::Best);
        let plans = |until| -> Vec<Plan> {
            constructions(&inst, &o, until)
                .into_iter()
                .map(|Keyed(_, p)| p)
                .collect()
        };
        let all = plans(None);
        assert_eq!(all.len(), 3);
        assert_eq!(all[1], construct::sweep(&inst));
        assert_eq!(all[2], construct::paper(&inst));
        // The sweep's first group of trials alone gives another plan here (42 trials).
        let first = construct::sweep_until(&inst, &mut || true);
        assert_ne!(first, all[1]);
        let hurried = plans(Some(Instant::now()));
        assert_eq!(hurried, vec![all[0].clone(), first]);
    }

    #[test]
    fn constructions_made_before_the_search_beat_a_dearer_plan_that_serves_every_site() {
        let inst = e_n22_k4(&Overrides::default());
        let o = Options::method(Method::Best);
        // Every site on a route of its own: feasible, crossing free, and dear.
        let alone = Plan {
            routes: (1..=inst.n_sites())
                .map(|s| crate::plan::Route {
                    robot: s - 1,
                    sites: vec![s],
                })
                .collect(),
            unassigned: Vec::new(),
        };
        assert!(Report::new(&inst, &alone).feasible);
        let made = constructions(&inst, &o, None);
        let best = safety_net(&inst, &o, vec![alone.clone()], made);
        assert!(
            Report::new(&inst, &best).total_distance < Report::new(&inst, &alone).total_distance
        );
        // Where none were made, a plan that serves every site stands.
        assert_eq!(
            safety_net(&inst, &o, vec![alone.clone()], Vec::new()),
            alone
        );
    }

    #[test]
    fn the_search_starts_from_the_best_construction_only_where_it_serves_every_site() {
        let o = Options::method(Method::Best);
        let inst = e_n22_k4(&Overrides::default());
        let made = constructions(&inst, &o, None);
        // Under `avoid` the savings (387, two crossings) come after the sweep (397, none) and
        // the paper's method (399, none).
        let distance = |p: &Plan| Report::new(&inst, p).total_distance;
        let distances: Vec<f64> = made.iter().map(|k| distance(&k.1)).collect();
        assert_eq!(distances, [387.0, 397.0, 399.0]);
        assert_eq!(start(&made), Some(&made[1].1));
        // Three robots cannot serve E-n22-k4's sites (demand 22500, capacity 6000 each).
        let three = Overrides {
            robots: Some(3),
            ..Overrides::default()
        };
        let small = e_n22_k4(&three);
        let made = constructions(&small, &o, None);
        assert!(made.iter().all(|k| !k.1.unassigned.is_empty()));
        assert_eq!(start(&made), None);
    }
}
