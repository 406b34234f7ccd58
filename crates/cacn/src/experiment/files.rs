//! The files of a batch folder: writing them, reading them back, merging shards.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::aggregate::{
    AGGREGATED, Aggregate, PairedDifference, TimingAggregate, aggregate, aggregate_timing,
    paired_comparisons,
};
use super::stats::Moments;
use super::table::{number, opt_number, parse_csv, push_record};
use super::{
    BatchResults, BatchSpec, ExperimentError, Family, ResultRow, TimingRow, scenario_seed,
};

/// One row per (size, run, method): `size,run,seed,method`, then [`super::metric_columns`].
pub const RESULTS_FILE: &str = "results.csv";
/// Statistics per (size, method) ([`aggregate`]).
pub const SUMMARY_FILE: &str = "summary.csv";
/// Paired differences between methods on the same scenarios ([`paired_comparisons`]).
pub const PAIRED_FILE: &str = "paired.csv";
/// The summary as markdown tables.
pub const SUMMARY_MD_FILE: &str = "summary.md";
/// Wall times per run: `size,run,seed,method,compute_s,detect_s,resolve_s`.
pub const TIMING_FILE: &str = "timing.csv";
/// Wall-time statistics per (size, method).
pub const TIMING_SUMMARY_FILE: &str = "timing_summary.csv";
/// The wall-time statistics as a markdown table.
pub const TIMING_MD_FILE: &str = "timing.md";
/// The [`BatchSpec`], for [`merge`].
pub const BATCH_FILE: &str = "batch.json";
/// The plots, when the `plot` feature is on; `compute.svg` shows wall times.
pub const PLOT_FILES: [&str; 5] = [
    "extra_time.svg",
    "conflicts.svg",
    "los.svg",
    "compute.svg",
    "extra_time_box.svg",
];

/// The key columns of `results.csv` and `timing.csv`.
const KEYS: [&str; 4] = ["size", "run", "seed", "method"];
/// The wall-time columns of `timing.csv`.
const TIMES: [&str; 3] = super::table::TIMING_KEYS;

fn write(
    dir: &Path,
    name: &str,
    text: &str,
    written: &mut Vec<PathBuf>,
) -> Result<(), ExperimentError> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|source| ExperimentError::Output {
        path: path.clone(),
        source,
    })?;
    written.push(path);
    Ok(())
}

/// Writes the batch folder `dir` (created if missing): every file named in this module, from
/// `spec` and `results`, and returns the paths written.
///
/// Every file but `timing.csv`, `timing_summary.csv`, `timing.md` and `compute.svg` depends
/// only on `spec` and the runs' deterministic metrics: the same batch gives the same bytes on
/// any number of threads, in shards or at once.
///
/// # Errors
/// [`ExperimentError::Output`] if a file cannot be written, [`ExperimentError::Input`] if a
/// cell of `results` is not a number where one is needed, [`ExperimentError::Plot`] if a plot
/// fails.
pub fn write_batch(
    dir: &Path,
    spec: &BatchSpec,
    results: &BatchResults,
) -> Result<Vec<PathBuf>, ExperimentError> {
    std::fs::create_dir_all(dir).map_err(|source| ExperimentError::Output {
        path: dir.to_path_buf(),
        source,
    })?;
    let summary = aggregate(spec, results)?;
    let paired = paired_comparisons(spec, results)?;
    let timing = aggregate_timing(spec, results);
    let mut written = Vec::new();
    write(dir, RESULTS_FILE, &results_csv(results), &mut written)?;
    write(dir, SUMMARY_FILE, &summary_csv(&summary), &mut written)?;
    write(dir, PAIRED_FILE, &paired_csv(&paired), &mut written)?;
    let md = summary_md(spec, &summary, &paired);
    write(dir, SUMMARY_MD_FILE, &md, &mut written)?;
    write(dir, TIMING_FILE, &timing_csv(results), &mut written)?;
    write(
        dir,
        TIMING_SUMMARY_FILE,
        &timing_summary_csv(&timing),
        &mut written,
    )?;
    write(dir, TIMING_MD_FILE, &timing_md(spec, &timing), &mut written)?;
    let json = serde_json::to_string_pretty(spec).expect("a BatchSpec always serialises") + "\n";
    write(dir, BATCH_FILE, &json, &mut written)?;
    #[cfg(feature = "plot")]
    written.extend(super::plots::write_plots(
        dir, spec, &summary, &timing, results,
    )?);
    Ok(written)
}

