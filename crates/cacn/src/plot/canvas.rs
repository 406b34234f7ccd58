//! The drawing machinery every plot shares: the embedded font, rendering an SVG document to a
//! file, the palette, axis ranges, markers, the title and the legend panel.
//!
//! Everything here works in one of two coordinate systems: data coordinates inside a chart, or
//! pixel coordinates of the whole image (the root area), which is where markers and text that
//! must keep their size are drawn.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};

use super::PlotError;

/// A drawing area in pixel coordinates.
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
/// A chart with linear axes in data coordinates.
pub(crate) type Chart<'b, 'a> =
    ChartContext<'b, SVGBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
/// What a drawing operation fails with (the SVG backend's error is an I/O error).
pub(crate) type DrawError = DrawingAreaErrorKind<std::io::Error>;
/// The result of a drawing operation.
pub(crate) type DrawResult<T = ()> = Result<T, DrawError>;

/// A colour as (red, green, blue).
pub type Rgb = (u8, u8, u8);

/// The size of every plot (px): large enough for nine UAVs and their labels.
pub const SIZE: (u32, u32) = (900, 700);

/// The only font family used: registered from the embedded file, so text is measured the same
/// on a machine without system fonts, and SVG viewers fall back to their own sans-serif.
pub(crate) const FAMILY: &str = "sans-serif";

/// DejaVu Sans, shipped with the crate (its licence is beside it in `assets/`).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Registers the embedded font once per process; plotters looks fonts up by family name and
/// fails on every text element when none is registered.
fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok =
        *REGISTERED.get_or_init(|| register_font(FAMILY, FontStyle::Normal, FONT_BYTES).is_ok());
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// Draws into an in-memory SVG document of `size` on a white background, then writes it to
/// `path` in one go.
///
/// Rendering into a string (rather than letting plotters open the file) keeps a failed drawing
/// from leaving a half-written file and lets I/O errors carry the path. The document depends
/// only on what `draw` does, so the same input gives the same bytes.
pub(crate) fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> DrawResult,
) -> Result<(), PlotError> {
    ensure_font()?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)
            .and_then(|()| draw(&root))
            .and_then(|()| root.present())
            .map_err(|e| PlotError::Draw {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
    }
    std::fs::write(path, svg).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// The colour of series `i`: a ten-colour qualitative palette (Tableau's, with red replaced,
/// since red means an alert or a loss of separation here), repeating after ten.
pub fn palette(i: usize) -> Rgb {
    const COLOURS: [Rgb; 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (188, 189, 34),
        (23, 190, 207),
        (57, 59, 121),
        (99, 121, 57),
    ];
    COLOURS[i % COLOURS.len()]
}

/// Alerts, losses of separation and the separation line.
pub(crate) const ALERT: RGBColor = RGBColor(200, 0, 0);
/// Markers of traffic alerts.
pub(crate) const TA_FILL: RGBColor = RGBColor(255, 200, 0);
/// Text and outlines.
pub(crate) const INK: RGBColor = RGBColor(30, 30, 30);
/// Things in the background: UAVs not singled out, grid lines.
pub(crate) const MUTED: RGBColor = RGBColor(190, 190, 190);

/// The plotters colour of an [`Rgb`].
pub(crate) fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// A text style of the one family, `size` px, in `colour`, anchored at `pos`.
pub(crate) fn text(size: f64, colour: RGBColor, pos: Pos) -> TextStyle<'static> {
    TextStyle {
        font: (FAMILY, size).into_font(),
        color: colour.to_backend_color(),
        pos,
    }
}

