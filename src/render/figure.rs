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

use std::path::PathBuf;

use super::{Context, Drawing, RenderError, Rendered};

/// A still figure.
pub enum Picture<'a> {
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
    pub plots: Vec<crate::geometry::Rect>,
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

impl Picture<'_> {
    /// The title the figure is drawn with, if any (user text).
    pub fn title(&self) -> Option<&str> {
        match self {
            Picture::Arm { title, .. }
            | Picture::Strobe { title, .. }
            | Picture::Phase(_, title)
            | Picture::Basins(_, _, title, _)
            | Picture::Series(_, _, title) => *title,
            Picture::Sweep(_, look) => look.title,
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
    pub(crate) fn drawn_on(
        &self,
        output: &Output,
        sheet: &super::Sheet,
    ) -> Result<Drawn, DrawError> {
        let canvas = sheet.canvas();
        let legend = output.legend;
        match self {
            Picture::Arm {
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
            Picture::Strobe {
                layout,
                title,
                ghosts,
                picture,
            } => draw_strobe(&canvas, layout, *title, ghosts, picture)?,
            Picture::Phase(portrait, title) => draw_phase(
                &canvas,
                portrait,
                &PhaseLook {
                    title: *title,
                    legend,
                    degrees: output.degrees,
                    pi_ticks: output.pi_ticks,
                },
            )?,
            Picture::Basins(map, portrait, title, refined) => draw_basins(
                &canvas,
                map,
                *refined,
                &portrait.curves,
                &portrait.separatrices,
                &basin_look(output, *title),
            )?,
            Picture::Sweep(steps, look) => draw_sweep(
                &canvas,
                steps,
                &SweepLook {
                    legend,
                    ..look.clone()
                },
            )?,
            Picture::Series(series, panels, title) => draw_series(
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

/// A still drawn in memory ([`crate::draw_still`]): its scene, which gives the PNG, SVG or
/// PDF bytes without an output folder, what the drawing left out for want of room, and
/// the data files its kind writes beside it (a basin map's or a sweep's CSV).
#[derive(Debug, Clone)]
pub struct Figure {
    /// Titled for the document: the figure's title, else its file's stem.
    scene: Scene,
    /// The legend's entries, as the manifest lists them.
    legend: Vec<String>,
    /// The format its output names, and how it is encoded.
    format: Format,
    scale: f64,
    /// Whether its size was given in physical units (an SVG is then placed in points).
    physical: bool,
    file: PathBuf,
    scenario_file: String,
    cancel: Cancel,
    /// Warnings noted while drawing it, with the index of the output each is about.
    pub(crate) noted: Vec<(usize, String)>,
    /// Files written beside it: path below the output folder, and bytes.
    pub(crate) data: Vec<(PathBuf, Vec<u8>)>,
}

impl Figure {
    /// `scene` as `output`'s figure, titled `title` (else by the file's stem).
    pub(crate) fn new(
        drawing: &Drawing<'_>,
        output: &Output,
        mut scene: Scene,
        title: Option<&str>,
    ) -> Self {
        scene.title = title.map(str::to_string).or_else(|| {
            output
                .file
                .file_stem()
                .map(|stem| stem.to_string_lossy().into_owned())
        });
        let legend = std::mem::take(&mut scene.legend);
        Self {
            scene,
            legend,
            format: output.format,
            scale: output.scale,
            physical: output.physical.is_some(),
            file: output.file.clone(),
            scenario_file: drawing.scenario.path.display().to_string(),
            cancel: drawing.cancel,
            noted: Vec::new(),
            data: Vec::new(),
        }
    }

    /// The drawn scene, logical px.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The format its output's file names.
    pub fn format(&self) -> Format {
        self.format
    }

    /// The entries of its legend, in order (empty without one).
    pub fn legend(&self) -> &[String] {
        &self.legend
    }

    /// What the drawing left out for want of room and other notes about it, one line each
    /// as `render` prints them (`x.toml: outputs[1]: legend left out: no room at 350×260`),
    /// in output order.
    pub fn warnings(&self) -> Vec<String> {
        super::warning_lines(self.noted.clone())
    }

    /// The data files its kind writes beside it: path below the output folder, and bytes.
    pub fn data(&self) -> &[(PathBuf, Vec<u8>)] {
        &self.data
    }

    /// The bytes of the file its output names, as `render` writes them.
    pub fn bytes(&self) -> Result<Vec<u8>, RenderError> {
        self.encode(self.format)
    }

    /// The figure as a PNG (its device pixels, the output's dpi).
    pub fn png(&self) -> Result<Vec<u8>, RenderError> {
        self.encode(Format::Png)
    }

    /// The figure as an SVG.
    pub fn svg(&self) -> Result<Vec<u8>, RenderError> {
        self.encode(Format::Svg)
    }

    /// The figure as a PDF.
    pub fn pdf(&self) -> Result<Vec<u8>, RenderError> {
        self.encode(Format::Pdf)
    }

    /// The figure's bytes in `format` (a GIF or MP4 asked of a still is a PNG). The time
    /// limit of its scenario is read before encoding and after.
    pub fn encode(&self, format: Format) -> Result<Vec<u8>, RenderError> {
        let limit = |doing: String| {
            RenderError::TimedOut(crate::deadline::TimedOut {
                file: self.scenario_file.clone(),
                limit: self.cancel.limit(),
                doing,
            })
        };
        let file = self.file.display();
        if self.cancel.is_cancelled() {
            return Err(limit(format!("drawing {file}")));
        }
        let encoding = || format!("drawing and encoding {file}");
        let bytes = if format == Format::Svg && self.physical {
            // Placed at the size asked for, not at the PNG's pixels read as 96 to the inch.
            svg::svg_in_points(&self.scene, self.scale).into_bytes()
        } else {
            encode(&self.scene, format, self.scale, self.cancel).map_err(|stop| match stop {
                Stop::Failed(reason) => RenderError::Artifact {
                    file: self.scenario_file.clone(),
                    output: file.to_string(),
                    reason: reason.to_string(),
                },
                Stop::Cancelled(_) => limit(encoding()),
            })?
        };
        if self.cancel.is_cancelled() {
            return Err(limit(encoding()));
        }
        Ok(bytes)
    }
}

impl Drawing<'_> {
    /// Draws `picture` as `output`'s figure, noting what it left out. The clock is read
    /// before drawing.
    pub fn figure(&self, output: &Output, picture: &Picture<'_>) -> Result<Figure, RenderError> {
        let doing = || format!("drawing {}", output.file.display());
        self.check_time(doing)?;
        let (scene, left_out) = picture.drawn(output).map_err(|e| self.failure(output, e))?;
        self.warn_left_out(output, &left_out);
        Ok(Figure::new(self, output, scene, picture.title()))
    }
}

impl Context<'_> {
    /// Writes `figure` as the file `output` names, and its data files beside it, and gives
    /// their manifest entries.
    pub(crate) fn write_figure(
        &self,
        output: &Output,
        figure: Figure,
    ) -> Result<Rendered, RenderError> {
        let bytes = figure.bytes()?;
        write_inside(self.folder, &self.folder.join(&output.file), &bytes)?;
        let mut artifact = self.artifact(output, bytes.len() as u64, sha256(&bytes), None);
        artifact.legend = Some(figure.legend);
        let data = figure
            .data
            .iter()
            .map(|(file, bytes)| self.data(file, bytes))
            .collect::<Result<_, _>>()?;
        Ok(Rendered { artifact, data })
    }
}
