//! Arguments shared by the subcommands that read an instance, and the check of a number of
//! seconds.

use clap::{Args, ValueEnum};
use roboroute::formats::Overrides;
use roboroute::model::Convention;
use std::time::Duration;

/// `s` seconds of option `what`, at most 1e18 (a `Duration` holds up to about 1.8e19).
pub fn seconds(what: &str, s: f64) -> anyhow::Result<Duration> {
    anyhow::ensure!(
        s.is_finite() && (0.0..=1e18).contains(&s),
        "{what} must be a number of seconds >= 0, at most 1e18"
    );
    Ok(Duration::from_secs_f64(s))
}

/// How distances are computed from coordinates.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum DistanceArg {
    /// TSPLIB's nint (CVRPLIB's best-known costs use it); the default for `.vrp`.
    Rounded,
    /// Unrounded Euclidean (the seed paper's figures); the default for missions.
    Exact,
}

/// The instance settings a user may override on the command line.
#[derive(Args, Clone, Debug, Default)]
pub struct InstanceArgs {
    /// Fix the fleet to N robots (the paper's m); unlimited for `.vrp` otherwise.
    #[arg(long, value_name = "N")]
    pub robots: Option<usize>,
    /// Energy capacity of every robot (default: the file's CAPACITY or the mission's robots).
    #[arg(long, value_name = "E")]
    pub capacity: Option<f64>,
    /// Travel-energy rate alpha of f(d) = alpha * d for every robot (default 0 for `.vrp`).
    #[arg(long = "travel-energy", value_name = "ALPHA")]
    pub travel_energy: Option<f64>,
    /// Distance convention for coordinates.
    #[arg(long, value_enum)]
    pub distance: Option<DistanceArg>,
    /// At most N sites per robot.
    #[arg(long = "max-sites", value_name = "N")]
    pub max_sites: Option<usize>,
    /// Route length at most D per robot.
    #[arg(long = "max-distance", value_name = "D")]
    pub max_distance: Option<f64>,
    /// Energy every robot must keep at its return.
    #[arg(long, value_name = "E")]
    pub reserve: Option<f64>,
}

impl InstanceArgs {
    /// The library's overrides.
    pub fn overrides(&self) -> Overrides {
        Overrides {
            robots: self.robots,
            capacity: self.capacity,
            travel_energy_rate: self.travel_energy,
            distance: self.distance.map(|d| match d {
                DistanceArg::Rounded => Convention::Rounded,
                DistanceArg::Exact => Convention::Exact,
            }),
            max_sites: self.max_sites,
            max_distance: self.max_distance,
            reserve: self.reserve,
        }
    }
}