fn results_csv(results: &BatchResults) -> String {
    let mut out = String::new();
    let header: Vec<&str> = KEYS
        .iter()
        .copied()
        .chain(results.columns.iter().map(String::as_str))
        .collect();
    push_record(&mut out, &header);
    for r in &results.rows {
        let mut fields = vec![
            r.size.to_string(),
            r.run.to_string(),
            r.seed.to_string(),
            r.method.clone(),
        ];
        fields.extend(r.cells.iter().cloned());
        push_record(&mut out, &fields);
    }
    out
}

fn timing_csv(results: &BatchResults) -> String {
    let mut out = String::new();
    let header: Vec<&str> = KEYS.iter().chain(TIMES.iter()).copied().collect();
    push_record(&mut out, &header);
    for r in &results.timing {
        push_record(
            &mut out,
            &[
                r.size.to_string(),
                r.run.to_string(),
                r.seed.to_string(),
                r.method.clone(),
                number(r.compute_s),
                number(r.detect_s),
                number(r.resolve_s),
            ],
        );
    }
    out
}

fn moments_cells(m: &Moments) -> [String; 3] {
    [opt_number(m.mean), opt_number(m.std), opt_number(m.ci95)]
}

fn summary_csv(summary: &[Aggregate]) -> String {
    let mut out = String::new();
    let mut header: Vec<String> = vec!["size".into(), "method".into(), "runs".into()];
    for name in AGGREGATED {
        header.extend([
            format!("{name}_mean"),
            format!("{name}_std"),
            format!("{name}_ci95"),
        ]);
        if name == "rtf_mean" {
            header.push("rtf_mean_runs".into());
        }
    }
    header.extend(
        [
            "rtf_pooled",
            "conflicts_sum",
            "los_sum",
            "runs_with_los",
            "min_separation_m",
            "arrived_fraction",
            "dep",
            "ipr",
        ]
        .map(String::from),
    );
    push_record(&mut out, &header);
    for a in summary {
        let mut f = vec![a.size.to_string(), a.method.clone(), a.runs.to_string()];
        for m in &a.metrics {
            f.extend(moments_cells(&m.moments));
            if m.name == "rtf_mean" {
                f.push(m.moments.n.to_string());
            }
        }
        f.extend([
            opt_number(a.rtf_pooled),
            a.conflicts_sum.to_string(),
            a.los_sum.to_string(),
            a.runs_with_los.to_string(),
            opt_number(a.min_separation_m),
            opt_number(a.arrived_fraction),
            opt_number(a.dep),
            opt_number(a.ipr),
        ]);
        push_record(&mut out, &f);
    }
    out
}

fn paired_csv(paired: &[PairedDifference]) -> String {
    let mut out = String::new();
    push_record(
        &mut out,
        &[
            "size",
            "metric",
            "method",
            "reference",
            "runs",
            "diff_mean",
            "diff_std",
            "diff_ci95",
        ],
    );
    for p in paired {
        let mut f = vec![
            p.size.to_string(),
            p.metric.clone(),
            p.method.clone(),
            p.reference.clone(),
            p.difference.n.to_string(),
        ];
        f.extend(moments_cells(&p.difference));
        push_record(&mut out, &f);
    }
    out
}

fn timing_summary_csv(timing: &[TimingAggregate]) -> String {
    let mut out = String::new();
    push_record(
        &mut out,
        &[
            "size",
            "method",
            "runs",
            "compute_s_mean",
            "compute_s_std",
            "compute_s_ci95",
            "compute_s_max",
            "detect_s_mean",
            "resolve_s_mean",
        ],
    );
    for t in timing {
        let mut f = vec![
            t.size.to_string(),
            t.method.clone(),
            t.compute.n.to_string(),
        ];
        f.extend(moments_cells(&t.compute));
        f.extend([
            opt_number(t.compute_max),
            opt_number(t.detect_mean),
            opt_number(t.resolve_mean),
        ]);
        push_record(&mut out, &f);
    }
    out
}

