//! Axes laid out like a careful matplotlib figure: margins from the measured extents of the
//! tick labels and axis titles, ticks from [`super::ticks`] and never more than their
//! labels' widths allow, and plotters drawing the grid, ticks and labels through the
//! [`Canvas`] backend (`draw.rs`). Data is mapped to f64 pixels by [`Frame::to_px`].

use super::canvas::{Canvas, px, units};
use super::scene::{Color, Point};
use super::style::{self, Theme};
use super::text::{self, Align, Baseline};
use super::ticks::{self, Labels};
use crate::geometry::Rect;

mod draw;

/// One axis of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Values at the two ends, low then high.
    pub range: (f64, f64),
    pub ticks: Vec<f64>,
    pub labels: Labels,
    /// Title beside the axis ("θ (rad)"), if drawn.
    pub title: Option<String>,
}

/// What a frame's layout is asked to show.
#[derive(Debug, Clone, Copy)]
pub struct AxesSpec<'a> {
    pub(crate) x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub x_title: Option<&'a str>,
    pub y_title: &'a str,
    /// Tick labels under the x axis (panels stacked on one time axis show them once).
    pub(crate) x_tick_labels: bool,
    /// Axis units per data unit along x and y (180/π to show radians as degrees); the
    /// ranges above are in data units.
    pub units: (f64, f64),
    /// Which axes, x and y, show an angle in radians (not a rate): their ticks are
    /// multiples of π/4, π/2, π, 2π … written as π fractions where that helps
    /// ([`ticks::locate_pi`]), else decimal.
    pub angles: (bool, bool),
}

/// A laid-out pair of axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The plot's rectangle, px, on whole plotters units.
    pub plot: Rect,
    /// Everything the frame draws, plot and labels, px.
    pub outer: Rect,
    pub x: Axis,
    pub y: Axis,
    /// Axis units per data unit, x and y.
    pub units: (f64, f64),
    /// Whether tick labels are drawn (dropped on images too small for them).
    pub(crate) tick_labels: (bool, bool),
    /// What the layout could not fit ("axis titles", "tick labels"): named in the
    /// render's warning by the figure's drawer.
    pub left_out: Vec<&'static str>,
}

/// The share of its space below which a plot is cramped: a chart then leaves its figure
/// title out first ([`Frame::cramped`]).
const MIN_PLOT_SHARE: f64 = 0.4;

/// The share of its space a plot keeps before axis titles, then tick labels, are given
/// up: only where nothing else is left to give (each named in [`Frame::left_out`]).
const LAST_PLOT_SHARE: f64 = 0.15;

impl Frame {
    /// Lays out `spec` inside `outer` (px). With `left` given, the plot starts there (to
    /// line up stacked panels). Axis titles and tick labels are kept (with fewer ticks
    /// where short) unless the plot would all but vanish; what goes is in `left_out`.
    pub fn layout(outer: Rect, spec: &AxesSpec<'_>, theme: &Theme, left: Option<f64>) -> Self {
        let attempts = [(true, true), (false, true), (false, false)];
        let mut frame = None;
        for (titles, labels) in attempts {
            let mut candidate = Self::try_layout(outer, spec, theme, left, titles, labels);
            let (l, t, r, b) = candidate.plot.sides();
            // A title is centred on its side; longer than its room, it would stand out
            // past the frame's space (into the figure's edge on thumbnails).
            let half = 0.5 * text::measure(spec.y_title, theme.font).0;
            let middle = 0.5 * (t + b);
            let title_fits = !titles
                || (middle - half >= outer.top - theme.gap
                    && middle + half <= outer.bottom
                    && spec
                        .x_title
                        .is_none_or(|x| text::measure(x, theme.font).0 <= outer.right - l));
            let fits = (r - l) >= LAST_PLOT_SHARE * (outer.right - outer.left)
                && (b - t) >= LAST_PLOT_SHARE * (outer.bottom - outer.top)
                && r - l >= 1.0
                && b - t >= 1.0
                && title_fits;
            if !titles {
                candidate.left_out.push("axis titles");
            }
            if !labels {
                candidate.left_out.push("tick labels");
            }
            frame = Some(candidate);
            if fits {
                break;
            }
        }
        frame.expect("three attempts")
    }

    /// Whether the plot is short of room: narrower or lower than 40 % of its space, or
    /// with labels left out. A figure title goes first to make room.
    pub fn cramped(&self) -> bool {
        let (l, t, r, b) = self.plot.sides();
        let (ol, ot, or, ob) = self.outer.sides();
        !self.left_out.is_empty()
            || (r - l) < MIN_PLOT_SHARE * (or - ol)
            || (b - t) < MIN_PLOT_SHARE * (ob - ot)
    }

