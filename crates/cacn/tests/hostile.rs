//! The findings of a hostile review of the library, one test each, named after the finding:
//! what used to panic or grow without bound now works or is refused with a message naming the
//! bound. (The command-line findings are in `crates/cacn-cli/tests/hostile.rs`.)

use cacn::math::Vec3;
use cacn::resolve::{METHODS, resolver_by_name};
use cacn::scenario::{Format, MAX_STEPS, MAX_UAVS, parse_str};
use cacn::{Scenario, UavSpec};

fn uav(id: &str, start: [f64; 3], goal: [f64; 3]) -> UavSpec {
    UavSpec {
        id: id.into(),
        start: Vec3::from_array(start),
        goal: Vec3::from_array(goal),
        speed_mps: None,
        cooperative: true,
    }
}

/// Two UAVs head-on, 30 m apart: in traffic alert from the first step.
fn close_pair() -> Scenario {
    Scenario {
        name: Some("close pair".into()),
        origin: None,
        params: Default::default(),
        disturbance: Default::default(),
        uavs: vec![
            uav("A", [0.0, 0.0, 100.0], [60.0, 0.0, 100.0]),
            uav("B", [30.0, 0.0, 100.0], [-30.0, 0.0, 100.0]),
        ],
    }
}

fn fields(text: &str) -> Vec<String> {
    match parse_str(text, Format::Toml, "t.toml") {
        Ok(_) => Vec::new(),
        Err(e) => e.problems.into_iter().map(|p| p.field).collect(),
    }
}

fn messages(text: &str) -> String {
    parse_str(text, Format::Toml, "t.toml")
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default()
}

const PAIR: &str = "[[uav]]\nid = \"A\"\nstart = [0, 0, 100]\ngoal = [2000, 0, 100]\n\
                    [[uav]]\nid = \"B\"\nstart = [2000, 0, 100]\ngoal = [0, 0, 100]\n";

#[test]
fn slow_uav_in_a_conflict_does_not_panic_any_method() {
    // Built in memory, past validation (which refuses 0.001 m/s): the manoeuvre's rate floor
    // of 1 mm/s used to exceed the UAV's largest climb rate and `clamp` panicked.
    for method in METHODS {
        let mut s = close_pair();
        s.params.speed_mps = 0.001;
        s.params.max_time_s = 200.0;
        let mut r = resolver_by_name(method, 1).unwrap();
        let run = cacn::sim::run(&s, r.as_mut());
        assert_eq!(run.summary.uav_count, 2, "{method}");
    }
}

#[test]
fn tiny_pitch_max_in_a_conflict_does_not_panic_any_method() {
    for method in METHODS {
        let mut s = close_pair();
        s.params.pitch_max_rad = 1e-4;
        s.params.max_time_s = 200.0;
        let mut r = resolver_by_name(method, 1).unwrap();
        let run = cacn::sim::run(&s, r.as_mut());
        assert_eq!(run.summary.uav_count, 2, "{method}");
    }
}

#[test]
fn slow_uav_and_tiny_pitch_max_are_refused_with_their_bounds() {
    let m = messages(&format!("[params]\nspeed_mps = 0.001\n{PAIR}"));
    assert!(
        m.contains("params.speed_mps: speed must be at least 0.1 m/s, got 0.001"),
        "{m}"
    );
    let m = messages(&format!("[params]\npitch_max_rad = 1e-4\n{PAIR}"));
    assert!(
        m.contains("params.pitch_max_rad: pitch bound must be at least 0.01 rad"),
        "{m}"
    );
    let m = messages(&PAIR.replace("id = \"B\"", "id = \"B\"\nspeed_mps = 5000"));
    assert!(
        m.contains("uav[1].speed_mps: speed must be at most 1000 m/s, got 5000"),
        "{m}"
    );
}

