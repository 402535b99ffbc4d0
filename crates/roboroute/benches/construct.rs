//! Speed of parsing and of the constructions (`paper`, `sweep`, `savings`, `nested`) on
//! X-n1001-k43 and on Leuven2 (XXL, 4000 sites), and of `sweep`, `savings` and `nested` on
//! Flanders2 (XXL, 30,000 sites); and of counting the crossings of the nested plans of Ghent1,
//! Flanders2 and 60,000 random sites around a central depot (thousands of legs by the depot).
//! Run: `cargo bench -p roboroute --bench construct`. Needs `shared/data/cvrplib` beside the
//! repository (skips what is missing).

use criterion::{Criterion, criterion_group, criterion_main};
use roboroute::formats::{self, Overrides, vrp};
use roboroute::geometry::count_crossings;
use roboroute::model::Instance;
use roboroute::plan::route_lines;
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

/// 60,000 sites at pseudo-random places of a square, the depot in the middle, capacity for
/// about ten sites a route: crossing-free plans of thousands of routes.
fn random_sites() -> String {
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x >> 44
    };
    let n = 60_000;
    let mut t = format!(
        "NAME : R60000\nTYPE : CVRP\nDIMENSION : {}\nEDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 100\n\
         NODE_COORD_SECTION\n1 500000 500000\n",
        n + 1
    );
    (2..=n + 1).for_each(|i| t += &format!("{i} {} {}\n", next() % 1_000_000, next() % 1_000_000));
    t += "DEMAND_SECTION\n1 0\n";
    (2..=n + 1).for_each(|i| t += &format!("{i} {}\n", 1 + next() % 19));
    t + "DEPOT_SECTION\n1\n-1\nEOF\n"
}

fn crossings(c: &mut Criterion) {
    let mut instances: Vec<Instance> = ["XXL/Instances/Ghent1.vrp", "XXL/Instances/Flanders2.vrp"]
        .iter()
        .filter_map(|rel| data(rel))
        .map(|p| formats::load(&p, &Overrides::default()).unwrap())
        .collect();
    let random = formats::load_text(&random_sites(), "R60000.vrp", None, &Overrides::default());
    instances.push(random.unwrap());
    let mut g = c.benchmark_group("count_crossings");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for inst in &instances {
        let plan = solve(inst, &Options::method(Method::Nested)).unwrap();
        let (depot, lines) =
            route_lines(inst, plan.routes.iter().map(|r| r.sites.as_slice())).expect("positions");
        eprintln!(
            "{}: nested plan of {} routes, {} crossings",
            inst.name,
            lines.len(),
            count_crossings(depot, &lines)
        );
        g.bench_function(&inst.name, |b| b.iter(|| count_crossings(depot, &lines)));
    }
    g.finish();
}

criterion_group!(construct, benches, crossings);
criterion_main!(construct);
