//! `cacn import bluesky FILE.scn`: a BlueSky scenario as a cacn scenario file.
//!
//! What is read and how units convert: [`cacn::formats::bluesky`] (and `docs/scenarios.md`).

use std::path::PathBuf;

use cacn::formats::bluesky::{ImportOptions, NAUTICAL_MILE_M, import_str_with};

use crate::cmd::common::write_scenario;
use crate::error::CliError;

/// Arguments of `cacn import`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The format of the file to import.
    #[command(subcommand)]
    pub source: Source,
}

/// The formats `cacn import` reads.
#[derive(clap::Subcommand, Debug)]
pub enum Source {
    /// A BlueSky scenario (.scn): CRE, DEST, ADDWPT, ZONER, ZONEDH, DTLOOK at t = 0.
    Bluesky(BlueskyArgs),
}

/// Arguments of `cacn import bluesky`.
#[derive(clap::Args, Debug)]
pub struct BlueskyArgs {
    /// The BlueSky scenario file; `-` reads standard input.
    pub file: PathBuf,
    /// Output file, TOML unless it ends in .json; `-` is standard output [default: standard
    /// output, TOML].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Distance of the goal along the heading of an aircraft without DEST or ADDWPT
    /// (nautical miles).
    #[arg(long = "goal-distance-nm", default_value_t = 10.0)]
    pub goal_distance_nm: f64,
}

/// Imports the file and writes the scenario.
pub fn run(args: Args) -> Result<(), CliError> {
    match args.source {
        Source::Bluesky(a) => bluesky(a),
    }
}

fn bluesky(a: BlueskyArgs) -> Result<(), CliError> {
    if !(a.goal_distance_nm.is_finite() && a.goal_distance_nm > 0.0) {
        return Err(CliError::input(format!(
            "--goal-distance-nm must be a finite number > 0, got {}",
            a.goal_distance_nm
        )));
    }
    let options = ImportOptions {
        goal_distance_m: a.goal_distance_nm * NAUTICAL_MILE_M,
    };
    let stdin = a.file.as_os_str() == "-";
    let name = if stdin {
        "<stdin>".to_owned()
    } else {
        a.file.display().to_string()
    };
    // Capped at the size of a scenario file, UTF-8, `-` for standard input.
    let text = cacn::scenario::read_text(&a.file)?;
    let scenario = import_str_with(&text, &name, &options)?;
    write_scenario(&scenario, a.out.as_deref())
}