#[test]
fn infinite_route_length_is_refused() {
    let text = "[[uav]]\nid = \"A\"\nstart = [1e308, 0, 100]\ngoal = [-1e308, 0, 100]\n";
    let m = messages(text);
    assert!(
        m.contains("t.toml:3:10: uav[0].start[0]: a horizontal coordinate must be within ±10000000 m of the origin, got 1e308"),
        "{m}"
    );
    assert_eq!(fields(text), ["uav[0].start[0]", "uav[0].goal[0]"]);
}

#[test]
fn id_of_65536_characters_is_refused_and_describe_does_not_panic() {
    let long = "x".repeat(65_536);
    let text = PAIR.replace("id = \"A\"", &format!("id = \"{long}\""));
    let m = messages(&text);
    assert!(
        m.contains("uav[0].id: an id must be at most 64 characters, got 65536"),
        "{m}"
    );
    // A scenario built in code is described whatever its ids.
    let mut s = close_pair();
    s.uavs[0].id = long;
    let text = cacn::scenario::describe(&s);
    assert!(text.contains("xxx…"), "{text}");
    assert!(text.lines().all(|l| l.chars().count() < 400));
}

#[test]
fn step_s_5e_324_and_1e_4_are_refused_steps_per_run_bounded() {
    for step in ["5e-324", "1e-4"] {
        let m = messages(&format!("[params]\nstep_s = {step}\n{PAIR}"));
        assert!(
            m.contains("params.step_s: time step must be at least 0.001 s"),
            "{m}"
        );
    }
    // Within the step range, but too many steps for the time limit.
    let m = messages(&format!(
        "[params]\nstep_s = 0.01\nmax_time_s = 86400\n{PAIR}"
    ));
    assert!(
        m.contains(&format!(
            "8640000 steps, more than the {MAX_STEPS} a run may take"
        )),
        "{m}"
    );
}

#[test]
fn step_s_1e9_giant_step_is_refused() {
    let m = messages(&format!("[params]\nstep_s = 1e9\n{PAIR}"));
    assert!(
        m.contains("params.step_s: time step must be at most 60 s, got 1e9"),
        "{m}"
    );
    let m = messages(&format!("[params]\nstep_s = 30\nmax_time_s = 10\n{PAIR}"));
    assert!(
        m.contains("time step must not exceed max_time_s = 10 s, got 30"),
        "{m}"
    );
}

#[test]
fn every_parameter_has_a_bound_named_in_its_message() {
    let cases = [
        ("separation_m = 0.5", "params.separation_m", "at least 1 m"),
        (
            "separation_m = 1e6",
            "params.separation_m",
            "at most 100000 m",
        ),
        ("t_ta_s = 1e6", "params.t_ta_s", "at most 3600 s"),
        ("t_net_s = 7200", "params.t_net_s", "at most 3600 s"),
        ("dmod_m = 1e300", "params.dmod_m", "at most 100000 m"),
        ("zthr_m = 1e300", "params.zthr_m", "at most 100000 m"),
        (
            "pitch_rate_max_rad_s = 1e-9",
            "params.pitch_rate_max_rad_s",
            "at least 0.01 rad",
        ),
        ("max_time_s = 1e9", "params.max_time_s", "at most 86400 s"),
        (
            "min_altitude_m = -1e9",
            "params.min_altitude_m",
            "at least -1000 m",
        ),
        (
            "max_altitude_m = 1e9",
            "params.max_altitude_m",
            "at most 100000 m",
        ),
        ("margin = 1e9", "params.margin", "at most 100 separations"),
        (
            "rtf_radius_m = 1e300",
            "params.rtf_radius_m",
            "at most 100000 m",
        ),
        (
            "sense_weights.intruders = 1e300",
            "params.sense_weights.intruders",
            "at most 1000000",
        ),
    ];
    for (line, field, bound) in cases {
        let m = messages(&format!("[params]\n{line}\n{PAIR}"));
        assert!(
            m.contains(&format!("{field}: ")) && m.contains(bound),
            "{line}: {m}"
        );
    }
    let m = messages(&format!("name = \"{}\"\n{PAIR}", "n".repeat(300)));
    assert!(
        m.contains("name: a name must be at most 200 characters, got 300"),
        "{m}"
    );
    let m = messages(&format!(
        "[origin]\nlat_deg = 0\nlon_deg = 500\nalt_m = 0\n{PAIR}"
    ));
    assert!(
        m.contains("origin.lon_deg: longitude must be within [-180, 180] degrees"),
        "{m}"
    );
}

