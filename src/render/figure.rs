//! Still figures: what each kind shows, drawn onto a canvas, and the scene written as the
//! PNG, SVG or PDF an output names. One scene serves every format.

use crate::analysis::basins::{BasinMap, RefinedMap};
use crate::analysis::phase::PhasePortrait;
use crate::analysis::sweep::Step;
use crate::deadline::Cancel;
use crate::draw::DrawError;
use crate::draw::arm::{self, ArmLayout, ArmPose};
use crate::draw::basins::{BasinLook, draw_basins};
use crate::draw::phase::{PhaseLook, draw_phase};
use crate::draw::scene::Scene;
use crate::draw::series::{SeriesLook, TimeSeries, draw_series};
use crate::draw::strobe::{StrobeLayout, StrobePicture, draw_strobe};
use crate::draw::sweep::{SweepLook, draw_sweep};
use crate::encode::{Stop, pdf, raster, still, svg};
use crate::publish::output::{sha256, write_inside};
use crate::scenario::{Format, Output, Panel};

use super::{Artifact, Context, RenderError};

/// A still figure.
pub enum Figure<'a> {
    Arm {
        layout: &'a ArmLayout,
        title: Option<&'a str>,
        /// Names of the faint arms.
        ghosts: &'a [String],
        pose: ArmPose<'a>,
    },
    Phase(&'a PhasePortrait, Option<&'a str>),
    /// A basin map with the trajectories and separatrices of a portrait over it, and its
    /// title; drawn from the map at device pixels where given.
    Basins(
        &'a BasinMap,
        &'a PhasePortrait,
        Option<&'a str>,
        Option<&'a RefinedMap>,
    ),
    Series(&'a TimeSeries, &'a [Panel], Option<&'a str>),
    /// A sweep's steps and how to label them.
    Sweep(&'a [Step], SweepLook<'a>),
    /// The arm at many instants, a multiple exposure.
    Strobe {
        layout: &'a StrobeLayout,
        title: Option<&'a str>,
        /// Names of the other runs, drawn grey and dashed.
        ghosts: &'a [String],
        picture: StrobePicture<'a>,
    },
}

/// A figure drawn on a sheet.
pub struct Drawn {
    pub scene: Scene,
    /// What the drawing could not fit and left out ("title", "legend" …), in order.
    pub left_out: Vec<&'static str>,
    /// The plots' rectangles (left, top, right, bottom), px, in drawing order.
    pub plots: Vec<(f64, f64, f64, f64)>,
}

/// How `output` draws a basin map titled `title`.
pub fn basin_look<'a>(output: &Output, title: Option<&'a str>) -> BasinLook<'a> {
    BasinLook {
        title,
        legend: output.legend,
        degrees: output.degrees,
        pi_ticks: output.pi_ticks,
    }
}

impl Figure<'_> {
    /// The title the figure is drawn with, if any (user text).
    pub fn title(&self) -> Option<&str> {
        match self {
            Figure::Arm { title, .. }
            | Figure::Strobe { title, .. }
            | Figure::Phase(_, title)
            | Figure::Basins(_, _, title, _)
            | Figure::Series(_, _, title) => *title,
            Figure::Sweep(_, look) => look.title,
        }
    }

    /// The figure as a scene of `output`'s logical size.
    pub fn scene(&self, output: &Output) -> Result<Scene, DrawError> {
        Ok(self.drawn(output)?.0)
    }

    /// The figure as a scene of `output`'s logical size, and what the drawing could not
    /// fit and left out ("title", "legend", "colour bar", "slice note"), in order.
    pub fn drawn(&self, output: &Output) -> Result<(Scene, Vec<&'static str>), DrawError> {
        let drawn = self.drawn_on(output, &super::Sheet::of(output))?;
        Ok((drawn.scene, drawn.left_out))
    }

    /// [`Self::drawn`] on `sheet` (a panel of a composed figure), with `output`'s legend
    /// and angle fields.
    pub fn drawn_on(&self, output: &Output, sheet: &super::Sheet) -> Result<Drawn, DrawError> {
        let canvas = sheet.canvas();
        let legend = output.legend;
        match self {
            Figure::Arm {
                layout,
                title,
                ghosts,
                pose,
            } => {
                let target = !pose.target.is_empty();
                arm::draw_background(
                    &canvas,
                    layout,
                    *title,
                    ghosts,
                    target,
                    std::slice::from_ref(pose),
                )?;
                arm::draw_pose(&canvas, layout, pose);
            }
            Figure::Strobe {
                layout,
                title,
                ghosts,
                picture,
            } => draw_strobe(&canvas, layout, *title, ghosts, picture)?,
            Figure::Phase(portrait, title) => draw_phase(
                &canvas,
                portrait,
                &PhaseLook {
                    title: *title,
                    legend,
                    degrees: output.degrees,
                    pi_ticks: output.pi_ticks,
                },
            )?,
            Figure::Basins(map, portrait, title, refined) => draw_basins(
                &canvas,
                map,
                *refined,
                &portrait.curves,
                &portrait.separatrices,
                &basin_look(output, *title),
            )?,
            Figure::Sweep(steps, look) => draw_sweep(
                &canvas,
                steps,
                &SweepLook {
                    legend,
                    ..look.clone()
                },
            )?,
            Figure::Series(series, panels, title) => draw_series(
                &canvas,
                series,
                panels,
                &SeriesLook {
                    title: *title,
                    legend,
                    degrees: output.degrees,
                    pi_ticks: output.pi_ticks,
                },
            )?,
        }
        Ok(Drawn {
            scene: canvas.take(),
            left_out: canvas.left_out(),
            plots: canvas.plots(),
        })
    }
}

