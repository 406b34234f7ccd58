//! The trajectories seen from above (the paper's Fig. 4 without the height): where each UAV
//! flew, where it manoeuvred, and where the conflicts were.

use std::path::Path;

use plotters::prelude::*;

use super::canvas::{self, ALERT, Area, DrawResult, Glyph, INK, LegendEntry, MarkShape, TA_FILL};
use super::tracks::{Timeline, uav_name};
use super::{PlotError, title};
use crate::picture::EventKind;
use crate::picture::Mode;
use crate::sim::RunResult;

/// Above this many UAVs the legend does not list them one by one (their ids are on the plot).
const LEGEND_MAX_UAVS: usize = 12;

/// Up to this many UAVs every start is labelled; above it only where a label fits without
/// covering another.
pub(crate) const LABEL_ALL_UP_TO: usize = 30;

/// Above this many UAVs the plot is crowded: UAVs that never left cruise are thin and grey
/// and every line and mark is smaller, so that the manoeuvres stand out instead of a solid
/// mass of colour.
pub(crate) const CROWDED: usize = 40;

/// Writes the top view of `run` to `path` (`trajectories_xy.svg` in [`write_run_plots`]).
///
/// [`write_run_plots`]: super::write_run_plots
///
/// x east and y north at one scale (a metre is as long on both axes, so crossing angles are
/// true); one colour per UAV, its id at its start (in crowded plots of more than 30 UAVs, where
/// it fits); a disc at each start and a square at each
/// goal; the legs flown in `avoid` mode thick and in `return` mode thick dashed; a yellow
/// diamond at the midpoint of the two UAVs of each traffic alert when it begins and a red
/// cross where each loss of separation came closest. Above 40 UAVs the UAVs that never
/// manoeuvred are thin grey lines under the others, and lines and marks are smaller.
///
/// # Errors
/// [`PlotError::Io`] if the file cannot be written, [`PlotError::Draw`] if drawing fails.
pub fn trajectories_xy(run: &RunResult, path: &Path) -> Result<(), PlotError> {
    let timeline = Timeline::new(run);
    canvas::render(path, canvas::SIZE, |root| draw(root, run, &timeline))
}

/// The legs of one track flown in `mode`, as polylines: the leg from sample k to k+1 is flown
/// in sample k's mode.
fn legs(track: &[(f64, f64, Mode)], mode: Mode) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for w in track.windows(2) {
        if w[0].2 == mode {
            if !open {
                out.push(vec![(w[0].0, w[0].1)]);
                open = true;
            }
            if let Some(leg) = out.last_mut() {
                leg.push((w[1].0, w[1].1));
            }
        } else {
            open = false;
        }
    }
    out
}

