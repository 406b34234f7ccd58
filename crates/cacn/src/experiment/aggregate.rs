//! Statistics per (UAV count, method): the contents of `summary.csv`, `paired.csv` and
//! `timing_summary.csv`, computed in two streaming passes over the rows (sums, then squared
//! deviations from the means), so that memory does not grow with the number of runs and the
//! numbers are those of the two-pass formulas of [`super::stats::moments`] to the bit.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::stats::{Moments, MomentsAccumulator, clopper_pearson};
use super::{BatchResults, BatchSpec, ExperimentError, TimingRow};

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

/// The metrics of the robustness curves: their moments per (sweep combination, method) over
/// every run of every size.
pub const CURVE_METRICS: [&str; 3] = ["los_events", "min_separation_m", "extra_time_s"];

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
    /// The sweep combination (0 without a sweep) and its values, one per swept key.
    pub point: usize,
    /// `(key, value)` of each swept key at [`Self::point`]; empty without a sweep.
    pub sweep: Vec<(String, f64)>,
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
    /// Clopper-Pearson 95 % interval of [`Self::ipr`], each conflict a trial that a loss of
    /// separation does or does not follow; `None` without conflicts or with more losses than
    /// conflicts (then IPR is not a proportion).
    pub ipr_ci95: Option<(f64, f64)>,
    /// Probability of a loss of separation per run: runs_with_los / runs.
    pub los_rate: Option<f64>,
    /// Its Clopper-Pearson 95 % interval (exact for rare events: 0 runs of 100 gives
    /// [0, 0.036]).
    pub los_rate_ci95: Option<(f64, f64)>,
}

impl Aggregate {
    /// (size, method).
    pub fn key(&self) -> (usize, &str) {
        (self.size, &self.method)
    }

    /// (size, sweep combination, method).
    pub fn key_at(&self) -> (usize, usize, &str) {
        (self.size, self.point, &self.method)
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
    /// The sweep combination (0 without a sweep).
    pub point: usize,
    /// `(key, value)` of each swept key at [`Self::point`].
    pub sweep: Vec<(String, f64)>,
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

    /// (size, sweep combination, method).
    pub fn key_at(&self) -> (usize, usize, &str) {
        (self.size, self.point, &self.method)
    }
}

/// The paired difference of one metric between two methods on the same scenarios of a size.
#[derive(Debug, Clone, PartialEq)]
pub struct PairedDifference {
    /// UAV count.
    pub size: usize,
    /// `(key, value)` of each swept key of the combination compared at; empty without a sweep.
    pub sweep: Vec<(String, f64)>,
    /// The metric (a column of `results.csv`).
    pub metric: String,
    /// The method.
    pub method: String,
    /// The method it is compared with.
    pub reference: String,
    /// Moments of metric(method) − metric(reference) over the runs where both have a value.
    pub difference: Moments,
}

/// The cells of one row, wherever they are held.
#[derive(Clone, Copy)]
pub(crate) enum Cells<'a> {
    /// The metric cells of a [`super::ResultRow`].
    Strings(&'a [String]),
    /// A record of `results.csv`: its key columns, then the metric cells.
    Record(&'a csv::StringRecord),
}

impl<'a> Cells<'a> {
    /// Metric cell `c` (empty if missing).
    fn get(self, c: usize) -> &'a str {
        match self {
            Self::Strings(s) => s.get(c).map(String::as_str).unwrap_or(""),
            Self::Record(r) => r.get(c + super::table::KEYS.len()).unwrap_or(""),
        }
    }
}

/// One row of `results.csv` as the statistics see it.
#[derive(Clone, Copy)]
pub(crate) struct RowRef<'a> {
    pub size: usize,
    pub run: usize,
    pub method: &'a str,
    /// The sweep combination (0 without a sweep).
    pub point: usize,
    pub cells: Cells<'a>,
}

