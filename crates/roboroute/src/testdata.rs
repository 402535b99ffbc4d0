//! Test support: where the CVRPLIB data lives (`shared/data/cvrplib`, in the first ancestor of
//! the crate directory that has it; CI lays `shared/` beside the repository), and the sites of
//! random JSON missions; seeded uniform draws.

use std::path::PathBuf;

/// `shared/data/cvrplib`, if present.
fn cvrplib() -> Option<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.ancestors()
        .map(|a| a.join("shared/data/cvrplib"))
        .find(|p| p.is_dir())
}

/// `shared/data/cvrplib`, or `None` after a line on standard error that the test is skipped.
pub fn cvrplib_or_skip() -> Option<PathBuf> {
    let dir = cvrplib();
    if dir.is_none() {
        eprintln!(
            "skipped: no shared/data/cvrplib above {}",
            env!("CARGO_MANIFEST_DIR")
        );
    }
    dir
}

/// The JSON list of sites `(x, y, task energy)`, with ids 1, 2, ... (the body of a mission's
/// `"sites"`).
pub fn sites_json(sites: &[(i32, i32, u32)]) -> String {
    let s: Vec<String> = sites
        .iter()
        .enumerate()
        .map(|(k, (x, y, e))| {
            format!(
                r#"{{"id": {}, "x": {x}, "y": {y}, "task_energy": {e}}}"#,
                k + 1
            )
        })
        .collect();
    s.join(", ")
}

#[test]
fn every_cvrplib_instance_loads() {
    let Some(dir) = cvrplib_or_skip() else {
        return;
    };
    let mut n = 0;
    for set in ["A", "B", "E", "P", "X", "XXL"] {
        for e in std::fs::read_dir(dir.join(set).join("Instances")).unwrap() {
            let path = e.unwrap().path();
            if path.extension().is_some_and(|x| x == "vrp") {
                let inst = crate::formats::load(&path, &Default::default())
                    .unwrap_or_else(|e| panic!("{e}"));
                assert!(inst.n_sites() > 0, "{}", path.display());
                n += 1;
            }
        }
    }
    assert_eq!(n, 27 + 23 + 13 + 24 + 100 + 10);
}

/// Uniform draws in [0, 1) from `seed` (a linear congruential generator: the same draws on
/// every machine).
pub fn draws(seed: u64) -> impl FnMut() -> f64 {
    let mut h = seed;
    move || {
        h = h
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (h >> 11) as f64 / (1u64 << 53) as f64
    }
}
