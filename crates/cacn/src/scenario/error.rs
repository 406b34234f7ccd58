//! What can be wrong with a scenario file, each problem located by field, line and column.

use std::fmt;

/// One thing wrong with a scenario: which field, where in the file (when known), and what.
///
/// `field` is a path into the scenario such as `uav[3].speed_mps` or `params.step_s`; it is
/// empty for problems of the file as a whole (unreadable, empty, a syntax error outside any
/// key). `line` and `column` are 1-based, the column counted in characters; they are `None`
/// for problems found in a scenario built in memory, or about a value the file does not hold
/// (a default).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// Path of the offending field (`uav[3].speed_mps`), or empty.
    pub field: String,
    /// 1-based line in the file.
    pub line: Option<usize>,
    /// 1-based column (characters) in the file.
    pub column: Option<usize>,
    /// What is wrong, with the value found.
    pub message: String,
}

impl Problem {
    /// A problem without a location (the location is filled in when the scenario came from
    /// a file).
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            line: None,
            column: None,
            message: message.into(),
        }
    }

    /// The same problem located at `line`:`column` (1-based).
    #[must_use]
    pub fn at(mut self, line: usize, column: usize) -> Self {
        self.line = Some(line);
        self.column = Some(column);
        self
    }
}

/// `line:column: field: message`, leaving out what is unknown.
impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "{line}:")?;
            if let Some(column) = self.column {
                write!(f, "{column}:")?;
            }
            f.write_str(" ")?;
        }
        if !self.field.is_empty() {
            write!(f, "{}: ", self.field)?;
        }
        f.write_str(&self.message)
    }
}

/// A scenario that could not be read or is invalid: the file and every problem found.
///
/// Displayed as one line per problem, each `file:line:column: field: message`, the form
/// compilers use, so editors and terminals can jump to it. Semantic problems are all reported
/// at once; a syntax or type error stops parsing, so it comes alone.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}", render(.file, .problems))]
pub struct ScenarioError {
    /// The file as the user named it (or the `origin` given to `parse_str`).
    pub file: String,
    /// At least one problem.
    pub problems: Vec<Problem>,
}

impl ScenarioError {
    /// An error with a single problem.
    pub fn single(file: impl Into<String>, problem: Problem) -> Self {
        Self {
            file: file.into(),
            problems: vec![problem],
        }
    }
}

fn render(file: &str, problems: &[Problem]) -> String {
    let mut out = String::new();
    for (i, p) in problems.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(file);
        out.push(':');
        if p.line.is_some() {
            out.push_str(&p.to_string());
        } else {
            out.push(' ');
            out.push_str(&p.to_string());
        }
    }
    if problems.is_empty() {
        out.push_str(file);
        out.push_str(": invalid scenario");
    }
    out
}
