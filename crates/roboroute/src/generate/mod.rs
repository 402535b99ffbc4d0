//! Random missions for testing and benchmarks (`roboroute generate`): sites on the free cells of
//! a grid map, or a warehouse roadmap of aisles and cross-aisles with one-way and closed lanes,
//! written as JSON missions (`docs/mission-format.md`).
//!
//! The robots' capacity is chosen so that the mission can be planned completely: starting from
//! an estimate of the energy each robot needs, it grows by 10 % until Clarke-Wright savings
//! (`construct::savings`) serves every site with the fleet given, then is rounded up to a
//! multiple of 10. Same settings and seed, same mission, on every machine: the random numbers are
//! SplitMix64 (Steele, Lea and Flood 2014), written here rather than taken from a crate so that
//! committed examples never change with a dependency's version.

use crate::error::{Error, Result};
use crate::formats::mission::on_network;
use crate::graph::{Connectivity, Grid, Search};
use crate::model::{Fleet, Id, Instance, MAX_ROBOTS, Node, Point, Robot};
use crate::solve::{Method, Options, solve};
use std::fmt::Write;
use std::sync::Arc as Shared;

mod roadmap;
pub use roadmap::{roadmap, roadmap_mission};

/// SplitMix64: a small, fast, well-mixed generator.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }
}

/// What a generated mission holds besides its places.
#[derive(Clone, Debug)]
pub struct Settings {
    pub name: String,
    pub sites: usize,
    pub robots: usize,
    pub seed: u64,
    /// alpha of `f(d) = alpha * d`.
    pub travel_energy_rate: f64,
    /// Task energies are whole numbers drawn uniformly from this range (inclusive).
    pub task_energy: (u32, u32),
}

impl Settings {
    fn check(&self) -> Result<()> {
        let (lo, hi) = self.task_energy;
        if self.sites == 0
            || self.robots == 0
            || self.robots > MAX_ROBOTS
            || lo > hi
            || self.travel_energy_rate.is_nan()
            || self.travel_energy_rate < 0.0
        {
            return Err(Error::Invalid(format!(
                "generate: need at least one site, one to {MAX_ROBOTS} robots, a task-energy range lo <= hi and a rate >= 0"
            )));
        }
        Ok(())
    }
}

/// `count` distinct picks from `0..n` (a partial Fisher-Yates shuffle), in pick order.
fn sample(rng: &mut SplitMix64, n: usize, count: usize) -> Vec<usize> {
    let mut all: Vec<usize> = (0..n).collect();
    for i in 0..count.min(n) {
        let j = i + rng.below(n - i);
        all.swap(i, j);
    }
    all.truncate(count.min(n));
    all
}

/// The smallest capacity (estimate, then +10 % steps, rounded up to 10) with which savings plans
/// every site of `inst` on `robots` robots.
fn capacity(inst: &Instance, robots: usize) -> Result<f64> {
    let alpha = inst.fleet.listed()[0].travel_energy_rate;
    let n = inst.n_sites();
    let task: f64 = (1..=n).map(|i| inst.task(i)).sum();
    let nearest: f64 = (1..=n)
        .map(|i| {
            (0..=n)
                .filter(|&j| j != i)
                .map(|j| inst.d(i, j))
                .fold(f64::INFINITY, f64::min)
        })
        .sum();
    let radial: f64 = (1..=n).map(|i| inst.d(0, i) + inst.d(i, 0)).sum::<f64>() / n as f64;
    let biggest = (1..=n)
        .map(|i| inst.task(i) + alpha * (inst.d(0, i) + inst.d(i, 0)))
        .fold(0.0, f64::max);
    let mut cap =
        ((task + alpha * (nearest + radial * robots as f64)) / robots as f64).max(biggest);
    for _ in 0..60 {
        let c = (cap / 10.0).ceil() * 10.0;
        let mut trial = inst.clone();
        let robot = Robot {
            capacity: c,
            ..inst.fleet.listed()[0].clone()
        };
        trial.fleet = Fleet::fixed(vec![robot; robots]);
        let plan = solve(&trial, &Options::method(Method::Savings))?;
        if plan.unassigned.is_empty() {
            return Ok(c);
        }
        cap = c * 1.1;
    }
    Err(Error::Invalid(
        "generate: found no capacity that serves every site".into(),
    ))
}

fn placeholder_fleet(s: &Settings) -> Fleet {
    Fleet::fixed(vec![
        Robot::new(
            Id::Name("r".into()),
            1.0,
            s.travel_energy_rate
        );
        s.robots
    ])
}

