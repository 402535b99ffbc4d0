//! Makes a plan keep every robot's limits, measured exactly as `plan::Report` measures them:
//! sites are taken off routes that break a limit (the site saving the most first), then put back
//! wherever they fit at least added distance; sites that fit nowhere are left unassigned
//! (`Reason::FleetFull`). Used on the final plan when a fixed fleet cannot serve every site, and as
//! a guard against fixed-point rounding on the bounds.

use crate::model::{Instance, Reason};

/// Length change of inserting `s` between `a` and `b`.
fn gain(inst: &Instance, a: usize, s: usize, b: usize) -> f64 {
    inst.d(a, s) + inst.d(s, b) - inst.d(a, b)
}

/// Whether robot `robot` may drive `sites`.
fn fits(inst: &Instance, robot: usize, sites: &[usize]) -> bool {
    inst.fleet.robot(robot).is_some_and(|r| {
        r.fits(
            sites.len(),
            inst.route_task(sites),
            inst.route_distance(sites),
        )
    })
}

/// Routes `(robot, sites)` made feasible; returns the sites left out.
pub(crate) fn repair(
    inst: &Instance,
    routes: &mut Vec<(usize, Vec<usize>)>,
) -> Vec<(usize, Reason)> {
    let mut out: Vec<usize> = Vec::new();
    for (robot, sites) in routes.iter_mut() {
        let Some(r) = inst.fleet.robot(*robot) else {
            out.append(sites);
            continue;
        };
        while !sites.is_empty() && !fits(inst, *robot, sites) {
            let mut best = (f64::MIN, 0);
            for i in 0..sites.len() {
                let a = if i == 0 { 0 } else { sites[i - 1] };
                let b = sites.get(i + 1).copied().unwrap_or(0);
                let g = gain(inst, a, sites[i], b);
                let score = inst.task(sites[i]) + (r.travel_energy_rate + 1.0) * g;
                if score > best.0 {
                    best = (score, i);
                }
            }
            out.push(sites.remove(best.1));
        }
    }
    out.sort_by(|&a, &b| inst.task(b).total_cmp(&inst.task(a)).then(a.cmp(&b)));
    let mut left = Vec::new();
    for s in out {
        let mut best: Option<(f64, usize, usize)> = None;
        for (k, (robot, sites)) in routes.iter().enumerate() {
            for i in 0..=sites.len() {
                let a = if i == 0 { 0 } else { sites[i - 1] };
                let b = sites.get(i).copied().unwrap_or(0);
                let g = gain(inst, a, s, b);
                if best.is_some_and(|b| b.0 <= g) {
                    continue;
                }
                let mut trial = sites.clone();
                trial.insert(i, s);
                if fits(inst, *robot, &trial) {
                    best = Some((g, k, i));
                }
            }
        }
        match best {
            Some((_, k, i)) => routes[k].1.insert(i, s),
            None => {
                let used: Vec<usize> = routes
                    .iter()
                    .filter(|r| !r.1.is_empty())
                    .map(|r| r.0)
                    .collect();
                let free = match inst.fleet.size() {
                    Some(m) => (0..m).find(|k| !used.contains(k)),
                    None => (0..).find(|k| !routes.iter().any(|r| r.0 == *k)),
                };
                match free.filter(|&k| fits(inst, k, &[s])) {
                    Some(k) => {
                        if let Some(r) = routes.iter_mut().find(|r| r.0 == k) {
                            r.1.push(s);
                        } else {
                            routes.push((k, vec![s]));
                        }
                    }
                    None => left.push((s, Reason::FleetFull)),
                }
            }
        }
    }
    routes.retain(|r| !r.1.is_empty());
    left.sort_by_key(|l| l.0);
    left
}
