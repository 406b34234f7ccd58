//! `cacn batch`: Monte Carlo experiments over seeded scenarios (the paper's section 4.2), and
//! `cacn batch merge` to join the shards of one.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use cacn::experiment::{
    self, Aggregate, BatchResults, BatchSpec, ExperimentError, Family, Shard, aggregate,
};
use clap::{Subcommand, ValueEnum};

use crate::error::CliError;

/// Arguments of `cacn batch`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    /// `merge`: join shard folders instead of running.
    #[command(subcommand)]
    pub command: Option<BatchCommand>,
    /// The batch to run.
    #[command(flatten)]
    pub run: RunArgs,
}

/// Subcommands of `cacn batch`.
#[derive(Subcommand, Debug)]
pub enum BatchCommand {
    /// Join the shard folders of one batch into the files one unsharded run writes.
    Merge(MergeArgs),
}

/// Arguments of `cacn batch merge`.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// The shard folders (written by `cacn batch --shard K/N`), in any order.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output folder; created.
    #[arg(long)]
    pub out: PathBuf,
}

/// Scenario families.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FamilyArg {
    /// The paper's random encounters: starts on a circle, goals near the opposite point.
    Circle,
    /// Random airspace at a density (UAVs per km²) with random headings.
    Airspace,
}

/// Arguments of a batch run.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// UAV counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "24,30,36,42,48")]
    pub sizes: Vec<usize>,
    /// Runs (scenarios) per UAV count.
    #[arg(long, default_value_t = 100)]
    pub runs: usize,
    /// Methods, comma-separated; all fly the same scenarios.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "random,degree,contraction,none"
    )]
    pub methods: Vec<String>,
    /// Base seed; scenario (size, run) uses a seed derived from (seed, size, run).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run only slice K of N (scenarios whose index is K−1 modulo N); join with `batch merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// Worker threads (default: one per core). The output does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Scenario family.
    #[arg(long, value_enum, default_value = "circle")]
    pub family: FamilyArg,
    /// Circle: radius of the start circle (m) [default: 1000]; enlarged for a count that needs
    /// more (60 and up at 1000 m).
    #[arg(long)]
    pub radius_m: Option<f64>,
    /// Circle: largest goal perturbation from the opposite point (rad) [default: 0.35].
    #[arg(long)]
    pub goal_jitter_rad: Option<f64>,
    /// Airspace: UAVs per km² [default: 10].
    #[arg(long)]
    pub density: Option<f64>,
    /// Airspace: route length (m) [default: 2000].
    #[arg(long)]
    pub route_m: Option<f64>,
    /// Altitude band LOW,HIGH of the starts (m) [default: the generator's].
    #[arg(long, value_delimiter = ',', num_args = 2, value_names = ["LOW", "HIGH"])]
    pub altitude_m: Option<Vec<f64>>,
    /// Output folder (default: cacn-out/batch); created.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl RunArgs {
    /// The validated batch description.
    fn spec(&self) -> Result<BatchSpec, CliError> {
        let altitude_m = match self.altitude_m.as_deref() {
            None => None,
            Some(&[lo, hi]) => Some((lo, hi)),
            Some(_) => return Err(CliError::input("--altitude-m: expected LOW,HIGH")),
        };
        let family = match self.family {
            FamilyArg::Circle => {
                if self.density.is_some() || self.route_m.is_some() {
                    return Err(CliError::input(
                        "--density and --route-m are options of --family airspace",
                    ));
                }
                let d = cacn::generate::RandomCircle::default();
                Family::Circle {
                    radius_m: self.radius_m.unwrap_or(d.radius_m),
                    altitude_m: altitude_m.unwrap_or(d.altitude_m),
                    goal_jitter_rad: self.goal_jitter_rad.unwrap_or(d.goal_jitter_rad),
                }
            }
            FamilyArg::Airspace => {
                if self.radius_m.is_some() || self.goal_jitter_rad.is_some() {
                    return Err(CliError::input(
                        "--radius-m and --goal-jitter-rad are options of --family circle",
                    ));
                }
                let d = cacn::generate::RandomAirspace::default();
                Family::Airspace {
                    density_per_km2: self.density.unwrap_or(d.density_per_km2),
                    route_m: self.route_m.unwrap_or(d.route_m),
                    altitude_m: altitude_m.unwrap_or(d.altitude_m),
                }
            }
        };
        let spec = BatchSpec {
            family,
            sizes: self.sizes.clone(),
            runs: self.runs,
            methods: self.methods.iter().map(|m| m.trim().to_string()).collect(),
            seed: self.seed,
            shard: self.shard,
            ..BatchSpec::default()
        };
        spec.validate().map_err(CliError::input)?;
        Ok(spec)
    }
}