/// Anchors: where a text's reference point is on the text.
pub(crate) const LEFT_MIDDLE: Pos = Pos {
    h_pos: HPos::Left,
    v_pos: VPos::Center,
};
pub(crate) const LEFT_BOTTOM: Pos = Pos {
    h_pos: HPos::Left,
    v_pos: VPos::Bottom,
};
pub(crate) const CENTER_MIDDLE: Pos = Pos {
    h_pos: HPos::Center,
    v_pos: VPos::Center,
};
pub(crate) const CENTER_TOP: Pos = Pos {
    h_pos: HPos::Center,
    v_pos: VPos::Top,
};
pub(crate) const RIGHT_BOTTOM: Pos = Pos {
    h_pos: HPos::Right,
    v_pos: VPos::Bottom,
};
pub(crate) const LEFT_TOP: Pos = Pos {
    h_pos: HPos::Left,
    v_pos: VPos::Top,
};
pub(crate) const RIGHT_TOP: Pos = Pos {
    h_pos: HPos::Right,
    v_pos: VPos::Top,
};
pub(crate) const RIGHT_MIDDLE: Pos = Pos {
    h_pos: HPos::Right,
    v_pos: VPos::Center,
};
pub(crate) const CENTER_BOTTOM: Pos = Pos {
    h_pos: HPos::Center,
    v_pos: VPos::Bottom,
};

/// The smallest and largest finite value, if any.
pub(crate) fn extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// The union of two optional extents.
pub(crate) fn union(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.max(b.1))),
        (a, b) => a.or(b),
    }
}

/// `range` widened by `frac` of its span on each side, and by at least `min_pad`, so that a
/// single value or a flat series still gets an axis of non-zero length (plotters needs one);
/// `(0, 1)` when there is no data at all.
pub(crate) fn padded(range: Option<(f64, f64)>, frac: f64, min_pad: f64) -> (f64, f64) {
    let Some((lo, hi)) = range else {
        return (0.0, 1.0);
    };
    let span = hi - lo;
    let tiny = 1e-9 * lo.abs().max(hi.abs()).max(1.0);
    let pad = if span > tiny {
        (span * frac).max(min_pad)
    } else {
        (lo.abs() * 0.05).max(min_pad).max(1.0)
    };
    (lo - pad, hi + pad)
}

/// `range` padded as by [`padded`] but starting at zero when the data are not negative: the
/// honest axis for distances and times.
pub(crate) fn padded_from_zero(range: Option<(f64, f64)>, frac: f64) -> (f64, f64) {
    match range {
        Some((lo, hi)) if lo >= 0.0 => {
            let (_, top) = padded(Some((0.0, hi)), frac, 0.0);
            (0.0, top)
        }
        other => padded(other, frac, 0.0),
    }
}

/// Widens one of the two ranges about its centre so that a metre is as many pixels along x as
/// along y in a plotting area of `px` pixels: a top view must not distort angles.
pub(crate) fn equal_aspect(
    x: (f64, f64),
    y: (f64, f64),
    px: (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (f64::from(px.0.max(1)), f64::from(px.1.max(1)));
    let per_px = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let widen = |r: (f64, f64), pixels: f64| {
        let mid = 0.5 * (r.0 + r.1);
        let half = 0.5 * per_px * pixels;
        (mid - half, mid + half)
    };
    (widen(x, w), widen(y, h))
}

/// Builds a chart with linear axes on `area`, with room for tick labels and axis names.
pub(crate) fn cartesian<'b, 'a>(
    area: &'b Area<'a>,
    x: (f64, f64),
    y: (f64, f64),
) -> DrawResult<Chart<'b, 'a>> {
    ChartBuilder::on(area)
        .margin(14)
        .margin_right(24)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
}

/// Draws the grid, the ticks and the axis names.
pub(crate) fn mesh(chart: &mut Chart<'_, '_>, x_desc: &str, y_desc: &str) -> DrawResult {
    let tick = |v: &f64| tick_label(*v);
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(text(15.0, INK, CENTER_MIDDLE))
        .axis_desc_style(text(17.0, INK, CENTER_MIDDLE))
        .bold_line_style(RGBColor(222, 222, 222))
        .max_light_lines(0)
        .axis_style(INK)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .draw()
}

/// A tick value without float noise ("0.30000000000000004") or a trailing ".0".
pub(crate) fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    let decimals = if v.abs() >= 100.0 {
        0
    } else if v.abs() >= 1.0 {
        2
    } else {
        4
    };
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// A number for a label: at most `decimals` decimals, no trailing zeros.
pub(crate) fn number(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// Splits `root` into the title strip, the plotting area and, when `legend_width > 0`, a
/// legend panel on the right; draws the title.
pub(crate) fn layout<'a>(
    root: &Area<'a>,
    title: &str,
    legend_width: u32,
) -> DrawResult<(Area<'a>, Option<Area<'a>>)> {
    let (w, _) = root.dim_in_pixel();
    let (head, body) = root.split_vertically(48);
    // Shrink long titles rather than let them run off the image (≈0.55 em per character).
    let chars = title.chars().count().max(1) as f64;
    let size = (f64::from(w) * 0.92 / (0.55 * chars)).clamp(12.0, 22.0);
    head.draw(&Text::new(
        title.to_owned(),
        (i32::try_from(w / 2).unwrap_or(0), 26),
        text(size, INK, CENTER_MIDDLE),
    ))?;
    if legend_width == 0 {
        return Ok((body, None));
    }
    let (bw, _) = body.dim_in_pixel();
    let (plot, legend) = body.split_horizontally(bw.saturating_sub(legend_width));
    Ok((plot, Some(legend)))
}

/// The shapes of point markers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkShape {
    /// A disc.
    Circle,
    /// A square.
    Square,
    /// A diamond.
    Diamond,
    /// A triangle pointing up (a climb).
    TriangleUp,
    /// A triangle pointing down (a descent).
    TriangleDown,
    /// A thick ×.
    Cross,
    /// A five-pointed star.
    Star,
}

