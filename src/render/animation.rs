//! The animation job: frames drawn onto a copy of the rasterized background, in parallel
//! batches, each reduced to what changed and compressed, then written in order (a GIF or
//! an APNG), or given whole to the H.264 coder in order (an MP4). The trail
//! is drawn through every sample between frames, not only the frames.

use std::collections::VecDeque;
use std::io::Write;

use rayon::prelude::*;
use tiny_skia::PixmapMut;

use crate::deadline::{Cancel, Cancelled};
use crate::draw::arm::{self, ArmLayout, ArmPose};
use crate::draw::canvas::Canvas;
use crate::encode::EncodeError;
use crate::encode::apng::{self, ApngFrame, ApngWriter};
use crate::encode::gif::{BYTES, DelaySchedule, GifWriter, encode_frame};
use crate::encode::mp4::{Mp4Encoder, Timing};
use crate::encode::palette::Palette;
use crate::encode::raster;
use crate::encode::yuv::Yuv420;
use crate::geometry::Rect;
use crate::model::Arm;
use crate::publish::output::{AtomicFile, Hashing, OutputError};
use crate::scenario::{Animation, Format, Output};

use super::run::{RunSample, arm_points, ghost_labels};
use super::target::TargetPose;
use super::{Artifact, Context, Drawing, RenderError, Rgba, Sheet, pixel_size};

/// Most frames drawn and compressed together; enough to keep every core busy.
pub const BATCH: usize = 16;
/// Most bytes of RGBA frames in one batch: larger frames go in smaller batches, down to one
/// at a time (from 2048 × 2048 device px), so a job's buffers stay a few frames' worth.
pub const BATCH_BYTES: usize = 64 << 20;

/// Frames of `size` device px drawn together: as many as fit in [`BATCH_BYTES`], from 1
/// to [`BATCH`].
pub(crate) fn batch_len(size: (u32, u32)) -> usize {
    (budgets().0 / frame_bytes(size)).clamp(1, BATCH)
}

/// [`BATCH_BYTES`] and [`GROUP_BYTES`] (tests on this thread may set others).
pub fn budgets() -> (usize, usize) {
    #[cfg(test)]
    if let Some(budgets) = test_budgets::get() {
        return budgets;
    }
    (BATCH_BYTES, GROUP_BYTES)
}

/// Other budgets for tests on the current thread: the bytes must not depend on them.
#[cfg(test)]
pub mod test_budgets {
    use std::cell::Cell;

    thread_local! {
        static BUDGETS: Cell<Option<(usize, usize)>> = const { Cell::new(None) };
    }

    pub fn set(budgets: Option<(usize, usize)>) {
        BUDGETS.with(|b| b.set(budgets));
    }

    pub fn get() -> Option<(usize, usize)> {
        BUDGETS.with(Cell::get)
    }
}

/// Bytes of one RGBA frame of `size` device px.
pub fn frame_bytes(size: (u32, u32)) -> usize {
    (size.0 as usize * size.1 as usize * BYTES).max(1)
}

/// What one frame of an animation shows.
struct PoseData {
    points: Vec<(f64, f64)>,
    trail: Vec<(f64, f64)>,
    caption: String,
    ghosts: Vec<Vec<(f64, f64)>>,
    /// Each trail point's age, a fraction of the trail's length (empty: no fading).
    trail_age: Vec<f64>,
    target: Vec<(f64, f64)>,
}

impl PoseData {
    /// The pose, with the joints' `stops` (the same in every frame).
    fn as_pose<'a>(&'a self, stops: &'a [Option<(f64, f64)>]) -> ArmPose<'a> {
        ArmPose {
            points: &self.points,
            trail: &self.trail,
            caption: &self.caption,
            ghosts: &self.ghosts,
            trail_age: &self.trail_age,
            target: &self.target,
            stops,
        }
    }
}

/// An RGBA frame and the extent of the pose drawn on it (`None`: all of it may differ
/// from the background).
type Drawn = (Vec<u8>, Option<Rect<usize>>);

/// Copies the background back into `rgba` inside `extent`.
fn restore(rgba: &mut [u8], background: &[u8], extent: Rect<usize>, width: usize) {
    let (left, top, right, bottom) = extent.sides();
    for y in top..bottom {
        let span = BYTES * (y * width + left)..BYTES * (y * width + right);
        rgba[span.clone()].copy_from_slice(&background[span]);
    }
}

