//! Nested routes: a crossing-free construction for many robots around a depot, built so that
//! most robots drive out to the part of the plane they serve instead of along a whole sector.
//!
//! The sweep's clusters (Gillett & Miller 1974) are thin sectors: with hundreds of routes each
//! reaches from the depot to the edge of the plane and back, and crossing-free plans grown from
//! it keep that shape (on Leuven1 their routes drive 91364 between sites against 52339 in the
//! search's plan with crossings). Here the sites, in polar order around the depot, are cut into
//! wedges of `bands` robots' task energy, and in each wedge the routes are peeled from the
//! outside in:
//!
//! - A route first takes the vertices of the convex hull of the wedge's sites left and the
//!   depot, so that its polygon (the route closed at the depot) holds every site left.
//! - It then takes the farthest vertices of the hull of the sites left that still fit, each
//!   only where the dent it makes in the route holds no site left.
//! - It visits its sites in polar order; the next route is peeled from the sites left, inside it.
//!
//! A wedge whose routes cross (the dents are checked one at a time, not against the routes
//! still to come) or break a limit is cut into sectors instead, as by the sweep. Each tour is
//! then improved by 2-opt and Or-opt moves whose new segments cross no other route of its
//! wedge. Wedges span disjoint ranges of polar angle of less than half a turn, and a route
//! stays inside the cone of its wedge, so routes of different wedges do not cross; a wedge is
//! never cut between sites on one ray from the depot. `nested_cheapest` tries several wedge
//! sizes (`NESTED_BANDS`) and keeps the shortest plan: on Flanders1 (20,000 sites, 8 robots to
//! a wedge) 8512817 against 10.8 M for the sweep; `solve --method nested` takes 0.9 s there.

use super::fenced_tour::{closed, improve};
use super::polar_order;
use crate::geometry::{crosses, polar_angle};
use crate::model::{Instance, Point, Robot};
use crate::plan::Plan;
use std::f64::consts::PI;

/// Share of `bands` robots' usable energy that the sites of one wedge take: the slack lets the
/// peeling fill its routes.
const FILL: f64 = 0.97;

/// The sites of `inst` in nested routes, `bands` robots' task energy to a wedge (see the module
/// header), or `None` when the instance has no positions, the robots differ, a site fits no
/// robot alone, or a fixed fleet is too small for the routes built.
///
/// ```
/// use roboroute::{construct, formats, geometry};
/// let sites: Vec<String> = (0..400)
///     .map(|k| {
///         let (x, y) = ((k * 37) % 101 - 50, (k * 61) % 103 - 51);
///         format!(r#"{{"id": {}, "x": {x}, "y": {y}, "task_energy": 1}}"#, k + 1)
///     })
///     .collect();
/// let text = format!(
///     r#"{{"depot": {{"id": 0, "x": 0, "y": 0}}, "sites": [{}],
///         "robots": [{{"count": 60, "capacity": 10}}]}}"#,
///     sites.join(", ")
/// );
/// let inst = formats::load_text(&text, "m.json", None, &Default::default()).unwrap();
/// let plan = construct::nested(&inst, 4).unwrap();
/// assert!(roboroute::plan::Report::new(&inst, &plan).feasible);
/// let pos = |i: usize| inst.nodes[i].pos.unwrap();
/// let routes: Vec<Vec<_>> = plan.routes.iter()
///     .map(|r| std::iter::once(0).chain(r.sites.iter().copied()).chain([0]).map(pos).collect())
///     .collect();
/// assert_eq!(geometry::count_crossings(pos(0), &routes), 0);
/// ```
pub fn nested(inst: &Instance, bands: usize) -> Option<Plan> {
    let robot = usable_robot(inst)?;
    nested_with(inst, &Polar::new(inst), &robot, bands)
}

/// Numbers of robots' task energy to a wedge that `nested_cheapest` tries. On the XXL instances
/// the cheapest plan comes from 3 (Brussels1, Ghent2, Flanders2), 4 (Leuven1, Ghent1), 8
/// (Antwerp1, Flanders1) or 16 (Leuven2).
pub const NESTED_BANDS: [usize; 6] = [3, 4, 6, 8, 12, 16];

