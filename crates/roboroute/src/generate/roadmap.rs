//! Warehouse roadmaps (`roboroute generate --roadmap`): a grid of aisles, one-way and
//! alternating, joined by two-way cross-aisles of which some lanes are closed, and missions on
//! them written with their network.

use super::{
    Settings, SplitMix64, capacity, head, on_network, placeholder_fleet, sample, tail,
    task_energies,
};
use crate::error::{Error, Result};
use crate::graph::{Arc, ArcStatus, Network};
use crate::model::{Id, Node, Point};
use std::fmt::Write;
use std::sync::Arc as Shared;

/// The lanes of a warehouse roadmap of `columns x rows` nodes `spacing` apart (node `(c, r)` has
/// the id `"c{c}r{r}"`, index `r * columns + c`): aisles run along the columns, one-way and
/// alternating in direction except the two outer ones, which are two-way; cross-aisles run along
/// every `cross`-th row and the first and last rows, two-way, and `closed` of the inner
/// cross-aisle lanes (a fraction) are closed. Every node can reach every other.
pub fn roadmap(
    columns: usize,
    rows: usize,
    cross: usize,
    closed: f64,
    rng: &mut SplitMix64,
) -> (Vec<Id>, Vec<Point>, Vec<Arc>) {
    let at = |c: usize, r: usize| (r * columns + c) as u32;
    let mut ids = Vec::new();
    let mut pos = Vec::new();
    for r in 0..rows {
        for c in 0..columns {
            ids.push(Id::Name(format!("c{c}r{r}")));
            pos.push(Point::new(c as f64, r as f64));
        }
    }
    let mut arcs = Vec::new();
    for c in 0..columns {
        let outer = c == 0 || c + 1 == columns;
        for r in 0..rows.saturating_sub(1) {
            let (from, to) = if c % 2 == 0 {
                (at(c, r), at(c, r + 1))
            } else {
                (at(c, r + 1), at(c, r))
            };
            let status = if outer {
                ArcStatus::TwoWay
            } else {
                ArcStatus::OneWay
            };
            arcs.push(Arc {
                from,
                to,
                length: 1.0,
                status,
            });
        }
    }
    for r in 0..rows {
        if r % cross.max(1) != 0 && r + 1 != rows {
            continue;
        }
        let inner = r != 0 && r + 1 != rows;
        for c in 0..columns.saturating_sub(1) {
            let shut = inner && (rng.next_u64() as f64 / u64::MAX as f64) < closed;
            let status = if shut {
                ArcStatus::Closed
            } else {
                ArcStatus::TwoWay
            };
            arcs.push(Arc {
                from: at(c, r),
                to: at(c + 1, r),
                length: 1.0,
                status,
            });
        }
    }
    (ids, pos, arcs)
}

/// A mission on a warehouse [`roadmap`] with lanes `spacing` long: the depot at the middle of the
/// first row, `s.sites` sites on distinct random other nodes.
pub fn roadmap_mission(columns: usize, rows: usize, spacing: f64, s: &Settings) -> Result<String> {
    s.check()?;
    if columns < 2 || rows < 2 || columns * rows <= s.sites || spacing.is_nan() || spacing <= 0.0 {
        return Err(Error::Invalid("generate: the roadmap needs at least 2 x 2 nodes, more nodes than sites and a positive spacing".into()));
    }
    let mut rng = SplitMix64::new(s.seed);
    let (ids, mut pos, mut arcs) = roadmap(columns, rows, 10, 0.1, &mut rng);
    pos.iter_mut()
        .for_each(|p| *p = Point::new(p.x * spacing, p.y * spacing));
    arcs.iter_mut().for_each(|a| a.length *= spacing);
    let depot = (columns / 2) as u32;
    let others: Vec<u32> = (0..ids.len() as u32).filter(|&v| v != depot).collect();
    let picks: Vec<u32> = sample(&mut rng, others.len(), s.sites)
        .into_iter()
        .map(|k| others[k])
        .collect();
    let tasks = task_energies(&mut rng, s);
    let net = Network::new(ids.clone(), pos.clone(), &arcs);
    let mut nodes = vec![Node {
        id: ids[depot as usize].clone(),
        pos: Some(pos[depot as usize]),
        task_energy: 0.0,
    }];
    for (k, &v) in picks.iter().enumerate() {
        nodes.push(Node {
            id: ids[v as usize].clone(),
            pos: Some(pos[v as usize]),
            task_energy: tasks[k] as f64,
        });
    }
    let node_of = std::iter::once(depot)
        .chain(picks.iter().copied())
        .collect();
    let inst = on_network(
        s.name.clone(),
        nodes,
        placeholder_fleet(s),
        Shared::new(net),
        node_of,
    );
    let cap = capacity(&inst, s.robots)?;
    let mut out = String::new();
    head(&mut out, s);
    let _ = writeln!(out, "  \"depot\": {{\"id\": \"{}\"}},", ids[depot as usize]);
    tail(&mut out, s, cap);
    let _ = writeln!(out, "  \"sites\": [");
    for (k, &v) in picks.iter().enumerate() {
        let _ = writeln!(
            out,
            "    {{\"id\": \"{}\", \"task_energy\": {}}},",
            ids[v as usize], tasks[k]
        );
    }
    out.truncate(out.len() - 2);
    let _ = writeln!(out, "\n  ],\n  \"network\": {{\n    \"nodes\": [");
    for (v, id) in ids.iter().enumerate() {
        let sep = if v + 1 < ids.len() { "," } else { "" };
        let _ = writeln!(
            out,
            "      {{\"id\": \"{id}\", \"x\": {}, \"y\": {}}}{sep}",
            pos[v].x, pos[v].y
        );
    }
    let _ = writeln!(out, "    ],\n    \"arcs\": [");
    for (k, a) in arcs.iter().enumerate() {
        let status = match a.status {
            ArcStatus::TwoWay => "two-way",
            ArcStatus::OneWay => "one-way",
            ArcStatus::Closed => "closed",
        };
        let sep = if k + 1 < arcs.len() { "," } else { "" };
        let (f, t) = (&ids[a.from as usize], &ids[a.to as usize]);
        let _ = writeln!(
            out,
            "      {{\"from\": \"{f}\", \"to\": \"{t}\", \"length\": {}, \"status\": \"{status}\"}}{sep}",
            a.length
        );
    }
    let _ = writeln!(out, "    ]\n  }}\n}}");
    Ok(out)
}
