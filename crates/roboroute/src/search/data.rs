//! The search's view of an instance: fixed-point integer distances, task energies, the robots
//! behind the route slots, granular neighbour lists (Toth and Vigo's granular search, as in
//! HGS-CVRP: each site's `k` nearest sites) and polar angles for SWAP*'s sector test (of the
//! positions, or without them of a FastMap picture of the distances).
//!
//! Distances are integers in the hot loop: rounded (TSPLIB) distances as they are, exact or
//! fractional ones scaled to fixed point by a power of ten. A dense matrix is built when the
//! instance is small enough (`DENSE_MAX` nodes, `DENSE32_MAX` when its entries fit in 32 bits);
//! larger Euclidean instances compute distances on the fly, which keeps memory linear. The plan
//! returned is re-measured in `f64` by the caller.

pub(crate) use super::fixed::Dist;
use super::fixed::{MAX_FIXED, dense32, dense64, scale_for};
use crate::model::{Convention, Distances, Instance, Point};

/// Largest number of nodes for which a dense fixed-point matrix of 64-bit entries is built from
/// coordinates: beyond, computing a distance from coordinates in cache is faster than a matrix
/// read that misses the cache.
const DENSE_MAX: usize = 600;

/// The same for a matrix of 32-bit entries (4.8 MB at 1100 nodes). Measured with `solve NAME.vrp
/// --iterations 3000 --seed 3 --crossings allow` (the same plans, CPU time): 20-27% faster than
/// coordinates on X-n701-k44 and X-n801-k40, 10% on X-n916-k207 and X-n1001-k43; 10% slower on
/// Leuven1 (3000 nodes, 36 MB). On X-n599-k92 the 32-bit matrix is 11% faster than 64 bits.
const DENSE32_MAX: usize = 1100;

/// Beyond this many nodes, instances with positions find each site's nearest sites on a grid
/// over the positions instead of scanning all pairs.
const GRID_NEAR_MIN: usize = 600;

/// Relative slack on the energy bound: half the model's tolerance, so that what the search
/// calls feasible also passes `Robot::fits` on the exact measures.
const TOLERANCE: f64 = 0.5e-9;

/// The robot behind one route slot, with its limits in the search's units.
#[derive(Clone, Debug)]
pub(crate) struct Slot {
    /// Index of the robot in the fleet (`plan::Route::robot`).
    pub robot: usize,
    /// Cost per fixed-point distance unit (1 for a fleet with one travel-energy rate).
    pub weight: i64,
    /// Travel energy per fixed-point distance unit.
    pub alpha: f64,
    /// Energy the route may spend (capacity less reserve), with the model's tolerance.
    pub usable: f64,
    pub max_sites: usize,
    /// Largest feasible route length in fixed point.
    pub max_dist: i64,
}

/// Penalty weights of the three limits (per unit of excess energy, distance, site).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Penalty {
    pub energy: f64,
    pub dist: f64,
    pub sites: f64,
}

impl Penalty {
    /// The same penalties multiplied by `f`.
    pub(crate) fn times(&self, f: f64) -> Penalty {
        Penalty {
            energy: self.energy * f,
            dist: self.dist * f,
            sites: self.sites * f,
        }
    }
}

/// One adaptive step of a penalty weight (HGS-CVRP): times 1.2 (at most `cap`, see
/// `Data::pen_cap`) when the fraction `kept` of recent solutions keeping the limit is below
/// `target - 0.05`, times 0.85 (at least 0.1) when it is above `target + 0.05`, else unchanged.
pub(crate) fn adapt(weight: f64, kept: f64, target: f64, cap: f64) -> f64 {
    if kept < target - 0.05 {
        (weight * 1.2).min(cap)
    } else if kept > target + 0.05 {
        (weight * 0.85).max(0.1)
    } else {
        weight
    }
}

/// Excess of a route over each limit of its slot.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Excess {
    pub energy: f64,
    pub dist: i64,
    pub sites: usize,
}

impl Excess {
    pub(crate) fn none(&self) -> bool {
        self.energy <= 0.0 && self.dist <= 0 && self.sites == 0
    }
}

impl Slot {
    /// How far a route of length `dist`, task energy `task` and `sites` sites is over the limits.
    #[inline(always)]
    pub(crate) fn excess(&self, dist: i64, task: f64, sites: usize) -> Excess {
        Excess {
            energy: (task + self.alpha * dist as f64 - self.usable).max(0.0),
            dist: dist.saturating_sub(self.max_dist).max(0),
            sites: sites.saturating_sub(self.max_sites),
        }
    }

    /// Penalised cost of such a route (0 for an empty route).
    #[inline(always)]
    pub(crate) fn cost(&self, pen: &Penalty, dist: i64, task: f64, sites: usize) -> f64 {
        if sites == 0 {
            return 0.0;
        }
        let mut c = (self.weight * dist) as f64;
        let e = task + self.alpha * dist as f64 - self.usable;
        if e > 0.0 {
            c += pen.energy * e;
        }
        if dist > self.max_dist {
            c += pen.dist * (dist - self.max_dist) as f64;
        }
        if sites > self.max_sites {
            c += pen.sites * (sites - self.max_sites) as f64;
        }
        c
    }
}