/// Draws `pose` onto an RGBA image of `size` device px.
pub fn draw_pose_pixels(rgba: &mut [u8], size: (u32, u32), layout: &ArmLayout, pose: &ArmPose<'_>) {
    let canvas = Canvas::sized(layout.size, layout.theme);
    arm::draw_pose(&canvas, layout, pose);
    let scene = canvas.take();
    if let Some(mut pixmap) = PixmapMut::from_bytes(rgba, size.0, size.1) {
        // A pose is a few strokes; the frame loop around it reads the limit.
        let _ = raster::draw(&scene.items, &mut pixmap, layout.scale, Cancel::never());
    }
}

/// The newest stretch of a one-joint arm's trail that goes once round the base: the tip
/// of one link moves on a circle, so older laps only draw the same pixels again (a 2 s
/// trail at 40 rad/s is 13 laps).
fn one_lap(trail: &VecDeque<(f64, (f64, f64))>) -> Vec<(f64, (f64, f64))> {
    let mut kept = Vec::new();
    let mut turned = 0.0f64;
    let mut last_angle: Option<f64> = None;
    for &(t, point) in trail.iter().rev() {
        let angle = point.1.atan2(point.0);
        if let Some(last) = last_angle {
            let mut step = angle - last;
            step -= std::f64::consts::TAU * (step / std::f64::consts::TAU).round();
            turned += step;
        }
        last_angle = Some(angle);
        kept.push((t, point));
        if turned.abs() >= std::f64::consts::TAU {
            break;
        }
    }
    kept.reverse();
    kept
}

/// What an animation needs before any of its frames are drawn: how it samples the run,
/// and how much memory its job takes. Cheap; every animation of a scenario has one while
/// only some have a job at a time ([`groups`]).
#[derive(Clone)]
pub struct AnimationPlan<'a> {
    pub index: usize,
    pub output: &'a Output,
    spec: &'a Animation,
    pub(super) layout: ArmLayout,
    /// Device pixel size.
    pub(super) size: (u32, u32),
    /// Frames drawn together.
    batch: usize,
    /// The controllers' aim, when the target pose is shown.
    target: Option<TargetPose>,
}

impl<'a> AnimationPlan<'a> {
    pub fn new(
        drawing: &Drawing<'_>,
        index: usize,
        output: &'a Output,
        spec: &'a Animation,
    ) -> Self {
        let scenario = drawing.scenario;
        let layout = super::arm_layout(
            output,
            scenario.arm.reach(),
            output.title.as_deref().or(scenario.title.as_deref()),
        );
        let size = pixel_size(output);
        Self {
            index,
            output,
            spec,
            layout,
            size,
            batch: batch_len(size),
            target: spec.show_target.then(|| TargetPose::new(scenario)),
        }
    }

    /// The background every frame is drawn on, RGBA of its device pixels: the axes, the
    /// title and the names of the faint arms, rasterized once.
    pub fn background(&self, drawing: &Drawing<'_>) -> Result<Vec<u8>, RenderError> {
        let scenario = drawing.scenario;
        let output = self.output;
        let canvas = super::canvas(output);
        arm::draw_background(
            &canvas,
            &self.layout,
            output.title.as_deref().or(scenario.title.as_deref()),
            &ghost_labels(scenario, output.degrees),
            self.spec.show_target,
            &[],
        )
        .map_err(|e| drawing.failure(output, e))?;
        let doing = || format!("drawing the background of {}", output.file.display());
        Ok(raster::render(&canvas.take(), output.scale, drawing.cancel)
            .map_err(|_| drawing.timed_out(doing()))?
            .take())
    }

    /// The most bytes of frame buffers its job holds: the background, the last frame
    /// written, and a batch.
    pub fn footprint(&self) -> usize {
        (self.batch + 2) * frame_bytes(self.size)
    }

