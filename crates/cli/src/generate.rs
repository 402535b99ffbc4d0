//! `roboroute generate`: write a random mission on a grid map (`--map FILE.map`) or on a
//! warehouse roadmap (`--roadmap COLUMNSxROWS`), for tests, examples and benchmarks.

use anyhow::{Context, Result, bail};
use clap::Args;
use clap::builder::TypedValueParser;
use roboroute::formats::grid_map;
use roboroute::generate::{Settings, map_mission, roadmap_mission};
use roboroute::graph::Connectivity;
use std::path::{Component, Path, PathBuf};

/// Settings of `roboroute generate`.
#[derive(Args, Clone, Debug)]
pub struct GenerateArgs {
    /// A MovingAI grid map: sites on random free cells reachable from the depot.
    #[arg(
        long,
        value_name = "FILE.map",
        conflicts_with = "roadmap",
        required_unless_present = "roadmap"
    )]
    pub map: Option<PathBuf>,
    /// A warehouse roadmap of COLUMNSxROWS nodes (aisles, cross-aisles, one-way and closed lanes).
    #[arg(long, value_name = "COLUMNSxROWS")]
    pub roadmap: Option<String>,
    /// Number of sites.
    #[arg(long, default_value_t = 50)]
    pub sites: usize,
    /// Number of robots (their capacity is chosen so that every site can be served).
    #[arg(long, default_value_t = 5)]
    pub robots: usize,
    /// Seed of the random choices (same seed, same mission).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// 8 (diagonals, no corner cutting) or 4.
    #[arg(long, default_value_t = 8, value_parser = clap::builder::PossibleValuesParser::new(["4", "8"]).map(|s: String| s.parse::<u32>().unwrap_or(8)))]
    pub connectivity: u32,
    /// Depot cell X,Y on the map (default: the free cell nearest the middle of the bottom edge).
    #[arg(long, value_name = "X,Y")]
    pub depot: Option<String>,
    /// Travel-energy rate alpha of f(d) = alpha * d.
    #[arg(long = "travel-energy", value_name = "ALPHA", default_value_t = 1.0)]
    pub travel_energy: f64,
    /// Task energies are drawn uniformly from LO..=HI.
    #[arg(long = "task-energy", value_name = "LO-HI", default_value = "10-50")]
    pub task_energy: String,
    /// Lane length on a roadmap.
    #[arg(long, default_value_t = 2.0)]
    pub spacing: f64,
    /// Mission name (default: the output file's stem).
    #[arg(long)]
    pub name: Option<String>,
    /// Where to write the mission (`-` for standard output); the map is referred to relative to it.
    #[arg(long, short, default_value = "-")]
    pub out: PathBuf,
}

fn pair<T: std::str::FromStr>(s: &str, sep: char, what: &str) -> Result<(T, T)> {
    let parse = |v: &str| v.trim().parse::<T>().ok();
    match s.split_once(sep).map(|(a, b)| (parse(a), parse(b))) {
        Some((Some(a), Some(b))) => Ok((a, b)),
        _ => bail!("{what}: expected two numbers separated by `{sep}`, not `{s}`"),
    }
}

/// `path` relative to directory `base` (both made absolute first), with `/` separators.
fn relative(path: &Path, base: &Path) -> Result<String> {
    let abs = |p: &Path| -> Result<Vec<String>> {
        let p = std::path::absolute(p).with_context(|| format!("{}", p.display()))?;
        let mut parts: Vec<String> = Vec::new();
        for c in p.components() {
            match c {
                Component::ParentDir => {
                    parts.pop();
                }
                Component::Normal(s) => parts.push(s.to_string_lossy().into_owned()),
                _ => {}
            }
        }
        Ok(parts)
    };
    let (p, b) = (abs(path)?, abs(base)?);
    let common = p.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out: Vec<String> = vec!["..".to_string(); b.len() - common];
    out.extend(p[common..].iter().cloned());
    Ok(out.join("/"))
}

/// Runs `roboroute generate`; returns the exit code.
pub fn run(a: &GenerateArgs) -> Result<i32> {
    let to_stdout = a.out.as_os_str() == "-";
    let name = a.name.clone().unwrap_or_else(|| {
        if to_stdout {
            "generated".into()
        } else {
            a.out
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        }
    });
    let task_energy = pair::<u32>(&a.task_energy, '-', "--task-energy")?;
    let settings = Settings {
        name,
        sites: a.sites,
        robots: a.robots,
        seed: a.seed,
        travel_energy_rate: a.travel_energy,
        task_energy,
    };
    let text = match (&a.map, &a.roadmap) {
        (Some(map), _) => {
            let grid = grid_map::load(map)?;
            let base = if to_stdout {
                PathBuf::from(".")
            } else {
                a.out.parent().map(Path::to_path_buf).unwrap_or_default()
            };
            let base = if base.as_os_str().is_empty() {
                PathBuf::from(".")
            } else {
                base
            };
            let reference = relative(map, &base)?;
            let depot = a
                .depot
                .as_deref()
                .map(|d| pair::<i64>(d, ',', "--depot"))
                .transpose()?
                .map(|(x, y)| [x, y]);
            let c = if a.connectivity == 4 {
                Connectivity::Four
            } else {
                Connectivity::Eight
            };
            map_mission(&grid, &reference, c, depot, &settings)?
        }
        (None, Some(size)) => {
            let (columns, rows) = pair::<usize>(size, 'x', "--roadmap")?;
            roadmap_mission(columns, rows, a.spacing, &settings)?
        }
        (None, None) => bail!("give --map FILE.map or --roadmap COLUMNSxROWS"),
    };
    if to_stdout {
        print!("{text}");
    } else {
        std::fs::write(&a.out, text)
            .with_context(|| format!("cannot write {}", a.out.display()))?;
    }
    Ok(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_paths_are_relative_to_the_mission() {
        assert_eq!(
            relative(Path::new("/a/maps/m.map"), Path::new("/a/examples")).unwrap(),
            "../maps/m.map"
        );
        assert_eq!(
            relative(Path::new("/a/m.map"), Path::new("/a")).unwrap(),
            "m.map"
        );
    }
}
