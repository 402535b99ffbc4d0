//! A plan written in VROOM's solution shape: `code`, `summary`, `unassigned`, `routes` with
//! `start`, `job` and `end` steps carrying cumulative `load`, `arrival`, `duration` and
//! `distance`. Travel figures are rounded to integers as VROOM's are; there are no waiting times
//! (no time windows), so a step's arrival is the travel time so far plus the setup and service
//! times of the jobs before it.

use super::input::Converted;
use roboroute::plan::Plan;
use serde_json::{Map, Value, json};

/// A number as JSON: an integer when it is one.
fn num(x: f64) -> Value {
    if x.fract() == 0.0 && x.abs() < 9.0e15 {
        Value::from(x as i64)
    } else {
        Value::from(x)
    }
}

/// `[x]` with one amount dimension, `[]` with none.
fn amounts(dims: usize, x: f64) -> Value {
    if dims == 0 {
        json!([])
    } else {
        json!([num(x)])
    }
}

/// Running figures along a route.
#[derive(Default, Clone, Copy)]
struct Totals {
    cost: f64,
    duration: f64,
    distance: f64,
    service: f64,
    setup: f64,
    delivery: f64,
    priority: f64,
}

/// The solution for `plan` on `c`; `times` are the loading and solving times in milliseconds.
pub fn write(c: &Converted, plan: &Plan, times: (u64, u64)) -> Value {
    let inst = &c.inst;
    let leg = |m: &Option<Vec<Vec<f64>>>, a: usize, b: usize| -> Option<f64> {
        let (m, idx) = (m.as_ref()?, c.index.as_ref()?);
        Some(m[idx[a]][idx[b]])
    };
    let loc = |i: usize, step: &mut Map<String, Value>| {
        if i == 0 {
            let v = &c.problem.vehicles[0];
            if let Some(p) = v.start {
                step.insert("location".into(), json!(p));
            }
            if let Some(k) = v.start_index {
                step.insert("location_index".into(), json!(k));
            }
        } else {
            let j = &c.problem.jobs[i - 1];
            if let Some(p) = j.location {
                step.insert("location".into(), json!(p));
            }
            if let Some(k) = j.location_index {
                step.insert("location_index".into(), json!(k));
            }
        }
    };
    let has_distance = c.distances.is_some() || c.index.is_none();
    let mut sum = Totals::default();
    let mut routes = Vec::new();
    for r in plan.routes.iter().filter(|r| !r.sites.is_empty()) {
        let vehicle = &c.problem.vehicles[r.robot];
        let load0: f64 = r.sites.iter().map(|&s| inst.task(s)).sum();
        let mut t = Totals::default();
        let mut steps = Vec::new();
        let stops: Vec<usize> = std::iter::once(0)
            .chain(r.sites.iter().copied())
            .chain([0])
            .collect();
        let mut load = load0;
        for (k, &i) in stops.iter().enumerate() {
            if k > 0 {
                let a = stops[k - 1];
                let d = inst.d(a, i);
                t.cost += d;
                t.duration += leg(&c.durations, a, i).unwrap_or(0.0);
                t.distance +=
                    leg(&c.distances, a, i).unwrap_or(if c.index.is_none() { d } else { 0.0 });
            }
            let kind = if k == 0 {
                "start"
            } else if k + 1 == stops.len() {
                "end"
            } else {
                "job"
            };
            let mut step = Map::new();
            step.insert("type".into(), json!(kind));
            loc(i, &mut step);
            let arrival = t.duration + t.setup + t.service;
            let (mut setup, mut service) = (0.0, 0.0);
            if kind == "job" {
                let j = &c.problem.jobs[i - 1];
                step.insert("id".into(), json!(j.id));
                step.insert("job".into(), json!(j.id));
                if let Some(d) = &j.description {
                    step.insert("description".into(), json!(d));
                }
                (setup, service) = (j.setup, j.service);
                load -= inst.task(i);
                t.delivery += inst.task(i);
                t.priority += j.priority;
            }
            step.insert("setup".into(), num(setup));
            step.insert("service".into(), num(service));
            step.insert("waiting_time".into(), json!(0));
            step.insert("load".into(), amounts(c.dims, load.max(0.0)));
            step.insert("arrival".into(), json!(arrival.round() as i64));
            step.insert("duration".into(), json!(t.duration.round() as i64));
            if has_distance {
                step.insert("distance".into(), json!(t.distance.round() as i64));
            }
            step.insert("violations".into(), json!([]));
            steps.push(Value::Object(step));
            t.setup += setup;
            t.service += service;
        }
        let mut route = Map::new();
        route.insert("vehicle".into(), json!(vehicle.id));
        if let Some(d) = &vehicle.description {
            route.insert("description".into(), json!(d));
        }
        route.insert("cost".into(), json!(t.cost.round() as i64));
        figures(&mut route, &t, c.dims, has_distance);
        route.insert("steps".into(), Value::Array(steps));
        routes.push(Value::Object(route));
        sum.cost += t.cost.round();
        sum.duration += t.duration.round();
        sum.distance += t.distance.round();
        sum.service += t.service;
        sum.setup += t.setup;
        sum.delivery += t.delivery;
        sum.priority += t.priority;
    }
    let unassigned: Vec<Value> = plan
        .unassigned
        .iter()
        .map(|(i, _)| {
            let j = &c.problem.jobs[i - 1];
            let mut u = Map::new();
            u.insert("id".into(), json!(j.id));
            u.insert("type".into(), json!("job"));
            loc(*i, &mut u);
            if let Some(d) = &j.description {
                u.insert("description".into(), json!(d));
            }
            Value::Object(u)
        })
        .collect();
    let mut summary = Map::new();
    summary.insert("cost".into(), num(sum.cost));
    summary.insert("routes".into(), json!(routes.len()));
    summary.insert("unassigned".into(), json!(unassigned.len()));
    figures(&mut summary, &sum, c.dims, has_distance);
    summary.insert(
        "computing_times".into(),
        json!({"loading": times.0, "solving": times.1, "routing": 0}),
    );
    json!({"code": 0, "summary": summary, "unassigned": unassigned, "routes": routes})
}

/// The figures a route and the summary share.
fn figures(m: &mut Map<String, Value>, t: &Totals, dims: usize, has_distance: bool) {
    m.insert("delivery".into(), amounts(dims, t.delivery));
    m.insert("amount".into(), amounts(dims, t.delivery));
    m.insert("pickup".into(), amounts(dims, 0.0));
    m.insert("setup".into(), num(t.setup));
    m.insert("service".into(), num(t.service));
    m.insert("duration".into(), json!(t.duration.round() as i64));
    m.insert("waiting_time".into(), json!(0));
    m.insert("priority".into(), num(t.priority));
    if has_distance {
        m.insert("distance".into(), json!(t.distance.round() as i64));
    }
    m.insert("violations".into(), json!([]));
}