/// Rows that can be read, in output order, as many times as needed.
pub(crate) trait RowSource {
    /// The metric columns.
    fn columns(&self) -> &[String];
    /// Calls `f` on every row in order.
    fn each(
        &self,
        f: &mut dyn FnMut(RowRef<'_>) -> Result<(), ExperimentError>,
    ) -> Result<(), ExperimentError>;
    /// Calls `f` on every row of the wall times in order.
    fn each_timing(
        &self,
        f: &mut dyn FnMut(&TimingRow) -> Result<(), ExperimentError>,
    ) -> Result<(), ExperimentError>;
}

impl RowSource for BatchResults {
    fn columns(&self) -> &[String] {
        &self.columns
    }
    fn each(
        &self,
        f: &mut dyn FnMut(RowRef<'_>) -> Result<(), ExperimentError>,
    ) -> Result<(), ExperimentError> {
        for r in &self.rows {
            f(RowRef {
                size: r.size,
                run: r.run,
                method: &r.method,
                point: r.point,
                cells: Cells::Strings(&r.cells),
            })?;
        }
        Ok(())
    }
    fn each_timing(
        &self,
        f: &mut dyn FnMut(&TimingRow) -> Result<(), ExperimentError>,
    ) -> Result<(), ExperimentError> {
        self.timing.iter().try_for_each(f)
    }
}

/// The columns the statistics read, by position.
struct Needed {
    aggregated: [usize; AGGREGATED.len()],
    selections: usize,
    conflicts: usize,
    los: usize,
    rtf_sum: usize,
    rtf_mean: usize,
    min_sep: usize,
    arrived: usize,
    flown: usize,
    extra_time: usize,
}

impl Needed {
    fn of(columns: &[String]) -> Result<Self, ExperimentError> {
        let at = |name: &str| {
            columns.iter().position(|c| c == name).ok_or_else(|| {
                ExperimentError::input(None, format!("results.csv has no column `{name}`"))
            })
        };
        let mut aggregated = [0; AGGREGATED.len()];
        for (slot, name) in aggregated.iter_mut().zip(AGGREGATED) {
            *slot = at(name)?;
        }
        Ok(Self {
            aggregated,
            selections: at("key_node_selections")?,
            conflicts: at("conflicts")?,
            los: at("los_events")?,
            rtf_sum: at("rtf_sum")?,
            rtf_mean: at("rtf_mean")?,
            min_sep: at("min_separation_m")?,
            arrived: at("arrived")?,
            flown: at("uav_count")?,
            extra_time: at("extra_time_s")?,
        })
    }
}

/// A number from a cell (`None` if empty), or an error naming the row and column.
fn number(row: &RowRef<'_>, columns: &[String], c: usize) -> Result<Option<f64>, ExperimentError> {
    let cell = row.cells.get(c);
    if cell.is_empty() {
        return Ok(None);
    }
    cell.parse::<f64>().map(Some).map_err(|_| {
        ExperimentError::input(
            None,
            format!(
                "results.csv, size {} run {} method {}: `{}` is `{cell}`, not a number",
                row.size, row.run, row.method, columns[c]
            ),
        )
    })
}

/// The most values per (size, method) kept for the box plot: above, a uniform random sample of
/// that many (reservoir sampling from a fixed seed, so the same rows give the same sample),
/// which keeps memory bounded whatever the number of runs.
pub const BOX_SAMPLE: usize = 20_000;

/// A uniform sample of at most [`BOX_SAMPLE`] values of a stream (Vitter's algorithm R).
struct Reservoir {
    seen: u64,
    values: Vec<f64>,
    rng: ChaCha8Rng,
}

impl Reservoir {
    fn new(group: usize) -> Self {
        Self {
            seen: 0,
            values: Vec::new(),
            rng: ChaCha8Rng::seed_from_u64(0x6361_636e_0000_0000 ^ group as u64),
        }
    }

