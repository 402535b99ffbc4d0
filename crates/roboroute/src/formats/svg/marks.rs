//! The marks of the SVG picture below the routes and above them: the network's arcs or the grid
//! map's obstacle cells, the site
//! circles (area proportional to task energy, hollow grey when unassigned) with their labels,
//! and the depot.

use super::{GREY, Scale, arrowhead, esc, route_style};
use crate::model::{Id, Instance, Point};
use std::collections::{HashMap, HashSet};
use std::fmt::Write;

/// The network's arcs, faint; two-way arcs once, one-way arcs with an arrowhead.
pub(super) fn network(
    o: &mut String,
    net: &crate::graph::Network,
    xy: &dyn Fn(Point) -> (f64, f64),
) {
    let directed: HashSet<(u32, u32)> = net.arcs().map(|(u, v, _)| (u, v)).collect();
    let (mut lines, mut arrows) = (String::new(), String::new());
    for (u, v, _) in net.arcs() {
        let two_way = directed.contains(&(v, u));
        if two_way && u > v {
            continue;
        }
        let (a, b) = (xy(net.pos(u)), xy(net.pos(v)));
        let _ = write!(lines, "M{:.1} {:.1}L{:.1} {:.1}", a.0, a.1, b.0, b.1);
        if !two_way && let Some(head) = arrowhead(&[a, b], 5.0) {
            arrows.push_str(&head);
        }
    }
    let _ = writeln!(
        o,
        "<!-- network: arcs faint, one-way arcs with an arrowhead, closed arcs left out -->"
    );
    if !lines.is_empty() {
        let _ = writeln!(
            o,
            r##"<path class="arcs" d="{lines}" fill="none" stroke="#c8c8c8" stroke-width="0.8"/>"##
        );
    }
    if !arrows.is_empty() {
        let _ = writeln!(
            o,
            r##"<path class="one-way" d="{}" fill="#a0a0a0"/>"##,
            arrows.trim_end()
        );
    }
}

/// The grid map's obstacle cells, dark grey, and the cells the mission blocks, lighter: one
/// rectangle per horizontal run of such cells in a row, so that a warehouse map stays small.
/// `s` is the size of a cell in pixels.
pub(super) fn grid_cells(
    o: &mut String,
    grid: &crate::graph::Grid,
    xy: &dyn Fn(Point) -> (f64, f64),
    s: f64,
) {
    use crate::graph::Cell;
    let _ = writeln!(
        o,
        "<!-- grid map: obstacle cells dark grey, cells closed by the mission lighter -->"
    );
    for (kind, class, fill) in [
        (Cell::Obstacle, "obstacles", "#4d4d4d"),
        (Cell::Blocked, "blocked", "#b3b3b3"),
    ] {
        let mut d = String::new();
        for [x, y, len] in grid.runs(kind) {
            let (px, py) = xy(Point::new(x as f64 - 0.5, y as f64 - 0.5));
            let _ = write!(
                d,
                r#"<rect x="{px:.1}" y="{py:.1}" width="{:.1}" height="{:.1}"/>"#,
                len as f64 * s,
                s
            );
        }
        if !d.is_empty() {
            let _ = writeln!(
                o,
                r#"<g class="{class}" fill="{fill}" shape-rendering="crispEdges">{d}</g>"#
            );
        }
    }
}

/// Radius of a site circle: area proportional to the task energy, with a floor for visibility.
fn radius(task: f64, max_task: f64, sc: &Scale) -> f64 {
    if max_task <= 0.0 {
        sc.r_max * 0.5
    } else {
        (sc.r_max * (task / max_task).sqrt()).max(sc.r_min)
    }
}

pub(super) fn max_task(inst: &Instance) -> f64 {
    (1..inst.nodes.len())
        .map(|i| inst.task(i))
        .fold(0.0, f64::max)
}

