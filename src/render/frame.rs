//! A `frame` output: the arm at one time t, with its variants drawn faint, as a still.

use crate::draw::arm::{self, ArmPose};
use crate::ode::SolverError;
use crate::scenario::Output;
use crate::trajectory::RunError;

use super::figure::Figure;
use super::run::{arm_points, ghost_labels, state_at, variant_failure, variant_models};
use super::{Context, RenderError, Rendered};

/// Draws the arm of `context`'s scenario at `t` (s) as `output` asks.
pub fn render(context: &Context<'_>, output: &Output, t: f64) -> Result<Rendered, RenderError> {
    let scenario = context.scenario;
    let layout = super::arm_layout(
        output,
        scenario.arm.reach(),
        output.title.as_deref().or(scenario.title.as_deref()),
    );
    let model = scenario.build_model();
    let frame_doing = || format!("simulating the frame {}", output.file.display());
    let state =
        state_at(scenario, model.as_ref(), &scenario.initial_state(), t).map_err(|reason| {
            context.stopped(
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
        )
        .map_err(|reason| match reason {
            SolverError::TimedOut { .. } => context.timed_out(frame_doing()),
            reason => variant_failure(scenario, variant, reason),
        })?;
        ghosts.push(arm_points(&scenario.arm, &ghost));
    }
    let points = arm_points(&scenario.arm, &state);
    let arm_state = &state[..2 * scenario.joints.len()];
    let caption = if output.caption {
        arm::caption(
            t,
            arm_state.iter().skip(1).step_by(2).copied(),
            output.degrees,
        )
    } else {
        String::new()
    };
    let labels = ghost_labels(scenario, output.degrees);
    let figure = Figure::Arm {
        layout: &layout,
        title: output.title.as_deref().or(scenario.title.as_deref()),
        ghosts: &labels,
        pose: ArmPose {
            points: &points,
            trail: &[],
            caption: &caption,
            ghosts: &ghosts,
        },
    };
    Ok(Rendered::alone(context.still(output, &figure)?))
}
