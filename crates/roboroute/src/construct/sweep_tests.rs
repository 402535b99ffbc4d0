use crate::formats::{Overrides, load_text};
use crate::plan::Report;
use crate::solve::{Method, Options, solve};

#[test]
fn far_sites_rank_the_trials_without_a_panic() {
    // One coordinate of 4294967297: the trials' energies differ by less than the tolerance
    // of `better`, which made its ranking no total order (a panic of the sort).
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures"));
    let text = std::fs::read_to_string(dir.join("E-n22-k4.vrp")).unwrap();
    let text = text.replace("\n5 128 252\n", "\n5 128 4294967297\n");
    assert!(text.contains("4294967297"));
    let inst = load_text(&text, "far.vrp", None, &Overrides::default()).unwrap();
    let plan = solve(&inst, &Options::method(Method::Sweep)).unwrap();
    let r = Report::new(&inst, &plan);
    assert!(r.feasible && r.unassigned.is_empty());
}

#[test]
fn clusters_do_not_share_a_ray_from_the_depot() {
    // Five sites on each of twelve rays from the depot (integer coordinates, as in many
    // CVRPLIB instances), seven sites per robot: most clusters would end inside a ray.
    let rays = [
        (1, 0),
        (2, 1),
        (1, 1),
        (1, 2),
        (0, 1),
        (-1, 2),
        (-1, 1),
        (-2, -1),
        (-1, -1),
        (0, -1),
        (1, -1),
        (2, -1),
    ];
    let mut sites = Vec::new();
    for (r, (dx, dy)) in rays.iter().enumerate() {
        for k in 1..=5 {
            let (x, y) = (dx * k * 3, dy * k * 3);
            sites.push(format!(
                r#"{{"id": "r{r}k{k}", "x": {x}, "y": {y}, "task_energy": 1}}"#
            ));
        }
    }
    let text = format!(
        r#"{{"depot": {{"id": "d", "x": 0, "y": 0}}, "sites": [{}],
            "robots": [{{"capacity": 100, "max_sites": 7, "count": 20}}]}}"#,
        sites.join(",")
    );
    let inst = load_text(&text, "rays.json", None, &Overrides::default()).unwrap();
    let r = Report::new(
        &inst,
        &solve(&inst, &Options::method(Method::Sweep)).unwrap(),
    );
    assert!(r.feasible && r.unassigned.is_empty());
    assert_eq!(r.crossings, Some(0));
    for k in 0..r.routes.len() {
        let ids: Vec<String> = r.site_ids(&inst, k).map(|i| i.to_string()).collect();
        for ray in 0..rays.len() {
            let on = ids
                .iter()
                .filter(|i| i.starts_with(&format!("r{ray}k")))
                .count();
            assert!(
                on == 0 || on == 5,
                "route {k} has {on} sites of ray {ray}: {ids:?}"
            );
        }
    }
}

/// `count` sites that span `angles` (radians) around a depot at the origin, at radii spread
/// over `radii`, as JSON sites with ids `prefix0..`.
fn fan(prefix: &str, angles: (f64, f64), radii: (f64, f64), count: usize) -> Vec<String> {
    (0..count)
        .map(|k| {
            let a = angles.0 + (angles.1 - angles.0) * k as f64 / count as f64;
            let r = radii.0 + (radii.1 - radii.0) * ((k * 7) % 11) as f64 / 10.0;
            let (x, y) = ((r * a.cos()).round(), (r * a.sin()).round());
            format!(r#"{{"id": "{prefix}{k}", "x": {x}, "y": {y}, "task_energy": 1}}"#)
        })
        .collect()
}

/// The sites lie on one side of the depot (as on Ghent2, whose depot is off-centre), with an
/// empty sector of about 160 degrees: a cluster across it spans more than half a turn, and its
/// route crosses the routes of the wedges between its ends. Every cluster spans less than half
/// a turn, so no two routes cross (the sweep whose clusters could span more gave 18 crossings
/// here, and 220 on Ghent2).
#[test]
fn clusters_span_less_than_half_a_turn_so_that_no_routes_cross() {
    let mut sites = fan("a", (-0.6, -0.35), (100.0, 1000.0), 30);
    sites.extend(fan("m", (0.0, 2.2), (20.0, 1000.0), 300));
    sites.extend(fan("b", (2.3, 2.45), (50.0, 300.0), 6));
    let text = format!(
        r#"{{"depot": {{"id": "d", "x": 0, "y": 0}}, "sites": [{}],
            "robots": [{{"capacity": 1000, "max_sites": 36, "count": 100}}]}}"#,
        sites.join(",")
    );
    let inst = load_text(&text, "side.json", None, &Overrides::default()).unwrap();
    let r = Report::new(&inst, &super::sweep(&inst));
    assert!(r.feasible && r.unassigned.is_empty());
    assert_eq!(r.crossings, Some(0));
}

