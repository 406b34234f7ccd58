//! `cacn validate` run as a user would: one temporary file per malformed case, each expected
//! to exit with code 2 and a message naming the file, the field and the line; never a panic.

use std::path::Path;
use std::process::Command;

/// A valid two-UAV scenario; cases edit it.
const BASE: &str = "\
name = \"pair\"
[params]
separation_m = 35.0
[[uav]]
id = \"A\"
start = [0.0, 0.0, 100.0]
goal = [2000.0, 0.0, 100.0]
[[uav]]
id = \"B\"
start = [2000.0, 0.0, 100.0]
goal = [0.0, 0.0, 100.0]
";

/// The same scenario as JSON.
const BASE_JSON: &str = r#"{
  "name": "pair",
  "params": { "separation_m": 35.0 },
  "uav": [
    { "id": "A", "start": [0.0, 0.0, 100.0], "goal": [2000.0, 0.0, 100.0] },
    { "id": "B", "start": [2000.0, 0.0, 100.0], "goal": [0.0, 0.0, 100.0] }
  ]
}
"#;

struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn run_on(path: &Path) -> Outcome {
    let out = Command::new(env!("CARGO_BIN_EXE_cacn"))
        .arg("validate")
        .arg(path)
        .output()
        .expect("the cacn binary runs");
    let o = Outcome {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    assert!(
        !o.stderr.contains("panicked"),
        "cacn panicked on {}:\n{}",
        path.display(),
        o.stderr
    );
    o
}

/// Writes `contents` to a temporary file `name` and runs `cacn validate` on it.
fn validate(name: &str, contents: &[u8]) -> Outcome {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join(name);
    std::fs::write(&path, contents).expect("the file is written");
    run_on(&path)
}

/// Expects bad input (exit 2) with every `needle` in stderr; returns stderr.
fn rejected(name: &str, contents: impl AsRef<[u8]>, needles: &[&str]) -> String {
    let o = validate(name, contents.as_ref());
    assert_eq!(
        o.code,
        Some(2),
        "exit code for {name}; stderr:\n{}",
        o.stderr
    );
    assert!(
        o.stderr.contains(name),
        "stderr names the file:\n{}",
        o.stderr
    );
    for needle in needles {
        assert!(
            o.stderr.contains(needle),
            "stderr lacks {needle:?}:\n{}",
            o.stderr
        );
    }
    assert!(!o.stdout.contains("ok"), "no ok on failure:\n{}", o.stdout);
    o.stderr
}

fn edit(from: &str, to: &str) -> String {
    let text = BASE.replacen(from, to, 1);
    assert_ne!(text, BASE, "{from:?} not in BASE");
    text
}

#[test]
fn valid_toml_prints_summary_and_ok() {
    let o = validate("pair.toml", BASE.as_bytes());
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    assert!(o.stdout.contains("scenario: pair"), "{}", o.stdout);
    assert!(o.stdout.contains("UAVs: 2"), "{}", o.stdout);
    assert!(o.stdout.ends_with("ok\n"), "{}", o.stdout);
    assert!(o.stderr.is_empty(), "{}", o.stderr);
}

#[test]
fn toml_and_json_twins_are_equal() {
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("pair.toml");
    let json = dir.path().join("pair.json");
    std::fs::write(&toml, BASE).unwrap();
    std::fs::write(&json, BASE_JSON).unwrap();
    let (t, j) = (run_on(&toml), run_on(&json));
    assert_eq!(
        (t.code, j.code),
        (Some(0), Some(0)),
        "{}{}",
        t.stderr,
        j.stderr
    );
    assert_eq!(t.stdout, j.stdout);
    assert_eq!(
        cacn::scenario::load(&toml).unwrap(),
        cacn::scenario::load(&json).unwrap()
    );
}

#[test]
fn missing_field() {
    let text = edit("goal = [0.0, 0.0, 100.0]\n", "");
    rejected(
        "s.toml",
        text,
        &["s.toml:8:1: uav[1].goal", "missing field `goal`"],
    );
    rejected(
        "s.json",
        r#"{"uav": [{"id": "A", "start": [0, 0, 100]}]}"#,
        &["s.json:1:10: uav[0].goal", "missing field `goal`"],
    );
}

#[test]
fn misspelt_key() {
    let text = edit("separation_m", "sepration_m");
    rejected(
        "s.toml",
        text,
        &[
            "s.toml:3:1: params.sepration_m",
            "unknown field `sepration_m`",
            "separation_m",
        ],
    );
    let json = BASE_JSON.replace("separation_m", "sepration_m");
    rejected(
        "s.json",
        json,
        &["s.json:3:15: params.sepration_m", "unknown field"],
    );
}

#[test]
fn nan_and_inf() {
    rejected(
        "s.toml",
        edit("separation_m = 35.0", "separation_m = nan"),
        &["s.toml:3:16: params.separation_m", "finite", "NaN"],
    );
    rejected(
        "s.toml",
        edit(
            "goal = [2000.0, 0.0, 100.0]",
            "goal = [2000.0, -inf, 100.0]",
        ),
        &["s.toml:7:17: uav[0].goal[1]", "finite", "-inf"],
    );
    rejected(
        "s.toml",
        format!("{BASE}speed_mps = +inf\n"),
        &["s.toml:12:13: uav[1].speed_mps", "inf"],
    );
    rejected(
        "s.json",
        BASE_JSON.replace("35.0", "NaN"),
        &[
            "s.json:3:",
            "params.separation_m",
            "NaN is not a JSON number",
        ],
    );
    rejected(
        "s.json",
        BASE_JSON.replace("35.0", "Infinity"),
        &["s.json:3:", "Infinity"],
    );
}

#[test]
fn negative_speed() {
    rejected(
        "s.toml",
        format!("{BASE}speed_mps = -2.0\n"),
        &["s.toml:12:13: uav[1].speed_mps: speed must be > 0, got -2"],
    );
    rejected(
        "s.toml",
        edit("separation_m = 35.0", "speed_mps = -10"),
        &["s.toml:3:13: params.speed_mps: speed must be > 0, got -10"],
    );
}

#[test]
fn duplicate_id() {
    rejected(
        "s.toml",
        edit("id = \"B\"", "id = \"A\""),
        &["s.toml:9:6: uav[1].id", "duplicate id \"A\""],
    );
}

#[test]
fn empty_id() {
    rejected(
        "s.toml",
        edit("id = \"B\"", "id = \"\""),
        &["s.toml:9:6: uav[1].id", "must not be empty"],
    );
}

#[test]
fn toml_syntax_error() {
    rejected(
        "s.toml",
        edit("goal = [0.0, 0.0, 100.0]", "goal = [0.0, 0.0, 100.0"),
        &["s.toml:11:24:", "unclosed array"],
    );
    rejected("s.toml", edit("id = \"B\"", "id = B"), &["s.toml:9:6:"]);
}

#[test]
fn json_syntax_error() {
    rejected(
        "s.json",
        BASE_JSON.replace("\"pair\",", "\"pair\""),
        &["s.json:3:3:", "expected `,` or `}`"],
    );
    rejected("s.json", "{\"uav\": [", &["s.json:1:", "EOF"]);
}

#[test]
fn binary_garbage() {
    let garbage: Vec<u8> = (0..512u32).map(|i| (i * 167 + 13) as u8).collect();
    rejected("s.toml", &garbage, &["s.toml:", "not UTF-8"]);
    rejected("s.json", b"\x00\x01\x02{}", &["s.json:1:1:", "binary"]);
    // No extension: sniffed, still rejected cleanly.
    rejected("blob", &garbage, &["blob"]);
}

#[test]
fn empty_file() {
    rejected("s.toml", "", &["s.toml: ", "empty"]);
    rejected("s.json", "\n  \n", &["s.json: ", "blank"]);
    rejected(
        "s.toml",
        "# nothing but a comment\n",
        &["s.toml: uav:", "at least one UAV"],
    );
}

#[test]
fn start_equal_to_goal() {
    rejected(
        "s.toml",
        edit("goal = [0.0, 0.0, 100.0]", "goal = [2000.0, 0.0, 100.0]"),
        &["s.toml:11:8: uav[1].goal", "goal equals start"],
    );
}

#[test]
fn starts_inside_the_separation() {
    let stderr = rejected(
        "s.toml",
        edit("start = [2000.0, 0.0, 100.0]", "start = [20.0, 0.0, 100.0]"),
        &[
            "s.toml:10:9: uav[1].start",
            "\"A\"",
            "\"B\"",
            "20 m",
            "separation_m = 35",
        ],
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}

#[test]
fn missing_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("absent.toml");
    let o = run_on(&path);
    assert_eq!(o.code, Some(2));
    assert!(
        o.stderr.contains("absent.toml: no such file"),
        "{}",
        o.stderr
    );
    // A folder is not a scenario either.
    let o = run_on(dir.path());
    assert_eq!(o.code, Some(2));
    assert!(o.stderr.contains("is a directory"), "{}", o.stderr);
}

#[test]
fn several_problems_all_reported() {
    let text = BASE
        .replace("separation_m = 35.0", "separation_m = -1\nstep_s = 0")
        .replace("id = \"B\"", "id = \"\"\nspeed_mps = 0")
        .replace("goal = [2000.0, 0.0, 100.0]", "goal = [2000.0, 0.0, nan]");
    let stderr = rejected(
        "s.toml",
        text,
        &[
            "s.toml:3:16: params.separation_m",
            "s.toml:4:10: params.step_s",
            "s.toml:8:", // uav[0].goal[2]
            "s.toml:10:6: uav[1].id",
            "s.toml:11:13: uav[1].speed_mps",
        ],
    );
    assert_eq!(stderr.lines().count(), 5, "{stderr}");
}

#[test]
fn deep_nesting_is_rejected_not_a_crash() {
    let deep = format!("name = {}{}\n", "[".repeat(50_000), "]".repeat(50_000));
    rejected("s.toml", deep, &["s.toml:1:"]);
    let deep = format!("{{\"name\": {}{}}}", "[".repeat(50_000), "]".repeat(50_000));
    rejected("s.json", deep, &["s.json:1:"]);
}

#[test]
fn no_argument_is_a_usage_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_cacn"))
        .arg("validate")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
