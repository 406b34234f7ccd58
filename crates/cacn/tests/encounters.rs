//! Canonical encounters, resolved by both CN methods with no loss of separation.

use cacn::Scenario;
use cacn::generate::{
    RandomCircle, circle, climb_through, crossing, head_on, overtake, random_circle,
};
use cacn::resolve::resolver_by_name;
use cacn::sim::{RunResult, run};

fn fly(s: &Scenario, method: &str) -> RunResult {
    let mut r = resolver_by_name(method, s.params.seed).unwrap();
    run(s, r.as_mut())
}

fn assert_resolved(s: &Scenario) {
    let none = fly(s, "none");
    assert!(
        none.summary.conflicts > 0,
        "{}: no conflict to resolve",
        s.display_name()
    );
    for m in ["contraction", "degree"] {
        let r = fly(s, m);
        let sum = &r.summary;
        assert_eq!(sum.los_events, 0, "{} with {m}: {sum:#?}", s.display_name());
        assert!(
            sum.min_separation_m.unwrap() >= s.params.separation_m,
            "{} {m}",
            s.display_name()
        );
        assert_eq!(sum.arrived, s.uavs.len(), "{} with {m}", s.display_name());
        assert!(sum.maneuvers >= 1);
    }
}

#[test]
fn head_on_is_resolved() {
    assert_resolved(&head_on(2000.0, 0.0, 100.0));
    assert_resolved(&head_on(2000.0, 20.0, 100.0));
}

#[test]
fn crossings_are_resolved() {
    for deg in [30.0f64, 60.0, 90.0, 135.0] {
        assert_resolved(&crossing(1000.0, deg.to_radians(), 100.0));
    }
}

#[test]
fn overtaking_is_resolved() {
    assert_resolved(&overtake(200.0, 5.0, 10.0, 100.0));
}

/// A slow overtake begun at the edge of the planning radius (gaps of 40 and 42 m against
/// 1.1 · 35 m, entered within 2 s) and an airliner's slow pitch response: the key UAV is
/// re-planned at every step while the alert lasts, and its climb must keep a rate that leaves
/// the protected zone, not slow down to (z* − z_k)/t_cpa with the closest approach far off.
#[test]
fn a_slow_overtake_begun_close_is_resolved() {
    for (gap, fast, pitch_rate) in [(40.0, 6.0, 0.05), (42.0, 7.0, 0.1)] {
        let mut s = overtake(gap, 5.0, fast, 100.0);
        s.params.pitch_rate_max_rad_s = pitch_rate;
        assert_resolved(&s);
    }
}

#[test]
fn climbing_through_is_resolved() {
    assert_resolved(&climb_through(1000.0, 150.0, 100.0));
}

#[test]
fn circle_swaps_are_resolved() {
    // Every pair meets at the centre at once. From 12 UAVs on, the vertical room that 50 s of
    // warning gives at the pitch bound runs short and an occasional shallow loss remains
    // (docs/design.md, "Known limits").
    for n in [4, 8] {
        assert_resolved(&circle(n, 1000.0, 100.0));
    }
}

/// Dense random crossings (the paper's 36 to 48 UAVs): everyone arrives, and losses of
/// separation, which run to dozens per scenario without resolution, all but vanish. The
/// method does not promise zero in traffic this dense (docs/design.md, "Known limits"): at most
/// one loss in a run, and in at most one run in five.
#[test]
fn dense_random_crossings_are_resolved() {
    let mut cn_losses = 0;
    for n in [36, 42, 48] {
        for seed in 1..=3 {
            let s = random_circle(&RandomCircle {
                n,
                seed,
                ..Default::default()
            });
            let none = fly(&s, "none").summary.los_events;
            assert!(
                none >= 20,
                "{}: only {none} losses unresolved",
                s.display_name()
            );
            for m in ["contraction", "degree"] {
                let r = fly(&s, m);
                assert_eq!(r.summary.arrived, n, "{} {m}", s.display_name());
                assert!(
                    r.summary.los_events <= 1,
                    "{} {m}: {}",
                    s.display_name(),
                    r.summary.los_events
                );
                cn_losses += r.summary.los_events;
            }
        }
    }
    assert!(
        cn_losses <= 18 / 5,
        "{cn_losses} losses over 18 resolved runs"
    );
}

#[test]
fn encounters_without_conflict_get_no_manoeuvre() {
    // Parallel tracks 200 m apart, and a crossing 100 m apart vertically.
    let mut s = head_on(2000.0, 200.0, 100.0);
    s.uavs[1].start.y = 200.0;
    let mut c = crossing(1000.0, 1.2, 100.0);
    c.uavs[1].start.z = 200.0;
    c.uavs[1].goal.z = 200.0;
    for sc in [s, c] {
        for m in ["contraction", "degree", "random", "none"] {
            let r = fly(&sc, m);
            assert_eq!(r.summary.conflicts, 0, "{m}");
            assert_eq!(r.summary.maneuvers, 0, "{m}");
        }
    }
}

#[test]
fn runs_are_deterministic_and_seeds_matter_for_random() {
    let s = random_circle(&RandomCircle {
        n: 30,
        seed: 5,
        ..Default::default()
    });
    let a = fly(&s, "random");
    let b = fly(&s, "random");
    assert_eq!(a.rows, b.rows);
    assert_eq!(a.events, b.events);
    let mut s2 = s.clone();
    s2.params.seed = 6;
    let c = fly(&s2, "random");
    assert_ne!(a.events, c.events);
}

/// Eq. 2 and eq. 19 hold for every UAV at every step, the floor too, also with a shallow pitch
/// bound and a slow pitch rate (descents onto the floor must start levelling off early).
#[test]
fn pitch_bound_rate_limit_and_floor_hold_for_the_cn_methods() {
    let cases = [(None, 0.1), (Some(0.2), 0.05), (Some(0.3), 0.02)];
    for (mut s, (pitch_max, pitch_rate)) in [
        head_on(2000.0, 0.0, 60.0),
        crossing(1000.0, 1.0, 60.0),
        circle(8, 1000.0, 60.0),
    ]
    .into_iter()
    .flat_map(|s| cases.map(|c| (s.clone(), c)))
    {
        s.params.pitch_rate_max_rad_s = pitch_rate;
        if let Some(p) = pitch_max {
            s.params.pitch_max_rad = p;
        }
        s.params.min_altitude_m = 40.0;
        for m in ["contraction", "degree", "random"] {
            let r = fly(&s, m);
            let n = s.uavs.len();
            for row in &r.rows {
                assert!(
                    row.pitch.abs() <= s.params.pitch_max_rad + 1e-12,
                    "{m}: pitch {}",
                    row.pitch
                );
                assert!(
                    row.pos.z >= s.params.min_altitude_m - 1e-9,
                    "{m}: z {}",
                    row.pos.z
                );
            }
            // Rows are ordered by time then UAV: compare each UAV's pitch step to step.
            for w in r.rows.chunks(n).collect::<Vec<_>>().windows(2) {
                for (a, b) in w[0].iter().zip(w[1]) {
                    if a.mode != cacn::picture::Mode::Arrived
                        && b.mode != cacn::picture::Mode::Arrived
                    {
                        let dp = (b.pitch - a.pitch).abs();
                        assert!(
                            dp <= s.params.pitch_step_max() + 1e-12,
                            "{m}: pitch step {dp} at t={} {} {a:?} {b:?}",
                            b.t,
                            s.display_name()
                        );
                    }
                }
            }
        }
    }
}
