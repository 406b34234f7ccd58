//! `cacn advise`: a DAIDALUS trace replayed through the resolver, advisories as CSV.

mod common;

use std::path::Path;

use common::{fails, ok};

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures"))
}

/// A Euclidean head-on pair, 1200 m apart at 100 m, closing at 20 m/s, recorded every second.
fn head_on_trace(dir: &Path) -> std::path::PathBuf {
    let mut text = String::from(
        "NAME, sx, sy, sz, vx, vy, vz, time\n[none], [m], [m], [m], [m/s], [m/s], [m/s], [s]\n",
    );
    for t in 0..80 {
        text += &format!("own, {}, 0, 100, 10, 0, 0, {t}\n", 10 * t);
        text += &format!("other, {}, 3, 100, -10, 0, 0, {t}\n", 1200 - 10 * t);
    }
    let path = dir.join("head-on.daa");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_head_on_trace_gets_advisories_then_a_return() {
    let dir = tempfile::tempdir().unwrap();
    let trace = head_on_trace(dir.path());
    let csv = ok(&["advise", trace.to_str().unwrap()], dir.path());
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,aircraft,advisory,sense,target_alt_m,rate_mps,intruder")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let first = rows
        .iter()
        .find(|r| r[2] == "maneuver")
        .expect("a manoeuvre advisory");
    // Against the other aircraft, a level change of at least the separation (35 m).
    assert!(matches!(first[1], "own" | "other"));
    assert_eq!(first[6], if first[1] == "own" { "other" } else { "own" });
    let target: f64 = first[4].parse().unwrap();
    assert!((target - 100.0).abs() >= 35.0 - 1e-6, "target {target}");
    assert!(matches!(first[3], "climb" | "descend"));
    let rate: f64 = first[5].parse().unwrap();
    assert!(rate > 0.0);
    // Once they have passed, the advised aircraft is sent back to its route level.
    let back = rows
        .iter()
        .find(|r| r[2] == "return" && r[1] == first[1])
        .expect("a return advisory");
    assert_eq!(back[4].parse::<f64>().unwrap(), 100.0);
}

#[test]
fn every_method_advises_and_the_replay_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let trace = head_on_trace(dir.path());
    for m in [
        "contraction",
        "degree",
        "random",
        "tcas",
        "mvp",
        "orca",
        "none",
    ] {
        let a = ok(
            &["advise", trace.to_str().unwrap(), "--method", m],
            dir.path(),
        );
        let b = ok(
            &["advise", trace.to_str().unwrap(), "--method", m],
            dir.path(),
        );
        assert_eq!(a, b, "{m}");
        let advisories = a.lines().count() - 1;
        if m == "none" {
            assert_eq!(advisories, 0);
        } else {
            assert!(advisories > 0, "{m} advised nothing");
        }
    }
}

#[test]
fn a_geographic_trace_is_advised_in_its_altitude_reference() {
    let dir = tempfile::tempdir().unwrap();
    let path = fixtures().join("encounter.daa");
    let out = dir.path().join("adv.csv");
    ok(
        &[
            "advise",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    let csv = std::fs::read_to_string(&out).unwrap();
    assert!(csv.starts_with("t_s,aircraft,advisory"));
    // Targets are altitudes near the recorded ones (5000 ft = 1524 m, 4500 ft = 1372 m).
    for row in csv.lines().skip(1) {
        let target: f64 = row.split(',').nth(4).unwrap().parse().unwrap();
        assert!((1000.0..2200.0).contains(&target), "{row}");
    }
}

#[test]
fn bad_input_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&["advise", "missing.daa"], dir.path());
    assert!(err.contains("missing.daa"), "{err}");
    let bad = fixtures().join("bad_unit.daa");
    let err = fails(&["advise", bad.to_str().unwrap()], dir.path());
    assert!(err.contains("bad_unit.daa"), "{err}");
    let trace = head_on_trace(dir.path());
    let err = fails(
        &["advise", trace.to_str().unwrap(), "--method", "bogus"],
        dir.path(),
    );
    assert!(err.contains("bogus"), "{err}");
}
