//! `cacn generate FAMILY`: a scenario of a standard encounter family, as a scenario file.
//!
//! The families and their defaults are those of [`cacn::generate`] (see `docs/scenarios.md`);
//! an option that the family does not have is an error, so that a typo does not give a
//! scenario other than the one asked for.

use std::path::PathBuf;

use cacn::generate::{Family, Generator};

use crate::error::CliError;

/// The most UAVs a generated scenario may hold: what a scenario may hold, so that the file
/// reads back (a guard against a mistyped count, checked before anything is allocated).
const MAX_UAVS: usize = cacn::scenario::MAX_UAVS;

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

/// The range of a numeric option: lengths within the horizontal extent of a scenario,
/// altitudes within its altitude band, speeds within its speed range, angles within a turn
/// (the goal jitter within half a turn), densities from one UAV per 1000 km² to one per
/// 100 m². What passes may still make an invalid scenario, which is then reported as such.
fn option_range(flag: &str) -> (f64, f64) {
    use cacn::scenario::{ALTITUDE_RANGE_M, MAX_HORIZONTAL_M, SPEED_RANGE_MPS};
    match flag {
        "--altitude-m" | "--altitude-min-m" | "--altitude-max-m" | "--level-m" => ALTITUDE_RANGE_M,
        "--slow-mps" | "--fast-mps" => SPEED_RANGE_MPS,
        "--angle-deg" => (-360.0, 360.0),
        "--jitter-deg" => (-180.0, 180.0),
        "--density" => (0.001, 10_000.0),
        _ => (-MAX_HORIZONTAL_M, MAX_HORIZONTAL_M),
    }
}

/// The options each family takes, by flag name.
fn accepted(family: Family) -> &'static [&'static str] {
    match family {
        Family::HeadOn => &["--distance-m", "--offset-m", "--altitude-m"],
        Family::Crossing => &["--distance-m", "--angle-deg", "--altitude-m"],
        Family::Overtake => &["--gap-m", "--slow-mps", "--fast-mps", "--altitude-m"],
        Family::ClimbThrough => &["--distance-m", "--level-m", "--climb-m"],
        Family::Circle => &["--n", "--radius-m", "--altitude-m"],
        Family::RandomCircle => &["--n", "--radius-m", "--band-m", "--goal-jitter-deg"],
        Family::RandomAirspace => &["--n", "--density", "--route-m", "--band-m"],
        Family::Streams => &[
            "--n",
            "--flows",
            "--angle-deg",
            "--spacing-m",
            "--distance-m",
            "--altitude-m",
            "--altitude-step-m",
        ],
        Family::Grid => &[
            "--n",
            "--rows",
            "--cols",
            "--spacing-m",
            "--lead-m",
            "--altitude-m",
        ],
    }
}

