//! `POST /vroom`: VROOM's HTTP convention (the body of `vroom-express`'s `POST /`), so that a
//! VROOM user can switch by changing the URL. The problem is read by [`input`] (its fields checked by `checks`), planned by the
//! service's solver (method `best` unless the query asks for another, e.g. `/vroom?method=savings`)
//! and answered by [`output`] in VROOM's solution shape. Errors are VROOM's
//! `{"code": 2, "error": message}` (input) or `{"code": 1, ...}` (busy, internal), with the same
//! HTTP statuses as the other endpoints. What is and is not supported: `docs/service.md`.

mod checks;
pub mod input;
pub mod output;

use crate::Service;
use crate::error::ApiError;
use crate::options::{MethodName, PlanOptions};
use crate::request::{body_text, json};
use axum::body::Body;
use axum::http::header;
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use std::time::Instant;

/// Plans a VROOM problem.
pub async fn handle(
    s: Arc<Service>,
    query: Option<String>,
    body: Body,
) -> Result<Response, ApiError> {
    let started = Instant::now();
    let text = body_text(body, &s.limits).await?;
    let options = PlanOptions::from_query(query.as_deref())?;
    let value = json(&text)?;
    if !value.is_object() {
        return Err(ApiError::bad("body: expected a VROOM problem object"));
    }
    if value
        .get("jobs")
        .and_then(|j| j.as_array())
        .map_or(0, Vec::len)
        > s.limits.max_sites
    {
        let n = value["jobs"].as_array().map_or(0, Vec::len);
        return Err(crate::request::too_many("jobs", n, s.limits.max_sites));
    }
    let problem: input::Problem = crate::options::from_value(value, "problem")
        .map_err(|e| ApiError::bad(e.message.trim_start_matches("problem.").to_string()))?;
    let mut opts = options.resolve(MethodName::Best, &s.limits)?;
    let service = s.clone();
    let out = s
        .gate
        .run_on(opts.threads, move |stop| {
            let c = input::convert(problem, service.limits.max_sites)?;
            let loaded = started.elapsed().as_millis() as u64;
            opts.stop = Some(stop);
            let t = Instant::now();
            let plan =
                (service.solver)(&c.inst, &opts, &mut |_| {}).map_err(ApiError::from_library)?;
            let solving = t.elapsed().as_millis() as u64;
            Ok::<_, ApiError>(output::write(&c, &plan, (loaded, solving)).to_string())
        })
        .await??;
    Ok(crate::routes::json_response(out))
}

/// An error in VROOM's shape: code 2 for the client's errors, 1 for the service's.
pub fn error_response(e: ApiError) -> Response {
    let code = if e.status.is_client_error() { 2 } else { 1 };
    let body = serde_json::json!({"code": code, "error": e.message}).to_string();
    let mut r = (e.status, [(header::CONTENT_TYPE, "application/json")], body).into_response();
    if e.status == axum::http::StatusCode::SERVICE_UNAVAILABLE {
        r.headers_mut()
            .insert(header::RETRY_AFTER, header::HeaderValue::from_static("1"));
    }
    r
}
