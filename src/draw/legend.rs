//! Legends: entries (a swatch and a label) measured, drawn as one opaque block in one or
//! more columns, and placed as matplotlib's `loc="best"` does: of matplotlib's ten
//! candidate spots (upper right, upper left, lower left, lower right, right, center left,
//! center right, lower center, upper center, center) the one whose box covers the least
//! ink of what has been drawn in the plot ([`Ink`]), ties in that order. armsim's own
//! rule on top: when even the best spot would hide data (a trajectory, manifold, marker,
//! region edge — not the background arrow field), the legend goes outside the axes
//! ([`plan_outside`]: below them in columns, or right of them).

use super::axes::{AxesSpec, Frame, Rect};
use super::canvas::Canvas;
use super::scene::{Cap, Color, Item, Path, Point, Segment, Stroke};
use super::style::{self, Theme};
use super::text::{self, Align, Baseline};

/// What a legend entry shows beside its text.
#[derive(Debug, Clone, PartialEq)]
pub enum Swatch {
    /// A line of this colour, width (px) and dash.
    Line(Color, f64, Option<(f64, f64)>),
    /// A filled disc.
    Disc(Color),
    /// An open ring.
    Ring(Color),
    /// A filled square (a map's colour).
    Block(Color),
    /// A line as a marked curve is drawn: colour, width (px), dash, a dot of this radius
    /// (px) at its middle, and an arrowhead of this length (px) pointing along it.
    Marked {
        color: Color,
        width: f64,
        dash: Option<(f64, f64)>,
        dot: Option<f64>,
        arrow: Option<f64>,
    },
}

/// One legend entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub swatch: Swatch,
    pub label: String,
}

/// Where a legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendPlace {
    /// matplotlib's spot of least ink, else outside where it would hide data.
    Best,
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
    /// Outside the axes: below them in columns, or right of them (and of a colour bar).
    Outside,
    None,
}

/// A legend's size in one column, px.
pub fn legend_size(entries: &[Entry], theme: &Theme) -> (f64, f64) {
    legend_size_in(entries, theme, 1)
}

/// Rows of a legend of `count` entries in `columns` columns (filled column by column, as
/// matplotlib's `ncols`).
fn rows(count: usize, columns: usize) -> usize {
    count.div_ceil(columns.max(1)).max(1)
}

/// The widths of the labels of each column, px.
fn column_widths(entries: &[Entry], theme: &Theme, columns: usize) -> Vec<f64> {
    let rows = rows(entries.len(), columns);
    entries
        .chunks(rows)
        .map(|column| {
            column
                .iter()
                .map(|e| text::measure(&e.label, theme.font).0)
                .fold(0.0, f64::max)
        })
        .collect()
}

/// A swatch's room and the space before its label, in em (matplotlib's handlelength is
/// 2.0: long enough for two periods of a dash).
const SWATCH: f64 = 2.0;
const SPACE: f64 = 0.4;
/// Room between columns, em.
const COLUMN_GAP: f64 = 1.2;

/// A legend's size in `columns` columns, px.
pub fn legend_size_in(entries: &[Entry], theme: &Theme, columns: usize) -> (f64, f64) {
    let f = theme.font;
    let line = text::line_height(f);
    let widths = column_widths(entries, theme, columns);
    let used = widths.len().max(1) as f64;
    (
        SPACE * f
            + widths.iter().map(|w| w + (SWATCH + SPACE) * f).sum::<f64>()
            + (used - 1.0) * COLUMN_GAP * f
            + 2.0 * SPACE * f,
        rows(entries.len(), columns) as f64 * line + 2.0 * SPACE * f,
    )
}

/// The most columns (up to one per entry) in which a legend is at most `width` px wide,
/// or `None` if even one column is wider.
pub fn columns_within(entries: &[Entry], theme: &Theme, width: f64) -> Option<usize> {
    (1..=entries.len().max(1))
        .rev()
        .find(|&n| legend_size_in(entries, theme, n).0 <= width)
        // Columns as filled: 5 entries asked in 4 columns fill 3 of 2 rows.
        .map(|n| entries.len().max(1).div_ceil(rows(entries.len(), n)))
}

