//! The threat network at the first alert (the paper's Fig. 6): who threatens whom, how much,
//! and which UAV was chosen to manoeuvre.

use std::path::Path;

use plotters::prelude::*;

use super::canvas::{self, ALERT, Area, DrawResult, Glyph, INK, LegendEntry, MarkShape};
use super::tracks::uav_name;
use super::trajectories::LABEL_ALL_UP_TO;
use super::{PlotError, title};
use crate::sim::{NetworkSnapshot, RunResult};

/// Edges are drawn from 1 px (weakest) to this width (strongest ω of the snapshot).
const MAX_EDGE_PX: f64 = 7.0;

/// The legend lists at most this many edges, strongest first.
const LIST_EDGES: usize = 8;

/// The view extends this far (m) at least around the threatened UAVs.
const MIN_PAD_M: f64 = 100.0;

/// The colour of edges that are not in alert.
const EDGE: RGBColor = RGBColor(110, 140, 185);

/// The halo of the collision space.
const SPACE: RGBColor = RGBColor(255, 170, 60);

/// The key node's star.
const KEY: RGBColor = RGBColor(255, 215, 0);

/// Writes the threat network `snapshot` of `run` to `path` (`network.svg` in
/// [`write_run_plots`](super::write_run_plots), from [`RunResult::first_alert`]).
///
/// The view is fitted to the threatened UAVs (those with an edge, in the collision space or
/// chosen), since in a large airspace they would otherwise be a blur; other UAVs are drawn
/// where they fall inside it and counted in the legend otherwise. UAVs are at their horizontal
/// positions (equal scales), labelled with their ids (above 30 UAVs in view, where a label
/// fits); every edge is a line whose width grows
/// with its weight ω, red for pairs in traffic alert; an orange halo marks the collision space;
/// the key node is a star labelled `key: <id>`. The legend lists the strongest edges with ω.
///
/// # Errors
/// [`PlotError::Io`] if the file cannot be written, [`PlotError::Draw`] if drawing fails.
pub fn network(run: &RunResult, snapshot: &NetworkSnapshot, path: &Path) -> Result<(), PlotError> {
    canvas::render(path, canvas::SIZE, |root| draw(root, run, snapshot))
}

/// An edge to draw: its ends, ω and whether the pair is in alert.
struct Edge {
    i: usize,
    j: usize,
    w: f64,
    alert: bool,
}

