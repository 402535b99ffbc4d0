//! Fuzz-style tests of the JSON endpoints: random bytes, random JSON, and valid missions and
//! VROOM problems with random mutations. Whatever the body, the answer is never a 500 and never a
//! crash: a plan (200) or a JSON error with a 4xx status and a message.

use crate::common::{call, example};
use proptest::prelude::*;
use roboroute_server::{Limits, router};
use serde_json::{Value, json};
use std::sync::OnceLock;

fn runtime() -> &'static tokio::runtime::Runtime {
    static RT: OnceLock<tokio::runtime::Runtime> = OnceLock::new();
    RT.get_or_init(|| tokio::runtime::Runtime::new().unwrap())
}

fn app() -> &'static axum::Router {
    static APP: OnceLock<axum::Router> = OnceLock::new();
    APP.get_or_init(|| {
        router(Limits {
            max_body: 64 << 10,
            max_sites: 200,
            max_network_nodes: 500,
            max_waiting: 1000,
            ..Limits::default()
        })
    })
}

/// Sends `body` to `uri` and checks the answer's status and shape.
fn probe(uri: &str, body: Vec<u8>) -> u16 {
    let (status, kind, text) = runtime().block_on(call(app(), "POST", uri, body));
    let code = status.as_u16();
    assert!(
        matches!(code, 200 | 400 | 413 | 422),
        "{uri}: status {code}: {text}"
    );
    assert!(kind.starts_with("application/json"), "{uri}: {kind}");
    let v: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{uri}: {e}: {text}"));
    if code != 200 {
        assert!(v["error"].as_str().is_some_and(|m| !m.is_empty()), "{text}");
    }
    code
}

/// JSON values of any shape, with numbers that stress the library (negative, huge, tiny).
fn any_json() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        prop_oneof![
            Just(1e308),
            Just(-1e308),
            Just(5e-324),
            Just(-0.0),
            Just(0.5),
            Just(-1.0)
        ]
        .prop_map(Value::from),
        "[a-z0-9 ]{0,8}".prop_map(Value::from),
    ];
    leaf.prop_recursive(3, 24, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(Value::from),
            prop::collection::btree_map("[a-z_]{1,8}", inner, 0..4)
                .prop_map(|m| Value::Object(m.into_iter().collect())),
        ]
    })
}

/// Every path to a value inside `v`.
fn paths(v: &Value, here: Vec<String>, out: &mut Vec<Vec<String>>) {
    out.push(here.clone());
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| {
            let mut p = here.clone();
            p.push(k.clone());
            paths(x, p, out);
        }),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| {
            let mut p = here.clone();
            p.push(i.to_string());
            paths(x, p, out);
        }),
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[String]) -> Option<&'a mut Value> {
    path.iter().try_fold(v, |v, k| match v {
        Value::Object(m) => m.get_mut(k),
        Value::Array(a) => a.get_mut(k.parse::<usize>().ok()?),
        _ => None,
    })
}

/// `base` with the value at the `pick`-th path replaced by `with` (or removed from its parent).
fn mutate(base: &Value, pick: usize, with: Value, remove: bool) -> Value {
    let mut v = base.clone();
    let mut all = Vec::new();
    paths(&v, Vec::new(), &mut all);
    let path = &all[pick % all.len()];
    if remove && !path.is_empty() {
        if let Some(parent) = at(&mut v, &path[..path.len() - 1]) {
            let last = &path[path.len() - 1];
            match parent {
                Value::Object(m) => {
                    m.remove(last);
                }
                Value::Array(a) => {
                    if let Ok(i) = last.parse::<usize>() {
                        a.remove(i);
                    }
                }
                _ => {}
            }
        }
    } else if let Some(slot) = at(&mut v, path) {
        *slot = with;
    }
    v
}

fn missions() -> Vec<Value> {
    ["inspection-plane.json", "network-aisles.json"]
        .iter()
        .map(|n| serde_json::from_str(&example(n)).unwrap())
        .collect()
}

fn vroom_problem() -> Value {
    json!({
        "vehicles": [{"id": 1, "start_index": 0, "end_index": 0, "capacity": [6], "max_tasks": 3},
                     {"id": 2, "start_index": 0, "end_index": 0, "capacity": [6]}],
        "jobs": [{"id": 1, "location_index": 1, "delivery": [2]}, {"id": 2, "location_index": 2, "delivery": [3]},
                 {"id": 3, "location_index": 3, "delivery": [4]}],
        "matrix": [[0, 4, 5, 6], [4, 0, 3, 5], [5, 3, 0, 2], [6, 5, 2, 0]]
    })
}

const FAST: &str = "method=savings&time_limit=0.05";

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes(body in prop::collection::vec(any::<u8>(), 0..300)) {
        for uri in ["/plan", "/check", "/vroom"] {
            let code = probe(uri, body.clone());
            prop_assert!(code != 200 || body.first() != Some(&b'{'), "{uri}");
        }
    }

    #[test]
    fn random_json(v in any_json()) {
        let text = v.to_string().into_bytes();
        probe(&format!("/plan?{FAST}"), text.clone());
        probe("/check", text.clone());
        probe(&format!("/vroom?{FAST}"), text);
    }

    #[test]
    fn mutated_missions(which in 0..2usize, pick in any::<usize>(), with in any_json(), remove in any::<bool>()) {
        let m = mutate(&missions()[which], pick, with, remove);
        probe(&format!("/plan?{FAST}"), m.to_string().into_bytes());
        let wrapped = json!({"mission": m, "options": {"method": "sweep"}});
        probe("/plan", wrapped.to_string().into_bytes());
    }

    #[test]
    fn mutated_vroom_problems(pick in any::<usize>(), with in any_json(), remove in any::<bool>()) {
        let p = mutate(&vroom_problem(), pick, with, remove);
        probe(&format!("/vroom?{FAST}"), p.to_string().into_bytes());
    }

    #[test]
    fn truncated_missions(which in 0..2usize, cut in any::<prop::sample::Index>()) {
        let text = missions()[which].to_string();
        let body = text.as_bytes()[..cut.index(text.len())].to_vec();
        prop_assert_eq!(probe("/plan", body), 400);
    }
}

/// The unmutated bodies plan, so that the mutations start from valid requests.
#[test]
fn the_seeds_are_valid() {
    for m in missions() {
        assert_eq!(
            probe(&format!("/plan?{FAST}"), m.to_string().into_bytes()),
            200
        );
    }
    assert_eq!(
        probe(
            &format!("/vroom?{FAST}"),
            vroom_problem().to_string().into_bytes()
        ),
        200
    );
}
