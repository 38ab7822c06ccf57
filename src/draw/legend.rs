//! Legends: entries (a swatch and a label) measured, drawn as one block, and placed as
//! matplotlib's `loc="best"` does: the first corner of the axes whose box covers no data,
//! or outside the axes when none is free.

use super::axes::Rect;
use super::canvas::Canvas;
use super::scene::{Cap, Color, Path, Point, Stroke};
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
    /// The corner that hides no data, else outside.
    Best,
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
    /// Right of the axes.
    Outside,
    None,
}

/// A legend's size, px.
pub fn legend_size(entries: &[Entry], theme: &Theme) -> (f64, f64) {
    let line = text::line_height(theme.font);
    let widest = entries
        .iter()
        .map(|e| text::measure(&e.label, theme.font).0)
        .fold(0.0, f64::max);
    (
        widest + 2.0 * theme.font + 1.2 * theme.font,
        entries.len() as f64 * line + 0.8 * theme.font,
    )
}

/// Draws a legend with its top-left corner at `at`, px.
pub fn draw_legend(canvas: &Canvas, entries: &[Entry], at: Point, theme: &Theme) {
    let (w, h) = legend_size(entries, theme);
    let line = text::line_height(theme.font);
    let box_path = Path::rect(at.0, at.1, at.0 + w, at.1 + h);
    canvas.fill(box_path.clone(), Color::from(style::BACKGROUND).alpha(0.8));
    canvas.stroke(
        box_path,
        Color::from(style::LEGEND_EDGE),
        Stroke::round(theme.axis),
    );
    let swatch_x = at.0 + 0.4 * theme.font;
    let swatch_w = 1.6 * theme.font;
    for (k, entry) in entries.iter().enumerate() {
        let middle = at.1 + 0.4 * theme.font + (k as f64 + 0.5) * line;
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
            Swatch::Ring(color) => canvas.stroke(
                Path::circle((swatch_x + 0.5 * swatch_w, middle), theme.marker),
                *color,
                Stroke::round(theme.line * 0.75),
            ),
        }
        canvas.text(
            &entry.label,
            (swatch_x + swatch_w + 0.4 * theme.font, middle),
            theme.font,
            Color::from(style::INK),
            (Align::Start, Baseline::Middle),
            0,
        );
    }
}

/// The top-left corner for a legend of `size` in `plot` at `place`, or `None` when it must
/// go outside: for `Best`, the first corner (upper right, upper left, lower left, lower
/// right) whose box holds none of `data` (px), else the one holding fewest if `fallback`.
pub fn legend_corner(
    plot: Rect,
    size: (f64, f64),
    place: LegendPlace,
    data: &[Point],
    theme: &Theme,
    fallback: bool,
) -> Option<Point> {
    let inset = 0.5 * theme.font;
    let (l, t, r, b) = plot;
    if size.0 > r - l - 2.0 * inset || size.1 > b - t - 2.0 * inset {
        return None;
    }
    let corner = |right: bool, lower: bool| {
        (
            if right { r - inset - size.0 } else { l + inset },
            if lower { b - inset - size.1 } else { t + inset },
        )
    };
    match place {
        LegendPlace::UpperLeft => Some(corner(false, false)),
        LegendPlace::UpperRight => Some(corner(true, false)),
        LegendPlace::LowerLeft => Some(corner(false, true)),
        LegendPlace::LowerRight => Some(corner(true, true)),
        LegendPlace::Outside | LegendPlace::None => None,
        LegendPlace::Best => {
            let margin = 0.25 * theme.font;
            let covered = |(x, y): Point| {
                data.iter()
                    .filter(|&&(px, py)| {
                        px >= x - margin
                            && px <= x + size.0 + margin
                            && py >= y - margin
                            && py <= y + size.1 + margin
                    })
                    .count()
            };
            let corners = [(true, false), (false, false), (false, true), (true, true)]
                .map(|(right, lower)| corner(right, lower));
            let counts = corners.map(covered);
            let best = (0..4).min_by_key(|&k| counts[k]).unwrap_or(0);
            if counts[best] == 0 || fallback {
                Some(corners[best])
            } else {
                None
            }
        }
    }
}