fn task_energies(rng: &mut SplitMix64, s: &Settings) -> Vec<u32> {
    let (lo, hi) = s.task_energy;
    (0..s.sites)
        .map(|_| lo + rng.below((hi - lo + 1) as usize) as u32)
        .collect()
}

fn head(out: &mut String, s: &Settings) {
    let _ = writeln!(out, "{{");
    let _ = writeln!(
        out,
        "  \"name\": {},",
        serde_json::Value::from(s.name.as_str())
    );
}

fn tail(out: &mut String, s: &Settings, cap: f64) {
    let _ = writeln!(out, "  \"travel_energy_rate\": {},", s.travel_energy_rate);
    let _ = writeln!(
        out,
        "  \"robots\": [{{\"id\": \"r\", \"count\": {}, \"capacity\": {cap}}}],",
        s.robots
    );
}

/// A mission on `grid` (referred to as `map_file` in the mission, relative to where the mission
/// will be written): the depot at `depot` (default: the free cell nearest the middle of the
/// bottom edge) and `s.sites` sites on distinct random free cells reachable from it.
pub fn map_mission(
    grid: &Grid,
    map_file: &str,
    connectivity: Connectivity,
    depot: Option<[i64; 2]>,
    s: &Settings,
) -> Result<String> {
    s.check()?;
    let g = grid.network(connectivity);
    let net = &g.network;
    let depot = match depot {
        Some([x, y]) => g.node(x, y).ok_or_else(|| {
            Error::Invalid(format!(
                "generate: depot cell [{x}, {y}] is not a free cell of the map"
            ))
        })?,
        None => {
            let aim = Point::new(grid.width() as f64 / 2.0, grid.height() as f64 - 1.0);
            (0..net.len() as u32)
                .min_by(|&a, &b| net.pos(a).dist(&aim).total_cmp(&net.pos(b).dist(&aim)))
                .ok_or_else(|| Error::Invalid("generate: the map has no free cell".into()))?
        }
    };
    let mut search = Search::new(net);
    search.run(net, depot, |_| false);
    let reachable: Vec<u32> = (0..net.len() as u32)
        .filter(|&v| v != depot && search.dist(v).is_finite())
        .collect();
    if reachable.len() < s.sites {
        return Err(Error::Invalid(format!(
            "generate: only {} free cells are reachable from the depot; {} sites asked",
            reachable.len(),
            s.sites
        )));
    }
    let mut rng = SplitMix64::new(s.seed);
    let cells: Vec<u32> = sample(&mut rng, reachable.len(), s.sites)
        .into_iter()
        .map(|k| reachable[k])
        .collect();
    let tasks = task_energies(&mut rng, s);
    let mut nodes = vec![Node {
        id: Id::Name("depot".into()),
        pos: Some(net.pos(depot)),
        task_energy: 0.0,
    }];
    let site_id = |k: usize| format!("s{:0w$}", k + 1, w = s.sites.to_string().len());
    for (k, &v) in cells.iter().enumerate() {
        nodes.push(Node {
            id: Id::Name(site_id(k)),
            pos: Some(net.pos(v)),
            task_energy: tasks[k] as f64,
        });
    }
    let node_of = std::iter::once(depot)
        .chain(cells.iter().copied())
        .collect();
    let inst = on_network(
        s.name.clone(),
        nodes,
        placeholder_fleet(s),
        Shared::new(net.clone()),
        node_of,
    );
    let cap = capacity(&inst, s.robots)?;
    let xy = |v: u32| (net.pos(v).x as i64, net.pos(v).y as i64);
    let mut out = String::new();
    head(&mut out, s);
    let c = match connectivity {
        Connectivity::Eight => 8,
        Connectivity::Four => 4,
    };
    let file = serde_json::Value::from(map_file);
    let _ = writeln!(
        out,
        "  \"map\": {{\"file\": {file}, \"connectivity\": {c}, \"blocked\": []}},"
    );
    let (dx, dy) = xy(depot);
    let _ = writeln!(
        out,
        "  \"depot\": {{\"id\": \"depot\", \"cell\": [{dx}, {dy}]}},"
    );
    tail(&mut out, s, cap);
    let _ = writeln!(out, "  \"sites\": [");
    for (k, &v) in cells.iter().enumerate() {
        let (x, y) = xy(v);
        let sep = if k + 1 < cells.len() { "," } else { "" };
        let _ = writeln!(
            out,
            "    {{\"id\": \"{}\", \"cell\": [{x}, {y}], \"task_energy\": {}}}{sep}",
            site_id(k),
            tasks[k]
        );
    }
    let _ = writeln!(out, "  ]\n}}");
    Ok(out)
}

#[cfg(test)]
mod tests;
