//! Time series: quantities against time, one panel each: θᵢ(t), θ̇ᵢ(t) and the total energy
//! E(t) by default, and what the joints' drives do (torque, friction, motor current and
//! voltage) when asked.

use super::axes::{self, AxesSpec, Frame, Rect};
use super::canvas::Canvas;
use super::legend::{self, Entry, Ink, Placer, Rule, Swatch};
use super::phase::simplify;
use super::scene::{Color, Path, Point, Stroke};
use super::style::{self, Theme};
use super::{DrawError, dotted};
use crate::drive::Signals;
use crate::scenario::Legend;
use crate::scenario::Panel;

/// Sampled values of one or more runs at common times.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeSeries {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// The scenario's own run first, then the others drawn beside it.
    pub runs: Vec<SeriesRun>,
    /// Which joints have a motor (their current and voltage are drawn).
    pub motors: Vec<bool>,
    /// The joints drawn (0-based); all when empty.
    pub shown: Vec<usize>,
    /// The stretch of time shown, s; all of it when `None`.
    pub span: Option<(f64, f64)>,
    /// A controller's target of each joint's angle at each sample, as an absolute angle,
    /// rad (empty for joints without a controller), drawn dashed on the angle panel.
    pub targets: Vec<Vec<f64>>,
    /// Whether joint i's controller targets its own angle qᵢ = θᵢ − θᵢ₋₁ (the rigid
    /// model's joint coordinate), so that its line is θᵢ₋₁ + rᵢ on the absolute angle
    /// panel, and its legend says so; else the target is of θᵢ itself.
    pub relative_targets: Vec<bool>,
}

/// One run's samples: `angles[i][k]` is θ of joint i at t[k], and so on.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SeriesRun {
    /// Names the run in legends (empty for the scenario's own when it is alone).
    pub label: String,
    /// θ, rad.
    pub angles: Vec<Vec<f64>>,
    /// θ', rad/s.
    pub velocities: Vec<Vec<f64>>,
    /// Kinetic plus potential energy, J (one per sample).
    pub energy: Vec<f64>,
    /// Actuator torque, N·m (empty unless drives are sampled).
    pub torque: Vec<Vec<f64>>,
    /// Friction torque besides the viscous term, N·m.
    pub friction: Vec<Vec<f64>>,
    /// Motor current, A.
    pub current: Vec<Vec<f64>>,
    /// Motor voltage, V.
    pub voltage: Vec<Vec<f64>>,
    /// Said beside the run's energy: the paper's model of two or more joints leaves out
    /// the coupling forces and does not conserve energy.
    pub energy_note: Option<String>,
}

/// One run's values at one time: the state [θ₁, θ₁', …], its energy (J) and, if sampled,
/// what each joint's drive does.
pub struct Sample<'a> {
    pub state: &'a [f64],
    pub energy: f64,
    pub signals: Option<&'a [Signals]>,
}

impl TimeSeries {
    /// Empty series of runs named `labels`, for an arm of `joints` joints; `motors` says
    /// which joints have a motor.
    pub fn new(joints: usize, labels: Vec<String>, motors: Vec<bool>) -> Self {
        let empty = || vec![Vec::new(); joints];
        Self {
            t: Vec::new(),
            runs: labels
                .into_iter()
                .map(|label| SeriesRun {
                    label,
                    angles: empty(),
                    velocities: empty(),
                    energy: Vec::new(),
                    torque: empty(),
                    friction: empty(),
                    current: empty(),
                    voltage: empty(),
                    energy_note: None,
                })
                .collect(),
            motors,
            shown: Vec::new(),
            span: None,
            targets: vec![Vec::new(); joints],
            relative_targets: vec![false; joints],
        }
    }

    /// Whether joint `i` (0-based) is drawn.
    fn shows(&self, i: usize) -> bool {
        self.shown.is_empty() || self.shown.contains(&i)
    }

