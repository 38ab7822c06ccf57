//! Bifurcation diagrams by continuation: a parameter stepped from one end to the other,
//! each step running the scenario's duration from where the previous step ended, and the
//! joint's terminal velocity (θ(T) − θ(T − window)) / window read off each run. Up then
//! down shows hysteresis: Figures 3–5's arm stays at rest up to τ = m g L, and keeps
//! rotating down to the homoclinic torque (≈ 0.797 N·m).

use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;

use crate::deadline::Cancel;
use crate::ode::SolverError;
use crate::scenario::{Direction, Scenario, Start, Sweep};
use crate::trajectory::RunError;
use crate::trajectory::Trajectory;

/// One step of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Whether the step belongs to the upward pass.
    pub up: bool,
    /// The parameter's value.
    pub value: f64,
    /// (θ(T) − θ(T − window)) / window over this step's run, rad/s.
    pub terminal_velocity: f64,
    /// The joint's state at the end of the step, rad and rad/s.
    pub final_angle: f64,
    pub final_velocity: f64,
}

/// Every step of `spec` in run order: up (from the scenario's initial state, or at rest in
/// the stable equilibrium of the first value for `start = "rest"`), down (the same, or from
/// where up ended for `both`). `Err(TimedOut)` once `cancel` says so.
pub fn sweep(scenario: &Scenario, spec: &Sweep, cancel: Cancel) -> Result<Vec<Step>, RunError> {
    sweep_counting(scenario, spec, cancel, &AtomicU64::new(0))
}

/// The number of steps (runs) of `spec`.
pub(crate) fn step_count(spec: &Sweep) -> u64 {
    let passes = if spec.direction == Direction::Both {
        2
    } else {
        1
    };
    spec.steps * passes
}

/// [`sweep`], counting the steps done in `done` (for a message when the time limit runs
/// out: the clock is read before each step, and by each step's run every few steps).
pub(crate) fn sweep_counting(
    scenario: &Scenario,
    spec: &Sweep,
    cancel: Cancel,
    done: &AtomicU64,
) -> Result<Vec<Step>, RunError> {
    let count = spec.steps as usize;
    let (from, to) = spec.values;
    let value = |k: usize| from + (to - from) * k as f64 / (count - 1) as f64;
    let runs: Vec<(bool, Vec<f64>)> = match spec.direction {
        Direction::Up => vec![(true, (0..count).map(value).collect())],
        Direction::Down => vec![(false, (0..count).rev().map(value).collect())],
        Direction::Both => vec![
            (true, (0..count).map(value).collect()),
            (false, (0..count).rev().map(value).collect()),
        ],
    };
    let duration = scenario.frame_clock().end();
    let mut state = scenario.initial_state();
    let mut steps = Vec::with_capacity(count * runs.len());
    for (up, values) in runs {
        if up || spec.direction == Direction::Down {
            state = pass_start(scenario, spec, values[0]);
        }
        for value in values {
            cancel.check().map_err(|_| RunError {
                file: scenario.path.clone(),
                reason: SolverError::TimedOut { t: 0.0 },
            })?;
            let stepped = scenario.with_parameter(spec.parameter, value);
            let model = stepped.build_model();
            let mut run = Trajectory::new(
                model.as_ref(),
                &stepped.solver,
                cancel,
                0.0,
                &state,
                duration,
            );
            let fail = |reason| RunError {
                file: scenario.path.clone(),
                reason,
            };
            let j = spec.joint;
            let before = run.state_at(duration - spec.window).map_err(fail)?[2 * j];
            let end = run.state_at(duration).map_err(fail)?.to_vec();
            steps.push(Step {
                up,
                value,
                terminal_velocity: (end[2 * j] - before) / spec.window,
                final_angle: end[2 * j],
                final_velocity: end[2 * j + 1],
            });
            state = end;
            done.fetch_add(1, Ordering::Relaxed);
        }
    }
    Ok(steps)
}

/// The state a pass whose first value is `first` starts from: the scenario's, or for
/// `start = "rest"` the same with the joint at rest in its stable equilibrium at `first`
/// (the scenario check has made sure there is one; were there none, the scenario's angle).
fn pass_start(scenario: &Scenario, spec: &Sweep, first: f64) -> Vec<f64> {
    let mut state = scenario.initial_state();
    if spec.start == Start::Rest {
        let stepped = scenario.with_parameter(spec.parameter, first);
        let rest = stepped
            .equilibria()
            .and_then(|found| found.into_iter().find(|e| e.stable));
        if let Some(rest) = rest {
            state[0] = rest.angle;
            state[1] = 0.0;
        }
    }
    state
}