/// The number of decimals that shows `x` to `sig` significant digits (0 to 12).
fn decimals_for(x: f64, sig: i32) -> usize {
    if x == 0.0 || !x.is_finite() {
        return 0;
    }
    (sig - 1 - x.abs().log10().floor() as i32).clamp(0, 12) as usize
}

/// `x` to `sig` significant digits, without exponent; `-` for `None`; magnitudes below 1e-9
/// (rounding noise, such as the extra time of `none`) as 0.
fn sig(x: Option<f64>, sig: i32) -> String {
    let Some(x) = x.filter(|x| x.is_finite()) else {
        return "-".into();
    };
    if x.abs() < 1e-9 {
        return "0".into();
    }
    let d = decimals_for(x, sig);
    format!("{x:.d$}")
}

/// `mean ± ci95` of `m`, both to the decimals of the half-width at two significant digits
/// (the mean alone to `digits` significant digits when there is no interval).
fn pm(m: &Moments, digits: i32) -> String {
    match (m.mean, m.ci95) {
        (Some(mean), Some(ci)) if ci.abs() >= 1e-9 => {
            let d = decimals_for(ci, 2);
            format!("{mean:.d$} ± {ci:.d$}")
        }
        (Some(_), Some(_)) => format!("{} ± 0", sig(m.mean, digits)),
        _ => sig(m.mean, digits),
    }
}

/// The description of a batch, shared by both markdown files.
fn describe(spec: &BatchSpec) -> String {
    let family = match &spec.family {
        Family::Circle {
            radius_m,
            altitude_m,
            goal_jitter_rad,
        } => {
            let grown: Vec<String> = spec
                .sizes
                .iter()
                .filter_map(|&n| {
                    let r = spec.family.radius_for(n, &spec.params)?;
                    (r > *radius_m).then(|| format!("{n} UAVs: {r:.0} m"))
                })
                .collect();
            let grown = if grown.is_empty() {
                String::new()
            } else {
                format!(
                    " (enlarged to keep starts 1.5 S apart: {})",
                    grown.join(", ")
                )
            };
            format!(
                "random circle encounters, radius {radius_m} m{grown}, altitude {}–{} m, goal jitter ±{goal_jitter_rad} rad",
                altitude_m.0, altitude_m.1
            )
        }
        Family::Airspace {
            density_per_km2,
            route_m,
            altitude_m,
        } => format!(
            "random airspace, {density_per_km2} UAVs/km², routes {route_m} m, altitude {}–{} m",
            altitude_m.0, altitude_m.1
        ),
    };
    let shard = spec.shard.map_or(String::new(), |s| {
        format!(
            " This folder is shard {}/{}: {} of them.",
            s.k,
            s.n,
            spec.scenarios().len()
        )
    });
    format!(
        "{} scenarios: UAV counts {} × {} runs, {family}; methods {}; seed {}; cacn {}.{shard}\n",
        spec.scenario_count(),
        spec.sizes
            .iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(", "),
        spec.runs,
        spec.methods.join(", "),
        spec.seed,
        spec.cacn_version
    )
}

/// A markdown table: a row per size, a column per method, cells from `cell`.
fn md_table<T>(
    out: &mut String,
    spec: &BatchSpec,
    items: &[T],
    key: impl Fn(&T) -> (usize, &str),
    cell: impl Fn(&T) -> String,
) {
    let _ = writeln!(out, "| UAVs | {} |", spec.methods.join(" | "));
    let _ = writeln!(out, "|---:|{}", "---:|".repeat(spec.methods.len()));
    for &size in &spec.sizes {
        let cells: Vec<String> = spec
            .methods
            .iter()
            .map(|m| {
                items
                    .iter()
                    .find(|a| key(a) == (size, m.as_str()))
                    .map_or("-".into(), &cell)
            })
            .collect();
        let _ = writeln!(out, "| {size} | {} |", cells.join(" | "));
    }
    out.push('\n');
}

