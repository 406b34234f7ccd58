//! The parallel step is deterministic: the same flight on one thread and on two.
//!
//! Every phase that runs on the rayon pool for a large fleet (plan and motion per UAV, the
//! network index and its candidate pairs, the pair sort, the separation monitor's close
//! pairs) only splits work whose results are put back in one order, so the digest of the
//! final state and of every decision must not depend on the number of threads. 10,000 UAVs
//! engage every parallel path (the largest threshold is 8,192); 2,000 fly the serial paths
//! beside them in the same process.

use cacn::bench::{BenchOptions, run};
use cacn::network::BroadPhase;
use cacn::params::EligibleRule;

fn digest_on(threads: usize, o: &BenchOptions) -> (u64, usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a pool of threads");
    let r = pool.install(|| run(o, BroadPhase::Grid).expect("a known method"));
    let key_nodes = r.load.iter().map(|l| l.key_nodes).sum();
    (r.digest, key_nodes)
}

#[test]
fn one_and_two_threads_fly_the_same() {
    for uavs in [2_000, 10_000] {
        let o = BenchOptions {
            uavs,
            steps: 4,
            ..BenchOptions::default()
        };
        let (one, resolved) = digest_on(1, &o);
        let (two, _) = digest_on(2, &o);
        assert_eq!(one, two, "{uavs} UAVs: the digests differ");
        // The flight has decisions to get wrong.
        assert!(resolved > 0, "{uavs} UAVs: nothing was resolved");
    }
}

#[test]
fn two_threads_fly_the_thin_layer_as_one() {
    // One layer 10 m thick at 20 UAVs per km²: the network percolates, every pair is level.
    // The default resolver, the covering loop, whose first step resolves thousands of alerts
    // with the paths it keeps and resumes (on the caller's thread; the phases on the pool
    // are around it).
    let o = BenchOptions {
        uavs: 10_000,
        steps: 3,
        density_per_km2: 20.0,
        altitude_m: (95.0, 105.0),
        speed_mps: 15.0,
        ..BenchOptions::default()
    };
    assert_eq!(o.cn.eligible, EligibleRule::Alert);
    assert_eq!(digest_on(1, &o).0, digest_on(2, &o).0);
}