/// E-n33-k4's clusters within half a turn cross nothing (the clusters of any span gave four
/// crossings); with the fleet of its name they leave a site unserved, so there the clusters of
/// any span, which serve every site, are the plan.
#[test]
fn a_fleet_that_half_turn_clusters_leave_short_serves_every_site() {
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures"));
    let text = std::fs::read_to_string(dir.join("E-n33-k4.vrp")).unwrap();
    let unlimited = load_text(&text, "E-n33-k4.vrp", None, &Overrides::default()).unwrap();
    let r = Report::new(&unlimited, &super::sweep(&unlimited));
    assert!(r.feasible && r.unassigned.is_empty());
    assert_eq!(r.crossings, Some(0));
    let four = Overrides {
        robots: Some(4),
        ..Overrides::default()
    };
    let inst = load_text(&text, "E-n33-k4.vrp", None, &four).unwrap();
    let r = Report::new(&inst, &super::sweep(&inst));
    assert!(r.unassigned.is_empty(), "{:?}", r.unassigned);
    assert!(r.routes.len() <= 4);
}

/// P-n55-k15: three sites on one ray from the depot need more than a robot (73 units of
/// demand against 70), so one cluster is the ray's two inner sites alone and the next holds
/// the outer one. Its tour reached the depot along the ray, over the inner route (3
/// crossings); now that site lies between two of its route's sites.
#[test]
fn a_ray_split_between_two_routes_is_not_driven_twice() {
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures"));
    let text = std::fs::read_to_string(dir.join("P-n55-k15.vrp")).unwrap();
    for robots in [None, Some(15)] {
        let o = Overrides {
            robots,
            ..Overrides::default()
        };
        let inst = load_text(&text, "P-n55-k15.vrp", None, &o).unwrap();
        let r = Report::new(&inst, &super::sweep(&inst));
        // With the fleet of its name five sites stay unserved, as before.
        assert_eq!(r.unassigned.len(), if robots.is_some() { 5 } else { 0 });
        assert!(r.routes.len() <= robots.unwrap_or(usize::MAX));
        assert_eq!(r.crossings, Some(0), "{robots:?}");
    }
}

/// The outer site of a shared ray moves off the depot's leg, to its cheapest place between
/// two sites of its route; a route with no such place, or whose limits it would break, keeps
/// its tour.
#[test]
fn an_outer_site_of_a_shared_ray_leaves_the_depot_leg() {
    let sites = [
        (10, 0),
        (20, 0),
        (30, 0),
        (25, 10),
        (20, 20),
        (2, 0),
        (0, 30),
    ]
    .iter()
    .enumerate()
    .map(|(i, (x, y))| {
        format!(
            r#"{{"id": {}, "x": {x}, "y": {y}, "task_energy": 1}}"#,
            i + 1
        )
    })
    .collect::<Vec<_>>();
    for (capacity, moved) in [(1000, true), (90, false)] {
        let text = format!(
            r#"{{"depot": {{"id": 0, "x": 0, "y": 0}}, "sites": [{}],
                "travel_energy_rate": 1, "robots": [{{"capacity": {capacity}, "count": 3}}]}}"#,
            sites.join(",")
        );
        let inst = load_text(&text, "ray.json", None, &Overrides::default()).unwrap();
        let route = |robot, sites: &[usize]| crate::plan::Route {
            robot,
            sites: sites.to_vec(),
        };
        // Site 7 is alone on its ray: its leg to the depot crosses nothing.
        let mut plan = crate::plan::Plan {
            routes: vec![route(0, &[6, 1, 2]), route(1, &[3, 4, 5]), route(2, &[7])],
            unassigned: Vec::new(),
        };
        let angle: Vec<f64> = inst
            .nodes
            .iter()
            .map(|n| f64::atan2(n.pos.unwrap().y, n.pos.unwrap().x))
            .collect();
        let order = super::super::paper::sweep_order(&inst);
        let rays = super::super::sweep_rays::rays(&order, &angle);
        assert_eq!(rays, vec![vec![6, 1, 2, 3]]);
        let before = Report::new(&inst, &plan).crossings.unwrap();
        assert!(before > 0);
        super::super::sweep_rays::clear_shared_rays(&inst, &rays, &mut plan);
        let r = Report::new(&inst, &plan);
        if moved {
            assert_eq!(plan.routes[1].sites, vec![4, 3, 5]);
            assert_eq!(r.crossings, Some(0));
        } else {
            assert_eq!(plan.routes[1].sites, vec![3, 4, 5]);
            assert_eq!(r.crossings, Some(before));
        }
        assert!(r.feasible);
    }
}
