//! Speed of the improvement search: one local search from a random giant tour to a local
//! optimum on X-n101-k25 and X-n1001-k43 (granular neighbourhoods, SWAP*), and the rate of
//! evaluated moves, printed once per instance; one local search under the crossing guard from a
//! crossing-free start on X-n401-k29 and X-n1001-k43. X-n1001-k43 is measured twice: numbered
//! as CVRPLIB gives it, and along a Hilbert curve (`solve::locality_order`), as `solve`
//! numbers the sites of instances that large. Run with `cargo bench -p roboroute --bench search`.

use criterion::{Criterion, criterion_group, criterion_main};
use roboroute::formats::{self, Overrides};
use roboroute::search::LocalSearchBench;
use roboroute::solve::locality_order;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn cvrplib() -> Option<PathBuf> {
    let mut d = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    loop {
        if d.join("shared/data/cvrplib").is_dir() {
            return Some(d.join("shared/data/cvrplib"));
        }
        if !d.pop() {
            return None;
        }
    }
}

/// The search data of X instance `name`; with a name ending in `@curve`, of that instance with
/// its sites numbered along a Hilbert curve.
fn prepare(lib: &Path, name: &str) -> LocalSearchBench {
    let (file, curve) = match name.strip_suffix("@curve") {
        Some(file) => (file, true),
        None => (name, false),
    };
    let path = lib.join("X/Instances").join(format!("{file}.vrp"));
    let mut inst = formats::load(&path, &Overrides::default()).expect("instance");
    if curve {
        let mut order: Vec<usize> = (0..inst.nodes.len()).collect();
        locality_order(&inst, &mut order);
        inst = inst.subset(&order, &[]);
    }
    LocalSearchBench::new(&inst)
}

fn local_search(c: &mut Criterion) {
    let Some(lib) = cvrplib() else {
        eprintln!("shared/data/cvrplib not found: nothing to measure");
        return;
    };
    let mut group = c.benchmark_group("local_search");
    group.sample_size(10);
    for name in ["X-n101-k25", "X-n1001-k43", "X-n1001-k43@curve"] {
        let bench = prepare(&lib, name);
        // Moves per second over a few runs, for the record.
        let t = Instant::now();
        let mut evaluated = 0;
        for seed in 0..3 {
            evaluated += bench.run(seed).evaluated;
        }
        let rate = evaluated as f64 / t.elapsed().as_secs_f64();
        eprintln!(
            "{name}: {:.2} M neighbour pairs evaluated per second (each pair tries up to 9 moves)",
            rate / 1e6
        );
        let mut seed = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                bench.run(seed)
            })
        });
    }
    group.finish();
}

/// The local search under the crossing guard from a crossing-free start (`--crossings avoid`).
fn guarded_local_search(c: &mut Criterion) {
    let Some(lib) = cvrplib() else {
        return;
    };
    let mut group = c.benchmark_group("guarded_local_search");
    group.sample_size(10);
    for name in ["X-n401-k29", "X-n1001-k43", "X-n1001-k43@curve"] {
        let bench = prepare(&lib, name);
        let mut seed = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                bench.run_guarded(seed)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, local_search, guarded_local_search);
criterion_main!(benches);
