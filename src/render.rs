//! A scenario's `[[outputs]]` → artifacts on disk; folders of scenarios in parallel, shards
//! of them, and the manifest of everything written.
//!
//! One run of the simulation feeds every animation and time series of a scenario; frames
//! are drawn and compressed in parallel batches and written in order, so memory stays flat
//! however long the run.

use std::collections::{HashMap, VecDeque};
use std::io::Write;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use rayon::prelude::*;
use serde::Serialize;

use crate::draw::arm::{self, ArmLayout, ArmPose, Extent};
use crate::draw::phase::draw_phase;
use crate::draw::series::{Sample, TimeSeries, draw_series};
use crate::draw::{DrawError, register_font};
use crate::drive::Signals;
use crate::encode::EncodeError;
use crate::encode::gif::{DelaySchedule, GifWriter, encode_frame};
use crate::encode::palette::Palette;
use crate::encode::still;
use crate::model::{Arm, ArmModel};
use crate::ode::SolverError;
use crate::output::{AtomicFile, Hashing, OutputError, remove_stale_parts, sha256, write_file};
use crate::phase::{PhasePortrait, portrait};
use crate::scenario::{
    Animation, Format, Output, OutputKind, Panel, Scenario, ScenarioError, Variant,
};
use crate::simulate::{Frame, RunError, simulate};
use crate::trajectory::Trajectory;

/// Frames drawn and compressed together; enough to keep every core busy.
const BATCH: usize = 16;
/// Most samples kept per line of a time series; longer runs are thinned evenly.
const MAX_SERIES_POINTS: u64 = 20_000;
/// The averaging window used for run summaries while rendering, s.
const WINDOW: f64 = 10.0;

/// One file written: the manifest's entries.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Artifact {
    /// The scenario file.
    pub scenario: String,
    /// `animation`, `phase`, `timeseries` or `frame`.
    pub kind: &'static str,
    /// Relative to the output folder, with `/` separators.
    pub path: String,
    pub bytes: u64,
    /// px.
    pub width: u32,
    /// px.
    pub height: u32,
    /// Frames of an animation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frames: Option<u64>,
    /// SHA-256 of the file, lowercase hex.
    pub sha256: String,
}

/// Rendering a scenario failed part way.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Output(#[from] OutputError),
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

/// Where a scenario's artifacts go: `out/<file stem>/`.
pub fn scenario_folder(out: &Path, scenario_file: &Path) -> PathBuf {
    let stem = scenario_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    out.join(stem)
}

