//! `cacn bench`: the per-step cost of detect-and-resolve at scale (issue 5), with the broad
//! phase and, with `--reference`, with the all-pairs reference in the same process.

use cacn::bench::{
    BenchOptions, BenchRun, PAPER_DENSITY_PER_KM2, StepTimes, airspace, run_scenario,
};
use cacn::network::BroadPhase;
use serde_json::json;

use crate::cmd::common::MethodArg;
use crate::error::CliError;

/// Arguments of `cacn bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Number of UAVs.
    #[arg(long)]
    pub uavs: usize,
    /// Steps to time.
    #[arg(long, default_value_t = 20)]
    pub steps: usize,
    /// Traffic density, UAVs per km² [default: 15.28, the paper's: 48 UAVs in a 1 km radius
    /// circle].
    #[arg(long, default_value_t = PAPER_DENSITY_PER_KM2, hide_default_value = true)]
    pub density: f64,
    /// Resolution method.
    #[arg(long, default_value = "contraction", value_parser = crate::cmd::common::method_values())]
    pub method: MethodArg,
    /// Also run the all-pairs reference and report the speedup.
    #[arg(long)]
    pub reference: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Seed of the airspace and the resolver.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads for the parallel parts (1: everything on one core).
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Altitude band of the UAVs, LOW,HIGH (m).
    #[arg(long = "band-m", alias = "band", value_name = "LOW,HIGH", default_value = "500,800",
          value_parser = crate::cmd::common::parse_band, allow_negative_numbers = true)]
    pub band: (f64, f64),
    /// Cruise speed (m/s).
    #[arg(long = "speed-mps", alias = "speed", default_value_t = 10.0)]
    pub speed: f64,
    /// Rules of the CN resolver.
    #[command(flatten)]
    pub cn: crate::cmd::cn::CnArgs,
    /// `[params]` keys of the airspace.
    #[command(flatten)]
    pub params: crate::cmd::common::ParamArgs,
}

/// The most UAVs of a benchmark: ten times the largest in docs/performance.md.
const MAX_BENCH_UAVS: usize = 1_000_000;

/// The most steps timed.
const MAX_BENCH_STEPS: usize = 100_000;

impl Args {
    /// The checks of the options before any work: counts, density, speed, band and threads
    /// within their ranges.
    ///
    /// # Errors
    /// The first option out of its range, as bad input.
    pub fn check(&self) -> Result<(), CliError> {
        use cacn::scenario::{ALTITUDE_RANGE_M, SPEED_RANGE_MPS};
        let range = |flag: &str, v: f64, (lo, hi): (f64, f64), unit: &str| {
            if (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(CliError::input(format!(
                    "{flag}: must be within [{lo}, {hi}] {unit}, got {v}"
                )))
            }
        };
        if !(1..=MAX_BENCH_UAVS).contains(&self.uavs) {
            return Err(CliError::input(format!(
                "--uavs: must be between 1 and {MAX_BENCH_UAVS}, got {}",
                self.uavs
            )));
        }
        if self.steps > MAX_BENCH_STEPS {
            return Err(CliError::input(format!(
                "--steps: at most {MAX_BENCH_STEPS}, got {}",
                self.steps
            )));
        }
        if self.threads > crate::cmd::common::MAX_THREADS {
            return Err(CliError::input(format!(
                "--threads: at most {}",
                crate::cmd::common::MAX_THREADS
            )));
        }
        range("--density", self.density, (0.001, 10_000.0), "UAVs per km²")?;
        range("--speed-mps", self.speed, SPEED_RANGE_MPS, "m/s")?;
        range("--band-m", self.band.0, ALTITUDE_RANGE_M, "m")?;
        range("--band-m", self.band.1, ALTITUDE_RANGE_M, "m")
    }
}

