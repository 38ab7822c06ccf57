//! A `basins` output: the basin map of a plane of starts, with the trajectories and
//! separatrices a phase plane of the same view has, as a still and optionally a CSV. The
//! CSV is the map's grid; the still is drawn from the map at its plot's device pixels.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::analysis::basins::{self, BasinMap, PixelGrid, RefinedMap, basin_map_counting};
use crate::analysis::phase::PhasePortrait;
use crate::analysis::phase::portrait_at;
use crate::analysis::separatrix::in_view;
use crate::deadline::percent;
use crate::scenario::{Basins, Output, Phase};

use super::figure::{Figure, basin_look};
use super::{Context, RenderError, Rendered};

/// Computes and draws the basin map `spec` of `context`'s scenario.
pub fn render(
    context: &Context<'_>,
    output: &Output,
    spec: &Basins,
) -> Result<Rendered, RenderError> {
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
    let (width, height) = super::pixel_size(output);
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
    let title = output.title.as_deref().or(scenario.title.as_deref());
    let refined = refined(context, output, &map, &portrait, title)?;
    let figure = Figure::Basins(&map, &portrait, title, refined.as_ref());
    let artifact = context.still(output, &figure)?;
    let data = match &spec.data {
        Some(data) => Some(context.data(data, basins::csv(&map).as_bytes())?),
        None => None,
    };
    Ok(Rendered { artifact, data })
}

/// The map at the device pixels its plot covers (laid out as the figure will be), unless
/// its cells are already as fine.
fn refined(
    context: &Context<'_>,
    output: &Output,
    map: &BasinMap,
    portrait: &PhasePortrait,
    title: Option<&str>,
) -> Result<Option<RefinedMap>, RenderError> {
    let spec = &map.spec;
    let look = basin_look(output, title);
    let (curves, separatrices) = (&portrait.curves, &portrait.separatrices);
    let plot =
        crate::draw::basins::plot_rect(&super::canvas(output), map, curves, separatrices, &look);
    let s = output.scale;
    let device = (plot.0 * s, plot.1 * s, plot.2 * s, plot.3 * s);
    let Some(grid) = PixelGrid::covering(device, spec.theta, spec.omega) else {
        return Ok(None);
    };
    if spec.resolution.0 >= grid.size.0 && spec.resolution.1 >= grid.size.1 {
        return Ok(None);
    }
    let done = AtomicU64::new(0);
    basins::refine_counting(context.scenario, spec, &grid, &done)
        .map(Some)
        .map_err(|e| {
            context.stopped(e, || {
                format!(
                    "refining the basin map {} to its {}×{} pixels ({} starts done)",
                    output.file.display(),
                    grid.size.0,
                    grid.size.1,
                    done.load(Ordering::Relaxed)
                )
            })
        })
}
