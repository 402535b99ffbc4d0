//! The routes and the handlers of the planning endpoints: read and bound the request on the
//! executor, then load, solve and write the answer on a solver thread behind the gate.

use crate::Service;
use crate::error::ApiError;
use crate::options::{MethodName, PlanOptions};
use crate::request::{PlanRequest, body_text, too_many};
use crate::{viewer, vroom};
use axum::Router;
use axum::body::Body;
use axum::extract::{DefaultBodyLimit, RawQuery, State};
use axum::http::{Method, Uri, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use roboroute::formats::{self, Overrides, plan_json};
use roboroute::model::Instance;
use roboroute::plan::Report;
use std::sync::Arc;

type Shared = State<Arc<Service>>;

/// All routes of `service`.
pub fn router(service: Arc<Service>) -> Router {
    Router::new()
        .route("/health", get(health))
        .route("/plan", post(plan))
        .route("/check", post(crate::routes::check))
        .route("/vroom", post(vroom_plan))
        .merge(viewer::routes())
        .fallback(not_found)
        // Bodies are read, and bounded, by `request::body_text`.
        .layer(DefaultBodyLimit::disable())
        .with_state(service)
}

/// A JSON answer with status 200.
pub fn json_response(body: String) -> Response {
    ([(header::CONTENT_TYPE, "application/json")], body).into_response()
}

async fn not_found(method: Method, uri: Uri) -> ApiError {
    ApiError {
        status: axum::http::StatusCode::NOT_FOUND,
        message: format!(
            "no endpoint {method} {}; see GET / and docs/service.md",
            uri.path()
        ),
    }
}

async fn health(State(s): Shared) -> Response {
    let body = serde_json::json!({
        "status": "ok",
        "version": env!("CARGO_PKG_VERSION"),
        "solvers": s.gate.stats(),
        "limits": {
            "max_body": s.limits.max_body,
            "max_sites": s.limits.max_sites,
            "max_network_nodes": s.limits.max_network_nodes,
            "default_time_limit": s.limits.default_time.as_secs_f64(),
            "max_time_limit": s.limits.max_time.as_secs_f64(),
            "max_solves": s.limits.max_solves,
            "max_waiting": s.limits.max_waiting,
            "queue_wait": s.limits.queue_wait.as_secs_f64(),
            "read_timeout": s.limits.read_timeout.as_secs_f64(),
            "maps": s.limits.map_dir.is_some(),
        },
    });
    json_response(body.to_string())
}

/// The file of the service's map called `base` (a plain file name in the map folder); `None`
/// for any other name, so that no request can name a file elsewhere.
pub(crate) fn map_file(base: &str, s: &Service) -> Option<std::path::PathBuf> {
    let plain = !base.is_empty()
        && !base.starts_with('.')
        && base
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_'));
    let path = s.limits.map_dir.as_ref()?.join(base);
    (plain && path.is_file()).then_some(path)
}

/// The mission's text with `map.file` resolved by its file name in the service's map folder
/// (`../maps/NAME.map` names `NAME.map`), so that a request can never make the service read any
/// other file; other missions unchanged.
fn resolve_map<'t>(text: &'t str, s: &Service) -> Result<std::borrow::Cow<'t, str>, ApiError> {
    use std::borrow::Cow;
    if !text.trim_start().starts_with('{') {
        return Ok(Cow::Borrowed(text));
    }
    let Ok(v) = serde_json::from_str::<serde_json::Value>(text) else {
        return Ok(Cow::Borrowed(text)); // the library names the syntax error
    };
    let Some(file) = v.get("map").and_then(|m| m.get("file")) else {
        return Ok(Cow::Borrowed(text));
    };
    let name = file.as_str().unwrap_or("");
    let base = std::path::Path::new(name)
        .file_name()
        .and_then(|b| b.to_str())
        .unwrap_or("");
    if map_file(base, s).is_none() {
        return Err(ApiError::bad(format!(
            "map.file: `{name}` is not one of this service's maps"
        )));
    }
    if base == name {
        return Ok(Cow::Borrowed(text));
    }
    // Rewrite the string in place (same line) after the `map` key.
    let (from, to) = (
        serde_json::to_string(name).unwrap_or_default(),
        serde_json::to_string(base).unwrap_or_default(),
    );
    let start = text.find("\"map\"").unwrap_or(0);
    match text[start..].find(&from) {
        Some(k) => {
            let at = start + k;
            Ok(Cow::Owned(format!(
                "{}{to}{}",
                &text[..at],
                &text[at + from.len()..]
            )))
        }
        None => Err(ApiError::bad(format!(
            "map.file: `{name}`: write it without escapes"
        ))),
    }
}

/// Loads a mission's text and holds it to the site and node limits.
pub fn load(text: &str, s: &Service) -> Result<Instance, ApiError> {
    let text = resolve_map(text, s)?;
    let dir = s.limits.map_dir.as_deref();
    let inst = formats::load_text(&text, "mission", dir, &Overrides::default())
        .map_err(ApiError::from_library)?;
    let sites = inst.n_sites() + inst.excluded.len();
    if sites > s.limits.max_sites {
        return Err(too_many("sites", sites, s.limits.max_sites));
    }
    Ok(inst)
}

async fn plan(State(s): Shared, RawQuery(q): RawQuery, body: Body) -> Result<Response, ApiError> {
    let text = body_text(body, &s.limits).await?;
    let query = PlanOptions::from_query(q.as_deref())?;
    let req = PlanRequest::parse(&text, &s.limits)?;
    let options = query.or(req.options);
    let method = options.method_or(MethodName::Best);
    let mut opts = options.resolve(MethodName::Best, &s.limits)?;
    let service = s.clone();
    let out = s
        .gate
        .run_on(opts.threads, move |stop| {
            let inst = load(&req.mission.0, &service)?;
            opts.stop = Some(stop);
            let mut known = plan_json::Known::default();
            let plan = (service.solver)(&inst, &opts, &mut |st| {
                known.proof = known.proof.or(st.proof);
                known.with_crossings = st.with_crossings;
            })
            .map_err(ApiError::from_library)?;
            let report = Report::new(&inst, &plan);
            Ok::<_, ApiError>(plan_json::write_known(
                &inst,
                &report,
                method.name(),
                &known,
            ))
        })
        .await??;
    Ok(json_response(out))
}

async fn check(State(s): Shared, body: Body) -> Result<Response, ApiError> {
    let text = body_text(body, &s.limits).await?;
    let req = crate::request::CheckRequest::parse(&text, &s.limits)?;
    let service = s.clone();
    let out = s
        .gate
        .run(move |_stop| {
            let inst = load(&req.mission.0, &service)?;
            crate::verdict::check(&inst, &req.plan)
        })
        .await??;
    Ok(json_response(out))
}

async fn vroom_plan(State(s): Shared, RawQuery(q): RawQuery, body: Body) -> Response {
    match vroom::handle(s, q, body).await {
        Ok(r) => r,
        Err(e) => vroom::error_response(e),
    }
}