/// Draws a legend in `columns` columns with its top-left corner at `at`, px. The box is
/// opaque: no line runs through its text.
pub fn draw_legend_in(
    canvas: &Canvas,
    entries: &[Entry],
    at: Point,
    theme: &Theme,
    columns: usize,
) {
    let (w, h) = legend_size_in(entries, theme, columns);
    canvas.note_legend(entries.iter().map(|e| e.label.as_str()));
    let line = text::line_height(theme.font);
    let box_path = Path::rect(at.0, at.1, at.0 + w, at.1 + h);
    canvas.fill(box_path.clone(), Color::from(style::BACKGROUND));
    canvas.stroke(
        box_path,
        Color::from(style::LEGEND_EDGE),
        Stroke::round(theme.axis),
    );
    let rows = rows(entries.len(), columns);
    let widths = column_widths(entries, theme, columns);
    let mut column_x = at.0 + SPACE * theme.font;
    for (c, column) in entries.chunks(rows).enumerate() {
        let swatch_x = column_x;
        for (k, entry) in column.iter().enumerate() {
            let middle = at.1 + SPACE * theme.font + (k as f64 + 0.5) * line;
            draw_entry(canvas, entry, swatch_x, middle, theme);
        }
        column_x += widths[c] + (SWATCH + SPACE + COLUMN_GAP) * theme.font;
    }
}

/// One entry: its swatch from `swatch_x` and its label after it, centred on `middle`.
fn draw_entry(canvas: &Canvas, entry: &Entry, swatch_x: f64, middle: f64, theme: &Theme) {
    let swatch_w = SWATCH * theme.font;
    let line = text::line_height(theme.font);
    match &entry.swatch {
        Swatch::Line(color, width, dash) => canvas.stroke(
            Path::polyline([(swatch_x, middle), (swatch_x + swatch_w, middle)]),
            *color,
            Stroke {
                width: *width,
                cap: Cap::Butt,
                dash: *dash,
            },
        ),
        Swatch::Disc(color) => canvas.fill(
            Path::circle((swatch_x + 0.5 * swatch_w, middle), theme.marker),
            *color,
        ),
        Swatch::Block(color) => {
            let half = 0.45 * line;
            let centre = swatch_x + 0.5 * swatch_w;
            let square = Path::rect(centre - half, middle - half, centre + half, middle + half);
            canvas.fill(square.clone(), *color);
            canvas.stroke(
                square,
                Color::from(style::LEGEND_EDGE),
                Stroke::round(0.5 * theme.axis),
            );
        }
        Swatch::Marked {
            color,
            width,
            dash,
            dot,
            arrow,
        } => {
            let (a, b) = ((swatch_x, middle), (swatch_x + swatch_w, middle));
            canvas.stroke(
                Path::polyline([a, b]),
                *color,
                Stroke {
                    width: *width,
                    cap: Cap::Butt,
                    dash: *dash,
                },
            );
            // Towards the end, so that the dash shows before it.
            if let Some(size) = arrow {
                let from = (swatch_x + 0.5 * swatch_w, middle);
                arrowhead(canvas, from, b, *color, *size);
            }
            if let Some(radius) = dot {
                canvas.fill(
                    Path::circle((swatch_x + 0.2 * swatch_w, middle), *radius),
                    *color,
                );
                canvas.fill(
                    Path::circle((swatch_x + 0.8 * swatch_w, middle), *radius),
                    *color,
                );
            }
        }
        Swatch::Ring(color) => canvas.stroke(
            Path::circle((swatch_x + 0.5 * swatch_w, middle), theme.marker),
            *color,
            Stroke::round(theme.line * 0.75),
        ),
    }
    canvas.text(
        &entry.label,
        (swatch_x + swatch_w + SPACE * theme.font, middle),
        theme.font,
        Color::from(style::INK),
        (Align::Start, Baseline::Middle),
        0,
    );
}

