//! Bifurcation diagrams: terminal velocity against the swept parameter, the upward and
//! downward passes in two colours with arrowheads along their way, their jumps dashed, and
//! the paper's estimate τ/(B m L²) where it applies.

use super::axes::{self, AxesSpec, Frame, Rect};
use super::canvas::Canvas;
use super::legend::{self, Entry, Ink, Inside, LegendPlace, Outside, Swatch};
use super::scene::{Cap, Color, Path, Point, Stroke};
use super::style::{self, Theme};
use super::{DrawError, dotted};
use crate::analysis::sweep::{Step, jumps};

/// What a sweep figure shows besides its steps.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepLook<'a> {
    pub title: Option<&'a str>,
    pub legend: LegendPlace,
    /// The x axis' title, e.g. "τ₁ (N·m)".
    pub parameter: String,
    /// The paper's estimate as terminal velocity per unit of the parameter (τ/(B m L²) is
    /// 1/(B m L²) times τ), drawn dashed.
    pub estimate_slope: Option<f64>,
}

/// Draws `steps` filling the canvas.
pub fn draw_sweep(canvas: &Canvas, steps: &[Step], look: &SweepLook<'_>) -> Result<(), DrawError> {
    let (width, height) = canvas.size();
    let theme = canvas.theme();
    let (x_low, x_high) = steps
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
            (a.min(s.value), b.max(s.value))
        });
    let values = steps.iter().map(|s| s.terminal_velocity).chain(
        look.estimate_slope
            .into_iter()
            .flat_map(|k| [k * x_low, k * x_high]),
    );
    let (mut y_low, mut y_high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if y_high.partial_cmp(&y_low) != Some(std::cmp::Ordering::Greater) {
        (y_low, y_high) = (y_low - 1.0, y_high + 1.0);
    }
    let pad_x = 0.03 * (x_high - x_low).max(f64::MIN_POSITIVE);
    let pad_y = 0.05 * (y_high - y_low);
    let theta_dot = dotted("θ");
    let y_title = format!("terminal {theta_dot} (rad/s)");
    let spec = AxesSpec {
        x_range: (x_low - pad_x, x_high + pad_x),
        y_range: (y_low - pad_y, y_high + pad_y),
        x_title: Some(&look.parameter),
        y_title: &y_title,
        x_tick_labels: true,
        units: (1.0, 1.0),
        angles: (false, false),
    };
    let up: Color = style::series_color(0).into();
    let down: Color = style::series_color(1).into();
    let mut entries = Vec::new();
    for (is_up, color, label) in [(true, up, "going up"), (false, down, "going down")] {
        if steps.iter().any(|s| s.up == is_up) {
            entries.push(Entry {
                swatch: Swatch::Line(color, theme.line, None),
                label: label.into(),
            });
        }
    }
    let found = jumps(steps);
    if !found.is_empty() {
        entries.push(Entry {
            swatch: Swatch::Line(
                style::INK.into(),
                0.75 * theme.line,
                Some((2.0 * theme.line, 1.5 * theme.line)),
            ),
            label: "jump".into(),
        });
    }
    if look.estimate_slope.is_some() {
        entries.push(Entry {
            swatch: Swatch::Line(
                style::MANIFOLD.into(),
                estimate_stroke(&theme).width,
                estimate_stroke(&theme).dash,
            ),
            label: "paper's estimate $τ$/($B$ $m$ $L$²)".into(),
        });
    }
    let wanted = !entries.is_empty() && look.legend != LegendPlace::None;
    let ink_of = |frame: &Frame| {
        let probe = Canvas::sized((width, height), theme);
        draw_steps(&probe, steps, &found, frame, look, &theme);
        let mut ink = Ink::new(frame.plot, &theme);
        ink.add(&probe.take().items, true);
        ink
    };
    // `lt`: the legend's sizes (its text smaller than the figure's as a last resort).
    let plan = |top: f64, with_legend: bool, lt: &Theme| -> (Frame, Option<(Point, usize)>, bool) {
        let room: Rect = (theme.pad, top, width - theme.pad, height - theme.pad);
        let frame = Frame::layout(room, &spec, &theme, None);
        if !(wanted && with_legend) {
            return (frame, None, wanted);
        }
        let ink = ink_of(&frame);
        let size = legend::legend_size(&entries, lt);
        if let Inside::At(at) = legend::place_inside(frame.plot, size, look.legend, &ink, lt) {
            return (frame, Some((at, 1)), false);
        }
        for plan in legend::plan_outside(&entries, lt, room) {
            let (frame, at, columns) = match plan {
                Outside::Below {
                    columns,
                    height: taken,
                } => {
                    let frame = Frame::layout(
                        (room.0, room.1, room.2, room.3 - taken),
                        &spec,
                        &theme,
                        None,
                    );
                    let size = legend::legend_size_in(&entries, lt, columns);
                    let at = legend::below(frame.plot, frame.outer.3, size, width, lt);
                    (frame, at, columns)
                }
                Outside::Right { width: taken } => {
                    let frame = Frame::layout(
                        (room.0, room.1, room.2 - taken, room.3),
                        &spec,
                        &theme,
                        None,
                    );
                    let at = (frame.outer.2 + theme.gap, frame.plot.1);
                    (frame, at, 1)
                }
            };
            if legend::roomy(frame.plot, room) && frame.left_out.is_empty() {
                return (frame, Some((at, columns)), false);
            }
        }
        (frame, None, true)
    };
    let mut title_dropped = false;
    let mut lt = theme;
    let mut top = axes::below_title(canvas, look.title);
    let mut layout = plan(top, true, &lt);
    if (layout.0.cramped() || layout.2) && look.title.is_some() {
        title_dropped = true;
        top = theme.pad;
        layout = plan(top, true, &lt);
    }
    // Then the legend's text gets smaller, as a matplotlib user would set its fontsize.
    for smaller in legend::smaller(&theme) {
        if !layout.2 {
            break;
        }
        let tried = plan(top, true, &smaller);
        if !tried.2 {
            (layout, lt) = (tried, smaller);
        }
    }
    let (frame, legend_at, left_out) = layout;
    axes::begin_chart(canvas, look.title, title_dropped);
    if left_out {
        canvas.leave_out("legend");
    }
    frame.draw_under(canvas, &theme)?;
    draw_steps(canvas, steps, &found, &frame, look, &theme);
    frame.draw_spines(canvas, &theme);
    if let Some((at, columns)) = legend_at {
        legend::draw_legend_in(canvas, &entries, at, &lt, columns);
    }
    Ok(())
}

