//! Time series: θᵢ(t), θᵢ'(t) and the total energy E(t), one panel each.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{self, BACKGROUND};
use super::{DrawError, draw_legend, draw_mesh, register_font, title_font};

/// Sampled values of one or more runs at common times.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeSeries {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// The scenario's own run first, then the others drawn beside it.
    pub runs: Vec<SeriesRun>,
}

/// One run's samples.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SeriesRun {
    /// Names the run in legends (empty for the scenario's own when it is alone).
    pub label: String,
    /// `angles[i][k]`: θ of joint i at t[k], rad.
    pub angles: Vec<Vec<f64>>,
    /// `velocities[i][k]`: θ' of joint i at t[k], rad/s.
    pub velocities: Vec<Vec<f64>>,
    /// Kinetic plus potential energy at t[k], J.
    pub energy: Vec<f64>,
}

impl TimeSeries {
    /// Empty series of runs named `labels`, for an arm of `joints` joints.
    pub fn new(joints: usize, labels: Vec<String>) -> Self {
        Self {
            t: Vec::new(),
            runs: labels
                .into_iter()
                .map(|label| SeriesRun {
                    label,
                    angles: vec![Vec::new(); joints],
                    velocities: vec![Vec::new(); joints],
                    energy: Vec::new(),
                })
                .collect(),
        }
    }

    /// Adds the samples at `t`: each run's state [θ₁, θ₁', …] and energy, in run order.
    pub fn push<'a>(&mut self, t: f64, samples: impl IntoIterator<Item = (&'a [f64], f64)>) {
        self.t.push(t);
        for (run, (state, energy)) in self.runs.iter_mut().zip(samples) {
            for (i, (angles, velocities)) in
                run.angles.iter_mut().zip(&mut run.velocities).enumerate()
            {
                angles.push(state[2 * i]);
                velocities.push(state[2 * i + 1]);
            }
            run.energy.push(energy);
        }
    }
}

/// Draws the three panels filling `root`.
pub fn draw_series<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    series: &TimeSeries,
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
    let panels = area.split_evenly((3, 1));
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
    let mut angle_lines = Vec::new();
    let mut velocity_lines = Vec::new();
    let mut energy_lines = Vec::new();
    for (r, run) in series.runs.iter().enumerate() {
        for i in 0..run.angles.len() {
            let color = shade(style::series_color(i), r);
            angle_lines.push(Line {
                name: name(format!("θ{}", i + 1), run),
                values: &run.angles[i],
                color,
            });
            velocity_lines.push(Line {
                name: name(format!("θ{}'", i + 1), run),
                values: &run.velocities[i],
                color,
            });
        }
        energy_lines.push(Line {
            name: name("E".into(), run),
            values: &run.energy,
            color: style::series_color(r),
        });
    }
    for (panel, (description, lines, last)) in panels.iter().zip([
        ("θ (rad)", angle_lines, false),
        ("θ' (rad/s)", velocity_lines, false),
        ("energy (J)", energy_lines, true),
    ]) {
        panel_chart(panel, &series.t, end, description, &lines, last)?;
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
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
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
