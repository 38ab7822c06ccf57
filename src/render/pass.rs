//! The animations and time series of a scenario, fed by runs of the simulation: frames at
//! every t_k and, where a trail or a time series asks, samples between frames by dense
//! output. Animations go in groups whose frame buffers fit a budget, one run per group; the
//! time series ride along with the first.

use crate::ode::SolverError;
use crate::publish::output::AtomicFile;
use crate::scenario::{Output, OutputKind, Series};
use crate::trajectory::{RunError, Trajectory};

use super::animation::{AnimationJob, AnimationPlan, Sink, budgets, groups};
use super::figure::{Figure, Picture};
use super::run::{RunSample, variant_failure, variant_models};
use super::series::SeriesJob;
use super::still::{self, Still};
use super::{Artifact, Context, Drawing, RenderError, Rgba, Sheet};

/// The plans of every animation of `drawing`'s scenario and the jobs of every time series.
fn moving<'a>(drawing: &Drawing<'a>) -> (Vec<AnimationPlan<'a>>, Vec<SeriesJob<'a>>) {
    let scenario = drawing.scenario;
    let mut plans = Vec::new();
    let mut series = Vec::new();
    for (i, output) in scenario.outputs.iter().enumerate() {
        match &output.kind {
            OutputKind::Animation(spec) => plans.push(AnimationPlan::new(drawing, i, output, spec)),
            OutputKind::TimeSeries(spec) => series.push(SeriesJob::new(
                i,
                output,
                &spec.panels,
                &spec.joints,
                spec.span,
                scenario,
            )),
            _ => {}
        }
    }
    (plans, series)
}

/// Animations in groups whose frame buffers fit in GROUP_BYTES, one run of the simulation
/// per group (the time series ride along with the first).
fn passes(plans: &[AnimationPlan<'_>], series: &[SeriesJob<'_>]) -> Vec<std::ops::Range<usize>> {
    let mut passes = groups(plans, budgets().1);
    if passes.is_empty() && !series.is_empty() {
        passes.push(0..0);
    }
    passes
}

