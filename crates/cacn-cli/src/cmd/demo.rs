//! `cacn demo`: the paper's nine-UAV case study, run and written like any scenario.

use std::path::PathBuf;

use crate::cmd::run::{MethodArg, execute};
use crate::error::CliError;

/// Arguments of `cacn demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Resolution method.
    #[arg(long, default_value = "contraction")]
    pub method: MethodArg,
    /// Seed of the `random` method (default: the scenario's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output folder (default: cacn-out/case-study-METHOD).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the case study.
pub fn run(args: Args) -> Result<(), CliError> {
    let scenario = cacn::case_study::case_study();
    execute(&scenario, &args.method.0, args.seed, args.out)
}
