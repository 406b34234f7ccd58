//! Flying a batch: its scenarios, every method on each, in parallel.

use std::panic::{AssertUnwindSafe, catch_unwind};

use rayon::prelude::*;

use super::table::{TIMING_KEYS, metric_cells, metric_columns};
use super::{BatchSpec, ExperimentError, Family, scenario_seed};
use crate::generate::{RandomAirspace, RandomCircle, random_airspace, random_circle};
use crate::math::Real;
use crate::metrics::Summary;
use crate::resolve::resolver_by_name;
use crate::scenario::Scenario;

/// One row of `results.csv`: one method on one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultRow {
    /// UAV count.
    pub size: usize,
    /// Run, from 1.
    pub run: usize,
    /// The scenario's seed ([`scenario_seed`]), also the resolver's.
    pub seed: u64,
    /// Method name.
    pub method: String,
    /// The cells of [`BatchResults::columns`].
    pub cells: Vec<String>,
}

/// One row of `timing.csv`: the wall times of one method on one scenario (s).
#[derive(Debug, Clone, PartialEq)]
pub struct TimingRow {
    /// UAV count.
    pub size: usize,
    /// Run, from 1.
    pub run: usize,
    /// The scenario's seed.
    pub seed: u64,
    /// Method name.
    pub method: String,
    /// Detection and resolution (s), `compute_s` of `summary.json`.
    pub compute_s: Real,
    /// Of which detection and network building (s).
    pub detect_s: Real,
    /// Of which resolution (s).
    pub resolve_s: Real,
}

/// The rows of a batch, in output order: sizes as given, then runs, then methods as given.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchResults {
    /// The metric columns, after `size,run,seed,method` ([`super::metric_columns`]).
    pub columns: Vec<String>,
    /// One row per (size, run, method).
    pub rows: Vec<ResultRow>,
    /// The wall times, one row per (size, run, method), in the same order.
    pub timing: Vec<TimingRow>,
}

impl BatchResults {
    /// The position of metric column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The value of metric `name` in `row` as a number; `None` if the column is missing or
    /// the cell empty or not a number.
    pub fn value(&self, row: &ResultRow, name: &str) -> Option<f64> {
        let c = self.column(name)?;
        row.cells.get(c)?.parse().ok()
    }
}

/// Scenario (`size`, `run`) of `spec`: the family's generator with [`scenario_seed`], the
/// spec's parameters and that seed as `params.seed`.
///
/// # Errors
/// [`ExperimentError::Generate`] if the generator placed fewer than `size` UAVs.
#[allow(clippy::needless_update)]
pub fn scenario_for(
    spec: &BatchSpec,
    size: usize,
    run: usize,
) -> Result<Scenario, ExperimentError> {
    let seed = scenario_seed(spec.seed, size, run);
    // `..Default::default()` keeps this compiling when a generator gains an option.
    let mut scenario = match &spec.family {
        Family::Circle {
            altitude_m,
            goal_jitter_rad,
            ..
        } => random_circle(&RandomCircle {
            n: size,
            radius_m: spec.family.radius_for(size, &spec.params).unwrap_or(1000.0),
            altitude_m: *altitude_m,
            goal_jitter_rad: *goal_jitter_rad,
            seed,
            ..RandomCircle::default()
        }),
        Family::Airspace {
            density_per_km2,
            route_m,
            altitude_m,
        } => random_airspace(&RandomAirspace {
            n: size,
            density_per_km2: *density_per_km2,
            route_m: *route_m,
            altitude_m: *altitude_m,
            seed,
            ..RandomAirspace::default()
        }),
    };
    if scenario.uavs.len() != size {
        return Err(ExperimentError::Generate {
            size,
            run,
            placed: scenario.uavs.len(),
        });
    }
    scenario.params = spec.params.clone();
    scenario.params.seed = seed;
    Ok(scenario)
}

