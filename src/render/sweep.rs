//! A `sweep` output: a parameter swept by continuation, the steady result at each step, as
//! a still and optionally a CSV.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::analysis::sweep::sweep_counting;
use crate::draw::legend::LegendPlace;
use crate::draw::sweep::SweepLook;
use crate::scenario::{Output, Parameter, Scenario, Sweep};

use super::figure::Figure;
use super::{Context, RenderError, Rendered};

/// Runs and draws the sweep `spec` of `context`'s scenario.
pub fn render(
    context: &Context<'_>,
    output: &Output,
    spec: &Sweep,
) -> Result<Rendered, RenderError> {
    let scenario = context.scenario;
    let done = AtomicU64::new(0);
    let steps = sweep_counting(scenario, spec, &done).map_err(|e| {
        context.stopped(e, || {
            format!(
                "computing the sweep {} ({} of {} steps done)",
                output.file.display(),
                done.load(Ordering::Relaxed),
                crate::analysis::sweep::step_count(spec)
            )
        })
    })?;
    let look = SweepLook {
        title: output.title.as_deref().or(scenario.title.as_deref()),
        legend: LegendPlace::Best,
        parameter: format!(
            "{} ({})",
            crate::draw::text::math(&spec.parameter.symbol()),
            spec.parameter.unit()
        ),
        estimate_slope: paper_estimate(scenario, spec),
    };
    let artifact = context.still(output, &Figure::Sweep(&steps, look))?;
    let data = match &spec.data {
        Some(data) => Some(context.data(data, crate::analysis::sweep::csv(&steps).as_bytes())?),
        None => None,
    };
    Ok(Rendered { artifact, data })
}

/// The paper's terminal velocity τ/(B m L²) per unit torque, for a torque sweep of a
/// one-joint paper-model arm.
fn paper_estimate(scenario: &Scenario, spec: &crate::scenario::Sweep) -> Option<f64> {
    let one_joint_paper =
        scenario.joints.len() == 1 && scenario.model == crate::scenario::ModelKind::Paper;
    match spec.parameter {
        Parameter::Torque(0) if one_joint_paper && scenario.joints[0].friction > 0.0 => {
            let link = scenario.arm.links[0];
            Some(1.0 / (scenario.joints[0].friction * link.mass * link.length * link.length))
        }
        _ => None,
    }
}