    /// Adds the samples at `t`, one per run in run order.
    pub fn push<'a>(&mut self, t: f64, samples: impl IntoIterator<Item = Sample<'a>>) {
        self.t.push(t);
        for (run, sample) in self.runs.iter_mut().zip(samples) {
            for (i, (angles, velocities)) in
                run.angles.iter_mut().zip(&mut run.velocities).enumerate()
            {
                angles.push(sample.state[2 * i]);
                velocities.push(sample.state[2 * i + 1]);
            }
            run.energy.push(sample.energy);
            if let Some(signals) = sample.signals {
                for (i, signal) in signals.iter().enumerate() {
                    run.torque[i].push(signal.torque);
                    run.friction[i].push(signal.friction);
                    run.current[i].push(signal.current);
                    run.voltage[i].push(signal.voltage);
                }
            }
        }
    }
}

/// How a time series is drawn besides its data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesLook<'a> {
    pub title: Option<&'a str>,
    pub legend: Legend,
    /// Angle and velocity panels in degrees (the data stay in radians).
    pub degrees: bool,
    /// Angle panels' ticks in radians at π fractions where they help
    /// (`angle_ticks = "pi"`).
    pub pi_ticks: bool,
}

/// One line of a panel.
struct Line<'a> {
    name: String,
    values: &'a [f64],
    color: Color,
    /// A target, not a measured quantity.
    dashed: bool,
    /// The run it belongs to (0: the scenario's own): its line style.
    run: usize,
    /// Its place in the figure's legend.
    key: LineKey,
    /// Its name where it stands for its joint on several panels ("joint 1 (rigid)").
    joint_name: String,
    /// Its name says more than its axis title (an energy note).
    noted: bool,
}

/// One panel's axis title and lines.
struct PanelData<'a> {
    title: String,
    lines: Vec<Line<'a>>,
    range: (f64, f64),
    /// Axis units per data unit (degrees per radian on angle panels in degrees).
    factor: f64,
}

/// A line's place in the figure's one legend: its joint (none for energy), run, and
/// whether it is a target.
type LineKey = (Option<usize>, usize, bool);