/// How many of the plans of `NESTED_BANDS` get their tours improved in `nested_cheapest` from
/// `IMPROVED_FROM` sites: those shortest before it (below, all of them). Improved, the peeled
/// routes lose a half to nine tenths of their length, and the order changes: on the ten XXL
/// instances (3000 to 30,000 sites) the shortest after it was the shortest before it on six,
/// and among the three shortest on all ten (Flanders1: 8 bands, the second shortest before;
/// Flanders2: 3 bands, the third), so that their plans are the same. Improving three of six
/// plans took `solve Flanders2.vrp --method nested` from 1.62-1.70 s to 1.08-1.14 s. On fewer
/// sites, and fewer and longer routes, the order changes more: with three, X-n120-k6's plan
/// cost 16665 against 15325, E-n101-k8's 882 against 844.
const IMPROVED: usize = 3;

/// Fewest sites for which `nested_cheapest` improves only `IMPROVED` plans.
const IMPROVED_FROM: usize = 2500;

/// The shortest crossing-free plan of `nested` over `NESTED_BANDS` (the robots are alike, so
/// the shortest spends the least energy), or `None` when there is none.
pub fn nested_cheapest(inst: &Instance) -> Option<Plan> {
    nested_cheapest_until(inst, &mut || false)
}

/// `nested_cheapest`, asking `stop` after each number of `NESTED_BANDS` has its routes, and
/// before improving the tours of each plan but the first: when it answers true, the shortest
/// crossing-free plan of those improved so far, the first from the routes shortest before
/// improvement (a caller's deadline, or a chance to report progress: the six plans take a
/// second on 30,000 sites).
///
/// ```
/// use roboroute::{construct, formats};
/// let sites: Vec<String> = (0..200)
///     .map(|k| format!(r#"{{"id": {}, "x": {}, "y": {}, "task_energy": 1}}"#,
///                      k + 1, (k * 37) % 101 - 50, (k * 61) % 103 - 51))
///     .collect();
/// let text = format!(
///     r#"{{"depot": {{"id": 0, "x": 0, "y": 0}}, "sites": [{}],
///         "robots": [{{"count": 40, "capacity": 10}}]}}"#,
///     sites.join(", ")
/// );
/// let inst = formats::load_text(&text, "m.json", None, &Default::default()).unwrap();
/// let mut asked = 0;
/// let first = construct::nested_cheapest_until(&inst, &mut || { asked += 1; true });
/// assert_eq!(asked, 1, "stopped after the first number of bands");
/// assert_eq!(first.unwrap().routes, construct::nested(&inst, 3).unwrap().routes);
/// let mut asked = 0;
/// let all = construct::nested_cheapest_until(&inst, &mut || { asked += 1; false });
/// // Six numbers of bands, then five more plans improved.
/// assert_eq!(asked, 2 * construct::NESTED_BANDS.len() - 1);
/// assert_eq!(all.unwrap().routes, construct::nested_cheapest(&inst).unwrap().routes);
/// ```
pub fn nested_cheapest_until(inst: &Instance, stop: &mut dyn FnMut() -> bool) -> Option<Plan> {
    let robot = usable_robot(inst)?;
    let polar = Polar::new(inst);
    // Every plan first, then the crossing check from the shortest on until one passes: the
    // check of a whole plan is the dearest part on many sites (a third of `solve --method
    // nested` on 60,000 sites, when it ran on each plan shorter than the best so far), and
    // the shortest plan passes it nearly always. The plan kept is the same: the shortest that
    // passes, the first of equals. On many sites only the tours of the `IMPROVED` plans
    // shortest before improvement are improved.
    let mut peeled: Vec<(f64, usize, Wedges)> = Vec::new();
    for (k, bands) in NESTED_BANDS.into_iter().enumerate() {
        if let Some(wedges) = wedges_with(inst, &polar, &robot, bands) {
            let length = wedges
                .iter()
                .flatten()
                .map(|r| inst.route_distance(r))
                .sum();
            peeled.push((length, k, wedges));
        }
        if stop() {
            break;
        }
    }
    let kept = if inst.n_sites() >= IMPROVED_FROM {
        IMPROVED
    } else {
        NESTED_BANDS.len()
    };
    // The shortest before improvement first; `stop` is asked again before each but the first.
    peeled.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut made: Vec<(f64, usize, Plan)> = Vec::new();
    for (_, k, wedges) in peeled.into_iter().take(kept) {
        if !made.is_empty() && stop() {
            break;
        }
        let plan = improved(inst, &polar, wedges);
        let length = plan
            .routes
            .iter()
            .map(|r| inst.route_distance(&r.sites))
            .sum();
        made.push((length, k, plan));
    }
    // Of plans of equal length, the first in the order of `NESTED_BANDS`.
    made.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    made.into_iter().map(|m| m.2).find(|plan| {
        let routes: Vec<Vec<usize>> = plan.routes.iter().map(|r| r.sites.clone()).collect();
        !polar.cross(&routes)
    })
}

