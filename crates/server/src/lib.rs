//! roboroute's planning service (`roboroute serve`): an HTTP API over the library and a web
//! viewer. See `docs/service.md` for the endpoints.
//!
//! - `POST /plan`: a JSON mission (bare, or `{"mission": ..., "options": ...}`; a `.vrp` text
//!   too) to the JSON plan of `formats::plan_json`.
//! - `POST /check`: `{"mission": ..., "plan": ...}` to the checker's verdict.
//! - `POST /vroom`: VROOM's problem JSON to VROOM's solution JSON (a subset, see `vroom`).
//! - `GET /health`: liveness and the solver counters. `GET /`: the viewer page.
//!
//! Every request is bounded: body size, sites per mission, solve time, concurrent solves (see
//! [`Limits`] and [`gate`]). Solving runs on blocking threads, and a client that disconnects
//! stops its solve. Errors are JSON `{"error": message}` naming the field, with status 400, 413,
//! 422 or 503 (see [`error`]).
//!
//! ```
//! # tokio::runtime::Runtime::new().unwrap().block_on(async {
//! use tower::ServiceExt;
//! let app = roboroute_server::router(roboroute_server::Limits::default());
//! let req = axum::http::Request::get("/health").body(axum::body::Body::empty()).unwrap();
//! let res = app.oneshot(req).await.unwrap();
//! assert_eq!(res.status(), 200);
//! # });
//! ```

pub mod error;
pub mod gate;
pub mod options;
pub mod request;
mod routes;
mod verdict;
pub mod viewer;
pub mod vroom;

use roboroute::model::Instance;
use roboroute::plan::Plan;
use roboroute::solve::{Options, Status};
use std::sync::Arc;
use std::time::Duration;

pub use error::ApiError;
pub use gate::{Gate, GateStats};

/// The bounds every request is held to.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    /// Largest request body, in bytes (413 beyond).
    pub max_body: usize,
    /// Most sites (VROOM jobs) in one mission (422 beyond).
    pub max_sites: usize,
    /// Most network nodes in one mission (422 beyond).
    pub max_network_nodes: usize,
    /// Search time when the request gives none.
    pub default_time: Duration,
    /// Cap on the search time a request may ask for.
    pub max_time: Duration,
    /// Solves that run at once.
    pub max_solves: usize,
    /// Requests that may wait for a solver; more are refused with 503.
    pub max_waiting: usize,
    /// How long a request waits for a solver before it is refused with 503.
    pub queue_wait: Duration,
    /// Longest a client may take to send a request: its headers (the connection is closed
    /// after) and its body (408 after).
    pub read_timeout: Duration,
    /// The folder of the map files that missions may name (`map.file`, by its file name); none:
    /// the maps embedded in the binary. No other file is ever read for a request.
    pub map_dir: Option<std::path::PathBuf>,
}

impl Default for Limits {
    /// 4 MiB bodies, 2000 sites, 50 000 network nodes, 2 s default and 60 s longest search, as
    /// many solves as cores, 64 waiting for at most 10 s, 30 s to send a request, no map files.
    fn default() -> Self {
        Limits {
            max_body: 4 << 20,
            max_sites: 2000,
            max_network_nodes: 50_000,
            default_time: Duration::from_secs(2),
            max_time: Duration::from_secs(60),
            max_solves: std::thread::available_parallelism().map_or(2, |n| n.get()),
            max_waiting: 64,
            queue_wait: Duration::from_secs(10),
            read_timeout: Duration::from_secs(30),
            map_dir: None,
        }
    }
}

/// The planner behind the service: `roboroute::solve::solve_observed` unless a caller (a test,
/// an embedding program) puts another in. The observer hears how the search goes, and from the
/// exact method what it proved.
pub type Solver = Arc<
    dyn Fn(&Instance, &Options, &mut dyn FnMut(&Status)) -> roboroute::Result<Plan> + Send + Sync,
>;

/// What the handlers share.
pub struct Service {
    pub limits: Limits,
    pub gate: Gate,
    pub solver: Solver,
}

impl Service {
    /// A service with `limits` and the library's planner.
    pub fn new(limits: Limits) -> Service {
        Service::with_solver(limits, Arc::new(roboroute::solve::solve_observed))
    }

    /// A service with `limits` and `solver`; without a map folder, the maps embedded in the
    /// binary (those of the example missions) are the service's maps.
    pub fn with_solver(mut limits: Limits, solver: Solver) -> Service {
        if limits.map_dir.is_none() {
            limits.map_dir = viewer::embedded_map_dir();
        }
        Service {
            gate: Gate::new(limits.max_solves, limits.max_waiting, limits.queue_wait),
            limits,
            solver,
        }
    }
}

/// The service's routes with `limits` and the library's planner.
pub fn router(limits: Limits) -> axum::Router {
    routes::router(Arc::new(Service::new(limits)))
}

/// The routes of `service` (to reach its counters, keep a clone of the `Arc`).
pub fn router_for(service: Arc<Service>) -> axum::Router {
    routes::router(service)
}

/// Serves the library's planner at `addr` until Ctrl-C or SIGTERM, on a runtime of its own;
/// `ready` is told the address actually bound (useful with port 0) before the first request.
pub fn serve_blocking(
    addr: std::net::SocketAddr,
    limits: Limits,
    ready: impl FnOnce(std::net::SocketAddr),
) -> std::io::Result<()> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind(addr).await?;
        ready(listener.local_addr()?);
        let read_timeout = limits.read_timeout;
        serve(listener, router(limits), read_timeout, shutdown_signal()).await
    })
}

/// Completes on Ctrl-C or (on Unix) SIGTERM.
pub async fn shutdown_signal() {
    let ctrl_c = async {
        if tokio::signal::ctrl_c().await.is_err() {
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
}

/// Serves `app` on `listener` until `shutdown` completes, then finishes the requests in flight.
/// A client that has not sent a request's headers within `read_timeout` of starting it is
/// disconnected, so that idle or trickling connections cannot pile up (the router's own limit,
/// `Limits::read_timeout`, bounds the body).
///
/// The accept loop is written here rather than taken from `axum::serve`, which gives no way to
/// set hyper's header timeout.
pub async fn serve(
    listener: tokio::net::TcpListener,
    app: axum::Router,
    read_timeout: Duration,
    shutdown: impl std::future::Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    use hyper_util::rt::{TokioIo, TokioTimer};
    use hyper_util::service::TowerToHyperService;
    use tower::ServiceExt;
    let mut builder = hyper::server::conn::http1::Builder::new();
    builder
        .timer(TokioTimer::new())
        .header_read_timeout(read_timeout);
    let graceful = hyper_util::server::graceful::GracefulShutdown::new();
    let mut shutdown = std::pin::pin!(shutdown);
    loop {
        let stream = tokio::select! {
            accepted = listener.accept() => match accepted {
                Ok((stream, _)) => stream,
                // Out of file descriptors and the like: wait rather than spin.
                Err(_) => {
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
            () = &mut shutdown => break,
        };
        let service = TowerToHyperService::new(
            app.clone()
                .map_request(|r: axum::http::Request<_>| r.map(axum::body::Body::new)),
        );
        let conn = builder.serve_connection(TokioIo::new(stream), service);
        let conn = graceful.watch(conn);
        tokio::spawn(async move {
            let _ = conn.await;
        });
    }
    graceful.shutdown().await;
    Ok(())
}