    fn try_layout(
        outer: Rect,
        spec: &AxesSpec<'_>,
        theme: &Theme,
        left: Option<f64>,
        titles: bool,
        labels: bool,
    ) -> Self {
        let line = text::line_height(theme.font);
        let tick_room = 2.0 * theme.tick;
        let x_labels = labels && spec.x_tick_labels;
        // Ranges in the axes' own units.
        let x_range = (spec.x_range.0 * spec.units.0, spec.x_range.1 * spec.units.0);
        let y_range = (spec.y_range.0 * spec.units.1, spec.y_range.1 * spec.units.1);
        // Vertical: x tick labels and the x title below, half a label above.
        let bottom = outer.bottom
            - if x_labels {
                tick_room + line
            } else {
                theme.tick
            }
            - if titles && spec.x_title.is_some() {
                theme.gap + line
            } else {
                0.0
            };
        let mut top = outer.top + if labels { 0.5 * line } else { 0.0 };
        let mut y = Self::axis(y_range, bottom - top, theme, (false, spec.angles.1), labels);
        if labels && !y.labels.offset.is_empty() {
            // The offset is written above the axis.
            top = outer.top + line + 0.5 * theme.gap;
            y = Self::axis(y_range, bottom - top, theme, (false, spec.angles.1), labels);
        }
        let widest = if labels {
            y.labels
                .labels
                .iter()
                .map(|l| text::measure(l, theme.font).0)
                .fold(0.0, f64::max)
        } else {
            0.0
        };
        let plot_left = left.unwrap_or(
            outer.left
                + if titles { line + theme.gap } else { 0.0 }
                + if labels {
                    widest + tick_room
                } else {
                    theme.tick
                },
        );
        // Horizontal: the last x label may stand out past the plot's right edge.
        let mut right = outer.right;
        let mut x = Self::axis(
            x_range,
            right - plot_left,
            theme,
            (true, spec.angles.0),
            x_labels,
        );
        for _ in 0..3 {
            let overhang = Self::x_overhang(&x, plot_left, right, theme);
            let wanted = outer.right - overhang.max(0.0);
            if (wanted - right).abs() < 0.25 {
                break;
            }
            right = wanted;
            x = Self::axis(
                x_range,
                right - plot_left,
                theme,
                (true, spec.angles.0),
                x_labels,
            );
        }
        x.title = titles.then(|| spec.x_title.map(str::to_string)).flatten();
        y.title = titles.then(|| spec.y_title.to_string());
        let snap = |v: f64| px(units(v));
        // The frame's edges on logical pixel centres: a line snapped there lies on the same
        // logical pixel at every scale (one device px wide at scale 1, two at scale 2).
        let centre = |v: f64| (v - 0.5).round() + 0.5;
        Self {
            plot: Rect::new(
                centre(plot_left),
                centre(top),
                centre(right),
                centre(bottom),
            ),
            outer: Rect::new(
                snap(outer.left),
                snap(outer.top),
                snap(outer.right),
                snap(outer.bottom),
            ),
            x,
            y,
            units: spec.units,
            tick_labels: (x_labels, labels),
            left_out: Vec::new(),
        }
    }

    /// How far the last x tick label reaches past `right`, px.
    fn x_overhang(x: &Axis, left: f64, right: f64, theme: &Theme) -> f64 {
        let (Some(&last), Some(label)) = (x.ticks.last(), x.labels.labels.last()) else {
            return 0.0;
        };
        let at = left + (last - x.range.0) / (x.range.1 - x.range.0) * (right - left);
        at + 0.5 * text::measure(label, theme.font).0 - right
    }

    /// Ticks for an axis `length` px long, `horizontal` or not, showing an `angle` in
    /// radians or not: matplotlib's count for the length and font, fewer while
    /// neighbouring labels would touch. An axis of 20 mm or more that would keep fewer than
    /// three labelled ticks takes more, with labels closer (a fifth of an em apart) where
    /// that gives three (issue 32: a 0–900 rad axis read "0, 500").
    fn axis(
        range: (f64, f64),
        length: f64,
        theme: &Theme,
        kind: (bool, bool),
        labels: bool,
    ) -> Axis {
        let axis = Self::axis_spaced(range, length, theme, kind, labels, 0.5);
        // 20 mm in logical px (1/100 in).
        let long = length >= 20.0 / 25.4 * 100.0;
        if long && labels && axis.ticks.len() < 3 {
            let closer = Self::axis_spaced(range, length, theme, kind, labels, 0.2);
            if closer.ticks.len() >= 3 {
                return closer;
            }
        }
        axis
    }

