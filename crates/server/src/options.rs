//! Planning options of a request: `method`, `time_limit` (seconds), `crossings`, `objective`,
//! `seed`, `iterations`, `threads` (searches at once, each taking one of the service's solver
//! slots), given as query parameters (`/plan?method=sweep&seed=3`) or as the
//! `options` object of a wrapped request (`{"mission": ..., "options": {...}}`); query parameters
//! win over the object. Unknown options and wrong types are errors that name the option.

use crate::Limits;
use crate::error::ApiError;
use roboroute::solve::{Crossings, Method, Objective, Options};
use serde::Deserialize;
use std::time::Duration;

/// The planning method, as requests spell it.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum MethodName {
    Paper,
    Sweep,
    Savings,
    Nested,
    Best,
    Exact,
}

impl MethodName {
    /// The name written in the plan.
    pub fn name(self) -> &'static str {
        self.method().name()
    }

    fn method(self) -> Method {
        match self {
            MethodName::Paper => Method::Paper,
            MethodName::Sweep => Method::Sweep,
            MethodName::Savings => Method::Savings,
            MethodName::Nested => Method::Nested,
            MethodName::Best => Method::Best,
            MethodName::Exact => Method::Exact,
        }
    }
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum CrossingsName {
    Avoid,
    Allow,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum ObjectiveName {
    Energy,
    Makespan,
}

/// The options as a request gives them (every one optional).
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlanOptions {
    method: Option<MethodName>,
    time_limit: Option<f64>,
    crossings: Option<CrossingsName>,
    objective: Option<ObjectiveName>,
    seed: Option<u64>,
    iterations: Option<u64>,
    threads: Option<usize>,
}

/// Deserializes `T` from `value`; errors name the field's path after `prefix`.
pub fn from_value<T: serde::de::DeserializeOwned>(
    value: serde_json::Value,
    prefix: &str,
) -> Result<T, ApiError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let at = if path == "." {
            prefix.to_string()
        } else {
            format!("{prefix}.{path}")
        };
        ApiError::bad(format!("{at}: {}", e.into_inner()))
    })
}

impl PlanOptions {
    /// Options from a query string; numbers are read as numbers, anything else as a string.
    pub fn from_query(query: Option<&str>) -> Result<PlanOptions, ApiError> {
        let Some(q) = query.filter(|q| !q.is_empty()) else {
            return Ok(PlanOptions::default());
        };
        let pairs: Vec<(String, String)> = serde_urlencoded::from_str(q)
            .map_err(|e| ApiError::bad(format!("query string: {e}")))?;
        let mut map = serde_json::Map::new();
        for (k, v) in pairs {
            let value = match v.parse::<serde_json::Number>() {
                Ok(n) => serde_json::Value::Number(n),
                Err(_) => serde_json::Value::String(v),
            };
            if map.insert(k.clone(), value).is_some() {
                return Err(ApiError::bad(format!("query parameter `{k}`: given twice")));
            }
        }
        from_value(serde_json::Value::Object(map), "query")
    }

    /// `self` completed by `other` where `self` gives nothing.
    pub fn or(self, other: PlanOptions) -> PlanOptions {
        PlanOptions {
            method: self.method.or(other.method),
            time_limit: self.time_limit.or(other.time_limit),
            crossings: self.crossings.or(other.crossings),
            objective: self.objective.or(other.objective),
            seed: self.seed.or(other.seed),
            iterations: self.iterations.or(other.iterations),
            threads: self.threads.or(other.threads),
        }
    }

    /// The method asked for, or `default`.
    pub fn method_or(&self, default: MethodName) -> MethodName {
        self.method.unwrap_or(default)
    }

