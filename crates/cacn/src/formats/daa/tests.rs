//! The reader's tests: every documented column, unit and error, and arbitrary bytes.

use super::units::{Dim, parse_unit};
use super::*;
use crate::geo::Ellipsoid;
use crate::math::{Real, Vec3};

const KNOT: Real = 1852.0 / 3600.0;
const FPM: Real = 0.3048 / 60.0;

fn close(a: Real, b: Real) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + b.abs())
}

fn err(text: &str) -> DaaError {
    parse_daa(text).unwrap_err()
}

#[test]
fn geographic_cartesian_velocity_as_in_daidalus_h1() {
    // The first lines of DAIDALUS's Scenarios/H1.daa (units line without brackets for
    // NAME, comma-separated, padded).
    let text = "NAME,     lat,    lon,    alt,    vx,     vy,     vz,     time \n \
        unitless,   [deg],    [deg],   [ft],    [knot],   [knot],   [fpm],  [s] \n\
        Ownship, 33.814939600000000, -117.000000000000000, 17000.0, 0.0, 200.0, 0.0, 0.000000\n\
        Intruder, 34.557536610000000, -117.002841250000000, 17000.0, 0.000000000000073, -600.0, 0.0, 0.000000\n\
        Ownship, 33.815867180459080, -117.0, 17000.0, 0.0, 200.0, 0.0, 1.000000\n\
        Intruder, 34.554754118546330, -117.00284125, 17000.0, 0.0, -600.0, 0.0, 1.000000\n";
    let trace = parse_daa(text).unwrap();
    assert!(trace.geographic);
    assert_eq!(trace.snapshots.len(), 2);
    let s = &trace.snapshots[1];
    assert_eq!(s.t_s, 1.0);
    assert_eq!(s.ownship().unwrap().name, "Ownship");
    let DaaPosition::Geodetic(g) = s.aircraft[1].position else {
        panic!("geodetic expected")
    };
    assert!(close(g.alt_m, 17000.0 * 0.3048) && close(g.lat_deg, 34.55475411854633));
    assert!(close(s.aircraft[1].velocity.y, -600.0 * KNOT));
    assert_eq!(s.aircraft[1].line, 6);
}

#[test]
fn geographic_polar_velocity_space_separated_with_extra_columns() {
    // The layout of DAIDALUS's scenarios/MULTI.daa: `[none]` units, extra columns.
    let text = "NAME lat lon alt trk gs vs time alerter s_EW_std\n\
        [none] [deg] [deg] [ft] [deg] [knot] [fpm] [s] [none] [nmi]\n\
        AC0, 28.49639100, -80.52948100, 3993.524610, 90.0, 169.827524, 44.488483, 46.000000, 1, 0.0\n\
        AC1, 28.54734600, -80.71694000, 4000.018784, 180.0, 200.000093, 0.004717, 46.000000, 2, 0.0\n";
    let trace = parse_daa(text).unwrap();
    let a = &trace.snapshots[0].aircraft;
    // trk 90°: due east; trk 180°: due south.
    assert!(close(a[0].velocity.x, 169.827524 * KNOT) && a[0].velocity.y.abs() < 1e-9);
    assert!(close(a[0].velocity.z, 44.488483 * FPM));
    assert!(a[1].velocity.x.abs() < 1e-9 && close(a[1].velocity.y, -200.000093 * KNOT));
}

#[test]
fn euclidean_with_default_units_and_no_units_line() {
    let text = "NAME sx sy sz vx vy vz time\n\
        own 0 0 10000 0 200 0 0\n\
        intr 1 2 11000 -100 0 -500 0\n";
    let trace = parse_daa(text).unwrap();
    assert!(!trace.geographic);
    let a = &trace.snapshots[0].aircraft[1];
    assert_eq!(
        a.position,
        DaaPosition::Euclidean(Vec3::new(1852.0, 3704.0, 11000.0 * 0.3048))
    );
    assert!(close(a.velocity.x, -100.0 * KNOT) && close(a.velocity.z, -500.0 * FPM));
}

#[test]
fn euclidean_polar_in_metric_units() {
    let text = "name, sx, sy, sz, trk, gs, vs, time\n\
        [-], [m], [km], [m], [rad], [m/s], [m/s], [ms]\n\
        a, 1, 2, 3, 0, 10, 1, 1500\n";
    let trace = parse_daa(text).unwrap();
    let s = &trace.snapshots[0];
    assert_eq!(s.t_s, 1.5);
    let a = &s.aircraft[0];
    assert_eq!(
        a.position,
        DaaPosition::Euclidean(Vec3::new(1.0, 2000.0, 3.0))
    );
    assert!(a.velocity.x.abs() < 1e-12 && close(a.velocity.y, 10.0) && a.velocity.z == 1.0);
}

