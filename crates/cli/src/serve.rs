//! `roboroute serve`: the planning service and its web viewer over HTTP (see docs/service.md).

use crate::args::seconds;
use anyhow::{Context, Result};
use clap::Args;
use roboroute_server::Limits;
use std::net::SocketAddr;
use std::time::Duration;

#[derive(Args, Debug)]
pub struct ServeArgs {
    /// Address to listen on (loopback by default; the service has no authentication).
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,
    /// Largest request body in bytes (413 beyond).
    #[arg(long = "max-body", value_name = "BYTES", default_value_t = 4 << 20)]
    pub max_body: usize,
    /// Most sites (or VROOM jobs) in one request (422 beyond).
    #[arg(long = "max-mission-sites", value_name = "N", default_value_t = 2000)]
    pub max_mission_sites: usize,
    /// Most network nodes in one mission (422 beyond).
    #[arg(long = "max-network-nodes", value_name = "N", default_value_t = 50_000)]
    pub max_network_nodes: usize,
    /// Search time of a request that gives no time_limit.
    #[arg(long = "time-limit", value_name = "SECONDS", default_value_t = 2.0)]
    pub time_limit: f64,
    /// Cap on the time_limit a request may ask for.
    #[arg(
        long = "max-time-limit",
        value_name = "SECONDS",
        default_value_t = 60.0
    )]
    pub max_time_limit: f64,
    /// Solves that run at once (default: the number of cores).
    #[arg(long, value_name = "N")]
    pub solvers: Option<usize>,
    /// Requests that may wait for a solver; more are answered 503.
    #[arg(long, value_name = "N", default_value_t = 64)]
    pub queue: usize,
    /// Folder of the MovingAI map files missions may name (default: the maps embedded in the binary).
    #[arg(long = "maps", value_name = "DIR")]
    pub maps: Option<std::path::PathBuf>,
    /// Longest wait for a solver before a request is answered 503.
    #[arg(long = "queue-wait", value_name = "SECONDS", default_value_t = 10.0)]
    pub queue_wait: f64,
    /// Longest a client may take to send a request: its headers (the connection is closed
    /// after) and its body (408 after).
    #[arg(long = "read-timeout", value_name = "SECONDS", default_value_t = 30.0)]
    pub read_timeout: f64,
}

fn positive_seconds(what: &str, s: f64) -> Result<Duration> {
    anyhow::ensure!(
        s.is_finite() && s > 0.0 && s <= 1e9,
        "{what} must be a number of seconds > 0"
    );
    Ok(Duration::from_secs_f64(s))
}

impl ServeArgs {
    /// The service's limits.
    pub fn limits(&self) -> Result<Limits> {
        let d = Limits::default();
        anyhow::ensure!(self.solvers != Some(0), "--solvers must be at least 1");
        Ok(Limits {
            max_body: self.max_body,
            max_sites: self.max_mission_sites,
            max_network_nodes: self.max_network_nodes,
            default_time: seconds("--time-limit", self.time_limit)?,
            max_time: seconds("--max-time-limit", self.max_time_limit)?,
            max_solves: self.solvers.unwrap_or(d.max_solves),
            max_waiting: self.queue,
            queue_wait: seconds("--queue-wait", self.queue_wait)?,
            read_timeout: positive_seconds("--read-timeout", self.read_timeout)?,
            map_dir: self.maps.clone(),
        })
    }
}

pub fn run(a: &ServeArgs) -> Result<i32> {
    let limits = a.limits()?;
    if let Some(d) = &a.maps {
        anyhow::ensure!(d.is_dir(), "--maps {}: not a folder", d.display());
    }
    if !a.addr.ip().is_loopback() {
        eprintln!(
            "warning: listening on {} beyond loopback; the service has no authentication",
            a.addr
        );
    }
    roboroute_server::serve_blocking(a.addr, limits, |at| {
        eprintln!("roboroute serve: viewer at http://{at}/ ; POST /plan, /check, /vroom ; GET /health ; Ctrl-C stops");
    })
    .with_context(|| format!("cannot serve on {}", a.addr))?;
    Ok(0)
}
