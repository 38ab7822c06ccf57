//! Bifurcation diagrams: terminal velocity against the swept parameter, the upward and
//! downward passes in two colours with arrowheads along their way, their jumps dashed, and
//! the paper's estimate τ/(B m L²) where it applies.

use super::axes::{self, AxesSpec, Frame};
use super::canvas::Canvas;
use super::legend::{self, Entry, Ink, Placer, Rule, Swatch};
use super::scene::{Cap, Color, Path, Point, Stroke};
use super::style::{self, Theme};
use super::{DrawError, dotted};
use crate::analysis::sweep::{Step, jumps};
use crate::geometry::Rect;
use crate::scenario::Legend;

/// What a sweep figure shows besides its steps.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepLook<'a> {
    pub title: Option<&'a str>,
    pub legend: Legend,
    /// The x axis' title, e.g. "τ₁ (N·m)".
    pub parameter: String,
    /// The parameter's unit, e.g. "N·m": the legend brackets each jump in it.
    pub unit: String,
    /// The paper's estimate as terminal velocity per unit of the parameter (τ/(B m L²) is
    /// 1/(B m L²) times τ), drawn dashed.
    pub(crate) estimate_slope: Option<f64>,
}

/// Draws `steps` filling the canvas.
pub(crate) fn draw_sweep(
    canvas: &Canvas,
    steps: &[Step],
    look: &SweepLook<'_>,
) -> Result<(), DrawError> {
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
    let found = jumps(steps);
    let entries = legend_entries(steps, &found, look, &theme);
    let placer = Placer {
        entries: &entries,
        place: look.legend,
        rule: Rule::Weighed,
        theme,
        width,
    };
    let ink_of = |_: usize, frame: &Frame| {
        let probe = Canvas::sized((width, height), theme);
        draw_steps(&probe, steps, &found, frame, look, &theme);
        let mut ink = Ink::new(frame.plot, &theme);
        ink.add(&probe.take().items, true);
        ink
    };
    let frames = |outer: Rect| vec![Frame::layout(outer, &spec, &theme, None)];
    // The title gives way first, then the legend's size (the smaller only where it gains
    // clearly).
    let (placed, title_dropped) =
        legend::under_title(canvas, look.title, (width, height), |room, sizes| {
            placer.place(room, 0.0, sizes, &frames, &ink_of)
        });
    axes::begin_chart(canvas, look.title, title_dropped);
    if placed.left_out {
        canvas.leave_out("legend");
    }
    for frame in &placed.frames {
        frame.draw_under(canvas, &theme)?;
        draw_steps(canvas, steps, &found, frame, look, &theme);
        frame.draw_spines(canvas, &theme);
    }
    if let Some((at, columns)) = placed.at {
        legend::draw_legend_in(canvas, &entries, at, &placed.theme, columns);
    }
    Ok(())
}

/// The legend: each pass drawn (its swatch as its line is drawn: width, dash, step dots
/// and arrowheads), the jumps `found`, the paper's estimate where drawn.
fn legend_entries(
    steps: &[Step],
    found: &[(Step, Step)],
    look: &SweepLook<'_>,
    theme: &Theme,
) -> Vec<Entry> {
    let up: Color = style::series_color(0).into();
    let down: Color = style::series_color(1).into();
    let mut entries = Vec::new();
    // Each swatch as its line is drawn: width, dash, step dots and arrowheads.
    for (is_up, color, label) in [(true, up, "going up"), (false, down, "going down")] {
        if steps.iter().any(|s| s.up == is_up) {
            let width = branch_width(is_up, theme);
            entries.push(Entry {
                swatch: Swatch::Marked {
                    color,
                    width,
                    dash: None,
                    dot: Some(step_dot(width, theme)),
                    arrow: Some(ARROW * width),
                },
                label: label.into(),
            });
        }
    }
    let jump_swatch = Swatch::Marked {
        color: style::INK.into(),
        width: 0.75 * theme.line,
        dash: jump_dash(theme),
        dot: None,
        arrow: Some(ARROW * theme.line),
    };
    // One entry for every jump: they share one sample (issue 32: two entries with one
    // sample told nothing apart).
    if let Some(label) = jump_label(found, &look.unit) {
        entries.push(Entry {
            swatch: jump_swatch,
            label,
        });
    }
    if look.estimate_slope.is_some() {
        entries.push(Entry {
            swatch: Swatch::Line(
                style::MANIFOLD.into(),
                estimate_stroke(theme).width,
                estimate_stroke(theme).dash,
            ),
            label: "paper's estimate $τ$/($B$ $m$ $L$²)".into(),
        });
    }
    entries
}

