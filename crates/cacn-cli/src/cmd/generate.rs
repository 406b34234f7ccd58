//! `cacn generate FAMILY`: a scenario of a standard encounter family, as a scenario file.
//!
//! The families, their defaults and the rules of their options are those of
//! [`cacn::generate`] (see `docs/scenarios.md`), which the Python package shares: an option
//! that the family does not have is an error, so that a typo does not give a scenario other
//! than the one asked for.

use std::path::PathBuf;

use cacn::generate::{Family, Generator, OptionError, OptionValue};

use crate::error::CliError;

/// Arguments of `cacn generate`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Families (defaults in brackets; every distance in metres, at UAV scale):
  head-on          2 UAVs on one line [--distance-m 2000 --offset-m 0 --altitude-m 100]
  crossing         2 UAVs crossing [--angle-deg 90 --distance-m 1000 --altitude-m 100]
  overtake         fast behind slow [--gap-m 200 --slow-mps 5 --fast-mps 10 --altitude-m 100]
  climb-through    climber through a level UAV [--distance-m 1000 --level-m 100 --climb-m 60]
  circle           N swap places, the super conflict [--n 8 --radius-m 1000 --altitude-m 100]
  random-circle    the paper's [--n 24 --radius-m 1000 --band-m 500,800 --goal-jitter-deg 20.05]
  random-airspace  at a density [--n 24 --density 10 (per km2) --route-m 2000 --band-m 500,800]
  streams          flows crossing [--flows 2 --n 5 (per flow) --angle-deg 90 --spacing-m 200
                   --distance-m 1000 --altitude-m 100 --altitude-step-m 0]
  grid             crossing routes [--n 4 (rows and columns) --rows --cols --spacing-m 300
                   --lead-m 500 --altitude-m 100]
--seed sets params.seed of every family and draws the random ones.")]
pub struct Args {
    /// The family: head-on, crossing, overtake, climb-through, circle, random-circle,
    /// random-airspace, streams, grid.
    pub family: String,
    /// Number of UAVs (circle, random-circle, random-airspace), UAVs per flow (streams), or
    /// rows and columns (grid).
    #[arg(long)]
    pub n: Option<usize>,
    /// Seed: draws the random families and is written as params.seed [default: 1].
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output file, TOML unless it ends in .json; `-` is standard output [default: standard
    /// output, TOML].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Distance (m): between the starts (head-on), or from each start to the crossing
    /// (crossing, climb-through, streams' leaders).
    #[arg(long = "distance-m", allow_negative_numbers = true)]
    pub distance_m: Option<f64>,
    /// Lateral offset of the second track (m) (head-on).
    #[arg(long = "offset-m", allow_negative_numbers = true)]
    pub offset_m: Option<f64>,
    /// Altitude (m) (head-on, crossing, overtake, circle, streams, grid).
    #[arg(long = "altitude-m", allow_negative_numbers = true)]
    pub altitude_m: Option<f64>,
    /// Angle between tracks (degrees) (crossing, streams).
    #[arg(long = "angle-deg", allow_negative_numbers = true)]
    pub angle_deg: Option<f64>,
    /// How far ahead the slow UAV starts (m) (overtake).
    #[arg(long = "gap-m", allow_negative_numbers = true)]
    pub gap_m: Option<f64>,
    /// Speed of the slow UAV (m/s) (overtake).
    #[arg(long = "slow-mps", allow_negative_numbers = true)]
    pub slow_mps: Option<f64>,
    /// Speed of the fast UAV (m/s) (overtake).
    #[arg(long = "fast-mps", allow_negative_numbers = true)]
    pub fast_mps: Option<f64>,
    /// Altitude of the level UAV (m) (climb-through).
    #[arg(long = "level-m", allow_negative_numbers = true)]
    pub level_m: Option<f64>,
    /// Height gained by the climber (m) (climb-through).
    #[arg(long = "climb-m", allow_negative_numbers = true)]
    pub climb_m: Option<f64>,
    /// Radius of the circle (m) (circle, random-circle).
    #[arg(long = "radius-m", allow_negative_numbers = true)]
    pub radius_m: Option<f64>,
    /// Altitude band of the starts, LOW,HIGH (m) (random-circle, random-airspace).
    #[arg(long = "band-m", value_name = "LOW,HIGH", value_parser = crate::cmd::common::parse_band,
          allow_negative_numbers = true)]
    pub band_m: Option<(f64, f64)>,
    /// Lowest altitude of the band (m): the old spelling of --band-m's LOW.
    #[arg(long = "altitude-min-m", hide = true, allow_negative_numbers = true)]
    pub altitude_min_m: Option<f64>,
    /// Highest altitude of the band (m): the old spelling of --band-m's HIGH.
    #[arg(long = "altitude-max-m", hide = true, allow_negative_numbers = true)]
    pub altitude_max_m: Option<f64>,
    /// Largest perturbation of a goal from the opposite point (degrees on the circle)
    /// (random-circle).
    #[arg(
        long = "goal-jitter-deg",
        alias = "jitter-deg",
        allow_negative_numbers = true
    )]
    pub jitter_deg: Option<f64>,
    /// Traffic density: UAVs per km² (random-airspace).
    #[arg(long, allow_negative_numbers = true)]
    pub density: Option<f64>,
    /// Length of every route (m) (random-airspace).
    #[arg(long = "route-m", allow_negative_numbers = true)]
    pub route_m: Option<f64>,
    /// Number of flows (streams).
    #[arg(long)]
    pub flows: Option<usize>,
    /// Spacing (m): along-track between UAVs of a flow (streams), between routes (grid).
    #[arg(long = "spacing-m", allow_negative_numbers = true)]
    pub spacing_m: Option<f64>,
    /// Altitude added per flow (m) (streams).
    #[arg(long = "altitude-step-m", allow_negative_numbers = true)]
    pub altitude_step_m: Option<f64>,
    /// East-bound routes (grid).
    #[arg(long)]
    pub rows: Option<usize>,
    /// North-bound routes (grid).
    #[arg(long)]
    pub cols: Option<usize>,
    /// Distance flown before the first crossing and after the last (m) (grid).
    #[arg(long = "lead-m", allow_negative_numbers = true)]
    pub lead_m: Option<f64>,
}

