//! Tests of the conflict phase on small grid maps: every plan of a tiny mission is enumerated,
//! so that the phase can be judged against the best one within its price bound.

use super::*;
use crate::graph::{Cell, Connectivity, Grid};
use crate::model::{Fleet, Id, Node};
use crate::plan::Report;

/// A mission on the grid drawn by `rows` (`.` free, `@` obstacle), depot and sites at `cells`,
/// `robots` robots of at most `max_sites` sites each.
fn mission(rows: &[&str], cells: &[(i64, i64)], robots: usize, max_sites: usize) -> Instance {
    let (w, h) = (rows[0].len(), rows.len());
    let cells_of: Vec<Cell> = rows
        .iter()
        .flat_map(|r| {
            r.chars()
                .map(|c| if c == '.' { Cell::Free } else { Cell::Obstacle })
        })
        .collect();
    let g = Grid::new(w, h, cells_of).network(Connectivity::Four);
    let node_of: Vec<u32> = cells.iter().map(|&(x, y)| g.node(x, y).unwrap()).collect();
    let nodes = node_of
        .iter()
        .enumerate()
        .map(|(i, &v)| Node {
            id: Id::Num(i as u64),
            pos: Some(g.network.pos(v)),
            task_energy: 0.0,
        })
        .collect();
    let robot = |k: usize| Robot {
        max_sites: Some(max_sites),
        ..Robot::new(Id::Num(k as u64 + 1), 1e6, 1.0)
    };
    let fleet = Fleet::fixed((0..robots).map(robot).collect());
    let net = std::sync::Arc::new(g.network);
    crate::formats::mission::on_network("grid".into(), nodes, fleet, net, node_of)
}

/// Every plan of 2 robots: each site to robot 0 or 1, in every order.
fn every_plan(n: usize) -> Vec<Plan> {
    fn orders(sites: &[usize]) -> Vec<Vec<usize>> {
        if sites.is_empty() {
            return vec![Vec::new()];
        }
        let mut out = Vec::new();
        for k in 0..sites.len() {
            let mut rest = sites.to_vec();
            let s = rest.remove(k);
            for mut o in orders(&rest) {
                o.insert(0, s);
                out.push(o);
            }
        }
        out
    }
    let mut out = Vec::new();
    for mask in 0..1u32 << n {
        let (a, b): (Vec<usize>, Vec<usize>) = (1..=n).partition(|&s| mask >> (s - 1) & 1 == 1);
        for oa in orders(&a) {
            for ob in orders(&b) {
                out.push(Plan::from_routes(vec![oa.clone(), ob.clone()]));
            }
        }
    }
    out
}

fn key(inst: &Instance, p: &Plan) -> (usize, usize, f64) {
    let r = Report::new(inst, p);
    (
        r.crossings.unwrap(),
        r.shared_nodes.unwrap(),
        r.total_distance,
    )
}

/// Two aisles (rows 0 and 4) joined by cross-aisles at x = 0, 6 and 12; the depot halfway down
/// the left one. Sites on both aisles and on the right cross-aisle.
const AISLES: [&str; 5] = [
    ".............",
    ".@@@@@.@@@@@.",
    ".@@@@@.@@@@@.",
    ".@@@@@.@@@@@.",
    ".............",
];

/// The shortest plan of `inst` and the best (crossings, shared nodes) within `price` of it,
/// with the least distance that achieves it.
fn by_enumeration(inst: &Instance, price: f64) -> (Plan, (usize, usize, f64), (usize, usize, f64)) {
    let plans: Vec<Plan> = every_plan(inst.n_sites())
        .into_iter()
        .filter(|p| Report::new(inst, p).feasible)
        .collect();
    let keys: Vec<(usize, usize, f64)> = plans.iter().map(|p| key(inst, p)).collect();
    let shortest = keys.iter().map(|k| k.2).fold(f64::INFINITY, f64::min);
    let k0 = keys.iter().position(|k| k.2 == shortest).unwrap();
    let best = keys
        .iter()
        .filter(|k| k.2 <= shortest * (1.0 + price))
        .copied()
        .min_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)).then(a.2.total_cmp(&b.2)))
        .unwrap();
    (plans[k0].clone(), keys[k0], best)
}

/// The phase's plan passes the checker, keeps the price bound and reaches `want`.
fn judge(inst: &Instance, start: &Plan, price: f64, want: (usize, usize, f64)) -> Plan {
    let settings = Settings {
        max_price: price,
        ..Default::default()
    };
    let plan = improve(inst, start, &settings);
    let report = Report::new(inst, &plan);
    let text = crate::formats::plan_json::write(inst, &report, "test");
    let verdict = crate::check::check(inst, &crate::formats::plan_json::read(&text, "p").unwrap());
    assert!(verdict.is_complete(), "{:?}", verdict.violations);
    assert_eq!(
        (verdict.crossings, verdict.shared_nodes),
        (report.crossings, report.shared_nodes)
    );
    let (start_key, got) = (key(inst, start), key(inst, &plan));
    assert!(
        got.2 <= start_key.2 * (1.0 + price) + 1e-9,
        "{got:?} {start_key:?}"
    );
    assert_eq!(got, want, "{plan:?}");
    plan
}

