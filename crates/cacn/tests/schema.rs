//! The JSON Schema of scenario files (draft 2020-12), checked with the `jsonschema` crate: it
//! accepts every valid file (the shipped examples, geographic ones) and refuses unknown keys
//! and malformed values at every level.

use std::path::Path;

use cacn::scenario::json_schema;
use serde_json::{Value, json};

fn validator() -> jsonschema::Validator {
    jsonschema::draft202012::new(&json_schema()).expect("the schema is a valid 2020-12 schema")
}

/// A scenario file as the JSON value the schema checks (TOML converted).
fn read(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap();
    if path.extension().is_some_and(|e| e == "json") {
        serde_json::from_str(&text).unwrap()
    } else {
        let v: toml::Value = toml::from_str(&text).unwrap();
        serde_json::to_value(v).unwrap()
    }
}

#[test]
fn schema_accepts_every_shipped_scenario() {
    let v = validator();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap().flatten() {
        let path = entry.path();
        if !path.extension().is_some_and(|e| e == "toml" || e == "json") {
            continue;
        }
        let value = read(&path);
        let errors: Vec<String> = v
            .iter_errors(&value)
            .map(|e| format!("{e} at {}", e.instance_path))
            .collect();
        assert!(errors.is_empty(), "{}: {errors:?}", path.display());
        checked += 1;
    }
    assert!(checked >= 3, "{checked}");
}

fn base() -> Value {
    json!({
        "name": "x",
        "origin": {"lat_deg": 52.0, "lon_deg": 4.0, "alt_m": 0.0},
        "params": {"step_s": 1.0, "t_net_s": 40.0, "sense_weights": {"intruders": 0.5}, "edge_rule": "literal-eq9", "seed": 7},
        "uav": [
            {"id": "A", "start": [0, 0, 100], "goal": {"lat_deg": 52.01, "lon_deg": 4.0, "alt_m": 100.0}, "speed_mps": 12.0},
            {"id": "B", "start": [0.0, 500.0, 100.0], "goal": [1000.0, 500.0, 100.0]}
        ]
    })
}

#[test]
fn schema_accepts_geographic_and_metric_positions() {
    assert!(validator().is_valid(&base()));
}

#[test]
fn schema_refuses_unknown_keys_and_bad_values() {
    let v = validator();
    type Edit = Box<dyn Fn(&mut Value)>;
    let cases: Vec<(&str, Edit)> = vec![
        ("top-level typo", Box::new(|s| s["uavs"] = json!([]))),
        (
            "params typo",
            Box::new(|s| s["params"]["step"] = json!(1.0)),
        ),
        (
            "weights typo",
            Box::new(|s| s["params"]["sense_weights"]["w1"] = json!(1.0)),
        ),
        ("uav typo", Box::new(|s| s["uav"][0]["speed"] = json!(1.0))),
        (
            "origin typo",
            Box::new(|s| s["origin"]["lng_deg"] = json!(1.0)),
        ),
        (
            "geo position typo",
            Box::new(|s| s["uav"][0]["goal"]["lng_deg"] = json!(1.0)),
        ),
        (
            "two coordinates",
            Box::new(|s| s["uav"][1]["start"] = json!([0.0, 1.0])),
        ),
        (
            "four coordinates",
            Box::new(|s| s["uav"][1]["start"] = json!([0.0, 1.0, 2.0, 3.0])),
        ),
        (
            "text coordinate",
            Box::new(|s| s["uav"][1]["start"] = json!([0.0, "1", 2.0])),
        ),
        (
            "missing goal",
            Box::new(|s| {
                s["uav"][1].as_object_mut().unwrap().remove("goal");
            }),
        ),
        (
            "missing alt",
            Box::new(|s| {
                s["origin"].as_object_mut().unwrap().remove("alt_m");
            }),
        ),
        (
            "latitude",
            Box::new(|s| s["origin"]["lat_deg"] = json!(91.0)),
        ),
        ("step", Box::new(|s| s["params"]["step_s"] = json!(0.0))),
        (
            "speed",
            Box::new(|s| s["uav"][0]["speed_mps"] = json!(-1.0)),
        ),
        (
            "pitch",
            Box::new(|s| s["params"]["pitch_max_rad"] = json!(2.0)),
        ),
        (
            "edge rule",
            Box::new(|s| s["params"]["edge_rule"] = json!("eq9")),
        ),
        ("seed", Box::new(|s| s["params"]["seed"] = json!(-1))),
        ("empty id", Box::new(|s| s["uav"][0]["id"] = json!(""))),
        ("no uav", Box::new(|s| s["uav"] = json!([]))),
    ];
    for (what, edit) in cases {
        let mut s = base();
        edit(&mut s);
        assert!(
            !v.is_valid(&s),
            "the schema accepts a scenario with a bad {what}: {s}"
        );
    }
}