/// Everything the search reads about the instance.
#[derive(Clone, Debug)]
pub(crate) struct Data {
    /// Number of nodes, the depot included.
    pub nodes: usize,
    pub dist: Dist,
    /// Fixed-point units per distance unit.
    pub scale: f64,
    pub task: Vec<f64>,
    /// For each node, its nearest sites (granular neighbourhood; empty for the depot).
    pub near: Vec<Vec<u32>>,
    /// Polar angle of each node around the depot in `[0, 65536)` (see `polar_angles`).
    pub angle: Vec<i32>,
    pub symmetric: bool,
    pub slots: Vec<Slot>,
    /// Whether slots are copies of one robot (the fleet is unlimited).
    pub unlimited: bool,
    /// Whether every slot has the same costs and limits (an unlimited fleet, or a fixed fleet of
    /// robots alike but for their ids): then which slot serves a route does not matter.
    pub alike: bool,
    /// A typical distance (the largest from the depot), for initial penalties.
    pub big_dist: i64,
}

impl Data {
    /// Builds the search data with `slots` route slots (robot `i` in slot `i`) and `k`
    /// neighbours.
    pub(crate) fn new(inst: &Instance, slots: usize, k: usize) -> Data {
        Data::for_robots(inst, &(0..slots).collect::<Vec<_>>(), k)
    }

    /// Builds the search data with one route slot per entry of `robots` (the robot's index in
    /// the fleet) and `k` neighbours.
    pub(crate) fn for_robots(inst: &Instance, robots: &[usize], k: usize) -> Data {
        let nodes = inst.nodes.len();
        let (dist, scale, symmetric) = match &inst.dist {
            Distances::Euclidean { pos, convention } => {
                let (mut lo, mut hi) = (f64::MAX, f64::MIN);
                for p in pos {
                    lo = lo.min(p.x.min(p.y));
                    hi = hi.max(p.x.max(p.y));
                }
                let span = 2.0 * (hi - lo);
                // Rounded distances are integers, and exact in fixed point below `MAX_FIXED`.
                let rounded = *convention == Convention::Rounded && span <= MAX_FIXED;
                let scale = if rounded { 1.0 } else { scale_for(span, false) };
                let c = Dist::Coords {
                    pos: pos.clone(),
                    scale,
                    rounded,
                };
                let at = |k: usize| c.get(k / nodes, k % nodes);
                let d = (nodes <= DENSE32_MAX)
                    .then(|| dense32(nodes, at))
                    .flatten()
                    .or_else(|| (nodes <= DENSE_MAX).then(|| dense64(nodes, at)))
                    .unwrap_or(c);
                (d, scale, true)
            }
            Distances::Matrix { n, d } => {
                let max = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let scale = scale_for(max, d.iter().all(|v| v.fract() == 0.0));
                let at = |k: usize| (d[k] * scale).round() as i64;
                let m = dense32(*n, at).unwrap_or_else(|| dense64(*n, at));
                (m, scale, inst.dist.is_symmetric())
            }
        };
        let task: Vec<f64> = (0..nodes).map(|i| inst.task(i)).collect();
        let angle = polar_angles(inst);
        let near = neighbours(&dist, inst, nodes, k);
        let big_dist = (1..nodes)
            .map(|i| dist.get(0, i).max(dist.get(i, 0)))
            .max()
            .unwrap_or(1)
            .max(1);
        let listed = inst.fleet.listed();
        let amax = listed
            .iter()
            .map(|r| r.travel_energy_rate)
            .fold(0.0, f64::max);
        let uniform = listed
            .iter()
            .all(|r| r.travel_energy_rate == listed[0].travel_energy_rate);
        let robot = |k: usize| inst.fleet.robot(k).expect("slot within the fleet");
        let slot = |k: usize| {
            let r = robot(k);
            let u = r.usable();
            Slot {
                robot: k,
                weight: if uniform {
                    1
                } else {
                    1 + (1000.0 * r.travel_energy_rate / amax).round() as i64
                },
                alpha: r.travel_energy_rate / scale,
                usable: u + TOLERANCE * u.abs().max(1.0),
                max_sites: r.max_sites.unwrap_or(usize::MAX),
                max_dist: r
                    .max_distance
                    .map_or(i64::MAX, |m| (m * scale * (1.0 + 1e-12)).floor() as i64),
            }
        };
        let slots = robots.iter().map(|&r| slot(r)).collect();
        // A slot's costs and limits follow from its robot's limits (and the fleet's).
        let alike = robots
            .windows(2)
            .all(|w| robot(w[0]).same_limits(&robot(w[1])));
        Data {
            nodes,
            dist,
            scale,
            task,
            near,
            angle,
            symmetric,
            slots,
            unlimited: inst.fleet.is_unlimited(),
            alike,
            big_dist,
        }
    }

    /// Distance from node `i` to node `j` in fixed point.
    #[inline(always)]
    pub(crate) fn d(&self, i: usize, j: usize) -> i64 {
        self.dist.get(i, j)
    }

