//! `cacn schema`: the JSON Schema (draft 2020-12) of scenario files, for editors.

use std::io::{self, Write};

use crate::error::CliError;

/// Arguments of `cacn schema` (none).
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Prints the schema on standard output.
pub fn run(_args: Args) -> Result<(), CliError> {
    let schema = cacn::scenario::json_schema();
    let mut text = serde_json::to_string_pretty(&schema)
        .map_err(|e| CliError::other(format!("cannot write the schema: {e}")))?;
    text.push('\n');
    let mut out = io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => {
            Err(CliError::other(format!("cannot write to stdout: {e}")))
        }
        _ => Ok(()),
    }
}