fn draw(root: &Area<'_>, run: &RunResult, timeline: &Timeline<'_>) -> DrawResult {
    let n = timeline.n;
    let tracks: Vec<Vec<(f64, f64, Mode)>> = (0..n)
        .map(|i| {
            timeline
                .track(i)
                .map(|r| (r.pos.x, r.pos.y, r.mode))
                .collect()
        })
        .collect();
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let start = |i: usize| {
        run.starts
            .get(i)
            .map(|p| (p.x, p.y))
            .or_else(|| tracks[i].first().map(|p| (p.0, p.1)))
            .filter(finite)
    };
    let goal = |i: usize| run.goals.get(i).map(|p| (p.x, p.y)).filter(finite);

    let mut ta_points = Vec::new();
    let mut los_points = Vec::new();
    for e in &run.events {
        match &e.kind {
            EventKind::Ta { pair: (i, j) } => {
                if let (Some(a), Some(b)) =
                    (timeline.position_at(*i, e.t), timeline.position_at(*j, e.t))
                {
                    let m = 0.5 * (a + b);
                    ta_points.push((m.x, m.y));
                }
            }
            EventKind::Los {
                pair: (i, j),
                duration_s,
                ..
            } => {
                let t1 = e.t + duration_s.max(0.0);
                let closest = timeline.pair_closest(*i, *j, e.t, t1).map(|c| c.2);
                let at_start = || {
                    Some(0.5 * (timeline.position_at(*i, e.t)? + timeline.position_at(*j, e.t)?))
                };
                if let Some(m) = closest.or_else(at_start) {
                    los_points.push((m.x, m.y));
                }
            }
            _ => {}
        }
    }
    ta_points.retain(finite);
    los_points.retain(finite);

    let mut entries: Vec<LegendEntry> = Vec::new();
    if n <= LEGEND_MAX_UAVS {
        for i in 0..n {
            entries.push(LegendEntry::new(
                Glyph::Line {
                    colour: canvas::rgb(canvas::palette(i)),
                    width: 2,
                    dashed: false,
                },
                uav_name(run, i),
            ));
        }
    }
    let grey = RGBColor(120, 120, 120);
    entries.extend([
        LegendEntry::new(
            Glyph::Mark {
                shape: MarkShape::Circle,
                fill: grey,
                outline: Some(INK),
            },
            "start",
        ),
        LegendEntry::new(
            Glyph::Mark {
                shape: MarkShape::Square,
                fill: grey,
                outline: Some(INK),
            },
            "goal",
        ),
        LegendEntry::new(
            Glyph::Line {
                colour: grey,
                width: 6,
                dashed: false,
            },
            "avoid manoeuvre",
        ),
        LegendEntry::new(
            Glyph::Line {
                colour: grey,
                width: 4,
                dashed: true,
            },
            "return to route",
        ),
        LegendEntry::new(
            Glyph::Mark {
                shape: MarkShape::Diamond,
                fill: TA_FILL,
                outline: Some(INK),
            },
            format!("TA, pair midpoint ({})", ta_points.len()),
        ),
        LegendEntry::new(
            Glyph::Mark {
                shape: MarkShape::Cross,
                fill: ALERT,
                outline: None,
            },
            format!("LoS, closest point ({})", los_points.len()),
        ),
    ]);
    if n > CROWDED {
        entries.push(LegendEntry::new(
            Glyph::Line {
                colour: RGBColor(200, 200, 200),
                width: 1,
                dashed: false,
            },
            "never manoeuvred",
        ));
    }

    let heading = title("Trajectories seen from above", run);
    let (area, legend_area) = canvas::layout(root, &heading, canvas::legend_width(&entries))?;

    let xs = tracks.iter().flatten().map(|p| p.0);
    let ys = tracks.iter().flatten().map(|p| p.1);
    let marks: Vec<(f64, f64)> = (0..n)
        .flat_map(|i| [start(i), goal(i)])
        .flatten()
        .chain(ta_points.iter().copied())
        .chain(los_points.iter().copied())
        .collect();
    let x = canvas::padded(
        canvas::union(
            canvas::extent(xs),
            canvas::extent(marks.iter().map(|p| p.0)),
        ),
        0.06,
        20.0,
    );
    let y = canvas::padded(
        canvas::union(
            canvas::extent(ys),
            canvas::extent(marks.iter().map(|p| p.1)),
        ),
        0.06,
        20.0,
    );
    // The plotting area's size is known only once a chart is laid out: lay one out to measure,
    // then build the real one with equal scales.
    let px = canvas::cartesian(&area, x, y)?
        .plotting_area()
        .dim_in_pixel();
    let (x, y) = canvas::equal_aspect(x, y, px);
    let mut chart = canvas::cartesian(&area, x, y)?;
    canvas::mesh(&mut chart, "x, east (m)", "y, north (m)")?;
    let scale = canvas::scale(&chart, x, y);

    let crowded = n > CROWDED;
    let manoeuvred = |track: &[(f64, f64, Mode)]| {
        track
            .iter()
            .any(|p| matches!(p.2, Mode::Avoid | Mode::Return))
    };
    let colour_of = |i: usize| {
        if crowded && !manoeuvred(&tracks[i]) {
            RGBColor(200, 200, 200)
        } else {
            canvas::rgb(canvas::palette(i))
        }
    };
    let (w_line, w_avoid, w_return) = if crowded { (1, 3, 2) } else { (2, 6, 4) };
    // Grey tracks first, so that the coloured ones are drawn over them.
    let mut order: Vec<usize> = (0..n).collect();
    if crowded {
        order.sort_by_key(|&i| manoeuvred(&tracks[i]));
    }
    for &i in &order {
        let track = &tracks[i];
        let colour = colour_of(i);
        let line: Vec<(f64, f64)> = track.iter().map(|p| (p.0, p.1)).collect();
        chart.draw_series(LineSeries::new(
            canvas::simplify(&line, scale, 0.3),
            colour.stroke_width(w_line),
        ))?;
        for leg in legs(track, Mode::Avoid) {
            chart.draw_series(LineSeries::new(
                canvas::simplify(&leg, scale, 0.3),
                colour.stroke_width(w_avoid),
            ))?;
        }
        for leg in legs(track, Mode::Return) {
            chart.draw_series(DashedLineSeries::new(
                canvas::simplify(&leg, scale, 0.3),
                10,
                6,
                colour.stroke_width(w_return),
            ))?;
        }
    }
    let (r_start, r_goal, outline) = if crowded {
        (2, 2, None)
    } else {
        (6, 5, Some(INK))
    };

    let mut labels = canvas::Labels::new(root.dim_in_pixel());
    let starts: Vec<Option<(i32, i32)>> = (0..n)
        .map(|i| start(i).map(|s| chart.backend_coord(&s)))
        .collect();
    let goals: Vec<Option<(i32, i32)>> = (0..n)
        .map(|i| goal(i).map(|g| chart.backend_coord(&g)))
        .collect();
    for at in starts.iter().chain(&goals).flatten() {
        labels.avoid(*at, 6);
    }
    for p in ta_points.iter().chain(&los_points) {
        labels.avoid(chart.backend_coord(p), 7);
    }
    for (i, at) in goals.iter().enumerate() {
        if let Some(at) = *at {
            canvas::marker(root, at, MarkShape::Square, r_goal, colour_of(i), outline)?;
        }
    }
    for (i, at) in starts.iter().enumerate() {
        let colour = colour_of(i);
        if let Some(at) = *at {
            canvas::marker(root, at, MarkShape::Circle, r_start, colour, outline)?;
            let name = uav_name(run, i);
            let spot = if n <= LABEL_ALL_UP_TO {
                Some(labels.place(at, &name, 15.0, 9))
            } else {
                labels.place_if_free(at, &name, 15.0, 9)
            };
            if let Some(spot) = spot {
                spot.draw(root, name, 15.0, colour)?;
            }
        }
    }
    for p in &ta_points {
        canvas::marker(
            root,
            chart.backend_coord(p),
            MarkShape::Diamond,
            if crowded { 3 } else { 6 },
            TA_FILL,
            outline,
        )?;
    }
    for p in &los_points {
        canvas::marker(
            root,
            chart.backend_coord(p),
            MarkShape::Cross,
            8,
            ALERT,
            None,
        )?;
    }

    if let Some(legend_area) = legend_area {
        canvas::legend(&legend_area, &entries)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plot_legs_follow_the_mode_of_their_first_sample() {
        let track = [
            (0.0, 0.0, Mode::Cruise),
            (1.0, 0.0, Mode::Avoid),
            (2.0, 0.0, Mode::Avoid),
            (3.0, 0.0, Mode::Cruise),
            (4.0, 0.0, Mode::Avoid),
        ];
        assert_eq!(
            legs(&track, Mode::Avoid),
            vec![vec![(1.0, 0.0), (2.0, 0.0), (3.0, 0.0)]]
        );
        assert!(legs(&track, Mode::Return).is_empty());
        assert!(legs(&[], Mode::Avoid).is_empty());
    }
}