    /// Number of sites.
    pub(crate) fn sites(&self) -> usize {
        self.nodes - 1
    }

    /// Starting penalties: a unit of excess costs about a long edge.
    pub(crate) fn initial_penalty(&self) -> Penalty {
        let (energy, b) = self.energy_per_excess();
        Penalty {
            energy: energy.clamp(0.1, self.pen_cap().energy),
            dist: 1.0,
            sites: b.max(1.0),
        }
    }

    /// The first weights of the penalties for the objective: under the makespan objective
    /// `MAKESPAN_WEIGHT` times those of `initial_penalty` (capped), since a move that shortens
    /// the longest route gains that many times its distance. From the energy objective's
    /// weights the adaptation took most of a short run to make the limits bind: with the fleets
    /// of their names (`solve --robots K --objective makespan --time-limit 3`, seeds 1-4, side
    /// by side) B-n45-k6, B-n51-k7, P-n55-k15, X-n153-k22 and X-n200-k36 left sites unassigned
    /// in 12 of 20 runs, and in none with these (X-n153-k22's longest route 1373 against 1743,
    /// seed 1). With an unlimited fleet the E and A sets at 2 s and the ten X instances at 5 s
    /// are level (E-n76-k8 88 against 86, X-n1001-k43 2534 against 2535).
    pub(crate) fn first_penalty(&self, makespan: bool) -> Penalty {
        let pen = self.initial_penalty();
        if !makespan {
            return pen;
        }
        let (w, cap) = (super::individual::MAKESPAN_WEIGHT, self.pen_cap());
        Penalty {
            energy: (pen.energy * w).min(cap.energy),
            dist: (pen.dist * w).min(cap.dist),
            sites: (pen.sites * w).min(cap.sites),
        }
    }

    /// Largest weight of each penalty: HGS-CVRP's 1e6 (search units per unit of excess), or 100
    /// times the initial weight where distances are so long that 1e6 would not make a limit
    /// bind (coordinates of 1e10: the search then stayed among plans over the limits).
    pub(crate) fn pen_cap(&self) -> Penalty {
        let (energy, b) = self.energy_per_excess();
        Penalty {
            energy: (100.0 * energy).max(1e6),
            dist: 1e6,
            sites: (100.0 * b).max(1e6),
        }
    }

    /// A typical distance per unit of energy (the largest distance from the depot over the
    /// largest task or travel energy of one leg), and that distance.
    fn energy_per_excess(&self) -> (f64, f64) {
        let max_task = self.task.iter().fold(0.0f64, |m, &t| m.max(t));
        let amax = self.slots.iter().map(|s| s.alpha).fold(0.0f64, f64::max);
        let unit = max_task.max(amax * self.big_dist as f64).max(1e-9);
        let b = self.big_dist as f64;
        (b / unit, b)
    }
}

/// Polar angle of each node around the depot in `[0, 65536)`: of its position, or where the
/// instance gives none, of its point in a FastMap picture of the distances (averaged both ways),
/// so that SWAP* pairs routes by their sectors on explicit instances too. Without it they had no
/// SWAP*: `bench DIR --time-limit 30 --crossings allow` on explicit copies of X-n101-k25 to
/// X-n401-k29 gave 0.476% and 0.287% above the best-known costs (seeds 1, 2), with these
/// angles 0.276% and 0.139%, from coordinates 0.221% (seed 1; `docs/performance.md`).
fn polar_angles(inst: &Instance) -> Vec<i32> {
    let n = inst.nodes.len();
    let pos: Vec<Point> = if inst.has_positions() {
        inst.nodes.iter().filter_map(|v| v.pos).collect()
    } else {
        crate::geometry::fastmap(n, |i, j| 0.5 * (inst.d(i, j) + inst.d(j, i)))
    };
    pos.iter()
        .map(|&p| {
            let a = crate::geometry::polar_angle(pos[0], p);
            ((a / std::f64::consts::TAU * 65536.0) as i32).clamp(0, 65535)
        })
        .collect()
}

/// The `k` nearest sites of every site (by the shorter direction), from a grid over the
/// positions when the instance is large and Euclidean, else by scanning all pairs.
fn neighbours(dist: &Dist, inst: &Instance, nodes: usize, k: usize) -> Vec<Vec<u32>> {
    let k = k.min(nodes.saturating_sub(2));
    let mut near = vec![Vec::new(); nodes];
    if k == 0 {
        return near;
    }
    if nodes > GRID_NEAR_MIN && inst.has_positions() {
        return crate::geometry::neighbours(inst, k);
    }
    let mut cand: Vec<(i64, u32)> = Vec::with_capacity(nodes);
    for (i, out) in near.iter_mut().enumerate().skip(1) {
        cand.clear();
        cand.extend(
            (1..nodes)
                .filter(|&j| j != i)
                .map(|j| (dist.get(i, j).min(dist.get(j, i)), j as u32)),
        );
        cand.select_nth_unstable(k - 1);
        cand.truncate(k);
        cand.sort_unstable();
        *out = cand.iter().map(|c| c.1).collect();
    }
    near
}

#[cfg(test)]
#[path = "data_tests.rs"]
mod tests;
