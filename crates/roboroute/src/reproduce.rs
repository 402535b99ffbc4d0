//! The seed paper's published figures (Section 4.1 and Tables 1-2 for Eil22 = CVRPLIB E-n22-k4
//! and Eil33 = E-n33-k4), as `shared/paper/reproduction.md` reads them, with the two instances
//! embedded so that the figures can be reproduced anywhere (`roboroute demo`, the tests).

use crate::formats::{self, Overrides};
use crate::model::{Convention, Instance};

/// CVRPLIB E-n22-k4, the paper's "Eil22".
pub const EIL22: &str = include_str!("../fixtures/E-n22-k4.vrp");
/// CVRPLIB E-n33-k4, the paper's "Eil33".
pub const EIL33: &str = include_str!("../fixtures/E-n33-k4.vrp");

/// Which figure of a plan the paper prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Figure {
    TotalEnergy,
    TotalDistance,
    MaxRouteDistance,
}

/// One published case: `robots` robots of `capacity` with travel-energy rate `alpha`.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Where the paper prints it ("4.1", "Table 1", "Table 2").
    pub source: &'static str,
    /// `EIL22` or `EIL33`.
    pub instance: &'static str,
    pub robots: usize,
    pub capacity: f64,
    pub alpha: f64,
    /// The figures as printed and as computed exactly.
    pub figures: Vec<(Figure, &'static str, f64)>,
    /// Sites the method leaves unassigned (the misprinted capacity of Table 2's last row).
    pub unassigned: usize,
}

impl Scenario {
    /// The instance of the scenario: exact distances, a fixed fleet.
    pub fn instance(&self) -> Instance {
        let o = Overrides {
            robots: Some(self.robots),
            capacity: Some(self.capacity),
            travel_energy_rate: Some(self.alpha),
            distance: Some(Convention::Exact),
            ..Overrides::default()
        };
        let name = if self.instance == EIL22 {
            "E-n22-k4.vrp"
        } else {
            "E-n33-k4.vrp"
        };
        formats::load_text(self.instance, name, None, &o).expect("embedded instances parse")
    }

    /// A short label, e.g. `Eil22 4 x 7000, alpha 10`.
    pub fn label(&self) -> String {
        let name = if self.instance == EIL22 {
            "Eil22"
        } else {
            "Eil33"
        };
        let cap = if self.capacity >= 1e9 {
            "unlimited".to_string()
        } else {
            format!("{}", self.capacity)
        };
        format!("{name} {} x {cap}, alpha {}", self.robots, self.alpha)
    }
}