/// A filled arrowhead at the middle of p → q, pointing towards q.
pub fn arrowhead(canvas: &Canvas, p: Point, q: Point, color: Color, size: f64) {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let length = dx.hypot(dy);
    if length < 1e-9 {
        return;
    }
    let (ux, uy) = (dx / length, dy / length);
    let tip = (
        0.5 * (p.0 + q.0) + 0.5 * size * ux,
        0.5 * (p.1 + q.1) + 0.5 * size * uy,
    );
    let neck = (tip.0 - size * ux, tip.1 - size * uy);
    let half = 0.45 * size;
    canvas.fill(
        Path::polygon([
            tip,
            (neck.0 - half * uy, neck.1 + half * ux),
            (neck.0 + half * uy, neck.1 - half * ux),
        ]),
        color,
    );
}

/// What has been drawn in a plot, on a coarse grid of cells: which cells hold data (lines,
/// manifolds, markers, region edges) and which only the background field (arrows).
#[derive(Debug, Clone)]
pub struct Ink {
    plot: Rect,
    cell: f64,
    columns: usize,
    rows: usize,
    data: Vec<bool>,
    background: Vec<bool>,
}

impl Ink {
    /// An empty grid over `plot` (px) in cells of a quarter em.
    pub fn new(plot: Rect, theme: &Theme) -> Self {
        let cell = (0.25 * theme.font).max(0.5);
        let columns = (((plot.2 - plot.0) / cell).ceil().max(1.0) as usize).min(4096);
        let rows = (((plot.3 - plot.1) / cell).ceil().max(1.0) as usize).min(4096);
        Self {
            plot,
            cell,
            columns,
            rows,
            data: vec![false; columns * rows],
            background: vec![false; columns * rows],
        }
    }

    /// Marks the ink of `items` (strokes along their paths, small fills over their
    /// bounds; fills as large as a fifth of the plot are its background and left out),
    /// as data or as background.
    pub fn add(&mut self, items: &[Item], data: bool) {
        let (l, t, r, b) = self.plot;
        let area = (r - l) * (b - t);
        for item in items {
            match item {
                Item::Stroke { path, .. } => self.stroke(path, data),
                Item::Fill { path, .. } => {
                    let (x0, y0, x1, y1) = bounds(path);
                    if (x1 - x0) * (y1 - y0) < 0.2 * area {
                        self.fill_rect((x0, y0, x1, y1), data);
                    }
                }
                Item::Gradient { .. } | Item::Image { .. } | Item::Text(_) | Item::Clip(_) => {}
            }
        }
    }

    fn mark(&mut self, (x, y): Point, data: bool) {
        let (l, t, r, b) = self.plot;
        if !(x >= l && x <= r && y >= t && y <= b) {
            return;
        }
        let i = (((x - l) / self.cell) as usize).min(self.columns - 1);
        let j = (((y - t) / self.cell) as usize).min(self.rows - 1);
        let grid = if data {
            &mut self.data
        } else {
            &mut self.background
        };
        grid[j * self.columns + i] = true;
    }

    fn fill_rect(&mut self, (x0, y0, x1, y1): Rect, data: bool) {
        let step = 0.5 * self.cell;
        let mut y = y0;
        while y <= y1 + 1e-9 {
            let mut x = x0;
            while x <= x1 + 1e-9 {
                self.mark((x, y), data);
                x += step;
            }
            self.mark((x1, y), data);
            y += step;
        }
        self.mark((x1, y1), data);
    }

