//! Every generated scenario, of each family and over seeds and options, is valid and survives
//! serialise → parse unchanged, in TOML and in JSON; and the JSON Schema accepts it.

use cacn::generate::{
    Circle, ClimbThrough, Crossing, Family, Generator, Grid, HeadOn, Overtake, RandomAirspace,
    RandomCircle, Streams,
};
use cacn::scenario::{Format, json_schema, parse_str, to_json_string, to_toml_string};
use proptest::prelude::*;

fn generator() -> impl Strategy<Value = Generator> {
    prop_oneof![
        (500.0..5000.0_f64, -20.0..20.0_f64, 50.0..500.0_f64).prop_map(|(d, o, z)| {
            Generator::HeadOn(HeadOn {
                distance_m: d,
                offset_m: o,
                altitude_m: z,
            })
        }),
        (300.0..3000.0_f64, 10.0..170.0_f64, 50.0..500.0_f64).prop_map(|(d, a, z)| {
            Generator::Crossing(Crossing {
                distance_m: d,
                angle_deg: a,
                altitude_m: z,
            })
        }),
        (50.0..500.0_f64, 1.0..8.0_f64, 9.0..20.0_f64).prop_map(|(g, s, f)| {
            Generator::Overtake(Overtake {
                gap_m: g,
                slow_mps: s,
                fast_mps: f,
                altitude_m: 120.0,
            })
        }),
        (500.0..2000.0_f64, 100.0..300.0_f64, 0.0..100.0_f64).prop_map(|(d, l, c)| {
            Generator::ClimbThrough(ClimbThrough {
                distance_m: d,
                level_m: l,
                climb_m: c,
            })
        }),
        (2..20_usize, 500.0..2000.0_f64).prop_map(|(n, r)| {
            Generator::Circle(Circle {
                n,
                radius_m: r,
                altitude_m: 100.0,
            })
        }),
        (1..40_usize, any::<u64>()).prop_map(|(n, seed)| {
            Generator::RandomCircle(RandomCircle {
                n,
                seed,
                ..Default::default()
            })
        }),
        (1..40_usize, 1.0..50.0_f64, any::<u64>()).prop_map(|(n, d, seed)| {
            Generator::RandomAirspace(RandomAirspace {
                n,
                density_per_km2: d,
                seed,
                ..Default::default()
            })
        }),
        // Flows that wrap round onto one another (k·angle near a multiple of 360°) start on
        // top of each other: `cacn generate` rejects them, so they are not valid scenarios.
        (1..5_usize, 1..6_usize, 30.0..150.0_f64, 50.0..400.0_f64)
            .prop_filter("flows wrap onto each other", |&(f, _, a, _)| {
                (1..f).all(|k| {
                    let turn = (k as f64 * a).rem_euclid(360.0);
                    (5.0..355.0).contains(&turn)
                })
            })
            .prop_map(|(f, n, a, s)| {
                Generator::Streams(Streams {
                    flows: f,
                    per_flow: n,
                    angle_deg: a,
                    spacing_m: s,
                    ..Default::default()
                })
            }),
        (1..6_usize, 1..6_usize, 100.0..500.0_f64).prop_map(|(r, c, s)| {
            Generator::Grid(Grid {
                rows: r,
                cols: c,
                spacing_m: s,
                ..Default::default()
            })
        }),
    ]
}

/// The scenario as the JSON value the schema checks.
fn as_json(s: &cacn::Scenario) -> serde_json::Value {
    serde_json::from_str(&to_json_string(s).unwrap()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn generated_scenarios_round_trip_unchanged(g in generator(), seed in any::<u32>()) {
        let mut s = g.build();
        s.params.seed = u64::from(seed);
        prop_assert_eq!(s.validate(), Vec::new(), "{:?}", g);
        let toml = to_toml_string(&s).unwrap();
        prop_assert_eq!(&parse_str(&toml, Format::Toml, "g.toml").unwrap(), &s);
        let json = to_json_string(&s).unwrap();
        prop_assert_eq!(&parse_str(&json, Format::Json, "g.json").unwrap(), &s);
    }
}

#[test]
fn every_family_with_its_defaults_is_valid_and_round_trips() {
    let schema = jsonschema::draft202012::new(&json_schema()).unwrap();
    for family in Family::ALL {
        for seed in [1, 2, 3, 99] {
            let g = match Generator::default_for(family) {
                Generator::RandomCircle(o) => Generator::RandomCircle(RandomCircle { seed, ..o }),
                Generator::RandomAirspace(o) => {
                    Generator::RandomAirspace(RandomAirspace { seed, ..o })
                }
                other => other,
            };
            assert_eq!(g.family(), family);
            let mut s = g.build();
            s.params.seed = seed;
            assert!(s.uavs.len() >= 2, "{family}");
            assert_eq!(s.validate(), Vec::new(), "{family}");
            let toml = to_toml_string(&s).unwrap();
            assert_eq!(parse_str(&toml, Format::Toml, "g").unwrap(), s, "{family}");
            let errors: Vec<String> = schema
                .iter_errors(&as_json(&s))
                .map(|e| e.to_string())
                .collect();
            assert!(errors.is_empty(), "{family}: {errors:?}");
        }
        assert_eq!(family.name().parse::<Family>().unwrap(), family);
    }
    assert!("nope".parse::<Family>().is_err());
}
