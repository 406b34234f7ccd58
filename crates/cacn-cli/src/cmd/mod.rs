//! One module per subcommand: its arguments and its `run`.

pub mod batch;
pub mod demo;
pub mod detect;
pub mod run;
pub mod validate;