/// Draws a marker of half-size `r` px centred at pixel `at` of `area`, filled with `fill`, with
/// a thin `outline` if given (a cross is drawn in `fill` only).
pub(crate) fn marker(
    area: &Area<'_>,
    at: (i32, i32),
    shape: MarkShape,
    r: i32,
    fill: RGBColor,
    outline: Option<RGBColor>,
) -> DrawResult {
    let (x, y) = at;
    let polygon: Vec<(i32, i32)> = match shape {
        MarkShape::Circle => {
            area.draw(&Circle::new(at, r, fill.filled()))?;
            if let Some(o) = outline {
                area.draw(&Circle::new(at, r, o.stroke_width(1)))?;
            }
            return Ok(());
        }
        MarkShape::Cross => {
            let style = fill.stroke_width(3);
            area.draw(&PathElement::new(
                vec![(x - r, y - r), (x + r, y + r)],
                style,
            ))?;
            area.draw(&PathElement::new(
                vec![(x - r, y + r), (x + r, y - r)],
                style,
            ))?;
            return Ok(());
        }
        MarkShape::Square => vec![
            (x - r, y - r),
            (x + r, y - r),
            (x + r, y + r),
            (x - r, y + r),
        ],
        MarkShape::Diamond => vec![
            (x, y - r - 1),
            (x + r + 1, y),
            (x, y + r + 1),
            (x - r - 1, y),
        ],
        MarkShape::TriangleUp => vec![(x, y - r - 1), (x + r + 1, y + r), (x - r - 1, y + r)],
        MarkShape::TriangleDown => vec![(x, y + r + 1), (x + r + 1, y - r), (x - r - 1, y - r)],
        MarkShape::Star => (0..10)
            .map(|k| {
                let radius = if k % 2 == 0 {
                    f64::from(r)
                } else {
                    f64::from(r) * 0.45
                };
                let angle = std::f64::consts::PI * (f64::from(k) / 5.0 - 0.5);
                (
                    x + (radius * angle.cos()).round() as i32,
                    y + (radius * angle.sin()).round() as i32,
                )
            })
            .collect(),
    };
    area.draw(&Polygon::new(polygon.clone(), fill.filled()))?;
    if let Some(o) = outline {
        let mut ring = polygon;
        ring.push(ring[0]);
        area.draw(&PathElement::new(ring, o.stroke_width(1)))?;
    }
    Ok(())
}

/// What a legend entry shows beside its label.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Glyph {
    /// A line sample.
    Line {
        colour: RGBColor,
        width: u32,
        dashed: bool,
    },
    /// A marker.
    Mark {
        shape: MarkShape,
        fill: RGBColor,
        outline: Option<RGBColor>,
    },
    /// A filled patch (a band, a highlighted area).
    Patch { colour: RGBColor, opacity: f64 },
    /// A line over a filled patch: a series with its band.
    LineOnPatch { colour: RGBColor, opacity: f64 },
    /// Nothing: a line of text only.
    Blank,
}