/// The robot every route gets, when the instance has positions and its robots are alike.
fn usable_robot(inst: &Instance) -> Option<Robot> {
    if !inst.has_positions() || !inst.fleet.is_uniform() {
        return None;
    }
    inst.fleet.robot(0)
}

/// `nested` on the instance's `polar` order, every route for `robot`.
fn nested_with(inst: &Instance, polar: &Polar, robot: &Robot, bands: usize) -> Option<Plan> {
    Some(improved(
        inst,
        polar,
        wedges_with(inst, polar, robot, bands)?,
    ))
}

/// The routes of each wedge of a plan, wedge by wedge.
type Wedges = Vec<Vec<Vec<usize>>>;

/// The routes of each wedge of `nested_with`, before their tours are improved.
fn wedges_with(inst: &Instance, polar: &Polar, robot: &Robot, bands: usize) -> Option<Wedges> {
    if bands == 0 {
        return None;
    }
    let limit = bands as f64 * robot.usable() * FILL;
    // The wedges first (cheap: the peel is the plan's cost), each with the fewest routes it
    // can take, as a robot's energy and site count bound them. A fixed fleet too small for the
    // routes built so far and the fewest the wedges left can take ends the plan early: on
    // Flanders2 with `--robots 260` (256 robots' task energy) every wedge of 3 robots' energy
    // at `FILL` takes 3 routes, 264 in all, and each plan took a second to be found too large.
    let fewest = |wedge: &[usize]| {
        let by_task = (task(inst, wedge) / robot.usable() - 1e-9).ceil().max(0.0) as usize;
        let by_count = robot
            .max_sites
            .map_or(1, |m| wedge.len().div_ceil(m.max(1)));
        by_task.max(by_count)
    };
    let mut wedges = Vec::new();
    let mut from = 0;
    while from < polar.order.len() {
        let to = polar.wedge_end(inst, from, limit);
        wedges.push((from, to, fewest(&polar.order[from..to])));
        from = to;
    }
    let mut fewest_after: usize = wedges.iter().map(|w| w.2).sum();
    let (mut built, mut routes) = (0, Vec::new());
    for &(from, to, least) in &wedges {
        let wedge = &polar.order[from..to];
        fewest_after -= least;
        let too_many = |built: usize| inst.fleet.size().is_some_and(|m| built + fewest_after > m);
        if too_many(built + least) {
            return None;
        }
        let spans = polar.angle[wedge[wedge.len() - 1]] - polar.angle[wedge[0]];
        let peeled = if spans < PI {
            polar.peel(inst, robot, wedge)
        } else {
            None
        };
        let rs = match peeled.filter(|rs| !polar.cross(rs)) {
            Some(rs) => rs,
            None => polar.sectors(inst, robot, wedge)?,
        };
        built += rs.len();
        if too_many(built) {
            return None;
        }
        routes.push(rs);
    }
    Some(routes)
}

/// The plan of the routes of `wedges`, their tours improved within each wedge.
fn improved(inst: &Instance, polar: &Polar, mut wedges: Wedges) -> Plan {
    for rs in &mut wedges {
        improve(&polar.pos, &polar.angle, inst, rs);
    }
    Plan::from_routes(wedges.into_iter().flatten().collect())
}

/// Positions and polar angles around the depot, and the sites in polar order from the widest
/// gap between two angles (so that no wedge wraps around it).
struct Polar {
    pos: Vec<Point>,
    /// Angle of each node, unwrapped from the start of `order` (in `[a0, a0 + 2 pi)`).
    angle: Vec<f64>,
    radius: Vec<f64>,
    /// Rank of each site in `order`.
    rank: Vec<usize>,
    order: Vec<usize>,
    /// Whether every coordinate is a whole number of at most 2^25 in size, so that
    /// orientations (`orient`) are exact: the hull is then kept as vertices leave it
    /// (`hull_without`), with the same vertices as one renewed whole.
    exact: bool,
}

