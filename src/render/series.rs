//! The time-series job: samples of every run collected at a rate set by the figure's
//! width (at least one per pixel column, whatever the fps), then drawn once.

use crate::draw::series::{Sample, TimeSeries};
use crate::drive::Signals;
use crate::model::{Arm, ArmModel};
use crate::scenario::{Output, Panel, Scenario};

use super::pixel_size;
use super::run::{RunSample, run_labels, variant_models};

/// A time series collected for one sheet, ready to draw.
pub(crate) struct Prepared {
    pub data: TimeSeries,
    pub panels: Vec<Panel>,
    pub title: Option<String>,
}

impl super::still::Prepared for Prepared {
    fn figure(&self) -> super::figure::Picture<'_> {
        super::figure::Picture::Series(&self.data, &self.panels, self.title.as_deref())
    }
}

/// Most samples kept per line of a time series.
const MAX_SERIES_POINTS: f64 = 20_000.0;

/// A time series being collected.
pub(crate) struct SeriesJob<'a> {
    pub index: usize,
    pub output: &'a Output,
    pub panels: &'a [Panel],
    /// Samples wanted over the run.
    wanted: f64,
    end: f64,
    /// The next sample is kept at or after this time, s.
    next_due: f64,
    pub data: TimeSeries,
    /// The scenario's own model and its variants', to sample what the drives do; empty
    /// unless a panel shows that.
    models: Vec<Box<dyn ArmModel>>,
    scenario: &'a Scenario,
}

impl<'a> SeriesJob<'a> {
    pub fn new(
        index: usize,
        output: &'a Output,
        panels: &'a [Panel],
        shown: &[usize],
        span: Option<(f64, f64)>,
        scenario: &'a Scenario,
    ) -> Self {
        let models = if panels.iter().any(|p| p.is_signal()) {
            std::iter::once(scenario.build_model())
                .chain(variant_models(scenario))
                .collect()
        } else {
            Vec::new()
        };
        let motors = scenario
            .joints
            .iter()
            .map(|j| j.drive.motor.is_some())
            .collect();
        let mut data = TimeSeries::new(scenario.arm.joint_count(), run_labels(scenario), motors);
        let kinds =
            std::iter::once(scenario.model).chain(scenario.variants.iter().map(|v| v.model));
        let several = data.runs.len() > 1;
        for (run, model) in data.runs.iter_mut().zip(kinds) {
            if model == crate::scenario::ModelKind::Paper && scenario.joints.len() > 1 {
                // The legend appends a run's label when there are several; say the model
                // only where that label does not already.
                let named = several && run.label.contains("paper model");
                run.energy_note = Some(if named {
                    "not conserved".into()
                } else {
                    "not conserved (paper model)".into()
                });
            }
        }
        // The rigid model's controllers target each joint's own angle q = θᵢ − θᵢ₋₁.
        let relative = scenario.model == crate::scenario::ModelKind::Rigid;
        data.relative_targets = (0..scenario.joints.len())
            .map(|i| relative && i > 0)
            .collect();
        data.shown = shown.to_vec();
        data.span = span;
        // One sample per device pixel column of the whole image bounds the plot's.
        let columns = f64::from(pixel_size(output).0);
        Self {
            index,
            output,
            panels,
            wanted: columns.min(MAX_SERIES_POINTS),
            end: scenario.frame_clock().end(),
            next_due: 0.0,
            data,
            models,
            scenario,
        }
    }

    /// The job sampling for a figure `columns` device pixels wide (a panel's, not its
    /// output's own).
    pub(crate) fn for_columns(mut self, columns: u32) -> Self {
        self.wanted = f64::from(columns).min(MAX_SERIES_POINTS);
        self
    }

    /// Samples it wants between two frames when the run has `frames` frames.
    pub(crate) fn samples_between(&self, frames: u64) -> u32 {
        let intervals = (frames.max(2) - 1) as f64;
        ((self.wanted / intervals).ceil() as u32).clamp(1, 512)
    }

    pub fn push(&mut self, arm: &Arm, sample: &RunSample<'_>, last: bool) {
        let step = self.end / self.wanted;
        // A sample is kept once its time comes, less a hair for rounding.
        if !(sample.t >= self.next_due - 1e-9 * step || last) {
            return;
        }
        self.next_due = sample.t + step;
        let runs: Vec<&[f64]> = std::iter::once(sample.full)
            .chain(sample.variants.iter().map(Vec::as_slice))
            .collect();
        let signals: Vec<Vec<Signals>> = self
            .models
            .iter()
            .zip(&runs)
            .map(|(model, state)| model.signals(sample.t, state))
            .collect();
        // Controllers' targets of the joint coordinate, as absolute angles: the rigid
        // model's q is relative to the parent link.
        let joints = self.scenario.joints.len();
        let mut context = Vec::with_capacity(1 + 2 * joints);
        context.push(sample.t);
        context.extend_from_slice(&sample.full[..2 * joints]);
        for (i, joint) in self.scenario.joints.iter().enumerate() {
            if let Some(controller) = &joint.drive.controller {
                let relative = self.scenario.model == crate::scenario::ModelKind::Rigid && i > 0;
                let parent = if relative {
                    sample.full[2 * (i - 1)]
                } else {
                    0.0
                };
                self.data.targets[i].push(controller.target.eval(&context) + parent);
            }
        }
        self.data.push(
            sample.t,
            runs.iter().enumerate().map(|(r, state)| Sample {
                state,
                energy: arm.energy(state).total(),
                signals: signals.get(r).map(Vec::as_slice),
            }),
        );
    }
}