#[test]
fn every_documented_unit_converts() {
    let cases: [(&str, Real); 16] = [
        ("[m]", 1.0),
        ("[ft]", 0.3048),
        ("[nmi]", 1852.0),
        ("[NM]", 1852.0),
        ("[km]", 1000.0),
        ("[knot]", KNOT),
        ("[kn]", KNOT),
        ("[kts]", KNOT),
        ("[fpm]", FPM),
        ("[ft/min]", FPM),
        ("[m/s]", 1.0),
        ("[deg]", 1.0),
        ("[s]", 1.0),
        ("[ms]", 0.001),
        ("[min]", 60.0),
        ("unitless", 1.0),
    ];
    for (unit, factor) in cases {
        assert_eq!(parse_unit(unit).unwrap().unwrap().factor, factor, "{unit}");
    }
    assert!(parse_unit("[furlong]").is_err());
    assert_eq!(parse_unit("[unspecified]"), Ok(None));
    for none in ["[none]", "[-]", "-", "unitless"] {
        assert_eq!(parse_unit(none).unwrap().unwrap().dim, Dim::None);
    }
}

#[test]
fn clock_column_and_comments_and_parameters() {
    let text = "# a DAIDALUS trace\n\
        filetype = history\n\
        \n\
        NAME sx sy sz vx vy vz clock  # positions in nmi\n\
        own 0 0 0 0 0 0 01:00:02.5\n\
        \" 1 0 0 0 0 0 01:00:03.5\n";
    let trace = parse_daa(text).unwrap();
    assert_eq!(
        trace.parameters,
        vec![("filetype".to_string(), "history".to_string())]
    );
    assert_eq!(trace.snapshots.len(), 2);
    assert_eq!(trace.snapshots[0].t_s, 3602.5);
    assert_eq!(trace.snapshots[1].aircraft[0].name, "own");
}

#[test]
fn rows_are_grouped_by_time_with_the_first_named_aircraft_as_ownship() {
    // DAIDALUS's H1_SUM.daa starts with the ownship alone; the intruder appears later.
    // Here rows are also out of order and one state is given twice.
    let text = "NAME sx sy sz vx vy vz time\n\
        own 0 0 0 0 0 0 0\n\
        intr 5 0 0 0 0 0 1\n\
        own 1 0 0 0 0 0 1\n\
        own 2 0 0 0 0 0 1\n\
        third 9 0 0 0 0 0 1\n\
        intr 6 0 0 0 0 0 2\n";
    let trace = parse_daa(text).unwrap();
    let names: Vec<Vec<&str>> = trace
        .snapshots
        .iter()
        .map(|s| s.aircraft.iter().map(|a| a.name.as_str()).collect())
        .collect();
    assert_eq!(
        names,
        vec![vec!["own"], vec!["own", "intr", "third"], vec!["intr"]]
    );
    // The later row of `own` at t = 1 replaced the earlier one.
    assert_eq!(trace.snapshots[1].aircraft[0].line, 5);
}

#[test]
fn local_states_put_the_ownship_at_the_origin() {
    let text = "NAME lat lon alt vx vy vz time\n\
        [none] [deg] [deg] [m] [m/s] [m/s] [m/s] [s]\n\
        own 45 10 1000 0 50 0 0\n\
        intr 45.01 10 1100 0 -50 -1 0\n";
    let trace = parse_daa(text).unwrap();
    let local = trace.snapshots[0].local_states(Ellipsoid::DAIDALUS_SPHERE);
    assert!(local[0].position.truncate().length() < 1e-9);
    assert_eq!(local[0].position.z, 0.0);
    // 0.01° of arc on the DAIDALUS sphere is 0.6 nmi = 1111.2 m (shortened by R sin(s/R)).
    assert!(
        (local[1].position.y - 1111.2).abs() < 1e-3,
        "{}",
        local[1].position
    );
    assert_eq!(local[1].position.z, 100.0);
    // The local north at the intruder is tilted by 0.01° from the ownship's: cos 0.01° ≈ 1 − 1.5e-8.
    assert!((local[1].velocity - Vec3::new(0.0, -50.0, -1.0)).length() < 1e-5);
}

#[test]
fn unknown_unit_names_its_line() {
    let e = err("NAME sx sy sz vx vy vz time\n[none] [m] [m] [furlong] [m/s] [m/s] [m/s] [s]\n");
    assert_eq!(e.line, Some(2));
    assert!(
        matches!(e.kind, DaaErrorKind::UnknownUnit { ref column, ref unit } if column == "sz" && unit == "[furlong]")
    );
    assert_eq!(
        e.to_string(),
        "line 2: column `sz`: unknown unit `[furlong]`"
    );
    // Also on a column that is otherwise ignored.
    let e = err(
        "NAME sx sy sz vx vy vz time extra\n[none] [m] [m] [m] [m/s] [m/s] [m/s] [s] [parsec]\n",
    );
    assert_eq!(e.line, Some(2));
}

