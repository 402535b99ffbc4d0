//! End to end in headless Chromium: the viewer loads an example mission, plans it through the
//! service, and draws it; the test reads the page's DOM and compares the routes drawn and the
//! energies shown with the plan the service gives for the same request.
//!
//! Needs Debian's `chromium`; ignored by a plain `cargo test`, run by `.ci/browser-test`
//! (`cargo test -p roboroute-server --test service browser -- --ignored`). Chromium is given
//! only the loopback address of the service, with its background networking switched off.

use serde_json::{Value, json};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Starts the service on 127.0.0.1 in a thread of its own; returns its base URL.
fn start_service() -> String {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let addr = "127.0.0.1:0".parse().unwrap();
        roboroute_server::serve_blocking(addr, Default::default(), |at| tx.send(at).unwrap())
            .unwrap();
    });
    format!(
        "http://{}",
        rx.recv_timeout(Duration::from_secs(30)).unwrap()
    )
}

fn chromium() -> String {
    std::env::var("CHROMIUM").unwrap_or_else(|_| "chromium".into())
}

/// The DOM of `url` after its scripts ran (virtual time waits for pending fetches).
fn dump_dom(url: &str) -> String {
    let profile = std::env::temp_dir().join(format!("roboroute-chromium-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&profile);
    let mut child = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-dev-shm-usage",
            "--virtual-time-budget=20000",
            &format!("--user-data-dir={}", profile.display()),
            "--dump-dom",
            url,
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromium runs (apt-get install chromium)");
    let out = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || std::io::read_to_string(out).unwrap_or_default());
    let t = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t.elapsed() > Duration::from_secs(90) {
            child.kill().ok();
            panic!("chromium did not finish within 90 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = std::fs::remove_dir_all(&profile);
    reader.join().unwrap()
}

/// The values of attribute `attr` of every element whose opening tag contains `marker`.
fn attrs(dom: &str, marker: &str, attr: &str) -> Vec<String> {
    dom.match_indices(marker)
        .filter_map(|(i, _)| {
            let start = dom[..i].rfind('<')?;
            let tag = &dom[start..start + dom[start..].find('>')?];
            let key = format!("{attr}=\"");
            let at = tag.find(&key)? + key.len();
            Some(tag[at..at + tag[at..].find('"')?].to_string())
        })
        .collect()
}

/// The text of every `<td class="CLASS">`.
fn cells(dom: &str, class: &str) -> Vec<String> {
    let open = format!("<td class=\"{class}\">");
    dom.match_indices(&open)
        .filter_map(|(i, _)| {
            let rest = &dom[i + open.len()..];
            Some(rest[..rest.find("</td>")?].to_string())
        })
        .collect()
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&")
}

/// The page's own rounding of figures (two decimals).
fn shown(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

fn mission(base: &str, example: &str) -> Value {
    let mut r = ureq::get(format!("{base}/examples/{example}"))
        .call()
        .unwrap();
    serde_json::from_str(&r.body_mut().read_to_string().unwrap()).unwrap()
}

/// The service's answer to `POST base/path` with `body` (status 200).
fn post(base: &str, path: &str, body: Value) -> Value {
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into();
    let mut r = agent
        .post(format!("{base}{path}"))
        .header("content-type", "application/json")
        .send(&body.to_string())
        .unwrap();
    assert_eq!(r.status(), 200);
    serde_json::from_str(&r.body_mut().read_to_string().unwrap()).unwrap()
}

/// The plan the service gives with the page's default options and `method`.
fn plan_reference(base: &str, example: &str, method: &str) -> Value {
    let options = json!({"method": method, "crossings": "avoid", "objective": "energy", "time_limit": 1, "seed": 1});
    post(
        base,
        "/plan",
        json!({"mission": mission(base, example), "options": options}),
    )
}

fn check_example(example: &str, method: &str) {
    let base = start_service();
    let want = plan_reference(&base, example, method);
    let dom = dump_dom(&format!(
        "{base}/?example={example}&method={method}&time_limit=1&plan=1"
    ));
    let state = attrs(&dom, "id=\"status\"", "data-state");
    assert_eq!(
        state,
        vec!["done"],
        "the page did not finish planning:\n{}",
        &dom[..dom.len().min(3000)]
    );
    let routes = want["routes"].as_array().unwrap();
    assert!(!routes.is_empty());
    // One polyline per route, one energy row per route, in the plan's order of robots.
    let drawn = attrs(&dom, "class=\"route\"", "data-robot");
    let robots: Vec<String> = routes
        .iter()
        .map(|r| match &r["robot"] {
            Value::String(s) => s.clone(),
            v => v.to_string(),
        })
        .collect();
    assert_eq!(drawn, robots, "routes drawn");
    // The energies the page holds and shows are the plan's.
    let energies: Vec<f64> = attrs(&dom, "class=\"energy-row\"", "data-energy")
        .iter()
        .map(|e| e.parse().unwrap())
        .collect();
    let plan_energies: Vec<f64> = routes
        .iter()
        .map(|r| r["energy"].as_f64().unwrap())
        .collect();
    assert_eq!(energies, plan_energies, "energies held by the page");
    let text: Vec<f64> = cells(&dom, "energy")
        .iter()
        .map(|e| e.parse().unwrap())
        .collect();
    assert_eq!(
        text,
        plan_energies.iter().map(|&e| shown(e)).collect::<Vec<_>>(),
        "energies shown"
    );
    let caps: Vec<f64> = cells(&dom, "capacity")
        .iter()
        .map(|e| e.parse().unwrap())
        .collect();
    assert_eq!(
        caps,
        routes
            .iter()
            .map(|r| shown(r["capacity"].as_f64().unwrap()))
            .collect::<Vec<_>>()
    );
    // The crossings shown and the plan JSON offered are the service's.
    let crossings = dom
        .split("id=\"crossings\">")
        .nth(1)
        .and_then(|s| s.split('<').next())
        .unwrap();
    assert_eq!(crossings, want["crossings"].to_string());
    let price = dom
        .split("id=\"price\">")
        .nth(1)
        .and_then(|s| s.split('<').next())
        .unwrap();
    match want.get("price") {
        Some(p) => assert!(
            price.starts_with(&format!("{}%", shown(p["percent"].as_f64().unwrap()))),
            "{price}"
        ),
        None => assert_eq!(price, "n/a"),
    }
    let pre = dom
        .split("id=\"plan-json\">")
        .nth(1)
        .and_then(|s| s.split("</pre>").next())
        .unwrap();
    let shown_plan: Value = serde_json::from_str(&unescape(pre)).unwrap();
    assert_eq!(
        numbers_as_f64(shown_plan),
        numbers_as_f64(want.clone()),
        "plan JSON shown"
    );
    let sites = attrs(&dom, "class=\"site", "data-site").len();
    assert_eq!(sites, want_sites(&base, example));
}

/// `v` with every number as an f64 (the page's JSON writes 1400 where the service wrote 1400.0).
fn numbers_as_f64(v: Value) -> Value {
    match v {
        Value::Number(n) => json!(n.as_f64()),
        Value::Array(a) => Value::Array(a.into_iter().map(numbers_as_f64).collect()),
        Value::Object(m) => {
            Value::Object(m.into_iter().map(|(k, x)| (k, numbers_as_f64(x))).collect())
        }
        x => x,
    }
}

fn want_sites(base: &str, example: &str) -> usize {
    mission(base, example)["sites"].as_array().unwrap().len()
}

#[test]
#[ignore = "needs chromium; run by .ci/browser-test"]
fn viewer_plans_the_plane_example() {
    check_example("inspection-plane.json", "paper");
}

#[test]
#[ignore = "needs chromium; run by .ci/browser-test"]
fn viewer_plans_the_network_example() {
    check_example("network-aisles.json", "sweep");
}

#[test]
#[ignore = "needs chromium; run by .ci/browser-test"]
fn viewer_draws_the_map_obstacles_under_a_warehouse_plan() {
    let base = start_service();
    let example = "warehouse-1-50.json";
    let want = plan_reference(&base, example, "sweep");
    let mut r = ureq::get(format!("{base}/maps/warehouse-20-40-10-2-1.map"))
        .call()
        .unwrap();
    let map: Value = serde_json::from_str(&r.body_mut().read_to_string().unwrap()).unwrap();
    let runs = map["obstacles"].as_array().unwrap().len();
    assert!(runs > 0);
    let dom = dump_dom(&format!(
        "{base}/?example={example}&method=sweep&time_limit=1&plan=1"
    ));
    assert_eq!(attrs(&dom, "id=\"status\"", "data-state"), vec!["done"]);
    // One rectangle per run of obstacle cells, under the routes.
    let drawn = attrs(&dom, "class=\"obstacle\"", "width");
    assert_eq!(drawn.len(), runs, "obstacle runs drawn");
    assert!(drawn.iter().all(|w| w.parse::<f64>().unwrap() > 0.0));
    let obstacles_at = dom.find("id=\"obstacles\"").unwrap();
    assert!(obstacles_at < dom.find("id=\"routes\"").unwrap());
    let routes = attrs(&dom, "class=\"route\"", "data-robot").len();
    assert_eq!(routes, want["routes"].as_array().unwrap().len());
}

#[test]
#[ignore = "needs chromium; run by .ci/browser-test"]
fn viewer_names_the_routes_that_cross() {
    let base = start_service();
    // The paper's method on this warehouse gives paths that cross (on shared aisles).
    let example = "warehouse-1-50.json";
    let want = plan_reference(&base, example, "paper");
    let verdict = post(
        &base,
        "/check",
        json!({"mission": mission(&base, example), "plan": want}),
    );
    // The checker names routes by label, in the plan's order; the page gives their indices.
    let labels: Vec<&Value> = verdict["routes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| &r["route"])
        .collect();
    let index = |label: &Value| labels.iter().position(|l| *l == label).unwrap();
    let pairs = verdict["crossing_routes"].as_array().unwrap();
    assert!(pairs.len() >= 2, "{verdict}");
    let shown = |dom: &str| -> Vec<(String, String)> {
        attrs(dom, "class=\"crossing-pair\"", "data-routes")
            .into_iter()
            .zip(attrs(dom, "class=\"crossing-pair\"", "data-crossings"))
            .collect()
    };
    // Planned: the plan's own pairs, by the routes' places in it.
    let url = format!("{base}/?example={example}&method=paper&time_limit=1&plan=1");
    let dom = dump_dom(&url);
    assert_eq!(attrs(&dom, "id=\"status\"", "data-state"), vec!["done"]);
    let planned: Vec<(String, String)> = want["crossing_routes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let r = &p["routes"];
            (format!("{} {}", r[0], r[1]), p["crossings"].to_string())
        })
        .collect();
    assert_eq!(shown(&dom), planned);
    // Checked: the checker's pairs, which name the routes by label.
    let dom = dump_dom(&format!("{url}&check=1"));
    assert_eq!(attrs(&dom, "id=\"status\"", "data-state"), vec!["done"]);
    assert_eq!(attrs(&dom, "id=\"verdict\"", "class"), vec!["valid"]);
    let shown = shown(&dom);
    let expected: Vec<(String, String)> = pairs
        .iter()
        .map(|p| {
            let r = p["routes"].as_array().unwrap();
            (
                format!("{} {}", index(&r[0]), index(&r[1])),
                p["crossings"].to_string(),
            )
        })
        .collect();
    assert_eq!(shown, expected);
    assert_eq!(shown, planned, "the plan's pairs are the checker's");
    // Each pair names its two robots, as the energy table does.
    let robots: Vec<String> = want["routes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["robot"].as_str().unwrap().to_string())
        .collect();
    let first = dom.split("class=\"crossing-pair\"").nth(1).unwrap();
    let first = &first[..first.find("</li>").unwrap()];
    let (a, b) = shown[0].0.split_once(' ').unwrap();
    let (a, b): (usize, usize) = (a.parse().unwrap(), b.parse().unwrap());
    assert!(
        first.contains(&format!("robot {} and", robots[a]))
            && first.contains(&format!("robot {}: {}", robots[b], shown[0].1)),
        "{first}"
    );
}

#[test]
#[ignore = "needs chromium; run by .ci/browser-test"]
fn viewer_pins_a_pair_of_routes_that_cross_on_the_map() {
    let base = start_service();
    let example = "warehouse-1-50.json";
    let want = plan_reference(&base, example, "paper");
    let pairs = want["crossing_routes"].as_array().unwrap();
    let routes = want["routes"].as_array().unwrap().len();
    assert!(pairs.len() >= 2 && routes > 3, "{want}");
    let url = format!("{base}/?example={example}&method=paper&time_limit=1&plan=1");
    // `pair=1`: the second pair pinned, its two routes highlighted and every other one dimmed.
    let dom = dump_dom(&format!("{url}&pair=1"));
    assert_eq!(attrs(&dom, "id=\"status\"", "data-state"), vec!["done"]);
    let second = format!("{} {}", pairs[1]["routes"][0], pairs[1]["routes"][1]);
    let pinned = attrs(&dom, "class=\"crossing-pair pinned\"", "data-routes");
    assert_eq!(pinned, vec![second.clone()]);
    let mut lit = attrs(&dom, "class=\"route highlight\"", "data-index");
    lit.sort_by_key(|k| k.parse::<usize>().unwrap());
    assert_eq!(lit.join(" "), second);
    assert_eq!(
        attrs(&dom, "class=\"route dim\"", "data-index").len(),
        routes - 2
    );
    // The pins hold after the checker's pairs replace the plan's.
    let dom = dump_dom(&format!("{url}&check=1&pair=0"));
    let first = format!("{} {}", pairs[0]["routes"][0], pairs[0]["routes"][1]);
    let pinned = attrs(&dom, "class=\"crossing-pair pinned\"", "data-routes");
    assert_eq!(pinned, vec![first]);
    assert_eq!(
        attrs(&dom, "class=\"route highlight\"", "data-index").len(),
        2
    );
    // No such pair: nothing pinned, every route as drawn.
    let dom = dump_dom(&format!("{url}&pair={}", pairs.len()));
    assert_eq!(attrs(&dom, "id=\"status\"", "data-state"), vec!["done"]);
    assert!(
        !dom.contains("pinned") && !dom.contains("route highlight") && !dom.contains("route dim")
    );
    assert_eq!(attrs(&dom, "class=\"route\"", "data-index").len(), routes);
}

#[test]
#[ignore = "needs chromium; run by .ci/browser-test"]
fn viewer_lists_the_first_20_pairs_and_counts_the_rest() {
    let base = start_service();
    // Savings on this warehouse gives paths that cross in more than 20 pairs of routes.
    let example = "warehouse-1-200.json";
    let want = plan_reference(&base, example, "savings");
    let pairs = want["crossing_routes"].as_array().unwrap();
    assert!(pairs.len() > 20, "{} pairs", pairs.len());
    let dom = dump_dom(&format!(
        "{base}/?example={example}&method=savings&time_limit=1&plan=1"
    ));
    assert_eq!(attrs(&dom, "id=\"status\"", "data-state"), vec!["done"]);
    let shown = attrs(&dom, "class=\"crossing-pair\"", "data-routes");
    let first: Vec<String> = pairs[..20]
        .iter()
        .map(|p| format!("{} {}", p["routes"][0], p["routes"][1]))
        .collect();
    assert_eq!(shown, first);
    let more = format!("and {} more pairs of routes", pairs.len() - 20);
    assert!(dom.contains(&more), "{more}");
}
