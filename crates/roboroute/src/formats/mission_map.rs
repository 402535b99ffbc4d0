//! Missions on a grid map (the `map` field of the JSON mission, `docs/mission-format.md`): the
//! MovingAI map file, 8- or 4-connectivity, cells the mission blocks, and the depot and the sites
//! given as cells `[x, y]` (column, row from the top, as in the file). Distances are shortest
//! paths on the free cells (seed paper, Section 2), computed by [`super::mission::on_network`].
//!
//! A depot or site outside the map or on an obstacle is an error that names it; a site on a
//! blocked cell, or cut off from the depot by blocked cells, is reported unassigned as
//! `unreachable` and the rest is still planned.

use super::grid_map;
use super::mission::{Mission, on_network};
use crate::error::{Error, Result};
use crate::graph::{Cell, Connectivity, Grid};
use crate::model::{Excluded, Fleet, Id, Instance, Node, Reason};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::Arc as Shared;

/// The `map` field of a mission.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    /// The MovingAI `.map` file, relative to the mission file's directory (or absolute).
    pub file: String,
    /// 8 (default: diagonals at cost sqrt 2, no corner cutting) or 4.
    pub connectivity: Option<u32>,
    /// Cells closed for this mission, as `[x, y]`.
    #[serde(default)]
    pub blocked: Vec<[i64; 2]>,
}

impl MapSpec {
    /// The map file's path, resolved against `dir` (the mission file's directory).
    pub fn path(&self, dir: Option<&Path>) -> PathBuf {
        let p = Path::new(&self.file);
        match dir {
            Some(d) if p.is_relative() => d.join(p),
            _ => p.to_path_buf(),
        }
    }

    /// The grid with the blocked cells closed; errors name the field.
    pub fn grid(&self, file: &str, dir: Option<&Path>) -> Result<Grid> {
        let mut grid = grid_map::load(&self.path(dir))?;
        for (k, &[x, y]) in self.blocked.iter().enumerate() {
            match grid.get(x, y) {
                None => {
                    return Err(Error::input(
                        file,
                        format!("map.blocked[{k}]: cell [{x}, {y}] is {}", outside(&grid)),
                    ));
                }
                Some(Cell::Free) => grid.set(x as usize, y as usize, Cell::Blocked),
                Some(_) => {}
            }
        }
        Ok(grid)
    }

    /// The connectivity asked for.
    pub fn connectivity(&self, file: &str) -> Result<Connectivity> {
        match self.connectivity.unwrap_or(8) {
            8 => Ok(Connectivity::Eight),
            4 => Ok(Connectivity::Four),
            c => Err(Error::input(
                file,
                format!("map.connectivity: {c} is not 4 or 8"),
            )),
        }
    }
}

fn outside(grid: &Grid) -> String {
    format!(
        "outside the map (x in 0..{}, y in 0..{})",
        grid.width(),
        grid.height()
    )
}

/// Builds the instance of `mission` on its map: `name` and `fleet` are already made.
pub(super) fn instance(
    mission: &Mission,
    spec: &MapSpec,
    file: &str,
    dir: Option<&Path>,
    name: String,
    fleet: Fleet,
) -> Result<Instance> {
    if mission.network.is_some() {
        return Err(Error::input(
            file,
            "map: a mission has either a map or a network, not both",
        ));
    }
    let grid = spec.grid(file, dir)?;
    let g = grid.network(spec.connectivity(file)?);
    // The cell of a place: `Some(node)` on a free cell, `None` on a blocked one.
    let locate = |what: &str, cell: Option<[i64; 2]>, xy: bool| -> Result<Option<u32>> {
        let Some([x, y]) = cell else {
            let hint = if xy {
                " (x and y are for missions without a map)"
            } else {
                ""
            };
            return Err(Error::input(
                file,
                format!("{what}: a mission on a map gives each place as \"cell\": [x, y]{hint}"),
            ));
        };
        match grid.get(x, y) {
            None => Err(Error::input(
                file,
                format!("{what}.cell: [{x}, {y}] is {}", outside(&grid)),
            )),
            Some(Cell::Obstacle) => Err(Error::input(
                file,
                format!("{what}.cell: [{x}, {y}] is an obstacle of the map"),
            )),
            Some(Cell::Blocked) => Ok(None),
            Some(Cell::Free) => Ok(g.node(x, y)),
        }
    };
    let d = &mission.depot;
    let depot = locate("depot", d.cell, d.x.is_some() || d.y.is_some())?.ok_or_else(|| {
        Error::input(
            file,
            "depot.cell: the depot's cell is blocked (map.blocked)",
        )
    })?;
    let at = |v: u32| Some(g.network.pos(v));
    let mut nodes = vec![Node {
        id: Id::from(&d.id),
        pos: at(depot),
        task_energy: 0.0,
    }];
    let mut node_of = vec![depot];
    let mut blocked = Vec::new();
    for (k, s) in mission.sites.iter().enumerate() {
        let id = Id::from(&s.id);
        let what = format!("sites[{k}]");
        match locate(&what, s.cell, s.x.is_some() || s.y.is_some())? {
            Some(v) => {
                node_of.push(v);
                nodes.push(Node {
                    id,
                    pos: at(v),
                    task_energy: s.task_energy,
                });
            }
            None => blocked.push(Excluded {
                id,
                reason: Reason::Unreachable,
            }),
        }
    }
    let mut inst = on_network(name, nodes, fleet, Shared::new(g.network), node_of);
    inst.excluded.extend(blocked);
    if let Some(e) = inst.network.as_mut() {
        e.grid = Some(Shared::new(grid));
    }
    Ok(inst)
}

