//! The JSON mission format (documented in `docs/mission-format.md`): a depot, sites with task
//! energy, robots each with its own capacity and limits, the travel-energy rate alpha of
//! `f(d) = alpha * d`, and optionally a network of nodes and arcs (two-way, one-way, closed) on
//! which distances are shortest paths (seed paper, Section 3, initialisation step iii).
//!
//! Unknown fields and wrong types are errors that name the field's path, e.g.
//! `sites[2].task_energy: invalid type: string "a", expected f64`.

use crate::error::{Error, Result};
use crate::formats::Overrides;
pub use crate::formats::mission_map::MapSpec;
use crate::model::{Convention, Distances, Fleet, Id, Instance, MAX_ROBOTS, Node, Point, Robot};
use serde::Deserialize;
use std::collections::HashMap;
use std::sync::Arc as Shared;

mod network;
#[cfg(test)]
mod tests;
use network::build_network;
pub use network::on_network;

/// An id in a mission or a plan file: a JSON number or string.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum IdSpec {
    Num(u64),
    Name(String),
}

impl From<IdSpec> for Id {
    fn from(s: IdSpec) -> Id {
        match s {
            IdSpec::Num(n) => Id::Num(n),
            IdSpec::Name(s) => Id::Name(s),
        }
    }
}

impl From<&IdSpec> for Id {
    fn from(s: &IdSpec) -> Id {
        match s {
            IdSpec::Num(n) => Id::Num(*n),
            IdSpec::Name(s) => Id::Name(s.clone()),
        }
    }
}

/// The depot.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepotSpec {
    pub id: IdSpec,
    pub x: Option<f64>,
    pub y: Option<f64>,
    /// The grid cell `[x, y]` on a mission with a `map`.
    pub cell: Option<[i64; 2]>,
}

/// A site with its task energy.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiteSpec {
    pub id: IdSpec,
    pub x: Option<f64>,
    pub y: Option<f64>,
    /// The grid cell `[x, y]` on a mission with a `map`.
    pub cell: Option<[i64; 2]>,
    #[serde(default)]
    pub task_energy: f64,
}

/// A robot, or `count` identical robots.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    pub id: Option<IdSpec>,
    pub capacity: f64,
    pub travel_energy_rate: Option<f64>,
    #[serde(default)]
    pub reserve: f64,
    pub max_sites: Option<usize>,
    pub max_distance: Option<f64>,
    pub count: Option<usize>,
}

/// How an arc may be driven.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(rename_all = "kebab-case")]
pub enum StatusSpec {
    TwoWay,
    OneWay,
    Closed,
}

/// A network node.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeSpec {
    pub id: IdSpec,
    pub x: f64,
    pub y: f64,
}

/// An arc between two network nodes; the length defaults to the Euclidean one.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArcSpec {
    pub from: IdSpec,
    pub to: IdSpec,
    pub length: Option<f64>,
    #[serde(default = "two_way")]
    pub status: StatusSpec,
}

fn two_way() -> StatusSpec {
    StatusSpec::TwoWay
}

/// A sparse network.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkSpec {
    pub nodes: Vec<NodeSpec>,
    pub arcs: Vec<ArcSpec>,
}

/// The distance convention of a mission without a network.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(rename_all = "lowercase")]
pub enum ConventionSpec {
    Exact,
    Rounded,
}

/// A mission file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mission {
    pub name: Option<String>,
    pub depot: DepotSpec,
    pub sites: Vec<SiteSpec>,
    pub robots: Vec<RobotSpec>,
    /// alpha for every robot that does not set its own (default 0).
    pub travel_energy_rate: Option<f64>,
    pub distance: Option<ConventionSpec>,
    pub network: Option<NetworkSpec>,
    /// A MovingAI grid map the robots drive on (`formats::mission_map`).
    pub map: Option<MapSpec>,
}

/// Parses a mission; errors name the field's path and the line.
pub fn parse(text: &str, file: &str) -> Result<Mission> {
    super::from_json(text, file)
}

fn finite(file: &str, what: String, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::input(file, format!("{what} is not finite")))
    }
}

fn nonneg(file: &str, what: String, v: f64) -> Result<f64> {
    let v = finite(file, what.clone(), v)?;
    if v < 0.0 {
        Err(Error::input(file, format!("{what} is negative ({v})")))
    } else {
        Ok(v)
    }
}