fn draw(root: &Area<'_>, run: &RunResult, snap: &NetworkSnapshot) -> DrawResult {
    let n = snap.positions.len();
    let shown = |i: usize| {
        i < n
            && snap.active.get(i).copied().unwrap_or(true)
            && snap.positions[i].truncate().is_finite()
    };
    let xy = |i: usize| (snap.positions[i].x, snap.positions[i].y);
    let in_alert = |i: usize, j: usize| {
        snap.alerts
            .iter()
            .any(|&(a, b)| (a, b) == (i, j) || (b, a) == (i, j))
    };
    let mut edges: Vec<Edge> = snap
        .edges
        .iter()
        .filter(|&&(i, j, w)| i != j && shown(i) && shown(j) && w.is_finite())
        .map(|&(i, j, w)| Edge {
            i,
            j,
            w,
            alert: in_alert(i, j),
        })
        .collect();
    // Strongest first for the legend; drawn calm first, alerts over them.
    edges.sort_by(|a, b| {
        b.w.abs()
            .total_cmp(&a.w.abs())
            .then((a.i, a.j).cmp(&(b.i, b.j)))
    });
    let max_w = edges.first().map_or(0.0, |e| e.w.abs());
    let width = |w: f64| {
        let frac = if max_w > 0.0 { w.abs() / max_w } else { 0.0 };
        1 + (frac * (MAX_EDGE_PX - 1.0)).round() as u32
    };
    let edge_colour = |e: &Edge| if e.alert { ALERT } else { EDGE };

    let nodes: Vec<usize> = (0..n).filter(|&i| shown(i)).collect();
    let mut focus: Vec<usize> = edges
        .iter()
        .flat_map(|e| [e.i, e.j])
        .chain(snap.collision_space.iter().copied())
        .chain(snap.key_node)
        .filter(|&i| shown(i))
        .collect();
    if focus.is_empty() {
        focus.clone_from(&nodes);
    }

    let mut entries = vec![
        LegendEntry::new(
            Glyph::Mark {
                shape: MarkShape::Circle,
                fill: RGBColor(120, 120, 120),
                outline: Some(INK),
            },
            "UAV",
        ),
        LegendEntry::new(
            Glyph::Mark {
                shape: MarkShape::Star,
                fill: KEY,
                outline: Some(INK),
            },
            "key node",
        ),
        LegendEntry::new(
            Glyph::Patch {
                colour: SPACE,
                opacity: 0.45,
            },
            "collision space",
        ),
        LegendEntry::new(
            Glyph::Line {
                colour: ALERT,
                width: 3,
                dashed: false,
            },
            "edge in traffic alert",
        ),
        LegendEntry::new(
            Glyph::Line {
                colour: EDGE,
                width: 3,
                dashed: false,
            },
            "threat edge",
        ),
        LegendEntry::new(Glyph::Blank, "width grows with ω"),
        LegendEntry::new(Glyph::Blank, ""),
        LegendEntry::new(
            Glyph::Blank,
            format!(
                "edges: {}, in alert: {}",
                edges.len(),
                edges.iter().filter(|e| e.alert).count()
            ),
        ),
    ];
    if !edges.is_empty() {
        entries.push(LegendEntry::new(Glyph::Blank, "strongest, ω (1/s):"));
    }
    for e in edges.iter().take(LIST_EDGES) {
        entries.push(LegendEntry::new(
            Glyph::Line {
                colour: edge_colour(e),
                width: width(e.w),
                dashed: false,
            },
            format!(
                "{}–{}  {}",
                uav_name(run, e.i),
                uav_name(run, e.j),
                canvas::number(e.w, 4)
            ),
        ));
    }
    if edges.len() > LIST_EDGES {
        entries.push(LegendEntry::new(
            Glyph::Blank,
            format!("… {} more", edges.len() - LIST_EDGES),
        ));
    }

    let what = format!(
        "Threat network at first alert, t = {} s",
        canvas::number(snap.t, 1)
    );
    // Room for the line about hidden UAVs, known only once the view is.
    let mut sizing = entries.clone();
    sizing.push(LegendEntry::new(
        Glyph::Blank,
        format!("{} UAVs outside the view", nodes.len()),
    ));
    let (area, legend_area) =
        canvas::layout(root, &title(&what, run), canvas::legend_width(&sizing))?;

    let x = canvas::padded(
        canvas::extent(focus.iter().map(|&i| xy(i).0)),
        0.15,
        MIN_PAD_M,
    );
    let y = canvas::padded(
        canvas::extent(focus.iter().map(|&i| xy(i).1)),
        0.15,
        MIN_PAD_M,
    );
    let px = canvas::cartesian(&area, x, y)?
        .plotting_area()
        .dim_in_pixel();
    let (x, y) = canvas::equal_aspect(x, y, px);
    let visible = |i: usize| {
        let (a, b) = xy(i);
        a >= x.0 && a <= x.1 && b >= y.0 && b <= y.1
    };
    let hidden = nodes.iter().filter(|&&i| !visible(i)).count();
    if hidden > 0 {
        entries.push(LegendEntry::new(
            Glyph::Blank,
            format!("{hidden} UAVs outside the view"),
        ));
    }

    let mut chart = canvas::cartesian(&area, x, y)?;
    canvas::mesh(&mut chart, "x, east (m)", "y, north (m)")?;

    for &i in snap.collision_space.iter().filter(|&&i| shown(i)) {
        root.draw(&Circle::new(
            chart.backend_coord(&xy(i)),
            18,
            SPACE.mix(0.45).filled(),
        ))?;
    }
    for alerting in [false, true] {
        for e in edges.iter().rev().filter(|e| e.alert == alerting) {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![xy(e.i), xy(e.j)],
                edge_colour(e).stroke_width(width(e.w)),
            )))?;
        }
    }

    let mut labels = canvas::Labels::new(root.dim_in_pixel());
    let on_screen: Vec<(usize, (i32, i32))> = nodes
        .iter()
        .filter(|&&i| visible(i))
        .map(|&i| (i, chart.backend_coord(&xy(i))))
        .collect();
    for &(i, at) in &on_screen {
        labels.avoid(at, if snap.key_node == Some(i) { 15 } else { 7 });
    }
    for &(i, at) in &on_screen {
        let is_key = snap.key_node == Some(i);
        if is_key {
            canvas::marker(root, at, MarkShape::Star, 15, KEY, Some(INK))?;
        } else {
            canvas::marker(
                root,
                at,
                MarkShape::Circle,
                7,
                canvas::rgb(canvas::palette(i)),
                Some(INK),
            )?;
        }
    }
    // The key node's label first: it must not be the one squeezed out.
    let key_first = on_screen
        .iter()
        .filter(|(i, _)| snap.key_node == Some(*i))
        .chain(on_screen.iter().filter(|(i, _)| snap.key_node != Some(*i)));
    for &(i, at) in key_first {
        let is_key = snap.key_node == Some(i);
        let (label, size, gap) = if is_key {
            (format!("key: {}", uav_name(run, i)), 17.0, 16)
        } else {
            (uav_name(run, i), 15.0, 9)
        };
        let spot = if is_key || on_screen.len() <= LABEL_ALL_UP_TO {
            Some(labels.place(at, &label, size, gap))
        } else {
            labels.place_if_free(at, &label, size, gap)
        };
        if let Some(spot) = spot {
            spot.draw(root, label, size, INK)?;
        }
    }

    if let Some(legend_area) = legend_area {
        canvas::legend(&legend_area, &entries)?;
    }
    Ok(())
}