#[test]
fn unit_of_the_wrong_kind_is_an_error() {
    let e = err("NAME lat lon alt trk gs vs time\n[none] [deg] [deg] [ft] [ft] [knot] [fpm] [s]\n");
    assert_eq!(e.line, Some(2));
    assert!(matches!(
        e.kind,
        DaaErrorKind::WrongUnit {
            expected: "an angle",
            ..
        }
    ));
}

#[test]
fn short_and_long_rows_name_their_line() {
    let head = "NAME sx sy sz vx vy vz time\n[none] [m] [m] [m] [m/s] [m/s] [m/s] [s]\n";
    let e = err(&format!("{head}a 0 0 0 0 0 0 0\n\nb 0 0 0 0 0 0\n"));
    assert_eq!(e.line, Some(5));
    assert_eq!(
        e.kind,
        DaaErrorKind::FieldCount {
            expected: 8,
            found: 7
        }
    );
    let e = err(&format!("{head}a 0 0 0 0 0 0 0 9\n"));
    assert_eq!(e.line, Some(3));
}

#[test]
fn non_numbers_name_their_line_and_column() {
    let head = "NAME sx sy sz vx vy vz time\n";
    for bad in ["abc", "1.2.3", "NaN", "inf", "1e999"] {
        let e = err(&format!("{head}a 0 0 0 0 {bad} 0 0\n"));
        assert_eq!(e.line, Some(2), "{bad}");
        assert!(
            matches!(e.kind, DaaErrorKind::NotANumber { ref column, .. } if column == "vy"),
            "{bad}"
        );
    }
}

#[test]
fn structural_errors() {
    assert_eq!(err("").kind, DaaErrorKind::NoHeader);
    assert_eq!(err("# only a comment\nk = v\n").line, None);
    assert_eq!(
        err("NAME lat lon vx vy vz time\n").kind,
        DaaErrorKind::MissingColumn("alt")
    );
    assert_eq!(
        err("NAME sx sy sz trk vs time\n").kind,
        DaaErrorKind::MissingColumn("gs")
    );
    assert_eq!(
        err("NAME sx sy vx vy vz time\n").kind,
        DaaErrorKind::MissingColumn("sz")
    );
    assert_eq!(
        err("NAME lat lon alt sx vx vy vz\n").kind,
        DaaErrorKind::MixedPositions
    );
    assert!(matches!(
        err("NAME sx sx sy sz vx vy vz\n").kind,
        DaaErrorKind::DuplicateColumn(_)
    ));
    let e = err("NAME lat lon alt vx vy vz\nx 91 0 0 0 0 0\n");
    assert_eq!(
        (e.line, e.kind),
        (Some(2), DaaErrorKind::LatitudeOutOfRange(91.0))
    );
    assert_eq!(
        err("NAME sx sy sz vx vy vz\n\" 0 0 0 0 0 0\n").kind,
        DaaErrorKind::NoPreviousName
    );
    let e = err("NAME sx sy sz vx vy vz time\n[none] [m] [m]\n");
    assert_eq!(
        (e.line, e.kind),
        (
            Some(2),
            DaaErrorKind::UnitCount {
                expected: 8,
                found: 3
            }
        )
    );
}

proptest::proptest! {
    #[test]
    fn arbitrary_text_never_panics(
        lines in proptest::collection::vec(
            proptest::collection::vec(
                proptest::sample::select(vec![
                    "NAME", "lat", "lon", "alt", "sx", "sy", "sz", "vx", "vy", "vz", "trk",
                    "gs", "vs", "time", "clock", "[deg]", "[ft]", "[m/s]", "[none]", "[x]",
                    "\"", "=", "#", ",", " ", ";", "0", "-1.5", "1e308", "91", "12:00:01",
                    "nan", "[", "]", "a",
                ]),
                0..12,
            ),
            0..8,
        )
    ) {
        let text: String = lines.iter().map(|l| l.join(" ") + "\n").collect();
        let _ = parse_daa(&text);
    }
}

#[test]
fn arbitrary_bytes_never_panic() {
    let samples = [
        "NAME sx sy sz vx vy vz time\n[",
        "NAME sx sy sz vx vy vz time\n[]\n",
        "=\n=\nNAME sx sy sz vx vy vz clock\na 0 0 0 0 0 0 ::::\n",
        "NAME sx sy sz vx vy vz clock\na 0 0 0 0 0 0 1:2:3\n",
        ",,,;;;\t\n",
        "\u{feff}NAME sx sy sz vx vy vz\n",
        "NAME lat lon alt vx vy vz time\na 1e308 1e308 1e308 1e308 1e308 1e308 1e308\n",
    ];
    for s in samples {
        let _ = parse_daa(s);
    }
}
