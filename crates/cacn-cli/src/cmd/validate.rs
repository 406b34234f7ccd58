//! `cacn validate SCENARIO`: check a scenario file and print what it holds.

use std::path::PathBuf;

use crate::error::CliError;

/// Arguments of `cacn validate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario file (.toml or .json; other names are recognised by their content).
    pub scenario: PathBuf,
}

/// Loads and validates the scenario; prints its summary and `ok`, or fails with every
/// problem found (exit code 2), one `file:line:column: field: message` per line.
pub fn run(args: Args) -> Result<(), CliError> {
    let scenario = cacn::scenario::load(&args.scenario)?;
    crate::stdout::print(&format!("{}ok\n", cacn::scenario::describe(&scenario)))
}
