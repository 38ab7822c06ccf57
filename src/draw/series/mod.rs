//! Time series: quantities against time, one panel each: θᵢ(t), θ̇ᵢ(t) and the total energy
//! E(t) by default, and what the joints' drives do (torque, friction, motor current and
//! voltage) when asked.

use super::DrawError;
use super::axes::{self, AxesSpec, Frame};
use super::canvas::Canvas;
use super::legend::{self, Entry, Ink, Placer, Rule, Swatch};
use super::phase::simplify;
use super::scene::{Path, Point, Stroke};
use super::style::{self, Theme};
use crate::drive::Signals;
use crate::geometry::Rect;
use crate::scenario::Legend;
use crate::scenario::Panel;

mod panel;

pub(crate) use panel::subscript;
use panel::{Line, LineKey, PanelData, panel_data};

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
    pub(crate) relative_targets: Vec<bool>,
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
    pub(crate) energy_note: Option<String>,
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
pub(crate) struct SeriesLook<'a> {
    pub title: Option<&'a str>,
    pub legend: Legend,
    /// Angle and velocity panels in degrees (the data stay in radians).
    pub degrees: bool,
    /// Angle panels' ticks in radians at π fractions where they help
    /// (`angle_ticks = "pi"`).
    pub pi_ticks: bool,
}

/// Draws `panels` stacked on one time axis, filling the canvas, with one legend for the
/// figure: an entry per (run, joint, target) line, none when every panel has one line
/// that its axis title names.
pub(crate) fn draw_series(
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
    let count = data.len();
    let lay_out = |room: Rect| stack(room, count, &spec_of, &theme);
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
    // The title gives way first, then the legend's size (the smaller only where it gains
    // clearly).
    let (placed, title_dropped) =
        legend::under_title(canvas, look.title, (width, height), |room, sizes| {
            placer.place(room, 0.0, sizes, &lay_out, &ink_of)
        });
    axes::begin_chart(canvas, look.title, title_dropped);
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

/// `panels` panels stacked in (left, top, right, bottom) px, one slot each; the last slot
/// also holds the x tick labels and title, so that every plot is as tall as the others (as
/// matplotlib's shared-x subplots are).
fn stack<'a>(
    rect: Rect,
    panels: usize,
    spec_of: &dyn Fn(usize) -> AxesSpec<'a>,
    theme: &Theme,
) -> Vec<Frame> {
    let (left, top, right, bottom) = rect.sides();
    let count = panels.max(1);
    let outer_with = |extra: f64| {
        let slot = (bottom - top - extra) / count as f64;
        // On whole logical px, so that every scale snaps the frames alike.
        move |k: usize| -> Rect {
            let low = (top + slot * k as f64).round();
            if k + 1 < count {
                Rect::new(left, low, right, (low + slot - theme.gap).round())
            } else {
                Rect::new(left, low, right, bottom)
            }
        }
    };
    let even: Vec<Frame> = (0..panels)
        .map(|k| Frame::layout(outer_with(0.0)(k), &spec_of(k), theme, None))
        .collect();
    // What the last panel needs below its plot beyond what the others need.
    let below = |f: &Frame| f.outer.bottom - f.plot.bottom;
    let extra = match (even.first(), even.last()) {
        (Some(first), Some(last)) if count > 1 => {
            (below(last) - below(first) - theme.gap).clamp(0.0, 0.5 * (bottom - top))
        }
        _ => 0.0,
    };
    let outer_of = outer_with(extra);
    let first: Vec<Frame> = (0..panels)
        .map(|k| Frame::layout(outer_of(k), &spec_of(k), theme, None))
        .collect();
    // One left edge for all, so that the panels line up.
    let aligned = first.iter().map(|f| f.plot.left).fold(0.0, f64::max);
    (0..panels)
        .map(|k| Frame::layout(outer_of(k), &spec_of(k), theme, Some(aligned)))
        .collect()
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
    // A run's energy line is drawn in ink in the run's line style: its entry's very sample.
    // It is that entry (the energy panel's axis names it), with the energy's note.
    let energy_of = |r: usize| {
        keys.iter()
            .any(|((joint, run, _), _, _)| joint.is_none() && *run == r)
    };
    entries.extend(drawn_runs.iter().map(|&r| {
        let mut label = runs.get(r).map_or_else(
            || format!("run {}", r + 1),
            |run| super::text::literal(&run.label),
        );
        if let Some(note) = runs.get(r).and_then(|run| run.energy_note.as_ref())
            && energy_of(r)
        {
            label = format!("{label}, $E$ {note}");
        }
        Entry {
            swatch: Swatch::Line(
                style::INK.into(),
                theme.line,
                style::line_dash(r, theme.line),
            ),
            label,
        }
    }));
    // Targets keep their own entries, and energy lines of runs drawn nowhere else.
    entries.extend(
        keys.into_iter()
            .filter(|((joint, run, target), _, _)| {
                *target || (joint.is_none() && !drawn_runs.contains(run))
            })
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
