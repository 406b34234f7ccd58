//! The plots of a batch folder (feature `plot`): the paper's Fig. 7 and its companions.

use std::path::PathBuf;

use super::aggregate::{Aggregate, Analysis, CURVE_METRICS, TimingAggregate};
use super::folder::OwnedDir;
use super::stats::Moments;
use super::{BatchSpec, ExperimentError};
use crate::plot::{ChartOptions, Series, grouped_box_plot, line_chart};

/// A series per method of `f(aggregate)` against the UAV count, with its 95 % band.
fn series<T>(
    spec: &BatchSpec,
    items: &[T],
    key: impl Fn(&T) -> (usize, &str),
    f: impl Fn(&T) -> Option<Moments>,
) -> Vec<Series> {
    spec.methods
        .iter()
        .map(|method| {
            let mut points = Vec::new();
            let mut band = Vec::new();
            for &size in &spec.sizes {
                let Some(m) = items
                    .iter()
                    .find(|a| key(a) == (size, method.as_str()))
                    .and_then(&f)
                else {
                    continue;
                };
                let Some(mean) = m.mean else { continue };
                points.push((size as f64, mean));
                let ci = m.ci95.unwrap_or(0.0);
                band.push((size as f64, mean - ci, mean + ci));
            }
            Series::new(method.clone(), points).with_band(band)
        })
        .collect()
}

/// Writes [`super::PLOT_FILES`] into `dir` (each atomically) and returns their paths.
pub(super) fn write_plots(
    dir: &OwnedDir,
    spec: &BatchSpec,
    analysis: &Analysis,
) -> Result<Vec<PathBuf>, ExperimentError> {
    let (summary, timing) = (&analysis.summary, &analysis.timing);
    let options = ChartOptions {
        y_from_zero: true,
        show_points: true,
        notes: [
            "band: 95 % CI of the mean".into(),
            format!("{} runs per count", spec.runs),
        ]
        .into_iter()
        .chain(first_point(spec))
        .collect(),
        ..ChartOptions::default()
    };
    let key = Aggregate::key;
    let mut written = Vec::new();
    let charts: [(&str, &str, &str, &str); 3] = [
        (
            "extra_time.svg",
            "extra_time_s",
            "Extra flight time per scenario (Fig. 7)",
            "extra flight time, sum over UAVs (s)",
        ),
        (
            "conflicts.svg",
            "conflicts",
            "Conflicts per scenario",
            "traffic-alert episodes",
        ),
        (
            "los.svg",
            "los_events",
            "Losses of separation per scenario",
            "loss-of-separation episodes",
        ),
    ];
    for (file, metric, title, y_label) in charts {
        let s = series(spec, summary, key, |a| a.metric(metric).copied());
        // Losses span orders of magnitude (`none` against the resolvers): a log axis keeps
        // the resolvers off the floor.
        let log = metric == "los_events";
        let options = ChartOptions {
            y_log: log,
            ..options.clone()
        };
        let y_label = if log {
            format!("{y_label} (log scale)")
        } else {
            y_label.to_owned()
        };
        written.push(dir.write_with(file, |path| {
            Ok(line_chart(path, title, "UAVs", &y_label, &s, &options)?)
        })?);
    }
    let ms = |x: Option<f64>| x.map(|v| v * 1e3);
    let s = series(spec, timing, TimingAggregate::key, |t| {
        Some(Moments {
            mean: ms(t.compute.mean),
            ci95: ms(t.compute.ci95),
            ..t.compute
        })
    });
    written.push(dir.write_with("compute.svg", |path| {
        Ok(line_chart(
            path,
            "Compute time per scenario (detection + resolution, wall time)",
            "UAVs",
            "compute time (ms)",
            &s,
            &options,
        )?)
    })?);

    // Safety beside efficiency: a method's extra time against its losses of separation, one
    // point per UAV count, so a method that saves time by resolving less shows as such.
    let pareto: Vec<Series> = spec
        .methods
        .iter()
        .map(|method| {
            let points = spec
                .sizes
                .iter()
                .filter_map(|&size| {
                    let a = summary.iter().find(|a| key(a) == (size, method.as_str()))?;
                    Some((
                        a.metric("los_events")?.mean?,
                        a.metric("extra_time_s")?.mean?,
                    ))
                })
                .collect();
            Series::new(method.clone(), points)
        })
        .collect();
    let pareto_options = ChartOptions {
        y_from_zero: true,
        show_points: true,
        // The sizes on a line of their own: beside the sentence they were cut off at the
        // legend's width.
        notes: vec![
            "one point per UAV count:".into(),
            join_sizes(spec),
            "lower left is better".into(),
        ],
        ..ChartOptions::default()
    };
    written.push(dir.write_with("pareto.svg", |path| {
        Ok(line_chart(
            path,
            "Extra flight time against losses of separation",
            "losses of separation per scenario (mean)",
            "extra flight time per scenario (mean, s)",
            &pareto,
            &pareto_options,
        )?)
    })?);

    // Every run's value, or a uniform sample of BOX_SAMPLE of them (bounded memory); one
    // cluster per UAV count, one colour per method.
    // With a sweep, at its first combination (groups are sizes, then combinations, then
    // methods).
    let mut clusters = Vec::new();
    let variants = spec.variants() as usize;
    for (s, &size) in spec.sizes.iter().enumerate() {
        let members = spec
            .methods
            .iter()
            .enumerate()
            .map(|(m, name)| {
                let values = analysis.boxes.get(s * variants + m);
                (name.clone(), values.cloned().unwrap_or_default())
            })
            .collect();
        clusters.push((size.to_string(), members));
    }
    written.push(dir.write_with("extra_time_box.svg", |path| {
        Ok(grouped_box_plot(
            path,
            "Extra flight time per scenario, by UAV count and method",
            "UAVs",
            "extra flight time, sum over UAVs (s)",
            &clusters,
        )?)
    })?);
    written.extend(write_robustness(dir, spec, analysis)?);
    Ok(written)
}