impl Args {
    /// The family options that were given, by their names in [`cacn::generate`] (the flag
    /// without `--`), in the order of the flags above: the library checks them in that order.
    fn given(&self) -> Vec<(&'static str, OptionValue)> {
        let f = |name, v: Option<f64>| v.map(|v| (name, OptionValue::Number(v)));
        let u = |name, v: Option<usize>| v.map(|v| (name, OptionValue::Count(v)));
        [
            u("n", self.n),
            f("distance-m", self.distance_m),
            f("offset-m", self.offset_m),
            f("altitude-m", self.altitude_m),
            f("angle-deg", self.angle_deg),
            f("gap-m", self.gap_m),
            f("slow-mps", self.slow_mps),
            f("fast-mps", self.fast_mps),
            f("level-m", self.level_m),
            f("climb-m", self.climb_m),
            f("radius-m", self.radius_m),
            self.band_m
                .map(|(lo, hi)| ("band-m", OptionValue::Band(lo, hi))),
            f("altitude-min-m", self.altitude_min_m),
            f("altitude-max-m", self.altitude_max_m),
            f("goal-jitter-deg", self.jitter_deg),
            f("density", self.density),
            f("route-m", self.route_m),
            u("flows", self.flows),
            f("spacing-m", self.spacing_m),
            f("altitude-step-m", self.altitude_step_m),
            u("rows", self.rows),
            u("cols", self.cols),
            f("lead-m", self.lead_m),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// The generator: the family's defaults with the options given, each checked.
    fn generator(&self) -> Result<Generator, CliError> {
        let family: Family = self.family.parse().map_err(CliError::input)?;
        Generator::with_options(family, &self.given()).map_err(option_error)
    }
}

/// A refused option as the command line names it.
fn option_error(e: OptionError) -> CliError {
    CliError::input(e.message(|name| format!("--{name}")))
}

impl Args {
    /// The checks of the options before any work: the family's options and the count.
    ///
    /// # Errors
    /// What [`run`] would stop with before generating.
    pub fn check(&self) -> Result<(), CliError> {
        self.generator().map(|_| ())
    }
}

/// Generates the scenario, checks it and writes it.
pub fn run(args: Args) -> Result<(), CliError> {
    let scenario = args
        .generator()?
        .generate(args.seed.unwrap_or(1))
        .map_err(option_error)?;
    crate::cmd::common::write_scenario(&scenario, args.out.as_deref())
}