    fn push(&mut self, x: f64) {
        if self.values.len() < BOX_SAMPLE {
            self.values.push(x);
        } else {
            let j = self.rng.random_range(0..=self.seen);
            if (j as usize) < BOX_SAMPLE {
                self.values[j as usize] = x;
            }
        }
        self.seen += 1;
    }
}

/// The running sums of one (size, method).
struct Group {
    runs: usize,
    metrics: [MomentsAccumulator; AGGREGATED.len()],
    conflicts: f64,
    los: f64,
    selections: f64,
    rtf_sum: f64,
    runs_with_los: usize,
    min_sep: Option<f64>,
    arrived: f64,
    flown: f64,
    sample: Reservoir,
}

/// Metrics compared between methods on the same scenario (slots of [`Scenario::values`]).
const PAIRED_METRICS: [&str; 4] = ["extra_time_s", "los_events", "conflicts", "rtf_mean"];

/// One comparison of `paired.csv`: a metric (slot of [`PAIRED_METRICS`]), a method and the
/// method it is compared with (positions in the spec).
struct Comparison {
    slot: usize,
    method: usize,
    reference: usize,
    /// The sweep combination both methods flew.
    point: usize,
    /// One accumulator per size.
    sizes: Vec<MomentsAccumulator>,
}

/// The comparisons of `paired.csv`: extra flight time, losses of separation and conflicts of
/// every method against the first one of `--methods` (by default `random`, the paper's Fig. 7
/// comparison), then, when both are present, extra time, RTF and losses of separation of
/// `contraction` against `degree` (Table 3 and the density claims). RTF differences are over
/// the runs where both methods selected a key node.
fn comparisons(spec: &BatchSpec) -> Vec<Comparison> {
    let mut out = Vec::new();
    for point in 0..spec.points() {
        let new = |slot, method, reference| Comparison {
            slot,
            method,
            reference,
            point,
            sizes: vec![MomentsAccumulator::default(); spec.sizes.len()],
        };
        if !spec.methods.is_empty() {
            for slot in [0, 1, 2] {
                for m in 1..spec.methods.len() {
                    out.push(new(slot, m, 0));
                }
            }
        }
        let pos = |m: &str| spec.methods.iter().position(|x| x == m);
        if let (Some(c), Some(d)) = (pos("contraction"), pos("degree")) {
            for slot in [0, 3, 1] {
                out.push(new(slot, c, d));
            }
        }
    }
    out
}

/// `(key, value)` of each swept key at combination `p`.
fn sweep_of(spec: &BatchSpec, p: usize) -> Vec<(String, f64)> {
    spec.sweep
        .iter()
        .map(|s| s.key.clone())
        .zip(super::sweep::values_at(&spec.sweep, p))
        .collect()
}

/// The statistics of a batch, accumulated over two passes of its rows.
struct Accumulator<'s> {
    spec: &'s BatchSpec,
    columns: &'s [String],
    need: Needed,
    groups: Vec<Group>,
    comparisons: Vec<Comparison>,
    /// The scenario being read (size position, run) and the paired metrics of each method.
    scenario: Option<(usize, usize)>,
    values: Vec<Option<[Option<f64>; 4]>>,
    /// [`CURVE_METRICS`] per variant (sweep combination, method), over every size.
    curves: Vec<[MomentsAccumulator; CURVE_METRICS.len()]>,
    second: bool,
}

impl<'s> Accumulator<'s> {
    fn new(spec: &'s BatchSpec, columns: &'s [String]) -> Result<Self, ExperimentError> {
        let groups = (0..spec.sizes.len() * spec.variants() as usize)
            .map(|g| Group {
                runs: 0,
                metrics: Default::default(),
                conflicts: 0.0,
                los: 0.0,
                selections: 0.0,
                rtf_sum: 0.0,
                runs_with_los: 0,
                min_sep: None,
                arrived: 0.0,
                flown: 0.0,
                sample: Reservoir::new(g),
            })
            .collect();
        Ok(Self {
            spec,
            columns,
            need: Needed::of(columns)?,
            groups,
            comparisons: comparisons(spec),
            scenario: None,
            values: vec![None; spec.variants() as usize],
            curves: vec![Default::default(); spec.variants() as usize],
            second: false,
        })
    }