fn summary_md(spec: &BatchSpec, summary: &[Aggregate], paired: &[PairedDifference]) -> String {
    let mut out = String::from("# Batch summary\n\n");
    out.push_str(&describe(spec));
    out.push_str(
        "\nCells are mean ± half-width of the 95 % confidence interval of the mean, Student t with n − 1 \
         degrees of freedom (t · sd / √n), over the runs of a UAV count. Every method flew the same \
         scenarios. Wall times are in `timing.md`.\n\n",
    );
    let key = Aggregate::key;
    let sections: [(&str, &str, i32); 5] = [
        (
            "extra_time_s",
            "Extra flight time, summed over the UAVs of a run (s)",
            4,
        ),
        ("conflicts", "Conflicts: traffic-alert episodes per run", 4),
        ("los_events", "Losses of separation per run", 3),
        ("maneuvers", "Manoeuvres (resolution commands) per run", 4),
        ("extra_path_m", "Extra path length per run (m)", 4),
    ];
    for (name, title, digits) in sections {
        let _ = writeln!(out, "## {title}\n");
        md_table(&mut out, spec, summary, key, |a| {
            a.metric(name).map_or("-".into(), |m| pm(m, digits))
        });
    }
    out.push_str(
        "## Residual threat factor RTF (1/s)\n\nMean of the runs' rtf_mean over the runs with a key-node \
         selection (their count in brackets), then pooled over every selection.\n\n",
    );
    md_table(&mut out, spec, summary, key, |a| {
        a.metric("rtf_mean").map_or("-".into(), |m| {
            if m.n == 0 {
                "-".into()
            } else {
                format!("{} [{}]; pooled {}", pm(m, 3), m.n, sig(a.rtf_pooled, 3))
            }
        })
    });
    out.push_str(
        "## Domino effect DEP against `none`\n\nΣ conflicts(method) / Σ conflicts(none) − 1 over the same \
         scenarios.\n\n",
    );
    md_table(&mut out, spec, summary, key, |a| sig(a.dep, 3));
    out.push_str("## Intrusion prevention rate IPR\n\n(Σ conflicts − Σ losses of separation) / Σ conflicts.\n\n");
    md_table(&mut out, spec, summary, key, |a| sig(a.ipr, 4));
    out.push_str("## Safety\n\nRuns with a loss of separation, of all runs; smallest separation of any run (m).\n\n");
    md_table(&mut out, spec, summary, key, |a| {
        format!(
            "{}/{}; {}",
            a.runs_with_los,
            a.runs,
            sig(a.min_separation_m, 3)
        )
    });
    paired_md(&mut out, spec, paired);
    out
}

/// The paired differences as one table per (metric, reference) with a column per method.
fn paired_md(out: &mut String, spec: &BatchSpec, paired: &[PairedDifference]) {
    if paired.is_empty() {
        return;
    }
    out.push_str(
        "## Paired differences on the same scenarios\n\nmetric(method) − metric(reference) per scenario, mean ± 95 % \
         confidence half-width (Student t): an interval that excludes 0 is a difference between the methods, not \
         noise of the scenarios. Also in `paired.csv`.\n\n",
    );
    let mut groups: Vec<(&str, &str)> = Vec::new();
    for p in paired {
        if !groups.contains(&(p.metric.as_str(), p.reference.as_str())) {
            groups.push((&p.metric, &p.reference));
        }
    }
    for (metric, reference) in groups {
        let methods: Vec<&str> = spec
            .methods
            .iter()
            .map(String::as_str)
            .filter(|m| {
                paired
                    .iter()
                    .any(|p| p.metric == metric && p.reference == reference && p.method == *m)
            })
            .collect();
        let _ = writeln!(out, "### {metric}: method − {reference}\n");
        let _ = writeln!(out, "| UAVs | {} |", methods.join(" | "));
        let _ = writeln!(out, "|---:|{}", "---:|".repeat(methods.len()));
        for &size in &spec.sizes {
            let cells: Vec<String> = methods
                .iter()
                .map(|m| {
                    paired
                        .iter()
                        .find(|p| {
                            p.size == size
                                && p.metric == metric
                                && p.reference == reference
                                && p.method == *m
                        })
                        .map_or("-".into(), |p| pm(&p.difference, 3))
                })
                .collect();
            let _ = writeln!(out, "| {size} | {} |", cells.join(" | "));
        }
        out.push('\n');
    }
}