    /// [`Self::axis`] with neighbouring horizontal labels at least `gap` em apart.
    fn axis_spaced(
        range: (f64, f64),
        length: f64,
        theme: &Theme,
        (horizontal, angle): (bool, bool),
        labels: bool,
        gap: f64,
    ) -> Axis {
        let per_tick = if horizontal { 3.0 } else { 2.0 } * theme.font;
        let mut bins = ((length / per_tick).floor() as usize).clamp(1, 9);
        if gap < 0.5 {
            // Closer labels: from as many bins as could fit at all.
            bins = 9;
        }
        loop {
            let (ticks, written) = match angle
                .then(|| ticks::locate_pi(range.0, range.1, bins))
                .flatten()
            {
                Some(ticks) => {
                    let written = ticks::format_pi(&ticks);
                    (ticks, written)
                }
                None => {
                    let ticks = ticks::locate(range.0, range.1, bins);
                    let written = ticks::format(&ticks, range.0, range.1);
                    (ticks, written)
                }
            };
            let spacing = if ticks.len() > 1 {
                (ticks[1] - ticks[0]) / (range.1 - range.0) * length
            } else {
                f64::INFINITY
            };
            let needed = if !labels {
                0.0
            } else if horizontal {
                written
                    .labels
                    .iter()
                    .map(|l| text::measure(l, theme.font).0)
                    .fold(0.0, f64::max)
                    + gap * theme.font
            } else {
                text::line_height(theme.font) + 0.2 * theme.font
            };
            if spacing >= needed || bins == 1 {
                return Axis {
                    range,
                    ticks,
                    labels: written,
                    title: None,
                };
            }
            bins -= 1;
        }
    }

    /// The pixel of the data point (x, y).
    pub fn to_px(&self, (x, y): (f64, f64)) -> Point {
        let (x, y) = (x * self.units.0, y * self.units.1);
        let (l, t, r, b) = self.plot.sides();
        (
            l + (x - self.x.range.0) / (self.x.range.1 - self.x.range.0) * (r - l),
            b - (y - self.y.range.0) / (self.y.range.1 - self.y.range.0) * (b - t),
        )
    }

    /// Whether a data point is inside the axes' ranges.
    pub fn contains(&self, (x, y): (f64, f64)) -> bool {
        let (x, y) = (x * self.units.0, y * self.units.1);
        let (x0, x1) = self.x.range;
        let (y0, y1) = self.y.range;
        (x0..=x1).contains(&x) && (y0..=y1).contains(&y)
    }
}

/// Starts a chart: the background, then `title` unless it is `dropped` to make room (a
/// paper's caption replaces it; noted on the canvas as left out). Returns where the
/// content starts, px.
pub(crate) fn begin_chart(canvas: &Canvas, title: Option<&str>, dropped: bool) -> f64 {
    let theme = canvas.theme();
    canvas.clear(style::BACKGROUND.into());
    match title {
        Some(_) if dropped => {
            canvas.leave_out("title");
            theme.pad
        }
        Some(title) => heading_or(
            canvas,
            &text::literal(title),
            theme.title,
            style::INK.into(),
            theme.pad,
            &theme,
            "title",
        ),
        None => theme.pad,
    }
}

/// Where a chart's content would start below `title` (px), nothing drawn.
pub fn below_title(canvas: &Canvas, title: Option<&str>) -> f64 {
    let theme = canvas.theme();
    match title {
        Some(title) => heading_room(
            canvas,
            &text::literal(title),
            theme.title,
            theme.pad,
            &theme,
        ),
        None => theme.pad,
    }
}

/// Where the line after a heading of `line` at `top` would start (px), nothing drawn.
pub(crate) fn heading_room(canvas: &Canvas, line: &str, size: f64, top: f64, theme: &Theme) -> f64 {
    let width = canvas.size().0;
    match text::fitting_size(line, size, width - 2.0 * theme.pad) {
        Some(size) => top + text::line_height(size) + theme.gap,
        None => top,
    }
}

/// A centred line across the top of the figure at `top` (px), shrunk to fit its width or
/// left out (noted on the canvas as `what`); returns where the next one goes.
pub(crate) fn heading_or(
    canvas: &Canvas,
    line: &str,
    size: f64,
    color: Color,
    top: f64,
    theme: &Theme,
    what: &'static str,
) -> f64 {
    let width = canvas.size().0;
    if text::fitting_size(line, size, width - 2.0 * theme.pad).is_none() {
        canvas.leave_out(what);
    }
    heading(canvas, line, size, color, top, theme)
}

