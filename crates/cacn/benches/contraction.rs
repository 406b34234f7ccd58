//! Node-contraction importance (spec §4) on collision spaces of 10, 100 and 500 UAVs: the
//! O(n³) update rule, against the O(n⁴) recomputation of every contraction on the smaller
//! ones, and weighted degree for scale.

use cacn::network::Graph;
use cacn::resolve::cn::select::{
    contraction_importance, contraction_importance_bruteforce, strengths,
};
use divan::black_box;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    divan::main();
}

/// A connected graph of `n` nodes shaped like a collision space: a random geometric graph of
/// mean degree about 4 (UAVs within reach of each other), its components joined by one edge
/// each, so the whole is one collision space.
fn collision_space(n: usize) -> Graph {
    let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
    let side = (n as f64 / 4.0 * std::f64::consts::PI).sqrt();
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|_| (rng.random_range(0.0..side), rng.random_range(0.0..side)))
        .collect();
    let mut g = Graph::with_nodes(n);
    for a in 0..n {
        for b in a + 1..n {
            let d = (pts[a].0 - pts[b].0).hypot(pts[a].1 - pts[b].1);
            if d < 1.0 {
                g.add_edge(a, b, 1.0 / (1.0 + d));
            }
        }
    }
    let comps = g.components();
    for w in comps.windows(2) {
        g.add_edge(w[0][0], w[1][0], 0.01);
    }
    g
}

#[divan::bench(args = [10, 100, 500], sample_count = 20)]
fn importance(bencher: divan::Bencher, n: usize) {
    let g = collision_space(n);
    bencher.bench(|| contraction_importance(black_box(&g)));
}

#[divan::bench(args = [10, 50, 100], sample_count = 10)]
fn importance_bruteforce(bencher: divan::Bencher, n: usize) {
    let g = collision_space(n);
    bencher.bench(|| contraction_importance_bruteforce(black_box(&g)));
}

#[divan::bench(args = [10, 100, 500])]
fn degree(bencher: divan::Bencher, n: usize) {
    let g = collision_space(n);
    bencher.bench(|| strengths(black_box(&g)));
}