fn timing_md(spec: &BatchSpec, timing: &[TimingAggregate]) -> String {
    let mut out = String::from("# Batch wall times\n\n");
    out.push_str(&describe(spec));
    out.push_str(
        "\nWall time spent in detection and resolution per run (`compute_s`), in milliseconds: mean ± 95 % \
         confidence half-width (Student t), and the largest run. These are measurements of one execution on \
         one machine and differ from one execution to the next.\n\n",
    );
    let ms = |x: Option<f64>| x.map(|v| v * 1e3);
    md_table(&mut out, spec, timing, TimingAggregate::key, |t| {
        let m = Moments {
            mean: ms(t.compute.mean),
            ci95: ms(t.compute.ci95),
            ..t.compute
        };
        format!("{} (max {})", pm(&m, 3), sig(ms(t.compute_max), 3))
    });
    out
}

fn input(path: &Path, message: impl Into<String>) -> ExperimentError {
    ExperimentError::input(Some(path.to_path_buf()), message)
}

fn read(path: &Path) -> Result<String, ExperimentError> {
    std::fs::read_to_string(path).map_err(|e| input(path, format!("cannot read: {e}")))
}

/// Parses the key columns of a record.
fn keys(
    path: &Path,
    line: usize,
    rec: &[String],
) -> Result<(usize, usize, u64, String), ExperimentError> {
    let bad = |what: &str| input(path, format!("line {line}: {what} is not a whole number"));
    Ok((
        rec[0].parse().map_err(|_| bad("size"))?,
        rec[1].parse().map_err(|_| bad("run"))?,
        rec[2].parse().map_err(|_| bad("seed"))?,
        rec[3].clone(),
    ))
}

/// Reads a CSV file with the header `expected_start` followed by any columns; returns the
/// extra columns and the records.
fn read_csv(
    path: &Path,
    expected_start: &[&str],
) -> Result<(Vec<String>, Vec<Vec<String>>), ExperimentError> {
    let mut records = parse_csv(&read(path)?)
        .map_err(|m| input(path, m))?
        .into_iter();
    let header = records
        .next()
        .ok_or_else(|| input(path, "the file is empty"))?;
    if header.len() < expected_start.len() || header[..expected_start.len()] != *expected_start {
        return Err(input(
            path,
            format!(
                "line 1: the header must start with {}",
                expected_start.join(",")
            ),
        ));
    }
    let width = header.len();
    let records: Vec<Vec<String>> = records.collect();
    for (i, r) in records.iter().enumerate() {
        if r.len() != width {
            return Err(input(
                path,
                format!("line {}: {} fields, the header has {width}", i + 2, r.len()),
            ));
        }
    }
    Ok((header[expected_start.len()..].to_vec(), records))
}

/// Reads a batch folder written by [`write_batch`]: its spec and its rows, checked against the
/// spec (every run of its slice present once, with the right seed).
///
/// # Errors
/// [`ExperimentError::Input`] naming the file, and the line where there is one, if a file is
/// missing or malformed or the rows do not match the spec.
pub fn read_batch_dir(dir: &Path) -> Result<(BatchSpec, BatchResults), ExperimentError> {
    let path = dir.join(BATCH_FILE);
    let spec: BatchSpec = serde_json::from_str(&read(&path)?)
        .map_err(|e| input(&path, format!("not a batch description: {e}")))?;
    spec.validate().map_err(|m| input(&path, m))?;

    let path = dir.join(RESULTS_FILE);
    let (columns, records) = read_csv(&path, &KEYS)?;
    let mut rows = Vec::with_capacity(records.len());
    for (i, rec) in records.into_iter().enumerate() {
        let (size, run, seed, method) = keys(&path, i + 2, &rec)?;
        rows.push(ResultRow {
            size,
            run,
            seed,
            method,
            cells: rec[KEYS.len()..].to_vec(),
        });
    }
    check_rows(
        &spec,
        &path,
        rows.iter()
            .map(|r| (r.size, r.run, r.seed, r.method.as_str())),
    )?;

    let path = dir.join(TIMING_FILE);
    let expected: Vec<&str> = KEYS.iter().chain(TIMES.iter()).copied().collect();
    let (_, records) = read_csv(&path, &expected)?;
    let mut timing = Vec::with_capacity(records.len());
    for (i, rec) in records.into_iter().enumerate() {
        let (size, run, seed, method) = keys(&path, i + 2, &rec)?;
        let t = |k: usize| {
            rec[k].parse::<f64>().map_err(|_| {
                input(
                    &path,
                    format!("line {}: `{}` is not a number", i + 2, rec[k]),
                )
            })
        };
        timing.push(TimingRow {
            size,
            run,
            seed,
            method,
            compute_s: t(4)?,
            detect_s: t(5)?,
            resolve_s: t(6)?,
        });
    }
    check_rows(
        &spec,
        &path,
        timing
            .iter()
            .map(|r| (r.size, r.run, r.seed, r.method.as_str())),
    )?;
    Ok((
        spec,
        BatchResults {
            columns,
            rows,
            timing,
        },
    ))
}