/// Renders every output of `scenario` into `folder`; `progress` is told of each frame or
/// still done. `relative` is the folder's name in the manifest's paths.
pub fn render_scenario(
    scenario: &Scenario,
    folder: &Path,
    relative: &str,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<Artifact>, RenderError> {
    register_font();
    let mut artifacts: Vec<Option<Artifact>> = vec![None; scenario.outputs.len()];
    let context = Context {
        scenario,
        folder,
        relative,
    };
    for output in &scenario.outputs {
        remove_stale_parts(&folder.join(&output.file));
        if let Some(parent) = folder.join(&output.file).parent() {
            std::fs::create_dir_all(parent).map_err(|reason| OutputError {
                path: parent.to_path_buf(),
                reason,
            })?;
        }
    }

    // One run feeds every animation and time series.
    let mut animations = Vec::new();
    let mut series = Vec::new();
    for (i, output) in scenario.outputs.iter().enumerate() {
        match &output.kind {
            OutputKind::Animation(spec) => {
                animations.push(AnimationJob::start(&context, i, output, spec)?)
            }
            OutputKind::TimeSeries { panels } => {
                series.push(SeriesJob::new(i, output, panels, scenario))
            }
            _ => {}
        }
    }
    if !animations.is_empty() || !series.is_empty() {
        let arm = &scenario.arm;
        // The other runs (another model, another start) are sampled at the same frames.
        let models = variant_models(scenario);
        let end = scenario.frame_clock().end();
        let mut variant_runs: Vec<_> = models
            .iter()
            .zip(&scenario.variants)
            .map(|(model, variant)| {
                let y0 = scenario.initial_state_of(variant);
                (
                    variant,
                    Trajectory::new(model.as_ref(), &scenario.solver, 0.0, &y0, end),
                )
            })
            .collect();
        let mut variant_states = vec![Vec::new(); variant_runs.len()];
        simulate(scenario, WINDOW, |frame| -> Result<(), RenderError> {
            for ((variant, run), state) in variant_runs.iter_mut().zip(&mut variant_states) {
                let sampled = run
                    .state_at(frame.t)
                    .map_err(|reason| variant_failure(scenario, variant, reason))?;
                state.clear();
                state.extend_from_slice(sampled);
            }
            for job in &mut animations {
                job.push(&context, arm, &frame, &variant_states, progress)?;
            }
            for job in &mut series {
                job.push(arm, &frame, &variant_states);
            }
            Ok(())
        })?;
        for job in animations {
            let index = job.index;
            artifacts[index] = Some(job.finish(&context, progress)?);
        }
        for job in series {
            let figure = Figure::Series(&job.data, job.panels, scenario.title.as_deref());
            artifacts[job.index] = Some(context.still(job.output, &figure)?);
            progress(1);
        }
    }

    for (i, output) in scenario.outputs.iter().enumerate() {
        match &output.kind {
            OutputKind::Frame { t } => {
                let layout =
                    ArmLayout::new(output.size, scenario.arm.reach(), scenario.title.is_some());
                let model = scenario.build_model();
                let state = state_at(scenario, model.as_ref(), &scenario.initial_state(), *t)
                    .map_err(|reason| RunError {
                        file: scenario.path.clone(),
                        reason,
                    })?;
                let mut ghosts = Vec::new();
                for (model, variant) in variant_models(scenario).iter().zip(&scenario.variants) {
                    let ghost = state_at(
                        scenario,
                        model.as_ref(),
                        &scenario.initial_state_of(variant),
                        *t,
                    )
                    .map_err(|reason| variant_failure(scenario, variant, reason))?;
                    ghosts.push(arm_points(&scenario.arm, &ghost));
                }
                let points = arm_points(&scenario.arm, &state);
                let arm_state = &state[..2 * scenario.joints.len()];
                let caption = arm::caption(*t, arm_state.iter().skip(1).step_by(2).copied());
                let labels = ghost_labels(scenario);
                let figure = Figure::Arm {
                    layout: &layout,
                    title: scenario.title.as_deref(),
                    ghosts: &labels,
                    pose: ArmPose {
                        points: &points,
                        trail: &[],
                        caption: &caption,
                        ghosts: &ghosts,
                    },
                };
                artifacts[i] = Some(context.still(output, &figure)?);
                progress(1);
            }
            OutputKind::Phase(spec) => {
                let portrait = portrait(scenario, spec)?;
                artifacts[i] = Some(
                    context.still(output, &Figure::Phase(&portrait, scenario.title.as_deref()))?,
                );
                progress(1);
            }
            _ => {}
        }
    }
    Ok(artifacts.into_iter().flatten().collect())
}

/// How much progress `render_scenario` reports for `scenario`.
pub fn work_units(scenario: &Scenario) -> u64 {
    let frames = scenario.frame_clock().count;
    scenario
        .outputs
        .iter()
        .map(|output| match &output.kind {
            OutputKind::Animation(spec) => (frames - 1) / spec.every + 1,
            _ => 1,
        })
        .sum()
}

/// What every artifact of one scenario shares.
struct Context<'a> {
    scenario: &'a Scenario,
    folder: &'a Path,
    relative: &'a str,
}

impl Context<'_> {
    fn artifact(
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
        Artifact {
            scenario: self.scenario.path.display().to_string(),
            kind: output.kind.name(),
            path: format!("{}/{}", self.relative, file.join("/")),
            bytes,
            width: output.size.0,
            height: output.size.1,
            frames,
            sha256,
        }
    }

    fn failure(&self, output: &Output, reason: impl std::fmt::Display) -> RenderError {
        RenderError::Artifact {
            file: self.scenario.path.display().to_string(),
            output: output.file.display().to_string(),
            reason: reason.to_string(),
        }
    }

    /// Draws `figure` as the PNG or SVG `output` names and writes it.
    fn still(&self, output: &Output, figure: &Figure<'_>) -> Result<Artifact, RenderError> {
        let bytes = match output.format {
            Format::Svg => {
                let mut text = String::new();
                {
                    let root = SVGBackend::with_string(&mut text, output.size).into_drawing_area();
                    figure.draw(&root).map_err(|e| self.failure(output, e))?;
                    root.present().map_err(|e| self.failure(output, e))?;
                }
                text.into_bytes()
            }
            Format::Png | Format::Gif => {
                let rgb = figure
                    .rgb(output.size)
                    .map_err(|e| self.failure(output, e))?;
                still::png(&rgb, output.size).map_err(|e| self.failure(output, e))?
            }
        };
        write_file(&self.folder.join(&output.file), &bytes)?;
        Ok(self.artifact(output, bytes.len() as u64, sha256(&bytes), None))
    }
}