/// A centred line (markup, see [`text::spans`]) across the top of the figure at `top` (px),
/// shrunk to fit its width or left out; returns where the next one goes.
pub fn heading(
    canvas: &Canvas,
    line: &str,
    size: f64,
    color: Color,
    top: f64,
    theme: &Theme,
) -> f64 {
    let width = canvas.size().0;
    let Some(size) = text::fitting_size(line, size, width - 2.0 * theme.pad) else {
        return top;
    };
    canvas.text(
        line,
        (0.5 * width, top),
        size,
        color,
        (Align::Centre, Baseline::Top),
        0,
    );
    top + text::line_height(size) + theme.gap
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn axes_in_degrees_count_degrees_and_place_radians() {
        let theme = Theme::for_size((600, 400));
        let spec = AxesSpec {
            x_range: (-PI, PI),
            y_range: (-1.0, 1.0),
            x_title: Some("θ (deg)"),
            y_title: "y",
            x_tick_labels: true,
            units: (180.0 / PI, 1.0),
            angles: (false, false),
        };
        let frame = Frame::layout(Rect::new(5.0, 5.0, 595.0, 395.0), &spec, &theme, None);
        assert_eq!(frame.x.range, (-180.0, 180.0));
        // Ticks are whole degrees, written without decimals.
        assert!(frame.x.ticks.len() >= 3);
        for (tick, label) in frame.x.ticks.iter().zip(&frame.x.labels.labels) {
            assert!(
                (-180.0..=180.0).contains(tick) && tick.fract() == 0.0,
                "{tick}"
            );
            assert!(!label.contains('.'), "{label}");
        }
        // Data stay in radians: π lands on the right edge, 0 in the middle.
        let (l, _, r, _) = frame.plot.sides();
        assert!((frame.to_px((PI, 0.0)).0 - r).abs() < 1e-9);
        assert!((frame.to_px((0.0, 0.0)).0 - 0.5 * (l + r)).abs() < 1e-9);
        assert!(frame.contains((PI, 0.0)) && !frame.contains((3.2, 0.0)));
    }

    #[test]
    fn angle_axes_in_radians_tick_at_pi_fractions_whose_labels_never_touch() {
        for (size, range) in [
            ((800, 600), (-2.0, 30.0)),
            ((350, 260), (-PI, PI)),
            ((600, 400), (-1.0, 5.0)),
        ] {
            let theme = Theme::for_size(size);
            let spec = AxesSpec {
                x_range: range,
                y_range: (-4.0, 7.0),
                x_title: Some("θ (rad)"),
                y_title: "θ̇ (rad/s)",
                x_tick_labels: true,
                units: (1.0, 1.0),
                angles: (true, false),
            };
            let (w, h) = (f64::from(size.0), f64::from(size.1));
            let frame = Frame::layout(Rect::new(5.0, 5.0, w - 5.0, h - 5.0), &spec, &theme, None);
            let x = &frame.x;
            assert!(x.ticks.len() >= 3, "{x:?}");
            for (tick, label) in x.ticks.iter().zip(&x.labels.labels) {
                let multiple = tick / (PI / 4.0);
                assert!((multiple - multiple.round()).abs() < 1e-9, "{tick}");
                assert!(label == "0" || label.contains('π'), "{label}");
            }
            // Neighbouring labels stand apart by half an em at least.
            let (l, _, r, _) = frame.plot.sides();
            let at = |t: f64| l + (t - x.range.0) / (x.range.1 - x.range.0) * (r - l);
            for k in 1..x.ticks.len() {
                let gap = at(x.ticks[k])
                    - at(x.ticks[k - 1])
                    - 0.5 * text::measure(&x.labels.labels[k], theme.font).0
                    - 0.5 * text::measure(&x.labels.labels[k - 1], theme.font).0;
                assert!(gap >= 0.25 * theme.font, "{size:?}: {:?}", x.labels.labels);
            }
            // The velocity axis keeps round numbers.
            assert!(frame.y.labels.labels.iter().all(|l| !l.contains('π')));
        }
    }

    #[test]
    fn an_axis_of_twenty_millimetres_keeps_three_labelled_ticks() {
        // 0–900 rad along 22 mm at 8 pt (issue 32): "0, 500" before; three labels now,
        // still apart.
        let theme = Theme::for_output((350, 260), true, Some(8.0));
        let length = 22.0 / 25.4 * 100.0;
        let axis = Frame::axis((0.0, 900.0), length, &theme, (true, false), true);
        assert!(axis.ticks.len() >= 3, "{:?}", axis.labels.labels);
        let at = |t: f64| t / 900.0 * length;
        for k in 1..axis.ticks.len() {
            let gap = at(axis.ticks[k])
                - at(axis.ticks[k - 1])
                - 0.5 * text::measure(&axis.labels.labels[k], theme.font).0
                - 0.5 * text::measure(&axis.labels.labels[k - 1], theme.font).0;
            assert!(gap >= 0.2 * theme.font - 1e-9, "{:?}", axis.labels.labels);
        }
        // Shorter than 20 mm, matplotlib's count and spacing alone.
        let short = Frame::axis(
            (0.0, 900.0),
            15.0 / 25.4 * 100.0,
            &theme,
            (true, false),
            true,
        );
        assert!(short.ticks.len() <= 2, "{:?}", short.labels.labels);
    }
}
