//! One run of a scenario and its variants as the outputs see it: the sample handed to every
//! job, and the helpers that read arms, labels and variant models off the scenario.

use crate::model::{Arm, ArmModel};
use crate::ode::SolverError;
use crate::scenario::{Scenario, Variant};
use crate::trajectory::Trajectory;

use super::RenderError;

/// One sampled instant of the run and its variants.
pub struct RunSample<'a> {
    /// Simulated time, s.
    pub t: f64,
    /// [θ₁, θ₁', …] of the scenario's own run.
    pub state: &'a [f64],
    /// Its whole state, the drives' entries included.
    pub full: &'a [f64],
    /// Each variant's whole state.
    pub variants: &'a [Vec<f64>],
    /// The frame index, for samples on a frame (`None` between frames).
    pub frame: Option<u64>,
}

/// Base and mass positions, m.
pub(crate) fn arm_points(arm: &Arm, state: &[f64]) -> Vec<(f64, f64)> {
    std::iter::once((0.0, 0.0))
        .chain(arm.mass_positions(state))
        .collect()
}

/// The equations of motion of each of the scenario's variants.
pub(crate) fn variant_models(scenario: &Scenario) -> Vec<Box<dyn ArmModel>> {
    scenario
        .variants
        .iter()
        .map(|v| scenario.build_model_of(v.model))
        .collect()
}

/// A variant's run failed: named by its label.
pub(super) fn variant_failure(
    scenario: &Scenario,
    variant: &Variant,
    reason: SolverError,
) -> RenderError {
    RenderError::Artifact {
        file: scenario.path.display().to_string(),
        output: format!("variant \"{}\"", variant.label),
        reason: format!("integration failed: {reason}"),
    }
}

/// The state at `t` (s) of `model` started from `y0`, by its own run, stopped once
/// `cancel` says so.
pub(super) fn state_at(
    scenario: &Scenario,
    model: &dyn ArmModel,
    y0: &[f64],
    t: f64,
    cancel: crate::deadline::Cancel,
) -> Result<Vec<f64>, SolverError> {
    let mut trajectory = Trajectory::new(
        model,
        &scenario.solver,
        cancel,
        0.0,
        y0,
        scenario.frame_clock().end(),
    );
    trajectory.state_at(t).map(<[f64]>::to_vec)
}

/// Names of the variants, drawn faint; a name the scenario did not give names the start
/// offset in degrees when `degrees`.
pub(crate) fn ghost_labels(scenario: &Scenario, degrees: bool) -> Vec<String> {
    let named = |v: &crate::scenario::Variant, degrees| {
        crate::scenario::variant_label(scenario.model, v.model, v.angle_offset, degrees)
    };
    scenario
        .variants
        .iter()
        .map(|v| {
            if degrees && v.label == named(v, false) {
                named(v, true)
            } else {
                v.label.clone()
            }
        })
        .collect()
}

/// Legend names of the scenario's own run and its variants.
pub(crate) fn run_labels(scenario: &Scenario) -> Vec<String> {
    let own = if scenario.variants.iter().all(|v| v.model == scenario.model) {
        "as given".to_string()
    } else {
        format!("{} model", scenario.model.name())
    };
    std::iter::once(own)
        .chain(scenario.variants.iter().map(|v| v.label.clone()))
        .collect()
}

/// Each joint's stops, lo and hi of its joint coordinate, rad, as the arm drawings show them.
pub(crate) fn joint_stops(scenario: &Scenario) -> Vec<Option<(f64, f64)>> {
    scenario
        .joints
        .iter()
        .map(|joint| joint.stop.as_ref().map(|stop| (stop.lower, stop.upper)))
        .collect()
}