impl Args {
    /// The family options that were given, by flag name, with their values when numbers.
    fn given(&self) -> Vec<(&'static str, Option<f64>)> {
        let f = |name, v: Option<f64>| v.map(|v| (name, Some(v)));
        let u = |name, v: Option<usize>| v.map(|_| (name, None));
        [
            u("--n", self.n),
            f("--distance-m", self.distance_m),
            f("--offset-m", self.offset_m),
            f("--altitude-m", self.altitude_m),
            f("--angle-deg", self.angle_deg),
            f("--gap-m", self.gap_m),
            f("--slow-mps", self.slow_mps),
            f("--fast-mps", self.fast_mps),
            f("--level-m", self.level_m),
            f("--climb-m", self.climb_m),
            f("--radius-m", self.radius_m),
            // The old spellings of the band count as --band-m.
            f("--band-m", self.band_m.map(|b| b.0)),
            f("--band-m", self.altitude_min_m),
            f("--band-m", self.altitude_max_m),
            f("--goal-jitter-deg", self.jitter_deg),
            f("--density", self.density),
            f("--route-m", self.route_m),
            u("--flows", self.flows),
            f("--spacing-m", self.spacing_m),
            f("--altitude-step-m", self.altitude_step_m),
            u("--rows", self.rows),
            u("--cols", self.cols),
            f("--lead-m", self.lead_m),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// The generator: the family's defaults with the options given, each checked.
    fn generator(&self) -> Result<Generator, CliError> {
        let family: Family = self.family.parse().map_err(CliError::input)?;
        let allowed = accepted(family);
        for (flag, value) in self.given() {
            if !allowed.contains(&flag) {
                return Err(CliError::input(format!(
                    "{flag} does not apply to the {family} family (its options: {})",
                    if allowed.is_empty() {
                        "none".to_owned()
                    } else {
                        allowed.join(", ")
                    }
                )));
            }
            if let Some(v) = value {
                if !v.is_finite() {
                    return Err(CliError::input(format!(
                        "{flag} must be a finite number, got {v}"
                    )));
                }
                let (lo, hi) = option_range(flag);
                if !(lo..=hi).contains(&v) {
                    return Err(CliError::input(format!(
                        "{flag} must be within [{lo}, {hi}], got {v}"
                    )));
                }
            }
        }
        let positive = |flag: &str, v: Option<f64>| -> Result<(), CliError> {
            match v {
                Some(v) if v <= 0.0 => Err(CliError::input(format!("{flag} must be > 0, got {v}"))),
                _ => Ok(()),
            }
        };
        positive("--distance-m", self.distance_m)?;
        positive("--radius-m", self.radius_m)?;
        positive("--spacing-m", self.spacing_m)?;
        positive("--density", self.density)?;
        positive("--route-m", self.route_m)?;
        positive("--slow-mps", self.slow_mps)?;
        positive("--fast-mps", self.fast_mps)?;
        positive("--lead-m", self.lead_m)?;
        let mut g = Generator::default_for(family);
        let set = |slot: &mut f64, v: Option<f64>| {
            if let Some(v) = v {
                *slot = v;
            }
        };
        let band = |band: &mut (f64, f64)| -> Result<(), CliError> {
            if let Some(b) = self.band_m {
                *band = b;
            }
            set(&mut band.0, self.altitude_min_m);
            set(&mut band.1, self.altitude_max_m);
            if band.0 > band.1 {
                return Err(CliError::input(format!(
                    "--band-m: LOW ({}) must not exceed HIGH ({})",
                    band.0, band.1
                )));
            }
            Ok(())
        };
        let seed = self.seed.unwrap_or(1);
        match &mut g {
            Generator::HeadOn(o) => {
                set(&mut o.distance_m, self.distance_m);
                set(&mut o.offset_m, self.offset_m);
                set(&mut o.altitude_m, self.altitude_m);
            }
            Generator::Crossing(o) => {
                set(&mut o.distance_m, self.distance_m);
                set(&mut o.angle_deg, self.angle_deg);
                set(&mut o.altitude_m, self.altitude_m);
            }
            Generator::Overtake(o) => {
                set(&mut o.gap_m, self.gap_m);
                set(&mut o.slow_mps, self.slow_mps);
                set(&mut o.fast_mps, self.fast_mps);
                set(&mut o.altitude_m, self.altitude_m);
            }
            Generator::ClimbThrough(o) => {
                set(&mut o.distance_m, self.distance_m);
                set(&mut o.level_m, self.level_m);
                set(&mut o.climb_m, self.climb_m);
            }
            Generator::Circle(o) => {
                o.n = self.n.unwrap_or(o.n);
                set(&mut o.radius_m, self.radius_m);
                set(&mut o.altitude_m, self.altitude_m);
            }
            Generator::RandomCircle(o) => {
                o.n = self.n.unwrap_or(o.n);
                o.seed = seed;
                set(&mut o.radius_m, self.radius_m);
                band(&mut o.altitude_m)?;
                if let Some(j) = self.jitter_deg {
                    o.goal_jitter_rad = j.abs().to_radians();
                }
            }
            Generator::RandomAirspace(o) => {
                o.n = self.n.unwrap_or(o.n);
                o.seed = seed;
                set(&mut o.density_per_km2, self.density);
                set(&mut o.route_m, self.route_m);
                band(&mut o.altitude_m)?;
            }
            Generator::Streams(o) => {
                o.per_flow = self.n.unwrap_or(o.per_flow);
                o.flows = self.flows.unwrap_or(o.flows);
                set(&mut o.angle_deg, self.angle_deg);
                set(&mut o.spacing_m, self.spacing_m);
                set(&mut o.distance_m, self.distance_m);
                set(&mut o.altitude_m, self.altitude_m);
                set(&mut o.altitude_step_m, self.altitude_step_m);
            }
            Generator::Grid(o) => {
                if let Some(n) = self.n {
                    o.rows = n;
                    o.cols = n;
                }
                o.rows = self.rows.unwrap_or(o.rows);
                o.cols = self.cols.unwrap_or(o.cols);
                set(&mut o.spacing_m, self.spacing_m);
                set(&mut o.lead_m, self.lead_m);
                set(&mut o.altitude_m, self.altitude_m);
            }
        }
        let count = g.uav_count();
        if count == 0 || count > MAX_UAVS {
            return Err(CliError::input(format!(
                "the {family} scenario would hold {count} UAVs; give between 1 and {MAX_UAVS}"
            )));
        }
        Ok(g)
    }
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
    let generator = args.generator()?;
    let mut scenario = generator.build();
    scenario.params.seed = args.seed.unwrap_or(scenario.params.seed);
    let family = generator.family();
    let wanted = generator.uav_count();
    if scenario.uavs.len() < wanted {
        return Err(CliError::input(format!(
            "could place only {} of {wanted} UAVs at least 1.5 separations apart; \
             {}",
            scenario.uavs.len(),
            if family == Family::RandomCircle {
                "enlarge --radius-m or lower --n"
            } else {
                "lower --density or --n"
            }
        )));
    }
    let problems = scenario.validate();
    if !problems.is_empty() {
        let lines: Vec<String> = problems.iter().map(|p| format!("  {p}")).collect();
        return Err(CliError::input(format!(
            "these options make an invalid {family} scenario:\n{}",
            lines.join("\n")
        )));
    }
    crate::cmd::common::write_scenario(&scenario, args.out.as_deref())
}
