//! Tests of reading, validating and writing scenarios: one per rule, per malformed input and
//! per location, plus round trips and inputs that must not panic.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::prelude::*;

use super::*;

/// A valid scenario of two UAVs; tests append or replace lines.
const BASE: &str = "\
name = \"base\"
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

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/scenarios")
        .join(name)
}

fn toml_err(text: &str) -> ScenarioError {
    match parse_str(text, Format::Toml, "t.toml") {
        Ok(s) => panic!("expected an error, got {s:?}"),
        Err(e) => e,
    }
}

fn json_err(text: &str) -> ScenarioError {
    match parse_str(text, Format::Json, "t.json") {
        Ok(s) => panic!("expected an error, got {s:?}"),
        Err(e) => e,
    }
}

/// The single problem of an error.
fn only(e: &ScenarioError) -> &Problem {
    assert_eq!(e.problems.len(), 1, "{e}");
    &e.problems[0]
}

/// A temporary file, removed on drop (the library has no tempfile dependency).
struct TempFile(PathBuf);

impl TempFile {
    fn new(name: &str, contents: &[u8]) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "cacn-scenario-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, contents).unwrap();
        Self(path)
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if let Some(dir) = self.0.parent() {
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}

// ---- valid files, equal formats, round trips ----

#[test]
fn scenario_base_is_valid() {
    let s = parse_str(BASE, Format::Toml, "base").unwrap();
    assert_eq!(s.uavs.len(), 2);
    assert_eq!(s.params, Params::default());
    assert!(s.validate().is_empty());
}

#[test]
fn scenario_toml_and_json_twins_are_equal() {
    let t = load(&fixture("head-on.toml")).unwrap();
    let j = load(&fixture("head-on.json")).unwrap();
    assert_eq!(t, j);
    assert_eq!(t.params.step_s, 0.5);
    assert_eq!(t.params.sense_weights.robustness, 0.25);
    assert_eq!(t.params.edge_rule, crate::params::EdgeRule::LiteralEq9);
    assert_eq!(t.uavs[1].speed_mps, Some(12.5));
    assert_eq!(t.speed_of(0), 10.0);
    assert_eq!(t.nominal_time_s(1), 2000.0 / 12.5);
}

#[test]
fn scenario_files_in_the_workspace_are_valid() {
    // Every scenario shipped in `scenarios/` (the case study among them, once written).
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if Format::from_extension(&path).is_some()
            && let Err(e) = load(&path)
        {
            panic!("{e}");
        }
    }
}

#[test]
fn scenario_round_trips_exactly() {
    let s = load(&fixture("head-on.toml")).unwrap();
    let toml = to_toml_string(&s).unwrap();
    assert_eq!(parse_str(&toml, Format::Toml, "rt").unwrap(), s, "{toml}");
    let json = to_json_string(&s).unwrap();
    assert_eq!(parse_str(&json, Format::Json, "rt").unwrap(), s, "{json}");
    assert!(json.contains("\"start\": [0.0, 0.0, 100.0]"), "{json}");
    // Default parameters and absent options round-trip too.
    let s = parse_str(BASE, Format::Toml, "base").unwrap();
    assert_eq!(
        parse_str(&to_toml_string(&s).unwrap(), Format::Toml, "rt").unwrap(),
        s
    );
    assert_eq!(
        parse_str(&to_json_string(&s).unwrap(), Format::Json, "rt").unwrap(),
        s
    );
}

#[test]
fn scenario_writers_refuse_what_the_format_cannot_hold() {
    let mut s = parse_str(BASE, Format::Toml, "base").unwrap();
    s.params.seed = u64::MAX;
    let e = to_toml_string(&s).unwrap_err();
    assert_eq!(only(&e).field, "params.seed");
    assert!(to_json_string(&s).is_ok());
    s.params.seed = 1;
    s.uavs[1].goal.y = Real::NAN;
    let e = to_json_string(&s).unwrap_err();
    assert_eq!(only(&e).field, "uav[1].goal[1]");
    // TOML has nan: written and read back (as a problem, NaN being invalid).
    let toml = to_toml_string(&s).unwrap();
    assert_eq!(only(&toml_err(&toml)).field, "uav[1].goal[1]");
}

fn finite() -> impl Strategy<Value = Real> {
    prop_oneof![
        -1e6..1e6_f64,
        any::<f64>().prop_filter("finite", |v| v.is_finite()),
    ]
}

