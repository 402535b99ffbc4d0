//! VROOM's problem JSON (github.com/VROOM-Project/vroom, docs/API.md) read into an instance:
//! jobs become sites (delivery, or the legacy `amount`, as task energy), vehicles become robots
//! (capacity, `max_tasks`, `max_distance`) that all start and end at one depot. Features the
//! model does not have (time windows, skills, shipments, pickups, breaks, open routes, several
//! depots, multi-dimensional amounts...) are rejected with a message that names the field; a few
//! that do not change the routes (descriptions, priorities, service and setup times, profile,
//! `options.g`) are accepted and ignored or echoed. Unknown fields are rejected.

use crate::error::ApiError;
use roboroute::model::{Distances, Fleet, Id, Instance, Node, Point, Robot};
use serde::Deserialize;
use serde_json::Value;

pub use super::checks::great_circle;
use super::checks::{amount, bad, check_job, check_vehicle, location, square};

/// A VROOM job.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Job {
    pub id: u64,
    pub location: Option<[f64; 2]>,
    pub location_index: Option<usize>,
    pub delivery: Option<Vec<f64>>,
    pub amount: Option<Vec<f64>>,
    pub pickup: Option<Vec<f64>>,
    #[serde(default)]
    pub service: f64,
    #[serde(default)]
    pub setup: f64,
    #[serde(default)]
    pub priority: f64,
    pub description: Option<String>,
    pub skills: Option<Vec<u64>>,
    pub time_windows: Option<Value>,
    pub service_per_type: Option<Value>,
    pub setup_per_type: Option<Value>,
}

/// A VROOM vehicle.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    pub id: u64,
    pub profile: Option<String>,
    pub start: Option<[f64; 2]>,
    pub start_index: Option<usize>,
    pub end: Option<[f64; 2]>,
    pub end_index: Option<usize>,
    pub capacity: Option<Vec<f64>>,
    pub max_tasks: Option<usize>,
    pub max_distance: Option<f64>,
    pub description: Option<String>,
    #[serde(rename = "type")]
    pub kind: Option<String>,
    pub skills: Option<Vec<u64>>,
    pub time_window: Option<Value>,
    pub breaks: Option<Value>,
    pub speed_factor: Option<f64>,
    pub max_travel_time: Option<Value>,
    pub costs: Option<Value>,
    pub steps: Option<Value>,
}

/// One profile's matrices.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Matrices {
    pub durations: Option<Vec<Vec<f64>>>,
    pub distances: Option<Vec<Vec<f64>>>,
    pub costs: Option<Vec<Vec<f64>>>,
}

/// VROOM's `options` (only `g`, the request for route geometry, which is ignored).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VroomOptions {
    #[serde(default)]
    pub g: bool,
}

/// A VROOM problem.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Problem {
    #[serde(default)]
    pub jobs: Vec<Job>,
    #[serde(default)]
    pub vehicles: Vec<Vehicle>,
    pub shipments: Option<Vec<Value>>,
    pub matrices: Option<std::collections::BTreeMap<String, Matrices>>,
    /// The legacy single durations matrix.
    pub matrix: Option<Vec<Vec<f64>>>,
    pub options: Option<VroomOptions>,
}

/// The problem as an instance, with what the answer needs to speak VROOM again.
pub struct Converted {
    pub inst: Instance,
    pub problem: Problem,
    /// Matrix index of each instance node (depot first), when the problem has matrices.
    pub index: Option<Vec<usize>>,
    /// Travel durations and distances along each arc, for the answer's figures.
    pub durations: Option<Vec<Vec<f64>>>,
    pub distances: Option<Vec<Vec<f64>>>,
    /// Number of amount dimensions (0 or 1).
    pub dims: usize,
}

