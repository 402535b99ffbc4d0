//! Tests of the mission loader's checks on robots.

use crate::formats::{Overrides, load_text};

/// A mission of two sites with the robots `robots` (a JSON array's items).
fn mission(robots: &str) -> String {
    format!(
        r#"{{"depot": {{"id": "d", "x": 0, "y": 0}},
            "sites": [{{"id": "a", "x": 3, "y": 4, "task_energy": 1}},
                      {{"id": "b", "x": -3, "y": 4, "task_energy": 1}}],
            "robots": [{robots}]}}"#
    )
}

#[test]
fn two_robots_may_not_share_an_id() {
    for (robots, what) in [
        // Given twice (a fuzzed mission: the paper's method then planned two routes for `r1`,
        // which the checker refused).
        (
            r#"{"id": "r1", "capacity": 9}, {"id": "r1", "capacity": 9}"#,
            "robots[1].id: robot `r1` is also robots[0]",
        ),
        // Made for a count, then given.
        (
            r#"{"id": "r", "capacity": 9, "count": 2}, {"id": "r-2", "capacity": 9}"#,
            "robots[1].id: robot `r-2` is also robots[0]",
        ),
        // Numbered for a robot without an id, then given as a number.
        (
            r#"{"capacity": 9}, {"id": 1, "capacity": 9}"#,
            "robots[1].id: robot `1` is also robots[0]",
        ),
    ] {
        let e = load_text(&mission(robots), "m.json", None, &Overrides::default()).unwrap_err();
        assert!(e.to_string().contains(what), "{e}");
    }
    let ok =
        r#"{"id": "r", "capacity": 9, "count": 2}, {"id": "r-3", "capacity": 9}, {"capacity": 9}"#;
    let inst = load_text(&mission(ok), "m.json", None, &Overrides::default()).unwrap();
    assert_eq!(inst.fleet.size(), Some(4));
}
