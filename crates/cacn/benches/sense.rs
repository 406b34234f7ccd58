//! Sense selection (spec §5) for a key UAV of a collision space in airspaces of 1,000 and
//! 10,000 UAVs: the cost of predicting the network for both senses.

use cacn::bench::{BenchOptions, airspace};
use cacn::network::ThreatNetwork;
use cacn::picture::Flight;
use cacn::picture::Traffic;
use cacn::resolve::cn::sense::select_sense;
use divan::black_box;

fn main() {
    divan::main();
}

#[divan::bench(args = [1_000, 10_000], sample_count = 20)]
fn select_sense_in_airspace(bencher: divan::Bencher, n: usize) {
    let s = airspace(&BenchOptions {
        uavs: n,
        altitude_m: (500.0, 520.0),
        ..BenchOptions::default()
    });
    let p = &s.params;
    let uavs: Vec<Flight> = s
        .uavs
        .iter()
        .map(|u| Flight::new(u.start, u.goal, 10.0, p))
        .collect();
    let traffic = Traffic::from_flights(&uavs);
    let network = ThreatNetwork::build(&traffic, p);
    let space = network
        .collision_spaces()
        .into_iter()
        .max_by_key(Vec::len)
        .expect("a collision space");
    let k = space[0];
    bencher.bench(|| select_sense(&traffic, &network, &uavs, black_box(k), &space, 0.0, p));
}