    /// How many samples it wants between frame `k − 1` (state `state`) and frame k, `dt`
    /// s apart: enough that the trail's chords stay within half a pixel of the path. A
    /// chord over time h sags at most |p''| h²/8, and the tip's acceleration is
    /// |p''| ≤ Σ Lᵢ θ̇ᵢ² (the angular accelerations left out; the margin covers them).
    pub fn samples_between(&self, arm: &Arm, state: &[f64], dt: f64) -> u32 {
        if !self.spec.trail {
            return 1;
        }
        let (l, _, r, _) = self.layout.frame.plot.sides();
        let px_per_metre = (r - l) / (self.layout.frame.x.range.1 - self.layout.frame.x.range.0)
            * self.layout.scale;
        let acceleration: f64 = arm
            .links
            .iter()
            .zip(state.iter().skip(1).step_by(2))
            .map(|(link, rate)| link.length * px_per_metre * rate * rate)
            .sum();
        // Sag ≤ ½ px: h ≤ √(4 / |p''|); 1.25 is room for the rates to grow.
        ((1.25 * dt * (acceleration / 4.0).sqrt()).ceil() as u32).clamp(1, 512)
    }
}

/// The frame of animation `output` at `t` (s) without its trail (which needs the samples
/// before): the pose on the background, drawn as the animation draws its frames.
pub fn frame_at(drawing: &Drawing<'_>, output: &Output, t: f64) -> Result<Rgba, RenderError> {
    let crate::scenario::OutputKind::Animation(spec) = &output.kind else {
        return Err(drawing.failure(output, "not an animation"));
    };
    let plan = AnimationPlan::new(drawing, 0, output, spec);
    let mut data = plan.background(drawing)?;
    let scenario = drawing.scenario;
    let title = output.title.as_ref().or(scenario.title.as_ref()).cloned();
    let sheet = Sheet::of(output);
    let frame = crate::scenario::Frame {
        t,
        show_target: spec.show_target,
    };
    let pose = super::frame::prepare(drawing, output, &frame, &sheet, title)?;
    draw_pose_pixels(&mut data, plan.size, &plan.layout, &pose.pose());
    Ok(Rgba {
        width: plan.size.0,
        height: plan.size.1,
        data,
    })
}

/// Most bytes of frame buffers that the animations rendered together hold: a scenario's
/// animations are split into groups within it (each group one run of the simulation, which
/// is deterministic, so every group sees the same samples), so memory does not grow with
/// the number of animations. An animation larger than this is a group of its own.
pub const GROUP_BYTES: usize = 256 << 20;

/// Consecutive ranges of `plans` whose footprints add up to at most `budget` bytes (at
/// least one plan each).
pub fn groups(plans: &[AnimationPlan<'_>], budget: usize) -> Vec<std::ops::Range<usize>> {
    let mut ranges = Vec::new();
    let (mut start, mut total) = (0, 0usize);
    for (i, plan) in plans.iter().enumerate() {
        if i > start && total + plan.footprint() > budget {
            ranges.push(start..i);
            (start, total) = (i, 0);
        }
        total += plan.footprint();
    }
    if start < plans.len() {
        ranges.push(start..plans.len());
    }
    ranges
}

/// Where an animation's frames go: to its file, or to a callback, in order.
pub enum Sink<'a> {
    /// The file its output names, and its path (for messages).
    File(AtomicFile, std::path::PathBuf),
    /// Each frame as RGBA, as it would be encoded.
    Frames(&'a mut (dyn FnMut(&Rgba) + 'a)),
}

/// The file an animation is written to, by its format.
enum Writer<'a> {
    Gif(GifWriter<Hashing<AtomicFile>>),
    /// A `.png` file: an APNG.
    Apng(ApngWriter<Hashing<AtomicFile>>),
    /// A `.mp4` file: the coder, and the file its bytes go to at the end.
    Mp4(Box<Mp4Encoder>, AtomicFile),
    /// Frames handed to a callback, not encoded.
    Frames(&'a mut (dyn FnMut(&Rgba) + 'a)),
}

