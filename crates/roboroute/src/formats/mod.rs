//! File formats: instances in (`.vrp`, the JSON mission), plans out (JSON plan, CVRPLIB `.sol`,
//! SVG picture, summary table) and plans back in for the checker.

pub mod grid_map;
pub mod mission;
pub mod mission_map;
pub mod plan_json;
pub mod sol;
pub mod summary;
pub mod svg;
pub mod vrp;

use crate::error::{Error, Result};
use crate::model::{Convention, Distances, Fleet, Id, Instance, MAX_ROBOTS, Node, Robot};

/// Settings given on the command line (or by a caller) that override or complete an instance
/// file: the paper's `m` and `E_k-cap`, alpha, the distance convention and the robot limits.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// Fix the fleet to this many robots (unlimited for `.vrp` otherwise).
    pub robots: Option<usize>,
    /// Energy capacity of every robot.
    pub capacity: Option<f64>,
    /// Travel-energy rate alpha of every robot.
    pub travel_energy_rate: Option<f64>,
    /// Distance convention for coordinates (default: rounded for `.vrp`, exact for missions).
    pub distance: Option<Convention>,
    /// Limits applied to every robot.
    pub max_sites: Option<usize>,
    pub max_distance: Option<f64>,
    pub reserve: Option<f64>,
}

impl Overrides {
    /// Applies capacity, rate and limits to `robot`.
    pub fn apply(&self, robot: &mut Robot) {
        if let Some(c) = self.capacity {
            robot.capacity = c;
        }
        if let Some(a) = self.travel_energy_rate {
            robot.travel_energy_rate = a;
        }
        if let Some(r) = self.reserve {
            robot.reserve = r;
        }
        if self.max_sites.is_some() {
            robot.max_sites = self.max_sites;
        }
        if self.max_distance.is_some() {
            robot.max_distance = self.max_distance;
        }
    }

    /// Checks the values a user can get wrong.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: &str, v: f64| {
            Error::Invalid(format!("{what} must be a finite number >= 0, not {v}"))
        };
        for (what, v) in [
            ("capacity", self.capacity),
            ("travel-energy", self.travel_energy_rate),
            ("max-distance", self.max_distance),
            ("reserve", self.reserve),
        ] {
            if let Some(v) = v
                && (!v.is_finite() || v < 0.0)
            {
                return Err(bad(what, v));
            }
        }
        if self.robots == Some(0) {
            return Err(Error::Invalid("--robots must be at least 1".into()));
        }
        Ok(())
    }
}

/// Reads JSON `text` of `file` as a `T`; errors give the line and the field's path.
fn from_json<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let at = if path == "." {
            String::new()
        } else {
            format!("{path}: ")
        };
        Error::at(file, inner.line(), format!("{at}{inner}"))
    })
}

