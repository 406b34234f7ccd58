//! A conflict resolver written outside the cacn workspace, flown on a batch's scenarios beside
//! built-in methods: of each pair in traffic alert, the track with the larger id climbs above
//! the other by the separation and a margin; the other keeps its route.
//!
//! `cargo run --release -- [SIZE] [RUNS]` prints one row per method: runs, losses of
//! separation, manoeuvres and extra flight time, summed over the same seeded scenarios.

use cacn::experiment::{BatchSpec, run_batch, scenario_for};
use cacn::picture::{Sense, VerticalCommand};
use cacn::resolve::{Decide, Resolver};

/// The resolver: no state, so one value serves every run.
struct ClimbHigherId {
    /// The ids of the tracks by index (the simulator's order: sorted ids).
    ids: Vec<String>,
}

impl Resolver for ClimbHigherId {
    fn name(&self) -> &str {
        "climb-higher-id"
    }

    fn resolve(&mut self, ctx: &mut Decide<'_>) {
        let s = ctx.params.separation_m;
        let alerts: Vec<(usize, usize)> = ctx.network().alerts.iter().copied().collect();
        for (i, j) in alerts {
            let (up, other) = if self.ids[i] > self.ids[j] {
                (i, j)
            } else {
                (j, i)
            };
            let target_z = ctx.traffic().pos[other].z + 1.2 * s;
            let in_force = ctx.flights()[up].command.map(|c| c.target_z);
            if in_force.is_some_and(|z| z >= target_z - 1.0) {
                continue;
            }
            let rate_mps = ctx.flights()[up].speed * ctx.params.pitch_max_rad.sin();
            let command = VerticalCommand {
                sense: Sense::Climb,
                target_z,
                rate_mps,
                intruder: Some(other),
                issued_at: ctx.t,
            };
            ctx.command(up, command);
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let size: usize = args.next().map_or(Ok(24), |a| a.parse())?;
    let runs: usize = args.next().map_or(Ok(10), |a| a.parse())?;
    let spec = BatchSpec {
        sizes: vec![size],
        runs,
        methods: vec!["contraction".into(), "none".into()],
        ..BatchSpec::default()
    };
    // Sums per method: runs, losses of separation, manoeuvres, extra flight time (s).
    let mut table: Vec<(String, usize, f64, f64, f64)> = Vec::new();
    let mut add = |method: &str, los: f64, maneuvers: f64, extra: f64| {
        if !table.iter().any(|t| t.0 == method) {
            table.push((method.to_string(), 0, 0.0, 0.0, 0.0));
        }
        if let Some(t) = table.iter_mut().find(|t| t.0 == method) {
            t.1 += 1;
            t.2 += los;
            t.3 += maneuvers;
            t.4 += extra;
        }
    };
    // The built-in methods: the library's batch runner, in parallel.
    let batch = run_batch(&spec, &|_| {})?;
    for row in &batch.rows {
        let value = |name: &str| batch.value(row, name).unwrap_or(0.0);
        add(
            &row.method,
            value("los_events"),
            value("maneuvers"),
            value("extra_time_s"),
        );
    }
    // This resolver on the same scenarios: scenario (size, run) of the batch, its seed.
    for run in 1..=runs {
        let scenario = scenario_for(&spec, size, run)?;
        let ids = scenario
            .in_id_order()
            .uavs
            .iter()
            .map(|u| u.id.clone())
            .collect();
        let s = cacn::sim::run(&scenario, &mut ClimbHigherId { ids }).summary;
        add(
            &s.method,
            s.los_events as f64,
            s.maneuvers as f64,
            s.extra_time_s,
        );
    }
    println!("{size} UAVs, {runs} runs, seed {}", spec.seed);
    println!(
        "{:<18}{:>6}{:>8}{:>12}{:>16}",
        "method", "runs", "LoS", "manoeuvres", "extra time (s)"
    );
    for (method, n, los, maneuvers, extra) in table {
        println!("{method:<18}{n:>6}{los:>8}{maneuvers:>12}{extra:>16.1}");
    }
    Ok(())
}