/// Converts `problem` into an instance with at most `max_sites` sites.
pub fn convert(problem: Problem, max_sites: usize) -> Result<Converted, ApiError> {
    if problem.shipments.as_ref().is_some_and(|s| !s.is_empty()) {
        return Err(bad(
            "shipments".into(),
            "shipments are not supported (jobs only)",
        ));
    }
    if problem.vehicles.is_empty() {
        return Err(bad("vehicles".into(), "the problem has no vehicle"));
    }
    if problem.jobs.len() > max_sites {
        return Err(crate::request::too_many(
            "jobs",
            problem.jobs.len(),
            max_sites,
        ));
    }
    let mut ids = std::collections::HashSet::new();
    for (k, j) in problem.jobs.iter().enumerate() {
        check_job(k, j)?;
        if !ids.insert(j.id) {
            return Err(bad(
                format!("jobs[{k}].id"),
                &format!("{} is used twice", j.id),
            ));
        }
    }
    let mut vids = std::collections::HashSet::new();
    for (k, v) in problem.vehicles.iter().enumerate() {
        check_vehicle(k, v)?;
        if !vids.insert(v.id) {
            return Err(bad(
                format!("vehicles[{k}].id"),
                &format!("{} is used twice", v.id),
            ));
        }
    }
    let v0 = &problem.vehicles[0];
    for (k, v) in problem.vehicles.iter().enumerate() {
        let same = |a: &Vehicle| (a.start, a.start_index, a.end, a.end_index);
        if same(v) != same(v0) || v.start != v.end || v.start_index != v.end_index {
            return Err(bad(
                format!("vehicles[{k}].start"),
                "every vehicle must start and end at one common depot (several depots are not supported)",
            ));
        }
        if v.profile != v0.profile {
            return Err(bad(
                format!("vehicles[{k}].profile"),
                "all vehicles must share one profile",
            ));
        }
    }
    // Task energy per job and the number of amount dimensions.
    let mut task = Vec::with_capacity(problem.jobs.len());
    let mut dims = 0;
    for (k, j) in problem.jobs.iter().enumerate() {
        let d = amount(&j.delivery, format!("jobs[{k}].delivery"))?;
        let a = amount(&j.amount, format!("jobs[{k}].amount"))?;
        if d.is_some() || a.is_some() {
            dims = 1;
        }
        task.push(d.or(a).unwrap_or(0.0));
    }
    let total: f64 = task.iter().sum();
    let mut robots = Vec::new();
    for (k, v) in problem.vehicles.iter().enumerate() {
        let cap = amount(&v.capacity, format!("vehicles[{k}].capacity"))?;
        if cap == Some(0.0) {
            return Err(bad(format!("vehicles[{k}].capacity"), "must be positive"));
        }
        if cap.is_some() {
            dims = 1;
        }
        let mut r = Robot::new(Id::Num(v.id), cap.unwrap_or(total + 1.0), 0.0);
        r.max_sites = v.max_tasks;
        r.max_distance = v.max_distance;
        robots.push(r);
    }
    // Positions, when every location is given.
    let depot_pos = v0
        .start
        .map(|p| location(p, "vehicles[0].start".into()))
        .transpose()?;
    let mut pos = vec![depot_pos];
    for (k, j) in problem.jobs.iter().enumerate() {
        pos.push(
            j.location
                .map(|p| location(p, format!("jobs[{k}].location")))
                .transpose()?,
        );
    }
    // Distances: the cost matrix of the vehicles' profile, or great circles on the locations.
    let profile = v0.profile.clone().unwrap_or_else(|| "car".into());
    let (mut durations, mut distances, mut costs) = (None, None, None);
    if let Some(ms) = &problem.matrices {
        let Some(m) = ms.get(&profile) else {
            return Err(bad(
                "matrices".into(),
                &format!("no matrices for profile `{profile}`"),
            ));
        };
        durations = m.durations.clone();
        distances = m.distances.clone();
        costs = m.costs.clone();
    }
    if let Some(m) = &problem.matrix {
        if durations.is_some() {
            return Err(bad("matrix".into(), "give either `matrix` or `matrices`"));
        }
        durations = Some(m.clone());
    }
    for (name, m) in [
        ("durations", &durations),
        ("distances", &distances),
        ("costs", &costs),
    ] {
        if let Some(m) = m {
            square(m, &format!("matrices.{profile}.{name}"))?;
        }
    }
    let n = problem.jobs.len() + 1;
    let matrix = costs
        .clone()
        .or_else(|| durations.clone())
        .or_else(|| distances.clone());
    let (dist, index) = match matrix {
        Some(m) => {
            let mut index =
                vec![v0.start_index.ok_or_else(|| {
                    bad("vehicles[0].start_index".into(), "needed with a matrix")
                })?];
            for (k, j) in problem.jobs.iter().enumerate() {
                index.push(j.location_index.ok_or_else(|| {
                    bad(format!("jobs[{k}].location_index"), "needed with a matrix")
                })?);
            }
            let sizes = [&durations, &distances, &costs];
            let len = sizes
                .iter()
                .filter_map(|m| m.as_ref().map(Vec::len))
                .min()
                .unwrap_or(0);
            if let Some(bad_at) = index.iter().position(|&i| i >= len) {
                let field = match bad_at {
                    0 => "vehicles[0].start_index".to_string(),
                    k => format!("jobs[{}].location_index", k - 1),
                };
                return Err(bad(
                    field,
                    &format!("{} is outside the matrix ({len} rows)", index[bad_at]),
                ));
            }
            let mut d = Vec::with_capacity(n * n);
            for &a in &index {
                d.extend(index.iter().map(|&b| m[a][b]));
            }
            (Distances::Matrix { n, d }, Some(index))
        }
        None => {
            let Some(all) = pos.iter().copied().collect::<Option<Vec<Point>>>() else {
                let k = pos.iter().position(Option::is_none).unwrap_or(0);
                let field = if k == 0 {
                    "vehicles[0].start".into()
                } else {
                    format!("jobs[{}].location", k - 1)
                };
                return Err(bad(
                    field,
                    "a location is needed when the problem has no matrix",
                ));
            };
            let mut d = Vec::with_capacity(n * n);
            for a in &all {
                d.extend(all.iter().map(|b| great_circle(*a, *b)));
            }
            (Distances::Matrix { n, d }, None)
        }
    };
    let has_pos = pos.iter().all(Option::is_some);
    let mut nodes = vec![Node {
        id: Id::Name("depot".into()),
        pos: None,
        task_energy: 0.0,
    }];
    for (k, j) in problem.jobs.iter().enumerate() {
        nodes.push(Node {
            id: Id::Num(j.id),
            pos: None,
            task_energy: task[k],
        });
    }
    if has_pos {
        nodes.iter_mut().zip(&pos).for_each(|(nd, p)| nd.pos = *p);
    }
    let inst = Instance {
        name: "vroom".into(),
        nodes,
        fleet: Fleet::fixed(robots),
        dist,
        excluded: Vec::new(),
        network: None,
    };
    Ok(Converted {
        inst,
        problem,
        index,
        durations,
        distances,
        dims,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(v: Value) -> Result<Converted, ApiError> {
        convert(
            serde_json::from_value(v).map_err(|e| ApiError::bad(e.to_string()))?,
            100,
        )
    }

    #[test]
    fn jobs_and_vehicles_become_sites_and_robots() {
        let c = parse(serde_json::json!({
            "vehicles": [{"id": 7, "start_index": 0, "end_index": 0, "capacity": [10], "max_tasks": 2}],
            "jobs": [{"id": 1, "location_index": 1, "delivery": [4]}, {"id": 2, "location_index": 2, "amount": [3]}],
            "matrix": [[0, 5, 6], [5, 0, 2], [6, 2, 0]]
        }))
        .unwrap();
        assert_eq!(c.inst.n_sites(), 2);
        assert_eq!(c.inst.task(2), 3.0);
        assert_eq!(c.inst.d(1, 2), 2.0);
        let r = c.inst.fleet.robot(0).unwrap();
        assert_eq!((r.id, r.capacity, r.max_sites), (Id::Num(7), 10.0, Some(2)));
        assert!(!c.inst.has_positions());
    }

    #[test]
    fn unsupported_features_are_named() {
        let base = |job: Value, veh: Value| serde_json::json!({"vehicles": [veh], "jobs": [job]});
        let veh = serde_json::json!({"id": 1, "start": [2.0, 48.0], "end": [2.0, 48.0]});
        let job = serde_json::json!({"id": 1, "location": [2.1, 48.1]});
        assert!(parse(base(job.clone(), veh.clone())).is_ok());
        let cases = [
            (
                serde_json::json!({"id": 1, "location": [2.1, 48.1], "time_windows": [[0, 9]]}),
                veh.clone(),
                "jobs[0].time_windows",
            ),
            (
                serde_json::json!({"id": 1, "location": [2.1, 48.1], "skills": [1]}),
                veh.clone(),
                "jobs[0].skills",
            ),
            (
                serde_json::json!({"id": 1, "location": [2.1, 48.1], "delivery": [1, 2]}),
                veh.clone(),
                "jobs[0].delivery",
            ),
            (
                serde_json::json!({"id": 1, "location": [2.1, 48.1], "pickup": [1]}),
                veh.clone(),
                "jobs[0].pickup",
            ),
            (
                job.clone(),
                serde_json::json!({"id": 1, "start": [2.0, 48.0]}),
                "vehicles[0].start",
            ),
            (
                job.clone(),
                serde_json::json!({"id": 1, "start": [2.0, 48.0], "end": [2.0, 48.0], "time_window": [0, 9]}),
                "vehicles[0].time_window",
            ),
            (
                serde_json::json!({"id": 1}),
                veh.clone(),
                "jobs[0].location",
            ),
        ];
        for (j, v, field) in cases {
            let e = parse(base(j, v)).err().unwrap();
            assert!(e.message.starts_with(field), "{field}: {}", e.message);
        }
    }
}