/// Renders every animation and time series of `context`'s scenario into its place in
/// `artifacts` (indexed like the scenario's outputs).
pub fn render_moving(
    context: &Context<'_>,
    artifacts: &mut [Option<Artifact>],
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(), RenderError> {
    let drawing = &context.drawing;
    let scenario = drawing.scenario;
    let (plans, mut series) = moving(drawing);
    for (pass, range) in passes(&plans, &series).into_iter().enumerate() {
        let mut animations = Vec::with_capacity(range.len());
        for plan in &plans[range] {
            let path = context.folder.join(&plan.output.file);
            let file = AtomicFile::create_inside(context.folder, &path)?;
            animations.push(AnimationJob::start(
                drawing,
                plan.clone(),
                Sink::File(file, path),
            )?);
        }
        let riding: &mut [SeriesJob<'_>] = if pass == 0 { &mut series } else { &mut [] };
        run(drawing, &plans, &mut animations, riding, progress)?;
        for job in animations {
            let index = job.index();
            let file = job.output().file.display().to_string();
            artifacts[index] = Some(
                job.finish(context, progress)
                    .map_err(|e| drawing.stopped(e, || format!("encoding {file}")))?,
            );
        }
    }
    for job in series {
        let title = job.output.title.as_deref().or(scenario.title.as_deref());
        let figure = drawing.figure(job.output, &Picture::Series(&job.data, job.panels, title))?;
        artifacts[job.index] = Some(context.write_figure(job.output, figure)?.artifact);
        progress(1);
    }
    Ok(())
}

impl Still for Series {
    fn prepare(
        &self,
        drawing: &Drawing<'_>,
        output: &Output,
        sheet: &Sheet,
        title: Option<String>,
    ) -> Result<Box<dyn still::Prepared>, RenderError> {
        Ok(Box::new(prepare_series(
            drawing, output, self, sheet, title,
        )?))
    }

    /// The time series drawn alone, sampled as [`render_moving`] samples it (every
    /// animation and time series asking), so that its bytes are those of the file
    /// `render_moving` writes.
    fn draw(&self, drawing: &Drawing<'_>, output: &Output) -> Result<Figure, RenderError> {
        series_figure(drawing, output)
    }
}

/// The time series `output` of `drawing`'s scenario drawn alone.
fn series_figure(drawing: &Drawing<'_>, output: &Output) -> Result<Figure, RenderError> {
    let (plans, mut series) = moving(drawing);
    run(drawing, &plans, &mut [], &mut series, &|_| {})?;
    let job = series
        .into_iter()
        .find(|job| std::ptr::eq(job.output, output))
        .ok_or_else(|| drawing.failure(output, "not a time series of its scenario"))?;
    let title = output
        .title
        .as_deref()
        .or(drawing.scenario.title.as_deref());
    drawing.figure(output, &Picture::Series(&job.data, job.panels, title))
}

/// Hands each frame of animation `output` of `drawing`'s scenario to `on_frame` in order,
/// as RGBA, sampled as [`render_moving`] samples it (so each equals the frame encoded in
/// its file); gives how many frames there were.
pub fn frames(
    drawing: &Drawing<'_>,
    output: &Output,
    on_frame: &mut dyn FnMut(&Rgba),
) -> Result<u64, RenderError> {
    let (plans, mut series) = moving(drawing);
    let Some(at) = plans
        .iter()
        .position(|plan| std::ptr::eq(plan.output, output))
    else {
        return Err(drawing.failure(output, "not an animation of its scenario"));
    };
    // The time series ride along with the first group, and ask for samples there.
    let first = passes(&plans, &series)
        .first()
        .is_some_and(|range| range.contains(&at));
    let riding: &mut [SeriesJob<'_>] = if first { &mut series } else { &mut [] };
    let job = AnimationJob::start(drawing, plans[at].clone(), Sink::Frames(on_frame))?;
    let mut animations = [job];
    run(drawing, &plans, &mut animations, riding, &|_| {})?;
    let [job] = animations;
    job.finish_frames(drawing, &|_| {})
}

/// A time series of `drawing`'s scenario collected for `sheet` (a panel of a composed
/// figure) by a run of its own, titled `title`: the shared runs of [`render_moving`] are
/// over by the time composed figures are drawn, and one more run of the simulation costs
/// far less than keeping every time series' samples at every panel's size.
fn prepare_series(
    drawing: &Drawing<'_>,
    output: &Output,
    Series {
        panels,
        joints,
        span,
    }: &Series,
    sheet: &Sheet,
    title: Option<String>,
) -> Result<super::series::Prepared, RenderError> {
    let scenario = drawing.scenario;
    let index = scenario
        .outputs
        .iter()
        .position(|o| std::ptr::eq(o, output))
        .unwrap_or(0);
    let job = SeriesJob::new(index, output, panels, joints, *span, scenario)
        .for_columns(sheet.pixels().0);
    let mut jobs = [job];
    run(drawing, &[], &mut [], &mut jobs, &|_| {})?;
    let [job] = jobs;
    Ok(super::series::Prepared {
        data: job.data,
        panels: panels.to_vec(),
        title,
    })
}

/// Runs the scenario and its variants once, handing every frame and every sample between
/// frames that some job asks for to the jobs, in time order.
///
/// Every animation's plan is asked how to sample, those with a job or not, so that each
/// group of jobs sees the very same samples. The clock is read on every frame.
fn run(
    drawing: &Drawing<'_>,
    plans: &[AnimationPlan<'_>],
    animations: &mut [AnimationJob<'_>],
    series: &mut [SeriesJob<'_>],
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(), RenderError> {
    let scenario = drawing.scenario;
    let names: Vec<String> = animations
        .iter()
        .map(|job| job.output().file.display().to_string())
        .chain(
            series
                .iter()
                .map(|job| job.output.file.display().to_string()),
        )
        .collect();
    let doing = |k: u64| {
        format!(
            "rendering {} (frame {k} of {})",
            names.join(", "),
            scenario.frame_clock().count
        )
    };
    let arm = &scenario.arm;
    let clock = scenario.frame_clock();
    let end = clock.end();
    let model = scenario.build_model();
    let y0 = scenario.initial_state();
    let cancel = drawing.cancel;
    let mut own = Trajectory::new(model.as_ref(), &scenario.solver, cancel, 0.0, &y0, end);
    let models = variant_models(scenario);
    let mut variant_runs: Vec<_> = models
        .iter()
        .zip(&scenario.variants)
        .map(|(model, variant)| {
            let y0 = scenario.initial_state_of(variant);
            (
                variant,
                Trajectory::new(model.as_ref(), &scenario.solver, cancel, 0.0, &y0, end),
            )
        })
        .collect();
    let mut variant_states = vec![Vec::new(); variant_runs.len()];
    let arm_length = 2 * scenario.joints.len();
    let mut previous = y0.clone();
    for k in 0..clock.count {
        drawing.check_time(|| doing(k))?;
        let t_k = clock.time(k);
        let between = if k == 0 {
            1
        } else {
            let dt = t_k - clock.time(k - 1);
            let state = &previous[..arm_length];
            plans
                .iter()
                .map(|plan| plan.samples_between(arm, state, dt))
                .chain(series.iter().map(|job| job.samples_between(clock.count)))
                .max()
                .unwrap_or(1)
        };
        for s in 1..=between {
            let (t, frame) = if s == between {
                (t_k, Some(k))
            } else {
                let t_previous = clock.time(k - 1);
                (
                    t_previous + (t_k - t_previous) * f64::from(s) / f64::from(between),
                    None,
                )
            };
            for ((variant, run), state) in variant_runs.iter_mut().zip(&mut variant_states) {
                let sampled = run.state_at(t).map_err(|reason| match reason {
                    SolverError::TimedOut { .. } => drawing.timed_out(doing(k)),
                    reason => variant_failure(scenario, variant, reason),
                })?;
                state.clear();
                state.extend_from_slice(sampled);
            }
            let full = own.state_at(t).map_err(|reason| {
                drawing.stopped(
                    RunError {
                        file: scenario.path.clone(),
                        reason: crate::simulate::explained(scenario, drawing.cancel, reason),
                    },
                    || doing(k),
                )
            })?;
            let sample = RunSample {
                t,
                state: &full[..arm_length],
                full,
                variants: &variant_states,
                frame,
            };
            for job in animations.iter_mut() {
                job.push(drawing, arm, &sample, progress)
                    .map_err(|e| drawing.stopped(e, || doing(k)))?;
            }
            // What the jobs hold after a batch is what they held while drawing it.
            #[cfg(test)]
            buffer_gauge::record(animations.iter().map(AnimationJob::buffers).sum());
            let last = frame == Some(clock.count - 1);
            for job in series.iter_mut() {
                job.push(arm, &sample, last);
            }
            if frame.is_some() {
                previous.copy_from_slice(full);
            }
        }
    }
    Ok(())
}

/// The most RGBA frame buffers animation jobs held at once on this thread, for tests.
#[cfg(test)]
pub mod buffer_gauge {
    use std::cell::Cell;

    thread_local! {
        static PEAK: Cell<usize> = const { Cell::new(0) };
    }

    pub fn record(live: usize) {
        PEAK.with(|peak| peak.set(peak.get().max(live)));
    }

    /// The peak since the last call.
    pub fn take() -> usize {
        PEAK.with(|peak| peak.replace(0))
    }
}
