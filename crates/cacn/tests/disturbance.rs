//! Imperfect traffic (`[disturbance]`, `cooperative = false`): each model changes the run, the
//! same seed reruns to the bit, nothing disturbed is the ideal run, and a non-cooperative
//! intruder is avoided by the other UAV alone.

use cacn::disturbance::Disturbance;
use cacn::math::Vec3;
use cacn::picture::EventKind;
use cacn::resolve::resolver_by_name;
use cacn::sim::RunResult;
use cacn::{Scenario, UavSpec};

fn head_on() -> Scenario {
    Scenario {
        name: Some("head-on".into()),
        uavs: vec![
            UavSpec::new(
                "A",
                Vec3::new(0.0, 0.0, 100.0),
                Vec3::new(2000.0, 0.0, 100.0),
            ),
            UavSpec::new(
                "B",
                Vec3::new(2000.0, 0.0, 100.0),
                Vec3::new(0.0, 0.0, 100.0),
            ),
        ],
        ..Scenario::default()
    }
}

/// 24 UAVs of the paper's random-circle family.
fn crowd(seed: u64) -> Scenario {
    cacn::generate::random_circle(&cacn::generate::RandomCircle {
        n: 24,
        seed,
        ..Default::default()
    })
}

fn fly(s: &Scenario, method: &str) -> RunResult {
    let mut r = resolver_by_name(method, s.params.seed).unwrap();
    cacn::sim::run(s, r.as_mut())
}

/// Everything of a run but the wall times.
fn fingerprint(r: &RunResult) -> String {
    let mut s = r.summary.clone();
    s.compute_s = 0.0;
    s.detect_s = 0.0;
    s.resolve_s = 0.0;
    format!("{s:?}{:?}{:?}{:?}", r.rows, r.events, r.edges)
}

#[test]
fn a_non_cooperative_intruder_is_avoided_by_the_other_alone() {
    for passive in [0, 1] {
        let mut s = head_on();
        s.uavs[passive].cooperative = false;
        for method in ["contraction", "degree", "random", "random-sense"] {
            let r = fly(&s, method);
            assert_eq!(r.summary.los_events, 0, "{method}, {passive} passive");
            assert_eq!(r.summary.arrived, 2, "{method}");
            let mut commanded = r.events.iter().filter_map(|e| match e.kind {
                EventKind::Maneuver { uav, .. } | EventKind::KeyNode { uav, .. } => Some(uav),
                _ => None,
            });
            assert!(commanded.all(|u| u != passive), "{method}: {:?}", r.events);
            // It flew its route, level.
            assert!(
                r.rows
                    .iter()
                    .filter(|row| row.uav == passive)
                    .all(|row| (row.pos.z - 100.0).abs() < 1e-9 && row.pos.y.abs() < 1e-9)
            );
            assert!(r.summary.min_separation_m.unwrap() >= 35.0, "{method}");
        }
    }
}

#[test]
fn every_model_changes_the_run_and_the_same_seed_reruns_to_the_bit() {
    let ideal = fly(&crowd(3), "contraction");
    let models: [(&str, Disturbance); 6] = [
        (
            "position noise",
            Disturbance {
                position_noise_m: 5.0,
                ..Disturbance::default()
            },
        ),
        (
            "velocity noise",
            Disturbance {
                velocity_noise_mps: 0.5,
                ..Disturbance::default()
            },
        ),
        (
            "latency",
            Disturbance {
                latency_s: 2.0,
                ..Disturbance::default()
            },
        ),
        (
            "dropouts",
            Disturbance {
                dropout_prob: 0.3,
                stale_after_s: Some(3.0),
                ..Disturbance::default()
            },
        ),
        (
            "wind",
            Disturbance {
                wind_mps: [3.0, -1.0],
                gust_mps: 1.0,
                ..Disturbance::default()
            },
        ),
        (
            "delay",
            Disturbance {
                command_delay_s: 5.0,
                ..Disturbance::default()
            },
        ),
    ];
    for (name, d) in models {
        let mut s = crowd(3);
        s.disturbance = d;
        let a = fingerprint(&fly(&s, "contraction"));
        // (Compared with assert!, not assert_eq!: a fingerprint is megabytes long.)
        assert!(a != fingerprint(&ideal), "{name} changed nothing");
        assert!(
            a == fingerprint(&fly(&s, "contraction")),
            "{name}: a rerun differs"
        );
        // Latency and delay draw nothing; the other models draw from the run's seed.
        if !["latency", "delay"].contains(&name) {
            s.params.seed += 1;
            assert!(
                a != fingerprint(&fly(&s, "contraction")),
                "{name}: another seed, the same draws"
            );
        }
    }
}

