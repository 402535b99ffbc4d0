//! The independent checker behind `roboroute check INSTANCE PLAN`: it recomputes every measure of
//! a submitted plan from the instance alone (distances, task and travel energy as in the seed
//! paper's Section 3, the robot limits of its conclusion, crossings) and lists every violation.
//!
//! It shares no code with the planners beyond the instance model and its distance function: not
//! `plan::Report`, not `geometry`, not the constructions. A plan is *valid* when it has no
//! violation, and *complete* when, in addition, no site is left unassigned; sites a plan lists as
//! unassigned (with a reason) make it incomplete, not wrong, while sites it loses are violations.
//!
//! ```
//! use roboroute::{check, formats};
//! let vrp = "NAME : t\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 10\nNODE_COORD_SECTION\n\
//!            1 0 0\n2 3 4\n3 -3 4\nDEMAND_SECTION\n1 0\n2 4\n3 4\nDEPOT_SECTION\n1\n-1\nEOF\n";
//! let inst = formats::load_text(vrp, "t.vrp", None, &Default::default()).unwrap();
//! let good = formats::sol::read("Route #1: 1 2\nCost 16\n", "t.sol").unwrap();
//! assert!(check::check(&inst, &good).is_valid());
//! let bad = formats::sol::read("Route #1: 1 1\nCost 16\n", "t.sol").unwrap();
//! let report = check::check(&inst, &bad);
//! assert_eq!(report.violations.len(), 3); // site 1 twice, site 2 missing, cost 10 not 16
//! ```

mod crossings;
mod paths;
mod submitted;
mod violation;

#[cfg(test)]
mod cvrplib_tests;
#[cfg(test)]
mod tests;

pub use submitted::{Numbering, PlanClaims, RouteClaims, SubmittedPlan, SubmittedRoute};
pub use violation::{Figure, Limit, Violation};

use crate::model::{Id, Instance, Point, Robot};
use std::collections::HashMap;

/// Relative tolerance of a limit (the model's own, so that a plan judged within its limits by
/// the planner is judged so here).
const LIMIT_TOLERANCE: f64 = 1e-9;
/// Relative tolerance between a stated figure and the recomputed one.
const CLAIM_TOLERANCE: f64 = 1e-6;

/// Whether a stated figure equals the recomputed one within [`CLAIM_TOLERANCE`].
fn same(claimed: f64, actual: f64) -> bool {
    claimed == actual || (claimed - actual).abs() <= CLAIM_TOLERANCE * actual.abs().max(1.0)
}

fn within(value: f64, bound: f64) -> bool {
    value <= bound + LIMIT_TOLERANCE * bound.abs().max(1.0)
}

/// One route as the checker measured it.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedRoute {
    /// Where the route is in the plan file.
    pub label: String,
    /// The robot that drives it, when the plan and fleet determine one.
    pub robot: Option<Robot>,
    /// The sites (instance node indices) the route visits, unknown references left out.
    pub sites: Vec<usize>,
    pub distance: f64,
    pub task_energy: f64,
    pub travel_energy: f64,
    pub energy: f64,
}

/// The checker's verdict: every violation found and every figure recomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckReport {
    pub violations: Vec<Violation>,
    /// Sites left unassigned (as the plan names them) with the reason given.
    pub unassigned: Vec<(Id, String)>,
    pub routes: Vec<CheckedRoute>,
    pub total_distance: f64,
    pub total_energy: f64,
    pub max_route_distance: f64,
    /// `None` when the instance has no coordinates.
    pub crossings: Option<usize>,
    /// On a network: nodes other than the depot's used by more than one robot's path.
    pub shared_nodes: Option<usize>,
    /// Routes with at least one site.
    pub robots_used: usize,
    /// Every site assigned and every route possible and within its robot's limits.
    pub feasible: bool,
}

impl CheckReport {
    /// Whether the plan has no violation (it may leave sites unassigned).
    pub fn is_valid(&self) -> bool {
        self.violations.is_empty()
    }