#[test]
fn default_parameters_and_examples_stay_valid() {
    assert!(fields(PAIR).is_empty());
    for file in ["case-study.toml", "head-on-pair.toml", "head-on-pair.json"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios")
            .join(file);
        cacn::scenario::load(&path).unwrap();
    }
}

#[test]
fn close_start_pairs_of_50000_uavs_at_one_start_are_bounded() {
    // Every pair (1.25e9 of them) used to be collected before the first 100 were shown.
    let n = 50_000;
    let s = Scenario {
        name: None,
        origin: None,
        params: Default::default(),
        disturbance: Default::default(),
        uavs: (0..n)
            .map(|i| uav(&format!("U{i}"), [0.0, 0.0, 100.0], [1000.0, 0.0, 100.0]))
            .collect(),
    };
    let problems = s.validate();
    // 100 pairs one by one, then the rest as a lower bound (cells keep 64 starts).
    assert_eq!(problems.len(), 101);
    let last = &problems[100];
    assert_eq!(last.field, "uav");
    assert!(
        last.message.starts_with("and at least "),
        "{}",
        last.message
    );
}

#[test]
fn close_start_pair_count_is_exact_when_no_cell_is_crowded() {
    // 150 UAVs in pairs 10 m apart, pairs 1 km apart: 150/2 = 75 pairs, under the cap; then
    // 300 UAVs: 150 pairs, 50 beyond the cap, counted exactly.
    for (n, more) in [(150, None), (300, Some(50))] {
        let uavs = (0..n)
            .map(|i| {
                let x = (i / 2) as f64 * 1000.0 + (i % 2) as f64 * 10.0;
                uav(&format!("U{i}"), [x, 0.0, 100.0], [x, 5000.0, 100.0])
            })
            .collect();
        let s = Scenario {
            name: None,
            origin: None,
            params: Default::default(),
            disturbance: Default::default(),
            uavs,
        };
        let problems = s.validate();
        let pairs = problems
            .iter()
            .filter(|p| p.field.ends_with(".start"))
            .count();
        assert_eq!(pairs, (n / 2).min(100));
        let tail = problems
            .iter()
            .find(|p| p.field == "uav")
            .map(|p| p.message.clone());
        assert_eq!(
            tail,
            more.map(|m| format!("and {m} more pairs of UAVs start closer than separation_m = 35"))
        );
    }
}

#[test]
fn uav_count_is_bounded() {
    assert_eq!(MAX_UAVS, 200_000);
    let s = Scenario {
        name: None,
        origin: None,
        params: Default::default(),
        disturbance: Default::default(),
        uavs: vec![uav("A", [0.0, 0.0, 100.0], [1.0, 0.0, 100.0]); MAX_UAVS + 1],
    };
    let problems = s.validate();
    assert_eq!(problems.len(), 1);
    assert!(problems[0].message.contains("at most 200000 UAVs"));
}

#[test]
fn none_negative_extra_time_z_snapped_at_arrival() {
    // 201 m of climbing route at 100 m a step: after one step the goal is 99 m away
    // horizontally (within a step) but 101 m in 3D. The UAV used to end over its goal 19.7 m
    // low, "arriving" 0.196 s before its nominal time.
    let s = parse_str(
        "[params]\nstep_s = 10\n[[uav]]\nid = \"A\"\nstart = [0, 0, 100]\ngoal = [197.1, 0, 139.42]\n",
        Format::Toml,
        "climb",
    )
    .unwrap();
    let mut r = resolver_by_name("none", 1).unwrap();
    let run = cacn::sim::run(&s, r.as_mut());
    let last = run.rows.last().unwrap();
    assert_eq!(
        last.pos, s.uavs[0].goal,
        "ends at its goal, altitude included"
    );
    assert!(
        run.summary.extra_time_s >= 0.0,
        "{}",
        run.summary.extra_time_s
    );
    assert!(
        run.summary.extra_path_m >= 0.0,
        "{}",
        run.summary.extra_path_m
    );
}

