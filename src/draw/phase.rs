//! Phase planes as in the paper's Figures 1–5: normalized arrows coloured by magnitude,
//! one colour per trajectory with its start in the legend, and the equilibria marked.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{self, BACKGROUND};
use super::{DrawError, draw_legend, draw_mesh, register_font, title_font};
use crate::phase::PhasePortrait;

/// Draws `portrait` filling `root`.
pub fn draw_phase<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    portrait: &PhasePortrait,
    title: Option<&str>,
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    register_font();
    root.fill(&BACKGROUND)?;
    let spec = &portrait.spec;
    let mut builder = ChartBuilder::on(root);
    builder
        .margin(14)
        .x_label_area_size(42)
        .y_label_area_size(58);
    if let Some(title) = title {
        builder.caption(title, title_font());
    }
    let mut chart =
        builder.build_cartesian_2d(spec.theta.0..spec.theta.1, spec.omega.0..spec.omega.1)?;
    draw_mesh(&mut chart, Some("θ (rad)"), "θ' (rad/s)")?;

    // Arrows have one length on screen: direction from the field in pixel space.
    let (x_pixels, y_pixels) = chart.plotting_area().get_pixel_range();
    let pixels_per_theta = f64::from(x_pixels.end - x_pixels.start) / (spec.theta.1 - spec.theta.0);
    let pixels_per_omega = f64::from(y_pixels.end - y_pixels.start) / (spec.omega.1 - spec.omega.0);
    let cell = (f64::from(x_pixels.end - x_pixels.start) / f64::from(spec.arrows.0))
        .min(f64::from(y_pixels.end - y_pixels.start) / f64::from(spec.arrows.1));
    let length = 0.75 * cell;
    let on_screen: Vec<(f64, f64)> = portrait
        .arrows
        .iter()
        .map(|a| (a.d_theta * pixels_per_theta, -a.d_omega * pixels_per_omega))
        .collect();
    let magnitudes: Vec<f64> = on_screen.iter().map(|(x, y)| x.hypot(*y)).collect();
    let (low, high) = log_range(&magnitudes);
    for ((arrow, (dx, dy)), magnitude) in portrait.arrows.iter().zip(&on_screen).zip(&magnitudes) {
        if !(*magnitude > 0.0 && magnitude.is_finite()) {
            continue;
        }
        let color = magnitude_color(*magnitude, low, high);
        let foot = chart.backend_coord(&(arrow.theta, arrow.omega));
        let (ux, uy) = (dx / magnitude, dy / magnitude);
        let tail = (
            f64::from(foot.0) - 0.5 * length * ux,
            f64::from(foot.1) - 0.5 * length * uy,
        );
        let tip = (tail.0 + length * ux, tail.1 + length * uy);
        let head = 0.3 * length;
        let barb = |angle: f64| {
            let (s, c) = angle.sin_cos();
            let (bx, by) = (ux * c - uy * s, ux * s + uy * c);
            (round(tip.0 - head * bx), round(tip.1 - head * by))
        };
        let tip_pixel = (round(tip.0), round(tip.1));
        root.draw(&PathElement::new(
            vec![(round(tail.0), round(tail.1)), tip_pixel],
            color.stroke_width(1),
        ))?;
        root.draw(&PathElement::new(
            vec![barb(0.45), tip_pixel, barb(-0.45)],
            color.stroke_width(1),
        ))?;
    }

    // Curves are cut where they leave the view: plotters would draw the outside parts
    // squashed onto the frame.
    let inside = |&(theta, omega): &(f64, f64)| {
        (spec.theta.0..=spec.theta.1).contains(&theta)
            && (spec.omega.0..=spec.omega.1).contains(&omega)
    };
    for (i, curve) in portrait.curves.iter().enumerate() {
        let color = style::series_color(i);
        let style = color.stroke_width(2);
        let pieces = curve
            .points
            .chunk_by(|a, b| inside(a) == inside(b))
            .filter(|piece| inside(&piece[0]));
        chart
            .draw_series(pieces.map(|piece| PathElement::new(piece.to_vec(), style)))?
            .label(format!(
                "θ₀ = {:.2}, θ'₀ = {:.2}",
                curve.start.0, curve.start.1
            ))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }

    if !portrait.held.is_empty() {
        let style = style::EQUILIBRIUM.stroke_width(5);
        chart
            .draw_series(
                portrait
                    .held
                    .iter()
                    .map(|&(low, high)| PathElement::new(vec![(low, 0.0), (high, 0.0)], style)),
            )?
            .label("held by static friction")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }
    if !portrait.equilibria.is_empty() {
        let stable = portrait.equilibria.iter().filter(|e| e.stable);
        let unstable = portrait.equilibria.iter().filter(|e| !e.stable);
        chart
            .draw_series(
                stable.map(|e| Circle::new((e.theta, 0.0), 5, style::EQUILIBRIUM.filled())),
            )?
            .label("equilibrium (τ = m g L cos θ)")
            .legend(|(x, y)| Circle::new((x + 9, y), 5, style::EQUILIBRIUM.filled()));
        chart.draw_series(
            unstable.map(|e| Circle::new((e.theta, 0.0), 5, style::EQUILIBRIUM.stroke_width(2))),
        )?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
}

fn round(value: f64) -> i32 {
    value.round() as i32
}

/// The smallest and largest positive finite magnitudes, as logarithms.
fn log_range(magnitudes: &[f64]) -> (f64, f64) {
    let logs = magnitudes
        .iter()
        .filter(|m| **m > 0.0 && m.is_finite())
        .map(|m| m.ln());
    let (low, high) = logs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if low.is_finite() {
        (low, high)
    } else {
        (0.0, 0.0)
    }
}

/// A colour from the magnitude ramp, by where `magnitude` falls on a log scale.
fn magnitude_color(magnitude: f64, low: f64, high: f64) -> RGBColor {
    let fraction = if high > low {
        (magnitude.ln() - low) / (high - low)
    } else {
        0.5
    };
    let last = style::MAGNITUDE.len() - 1;
    style::MAGNITUDE[((fraction * last as f64).round() as usize).min(last)]
}
