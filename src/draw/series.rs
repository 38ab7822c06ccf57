//! Time series: quantities against time, one panel each: θᵢ(t), θ̇ᵢ(t) and the total energy
//! E(t) by default, and what the joints' drives do (torque, friction, motor current and
//! voltage) when asked.

use super::axes::{self, AxesSpec, Frame, Rect};
use super::canvas::Canvas;
use super::legend::{self, Entry, LegendPlace, Swatch};
use super::phase::simplify;
use super::scene::{Color, Path, Point, Stroke};
use super::style::{self, Theme};
use super::{DrawError, dotted};
use crate::drive::Signals;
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
    /// A controller's target of each joint's angle at each sample, rad (empty for joints
    /// without a controller), drawn dashed on the angle panel.
    pub targets: Vec<Vec<f64>>,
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
    pub legend: LegendPlace,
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
}

/// One panel's axis title and lines.
struct PanelData<'a> {
    title: String,
    lines: Vec<Line<'a>>,
    range: (f64, f64),
    /// Axis units per data unit (degrees per radian on angle panels in degrees).
    factor: f64,
}

/// Draws `panels` stacked on one time axis, filling the canvas.
pub fn draw_series(
    canvas: &Canvas,
    series: &TimeSeries,
    panels: &[Panel],
    look: &SeriesLook<'_>,
) -> Result<(), DrawError> {
    let (width, height) = canvas.size();
    let (theme, top) = axes::begin(canvas, look.title);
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
    let count = data.len().max(1) as f64;
    let slot = (height - theme.pad - top) / count;
    let outer_of = |k: usize, right: f64| -> Rect {
        (
            theme.pad,
            top + slot * k as f64,
            right,
            top + slot * (k + 1) as f64 - if k + 1 < data.len() { theme.gap } else { 0.0 },
        )
    };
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
    let lay_out = |right: f64| -> Vec<Frame> {
        let first: Vec<Frame> = (0..data.len())
            .map(|k| Frame::layout(outer_of(k, right), &spec_of(k), &theme, None))
            .collect();
        // One left edge for all, so that the panels line up.
        let left = first.iter().map(|f| f.plot.0).fold(0.0, f64::max);
        (0..data.len())
            .map(|k| Frame::layout(outer_of(k, right), &spec_of(k), &theme, Some(left)))
            .collect()
    };
    let entries: Vec<Vec<Entry>> = data
        .iter()
        .map(|panel| {
            panel
                .lines
                .iter()
                .map(|line| Entry {
                    swatch: Swatch::Line(line.color, theme.line, dash(line, &theme)),
                    label: line.name.clone(),
                })
                .collect()
        })
        .collect();
    let sizes: Vec<(f64, f64)> = entries
        .iter()
        .map(|e| legend::legend_size(e, &theme))
        .collect();
    let mut frames = lay_out(width - theme.pad);
    let mut corners: Vec<Option<Point>> = vec![None; data.len()];
    let mut outside = false;
    if look.legend != LegendPlace::None {
        for (k, frame) in frames.iter().enumerate() {
            let points = pixels(series, &data[k], frame);
            corners[k] =
                legend::legend_corner(frame.plot, sizes[k], look.legend, &points, &theme, false);
            outside |= corners[k].is_none();
        }
        let widest = sizes.iter().map(|s| s.0).fold(0.0, f64::max);
        let fits = widest < 0.4 * (width - 2.0 * theme.pad)
            && frames
                .iter()
                .zip(&sizes)
                .all(|(frame, size)| size.1 < frame.plot.3 - frame.plot.1);
        // Without room outside, the panels whose legend found a free corner keep it there;
        // the others go without.
        if outside && fits {
            frames = lay_out(width - theme.pad - widest - theme.gap);
            for (k, frame) in frames.iter().enumerate() {
                corners[k] = Some((frame.outer.2 + theme.gap, frame.plot.1));
            }
        }
    }
    for (k, frame) in frames.iter().enumerate() {
        frame.draw(canvas, &theme)?;
        canvas.clip(Some(frame.plot));
        // The runs beside the scenario's own first, so that its lines lie on top where
        // they agree.
        let mut order: Vec<&Line<'_>> = data[k].lines.iter().collect();
        order.sort_by_key(|line| std::cmp::Reverse(line.run));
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
                    dash: dash(line, &theme),
                    ..Stroke::round(theme.line)
                },
            );
        }
        canvas.clip(None);
        if let Some(at) = corners[k] {
            legend::draw_legend(canvas, &entries[k], at, &theme);
        }
    }
    Ok(())
}

/// The dash of a line: a target's, else its run's line style.
fn dash(line: &Line<'_>, theme: &Theme) -> Option<(f64, f64)> {
    if line.dashed {
        Some((3.0 * theme.line, 2.0 * theme.line))
    } else {
        style::line_dash(line.run, theme.line)
    }
}

/// Every sample of a panel, px.
fn pixels(series: &TimeSeries, panel: &PanelData<'_>, frame: &Frame) -> Vec<Point> {
    panel
        .lines
        .iter()
        .flat_map(|line| {
            series
                .t
                .iter()
                .zip(line.values)
                .filter(|(_, v)| v.is_finite())
                .map(|(&t, &v)| frame.to_px((t, v)))
        })
        .collect()
}

/// Subscript digits of `n`.
pub(crate) fn subscript(n: usize) -> String {
    const DIGITS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    n.to_string()
        .chars()
        .map(|c| DIGITS[c as usize - '0' as usize])
        .collect()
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
            lines.push(Line {
                name: name(symbol, run),
                values: &run.energy,
                color: style::series_color(r).into(),
                dashed: false,
                run: r,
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
            });
            if panel == Panel::Angle && r == 0 && !series.targets[i].is_empty() {
                lines.push(Line {
                    name: format!("$r${} (target)", subscript(i + 1)),
                    values: &series.targets[i],
                    color: style::series_color(i).into(),
                    dashed: true,
                    run: 0,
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
