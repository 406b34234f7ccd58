//! `cacn demo` and `cacn run` as a user runs them: the real binary in temporary folders.

use std::path::Path;
use std::process::Command;

fn cacn(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cacn"))
        .args(args)
        .output()
        .expect("cacn runs")
}

fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("valid JSON")
}

fn events(dir: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(dir.join("events.jsonl"))
        .expect("events.jsonl")
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
        .collect()
}

fn demo(method: &str, dir: &Path) {
    let out = cacn(&["demo", "--method", method, "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn demo_resolves_with_both_cn_methods() {
    let tmp = tempfile::tempdir().unwrap();
    for (method, key) in [("contraction", "UAV9"), ("degree", "UAV1")] {
        let dir = tmp.path().join(method);
        demo(method, &dir);
        let s = summary(&dir);
        assert_eq!(s["uav_count"], 9);
        assert_eq!(s["arrived"], 9, "{method}");
        assert_eq!(s["los_events"], 0, "{method}");
        assert!(s["min_separation_m"].as_f64().unwrap() >= 35.0);
        assert!(s["maneuvers"].as_u64().unwrap() >= 1);
        let ev = events(&dir);
        let first_ta = ev.iter().find(|e| e["kind"] == "ta").unwrap();
        assert_eq!(first_ta["pair"], serde_json::json!(["UAV1", "UAV9"]));
        let first_key = ev.iter().find(|e| e["kind"] == "key_node").unwrap();
        assert_eq!(first_key["uav"], key, "{method}");
        assert_eq!(first_key["method"], method);
        for f in [
            "trajectories.csv",
            "trajectories_xy.svg",
            "altitude.svg",
            "separation.svg",
            "network.svg",
        ] {
            assert!(dir.join(f).exists(), "{f}");
        }
        let csv = std::fs::read_to_string(dir.join("trajectories.csv")).unwrap();
        assert!(csv.starts_with("t,id,x,y,z,vx,vy,vz,pitch,mode"));
    }
}

#[test]
fn demo_without_resolution_loses_separation() {
    let tmp = tempfile::tempdir().unwrap();
    demo("none", tmp.path());
    let s = summary(tmp.path());
    assert!(s["los_events"].as_u64().unwrap() >= 1);
    assert_eq!(s["conflicts"], 4);
    assert_eq!(s["maneuvers"], 0);
}

#[test]
fn same_scenario_and_seed_give_identical_files_and_seeds_matter_for_random() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case-study.toml");
    let run = |name: &str, seed: &str| {
        let dir = tmp.path().join(name);
        let out = cacn(&[
            "run",
            scenario.to_str().unwrap(),
            "--method",
            "random",
            "--seed",
            seed,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        dir
    };
    let (a, b) = (run("a", "3"), run("b", "3"));
    for f in ["trajectories.csv", "events.jsonl"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
    let keys = |d: &Path| {
        events(d)
            .into_iter()
            .filter(|e| e["kind"] == "key_node")
            .map(|e| e["uav"].to_string())
            .collect::<Vec<_>>()
    };
    let differs = (4..12).any(|s| keys(&run(&format!("s{s}"), &s.to_string())) != keys(&a));
    assert!(differs, "no other seed changed the random key nodes");
}

#[test]
fn unknown_method_is_a_usage_error() {
    let out = cacn(&["demo", "--method", "nosuch"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nosuch"));
}

#[test]
fn run_on_a_missing_file_exits_2_naming_it() {
    let out = cacn(&["run", "no/such/file.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/file.toml"));
}
