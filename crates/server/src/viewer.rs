//! The viewer: one page (HTML, script and style embedded in the binary, no build step, nothing
//! fetched from elsewhere) that loads or pastes a mission, plans it through `POST /plan`, draws
//! the routes (network, depot, sites, one colour per robot), shows each robot's energy against
//! its capacity and the crossings, and offers the plan's JSON for download. The example missions
//! of `examples/` are embedded too and served at `GET /examples` and `GET /examples/NAME`.
//!
//! The page reads `?example=NAME&method=M&time_limit=T&plan=1` so that a test (or a link) can
//! open an example and plan it without clicking.

use crate::Service;
use axum::Router;
use axum::extract::Path;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use std::sync::Arc;

const INDEX: &str = include_str!("../assets/index.html");
const SCRIPT: &str = include_str!("../assets/viewer.js");
const STYLE: &str = include_str!("../assets/viewer.css");

/// The example missions embedded in the binary: file name and text.
pub const EXAMPLES: &[(&str, &str)] = &[
    (
        "inspection-plane.json",
        include_str!("../../../examples/inspection-plane.json"),
    ),
    (
        "network-aisles.json",
        include_str!("../../../examples/network-aisles.json"),
    ),
];

/// The viewer's routes.
pub fn routes() -> Router<Arc<Service>> {
    Router::new()
        .route(
            "/",
            get(|| async { page(INDEX, "text/html; charset=utf-8") }),
        )
        .route(
            "/viewer.js",
            get(|| async { page(SCRIPT, "text/javascript; charset=utf-8") }),
        )
        .route(
            "/viewer.css",
            get(|| async { page(STYLE, "text/css; charset=utf-8") }),
        )
        .route("/examples", get(list))
        .route("/examples/{name}", get(example))
}

fn page(body: &'static str, kind: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, kind),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        body,
    )
        .into_response()
}

async fn list() -> Response {
    let names: Vec<&str> = EXAMPLES.iter().map(|(n, _)| *n).collect();
    crate::routes::json_response(serde_json::json!(names).to_string())
}

async fn example(Path(name): Path<String>) -> Response {
    match EXAMPLES.iter().find(|(n, _)| *n == name) {
        Some((_, text)) => crate::routes::json_response(text.to_string()),
        None => crate::ApiError {
            status: StatusCode::NOT_FOUND,
            message: format!("examples: no example `{name}`; GET /examples lists them"),
        }
        .into_response(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_example_file_is_embedded() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
        let mut files: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.ends_with(".json"))
            .collect();
        files.sort();
        let mut embedded: Vec<&str> = EXAMPLES.iter().map(|(n, _)| *n).collect();
        embedded.sort();
        assert_eq!(
            files, embedded,
            "add new examples/*.json to viewer::EXAMPLES"
        );
    }

    #[test]
    fn the_page_loads_only_its_own_assets() {
        assert!(INDEX.contains("<html"));
        for text in [INDEX, SCRIPT, STYLE] {
            let text = text.replace("http://www.w3.org/2000/svg", "");
            assert!(!text.contains("http://") && !text.contains("https://"));
        }
    }
}
