//! Render: takes a checked [`Scenario`] and an output folder, gives the scenario's
//! `[[outputs]]` as files there and their manifest entries ([`Artifact`]). It runs the
//! physics and the analyses, draws with [`crate::draw`], encodes with [`crate::encode`]
//! and writes through [`crate::publish`]. Drawing needs no folder: [`api`] draws frames
//! and stills in memory ([`Drawing`] is what that shares), and [`Context`] adds the folder
//! and the manifest's names to write them. [`scenario`] is a short dispatcher over the output
//! kinds: the animations ([`animation`]) and time series ([`series`]) share runs of the
//! simulation ([`pass`], samples as [`run`] has them); each still kind has its own room
//! ([`frame`], [`strobe`], [`phase`], [`basins`], [`sweep`]), drawn and encoded by [`figure`]. [`batch`]
//! renders folders of scenarios in parallel, with shards, the manifest and the gallery.

pub mod animation;
pub mod api;
pub mod basins;
pub mod batch;
pub mod composed;
pub mod figure;
pub mod frame;
pub mod pass;
pub mod phase;
pub mod run;
pub mod scenario;
pub mod series;
pub(crate) mod still;
pub mod strobe;
pub mod sweep;
pub mod target;

use std::path::{Path, PathBuf};

pub use crate::publish::manifest::{Artifact, ArtifactKind};
pub use batch::{BatchReport, ProgressEvent, Shard, manifest_name, render_batch, render_scenarios};
pub use scenario::{render_scenario, render_scenario_warned, work_units};

use crate::publish::output::OutputError;
use crate::scenario::{Output, Scenario};
use crate::simulate::RunError;

/// Rendering a scenario failed part way.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Manifest(#[from] crate::publish::manifest::ManifestError),
    #[error(transparent)]
    Gallery(#[from] crate::publish::gallery::GalleryError),
    #[error(transparent)]
    Lock(#[from] crate::publish::lock::LockError),
    /// The `--timeout` limit ran out: what was stopped, and how far it had got.
    #[error(transparent)]
    TimedOut(#[from] crate::deadline::TimedOut),
    #[error(
        "{}: {}: {}",
        crate::message::one_line(file),
        crate::message::one_line(output),
        crate::message::one_line(reason)
    )]
    Artifact {
        file: String,
        output: String,
        reason: String,
    },
}

/// Loads a scenario file to render (what `check` and `render` both do), with the `--set`
/// assignments `sets` applied: its own problems ([`Scenario::load_all_with`]), and whether
/// its stem can name its folder in the output folder ([`crate::names::check_stem`]), that
/// problem first.
pub fn load_for_render(
    file: &Path,
    sets: &[&str],
) -> Result<Scenario, Vec<crate::scenario::ScenarioError>> {
    let stem = crate::names::check_stem(crate::names::scenario_stem(file)).map_err(|message| {
        crate::scenario::ScenarioError {
            file: file.to_path_buf(),
            field: String::new(),
            message,
        }
    });
    match (stem, Scenario::load_all_with(file, sets)) {
        (Ok(_), result) => result,
        (Err(problem), Ok(_)) => Err(vec![problem]),
        (Err(problem), Err(mut problems)) => {
            problems.insert(0, problem);
            Err(problems)
        }
    }
}

/// Where a scenario's artifacts go: `out/<file stem>/` (a stem [`load_for_render`] checked;
/// `out/stdin/` for standard input, `-`).
pub(crate) fn scenario_folder(out: &Path, scenario_file: &Path) -> PathBuf {
    let stem = crate::names::scenario_stem(scenario_file)
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    out.join(stem)
}

/// The pixel size of an output: `extent × scale` (`size × scale`, or inches × dpi), rounded.
pub fn pixel_size(output: &Output) -> (u32, u32) {
    crate::geometry::pixel_size(output.extent(), output.scale)
}

/// The sizes `output`'s figure is drawn with (of its size, or in pt for a physical size); a
/// video's ([`Theme::for_video`](crate::draw::style::Theme::for_video)) unless its
/// `font_size` or physical size says otherwise.
pub fn theme(output: &Output) -> crate::draw::style::Theme {
    use crate::draw::style::Theme;
    let sized = output.physical.is_some() || output.font_size.is_some();
    if output.format == crate::scenario::Format::Mp4 && !sized {
        return Theme::for_video(output.size);
    }
    Theme::for_output(output.size, output.physical.is_some(), output.font_size)
}

/// Where a figure is drawn: an output's whole image, or a panel of a composed figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sheet {
    /// Width and height, logical px.
    pub extent: (f64, f64),
    /// Device pixels per logical pixel.
    pub scale: f64,
    /// The sizes it is drawn with.
    pub theme: crate::draw::style::Theme,
}