fn vec3() -> impl Strategy<Value = Vec3> {
    (finite(), finite(), finite()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

prop_compose! {
    fn arb_scenario()(
        name in proptest::option::of("[ -~]{0,12}"),
        step in finite(), sep in finite(), seed in 0..=i64::MAX as u64,
        t_net in proptest::option::of(finite()),
        uavs in proptest::collection::vec(
            ("[a-zA-Z0-9 _\"\\\\é,\\[\\]]{0,8}", vec3(), vec3(), proptest::option::of(finite()),
             any::<bool>()),
            0..5),
        noise in finite(), stale in proptest::option::of(finite()), wind in (finite(), finite()),
    ) -> Scenario {
        let mut s = Scenario { name, ..Scenario::default() };
        s.params.step_s = step;
        s.params.separation_m = sep;
        s.params.seed = seed;
        s.params.t_net_s = t_net;
        s.disturbance.position_noise_m = noise;
        s.disturbance.stale_after_s = stale;
        s.disturbance.wind_mps = [wind.0, wind.1];
        s.uavs = uavs.into_iter().map(|(id, start, goal, speed_mps, cooperative)| UavSpec {
            id, start, goal, speed_mps, cooperative,
        }).collect();
        s
    }
}

proptest! {
    /// Any scenario with finite numbers is written and read back bit for bit (valid or
    /// not, so serde is used directly, without validation).
    #[test]
    fn scenario_serde_round_trip(s in arb_scenario()) {
        let toml = to_toml_string(&s).unwrap();
        prop_assert_eq!(&toml::from_str::<Scenario>(&toml).unwrap(), &s);
        let json = to_json_string(&s).unwrap();
        prop_assert_eq!(&serde_json::from_str::<Scenario>(&json).unwrap(), &s);
    }

    /// Parsing arbitrary text returns (it never panics) in both formats.
    #[test]
    fn scenario_arbitrary_text_never_panics(text in "\\PC{0,200}") {
        let _ = parse_str(&text, Format::Toml, "x");
        let _ = parse_str(&text, Format::Json, "x");
    }
}

// ---- reading files ----

#[test]
fn scenario_missing_file() {
    let e = load(Path::new("/nonexistent/dir/x.toml")).unwrap_err();
    assert_eq!(e.file, "/nonexistent/dir/x.toml");
    assert_eq!(e.to_string(), "/nonexistent/dir/x.toml: no such file");
}

#[test]
fn scenario_directory_is_not_a_file() {
    let f = TempFile::new("a.toml", b"");
    let dir = f.0.parent().unwrap();
    let e = load(dir).unwrap_err();
    assert!(only(&e).message.contains("is a directory"), "{e}");
}

#[test]
fn scenario_empty_and_blank_files() {
    let f = TempFile::new("empty.toml", b"");
    let e = load(&f.0).unwrap_err();
    assert!(only(&e).message.contains("empty"), "{e}");
    let f = TempFile::new("blank.json", b"  \n\t\n");
    let e = load(&f.0).unwrap_err();
    assert!(only(&e).message.contains("blank"), "{e}");
}

#[test]
fn scenario_binary_garbage() {
    let f = TempFile::new(
        "garbage.toml",
        b"name = \"x\"\n\x89PNG\r\n\x1a\n\x00\xff\xfe",
    );
    let e = load(&f.0).unwrap_err();
    let p = only(&e);
    assert!(p.message.contains("not UTF-8"), "{e}");
    assert_eq!((p.line, p.column), (Some(2), Some(1)));
    // Valid UTF-8 with NUL bytes is binary too.
    let f = TempFile::new("nul.json", b"{\"name\": \"a\0b\"}");
    let e = load(&f.0).unwrap_err();
    assert!(only(&e).message.contains("binary"), "{e}");
}

#[test]
fn scenario_format_from_extension_or_content() {
    let json = to_json_string(&parse_str(BASE, Format::Toml, "b").unwrap()).unwrap();
    // No telling extension: sniffed.
    let f = TempFile::new("scenario.txt", json.as_bytes());
    assert!(load(&f.0).is_ok());
    let f = TempFile::new("scenario", BASE.as_bytes());
    assert!(load(&f.0).is_ok());
    // Upper-case extensions count; a byte-order mark is skipped.
    let f = TempFile::new("S.TOML", format!("\u{feff}{BASE}").as_bytes());
    assert!(load(&f.0).is_ok());
    // The extension wins over the content.
    let f = TempFile::new("wrong.toml", json.as_bytes());
    assert!(load(&f.0).is_err());
    assert_eq!(Format::sniff("  \n {"), Format::Json);
    assert_eq!(Format::sniff("[[uav]]"), Format::Toml);
}

// ---- syntax, type and unknown-key errors, located ----

#[test]
fn scenario_toml_syntax_error_has_line_and_column() {
    let text = BASE.replace("goal = [2000.0, 0.0, 100.0]", "goal = [2000.0, 0.0 100.0]");
    let e = toml_err(&text);
    let p = only(&e);
    assert_eq!(p.line, Some(7));
    assert!(p.column.is_some());
    assert!(e.to_string().starts_with("t.toml:7:"), "{e}");
}

#[test]
fn scenario_json_syntax_error_has_line_and_column() {
    let e = json_err("{\n  \"name\": \"x\",\n  \"uav\": [\n    {\"id\" \"A\"}\n  ]\n}\n");
    let p = only(&e);
    assert_eq!(p.line, Some(4));
    assert_eq!(p.column, Some(11));
    assert!(p.message.contains("expected `:`"), "{e}");
    let e = json_err("{\"uav\": [");
    assert!(only(&e).message.contains("EOF"), "{e}");
}

#[test]
fn scenario_misspelt_key_is_an_error_with_a_suggestion() {
    let e = toml_err(&BASE.replace("separation_m", "sepration_m"));
    let p = only(&e);
    assert_eq!(p.field, "params.sepration_m");
    assert_eq!((p.line, p.column), (Some(3), Some(1)));
    assert!(p.message.contains("did you mean `separation_m`"), "{e}");

    let e = json_err(r#"{"params": {"sepration_m": 3}, "uav": []}"#);
    let p = only(&e);
    assert_eq!(p.field, "params.sepration_m");
    assert_eq!((p.line, p.column), (Some(1), Some(13)));
    assert!(p.message.contains("did you mean `separation_m`"), "{e}");

    // A key far from every known one: serde's list of the expected keys.
    let e = toml_err(&format!("{BASE}colour = \"red\"\n"));
    let p = only(&e);
    assert_eq!(p.field, "uav[1].colour");
    assert!(p.message.contains("expected one of"), "{e}");

    let e = toml_err(&format!("top = 1\n{BASE}"));
    assert_eq!(only(&e).field, "top");
}

#[test]
fn scenario_missing_field_names_it() {
    let text = BASE.replace("goal = [0.0, 0.0, 100.0]\n", "");
    let e = toml_err(&text);
    let p = only(&e);
    assert_eq!(p.field, "uav[1].goal");
    assert_eq!(p.line, Some(8));
    assert!(p.message.contains("missing field `goal`"), "{e}");

    let e = json_err(
        "{\"uav\": [\n {\"id\": \"A\", \"start\": [0, 0, 1], \"goal\": [9, 0, 1]},\n {\"id\": \"B\", \"start\": [0, 0, 1]}\n]}",
    );
    let p = only(&e);
    assert_eq!(p.field, "uav[1].goal");
    assert_eq!((p.line, p.column), (Some(3), Some(2)));
}

#[test]
fn scenario_type_errors_are_located() {
    let e = toml_err(&BASE.replace("separation_m = 35.0", "separation_m = \"35\""));
    let p = only(&e);
    assert_eq!(p.field, "params.separation_m");
    assert_eq!((p.line, p.column), (Some(3), Some(16)));

    let e = toml_err(&BASE.replace("[2000.0, 0.0, 100.0]\n[[", "[2000.0, 0.0]\n[["));
    let p = only(&e);
    assert_eq!(p.field, "uav[0].goal");
    assert!(p.message.contains("invalid length 2"), "{e}");

    let e = toml_err(&format!("{BASE}speed_mps = true\n"));
    assert_eq!(only(&e).field, "uav[1].speed_mps");

    let e = toml_err(&BASE.replace("[params]", "[params]\nseed = -1"));
    assert_eq!(only(&e).field, "params.seed");

    let e = toml_err("[uav]\nid = \"A\"\n");
    let p = only(&e);
    assert_eq!(p.field, "uav");
    assert!(p.message.contains("[[uav]]"), "{e}");

    let e = json_err(r#"{"uav": [{"id": 3, "start": [0, 0, 1], "goal": [1, 0, 1]}]}"#);
    let p = only(&e);
    assert_eq!(p.field, "uav[0].id");
    assert_eq!(p.column, Some(11));

    let e = json_err(r#"{"uav": [{"id": "A", "id": "B", "start": [0, 0, 1], "goal": [1, 0, 1]}]}"#);
    assert!(only(&e).message.contains("duplicate field `id`"), "{e}");
}

#[test]
fn scenario_non_finite_numbers() {
    // TOML has nan and inf literals: semantic problems, all reported, located.
    let text = BASE
        .replace("separation_m = 35.0", "separation_m = inf")
        .replace("goal = [0.0, 0.0, 100.0]", "goal = [0.0, nan, 100.0]");
    let e = toml_err(&text);
    assert_eq!(e.problems.len(), 2, "{e}");
    assert_eq!(e.problems[0].field, "params.separation_m");
    assert_eq!(e.problems[0].message, "must be a finite number, got inf");
    assert_eq!(e.problems[1].field, "uav[1].goal[1]");
    assert_eq!(
        (e.problems[1].line, e.problems[1].column),
        (Some(11), Some(14))
    );
    assert!(e.problems[1].message.contains("NaN"));

    // JSON has no such numbers: a syntax error that says why.
    let e = json_err(r#"{"uav": [{"id": "A", "start": [0, 0, 1], "goal": [NaN, 0, 1]}]}"#);
    let p = only(&e);
    assert!(p.message.contains("NaN is not a JSON number"), "{e}");
    assert_eq!(p.field, "uav[0].goal[0]");
    let e = json_err(r#"{"params": {"step_s": -Infinity}, "uav": []}"#);
    assert!(only(&e).message.contains("Infinity"), "{e}");
    let e = json_err(r#"{"params": {"step_s": 1e999}, "uav": []}"#);
    assert!(only(&e).message.contains("out of range"), "{e}");
}

// ---- semantic rules ----

/// The fields of the problems of BASE with `from` replaced by `to`.
fn fields_after(from: &str, to: &str) -> Vec<String> {
    let text = BASE.replacen(from, to, 1);
    assert_ne!(text, BASE, "{from:?} not in BASE");
    match parse_str(&text, Format::Toml, "t") {
        Ok(_) => Vec::new(),
        Err(e) => e.problems.into_iter().map(|p| p.field).collect(),
    }
}

#[test]
fn scenario_parameter_ranges() {
    let p = |line: &str| fields_after("separation_m = 35.0", line);
    assert_eq!(p("step_s = 0"), ["params.step_s"]);
    assert_eq!(p("step_s = -1"), ["params.step_s"]);
    assert_eq!(p("separation_m = -1"), ["params.separation_m"]);
    assert!(p("separation_m = 0").is_empty());
    assert_eq!(p("speed_mps = 0"), ["params.speed_mps"]);
    assert_eq!(p("t_ta_s = 0"), ["params.t_ta_s"]);
    assert_eq!(p("dmod_m = -0.1"), ["params.dmod_m"]);
    assert_eq!(p("zthr_m = -0.1"), ["params.zthr_m"]);
    assert!(p("dmod_m = 0").is_empty());
    assert_eq!(p("pitch_max_rad = 0"), ["params.pitch_max_rad"]);
    assert_eq!(p("pitch_max_rad = 1.5708"), ["params.pitch_max_rad"]);
    assert!(p("pitch_max_rad = 1.5").is_empty());
    assert_eq!(
        p("pitch_rate_max_rad_s = 0"),
        ["params.pitch_rate_max_rad_s"]
    );
    assert_eq!(
        p("pitch_rate_max_rad_s = 2"),
        ["params.pitch_rate_max_rad_s"]
    );
    assert_eq!(p("max_altitude_m = 0"), ["params.max_altitude_m"]);
    assert_eq!(p("max_time_s = 0"), ["params.max_time_s"]);
    assert_eq!(p("t_net_s = 0"), ["params.t_net_s"]);
    assert!(p("t_net_s = 30").is_empty());
    assert_eq!(p("margin = 0.99"), ["params.margin"]);
    assert!(p("margin = 1").is_empty());
    assert_eq!(p("rtf_radius_m = 0"), ["params.rtf_radius_m"]);
    assert_eq!(
        p("sense_weights = { intruders = -1 }"),
        ["params.sense_weights.intruders"]
    );
    assert_eq!(
        p("sense_weights = { intruders = 0, robustness = 0, components = 0 }"),
        ["params.sense_weights"]
    );
    assert!(p("sense_weights = { intruders = 1, robustness = 0, components = 0 }").is_empty());
}

#[test]
fn scenario_uav_rules() {
    let f = fields_after;
    assert_eq!(f("id = \"B\"", "id = \"\""), ["uav[1].id"]);
    assert_eq!(f("id = \"B\"", "id = \"  \""), ["uav[1].id"]);
    assert_eq!(f("id = \"B\"", "id = \"a\\nb\""), ["uav[1].id"]);
    assert_eq!(f("id = \"B\"", "id = \"A\""), ["uav[1].id"]);
    assert_eq!(
        f("id = \"B\"", "id = \"B\"\nspeed_mps = -2"),
        ["uav[1].speed_mps"]
    );
    assert_eq!(
        f("id = \"B\"", "id = \"B\"\nspeed_mps = 0"),
        ["uav[1].speed_mps"]
    );
    assert_eq!(
        f("goal = [0.0, 0.0, 100.0]", "goal = [2000.0, 0.0, 100.0]"),
        ["uav[1].goal"]
    );
    assert_eq!(
        f("start = [0.0, 0.0, 100.0]", "start = [0.0, 0.0, -1.0]"),
        ["uav[0].start[2]"]
    );
    assert_eq!(
        f("goal = [0.0, 0.0, 100.0]", "goal = [0.0, 0.0, 10001.0]"),
        ["uav[1].goal[2]"]
    );
    // Altitude limits are the parameters'.
    assert_eq!(
        f("separation_m = 35.0", "min_altitude_m = 150"),
        [
            "uav[0].start[2]",
            "uav[0].goal[2]",
            "uav[1].start[2]",
            "uav[1].goal[2]"
        ]
    );
    // 2000 m horizontally, 2100 m up: steeper than 0.785 rad; 1900 m up is not.
    assert_eq!(
        f("goal = [0.0, 0.0, 100.0]", "goal = [0.0, 0.0, 2200.0]"),
        ["uav[1].goal"]
    );
    assert!(f("goal = [0.0, 0.0, 100.0]", "goal = [0.0, 0.0, 2000.0]").is_empty());
    // Straight up: no horizontal run at all.
    assert_eq!(
        f("goal = [0.0, 0.0, 100.0]", "goal = [2000.0, 0.0, 200.0]"),
        ["uav[1].goal"]
    );
    assert_eq!(
        f(
            "start = [2000.0, 0.0, 100.0]",
            "start = [20.0, 10.0, 110.0]"
        ),
        ["uav[1].start"]
    );
    // Exactly the separation apart is allowed.
    assert!(f("start = [2000.0, 0.0, 100.0]", "start = [35.0, 0.0, 100.0]").is_empty());
}

#[test]
fn scenario_needs_a_uav() {
    let e = toml_err("name = \"nothing\"\n");
    let p = only(&e);
    assert_eq!(p.field, "uav");
    assert_eq!(p.line, None);
    assert!(e.to_string().starts_with("t.toml: uav: "), "{e}");
    let e = json_err("{\"uav\": []}");
    assert_eq!(only(&e).line, Some(1));
}

#[test]
fn scenario_close_starts_name_both_ids() {
    let text = BASE.replace("start = [2000.0, 0.0, 100.0]", "start = [3.0, 4.0, 100.0]");
    let e = toml_err(&text);
    let p = only(&e);
    assert_eq!(p.field, "uav[1].start");
    assert_eq!((p.line, p.column), (Some(10), Some(9)));
    assert_eq!(
        p.message,
        "\"B\" starts 5 m from \"A\" (uav[0]), closer than separation_m = 35"
    );
}

#[test]
fn scenario_many_close_starts_are_counted_not_listed() {
    let mut s = parse_str(BASE, Format::Toml, "b").unwrap();
    s.uavs = (0..30)
        .map(|i| UavSpec {
            id: format!("U{i}"),
            start: Vec3::new(i as Real, 0.0, 100.0),
            goal: Vec3::new(5000.0, 0.0, 100.0),
            speed_mps: None,
            cooperative: true,
        })
        .collect();
    // 30 UAVs 1 m apart: every pair closer than 35 m, 435 pairs.
    let problems = s.validate();
    assert_eq!(problems.len(), 101);
    assert!(problems[100].message.starts_with("and 335 more pairs"));
}

proptest! {
    /// The grid's pair check finds exactly the pairs a brute-force scan finds.
    #[test]
    fn scenario_close_starts_match_brute_force(
        points in proptest::collection::vec((0.0..200.0_f64, 0.0..200.0_f64, 100.0..150.0_f64), 1..40),
        sep in 0.0..60.0_f64,
    ) {
        let mut s = Scenario::default();
        s.params.separation_m = sep;
        s.uavs = points.iter().enumerate().map(|(i, &(x, y, z))| UavSpec {
            id: format!("U{i}"),
            start: Vec3::new(x, y, z),
            goal: Vec3::new(x + 5000.0, y, z),
            speed_mps: None,
            cooperative: true,
        }).collect();
        let mut expected = 0;
        for i in 0..s.uavs.len() {
            for j in i + 1..s.uavs.len() {
                if s.uavs[i].start.distance(s.uavs[j].start) < sep {
                    expected += 1;
                }
            }
        }
        let found = s.validate().iter().filter(|p| p.message.contains("starts")).count();
        prop_assert_eq!(found, expected.min(100));
    }
}

#[test]
fn scenario_all_problems_reported_at_once_toml() {
    let e = load(&fixture("many-problems.toml")).unwrap_err();
    let got: Vec<(&str, Option<usize>)> = e
        .problems
        .iter()
        .map(|p| (p.field.as_str(), p.line))
        .collect();
    assert_eq!(
        got,
        [
            ("params.step_s", Some(5)),
            ("params.pitch_max_rad", Some(7)),
            ("params.margin", Some(10)),
            ("uav[0].speed_mps", Some(16)),
            ("uav[1].id", Some(19)),
            ("uav[1].start", Some(20)),
            ("uav[2].id", Some(24)),
            ("uav[2].goal", Some(26)),
            ("uav[3].goal[2]", Some(31)),
        ],
        "{e}"
    );
    let text = e.to_string();
    assert_eq!(text.lines().count(), 9);
    assert!(text.contains("many-problems.toml:16:13: uav[0].speed_mps: speed must be > 0, got -2"));
}

#[test]
fn scenario_all_problems_reported_at_once_json() {
    let e = load(&fixture("many-problems.json")).unwrap_err();
    let got: Vec<(&str, Option<usize>)> = e
        .problems
        .iter()
        .map(|p| (p.field.as_str(), p.line))
        .collect();
    assert_eq!(
        got,
        [
            ("params.step_s", Some(4)),
            ("params.pitch_max_rad", Some(6)),
            ("uav[0].speed_mps", Some(11)),
            ("uav[1].id", Some(12)),
            ("uav[1].start", Some(12)),
            ("uav[2].id", Some(13)),
            ("uav[2].goal", Some(13)),
            ("uav[3].goal[2]", Some(14)),
        ],
        "{e}"
    );
}

#[test]
fn scenario_validate_in_memory_has_no_locations() {
    let mut s = parse_str(BASE, Format::Toml, "b").unwrap();
    s.uavs[0].speed_mps = Some(-1.0);
    s.params.step_s = Real::INFINITY;
    let problems = s.validate();
    assert_eq!(problems.len(), 2);
    assert!(
        problems
            .iter()
            .all(|p| p.line.is_none() && p.column.is_none())
    );
    assert_eq!(
        problems[1].to_string(),
        "uav[0].speed_mps: speed must be > 0, got -1"
    );
}

#[test]
fn scenario_locations_in_inline_and_dotted_tables() {
    let e = toml_err(
        "params.step_s = -1\nuav = [\n  { id = \"A\", start = [0, 0, 1], goal = [0, 0, 1] },\n]\n",
    );
    let got: Vec<_> = e
        .problems
        .iter()
        .map(|p| (p.field.as_str(), p.line, p.column))
        .collect();
    assert_eq!(
        got,
        [
            ("params.step_s", Some(1), Some(17)),
            ("uav[0].goal", Some(3), Some(41)),
        ]
    );
}

// ---- robustness ----

#[test]
fn scenario_every_truncation_is_handled() {
    for name in ["head-on.toml", "head-on.json"] {
        let text = std::fs::read_to_string(fixture(name)).unwrap();
        let format = Format::from_extension(Path::new(name)).unwrap();
        for (cut, _) in text.char_indices() {
            let _ = parse_str(&text[..cut], format, name);
        }
    }
}

#[test]
fn scenario_deep_nesting_does_not_overflow() {
    let depth = 100_000;
    let toml = format!("name = {}{}\n", "[".repeat(depth), "]".repeat(depth));
    assert!(parse_str(&toml, Format::Toml, "deep").is_err());
    let json = format!("{{\"name\": {}{}}}", "[".repeat(depth), "]".repeat(depth));
    assert!(parse_str(&json, Format::Json, "deep").is_err());
    let json = format!(
        "{{\"nome\": 1, \"x\": {}{}}}",
        "[".repeat(depth),
        "]".repeat(depth)
    );
    assert!(parse_str(&json, Format::Json, "deep").is_err());
}

// ---- describe ----

#[test]
fn scenario_describe_lists_changed_params_and_uavs() {
    let s = load(&fixture("head-on.toml")).unwrap();
    let text = describe(&s);
    assert!(
        text.starts_with("scenario: head-on pair and a crossing\nUAVs: 3\n"),
        "{text}"
    );
    assert!(text.contains("  step_s = 0.5 (default 1.0)"), "{text}");
    assert!(
        text.contains("  edge_rule = literal-eq9 (default lookahead)"),
        "{text}"
    );
    assert!(
        text.contains("  rtf_radius_m = 400.0 (default none)"),
        "{text}"
    );
    assert!(text.contains("  sense_weights.intruders = 0.5"), "{text}");
    assert!(!text.contains("separation_m"), "{text}");
    // UAV2: 2000 m at 12.5 m/s = 160 s.
    let row = text.lines().find(|l| l.starts_with("UAV2")).unwrap();
    assert!(
        row.contains("12.5") && row.contains("2000.0") && row.ends_with("160.0"),
        "{row}"
    );
    let base = describe(&parse_str(BASE, Format::Toml, "b").unwrap());
    assert!(base.contains("parameters: all defaults"), "{base}");
}

#[test]
fn scenario_built_in_case_study_is_valid_and_round_trips() {
    let s = crate::case_study::case_study();
    assert_eq!(s.validate(), Vec::new());
    let toml = to_toml_string(&s).unwrap();
    assert_eq!(parse_str(&toml, Format::Toml, "case study").unwrap(), s);
    let json = to_json_string(&s).unwrap();
    assert_eq!(parse_str(&json, Format::Json, "case study").unwrap(), s);
}

// ---- the [disturbance] table and non-cooperative UAVs ----

#[test]
fn scenario_disturbance_and_cooperative_are_read_and_written() {
    let text = format!(
        "{BASE}cooperative = false\n[disturbance]\nposition_noise_m = 5.0\nlatency_s = 1.5\n\
         dropout_prob = 0.2\nstale_after_s = 4.0\nwind_mps = [3.0, -1.0]\ngust_mps = 1.0\n\
         command_delay_s = 5.0\n"
    );
    let s = parse_str(&text, Format::Toml, "d.toml").unwrap();
    assert!(s.uavs[0].cooperative && !s.uavs[1].cooperative);
    let d = s.disturbance;
    assert_eq!(
        (
            d.position_noise_m,
            d.latency_s,
            d.dropout_prob,
            d.stale_after_s
        ),
        (5.0, 1.5, 0.2, Some(4.0))
    );
    assert_eq!(
        (d.wind_mps, d.gust_mps, d.gust_tau_s),
        ([3.0, -1.0], 1.0, 10.0)
    );
    assert_eq!((d.velocity_noise_mps, d.command_delay_s), (0.0, 5.0));
    let toml = to_toml_string(&s).unwrap();
    assert!(
        toml.contains("[disturbance]") && toml.contains("cooperative = false"),
        "{toml}"
    );
    assert_eq!(parse_str(&toml, Format::Toml, "rt").unwrap(), s);
    let json = to_json_string(&s).unwrap();
    assert_eq!(parse_str(&json, Format::Json, "rt").unwrap(), s);
    let text = describe(&s);
    assert!(text.contains("latency_s = 1.5 (default 0)"), "{text}");
    assert!(
        text.contains("wind_mps = [3, -1] (default [0, 0])"),
        "{text}"
    );
    assert!(
        text.contains("non-cooperative UAVs (fly their routes, ignore commands): 1 (B)"),
        "{text}"
    );
    assert!(!text.contains("gust_tau_s"), "{text}");

    // The defaults are not written: files and hashes of undisturbed scenarios stay as they were.
    let s = parse_str(BASE, Format::Toml, "base").unwrap();
    assert!(s.disturbance.is_default() && s.uavs.iter().all(|u| u.cooperative));
    let toml = to_toml_string(&s).unwrap();
    assert!(
        !toml.contains("disturbance") && !toml.contains("cooperative"),
        "{toml}"
    );
    assert!(!to_json_string(&s).unwrap().contains("cooperative"));
    assert!(!describe(&s).contains("disturbance"));
}

#[test]
fn scenario_disturbance_ranges() {
    let d = |line: &str| {
        let text = format!("{BASE}[disturbance]\n{line}\n");
        match parse_str(&text, Format::Toml, "t") {
            Ok(_) => Vec::new(),
            Err(e) => e
                .problems
                .into_iter()
                .map(|p| (p.field, p.message))
                .collect(),
        }
    };
    let field = |line: &str| d(line).into_iter().map(|(f, _)| f).collect::<Vec<_>>();
    for ok in [
        "position_noise_m = 0",
        "position_noise_m = 30",
        "dropout_prob = 1",
        "latency_s = 60",
        "wind_mps = [60, -80]",
        "stale_after_s = 0.5",
        "gust_tau_s = 0.1",
        "command_delay_s = 5",
        "velocity_noise_mps = 2",
    ] {
        assert!(d(ok).is_empty(), "{ok}: {:?}", d(ok));
    }
    assert_eq!(
        field("position_noise_m = -1"),
        ["disturbance.position_noise_m"]
    );
    assert_eq!(
        field("position_noise_m = 1e5"),
        ["disturbance.position_noise_m"]
    );
    assert_eq!(
        field("velocity_noise_mps = -0.5"),
        ["disturbance.velocity_noise_mps"]
    );
    assert_eq!(field("latency_s = -1"), ["disturbance.latency_s"]);
    assert_eq!(field("latency_s = 61"), ["disturbance.latency_s"]);
    assert_eq!(field("dropout_prob = 1.5"), ["disturbance.dropout_prob"]);
    assert_eq!(field("dropout_prob = -0.1"), ["disturbance.dropout_prob"]);
    assert_eq!(field("stale_after_s = 0"), ["disturbance.stale_after_s"]);
    assert_eq!(field("wind_mps = [80, 80]"), ["disturbance.wind_mps"]);
    assert_eq!(field("wind_mps = [1, nan]"), ["disturbance.wind_mps[1]"]);
    assert_eq!(field("gust_mps = -2"), ["disturbance.gust_mps"]);
    assert_eq!(field("gust_tau_s = 0"), ["disturbance.gust_tau_s"]);
    assert_eq!(
        field("command_delay_s = 100"),
        ["disturbance.command_delay_s"]
    );
    assert_eq!(
        field("command_delay_s = nan"),
        ["disturbance.command_delay_s"]
    );
    assert_eq!(
        d("dropout_prob = 1.5")[0].1,
        "dropout probability must be at most 1, got 1.5"
    );
    assert_eq!(
        d("position_noise_m = -1")[0].1,
        "position noise σ must be >= 0, got -1"
    );
    // Located at the value, named by the key; an unknown key gets a suggestion.
    let e = toml_err(&format!("{BASE}[disturbance]\ndropout_prob = 2\n"));
    assert_eq!((only(&e).line, only(&e).column), (Some(13), Some(16)));
    assert!(
        e.to_string()
            .starts_with("t.toml:13:16: disturbance.dropout_prob: "),
        "{e}"
    );
    let e = toml_err(&format!("{BASE}[disturbance]\nlatency = 2\n"));
    assert!(
        only(&e).message.contains("did you mean `latency_s`?"),
        "{e}"
    );
    let e = toml_err(&format!("{BASE}[disturbance]\nwind_mps = [1, 2, 3]\n"));
    assert_eq!(only(&e).field, "disturbance.wind_mps", "{e}");
    let e = toml_err(&BASE.replace("id = \"B\"", "id = \"B\"\ncooperative = \"no\""));
    assert_eq!(only(&e).field, "uav[1].cooperative", "{e}");
    let e = json_err(
        r#"{"disturbance": {"latency_s": -1}, "uav": [{"id": "A", "start": [0, 0, 1], "goal": [9, 0, 1]}]}"#,
    );
    assert_eq!(only(&e).field, "disturbance.latency_s", "{e}");
    assert_eq!(only(&e).line, Some(1), "{e}");
}
