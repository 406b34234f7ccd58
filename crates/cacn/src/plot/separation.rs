//! Pairwise separation over time (the paper's Fig. 5): how close the pairs that matter came,
//! against the separation S.

use std::collections::BTreeSet;
use std::path::Path;

use super::canvas::{self, ALERT, MarkShape, TA_FILL};
use super::chart::{ChartOptions, Marks, RefLine, Series, draw_line_chart};
use super::tracks::{Timeline, uav_name};
use super::{PlotError, title};
use crate::picture::EventKind;
use crate::sim::RunResult;

/// At most this many pairs are drawn (the closest ones): more lines are unreadable, and the
/// palette has ten colours, so no two pairs share one.
const MAX_PAIRS: usize = 10;

/// Pairs "matter" when they come within this many separations S.
const NEAR_FACTOR: f64 = 3.0;

/// The y axis shows at most this many separations S (or three times the largest minimum
/// distance drawn, if more).
const ZOOM_SEPARATIONS: f64 = 10.0;

/// Above this many pair-samples (pairs × steps) only the pairs with events are examined, so
/// that plotting a thousand-UAV run stays cheap.
const SCAN_BUDGET: usize = 50_000_000;

/// Writes the 3D distance over time of the pairs that matter to `path` (`separation.svg` in
/// [`write_run_plots`](super::write_run_plots)): pairs with a traffic alert or a loss of
/// separation, and pairs that came within 3·S, the closest twelve at most.
///
/// The curves include the closest approach between samples, so their minima are the true
/// minima; the separation S is a dashed red line; a yellow diamond marks where a traffic alert
/// began and a red cross where a loss of separation came closest. The y axis starts at 0 and
/// ends at 10·S (or three times the largest minimum drawn, or just above the farthest alert
/// start, so that every diamond shows), so that the approaches are readable however far apart
/// the pairs start. The x axis spans the run, also when there is no pair to draw.
///
/// # Errors
/// [`PlotError::Io`] if the file cannot be written, [`PlotError::Draw`] if drawing fails.
pub fn separation(run: &RunResult, path: &Path) -> Result<(), PlotError> {
    let timeline = Timeline::new(run);
    let (series, options) = separation_chart(run, &timeline);
    let heading = title("Pairwise separation", run);
    canvas::render(path, canvas::SIZE, |root| {
        draw_line_chart(
            root,
            &heading,
            "time (s)",
            "3D distance (m)",
            &series,
            &options,
        )
    })
}

/// The pair (i, j) with i < j.
fn ordered((i, j): (usize, usize)) -> (usize, usize) {
    (i.min(j), i.max(j))
}

/// The series and marks of the separation plot.
fn separation_chart(run: &RunResult, timeline: &Timeline<'_>) -> (Vec<Series>, ChartOptions) {
    let s = run.params.separation_m;
    let n = timeline.n;
    let in_range = |(i, j): (usize, usize)| i != j && i < n && j < n;
    let event_pairs: BTreeSet<(usize, usize)> = run
        .events
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Ta { pair } | EventKind::Los { pair, .. } => Some(ordered(pair)),
            _ => None,
        })
        .filter(|&p| in_range(p))
        .collect();

    let all_pairs = n * n.saturating_sub(1) / 2;
    let candidates: Vec<((usize, usize), f64)> =
        if all_pairs.saturating_mul(timeline.times.len()) <= SCAN_BUDGET {
            let minima = timeline.pair_minima();
            (0..n)
                .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
                .map(|(i, j)| ((i, j), minima[i * n + j]))
                .filter(|&(pair, min)| event_pairs.contains(&pair) || min < NEAR_FACTOR * s)
                .collect()
        } else {
            event_pairs
                .iter()
                .map(|&(i, j)| {
                    let min = timeline
                        .pair_distance(i, j)
                        .iter()
                        .map(|p| p.1)
                        .fold(f64::INFINITY, f64::min);
                    ((i, j), min)
                })
                .collect()
        };
    let mut chosen = candidates;
    let matter = chosen.len();
    chosen.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    chosen.truncate(MAX_PAIRS);
    let largest_min = chosen
        .iter()
        .map(|c| c.1)
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    // Drawn in pair order, so that colours follow the ids rather than the distances.
    chosen.sort_by_key(|c| c.0);
    let chosen: Vec<(usize, usize)> = chosen.into_iter().map(|c| c.0).collect();

    let mut ta_marks = Vec::new();
    let mut los_marks = Vec::new();
    for e in &run.events {
        match e.kind {
            EventKind::Ta { pair } if chosen.contains(&ordered(pair)) => {
                let (i, j) = pair;
                if let (Some(a), Some(b)) =
                    (timeline.position_at(i, e.t), timeline.position_at(j, e.t))
                {
                    ta_marks.push((e.t, (b - a).length()));
                }
            }
            EventKind::Los {
                pair,
                distance_m,
                duration_s,
                ..
            } if chosen.contains(&ordered(pair)) => {
                let (i, j) = pair;
                let t1 = e.t + duration_s.max(0.0);
                let t = timeline.pair_closest(i, j, e.t, t1).map_or(e.t, |c| c.0);
                los_marks.push((t, distance_m));
            }
            _ => {}
        }
    }

    let series = chosen
        .into_iter()
        .map(|(i, j)| {
            let name = format!("{}–{}", uav_name(run, i), uav_name(run, j));
            Series::new(name, timeline.pair_distance(i, j))
        })
        .collect();
    // Approaches matter, not how far apart the pairs start: cap the axis so that S and the
    // minima are readable, but high enough for every alert's start (a head-on alert begins
    // at a kilometre).
    let farthest_ta = ta_marks
        .iter()
        .map(|m| m.1)
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    let cap = (ZOOM_SEPARATIONS * s)
        .max(3.0 * largest_min)
        .max(1.08 * farthest_ta);
    let mut options = ChartOptions {
        y_from_zero: true,
        y_max: (cap > 0.0).then_some(cap),
        ref_lines: vec![RefLine {
            y: s,
            label: format!("separation S = {} m", canvas::number(s, 1)),
        }],
        marks: vec![
            Marks {
                name: "TA begins".to_owned(),
                shape: MarkShape::Diamond,
                colour: (TA_FILL.0, TA_FILL.1, TA_FILL.2),
                points: ta_marks,
            },
            Marks {
                name: "LoS, closest point".to_owned(),
                shape: MarkShape::Cross,
                colour: (ALERT.0, ALERT.1, ALERT.2),
                points: los_marks,
            },
        ],
        // The run's duration even when no pair is drawn (a one-UAV run).
        x_range: timeline
            .times
            .first()
            .zip(timeline.times.last())
            .map(|(a, b)| (*a, *b)),
        ..ChartOptions::default()
    };
    if n < 2 {
        options.notes.push("one UAV: no pairs".to_owned());
    } else if matter == 0 {
        options.notes.push("no pair came within 3·S".to_owned());
    } else if matter > MAX_PAIRS {
        options
            .notes
            .push(format!("the {MAX_PAIRS} closest of {matter} pairs"));
    }
    (series, options)
}
