//! The title and the legend of the SVG picture: the plan's totals, one row per robot with its
//! energy against its capacity (and the tightest other limit), the circle scale and the sites
//! left unassigned.

use super::marks::max_task;
use super::{GREY, LISTED, MAX_ROWS, PANEL, ROW, TOP, dasharray, esc, route_style};
use crate::formats::summary::{Limit, limit_text, num, tightest};
use crate::model::Instance;
use crate::plan::Report;
use std::fmt::Write;

/// The title and the plan's totals.
pub(super) fn heading(o: &mut String, inst: &Instance, report: &Report, title: &str) {
    let _ = writeln!(
        o,
        r#"<text x="16" y="26" font-size="18" font-weight="bold">{}</text>"#,
        esc(title)
    );
    let crossings = report.crossings.map_or("n/a".into(), |c| c.to_string());
    let mut line = format!(
        "{} · total energy {} · total distance {} · max route {} · crossings {}",
        inst.name,
        num(report.total_energy, 2),
        num(report.total_distance, 4),
        num(report.max_route_distance, 4),
        crossings
    );
    if let Some(shared) = report.shared_nodes {
        let _ = write!(line, " · shared nodes {shared}");
    }
    if !report.feasible {
        line.push_str(" · NOT FEASIBLE");
    }
    let _ = writeln!(
        o,
        r##"<text x="16" y="48" font-size="13" fill="#333">{}</text>"##,
        esc(&line)
    );
}

