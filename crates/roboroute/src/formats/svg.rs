//! An SVG picture of a plan, like the seed paper's Figures 1-4 (Section 4.1): the depot, the sites
//! as circles whose area is proportional to their task energy, each robot's route in its own
//! colour and dash pattern with arrowheads for the direction of travel, the sites left unassigned
//! as hollow grey circles, a title with the plan's totals and a legend with each robot's energy
//! against its capacity (and the tightest other limit when that is not the energy).
//!
//! On a network the faint arcs are drawn (one-way arcs with an arrow; closed arcs are not part of
//! the network and are left out) and every route follows its expanded path. On a grid map the
//! arcs are not drawn (they would be every pair of neighbouring cells); the obstacle cells are
//! drawn instead, dark grey, one rectangle per horizontal run of them in a row (cells the mission
//! blocks lighter), and the picture is the map file's way up (row 0 at the top).
//!
//! The picture is self-contained (no external resources). Plane and network coordinates have y
//! up, so they are flipped (grid rows grow downwards already and are not); the map is fitted to a fixed width with margins, aspect preserved. Above a few hundred
//! sites the labels are dropped and strokes thinned, so that a 4000-site plan stays a file of a
//! few hundred kilobytes.

mod legend;
mod marks;

use crate::error::{Error, Result};
use crate::model::{Instance, Point};
use crate::plan::Report;
use legend::{heading, legend};
use marks::{depot, excluded_sites, grid_cells, network, sites};
use std::fmt::Write;

/// Width of the map area, in pixels.
const MAP: f64 = 800.0;
/// Height of the title band.
const TOP: f64 = 64.0;
/// Width of the legend panel.
const PANEL: f64 = 490.0;
/// Height of one legend row.
const ROW: f64 = 17.0;
/// Legend rows at most (the rest is summed up in one row).
const MAX_ROWS: usize = 80;
/// Sites are labelled with their ids up to this many sites.
const LABELS_UP_TO: usize = 300;
/// Unassigned sites listed by name in the legend.
const LISTED: usize = 8;

/// The Okabe-Ito colours (distinguishable with the common colour-vision deficiencies) without
/// their black and pale yellow, completed with three dark colours of Paul Tol's "muted" palette;
/// all dark enough for thin lines on white.
const PALETTE: [&str; 9] = [
    "#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#332288", "#999933",
    "#882255",
];
/// Dash patterns, in multiples of the stroke width; combined with the palette they give 36
/// distinct styles before one repeats.
const DASHES: [&str; 4] = ["", "4 2", "1 1.6", "5 2 1 2"];
const GREY: &str = "#8a8a8a";

/// Colour and dash pattern (in multiples of the stroke width) of route `k`.
pub fn route_style(k: usize) -> (&'static str, &'static str) {
    (
        PALETTE[k % PALETTE.len()],
        DASHES[(k / PALETTE.len()) % DASHES.len()],
    )
}

/// Escapes text for XML content and attribute values.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Maps plane coordinates (y up, or y down on a grid map) to picture pixels (y down).
struct Frame {
    minx: f64,
    miny: f64,
    maxy: f64,
    /// Whether y is flipped (false on a grid map, whose rows grow downwards).
    flip: bool,
    s: f64,
    ox: f64,
    oy: f64,
    /// Width and height of the map area.
    width: f64,
    height: f64,
}

impl Frame {
    fn new(points: impl Iterator<Item = Point>, pad: f64, flip: bool) -> Frame {
        let (mut minx, mut miny, mut maxx, mut maxy) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for p in points {
            minx = minx.min(p.x);
            miny = miny.min(p.y);
            maxx = maxx.max(p.x);
            maxy = maxy.max(p.y);
        }
        if minx > maxx {
            (minx, miny, maxx, maxy) = (0.0, 0.0, 0.0, 0.0);
        }
        let (dx, dy) = (maxx - minx, maxy - miny);
        let inner = MAP - 2.0 * pad;
        let s = match (dx > 0.0, dy > 0.0) {
            (true, true) => (inner / dx).min(inner / dy),
            (true, false) => inner / dx,
            (false, true) => inner / dy,
            (false, false) => 1.0,
        };
        // A wide instance gets a lower map (at least 320 px), a tall one a narrower one (at
        // least 480 px), so that the legend sits beside the picture.
        let height = (dy * s + 2.0 * pad).max(320.0);
        let width = (dx * s + 2.0 * pad).max(480.0);
        Frame {
            minx,
            miny,
            maxy,
            flip,
            s,
            ox: (width - dx * s) / 2.0,
            oy: TOP + (height - dy * s) / 2.0,
            width,
            height,
        }
    }

