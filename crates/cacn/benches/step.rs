//! Whole simulation steps (issue 5) at 100, 1,000 and 10,000 UAVs at the paper's density: plan,
//! detect and build the network, resolve with contraction, return, advance and monitor; and the
//! network build alone, through the grid and over all pairs.

use cacn::bench::{BenchOptions, airspace, run_scenario};
use cacn::network::{BroadPhase, ThreatNetwork};
use cacn::picture::Flight;
use cacn::picture::Traffic;
use divan::black_box;

fn main() {
    divan::main();
}

/// Steps timed per sample: the first steps of a fresh airspace carry its initial conflicts.
const STEPS: usize = 5;

#[divan::bench(args = [100, 1_000, 10_000], sample_count = 5)]
fn whole_steps(bencher: divan::Bencher, n: usize) {
    let s = airspace(&BenchOptions {
        uavs: n,
        ..BenchOptions::default()
    });
    bencher.counter(STEPS).bench(|| {
        run_scenario(black_box(&s), STEPS, "contraction", BroadPhase::Grid).map(|r| r.digest)
    });
}

fn traffic(n: usize) -> (Traffic, cacn::Params) {
    let s = airspace(&BenchOptions {
        uavs: n,
        ..BenchOptions::default()
    });
    let uavs: Vec<Flight> = s
        .uavs
        .iter()
        .map(|u| Flight::new(u.start, u.goal, 10.0, &s.params))
        .collect();
    (Traffic::from_flights(&uavs), s.params)
}

#[divan::bench(args = [100, 1_000, 10_000], sample_count = 20)]
fn network_grid(bencher: divan::Bencher, n: usize) {
    let (t, p) = traffic(n);
    bencher.bench(|| ThreatNetwork::build_with(black_box(&t), &p, BroadPhase::Grid));
}

#[divan::bench(args = [100, 1_000], sample_count = 5)]
fn network_all_pairs(bencher: divan::Bencher, n: usize) {
    let (t, p) = traffic(n);
    bencher.bench(|| ThreatNetwork::build_with(black_box(&t), &p, BroadPhase::AllPairs));
}