/// Reads the instance at `path`: a JSON mission when the text starts with `{`, else a `.vrp`.
pub fn load(path: &std::path::Path, o: &Overrides) -> Result<Instance> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        file: file.clone(),
        source,
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        Error::input(
            &file,
            format!(
                "not a text file (invalid UTF-8 at byte {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    load_text(&text, &file, path.parent(), o)
}

/// Reads an instance from `text`; `file` names it in messages and `dir` resolves relative files
/// a mission refers to.
pub fn load_text(
    text: &str,
    file: &str,
    dir: Option<&std::path::Path>,
    o: &Overrides,
) -> Result<Instance> {
    o.validate()?;
    if text.trim_start().starts_with('{') {
        mission::parse(text, file)?.instance(file, dir, o)
    } else {
        from_vrp(vrp::parse(text, file)?, file, o)
    }
}

/// Builds an instance from a parsed `.vrp`: identical robots with the file's CAPACITY (or the
/// override), an unlimited fleet unless `robots` fixes it, rounded distances unless `exact`.
pub fn from_vrp(v: vrp::VrpFile, file: &str, o: &Overrides) -> Result<Instance> {
    let capacity = o
        .capacity
        .or(v.capacity)
        .ok_or_else(|| Error::input(file, "no CAPACITY in the file; give one with --capacity"))?;
    if capacity <= 0.0 {
        return Err(Error::input(
            file,
            format!("capacity is {capacity}; it must be positive"),
        ));
    }
    let mut robot = Robot::new(Id::Num(1), capacity, 0.0);
    o.apply(&mut robot);
    robot.capacity = capacity;
    let fleet = match o.robots {
        Some(m) if m > MAX_ROBOTS => {
            return Err(Error::input(
                file,
                format!("--robots {m}: at most {MAX_ROBOTS} robots"),
            ));
        }
        Some(m) => Fleet::fixed(
            (1..=m as u64)
                .map(|k| Robot {
                    id: Id::Num(k),
                    ..robot.clone()
                })
                .collect(),
        ),
        None => Fleet::unlimited(robot),
    };
    let dist = match v.weights {
        vrp::Weights::Euclidean => Distances::Euclidean {
            pos: v.pos.clone().unwrap_or_default(),
            convention: o.distance.unwrap_or(Convention::Rounded),
        },
        vrp::Weights::Matrix(d) => Distances::Matrix { n: v.ids.len(), d },
    };
    let nodes = (0..v.ids.len())
        .map(|i| Node {
            id: v.ids[i].clone(),
            pos: v.pos.as_ref().map(|p| p[i]),
            task_energy: if i == 0 { 0.0 } else { v.demand[i] },
        })
        .collect();
    Ok(Instance {
        name: v.name,
        nodes,
        fleet,
        dist,
        excluded: Vec::new(),
        network: None,
    })
}

/// Reads a plan file: a JSON plan when the text starts with `{`, else a CVRPLIB `.sol`.
pub fn read_plan(path: &std::path::Path) -> Result<crate::check::SubmittedPlan> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        file: file.clone(),
        source,
    })?;
    if text.trim_start().starts_with('{') {
        plan_json::read(&text, &file)
    } else {
        sol::read(&text, &file)
    }
}

/// The plan a file states, on `inst`'s node indices (for `--initial`): every site reference must
/// be a site of the instance, each at most once; robots are matched by id on a fixed fleet.
pub fn to_plan(inst: &Instance, sub: &crate::check::SubmittedPlan) -> Result<crate::plan::Plan> {
    use crate::check::Numbering;
    let mut seen = vec![false; inst.nodes.len()];
    let mut plan = crate::plan::Plan::default();
    let mut used = vec![false; inst.fleet.listed().len()];
    for (k, r) in sub.routes.iter().enumerate() {
        let mut sites = Vec::with_capacity(r.sites.len());
        for s in &r.sites {
            let i = match (sub.numbering, s) {
                (Numbering::Indices, Id::Num(n)) if (*n as usize) < inst.nodes.len() => {
                    Some(*n as usize)
                }
                (Numbering::Ids, id) => inst.index_of(id),
                _ => None,
            };
            let i = i.filter(|&i| i > 0).ok_or_else(|| {
                Error::input(
                    &sub.file,
                    format!("route {}: `{s}` is not a site of {}", r.label, inst.name),
                )
            })?;
            if std::mem::replace(&mut seen[i], true) {
                return Err(Error::input(
                    &sub.file,
                    format!("route {}: site `{s}` is visited twice", r.label),
                ));
            }
            sites.push(i);
        }
        let robot = if inst.fleet.is_unlimited() {
            k
        } else {
            let pick = r
                .robot
                .as_ref()
                .and_then(|id| inst.fleet.listed().iter().position(|rb| &rb.id == id))
                .or_else(|| used.iter().position(|u| !u));
            match pick {
                Some(p) if !used[p] => p,
                _ => {
                    return Err(Error::input(
                        &sub.file,
                        format!("route {}: no free robot of the fleet for it", r.label),
                    ));
                }
            }
        };
        if robot < used.len() {
            used[robot] = true;
        }
        plan.routes.push(crate::plan::Route { robot, sites });
    }
    Ok(plan)
}