impl Polar {
    fn new(inst: &Instance) -> Polar {
        let pos: Vec<Point> = inst
            .nodes
            .iter()
            .map(|n| n.pos.unwrap_or(Point::new(0.0, 0.0)))
            .collect();
        let mut angle: Vec<f64> = pos.iter().map(|&p| polar_angle(pos[0], p)).collect();
        let radius: Vec<f64> = pos.iter().map(|p| pos[0].dist(p)).collect();
        let order = polar_order(inst);
        if let Some(&first) = order.first() {
            let a0 = angle[first];
            for &s in &order {
                angle[s] = a0 + (angle[s] - a0).rem_euclid(2.0 * PI);
            }
        }
        let mut rank = vec![0; pos.len()];
        for (k, &s) in order.iter().enumerate() {
            rank[s] = k;
        }
        let whole = |v: f64| v.fract() == 0.0 && v.abs() <= (1u64 << 25) as f64;
        let exact = pos.iter().all(|p| whole(p.x) && whole(p.y));
        Polar {
            pos,
            angle,
            radius,
            rank,
            order,
            exact,
        }
    }

    /// End (exclusive) of the wedge that starts at `order[from]`: sites up to `limit` task
    /// energy, never ending inside a ray of sites at one angle unless the ray is all it has.
    fn wedge_end(&self, inst: &Instance, from: usize, limit: f64) -> usize {
        let (mut to, mut task) = (from, 0.0);
        while to < self.order.len() && (to == from || task + inst.task(self.order[to]) <= limit) {
            task += inst.task(self.order[to]);
            to += 1;
        }
        let ray = |k: usize| self.angle[self.order[k]];
        let n = self.order.len();
        let mut end = to;
        while end > from && end < n && ray(end) == ray(end - 1) {
            end -= 1;
        }
        if end > from {
            return end;
        }
        // The wedge is one ray: it takes the whole ray.
        while to < n && ray(to) == ray(to - 1) {
            to += 1;
        }
        to
    }

    /// The wedge cut in polar order into routes as full as the robot allows, never between two
    /// sites of one ray while the route has others; `None` when a site fits no robot alone.
    fn sectors(&self, inst: &Instance, robot: &Robot, wedge: &[usize]) -> Option<Vec<Vec<usize>>> {
        let mut routes: Vec<Vec<usize>> = Vec::new();
        let mut cur: Vec<usize> = Vec::new();
        for &s in wedge {
            cur.push(s);
            if fits(inst, robot, &cur) {
                continue;
            }
            cur.pop();
            if cur.is_empty() {
                return None;
            }
            let on_ray = cur
                .iter()
                .rev()
                .take_while(|&&c| self.angle[c] == self.angle[s])
                .count();
            let mut next = if on_ray < cur.len() {
                cur.split_off(cur.len() - on_ray)
            } else {
                Vec::new()
            };
            routes.push(std::mem::take(&mut cur));
            next.push(s);
            if !fits(inst, robot, &next) {
                // The ray does not fit one robot: it is cut.
                let s = next.pop()?;
                if !next.is_empty() {
                    routes.push(next);
                }
                next = vec![s];
                if !fits(inst, robot, &next) {
                    return None;
                }
            }
            cur = next;
        }
        if !cur.is_empty() {
            routes.push(cur);
        }
        Some(routes)
    }

    /// Whether two of `routes` cross.
    fn cross(&self, routes: &[Vec<usize>]) -> bool {
        let lines: Vec<Vec<Point>> = routes
            .iter()
            .map(|r| closed(r).into_iter().map(|s| self.pos[s]).collect())
            .collect();
        crosses(self.pos[0], &lines)
    }
}

/// Task energy of the sites of `r`.
fn task(inst: &Instance, r: &[usize]) -> f64 {
    r.iter().map(|&s| inst.task(s)).sum()
}

/// Whether `robot` may take the route of sites `r`.
fn fits(inst: &Instance, robot: &Robot, r: &[usize]) -> bool {
    robot.fits(r.len(), task(inst, r), inst.route_distance(r))
}

#[path = "nested_hull.rs"]
mod hull;

#[path = "nested_peel.rs"]
mod peel;

#[cfg(test)]
#[path = "nested_tests.rs"]
mod tests;
