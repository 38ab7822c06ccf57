//! Running a scenario: frames streamed to a consumer, and a summary of the run.

use serde::Serialize;

use crate::analysis::AveragingWindow;
use crate::analysis::rotation::{Rotation, steady_rotation};
use crate::arm::statics::Equilibrium;
use crate::ode::SolverError;
use crate::scenario::Scenario;
pub use crate::trajectory::RunError;
use crate::trajectory::Trajectory;

/// One sampled state: frame `index` at `t` = index / fps.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    pub index: u64,
    /// Simulated time, s.
    pub t: f64,
    /// [θ₁, θ₁', θ₂, θ₂', …], rad and rad/s.
    pub state: &'a [f64],
    /// The whole state: `state`, then the drives' entries (motor currents, integrals).
    pub full: &'a [f64],
}

/// What a run did and where it ended: the `--summary` JSON contract.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// The scenario file.
    pub scenario: String,
    pub title: Option<String>,
    pub model: &'static str,
    pub method: &'static str,
    /// Time of the last frame, where the run ends, s.
    pub(crate) end_time: f64,
    pub frames: u64,
    pub rhs_evaluations: u64,
    pub steps_accepted: u64,
    pub steps_rejected: u64,
    /// The averaging window of `terminal_velocity`, s.
    pub window: f64,
    pub joints: Vec<JointSummary>,
    pub energy: EnergySummary,
    /// θ*, where a one-joint arm under a constant torque can rest (τ = m g L cos θ*), with
    /// stability, lowest angle first; left out where that is not the question (two or more
    /// joints, a torque that is a formula of time or state, a motor or a controller: see
    /// [`Scenario::equilibria`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub equilibria: Option<Vec<Equilibrium>>,
}

#[derive(Debug, Clone, Serialize)]
pub struct JointSummary {
    /// Absolute angle at the end, rad.
    pub final_angle: f64,
    /// The joint's own angle at the end, θᵢ − θᵢ₋₁ (θ₁ for the first joint), rad.
    pub joint_angle: f64,
    /// Angular velocity at the end, rad/s.
    pub final_velocity: f64,
    /// (θ(T) − θ(T − window)) / window, rad/s.
    pub terminal_velocity: f64,
    /// The steady rotation the run ends in, exactly (one-joint arms whose drive does not
    /// depend on time, without stops); `null` otherwise.
    pub rotation: Option<Rotation>,
    /// How many times the joint hit its stops (either one); only for a joint with `limits`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impacts: Option<u64>,
}

/// Kinetic plus potential energy of the links (point masses and rods), J.
#[derive(Debug, Clone, Serialize)]
pub struct EnergySummary {
    pub initial: f64,
    #[serde(rename = "final")]
    pub last: f64,
}