    fn line(&mut self, a: Point, b: Point, data: bool) {
        let length = (b.0 - a.0).hypot(b.1 - a.1);
        if !length.is_finite() {
            return;
        }
        let steps = ((length / (0.5 * self.cell)).ceil() as usize).clamp(1, 100_000);
        for k in 0..=steps {
            let f = k as f64 / steps as f64;
            self.mark((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)), data);
        }
    }

    fn stroke(&mut self, path: &Path, data: bool) {
        let mut at = (0.0, 0.0);
        let mut start = at;
        for segment in &path.segments {
            match *segment {
                Segment::Move(p) => {
                    at = p;
                    start = p;
                    self.mark(p, data);
                }
                Segment::Line(p) => {
                    self.line(at, p, data);
                    at = p;
                }
                Segment::Quad(c, p) => {
                    let mut previous = at;
                    for k in 1..=8 {
                        let u = f64::from(k) / 8.0;
                        let v = 1.0 - u;
                        let q = (
                            v * v * at.0 + 2.0 * u * v * c.0 + u * u * p.0,
                            v * v * at.1 + 2.0 * u * v * c.1 + u * u * p.1,
                        );
                        self.line(previous, q, data);
                        previous = q;
                    }
                    at = p;
                }
                Segment::Cubic(c1, c2, p) => {
                    let mut previous = at;
                    for k in 1..=8 {
                        let u = f64::from(k) / 8.0;
                        let v = 1.0 - u;
                        let q = (
                            v * v * v * at.0
                                + 3.0 * u * v * v * c1.0
                                + 3.0 * u * u * v * c2.0
                                + u * u * u * p.0,
                            v * v * v * at.1
                                + 3.0 * u * v * v * c1.1
                                + 3.0 * u * u * v * c2.1
                                + u * u * u * p.1,
                        );
                        self.line(previous, q, data);
                        previous = q;
                    }
                    at = p;
                }
                Segment::Close => {
                    self.line(at, start, data);
                    at = start;
                }
            }
        }
    }

    /// Cells of data and of background ink in `rect` (px).
    pub fn count(&self, (x0, y0, x1, y1): Rect) -> (usize, usize) {
        let (l, t, _, _) = self.plot;
        let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n);
        let (i0, i1) = (
            clamp(((x0 - l) / self.cell).floor(), self.columns),
            clamp(((x1 - l) / self.cell).ceil(), self.columns),
        );
        let (j0, j1) = (
            clamp(((y0 - t) / self.cell).floor(), self.rows),
            clamp(((y1 - t) / self.cell).ceil(), self.rows),
        );
        let (mut data, mut background) = (0, 0);
        for j in j0..j1 {
            for i in i0..i1 {
                let k = j * self.columns + i;
                data += usize::from(self.data[k]);
                background += usize::from(self.background[k]);
            }
        }
        (data, background)
    }
}

/// A path's bounding box (left, top, right, bottom), px.
fn bounds(path: &Path) -> Rect {
    path.points().fold(
        (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), (x, y)| (a.min(x), b.min(y), c.max(x), d.max(y)),
    )
}

/// The top-left corners of matplotlib's candidate spots for a box of `size` in `plot`,
/// in its order (`loc` codes 1 to 10), `inset` px from the frame.
fn candidates(plot: Rect, size: (f64, f64), inset: f64) -> [Point; 10] {
    let (l, t, r, b) = plot;
    let (left, right, centre_x) = (l + inset, r - inset - size.0, 0.5 * (l + r - size.0));
    let (top, bottom, centre_y) = (t + inset, b - inset - size.1, 0.5 * (t + b - size.1));
    [
        (right, top),         // upper right
        (left, top),          // upper left
        (left, bottom),       // lower left
        (right, bottom),      // lower right
        (right, centre_y),    // right
        (left, centre_y),     // center left
        (right, centre_y),    // center right
        (centre_x, bottom),   // lower center
        (centre_x, top),      // upper center
        (centre_x, centre_y), // center
    ]
}

/// Where a legend goes inside the axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Inside {
    /// Its top-left corner, px.
    At(Point),
    /// Outside: it does not fit in the plot, or (for `Best`) every spot would hide data.
    Outside,
    /// No legend asked for.
    None,
}