/// A still figure, drawable on any backend.
enum Figure<'a> {
    Arm {
        layout: &'a ArmLayout,
        title: Option<&'a str>,
        /// Names of the faint arms.
        ghosts: &'a [String],
        pose: ArmPose<'a>,
    },
    Phase(&'a PhasePortrait, Option<&'a str>),
    Series(&'a TimeSeries, &'a [Panel], Option<&'a str>),
}

impl Figure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>
    where
        DB::ErrorType: 'static,
    {
        match self {
            Figure::Arm {
                layout,
                title,
                ghosts,
                pose,
            } => {
                arm::draw_background(root, layout, *title, ghosts)?;
                arm::draw_pose(root, layout, pose)
            }
            Figure::Phase(portrait, title) => draw_phase(root, portrait, *title),
            Figure::Series(series, panels, title) => draw_series(root, series, panels, *title),
        }
    }

    fn rgb(&self, size: (u32, u32)) -> Result<Vec<u8>, DrawError> {
        let mut rgb = vec![0u8; 3 * size.0 as usize * size.1 as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            self.draw(&root)?;
            root.present()?;
        }
        Ok(rgb)
    }
}

/// Base and mass positions, m.
fn arm_points(arm: &Arm, state: &[f64]) -> Vec<(f64, f64)> {
    std::iter::once((0.0, 0.0))
        .chain(arm.mass_positions(state))
        .collect()
}

/// The equations of motion of each of the scenario's variants.
fn variant_models(scenario: &Scenario) -> Vec<Box<dyn ArmModel>> {
    scenario
        .variants
        .iter()
        .map(|v| scenario.build_model_of(v.model))
        .collect()
}

/// A variant's run failed: named by its label.
fn variant_failure(scenario: &Scenario, variant: &Variant, reason: SolverError) -> RenderError {
    RenderError::Artifact {
        file: scenario.path.display().to_string(),
        output: format!("variant \"{}\"", variant.label),
        reason: format!("integration failed: {reason}"),
    }
}

/// The state at `t` (s) of `model` started from `y0`, by its own run.
fn state_at(
    scenario: &Scenario,
    model: &dyn ArmModel,
    y0: &[f64],
    t: f64,
) -> Result<Vec<f64>, SolverError> {
    let mut trajectory = Trajectory::new(
        model,
        &scenario.solver,
        0.0,
        y0,
        scenario.frame_clock().end(),
    );
    trajectory.state_at(t).map(<[f64]>::to_vec)
}

/// What one frame of an animation shows.
struct PoseData {
    points: Vec<(f64, f64)>,
    trail: Vec<(f64, f64)>,
    caption: String,
    ghosts: Vec<Vec<(f64, f64)>>,
}

impl PoseData {
    fn as_pose(&self) -> ArmPose<'_> {
        ArmPose {
            points: &self.points,
            trail: &self.trail,
            caption: &self.caption,
            ghosts: &self.ghosts,
        }
    }
}

/// An RGB frame and the extent of the pose drawn on it (`None`: all of it may differ from
/// the background).
type Drawn = (Vec<u8>, Option<Extent>);

/// Copies the background back into `rgb` inside `extent`.
fn restore(rgb: &mut [u8], background: &[u8], (left, top, right, bottom): Extent, width: usize) {
    for y in top..bottom {
        let span = 3 * (y * width + left)..3 * (y * width + right);
        rgb[span.clone()].copy_from_slice(&background[span]);
    }
}

/// The smallest extent holding both.
fn union(a: Extent, b: Extent) -> Extent {
    (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3))
}

/// An animation being written.
struct AnimationJob<'a> {
    index: usize,
    output: &'a Output,
    spec: &'a Animation,
    layout: ArmLayout,
    background: Vec<u8>,
    writer: GifWriter<Hashing<AtomicFile>>,
    batch: Vec<PoseData>,
    /// The last frame written and where its pose was drawn.
    previous: Option<Drawn>,
    /// RGB buffers to draw the next batch into.
    spare: Vec<Drawn>,
    /// (t, position) of the last mass over the trail's length.
    trail: VecDeque<(f64, (f64, f64))>,
    frames: u64,
}

