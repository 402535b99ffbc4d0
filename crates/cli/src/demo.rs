//! `roboroute demo`: the seed paper's Eil22 scenarios (Section 4.1 and Table 1) on the embedded
//! instance, compared with the paper's figures, one SVG picture per scenario.

use anyhow::{Context, Result};
use clap::Args;
use roboroute::formats::svg;
use roboroute::plan::Report;
use roboroute::reproduce::{EIL22, Figure, scenarios};
use roboroute::solve::{Method, Options, solve};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct DemoArgs {
    /// Folder for the SVG pictures.
    #[arg(long, default_value = "roboroute-demo")]
    pub out: PathBuf,
}

pub fn run(a: &DemoArgs) -> Result<i32> {
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    println!("The seed paper's method on Eil22 (CVRPLIB E-n22-k4), exact distances");
    println!();
    println!(
        "{:<8} {:<30} {:<19} {:>14} {:>14} {:>6} {:>9}",
        "source", "scenario", "figure", "paper prints", "roboroute", "match", "crossings"
    );
    let mut all = true;
    for (k, sc) in scenarios()
        .into_iter()
        .filter(|s| s.instance == EIL22)
        .enumerate()
    {
        let inst = sc.instance();
        let plan = solve(&inst, &Options::method(Method::Paper))?;
        let report = Report::new(&inst, &plan);
        for &(fig, printed, _) in &sc.figures {
            let (name, got) = match fig {
                Figure::TotalEnergy => ("total energy", report.total_energy),
                Figure::TotalDistance => ("total distance", report.total_distance),
                Figure::MaxRouteDistance => ("max route distance", report.max_route_distance),
            };
            // The paper rounds (Section 4.1) or truncates (Table 1) to the digits it prints.
            let digits = printed.split('.').nth(1).map_or(0, |d| d.len());
            let scale = 10f64.powi(digits as i32);
            let ok = (got * scale).round() / scale == printed.parse::<f64>().unwrap_or(f64::NAN)
                || (got * scale).trunc() / scale == printed.parse::<f64>().unwrap_or(f64::NAN);
            all &= ok;
            println!(
                "{:<8} {:<30} {:<19} {:>14} {:>14.6} {:>6} {:>9}",
                sc.source,
                sc.label(),
                name,
                printed,
                got,
                if ok { "yes" } else { "NO" },
                report.crossings.map_or("-".into(), |c| c.to_string())
            );
        }
        let file = a.out.join(format!(
            "{:02}-eil22-{}x{}-alpha{}.svg",
            k + 1,
            sc.robots,
            sc.capacity,
            sc.alpha
        ));
        let title = format!("{} - paper method", sc.label());
        std::fs::write(&file, svg::render(&inst, &report, &title)?)
            .with_context(|| format!("cannot write {}", file.display()))?;
    }
    println!();
    println!(
        "{} Pictures in {}.",
        if all {
            "Every figure matches."
        } else {
            "Some figures differ."
        },
        a.out.display()
    );
    Ok(if all { 0 } else { 1 })
}
