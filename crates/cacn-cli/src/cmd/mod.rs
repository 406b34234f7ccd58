//! One module per subcommand: its arguments and its `run`.

pub mod batch;
pub mod bench;
pub mod demo;
pub mod detect;
pub mod generate;
pub mod import;
pub mod run;
pub mod schema;
pub mod validate;