/// The CSV of a sweep: `direction,value,terminal_velocity,final_angle,final_velocity`,
/// rows in run order.
pub fn csv(steps: &[Step]) -> String {
    let mut text = String::from("direction,value,terminal_velocity,final_angle,final_velocity\n");
    for step in steps {
        text.push_str(&format!(
            "{},{},{},{},{}\n",
            if step.up { "up" } else { "down" },
            step.value,
            step.terminal_velocity,
            step.final_angle,
            step.final_velocity
        ));
    }
    text
}

/// Where a pass jumps: two consecutive steps of one pass whose settled states are of
/// different kinds, or far apart. Each step's settled state is its terminal velocity v;
/// the kinds are at rest (|v| < 0.01 rad/s) and turning (|v| > 0.1 rad/s), with a gap
/// between so that a slow creep is neither. A jump is
///
/// - a change of kind, at rest ↔ turning (the saddle-node going up, where the well that
///   held the arm vanishes; the homoclinic torque going down, where the rotation ends), or
/// - a change of v between the two steps of more than a quarter of the whole diagram's
///   range (and more than 0.5 rad/s): a jump from one rotation to another, far larger than
///   the change from step to step along a branch, which for a smooth branch shrinks with
///   the step.
///
/// The jump happened somewhere between the two steps' parameter values: it is bracketed
/// to the step, no finer.
pub fn jumps(steps: &[Step]) -> Vec<(Step, Step)> {
    let (low, high) = steps
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
            (a.min(s.terminal_velocity), b.max(s.terminal_velocity))
        });
    let threshold = (0.25 * (high - low)).max(0.5);
    let resting = |s: &Step| s.terminal_velocity.abs() < 0.01;
    let turning = |s: &Step| s.terminal_velocity.abs() > 0.1;
    steps
        .windows(2)
        .filter(|w| w[0].up == w[1].up)
        .filter(|w| {
            (resting(&w[0]) && turning(&w[1]))
                || (turning(&w[0]) && resting(&w[1]))
                || (w[1].terminal_velocity - w[0].terminal_velocity).abs() > threshold
        })
        .map(|w| (w[0], w[1]))
        .collect()
}

/// One jump of a sweep's settled branch, as the JSON beside its CSV and the figure's
/// legend give it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Jump {
    /// The pass, "up" or "down".
    pub direction: &'static str,
    /// The two consecutive parameter values between which it jumps, lower first, in the
    /// parameter's unit.
    pub bracket: [f64; 2],
    /// The settled terminal velocity it jumps from (the earlier step in run order), rad/s.
    pub from: f64,
    /// The settled terminal velocity it jumps to, rad/s.
    pub to: f64,
}

/// The jumps of `steps` (see [`jumps`]) in run order.
pub(crate) fn jump_list(steps: &[Step]) -> Vec<Jump> {
    jumps(steps)
        .into_iter()
        .map(|(a, b)| Jump {
            direction: if a.up { "up" } else { "down" },
            bracket: [a.value.min(b.value), a.value.max(b.value)],
            from: a.terminal_velocity,
            to: b.terminal_velocity,
        })
        .collect()
}

/// The JSON of a sweep's jumps: what was swept (`parameter`, `unit`, `step`, the spacing
/// of its values) and `jumps`, each `{direction, bracket, from, to}` (see [`Jump`]).
pub(crate) fn jumps_json(spec: &Sweep, steps: &[Step]) -> String {
    #[derive(Serialize)]
    struct Jumps<'a> {
        parameter: String,
        unit: &'a str,
        /// The spacing of the parameter's values, in its unit.
        step: f64,
        /// What `from` and `to` are.
        settled: &'a str,
        jumps: Vec<Jump>,
    }
    let (from, to) = spec.values;
    let jumps = Jumps {
        parameter: spec.parameter.path(),
        unit: spec.parameter.unit(),
        step: (to - from).abs() / (spec.steps - 1) as f64,
        settled: "terminal_velocity (rad/s)",
        jumps: jump_list(steps),
    };
    let mut text = serde_json::to_string_pretty(&jumps).unwrap_or_default();
    text.push('\n');
    text
}