fn cli_error(e: ExperimentError) -> CliError {
    match e {
        ExperimentError::Input { .. } | ExperimentError::Generate { .. } => {
            CliError::input(e.to_string())
        }
        _ => CliError::other(e.to_string()),
    }
}

/// Runs `cacn batch` or `cacn batch merge`.
pub fn run(args: Args) -> Result<(), CliError> {
    match args.command {
        Some(BatchCommand::Merge(m)) => merge(m),
        None => run_batch(args.run),
    }
}

fn run_batch(args: RunArgs) -> Result<(), CliError> {
    let spec = args.spec()?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("cacn-out").join("batch"));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| CliError::other(format!("cannot start the worker threads: {e}")))?;
    let total = spec.scenarios().len() * spec.methods.len();
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(total as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} runs, eta {eta}",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let clock = Instant::now();
    let results = pool.install(|| experiment::run_batch(&spec, &|_| bar.inc(1)));
    bar.finish_and_clear();
    let results = results.map_err(cli_error)?;
    let elapsed = clock.elapsed().as_secs_f64();
    let written = experiment::write_batch(&out, &spec, &results).map_err(cli_error)?;
    let shard = spec
        .shard
        .map(|s| format!(" (shard {}/{})", s.k, s.n))
        .unwrap_or_default();
    println!(
        "{} runs of {} scenarios{shard} in {elapsed:.1} s on {} threads",
        results.rows.len(),
        spec.scenarios().len(),
        pool.current_num_threads()
    );
    report(&spec, &results, &out, &written)
}

fn merge(args: MergeArgs) -> Result<(), CliError> {
    let (spec, results) = experiment::merge(&args.dirs).map_err(cli_error)?;
    let written = experiment::write_batch(&args.out, &spec, &results).map_err(cli_error)?;
    println!(
        "merged {} folders: {} runs of {} scenarios",
        args.dirs.len(),
        results.rows.len(),
        spec.scenario_count()
    );
    report(&spec, &results, &args.out, &written)
}

/// The mean extra flight time, losses and DEP per size and method on stdout, then the files.
fn report(
    spec: &BatchSpec,
    results: &BatchResults,
    out: &std::path::Path,
    written: &[PathBuf],
) -> Result<(), CliError> {
    let summary = aggregate(spec, results).map_err(cli_error)?;
    println!("extra flight time (s), mean per scenario; losses of separation in total");
    print!("{:>6}", "UAVs");
    for m in &spec.methods {
        print!("  {m:>22}");
    }
    println!();
    for &size in &spec.sizes {
        print!("{size:>6}");
        for m in &spec.methods {
            let cell = summary
                .iter()
                .find(|a| a.key() == (size, m.as_str()))
                .map(|a: &Aggregate| {
                    let extra = a.metric("extra_time_s").and_then(|x| x.mean);
                    extra.map_or("-".to_string(), |e| {
                        // Rounding noise of `none` would print as -0.0.
                        let e = if e.abs() < 0.05 { 0.0 } else { e };
                        format!("{e:.1} s, {} LoS", a.los_sum)
                    })
                })
                .unwrap_or_else(|| "-".into());
            print!("  {cell:>22}");
        }
        println!();
    }
    println!("wrote {}", out.display());
    for p in written {
        println!("  {}", p.display());
    }
    Ok(())
}
