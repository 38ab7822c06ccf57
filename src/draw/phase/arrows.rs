//! A phase plane's arrow field, as matplotlib's `quiver` draws it.

use super::super::axes::Frame;
use super::super::canvas::Canvas;
use super::super::colourbar::viridis;
use super::super::scene::Path;
use super::super::style;
use crate::analysis::phase::PhasePortrait;

/// Normalized arrows, centred on their grid points, coloured by the plane's speed
/// |(θ̇, θ̈·1 s)| (see [`super::super::colourbar`]), shaped as matplotlib's `quiver` draws them with
/// `width = 0.0025`, `pivot = "mid"` and its default head: a shaft 0.0025 of the plot's
/// width wide (never thinner than [`MIN_SHAFT_PT`]), a head 3 shafts wide and 5 long whose
/// back is swept to 4.5 shafts on the axis, and quiver's autoscaled length, the plot's
/// width / (1.8·max(10, √N)) for N arrows of length 1 (at most 0.9 of a grid cell, so that
/// neighbours never touch).
pub(super) fn draw_arrows(
    canvas: &Canvas,
    portrait: &PhasePortrait,
    frame: &Frame,
    magnitudes: &[f64],
    (low, high): (f64, f64),
) {
    let spec = &portrait.spec;
    let (l, t, r, b) = frame.plot.sides();
    let pixels_per_theta = (r - l) / (spec.theta.1 - spec.theta.0);
    let pixels_per_omega = (b - t) / (spec.omega.1 - spec.omega.0);
    let (columns, rows) = (f64::from(spec.arrows.0), f64::from(spec.arrows.1));
    let cell = ((r - l) / (columns - 1.0).max(1.0)).min((b - t) / (rows - 1.0).max(1.0));
    let count = (columns * rows).max(1.0);
    let length = ((r - l) / (1.8 * count.sqrt().max(10.0))).min(0.9 * cell);
    let width = (QUIVER_WIDTH * (r - l)).max(MIN_SHAFT_PT / style::POINTS_PER_PIXEL);
    // matplotlib's `_h_arrows` outline in shaft widths along the arrow (tail at 0) and
    // across it; a head longer than the arrow shrinks the whole outline (its `minshaft`).
    let along = length / width;
    let (outline, shrink) = if along >= HEAD_LENGTH {
        (
            [
                (0.0, 0.5),
                (along - HEAD_AXIS_LENGTH, 0.5),
                (along - HEAD_LENGTH, 0.5 * HEAD_WIDTH),
                (along, 0.0),
            ],
            1.0,
        )
    } else {
        (
            [
                (0.0, 0.5),
                (HEAD_LENGTH - HEAD_AXIS_LENGTH, 0.5),
                (0.0, 0.5 * HEAD_WIDTH),
                (HEAD_LENGTH, 0.0),
            ],
            along / HEAD_LENGTH,
        )
    };
    let scale = width * shrink;
    let tip = outline[3].0;
    for (arrow, &magnitude) in portrait.arrows.iter().zip(magnitudes) {
        // Direction on screen (y down).
        let (dx, dy) = (
            arrow.d_theta * pixels_per_theta,
            -arrow.d_omega * pixels_per_omega,
        );
        let norm = dx.hypot(dy);
        if !(norm > 0.0 && norm.is_finite() && magnitude.is_finite()) {
            continue;
        }
        let color = viridis(if high > low {
            (magnitude - low) / (high - low)
        } else {
            0.5
        });
        let (ux, uy) = (dx / norm, dy / norm);
        let (cx, cy) = frame.to_px((arrow.theta, arrow.omega));
        // pivot = "mid": the outline's middle on the grid point.
        let at = |(s, n): (f64, f64)| {
            let (s, n) = ((s - 0.5 * tip) * scale, n * scale);
            (cx + s * ux - n * uy, cy + s * uy + n * ux)
        };
        let upper = outline.map(at);
        let lower = outline.map(|(s, n)| at((s, -n)));
        canvas.fill(
            Path::polygon([
                upper[0], upper[1], upper[2], upper[3], lower[2], lower[1], lower[0],
            ]),
            color,
        );
    }
}

/// matplotlib's quiver `width` at the reference settings: shaft width per plot width.
const QUIVER_WIDTH: f64 = 0.0025;
/// The thinnest shaft, pt: what a journal prints reliably (matplotlib's 89 mm reference
/// figure asks `width = 0.003`, which is 0.5 pt there).
const MIN_SHAFT_PT: f64 = 0.5;
/// quiver's default `headwidth`, `headlength` and `headaxislength`, in shaft widths.
const HEAD_WIDTH: f64 = 3.0;
const HEAD_LENGTH: f64 = 5.0;
const HEAD_AXIS_LENGTH: f64 = 4.5;
