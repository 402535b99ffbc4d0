//! Speed of planning on grid maps: the distance matrix between the depot and 1000 random sites
//! on `maps/warehouse-20-40-10-2-2.map` (about 38k free cells, one Dijkstra per terminal on all
//! cores), one single-source search with the FIFO queues, with the radix heap and with the
//! binary-heap `dijkstra`, and
//! the expansion of a 1000-site plan's legs (`plan::Report`). Run:
//! `cargo bench -p roboroute --bench maps`.

use criterion::{Criterion, criterion_group, criterion_main};
use roboroute::formats::grid_map;
use roboroute::generate::SplitMix64;
use roboroute::graph::{Connectivity, Search, dijkstra, distance_matrix};
use roboroute::model::{Fleet, Id, Node, Robot};
use roboroute::plan::Report;
use roboroute::solve::{Method, Options, solve};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

fn map(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../maps")
        .join(name)
}

fn benches(c: &mut Criterion) {
    let grid = grid_map::load(&map("warehouse-20-40-10-2-2.map")).unwrap();
    let g = grid.network(Connectivity::Eight);
    let net = &g.network;
    let mut rng = SplitMix64::new(7);
    let terminals: Vec<u32> = (0..1001).map(|_| rng.below(net.len()) as u32).collect();
    let mut group = c.benchmark_group("warehouse-2");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    group.bench_function("matrix-1000-sites", |b| {
        b.iter(|| distance_matrix(net, &terminals))
    });
    let mut search = Search::new(net);
    let mut heap = Search::with_heap(net);
    group.bench_function("one-search-radix-heap", |b| {
        b.iter(|| heap.run(net, terminals[0], |_| false))
    });
    group.bench_function("one-search-fifo-queues", |b| {
        b.iter(|| search.run(net, terminals[0], |_| false))
    });
    group.bench_function("one-search-binary-heap", |b| {
        b.iter(|| dijkstra(net, terminals[0], None))
    });
    let mut nodes = vec![Node {
        id: Id::Num(0),
        pos: Some(net.pos(terminals[0])),
        task_energy: 0.0,
    }];
    nodes.extend(terminals[1..].iter().enumerate().map(|(k, &v)| Node {
        id: Id::Num(k as u64 + 1),
        pos: Some(net.pos(v)),
        task_energy: 1.0,
    }));
    let fleet = Fleet::fixed(vec![Robot::new(Id::Num(1), 5000.0, 1.0); 20]);
    let inst = roboroute::formats::mission::on_network(
        "w2".into(),
        nodes,
        fleet,
        Arc::new(net.clone()),
        terminals.clone(),
    );
    let plan = solve(&inst, &Options::method(Method::Savings)).unwrap();
    group.bench_function("report-legs-1000-sites", |b| {
        b.iter(|| Report::new(&inst, &plan))
    });
    group.finish();
}

criterion_group!(maps, benches);
criterion_main!(maps);