    fn add(&mut self, row: RowRef<'_>) -> Result<(), ExperimentError> {
        let unknown = || {
            ExperimentError::input(
                None,
                format!(
                    "results.csv: size {} method {} is not of the batch",
                    row.size, row.method
                ),
            )
        };
        let s = self
            .spec
            .sizes
            .iter()
            .position(|&x| x == row.size)
            .ok_or_else(unknown)?;
        let m = self
            .spec
            .methods
            .iter()
            .position(|x| x == row.method)
            .ok_or_else(unknown)?;
        if self.scenario != Some((s, row.run)) {
            self.end_scenario();
            self.scenario = Some((s, row.run));
        }
        let (columns, need) = (self.columns, &self.need);
        let num = |c: usize| number(&row, columns, c);
        let selections = num(need.selections)?;
        // Groups and paired values by variant: sweep combination, then method.
        let m = row.point * self.spec.methods.len() + m;
        let group = &mut self.groups[s * self.spec.variants() as usize + m];
        let curve = &mut self.curves[m];
        for (acc, c) in curve
            .iter_mut()
            .zip([need.los, need.min_sep, need.extra_time])
        {
            if let Some(v) = num(c)? {
                if self.second {
                    acc.second(v);
                } else {
                    acc.first(v);
                }
            }
        }
        for (k, name) in AGGREGATED.iter().enumerate() {
            if *name == "rtf_mean" && selections.unwrap_or(0.0) == 0.0 {
                continue;
            }
            if let Some(v) = num(need.aggregated[k])? {
                if self.second {
                    group.metrics[k].second(v);
                } else {
                    group.metrics[k].first(v);
                }
            }
        }
        // The paired metrics; RTF only where a key node was selected.
        let rtf = if row.cells.get(need.selections) == "0" {
            None
        } else {
            num(need.rtf_mean)?
        };
        self.values[m] = Some([
            num(need.extra_time)?,
            num(need.los)?,
            num(need.conflicts)?,
            rtf,
        ]);
        if self.second {
            return Ok(());
        }
        let los = num(need.los)?.unwrap_or(0.0);
        group.runs += 1;
        group.conflicts += num(need.conflicts)?.unwrap_or(0.0);
        group.los += los;
        group.selections += selections.unwrap_or(0.0);
        group.rtf_sum += num(need.rtf_sum)?.unwrap_or(0.0);
        if los > 0.0 {
            group.runs_with_los += 1;
        }
        if let Some(d) = num(need.min_sep)? {
            group.min_sep = Some(group.min_sep.map_or(d, |x| x.min(d)));
        }
        group.arrived += num(need.arrived)?.unwrap_or(0.0);
        group.flown += num(need.flown)?.unwrap_or(0.0);
        if let Ok(v) = row.cells.get(need.extra_time).parse::<f64>() {
            group.sample.push(v);
        }
        Ok(())
    }

    /// Adds the paired differences of the scenario just read.
    fn end_scenario(&mut self) {
        let Some((s, _)) = self.scenario.take() else {
            return;
        };
        let n_methods = self.spec.methods.len();
        for c in &mut self.comparisons {
            let at = |m: usize| c.point * n_methods + m;
            let pair = self.values[at(c.method)].zip(self.values[at(c.reference)]);
            if let Some((a, b)) = pair
                && let (Some(a), Some(b)) = (a[c.slot], b[c.slot])
            {
                if self.second {
                    c.sizes[s].second(a - b);
                } else {
                    c.sizes[s].first(a - b);
                }
            }
        }
        self.values.iter_mut().for_each(|v| *v = None);
    }

