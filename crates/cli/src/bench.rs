//! `roboroute bench`: plans every `.vrp` under the given paths and prints, per instance, the cost
//! against the best-known cost of `../Solutions/NAME.sol`, then the mean gap; `--csv` writes the
//! rows. The logic is the library's `roboroute::bench`.

use crate::args::DistanceArg;
use crate::progress::Progress;
use crate::solve::SearchArgs;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use roboroute::bench::{self, BenchOptions};
use roboroute::formats::Overrides;
use roboroute::model::Convention;
use std::path::PathBuf;

/// The fleet of each instance.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum RobotsArg {
    /// As many robots as the plan needs.
    Unlimited,
    /// The `N` of the instance's `-kN` name.
    FromName,
}

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// `.vrp` files or directories (searched recursively).
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    #[command(flatten)]
    pub search: SearchArgs,
    /// Time limit of each instance: SECONDS per site (instead of --time-limit).
    #[arg(long = "time-per-site", value_name = "SECONDS")]
    pub time_per_site: Option<f64>,
    /// Fleet of each instance.
    #[arg(long, value_enum, default_value = "unlimited")]
    pub robots: RobotsArg,
    /// Distance convention (default: rounded, as CVRPLIB's best-known costs).
    #[arg(long, value_enum)]
    pub distance: Option<DistanceArg>,
    /// Write the rows as CSV to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the benchmark; exit code 0 when every plan keeps every limit and serves every site, 3
/// otherwise.
pub fn run(a: &BenchArgs) -> Result<i32> {
    if let Some(t) = a.time_per_site {
        anyhow::ensure!(
            t.is_finite() && t > 0.0,
            "--time-per-site must be a number of seconds > 0"
        );
    }
    let opts = BenchOptions {
        solve: a.search.options()?,
        time_per_site: a.time_per_site,
        robots_from_name: matches!(a.robots, RobotsArg::FromName),
        overrides: Overrides {
            distance: a.distance.map(|d| match d {
                DistanceArg::Rounded => Convention::Rounded,
                DistanceArg::Exact => Convention::Exact,
            }),
            ..Default::default()
        },
    };
    let files = bench::find_instances(&a.paths)?;
    anyhow::ensure!(!files.is_empty(), "no .vrp file under the given paths");
    println!(
        "{:<16} {:>6} {:>12} {:>12} {:>8} {:>6} {:>9} {:>8}",
        "instance", "sites", "cost", "best-known", "gap %", "routes", "crossings", "seconds"
    );
    let mut rows = Vec::new();
    let mut ok = true;
    for f in &files {
        let mut progress = Progress::new(a.quiet);
        let row = bench::run_one(f, &opts, &mut |s| progress.update(s))
            .with_context(|| format!("cannot plan {}", f.display()))?;
        progress.finish();
        ok &= row.feasible && row.unassigned == 0;
        let opt = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |v| format!("{v:.p$}"));
        println!(
            "{:<16} {:>6} {:>12.2} {:>12} {:>8} {:>6} {:>9} {:>8.2}{}",
            row.name,
            row.sites,
            row.cost,
            opt(row.best_known, 2),
            opt(row.gap, 3),
            row.routes,
            row.crossings.map_or("-".to_string(), |c| c.to_string()),
            row.seconds,
            if row.feasible && row.unassigned == 0 {
                ""
            } else {
                "  INFEASIBLE"
            }
        );
        rows.push(row);
    }
    match bench::mean_gap(&rows) {
        Some(g) => println!(
            "mean gap {g:.3}% over {} instances",
            rows.iter().filter(|r| r.gap.is_some()).count()
        ),
        None => println!("no best-known costs found"),
    }
    if let Some(path) = &a.csv {
        std::fs::write(path, bench::to_csv(&rows))
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(if ok { 0 } else { 3 })
}