/// Runs the benchmark and prints its report.
pub fn run(args: Args) -> Result<(), CliError> {
    args.check()?;
    if !(args.density.is_finite() && args.density > 0.0) {
        return Err(CliError::input(
            "--density: expected a positive number of UAVs per km²",
        ));
    }
    if !(args.speed.is_finite() && args.speed > 0.0) {
        return Err(CliError::input(
            "--speed-mps: expected a positive speed in m/s",
        ));
    }
    if args.steps == 0 {
        return Err(CliError::input("--steps: expected at least one step"));
    }
    if args.threads == 0 {
        return Err(CliError::input("--threads: expected at least one thread"));
    }
    let options = BenchOptions {
        uavs: args.uavs,
        steps: args.steps,
        density_per_km2: args.density,
        method: args.method.0.clone(),
        altitude_m: args.band,
        speed_mps: args.speed,
        seed: args.seed,
        cn: args.cn.apply(cacn::params::CnOptions::default()),
    };
    let mut scenario = airspace(&options);
    args.params.apply(&mut scenario.params)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()
        .map_err(|e| CliError::other(format!("cannot start {} threads: {e}", args.threads)))?;
    // Progress on stderr, so that a long run (the reference at 10,000 UAVs takes minutes)
    // is not silent; stdout keeps the report alone.
    let clock = std::time::Instant::now();
    let (grid, reference) = pool
        .install(|| {
            eprintln!(
                "cacn bench: {} UAVs, {} steps with the grid broad phase…",
                args.uavs, args.steps
            );
            let grid = run_scenario(&scenario, options.steps, &options.method, BroadPhase::Grid)?;
            let reference = if args.reference {
                eprintln!(
                    "cacn bench: grid done in {:.1} s; the all-pairs reference…",
                    clock.elapsed().as_secs_f64()
                );
                Some(run_scenario(
                    &scenario,
                    options.steps,
                    &options.method,
                    BroadPhase::AllPairs,
                )?)
            } else {
                None
            };
            eprintln!("cacn bench: done in {:.1} s", clock.elapsed().as_secs_f64());
            Ok::<_, cacn::resolve::UnknownMethod>((grid, reference))
        })
        .map_err(|e| CliError::input(format!("--method: {e}")))?;
    crate::stdout::print(&if args.json {
        format!("{}\n", report_json(&args, &grid, reference.as_ref()))
    } else {
        report_table(&args, &grid, reference.as_ref())
    })
}

type Phase = fn(&StepTimes) -> f64;

const PHASES: [(&str, Phase); 7] = [
    ("plan", |t| t.plan),
    ("detect", |t| t.detect),
    ("network", |t| t.network),
    ("resolve", |t| t.resolve + t.returns),
    ("returns", |t| t.returns),
    ("advance", |t| t.advance),
    ("step", |t| t.total),
];

fn mean(xs: impl Iterator<Item = usize>) -> f64 {
    let (mut sum, mut n) = (0usize, 0usize);
    for x in xs {
        sum += x;
        n += 1;
    }
    if n == 0 { 0.0 } else { sum as f64 / n as f64 }
}

fn report_json(args: &Args, grid: &BenchRun, reference: Option<&BenchRun>) -> serde_json::Value {
    let mut o = serde_json::Map::new();
    o.insert("uavs".into(), json!(grid.uavs));
    o.insert("steps".into(), json!(grid.times.len()));
    o.insert("density_per_km2".into(), json!(args.density));
    o.insert("method".into(), json!(args.method.0));
    o.insert("threads".into(), json!(args.threads));
    o.insert("band_m".into(), json!([args.band.0, args.band.1]));
    for (name, f) in PHASES {
        let (m, p) = grid.ms(f);
        o.insert(format!("{name}_ms_median"), json!(m));
        o.insert(format!("{name}_ms_p99"), json!(p));
        if let Some((m, p)) = grid.cpu_ms(f) {
            o.insert(format!("{name}_cpu_ms_median"), json!(m));
            o.insert(format!("{name}_cpu_ms_p99"), json!(p));
        }
    }
    let (median, p99) = grid.ms(|t| t.total);
    o.insert("step_p99_over_median".into(), json!(p99 / median));
    if let Some((m, p)) = grid.cpu_ms(|t| t.total) {
        o.insert("step_cpu_p99_over_median".into(), json!(p / m));
    }
    if let Some(slow) = grid.slowest_step() {
        o.insert("slowest_step".into(), json!(slow.step));
        o.insert("slowest_step_ms".into(), json!(slow.ms));
        o.insert("slowest_phase".into(), json!(slow.phase));
        o.insert("slowest_phase_ms".into(), json!(slow.phase_ms));
    }
    o.insert("peak_rss_mb".into(), json!(grid.peak_rss_mb));
    // Memory per UAV, and the bytes of one UAV's state in the fleet: what one pass over the
    // state reads (docs/performance.md's floor).
    o.insert(
        "peak_rss_bytes_per_uav".into(),
        json!(
            grid.peak_rss_mb
                .map(|mb| mb * 1024.0 * 1024.0 / grid.uavs.max(1) as f64)
        ),
    );
    o.insert(
        "uav_state_bytes".into(),
        json!(std::mem::size_of::<cacn::sim::Uav>()),
    );
    o.insert(
        "alerts_mean".into(),
        json!(mean(grid.load.iter().map(|l| l.alerts))),
    );
    o.insert(
        "edges_mean".into(),
        json!(mean(grid.load.iter().map(|l| l.edges))),
    );
    o.insert(
        "key_nodes_mean".into(),
        json!(mean(grid.load.iter().map(|l| l.key_nodes))),
    );
    o.insert(
        "largest_collision_space".into(),
        json!(grid.load.iter().map(|l| l.largest_space).max().unwrap_or(0)),
    );
    o.insert(
        "largest_component".into(),
        json!(
            grid.load
                .iter()
                .map(|l| l.largest_component)
                .max()
                .unwrap_or(0)
        ),
    );
    o.insert("los_events".into(), json!(grid.los_events));
    o.insert("min_separation_m".into(), json!(grid.min_separation_m));
    o.insert("digest".into(), json!(format!("{:016x}", grid.digest)));
    if let Some(r) = reference {
        let (rm, rp) = r.ms(|t| t.total);
        let (dm, _) = r.ms(|t| t.detect);
        let (am, _) = r.ms(|t| t.advance);
        o.insert("reference_step_ms_median".into(), json!(rm));
        o.insert("reference_step_ms_p99".into(), json!(rp));
        o.insert("reference_detect_ms_median".into(), json!(dm));
        o.insert("reference_advance_ms_median".into(), json!(am));
        o.insert("reference_peak_rss_mb".into(), json!(r.peak_rss_mb));
        if let (Some((rc, _)), Some((gc, _))) = (r.cpu_ms(|t| t.total), grid.cpu_ms(|t| t.total)) {
            o.insert("reference_step_cpu_ms_median".into(), json!(rc));
            o.insert("cpu_speedup".into(), json!(rc / gc));
        }
        o.insert("speedup".into(), json!(rm / grid.ms(|t| t.total).0));
        o.insert("detect_speedup".into(), json!(dm / grid.ms(|t| t.detect).0));
        o.insert(
            "identical".into(),
            json!(r.digest == grid.digest && r.load == grid.load),
        );
    }
    serde_json::Value::Object(o)
}