    fn start_second(&mut self) {
        self.end_scenario();
        self.second = true;
        for g in &mut self.groups {
            g.metrics
                .iter_mut()
                .for_each(MomentsAccumulator::start_second);
        }
        for c in &mut self.comparisons {
            c.sizes
                .iter_mut()
                .for_each(MomentsAccumulator::start_second);
        }
        for c in &mut self.curves {
            c.iter_mut().for_each(MomentsAccumulator::start_second);
        }
    }
}

/// Everything a batch folder reports: `summary.csv`, `paired.csv`, `timing_summary.csv` and
/// the values of the box plot.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Analysis {
    pub summary: Vec<Aggregate>,
    pub paired: Vec<PairedDifference>,
    pub timing: Vec<TimingAggregate>,
    /// extra_time_s per (size, method), sizes then methods: every value up to
    /// [`BOX_SAMPLE`], a uniform sample of that many above.
    pub boxes: Vec<Vec<f64>>,
    /// [`CURVE_METRICS`] per (sweep combination, method), combinations then methods, over
    /// every run of every size.
    pub curves: Vec<[Moments; CURVE_METRICS.len()]>,
}

/// The statistics of every (size, method) of `spec` from `rows`, read twice.
///
/// # Errors
/// [`ExperimentError::Input`] if a column is missing, a cell is not a number, or a row is
/// not of the batch; any error of reading the rows.
///
/// # Complexity
/// O(rows) time; O(sizes · methods · [`BOX_SAMPLE`]) memory at most.
pub(crate) fn analyse(spec: &BatchSpec, rows: &dyn RowSource) -> Result<Analysis, ExperimentError> {
    let mut acc = Accumulator::new(spec, rows.columns())?;
    rows.each(&mut |r| acc.add(r))?;
    acc.start_second();
    rows.each(&mut |r| acc.add(r))?;
    acc.end_scenario();

    let n_methods = spec.methods.len();
    let n_variants = spec.variants() as usize;
    let mut summary = Vec::with_capacity(acc.groups.len());
    let mut boxes = Vec::with_capacity(acc.groups.len());
    for (g, group) in acc.groups.into_iter().enumerate() {
        // `none` of the same size and sweep combination.
        let point_start = g - g % n_variants + (g % n_variants) / n_methods * n_methods;
        let none = spec
            .methods
            .iter()
            .position(|x| x == "none")
            .map(|n| point_start + n);
        summary.push((g, none, group));
    }
    // DEP needs the conflicts of `none` on the same size; every method flew every scenario.
    let none_conflicts: Vec<Option<u64>> = summary
        .iter()
        .map(|(_, none, _)| none.map(|n| summary[n].2.conflicts.round() as u64))
        .collect();
    let summary: Vec<Aggregate> = summary
        .into_iter()
        .zip(none_conflicts)
        .map(|((g, _, group), none)| {
            let (s, v) = (g / n_variants, g % n_variants);
            let (point, m) = (v / n_methods, v % n_methods);
            let conflicts_sum = group.conflicts.round() as u64;
            let los_sum = group.los.round() as u64;
            boxes.push(group.sample.values);
            Aggregate {
                size: spec.sizes[s],
                method: spec.methods[m].clone(),
                point,
                sweep: sweep_of(spec, point),
                runs: group.runs,
                metrics: AGGREGATED
                    .iter()
                    .zip(&group.metrics)
                    .map(|(name, acc)| MetricStats {
                        name,
                        moments: acc.moments(),
                    })
                    .collect(),
                rtf_pooled: (group.selections > 0.0).then(|| group.rtf_sum / group.selections),
                conflicts_sum,
                los_sum,
                runs_with_los: group.runs_with_los,
                min_separation_m: group.min_sep,
                arrived_fraction: (group.flown > 0.0).then(|| group.arrived / group.flown),
                dep: none.and_then(|without| {
                    (without > 0).then(|| conflicts_sum as f64 / without as f64 - 1.0)
                }),
                ipr: (conflicts_sum > 0)
                    .then(|| (conflicts_sum as f64 - los_sum as f64) / conflicts_sum as f64),
                ipr_ci95: conflicts_sum
                    .checked_sub(los_sum)
                    .and_then(|kept| clopper_pearson(kept, conflicts_sum)),
                los_rate: (group.runs > 0).then(|| group.runs_with_los as f64 / group.runs as f64),
                los_rate_ci95: clopper_pearson(group.runs_with_los as u64, group.runs as u64),
            }
        })
        .collect();
    let mut paired = Vec::new();
    for c in &acc.comparisons {
        for (s, diff) in c.sizes.iter().enumerate() {
            paired.push(PairedDifference {
                size: spec.sizes[s],
                sweep: sweep_of(spec, c.point),
                metric: PAIRED_METRICS[c.slot].to_string(),
                method: spec.methods[c.method].clone(),
                reference: spec.methods[c.reference].clone(),
                difference: diff.moments(),
            });
        }
    }
    let timing = analyse_timing(spec, rows)?;
    let curves = acc
        .curves
        .iter()
        .map(|c| [c[0].moments(), c[1].moments(), c[2].moments()])
        .collect();
    Ok(Analysis {
        summary,
        paired,
        timing,
        boxes,
        curves,
    })
}

