//! Reading request bodies: within the read timeout, size and UTF-8 checks, and the two shapes
//! of a planning request (a bare mission, or `{"mission": ..., "options": ...}`), keeping the
//! mission's own text so that the library's messages give the right line of the body.

use crate::Limits;
use crate::error::ApiError;
use crate::options::{PlanOptions, from_value};
use axum::body::Body;
use serde::Deserialize;
use serde_json::Value;
use serde_json::value::RawValue;

/// The body as text, read within `Limits::read_timeout` (408 after) and up to `max_body` bytes
/// (413 beyond), so that no handler waits on a client that trickles its body or never sends
/// it; 400 for a body that is not UTF-8 or fails to arrive.
pub async fn body_text(body: Body, limits: &Limits) -> Result<String, ApiError> {
    use http_body_util::{BodyExt, LengthLimitError, Limited};
    let (wait, limit) = (limits.read_timeout, limits.max_body);
    let bytes = match tokio::time::timeout(wait, Limited::new(body, limit).collect()).await {
        Err(_) => return Err(ApiError::timeout(wait)),
        Ok(Err(e)) if e.downcast_ref::<LengthLimitError>().is_some() => {
            return Err(ApiError::too_large(limit));
        }
        Ok(Err(e)) => return Err(ApiError::bad(format!("body: {e}"))),
        Ok(Ok(c)) => c.to_bytes(),
    };
    String::from_utf8(bytes.to_vec()).map_err(|e| {
        ApiError::bad(format!(
            "body: not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Parses `text` as JSON; the message gives line and column.
pub fn json(text: &str) -> Result<Value, ApiError> {
    serde_json::from_str(text).map_err(|e| ApiError::bad(format!("body: invalid JSON: {e}")))
}

/// An instance's text (JSON mission or `.vrp`), padded with newlines so that line numbers in
/// the library's messages are those of the request body.
#[derive(Clone, Debug, PartialEq)]
pub struct MissionText(pub String);

impl MissionText {
    /// The text of a raw JSON value inside `body`: an object is the mission itself, a string
    /// holds the mission's (or a `.vrp` file's) text.
    pub fn from_raw(raw: &RawValue, body: &str, field: &str) -> Result<MissionText, ApiError> {
        let s = raw.get();
        if s.starts_with('{') {
            let offset = (s.as_ptr() as usize).saturating_sub(body.as_ptr() as usize);
            let lines = body.get(..offset).map_or(0, |b| b.matches('\n').count());
            return Ok(MissionText(format!("{}{s}", "\n".repeat(lines))));
        }
        match serde_json::from_str::<String>(s) {
            Ok(text) => Ok(MissionText(text)),
            Err(_) => Err(ApiError::bad(format!(
                "{field}: expected a mission object or the text of an instance file"
            ))),
        }
    }

    /// Checks the counts a JSON mission states against the limits, before any work is done.
    pub fn check_counts(value: Option<&Value>, limits: &Limits) -> Result<(), ApiError> {
        let count = |v: Option<&Value>| v.and_then(Value::as_array).map_or(0, Vec::len);
        let Some(v) = value else { return Ok(()) };
        let sites = count(v.get("sites"));
        if sites > limits.max_sites {
            return Err(too_many("sites", sites, limits.max_sites));
        }
        let nodes = count(v.get("network").and_then(|n| n.get("nodes")));
        if nodes > limits.max_network_nodes {
            return Err(too_many("network.nodes", nodes, limits.max_network_nodes));
        }
        Ok(())
    }
}

/// 422 for a mission over a count limit.
pub fn too_many(field: &str, n: usize, limit: usize) -> ApiError {
    ApiError::unprocessable(format!(
        "{field}: {n} is more than this service's limit of {limit}"
    ))
}

/// A planning request: the mission and the options the body gives.
#[derive(Debug)]
pub struct PlanRequest {
    pub mission: MissionText,
    pub options: PlanOptions,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Wrapped<'a> {
    #[serde(borrow)]
    mission: &'a RawValue,
    #[serde(default)]
    options: Option<Value>,
}

/// Deserializes `T` from `text`; errors name the field's path.
fn from_text<'a, T: Deserialize<'a>>(text: &'a str, what: &str) -> Result<T, ApiError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let at = if path == "." { what.to_string() } else { path };
        ApiError::bad(format!("{at}: {}", e.into_inner()))
    })
}

impl PlanRequest {
    /// Reads a `/plan` body: a `.vrp` text, a bare JSON mission, or a wrapped one.
    pub fn parse(text: &str, limits: &Limits) -> Result<PlanRequest, ApiError> {
        if !text.trim_start().starts_with('{') {
            if text.trim().is_empty() {
                return Err(ApiError::bad("body: empty; send a JSON mission"));
            }
            return Ok(PlanRequest {
                mission: MissionText(text.to_string()),
                options: PlanOptions::default(),
            });
        }
        let v = json(text)?;
        if v.get("mission").is_none() {
            MissionText::check_counts(Some(&v), limits)?;
            return Ok(PlanRequest {
                mission: MissionText(text.to_string()),
                options: PlanOptions::default(),
            });
        }
        MissionText::check_counts(v.get("mission"), limits)?;
        let w: Wrapped = from_text(text, "body")?;
        let options = match w.options {
            Some(o) => from_value(o, "options")?,
            None => PlanOptions::default(),
        };
        Ok(PlanRequest {
            mission: MissionText::from_raw(w.mission, text, "mission")?,
            options,
        })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckBody<'a> {
    #[serde(borrow)]
    mission: &'a RawValue,
    #[serde(borrow)]
    plan: &'a RawValue,
}

/// A `/check` request: the mission and the plan's text (a JSON plan or a `.sol`).
#[derive(Debug)]
pub struct CheckRequest {
    pub mission: MissionText,
    pub plan: String,
}

impl CheckRequest {
    /// Reads `{"mission": ..., "plan": ...}`; the plan is a JSON plan object or a `.sol` text.
    pub fn parse(text: &str, limits: &Limits) -> Result<CheckRequest, ApiError> {
        let v = json(text)?;
        if !v.is_object() {
            return Err(ApiError::bad(
                "body: expected an object {\"mission\": ..., \"plan\": ...}",
            ));
        }
        MissionText::check_counts(v.get("mission"), limits)?;
        let b: CheckBody = from_text(text, "body")?;
        let plan = MissionText::from_raw(b.plan, text, "plan")?.0;
        Ok(CheckRequest {
            mission: MissionText::from_raw(b.mission, text, "mission")?,
            plan,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapped_mission_keeps_body_lines() {
        let body = "{\"options\": {\"seed\": 2},\n \"mission\":\n {\"sites\": 3}}";
        let r = PlanRequest::parse(body, &Limits::default()).unwrap();
        assert_eq!(r.mission.0, "\n\n{\"sites\": 3}");
        let e = roboroute::formats::load_text(&r.mission.0, "mission", None, &Default::default())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("mission:3:"), "{e}");
    }

    #[test]
    fn bare_mission_and_vrp_text_and_string_mission() {
        let r = PlanRequest::parse("{\"depot\": 1}", &Limits::default()).unwrap();
        assert_eq!(r.mission.0, "{\"depot\": 1}");
        let r = PlanRequest::parse("NAME: x\n", &Limits::default()).unwrap();
        assert_eq!(r.mission.0, "NAME: x\n");
        let r = PlanRequest::parse("{\"mission\": \"NAME: y\\n\"}", &Limits::default()).unwrap();
        assert_eq!(r.mission.0, "NAME: y\n");
    }

    #[test]
    fn errors_name_the_field() {
        let l = Limits::default();
        let e = PlanRequest::parse("{\"mission\": {}, \"optons\": {}}", &l).unwrap_err();
        assert!(e.message.contains("optons"), "{}", e.message);
        let e = PlanRequest::parse("{\"mission\": 3}", &l).unwrap_err();
        assert!(e.message.starts_with("mission:"), "{}", e.message);
        let e =
            PlanRequest::parse("{\"mission\": {}, \"options\": {\"seed\": -1}}", &l).unwrap_err();
        assert!(e.message.starts_with("options.seed:"), "{}", e.message);
        let e = PlanRequest::parse("{\"sites\": 3", &l).unwrap_err();
        assert_eq!(e.status, 400);
        let e = CheckRequest::parse("{\"mission\": {}}", &l).unwrap_err();
        assert!(e.message.contains("plan"), "{}", e.message);
    }

    #[test]
    fn too_many_sites_is_422() {
        let l = Limits {
            max_sites: 1,
            ..Limits::default()
        };
        let e = PlanRequest::parse("{\"sites\": [{}, {}]}", &l).unwrap_err();
        assert_eq!(
            (e.status.as_u16(), e.message.starts_with("sites:")),
            (422, true)
        );
    }
}
