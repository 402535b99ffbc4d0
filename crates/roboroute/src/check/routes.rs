//! Each route on its own: the robot that drives it (named by the plan, or the next free one of
//! the fleet), its length, its task and travel energy (seed paper, Section 3: energy =
//! sum of task energy + alpha * distance), its robot's limits and the figures it states.

use super::coverage::Sites;
use super::violation::{Figure, Limit, Violation};
use super::{CheckedRoute, SubmittedPlan, SubmittedRoute, same, within};
use crate::model::{Id, Instance, Robot};
use std::collections::HashMap;

/// The robot of each route: the one it names, else the next robot of a fixed fleet that no
/// route names, else (unlimited fleet) a copy of the fleet's robot.
pub(super) fn assign_robots(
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
pub(super) fn measure(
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