/// The running sums of the wall times of one (size, method).
#[derive(Default, Clone)]
struct TimingGroup {
    compute: MomentsAccumulator,
    max: Option<f64>,
    detect: f64,
    resolve: f64,
    n: usize,
}

fn analyse_timing(
    spec: &BatchSpec,
    rows: &dyn RowSource,
) -> Result<Vec<TimingAggregate>, ExperimentError> {
    let n_methods = spec.methods.len();
    let n_variants = spec.variants() as usize;
    let mut groups = vec![
        TimingGroup {
            detect: -0.0,
            resolve: -0.0,
            ..TimingGroup::default()
        };
        spec.sizes.len() * n_variants
    ];
    let position = |r: &TimingRow| -> Result<usize, ExperimentError> {
        let s = spec.sizes.iter().position(|&x| x == r.size);
        let m = spec.methods.iter().position(|x| *x == r.method);
        s.zip(m)
            .map(|(s, m)| s * n_variants + r.point * n_methods + m)
            .ok_or_else(|| {
                ExperimentError::input(
                    None,
                    format!(
                        "timing.csv: size {} method {} is not of the batch",
                        r.size, r.method
                    ),
                )
            })
    };
    rows.each_timing(&mut |r| {
        let g = &mut groups[position(r)?];
        g.compute.first(r.compute_s);
        g.max = Some(g.max.map_or(r.compute_s, |m: f64| m.max(r.compute_s)));
        g.detect += r.detect_s;
        g.resolve += r.resolve_s;
        g.n += 1;
        Ok(())
    })?;
    groups.iter_mut().for_each(|g| g.compute.start_second());
    rows.each_timing(&mut |r| {
        groups[position(r)?].compute.second(r.compute_s);
        Ok(())
    })?;
    Ok(groups
        .into_iter()
        .enumerate()
        .map(|(g, t)| TimingAggregate {
            size: spec.sizes[g / n_variants],
            method: spec.methods[g % n_methods].clone(),
            point: (g % n_variants) / n_methods,
            sweep: sweep_of(spec, (g % n_variants) / n_methods),
            compute: t.compute.moments(),
            compute_max: t.max,
            detect_mean: (t.n > 0).then(|| t.detect / t.n as f64),
            resolve_mean: (t.n > 0).then(|| t.resolve / t.n as f64),
        })
        .collect())
}

/// The statistics of every (size, method) of `spec`, sizes then methods in the spec's order,
/// computed from the cells of `results` (so a merged batch, read back from its files, gives
/// the same numbers to the bit as the batch run at once).
///
/// # Errors
/// [`ExperimentError::Input`] if a column is missing or a cell is not a number.
///
/// # Complexity
/// O(rows) time.
pub fn aggregate(
    spec: &BatchSpec,
    results: &BatchResults,
) -> Result<Vec<Aggregate>, ExperimentError> {
    Ok(analyse(spec, results)?.summary)
}

/// The wall-time statistics of every (size, method) of `spec`, in the order of [`aggregate`].
///
/// # Errors
/// [`ExperimentError::Input`] if a row is of a size or method not in `spec`.
pub fn aggregate_timing(
    spec: &BatchSpec,
    results: &BatchResults,
) -> Result<Vec<TimingAggregate>, ExperimentError> {
    analyse_timing(spec, results)
}