/// Where a legend of `size` goes in `plot` at `place`: for `Best`, matplotlib's spot of
/// least ink in `ink` (data first, then background), unless that still hides data.
pub fn place_inside(
    plot: Rect,
    size: (f64, f64),
    place: LegendPlace,
    ink: &Ink,
    theme: &Theme,
) -> Inside {
    let inset = 0.5 * theme.font;
    let (l, t, r, b) = plot;
    if place == LegendPlace::None {
        return Inside::None;
    }
    if size.0 > r - l - 2.0 * inset || size.1 > b - t - 2.0 * inset {
        return Inside::Outside;
    }
    let spots = candidates(plot, size, inset);
    let fixed = match place {
        LegendPlace::UpperRight => Some(spots[0]),
        LegendPlace::UpperLeft => Some(spots[1]),
        LegendPlace::LowerLeft => Some(spots[2]),
        LegendPlace::LowerRight => Some(spots[3]),
        LegendPlace::Outside => return Inside::Outside,
        LegendPlace::Best | LegendPlace::None => None,
    };
    if let Some(at) = fixed {
        return Inside::At(at);
    }
    let margin = 0.25 * theme.font;
    let badness = |(x, y): Point| {
        ink.count((
            x - margin,
            y - margin,
            x + size.0 + margin,
            y + size.1 + margin,
        ))
    };
    let scored = spots.map(badness);
    // `min_by_key` keeps the first of equals: ties go in matplotlib's order.
    let best = (0..spots.len()).min_by_key(|&k| scored[k]).unwrap_or(0);
    if scored[best].0 == 0 {
        Inside::At(spots[best])
    } else {
        Inside::Outside
    }
}

/// Where an outside legend goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outside {
    /// Below the axes, centred under them, in this many columns; takes `height` px.
    Below { columns: usize, height: f64 },
    /// Right of the axes (and of a colour bar); takes `width` px.
    Right { width: f64 },
}

impl Outside {
    /// The axes of `spec` laid out in `outer` (px) beside this legend of `entries` set at
    /// `lt`, the legend's top-left corner and its columns. `beside` is what stands right of
    /// the axes before a legend there (a colour bar's width, px); the figure is `width` px.
    #[allow(clippy::too_many_arguments)]
    pub fn lay_out(
        &self,
        outer: Rect,
        spec: &AxesSpec<'_>,
        theme: &Theme,
        entries: &[Entry],
        lt: &Theme,
        beside: f64,
        width: f64,
    ) -> (Frame, Point, usize) {
        match *self {
            Outside::Below {
                columns,
                height: taken,
            } => {
                let frame = Frame::layout(
                    (outer.0, outer.1, outer.2, outer.3 - taken),
                    spec,
                    theme,
                    None,
                );
                let size = legend_size_in(entries, lt, columns);
                let at = below(frame.plot, frame.outer.3, size, width, lt);
                (frame, at, columns)
            }
            Outside::Right { width: taken } => {
                let frame = Frame::layout(
                    (outer.0, outer.1, outer.2 - taken, outer.3),
                    spec,
                    theme,
                    None,
                );
                let at = (frame.outer.2 + beside + theme.gap, frame.plot.1);
                (frame, at, 1)
            }
        }
    }
}

