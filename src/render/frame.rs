//! A `frame` output: the arm at one time t, with its variants drawn faint, as a still.

use crate::draw::arm::{self, ArmLayout, ArmPose};
use crate::ode::SolverError;
use crate::scenario::{Frame, Output};
use crate::trajectory::RunError;

use super::figure::Picture;
use super::run::{arm_points, ghost_labels, state_at, variant_failure, variant_models};
use super::still::{self, Still};
use super::target::TargetPose;
use super::{Drawing, RenderError, Sheet};

/// The arm at one time laid out on one sheet, ready to draw.
#[derive(Clone)]
pub(crate) struct Prepared {
    layout: ArmLayout,
    /// The arm's reach, m.
    reach: f64,
    title: Option<String>,
    labels: Vec<String>,
    points: Vec<(f64, f64)>,
    caption: String,
    ghosts: Vec<Vec<(f64, f64)>>,
    /// The controllers' target pose (empty unless asked for).
    target: Vec<(f64, f64)>,
    stops: Vec<Option<(f64, f64)>>,
}

impl Prepared {
    /// The arm's pose as an animation frame draws it (no trail).
    pub(crate) fn pose(&self) -> ArmPose<'_> {
        ArmPose {
            points: &self.points,
            trail: &[],
            caption: &self.caption,
            ghosts: &self.ghosts,
            target: &self.target,
            stops: &self.stops,
            ..ArmPose::default()
        }
    }
}

impl still::Prepared for Prepared {
    fn figure(&self) -> Picture<'_> {
        Picture::Arm {
            layout: &self.layout,
            title: self.title.as_deref(),
            ghosts: &self.labels,
            pose: self.pose(),
        }
    }

    /// The same arm laid out on `sheet` instead (a panel shrunk to line its plot up).
    fn on(&self, sheet: &Sheet) -> Option<Box<dyn still::Prepared>> {
        Some(Box::new(Prepared {
            layout: sheet.arm_layout(self.reach, self.title.as_deref()),
            ..self.clone()
        }))
    }
}

impl Still for Frame {
    /// The arm simulated to the frame's time and laid out on `sheet`.
    fn prepare(
        &self,
        drawing: &Drawing<'_>,
        output: &Output,
        sheet: &Sheet,
        title: Option<String>,
    ) -> Result<Box<dyn still::Prepared>, RenderError> {
        Ok(Box::new(prepare(drawing, output, self, sheet, title)?))
    }
}

/// Simulates the arm of `drawing`'s scenario to the frame's `t` (s) and lays it out on
/// `sheet`, titled `title`, with the controllers' target pose when `show_target`.
pub(crate) fn prepare(
    drawing: &Drawing<'_>,
    output: &Output,
    &Frame { t, show_target }: &Frame,
    sheet: &Sheet,
    title: Option<String>,
) -> Result<Prepared, RenderError> {
    let scenario = drawing.scenario;
    let layout = sheet.arm_layout(scenario.arm.reach(), title.as_deref());
    let model = scenario.build_model();
    let frame_doing = || format!("simulating the frame {}", output.file.display());
    let state = state_at(
        scenario,
        model.as_ref(),
        &scenario.initial_state(),
        t,
        drawing.cancel,
    )
    .map_err(|reason| {
        drawing.stopped(
            RunError {
                file: scenario.path.clone(),
                reason,
            },
            frame_doing,
        )
    })?;
    let mut ghosts = Vec::new();
    for (model, variant) in variant_models(scenario).iter().zip(&scenario.variants) {
        let ghost = state_at(
            scenario,
            model.as_ref(),
            &scenario.initial_state_of(variant),
            t,
            drawing.cancel,
        )
        .map_err(|reason| match reason {
            SolverError::TimedOut { .. } => drawing.timed_out(frame_doing()),
            reason => variant_failure(scenario, variant, reason),
        })?;
        ghosts.push(arm_points(&scenario.arm, &ghost));
    }
    let points = arm_points(&scenario.arm, &state);
    let arm_state = &state[..2 * scenario.joints.len()];
    let target = if show_target {
        TargetPose::new(scenario).points(scenario, t, arm_state)
    } else {
        Vec::new()
    };
    let caption = if output.caption {
        arm::caption(
            t,
            arm_state.iter().skip(1).step_by(2).copied(),
            output.degrees,
        )
    } else {
        String::new()
    };
    Ok(Prepared {
        layout,
        reach: scenario.arm.reach(),
        title,
        labels: ghost_labels(scenario, output.degrees),
        points,
        caption,
        ghosts,
        target,
        stops: super::run::joint_stops(scenario),
    })
}