#[test]
fn zero_disturbance_is_the_ideal_run() {
    let ideal = fly(&crowd(5), "contraction");
    let text = cacn::scenario::to_toml_string(&crowd(5)).unwrap()
        + "\n[disturbance]\nposition_noise_m = 0.0\nlatency_s = 0.0\nwind_mps = [0.0, 0.0]\n";
    let s = cacn::scenario::parse_str(&text, cacn::scenario::Format::Toml, "z.toml").unwrap();
    assert!(s.disturbance.is_default());
    assert!(fingerprint(&fly(&s, "contraction")) == fingerprint(&ideal));
    // A disturbance that disturbs nothing here (a stale time without dropouts) goes through
    // the sensor and plant, and still flies the ideal run.
    let mut s = crowd(5);
    s.disturbance.stale_after_s = Some(5.0);
    for method in ["contraction", "degree", "tcas", "mvp", "orca"] {
        let mut ideal = fly(&crowd(5), method);
        let mut r = fly(&s, method);
        assert_eq!(r.disturbance.stale_after_s, Some(5.0));
        r.disturbance = ideal.disturbance;
        ideal.summary.compute_s = r.summary.compute_s;
        assert!(fingerprint(&r) == fingerprint(&ideal), "{method}");
    }
}

#[test]
fn a_steady_wind_is_crabbed_out_and_changes_the_flight_time() {
    let mut s = head_on();
    s.uavs.truncate(1);
    s.disturbance.wind_mps = [-2.0, 3.0];
    let r = fly(&s, "none");
    // On its route (the crosswind crabbed out), at 10·cos δ − 2 = 7.54 m/s over the ground.
    let last = r.rows.iter().rev().find(|row| row.uav == 0).unwrap();
    assert_eq!(last.pos, Vec3::new(2000.0, 0.0, 100.0));
    assert!(r.rows.iter().all(|row| row.pos.y.abs() < 1e-6));
    let ground = (100.0f64 - 9.0).sqrt() - 2.0;
    let extra = r.summary.extra_time_s;
    assert!((extra - (2000.0 / ground - 200.0)).abs() < 1.5, "{extra}");
}

#[test]
fn the_draws_are_pinned() {
    use cacn::sim::disturbed::draws::{Model, Stream};
    // Changing the derivation of the streams changes every published disturbed result.
    let x = Stream::new(1, Model::PositionNoise, "UAV1")
        .step(0)
        .uniform();
    assert_eq!(x.to_bits(), 4_604_037_346_222_966_929, "{x}");
    let z = Stream::new(1, Model::Gust, "UAV1").step(3).gaussian_pair();
    assert!(z.0.is_finite() && z.1.is_finite());
}

#[test]
fn hardening_allows_only_for_what_the_picture_declares() {
    let all = cacn::params::Harden {
        extrapolate: true,
        buffer: true,
        lead: true,
    };
    // The ideal picture declares nothing: hardening changes nothing.
    let mut s = crowd(4);
    s.params.harden = all;
    assert!(fingerprint(&fly(&s, "contraction")) == fingerprint(&fly(&crowd(4), "contraction")));
    // Each switch acts on the uncertainty it is for, and a hardened run reruns to the bit.
    let cases = [
        (
            "extrapolate",
            Disturbance {
                latency_s: 2.0,
                ..Disturbance::default()
            },
        ),
        (
            "buffer",
            Disturbance {
                position_noise_m: 5.0,
                ..Disturbance::default()
            },
        ),
        (
            "lead",
            Disturbance {
                command_delay_s: 5.0,
                ..Disturbance::default()
            },
        ),
    ];
    for (switch, d) in cases {
        let mut s = crowd(4);
        s.disturbance = d;
        let plain = fingerprint(&fly(&s, "contraction"));
        s.params.harden = cacn::params::Harden {
            extrapolate: switch == "extrapolate",
            buffer: switch == "buffer",
            lead: switch == "lead",
        };
        let hardened = fingerprint(&fly(&s, "contraction"));
        assert!(hardened != plain, "{switch} changed nothing");
        assert!(
            hardened == fingerprint(&fly(&s, "contraction")),
            "{switch}: a rerun differs"
        );
        // A switch for another uncertainty changes nothing.
        s.params.harden = cacn::params::Harden {
            extrapolate: switch != "extrapolate",
            buffer: false,
            lead: false,
        };
        if switch != "extrapolate" {
            assert!(fingerprint(&fly(&s, "contraction")) == plain, "{switch}");
        }
    }
}
