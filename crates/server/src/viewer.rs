//! The viewer: one page (HTML, script and style embedded in the binary, no build step, nothing
//! fetched from elsewhere) that loads or pastes a mission, plans it through `POST /plan`, draws
//! the routes (network, depot, sites, one colour per robot), shows each robot's energy against
//! its capacity and the crossings, and offers the plan's JSON for download. The example missions
//! of `examples/` are embedded too and served at `GET /examples` and `GET /examples/NAME`.
//!
//! On a grid map the page draws the map's obstacles, from `GET /maps/NAME` (the service's map
//! of that file name: its size and its obstacle cells as runs `[x, y, length]`, row by row from
//! the top).
//!
//! The page reads `?example=NAME&method=M&time_limit=T&plan=1` (and `&check=1`, `&pair=N`) so
//! that a test (or a link) can open an example, plan it, check it and bring out a pair of routes
//! that cross without clicking.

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
    (
        "warehouse-1-50.json",
        include_str!("../../../examples/warehouse-1-50.json"),
    ),
    (
        "warehouse-1-200.json",
        include_str!("../../../examples/warehouse-1-200.json"),
    ),
    (
        "warehouse-2-50.json",
        include_str!("../../../examples/warehouse-2-50.json"),
    ),
    (
        "warehouse-2-200.json",
        include_str!("../../../examples/warehouse-2-200.json"),
    ),
    (
        "warehouse-2-1000.json",
        include_str!("../../../examples/warehouse-2-1000.json"),
    ),
];

/// The MovingAI maps of `maps/`, embedded so that the example missions on maps plan anywhere.
pub const MAPS: &[(&str, &str)] = &[
    (
        "warehouse-20-40-10-2-1.map",
        include_str!("../../../maps/warehouse-20-40-10-2-1.map"),
    ),
    (
        "warehouse-20-40-10-2-2.map",
        include_str!("../../../maps/warehouse-20-40-10-2-2.map"),
    ),
];

/// A folder holding the embedded maps, written once per process into the temporary folder
/// (the library reads maps from files); `None` when it cannot be written.
pub fn embedded_map_dir() -> Option<std::path::PathBuf> {
    static DIR: std::sync::OnceLock<Option<std::path::PathBuf>> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("roboroute-serve-maps-{}", std::process::id()));
        std::fs::create_dir_all(&dir).ok()?;
        for (name, text) in MAPS {
            std::fs::write(dir.join(name), text).ok()?;
        }
        Some(dir)
    })
    .clone()
}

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
        .route("/maps/{name}", get(map))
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

/// The service's map `name`: `{"name", "width", "height", "obstacles": [[x, y, length], ...]}`.
async fn map(
    axum::extract::State(s): axum::extract::State<Arc<Service>>,
    Path(name): Path<String>,
) -> Response {
    let not_found = || crate::ApiError {
        status: StatusCode::NOT_FOUND,
        message: format!("maps: no map `{name}` in this service"),
    };
    let Some(path) = crate::routes::map_file(&name, &s) else {
        return not_found().into_response();
    };
    // Reading and parsing a map of up to 32768 x 32768 cells blocks: off the executor.
    let read = tokio::task::spawn_blocking(move || roboroute::formats::grid_map::load(&path)).await;
    match read {
        Ok(Ok(grid)) => {
            let body = serde_json::json!({
                "name": name,
                "width": grid.width(),
                "height": grid.height(),
                "obstacles": grid.runs(roboroute::graph::Cell::Obstacle),
            });
            crate::routes::json_response(body.to_string())
        }
        Ok(Err(e)) => crate::ApiError::unprocessable(format!("maps: {e}")).into_response(),
        Err(_) => crate::ApiError::internal("maps: the reading thread failed").into_response(),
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
    fn every_map_file_is_embedded() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps");
        let mut files: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.ends_with(".map"))
            .collect();
        files.sort();
        let mut embedded: Vec<&str> = MAPS.iter().map(|(n, _)| *n).collect();
        embedded.sort();
        assert_eq!(files, embedded, "add new maps/*.map to viewer::MAPS");
        let dir = embedded_map_dir().unwrap();
        assert!(dir.join(MAPS[0].0).is_file());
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