/// Where an outside legend may go for axes that fill `room` (px): below them in every
/// number of columns the width takes, most first (the plot keeps its width; fewer columns
/// take more rows), then right of them. The drawer lays the plot out beside each, keeps
/// those that leave it [`roomy`], and [`choose`]s among them.
pub fn plan_outside(entries: &[Entry], theme: &Theme, room: Rect) -> Vec<Outside> {
    let (l, t, r, b) = room;
    let (width, height) = (r - l, b - t);
    let mut plans = Vec::new();
    if let Some(most) = columns_within(entries, theme, width) {
        let mut last_rows = 0;
        for n in (1..=most).rev() {
            // Only column counts that change the rows (5 entries in 4 or 3 columns both
            // fill 2 rows).
            let rows = rows(entries.len(), n);
            if rows == last_rows {
                continue;
            }
            last_rows = rows;
            let columns = entries.len().max(1).div_ceil(rows);
            let size = legend_size_in(entries, theme, columns);
            if size.1 + theme.gap <= 0.6 * height {
                plans.push(Outside::Below {
                    columns,
                    height: size.1 + theme.gap,
                });
            }
        }
    }
    let size = legend_size(entries, theme);
    if size.0 + theme.gap <= 0.6 * width && size.1 <= height {
        plans.push(Outside::Right {
            width: size.0 + theme.gap,
        });
    }
    plans
}

/// How much more plot area (as a factor) a legend set smaller must leave than one at a
/// larger size for the smaller to be taken: 15 %. Below that the larger text wins, as a
/// reader needs it more than a sliver of plot.
pub const CLEAR_GAIN: f64 = 1.15;

/// The outside layout to take among `candidates`, each (its legend size's rank: 0 for the
/// figure's text size, then [`smaller`]'s in turn; the plot area it leaves, px²; the
/// layout): the one leaving the largest plot area at the figure's text size, replaced by
/// the best at each smaller size in turn only where that leaves at least [`CLEAR_GAIN`]
/// times the area. Ties keep the first given.
pub fn choose<T>(candidates: Vec<(usize, f64, T)>) -> Option<T> {
    let ranks = candidates.iter().map(|c| c.0 + 1).max().unwrap_or(0);
    let mut best: Vec<Option<(f64, T)>> = (0..ranks).map(|_| None).collect();
    for (rank, area, layout) in candidates {
        let better = best[rank].as_ref().is_none_or(|(a, _)| area > *a);
        if better {
            best[rank] = Some((area, layout));
        }
    }
    let mut chosen: Option<(f64, T)> = None;
    for found in best.into_iter().flatten() {
        let take = chosen
            .as_ref()
            .is_none_or(|(area, _)| found.0 >= CLEAR_GAIN * area);
        if take {
            chosen = Some(found);
        }
    }
    chosen.map(|(_, layout)| layout)
}

/// Whether `place` is a corner the user named: drawn there even over data, as matplotlib
/// does, or left out where it is larger than the plot; never moved outside.
pub fn is_corner(place: LegendPlace) -> bool {
    matches!(
        place,
        LegendPlace::UpperLeft
            | LegendPlace::UpperRight
            | LegendPlace::LowerLeft
            | LegendPlace::LowerRight
    )
}

/// The legend's sizes to try, in turn, when it fits nowhere at the figure's: its text at
/// matplotlib's "small" (5/6) and then at 3/4 of the figure's, never under 6 pt (the
/// least most journals print). Only the text shrinks; swatches keep their line widths.
pub fn smaller(theme: &Theme) -> Vec<Theme> {
    const LEAST_PT: f64 = 6.0;
    [5.0 / 6.0, 0.75]
        .into_iter()
        .map(|scale| Theme {
            font: scale * theme.font,
            ..*theme
        })
        .filter(|t| t.font * style::POINTS_PER_PIXEL >= LEAST_PT - 1e-9)
        .collect()
}

/// Every size a legend may take, largest first: the figure's text size, then
/// [`smaller`]'s.
pub fn sizes(theme: &Theme) -> Vec<Theme> {
    std::iter::once(*theme).chain(smaller(theme)).collect()
}

/// Whether a plot keeps enough of `room` (px) beside an outside legend: 35 % of its width
/// and of its height, and no label left out.
pub fn roomy(plot: Rect, room: Rect) -> bool {
    plot.2 - plot.0 >= 0.35 * (room.2 - room.0) && plot.3 - plot.1 >= 0.35 * (room.3 - room.1)
}

