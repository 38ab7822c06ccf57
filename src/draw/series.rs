//! Time series: θᵢ(t), θᵢ'(t) and the total energy E(t), one panel each.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{self, BACKGROUND};
use super::{DrawError, draw_legend, draw_mesh, register_font, title_font};

/// Sampled values over a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeSeries {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// `angles[i][k]`: θ of joint i at t[k], rad.
    pub angles: Vec<Vec<f64>>,
    /// `velocities[i][k]`: θ' of joint i at t[k], rad/s.
    pub velocities: Vec<Vec<f64>>,
    /// Kinetic plus potential energy at t[k], J.
    pub energy: Vec<f64>,
}

impl TimeSeries {
    pub fn new(joints: usize) -> Self {
        Self {
            t: Vec::new(),
            angles: vec![Vec::new(); joints],
            velocities: vec![Vec::new(); joints],
            energy: Vec::new(),
        }
    }

    /// Adds the sample of state [θ₁, θ₁', …] at `t` with energy `energy`.
    pub fn push(&mut self, t: f64, state: &[f64], energy: f64) {
        self.t.push(t);
        for (i, (angles, velocities)) in
            self.angles.iter_mut().zip(&mut self.velocities).enumerate()
        {
            angles.push(state[2 * i]);
            velocities.push(state[2 * i + 1]);
        }
        self.energy.push(energy);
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
    let joints = series.angles.len();
    let angle_lines: Vec<(String, &[f64])> = (0..joints)
        .map(|i| (format!("θ{}", i + 1), series.angles[i].as_slice()))
        .collect();
    let velocity_lines: Vec<(String, &[f64])> = (0..joints)
        .map(|i| (format!("θ{}'", i + 1), series.velocities[i].as_slice()))
        .collect();
    let energy_lines = vec![("E".to_string(), series.energy.as_slice())];
    for (panel, (description, lines, last)) in panels.iter().zip([
        ("θ (rad)", angle_lines, false),
        ("θ' (rad/s)", velocity_lines, false),
        ("energy (J)", energy_lines, true),
    ]) {
        panel_chart(panel, &series.t, end, description, &lines, last)?;
    }
    Ok(())
}

fn panel_chart<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    t: &[f64],
    end: f64,
    description: &str,
    lines: &[(String, &[f64])],
    show_time_axis: bool,
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    let (low, high) = padded_range(lines.iter().flat_map(|(_, values)| values.iter().copied()));
    let mut chart = ChartBuilder::on(panel)
        .margin(10)
        .x_label_area_size(if show_time_axis { 40 } else { 22 })
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..end, low..high)?;
    draw_mesh(&mut chart, show_time_axis.then_some("t (s)"), description)?;
    for (i, (name, values)) in lines.iter().enumerate() {
        let color = style::series_color(i);
        chart
            .draw_series(LineSeries::new(
                t.iter().copied().zip(values.iter().copied()),
                color.stroke_width(2),
            ))?
            .label(name.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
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