/// Draws `panels` stacked on one time axis, filling the canvas, with one legend for the
/// figure: an entry per (run, joint, target) line, none when every panel has one line
/// that its axis title names.
pub fn draw_series(
    canvas: &Canvas,
    series: &TimeSeries,
    panels: &[Panel],
    look: &SeriesLook<'_>,
) -> Result<(), DrawError> {
    let (width, height) = canvas.size();
    let theme = canvas.theme();
    let end = series
        .t
        .last()
        .copied()
        .unwrap_or(1.0)
        .max(f64::MIN_POSITIVE);
    let (start, end) = series.span.unwrap_or((0.0, end));
    let data: Vec<PanelData<'_>> = panels
        .iter()
        .map(|&p| panel_data(series, p, look.degrees))
        .collect();
    // matplotlib's axes.xmargin = 0.05: 5 % of the span either side, so that the first and
    // last samples (a step at t = 0) stand clear of the frame.
    let margin = 0.05 * (end - start);
    let spec_of = |k: usize| AxesSpec {
        x_range: (start - margin, end + margin),
        y_range: data[k].range,
        x_title: (k + 1 == data.len()).then_some("$t$ (s)"),
        y_title: &data[k].title,
        x_tick_labels: k + 1 == data.len(),
        units: (1.0, data[k].factor),
        angles: (
            false,
            look.pi_ticks && !look.degrees && panels[k] == Panel::Angle,
        ),
    };
    // The panels fill (left, top, right, bottom) px, one slot each; the last slot also
    // holds the x tick labels and title, so that every plot is as tall as the others (as
    // matplotlib's shared-x subplots are).
    let lay_out = |(left, top, right, bottom): Rect| -> Vec<Frame> {
        let count = data.len().max(1);
        let outer_with = |extra: f64| {
            let slot = (bottom - top - extra) / count as f64;
            // On whole logical px, so that every scale snaps the frames alike.
            move |k: usize| -> Rect {
                let low = (top + slot * k as f64).round();
                if k + 1 < count {
                    (left, low, right, (low + slot - theme.gap).round())
                } else {
                    (left, low, right, bottom)
                }
            }
        };
        let even: Vec<Frame> = (0..data.len())
            .map(|k| Frame::layout(outer_with(0.0)(k), &spec_of(k), &theme, None))
            .collect();
        // What the last panel needs below its plot beyond what the others need.
        let below = |f: &Frame| f.outer.3 - f.plot.3;
        let extra = match (even.first(), even.last()) {
            (Some(first), Some(last)) if count > 1 => {
                (below(last) - below(first) - theme.gap).clamp(0.0, 0.5 * (bottom - top))
            }
            _ => 0.0,
        };
        let outer_of = outer_with(extra);
        let first: Vec<Frame> = (0..data.len())
            .map(|k| Frame::layout(outer_of(k), &spec_of(k), &theme, None))
            .collect();
        // One left edge for all, so that the panels line up.
        let aligned = first.iter().map(|f| f.plot.0).fold(0.0, f64::max);
        (0..data.len())
            .map(|k| Frame::layout(outer_of(k), &spec_of(k), &theme, Some(aligned)))
            .collect()
    };
    let entries = figure_entries(&data, &series.runs, &theme);
    let placer = Placer {
        entries: &entries,
        place: look.legend,
        rule: Rule::Weighed,
        theme,
        width,
    };
    let ink_of = |k: usize, frame: &Frame| {
        let probe = Canvas::sized((width, height), theme);
        draw_lines(&probe, series, &data[k], frame, &theme);
        let mut ink = Ink::new(frame.plot, &theme);
        ink.add(&probe.take().items, true);
        ink
    };
    let titled = axes::below_title(canvas, look.title);
    let plan = |dropped: &[bool], sizes: &[Theme]| {
        let top = if dropped[0] { theme.pad } else { titled };
        let room: Rect = (theme.pad, top, width - theme.pad, height - theme.pad);
        placer.place(room, 0.0, sizes, &lay_out, &ink_of)
    };
    // The title gives way first, then the legend's size (the smaller only where it gains
    // clearly).
    let (placed, dropped) = legend::give_way(&[look.title.is_some()], &legend::sizes(&theme), plan);
    axes::begin_chart(canvas, look.title, dropped[0]);
    if placed.left_out {
        canvas.leave_out("legend");
    }
    for (k, frame) in placed.frames.iter().enumerate() {
        frame.draw_under(canvas, &theme)?;
        draw_lines(canvas, series, &data[k], frame, &theme);
        frame.draw_spines(canvas, &theme);
    }
    if let Some((at, columns)) = placed.at {
        legend::draw_legend_in(canvas, &entries, at, &placed.theme, columns);
    }
    Ok(())
}

/// A panel's lines, clipped to its plot: the runs beside the scenario's own first, so
/// that its lines lie on top where they agree.
fn draw_lines(
    canvas: &Canvas,
    series: &TimeSeries,
    panel: &PanelData<'_>,
    frame: &Frame,
    theme: &Theme,
) {
    canvas.clip(Some(frame.plot));
    // Targets last of all, thin and dashed, so that they show over the line that tracks
    // them.
    let mut order: Vec<&Line<'_>> = panel.lines.iter().collect();
    order.sort_by_key(|line| (line.dashed, std::cmp::Reverse(line.run)));
    for line in order {
        let points: Vec<Point> = series
            .t
            .iter()
            .zip(line.values)
            .filter(|(_, v)| v.is_finite())
            .map(|(&t, &v)| frame.to_px((t, v)))
            .collect();
        canvas.stroke(
            Path::polyline(simplify(&points, 0.05)),
            line.color,
            Stroke {
                dash: dash(line, theme),
                ..Stroke::round(line_width(line, theme))
            },
        );
    }
    canvas.clip(None);
}