impl Sheet {
    /// The whole image of `output`, in its own sizes.
    pub fn of(output: &Output) -> Self {
        Self {
            extent: output.extent(),
            scale: output.scale,
            theme: theme(output),
        }
    }

    /// Its size in device pixels, rounded (as [`pixel_size`]).
    pub fn pixels(&self) -> (u32, u32) {
        crate::geometry::pixel_size(self.extent, self.scale)
    }

    /// An empty canvas of it.
    pub fn canvas(&self) -> crate::draw::canvas::Canvas {
        crate::draw::canvas::Canvas::sized(self.extent, self.theme)
    }

    /// The arm's layout on it of an arm of `reach` m, with `title` above it.
    pub(crate) fn arm_layout(
        &self,
        reach: f64,
        title: Option<&str>,
    ) -> crate::draw::arm::ArmLayout {
        crate::draw::arm::ArmLayout::sized(self.extent, self.theme, self.scale, reach, title)
    }
}

/// An empty canvas of `output`'s size and sizes.
pub fn canvas(output: &Output) -> crate::draw::canvas::Canvas {
    crate::draw::canvas::Canvas::sized(output.extent(), theme(output))
}

/// The arm's layout on `output` of an arm of `reach` m, with `title` above it.
pub(crate) fn arm_layout(
    output: &Output,
    reach: f64,
    title: Option<&str>,
) -> crate::draw::arm::ArmLayout {
    crate::draw::arm::ArmLayout::sized(output.extent(), theme(output), output.scale, reach, title)
}

/// An image in memory: rows of 8-bit RGBA pixels, top row first, `4 × width` bytes a row.
/// The pixels are tiny-skia's, premultiplied by alpha; an arm's frames are opaque
/// everywhere, so they equal straight RGBA.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rgba {
    /// Width, device px.
    pub width: u32,
    /// Height, device px.
    pub height: u32,
    /// `width × height × 4` bytes: R, G, B, A of each pixel.
    pub data: Vec<u8>,
}

/// What rendering one still output wrote: its own file and the data files beside it (a
/// CSV, a sweep's jumps), if any.
pub(crate) struct Rendered {
    pub artifact: Artifact,
    pub data: Vec<Artifact>,
}

/// What drawing one scenario's figures shares, with no output folder: the scenario, the
/// token that stops its long work, and the warnings its outputs note as they are drawn.
pub struct Drawing<'a> {
    pub scenario: &'a Scenario,
    /// Stops the scenario's long work when its time limit (`--timeout`) runs out.
    pub cancel: crate::deadline::Cancel,
    /// Warnings of the outputs drawn so far, with their output's index: what a figure
    /// left out for want of room ([`Drawing::warn_left_out`]).
    warnings: std::sync::Mutex<Vec<(usize, String)>>,
}

impl<'a> Drawing<'a> {
    /// Drawing `scenario`'s figures, stopping long work once `cancel` says so.
    pub fn new(scenario: &'a Scenario, cancel: crate::deadline::Cancel) -> Self {
        Self {
            scenario,
            cancel,
            warnings: Default::default(),
        }
    }

    /// Where `output` stands in its scenario's outputs.
    fn index_of(&self, output: &Output) -> usize {
        self.scenario
            .outputs
            .iter()
            .position(|o| std::ptr::eq(o, output))
            .unwrap_or(0)
    }

    fn note(&self, index: usize, line: String) {
        if let Ok(mut warnings) = self.warnings.lock() {
            warnings.push((index, line));
        }
    }

    /// Notes a warning about `output` as one line: `scenarios/x.toml: outputs[1]: what`.
    pub fn warn(&self, output: &Output, what: &str) {
        let index = self.index_of(output);
        let line = format!("{}: outputs[{index}]: {what}", self.scenario.path.display());
        self.note(index, line);
    }

    /// Notes that `output`'s figure left out `left_out` (nothing if empty), as one line:
    /// `scenarios/x.toml: outputs[1]: legend left out: no room at 350×260` (the size as
    /// the output gives it: `size` in px, or `width` × `height` in mm).
    pub fn warn_left_out<S: AsRef<str>>(&self, output: &Output, left_out: &[S]) {
        if left_out.is_empty() {
            return;
        }
        let index = self.index_of(output);
        let at = match output.physical {
            Some((w, h)) => {
                let mm = |px: f64| crate::numbers::significant(px / 100.0 * 25.4);
                format!("{}×{} mm", mm(w), mm(h))
            }
            None => format!("{}×{}", output.size.0, output.size.1),
        };
        let line = format!(
            "{}: outputs[{index}]: {} left out: no room at {at}",
            self.scenario.path.display(),
            left_out
                .iter()
                .map(AsRef::as_ref)
                .collect::<Vec<_>>()
                .join(", ")
        );
        self.note(index, line);
    }