impl<'a> AnimationJob<'a> {
    fn start(
        context: &Context<'_>,
        index: usize,
        output: &'a Output,
        spec: &'a Animation,
    ) -> Result<Self, RenderError> {
        let scenario = context.scenario;
        let layout = ArmLayout::new(output.size, scenario.arm.reach(), scenario.title.is_some());
        let mut background = vec![0u8; 3 * output.size.0 as usize * output.size.1 as usize];
        {
            let root = BitMapBackend::with_buffer(&mut background, output.size).into_drawing_area();
            arm::draw_background(
                &root,
                &layout,
                scenario.title.as_deref(),
                &ghost_labels(scenario),
            )
            .map_err(|e| context.failure(output, e))?;
            root.present()
                .map_err(|e| context.failure(output, DrawError(e.to_string())))?;
        }
        let count = (scenario.frame_clock().count - 1) / spec.every + 1;
        let delays = DelaySchedule::new(count, scenario.frame_clock().end() / spec.speed);
        let file = AtomicFile::create(&context.folder.join(&output.file))?;
        let (width, height) = (output.size.0 as u16, output.size.1 as u16);
        let writer = GifWriter::new(Hashing::new(file), width, height, Palette::arm(), delays)
            .map_err(|e| context.failure(output, e))?;
        Ok(Self {
            index,
            output,
            spec,
            layout,
            background,
            writer,
            batch: Vec::with_capacity(BATCH),
            previous: None,
            spare: Vec::new(),
            trail: VecDeque::new(),
            frames: 0,
        })
    }

    fn push(
        &mut self,
        context: &Context<'_>,
        arm: &Arm,
        frame: &Frame<'_>,
        variant_states: &[Vec<f64>],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(), RenderError> {
        let points = arm_points(arm, frame.state);
        if self.spec.trail {
            let tip = *points.last().unwrap_or(&(0.0, 0.0));
            self.trail.push_back((frame.t, tip));
            while self
                .trail
                .front()
                .is_some_and(|(t, _)| *t < frame.t - self.spec.trail_seconds)
            {
                self.trail.pop_front();
            }
        }
        if frame.index % self.spec.every != 0 {
            return Ok(());
        }
        self.batch.push(PoseData {
            points,
            trail: self.trail.iter().map(|(_, p)| *p).collect(),
            caption: arm::caption(frame.t, frame.state.iter().skip(1).step_by(2).copied()),
            ghosts: variant_states
                .iter()
                .map(|state| arm_points(arm, state))
                .collect(),
        });
        if self.batch.len() == BATCH {
            self.flush(context, progress)?;
        }
        Ok(())
    }

    /// Draws and compresses the batch in parallel, then writes it in order.
    fn flush(
        &mut self,
        context: &Context<'_>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(), RenderError> {
        if self.batch.is_empty() {
            return Ok(());
        }
        let (layout, background, size) = (&self.layout, &self.background, self.output.size);
        // RGB buffers are reused from batch to batch: each is restored to the background
        // only where its last pose was drawn.
        let mut images = std::mem::take(&mut self.spare);
        images.resize_with(self.batch.len(), || (Vec::new(), None));
        let extents: Vec<Extent> = self
            .batch
            .iter()
            .map(|pose| arm::pose_extent(layout, &pose.as_pose()))
            .collect();
        images
            .par_iter_mut()
            .zip(&self.batch)
            .zip(&extents)
            .try_for_each(|(((rgb, drawn), pose), &extent)| {
                match drawn.replace(extent) {
                    Some(old) if rgb.len() == background.len() => {
                        restore(rgb, background, old, size.0 as usize)
                    }
                    _ => {
                        rgb.clear();
                        rgb.extend_from_slice(background);
                    }
                }
                let root = BitMapBackend::with_buffer(rgb, size).into_drawing_area();
                arm::draw_pose(&root, layout, &pose.as_pose())?;
                root.present()?;
                Ok(())
            })
            .map_err(|e: DrawError| context.failure(self.output, e))?;
        let previous = self.previous.as_ref();
        let dimensions = (size.0 as u16, size.1 as u16);
        let frames: Vec<gif::Frame<'static>> = (0..images.len())
            .into_par_iter()
            .map(|i| {
                let before = if i == 0 {
                    previous
                } else {
                    Some(&images[i - 1])
                };
                // Only where the previous pose or this one was drawn can pixels differ.
                let window = before
                    .and_then(|(_, extent)| *extent)
                    .map(|old| union(old, extents[i]));
                encode_frame(
                    Palette::arm(),
                    before.map(|(rgb, _)| rgb.as_slice()),
                    &images[i].0,
                    dimensions,
                    window,
                )
            })
            .collect();
        for frame in frames {
            self.writer
                .write(frame)
                .map_err(|e| self.write_failure(context, e))?;
        }
        self.frames += images.len() as u64;
        progress(images.len() as u64);
        // The batch's last image is the next batch's previous; the old previous is reused.
        if let Some(last) = images.pop() {
            if let Some(old) = self.previous.replace(last) {
                images.push(old);
            }
        }
        self.spare = images;
        self.batch.clear();
        Ok(())
    }

    fn write_failure(&self, context: &Context<'_>, error: gif::EncodingError) -> RenderError {
        match error {
            gif::EncodingError::Io(reason) => RenderError::Output(OutputError {
                path: context.folder.join(&self.output.file),
                reason,
            }),
            other => context.failure(
                self.output,
                EncodeError {
                    what: "GIF",
                    reason: other.to_string(),
                },
            ),
        }
    }

    fn finish(
        mut self,
        context: &Context<'_>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Artifact, RenderError> {
        self.flush(context, progress)?;
        let path = context.folder.join(&self.output.file);
        let io_failure = |reason| {
            RenderError::Output(OutputError {
                path: path.clone(),
                reason,
            })
        };
        let hashing = match self.writer.finish() {
            Ok(hashing) => hashing,
            Err(gif::EncodingError::Io(reason)) => return Err(io_failure(reason)),
            Err(other) => return Err(context.failure(self.output, other)),
        };
        let (mut file, bytes, digest) = hashing.finish();
        file.flush().map_err(io_failure)?;
        file.commit()?;
        Ok(context.artifact(self.output, bytes, digest, Some(self.frames)))
    }
}

/// A time series being collected.
struct SeriesJob<'a> {
    index: usize,
    output: &'a Output,
    panels: &'a [Panel],
    stride: u64,
    last: u64,
    data: TimeSeries,
    /// The scenario's own model and its variants', to sample what the drives do; empty
    /// unless a panel shows that.
    models: Vec<Box<dyn ArmModel>>,
}

