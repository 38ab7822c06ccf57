//! Time series: quantities against time, one panel each: θᵢ(t), θᵢ'(t) and the total energy
//! E(t) by default, and what the joints' drives do (torque, friction, motor current and
//! voltage) when asked.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{self, BACKGROUND};
use super::{DrawError, draw_legend, draw_mesh, register_font, title_font};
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
                })
                .collect(),
            motors,
        }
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

/// Draws `panels` stacked, filling `root`.
pub fn draw_series<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    series: &TimeSeries,
    panels: &[Panel],
    title: Option<&str>,
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    register_font();
    root.fill(&BACKGROUND)?;
    let area = match title {
        Some(title) => root.titled(title, title_font())?,
        None => root.clone(),
    };
    let areas = area.split_evenly((panels.len(), 1));
    let end = series
        .t
        .last()
        .copied()
        .unwrap_or(1.0)
        .max(f64::MIN_POSITIVE);
    let several = series.runs.len() > 1;
    // Joints keep their colour across runs; other runs are drawn lighter.
    let name = |symbol: String, run: &SeriesRun| {
        if several {
            format!("{symbol} ({})", run.label)
        } else {
            symbol
        }
    };
    let shade = |color: RGBColor, run: usize| if run == 0 { color } else { lighter(color) };
    for (k, (area, panel)) in areas.iter().zip(panels).enumerate() {
        let (description, symbol): (&str, fn(usize) -> String) = match panel {
            Panel::Angle => ("θ (rad)", |i| format!("θ{i}")),
            Panel::Velocity => ("θ' (rad/s)", |i| format!("θ{i}'")),
            Panel::Energy => ("energy (J)", |_| "E".into()),
            Panel::Torque => ("torque (N·m)", |i| format!("τ{i}")),
            Panel::Friction => ("friction (N·m)", |i| format!("τf{i}")),
            Panel::Current => ("current (A)", |i| format!("i{i}")),
            Panel::Voltage => ("voltage (V)", |i| format!("V{i}")),
        };
        let mut lines = Vec::new();
        for (r, run) in series.runs.iter().enumerate() {
            if *panel == Panel::Energy {
                lines.push(Line {
                    name: name(symbol(0), run),
                    values: &run.energy,
                    color: style::series_color(r),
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
                lines.push(Line {
                    name: name(symbol(i + 1), run),
                    values,
                    color: shade(style::series_color(i), r),
                });
            }
        }
        panel_chart(
            area,
            &series.t,
            end,
            description,
            &lines,
            k + 1 == panels.len(),
        )?;
    }
    Ok(())
}

/// One line of a panel.
struct Line<'a> {
    name: String,
    values: &'a [f64],
    color: RGBColor,
}

/// `color` halfway to white.
fn lighter(color: RGBColor) -> RGBColor {
    let half = |c: u8| ((u16::from(c) + 255) / 2) as u8;
    RGBColor(half(color.0), half(color.1), half(color.2))
}

fn panel_chart<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    t: &[f64],
    end: f64,
    description: &str,
    lines: &[Line<'_>],
    show_time_axis: bool,
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    let (low, high) = padded_range(lines.iter().flat_map(|line| line.values.iter().copied()));
    let mut chart = ChartBuilder::on(panel)
        .margin(10)
        .x_label_area_size(if show_time_axis { 40 } else { 22 })
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..end, low..high)?;
    draw_mesh(&mut chart, show_time_axis.then_some("t (s)"), description)?;
    for line in lines {
        let style = line.color.stroke_width(2);
        chart
            .draw_series(LineSeries::new(
                t.iter().copied().zip(line.values.iter().copied()),
                style,
            ))?
            .label(line.name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }
    let corner = quietest_corner(t, end, (low, high), lines);
    draw_legend(&mut chart, corner)
}

/// The corner of a panel where the legend hides the fewest samples: the legend covers about
/// the left or right 30 % of the width and a height that grows with its lines. Ties go to
/// the upper left, then upper right, lower left, lower right.
fn quietest_corner(
    t: &[f64],
    end: f64,
    (low, high): (f64, f64),
    lines: &[Line<'_>],
) -> SeriesLabelPosition {
    let height = (0.12 + 0.09 * lines.len() as f64).min(0.9);
    let width = 0.3;
    // (right, upper), in the order ties are broken.
    const CORNERS: [(bool, bool); 4] = [(false, true), (true, true), (false, false), (true, false)];
    let mut counts = [0usize; 4];
    for line in lines {
        for (&time, &value) in t.iter().zip(line.values) {
            let x = time / end;
            let y = (value - low) / (high - low);
            for (count, &(right, upper)) in counts.iter_mut().zip(&CORNERS) {
                let in_x = if right { x >= 1.0 - width } else { x <= width };
                let in_y = if upper {
                    y >= 1.0 - height
                } else {
                    y <= height
                };
                *count += usize::from(in_x && in_y);
            }
        }
    }
    let best = (0..4).min_by_key(|&k| counts[k]).unwrap_or(0);
    match CORNERS[best] {
        (false, true) => SeriesLabelPosition::UpperLeft,
        (true, true) => SeriesLabelPosition::UpperRight,
        (false, false) => SeriesLabelPosition::LowerLeft,
        (true, false) => SeriesLabelPosition::LowerRight,
    }
}

/// The range of finite `values` with 5 % padding; a unit range around a constant.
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
    if span <= 1e-12 * low.abs().max(1.0) {
        return (
            low - 0.5 * low.abs().max(1.0),
            high + 0.5 * high.abs().max(1.0),
        );
    }
    (low - 0.05 * span, high + 0.05 * span)
}