/// One line of a legend.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendEntry {
    pub glyph: Glyph,
    pub label: String,
}

impl LegendEntry {
    pub fn new(glyph: Glyph, label: impl Into<String>) -> Self {
        Self {
            glyph,
            label: label.into(),
        }
    }
}

/// The longest label a legend shows in full; longer ones are cut with an ellipsis so that the
/// panel stays narrow.
const LEGEND_MAX_CHARS: usize = 30;

/// The width (px) of a legend panel for `entries`; 0 for none.
pub(crate) fn legend_width(entries: &[LegendEntry]) -> u32 {
    let chars = entries
        .iter()
        .map(|e| e.label.chars().count().min(LEGEND_MAX_CHARS + 1))
        .max();
    match chars {
        None => 0,
        Some(c) => (52 + 8 * c as u32).clamp(110, 290),
    }
}

/// Draws `entries` top-down in the legend panel `area`; what does not fit is summarised as
/// "… n more".
pub(crate) fn legend(area: &Area<'_>, entries: &[LegendEntry]) -> DrawResult {
    const ROW: i32 = 24;
    let (_, h) = area.dim_in_pixel();
    let rows_fit = ((i32::try_from(h).unwrap_or(i32::MAX) - 40) / ROW).max(1) as usize;
    let shown = if entries.len() > rows_fit {
        rows_fit - 1
    } else {
        entries.len()
    };
    let style = text(14.0, INK, LEFT_MIDDLE);
    for (k, entry) in entries.iter().take(shown).enumerate() {
        let y = 30 + ROW * k as i32;
        match entry.glyph {
            Glyph::Line {
                colour,
                width,
                dashed,
            } => {
                let s = colour.stroke_width(width);
                if dashed {
                    area.draw(&PathElement::new(vec![(6, y), (13, y)], s))?;
                    area.draw(&PathElement::new(vec![(18, y), (25, y)], s))?;
                    area.draw(&PathElement::new(vec![(30, y), (34, y)], s))?;
                } else {
                    area.draw(&PathElement::new(vec![(6, y), (34, y)], s))?;
                }
            }
            Glyph::Mark {
                shape,
                fill,
                outline,
            } => marker(area, (20, y), shape, 6, fill, outline)?,
            Glyph::Patch { colour, opacity } => {
                area.draw(&Rectangle::new(
                    [(6, y - 7), (34, y + 7)],
                    colour.mix(opacity).filled(),
                ))?;
            }
            Glyph::LineOnPatch { colour, opacity } => {
                area.draw(&Rectangle::new(
                    [(6, y - 7), (34, y + 7)],
                    colour.mix(opacity).filled(),
                ))?;
                area.draw(&PathElement::new(
                    vec![(6, y), (34, y)],
                    colour.stroke_width(2),
                ))?;
            }
            Glyph::Blank => {}
        }
        area.draw(&Text::new(shorten(&entry.label), (42, y), style.clone()))?;
    }
    if shown < entries.len() {
        let y = 30 + ROW * shown as i32;
        area.draw(&Text::new(
            format!("… {} more", entries.len() - shown),
            (42, y),
            style,
        ))?;
    }
    Ok(())
}

/// `label` cut to [`LEGEND_MAX_CHARS`] characters.
fn shorten(label: &str) -> String {
    if label.chars().count() <= LEGEND_MAX_CHARS {
        label.to_owned()
    } else {
        let mut s: String = label.chars().take(LEGEND_MAX_CHARS - 1).collect();
        s.push('…');
        s
    }
}