/// Every published case, in the paper's order (Table 2 at the corrected capacities, then at the
/// printed 4 x 8500, which leaves one site unassigned).
pub fn scenarios() -> Vec<Scenario> {
    use Figure::*;
    let s = |source, instance, robots, capacity: f64, alpha, figures, unassigned| Scenario {
        source,
        instance,
        robots,
        capacity,
        alpha,
        figures,
        unassigned,
    };
    vec![
        s(
            "4.1",
            EIL22,
            1,
            1e9,
            10.0,
            vec![
                (TotalEnergy, "25382", 25382.088234),
                (TotalDistance, "288.2088", 288.208823),
            ],
            0,
        ),
        s(
            "4.1",
            EIL22,
            2,
            13000.0,
            10.0,
            vec![
                (TotalEnergy, "25576", 25575.960255),
                (MaxRouteDistance, "171.3058", 171.305802),
            ],
            0,
        ),
        s(
            "4.1",
            EIL22,
            3,
            9000.0,
            10.0,
            vec![
                (TotalEnergy, "26116", 26115.848101),
                (MaxRouteDistance, "138.1717", 138.171653),
            ],
            0,
        ),
        s(
            "4.1",
            EIL22,
            4,
            7000.0,
            10.0,
            vec![
                (TotalEnergy, "26504", 26504.045229),
                (MaxRouteDistance, "123.6591", 123.659089),
            ],
            0,
        ),
        s(
            "Table 1",
            EIL22,
            1,
            24000.0,
            0.0,
            vec![(TotalDistance, "288.20", 288.208823)],
            0,
        ),
        s(
            "Table 1",
            EIL22,
            2,
            12000.0,
            0.0,
            vec![(TotalDistance, "307.59", 307.596025)],
            0,
        ),
        s(
            "Table 1",
            EIL22,
            3,
            8000.0,
            0.0,
            vec![(TotalDistance, "361.58", 361.584810)],
            0,
        ),
        s(
            "Table 1",
            EIL22,
            4,
            6000.0,
            0.0,
            vec![(TotalDistance, "400.40", 400.404523)],
            0,
        ),
        s(
            "Table 2",
            EIL33,
            1,
            30000.0,
            0.0,
            vec![(TotalDistance, "451.0785", 451.078515)],
            0,
        ),
        s(
            "Table 2",
            EIL33,
            2,
            15000.0,
            0.0,
            vec![(TotalDistance, "570.2888", 570.288755)],
            0,
        ),
        s(
            "Table 2",
            EIL33,
            3,
            11000.0,
            0.0,
            vec![(TotalDistance, "685.9633", 685.963398)],
            0,
        ),
        s(
            "Table 2",
            EIL33,
            3,
            12000.0,
            0.0,
            vec![(TotalDistance, "685.9633 (printed capacity)", 688.323214)],
            0,
        ),
        s(
            "Table 2",
            EIL33,
            4,
            9000.0,
            0.0,
            vec![(TotalDistance, "878.6755", 878.675544)],
            0,
        ),
        s(
            "Table 2",
            EIL33,
            4,
            8500.0,
            0.0,
            vec![(TotalDistance, "878.6755 (printed capacity)", 838.896520)],
            1,
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Report;
    use crate::solve::{Method, Options, solve};

    fn figure(r: &Report, f: Figure) -> f64 {
        match f {
            Figure::TotalEnergy => r.total_energy,
            Figure::TotalDistance => r.total_distance,
            Figure::MaxRouteDistance => r.max_route_distance,
        }
    }

    #[test]
    fn every_published_figure_is_reproduced_without_crossings() {
        for sc in scenarios() {
            let inst = sc.instance();
            let plan = solve(&inst, &Options::method(Method::Paper)).unwrap();
            let r = Report::new(&inst, &plan);
            for &(f, printed, exact) in &sc.figures {
                let got = figure(&r, f);
                assert!(
                    (got - exact).abs() < 1e-5,
                    "{}: {f:?} {got} want {exact} (printed {printed})",
                    sc.label()
                );
            }
            assert_eq!(r.unassigned.len(), sc.unassigned, "{}", sc.label());
            assert_eq!(r.crossings, Some(0), "{}", sc.label());
        }
    }

    #[test]
    fn the_printed_capacity_leaves_site_5_unassigned() {
        let sc = scenarios()
            .into_iter()
            .find(|s| s.capacity == 8500.0)
            .unwrap();
        let inst = sc.instance();
        let r = Report::new(
            &inst,
            &solve(&inst, &Options::method(Method::Paper)).unwrap(),
        );
        assert_eq!(r.unassigned[0].id, crate::model::Id::Num(5));
        assert!(!r.feasible);
    }

    #[test]
    fn eil22_four_robots_gives_the_published_routes() {
        let sc = &scenarios()[3];
        let inst = sc.instance();
        let r = Report::new(
            &inst,
            &solve(&inst, &Options::method(Method::Paper)).unwrap(),
        );
        let ids: Vec<Vec<String>> = (0..r.routes.len())
            .map(|k| r.site_ids(&inst, k).map(|i| i.to_string()).collect())
            .collect();
        let want = [
            "13 10 8 6 3",
            "11 9 7 2 4 5 12",
            "14 20 17",
            "15 18 22 21 19 16",
        ];
        for (got, want) in ids.iter().zip(want) {
            assert_eq!(got.join(" "), want);
        }
        let one = scenarios()[0].instance();
        let single = Report::new(&one, &solve(&one, &Options::method(Method::Paper)).unwrap());
        let ids: Vec<String> = single.site_ids(&one, 0).map(|i| i.to_string()).collect();
        assert_eq!(
            ids.join("-"),
            "15-17-14-20-22-18-21-19-16-13-10-8-6-3-2-4-5-12-7-9-11"
        );
    }
}
