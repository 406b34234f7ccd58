//! Statistics per (UAV count, method): the contents of `summary.csv` and `timing_summary.csv`.

use super::stats::{Moments, moments};
use super::{BatchResults, BatchSpec, ExperimentError, ResultRow};

/// The metrics of `results.csv` whose mean, standard deviation and 95 % confidence interval
/// `summary.csv` gives, over every run of a (size, method); `rtf_mean` is taken over the runs
/// with at least one key-node selection only (a run without one has no residual threat to
/// average, and `none` never selects).
pub const AGGREGATED: [&str; 6] = [
    "extra_time_s",
    "extra_path_m",
    "los_events",
    "conflicts",
    "maneuvers",
    "rtf_mean",
];

/// The statistics of one metric.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricStats {
    /// The metric (a column of `results.csv`).
    pub name: &'static str,
    /// Its moments over the runs.
    pub moments: Moments,
}

/// One (size, method) of `summary.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Aggregate {
    /// UAV count.
    pub size: usize,
    /// Method.
    pub method: String,
    /// Runs.
    pub runs: usize,
    /// Statistics of [`AGGREGATED`], in that order.
    pub metrics: Vec<MetricStats>,
    /// Σ rtf_sum / Σ key_node_selections: the residual threat averaged over every selection
    /// of every run (1/s); `None` without selections.
    pub rtf_pooled: Option<f64>,
    /// Σ conflicts over the runs.
    pub conflicts_sum: u64,
    /// Σ los_events over the runs.
    pub los_sum: u64,
    /// Runs with at least one loss of separation.
    pub runs_with_los: usize,
    /// Smallest min_separation_m of any run (m).
    pub min_separation_m: Option<f64>,
    /// UAVs arrived over UAVs flown, over the runs.
    pub arrived_fraction: Option<f64>,
    /// Domino effect against `none` on the same scenarios:
    /// Σ conflicts(method) / Σ conflicts(none) − 1, both sums over the same runs; `None`
    /// without a `none` method or if `none` had no conflicts.
    pub dep: Option<f64>,
    /// Intrusion prevention rate (Σ conflicts − Σ los_events) / Σ conflicts; `None` without
    /// conflicts.
    pub ipr: Option<f64>,
}

impl Aggregate {
    /// (size, method).
    pub fn key(&self) -> (usize, &str) {
        (self.size, &self.method)
    }

    /// The statistics of metric `name` of [`AGGREGATED`].
    pub fn metric(&self, name: &str) -> Option<&Moments> {
        self.metrics
            .iter()
            .find(|m| m.name == name)
            .map(|m| &m.moments)
    }
}

/// One (size, method) of `timing_summary.csv`: wall times (s).
#[derive(Debug, Clone, PartialEq)]
pub struct TimingAggregate {
    /// UAV count.
    pub size: usize,
    /// Method.
    pub method: String,
    /// compute_s over the runs.
    pub compute: Moments,
    /// Largest compute_s of a run.
    pub compute_max: Option<f64>,
    /// Mean detect_s.
    pub detect_mean: Option<f64>,
    /// Mean resolve_s.
    pub resolve_mean: Option<f64>,
}

impl TimingAggregate {
    /// (size, method).
    pub fn key(&self) -> (usize, &str) {
        (self.size, &self.method)
    }
}

/// A number from a cell, or an error naming the row and column.
fn number(
    results: &BatchResults,
    row: &ResultRow,
    name: &str,
) -> Result<Option<f64>, ExperimentError> {
    let c = results.column(name).ok_or_else(|| {
        ExperimentError::input(None, format!("results.csv has no column `{name}`"))
    })?;
    let cell = row.cells.get(c).map(String::as_str).unwrap_or("");
    if cell.is_empty() {
        return Ok(None);
    }
    cell.parse::<f64>().map(Some).map_err(|_| {
        ExperimentError::input(
            None,
            format!(
                "results.csv, size {} run {} method {}: `{name}` is `{cell}`, not a number",
                row.size, row.run, row.method
            ),
        )
    })
}

/// The rows of (size, method), in output order.
fn group<'a, T>(
    rows: &'a [T],
    key: impl Fn(&T) -> (usize, &str) + 'a,
    size: usize,
    method: &'a str,
) -> impl Iterator<Item = &'a T> + 'a {
    rows.iter().filter(move |r| key(r) == (size, method))
}

