//! `roboroute`: the command line over the roboroute library. Each subcommand is glue: parse the
//! arguments, call the library, write the files, choose the exit code.
//!
//! Exit codes: 0 complete plan (or valid, complete check); 3 plan written (or checked valid)
//! but some sites unassigned; 4 `check` found violations; 1 bad input (the message names the file, the line and what is
//! wrong); 2 usage error; 130 `solve` or `bench` stopped by Ctrl-C (the plan so far, or the rows
//! so far, written).

mod args;
mod bench;
mod check;
mod demo;
mod generate;
mod interrupt;
mod progress;
mod serve;
mod solve;

use clap::{Parser, Subcommand};

/// Route planning for teams of mobile robots: energy-capacitated routes from a depot, crossing-
/// free, on the plane or on a network.
#[derive(Parser)]
#[command(name = "roboroute", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan routes for an instance (`.vrp` or JSON mission); Ctrl-C stops the search and writes
    /// the best plan so far.
    Solve(solve::SolveArgs),
    /// Check a plan (JSON plan or `.sol`) against an instance, recomputing everything.
    Check(check::CheckArgs),
    /// Run the seed paper's Eil22 scenarios on the embedded instance and draw them.
    Demo(demo::DemoArgs),
    /// Plan every `.vrp` under the paths and compare with the best-known costs; Ctrl-C ends it
    /// with the rows of the instances done.
    Bench(bench::BenchArgs),
    /// Write a random mission on a grid map or a warehouse roadmap.
    Generate(generate::GenerateArgs),
    /// Serve the planner over HTTP with a web viewer (loopback by default).
    Serve(serve::ServeArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Solve(a) => solve::run(a),
        Command::Check(a) => check::run(a),
        Command::Demo(a) => demo::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Generate(a) => generate::run(a),
        Command::Serve(a) => serve::run(a),
    };
    match result {
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::exit(1);
        }
    }
}