/// Checks that the rows are exactly those of `spec`'s slice, in output order.
fn check_rows<'a>(
    spec: &BatchSpec,
    path: &Path,
    rows: impl Iterator<Item = (usize, usize, u64, &'a str)>,
) -> Result<(), ExperimentError> {
    let mut expected = Vec::new();
    for (_, size, run) in spec.scenarios() {
        for m in &spec.methods {
            expected.push((size, run, scenario_seed(spec.seed, size, run), m.as_str()));
        }
    }
    let rows: Vec<_> = rows.collect();
    for (i, (row, want)) in rows.iter().zip(&expected).enumerate() {
        if row != want {
            return Err(input(
                path,
                format!(
                    "line {}: expected size {} run {} seed {} method {}, found size {} run {} seed {} method {}",
                    i + 2,
                    want.0,
                    want.1,
                    want.2,
                    want.3,
                    row.0,
                    row.1,
                    row.2,
                    row.3
                ),
            ));
        }
    }
    if rows.len() != expected.len() {
        return Err(input(
            path,
            format!(
                "{} rows, the batch description calls for {}",
                rows.len(),
                expected.len()
            ),
        ));
    }
    Ok(())
}

/// The fields in which two specs differ, for the message.
fn differences(a: &BatchSpec, b: &BatchSpec) -> Vec<String> {
    let (a, b) = (
        serde_json::to_value(a).unwrap_or_default(),
        serde_json::to_value(b).unwrap_or_default(),
    );
    let (Some(a), Some(b)) = (a.as_object(), b.as_object()) else {
        return Vec::new();
    };
    a.keys()
        .chain(b.keys())
        .filter(|k| a.get(*k) != b.get(*k))
        .cloned()
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect()
}