    /// The solver's options within `limits`: the time limit defaults to `limits.default_time`
    /// and is capped at `limits.max_time`, so that every solve stops.
    pub fn resolve(&self, default: MethodName, limits: &Limits) -> Result<Options, ApiError> {
        let mut o = Options::method(self.method_or(default).method());
        if let Some(s) = self.seed {
            o.seed = s;
        }
        o.iterations = self.iterations;
        o.threads = match self.threads {
            None => 1,
            Some(n) if (1..=limits.max_solves).contains(&n) => n,
            Some(n) => {
                return Err(ApiError::bad(format!(
                    "threads: from 1 to {} (the service's solves at once), not {n}",
                    limits.max_solves
                )));
            }
        };
        let t = match self.time_limit {
            Some(t) if !t.is_finite() || t < 0.0 => {
                return Err(ApiError::bad(format!(
                    "time_limit: must be a number of seconds >= 0, not {t}"
                )));
            }
            Some(t) => Duration::from_secs_f64(t.min(limits.max_time.as_secs_f64())),
            None => limits.default_time.min(limits.max_time),
        };
        o.time_limit = Some(t);
        if let Some(c) = self.crossings {
            o.crossings = match c {
                CrossingsName::Avoid => Crossings::Avoid,
                CrossingsName::Allow => Crossings::Allow,
            };
        }
        if let Some(ob) = self.objective {
            o.objective = match ob {
                ObjectiveName::Energy => Objective::Energy,
                ObjectiveName::Makespan => Objective::Makespan,
            };
        }
        Ok(o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn query_numbers_and_names() {
        let o = PlanOptions::from_query(Some("method=sweep&seed=7&time_limit=0.5")).unwrap();
        assert_eq!(o.method, Some(MethodName::Sweep));
        assert_eq!(o.seed, Some(7));
        assert_eq!(o.time_limit, Some(0.5));
        let r = o.resolve(MethodName::Best, &Limits::default()).unwrap();
        assert_eq!(r.method, Method::Sweep);
        assert_eq!(r.time_limit, Some(Duration::from_millis(500)));
    }

    #[test]
    fn errors_name_the_option() {
        let e = PlanOptions::from_query(Some("methd=sweep")).unwrap_err();
        assert!(e.message.contains("methd"), "{}", e.message);
        let e = PlanOptions::from_query(Some("seed=abc")).unwrap_err();
        assert!(e.message.starts_with("query.seed:"), "{}", e.message);
        let e = PlanOptions::from_query(Some("method=fast")).unwrap_err();
        assert!(e.message.contains("method"), "{}", e.message);
        let e = PlanOptions::from_query(Some("seed=1&seed=2")).unwrap_err();
        assert!(e.message.contains("twice"), "{}", e.message);
        let o = PlanOptions::from_query(Some("time_limit=-1")).unwrap();
        let e = o.resolve(MethodName::Best, &Limits::default()).unwrap_err();
        assert!(e.message.starts_with("time_limit"), "{}", e.message);
    }

    #[test]
    fn time_limit_is_capped_and_defaulted() {
        let limits = Limits {
            max_time: Duration::from_secs(2),
            default_time: Duration::from_secs(1),
            ..Limits::default()
        };
        let o = PlanOptions::from_query(Some("time_limit=1000")).unwrap();
        let r = o.resolve(MethodName::Best, &limits).unwrap();
        assert_eq!(r.time_limit, Some(Duration::from_secs(2)));
        let r = PlanOptions::default()
            .resolve(MethodName::Best, &limits)
            .unwrap();
        assert_eq!(r.time_limit, Some(Duration::from_secs(1)));
    }

    #[test]
    fn threads_default_to_one_and_stay_within_the_solves() {
        let limits = Limits {
            max_solves: 3,
            ..Limits::default()
        };
        let r = PlanOptions::default().resolve(MethodName::Best, &limits);
        assert_eq!(r.unwrap().threads, 1);
        let o = PlanOptions::from_query(Some("threads=3")).unwrap();
        assert_eq!(o.resolve(MethodName::Best, &limits).unwrap().threads, 3);
        for bad in ["threads=0", "threads=4"] {
            let o = PlanOptions::from_query(Some(bad)).unwrap();
            let e = o.resolve(MethodName::Best, &limits).unwrap_err();
            assert!(
                e.message.starts_with("threads: from 1 to 3"),
                "{}",
                e.message
            );
        }
    }

    #[test]
    fn query_wins_over_the_object() {
        let q = PlanOptions::from_query(Some("seed=5")).unwrap();
        let obj: PlanOptions =
            from_value(serde_json::json!({"seed": 9, "method": "paper"}), "options").unwrap();
        let m = q.or(obj);
        assert_eq!((m.seed, m.method), (Some(5), Some(MethodName::Paper)));
    }
}
