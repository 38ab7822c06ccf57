//! Drawing a laid-out [`Frame`]: grid, ticks, tick labels and axis titles through
//! plotters on the [`Canvas`] backend, then the spines.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::Color as _;

use super::super::canvas::{Canvas, SUB, units};
use super::super::scene::{Cap, Color, Path, Stroke};
use super::super::style::{self, Theme};
use super::super::text::{self, Align, Baseline};
use super::super::{DrawError, FONT_FAMILY};
use super::{Axis, Frame};

impl Frame {
    /// Grid, ticks, tick labels and axis titles (through plotters), then the frame and the
    /// axes' offset notes. Data drawn after this goes over the grid.
    pub fn draw(&self, canvas: &Canvas, theme: &Theme) -> Result<(), DrawError> {
        self.draw_under(canvas, theme)?;
        self.draw_spines(canvas, theme);
        Ok(())
    }

    /// The frame's lines (spines) round the plot: drawn after the data, they lie over it,
    /// as matplotlib's do.
    pub(crate) fn draw_spines(&self, canvas: &Canvas, theme: &Theme) {
        let (l, t, r, b) = self.plot.sides();
        canvas.note_plot(self.plot);
        canvas.stroke_snapped(
            Path::rect(l, t, r, b),
            Color::from(style::INK),
            Stroke {
                width: theme.axis,
                cap: Cap::Square,
                dash: None,
            },
        );
    }

    /// [`Self::draw`] without the spines: grid, ticks, labels, titles and offset notes;
    /// what it could not fit is noted on `canvas`.
    pub(crate) fn draw_under(&self, canvas: &Canvas, theme: &Theme) -> Result<(), DrawError> {
        for what in &self.left_out {
            canvas.leave_out(what);
        }
        let root = canvas.area();
        let (width, height) = canvas.size();
        let (l, t, r, b) = self.plot.sides();
        let u = |v: f64| units(v).max(0) as u32;
        let x_ticks = self.x.ticks.clone();
        let y_ticks = self.y.ticks.clone();
        let mut chart = ChartBuilder::on(&root)
            .margin_left(u(self.outer.left))
            .margin_top(u(t))
            .margin_right(u(width - r))
            .margin_bottom(u(height - self.outer.bottom))
            .x_label_area_size(u(self.outer.bottom - b))
            .y_label_area_size(u(l - self.outer.left))
            .build_cartesian_2d(
                Ticked::new(self.x.range, x_ticks),
                Ticked::new(self.y.range, y_ticks),
            )?;
        let label_of = |axis: &Axis, value: f64| -> String {
            axis.ticks
                .iter()
                .position(|&t| t == value)
                .and_then(|i| axis.labels.labels.get(i).cloned())
                .unwrap_or_default()
        };
        // x tick labels are drawn below, where matplotlib puts them.
        let x_label = |_: &f64| String::new();
        let y_label = |v: &f64| {
            if self.tick_labels.1 {
                label_of(&self.y, *v)
            } else {
                String::new()
            }
        };
        let font = (FONT_FAMILY, theme.font * SUB)
            .into_font()
            .color(&style::INK);
        let grid = style::GRID.stroke_width(u(theme.grid).max(1));
        let axis = style::INK.stroke_width(u(theme.axis).max(1));
        let mut mesh = chart.configure_mesh();
        mesh.max_light_lines(0)
            .bold_line_style(grid)
            .axis_style(axis)
            .set_all_tick_mark_size(units(theme.tick))
            .x_label_formatter(&x_label)
            .y_label_formatter(&y_label)
            .label_style(font.clone())
            .axis_desc_style(font);
        if let Some(title) = &self.x.title {
            mesh.x_desc(title.as_str());
        }
        if let Some(title) = &self.y.title {
            mesh.y_desc(title.as_str());
        }
        mesh.draw()?;
        let ink = Color::from(style::INK);
        if self.tick_labels.0 {
            // matplotlib's pad: the label's box starts a tick length (3.5 pt) below the
            // tick, and that box tops at the height of "l", below the font's ascender.
            let top = b + 2.0 * theme.tick - label_box_drop() * theme.font;
            let (low, high) = self.x.range;
            for (&value, label) in self.x.ticks.iter().zip(&self.x.labels.labels) {
                let x = l + (value - low) / (high - low) * (r - l);
                canvas.text(
                    label,
                    (x, top),
                    theme.font,
                    ink,
                    (Align::Centre, Baseline::Top),
                    0,
                );
            }
        }
        if self.tick_labels.1 && !self.y.labels.offset.is_empty() {
            canvas.text(
                &self.y.labels.offset,
                (l, t - 0.5 * theme.gap),
                theme.font,
                ink,
                (Align::Start, Baseline::Bottom),
                0,
            );
        }
        if self.tick_labels.0 && !self.x.labels.offset.is_empty() {
            canvas.text(
                &self.x.labels.offset,
                (r, self.outer.bottom),
                theme.font,
                ink,
                (Align::End, Baseline::Bottom),
                0,
            );
        }
        Ok(())
    }
}

/// How far below the font's ascender matplotlib's text box tops, em: it measures every
/// line as at least as tall as "lp" (`Text._get_layout`), so a label's box starts at the
/// height of "l".
fn label_box_drop() -> f64 {
    let face = text::face();
    let l_top = face
        .glyph_index('l')
        .and_then(|glyph| face.glyph_bounding_box(glyph))
        .map_or(f64::from(face.ascender()), |bounds| f64::from(bounds.y_max));
    ((f64::from(face.ascender()) - l_top) / text::units_per_em()).max(0.0)
}

/// An f64 axis whose ticks are the ones given (plotters' own would pick others).
struct Ticked {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ticked {
    fn new((low, high): (f64, f64), ticks: Vec<f64>) -> Self {
        Self {
            inner: (low..high).into(),
            ticks,
        }
    }
}

impl Ranged for Ticked {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }
}
