//! Tests of the SVG picture: well-formed XML, one element per route and per site, the legend's
//! figures, networks, escaping and instances without coordinates.

use super::*;
use crate::formats::load_text;
use crate::model::Reason;
use crate::plan::Plan;
use std::collections::HashSet;

/// A small well-formedness check of XML: tags nest and match, attributes are quoted, entities
/// are the predefined ones or numeric, nothing stray outside the root. Returns the element
/// names in document order.
fn well_formed(xml: &str) -> std::result::Result<Vec<String>, String> {
    let mut stack: Vec<String> = Vec::new();
    let mut elements = Vec::new();
    let mut rest = xml;
    let mut seen_root = false;
    let check_text = |t: &str| -> std::result::Result<(), String> {
        let mut s = t;
        while let Some(i) = s.find('&') {
            let end = s[i..]
                .find(';')
                .ok_or(format!("unterminated entity in {t:?}"))?;
            let ent = &s[i + 1..i + end];
            let ok = matches!(ent, "amp" | "lt" | "gt" | "quot" | "apos")
                || (ent.starts_with('#') && ent[1..].chars().all(|c| c.is_ascii_alphanumeric()));
            if !ok {
                return Err(format!("bad entity &{ent};"));
            }
            s = &s[i + end..];
        }
        if t.contains('>') {
            return Err(format!("stray > in {t:?}"));
        }
        Ok(())
    };
    while let Some(lt) = rest.find('<') {
        let text = &rest[..lt];
        check_text(text)?;
        if stack.is_empty() && !text.trim().is_empty() {
            return Err(format!("text outside the root: {text:?}"));
        }
        rest = &rest[lt..];
        if let Some(r) = rest.strip_prefix("<?") {
            rest = &r[r.find("?>").ok_or("unterminated <?")? + 2..];
            continue;
        }
        if let Some(r) = rest.strip_prefix("<!--") {
            let end = r.find("-->").ok_or("unterminated comment")?;
            rest = &r[end + 3..];
            continue;
        }
        let gt = rest.find('>').ok_or("unterminated tag")?;
        let tag = &rest[1..gt];
        rest = &rest[gt + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack.pop().ok_or(format!("</{name}> closes nothing"))?;
            if open != name.trim() {
                return Err(format!("<{open}> closed by </{name}>"));
            }
            continue;
        }
        let self_closing = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let name: String = tag.chars().take_while(|c| !c.is_whitespace()).collect();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == ':')
        {
            return Err(format!("bad element name in <{tag}>"));
        }
        // Attributes: name="value" pairs, values without < and with valid entities.
        let mut attrs = tag[name.len()..].trim();
        let mut names = Vec::new();
        while !attrs.is_empty() {
            let eq = attrs
                .find('=')
                .ok_or(format!("attribute without value in <{tag}>"))?;
            let an = attrs[..eq].trim();
            if names.contains(&an) {
                return Err(format!("duplicate attribute {an} in <{name}>"));
            }
            names.push(an);
            let v = attrs[eq + 1..].trim_start();
            let q = v.chars().next().ok_or("missing value")?;
            if q != '"' && q != '\'' {
                return Err(format!("unquoted attribute {an} in <{name}>"));
            }
            let end = v[1..].find(q).ok_or("unterminated attribute")?;
            let value = &v[1..1 + end];
            if value.contains('<') {
                return Err(format!("< in attribute {an}"));
            }
            check_text(value)?;
            attrs = v[end + 2..].trim_start();
        }
        if stack.is_empty() {
            if seen_root {
                return Err("two root elements".into());
            }
            seen_root = true;
        }
        elements.push(name.clone());
        if !self_closing {
            stack.push(name);
        }
    }
    check_text(rest)?;
    if !stack.is_empty() || !rest.trim().is_empty() || !seen_root {
        return Err(format!("unclosed elements {stack:?}"));
    }
    Ok(elements)
}

fn count(xml: &str, needle: &str) -> usize {
    xml.matches(needle).count()
}

const MISSION: &str = r#"{"name": "five <&> sites", "depot": {"id": "D&1", "x": 0, "y": 0},
  "sites": [{"id": "a", "x": 3, "y": 4, "task_energy": 100},
            {"id": "b", "x": -3, "y": 4, "task_energy": 400},
            {"id": "c", "x": -4, "y": -3, "task_energy": 25},
            {"id": "d", "x": 4, "y": -3, "task_energy": 0},
            {"id": "<e>", "x": 9, "y": 9, "task_energy": 50}],
  "travel_energy_rate": 10,
  "robots": [{"id": "r1", "capacity": 1000, "max_sites": 2}, {"id": "r2", "capacity": 800}]}"#;

