//! The Python exceptions of the package, carrying the messages the command line prints.
//!
//! `cacn.ScenarioError` (a `ValueError`) is a scenario or trace that cannot be read or is
//! invalid: its text is the CLI's (`file:line:column: field: message`, one line per problem),
//! and it has the attributes `file`, `line`, `column` and `field` of the first problem and
//! `problems`, every problem as a dict. Other bad arguments (an unknown method, a batch option
//! out of range) are `ValueError`s with the CLI's message; a failure that is not the input's
//! (an output folder that cannot be written) is `cacn.CacnError`.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

create_exception!(
    cacn,
    CacnError,
    PyException,
    "A failure of cacn that is not bad input: an output that cannot be written, a run that failed."
);
create_exception!(
    cacn,
    ScenarioError,
    PyValueError,
    "A scenario (or .daa trace) that cannot be read or is invalid; `file`, `line`, `column`, \
     `field` locate the first problem, `problems` lists every one."
);

/// A [`cacn::scenario::ScenarioError`] as `cacn.ScenarioError`.
pub fn scenario_error(py: Python<'_>, e: &cacn::scenario::ScenarioError) -> PyErr {
    let problems: Vec<(String, Option<usize>, Option<usize>, String)> = e
        .problems
        .iter()
        .map(|p| (p.field.clone(), p.line, p.column, p.message.clone()))
        .collect();
    located(py, e.to_string(), &e.file, &problems)
}

/// `cacn.ScenarioError` with `message`, about `file`, with its problems (field, line, column,
/// message).
pub fn located(
    py: Python<'_>,
    message: String,
    file: &str,
    problems: &[(String, Option<usize>, Option<usize>, String)],
) -> PyErr {
    let err = ScenarioError::new_err(message);
    // Setting attributes on a fresh exception instance cannot fail but for lack of memory,
    // in which case the exception still carries its message.
    let _ = (|| -> PyResult<()> {
        let value = err.value(py);
        value.setattr("file", file)?;
        let first = problems.first();
        value.setattr("field", first.map(|p| p.0.clone()))?;
        value.setattr("line", first.and_then(|p| p.1))?;
        value.setattr("column", first.and_then(|p| p.2))?;
        let list = pyo3::types::PyList::empty(py);
        for (field, line, column, message) in problems {
            let d = PyDict::new(py);
            d.set_item("field", field)?;
            d.set_item("line", *line)?;
            d.set_item("column", *column)?;
            d.set_item("message", message)?;
            list.append(d)?;
        }
        value.setattr("problems", list)?;
        Ok(())
    })();
    err
}

/// A bad argument: `ValueError` with the message.
pub fn bad_input(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