/// One circle per site, filled in its robot's colour, hollow grey when unassigned; labels.
pub(super) fn sites(
    o: &mut String,
    inst: &Instance,
    on_route: &[Option<usize>],
    sc: &Scale,
    xy: &dyn Fn(Point) -> (f64, f64),
) {
    let top = max_task(inst);
    let mut labels = String::new();
    for (i, node) in inst.nodes.iter().enumerate().skip(1) {
        let (x, y) = xy(node.pos.unwrap_or(Point::new(0.0, 0.0)));
        let r = radius(node.task_energy, top, sc);
        let id = esc(&node.id.to_string());
        match on_route[i] {
            Some(k) => {
                let c = route_style(k).0;
                let _ = writeln!(
                    o,
                    r#"<circle class="site" data-id="{id}" cx="{x:.1}" cy="{y:.1}" r="{r:.1}" fill="{c}" fill-opacity="0.45" stroke="{c}" stroke-width="{}"/>"#,
                    sc.outline
                );
            }
            None => {
                let _ = writeln!(
                    o,
                    r#"<circle class="site unassigned" data-id="{id}" cx="{x:.1}" cy="{y:.1}" r="{r:.1}" fill="white" stroke="{GREY}" stroke-width="{:.1}" stroke-dasharray="2 1.5"/>"#,
                    sc.outline * 1.5
                );
            }
        }
        if sc.labels {
            let d = r * 0.72 + 1.5;
            let _ = writeln!(
                labels,
                r#"<text x="{:.1}" y="{:.1}">{id}</text>"#,
                x + d,
                y - d
            );
        }
    }
    if !labels.is_empty() {
        let _ = writeln!(
            o,
            r##"<g class="labels" font-size="{}" fill="#222" stroke="white" stroke-width="2.5" paint-order="stroke">"##,
            sc.font
        );
        o.push_str(&labels);
        o.push_str("</g>\n");
    }
}

/// Sites excluded before planning (unreachable on the network), drawn hollow grey where their
/// network node lies.
pub(super) fn excluded_sites(
    o: &mut String,
    inst: &Instance,
    sc: &Scale,
    xy: &dyn Fn(Point) -> (f64, f64),
) {
    let Some(e) = &inst.network else { return };
    if inst.excluded.is_empty() {
        return;
    }
    let by_id: HashMap<&Id, u32> = (0..e.network.len() as u32)
        .map(|v| (e.network.id(v), v))
        .collect();
    for ex in &inst.excluded {
        if let Some(&v) = by_id.get(&ex.id) {
            let (x, y) = xy(e.network.pos(v));
            let r = sc.r_max * 0.5;
            let id = esc(&ex.id.to_string());
            let _ = writeln!(
                o,
                r#"<circle class="site unassigned" data-id="{id}" cx="{x:.1}" cy="{y:.1}" r="{r:.1}" fill="white" stroke="{GREY}" stroke-width="{:.1}" stroke-dasharray="2 1.5"/>"#,
                sc.outline * 1.5
            );
            if sc.labels {
                let _ = writeln!(
                    o,
                    r#"<text x="{:.1}" y="{:.1}" font-size="{}" fill="{GREY}">{id}</text>"#,
                    x + r + 1.5,
                    y - r - 1.5,
                    sc.font
                );
            }
        }
    }
}

/// The depot: a black square, larger than any site, labelled.
pub(super) fn depot(o: &mut String, inst: &Instance, sc: &Scale, (x, y): (f64, f64)) {
    let a = (sc.r_max * 1.1).clamp(5.0, 8.0);
    let _ = writeln!(
        o,
        r#"<rect class="depot" x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="black" stroke="white" stroke-width="1.5"/>"#,
        x - a,
        y - a,
        2.0 * a,
        2.0 * a
    );
    let _ = writeln!(
        o,
        r#"<text x="{:.1}" y="{:.1}" font-size="12" font-weight="bold" stroke="white" stroke-width="3" paint-order="stroke">depot {}</text>"#,
        x + a + 3.0,
        y + a + 11.0,
        esc(&inst.nodes[0].id.to_string())
    );
}