fn five() -> (Instance, Report) {
    let inst = load_text(MISSION, "five.json", None, &Default::default()).unwrap();
    let mut plan = Plan::from_routes(vec![vec![1, 2], vec![3, 4]]);
    plan.unassigned.push((5, Reason::FleetFull));
    let report = Report::new(&inst, &plan);
    (inst, report)
}

#[test]
fn the_checker_rejects_broken_xml() {
    assert!(well_formed("<a><b></a></b>").is_err());
    assert!(well_formed("<a x=1/>").is_err());
    assert!(well_formed("<a>&nope;</a>").is_err());
    assert!(well_formed("<a/><b/>").is_err());
    assert!(well_formed("<a>1 < 2</a>").is_err());
    assert_eq!(
        well_formed("<?xml v?><a k=\"&amp;\"><b/>t</a>").unwrap(),
        vec!["a", "b"]
    );
}

#[test]
fn picture_is_well_formed_with_one_element_per_route_and_site() {
    let (inst, report) = five();
    let svg = render(&inst, &report, "five & <more>").unwrap();
    let elements = well_formed(&svg).unwrap_or_else(|e| panic!("{e}\n{svg}"));
    assert_eq!(elements[0], "svg");
    assert_eq!(count(&svg, "<polyline class=\"route\""), 2);
    assert_eq!(count(&svg, "<circle class=\"site"), 5);
    assert_eq!(count(&svg, "<circle class=\"site unassigned\""), 1);
    assert_eq!(count(&svg, "<rect class=\"depot\""), 1);
    assert!(svg.contains("<title>five &amp; &lt;more&gt;</title>"));
    assert!(svg.contains("&lt;e&gt;"), "site ids are escaped");
    assert!(!svg.contains("href"), "no external resources");
}

#[test]
fn legend_shows_each_energy_capacity_and_the_tightest_limit() {
    let (inst, report) = five();
    let svg = render(&inst, &report, "five").unwrap();
    for r in &report.routes {
        let cell = format!(
            "{} / {}",
            legend::compact(r.energy),
            legend::compact(r.robot.capacity)
        );
        assert!(svg.contains(&cell), "{cell} missing");
    }
    // r1 has 2 sites of max_sites 2 at 500 + 10 * 16 = 660 of 1000 energy: sites bind.
    assert!(svg.contains(">660 / 1000<"));
    assert!(svg.contains(">sites 2/2<"));
    // r2: 25 + 10 * 18 = 205 of 800: energy, no limit shown.
    assert_eq!(count(&svg, ">sites "), 1);
    // The totals row.
    assert!(svg.contains(">865 / 1800<"));
    assert!(svg.contains("1 unassigned site, hollow grey"));
    assert!(svg.contains("&lt;e&gt;: every robot is full"));
    assert!(svg.contains("crossings 0"));
}

#[test]
fn y_is_up_and_the_aspect_is_kept() {
    let (inst, report) = five();
    let svg = render(&inst, &report, "five").unwrap();
    let cy = |id: &str| -> (f64, f64) {
        let at = svg.find(&format!("data-id=\"{id}\"")).unwrap();
        let attr = |k: &str| {
            let s = &svg[at..];
            let i = s.find(&format!(" {k}=\"")).unwrap() + k.len() + 3;
            s[i..i + s[i..].find('"').unwrap()].parse::<f64>().unwrap()
        };
        (attr("cx"), attr("cy"))
    };
    let (a, b, c, d) = (cy("a"), cy("b"), cy("c"), cy("d"));
    assert!(a.1 < d.1, "a (y 4) is drawn above d (y -3)");
    assert!((a.1 - b.1).abs() < 0.11 && (a.0 - b.0 - (d.0 - c.0) * 6.0 / 8.0).abs() < 0.3);
    // Same scale on both axes: a-d spans 7 units vertically, b-a 6 horizontally.
    assert!(((d.1 - a.1) / 7.0 - (a.0 - b.0) / 6.0).abs() < 0.1);
}

