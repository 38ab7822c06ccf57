//! One scenario's outputs: a single run of the simulation (and of its variants) sampled at
//! every frame and, where a trail or a time series asks, between frames by dense output,
//! feeding every animation and time series; then the stills.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::analysis::basins::{self, basin_map_counting};
use crate::analysis::phase::portrait_at;
use crate::analysis::separatrix::separatrices_until;
use crate::analysis::sweep::sweep_counting;
use crate::deadline::percent;
use crate::draw::arm::{self, ArmLayout, ArmPose};
use crate::draw::axes::LegendPlace;
use crate::draw::sweep::SweepLook;
use crate::model::{Arm, ArmModel};
use crate::ode::SolverError;
use crate::publish::output::{OutputError, remove_stale_parts, write_inside};
use crate::scenario::{OutputKind, Parameter, Phase, Scenario, Variant};
use crate::simulate::RunError;
use crate::trajectory::Trajectory;

use super::animation::{AnimationJob, AnimationPlan, budgets, groups};
use super::figure::Figure;
use super::series::SeriesJob;
use super::{Artifact, Context, RenderError};

/// One sampled instant of the run and its variants.
pub struct RunSample<'a> {
    /// Simulated time, s.
    pub t: f64,
    /// [θ₁, θ₁', …] of the scenario's own run.
    pub state: &'a [f64],
    /// Its whole state, the drives' entries included.
    pub full: &'a [f64],
    /// Each variant's whole state.
    pub variants: &'a [Vec<f64>],
    /// The frame index, for samples on a frame (`None` between frames).
    pub frame: Option<u64>,
}

