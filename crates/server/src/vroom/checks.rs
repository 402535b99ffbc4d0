//! The checks of a VROOM problem's fields before conversion (see `input`): amounts, locations,
//! jobs, vehicles and matrices, each refusal naming its field; and the great-circle distance of
//! `[lon, lat]` locations.

use super::input::{Job, Vehicle};
use crate::error::ApiError;
use roboroute::model::Point;
use serde_json::Value;

pub(super) fn bad(field: String, what: &str) -> ApiError {
    ApiError::bad(format!("{field}: {what}"))
}

pub(super) fn absent_or_empty(v: &Option<Value>) -> bool {
    match v {
        None | Some(Value::Null) => true,
        Some(Value::Array(a)) => a.is_empty(),
        _ => false,
    }
}

/// A single amount (dimension 0 or 1) that must be finite and >= 0.
pub(super) fn amount(v: &Option<Vec<f64>>, field: String) -> Result<Option<f64>, ApiError> {
    match v.as_deref() {
        None | Some([]) => Ok(None),
        Some([a]) if a.is_finite() && *a >= 0.0 => Ok(Some(*a)),
        Some([_]) => Err(bad(field, "must be a finite amount >= 0")),
        Some(_) => Err(bad(
            field,
            "multi-dimensional amounts are not supported (one dimension: the task energy)",
        )),
    }
}

pub(super) fn location(p: [f64; 2], field: String) -> Result<Point, ApiError> {
    let [lon, lat] = p;
    if !(lon.is_finite() && lat.is_finite() && lon.abs() <= 180.0 && lat.abs() <= 90.0) {
        return Err(bad(field, "must be [lon, lat] in degrees"));
    }
    Ok(Point::new(lon, lat))
}

/// Great-circle distance in metres between two [lon, lat] points (haversine, mean Earth radius).
pub fn great_circle(a: Point, b: Point) -> f64 {
    const R: f64 = 6_371_008.8;
    let (la1, la2) = (a.y.to_radians(), b.y.to_radians());
    let (dla, dlo) = ((b.y - a.y).to_radians(), (b.x - a.x).to_radians());
    let h = (dla / 2.0).sin().powi(2) + la1.cos() * la2.cos() * (dlo / 2.0).sin().powi(2);
    2.0 * R * h.sqrt().min(1.0).asin()
}

pub(super) fn check_job(k: usize, j: &Job) -> Result<(), ApiError> {
    let f = |name: &str| format!("jobs[{k}].{name}");
    if j.skills.as_ref().is_some_and(|s| !s.is_empty()) {
        return Err(bad(f("skills"), "skills are not supported"));
    }
    if j.time_windows.is_some() {
        return Err(bad(f("time_windows"), "time windows are not supported"));
    }
    if j.service_per_type.is_some() || j.setup_per_type.is_some() {
        return Err(bad(
            f("service_per_type"),
            "per-type times are not supported",
        ));
    }
    if amount(&j.pickup, f("pickup"))?.is_some_and(|p| p > 0.0) {
        return Err(bad(
            f("pickup"),
            "pickups are not supported (deliveries only)",
        ));
    }
    for (name, v) in [
        ("service", j.service),
        ("setup", j.setup),
        ("priority", j.priority),
    ] {
        if !v.is_finite() || v < 0.0 {
            return Err(bad(f(name), "must be a finite number >= 0"));
        }
    }
    Ok(())
}

pub(super) fn check_vehicle(k: usize, v: &Vehicle) -> Result<(), ApiError> {
    let f = |name: &str| format!("vehicles[{k}].{name}");
    if v.skills.as_ref().is_some_and(|s| !s.is_empty()) {
        return Err(bad(f("skills"), "skills are not supported"));
    }
    let rejected = [
        (
            "time_window",
            &v.time_window,
            "time windows are not supported",
        ),
        (
            "max_travel_time",
            &v.max_travel_time,
            "travel-time limits are not supported",
        ),
        (
            "costs",
            &v.costs,
            "vehicle costs are not supported (the cost is the travel)",
        ),
        ("steps", &v.steps, "imposed steps are not supported"),
    ];
    for (name, val, why) in rejected {
        if val.as_ref().is_some_and(|x| !x.is_null()) {
            return Err(bad(f(name), why));
        }
    }
    if !absent_or_empty(&v.breaks) {
        return Err(bad(f("breaks"), "breaks are not supported"));
    }
    if v.speed_factor.is_some_and(|s| s != 1.0) {
        return Err(bad(f("speed_factor"), "only 1 is supported"));
    }
    if v.max_distance.is_some_and(|d| !d.is_finite() || d < 0.0) {
        return Err(bad(f("max_distance"), "must be a finite number >= 0"));
    }
    if (v.start.is_none() && v.start_index.is_none()) || (v.end.is_none() && v.end_index.is_none())
    {
        return Err(bad(
            f("start"),
            "every vehicle needs a start and an end (open routes are not supported)",
        ));
    }
    Ok(())
}

/// Reads a square matrix of finite values >= 0.
pub(super) fn square(m: &[Vec<f64>], field: &str) -> Result<(), ApiError> {
    for (i, row) in m.iter().enumerate() {
        if row.len() != m.len() {
            return Err(bad(
                format!("{field}[{i}]"),
                &format!("has {} values; the matrix has {} rows", row.len(), m.len()),
            ));
        }
        if let Some(j) = row.iter().position(|x| !x.is_finite() || *x < 0.0) {
            return Err(bad(
                format!("{field}[{i}][{j}]"),
                "must be a finite number >= 0",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn great_circle_of_a_degree_of_latitude() {
        let d = great_circle(Point::new(2.0, 48.0), Point::new(2.0, 49.0));
        assert!((d - 111_195.0).abs() < 5.0, "{d}");
    }
}
