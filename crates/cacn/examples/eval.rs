//! Sums losses of separation over a grid of random-circle scenarios: a quick way to compare
//! resolver changes. `cargo run --release -p cacn --example eval [SEEDS]`.
use cacn::generate::{RandomCircle, random_circle};
use cacn::resolve::resolver_by_name;

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(6);
    for method in ["contraction", "degree"] {
        let mut line = format!("{method:>12}:");
        let mut total = 0;
        for n in [24, 30, 36, 42, 48] {
            let (mut los, mut clean, mut extra, mut stuck) = (0, 0, 0.0, 0);
            for k in 1..=seeds {
                // Large seeds, as `cacn batch` derives them, as well as small ones.
                let seed = if k % 2 == 0 {
                    k
                } else {
                    k.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 1
                };
                let s = random_circle(&RandomCircle {
                    n,
                    seed,
                    ..Default::default()
                });
                let mut r = resolver_by_name(method, seed).unwrap();
                let run = cacn::sim::run(&s, r.as_mut());
                los += run.summary.los_events;
                clean += usize::from(run.summary.los_events == 0);
                extra += run.summary.extra_time_s;
                stuck += n - run.summary.arrived;
            }
            total += los;
            line += &format!(
                "  n={n}: los {los:>3} clean {clean}/{seeds} extra {:.0}s stuck {stuck}",
                extra / seeds as f64
            );
        }
        println!("{line}  total {total}");
    }
}
