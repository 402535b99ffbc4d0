//! File formats: instances in (`.vrp`, the JSON mission), plans out (JSON plan, CVRPLIB `.sol`,
//! SVG picture, summary table) and plans back in for the checker.

pub mod mission;
pub mod vrp;

use crate::error::{Error, Result};
use crate::model::{Convention, Distances, Fleet, Id, Instance, Node, Robot};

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
