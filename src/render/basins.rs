//! A `basins` output: the basin map of a plane of starts, with the trajectories and
//! separatrices a phase plane of the same view has, as a still and optionally a CSV. The
//! CSV is the map's grid; the still is drawn from the map at its plot's device pixels.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::analysis::basins::{self, BasinMap, PixelGrid, RefinedMap, basin_map_counting};
use crate::analysis::phase::{PhasePortrait, portrait_at};
use crate::analysis::separatrix::in_view;
use crate::deadline::percent;
use crate::scenario::{Basins, Output, Phase};

use super::figure::{Picture, basin_look};
use super::still::{self, Still};
use super::{Drawing, RenderError, Sheet};

/// A basin map and its trajectories computed for one sheet, ready to draw; refined to the
/// device pixels of its plot where the figure finally stands.
struct Prepared {
    map: BasinMap,
    portrait: PhasePortrait,
    title: Option<String>,
    refined: Option<RefinedMap>,
}

impl still::Prepared for Prepared {
    fn figure(&self) -> Picture<'_> {
        Picture::Basins(
            &self.map,
            &self.portrait,
            self.title.as_deref(),
            self.refined.as_ref(),
        )
    }

    /// Refines the map to the device pixels its plot covers on `sheet` (laid out as the
    /// figure will be drawn there with `output`'s fields), unless its cells are as fine.
    fn finish(
        &mut self,
        drawing: &Drawing<'_>,
        output: &Output,
        sheet: &Sheet,
    ) -> Result<bool, RenderError> {
        self.refined = refined(
            drawing,
            output,
            sheet,
            &self.map,
            &self.portrait,
            self.title.as_deref(),
        )?;
        Ok(true)
    }

    /// The map's grid as a CSV, when the map names a `data` file.
    fn data(&self) -> Vec<(std::path::PathBuf, Vec<u8>)> {
        let csv = || basins::csv(&self.map).into_bytes();
        self.map
            .spec
            .data
            .iter()
            .map(|data| (data.clone(), csv()))
            .collect()
    }
}

impl Still for Basins {
    /// The basin map with its trajectories and separatrices for `sheet`, at its device
    /// pixels.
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

/// Computes the basin map `spec` of `drawing`'s scenario for `sheet`, titled `title`.
fn prepare(
    drawing: &Drawing<'_>,
    output: &Output,
    spec: &Basins,
    sheet: &Sheet,
    title: Option<String>,
) -> Result<Prepared, RenderError> {
    let scenario = drawing.scenario;
    let done = AtomicU64::new(0);
    let cells = u64::from(spec.resolution.0) * u64::from(spec.resolution.1);
    let map = basin_map_counting(scenario, spec, drawing.cancel, &done).map_err(|e| {
        drawing.stopped(e, || {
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
    let mut portrait = portrait_at(
        scenario,
        &plane,
        (f64::from(width), f64::from(height)),
        drawing.cancel,
    )
    .map_err(|e| drawing.stopped(e, plane_doing))?;
    if spec.separatrices {
        let model = scenario.build_model();
        portrait.separatrices = in_view(
            model.as_ref(),
            &map.nearby_saddles,
            (spec.theta, spec.omega),
            (f64::from(width), f64::from(height)),
            spec.horizon,
            drawing.cancel,
        )
        .map_err(|_| {
            // Only the time limit stops them early.
            drawing.timed_out(format!(
                "computing the separatrices of the basin map {}",
                output.file.display()
            ))
        })?;
    }
    Ok(Prepared {
        map,
        portrait,
        title,
        refined: None,
    })
}

/// The map at the device pixels its plot covers (laid out as the figure will be), unless
/// its cells are already as fine.
fn refined(
    drawing: &Drawing<'_>,
    output: &Output,
    sheet: &Sheet,
    map: &BasinMap,
    portrait: &PhasePortrait,
    title: Option<&str>,
) -> Result<Option<RefinedMap>, RenderError> {
    let spec = &map.spec;
    let look = basin_look(output, title);
    let (curves, separatrices) = (&portrait.curves, &portrait.separatrices);
    let plot = crate::draw::basins::plot_rect(&sheet.canvas(), map, curves, separatrices, &look);
    let device = plot.scaled(sheet.scale);
    let Some(grid) = PixelGrid::covering(device, spec.theta, spec.omega) else {
        return Ok(None);
    };
    if spec.resolution.0 >= grid.size.0 && spec.resolution.1 >= grid.size.1 {
        return Ok(None);
    }
    let done = AtomicU64::new(0);
    basins::refine_counting(drawing.scenario, spec, &grid, drawing.cancel, &done)
        .map(Some)
        .map_err(|e| {
            drawing.stopped(e, || {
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
