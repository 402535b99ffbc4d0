//! Which sites a plan visits: every site of the instance exactly once on the routes, or listed
//! as unassigned; references resolved to instance nodes by id (JSON plan) or by CVRPLIB number
//! (`.sol`).

use super::violation::Violation;
use super::{Numbering, SubmittedPlan};
use crate::model::{Id, Instance};
use std::collections::{HashMap, HashSet};

/// Resolves the site references of a plan to instance nodes.
pub(super) struct Sites<'a> {
    inst: &'a Instance,
    numbering: Numbering,
    by_id: HashMap<&'a Id, usize>,
    excluded: HashMap<&'a Id, String>,
}

pub(super) enum Site {
    Node(usize),
    Depot,
    Excluded(String),
    Unknown,
}

impl<'a> Sites<'a> {
    pub(super) fn new(inst: &'a Instance, numbering: Numbering) -> Self {
        let by_id = inst
            .nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (&n.id, i))
            .collect();
        let excluded = inst
            .excluded
            .iter()
            .map(|x| (&x.id, x.reason.to_string()))
            .collect();
        Sites {
            inst,
            numbering,
            by_id,
            excluded,
        }
    }

    pub(super) fn resolve(&self, r: &Id) -> Site {
        let i = match self.numbering {
            Numbering::Indices => match r {
                Id::Num(k) if (*k as usize) < self.inst.nodes.len() => Some(*k as usize),
                _ => None,
            },
            Numbering::Ids => self.by_id.get(r).copied(),
        };
        match i {
            Some(0) => Site::Depot,
            Some(i) => Site::Node(i),
            None => match self.excluded.get(r) {
                Some(reason) if self.numbering == Numbering::Ids => Site::Excluded(reason.clone()),
                _ => Site::Unknown,
            },
        }
    }

    /// How the plan refers to node `i`.
    pub(super) fn name(&self, i: usize) -> Id {
        match self.numbering {
            Numbering::Indices => Id::Num(i as u64),
            Numbering::Ids => self.inst.nodes[i].id.clone(),
        }
    }
}

/// Resolves every route's sites; returns each route's instance nodes (unknown references and the
/// depot left out) and the sites left unassigned with their reasons.
pub(super) fn coverage(
    inst: &Instance,
    plan: &SubmittedPlan,
    sites: &Sites,
    v: &mut Vec<Violation>,
) -> (Vec<Vec<usize>>, Vec<(Id, String)>) {
    let n = inst.nodes.len();
    let mut visits: Vec<Vec<String>> = vec![Vec::new(); n];
    let mut stops: Vec<Vec<usize>> = Vec::with_capacity(plan.routes.len());
    let mut mentioned_excluded: HashSet<&Id> = HashSet::new();
    for r in &plan.routes {
        let mut here = Vec::with_capacity(r.sites.len());
        let mut depot_seen = false;
        for s in &r.sites {
            match sites.resolve(s) {
                Site::Node(i) => {
                    visits[i].push(r.label.clone());
                    here.push(i);
                }
                Site::Depot if !depot_seen => {
                    depot_seen = true;
                    v.push(Violation::DepotInRoute {
                        route: r.label.clone(),
                    });
                }
                Site::Depot => {}
                Site::Excluded(reason) => {
                    mentioned_excluded.insert(s);
                    v.push(Violation::ExcludedSite {
                        route: r.label.clone(),
                        site: s.clone(),
                        reason,
                    });
                }
                Site::Unknown => v.push(Violation::UnknownSite {
                    route: r.label.clone(),
                    site: s.clone(),
                }),
            }
        }
        stops.push(here);
    }
    let mut unassigned: Vec<(Id, String)> = Vec::new();
    let mut listed = vec![false; n];
    for (s, reason) in &plan.unassigned {
        match sites.resolve(s) {
            Site::Node(i) if listed[i] => v.push(Violation::UnassignedTwice { site: s.clone() }),
            Site::Node(i) => {
                listed[i] = true;
                if let Some(route) = visits[i].first() {
                    v.push(Violation::AssignedAndUnassigned {
                        site: s.clone(),
                        route: route.clone(),
                    });
                } else {
                    unassigned.push((s.clone(), reason.clone()));
                }
            }
            Site::Excluded(_) if mentioned_excluded.contains(s) => {
                v.push(Violation::UnassignedTwice { site: s.clone() })
            }
            Site::Excluded(_) => {
                mentioned_excluded.insert(s);
                unassigned.push((s.clone(), reason.clone()));
            }
            Site::Depot | Site::Unknown => v.push(Violation::UnknownUnassigned { site: s.clone() }),
        }
    }
    for i in 1..n {
        if visits[i].len() > 1 {
            v.push(Violation::VisitedTwice {
                site: sites.name(i),
                routes: visits[i].clone(),
            });
        } else if visits[i].is_empty() && !listed[i] {
            v.push(Violation::Missing {
                site: sites.name(i),
            });
        }
    }
    for x in &inst.excluded {
        if plan.numbering == Numbering::Indices || !mentioned_excluded.contains(&x.id) {
            unassigned.push((x.id.clone(), x.reason.to_string()));
        }
    }
    (stops, unassigned)
}