/// Runs `scenario`, handing each frame to `on_frame` in order; `window` (s) is the averaging
/// window of the terminal velocity. Nothing is stored per frame. Stops with
/// `SolverError::TimedOut` once `cancel` says so.
pub fn simulate<E: From<RunError>>(
    scenario: &Scenario,
    window: f64,
    cancel: crate::deadline::Cancel,
    mut on_frame: impl FnMut(Frame<'_>) -> Result<(), E>,
) -> Result<Summary, E> {
    let model = scenario.build_model();
    let system = model.as_ref();
    let clock = scenario.frame_clock();
    let y0 = scenario.initial_state();
    let averaging = AveragingWindow::last(window, 0.0, clock.end());
    let mut trajectory = Trajectory::new(system, &scenario.solver, cancel, 0.0, &y0, clock.end());
    let fail = |reason| RunError {
        file: scenario.path.clone(),
        reason: explained(scenario, cancel, reason),
    };
    let mut window_start_angles: Option<Vec<f64>> = None;
    let arm_length = 2 * scenario.joints.len();
    let mut last_state = y0.clone();
    for index in 0..clock.count {
        let t = clock.time(index);
        if window_start_angles.is_none() && averaging.start <= t {
            let state = trajectory.state_at(averaging.start).map_err(fail)?;
            window_start_angles = Some(state[..arm_length].iter().step_by(2).copied().collect());
        }
        let state = trajectory.state_at(t).map_err(fail)?;
        on_frame(Frame {
            index,
            t,
            state: &state[..arm_length],
            full: state,
        })?;
        if index + 1 == clock.count {
            last_state.copy_from_slice(state);
        }
    }
    let start_angles = window_start_angles
        .unwrap_or_else(|| y0[..arm_length].iter().step_by(2).copied().collect());
    let stats = trajectory.stats();
    let stops = scenario.joints.iter().any(|j| j.stop.is_some());
    let arm = model.arm();
    Ok(Summary {
        scenario: scenario.path.display().to_string(),
        title: scenario.title.clone(),
        model: model.name(),
        method: scenario.solver.method.name(),
        end_time: clock.end(),
        frames: clock.count,
        rhs_evaluations: stats.rhs_evaluations,
        steps_accepted: stats.steps_accepted,
        steps_rejected: stats.steps_rejected,
        window: averaging.length(),
        joints: start_angles
            .iter()
            .enumerate()
            .map(|(i, &start)| JointSummary {
                final_angle: last_state[2 * i],
                joint_angle: if i == 0 {
                    last_state[0]
                } else {
                    last_state[2 * i] - last_state[2 * (i - 1)]
                },
                final_velocity: last_state[2 * i + 1],
                terminal_velocity: averaging.average_velocity(start, last_state[2 * i]),
                rotation: if stops {
                    None
                } else {
                    steady_rotation(system, &last_state, clock.end())
                },
                impacts: scenario.joints[i].stop.map(|_| {
                    let counts = trajectory.impact_counts();
                    counts.get(2 * i..2 * i + 2).map_or(0, |c| c.iter().sum())
                }),
            })
            .collect(),
        energy: EnergySummary {
            initial: arm.energy(&y0).total(),
            last: arm.energy(&last_state).total(),
        },
        equilibria: scenario.equilibria(),
    })
}

/// `reason` with its cause where it can be found: for a state that became non-finite, the
/// first of the joints' formulas (torque, motor voltage, controller target and rate) that
/// is NaN or infinite at the last finite state of the run, or just after it along the
/// motion (the formula went out of its domain: `sqrt(theta1)` as θ₁ passes 0), named with
/// its text and the values it read there. The run is taken again to that time with the
/// same steps (`cancel` bounds it), so the failing run itself pays nothing.
pub(crate) fn explained(
    scenario: &Scenario,
    cancel: crate::deadline::Cancel,
    reason: SolverError,
) -> SolverError {
    let SolverError::NonFinite { t } = reason else {
        return reason;
    };
    let model = scenario.build_model();
    let y0 = scenario.initial_state();
    let end = scenario.frame_clock().end();
    let mut run = Trajectory::new(model.as_ref(), &scenario.solver, cancel, 0.0, &y0, end);
    let Ok(state) = run.state_at(t) else {
        return reason;
    };
    match formula_cause(scenario, model.as_ref(), t, state) {
        Some(cause) => SolverError::NonFiniteCause { t, cause },
        None => reason,
    }
}

/// The formula of `scenario` that is not finite at (`t`, `state`) or at a probe a little
/// along the motion from there, said in one line.
fn formula_cause(
    scenario: &Scenario,
    model: &dyn crate::model::ArmModel,
    t: f64,
    state: &[f64],
) -> Option<String> {
    let joints = scenario.joints.len();
    let mut rate = vec![0.0; state.len()];
    model.rhs(t, state, &mut rate);
    let texts: Option<toml::Table> = scenario.text.parse().ok();
    let text_of = |i: usize, path: &[&str]| -> Option<String> {
        let mut value = texts.as_ref()?.get("joints")?.as_array()?.get(i)?;
        for key in path {
            value = value.as_table()?.get(*key)?;
        }
        value.as_str().map(str::to_owned)
    };
    // Along the motion by s seconds: s = 0, then from 1e-12 s up to 1 ms.
    let probes = std::iter::once(0.0).chain((0..=9).map(|k| 10f64.powi(k - 12)));
    for step in probes {
        let mut context = vec![t + step];
        for k in 0..2 * joints {
            let value = state[k] + step * rate[k];
            if !value.is_finite() {
                return None;
            }
            context.push(value);
        }
        for (i, joint) in scenario.joints.iter().enumerate() {
            let drive = &joint.drive;
            let controller = drive.controller.as_ref();
            let formulas = [
                ("torque", Some(&drive.torque), vec!["torque"]),
                (
                    "motor.voltage",
                    drive.motor.as_ref().map(|m| &m.voltage),
                    vec!["motor", "voltage"],
                ),
                (
                    "controller.target",
                    controller.map(|c| &c.target),
                    vec!["controller", "target"],
                ),
                (
                    "controller.target_rate",
                    controller.and_then(|c| c.target_rate.as_ref()),
                    vec!["controller", "target_rate"],
                ),
            ];
            for (field, formula, path) in formulas {
                let Some(formula) = formula else { continue };
                let value = formula.eval(&context);
                if value.is_finite() {
                    continue;
                }
                let text = text_of(i, &path)
                    .map(|text| format!(" = \"{}\"", crate::message::one_line(&text)))
                    .unwrap_or_default();
                let read: Vec<String> = formula
                    .variables()
                    .into_iter()
                    .map(|index| variable(index, context[index]))
                    .collect();
                let kind = if value.is_nan() { "NaN" } else { "infinite" };
                let when = if step == 0.0 { "there" } else { "just after" };
                let values = if read.is_empty() {
                    String::new()
                } else {
                    format!(", where {}", read.join(", "))
                };
                return Some(format!(
                    "joints[{i}].{field}{text} is {kind} {when}{values}"
                ));
            }
        }
    }
    None
}

/// Context variable `index` (t, θ₁, θ̇₁, …) with its `value` and unit, as formulas name it.
fn variable(index: usize, value: f64) -> String {
    let n = crate::numbers::significant;
    match index {
        0 => format!("t = {} s", n(value)),
        k if k % 2 == 1 => format!("theta{} = {} rad", k.div_ceil(2), n(value)),
        k => format!("omega{} = {} rad/s", k / 2, n(value)),
    }
}
