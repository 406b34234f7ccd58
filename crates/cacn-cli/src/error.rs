//! Errors of the command line and their exit codes (README: 0 success, 2 bad input,
//! 1 any other failure).

use std::fmt;

/// A failure to report on stderr, with the process exit code.
#[derive(Debug)]
pub struct CliError {
    /// 2 for bad input (usage, unreadable or invalid scenario), 1 otherwise.
    pub code: i32,
    /// The message, naming the file, the field and the line where there is one.
    pub message: String,
}

impl CliError {
    /// Bad input: exit code 2.
    pub fn input(message: impl Into<String>) -> Self {
        Self {
            code: 2,
            message: message.into(),
        }
    }

    /// Any other failure: exit code 1.
    pub fn other(message: impl Into<String>) -> Self {
        Self {
            code: 1,
            message: message.into(),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// Writing output failed: name the path.
pub fn io_error(path: &std::path::Path, e: std::io::Error) -> CliError {
    CliError::other(format!("cannot write {}: {e}", path.display()))
}

/// An invalid or unreadable scenario file is bad input (exit 2); the message names the file,
/// the field and the line.
impl From<cacn::scenario::ScenarioError> for CliError {
    fn from(e: cacn::scenario::ScenarioError) -> Self {
        Self::input(e.to_string())
    }
}

/// An unreadable run folder is bad input (exit 2), named with its file and line.
impl From<cacn::run_folder::ReadError> for CliError {
    fn from(e: cacn::run_folder::ReadError) -> Self {
        Self::input(e.to_string())
    }
}

/// A batch's bad input (arguments, folders, generation) exits 2, any other failure (writing
/// the folder) 1.
impl From<cacn::experiment::ExperimentError> for CliError {
    fn from(e: cacn::experiment::ExperimentError) -> Self {
        use cacn::experiment::ExperimentError;
        match e {
            ExperimentError::Input { .. } | ExperimentError::Generate { .. } => {
                Self::input(e.to_string())
            }
            _ => Self::other(e.to_string()),
        }
    }
}
