//! What the checker can find wrong with a plan. Sites are named as the plan names them (input ids
//! for a JSON plan, CVRPLIB numbers for a `.sol`), routes by where they are in the file.

use crate::model::Id;
use std::fmt;

/// A robot limit (seed paper, Section 3, and its conclusion's generalisations).
#[derive(Clone, Debug, PartialEq)]
pub enum Limit {
    /// Energy `task + alpha * distance` above `capacity - reserve`.
    Energy {
        energy: f64,
        capacity: f64,
        reserve: f64,
    },
    /// More sites than `max_sites`.
    Sites { sites: usize, max_sites: usize },
    /// Longer than `max_distance`.
    Distance { distance: f64, max_distance: f64 },
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limit::Energy {
                energy,
                capacity,
                reserve,
            } if *reserve != 0.0 => write!(
                f,
                "energy: spends {energy} but may spend only {} (capacity {capacity} less reserve {reserve})",
                capacity - reserve
            ),
            Limit::Energy {
                energy, capacity, ..
            } => {
                write!(f, "energy: spends {energy}, above its capacity {capacity}")
            }
            Limit::Sites { sites, max_sites } => {
                write!(f, "max_sites: visits {sites} sites, more than {max_sites}")
            }
            Limit::Distance {
                distance,
                max_distance,
            } => {
                write!(
                    f,
                    "max_distance: drives {distance}, more than {max_distance}"
                )
            }
        }
    }
}

/// A figure a plan claims or the checker computes.
#[derive(Clone, Debug, PartialEq)]
pub enum Figure {
    Number(f64),
    Count(u64),
    Bool(bool),
    /// `null`: not computable (crossings without coordinates).
    Null,
}

impl fmt::Display for Figure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Figure::Number(v) => write!(f, "{v}"),
            Figure::Count(v) => write!(f, "{v}"),
            Figure::Bool(v) => write!(f, "{v}"),
            Figure::Null => f.write_str("null"),
        }
    }
}

/// One thing wrong with a plan.
#[derive(Clone, Debug, PartialEq)]
pub enum Violation {
    /// A route names a site the instance does not have.
    UnknownSite { route: String, site: Id },
    /// A route visits the depot between its sites.
    DepotInRoute { route: String },
    /// A route visits a site the instance cannot plan (for example unreachable on the network).
    ExcludedSite {
        route: String,
        site: Id,
        reason: String,
    },
    /// A site is visited more than once (the routes, one entry per visit).
    VisitedTwice { site: Id, routes: Vec<String> },
    /// A site is neither on a route nor listed as unassigned.
    Missing { site: Id },
    /// A site is listed as unassigned and also visited.
    AssignedAndUnassigned { site: Id, route: String },
    /// The unassigned list names something that is not a site of the instance.
    UnknownUnassigned { site: Id },
    /// The unassigned list names a site twice.
    UnassignedTwice { site: Id },
    /// A route names a robot the fleet does not have.
    UnknownRobot { route: String, robot: Id },
    /// A robot drives more than one route.
    RobotReused { robot: Id, routes: Vec<String> },
    /// More routes than the fixed fleet has robots.
    TooManyRoutes { routes: usize, robots: usize },
    /// A robot breaks one of its limits.
    LimitBroken {
        route: String,
        robot: Id,
        limit: Limit,
    },
    /// Two consecutive stops of a route have no path between them.
    NoPath {
        route: String,
        from: String,
        to: String,
    },
    /// The network path a route gives is not a valid path of the network for the route.
    BadPath { route: String, problem: String },
    /// A figure the plan states differs from the recomputed one.
    Mismatch {
        what: String,
        claimed: Figure,
        actual: Figure,
    },
    /// A `.sol` `Cost` line differs from the cost of its routes.
    CostMismatch { claimed: f64, actual: f64 },
}

impl Violation {
    /// Whether the plan cannot be carried out as written (as opposed to stating a wrong figure
    /// or a wrong path for a route that is otherwise fine).
    pub fn breaks_feasibility(&self) -> bool {
        !matches!(
            self,
            Violation::Mismatch { .. } | Violation::CostMismatch { .. } | Violation::BadPath { .. }
        )
    }
}

fn list(v: &[String]) -> String {
    v.join(", ")
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use Violation::*;
        match self {
            UnknownSite { route, site } => {
                write!(f, "{route}: site {site} is not a site of the instance")
            }
            DepotInRoute { route } => write!(f, "{route}: the depot appears among the sites"),
            ExcludedSite {
                route,
                site,
                reason,
            } => {
                write!(
                    f,
                    "{route}: site {site} cannot be planned ({reason}) but is visited"
                )
            }
            VisitedTwice { site, routes } => {
                write!(
                    f,
                    "site {site} is visited {} times ({})",
                    routes.len(),
                    list(routes)
                )
            }
            Missing { site } => write!(
                f,
                "site {site} is missing: on no route and not listed unassigned"
            ),
            AssignedAndUnassigned { site, route } => {
                write!(f, "site {site} is listed unassigned but visited on {route}")
            }
            UnknownUnassigned { site } => {
                write!(f, "unassigned: {site} is not a site of the instance")
            }
            UnassignedTwice { site } => write!(f, "unassigned: site {site} is listed twice"),
            UnknownRobot { route, robot } => {
                write!(f, "{route}: robot {robot} is not in the fleet")
            }
            RobotReused { robot, routes } => {
                write!(
                    f,
                    "robot {robot} drives {} routes ({})",
                    routes.len(),
                    list(routes)
                )
            }
            TooManyRoutes { routes, robots } => {
                write!(f, "{routes} routes but the fleet has only {robots} robots")
            }
            LimitBroken {
                route,
                robot,
                limit,
            } => write!(f, "{route}: robot {robot} breaks its {limit}"),
            NoPath { route, from, to } => write!(f, "{route}: no path from {from} to {to}"),
            BadPath { route, problem } => write!(f, "{route}: path: {problem}"),
            Mismatch {
                what,
                claimed,
                actual,
            } => {
                write!(f, "{what}: the plan says {claimed}, recomputed {actual}")
            }
            CostMismatch { claimed, actual } => {
                write!(
                    f,
                    "Cost: the plan says {claimed} but its routes cost {actual}"
                )
            }
        }
    }
}