/// The top-left corner of a legend `size` px below a plot of `plot` whose axes end at
/// `bottom` px, centred on the plot and kept inside `width`.
pub fn below(plot: Rect, bottom: f64, size: (f64, f64), width: f64, theme: &Theme) -> Point {
    let x = 0.5 * (plot.0 + plot.2 - size.0);
    (
        x.min(width - theme.pad - size.0).max(theme.pad),
        bottom + theme.gap,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn theme() -> Theme {
        Theme::for_size((600, 400))
    }

    #[test]
    fn best_takes_matplotlibs_first_free_spot_and_counts_every_stroke() {
        let theme = theme();
        let plot = (50.0, 20.0, 550.0, 370.0);
        let size = (100.0, 50.0);
        let mut ink = Ink::new(plot, &theme);
        // Nothing drawn: upper right, matplotlib's first.
        let Inside::At(first) = place_inside(plot, size, LegendPlace::Best, &ink, &theme) else {
            panic!("no spot in an empty plot");
        };
        assert!(first.0 > 400.0 && first.1 < 40.0, "{first:?}");
        // A data line across the top: lower left (third) comes before lower right.
        let line = Item::Stroke {
            path: Path::polyline([(50.0, 60.0), (550.0, 60.0)]),
            color: Color::rgb(0, 0, 0),
            stroke: Stroke::round(1.0),
            snap: false,
        };
        ink.add(std::slice::from_ref(&line), true);
        let Inside::At(low) = place_inside(plot, size, LegendPlace::Best, &ink, &theme) else {
            panic!("lower spots are free");
        };
        assert!(low.0 < 100.0 && low.1 > 300.0, "{low:?}");
        // Background ink (arrows) never sends a legend outside; data everywhere does.
        let mut field = Ink::new(plot, &theme);
        let mut full = Ink::new(plot, &theme);
        for k in 0..40 {
            let y = 20.0 + 9.0 * f64::from(k);
            let row = Item::Stroke {
                path: Path::polyline([(50.0, y), (550.0, y)]),
                color: Color::rgb(0, 0, 0),
                stroke: Stroke::round(1.0),
                snap: false,
            };
            field.add(std::slice::from_ref(&row), false);
            full.add(std::slice::from_ref(&row), true);
        }
        assert!(matches!(
            place_inside(plot, size, LegendPlace::Best, &field, &theme),
            Inside::At(_)
        ));
        assert_eq!(
            place_inside(plot, size, LegendPlace::Best, &full, &theme),
            Inside::Outside
        );
    }

    #[test]
    fn columns_fill_top_to_bottom_and_fit_the_width() {
        let theme = theme();
        let entries: Vec<Entry> = (0..5)
            .map(|k| Entry {
                swatch: Swatch::Disc(Color::rgb(0, 0, 0)),
                label: format!("entry {k}"),
            })
            .collect();
        let one = legend_size_in(&entries, &theme, 1);
        let three = legend_size_in(&entries, &theme, 3);
        assert!(
            three.0 > 2.0 * one.0 && three.1 < 0.5 * one.1,
            "{one:?} {three:?}"
        );
        let n = columns_within(&entries, &theme, three.0).unwrap();
        assert_eq!(n, 3);
        assert_eq!(columns_within(&entries, &theme, 1.0), None);
    }

    #[test]
    fn smaller_text_is_taken_only_where_it_gains_clearly() {
        // Full size leaves 100; 5/6 leaves 110 (not 15 % more); 3/4 leaves 130 (18 % more
        // than 110, so taken).
        assert_eq!(
            choose(vec![(0, 100.0, "a"), (0, 90.0, "b"), (1, 110.0, "c")]),
            Some("a")
        );
        assert_eq!(
            choose(vec![(0, 100.0, "a"), (1, 110.0, "c"), (2, 130.0, "d")]),
            Some("d")
        );
        assert_eq!(choose(vec![(1, 10.0, "c")]), Some("c"));
        assert_eq!(choose::<&str>(Vec::new()), None);
    }
}