/// The bytes of `scene` in `format` at `scale`; `Err(Stop::Cancelled)` once `cancel` says
/// so (rasters read it between drawn items and before compressing).
pub fn encode(scene: &Scene, format: Format, scale: f64, cancel: Cancel) -> Result<Vec<u8>, Stop> {
    match format {
        Format::Svg => Ok(svg::svg(scene, scale).into_bytes()),
        Format::Pdf => Ok(pdf::pdf(scene)),
        Format::Png | Format::Gif | Format::Mp4 => {
            let pixmap = raster::render(scene, scale, cancel)?;
            let size = (pixmap.width(), pixmap.height());
            let rgb = raster::rgb(&pixmap);
            drop(pixmap);
            still::png(&rgb, size, 100.0 * scale, cancel)
        }
    }
}

impl Context<'_> {
    /// Draws `figure` as the PNG, SVG or PDF `output` names and writes it.
    /// The clock is read before drawing, before encoding and before writing.
    pub fn still(&self, output: &Output, figure: &Figure<'_>) -> Result<Artifact, RenderError> {
        let doing = || format!("drawing {}", output.file.display());
        self.check_time(doing)?;
        let (scene, left_out) = figure.drawn(output).map_err(|e| self.failure(output, e))?;
        self.warn_left_out(output, &left_out);
        self.write_still(output, scene, figure.title())
    }

    /// Writes `scene` as the PNG, SVG or PDF `output` names, titled `title` (else by the
    /// file's stem) for the document. The clock is read before encoding and writing.
    pub fn write_still(
        &self,
        output: &Output,
        mut scene: Scene,
        title: Option<&str>,
    ) -> Result<Artifact, RenderError> {
        let doing = || format!("drawing {}", output.file.display());
        scene.title = title.map(str::to_string).or_else(|| {
            output
                .file
                .file_stem()
                .map(|stem| stem.to_string_lossy().into_owned())
        });
        self.check_time(doing)?;
        let legend = std::mem::take(&mut scene.legend);
        let encoding = || format!("drawing and encoding {}", output.file.display());
        let bytes = if output.format == Format::Svg && output.physical.is_some() {
            // Placed at the size asked for, not at the PNG's pixels read as 96 to the inch.
            svg::svg_in_points(&scene, output.scale).into_bytes()
        } else {
            encode(&scene, output.format, output.scale, self.cancel).map_err(|stop| match stop {
                Stop::Failed(e) => self.failure(output, e),
                Stop::Cancelled(_) => self.timed_out(encoding()),
            })?
        };
        self.check_time(encoding)?;
        write_inside(self.folder, &self.folder.join(&output.file), &bytes)?;
        let mut artifact = self.artifact(output, bytes.len() as u64, sha256(&bytes), None);
        artifact.legend = Some(legend);
        Ok(artifact)
    }
}
