//! The logic of `roboroute bench`: every `.vrp` under the given paths is planned with the given
//! options, and each plan measured against the instance's best-known cost, read from the last
//! `Cost N` line of the sibling `../Solutions/NAME.sol` (the CVRPLIB layout). The library only
//! computes rows; the command line prints them.

use crate::error::{Error, Result};
use crate::formats::{self, Overrides};
use crate::plan::Report;
use crate::solve::{self, Options};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How to plan each instance.
#[derive(Clone, Debug)]
pub struct BenchOptions {
    /// Method, seed, crossings, objective and limits for every instance.
    pub solve: Options,
    /// A time limit proportional to the number of sites (overrides `solve.time_limit`).
    pub time_per_site: Option<f64>,
    /// Fix the fleet to the `-kN` of the instance's name.
    pub robots_from_name: bool,
    /// Capacity, distance convention and limits applied to every instance.
    pub overrides: Overrides,
}

/// One instance's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub name: String,
    pub path: PathBuf,
    pub sites: usize,
    /// Total distance of the plan.
    pub cost: f64,
    pub energy: f64,
    pub best_known: Option<f64>,
    /// `100 * (cost - best_known) / best_known`.
    pub gap: Option<f64>,
    pub routes: usize,
    /// Distance of the longest route (what `Objective::Makespan` minimises first).
    pub longest: f64,
    pub crossings: Option<usize>,
    pub feasible: bool,
    pub unassigned: usize,
    pub seconds: f64,
    /// Violations the checker finds in the plan (0 for every plan roboroute returns).
    pub violations: usize,
    /// Under `--crossings avoid`, for a crossing-free plan: the cost of the cheapest plan its
    /// run found, crossings or not (`solve::Status::with_crossings`), and the price in percent
    /// of it (`Report::crossing_free_price`).
    pub with_crossings: Option<(f64, f64)>,
}

/// Every `.vrp` file under `paths` (files as given, directories searched recursively), sorted.
pub fn find_instances(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        walk(p, &mut out)?;
    }
    out.sort();
    out.dedup();
    Ok(out)
}

fn walk(p: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let io = |e| Error::Io {
        file: p.display().to_string(),
        source: e,
    };
    if p.is_dir() {
        for e in std::fs::read_dir(p).map_err(io)? {
            walk(&e.map_err(io)?.path(), out)?;
        }
    } else if p.extension().is_some_and(|e| e == "vrp") {
        out.push(p.to_path_buf());
    } else if !p.exists() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            "no such file or directory",
        )));
    }
    Ok(())
}

/// The best-known cost of the instance at `path`: the last `Cost N` line of
/// `../Solutions/NAME.sol`, or of `NAME.sol` beside it.
pub fn best_known(path: &Path) -> Option<f64> {
    let stem = path.file_stem()?.to_str()?;
    let dir = path.parent()?;
    let cands = [
        dir.parent()
            .map(|d| d.join("Solutions").join(format!("{stem}.sol"))),
        Some(dir.join(format!("{stem}.sol"))),
    ];
    for c in cands.into_iter().flatten() {
        if let Ok(text) = std::fs::read_to_string(&c) {
            return text
                .lines()
                .rev()
                .find_map(|l| l.trim().strip_prefix("Cost")?.trim().parse().ok());
        }
    }
    None
}

/// The `N` of a `-kN` name (`A-n32-k5` gives 5).
pub fn fleet_from_name(name: &str) -> Option<usize> {
    name.rsplit("-k")
        .next()?
        .split(|c: char| !c.is_ascii_digit())
        .next()?
        .parse()
        .ok()
}

/// Plans one instance.
pub fn run_one(
    path: &Path,
    opts: &BenchOptions,
    observer: &mut dyn FnMut(&solve::Status),
) -> Result<Row> {
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("")
        .to_string();
    let mut o = opts.overrides.clone();
    if opts.robots_from_name {
        o.robots = fleet_from_name(&name).or(o.robots);
    }
    let inst = formats::load(path, &o)?;
    let mut so = opts.solve.clone();
    if let Some(t) = opts.time_per_site {
        let limit = Duration::try_from_secs_f64(t * inst.n_sites() as f64).map_err(|_| {
            crate::Error::Invalid(format!("time per site {t}: not a number of seconds >= 0"))
        })?;
        so.time_limit = Some(limit);
    }
    let start = Instant::now();
    let mut with_crossings = None;
    let plan = solve::solve_observed(&inst, &so, &mut |s| {
        with_crossings = s.with_crossings;
        observer(s)
    })?;
    let seconds = start.elapsed().as_secs_f64();
    let r = Report::new(&inst, &plan);
    let best = best_known(path);
    let written = crate::formats::plan_json::write(&inst, &r, "bench");
    let violations = crate::formats::plan_json::read(&written, &name).map_or(usize::MAX, |sub| {
        crate::check::check(&inst, &sub).violations.len()
    });
    Ok(Row {
        name,
        path: path.to_path_buf(),
        sites: inst.n_sites(),
        cost: r.total_distance,
        energy: r.total_energy,
        gap: best.map(|b| 100.0 * (r.total_distance - b) / b),
        best_known: best,
        routes: r.routes.len(),
        longest: r.max_route_distance,
        crossings: r.crossings,
        feasible: r.feasible,
        unassigned: r.unassigned.len(),
        seconds,
        violations,
        with_crossings: with_crossings.zip(r.crossing_free_price(with_crossings)),
    })
}