#[cfg(test)]
mod tests {
    use crate::formats::{Overrides, load_text};
    use crate::model::{Id, Instance};
    use crate::plan::{Plan, Report};
    use std::path::Path;

    fn fixtures() -> &'static Path {
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures"))
    }

    /// A mission on `aisles.map` (12 x 7: three open rows 0, 3, 6 joined by columns 0, 5, 11)
    /// with `extra` map fields and the given sites.
    fn mission(extra: &str, sites: &str) -> String {
        format!(
            r#"{{"map": {{"file": "aisles.map"{extra}}},
              "depot": {{"id": "D", "cell": [0, 0]}},
              "sites": [{sites}],
              "robots": [{{"id": "r", "count": 2, "capacity": 1000}}]}}"#
        )
    }

    fn load(text: &str) -> crate::Result<Instance> {
        load_text(text, "m.json", Some(fixtures()), &Overrides::default())
    }

    fn err(text: &str) -> String {
        load(text).unwrap_err().to_string()
    }

    const SITES: &str = r#"{"id": "a", "cell": [11, 6], "task_energy": 1},
                           {"id": "b", "cell": [5, 2], "task_energy": 1},
                           {"id": "c", "cell": [3, 3], "task_energy": 1}"#;

    #[test]
    fn octile_distances_on_the_map_and_cell_ids_in_paths() {
        let inst = load(&mission("", SITES)).unwrap();
        assert_eq!(inst.n_sites(), 3);
        // D (0,0) -> c (3,3): down column 0 and along row 3; the diagonal (0,2) -> (1,3) would
        // cut the corner of the obstacle (1,2).
        assert_eq!(inst.d(0, 3), 6.0);
        // D -> b (5,2): along row 0 and down column 5 (again no diagonal past (4,1)).
        assert_eq!(inst.d(0, 2), 7.0);
        // D -> a (11,6): the corridors are one cell wide, so no diagonal step anywhere.
        assert_eq!(inst.d(0, 1), 17.0);
        let e = inst.network.as_ref().unwrap();
        assert_eq!(e.network.id(e.node_of[1]), &Id::Name("11,6".into()));
        assert!(e.grid.is_some());
        let four = load(&mission(r#", "connectivity": 4"#, SITES)).unwrap();
        assert_eq!(four.d(0, 3), 6.0);
        assert_eq!(four.d(0, 1), 17.0);
    }

    #[test]
    fn places_off_the_map_or_on_obstacles_are_errors_that_name_them() {
        let bad = |cell: &str| mission("", &format!(r#"{{"id": "a", "cell": {cell}}}"#));
        assert_eq!(
            err(&bad("[1, 1]")),
            "m.json: sites[0].cell: [1, 1] is an obstacle of the map"
        );
        assert_eq!(
            err(&bad("[12, 0]")),
            "m.json: sites[0].cell: [12, 0] is outside the map (x in 0..12, y in 0..7)"
        );
        assert!(err(&bad("[-1, 0]")).contains("outside the map"));
        assert!(err(&bad("[1]")).contains("sites[0].cell"));
        let xy = mission("", r#"{"id": "a", "x": 1, "y": 2}"#);
        assert!(
            err(&xy).contains(
                "sites[0]: a mission on a map gives each place as \"cell\": [x, y] (x and y"
            ),
            "{}",
            err(&xy)
        );
        assert!(
            err(&mission(r#", "connectivity": 6"#, SITES))
                .contains("map.connectivity: 6 is not 4 or 8")
        );
        let bogus = err(&mission(r#", "bogus": 1"#, SITES));
        assert!(
            bogus.contains("map.bogus: unknown field `bogus`"),
            "{bogus}"
        );
        assert!(
            err(&mission(r#", "blocked": [[40, 0]]"#, SITES))
                .contains("map.blocked[0]: cell [40, 0] is outside")
        );
        assert!(
            err(&mission(r#", "blocked": [[0, 0]]"#, SITES))
                .contains("depot.cell: the depot's cell is blocked")
        );
        let missing = mission("", SITES).replace("aisles.map", "nowhere.map");
        assert!(
            err(&missing).contains("nowhere.map: cannot read"),
            "{}",
            err(&missing)
        );
        let no_map =
            r#"{"depot": {"id": "D", "cell": [0, 0]}, "sites": [], "robots": [{"capacity": 1}]}"#;
        assert!(err(no_map).contains("depot.cell: cells are for missions on a map"));
    }

    #[test]
    fn blocking_cells_makes_a_site_unreachable_and_plans_the_rest() {
        // b (5,2) sits in the column between rows 0 and 3: block it above and below.
        let inst = load(&mission(r#", "blocked": [[5, 1], [5, 3]]"#, SITES)).unwrap();
        assert_eq!(inst.n_sites(), 2);
        assert_eq!(inst.excluded.len(), 1);
        assert_eq!(
            (
                inst.excluded[0].id.to_string(),
                inst.excluded[0].reason.to_string()
            ),
            ("b".into(), "unreachable".into())
        );
        // Blocking the site's own cell does the same.
        let own = load(&mission(r#", "blocked": [[3, 3]]"#, SITES)).unwrap();
        assert_eq!(own.excluded[0].id, Id::Name("c".into()));
        let plan = crate::solve::solve(
            &inst,
            &crate::solve::Options::method(crate::solve::Method::Savings),
        )
        .unwrap();
        let report = Report::new(&inst, &plan);
        assert!(!report.feasible);
        assert_eq!(
            report.routes.iter().map(|r| r.sites.len()).sum::<usize>(),
            2
        );
        assert_eq!(report.unassigned.len(), 1);
    }

    fn corridor(depot: i64, a: i64, b: i64) -> (Instance, Report) {
        let text = format!(
            r#"{{"map": {{"file": "corridor.map"}}, "depot": {{"id": "D", "cell": [{depot}, 0]}},
                "sites": [{{"id": "a", "cell": [{a}, 0]}}, {{"id": "b", "cell": [{b}, 0]}}],
                "robots": [{{"capacity": 100}}, {{"capacity": 100}}]}}"#
        );
        let inst = load(&text).unwrap();
        let report = Report::new(&inst, &Plan::from_routes(vec![vec![1], vec![2]]));
        (inst, report)
    }

    #[test]
    fn shared_nodes_and_crossings_on_a_corridor() {
        // Both robots leave the depot (0,0) eastwards: cells 1 and 2 are on both paths, but a
        // robot that turns back beside another does not cross it.
        let (_, r) = corridor(0, 2, 4);
        assert_eq!((r.shared_nodes, r.crossings), (Some(2), Some(0)));
        // From the middle, one goes west and one east: they meet at the depot only.
        let (_, r) = corridor(2, 0, 4);
        assert_eq!((r.shared_nodes, r.crossings), (Some(0), Some(0)));
        // A robot going east past the other's site shares that cell.
        let (_, r) = corridor(2, 3, 4);
        assert_eq!(r.shared_nodes, Some(1));
    }

    #[test]
    fn the_json_plan_gives_full_cell_paths_and_shared_nodes() {
        let (inst, r) = corridor(0, 2, 4);
        let v: serde_json::Value =
            serde_json::from_str(&crate::formats::plan_json::write(&inst, &r, "t")).unwrap();
        assert_eq!(v["shared_nodes"], 2);
        let path: Vec<&str> = v["routes"][0]["path"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap())
            .collect();
        assert_eq!(path, ["0,0", "1,0", "2,0", "1,0", "0,0"]);
        assert_eq!(v["routes"][1]["path_length"], 8.0);
    }

    /// On a real warehouse map: every leg of a plan runs between its stops' cells and is as long
    /// as the distance matrix says, so route distances are path lengths.
    #[test]
    fn plan_paths_are_as_long_as_the_matrix_distances() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/warehouse-1-50.json");
        let inst = crate::formats::load(&path, &Overrides::default()).unwrap();
        assert_eq!((inst.n_sites(), inst.excluded.len()), (50, 0));
        assert!(inst.dist.is_symmetric());
        let e = inst.network.as_ref().unwrap();
        let plan = crate::solve::solve(
            &inst,
            &crate::solve::Options::method(crate::solve::Method::Sweep),
        )
        .unwrap();
        let report = Report::new(&inst, &plan);
        assert!(report.feasible);
        for r in &report.routes {
            let stops: Vec<usize> = std::iter::once(0)
                .chain(r.sites.iter().copied())
                .chain([0])
                .collect();
            let legs = r.legs.as_ref().unwrap();
            assert_eq!(legs.len(), stops.len() - 1);
            for (leg, w) in legs.iter().zip(stops.windows(2)) {
                assert_eq!(
                    (leg[0], *leg.last().unwrap()),
                    (e.node_of[w[0]], e.node_of[w[1]])
                );
                let length: f64 = leg
                    .windows(2)
                    .map(|p| e.network.out(p[0]).find(|&(t, _)| t == p[1]).unwrap().1)
                    .sum();
                assert!(
                    (length - inst.d(w[0], w[1])).abs() < 1e-9,
                    "{length} vs {}",
                    inst.d(w[0], w[1])
                );
            }
        }
    }
}