/// A frame compressed for its [`Writer`].
enum Encoded {
    Gif(gif::Frame<'static>),
    Apng(ApngFrame),
}

/// How long each frame of an APNG lasts: `every` frames of the run, played at `speed`,
/// as an exact fraction of a second.
pub fn apng_delay(fps: f64, spec: &Animation) -> (u16, u16) {
    apng::delay_fraction(spec.every as f64 / (fps * spec.speed))
}

/// How long an animation of `frames` frames plays, s, as its file says: the GIF's
/// centisecond delays summed, or `frames` × the APNG's frame delay (another format: its
/// frames at `every / (fps · speed)` s each).
pub fn playback_seconds(output: &Output, spec: &Animation, fps: f64, end: f64, frames: u64) -> f64 {
    match output.format {
        Format::Gif => DelaySchedule::new(frames, end / spec.speed).total_cs as f64 / 100.0,
        Format::Png => {
            let (num, den) = apng_delay(fps, spec);
            frames as f64 * f64::from(num) / f64::from(den.max(1))
        }
        _ => frames as f64 * spec.every as f64 / (fps * spec.speed),
    }
}

/// An animation being written.
pub struct AnimationJob<'a> {
    plan: AnimationPlan<'a>,
    background: Vec<u8>,
    writer: Writer<'a>,
    /// Where its file goes (its output's file for frames drawn in memory), for messages.
    path: std::path::PathBuf,
    /// An MP4's background as the coder's picture, converted once.
    background_picture: Option<Yuv420>,
    batch: Vec<PoseData>,
    /// Each joint's stops, drawn in every frame (found once, not per frame).
    stops: Vec<Option<(f64, f64)>>,
    /// The last frame written and where its pose was drawn.
    previous: Option<Drawn>,
    /// RGBA buffers to draw the next batch into.
    spare: Vec<Drawn>,
    /// (t, position) of the last mass over the trail's length, frames and the samples
    /// between them.
    trail: VecDeque<(f64, (f64, f64))>,
    frames: u64,
    /// Frames it will have.
    count: u64,
}

impl<'a> AnimationJob<'a> {
    /// Starts the job: the background drawn, and the writer of `sink` ready.
    pub fn start(
        drawing: &Drawing<'_>,
        plan: AnimationPlan<'a>,
        sink: Sink<'a>,
    ) -> Result<Self, RenderError> {
        let background = plan.background(drawing)?;
        let (writer, path) = match sink {
            Sink::File(file, path) => (Self::writer(drawing, &plan, file)?, path),
            Sink::Frames(on_frame) => (Writer::Frames(on_frame), plan.output.file.clone()),
        };
        let count = (drawing.scenario.frame_clock().count - 1) / plan.spec.every + 1;
        Ok(Self {
            batch: Vec::with_capacity(plan.batch),
            stops: super::run::joint_stops(drawing.scenario),
            background_picture: None,
            plan,
            background,
            writer,
            path,
            previous: None,
            spare: Vec::new(),
            trail: VecDeque::new(),
            frames: 0,
            count,
        })
    }

