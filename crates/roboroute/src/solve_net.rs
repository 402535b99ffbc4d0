//! The safety net of `Method::Best` for fleets too small to serve every site: the plan that
//! serves the most sites among the searches' and the constructions' (savings, sweep, the
//! paper's), then the one with the fewest crossings, then the cheapest.

use super::{Crossings, Objective, Options};
use crate::construct;
use crate::model::Instance;
use crate::plan::Plan;
use crate::search;

/// The best of the searches' plans (one per thread, the first winning ties) and the plans of
/// `others` (the constructions, made before the search for a fixed fleet) on what matters
/// first: fewer unassigned sites, then (with `Crossings::Avoid`) fewer crossings, then the
/// objective. The constructions are compared only when the best of the searches leaves sites
/// unassigned; where none were made, they are made then (an unlimited fleet, whose sites the
/// search always serves). With a fleet too small they often win: with `--robots 22` on
/// X-n153-k22 at 1 s the savings serve one site more than the search (5 against 6 left out),
/// and on E-n76-k14 with 13 robots as many with 19 crossings against 47 (with 21 robots on
/// X-n153-k22, 41 against 122).
///
/// Made after the search, they ran past its time limit: 1.4 s on Flanders2 (30,000 sites,
/// `--robots 50 --time-limit 5`), 0.3 s on X-n1001-k43 (sweep 0.24 s, savings 0.07 s, the
/// paper's 0.03 s).
///
/// A plan that serves every site but crosses is not compared with the constructions: the
/// search has already started from the savings and the sweep (`search::run`). None of them won
/// there: `bench A|B|E|P --time-limit 1` and the ten X instances at 3 s, with the fleets in
/// their names, compared them with the search's plan 13 times and took a construction once,
/// for fewer unassigned sites (X-n153-k22).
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
    if rest.is_empty() && best.unassigned.is_empty() && inst.excluded.is_empty() {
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
    if best_key.0 == 0 {
        return best;
    }
    let others = if others.is_empty() {
        constructions(inst, opts)
    } else {
        others
    };
    for Keyed(k, p) in others {
        if k < best_key {
            best = p;
            best_key = k;
        }
    }
    best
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
pub(super) fn constructions(inst: &Instance, opts: &Options) -> Vec<Keyed> {
    // The paper's method rebuilds a tour per candidate site, so its time grows with the
    // routes' length: 0.03 s on X-n1001-k43, 3.7 s on Leuven2 (4000 sites), 46 s on
    // Flanders2 (30,000). Beyond `search::SAVINGS_MAX` sites it is left out.
    let mut others = vec![construct::savings(inst)];
    if inst.has_positions() {
        others.push(construct::sweep(inst));
        if inst.n_sites() <= search::SAVINGS_MAX {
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

    #[test]
    fn the_safety_net_serves_the_sites_a_search_left_and_keeps_a_plan_that_serves_all() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/E-n22-k4.vrp");
        let inst = crate::formats::load(std::path::Path::new(path), &Overrides::default()).unwrap();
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
}
