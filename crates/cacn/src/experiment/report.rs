//! The text of the derived files of a batch folder: `summary.csv`, `paired.csv`,
//! `timing_summary.csv`, `summary.md` and `timing.md`.

use std::fmt::Write as _;

use super::BatchSpec;
use super::aggregate::{AGGREGATED, Aggregate, PairedDifference, TimingAggregate};
use super::stats::Moments;
use super::table::{opt_number, push_record};
use crate::generate::{Generator, RandomAirspace, RandomCircle};

fn moments_cells(m: &Moments) -> [String; 3] {
    [opt_number(m.mean), opt_number(m.std), opt_number(m.ci95)]
}

/// The names of the swept keys (the same in every item of a batch).
fn sweep_keys(sweep: Option<&Vec<(String, f64)>>) -> Vec<String> {
    sweep.map_or_else(Vec::new, |s| s.iter().map(|(k, _)| k.clone()).collect())
}

/// The cells of the swept values.
fn sweep_cells(sweep: &[(String, f64)]) -> Vec<String> {
    sweep
        .iter()
        .map(|(_, v)| super::table::number(*v))
        .collect()
}

pub(super) fn summary_csv(summary: &[Aggregate]) -> String {
    let mut out = String::new();
    let mut header: Vec<String> = vec!["size".into(), "method".into()];
    header.extend(sweep_keys(summary.first().map(|a| &a.sweep)));
    header.push("runs".into());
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
            "ipr_lo",
            "ipr_hi",
            "los_rate",
            "los_rate_lo",
            "los_rate_hi",
        ]
        .map(String::from),
    );
    push_record(&mut out, &header);
    for a in summary {
        let mut f = vec![a.size.to_string(), a.method.clone()];
        f.extend(sweep_cells(&a.sweep));
        f.push(a.runs.to_string());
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
            opt_number(a.ipr_ci95.map(|c| c.0)),
            opt_number(a.ipr_ci95.map(|c| c.1)),
            opt_number(a.los_rate),
            opt_number(a.los_rate_ci95.map(|c| c.0)),
            opt_number(a.los_rate_ci95.map(|c| c.1)),
        ]);
        push_record(&mut out, &f);
    }
    out
}

pub(super) fn paired_csv(paired: &[PairedDifference]) -> String {
    let mut out = String::new();
    let mut header: Vec<String> = vec!["size".into()];
    header.extend(sweep_keys(paired.first().map(|p| &p.sweep)));
    header.extend(
        [
            "metric",
            "method",
            "reference",
            "runs",
            "diff_mean",
            "diff_std",
            "diff_ci95",
        ]
        .map(String::from),
    );
    push_record(&mut out, &header);
    for p in paired {
        let mut f = vec![p.size.to_string()];
        f.extend(sweep_cells(&p.sweep));
        f.extend([
            p.metric.clone(),
            p.method.clone(),
            p.reference.clone(),
            p.difference.n.to_string(),
        ]);
        f.extend(moments_cells(&p.difference));
        push_record(&mut out, &f);
    }
    out
}