/// The legend: one row per robot (colour, id, energy / capacity, use, sites, distance, the
/// tightest limit when it is not the energy), then notes on circle sizes and unassigned sites.
pub(super) fn legend(o: &mut String, inst: &Instance, report: &Report, x0: f64) {
    let mut y = TOP + 30.0;
    let _ = writeln!(o, r#"<g class="legend" font-size="11">"#);
    let _ = writeln!(
        o,
        r##"<rect x="{:.0}" y="{:.0}" width="{:.0}" height="1" fill="#999"/>"##,
        x0,
        y + 4.0,
        PANEL - 100.0
    );
    let cols = [
        (x0 + 34.0, "start", "robot"),
        (x0 + 214.0, "end", "energy / capacity"),
        (x0 + 252.0, "end", "use"),
        (x0 + 288.0, "end", "sites"),
        (x0 + 348.0, "end", "distance"),
        (x0 + 358.0, "start", "limit"),
    ];
    let limits = report.routes.iter().any(|r| tightest(r).0 != Limit::Energy);
    for (x, anchor, head) in cols.iter().take(if limits { 6 } else { 5 }) {
        let _ = writeln!(
            o,
            r##"<text x="{x:.0}" y="{y:.0}" text-anchor="{anchor}" font-weight="bold" fill="#333">{head}</text>"##
        );
    }
    let shown = if report.routes.len() > MAX_ROWS {
        MAX_ROWS - 1
    } else {
        report.routes.len()
    };
    for (k, r) in report.routes.iter().enumerate().take(shown) {
        y += ROW;
        let (colour, dash) = route_style(k);
        let dasharray = dasharray(dash, 2.5);
        let _ = writeln!(
            o,
            r#"<line x1="{x0:.0}" y1="{:.1}" x2="{:.0}" y2="{:.1}" stroke="{colour}" stroke-width="2.5"{dasharray}/>"#,
            y - 4.0,
            x0 + 28.0,
            y - 4.0
        );
        let mut id = r.robot.id.to_string();
        if id.chars().count() > 12 {
            id = id.chars().take(11).collect::<String>() + "…";
        }
        let use_pct = if r.robot.capacity > 0.0 {
            format!("{:.0}%", 100.0 * r.energy / r.robot.capacity)
        } else {
            "-".into()
        };
        let cells = [
            esc(&id),
            format!("{} / {}", compact(r.energy), compact(r.robot.capacity)),
            use_pct,
            r.sites.len().to_string(),
            num(r.distance, 2),
        ];
        for ((x, anchor, _), cell) in cols.iter().zip(cells) {
            let _ = writeln!(
                o,
                r#"<text x="{x:.0}" y="{y:.0}" text-anchor="{anchor}">{cell}</text>"#
            );
        }
        if tightest(r).0 != Limit::Energy {
            let _ = writeln!(
                o,
                r#"<text x="{:.0}" y="{y:.0}" font-weight="bold">{}</text>"#,
                cols[5].0,
                esc(&limit_text(r))
            );
        }
    }
    if shown < report.routes.len() {
        y += ROW;
        let _ = writeln!(
            o,
            r##"<text x="{:.0}" y="{y:.0}" fill="#555">… and {} more routes (see the summary)</text>"##,
            x0 + 34.0,
            report.routes.len() - shown
        );
    }
    // Totals of all routes.
    y += ROW;
    let _ = writeln!(
        o,
        r##"<rect x="{:.0}" y="{:.0}" width="{:.0}" height="1" fill="#999"/>"##,
        x0,
        y - 13.0,
        PANEL - 100.0
    );
    let capacity: f64 = report.routes.iter().map(|r| r.robot.capacity).sum();
    let totals = [
        "total".to_string(),
        format!("{} / {}", compact(report.total_energy), compact(capacity)),
        if capacity > 0.0 {
            format!("{:.0}%", 100.0 * report.total_energy / capacity)
        } else {
            "-".into()
        },
        report
            .routes
            .iter()
            .map(|r| r.sites.len())
            .sum::<usize>()
            .to_string(),
        num(report.total_distance, 2),
    ];
    for ((x, anchor, _), cell) in cols.iter().zip(totals) {
        let _ = writeln!(
            o,
            r#"<text x="{x:.0}" y="{y:.0}" text-anchor="{anchor}" font-weight="bold">{cell}</text>"#
        );
    }
    y += ROW * 1.5;
    let _ = writeln!(
        o,
        r##"<text x="{x0:.0}" y="{y:.0}" fill="#555">circle area proportional to task energy (largest {})</text>"##,
        num(max_task(inst), 1)
    );
    if !report.unassigned.is_empty() {
        y += ROW;
        let _ = writeln!(
            o,
            r#"<circle cx="{:.0}" cy="{:.0}" r="5" fill="white" stroke="{GREY}" stroke-width="1.5" stroke-dasharray="2 1.5"/>"#,
            x0 + 14.0,
            y - 4.0
        );
        let _ = writeln!(
            o,
            r#"<text x="{:.0}" y="{y:.0}" font-weight="bold" fill="{GREY}">{}, hollow grey:</text>"#,
            x0 + 34.0,
            plural(report.unassigned.len(), "unassigned site")
        );
        for e in report.unassigned.iter().take(LISTED) {
            y += ROW;
            let _ = writeln!(
                o,
                r##"<text x="{:.0}" y="{y:.0}" fill="#555">{}: {}</text>"##,
                x0 + 34.0,
                esc(&e.id.to_string()),
                esc(&e.reason.to_string())
            );
        }
        if report.unassigned.len() > LISTED {
            y += ROW;
            let _ = writeln!(
                o,
                r##"<text x="{:.0}" y="{y:.0}" fill="#555">… and {} more</text>"##,
                x0 + 34.0,
                report.unassigned.len() - LISTED
            );
        }
    }
    o.push_str("</g>\n");
}

/// `n` followed by `what`, in the plural unless `n` is 1.
pub(super) fn plural(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

/// An energy for the legend: one decimal, or in scientific notation from ten million on (an
/// "unlimited" capacity of 1e9 would not fit its column otherwise).
pub(super) fn compact(x: f64) -> String {
    if x.abs() < 1e7 {
        return num(x, 1);
    }
    let s = format!("{x:.2e}");
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
        None => s,
    }
}
