//! A `sweep` output: a parameter swept by continuation, the steady result at each step, as
//! a still and optionally a CSV.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::analysis::sweep::{Step, sweep_counting};
use crate::draw::sweep::SweepLook;
use crate::scenario::Legend;
use crate::scenario::{Output, Parameter, Scenario, Sweep};

use super::figure::Picture;
use super::still::{self, Still};
use super::{Drawing, RenderError, Sheet};

/// A sweep's steps and labels, ready to draw.
struct Prepared {
    spec: Sweep,
    steps: Vec<Step>,
    title: Option<String>,
    parameter: String,
    unit: String,
    estimate_slope: Option<f64>,
}

impl still::Prepared for Prepared {
    fn figure(&self) -> Picture<'_> {
        Picture::Sweep(
            &self.steps,
            SweepLook {
                title: self.title.as_deref(),
                legend: Legend::Best,
                parameter: self.parameter.clone(),
                unit: self.unit.clone(),
                estimate_slope: self.estimate_slope,
            },
        )
    }

    /// The CSV, and the jumps beside it (`sweep.csv` → `sweep.jumps.json`), when the sweep
    /// names a `data` file.
    fn data(&self) -> Vec<(std::path::PathBuf, Vec<u8>)> {
        let (Some(csv), Some(jumps)) = (&self.spec.data, self.spec.jumps_file()) else {
            return Vec::new();
        };
        let rows = crate::analysis::sweep::csv(&self.steps);
        let json = crate::analysis::sweep::jumps_json(&self.spec, &self.steps);
        vec![(csv.clone(), rows.into_bytes()), (jumps, json.into_bytes())]
    }
}

impl Still for Sweep {
    /// The sweep's steps (nothing of them depends on the sheet).
    fn prepare(
        &self,
        drawing: &Drawing<'_>,
        output: &Output,
        _sheet: &Sheet,
        title: Option<String>,
    ) -> Result<Box<dyn still::Prepared>, RenderError> {
        Ok(Box::new(prepare(drawing, output, self, title)?))
    }
}

/// Runs the sweep `spec` of `drawing`'s scenario, titled `title`.
fn prepare(
    drawing: &Drawing<'_>,
    output: &Output,
    spec: &Sweep,
    title: Option<String>,
) -> Result<Prepared, RenderError> {
    let scenario = drawing.scenario;
    let done = AtomicU64::new(0);
    let steps = sweep_counting(scenario, spec, drawing.cancel, &done).map_err(|e| {
        drawing.stopped(e, || {
            format!(
                "computing the sweep {} ({} of {} steps done)",
                output.file.display(),
                done.load(Ordering::Relaxed),
                crate::analysis::sweep::step_count(spec)
            )
        })
    })?;
    Ok(Prepared {
        spec: spec.clone(),
        steps,
        title,
        parameter: format!(
            "{} ({})",
            crate::draw::text::math(&spec.parameter.symbol()),
            spec.parameter.unit()
        ),
        unit: spec.parameter.unit().into(),
        estimate_slope: paper_estimate(scenario, spec),
    })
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