impl Mission {
    /// The robots, with `count` expanded and the overrides applied.
    fn fleet(&self, file: &str, o: &Overrides) -> Result<Fleet> {
        let alpha = nonneg(
            file,
            "travel_energy_rate".into(),
            self.travel_energy_rate.unwrap_or(0.0),
        )?;
        let total = self
            .robots
            .iter()
            .try_fold(0usize, |n, r| n.checked_add(r.count.unwrap_or(1)));
        if total.is_none_or(|n| n > MAX_ROBOTS) {
            return Err(Error::input(
                file,
                format!("robots: more than {MAX_ROBOTS} robots in all (their counts)"),
            ));
        }
        let mut robots = Vec::new();
        // Plans and the checker name robots by id, so two robots may not share one (given, or
        // made for a `count` or a robot without an id).
        let mut ids: HashMap<Id, usize> = HashMap::new();
        for (k, r) in self.robots.iter().enumerate() {
            let at = |f: &str| format!("robots[{k}].{f}");
            let count = r.count.unwrap_or(1);
            for c in 0..count {
                let id = match (&r.id, count) {
                    (Some(id), 1) => Id::from(id),
                    (Some(id), _) => Id::Name(format!("{}-{}", Id::from(id), c + 1)),
                    (None, _) => Id::Num(robots.len() as u64 + 1),
                };
                if let Some(first) = ids.insert(id.clone(), k) {
                    return Err(Error::input(
                        file,
                        format!("{}: robot `{id}` is also robots[{first}]", at("id")),
                    ));
                }
                let mut robot = Robot {
                    id,
                    capacity: nonneg(file, at("capacity"), r.capacity)?,
                    travel_energy_rate: nonneg(
                        file,
                        at("travel_energy_rate"),
                        r.travel_energy_rate.unwrap_or(alpha),
                    )?,
                    reserve: nonneg(file, at("reserve"), r.reserve)?,
                    max_sites: r.max_sites,
                    max_distance: r
                        .max_distance
                        .map(|d| nonneg(file, at("max_distance"), d))
                        .transpose()?,
                };
                o.apply(&mut robot);
                if robot.capacity <= 0.0 {
                    return Err(Error::input(
                        file,
                        format!("{}: capacity must be positive", at("capacity")),
                    ));
                }
                robots.push(robot);
            }
        }
        if robots.is_empty() {
            return Err(Error::input(file, "robots: the mission has no robot"));
        }
        if let Some(m) = o.robots {
            if m > robots.len() {
                return Err(Error::input(
                    file,
                    format!(
                        "--robots {m}: the mission lists only {} robots",
                        robots.len()
                    ),
                ));
            }
            robots.truncate(m);
        }
        Ok(Fleet::fixed(robots))
    }

    /// Builds the instance: positions, distances (Euclidean or shortest paths), fleet.
    pub fn instance(
        &self,
        file: &str,
        dir: Option<&std::path::Path>,
        o: &Overrides,
    ) -> Result<Instance> {
        let fleet = self.fleet(file, o)?;
        let depot_id = Id::from(&self.depot.id);
        let mut seen: HashMap<Id, usize> = HashMap::new();
        seen.insert(depot_id.clone(), usize::MAX);
        for (k, s) in self.sites.iter().enumerate() {
            let id = Id::from(&s.id);
            if seen.insert(id.clone(), k).is_some() {
                return Err(Error::input(
                    file,
                    format!("sites[{k}].id: `{id}` is used twice"),
                ));
            }
            nonneg(file, format!("sites[{k}].task_energy"), s.task_energy)?;
        }
        let name = self
            .name
            .clone()
            .unwrap_or_else(|| file.rsplit('/').next().unwrap_or(file).to_string());
        if let Some(map) = &self.map {
            return super::mission_map::instance(self, map, file, dir, name, fleet);
        }
        let cells = std::iter::once(("depot".to_string(), self.depot.cell)).chain(
            self.sites
                .iter()
                .enumerate()
                .map(|(k, s)| (format!("sites[{k}]"), s.cell)),
        );
        for (what, cell) in cells {
            if cell.is_some() {
                return Err(Error::input(
                    file,
                    format!("{what}.cell: cells are for missions on a map"),
                ));
            }
        }
        match &self.network {
            None => {
                let xy = |what: String, x: Option<f64>, y: Option<f64>| -> Result<Point> {
                    match (x, y) {
                        (Some(x), Some(y)) => Ok(Point::new(
                            finite(file, format!("{what}.x"), x)?,
                            finite(file, format!("{what}.y"), y)?,
                        )),
                        _ => Err(Error::input(
                            file,
                            format!("{what}: x and y are needed when the mission has no network"),
                        )),
                    }
                };
                let mut nodes = vec![Node {
                    id: depot_id,
                    pos: Some(xy("depot".into(), self.depot.x, self.depot.y)?),
                    task_energy: 0.0,
                }];
                for (k, s) in self.sites.iter().enumerate() {
                    nodes.push(Node {
                        id: Id::from(&s.id),
                        pos: Some(xy(format!("sites[{k}]"), s.x, s.y)?),
                        task_energy: s.task_energy,
                    });
                }
                let convention = match (o.distance, self.distance) {
                    (Some(c), _) => c,
                    (None, Some(ConventionSpec::Rounded)) => Convention::Rounded,
                    _ => Convention::Exact,
                };
                let pos = nodes.iter().filter_map(|n| n.pos).collect();
                Ok(Instance {
                    name,
                    nodes,
                    fleet,
                    dist: Distances::Euclidean { pos, convention },
                    excluded: Vec::new(),
                    network: None,
                })
            }
            Some(net) => {
                let (network, index) = build_network(net, file)?;
                let place = |what: String, id: &Id| -> Result<u32> {
                    index.get(id).copied().ok_or_else(|| {
                        Error::input(file, format!("{what}: `{id}` is not a network node"))
                    })
                };
                let mut node_of = vec![place("depot.id".into(), &depot_id)?];
                let mut nodes = vec![Node {
                    id: depot_id,
                    pos: Some(network.pos(node_of[0])),
                    task_energy: 0.0,
                }];
                for (k, s) in self.sites.iter().enumerate() {
                    let id = Id::from(&s.id);
                    let v = place(format!("sites[{k}].id"), &id)?;
                    node_of.push(v);
                    nodes.push(Node {
                        id,
                        pos: Some(network.pos(v)),
                        task_energy: s.task_energy,
                    });
                }
                Ok(on_network(
                    name,
                    nodes,
                    fleet,
                    Shared::new(network),
                    node_of,
                ))
            }
        }
    }
}
