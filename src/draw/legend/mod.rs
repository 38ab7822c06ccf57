//! Legends: entries (a swatch and a label) measured, drawn as one opaque block in one or
//! more columns, and placed as matplotlib's `loc="best"` does: of matplotlib's ten
//! candidate spots (upper right, upper left, lower left, lower right, right, center left,
//! center right, lower center, upper center, center) the one whose box covers the least
//! ink of what has been drawn in the plot ([`Ink`]), ties in that order. armsim's own
//! rule on top: when even the best spot would hide data (a trajectory, manifold, marker,
//! region edge — not the background arrow field), the legend goes outside the axes
//! ([`plan_outside`]: below them in columns, or right of them). Every drawer places its
//! legend through the one [`Placer`] and gives way through [`give_way`] (`place.rs`), so a
//! rule change is made once; the plot's ink is scored in `ink.rs`.

use super::canvas::Canvas;
use super::scene::{Cap, Color, Path, Point, Stroke};
use super::style::{self, Theme};
use super::text::{self, Align, Baseline};

mod ink;
mod place;

pub use ink::Ink;
pub use place::{
    CLEAR_GAIN, InkOf, Inside, LayOut, Outside, Placed, Placer, Rule, below, choose, give_way,
    is_corner, place_inside, plan_outside, roomy, sizes, smaller, under_title,
};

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

/// A legend's size in one column, px.
pub(crate) fn legend_size(entries: &[Entry], theme: &Theme) -> (f64, f64) {
    legend_size_in(entries, theme, 1)
}

/// Rows of a legend of `count` entries in `columns` columns (filled column by column, as
/// matplotlib's `ncols`).
fn rows(count: usize, columns: usize) -> usize {
    count.div_ceil(columns.max(1)).max(1)
}

/// Each entry's label width at `theme`'s text size, px. Measured once per label and size
/// ([`label_width`]): a legend's column search sizes the legend in every column count, and
/// shaping 10 000 labels each time made it quadratic in shaping (issue 29 item 3).
fn label_widths(entries: &[Entry], theme: &Theme) -> Vec<f64> {
    entries
        .iter()
        .map(|e| label_width(&e.label, theme.font))
        .collect()
}

/// Labels measured so far on this thread, by text size (its bits) and label; emptied when
/// it holds [`MEASURED`] of them, so it stays small.
type Measured = std::collections::HashMap<(u64, String), f64>;
const MEASURED: usize = 1 << 16;

thread_local! {
    static WIDTHS: std::cell::RefCell<Measured> = std::cell::RefCell::new(Measured::new());
    /// How many labels this thread has shaped to measure them.
    #[cfg(test)]
    static SHAPED: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// `label`'s width at text size `font`, px: [`text::measure`]'s, remembered.
fn label_width(label: &str, font: f64) -> f64 {
    let key = (font.to_bits(), label.to_owned());
    if let Some(width) = WIDTHS.with(|w| w.borrow().get(&key).copied()) {
        return width;
    }
    let width = text::measure(label, font).0;
    #[cfg(test)]
    SHAPED.with(|n| n.set(n.get() + 1));
    WIDTHS.with(|w| {
        let mut widths = w.borrow_mut();
        if widths.len() >= MEASURED {
            widths.clear();
        }
        widths.insert(key, width);
    });
    width
}

/// The widths of the labels of each column of `widths` (each label's) in `columns`
/// columns, px.
fn column_widths(widths: &[f64], columns: usize) -> Vec<f64> {
    let rows = rows(widths.len(), columns);
    widths
        .chunks(rows)
        .map(|column| column.iter().copied().fold(0.0, f64::max))
        .collect()
}

/// A swatch's room and the space before its label, in em (matplotlib's handlelength is
/// 2.0: long enough for two periods of a dash).
const SWATCH: f64 = 2.0;
const SPACE: f64 = 0.4;
/// Room between columns, em.
const COLUMN_GAP: f64 = 1.2;

/// A legend's size in `columns` columns, px.
pub(crate) fn legend_size_in(entries: &[Entry], theme: &Theme, columns: usize) -> (f64, f64) {
    size_of(&label_widths(entries, theme), theme, columns)
}

/// The size in `columns` columns of a legend whose labels are `widths` wide, px.
fn size_of(widths: &[f64], theme: &Theme, columns: usize) -> (f64, f64) {
    let f = theme.font;
    let line = text::line_height(f);
    let widths_of_columns = column_widths(widths, columns);
    let used = widths_of_columns.len().max(1) as f64;
    (
        SPACE * f
            + widths_of_columns
                .iter()
                .map(|w| w + (SWATCH + SPACE) * f)
                .sum::<f64>()
            + (used - 1.0) * COLUMN_GAP * f
            + 2.0 * SPACE * f,
        rows(widths.len(), columns) as f64 * line + 2.0 * SPACE * f,
    )
}

/// The most columns (up to one per entry) in which a legend is at most `width` px wide,
/// or `None` if even one column is wider.
pub(crate) fn columns_within(entries: &[Entry], theme: &Theme, width: f64) -> Option<usize> {
    let widths = label_widths(entries, theme);
    (1..=entries.len().max(1))
        .rev()
        .find(|&n| size_of(&widths, theme, n).0 <= width)
        // Columns as filled: 5 entries asked in 4 columns fill 3 of 2 rows.
        .map(|n| entries.len().max(1).div_ceil(rows(entries.len(), n)))
}

/// Draws a legend in `columns` columns with its top-left corner at `at`, px. The box is
/// opaque: no line runs through its text.
pub(crate) fn draw_legend_in(
    canvas: &Canvas,
    entries: &[Entry],
    at: Point,
    theme: &Theme,
    columns: usize,
) {
    let widths = label_widths(entries, theme);
    let (w, h) = size_of(&widths, theme, columns);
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
    let widths = column_widths(&widths, columns);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn theme() -> Theme {
        Theme::for_size((600, 400))
    }

    #[test]
    fn the_column_search_shapes_each_label_once() {
        // Issue 29 item 3: a time series of N joints sized its legend in every column
        // count, shaping every label each time (4000 joints: 105 s).
        let entries: Vec<Entry> = (0..3000)
            .map(|k| Entry {
                swatch: Swatch::Disc(Color::from(style::EQUILIBRIUM)),
                label: format!("joint {k}"),
            })
            .collect();
        let theme = theme();
        let before = SHAPED.with(std::cell::Cell::get);
        let columns = columns_within(&entries, &theme, 2000.0).unwrap();
        let plans = plan_outside(
            &entries,
            &theme,
            crate::geometry::Rect::new(0.0, 0.0, 2000.0, 8000.0),
        );
        let shaped = SHAPED.with(std::cell::Cell::get) - before;
        assert!(columns > 1 && !plans.is_empty(), "{columns} columns");
        assert!(
            shaped <= entries.len(),
            "{shaped} labels shaped for {}",
            entries.len()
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
}
