//! `roboroute solve`: plan an instance and write the plan (JSON, `.sol`, SVG, summary).

use crate::args::InstanceArgs;
use crate::interrupt;
use crate::progress::Progress;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use roboroute::exact::Proof;
use roboroute::formats::{self, plan_json, sol, summary, svg};
use roboroute::plan::Report;
use roboroute::solve::{self as planner, Crossings, Method, Objective, Options};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum MethodArg {
    /// The seed paper's sweep + Ballou insertion savings.
    Paper,
    /// Gillett-Miller sweep, then a good tour per cluster.
    Sweep,
    /// Clarke-Wright parallel savings.
    Savings,
    /// Crossing-free nested routes for many robots (the sweep where they cannot be made).
    Nested,
    /// The improvement search (the best plans).
    Best,
    /// A proven optimal plan (at most 18 sites, 22 with short routes; identical robots).
    Exact,
}

impl MethodArg {
    pub fn method(self) -> Method {
        match self {
            MethodArg::Paper => Method::Paper,
            MethodArg::Sweep => Method::Sweep,
            MethodArg::Savings => Method::Savings,
            MethodArg::Nested => Method::Nested,
            MethodArg::Best => Method::Best,
            MethodArg::Exact => Method::Exact,
        }
    }

    pub fn name(self) -> &'static str {
        self.method().name()
    }
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum CrossingsArg {
    /// Return a crossing-free plan whenever one was found, else (a fleet too small for one)
    /// the plan with the fewest crossings found; on a map or roadmap, lower the crossings and
    /// shared nodes of the robots' paths for at most 2% more distance.
    Avoid,
    /// Ignore crossings (the pure CVRP optimum, for benchmarks).
    Allow,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ObjectiveArg {
    /// Total energy.
    Energy,
    /// The longest route first, then total energy.
    Makespan,
}

/// Most searches `--threads` runs at once (each holds its own copy of the search's data).
const MAX_THREADS: usize = 256;

/// Search settings shared by `solve` and `bench`.
#[derive(Args, Clone, Debug)]
pub struct SearchArgs {
    /// Planning method.
    #[arg(long, value_enum, default_value = "best")]
    pub method: MethodArg,
    /// Stop the search after SECONDS (with the best plan so far), counted once the instance and
    /// its distances are read (on a map, its shortest paths); with `--iterations`, only a stop:
    /// the iterations shape the run.
    #[arg(long = "time-limit", value_name = "SECONDS")]
    pub time_limit: Option<f64>,
    /// Stop the search after N iterations: offspring of the genetic search up to 100 sites,
    /// ruin-and-recreate steps from 101 sites (same seed and N: same plan on every machine, with
    /// or without a time limit that does not cut the run).
    /// With `--method exact`: iterations of the search that gives its starting plan (500).
    #[arg(long, value_name = "N")]
    pub iterations: Option<u64>,
    /// Seed of the search's random choices.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Crossings between robots' routes.
    #[arg(long, value_enum, default_value = "avoid")]
    pub crossings: CrossingsArg,
    /// What the search minimises.
    #[arg(long, value_enum, default_value = "energy")]
    pub objective: ObjectiveArg,
    /// Independent searches run at once by `--method best`, each with its own seed and the
    /// whole budget; the best plan wins (1: the plain search; 0: one per core).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub threads: usize,
}

impl SearchArgs {
    pub fn options(&self) -> Result<Options> {
        let mut o = Options::method(self.method.method());
        o.seed = self.seed;
        o.iterations = self.iterations;
        o.threads = match self.threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n if n > MAX_THREADS => {
                anyhow::bail!("--threads {n}: at most {MAX_THREADS} searches at once")
            }
            n => n,
        };
        if let Some(t) = self.time_limit {
            o.time_limit = Some(crate::args::seconds("--time-limit", t)?);
        }
        o.crossings = match self.crossings {
            CrossingsArg::Avoid => Crossings::Avoid,
            CrossingsArg::Allow => Crossings::Allow,
        };
        o.objective = match self.objective {
            ObjectiveArg::Energy => Objective::Energy,
            ObjectiveArg::Makespan => Objective::Makespan,
        };
        Ok(o)
    }
}