/// Renders every output of `scenario` into `folder`; `progress` is told of each frame or
/// still done. `relative` is the folder's name in the manifest's paths.
pub fn render_scenario(
    scenario: &Scenario,
    folder: &std::path::Path,
    relative: &str,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<Artifact>, RenderError> {
    let mut artifacts: Vec<Option<Artifact>> = vec![None; scenario.outputs.len()];
    // CSV files written beside figures (basin maps' `data`).
    let mut data_artifacts = Vec::new();
    let context = Context {
        scenario,
        folder,
        relative,
        name: crate::publish::manifest::scenario_name(&scenario.path),
    };
    for output in &scenario.outputs {
        let path = folder.join(&output.file);
        // The folders first, none of them a link, so the clean-up stays inside.
        if let Some(parent) = path.parent() {
            crate::publish::confined::create_dirs(folder, parent).map_err(|reason| {
                OutputError {
                    path: parent.to_path_buf(),
                    reason,
                }
            })?;
        }
        remove_stale_parts(&path);
    }

    let mut plans = Vec::new();
    let mut series = Vec::new();
    for (i, output) in scenario.outputs.iter().enumerate() {
        match &output.kind {
            OutputKind::Animation(spec) => {
                plans.push(AnimationPlan::new(&context, i, output, spec))
            }
            OutputKind::TimeSeries {
                panels,
                joints,
                span,
            } => series.push(SeriesJob::new(i, output, panels, joints, *span, scenario)),
            _ => {}
        }
    }
    // Animations in groups whose frame buffers fit in GROUP_BYTES, one run of the
    // simulation per group (the time series ride along with the first).
    let mut passes = groups(&plans, budgets().1);
    if passes.is_empty() && !series.is_empty() {
        passes.push(0..0);
    }
    for (pass, range) in passes.into_iter().enumerate() {
        let mut animations = plans[range]
            .iter()
            .map(|plan| AnimationJob::start(&context, plan.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        let riding: &mut [SeriesJob<'_>] = if pass == 0 { &mut series } else { &mut [] };
        run(
            scenario,
            &context,
            &plans,
            &mut animations,
            riding,
            progress,
        )?;
        for job in animations {
            let index = job.index();
            let file = job.output().file.display().to_string();
            artifacts[index] = Some(
                job.finish(&context, progress)
                    .map_err(|e| context.stopped(e, || format!("encoding {file}")))?,
            );
        }
    }
    for job in series {
        let title = job.output.title.as_deref().or(scenario.title.as_deref());
        let figure = Figure::Series(&job.data, job.panels, title);
        artifacts[job.index] = Some(context.still(job.output, &figure)?);
        progress(1);
    }

    for (i, output) in scenario.outputs.iter().enumerate() {
        match &output.kind {
            OutputKind::Frame { t } => {
                let layout = ArmLayout::new(
                    output.size,
                    output.scale,
                    scenario.arm.reach(),
                    output.title.as_deref().or(scenario.title.as_deref()),
                );
                let model = scenario.build_model();
                let frame_doing = || format!("simulating the frame {}", output.file.display());
                let state = state_at(scenario, model.as_ref(), &scenario.initial_state(), *t)
                    .map_err(|reason| {
                        context.stopped(
                            RunError {
                                file: scenario.path.clone(),
                                reason,
                            },
                            frame_doing,
                        )
                    })?;
                let mut ghosts = Vec::new();
                for (model, variant) in variant_models(scenario).iter().zip(&scenario.variants) {
                    let ghost = state_at(
                        scenario,
                        model.as_ref(),
                        &scenario.initial_state_of(variant),
                        *t,
                    )
                    .map_err(|reason| match reason {
                        SolverError::TimedOut { .. } => context.timed_out(frame_doing()),
                        reason => variant_failure(scenario, variant, reason),
                    })?;
                    ghosts.push(arm_points(&scenario.arm, &ghost));
                }
                let points = arm_points(&scenario.arm, &state);
                let arm_state = &state[..2 * scenario.joints.len()];
                let caption = if output.caption {
                    arm::caption(*t, arm_state.iter().skip(1).step_by(2).copied())
                } else {
                    String::new()
                };
                let labels = ghost_labels(scenario);
                let figure = Figure::Arm {
                    layout: &layout,
                    title: output.title.as_deref().or(scenario.title.as_deref()),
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
            OutputKind::Basins(spec) => {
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
                let mut portrait =
                    portrait_at(scenario, &plane, (f64::from(width), f64::from(height)))
                        .map_err(|e| context.stopped(e, plane_doing))?;
                if spec.separatrices {
                    let model = scenario.build_model();
                    portrait.separatrices = separatrices_until(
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
                let figure = Figure::Basins(
                    &map,
                    &portrait,
                    output.title.as_deref().or(scenario.title.as_deref()),
                );
                artifacts[i] = Some(context.still(output, &figure)?);
                if let Some(data) = &spec.data {
                    let bytes = basins::csv(&map).into_bytes();
                    write_data(folder, data, &bytes)?;
                    data_artifacts.push(context.data_artifact(data, &bytes));
                }
                progress(1);
            }
            OutputKind::Sweep(spec) => {
                let done = AtomicU64::new(0);
                let steps = sweep_counting(scenario, spec, &done).map_err(|e| {
                    context.stopped(e, || {
                        format!(
                            "computing the sweep {} ({} of {} steps done)",
                            output.file.display(),
                            done.load(Ordering::Relaxed),
                            crate::analysis::sweep::step_count(spec)
                        )
                    })
                })?;
                let look = SweepLook {
                    title: output.title.as_deref().or(scenario.title.as_deref()),
                    legend: LegendPlace::Best,
                    parameter: format!("{} ({})", spec.parameter.path(), spec.parameter.unit()),
                    estimate_slope: paper_estimate(scenario, spec),
                };
                artifacts[i] = Some(context.still(output, &Figure::Sweep(&steps, look))?);
                if let Some(data) = &spec.data {
                    let bytes = crate::analysis::sweep::csv(&steps).into_bytes();
                    write_data(folder, data, &bytes)?;
                    data_artifacts.push(context.data_artifact(data, &bytes));
                }
                progress(1);
            }
            OutputKind::Phase(spec) => {
                let (width, height) = super::pixel_size(output);
                let portrait = portrait_at(scenario, spec, (f64::from(width), f64::from(height)))
                    .map_err(|e| {
                    context.stopped(e, || {
                        format!("computing the phase plane {}", output.file.display())
                    })
                })?;
                artifacts[i] = Some(context.still(
                    output,
                    &Figure::Phase(
                        &portrait,
                        output.title.as_deref().or(scenario.title.as_deref()),
                    ),
                )?);
                progress(1);
            }
            _ => {}
        }
    }
    Ok(artifacts
        .into_iter()
        .flatten()
        .chain(data_artifacts)
        .collect())
}

/// Runs the scenario and its variants once, handing every frame and every sample between
/// frames that some job asks for to the jobs, in time order.
///
/// Every animation's plan is asked how to sample, those with a job or not, so that each
/// group of jobs sees the very same samples. The clock is read on every frame.
fn run(
    scenario: &Scenario,
    context: &Context<'_>,
    plans: &[AnimationPlan<'_>],
    animations: &mut [AnimationJob<'_>],
    series: &mut [SeriesJob<'_>],
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(), RenderError> {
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
    let mut own = Trajectory::new(model.as_ref(), &scenario.solver, 0.0, &y0, end);
    let models = variant_models(scenario);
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
    let arm_length = 2 * scenario.joints.len();
    let mut previous = y0.clone();
    for k in 0..clock.count {
        context.check_time(|| doing(k))?;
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
                    SolverError::TimedOut { .. } => context.timed_out(doing(k)),
                    reason => variant_failure(scenario, variant, reason),
                })?;
                state.clear();
                state.extend_from_slice(sampled);
            }
            let full = own.state_at(t).map_err(|reason| {
                context.stopped(
                    RunError {
                        file: scenario.path.clone(),
                        reason,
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
                job.push(context, arm, &sample, progress)
                    .map_err(|e| context.stopped(e, || doing(k)))?;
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

/// Writes a data file beside a figure, making its folder (no link followed).
fn write_data(
    folder: &std::path::Path,
    file: &std::path::Path,
    bytes: &[u8],
) -> Result<(), RenderError> {
    write_inside(folder, &folder.join(file), bytes)?;
    Ok(())
}

/// The paper's terminal velocity τ/(B m L²) per unit torque, for a torque sweep of a
/// one-joint paper-model arm.
fn paper_estimate(scenario: &Scenario, spec: &crate::scenario::Sweep) -> Option<f64> {
    let one_joint_paper =
        scenario.joints.len() == 1 && scenario.model == crate::scenario::ModelKind::Paper;
    match spec.parameter {
        Parameter::Torque(0) if one_joint_paper && scenario.joints[0].friction > 0.0 => {
            let link = scenario.arm.links[0];
            Some(1.0 / (scenario.joints[0].friction * link.mass * link.length * link.length))
        }
        _ => None,
    }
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

/// Base and mass positions, m.
pub fn arm_points(arm: &Arm, state: &[f64]) -> Vec<(f64, f64)> {
    std::iter::once((0.0, 0.0))
        .chain(arm.mass_positions(state))
        .collect()
}

/// The equations of motion of each of the scenario's variants.
pub fn variant_models(scenario: &Scenario) -> Vec<Box<dyn ArmModel>> {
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

/// Names of the variants, drawn faint.
pub fn ghost_labels(scenario: &Scenario) -> Vec<String> {
    scenario.variants.iter().map(|v| v.label.clone()).collect()
}

/// Legend names of the scenario's own run and its variants.
pub fn run_labels(scenario: &Scenario) -> Vec<String> {
    let own = if scenario.variants.iter().all(|v| v.model == scenario.model) {
        "as given".to_string()
    } else {
        format!("{} model", scenario.model.name())
    };
    std::iter::once(own)
        .chain(scenario.variants.iter().map(|v| v.label.clone()))
        .collect()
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

#[cfg(test)]
mod tests {
    use super::super::animation::{BATCH, frame_bytes, test_budgets};
    use super::*;

    fn render_text(text: &str, folder: &std::path::Path) -> Vec<Artifact> {
        let scenario = Scenario::parse(text, std::path::Path::new("test.toml")).unwrap();
        render_scenario(&scenario, folder, "test", &|_| {}).unwrap()
    }

    fn animations(count: usize, side: u32, duration: f64) -> String {
        let mut text = format!(
            "duration = {duration}\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\ntorque = 10\n"
        );
        for i in 0..count {
            text.push_str(&format!(
                "[[outputs]]\nkind = \"animation\"\nfile = \"a{i}.gif\"\nsize = [{side}, {side}]\n"
            ));
        }
        text
    }

    #[test]
    fn frame_buffers_do_not_grow_with_frames() {
        let folder = tempfile::tempdir().unwrap();
        let mut peaks = Vec::new();
        for duration in [1.0, 10.0, 100.0] {
            buffer_gauge::take();
            render_text(&animations(1, 64, duration), folder.path());
            peaks.push(buffer_gauge::take());
        }
        // 11 frames and the background; 101 and 1001 frames hold the same 16 + 2.
        assert_eq!(peaks, [12, BATCH + 2, BATCH + 2]);
    }

    #[test]
    fn frame_buffers_do_not_grow_with_animations() {
        let folder = tempfile::tempdir().unwrap();
        // A batch of 16 frames of 256 × 256 px is 4 MiB; groups of 12 MiB hold two jobs.
        let group = 12 << 20;
        test_budgets::set(Some((64 << 20, group)));
        buffer_gauge::take();
        let artifacts = render_text(&animations(12, 256, 4.0), folder.path());
        test_budgets::set(None);
        assert_eq!(artifacts.len(), 12);
        let peak = buffer_gauge::take();
        assert!(peak * frame_bytes((256, 256)) <= group, "{peak} buffers");
        assert_eq!(peak, 2 * (BATCH + 2));
    }

    #[test]
    fn batches_and_groups_do_not_change_a_byte() {
        let text = "duration = 3\nfps = 20\ncompare = [\"paper\", \"rigid\"]\n\
            [[joints]]\nlength = 1\nmass = 1\nfriction = 0.3\ntorque = 2\nangle = 1\n\
            [[joints]]\nlength = 0.7\nmass = 0.5\nfriction = 0.1\ntorque = 0\n\
            [[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [200, 160]\n\
            [[outputs]]\nkind = \"animation\"\nfile = \"b.gif\"\nsize = [120, 120]\nscale = 2\nevery = 3\ntrail = false\n\
            [[outputs]]\nkind = \"timeseries\"\nfile = \"s.svg\"\n\
            [[outputs]]\nkind = \"animation\"\nfile = \"c.gif\"\nsize = [90, 100]\ncaption = false\n";
        let (one, two) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let usual = render_text(text, one.path());
        // One frame per batch, one animation per run of the simulation.
        test_budgets::set(Some((1, 1)));
        let small = render_text(text, two.path());
        test_budgets::set(None);
        assert_eq!(usual, small);
        for file in ["a.gif", "b.gif", "c.gif", "s.svg"] {
            let read = |dir: &tempfile::TempDir| std::fs::read(dir.path().join(file)).unwrap();
            assert!(read(&one) == read(&two), "{file}");
        }
    }
}