fn report_table(args: &Args, grid: &BenchRun, reference: Option<&BenchRun>) -> String {
    let mut s = format!(
        "cacn bench: {} UAVs at {:.1}/km², band {}-{} m, {} m/s, method {}, {} steps, {} thread(s)\n",
        grid.uavs,
        args.density,
        args.band.0,
        args.band.1,
        args.speed,
        args.method.0,
        grid.times.len(),
        args.threads
    );
    s += &format!(
        "load per step: {:.0} alerts, {:.0} edges, {:.1} key nodes; largest collision space {} \
         (largest alerting component {})\n",
        mean(grid.load.iter().map(|l| l.alerts)),
        mean(grid.load.iter().map(|l| l.edges)),
        mean(grid.load.iter().map(|l| l.key_nodes)),
        grid.load.iter().map(|l| l.largest_space).max().unwrap_or(0),
        grid.load
            .iter()
            .map(|l| l.largest_component)
            .max()
            .unwrap_or(0)
    );
    s += &format!(
        "{:<10} {:>10} {:>10} {:>10}",
        "phase (ms)", "median", "p99", "cpu med"
    );
    if reference.is_some() {
        s += &format!(" {:>14} {:>14}", "all-pairs med", "all-pairs p99");
    }
    s += "\n";
    for (name, f) in PHASES {
        // The bench's own count of the collision spaces is timed apart from the step.
        let name = if name == "network" { "(spaces)" } else { name };
        let (m, p) = grid.ms(f);
        let c = grid
            .cpu_ms(f)
            .map_or("n/a".to_string(), |c| format!("{:.3}", c.0));
        s += &format!("{name:<10} {m:>10.3} {p:>10.3} {c:>10}");
        if let Some(r) = reference {
            let (rm, rp) = r.ms(f);
            s += &format!(" {rm:>14.3} {rp:>14.3}");
        }
        s += "\n";
    }
    let (median, p99) = grid.ms(|t| t.total);
    s += &format!("p99/median: {:.1}", p99 / median);
    if let Some((m, p)) = grid.cpu_ms(|t| t.total) {
        s += &format!(" (cpu {:.1})", p / m);
    }
    if let Some(slow) = grid.slowest_step() {
        s += &format!(
            "; slowest step: #{} of {:.3} ms, {:.3} ms of it in {}",
            slow.step, slow.ms, slow.phase_ms, slow.phase
        );
    }
    s += "\n";
    let mb = |x: Option<f64>| x.map_or("n/a".to_string(), |v| format!("{v:.1} MB"));
    s += &format!("peak memory: {}", mb(grid.peak_rss_mb));
    if let Some(r) = reference {
        s += &format!(" (all pairs: {})", mb(r.peak_rss_mb));
        let speedup = r.ms(|t| t.total).0 / grid.ms(|t| t.total).0;
        s += &format!(
            "\nspeedup over all pairs: {speedup:.1}x per step; same flight: {}",
            if r.digest == grid.digest && r.load == grid.load {
                "yes"
            } else {
                "NO"
            }
        );
    }
    s += "\n";
    s
}