#[test]
fn detect_antipodal_aircraft_are_refused_not_put_at_range_0() {
    let text = "NAME lat lon alt vx vy vz time\n[none] [deg] [deg] [ft] [knot] [knot] [fpm] [s]\n\
                own 10 20 1000 0 100 0 0\nfar -10 -160 1000 0 100 0 0\n";
    let e = cacn::formats::daa::parse_daa(text).unwrap_err();
    assert_eq!(e.line, Some(4));
    assert!(
        e.to_string()
            .contains("180.0° of arc from the ownship `own`"),
        "{e}"
    );
    // A quarter of the Earth away is refused too; 80° is placed.
    let near = text.replace("far -10 -160", "far 10 100");
    assert!(cacn::formats::daa::parse_daa(&near).is_ok());
}

#[test]
fn detect_longitude_1e308_and_other_absurd_values_are_refused() {
    let head = "NAME lat lon alt vx vy vz time\n";
    for (row, column) in [
        ("a 0 1e308 0 0 0 0 0", "lon"),
        ("a 0 400 0 0 0 0 0", "lon"),
        ("a 0 0 1e9 0 0 0 0", "alt"),
        ("a 0 0 0 1e9 0 0 0", "vx"),
        ("a 0 0 0 0 0 0 1e300", "time"),
    ] {
        let e = cacn::formats::daa::parse_daa(&format!("{head}{row}\n")).unwrap_err();
        assert_eq!(e.line, Some(2), "{row}");
        assert!(
            e.to_string().contains(&format!("column `{column}`")),
            "{row}: {e}"
        );
        assert!(e.to_string().contains("is outside ["), "{row}: {e}");
    }
    let e = cacn::formats::daa::parse_daa("NAME sx sy sz vx vy vz time\na 1e308 0 0 0 0 0 0\n")
        .unwrap_err();
    assert!(e.to_string().contains("column `sx`"), "{e}");
}

#[test]
fn daa_file_size_is_capped() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.daa");
    let f = std::fs::File::create(&path).unwrap();
    f.set_len(cacn::formats::daa::MAX_DAA_BYTES + 1).unwrap();
    let e = cacn::formats::daa::load_daa(&path).unwrap_err();
    assert!(e.to_string().contains("larger than 64 MiB"), "{e}");
}

#[test]
fn scenario_file_size_is_capped() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["big.toml", "big.scn"] {
        let path = dir.path().join(name);
        let f = std::fs::File::create(&path).unwrap();
        f.set_len(cacn::scenario::MAX_FILE_BYTES + 1).unwrap();
        let e = cacn::scenario::load(&path).unwrap_err();
        assert!(e.to_string().contains("larger than 32 MiB"), "{e}");
        let e = cacn::scenario::read_text(&path).unwrap_err();
        assert!(e.to_string().contains("larger than 32 MiB"), "{e}");
    }
}

#[test]
fn detect_table_of_a_scenario_is_bounded_up_front() {
    let n = 2000;
    let s = Scenario {
        name: None,
        origin: None,
        params: Default::default(),
        disturbance: Default::default(),
        uavs: (0..n)
            .map(|i| {
                let x = i as f64 * 100.0;
                uav(&format!("U{i}"), [x, 0.0, 100.0], [x, 10_000.0, 100.0])
            })
            .collect(),
    };
    let e = cacn::detect_table::scenario_table_budget(&s).unwrap_err();
    assert!(e.contains("2000 UAVs over 3600 steps"), "{e}");
    assert!(cacn::detect_table::scenario_table_budget(&close_pair()).is_ok());
}