/// The statistics of every (size, method) of `spec`, sizes then methods in the spec's order,
/// computed from the cells of `results` (so a merged batch, read back from its files, gives
/// the same numbers to the bit as the batch run at once).
///
/// # Errors
/// [`ExperimentError::Input`] if a column is missing or a cell is not a number.
///
/// # Complexity
/// O(sizes · methods · rows) time.
pub fn aggregate(
    spec: &BatchSpec,
    results: &BatchResults,
) -> Result<Vec<Aggregate>, ExperimentError> {
    let mut out = Vec::new();
    for &size in &spec.sizes {
        let none_runs: Vec<&ResultRow> =
            group(&results.rows, |r| (r.size, r.method.as_str()), size, "none").collect();
        for method in &spec.methods {
            let rows: Vec<&ResultRow> =
                group(&results.rows, |r| (r.size, r.method.as_str()), size, method).collect();
            let mut metrics = Vec::new();
            for name in AGGREGATED {
                let mut values = Vec::with_capacity(rows.len());
                for row in &rows {
                    if name == "rtf_mean"
                        && number(results, row, "key_node_selections")?.unwrap_or(0.0) == 0.0
                    {
                        continue;
                    }
                    if let Some(v) = number(results, row, name)? {
                        values.push(v);
                    }
                }
                metrics.push(MetricStats {
                    name,
                    moments: moments(&values),
                });
            }
            let conflicts_sum = sum_of(results, &rows, "conflicts")?;
            let los_sum = sum_of(results, &rows, "los_events")?;
            let selections = sum_f(results, &rows, "key_node_selections")?;
            let rtf_sum = sum_f(results, &rows, "rtf_sum")?;
            let mut runs_with_los = 0;
            let mut min_sep: Option<f64> = None;
            let (mut arrived, mut flown) = (0.0, 0.0);
            for row in &rows {
                if number(results, row, "los_events")?.unwrap_or(0.0) > 0.0 {
                    runs_with_los += 1;
                }
                if let Some(d) = number(results, row, "min_separation_m")? {
                    min_sep = Some(min_sep.map_or(d, |m| m.min(d)));
                }
                arrived += number(results, row, "arrived")?.unwrap_or(0.0);
                flown += number(results, row, "uav_count")?.unwrap_or(0.0);
            }
            // DEP pairs each run with `none` on the same scenario: sum over the runs both have.
            let dep = if none_runs.is_empty() {
                None
            } else {
                let paired: Vec<&ResultRow> = rows
                    .iter()
                    .copied()
                    .filter(|r| none_runs.iter().any(|n| n.run == r.run))
                    .collect();
                let base: Vec<&ResultRow> = none_runs
                    .iter()
                    .copied()
                    .filter(|n| rows.iter().any(|r| r.run == n.run))
                    .collect();
                let (with, without) = (
                    sum_of(results, &paired, "conflicts")?,
                    sum_of(results, &base, "conflicts")?,
                );
                (without > 0).then(|| with as f64 / without as f64 - 1.0)
            };
            out.push(Aggregate {
                size,
                method: method.clone(),
                runs: rows.len(),
                metrics,
                rtf_pooled: (selections > 0.0).then(|| rtf_sum / selections),
                conflicts_sum,
                los_sum,
                runs_with_los,
                min_separation_m: min_sep,
                arrived_fraction: (flown > 0.0).then(|| arrived / flown),
                dep,
                ipr: (conflicts_sum > 0)
                    .then(|| (conflicts_sum as f64 - los_sum as f64) / conflicts_sum as f64),
            });
        }
    }
    Ok(out)
}

/// Σ of an integer column.
fn sum_of(results: &BatchResults, rows: &[&ResultRow], name: &str) -> Result<u64, ExperimentError> {
    Ok(sum_f(results, rows, name)?.round() as u64)
}

/// Σ of a column, in row order.
fn sum_f(results: &BatchResults, rows: &[&ResultRow], name: &str) -> Result<f64, ExperimentError> {
    let mut s = 0.0;
    for row in rows {
        s += number(results, row, name)?.unwrap_or(0.0);
    }
    Ok(s)
}