impl<'a> SeriesJob<'a> {
    fn new(index: usize, output: &'a Output, panels: &'a [Panel], scenario: &Scenario) -> Self {
        let count = scenario.frame_clock().count;
        let models = if panels.iter().any(|p| p.is_signal()) {
            std::iter::once(scenario.build_model())
                .chain(variant_models(scenario))
                .collect()
        } else {
            Vec::new()
        };
        let motors = scenario
            .joints
            .iter()
            .map(|j| j.drive.motor.is_some())
            .collect();
        Self {
            index,
            output,
            panels,
            stride: count.div_ceil(MAX_SERIES_POINTS).max(1),
            last: count - 1,
            data: TimeSeries::new(scenario.arm.joint_count(), run_labels(scenario), motors),
            models,
        }
    }

    fn push(&mut self, arm: &Arm, frame: &Frame<'_>, variant_states: &[Vec<f64>]) {
        if frame.index % self.stride == 0 || frame.index == self.last {
            let runs: Vec<&[f64]> = std::iter::once(frame.full)
                .chain(variant_states.iter().map(Vec::as_slice))
                .collect();
            let signals: Vec<Vec<Signals>> = self
                .models
                .iter()
                .zip(&runs)
                .map(|(model, state)| model.signals(frame.t, state))
                .collect();
            self.data.push(
                frame.t,
                runs.iter().enumerate().map(|(r, state)| Sample {
                    state,
                    energy: arm.energy(state).total(),
                    signals: signals.get(r).map(Vec::as_slice),
                }),
            );
        }
    }
}

/// Names of the variants, drawn faint.
fn ghost_labels(scenario: &Scenario) -> Vec<String> {
    scenario.variants.iter().map(|v| v.label.clone()).collect()
}

/// Legend names of the scenario's own run and its variants.
fn run_labels(scenario: &Scenario) -> Vec<String> {
    let own = if scenario.variants.iter().all(|v| v.model == scenario.model) {
        "as given".to_string()
    } else {
        format!("{} model", scenario.model.name())
    };
    std::iter::once(own)
        .chain(scenario.variants.iter().map(|v| v.label.clone()))
        .collect()
}

/// The K-th of N deterministic slices of a scenario list (K from 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Whether the `position`-th scenario of the sorted list is in this shard.
    pub fn contains(&self, position: usize) -> bool {
        position % self.count == self.index - 1
    }
}