    fn map(&self, p: Point) -> (f64, f64) {
        let dy = if self.flip {
            self.maxy - p.y
        } else {
            p.y - self.miny
        };
        (self.ox + (p.x - self.minx) * self.s, self.oy + dy * self.s)
    }
}

/// Sizes that depend on the number of sites.
struct Scale {
    route: f64,
    outline: f64,
    r_max: f64,
    r_min: f64,
    font: f64,
    labels: bool,
}

impl Scale {
    fn new(n: usize) -> Scale {
        let spacing = (MAP * MAP / n.max(1) as f64).sqrt();
        let r_max = (0.28 * spacing).clamp(2.5, 13.0);
        let (route, outline) = match n {
            0..=100 => (2.2, 1.0),
            101..=1000 => (1.3, 0.7),
            _ => (0.8, 0.4),
        };
        Scale {
            route,
            outline,
            r_max,
            r_min: (0.3 * r_max).clamp(1.0, 3.0),
            font: if n <= 60 { 11.0 } else { 8.0 },
            labels: n <= LABELS_UP_TO,
        }
    }
}

/// Renders `report`, a plan of `inst`, as an SVG picture titled `title`.
///
/// Fails with [`Error::Invalid`] when the instance has no positions (explicit distance matrix).
pub fn render(inst: &Instance, report: &Report, title: &str) -> Result<String> {
    if !inst.has_positions() {
        return Err(Error::Invalid(format!(
            "cannot draw {}: the instance has no coordinates (its distances are an explicit matrix)",
            inst.name
        )));
    }
    let pos = |i: usize| {
        inst.nodes
            .get(i)
            .and_then(|n| n.pos)
            .unwrap_or(Point::new(0.0, 0.0))
    };
    let n = inst.n_sites();
    let sc = Scale::new(n);
    let grid = inst.network.as_ref().and_then(|e| e.grid.as_deref());
    // The corners of a grid's cells (cell (x, y) spans x - 0.5 .. x + 0.5), or every network node.
    let corners: Vec<Point> = grid.map_or(Vec::new(), |g| {
        vec![
            Point::new(-0.5, -0.5),
            Point::new(g.width() as f64 - 0.5, g.height() as f64 - 0.5),
        ]
    });
    let net_pts = inst
        .network
        .iter()
        .filter(|e| e.grid.is_none())
        .flat_map(|e| (0..e.network.len() as u32).map(|v| e.network.pos(v)));
    let frame = Frame::new(
        (0..inst.nodes.len()).map(pos).chain(net_pts).chain(corners),
        24.0 + sc.r_max,
        grid.is_none(),
    );
    let xy = |p: Point| frame.map(p);

    let rows = report.routes.len().min(MAX_ROWS);
    let notes = if report.unassigned.is_empty() {
        1
    } else {
        2 + report.unassigned.len().min(LISTED + 1)
    };
    let legend_end = TOP + 30.0 + (rows + 4 + notes) as f64 * ROW + 10.0;
    let (w, h) = (frame.width + PANEL, (TOP + frame.height).max(legend_end));

    let mut o = String::with_capacity(4096 + 120 * n);
    let _ = writeln!(o, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="Helvetica, Arial, sans-serif">"#
    );
    let _ = writeln!(o, "<title>{}</title>", esc(title));
    let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);

    match (&inst.network, grid) {
        (_, Some(g)) => grid_cells(&mut o, g, &xy, frame.s),
        (Some(e), None) => network(&mut o, &e.network, &xy),
        (None, None) => {}
    }

    // Routes: one polyline each, then one path of arrowheads each.
    let mut on_route = vec![None; inst.nodes.len()];
    for (k, r) in report.routes.iter().enumerate() {
        let (colour, dash) = route_style(k);
        let stops: Vec<usize> = std::iter::once(0)
            .chain(r.sites.iter().copied())
            .chain([0])
            .collect();
        for &s in &r.sites {
            if let Some(slot) = on_route.get_mut(s) {
                *slot = Some(k);
            }
        }
        // On a network robots often share lanes: each route is shifted a little (up to five
        // lanes side by side) so that the routes on a shared lane stay visible.
        let lanes = report.routes.len().min(5);
        let shift = ((k % 5) as f64 - (lanes as f64 - 1.0) / 2.0) * sc.route * 1.3;
        let legs: Vec<Vec<(f64, f64)>> = stops
            .windows(2)
            .enumerate()
            .map(
                |(j, w)| match (&inst.network, r.legs.as_ref().and_then(|l| l.get(j))) {
                    (Some(e), Some(leg)) if leg.len() >= 2 => leg
                        .iter()
                        .map(|&v| {
                            let (x, y) = xy(e.network.pos(v));
                            (x + shift, y + shift)
                        })
                        .collect(),
                    _ => vec![xy(pos(w[0])), xy(pos(w[1]))],
                },
            )
            .collect();
        let mut pts = String::new();
        for (j, leg) in legs.iter().enumerate() {
            for (i, (x, y)) in leg.iter().enumerate() {
                if i > 0 || j == 0 {
                    let _ = write!(pts, "{x:.1},{y:.1} ");
                }
            }
        }
        let dasharray = dasharray(dash, sc.route);
        let _ = writeln!(
            o,
            r#"<polyline class="route" data-robot="{}" points="{}" fill="none" stroke="{colour}" stroke-width="{}"{dasharray} stroke-linejoin="round" stroke-opacity="0.9"/>"#,
            esc(&r.robot.id.to_string()),
            pts.trim_end(),
            sc.route
        );
        let size = (sc.route * 4.0).clamp(4.0, 9.0);
        let arrows: String = legs.iter().filter_map(|l| arrowhead(l, size)).collect();
        if !arrows.is_empty() {
            let _ = writeln!(
                o,
                r#"<path class="arrows" d="{}" fill="{colour}" stroke="none"/>"#,
                arrows.trim_end()
            );
        }
    }

    sites(&mut o, inst, &on_route, &sc, &xy);
    excluded_sites(&mut o, inst, &sc, &xy);
    depot(&mut o, inst, &sc, xy(pos(0)));
    heading(&mut o, inst, report, title);
    legend(&mut o, inst, report, frame.width + 8.0);
    o.push_str("</svg>\n");
    Ok(o)
}

