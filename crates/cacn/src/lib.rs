//! # cacn: cooperative multi-UAV collision avoidance based on a complex network
//!
//! An implementation of the CACN method: UAVs in 3D flight ([`motion`]), TCAS-like traffic
//! alerts ([`detect`]), the threat network of the airspace ([`network`]), the choice of one key
//! UAV per collision space ([`select`]) and of its sense, climb or descend ([`sense`]), and the
//! resolution loop of the paper's Algorithm 1 ([`resolve`], [`sim`]), with the paper's metrics
//! ([`metrics`]). `docs/spec.md` settles what the paper leaves ambiguous; the paper's
//! equation numbers mark where each formula is implemented.

pub mod advise;
pub mod atomic;
pub mod bench;
pub mod case_study;
pub mod detect;
pub mod detect_table;
pub mod experiment;
pub mod generate;
pub mod geo;
pub mod math;
pub mod network;
pub mod output;
pub mod params;
pub mod picture;
#[cfg(feature = "plot")]
pub mod plot;
pub mod replay;
pub mod resolve;
pub mod run_folder;
pub mod scenario;
pub mod select;

pub use params::Params;
pub use scenario::{Scenario, UavSpec};
pub mod metrics;
pub mod sim;
pub mod step;
