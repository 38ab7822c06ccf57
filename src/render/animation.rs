//! The animation job: frames drawn onto a copy of the rasterized background, in parallel
//! batches, each reduced to what changed and compressed, then written in order. The trail
//! is drawn through every sample between frames, not only the frames.

use std::collections::VecDeque;
use std::io::Write;

use rayon::prelude::*;
use tiny_skia::PixmapMut;

use crate::draw::arm::{self, ArmLayout, ArmPose, Extent};
use crate::draw::canvas::Canvas;
use crate::encode::EncodeError;
use crate::encode::gif::{BYTES, DelaySchedule, GifWriter, encode_frame};
use crate::encode::palette::Palette;
use crate::encode::raster;
use crate::model::Arm;
use crate::output::{AtomicFile, Hashing, OutputError};
use crate::scenario::{Animation, Output};

use super::scenario::{RunSample, arm_points, ghost_labels};
use super::{Artifact, Context, RenderError, pixel_size};

/// Frames drawn and compressed together; enough to keep every core busy.
const BATCH: usize = 16;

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

/// An RGBA frame and the extent of the pose drawn on it (`None`: all of it may differ
/// from the background).
type Drawn = (Vec<u8>, Option<Extent>);

/// Copies the background back into `rgba` inside `extent`.
fn restore(rgba: &mut [u8], background: &[u8], (left, top, right, bottom): Extent, width: usize) {
    for y in top..bottom {
        let span = BYTES * (y * width + left)..BYTES * (y * width + right);
        rgba[span.clone()].copy_from_slice(&background[span]);
    }
}

/// The smallest extent holding both.
fn union(a: Extent, b: Extent) -> Extent {
    (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3))
}

/// Draws `pose` onto an RGBA image of `size` device px.
pub fn draw_pose_pixels(rgba: &mut [u8], size: (u32, u32), layout: &ArmLayout, pose: &ArmPose<'_>) {
    let canvas = Canvas::new(layout.size);
    arm::draw_pose(&canvas, layout, pose);
    let scene = canvas.take();
    if let Some(mut pixmap) = PixmapMut::from_bytes(rgba, size.0, size.1) {
        raster::draw(&scene.items, &mut pixmap, layout.scale);
    }
}

/// The newest stretch of a one-joint arm's trail that goes once round the base: the tip
/// of one link moves on a circle, so older laps only draw the same pixels again (a 2 s
/// trail at 40 rad/s is 13 laps).
fn one_lap(trail: &VecDeque<(f64, (f64, f64))>) -> Vec<(f64, f64)> {
    let mut kept = Vec::new();
    let mut turned = 0.0f64;
    let mut last_angle: Option<f64> = None;
    for &(_, point) in trail.iter().rev() {
        let angle = point.1.atan2(point.0);
        if let Some(last) = last_angle {
            let mut step = angle - last;
            step -= std::f64::consts::TAU * (step / std::f64::consts::TAU).round();
            turned += step;
        }
        last_angle = Some(angle);
        kept.push(point);
        if turned.abs() >= std::f64::consts::TAU {
            break;
        }
    }
    kept.reverse();
    kept
}

/// An animation being written.
pub struct AnimationJob<'a> {
    pub index: usize,
    output: &'a Output,
    spec: &'a Animation,
    layout: ArmLayout,
    /// Device pixel size.
    size: (u32, u32),
    background: Vec<u8>,
    writer: GifWriter<Hashing<AtomicFile>>,
    batch: Vec<PoseData>,
    /// The last frame written and where its pose was drawn.
    previous: Option<Drawn>,
    /// RGBA buffers to draw the next batch into.
    spare: Vec<Drawn>,
    /// (t, position) of the last mass over the trail's length, frames and the samples
    /// between them.
    trail: VecDeque<(f64, (f64, f64))>,
    frames: u64,
}

impl<'a> AnimationJob<'a> {
    pub fn start(
        context: &Context<'_>,
        index: usize,
        output: &'a Output,
        spec: &'a Animation,
    ) -> Result<Self, RenderError> {
        let scenario = context.scenario;
        let layout = ArmLayout::new(
            output.size,
            output.scale,
            scenario.arm.reach(),
            output.title.as_deref().or(scenario.title.as_deref()),
        );
        let canvas = Canvas::new(output.size);
        arm::draw_background(
            &canvas,
            &layout,
            output.title.as_deref().or(scenario.title.as_deref()),
            &ghost_labels(scenario),
        )
        .map_err(|e| context.failure(output, e))?;
        let background = raster::render(&canvas.take(), output.scale).take();
        let size = pixel_size(output);
        let count = (scenario.frame_clock().count - 1) / spec.every + 1;
        let delays = DelaySchedule::new(count, scenario.frame_clock().end() / spec.speed);
        let file = AtomicFile::create_inside(context.folder, &context.folder.join(&output.file))?;
        let writer = GifWriter::new(
            Hashing::new(file),
            size.0 as u16,
            size.1 as u16,
            Palette::arm(),
            delays,
        )
        .map_err(|e| context.failure(output, e))?;
        Ok(Self {
            index,
            output,
            spec,
            layout,
            size,
            background,
            writer,
            batch: Vec::with_capacity(BATCH),
            previous: None,
            spare: Vec::new(),
            trail: VecDeque::new(),
            frames: 0,
        })
    }

    /// How many samples it wants between frame `k − 1` (state `state`) and frame k, `dt`
    /// s apart: enough that the trail's chords stay within half a pixel of the path. A
    /// chord over time h sags at most |p''| h²/8, and the tip's acceleration is
    /// |p''| ≤ Σ Lᵢ θ̇ᵢ² (the angular accelerations left out; the margin covers them).
    pub fn samples_between(&self, arm: &Arm, state: &[f64], dt: f64) -> u32 {
        if !self.spec.trail {
            return 1;
        }
        let (l, _, r, _) = self.layout.frame.plot;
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

    pub fn push(
        &mut self,
        context: &Context<'_>,
        arm: &Arm,
        sample: &RunSample<'_>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(), RenderError> {
        let points = arm_points(arm, sample.state);
        if self.spec.trail {
            let tip = *points.last().unwrap_or(&(0.0, 0.0));
            self.trail.push_back((sample.t, tip));
            while self
                .trail
                .front()
                .is_some_and(|(t, _)| *t < sample.t - self.spec.trail_seconds)
            {
                self.trail.pop_front();
            }
        }
        let Some(frame) = sample.frame else {
            return Ok(());
        };
        if frame % self.spec.every != 0 {
            return Ok(());
        }
        let trail = if arm.joint_count() == 1 {
            one_lap(&self.trail)
        } else {
            self.trail.iter().map(|(_, p)| *p).collect()
        };
        self.batch.push(PoseData {
            points,
            trail,
            caption: if self.output.caption {
                arm::caption(sample.t, sample.state.iter().skip(1).step_by(2).copied())
            } else {
                String::new()
            },
            ghosts: sample
                .variants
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
        let (layout, background, size) = (&self.layout, &self.background, self.size);
        // Buffers are reused from batch to batch: each is restored to the background only
        // where its last pose was drawn.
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
                draw_pose_pixels(rgba, size, layout, &pose.as_pose());
            });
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
                    before.map(|(rgba, _)| rgba.as_slice()),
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
        if let Some(last) = images.pop()
            && let Some(old) = self.previous.replace(last)
        {
            images.push(old);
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

    pub fn finish(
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