    /// Whether the plan is valid and assigns every site.
    pub fn is_complete(&self) -> bool {
        self.is_valid() && self.unassigned.is_empty()
    }
}

/// Resolves the site references of a plan to instance nodes.
struct Sites<'a> {
    inst: &'a Instance,
    numbering: Numbering,
    by_id: HashMap<&'a Id, usize>,
    excluded: HashMap<&'a Id, String>,
}

enum Site {
    Node(usize),
    Depot,
    Excluded(String),
    Unknown,
}

impl<'a> Sites<'a> {
    fn new(inst: &'a Instance, numbering: Numbering) -> Self {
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

    fn resolve(&self, r: &Id) -> Site {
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
    fn name(&self, i: usize) -> Id {
        match self.numbering {
            Numbering::Indices => Id::Num(i as u64),
            Numbering::Ids => self.inst.nodes[i].id.clone(),
        }
    }
}

/// Checks `plan` against `inst`, recomputing everything.
pub fn check(inst: &Instance, plan: &SubmittedPlan) -> CheckReport {
    let mut v: Vec<Violation> = Vec::new();
    let sites = Sites::new(inst, plan.numbering);
    let n = inst.nodes.len();

    // Every site exactly once, or listed unassigned.
    let mut visits: Vec<Vec<String>> = vec![Vec::new(); n];
    let mut stops: Vec<Vec<usize>> = Vec::with_capacity(plan.routes.len());
    let mut mentioned_excluded: Vec<&Id> = Vec::new();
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
                    mentioned_excluded.push(s);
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
            Site::Excluded(_) if mentioned_excluded.contains(&s) => {
                v.push(Violation::UnassignedTwice { site: s.clone() })
            }
            Site::Excluded(_) => {
                mentioned_excluded.push(s);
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
        if plan.numbering == Numbering::Indices || !mentioned_excluded.contains(&&x.id) {
            unassigned.push((x.id.clone(), x.reason.to_string()));
        }
    }

    // Robots.
    let robots = assign_robots(inst, plan, &mut v);

    // Measures, limits and per-route claims.
    let mut routes = Vec::with_capacity(plan.routes.len());
    let mut energy_known = true;
    for ((r, here), robot) in plan.routes.iter().zip(&stops).zip(robots) {
        let m = measure(inst, &sites, r, here, robot, &mut v);
        energy_known &= m.robot.is_some() || m.sites.is_empty();
        routes.push(m);
    }
    // Totals.
    let used: Vec<&CheckedRoute> = routes.iter().filter(|r| !r.sites.is_empty()).collect();
    let total_distance: f64 = routes.iter().map(|r| r.distance).sum();
    let total_energy: f64 = routes.iter().map(|r| r.energy).sum();
    let max_route_distance = routes.iter().map(|r| r.distance).fold(0.0, f64::max);
    let (crossings, shared_nodes) = conflicts(inst, plan, &routes, &mut v);
    let feasible = unassigned.is_empty() && !v.iter().any(Violation::breaks_feasibility);
    let robots_used = used.len();

    let c = &plan.claims;
    let mut claim = |what: &str, claimed: Option<f64>, actual: f64| {
        if let Some(claimed) = claimed
            && !same(claimed, actual)
        {
            let (claimed, actual) = (Figure::Number(claimed), Figure::Number(actual));
            v.push(Violation::Mismatch {
                what: what.into(),
                claimed,
                actual,
            });
        }
    };
    claim("total_distance", c.total_distance, total_distance);
    if energy_known {
        claim("total_energy", c.total_energy, total_energy);
    }
    claim(
        "max_route_distance",
        c.max_route_distance,
        max_route_distance,
    );
    let mut count = |what: &str, claimed: Option<Figure>, actual: Figure| {
        if let Some(claimed) = claimed
            && claimed != actual
        {
            v.push(Violation::Mismatch {
                what: what.into(),
                claimed,
                actual,
            });
        }
    };
    let fig = |x: Option<usize>| x.map_or(Figure::Null, |x| Figure::Count(x as u64));
    count(
        "robots_used",
        c.robots_used.map(Figure::Count),
        Figure::Count(robots_used as u64),
    );
    count(
        "crossings",
        c.crossings.map(|x| x.map_or(Figure::Null, Figure::Count)),
        fig(crossings),
    );
    count(
        "shared_nodes",
        c.shared_nodes.map(Figure::Count),
        fig(shared_nodes),
    );
    count(
        "feasible",
        c.feasible.map(Figure::Bool),
        Figure::Bool(feasible),
    );
    if let Some((claimed, decimals)) = c.cost
        && !cost_agrees(claimed, decimals, total_distance)
    {
        v.push(Violation::CostMismatch {
            claimed,
            actual: total_distance,
        });
    }

    CheckReport {
        violations: v,
        unassigned,
        routes,
        total_distance,
        total_energy,
        max_route_distance,
        crossings,
        shared_nodes,
        robots_used,
        feasible,
    }
}

/// A `.sol` cost agrees with the routes' total: exactly when the total is a whole number (rounded
/// distances), else within [`CLAIM_TOLERANCE`] or half a unit of the cost's last decimal.
fn cost_agrees(claimed: f64, decimals: usize, actual: f64) -> bool {
    if actual.fract() == 0.0 {
        return claimed == actual;
    }
    let half_unit = 0.5 * 10f64.powi(-(decimals.min(300) as i32));
    same(claimed, actual) || (claimed - actual).abs() <= half_unit
}

/// The robot of each route: the one it names, else the next robot of a fixed fleet that no
/// route names, else (unlimited fleet) a copy of the fleet's robot.
fn assign_robots(
    inst: &Instance,
    plan: &SubmittedPlan,
    v: &mut Vec<Violation>,
) -> Vec<Option<Robot>> {
    let fleet = &inst.fleet;
    let listed = fleet.listed();
    let mut named: HashMap<&Id, Vec<String>> = HashMap::new();
    for r in plan.routes.iter().filter(|r| !r.sites.is_empty()) {
        if let Some(id) = &r.robot {
            named.entry(id).or_default().push(r.label.clone());
        }
    }
    let mut reused: Vec<(&Id, &Vec<String>)> = named
        .iter()
        .filter(|(_, l)| l.len() > 1)
        .map(|(i, l)| (*i, l))
        .collect();
    reused.sort();
    for (robot, routes) in reused {
        v.push(Violation::RobotReused {
            robot: robot.clone(),
            routes: routes.clone(),
        });
    }
    let mut free = listed.iter().filter(|r| !named.contains_key(&r.id));
    let nonempty = plan.routes.iter().filter(|r| !r.sites.is_empty()).count();
    if let Some(m) = fleet.size()
        && nonempty > m
    {
        v.push(Violation::TooManyRoutes {
            routes: nonempty,
            robots: m,
        });
    }
    let mut k = 0;
    plan.routes
        .iter()
        .map(|r| {
            let robot = match (&r.robot, fleet.is_unlimited()) {
                (Some(id), false) => {
                    let found = listed.iter().find(|x| &x.id == id).cloned();
                    if found.is_none() {
                        v.push(Violation::UnknownRobot {
                            route: r.label.clone(),
                            robot: id.clone(),
                        });
                    }
                    found
                }
                (Some(id), true) => fleet.robot(0).map(|x| Robot {
                    id: id.clone(),
                    ..x
                }),
                (None, _) if r.sites.is_empty() => None,
                (None, false) => free.next().cloned(),
                (None, true) => fleet.robot(k),
            };
            k += usize::from(!r.sites.is_empty());
            robot
        })
        .collect()
}

/// Measures one route, checks its robot's limits and the figures the route states.
fn measure(
    inst: &Instance,
    sites: &Sites,
    r: &SubmittedRoute,
    here: &[usize],
    robot: Option<Robot>,
    v: &mut Vec<Violation>,
) -> CheckedRoute {
    let mut distance = 0.0;
    let mut prev = 0;
    for &s in here
        .iter()
        .chain(if here.is_empty() { None } else { Some(&0) })
    {
        let d = inst.d(prev, s);
        if !d.is_finite() {
            let name = |i: usize| {
                if i == 0 {
                    "the depot".to_string()
                } else {
                    format!("site {}", sites.name(i))
                }
            };
            v.push(Violation::NoPath {
                route: r.label.clone(),
                from: name(prev),
                to: name(s),
            });
        }
        distance += d;
        prev = s;
    }
    let task_energy: f64 = here.iter().map(|&s| inst.nodes[s].task_energy).sum();
    let alpha = robot.as_ref().map_or(0.0, |x| x.travel_energy_rate);
    let travel_energy = if alpha == 0.0 { 0.0 } else { alpha * distance };
    let energy = task_energy + travel_energy;
    if let Some(robot) = &robot {
        let broken = |limit| Violation::LimitBroken {
            route: r.label.clone(),
            robot: robot.id.clone(),
            limit,
        };
        if !within(energy, robot.capacity - robot.reserve) {
            v.push(broken(Limit::Energy {
                energy,
                capacity: robot.capacity,
                reserve: robot.reserve,
            }));
        }
        if let Some(max_sites) = robot.max_sites
            && here.len() > max_sites
        {
            v.push(broken(Limit::Sites {
                sites: here.len(),
                max_sites,
            }));
        }
        if let Some(max_distance) = robot.max_distance
            && !within(distance, max_distance)
        {
            v.push(broken(Limit::Distance {
                distance,
                max_distance,
            }));
        }
    }
    let c = &r.claims;
    let mut claim = |what: &str, claimed: Option<f64>, actual: Option<f64>| {
        if let (Some(claimed), Some(actual)) = (claimed, actual)
            && !same(claimed, actual)
        {
            let what = format!("{}.{what}", r.label);
            v.push(Violation::Mismatch {
                what,
                claimed: Figure::Number(claimed),
                actual: Figure::Number(actual),
            });
        }
    };
    let known = robot.is_some().then_some(());
    claim("distance", c.distance, Some(distance));
    claim("task_energy", c.task_energy, Some(task_energy));
    claim(
        "travel_energy",
        c.travel_energy,
        known.map(|_| travel_energy),
    );
    claim("energy", c.energy, known.map(|_| energy));
    claim("capacity", c.capacity, robot.as_ref().map(|x| x.capacity));
    CheckedRoute {
        label: r.label.clone(),
        robot,
        sites: here.to_vec(),
        distance,
        task_energy,
        travel_energy,
        energy,
    }
}

/// Crossings (and, on a network, shared nodes) of the plan's routes; checks the stated paths.
fn conflicts(
    inst: &Instance,
    plan: &SubmittedPlan,
    routes: &[CheckedRoute],
    v: &mut Vec<Violation>,
) -> (Option<usize>, Option<usize>) {
    if let Some(e) = &inst.network {
        let ids = paths::index(&e.network);
        let mut all = Vec::new();
        for (r, m) in plan
            .routes
            .iter()
            .zip(routes)
            .filter(|(_, m)| !m.sites.is_empty())
        {
            let stated = paths::Stated {
                path: r.claims.path.as_deref(),
                length: r.claims.path_length,
            };
            all.push(paths::route_path(
                e, &ids, &r.label, &m.sites, m.distance, stated, v,
            ));
        }
        let lines: Vec<Vec<Point>> = all
            .iter()
            .map(|p| p.iter().map(|&u| e.network.pos(u)).collect())
            .collect();
        let depot = e.network.pos(e.node_of[0]);
        return (
            Some(crossings::count(depot, &lines)),
            Some(paths::shared_nodes(e, &all)),
        );
    }
    let pos: Option<Vec<Point>> = inst.nodes.iter().map(|n| n.pos).collect();
    let Some(pos) = pos else {
        return (None, None);
    };
    let lines: Vec<Vec<Point>> = routes
        .iter()
        .filter(|m| !m.sites.is_empty())
        .map(|m| {
            std::iter::once(0)
                .chain(m.sites.iter().copied())
                .chain([0])
                .map(|i| pos[i])
                .collect()
        })
        .collect();
    (Some(crossings::count(pos[0], &lines)), None)
}
