//! A `basins` output: the basin map of a plane of starts, with the trajectories and
//! separatrices a phase plane of the same view has, as a still and optionally a CSV.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::analysis::basins::{self, BasinMap, basin_map_counting};
use crate::analysis::phase::{PhasePortrait, portrait_at};
use crate::analysis::separatrix::in_view;
use crate::deadline::percent;
use crate::scenario::{Basins, Output, Phase};

use super::figure::Figure;
use super::{Context, RenderError, Rendered, Sheet};

/// A basin map and its trajectories computed for one sheet, ready to draw.
pub struct Prepared {
    map: BasinMap,
    portrait: PhasePortrait,
    title: Option<String>,
}

impl Prepared {
    pub fn figure(&self) -> Figure<'_> {
        Figure::Basins(&self.map, &self.portrait, self.title.as_deref())
    }
}

/// Computes and draws the basin map `spec` of `context`'s scenario.
pub fn render(
    context: &Context<'_>,
    output: &Output,
    spec: &Basins,
) -> Result<Rendered, RenderError> {
    let title = output.title.as_ref().or(context.scenario.title.as_ref());
    let prepared = prepare(context, output, spec, &Sheet::of(output), title.cloned())?;
    let artifact = context.still(output, &prepared.figure())?;
    let data = match &spec.data {
        Some(data) => Some(context.data(data, basins::csv(&prepared.map).as_bytes())?),
        None => None,
    };
    Ok(Rendered { artifact, data })
}

/// Computes the basin map `spec` of `context`'s scenario, with its trajectories and
/// separatrices, for `sheet` (at its device pixels), titled `title`.
pub fn prepare(
    context: &Context<'_>,
    output: &Output,
    spec: &Basins,
    sheet: &Sheet,
    title: Option<String>,
) -> Result<Prepared, RenderError> {
    let scenario = context.scenario;
    let done = AtomicU64::new(0);
    let cells = u64::from(spec.resolution.0) * u64::from(spec.resolution.1);
    let map = basin_map_counting(scenario, spec, &done).map_err(|e| {
        context.stopped(e, || {
            let done = done.load(Ordering::Relaxed);
            format!(
                "computing the basin map {} ({} of {cells} cells done)",
                output.file.display(),
                percent(done, cells)
            )
        })
    })?;
    let plane_doing = || {
        format!(
            "computing the trajectories of the basin map {}",
            output.file.display()
        )
    };
    // Trajectories and separatrices as a phase plane of the same view has them.
    let plane = Phase {
        joint: spec.joint,
        theta: spec.theta,
        omega: spec.omega,
        arrows: (1, 1),
        trajectories: spec.trajectories.clone(),
        separatrices: false,
    };
    let (width, height) = sheet.pixels();
    let mut portrait = portrait_at(scenario, &plane, (f64::from(width), f64::from(height)))
        .map_err(|e| context.stopped(e, plane_doing))?;
    if spec.separatrices {
        let model = scenario.build_model();
        portrait.separatrices = in_view(
            model.as_ref(),
            &map.nearby_saddles,
            (spec.theta, spec.omega),
            spec.horizon,
            scenario.solver.deadline,
        )
        .map_err(|_| {
            // Only the time limit stops them early.
            context.timed_out(format!(
                "computing the separatrices of the basin map {}",
                output.file.display()
            ))
        })?;
    }
    Ok(Prepared {
        map,
        portrait,
        title,
    })
}
