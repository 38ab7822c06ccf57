//! The colour bar of a phase plane's arrows: matplotlib's viridis over the field's
//! magnitude, with its own ticks, right of the plot.
//!
//! The magnitude is the speed of the state in the plane, √(θ̇² + θ̈²) with θ in rad and θ̇
//! in rad/s. θ̇ is rad/s and θ̈ rad/s², so the sum has one unit only with a time scale: the
//! figure takes 1 s (one rad on the θ axis counts as one rad/s on the θ̇ axis), and the
//! bar reads `speed |(θ̇, θ̈·1 s)| (rad/s)`, which is the number computed.

use super::axes::Frame;
use super::canvas::Canvas;
use super::dotted;
use super::scene::{Cap, Color, Path, Stroke};
use super::style::{self, Theme};
use super::text::{self, Align, Baseline};
use super::ticks;

pub use super::viridis::{viridis, viridis_stops};
use crate::geometry::Rect;

/// A vertical colour bar of the arrows' magnitude, right of the plot.
#[derive(Clone)]
pub(super) struct ColourBar {
    pub(super) low: f64,
    pub(super) high: f64,
    pub(super) ticks: Vec<f64>,
    pub(super) labels: Vec<String>,
    /// Room it takes right of the plot, px.
    pub(super) width: f64,
    pub(super) bar: f64,
    /// Its title along the bar, longest first: the first that fits is drawn.
    titles: Vec<String>,
}

impl ColourBar {
    pub(super) fn new(low: f64, high: f64, theme: &Theme, length: f64) -> Self {
        let bins = ((length / (2.0 * theme.font)).floor() as usize).clamp(1, 9);
        let ticks = ticks::locate(low, high, bins);
        let written = ticks::format(&ticks, low, high);
        let widest = written
            .labels
            .iter()
            .map(|l| text::measure(l, theme.font).0)
            .fold(0.0, f64::max);
        let bar = 1.4 * theme.font;
        Self {
            low,
            high,
            ticks,
            labels: written.labels,
            width: 2.0 * theme.gap
                + bar
                + 2.0 * theme.tick
                + widest
                + theme.gap
                + text::line_height(theme.font),
            bar,
            titles: label().to_vec(),
        }
    }

    /// A bar of [`ColourBar::new`] titled by the first of `titles` (longest first) that fits.
    pub(super) fn titled(
        low: f64,
        high: f64,
        theme: &Theme,
        length: f64,
        titles: Vec<String>,
    ) -> Self {
        Self {
            titles,
            ..Self::new(low, high, theme, length)
        }
    }

    /// Draws the bar with its left edge at `left` px, as tall as the plot of `frame`.
    pub(super) fn draw(&self, canvas: &Canvas, frame: &Frame, left: f64, theme: &Theme) {
        let Rect { top, bottom, .. } = frame.plot;
        let right = left + self.bar;
        // One continuous gradient through viridis' stops: per pixel in a PNG, one shading
        // in a PDF, one linearGradient in an SVG (no bands).
        canvas.gradient(Rect::new(left, top, right, bottom), viridis_stops());
        let ink: Color = style::INK.into();
        canvas.stroke_snapped(
            Path::rect(left, top, right, bottom),
            ink,
            Stroke {
                width: theme.axis,
                cap: Cap::Square,
                dash: None,
            },
        );
        let mut widest: f64 = 0.0;
        for (&value, label) in self.ticks.iter().zip(&self.labels) {
            if self.high <= self.low {
                break;
            }
            let y = bottom - (value - self.low) / (self.high - self.low) * (bottom - top);
            canvas.stroke_snapped(
                Path::polyline([(right, y), (right + theme.tick, y)]),
                ink,
                Stroke {
                    width: theme.axis,
                    cap: Cap::Butt,
                    dash: None,
                },
            );
            widest = widest.max(canvas.text(
                label,
                (right + 2.0 * theme.tick, y),
                theme.font,
                ink,
                (Align::Start, Baseline::Middle),
                0,
            ));
        }
        // The longest title that fits along the bar at the tick labels' size; only then one
        // set smaller, never under 6 pt; else none, and said so.
        let titles = &self.titles;
        let length = bottom - top;
        let least = 6.0 / style::POINTS_PER_PIXEL;
        let fitted = titles
            .iter()
            .find(|t| text::measure(t, theme.font).0 <= length)
            .map(|t| (t, theme.font))
            .or_else(|| {
                titles.iter().find_map(|t| {
                    let size = theme.font * length / text::measure(t, theme.font).0.max(1e-9);
                    (size >= least - 1e-9).then_some((t, size.min(theme.font)))
                })
            });
        if fitted.is_none() {
            canvas.leave_out("colour bar title");
        }
        if let Some((title, size)) = fitted {
            canvas.text(
                title,
                (
                    right + 2.0 * theme.tick + widest + theme.gap,
                    0.5 * (top + bottom),
                ),
                size,
                ink,
                (Align::Centre, Baseline::Top),
                1,
            );
        }
    }
}

/// The bar's title, longest first: the plane's speed, its θ̈ scaled by 1 s so that it has
/// one unit; shorter forms for short bars keep the unit.
fn label() -> [String; 3] {
    let magnitude = format!("|({}, {}·1 s)|", dotted("θ"), double_dotted());
    [
        format!("speed {magnitude} (rad/s)"),
        "speed (rad/s)".into(),
        "rad/s".into(),
    ]
}

/// "θ̈" where the font has the combining diaeresis, else "θ''", as math markup.
fn double_dotted() -> String {
    let text = text::math("θ\u{308}");
    if text::covers(&text) {
        text
    } else {
        text::math("θ''")
    }
}
