//! Hand-computed plans where each robot limit binds (the seed paper's closing remark: site
//! counts and tour lengths are limits "easily solved by the proposed method"). Three sites at
//! distance 10 from the depot at 0, 90 and 180 degrees, task energy 1 each:
//! the tour over all three is 10 + 2 * 10 sqrt 2 + 10 = 48.284, over the first two 34.142.

use crate::formats::{Overrides, load_text};
use crate::model::Instance;
use crate::plan::Report;
use crate::solve::{Method, Options, solve};

const SQRT2: f64 = std::f64::consts::SQRT_2;

fn mission(robots: &str) -> Instance {
    let text = format!(
        r#"{{"depot": {{"id": "d", "x": 0, "y": 0}},
            "sites": [{{"id": "a", "x": 10, "y": 0, "task_energy": 1}},
                      {{"id": "b", "x": 0, "y": 10, "task_energy": 1}},
                      {{"id": "c", "x": -10, "y": 0, "task_energy": 1}}],
            "robots": {robots}}}"#
    );
    load_text(&text, "limits.json", None, &Overrides::default()).unwrap()
}

fn routes(inst: &Instance, m: Method) -> (Vec<String>, Report) {
    let r = Report::new(inst, &solve(inst, &Options::method(m)).unwrap());
    let names = (0..r.routes.len())
        .map(|k| {
            r.site_ids(inst, k)
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join("")
        })
        .collect();
    (names, r)
}

#[test]
fn without_limits_one_robot_takes_all() {
    let inst = mission(r#"[{"capacity": 1000, "count": 3}]"#);
    let (names, r) = routes(&inst, Method::Paper);
    assert_eq!(names, ["abc"]);
    assert!((r.total_distance - (20.0 + 20.0 * SQRT2)).abs() < 1e-9);
}

#[test]
fn max_sites_closes_the_robot() {
    let inst = mission(r#"[{"capacity": 1000, "count": 3, "max_sites": 2}]"#);
    let (names, r) = routes(&inst, Method::Paper);
    assert_eq!(names, ["ab", "c"]);
    assert!((r.total_distance - (20.0 + 10.0 * SQRT2 + 20.0)).abs() < 1e-9);
    for m in [Method::Sweep, Method::Savings] {
        let (names, _) = routes(&inst, m);
        assert!(
            names.iter().all(|n| n.len() <= 2) && names.len() == 2,
            "{m:?}: {names:?}"
        );
    }
}

#[test]
fn max_distance_closes_the_robot() {
    // 34.142 <= 35 < 48.284: the first robot takes a and b.
    let inst = mission(r#"[{"capacity": 1000, "count": 3, "max_distance": 35}]"#);
    assert_eq!(routes(&inst, Method::Paper).0, ["ab", "c"]);
    // 20 <= 30 < 34.142: every site alone.
    let inst = mission(r#"[{"capacity": 1000, "count": 3, "max_distance": 30}]"#);
    let (names, r) = routes(&inst, Method::Paper);
    assert_eq!(names, ["a", "b", "c"]);
    assert_eq!(r.total_distance, 60.0);
    for m in [Method::Sweep, Method::Savings] {
        let (_, r) = routes(&inst, m);
        assert_eq!(r.total_distance, 60.0, "{m:?}");
    }
}

#[test]
fn per_robot_travel_energy_rate() {
    // alpha 2: 3 + 2 * 48.284 = 99.57 < 100, one robot serves all.
    let inst = mission(
        r#"[{"capacity": 100, "travel_energy_rate": 2}, {"capacity": 100, "travel_energy_rate": 0}]"#,
    );
    assert_eq!(routes(&inst, Method::Paper).0, ["abc"]);
    // alpha 2.1: 3 + 2.1 * 48.284 = 104.4 > 100; the free robot takes c.
    let inst = mission(
        r#"[{"capacity": 100, "travel_energy_rate": 2.1}, {"capacity": 100, "travel_energy_rate": 0}]"#,
    );
    let (names, r) = routes(&inst, Method::Paper);
    assert_eq!(names, ["ab", "c"]);
    let want = 2.0 + 2.1 * (20.0 + 10.0 * SQRT2) + 1.0;
    assert!(
        (r.total_energy - want).abs() < 1e-9,
        "{} vs {want}",
        r.total_energy
    );
}

#[test]
fn reserve_lowers_the_usable_energy() {
    // 99.57 fits 100 but not 100 - 1.
    let inst =
        mission(r#"[{"capacity": 100, "travel_energy_rate": 2, "reserve": 1}, {"capacity": 100}]"#);
    assert_eq!(routes(&inst, Method::Paper).0, ["ab", "c"]);
}

#[test]
fn a_site_beyond_half_the_max_distance_is_unassigned_naming_the_limit() {
    let inst = mission(r#"[{"capacity": 1000, "max_distance": 19}]"#);
    for m in [Method::Paper, Method::Sweep, Method::Savings] {
        let (_, r) = routes(&inst, m);
        assert_eq!(r.unassigned.len(), 3, "{m:?}");
        assert!(
            r.unassigned[0].reason.to_string().contains("max_distance"),
            "{m:?}"
        );
    }
}