/// The file of the robustness curve of `metric` against swept key `key`.
pub(super) fn robustness_file(metric: &str, key: &str) -> String {
    format!("robustness_{metric}_{key}.svg")
}

/// The robustness curves of a sweep: for each swept key, each metric of [`CURVE_METRICS`]
/// (losses of separation per run, minimum separation, extra flight time) against the key's
/// values, one line per method with its 95 % band, the other swept keys at their first
/// values, every run of every UAV count pooled.
fn write_robustness(
    dir: &OwnedDir,
    spec: &BatchSpec,
    analysis: &Analysis,
) -> Result<Vec<PathBuf>, ExperimentError> {
    let mut written = Vec::new();
    let labels = [
        (
            "Losses of separation per run",
            "loss-of-separation episodes per run",
        ),
        (
            "Minimum separation per run",
            "smallest distance of any pair (m)",
        ),
        (
            "Extra flight time per run",
            "extra flight time, sum over UAVs (s)",
        ),
    ];
    let n_methods = spec.methods.len();
    for (j, key) in spec.sweep.iter().enumerate() {
        let points: Vec<(usize, f64)> = (0..spec.points())
            .filter_map(|p| {
                let v = super::sweep::values_at(&spec.sweep, p);
                let others_first = spec
                    .sweep
                    .iter()
                    .enumerate()
                    .all(|(i, s)| i == j || v[i] == s.values[0]);
                others_first.then_some((p, v[j]))
            })
            .collect();
        let others: Vec<String> = spec
            .sweep
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != j)
            .map(|(_, s)| format!("{} = {}", s.key, s.values[0]))
            .collect();
        for (c, metric) in CURVE_METRICS.iter().enumerate() {
            let series: Vec<Series> = spec
                .methods
                .iter()
                .enumerate()
                .map(|(m, method)| {
                    let mut line = Vec::new();
                    let mut band = Vec::new();
                    for &(p, x) in &points {
                        let moments = &analysis.curves[p * n_methods + m][c];
                        let Some(mean) = moments.mean else { continue };
                        let ci = moments.ci95.unwrap_or(0.0);
                        line.push((x, mean));
                        band.push((x, mean - ci, mean + ci));
                    }
                    Series::new(method.clone(), line).with_band(band)
                })
                .collect();
            let mut notes = vec![
                "band: 95 % CI of the mean".into(),
                format!(
                    "{} runs of each of {} UAVs pooled",
                    spec.runs,
                    join_sizes(spec)
                ),
            ];
            if !others.is_empty() {
                notes.push(others.join(", "));
            }
            let options = ChartOptions {
                y_from_zero: true,
                show_points: true,
                notes,
                ..ChartOptions::default()
            };
            let (title, y_label) = labels[c];
            let file = robustness_file(metric, &key.key);
            written.push(dir.write_with(&file, |path| {
                Ok(line_chart(
                    path,
                    &format!("{title} against {}", key.key),
                    &key.key,
                    y_label,
                    &series,
                    &options,
                )?)
            })?);
        }
    }
    Ok(written)
}

/// With a sweep, the note that the plots against the UAV count show its first combination.
fn first_point(spec: &BatchSpec) -> Option<String> {
    (!spec.sweep.is_empty()).then(|| {
        let v: Vec<String> = spec
            .sweep
            .iter()
            .map(|s| format!("{} = {}", s.key, s.values[0]))
            .collect();
        format!("at {}", v.join(", "))
    })
}

/// The UAV counts of `spec`, comma-separated.
fn join_sizes(spec: &BatchSpec) -> String {
    spec.sizes
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}