#[test]
fn shared_aisles_are_given_up_for_a_small_price() {
    let cells = [(0, 2), (4, 0), (12, 0), (12, 3), (4, 4), (9, 4)];
    let inst = mission(&AISLES, &cells, 2, 3);
    let (shortest, k0, best) = by_enumeration(&inst, 0.1);
    // The shortest plan sends both robots along the top aisle; apart costs 56 against 52.
    assert_eq!(k0, (0, 16, 52.0));
    assert_eq!(best, (0, 0, 56.0));
    judge(&inst, &shortest, 0.1, best);
    // Without a price nothing is given.
    let same = judge(&inst, &shortest, 0.0, by_enumeration(&inst, 0.0).2);
    assert_eq!(key(&inst, &same).2, 52.0);
}

/// Three aisles (rows 0, 2 and 4) joined at x = 0, 6 and 12.
const LADDER: [&str; 5] = [
    ".............",
    ".@@@@@.@@@@@.",
    ".............",
    ".@@@@@.@@@@@.",
    ".............",
];

#[test]
fn crossing_paths_are_untangled_for_a_small_price() {
    let cells = [(0, 2), (12, 1), (10, 2), (3, 4), (7, 0), (3, 0)];
    let inst = mission(&LADDER, &cells, 2, 3);
    let (shortest, k0, best) = by_enumeration(&inst, 0.1);
    // A shortest plan crosses twice; one as short does not, which distance alone cannot tell.
    assert_eq!((k0.0, k0.2), (2, 48.0));
    assert_eq!(best, (0, 0, 48.0));
    judge(&inst, &shortest, 0.1, best);
}

#[test]
fn off_a_network_the_plan_is_returned() {
    let text = r#"{"depot": {"id": 0, "x": 0, "y": 0},
      "sites": [{"id": 1, "x": 3, "y": 4}, {"id": 2, "x": -3, "y": 4}],
      "robots": [{"capacity": 100}, {"capacity": 100}]}"#;
    let inst = crate::formats::load_text(text, "m.json", None, &Default::default()).unwrap();
    let plan = Plan::from_routes(vec![vec![1], vec![2]]);
    assert_eq!(improve(&inst, &plan, &Default::default()), plan);
}

#[test]
fn kicks_repeat_for_a_seed() {
    let cells = [
        (0, 2),
        (12, 1),
        (10, 2),
        (3, 4),
        (7, 0),
        (3, 0),
        (9, 4),
        (6, 3),
    ];
    let inst = mission(&LADDER, &cells, 3, 3);
    let start = Plan::from_routes(vec![vec![1, 3, 5], vec![2, 4], vec![6, 7]]);
    let settings = Settings {
        max_price: 0.2,
        kicks: 30,
        seed: 9,
        ..Default::default()
    };
    let a = improve(&inst, &start, &settings);
    assert_eq!(improve(&inst, &start, &settings), a);
    let (before, after) = (key(&inst, &start), key(&inst, &a));
    assert!(
        (after.0, after.1) < (before.0, before.1),
        "{before:?} {after:?}"
    );
    assert!(Report::new(&inst, &a).feasible);
}

#[test]
fn kicks_leave_unassigned_sites_alone() {
    // The one-way aisles with a site no robot can serve and three sites per robot: the conflict
    // phase kicks from sites whose neighbours are on no route (an index out of bounds before).
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/network-aisles.json"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let text = text.replace(
        r#"{"id": "n21", "task_energy": 30}"#,
        r#"{"id": "n21", "task_energy": 4294967297}"#,
    );
    let o = crate::formats::Overrides {
        max_sites: Some(3),
        reserve: Some(3.0),
        ..Default::default()
    };
    let inst = crate::formats::load_text(&text, "aisles.json", None, &o).unwrap();
    for seed in 1..6 {
        let opts = crate::solve::Options {
            iterations: Some(30),
            seed,
            ..crate::solve::Options::method(crate::solve::Method::Best)
        };
        let plan = crate::solve::solve(&inst, &opts).unwrap();
        let r = Report::new(&inst, &plan);
        // The island, the site of too much energy, and one site beyond 2 robots x 3 sites.
        assert_eq!(r.unassigned.len(), 3, "{:?}", r.unassigned);
        assert!(r.routes.iter().all(|k| k.sites.len() <= 3));
    }
}