/// The steps, the jumps and the estimate over them, clipped to the plot.
fn draw_steps(
    canvas: &Canvas,
    steps: &[Step],
    found: &[(Step, Step)],
    frame: &Frame,
    look: &SweepLook<'_>,
    theme: &Theme,
) {
    let theme = *theme;
    let (x_low, x_high) = steps
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
            (a.min(s.value), b.max(s.value))
        });
    let up: Color = style::series_color(0).into();
    let down: Color = style::series_color(1).into();
    let (l, t, r, b) = frame.plot;
    canvas.clip(Some((l, t, r, b)));
    // Down first and wider: where the passes agree, both stay visible.
    for (is_up, color, width) in [(false, down, 2.2 * theme.line), (true, up, theme.line)] {
        // A branch is drawn between its steps except across its jumps.
        let branch: Vec<&Step> = steps.iter().filter(|s| s.up == is_up).collect();
        let mut piece: Vec<Point> = Vec::new();
        for (k, step) in branch.iter().enumerate() {
            let jumped = k > 0 && found.iter().any(|(a, b)| a == branch[k - 1] && b == *step);
            if jumped {
                canvas.stroke(Path::polyline(piece.drain(..)), color, Stroke::round(width));
            }
            piece.push(frame.to_px((step.value, step.terminal_velocity)));
        }
        canvas.stroke(Path::polyline(piece), color, Stroke::round(width));
        // Arrowheads along the way, about every eighth of the branch.
        let every = (branch.len() / 8).max(1);
        for k in (every / 2..branch.len().saturating_sub(1)).step_by(every) {
            let (a, b) = (branch[k], branch[k + 1]);
            if found.iter().any(|(x, y)| x == a && y == b) {
                continue;
            }
            let (p, q) = (
                frame.to_px((a.value, a.terminal_velocity)),
                frame.to_px((b.value, b.terminal_velocity)),
            );
            arrowhead(canvas, p, q, color, 3.0 * theme.line);
        }
        for step in &branch {
            let at = frame.to_px((step.value, step.terminal_velocity));
            canvas.fill(Path::circle(at, 0.3 * width + 0.3 * theme.marker), color);
        }
    }
    for (a, b) in found {
        let (p, q) = (
            frame.to_px((a.value, a.terminal_velocity)),
            frame.to_px((b.value, b.terminal_velocity)),
        );
        canvas.stroke(
            Path::polyline([p, q]),
            style::INK.into(),
            Stroke {
                width: 0.75 * theme.line,
                cap: Cap::Butt,
                dash: Some((2.0 * theme.line, 1.5 * theme.line)),
            },
        );
        arrowhead(canvas, p, q, style::INK.into(), 3.0 * theme.line);
    }
    // The estimate last, thin and dashed: over the branches it lies on, both show.
    if let Some(slope) = look.estimate_slope {
        canvas.stroke(
            Path::polyline([
                frame.to_px((x_low, slope * x_low)),
                frame.to_px((x_high, slope * x_high)),
            ]),
            style::MANIFOLD.into(),
            estimate_stroke(&theme),
        );
    }
    canvas.clip(None);
}

/// The paper's estimate's line: thin and dashed, drawn over the branches.
fn estimate_stroke(theme: &Theme) -> Stroke {
    Stroke {
        width: 0.6 * theme.line,
        cap: Cap::Butt,
        dash: Some((4.0 * theme.line, 2.0 * theme.line)),
    }
}

/// A filled arrowhead at the middle of p → q, pointing towards q.
fn arrowhead(canvas: &Canvas, p: Point, q: Point, color: Color, size: f64) {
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