/// Joins shard folders of one batch into the results of the whole batch, as [`super::run_batch`]
/// would have returned them, and the whole batch's spec; [`write_batch`] then writes exactly
/// the files of an unsharded run (the wall times being those measured in the shards).
///
/// `dirs` are the folders of shards 1/N … N/N in any order, or a single folder of a whole
/// batch.
///
/// # Errors
/// [`ExperimentError::Input`] if a folder cannot be read ([`read_batch_dir`]), if the folders
/// are of different batches (any field of `batch.json` but `shard` differs, or the columns of
/// `results.csv`), or if a shard is missing or given twice.
pub fn merge(dirs: &[PathBuf]) -> Result<(BatchSpec, BatchResults), ExperimentError> {
    let first_dir = dirs
        .first()
        .ok_or_else(|| ExperimentError::input(None, "no folders to merge"))?;
    let mut parts = Vec::with_capacity(dirs.len());
    for dir in dirs {
        parts.push((dir, read_batch_dir(dir)?));
    }
    let (_, (first_spec, first_results)) = &parts[0];
    let whole = first_spec.whole();
    for (dir, (spec, results)) in &parts[1..] {
        if spec.whole() != whole {
            return Err(input(
                dir,
                format!(
                    "a shard of another batch than {}: {} differ",
                    first_dir.display(),
                    differences(&spec.whole(), &whole).join(", ")
                ),
            ));
        }
        if results.columns != first_results.columns {
            return Err(input(
                &dir.join(RESULTS_FILE),
                format!(
                    "its columns differ from those of {}",
                    first_dir.join(RESULTS_FILE).display()
                ),
            ));
        }
    }
    let mut by_k: BTreeMap<usize, &PathBuf> = BTreeMap::new();
    let mut n_shards = None;
    for (dir, (spec, _)) in &parts {
        let shard = spec.shard.unwrap_or(super::Shard { k: 1, n: 1 });
        if *n_shards.get_or_insert(shard.n) != shard.n {
            return Err(input(
                dir,
                format!(
                    "shard {}/{} cannot be merged with shards of {}",
                    shard.k,
                    shard.n,
                    n_shards.unwrap_or(0)
                ),
            ));
        }
        if let Some(other) = by_k.insert(shard.k, dir) {
            return Err(input(
                dir,
                format!(
                    "shard {}/{} is also in {}",
                    shard.k,
                    shard.n,
                    other.display()
                ),
            ));
        }
    }
    let n = n_shards.unwrap_or(1);
    let missing: Vec<String> = (1..=n)
        .filter(|k| !by_k.contains_key(k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(ExperimentError::input(
            None,
            format!(
                "shard(s) {} missing from the folders to merge",
                missing.join(", ")
            ),
        ));
    }

    // Output order: scenario index (sizes as given, then runs), then method as given.
    let size_pos = |s: usize| {
        whole
            .sizes
            .iter()
            .position(|&x| x == s)
            .unwrap_or(usize::MAX)
    };
    let method_pos = |m: &str| {
        whole
            .methods
            .iter()
            .position(|x| x == m)
            .unwrap_or(usize::MAX)
    };
    let order = |size: usize, run: usize, method: &str| (size_pos(size), run, method_pos(method));
    let mut rows: Vec<ResultRow> = Vec::new();
    let mut timing: Vec<TimingRow> = Vec::new();
    let columns = first_results.columns.clone();
    for (_, (_, results)) in parts {
        rows.extend(results.rows);
        timing.extend(results.timing);
    }
    rows.sort_by_key(|r| order(r.size, r.run, &r.method));
    timing.sort_by_key(|r| order(r.size, r.run, &r.method));
    let merged = BatchResults {
        columns,
        rows,
        timing,
    };
    Ok((whole, merged))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::run_batch;

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("cacn-batch-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn tiny() -> BatchSpec {
        BatchSpec {
            sizes: vec![3],
            runs: 2,
            methods: vec!["degree".into(), "none".into()],
            ..BatchSpec::default()
        }
    }

    #[test]
    fn written_folder_reads_back_to_the_same_results() {
        let spec = tiny();
        let results = run_batch(&spec, &|_| {}).unwrap();
        let dir = temp_dir("roundtrip");
        write_batch(&dir, &spec, &results).unwrap();
        let (spec2, results2) = read_batch_dir(&dir).unwrap();
        assert_eq!(spec2, spec);
        assert_eq!(results2, results);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_folder_with_a_missing_or_altered_row_is_refused() {
        let spec = tiny();
        let results = run_batch(&spec, &|_| {}).unwrap();
        let dir = temp_dir("altered");
        write_batch(&dir, &spec, &results).unwrap();
        let path = dir.join(RESULTS_FILE);
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        std::fs::write(&path, lines[..lines.len() - 1].join("\n") + "\n").unwrap();
        let err = read_batch_dir(&dir).unwrap_err().to_string();
        assert!(
            err.contains("3 rows") && err.contains("calls for 4"),
            "{err}"
        );
        let swapped = text.replacen(",degree,", ",none,", 1);
        std::fs::write(&path, swapped).unwrap();
        let err = read_batch_dir(&dir).unwrap_err().to_string();
        assert!(err.contains("line 2") && err.contains("expected"), "{err}");
        std::fs::write(dir.join(BATCH_FILE), "{\"sizes\": [3]}").unwrap();
        assert!(matches!(
            read_batch_dir(&dir),
            Err(ExperimentError::Input { .. })
        ));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
