//! `cacn demo`: the paper's nine-UAV case study, run and written like any scenario.

use std::path::PathBuf;

use cacn::output::Provenance;

use crate::cmd::common::{MethodArg, OutputArgs, method_values};
use crate::cmd::run::execute;
use crate::error::CliError;

/// Arguments of `cacn demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Resolution method.
    #[arg(long, default_value = "contraction", value_parser = method_values())]
    pub method: MethodArg,
    /// Seed of the `random` method (default: the scenario's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output folder (default: cacn-out/case-study-METHOD).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Rules of the CN resolver.
    #[command(flatten)]
    pub cn: crate::cmd::cn::CnArgs,
}

/// Runs the case study. Its `scenario_sha256` is the hash of the scenario written as TOML
/// (`to_toml_string`), the bytes a file of it would hold.
pub fn run(args: Args) -> Result<(), CliError> {
    let mut scenario = cacn::case_study::case_study();
    scenario.params.cn = args.cn.apply(scenario.params.cn);
    let toml = cacn::scenario::to_toml_string(&scenario)
        .map_err(|e| CliError::other(format!("built-in case study: {e}")))?;
    let provenance = Provenance::of_bytes(toml.as_bytes());
    execute(
        &scenario,
        &provenance,
        &args.method.0,
        args.seed,
        args.out,
        &args.output,
    )
}