pub(super) fn timing_summary_csv(timing: &[TimingAggregate]) -> String {
    let mut out = String::new();
    let mut header: Vec<String> = vec!["size".into(), "method".into()];
    header.extend(sweep_keys(timing.first().map(|t| &t.sweep)));
    header.extend(
        [
            "runs",
            "compute_s_mean",
            "compute_s_std",
            "compute_s_ci95",
            "compute_s_max",
            "detect_s_mean",
            "resolve_s_mean",
        ]
        .map(String::from),
    );
    push_record(&mut out, &header);
    for t in timing {
        let mut f = vec![t.size.to_string(), t.method.clone()];
        f.extend(sweep_cells(&t.sweep));
        f.push(t.compute.n.to_string());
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

/// ` [lo, hi]` of an interval of a proportion, to 3 significant digits; nothing without one.
fn interval(ci: Option<(f64, f64)>) -> String {
    let show = |x: f64| {
        if x == 0.0 || x == 1.0 {
            format!("{x}")
        } else {
            sig(Some(x), 3)
        }
    };
    ci.map_or(String::new(), |(lo, hi)| {
        format!(" [{}, {}]", show(lo), show(hi))
    })
}

/// The description of a batch, shared by both markdown files.
fn describe(spec: &BatchSpec) -> String {
    let family = match &spec.family {
        Generator::RandomCircle(RandomCircle {
            radius_m,
            altitude_m,
            goal_jitter_rad,
            ..
        }) => {
            let grown: Vec<String> = spec
                .sizes
                .iter()
                .filter_map(|&n| {
                    let r = spec.circle_radius(n)?;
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
        Generator::RandomAirspace(RandomAirspace {
            density_per_km2,
            route_m,
            altitude_m,
            ..
        }) => format!(
            "random airspace, {density_per_km2} UAVs/km², routes {route_m} m, altitude {}–{} m",
            altitude_m.0, altitude_m.1
        ),
        other => format!("{} scenarios", other.family()),
    };
    let shard = spec.shard.map_or(String::new(), |s| {
        format!(
            " This folder is shard {}/{}: {} of them.",
            s.k,
            s.n,
            spec.slice_len()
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

/// A markdown table: a row per size (and sweep combination: a column per swept key), a
/// column per method, cells from `cell`.
fn md_table<T>(
    out: &mut String,
    spec: &BatchSpec,
    items: &[T],
    key: impl Fn(&T) -> (usize, usize, &str),
    cell: impl Fn(&T) -> String,
) {
    let keys: String = spec.sweep.iter().map(|s| format!(" {} |", s.key)).collect();
    let _ = writeln!(out, "| UAVs |{keys} {} |", spec.methods.join(" | "));
    let _ = writeln!(
        out,
        "|---:|{}{}",
        "---:|".repeat(spec.sweep.len()),
        "---:|".repeat(spec.methods.len())
    );
    for &size in &spec.sizes {
        for point in 0..spec.points() {
            let cells: Vec<String> = spec
                .methods
                .iter()
                .map(|m| {
                    items
                        .iter()
                        .find(|a| key(a) == (size, point, m.as_str()))
                        .map_or("-".into(), &cell)
                })
                .collect();
            let values: String = spec
                .sweep_cells(point)
                .iter()
                .map(|v| format!(" {v} |"))
                .collect();
            let _ = writeln!(out, "| {size} |{values} {} |", cells.join(" | "));
        }
    }
    out.push('\n');
}

pub(super) fn summary_md(
    spec: &BatchSpec,
    summary: &[Aggregate],
    paired: &[PairedDifference],
) -> String {
    let mut out = String::from("# Batch summary\n\n");
    out.push_str(&describe(spec));
    out.push_str(
        "\nCells are mean ± half-width of the 95 % confidence interval of the mean, Student t with n − 1 \
         degrees of freedom (t · sd / √n), over the runs of a UAV count. Every method flew the same \
         scenarios. Wall times are in `timing.md`.\n\n",
    );
    let key = Aggregate::key_at;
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
    out.push_str(
        "## Intrusion prevention rate IPR\n\n(Σ conflicts − Σ losses of separation) / Σ conflicts, with its \
         exact (Clopper-Pearson) 95 % interval, each conflict a trial.\n\n",
    );
    md_table(&mut out, spec, summary, key, |a| {
        format!("{}{}", sig(a.ipr, 4), interval(a.ipr_ci95))
    });
    out.push_str(
        "## Safety\n\nRuns with a loss of separation, of all runs, with the exact (Clopper-Pearson) 95 % \
         interval of the probability of a loss per run; smallest separation of any run (m).\n\n",
    );
    md_table(&mut out, spec, summary, key, |a| {
        format!(
            "{}/{}{}; {}",
            a.runs_with_los,
            a.runs,
            interval(a.los_rate_ci95),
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

pub(super) fn timing_md(spec: &BatchSpec, timing: &[TimingAggregate]) -> String {
    let mut out = String::from("# Batch wall times\n\n");
    out.push_str(&describe(spec));
    out.push_str(
        "\nWall time spent in detection and resolution per run (`compute_s`), in milliseconds: mean ± 95 % \
         confidence half-width (Student t), and the largest run. These are measurements of one execution on \
         one machine and differ from one execution to the next.\n\n",
    );
    let ms = |x: Option<f64>| x.map(|v| v * 1e3);
    md_table(&mut out, spec, timing, TimingAggregate::key_at, |t| {
        let m = Moments {
            mean: ms(t.compute.mean),
            ci95: ms(t.compute.ci95),
            ..t.compute
        };
        format!("{} (max {})", pm(&m, 3), sig(ms(t.compute_max), 3))
    });
    out
}
