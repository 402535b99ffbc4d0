//! Speed of parsing and of the constructions (`paper`, `sweep`, `savings`, `nested`) on
//! X-n1001-k43 and on Leuven2 (XXL, 4000 sites), and of `sweep`, `savings` and `nested` on
//! Flanders2 (XXL, 30,000 sites). Run: `cargo bench -p roboroute --bench construct`.
//! Needs `shared/data/cvrplib` beside the repository (skips what is missing).

use criterion::{Criterion, criterion_group, criterion_main};
use roboroute::formats::{self, Overrides, vrp};
use roboroute::solve::{Method, Options, solve};
use std::path::{Path, PathBuf};
use std::time::Duration;

fn data(rel: &str) -> Option<PathBuf> {
    let mut dir = Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf();
    loop {
        let p = dir.join("shared/data/cvrplib").join(rel);
        if p.exists() {
            return Some(p);
        }
        if !dir.pop() {
            return None;
        }
    }
}

fn benches(c: &mut Criterion) {
    let all = [
        ("paper", Method::Paper),
        ("sweep", Method::Sweep),
        ("savings", Method::Savings),
        ("nested", Method::Nested),
    ];
    // The paper's method takes tens of seconds on 30,000 sites.
    let large = [all[1], all[2], all[3]];
    for (rel, methods) in [
        ("X/Instances/X-n1001-k43.vrp", &all[..]),
        ("XXL/Instances/Leuven2.vrp", &all[..]),
        ("XXL/Instances/Flanders2.vrp", &large[..]),
    ] {
        let Some(path) = data(rel) else {
            eprintln!("skipping {rel}: shared/data not found");
            continue;
        };
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut g = c.benchmark_group(name.clone());
        g.sample_size(10)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(3));
        g.bench_function("parse", |b| b.iter(|| vrp::parse(&text, &name).unwrap()));
        let inst = formats::load(&path, &Overrides::default()).unwrap();
        for &(label, m) in methods {
            g.bench_function(label, |b| {
                b.iter(|| solve(&inst, &Options::method(m)).unwrap())
            });
        }
        g.finish();
    }
}

criterion_group!(construct, benches);
criterion_main!(construct);