/// How a batch went.
#[derive(Debug, Default)]
pub struct BatchReport {
    /// Scenarios rendered completely.
    pub rendered: usize,
    /// One line per scenario that could not be used (exit 2).
    pub invalid: Vec<String>,
    /// One line per scenario that failed while rendering (exit 1).
    pub failed: Vec<String>,
    /// Every artifact of the scenarios rendered, in scenario and output order.
    pub artifacts: Vec<Artifact>,
}

/// Renders `files` (sorted, then sliced by `shard`) into `out`, `jobs` at a time, and
/// writes the manifest. `progress` receives the total work once, then each unit done.
pub fn render_batch(
    files: &[PathBuf],
    out: &Path,
    shard: Option<Shard>,
    timeout: Option<std::time::Duration>,
    progress: &(dyn Fn(ProgressEvent) + Sync),
) -> Result<BatchReport, OutputError> {
    let mut files: Vec<PathBuf> = files.to_vec();
    files.sort();
    files.dedup();
    let selected: Vec<PathBuf> = files
        .into_iter()
        .enumerate()
        .filter(|(position, _)| shard.is_none_or(|s| s.contains(*position)))
        .map(|(_, file)| file)
        .collect();
    let mut report = BatchReport::default();
    let mut scenarios = Vec::new();
    let mut folders: HashMap<PathBuf, PathBuf> = HashMap::new();
    for file in &selected {
        match Scenario::load(file) {
            Err(error) => report.invalid.push(error.to_string()),
            Ok(scenario) => {
                let folder = scenario_folder(out, file);
                if let Some(first) = folders.get(&folder) {
                    report.invalid.push(
                        ScenarioError {
                            file: file.clone(),
                            field: String::new(),
                            message: format!(
                                "renders into {} like {}; rename one of them",
                                folder.display(),
                                first.display()
                            ),
                        }
                        .to_string(),
                    );
                    continue;
                }
                folders.insert(folder, file.clone());
                scenarios.push(scenario);
            }
        }
    }
    if scenarios.is_empty() {
        // Nothing valid to render: nothing is written, not even a manifest.
        return Ok(report);
    }
    std::fs::create_dir_all(out).map_err(|reason| OutputError {
        path: out.to_path_buf(),
        reason,
    })?;
    progress(ProgressEvent::Total {
        units: scenarios.iter().map(work_units).sum(),
        scenarios: scenarios.len(),
    });
    let results: Vec<Result<Vec<Artifact>, RenderError>> = scenarios
        .par_iter()
        .map(|scenario| {
            // Each scenario's time limit starts when its own rendering does.
            let mut scenario = scenario.clone();
            scenario.solver.deadline = timeout.map(|limit| std::time::Instant::now() + limit);
            let scenario = &scenario;
            let folder = scenario_folder(out, &scenario.path);
            let relative = folder
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let result = render_scenario(scenario, &folder, &relative, &|done| {
                progress(ProgressEvent::Done(done))
            });
            progress(ProgressEvent::ScenarioFinished);
            result
        })
        .collect();
    for result in results {
        match result {
            Ok(artifacts) => {
                report.rendered += 1;
                report.artifacts.extend(artifacts);
            }
            Err(error) => report.failed.push(error.to_string()),
        }
    }
    let mut manifest =
        serde_json::to_string_pretty(&report.artifacts).unwrap_or_else(|_| "[]".into());
    manifest.push('\n');
    write_file(&out.join(manifest_name(shard)), manifest.as_bytes())?;
    Ok(report)
}

/// `manifest.json`, or `manifest-K-of-N.json` for a shard so that shards sharing an output
/// folder do not overwrite each other's.
pub fn manifest_name(shard: Option<Shard>) -> String {
    match shard {
        None => "manifest.json".into(),
        Some(s) => format!("manifest-{}-of-{}.json", s.index, s.count),
    }
}

/// What a batch tells its progress display.
#[derive(Debug, Clone, Copy)]
pub enum ProgressEvent {
    /// The work there is: frames and stills, in this many scenarios.
    Total { units: u64, scenarios: usize },
    /// This much more is done.
    Done(u64),
    /// One more scenario is done.
    ScenarioFinished,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_are_disjoint_and_cover_the_list() {
        for count in 1..6 {
            let mut seen = vec![0; 23];
            for index in 1..=count {
                let shard = Shard { index, count };
                for (position, hits) in seen.iter_mut().enumerate() {
                    if shard.contains(position) {
                        *hits += 1;
                    }
                }
            }
            assert!(seen.iter().all(|&hits| hits == 1), "{count}: {seen:?}");
        }
    }
}