/// Plans every instance under `paths`, handing each row to `on_row` as it is done.
pub fn run(
    paths: &[PathBuf],
    opts: &BenchOptions,
    on_row: &mut dyn FnMut(&Row),
) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    let mut failed = None;
    run_parallel(&find_instances(paths)?, opts, 1, &mut |_, r| match r {
        Ok(row) => {
            on_row(&row);
            rows.push(row);
            true
        }
        Err(e) => {
            failed = Some(e);
            false
        }
    });
    failed.map_or(Ok(rows), Err)
}

/// Plans the instances `files` on `jobs` threads at once (at least one; each instance's search
/// keeps its own time limit, so more jobs than cores make every run slower). Each instance's
/// result goes to `each` in the order of `files`, as soon as it and every one before it are
/// done; when `each` returns false no further instance starts, and no further result is given.
pub fn run_parallel(
    files: &[PathBuf],
    opts: &BenchOptions,
    jobs: usize,
    each: &mut dyn FnMut(&Path, Result<Row>) -> bool,
) {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    let (next, stop) = (AtomicUsize::new(0), AtomicBool::new(false));
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, files.len().max(1)) {
            let (tx, next, stop) = (tx.clone(), &next, &stop);
            scope.spawn(move || {
                while !stop.load(Ordering::SeqCst) {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(path) = files.get(i) else { break };
                    if tx.send((i, run_one(path, opts, &mut |_| {}))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut done = std::collections::BTreeMap::new();
        let mut out = 0;
        for (i, r) in rx {
            done.insert(i, r);
            while !stop.load(Ordering::SeqCst)
                && let Some(r) = done.remove(&out)
            {
                if !each(&files[out], r) {
                    stop.store(true, Ordering::SeqCst);
                }
                out += 1;
            }
        }
    });
}

/// Mean gap over the rows that have one.
pub fn mean_gap(rows: &[Row]) -> Option<f64> {
    let g: Vec<f64> = rows.iter().filter_map(|r| r.gap).collect();
    (!g.is_empty()).then(|| g.iter().sum::<f64>() / g.len() as f64)
}

/// Mean price of crossing-free plans over the rows that have one (`Row::with_crossings`), and
/// their number.
pub fn mean_price(rows: &[Row]) -> Option<(f64, usize)> {
    let p: Vec<f64> = rows
        .iter()
        .filter_map(|r| r.with_crossings)
        .map(|w| w.1)
        .collect();
    (!p.is_empty()).then(|| (p.iter().sum::<f64>() / p.len() as f64, p.len()))
}

/// The rows as CSV (a header line first).
pub fn to_csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "instance,sites,cost,best_known,gap_percent,routes,crossings,feasible,unassigned,seconds,violations,longest_route,with_crossings,price_percent\n",
    );
    let opt = |v: Option<f64>, p: usize| v.map_or(String::new(), |v| format!("{v:.p$}"));
    for r in rows {
        s += &format!(
            "{},{},{:.4},{},{},{},{},{},{},{:.3},{},{:.4},{},{}\n",
            r.name,
            r.sites,
            r.cost,
            opt(r.best_known, 2),
            opt(r.gap, 4),
            r.routes,
            r.crossings.map_or(String::new(), |c| c.to_string()),
            r.feasible,
            r.unassigned,
            r.seconds,
            r.violations,
            r.longest,
            opt(r.with_crossings.map(|w| w.0), 4),
            opt(r.with_crossings.map(|w| w.1), 4)
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fleet_size_comes_from_the_name() {
        assert_eq!(fleet_from_name("A-n32-k5"), Some(5));
        assert_eq!(fleet_from_name("X-n101-k25"), Some(25));
        assert_eq!(fleet_from_name("Leuven1"), None);
    }

    #[test]
    fn best_known_is_the_last_cost_line_of_the_sibling_solution() {
        let dir = std::env::temp_dir().join(format!("rr-bench-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("Instances")).unwrap();
        std::fs::create_dir_all(dir.join("Solutions")).unwrap();
        std::fs::write(dir.join("Instances/T-n3-k1.vrp"), "").unwrap();
        std::fs::write(
            dir.join("Solutions/T-n3-k1.sol"),
            "Route #1: 1 2\nCost 10\nCost 7\n",
        )
        .unwrap();
        let found = find_instances(std::slice::from_ref(&dir)).unwrap();
        assert_eq!(found.len(), 1);
        assert_eq!(best_known(&found[0]), Some(7.0));
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_row_reports_the_longest_route_and_the_price_and_the_csv_carries_them() {
        let dir = std::env::temp_dir().join(format!("rr-bench-long-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("E-n22-k4.vrp");
        std::fs::write(&f, include_str!("../fixtures/E-n22-k4.vrp")).unwrap();
        let row = |objective| {
            let opts = BenchOptions {
                solve: Options {
                    iterations: Some(100),
                    objective,
                    ..Options::method(solve::Method::Best)
                },
                time_per_site: None,
                robots_from_name: false,
                overrides: Overrides::default(),
            };
            run_one(&f, &opts, &mut |_| {}).unwrap()
        };
        let (energy, makespan) = (
            row(solve::Objective::Energy),
            row(solve::Objective::Makespan),
        );
        // The makespan objective trades distance for a shorter longest route.
        assert!(
            makespan.longest < energy.longest,
            "{makespan:?}\n{energy:?}"
        );
        assert!(makespan.cost > energy.cost);
        // Under the energy objective the crossing-free plan's price against the cheapest plan
        // with crossings of its run (E-n22-k4's optimum, 375, crosses twice: the run's 382 is
        // the crossing-free optimum); under the makespan objective none is told.
        let (with, price) = energy
            .with_crossings
            .expect("a price under the energy objective");
        assert_eq!(energy.crossings, Some(0));
        assert!(with < energy.cost, "{energy:?}");
        assert!((price - 100.0 * (energy.cost - with) / with).abs() < 1e-9);
        assert_eq!(makespan.with_crossings, None);
        let column = |csv: &str, name: &str| {
            let (head, line) = csv.trim_end().split_once('\n').unwrap();
            let i = head.split(',').position(|h| h == name).unwrap();
            line.split(',').nth(i).unwrap().to_string()
        };
        let csv = to_csv(std::slice::from_ref(&makespan));
        let longest: f64 = column(&csv, "longest_route").parse().unwrap();
        assert_eq!(longest, makespan.longest);
        assert_eq!(column(&csv, "price_percent"), "");
        let csv = to_csv(std::slice::from_ref(&energy));
        let shown: f64 = column(&csv, "price_percent").parse().unwrap();
        assert!((shown - price).abs() < 1e-4);
        let shown: f64 = column(&csv, "with_crossings").parse().unwrap();
        assert_eq!(shown, with);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn parallel_rows_come_in_the_order_of_the_files() {
        let dir = std::env::temp_dir().join(format!("rr-bench-par-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let e22 = include_str!("../fixtures/E-n22-k4.vrp");
        let e33 = include_str!("../fixtures/E-n33-k4.vrp");
        let files: Vec<PathBuf> = [("a", e33), ("b", e22), ("c", e33), ("d", e22)]
            .iter()
            .map(|(name, text)| {
                let f = dir.join(format!("{name}.vrp"));
                std::fs::write(&f, text).unwrap();
                f
            })
            .collect();
        let opts = BenchOptions {
            solve: Options {
                iterations: Some(5),
                ..Options::method(solve::Method::Best)
            },
            time_per_site: None,
            robots_from_name: false,
            overrides: Overrides::default(),
        };
        let mut seen = Vec::new();
        run_parallel(&files, &opts, 3, &mut |p, r| {
            seen.push((p.to_path_buf(), r.unwrap().cost));
            true
        });
        let alone: Vec<(PathBuf, f64)> = files
            .iter()
            .map(|f| (f.clone(), run_one(f, &opts, &mut |_| {}).unwrap().cost))
            .collect();
        assert_eq!(seen, alone);
        let mut calls = 0;
        run_parallel(&files, &opts, 2, &mut |_, _| {
            calls += 1;
            false
        });
        assert_eq!(calls, 1, "no result after `each` said stop");
        std::fs::remove_dir_all(dir).unwrap();
    }
}