#[test]
fn site_area_grows_with_task_energy() {
    let (inst, report) = five();
    let svg = render(&inst, &report, "five").unwrap();
    let r = |id: &str| -> f64 {
        let s = &svg[svg.find(&format!("data-id=\"{id}\"")).unwrap()..];
        let i = s.find(" r=\"").unwrap() + 4;
        s[i..i + s[i..].find('"').unwrap()].parse().unwrap()
    };
    // Task energies 100 and 400: radii in ratio 1 : 2.
    assert!(
        (r("b") / r("a") - 2.0).abs() < 0.02,
        "{} {}",
        r("a"),
        r("b")
    );
    assert!(r("d") > 0.0, "a site without task energy is still visible");
}

#[test]
fn network_routes_follow_their_paths() {
    let text = r#"{"depot": {"id": 0}, "sites": [{"id": 2, "task_energy": 1}, {"id": 4, "task_energy": 1}],
      "robots": [{"capacity": 100}],
      "network": {"nodes": [{"id": 0, "x": 0, "y": 0}, {"id": 1, "x": 1, "y": 0}, {"id": 2, "x": 2, "y": 0},
                            {"id": 3, "x": 2, "y": 1}, {"id": 4, "x": 0, "y": 2}, {"id": 5, "x": 5, "y": 5}],
        "arcs": [{"from": 0, "to": 1}, {"from": 1, "to": 2}, {"from": 2, "to": 3, "status": "one-way"},
                 {"from": 3, "to": 4}, {"from": 4, "to": 0}, {"from": 3, "to": 5, "status": "closed"}]}}"#;
    let inst = load_text(text, "net.json", None, &Default::default()).unwrap();
    let report = Report::new(&inst, &Plan::from_routes(vec![vec![1, 2]]));
    let svg = render(&inst, &report, "net").unwrap();
    well_formed(&svg).unwrap();
    // Depot 0 -> 1 -> 2 -> 3 -> 4 -> 0: six points on the expanded path.
    let line = &svg[svg.find("<polyline class=\"route\"").unwrap()..];
    let points = &line[line.find("points=\"").unwrap() + 8..];
    assert_eq!(points[..points.find('"').unwrap()].split(' ').count(), 6);
    // Four two-way or one-way arcs are drawn once each, the closed one not at all; one arrow.
    let arcs = &svg[svg.find("class=\"arcs\"").unwrap()..];
    assert_eq!(count(&arcs[..arcs.find("/>").unwrap()], "M"), 5);
    assert_eq!(count(&svg, "class=\"one-way\""), 1);
}

#[test]
fn an_instance_without_coordinates_is_refused() {
    let text = "NAME : m\nTYPE : CVRP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EXPLICIT\nEDGE_WEIGHT_FORMAT : LOWER_ROW\n\
        CAPACITY : 10\nEDGE_WEIGHT_SECTION\n1 2 3\nDEMAND_SECTION\n1 0\n2 1\n3 1\nDEPOT_SECTION\n1\n-1\nEOF\n";
    let inst = load_text(text, "m.vrp", None, &Default::default()).unwrap();
    let report = Report::new(&inst, &Plan::from_routes(vec![vec![1, 2]]));
    let err = render(&inst, &report, "m").unwrap_err();
    assert!(matches!(err, Error::Invalid(_)));
    assert!(err.to_string().contains("no coordinates"), "{err}");
}

#[test]
fn many_routes_get_distinct_styles_and_large_plans_drop_labels() {
    let styles: HashSet<_> = (0..36).map(route_style).collect();
    assert_eq!(styles.len(), 36);
    let sites: Vec<String> = (1..=400)
        .map(|i| {
            format!(
                r#"{{"id": {i}, "x": {}, "y": {}, "task_energy": {}}}"#,
                i % 20,
                i / 20,
                i % 7
            )
        })
        .collect();
    let text = format!(
        r#"{{"depot": {{"id": 0, "x": 10, "y": 10}}, "sites": [{}], "robots": [{{"capacity": 1000, "count": 40}}]}}"#,
        sites.join(",")
    );
    let inst = load_text(&text, "grid.json", None, &Default::default()).unwrap();
    let routes: Vec<Vec<usize>> = (0..40)
        .map(|k| (1 + 10 * k..=10 + 10 * k).collect())
        .collect();
    let report = Report::new(&inst, &Plan::from_routes(routes));
    let svg = render(&inst, &report, "grid").unwrap();
    well_formed(&svg).unwrap();
    assert_eq!(count(&svg, "<polyline class=\"route\""), 40);
    assert_eq!(count(&svg, "<circle class=\"site"), 400);
    assert!(!svg.contains("class=\"labels\""));
}

