//! `cacn detect` run as a user would: on the `.daa` fixtures, on malformed copies in temporary
//! folders (exit 2, the file and line named, never a panic), and on a scenario.

use std::path::{Path, PathBuf};
use std::process::Command;

const HEADER: &str =
    "t,a,b,range_h_m,range_z_m,closure_h_mps,closure_z_mps,tcpa_s,dcpa_m,tau_mod_s,tcoa_s,ta";

struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn cacn(args: &[&str]) -> Outcome {
    let out = Command::new(env!("CARGO_BIN_EXE_cacn"))
        .args(args)
        .output()
        .expect("the cacn binary runs");
    Outcome {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn arg(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// The rows of a CSV table, each split into cells.
fn table_rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn cell(row: &[String], column: &str) -> String {
    let i = HEADER
        .split(',')
        .position(|c| c == column)
        .expect("a column of the header");
    row[i].clone()
}

fn number(row: &[String], column: &str) -> f64 {
    cell(row, column).parse().expect("a number")
}

#[test]
fn geographic_trace_to_stdout() {
    let out = cacn(&["detect", arg(&fixture("encounter.daa"))]);
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    assert_eq!(out.stdout.lines().next(), Some(HEADER));
    let rows = table_rows(&out.stdout);
    // Four times, the ownship against two aircraft each.
    assert_eq!(rows.len(), 8);
    let pairs: Vec<(String, String, String)> = rows
        .iter()
        .map(|r| (cell(r, "t"), cell(r, "a"), cell(r, "b")))
        .collect();
    assert_eq!(
        pairs[0],
        ("0.000000".into(), "own".into(), "intruder".into())
    );
    assert_eq!(
        pairs[1],
        ("0.000000".into(), "own".into(), "crosser".into())
    );
    assert_eq!(
        pairs[7],
        ("3.000000".into(), "own".into(), "crosser".into())
    );

    // Head-on: 0.04° of latitude on DAIDALUS's sphere (R = 1852 × 10800/π m) and 0.0005° of
    // longitude at 34°N apart, closing at 240 kn, level at the same altitude.
    let r = &rows[0];
    let along = 6_366_707.019_5 * 0.04_f64.to_radians();
    let across = 6_366_707.019_5 * 0.0005_f64.to_radians() * 34.0_f64.to_radians().cos();
    assert!((number(r, "range_h_m") - along.hypot(across)).abs() < 1.0);
    assert!((number(r, "closure_h_mps") - 240.0 * 1852.0 / 3600.0).abs() < 0.1);
    assert!((number(r, "tcpa_s") - 36.0).abs() < 0.01);
    assert!((number(r, "dcpa_m") - across).abs() < 0.1);
    assert_eq!(cell(r, "range_z_m"), "0.000000");
    // A level pair has no time to co-altitude: an empty cell.
    assert_eq!(cell(r, "tcoa_s"), "");
    // τ_mod with the default DMOD of 35 m is just over 36 s, under T_TA = 50 s, but the
    // 46 m miss distance exceeds DMOD: no alert.
    assert!(number(r, "tau_mod_s") > 35.9);
    assert_eq!(cell(r, "ta"), "false");

    // The crosser is 500 ft below, climbing at 500 fpm: 60 s to co-altitude.
    let c = &rows[1];
    assert!((number(c, "range_z_m") - 152.4).abs() < 1e-6);
    assert!((number(c, "closure_z_mps") - 2.54).abs() < 1e-6);
    assert!((number(c, "tcoa_s") - 60.0).abs() < 1e-6);
}

#[test]
fn flags_set_the_thresholds_and_out_writes_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("sub/table.csv");
    let out = cacn(&[
        "detect",
        arg(&fixture("encounter.daa")),
        "--out",
        arg(&out_path),
        "--dmod-m",
        "1222.32",
        "--zthr-m",
        "137.16",
        "--t-ta-s",
        "35",
    ]);
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    let text = std::fs::read_to_string(&out_path).unwrap();
    let rows = table_rows(&text);
    // With DAIDALUS's DO-365 thresholds the head-on pair alerts from the first second (τ_mod
    // 33.3 s < 35 s, miss 46 m < DMOD); the crosser, 500 ft below, does not.
    assert_eq!(cell(&rows[0], "ta"), "true");
    assert!((number(&rows[0], "tau_mod_s") - 33.28).abs() < 0.01);
    assert_eq!(cell(&rows[1], "ta"), "false");
    // The same table as on stdout.
    let stdout = cacn(&[
        "detect",
        arg(&fixture("encounter.daa")),
        "--dmod-m=1222.32",
        "--zthr-m=137.16",
        "--t-ta-s=35",
    ]);
    assert_eq!(stdout.stdout, text);
    // WGS-84 projects a little differently (by about 0.2% here).
    let wgs = cacn(&["detect", arg(&fixture("encounter.daa")), "--earth", "wgs84"]);
    let r = number(&table_rows(&wgs.stdout)[0], "range_h_m") / number(&rows[0], "range_h_m");
    assert!((0.995..1.0).contains(&r), "{r}");
}

#[test]
fn unknown_unit_fixture_exits_2_naming_file_and_line() {
    let path = fixture("bad_unit.daa");
    let out = cacn(&["detect", arg(&path)]);
    assert_eq!(out.code, Some(2), "{}", out.stderr);
    assert!(out.stderr.contains("bad_unit.daa"), "{}", out.stderr);
    assert!(out.stderr.contains("line 5"), "{}", out.stderr);
    assert!(out.stderr.contains("furlong"), "{}", out.stderr);
    assert!(out.stdout.is_empty());
}

#[test]
fn malformed_traces_exit_2_naming_the_line() {
    let good = std::fs::read_to_string(fixture("encounter.daa")).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let dir = tempfile::tempdir().unwrap();
    // (what to do to the file, the line it must name)
    let cases: Vec<(&str, String, usize)> = vec![
        // Line 7: the intruder's row loses its last field.
        (
            "short_row",
            edit(&lines, 7, |l| l.rsplit_once(',').unwrap().0.to_string()),
            7,
        ),
        // Line 9: the ownship's latitude at t = 1 is not a number.
        (
            "not_a_number",
            edit(&lines, 9, |l| l.replacen("34.000555556", "34.00x", 1)),
            9,
        ),
        // Line 10: an extra field.
        ("long_row", edit(&lines, 10, |l| format!("{l}, 7")), 10),
        // Line 5: a speed unit on the track.
        (
            "wrong_unit",
            edit(&lines, 5, |l| {
                l.replacen("[deg], [knot]", "[knot], [knot]", 1)
            }),
            5,
        ),
        // Line 12: a latitude beyond the pole.
        (
            "latitude",
            edit(&lines, 12, |l| l.replacen("34.001111111", "134.0", 1)),
            12,
        ),
    ];
    for (name, text, line) in cases {
        let path = dir.path().join(format!("{name}.daa"));
        std::fs::write(&path, text).unwrap();
        let out = cacn(&["detect", arg(&path)]);
        assert_eq!(out.code, Some(2), "{name}: {}", out.stderr);
        assert!(
            out.stderr.contains(&format!("{name}.daa")),
            "{name}: {}",
            out.stderr
        );
        assert!(
            out.stderr.contains(&format!("line {line}:")),
            "{name}: {}",
            out.stderr
        );
        assert!(!out.stderr.contains("panicked"), "{name}: {}", out.stderr);
    }
}

/// `lines` with line `n` (1-based) replaced by `f` of it.
fn edit(lines: &[&str], n: usize, f: impl Fn(&str) -> String) -> String {
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    out[n - 1] = f(lines[n - 1]);
    out.join("\n") + "\n"
}

#[test]
fn unreadable_input_and_bad_flags_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.daa");
    let out = cacn(&["detect", arg(&missing)]);
    assert_eq!(out.code, Some(2));
    assert!(out.stderr.contains("missing.daa"), "{}", out.stderr);
    let empty = dir.path().join("empty.daa");
    std::fs::write(&empty, "# nothing\n").unwrap();
    assert_eq!(cacn(&["detect", arg(&empty)]).code, Some(2));
    let out = cacn(&["detect", arg(&fixture("encounter.daa")), "--dmod-m", "-1"]);
    assert_eq!(out.code, Some(2));
    assert!(out.stderr.contains("--dmod-m"), "{}", out.stderr);
    assert_eq!(
        cacn(&["detect", arg(&fixture("encounter.daa")), "--t-ta-s", "NaN"]).code,
        Some(2)
    );
    assert_eq!(
        cacn(&["detect", arg(&fixture("encounter.daa")), "--earth", "flat"]).code,
        Some(2)
    );
}

#[test]
fn scenario_is_flown_without_resolution_with_its_own_thresholds() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pair.toml");
    std::fs::write(
        &path,
        "name = \"pair\"\n\
         [params]\n\
         dmod_m = 35.0\n\
         [[uav]]\n\
         id = \"A\"\n\
         start = [0.0, 0.0, 100.0]\n\
         goal = [2000.0, 0.0, 100.0]\n\
         [[uav]]\n\
         id = \"B\"\n\
         start = [2000.0, 0.0, 100.0]\n\
         goal = [0.0, 0.0, 100.0]\n",
    )
    .unwrap();
    let out = cacn(&["detect", arg(&path)]);
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    let rows = table_rows(&out.stdout);
    // Closing at 20 m/s from 2000 m: recorded from t = 49 s (1020 m, within 50 s × 20 m/s +
    // 35 m), first alert at t = 50 s (τ_mod = 49.94 s), met at t = 100 s, left at t = 151 s.
    assert_eq!(rows.len(), 103);
    assert_eq!(cell(&rows[0], "t"), "49.000000");
    assert_eq!(
        (cell(&rows[0], "a"), cell(&rows[0], "b")),
        ("A".into(), "B".into())
    );
    assert_eq!(cell(&rows[0], "ta"), "false");
    assert_eq!(cell(&rows[1], "ta"), "true");
    assert_eq!(cell(&rows[1], "tau_mod_s"), "49.938750");
    // Once past each other they diverge: no tau, closest approach now.
    let last = rows.last().unwrap();
    assert_eq!(
        (cell(last, "tau_mod_s"), cell(last, "tcpa_s")),
        (String::new(), "0.000000".into())
    );
    // The flag overrides the scenario's T_TA: 40 s delays the first alert to t = 60 s.
    let out = cacn(&["detect", arg(&path), "--t-ta-s", "40"]);
    let rows = table_rows(&out.stdout);
    let first = rows.iter().find(|r| cell(r, "ta") == "true").unwrap();
    assert_eq!(cell(first, "t"), "60.000000");
    // An invalid scenario is bad input too.
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[[uav]]\nid = \"\"\n").unwrap();
    assert_eq!(cacn(&["detect", arg(&bad)]).code, Some(2));
}
