//! A time series' panels: each panel's axis title, unit factor and range, and its lines
//! (one per run and joint shown, targets dashed, energy in ink), named for the legend.

use super::super::dotted;
use super::super::scene::Color;
use super::super::style;
use super::{SeriesRun, TimeSeries};
use crate::scenario::Panel;

/// One line of a panel.
pub(super) struct Line<'a> {
    pub(super) name: String,
    pub(super) values: &'a [f64],
    pub(super) color: Color,
    /// A target, not a measured quantity.
    pub(super) dashed: bool,
    /// The run it belongs to (0: the scenario's own): its line style.
    pub(super) run: usize,
    /// Its place in the figure's legend.
    pub(super) key: LineKey,
    /// Its name where it stands for its joint on several panels ("joint 1 (rigid)").
    pub(super) joint_name: String,
    /// Its name says more than its axis title (an energy note).
    pub(super) noted: bool,
}

/// One panel's axis title and lines.
pub(super) struct PanelData<'a> {
    pub(super) title: String,
    pub(super) lines: Vec<Line<'a>>,
    pub(super) range: (f64, f64),
    /// Axis units per data unit (degrees per radian on angle panels in degrees).
    pub(super) factor: f64,
}

/// A line's place in the figure's one legend: its joint (none for energy), run, and
/// whether it is a target.
pub(super) type LineKey = (Option<usize>, usize, bool);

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

/// How a panel names its quantity of joint i (1-based; 0 for the energy's one).
type Symbol = Box<dyn Fn(usize) -> String>;

/// A panel's axis title, its lines' symbol and its axis units per data unit.
fn panel_axis(panel: Panel, degrees: bool) -> (String, Symbol, f64) {
    let theta_dot = dotted("θ");
    let (unit, angle_factor) = super::super::phase::angle_unit(degrees);
    let factor = if matches!(panel, Panel::Angle | Panel::Velocity) {
        angle_factor
    } else {
        1.0
    };
    let (title, symbol): (String, Symbol) = match panel {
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
    (title, symbol, factor)
}

/// The lines and axis of one panel.
pub(super) fn panel_data(series: &TimeSeries, panel: Panel, degrees: bool) -> PanelData<'_> {
    let (title, symbol, factor) = panel_axis(panel, degrees);
    let lines = panel_lines(series, panel, &symbol);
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

/// A panel's lines: each run's energy, or each shown joint's quantity with, on the angle
/// panel, the scenario's own targets.
fn panel_lines<'a>(series: &'a TimeSeries, panel: Panel, symbol: &Symbol) -> Vec<Line<'a>> {
    let several = series.runs.len() > 1;
    let name = |symbol: String, run: &SeriesRun| {
        if several {
            format!("{symbol} ({})", super::super::text::literal(&run.label))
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
    lines
}