/// The figure's legend: one entry per distinct line (joint, run, target) in panel order.
/// A line drawn on several panels (θ₁ and θ̇₁) is named by its joint ("joint 1"). No
/// entries when every panel has a single line that its axis title names. With several
/// runs of several joints the legend is factored as matplotlib users do: one entry per
/// joint (a solid swatch in its colour), one per run (a swatch in ink with its line
/// style), then the targets and the energy lines as they are.
fn figure_entries(data: &[PanelData<'_>], runs: &[SeriesRun], theme: &Theme) -> Vec<Entry> {
    let alone = data
        .iter()
        .all(|panel| panel.lines.len() <= 1 && panel.lines.iter().all(|l| !l.noted));
    if alone {
        return Vec::new();
    }
    let mut keys: Vec<(LineKey, Entry, String)> = Vec::new();
    for panel in data {
        for line in &panel.lines {
            let entry = Entry {
                swatch: Swatch::Line(line.color, line_width(line, theme), dash(line, theme)),
                label: line.name.clone(),
            };
            match keys.iter_mut().find(|(key, _, _)| *key == line.key) {
                Some((_, entry, joint_name)) => {
                    if entry.label != line.name {
                        entry.label = joint_name.clone();
                    }
                }
                None => keys.push((line.key, entry, line.joint_name.clone())),
            }
        }
    }
    let mut joints: Vec<usize> = Vec::new();
    let mut drawn_runs: Vec<usize> = Vec::new();
    for ((joint, run, target), _, _) in &keys {
        if let (Some(j), false) = (joint, target) {
            if !joints.contains(j) {
                joints.push(*j);
            }
            if !drawn_runs.contains(run) {
                drawn_runs.push(*run);
            }
        }
    }
    if joints.len() < 2 || drawn_runs.len() < 2 {
        return keys.into_iter().map(|(_, entry, _)| entry).collect();
    }
    let mut entries: Vec<Entry> = joints
        .iter()
        .map(|&j| Entry {
            swatch: Swatch::Line(style::series_color(j).into(), theme.line, None),
            label: format!("joint {}", j + 1),
        })
        .collect();
    entries.extend(drawn_runs.iter().map(|&r| Entry {
        swatch: Swatch::Line(
            style::INK.into(),
            theme.line,
            style::line_dash(r, theme.line),
        ),
        label: runs.get(r).map_or_else(
            || format!("run {}", r + 1),
            |run| super::text::literal(&run.label),
        ),
    }));
    // Targets and energy lines keep their own entries.
    entries.extend(
        keys.into_iter()
            .filter(|((joint, _, target), _, _)| *target || joint.is_none())
            .map(|(_, entry, _)| entry),
    );
    entries
}

/// The width of a line, px: a target's [`TARGET_WIDTH`] of a data line's.
fn line_width(line: &Line<'_>, theme: &Theme) -> f64 {
    if line.dashed {
        TARGET_WIDTH * theme.line
    } else {
        theme.line
    }
}

/// A target's width per data line's: thin enough that the tracking line shows either side.
const TARGET_WIDTH: f64 = 0.6;

/// The dash of a line: a target's, else its run's line style.
fn dash(line: &Line<'_>, theme: &Theme) -> Option<(f64, f64)> {
    if line.dashed {
        Some((3.0 * theme.line, 2.0 * theme.line))
    } else {
        style::line_dash(line.run, theme.line)
    }
}

/// Subscript digits of `n`.
pub(crate) fn subscript(n: usize) -> String {
    const DIGITS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    n.to_string()
        .chars()
        .map(|c| DIGITS[c as usize - '0' as usize])
        .collect()
}

/// The legend's name of joint `i`'s (0-based) target line on the angle panel, which shows
/// absolute angles: "r₁ (target of θ₁)" where the controller targets θᵢ itself, and
/// "θ₁ + r₂ (θ₂ when q₂ = θ₂ − θ₁ is r₂)" where it targets the joint's own angle (the rigid
/// model's): the line is then its parent's angle plus the target, and says so, so that a
/// 45° joint target drawn from −45° to 135° is read for what it is.
fn target_name(i: usize, relative: bool) -> String {
    let (this, parent) = (subscript(i + 1), subscript(i));
    if relative && i > 0 {
        format!(
            "$θ${parent} + $r${this} ($θ${this} when $q${this} = $θ${this} − $θ${parent} is $r${this})"
        )
    } else {
        format!("$r${this} (target of $θ${this})")
    }
}

/// The lines and axis of one panel.
fn panel_data(series: &TimeSeries, panel: Panel, degrees: bool) -> PanelData<'_> {
    let theta_dot = dotted("θ");
    let (unit, angle_factor) = super::phase::angle_unit(degrees);
    let factor = if matches!(panel, Panel::Angle | Panel::Velocity) {
        angle_factor
    } else {
        1.0
    };
    let (title, symbol): (String, Box<dyn Fn(usize) -> String>) = match panel {
        Panel::Angle => (
            format!("$θ$ ({unit})"),
            Box::new(|i| format!("$θ${}", subscript(i))),
        ),
        Panel::Velocity => (
            format!("{theta_dot} ({unit}/s)"),
            Box::new(move |i| format!("{theta_dot}{}", subscript(i))),
        ),
        Panel::Energy => ("energy (J)".into(), Box::new(|_| "$E$".into())),
        Panel::Torque => (
            "torque (N·m)".into(),
            Box::new(|i| format!("$τ${}", subscript(i))),
        ),
        Panel::Friction => (
            "friction (N·m)".into(),
            Box::new(|i| format!("$τ$f{}", subscript(i))),
        ),
        Panel::Current => (
            "current (A)".into(),
            Box::new(|i| format!("$i${}", subscript(i))),
        ),
        Panel::Voltage => (
            "voltage (V)".into(),
            Box::new(|i| format!("$V${}", subscript(i))),
        ),
    };
    let several = series.runs.len() > 1;
    let name = |symbol: String, run: &SeriesRun| {
        if several {
            format!("{symbol} ({})", super::text::literal(&run.label))
        } else {
            symbol
        }
    };
    let mut lines = Vec::new();
    for (r, run) in series.runs.iter().enumerate() {
        if panel == Panel::Energy {
            let symbol = match &run.energy_note {
                Some(note) => format!("{}, {note}", symbol(0)),
                None => symbol(0),
            };
            // In ink, not a joint's colour: in the figure's legend it is no joint's line.
            lines.push(Line {
                name: name(symbol.clone(), run),
                values: &run.energy,
                color: style::INK.into(),
                dashed: false,
                run: r,
                key: (None, r, false),
                joint_name: name(symbol, run),
                noted: run.energy_note.is_some(),
            });
            continue;
        }
        let values = match panel {
            Panel::Angle => &run.angles,
            Panel::Velocity => &run.velocities,
            Panel::Torque => &run.torque,
            Panel::Friction => &run.friction,
            Panel::Current => &run.current,
            Panel::Voltage | Panel::Energy => &run.voltage,
        };
        let motors_only = matches!(panel, Panel::Current | Panel::Voltage);
        for (i, values) in values.iter().enumerate() {
            if motors_only && !series.motors.get(i).copied().unwrap_or(false) {
                continue;
            }
            if !series.shows(i) {
                continue;
            }
            lines.push(Line {
                name: name(symbol(i + 1), run),
                values,
                color: style::run_color(i, r).into(),
                dashed: false,
                run: r,
                key: (Some(i), r, false),
                joint_name: name(format!("joint {}", i + 1), run),
                noted: false,
            });
            if panel == Panel::Angle && r == 0 && !series.targets[i].is_empty() {
                let name = target_name(i, series.relative_targets.get(i) == Some(&true));
                lines.push(Line {
                    name: name.clone(),
                    values: &series.targets[i],
                    color: style::series_color(i).into(),
                    dashed: true,
                    run: 0,
                    key: (Some(i), 0, true),
                    joint_name: name,
                    noted: false,
                });
            }
        }
    }
    let (from, to) = series.span.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let range = padded_range(lines.iter().flat_map(|line| {
        series
            .t
            .iter()
            .zip(line.values.iter())
            .filter(move |(t, _)| **t >= from && **t <= to)
            .map(|(_, v)| *v)
    }));
    PanelData {
        title,
        lines,
        range,
        factor,
    }
}

/// The range of finite `values` with 5 % padding (matplotlib's margins); a unit range
/// around a constant.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (low, high) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !low.is_finite() {
        return (-1.0, 1.0);
    }
    let span = high - low;
    // Below what f64 can tell apart at this size, the values are one constant.
    if span <= 1e-13 * low.abs().max(high.abs()).max(1e-300) {
        return (
            low - 0.5 * low.abs().max(1.0),
            high + 0.5 * high.abs().max(1.0),
        );
    }
    (low - 0.05 * span, high + 0.05 * span)
}