#[test]
fn huge_capacities_are_written_compactly() {
    assert_eq!(legend::compact(1e9), "1e9");
    assert_eq!(legend::compact(1.25e9), "1.25e9");
    assert_eq!(legend::compact(25382.088), "25382.1");
    assert_eq!(legend::compact(7000.0), "7000");
}

#[test]
fn an_empty_plan_and_a_single_point_still_draw() {
    let (inst, _) = five();
    let plan = Plan {
        unassigned: (1..=5).map(|i| (i, Reason::FleetFull)).collect(),
        ..Default::default()
    };
    let report = Report::new(&inst, &plan);
    let svg = render(&inst, &report, "nothing planned").unwrap();
    well_formed(&svg).unwrap();
    assert_eq!(count(&svg, "<polyline"), 0);
    assert_eq!(count(&svg, "<circle class=\"site unassigned\""), 5);
    assert!(svg.contains("5 unassigned sites, hollow grey"));

    let text = r#"{"depot": {"id": 0, "x": 1, "y": 1}, "sites": [{"id": 1, "x": 1, "y": 1, "task_energy": 2}],
      "robots": [{"capacity": 10}]}"#;
    let inst = load_text(text, "point.json", None, &Default::default()).unwrap();
    let report = Report::new(&inst, &Plan::from_routes(vec![vec![1]]));
    let svg = render(&inst, &report, "point").unwrap();
    well_formed(&svg).unwrap();
    assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
}

/// A mission on the `aisles.map` fixture (12 x 7: open rows 0, 3, 6 joined by columns 0, 5, 11),
/// one robot to the top row and one to the bottom row.
fn aisles() -> (Instance, Report) {
    let text = r#"{"name": "aisles", "map": {"file": "aisles.map", "blocked": [[8, 3]]},
      "depot": {"id": "D", "cell": [0, 0]},
      "sites": [{"id": "top", "cell": [5, 0], "task_energy": 1},
                {"id": "bottom", "cell": [11, 6], "task_energy": 1}],
      "robots": [{"id": "r", "count": 2, "capacity": 1000}]}"#;
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures"));
    let inst = load_text(text, "m.json", Some(dir), &Default::default()).unwrap();
    let report = Report::new(&inst, &Plan::from_routes(vec![vec![1], vec![2]]));
    (inst, report)
}

#[test]
fn a_grid_map_is_drawn_the_file_way_up_with_obstacle_runs_and_no_arcs() {
    let (inst, report) = aisles();
    let svg = render(&inst, &report, "aisles").unwrap();
    well_formed(&svg).unwrap_or_else(|e| panic!("{e}\n{svg}"));
    assert!(!svg.contains("class=\"arcs\""), "no arc lines on a grid");
    // Rows 1, 2, 4, 5 hold two runs of obstacles each: eight rectangles.
    let group = |class: &str| {
        let g = &svg[svg.find(&format!("<g class=\"{class}\"")).expect(class)..];
        g[..g.find("</g>").unwrap()].to_string()
    };
    assert_eq!(count(&group("obstacles"), "<rect "), 8);
    assert_eq!(count(&group("blocked"), "<rect "), 1);
    let attr = |s: &str, k: &str| -> f64 {
        let i = s.find(&format!(" {k}=\"")).unwrap() + k.len() + 3;
        s[i..i + s[i..].find('"').unwrap()].parse().unwrap()
    };
    let site = |id: &str| svg[svg.find(&format!("data-id=\"{id}\"")).unwrap()..].to_string();
    let (top, bottom) = (attr(&site("top"), "cy"), attr(&site("bottom"), "cy"));
    assert!(top < bottom, "row 0 is drawn above row 6: {top} {bottom}");
    // The first run (cells 1..=4 of row 1) sits just below row 0, four cells wide.
    let run = group("obstacles");
    let (y, w, h) = (attr(&run, "y"), attr(&run, "width"), attr(&run, "height"));
    assert!((y - (top + 0.5 * h)).abs() < 0.2, "{y} {top} {h}");
    assert!((w - 4.0 * h).abs() < 0.2, "{w} {h}");
    // Routes still follow their expanded paths: D (0,0) -> (5,0) and back is 11 cells.
    let line = &svg[svg.find("<polyline class=\"route\"").unwrap()..];
    let points = &line[line.find("points=\"").unwrap() + 8..];
    assert_eq!(points[..points.find('"').unwrap()].split(' ').count(), 11);
    assert!(svg.contains(&format!("shared nodes {}", report.shared_nodes.unwrap())));
}