/// The `stroke-dasharray` attribute for dash pattern `dash` (in multiples of the stroke width)
/// at stroke width `width`; empty for a solid line.
fn dasharray(dash: &str, width: f64) -> String {
    if dash.is_empty() {
        return String::new();
    }
    let d: Vec<String> = dash
        .split(' ')
        .map(|v| format!("{:.1}", v.parse::<f64>().unwrap_or(1.0) * width))
        .collect();
    format!(r#" stroke-dasharray="{}""#, d.join(" "))
}

/// A small arrowhead at 40% of the length of polyline `leg`, pointing along it; `None`
/// when the leg is too short for one.
fn arrowhead(leg: &[(f64, f64)], size: f64) -> Option<String> {
    let seg = |i: usize| {
        let ((x0, y0), (x1, y1)) = (leg[i], leg[i + 1]);
        ((x1 - x0).hypot(y1 - y0), x0, y0, x1, y1)
    };
    let total: f64 = (0..leg.len().saturating_sub(1)).map(|i| seg(i).0).sum();
    if total < 3.0 * size {
        return None;
    }
    // At 40% of the way rather than half way, so that the arrows of a leg driven out and back
    // on the same lane do not overlap.
    let mut left = total * 0.4;
    for i in 0..leg.len() - 1 {
        let (l, x0, y0, x1, y1) = seg(i);
        if l > 0.0 && left <= l {
            let (ux, uy) = ((x1 - x0) / l, (y1 - y0) / l);
            let t = left / l;
            let (cx, cy) = (x0 + t * (x1 - x0), y0 + t * (y1 - y0));
            let (tx, ty) = (cx + ux * size * 0.6, cy + uy * size * 0.6);
            let (bx, by) = (cx - ux * size * 0.4, cy - uy * size * 0.4);
            let (px, py) = (-uy * size * 0.45, ux * size * 0.45);
            return Some(format!(
                "M{tx:.1} {ty:.1}L{:.1} {:.1}L{:.1} {:.1}Z ",
                bx + px,
                by + py,
                bx - px,
                by - py
            ));
        }
        left -= l;
    }
    None
}

#[cfg(test)]
mod tests;