/// Most jumps the legend names one by one; beyond, the first few and how many more.
const NAMED_JUMPS: usize = 4;

/// The legend's words for the jumps `found`, in one entry as short as two were wide:
/// "jump ↑ 9.7–9.8 N·m", or "jumps ↑ 9.7–9.8, ↓ 0.7–0.8 N·m" (each bracketed to the step:
/// the jump lies somewhere between the two values; the arrow is the way it jumps, as the
/// plot's arrowheads point), and past [`NAMED_JUMPS`] the first three and "4 more"; `None`
/// without jumps.
fn jump_label(found: &[(Step, Step)], unit: &str) -> Option<String> {
    let one = |(a, b): &(Step, Step)| {
        format!(
            "{} {}",
            if a.up { "↑" } else { "↓" },
            crate::numbers::bracket(a.value.min(b.value), a.value.max(b.value)),
        )
    };
    let named = if found.len() <= NAMED_JUMPS {
        found.len()
    } else {
        NAMED_JUMPS - 1
    };
    let mut parts: Vec<String> = found[..named].iter().map(one).collect();
    if found.len() > named {
        parts.push(format!("{} more", found.len() - named));
    }
    let noun = match found.len() {
        0 => return None,
        1 => "jump",
        _ => "jumps",
    };
    Some(format!(
        "{noun} {} {}",
        parts.join(", "),
        super::text::literal(unit)
    ))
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
    canvas.clip(Some(frame.plot));
    // Down first and wider: where the passes agree, both stay visible.
    for (is_up, color) in [(false, down), (true, up)] {
        let width = branch_width(is_up, &theme);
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
            legend::arrowhead(canvas, p, q, color, ARROW * width);
        }
        for step in &branch {
            let at = frame.to_px((step.value, step.terminal_velocity));
            canvas.fill(Path::circle(at, step_dot(width, &theme)), color);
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
                dash: jump_dash(&theme),
            },
        );
        legend::arrowhead(canvas, p, q, style::INK.into(), ARROW * theme.line);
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

/// Arrowheads' length, in widths of the line they sit on (their width is 0.9 of it: 2.7
/// line widths across, so a head stands clear of its line on both sides).
const ARROW: f64 = 3.0;

/// A pass's line width, px: down a little wider, so that where the passes agree its edges
/// show on both sides of the up line (1.6 × 1.5 pt = 2.4 pt, not the 3.3 pt that swallowed
/// its arrowheads).
fn branch_width(up: bool, theme: &Theme) -> f64 {
    if up { theme.line } else { 1.6 * theme.line }
}

/// The radius of a step's dot on a line `width` px wide, px.
fn step_dot(width: f64, theme: &Theme) -> f64 {
    0.3 * width + 0.3 * theme.marker
}

/// A jump's dash: short dashes (ink).
fn jump_dash(theme: &Theme) -> Option<(f64, f64)> {
    Some((1.5 * theme.line, 1.5 * theme.line))
}

/// The paper's estimate's dash: long dashes (grey), unlike a jump's short ones.
fn estimate_dash(theme: &Theme) -> Option<(f64, f64)> {
    Some((4.5 * theme.line, 2.0 * theme.line))
}

/// The paper's estimate's line: thin, in long grey dashes, drawn over the branches.
fn estimate_stroke(theme: &Theme) -> Stroke {
    Stroke {
        width: 0.6 * theme.line,
        cap: Cap::Butt,
        dash: estimate_dash(theme),
    }
}
