//! Altitude over time: the vertical manoeuvres that the top view cannot show.

use std::path::Path;

use super::canvas::{self, MUTED, MarkShape};
use super::chart::{ChartOptions, Marks, Series, draw_line_chart};
use super::tracks::{Timeline, uav_name};
use super::{PlotError, title};
use crate::picture::EventKind;
use crate::picture::Mode;
use crate::picture::Sense;
use crate::sim::RunResult;

/// At most this many UAVs get a colour and a legend line: all of them in small runs, else the
/// ones that strayed farthest from their starting altitude; the rest are grey, so that the
/// ones that matter stand out.
const HIGHLIGHT: usize = 10;

/// Writes the altitude z of every UAV over time to `path` (`altitude.svg` in
/// [`write_run_plots`](super::write_run_plots)), with the start of each resolution command
/// (▲ climb, ▼ descend) and of each return to the route (○) on its UAV's line.
///
/// A UAV's line ends when it arrives. Above ten UAVs, the ten with the largest altitude
/// excursion are coloured and marked, and the others grey. Coloured UAVs that start at one
/// level are drawn as nested stripes (the first widest) so that none hides another.
///
/// # Errors
/// [`PlotError::Io`] if the file cannot be written, [`PlotError::Draw`] if drawing fails.
pub fn altitude(run: &RunResult, path: &Path) -> Result<(), PlotError> {
    let timeline = Timeline::new(run);
    let (series, options) = altitude_chart(run, &timeline);
    let heading = title("Altitude over time", run);
    canvas::render(path, canvas::SIZE, |root| {
        draw_line_chart(
            root,
            &heading,
            "time (s)",
            "altitude z (m)",
            &series,
            &options,
        )
    })
}

/// The series and marks of the altitude plot.
fn altitude_chart(run: &RunResult, timeline: &Timeline<'_>) -> (Vec<Series>, ChartOptions) {
    let n = timeline.n;
    let line = |i: usize| {
        let mut points = Vec::new();
        for row in timeline.track(i) {
            points.push((row.t, row.pos.z));
            if row.mode == Mode::Arrived {
                break;
            }
        }
        points
    };
    let lines: Vec<Vec<(f64, f64)>> = (0..n).map(line).collect();
    let mut highlight = vec![n <= HIGHLIGHT; n];
    if n > HIGHLIGHT {
        let excursion = |points: &[(f64, f64)]| {
            let z0 = points.first().map_or(0.0, |p| p.1);
            points.iter().map(|p| (p.1 - z0).abs()).fold(0.0, f64::max)
        };
        let mut ranked: Vec<(f64, usize)> = lines
            .iter()
            .enumerate()
            .map(|(i, l)| (excursion(l), i))
            .filter(|&(e, _)| e > 0.0)
            .collect();
        ranked.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for &(_, i) in ranked.iter().take(HIGHLIGHT) {
            highlight[i] = true;
        }
    }
    let mut climbs = Vec::new();
    let mut descents = Vec::new();
    let mut returns = Vec::new();
    for e in &run.events {
        let (uav, marks) = match &e.kind {
            EventKind::Maneuver {
                uav,
                sense: Sense::Climb,
                ..
            } => (*uav, &mut climbs),
            EventKind::Maneuver {
                uav,
                sense: Sense::Descend,
                ..
            } => (*uav, &mut descents),
            EventKind::Return { uav } => (*uav, &mut returns),
            _ => continue,
        };
        // Marks on grey lines would only add clutter.
        if !highlight.get(uav).copied().unwrap_or(false) {
            continue;
        }
        if let Some(p) = timeline.position_at(uav, e.t) {
            marks.push((e.t, p.z));
        }
    }

    // Grey lines first, so that the coloured ones are drawn over them.
    let mut series: Vec<Series> = Vec::with_capacity(n);
    let mut coloured: Vec<Series> = Vec::new();
    for (i, points) in lines.into_iter().enumerate() {
        if highlight[i] {
            // Small runs keep the colours of the top view; large ones, ten distinct colours
            // among the highlighted, since the palette repeats by index.
            let colour = canvas::palette(if n <= HIGHLIGHT { i } else { coloured.len() });
            coloured.push(Series::new(uav_name(run, i), points).with_colour(colour));
        } else {
            series.push(Series::new("", points).with_colour((MUTED.0, MUTED.1, MUTED.2)));
        }
    }
    // Coloured UAVs that fly at one level would hide under each other: where k of them start
    // at the same altitude (to the metre), the first drawn is widest and each next one
    // narrower, so that every colour shows as a stripe of the bundle.
    let mut level_count: std::collections::BTreeMap<i64, usize> = Default::default();
    let level = |c: &Series| c.points.first().map_or(i64::MIN, |p| p.1.round() as i64);
    for c in &coloured {
        *level_count.entry(level(c)).or_default() += 1;
    }
    let mut rank: std::collections::BTreeMap<i64, usize> = Default::default();
    let mut widths = Vec::with_capacity(coloured.len());
    for c in &coloured {
        let (k, r) = (level_count[&level(c)], rank.entry(level(c)).or_default());
        widths.push(2 + 2 * (k - 1 - *r).min(3) as u32);
        *r += 1;
    }
    let mut coloured: Vec<Series> = coloured
        .into_iter()
        .zip(widths)
        .map(|(c, w)| c.with_width(w))
        .collect();
    coloured.sort_by_key(|c| std::cmp::Reverse(c.width));
    series.append(&mut coloured);

    let dark = (50, 50, 50);
    let mut options = ChartOptions {
        marks: vec![
            Marks {
                name: "climb command".to_owned(),
                shape: MarkShape::TriangleUp,
                colour: dark,
                points: climbs,
            },
            Marks {
                name: "descend command".to_owned(),
                shape: MarkShape::TriangleDown,
                colour: dark,
                points: descents,
            },
            Marks {
                name: "return to route".to_owned(),
                shape: MarkShape::Circle,
                colour: (255, 255, 255),
                points: returns,
            },
        ],
        ..ChartOptions::default()
    };
    if series.iter().any(|s| s.name.is_empty()) {
        options.notes.push("grey: the other UAVs".to_owned());
    }
    (series, options)
}