    /// The encoder of `plan`'s format writing to `file`.
    fn writer(
        drawing: &Drawing<'_>,
        plan: &AnimationPlan<'a>,
        file: AtomicFile,
    ) -> Result<Writer<'a>, RenderError> {
        let scenario = drawing.scenario;
        let (output, spec, size) = (plan.output, plan.spec, plan.size);
        let count = (scenario.frame_clock().count - 1) / spec.every + 1;
        let delays = DelaySchedule::new(count, scenario.frame_clock().end() / spec.speed);
        Ok(match output.format {
            Format::Mp4 => {
                // Each frame lasts `every` frames of the run, played at `speed`.
                let timing = Timing::new(scenario.fps * spec.speed / spec.every as f64);
                let quality = spec.quality.unwrap_or(crate::scenario::DEFAULT_MP4_QUALITY);
                let encoder = Mp4Encoder::new(size, timing, quality)
                    .map_err(|e| drawing.failure(output, e))?;
                Writer::Mp4(Box::new(encoder), file)
            }
            Format::Png => Writer::Apng(
                ApngWriter::new(
                    Hashing::new(file),
                    size,
                    u32::try_from(count).unwrap_or(u32::MAX),
                    apng_delay(scenario.fps, spec),
                    100.0 * output.scale,
                )
                .map_err(|e| drawing.failure(output, e))?,
            ),
            _ => Writer::Gif(
                GifWriter::new(
                    Hashing::new(file),
                    size.0 as u16,
                    size.1 as u16,
                    Palette::arm(),
                    delays,
                )
                .map_err(|e| drawing.failure(output, e))?,
            ),
        })
    }

    /// The output's position in the scenario's list.
    pub fn index(&self) -> usize {
        self.plan.index
    }

    /// The output it writes.
    pub fn output(&self) -> &'a Output {
        self.plan.output
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// RGBA frame buffers it holds between batches (the background, the last frame, the
    /// spares); during a batch the spares are the batch's frames.
    pub fn buffers(&self) -> usize {
        1 + usize::from(self.previous.is_some()) + self.spare.len().max(self.batch.len())
    }

    pub fn push(
        &mut self,
        drawing: &Drawing<'_>,
        arm: &Arm,
        sample: &RunSample<'_>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(), RenderError> {
        let points = arm_points(arm, sample.state);
        let spec = self.plan.spec;
        if spec.trail {
            let tip = *points.last().unwrap_or(&(0.0, 0.0));
            self.trail.push_back((sample.t, tip));
            while self
                .trail
                .front()
                .is_some_and(|(t, _)| *t < sample.t - spec.trail_seconds)
            {
                self.trail.pop_front();
            }
        }
        let Some(frame) = sample.frame else {
            return Ok(());
        };
        if frame % spec.every != 0 {
            return Ok(());
        }
        let timed: Vec<(f64, (f64, f64))> = if arm.joint_count() == 1 {
            one_lap(&self.trail)
        } else {
            self.trail.iter().copied().collect()
        };
        let trail_age = if spec.trail_fade {
            timed
                .iter()
                .map(|(t, _)| (sample.t - t) / spec.trail_seconds)
                .collect()
        } else {
            Vec::new()
        };
        let trail = timed.into_iter().map(|(_, p)| p).collect();
        let target = self.plan.target.as_ref().map_or_else(Vec::new, |aim| {
            aim.points(drawing.scenario, sample.t, sample.state)
        });
        self.batch.push(PoseData {
            points,
            trail,
            caption: if self.plan.output.caption {
                arm::caption(
                    sample.t,
                    sample.state.iter().skip(1).step_by(2).copied(),
                    self.plan.output.degrees,
                )
            } else {
                String::new()
            },
            ghosts: sample
                .variants
                .iter()
                .map(|state| arm_points(arm, state))
                .collect(),
            trail_age,
            target,
        });
        if self.batch.len() == self.plan.batch {
            self.flush(drawing, progress)?;
        }
        Ok(())
    }

    /// Draws and compresses the batch in parallel, then writes it in order.
    fn flush(
        &mut self,
        drawing: &Drawing<'_>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(), RenderError> {
        if self.batch.is_empty() {
            return Ok(());
        }
        let (layout, background, size) = (&self.plan.layout, &self.background, self.plan.size);
        let stops = &self.stops;
        // Buffers are reused from batch to batch: each is restored to the background only
        // where its last pose was drawn.
        let mut images = std::mem::take(&mut self.spare);
        images.resize_with(self.batch.len(), || (Vec::new(), None));
        let extents: Vec<Rect<usize>> = self
            .batch
            .iter()
            .map(|pose| arm::pose_extent(layout, &pose.as_pose(&self.stops)))
            .collect();
        images
            .par_iter_mut()
            .zip(&self.batch)
            .zip(&extents)
            .for_each(|(((rgba, drawn), pose), &extent)| {
                match drawn.replace(extent) {
                    Some(old) if rgba.len() == background.len() => {
                        restore(rgba, background, old, size.0 as usize)
                    }
                    _ => {
                        rgba.clear();
                        rgba.extend_from_slice(background);
                    }
                }
                draw_pose_pixels(rgba, size, layout, &pose.as_pose(stops));
            });
        if let Writer::Frames(on_frame) = &mut self.writer {
            for (rgba, _) in images.iter_mut() {
                let frame = Rgba {
                    width: size.0,
                    height: size.1,
                    data: std::mem::take(rgba),
                };
                on_frame(&frame);
                *rgba = frame.data;
            }
            self.batch_written(images, progress);
            return Ok(());
        }
        if let Writer::Mp4(encoder, _) = &mut self.writer {
            let cancel = drawing.cancel;
            // Converted in parallel, coded in order; only where the pose was drawn does a
            // frame differ from the background.
            let base = self
                .background_picture
                .get_or_insert_with(|| encoder.picture(background));
            let pictures: Vec<_> = images
                .par_iter()
                .zip(&extents)
                .map(|((rgba, _), &extent)| encoder.picture_from(base, rgba, extent))
                .collect();
            for (i, picture) in pictures.iter().enumerate() {
                if cancel.is_cancelled() {
                    return Err(drawing.timed_out(format!(
                        "rendering {} (encoding frame {} of {})",
                        self.plan.output.file.display(),
                        self.frames + i as u64 + 1,
                        self.count,
                    )));
                }
                encoder
                    .write(picture)
                    .map_err(|e| drawing.failure(self.plan.output, e))?;
            }
            self.batch_written(images, progress);
            return Ok(());
        }
        let previous = self.previous.as_ref();
        let dimensions = (size.0 as u16, size.1 as u16);
        let cancel = drawing.cancel;
        let apng = matches!(self.writer, Writer::Apng(_));
        let frames: Vec<Result<Encoded, Cancelled>> = (0..images.len())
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
                    .map(|old| old.union(&extents[i]));
                let previous = before.map(|(rgba, _)| rgba.as_slice());
                if apng {
                    apng::encode_frame(previous, &images[i].0, size, window, cancel)
                        .map(Encoded::Apng)
                } else {
                    encode_frame(
                        Palette::arm(),
                        previous,
                        &images[i].0,
                        dimensions,
                        window,
                        cancel,
                    )
                    .map(Encoded::Gif)
                }
            })
            .collect();
        for (i, frame) in frames.into_iter().enumerate() {
            let Ok(frame) = frame else {
                return Err(drawing.timed_out(format!(
                    "rendering {} (encoding frame {} of {})",
                    self.plan.output.file.display(),
                    self.frames + i as u64 + 1,
                    self.count,
                )));
            };
            let written = match (&mut self.writer, frame) {
                (Writer::Gif(writer), Encoded::Gif(frame)) => writer.write(frame),
                (Writer::Apng(writer), Encoded::Apng(frame)) => {
                    writer.write(&frame).map_err(gif::EncodingError::Io)
                }
                _ => Err(gif::EncodingError::Io(std::io::Error::other(
                    "a frame of another format",
                ))),
            };
            written.map_err(|e| self.write_failure(drawing, e))?;
        }
        self.batch_written(images, progress);
        Ok(())
    }

    /// Counts a written batch and keeps its buffers for the next.
    fn batch_written(&mut self, mut images: Vec<Drawn>, progress: &(dyn Fn(u64) + Sync)) {
        self.frames += images.len() as u64;
        progress(images.len() as u64);
        // The batch's last image is the next batch's previous; the old previous is reused.
        if let Some(last) = images.pop()
            && let Some(old) = self.previous.replace(last)
        {
            images.push(old);
        }
        self.spare = images;
        self.batch.clear();
    }

    fn write_failure(&self, drawing: &Drawing<'_>, error: gif::EncodingError) -> RenderError {
        match error {
            gif::EncodingError::Io(reason) => RenderError::Output(OutputError {
                path: self.path.clone(),
                reason,
            }),
            other => drawing.failure(
                self.plan.output,
                EncodeError {
                    what: if matches!(self.writer, Writer::Apng(_)) {
                        "APNG"
                    } else {
                        "GIF"
                    },
                    reason: other.to_string(),
                },
            ),
        }
    }

    /// Draws what is left of frames handed to a callback; gives how many there were.
    pub fn finish_frames(
        mut self,
        drawing: &Drawing<'_>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<u64, RenderError> {
        self.flush(drawing, progress)?;
        Ok(self.frames)
    }

    /// Writes what is left of the file, commits it, and gives its manifest entry.
    pub fn finish(
        mut self,
        publishing: &Context<'_>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Artifact, RenderError> {
        let drawing = &publishing.drawing;
        self.flush(drawing, progress)?;
        let path = self.path.clone();
        let io_failure = |reason| {
            RenderError::Output(OutputError {
                path: path.clone(),
                reason,
            })
        };
        let finished = match self.writer {
            Writer::Gif(writer) => writer.finish(),
            Writer::Apng(writer) => writer.finish().map_err(gif::EncodingError::Io),
            Writer::Mp4(encoder, file) => {
                let video = encoder
                    .finish()
                    .map_err(|e| drawing.failure(self.plan.output, e))?;
                let mut hashing = Hashing::new(file);
                hashing.write_all(&video).map_err(io_failure)?;
                Ok(hashing)
            }
            Writer::Frames(_) => {
                return Err(drawing.failure(self.plan.output, "its frames went to a callback"));
            }
        };
        let hashing = match finished {
            Ok(hashing) => hashing,
            Err(gif::EncodingError::Io(reason)) => return Err(io_failure(reason)),
            Err(other) => return Err(drawing.failure(self.plan.output, other)),
        };
        let (mut file, bytes, digest) = hashing.finish();
        file.flush().map_err(io_failure)?;
        file.commit()?;
        Ok(publishing.artifact(self.plan.output, bytes, digest, Some(self.frames)))
    }
}