/// Ramer–Douglas–Peucker simplification of a polyline, measured in pixels: drops the points
/// that lie within `eps_px` of the line their kept neighbours span.
///
/// Straight cruise legs are hundreds of collinear samples; keeping them would make each SVG
/// megabytes large without changing a pixel. `px_per_unit` converts data units to pixels along
/// x and y. Deterministic; O(n log n) typical, O(n²) worst case.
pub(crate) fn simplify(
    points: &[(f64, f64)],
    px_per_unit: (f64, f64),
    eps_px: f64,
) -> Vec<(f64, f64)> {
    if points.len() <= 2 {
        return points.to_vec();
    }
    let px = |p: (f64, f64)| (p.0 * px_per_unit.0, p.1 * px_per_unit.1);
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut stack = vec![(0, points.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (pa, pb) = (px(points[a]), px(points[b]));
        let (dx, dy) = (pb.0 - pa.0, pb.1 - pa.1);
        let len = dx.hypot(dy);
        let mut worst = (0.0, a);
        for (k, &p) in points.iter().enumerate().take(b).skip(a + 1) {
            let q = px(p);
            let d = if len > 1e-12 {
                ((q.0 - pa.0) * dy - (q.1 - pa.1) * dx).abs() / len
            } else {
                (q.0 - pa.0).hypot(q.1 - pa.1)
            };
            if d > worst.0 {
                worst = (d, k);
            }
        }
        if worst.0 > eps_px {
            keep[worst.1] = true;
            stack.push((a, worst.1));
            stack.push((worst.1, b));
        }
    }
    points
        .iter()
        .zip(keep)
        .filter_map(|(&p, k)| k.then_some(p))
        .collect()
}

/// A pixel rectangle (left, top, right, bottom).
type Rect = (i32, i32, i32, i32);

/// Places text labels beside points so that they overlap each other and the registered
/// markers as little as possible: each label tries eight spots around its point (NE first)
/// and takes the first free one, or the least covered. Greedy and deterministic.
pub(crate) struct Labels {
    taken: Vec<Rect>,
    bounds: Rect,
}

impl Labels {
    /// A placer for labels inside the image of `size` pixels.
    pub fn new(size: (u32, u32)) -> Self {
        let w = i32::try_from(size.0).unwrap_or(i32::MAX);
        let h = i32::try_from(size.1).unwrap_or(i32::MAX);
        Self {
            taken: Vec::new(),
            bounds: (0, 0, w, h),
        }
    }

    /// Keeps labels off a marker of half-size `r` at `at`.
    pub fn avoid(&mut self, at: (i32, i32), r: i32) {
        self.taken.push((at.0 - r, at.1 - r, at.0 + r, at.1 + r));
    }

    /// Where to draw `label` at font `size` beside the point `at`, `gap` pixels away. The spot
    /// is then taken.
    pub fn place(&mut self, at: (i32, i32), label: &str, size: f64, gap: i32) -> Placed {
        self.best(at, label, size, gap, true).0
    }

    /// Like [`Labels::place`], but only if some spot is entirely free; crowded plots label what
    /// they can rather than print ids over each other.
    pub fn place_if_free(
        &mut self,
        at: (i32, i32),
        label: &str,
        size: f64,
        gap: i32,
    ) -> Option<Placed> {
        let (placed, cost) = self.best(at, label, size, gap, false);
        (cost == 0).then_some(placed)
    }

    /// The least covered spot for a label and its cost; taken if `take` or if free.
    fn best(
        &mut self,
        at: (i32, i32),
        label: &str,
        size: f64,
        gap: i32,
        take: bool,
    ) -> (Placed, i64) {
        // Width as the SVG will show it: plotters measures at `size` but writes size/1.24.
        let (w, h) = (FAMILY, size).into_font().box_size(label).map_or(
            (label.chars().count() as f64 * size * 0.5, size * 0.8),
            |(w, h)| (f64::from(w) / 1.24, f64::from(h)),
        );
        let (w, h) = (w.ceil() as i32 + 2, h.ceil() as i32 + 2);
        let (x, y) = at;
        let candidates = [
            (
                (x + gap, y - gap / 2),
                LEFT_BOTTOM,
                (x + gap, y - gap / 2 - h),
            ),
            (
                (x - gap, y - gap / 2),
                RIGHT_BOTTOM,
                (x - gap - w, y - gap / 2 - h),
            ),
            ((x + gap, y + gap / 2), LEFT_TOP, (x + gap, y + gap / 2)),
            (
                (x - gap, y + gap / 2),
                RIGHT_TOP,
                (x - gap - w, y + gap / 2),
            ),
            ((x + gap + 2, y), LEFT_MIDDLE, (x + gap + 2, y - h / 2)),
            ((x - gap - 2, y), RIGHT_MIDDLE, (x - gap - 2 - w, y - h / 2)),
            (
                (x, y - gap - 2),
                CENTER_BOTTOM,
                (x - w / 2, y - gap - 2 - h),
            ),
            ((x, y + gap + 2), CENTER_TOP, (x - w / 2, y + gap + 2)),
        ];
        let overlap = |a: Rect, b: Rect| {
            let dx = (a.2.min(b.2) - a.0.max(b.0)).max(0);
            let dy = (a.3.min(b.3) - a.1.max(b.1)).max(0);
            i64::from(dx) * i64::from(dy)
        };
        let cost = |r: Rect| {
            let covered: i64 = self.taken.iter().map(|&t| overlap(r, t)).sum();
            let area = i64::from(r.2 - r.0) * i64::from(r.3 - r.1);
            // Leaving the image is worse than covering another label.
            covered + 4 * (area - overlap(r, self.bounds))
        };
        let (pos, anchor, rect, cost) = candidates
            .iter()
            .map(|&(pos, anchor, (l, t))| {
                let rect = (l, t, l + w, t + h);
                (pos, anchor, rect, cost(rect))
            })
            .min_by_key(|c| c.3)
            .unwrap_or(((x + gap, y), LEFT_MIDDLE, (x, y, x, y), 0));
        if take || cost == 0 {
            self.taken.push(rect);
        }
        (Placed { pos, anchor, rect }, cost)
    }
}

/// Where a label goes: its text position, anchor and the pixels it covers.
#[derive(Clone, Copy)]
pub(crate) struct Placed {
    pos: (i32, i32),
    anchor: Pos,
    rect: Rect,
}

impl Placed {
    /// Draws `label` here at font `size` in `colour` on a translucent white backing, which keeps
    /// it legible over lines.
    pub fn draw(&self, area: &Area<'_>, label: String, size: f64, colour: RGBColor) -> DrawResult {
        let (l, t, r, b) = self.rect;
        area.draw(&Rectangle::new([(l, t), (r, b)], WHITE.mix(0.7).filled()))?;
        area.draw(&Text::new(label, self.pos, text(size, colour, self.anchor)))
    }
}

/// Pixels per data unit along x and y of `chart`.
pub(crate) fn scale(chart: &Chart<'_, '_>, x: (f64, f64), y: (f64, f64)) -> (f64, f64) {
    let (w, h) = chart.plotting_area().dim_in_pixel();
    let per = |px: u32, r: (f64, f64)| {
        let span = r.1 - r.0;
        if span > 0.0 {
            f64::from(px) / span
        } else {
            1.0
        }
    };
    (per(w, x), per(h, y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plot_padded_gives_a_non_empty_axis() {
        assert_eq!(padded(None, 0.1, 0.0), (0.0, 1.0));
        let (lo, hi) = padded(Some((5.0, 5.0)), 0.1, 0.0);
        assert!(lo < 5.0 && hi > 5.0);
        assert_eq!(padded_from_zero(Some((3.0, 10.0)), 0.1).0, 0.0);
    }

    #[test]
    fn plot_simplify_drops_collinear_points() {
        let line: Vec<_> = (0..100)
            .map(|k| (f64::from(k), 2.0 * f64::from(k)))
            .collect();
        assert_eq!(
            simplify(&line, (1.0, 1.0), 0.25),
            vec![(0.0, 0.0), (99.0, 198.0)]
        );
        let bent = vec![(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 1.0), (2.0, 2.0)];
        assert_eq!(simplify(&bent, (1.0, 1.0), 0.25).len(), 3);
    }

    #[test]
    fn plot_tick_labels_are_clean() {
        assert_eq!(tick_label(0.1 + 0.2), "0.3");
        assert_eq!(tick_label(1500.0), "1500");
        assert_eq!(tick_label(-0.0), "0");
        assert_eq!(tick_label(2.5), "2.5");
    }
}
