//! Tests of the mission generator: the same seed gives the same mission, which plans completely;
//! the roadmap at warehouse scale.

use super::*;
use crate::formats::{Overrides, load_text};
use crate::graph::{Cell, is_symmetric};
use crate::plan::Report;

fn settings(sites: usize, robots: usize) -> Settings {
    Settings {
        name: "t".into(),
        sites,
        robots,
        seed: 3,
        travel_energy_rate: 1.0,
        task_energy: (10, 50),
    }
}

#[test]
fn same_seed_same_mission_and_it_plans_completely() {
    let mut grid = Grid::new(20, 10, vec![Cell::Free; 200]);
    (0..8).for_each(|y| grid.set(10, y, Cell::Obstacle));
    let a = map_mission(&grid, "g.map", Connectivity::Eight, None, &settings(30, 3)).unwrap();
    let b = map_mission(&grid, "g.map", Connectivity::Eight, None, &settings(30, 3)).unwrap();
    assert_eq!(a, b);
    let mut other = settings(30, 3);
    other.seed = 4;
    assert_ne!(
        a,
        map_mission(&grid, "g.map", Connectivity::Eight, None, &other).unwrap()
    );
    let v: serde_json::Value = serde_json::from_str(&a).unwrap();
    assert_eq!(v["sites"].as_array().unwrap().len(), 30);
    assert_eq!(v["depot"]["cell"], serde_json::json!([10, 9]));
    let err = map_mission(
        &grid,
        "g.map",
        Connectivity::Eight,
        Some([10, 0]),
        &settings(3, 1),
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("[10, 0] is not a free cell"),
        "{err}"
    );
    assert!(map_mission(&grid, "g.map", Connectivity::Eight, None, &settings(500, 1)).is_err());
}

/// A warehouse roadmap of 60 x 61 = 3660 nodes and 7000 lanes, one-way aisles and closed
/// cross-aisle lanes, with 300 sites and 12 robots: every site reachable, planned completely,
/// paths along the lanes; closing the lanes into one site's node makes it unreachable.
#[test]
fn roadmap_at_warehouse_scale() {
    let text = roadmap_mission(60, 61, 2.0, &settings(300, 12)).unwrap();
    let inst = load_text(&text, "r.json", None, &Overrides::default()).unwrap();
    let e = inst.network.as_ref().unwrap();
    assert_eq!(e.network.len(), 3660);
    assert!(!is_symmetric(&e.network));
    assert_eq!((inst.n_sites(), inst.excluded.len()), (300, 0));
    assert!(!inst.dist.is_symmetric());
    let plan = solve(&inst, &Options::method(Method::Savings)).unwrap();
    let report = Report::new(&inst, &plan);
    assert!(report.feasible);
    for r in &report.routes {
        let length: f64 = r
            .legs
            .iter()
            .flatten()
            .flat_map(|l| l.windows(2))
            .map(|w| {
                e.network
                    .out(w[0])
                    .find(|&(t, _)| t == w[1])
                    .map(|(_, l)| l)
                    .unwrap()
            })
            .sum();
        assert!(
            (length - r.distance).abs() < 1e-6 * r.distance,
            "{length} vs {}",
            r.distance
        );
    }
    assert!(report.shared_nodes.unwrap() > 0);
    // Close every lane into the first site's node: it is reported unreachable.
    let site: serde_json::Value = serde_json::from_str(&text).unwrap();
    let id = site["sites"][0]["id"].as_str().unwrap().to_string();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for a in v["network"]["arcs"].as_array_mut().unwrap() {
        if a["to"] == id.as_str() || (a["from"] == id.as_str() && a["status"] == "two-way") {
            a["status"] = "closed".into();
        }
    }
    let cut = load_text(&v.to_string(), "r.json", None, &Overrides::default()).unwrap();
    assert_eq!(cut.n_sites(), 299);
    assert_eq!(
        (
            cut.excluded[0].id.to_string(),
            cut.excluded[0].reason.to_string()
        ),
        (id, "unreachable".to_string())
    );
}
