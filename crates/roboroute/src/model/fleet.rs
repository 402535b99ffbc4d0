//! Robots and their limits.
//!
//! A robot's route is feasible when (seed paper, Section 3, generalised as its conclusion
//! suggests): `task + alpha * distance <= capacity - reserve`, the number of sites is at most
//! `max_sites` and the distance at most `max_distance`. The paper's own method uses a strict `<`
//! on energy (see `construct::paper`); everything else uses `<=` with a relative tolerance of
//! `1e-9`, so that a plan computed in another order of summation is not judged over its limit.

use super::Id;

/// Relative tolerance for comparing a measure with its bound.
pub const TOLERANCE: f64 = 1e-9;

/// One robot: its energy capacity and its limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub id: Id,
    /// Energy capacity `E_k-cap`.
    pub capacity: f64,
    /// Travel-energy rate alpha of `f(d) = alpha * d`.
    pub travel_energy_rate: f64,
    /// Energy that must remain when the robot is back at the depot.
    pub reserve: f64,
    /// At most this many sites on the route.
    pub max_sites: Option<usize>,
    /// The route's length at most this.
    pub max_distance: Option<f64>,
}

/// The first limit a route breaks.
#[derive(Clone, Debug, PartialEq)]
pub enum LimitBroken {
    Energy { energy: f64, bound: f64 },
    Sites { sites: usize, bound: usize },
    Distance { distance: f64, bound: f64 },
}

impl std::fmt::Display for LimitBroken {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LimitBroken::Energy { energy, bound } => {
                write!(
                    f,
                    "energy {energy:.6} exceeds capacity less reserve {bound:.6}"
                )
            }
            LimitBroken::Sites { sites, bound } => {
                write!(f, "{sites} sites exceed max_sites {bound}")
            }
            LimitBroken::Distance { distance, bound } => {
                write!(f, "distance {distance:.6} exceeds max_distance {bound:.6}")
            }
        }
    }
}

fn within(value: f64, bound: f64) -> bool {
    value <= bound + TOLERANCE * bound.abs().max(1.0)
}

impl Robot {
    /// A robot with capacity `capacity` and travel-energy rate `alpha`, no other limit.
    pub fn new(id: Id, capacity: f64, alpha: f64) -> Self {
        Robot {
            id,
            capacity,
            travel_energy_rate: alpha,
            reserve: 0.0,
            max_sites: None,
            max_distance: None,
        }
    }

    /// Energy of a route with total task energy `task` and length `distance`.
    #[inline]
    pub fn energy(&self, task: f64, distance: f64) -> f64 {
        task + self.travel_energy_rate * distance
    }

    /// The energy a route may spend: capacity less reserve.
    #[inline]
    pub fn usable(&self) -> f64 {
        self.capacity - self.reserve
    }

    /// The first limit broken by a route of `sites` sites, task energy `task` and length
    /// `distance`, or `None` when it keeps them all.
    pub fn broken(&self, sites: usize, task: f64, distance: f64) -> Option<LimitBroken> {
        let energy = self.energy(task, distance);
        if !within(energy, self.usable()) {
            return Some(LimitBroken::Energy {
                energy,
                bound: self.usable(),
            });
        }
        if let Some(bound) = self.max_sites
            && sites > bound
        {
            return Some(LimitBroken::Sites { sites, bound });
        }
        if let Some(bound) = self.max_distance
            && !within(distance, bound)
        {
            return Some(LimitBroken::Distance { distance, bound });
        }
        None
    }

    /// Whether a route keeps every limit.
    #[inline]
    pub fn fits(&self, sites: usize, task: f64, distance: f64) -> bool {
        self.broken(sites, task, distance).is_none()
    }

    /// Whether `other` is the same robot but for its id (interchangeable in a plan).
    pub fn same_limits(&self, other: &Robot) -> bool {
        self.capacity == other.capacity
            && self.travel_energy_rate == other.travel_energy_rate
            && self.reserve == other.reserve
            && self.max_sites == other.max_sites
            && self.max_distance == other.max_distance
    }
}

/// Most robots a fixed fleet may list. Each robot is a route slot of the search, so a count
/// from user input (a mission's `count`, `--robots`) is checked against it before robots are
/// made: a count of 10^18 would otherwise exhaust memory.
pub const MAX_ROBOTS: usize = 10_000;

/// The robots available: a fixed list, or as many copies of one robot as a plan needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Fleet {
    robots: Vec<Robot>,
    unlimited: bool,
}

impl Fleet {
    /// Exactly these robots (the paper's `m` robots, possibly different).
    pub fn fixed(robots: Vec<Robot>) -> Self {
        Fleet {
            robots,
            unlimited: false,
        }
    }

    /// As many robots like `robot` as needed (the default for CVRPLIB instances).
    pub fn unlimited(robot: Robot) -> Self {
        Fleet {
            robots: vec![robot],
            unlimited: true,
        }
    }

    /// `Some(m)` for a fixed fleet of `m` robots, `None` for an unlimited one.
    pub fn size(&self) -> Option<usize> {
        (!self.unlimited).then_some(self.robots.len())
    }

    /// Whether robots are added as needed.
    pub fn is_unlimited(&self) -> bool {
        self.unlimited
    }

    /// Robot number `k` (0-based), if the fleet has one; an unlimited fleet's robots are copies of
    /// its first one, numbered `k + 1`.
    pub fn robot(&self, k: usize) -> Option<Robot> {
        if self.unlimited {
            let mut r = self.robots[0].clone();
            r.id = Id::Num(k as u64 + 1);
            Some(r)
        } else {
            self.robots.get(k).cloned()
        }
    }

    /// The robots as listed (one template for an unlimited fleet).
    pub fn listed(&self) -> &[Robot] {
        &self.robots
    }

    /// Mutable access to the listed robots (to override a capacity or a limit for all).
    pub fn listed_mut(&mut self) -> &mut [Robot] {
        &mut self.robots
    }

    /// Whether every robot is the same but for its id.
    pub fn is_uniform(&self) -> bool {
        self.robots.windows(2).all(|w| w[0].same_limits(&w[1]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn energy_counts_travel_and_reserve() {
        let mut r = Robot::new(Id::Num(1), 100.0, 2.0);
        assert!(r.fits(3, 60.0, 20.0));
        r.reserve = 1.0;
        assert!(matches!(
            r.broken(3, 60.0, 20.0),
            Some(LimitBroken::Energy { .. })
        ));
    }

    #[test]
    fn site_and_distance_limits() {
        let mut r = Robot::new(Id::Num(1), 1e9, 0.0);
        r.max_sites = Some(2);
        r.max_distance = Some(10.0);
        assert!(r.fits(2, 0.0, 10.0));
        assert_eq!(
            r.broken(3, 0.0, 1.0),
            Some(LimitBroken::Sites { sites: 3, bound: 2 })
        );
        assert!(matches!(
            r.broken(1, 0.0, 10.1),
            Some(LimitBroken::Distance { .. })
        ));
    }

    #[test]
    fn unlimited_fleet_numbers_its_copies() {
        let f = Fleet::unlimited(Robot::new(Id::Num(1), 10.0, 0.0));
        assert_eq!(f.size(), None);
        assert_eq!(f.robot(4).unwrap().id, Id::Num(5));
    }
}