#[derive(Args, Debug)]
pub struct SolveArgs {
    /// Instance: a CVRPLIB/TSPLIB `.vrp` file or a JSON mission.
    pub instance: PathBuf,
    #[command(flatten)]
    pub inst: InstanceArgs,
    #[command(flatten)]
    pub search: SearchArgs,
    /// Start the search from this plan (JSON plan or `.sol`); the plan returned is no worse
    /// (with `--crossings avoid`: when this plan crosses nothing).
    #[arg(long, value_name = "PLAN")]
    pub initial: Option<PathBuf>,
    /// Write the JSON plan to FILE (`-`: standard output; the summary then goes to standard error).
    #[arg(long, value_name = "FILE")]
    pub json: Option<String>,
    /// Write the plan in CVRPLIB `.sol` format.
    #[arg(long, value_name = "FILE")]
    pub sol: Option<PathBuf>,
    /// Draw the plan as an SVG picture.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// No summary and no progress.
    #[arg(long, short)]
    pub quiet: bool,
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// `x` without decimals when it is a whole number, else with two.
fn number(x: f64) -> String {
    if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.2}")
    }
}

/// What the exact method proved, in words.
fn proof_text(p: Proof) -> &'static str {
    match p {
        Proof::Optimal => "proven optimal",
        Proof::NoPlan => {
            "no plan serves every site within the fleet (crossing free under --crossings avoid); the plan shown is the search's"
        }
        Proof::Stopped => {
            "stopped before the proof (time limit, or a route with too many tours to try); the best plan found, not proven optimal"
        }
    }
}

pub fn run(a: &SolveArgs) -> Result<i32> {
    let inst = formats::load(&a.instance, &a.inst.overrides())?;
    let mut opts = a.search.options()?;
    let interrupted = interrupt::flag();
    opts.stop = interrupted.clone();
    if let Some(p) = &a.initial {
        opts.initial = Some(formats::to_plan(&inst, &formats::read_plan(p)?)?);
    }
    let mut progress = Progress::new(a.quiet);
    let (mut proof, mut with_crossings) = (None, None);
    let plan = planner::solve_observed(&inst, &opts, &mut |s| {
        proof = proof.or(s.proof);
        with_crossings = s.with_crossings;
        progress.update(s)
    })?;
    progress.finish();
    let interrupted = interrupt::happened(&interrupted);
    if interrupted && !a.quiet {
        eprintln!("interrupted: the plan is the best found before Ctrl-C");
    }
    if let Some(p) = proof
        && !a.quiet
    {
        eprintln!("exact: {}", proof_text(p));
    }
    let report = Report::new(&inst, &plan);
    let method = a.search.method.name();
    if let Some(n) = report.crossings
        && n > 0
        && !a.quiet
        && opts.crossings == Crossings::Avoid
        && opts.method == Method::Best
        && inst.network.is_none()
    {
        eprintln!(
            "note: the search found no crossing-free plan that serves every site with this fleet; \
             this plan has the fewest crossings it reached ({n}; more robots may allow none)"
        );
    }
    if let Some(price) = report.crossing_free_price(with_crossings)
        && !a.quiet
    {
        // The exact method's tables give the optimum with crossings: a proved reference.
        let (cheapest, caveat) = if opts.method == Method::Exact {
            ("the optimum with crossings", "")
        } else {
            (
                "the cheapest plan with crossings this run found",
                "; --crossings allow may find a cheaper one",
            )
        };
        let w = with_crossings.unwrap_or_default();
        if price == 0.0 {
            eprintln!(
                "price of crossing-free routes: none (no cheaper plan: {cheapest} costs {})",
                number(w)
            );
        } else {
            eprintln!(
                "price of crossing-free routes: {price:.2}% ({} against {}, {cheapest}{caveat})",
                number(report.cost()),
                number(w)
            );
        }
    }
    let to_stdout = a.json.as_deref() == Some("-");
    if let Some(j) = &a.json {
        let known = plan_json::Known {
            proof,
            with_crossings,
        };
        let text = plan_json::write_known(&inst, &report, method, &known);
        if to_stdout {
            println!("{text}");
        } else {
            write(Path::new(j), &text)?;
        }
    }
    if let Some(p) = &a.sol {
        write(p, &sol::write(&inst, &report))?;
    }
    if let Some(p) = &a.svg {
        let title = format!("{} - {method}", inst.name);
        write(p, &svg::render(&inst, &report, &title)?)?;
    }
    if !a.quiet {
        let table = summary::table(&inst, &report, method);
        if to_stdout {
            eprint!("{table}");
        } else {
            print!("{table}");
        }
    }
    Ok(if interrupted {
        interrupt::INTERRUPTED
    } else if report.unassigned.is_empty() {
        0
    } else {
        3
    })
}