/// Runs every method of `spec` on every scenario of its slice ([`BatchSpec::scenarios`]) on
/// the current rayon thread pool, calling `on_done` after each run (from the worker thread,
/// in no particular order: for a progress bar).
///
/// The result is in output order and does not depend on the number of threads: each run is
/// deterministic and the rows are collected in job order.
///
/// # Errors
/// [`ExperimentError::Input`] for an invalid spec, [`ExperimentError::Generate`] if a
/// scenario cannot be generated, [`ExperimentError::Run`] naming the run if one panics.
///
/// # Complexity
/// (number of scenarios) × (methods) simulations, spread over the pool's threads.
pub fn run_batch(
    spec: &BatchSpec,
    on_done: &(dyn Fn(&ResultRow) + Sync),
) -> Result<BatchResults, ExperimentError> {
    spec.validate()
        .map_err(|m| ExperimentError::input(None, m))?;
    let scenarios: Vec<(usize, usize, Scenario)> = spec
        .scenarios()
        .into_par_iter()
        .map(|(_, size, run)| scenario_for(spec, size, run).map(|s| (size, run, s)))
        .collect::<Result<_, _>>()?;
    let jobs: Vec<(usize, usize)> = (0..scenarios.len())
        .flat_map(|s| (0..spec.methods.len()).map(move |m| (s, m)))
        .collect();
    let done: Vec<(ResultRow, TimingRow)> = jobs
        .into_par_iter()
        .map(|(s, m)| {
            let (size, run, scenario) = &scenarios[s];
            let method = &spec.methods[m];
            let seed = scenario.params.seed;
            let summary = fly(scenario, method, seed).map_err(|message| {
                ExperimentError::Run(format!(
                    "{method} on the scenario of {size} UAVs, run {run} (seed {seed}) failed: {message}"
                ))
            })?;
            let row = ResultRow {
                size: *size,
                run: *run,
                seed,
                method: method.clone(),
                cells: metric_cells(&summary),
            };
            on_done(&row);
            let timing = TimingRow {
                size: *size,
                run: *run,
                seed,
                method: method.clone(),
                compute_s: summary.compute_s,
                detect_s: summary.detect_s,
                resolve_s: summary.resolve_s,
            };
            Ok((row, timing))
        })
        .collect::<Result<_, ExperimentError>>()?;
    let (rows, timing) = done.into_iter().unzip();
    debug_assert_eq!(TIMING_KEYS.len(), 3);
    Ok(BatchResults {
        columns: metric_columns(),
        rows,
        timing,
    })
}

/// One run; a panic inside the simulation becomes an error naming it.
fn fly(scenario: &Scenario, method: &str, seed: u64) -> Result<Summary, String> {
    let mut resolver = resolver_by_name(method, seed).map_err(|e| e.to_string())?;
    catch_unwind(AssertUnwindSafe(|| {
        crate::sim::run(scenario, resolver.as_mut()).summary
    }))
    .map_err(|p| {
        p.downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "panicked".into())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenarios_are_shared_by_methods_and_sized_right() {
        let spec = BatchSpec {
            sizes: vec![120],
            runs: 1,
            ..BatchSpec::default()
        };
        let s = scenario_for(&spec, 120, 1).unwrap();
        assert_eq!(s.uavs.len(), 120);
        assert_eq!(s, scenario_for(&spec, 120, 1).unwrap());
        assert_eq!(s.params.seed, scenario_seed(1, 120, 1));
        let r = (s.uavs[0].start.x.powi(2) + s.uavs[0].start.y.powi(2)).sqrt();
        assert!(
            (r - 120.0 * 52.5 / std::f64::consts::PI).abs() < 1e-6,
            "{r}"
        );
    }

    #[test]
    fn shards_partition_the_scenarios() {
        let spec = BatchSpec {
            sizes: vec![4, 6, 8],
            runs: 5,
            ..BatchSpec::default()
        };
        let all: Vec<_> = spec.scenarios();
        assert_eq!(all.len(), 15);
        let mut union = Vec::new();
        for k in 1..=4 {
            let shard = BatchSpec {
                shard: Some(super::super::Shard { k, n: 4 }),
                ..spec.clone()
            };
            union.extend(shard.scenarios());
        }
        union.sort();
        assert_eq!(union, all);
    }
}