    /// The warnings noted since the last call, each with its output's index, in the order
    /// they were noted.
    pub(crate) fn take_noted(&self) -> Vec<(usize, String)> {
        self.warnings
            .lock()
            .map(|mut w| std::mem::take(&mut *w))
            .unwrap_or_default()
    }

    /// The time limit ran out while `doing` ("computing the basin map b.png (41 % of …)").
    pub fn timed_out(&self, doing: impl Into<String>) -> RenderError {
        RenderError::TimedOut(crate::deadline::TimedOut {
            file: self.scenario.path.display().to_string(),
            limit: self.cancel.limit(),
            doing: doing.into(),
        })
    }

    /// `Err(timed_out(doing))` if the time limit has run out.
    pub(crate) fn check_time(&self, doing: impl FnOnce() -> String) -> Result<(), RenderError> {
        self.cancel.check().map_err(|_| self.timed_out(doing()))
    }

    /// `error`, or the time limit's message naming `doing` when the limit is why a run
    /// stopped.
    pub fn stopped(
        &self,
        error: impl Into<RenderError>,
        doing: impl FnOnce() -> String,
    ) -> RenderError {
        match error.into() {
            RenderError::Run(RunError {
                reason: crate::ode::SolverError::TimedOut { .. },
                ..
            }) => self.timed_out(doing()),
            other => other,
        }
    }

    pub fn failure(&self, output: &Output, reason: impl std::fmt::Display) -> RenderError {
        RenderError::Artifact {
            file: self.scenario.path.display().to_string(),
            output: output.file.display().to_string(),
            reason: reason.to_string(),
        }
    }
}

/// Warning lines in output order, each once (a panel drawn alone and in a figure may warn
/// the same twice), from `(output index, line)` pairs in the order they were noted.
pub(crate) fn warning_lines(mut noted: Vec<(usize, String)>) -> Vec<String> {
    noted.sort_by_key(|(index, _)| *index);
    let mut seen = std::collections::HashSet::new();
    noted
        .into_iter()
        .map(|(_, line)| line)
        .filter(|line| seen.insert(line.clone()))
        .collect()
}

/// What publishing one scenario's artifacts shares: the drawing, and the output folder and
/// the names its manifest entries take.
pub struct Context<'a> {
    pub drawing: Drawing<'a>,
    pub folder: &'a Path,
    pub relative: &'a str,
    /// The scenario file as manifests name it ([`crate::publish::manifest::scenario_name`]).
    pub name: String,
}

impl Context<'_> {
    pub fn artifact(
        &self,
        output: &Output,
        bytes: u64,
        sha256: String,
        frames: Option<u64>,
    ) -> Artifact {
        let file: Vec<String> = output
            .file
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        let (width, height) = pixel_size(output);
        let duration = match (&output.kind, frames) {
            (crate::scenario::OutputKind::Animation(spec), Some(frames)) => {
                let clock = self.drawing.scenario.frame_clock();
                Some(animation::playback_seconds(
                    output,
                    spec,
                    clock.fps,
                    clock.end(),
                    frames,
                ))
            }
            _ => None,
        };
        let quality = match &output.kind {
            crate::scenario::OutputKind::Animation(spec) => spec.quality,
            _ => None,
        };
        Artifact {
            scenario: self.name.clone(),
            kind: ArtifactKind::Output(output.kind.name()),
            path: format!("{}/{}", self.relative, file.join("/")),
            bytes,
            width,
            height,
            frames,
            duration,
            quality,
            legend: None,
            warnings: Vec::new(),
            sha256,
        }
    }

    /// The manifest entry of a data file written beside an output (`kind = "data"`, no
    /// pixel size).
    pub(crate) fn data_artifact(&self, file: &Path, bytes: &[u8]) -> Artifact {
        let file: Vec<String> = file
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        let path = format!("{}/{}", self.relative, file.join("/"));
        Artifact::file(self.name.clone(), ArtifactKind::Data, path, bytes)
    }

    /// Writes a data file beside an output (making its folder, no link followed) and gives
    /// its manifest entry.
    pub fn data(&self, file: &Path, bytes: &[u8]) -> Result<Artifact, RenderError> {
        crate::publish::output::write_inside(self.folder, &self.folder.join(file), bytes)?;
        Ok(self.data_artifact(file, bytes))
    }
}
