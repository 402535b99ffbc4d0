//! roboroute plans routes for a team of mobile robots: every robot starts at the depot (its
//! charging point), visits task sites, and returns; each site costs task energy, travel costs
//! `alpha * distance`, and each robot has an energy capacity. Routes of different robots should
//! not cross, so that the robots do not block each other.
//!
//! The library holds every algorithm and format; the `roboroute` binary is a thin layer on top.
//! Layers depend one way: [`model`] <- [`graph`], [`geometry`] <- [`construct`], [`search`] <-
//! [`check`]; [`conflicts`] lowers the conflicts of paths on a network after the search; [`formats`] reads and writes files around them. See `docs/modules.md`.
//!
//! ```
//! use roboroute::{formats, solve};
//! let text = r#"{"depot": {"id": 0, "x": 0, "y": 0},
//!   "sites": [{"id": 1, "x": 3, "y": 4, "task_energy": 5}, {"id": 2, "x": -3, "y": 4, "task_energy": 5}],
//!   "robots": [{"capacity": 100}]}"#;
//! let inst = formats::load_text(text, "mission.json", None, &Default::default()).unwrap();
//! let plan = solve::solve(&inst, &solve::Options::method(solve::Method::Paper)).unwrap();
//! let report = roboroute::plan::Report::new(&inst, &plan);
//! assert!(report.feasible);
//! assert_eq!(report.total_distance, 16.0);
//! ```

pub mod bench;
pub mod check;
pub mod conflicts;
pub mod construct;
pub mod error;
pub mod exact;
pub mod formats;
pub mod generate;
pub mod geometry;
pub mod graph;
pub mod model;
pub mod plan;
pub mod reproduce;
pub mod search;
pub mod solve;

pub use error::{Error, Result};

#[cfg(test)]
mod testdata;
