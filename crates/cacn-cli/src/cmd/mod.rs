//! One module per subcommand: its arguments and its `run`.

pub mod advise;
pub mod batch;
pub mod bench;
pub mod cn;
pub mod common;
pub mod completions;
pub mod demo;
pub mod detect;
pub mod generate;
pub mod import;
pub mod man;
pub mod plot;
pub mod run;
pub mod schema;
pub mod serve;
pub mod validate;
