//! Gap to the best-known cost on CVRPLIB instances with `Method::Best`, one instance per line.
//!
//! `cargo run --release --example gaps -- SET_OR_NAME... SECONDS [avoid] [exact] [iters=N] [robots=name]`
//! where SET_OR_NAME is a set letter (A, E, X, ...) or an instance name (E-n22-k4).

use roboroute::formats::{self, Overrides};
use roboroute::plan::Report;
use roboroute::solve::{self, Crossings, Method, Options};
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn data_dir() -> PathBuf {
    let mut d = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    loop {
        if d.join("shared/data/cvrplib").is_dir() {
            return d.join("shared/data/cvrplib");
        }
        if !d.pop() {
            return PathBuf::from("/work/shared/data/cvrplib");
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let lib = data_dir();
    let mut names = Vec::new();
    let mut secs = 1.0;
    let mut avoid = false;
    let mut iters = None;
    let mut fixed = false;
    let mut exact = false;
    for a in &args {
        if let Ok(s) = a.parse::<f64>() {
            secs = s;
        } else if a == "avoid" {
            avoid = true;
        } else if a == "exact" {
            exact = true;
        } else if a == "robots=name" {
            fixed = true;
        } else if let Some(n) = a.strip_prefix("iters=") {
            iters = n.parse().ok();
        } else if a.len() == 1 {
            let mut v: Vec<String> = std::fs::read_dir(lib.join(a).join("Instances"))
                .expect("set directory")
                .filter_map(|e| {
                    e.ok()?
                        .file_name()
                        .into_string()
                        .ok()?
                        .strip_suffix(".vrp")
                        .map(String::from)
                })
                .collect();
            v.sort();
            names.extend(v);
        } else {
            names.push(a.clone());
        }
    }
    let mut gaps = Vec::new();
    for name in &names {
        let set = name.split('-').next().unwrap();
        let path = lib.join(set).join("Instances").join(format!("{name}.vrp"));
        let sol =
            std::fs::read_to_string(lib.join(set).join("Solutions").join(format!("{name}.sol")))
                .unwrap_or_default();
        let bks: f64 = sol
            .lines()
            .rev()
            .find_map(|l| l.strip_prefix("Cost")?.trim().parse().ok())
            .unwrap_or(f64::NAN);
        let mut o = Overrides::default();
        if fixed {
            o.robots = name.rsplit("-k").next().and_then(|k| k.parse().ok());
        }
        if exact {
            o.distance = Some(roboroute::model::Convention::Exact);
        }
        let inst = formats::load(&path, &o).expect("instance");
        let mut opts = Options::method(Method::Best);
        opts.time_limit = if iters.is_some() {
            None
        } else {
            Some(Duration::from_secs_f64(secs))
        };
        opts.iterations = iters;
        opts.crossings = if avoid {
            Crossings::Avoid
        } else {
            Crossings::Allow
        };
        let t = Instant::now();
        let plan = solve::solve(&inst, &opts).expect("plan");
        let el = t.elapsed().as_secs_f64();
        let r = Report::new(&inst, &plan);
        let gap = 100.0 * (r.total_distance - bks) / bks;
        gaps.push(gap);
        println!(
            "{name} cost {:.2} bks {bks:.0} gap {gap:.3}% routes {} crossings {:?} feasible {} {el:.2}s",
            r.total_distance,
            r.routes.len(),
            r.crossings,
            r.feasible
        );
    }
    let mean = gaps.iter().sum::<f64>() / gaps.len().max(1) as f64;
    println!("mean gap {mean:.3}% over {} instances", gaps.len());
}
