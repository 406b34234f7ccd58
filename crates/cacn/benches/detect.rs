//! Detection kernels (spec §2): the horizontal closest approach, the traffic-alert test and the
//! classification of one pair for the threat network, on a fixed mix of encounters.

use cacn::Params;
use cacn::detect::{AlertThresholds, PairGeometry, horizontal_cpa, traffic_alert};
use cacn::math::{Vec2, Vec3};
use cacn::network::pair_status;
use cacn::picture::Traffic;
use divan::black_box;

fn main() {
    divan::main();
}

/// 256 relative states: head-on, crossing, overtaking, diverging, climbing, coincident.
fn encounters() -> Vec<(Vec3, Vec3)> {
    (0..256)
        .map(|k| {
            let a = k as f64 * 0.7;
            let r = Vec3::new(
                900.0 * a.cos(),
                900.0 * a.sin(),
                (k % 7) as f64 * 10.0 - 30.0,
            );
            let v = Vec3::new(
                -12.0 * (a + 0.3).cos(),
                -12.0 * (a + 0.3).sin(),
                (k % 3) as f64 - 1.0,
            );
            if k % 64 == 0 { (Vec3::ZERO, v) } else { (r, v) }
        })
        .collect()
}

#[divan::bench]
fn closest_approach(bencher: divan::Bencher) {
    let e = encounters();
    bencher.counter(e.len()).bench(|| {
        for &(r, v) in black_box(&e) {
            black_box(horizontal_cpa(Vec2::new(r.x, r.y), Vec2::new(v.x, v.y)));
        }
    });
}

#[divan::bench]
fn alert_test(bencher: divan::Bencher) {
    let e = encounters();
    let th = AlertThresholds::from_params(&Params::default());
    bencher.counter(e.len()).bench(|| {
        for &(r, v) in black_box(&e) {
            black_box(traffic_alert(r, v, &th));
        }
    });
}

#[divan::bench]
fn pair_geometry(bencher: divan::Bencher) {
    let e = encounters();
    let th = AlertThresholds::from_params(&Params::default());
    bencher.counter(e.len()).bench(|| {
        for &(r, v) in black_box(&e) {
            black_box(PairGeometry::new(r, v, &th));
        }
    });
}

#[divan::bench]
fn network_pair_status(bencher: divan::Bencher) {
    let e = encounters();
    let mut t = Traffic::default();
    for &(r, v) in &e {
        t.pos.push(Vec3::ZERO);
        t.vel.push(Vec3::ZERO);
        t.pos.push(r);
        t.vel.push(v);
    }
    t.active = vec![true; t.pos.len()];
    let p = Params::default();
    bencher.counter(e.len()).bench(|| {
        for k in 0..e.len() {
            black_box(pair_status(black_box(&t), 2 * k, 2 * k + 1, &p));
        }
    });
}
