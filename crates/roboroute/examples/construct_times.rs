//! Prints the time of each construction on the instances given: a quick look before the
//! criterion benchmark. `cargo run --release -p roboroute --example construct_times -- FILE...`

use roboroute::formats::{self, Overrides};
use roboroute::plan::Report;
use roboroute::solve::{Method, Options, solve};
use std::time::Instant;

fn main() {
    for f in std::env::args().skip(1) {
        let t = Instant::now();
        let inst = formats::load(std::path::Path::new(&f), &Overrides::default()).expect("loads");
        println!(
            "{f}: {} sites, load {:.3} s",
            inst.n_sites(),
            t.elapsed().as_secs_f64()
        );
        for m in [Method::Paper, Method::Sweep, Method::Savings] {
            let t = Instant::now();
            let plan = solve(&inst, &Options::method(m)).expect("plans");
            let s = t.elapsed().as_secs_f64();
            let r = Report::new(&inst, &plan);
            println!(
                "  {m:?}: {s:.3} s, distance {:.0}, routes {}, crossings {:?}, unassigned {}",
                r.total_distance,
                r.routes.len(),
                r.crossings,
                r.unassigned.len()
            );
        }
    }
}