/// The wall-time statistics of every (size, method) of `spec`, in the order of [`aggregate`].
pub fn aggregate_timing(spec: &BatchSpec, results: &BatchResults) -> Vec<TimingAggregate> {
    let mut out = Vec::new();
    for &size in &spec.sizes {
        for method in &spec.methods {
            let rows: Vec<_> = group(
                &results.timing,
                |r| (r.size, r.method.as_str()),
                size,
                method,
            )
            .collect();
            let compute: Vec<f64> = rows.iter().map(|r| r.compute_s).collect();
            let mean = |f: fn(&super::TimingRow) -> f64| {
                (!rows.is_empty())
                    .then(|| rows.iter().map(|r| f(r)).sum::<f64>() / rows.len() as f64)
            };
            out.push(TimingAggregate {
                size,
                method: method.clone(),
                compute: moments(&compute),
                compute_max: compute.iter().copied().reduce(f64::max),
                detect_mean: mean(|r| r.detect_s),
                resolve_mean: mean(|r| r.resolve_s),
            });
        }
    }
    out
}

/// The paired difference of one metric between two methods on the same scenarios of a size.
#[derive(Debug, Clone, PartialEq)]
pub struct PairedDifference {
    /// UAV count.
    pub size: usize,
    /// The metric (a column of `results.csv`).
    pub metric: String,
    /// The method.
    pub method: String,
    /// The method it is compared with.
    pub reference: String,
    /// Moments of metric(method) − metric(reference) over the runs where both have a value.
    pub difference: Moments,
}

/// The paired differences of `metric` between `method` and `reference` per size of `spec`:
/// for each run where both have a value, metric(method) − metric(reference) on that same
/// scenario; a confidence interval that excludes 0 says the methods differ on such scenarios.
///
/// # Errors
/// [`ExperimentError::Input`] if a column is missing or a cell is not a number.
pub fn paired_difference(
    spec: &BatchSpec,
    results: &BatchResults,
    metric: &str,
    method: &str,
    reference: &str,
) -> Result<Vec<PairedDifference>, ExperimentError> {
    let mut out = Vec::new();
    for &size in &spec.sizes {
        let mut by_run: std::collections::BTreeMap<usize, (Option<f64>, Option<f64>)> =
            Default::default();
        for row in results.rows.iter().filter(|r| r.size == size) {
            if row.method == method {
                by_run.entry(row.run).or_default().0 = number(results, row, metric)?;
            } else if row.method == reference {
                by_run.entry(row.run).or_default().1 = number(results, row, metric)?;
            }
        }
        let diffs: Vec<f64> = by_run
            .values()
            .filter_map(|&(a, b)| Some(a? - b?))
            .collect();
        out.push(PairedDifference {
            size,
            metric: metric.to_string(),
            method: method.to_string(),
            reference: reference.to_string(),
            difference: moments(&diffs),
        });
    }
    Ok(out)
}

/// The paired comparisons a batch reports (`paired.csv`): extra flight time, losses of
/// separation and conflicts of every method against the first one of `--methods` (by default
/// `random`, the paper's Fig. 7 comparison), then, when both are present, extra time, RTF and
/// losses of separation of `contraction` against `degree` (Table 3 and the density claims).
/// RTF differences are over the runs where both methods selected a key node.
///
/// # Errors
/// [`ExperimentError::Input`] if a column is missing or a cell is not a number.
pub fn paired_comparisons(
    spec: &BatchSpec,
    results: &BatchResults,
) -> Result<Vec<PairedDifference>, ExperimentError> {
    let mut out = Vec::new();
    if let Some(first) = spec.methods.first() {
        for metric in ["extra_time_s", "los_events", "conflicts"] {
            for m in spec.methods.iter().skip(1) {
                out.extend(paired_difference(spec, results, metric, m, first)?);
            }
        }
    }
    let has = |m: &str| spec.methods.iter().any(|x| x == m);
    if has("contraction") && has("degree") {
        let masked = rtf_masked(results);
        for metric in ["extra_time_s", "rtf_mean", "los_events"] {
            let r = if metric == "rtf_mean" {
                &masked
            } else {
                results
            };
            out.extend(paired_difference(spec, r, metric, "contraction", "degree")?);
        }
    }
    Ok(out)
}

/// The results with the `rtf_mean` cells of runs without key-node selections emptied (a run
/// without a selection has no residual threat).
fn rtf_masked(results: &BatchResults) -> BatchResults {
    let mut r = results.clone();
    if let (Some(c), Some(k)) = (r.column("rtf_mean"), r.column("key_node_selections")) {
        for row in &mut r.rows {
            if row.cells.get(k).is_some_and(|v| v == "0") {
                row.cells[c].clear();
            }
        }
    }
    r
}
