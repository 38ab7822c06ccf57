//! Environments for learning to control an arm: a [`Task`] (an arm from a scenario, what
//! the agent is rewarded for, the control step), an [`Env`] stepping one arm under an
//! agent's actions, and a [`VecEnv`] stepping many at once over the cores. The Python
//! package's gymnasium environments are these, stepped here.
//!
//! # Stepping
//!
//! An action holds each joint's command for one control step of `dt` seconds (a zero-order
//! hold): the joint torque (N·m), or the motor voltage (V) where the joint has a motor,
//! clipped to the task's bounds. The arm moves through `substeps` classical RK4 steps of
//! dt / substeps (by default at most 10 ms, and shorter where a motor's current or a
//! strongly damped joint decays faster) ([`crate::ode::rk4_step`]) of the scenario's own model, drives and
//! friction ([`Drive::rhs_commanded`](crate::drive::Drive::rhs_commanded)). Nothing is
//! allocated per step.
//!
//! # Observations
//!
//! For an n-joint arm, `f32`: cos qᵢ and sin qᵢ of each joint coordinate (interleaved:
//! cos q₁, sin q₁, cos q₂, …), then each joint rate q̇ᵢ (rad/s); a reaching task adds the
//! target (x, y) and the tip's offset from it (x − x*, y − y*), m. The joint coordinate is
//! the angle a joint's encoder reads: for the rigid model the angle between a link and the
//! one before (q₁ = θ₁), for the paper model each link's absolute angle.
//!
//! # Rewards
//!
//! With uᵢ the command and Uᵢ its bound, effort = Σ (uᵢ/Uᵢ)² / n:
//!
//! * swing-up: r = y_tip / R − 0.1 effort − 0.001 Σ q̇ᵢ² / n, R the arm's reach: 1 per step
//!   with the tip straight up and still, −1 hanging. Never terminates.
//! * reach: r = −|p_tip − p*| / R − 0.1 effort; terminates when the tip is within
//!   `tolerance` × R of the target (5 % by default).
//!
//! # Seeding
//!
//! Each environment draws from its own SplitMix64 stream ([`Random`]): `reset(Some(s))`
//! starts it at s, `reset(None)` continues it, so a seeded episode is the same on every
//! machine. A [`VecEnv`] seeded with s seeds environment i with s + i, as gymnasium does.

mod random;
mod task;
mod vector;

use std::sync::Arc;

pub use random::Random;
pub use task::{Goal, MAX_SUBSTEPS, Options, REACH, SWING_UP, Task};
pub use vector::{Autoreset, Batch, VecEnv};

use crate::drive::Coordinates;
use crate::ode::{Rk4Stages, rk4_step};
use crate::scenario::ScenarioError;

/// Why a task could not be made or an environment could not go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvError {
    /// The scenario itself is wrong (as `armsim check` says it).
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// The scenario is fine, but not as an environment, or an option is out of range.
    #[error("{0}")]
    Invalid(String),
    /// The arm's state stopped being finite.
    #[error(
        "the state became non-finite at t = {t} s (step {step} of the episode); a shorter dt or more substeps may help"
    )]
    NonFinite { t: f64, step: u32 },
    /// A run that failed, said in full (one environment of a [`VecEnv`]).
    #[error("{0}")]
    Failed(String),
}

impl EnvError {
    /// The same error, naming environment `index` of a vector.
    pub(crate) fn in_environment(self, index: usize) -> EnvError {
        match self {
            EnvError::Invalid(message) => {
                EnvError::Invalid(format!("environment {index}: {message}"))
            }
            EnvError::Failed(message) => {
                EnvError::Failed(format!("environment {index}: {message}"))
            }
            error @ EnvError::NonFinite { .. } => {
                EnvError::Failed(format!("environment {index}: {error}"))
            }
            error @ EnvError::Scenario(_) => error,
        }
    }
}

/// What one step gave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    pub reward: f64,
    pub terminated: bool,
    pub truncated: bool,
}

/// Everything an [`Env`] of a given task holds between steps: with [`Env::restore`] an
/// environment continues exactly where the snapshot was taken (a copy, a pickle, a
/// planner's rollout).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub state: Vec<f64>,
    pub t: f64,
    pub steps: u32,
    pub target: (f64, f64),
    pub random: u64,
    pub input: Vec<f64>,
}

/// One arm under an agent.
#[derive(Clone)]
pub struct Env {
    task: Arc<Task>,
    /// The whole state: [θ₁, θ₁', …] and the drives' entries.
    y: Vec<f64>,
    t: f64,
    /// Steps since the last reset.
    steps: u32,
    /// Truncate after this many steps (`None`: never; gymnasium's `TimeLimit` may).
    max_steps: Option<u32>,
    /// The reaching target, m.
    target: (f64, f64),
    random: Random,
    /// The command held over the current step.
    input: Vec<f64>,
    stages: Rk4Stages,
}

impl Env {
    /// An environment of `task`, reset from an unpredictable seed (call [`Env::reset`] with
    /// a seed for a reproducible one), truncating after `max_steps` steps if given.
    pub fn new(task: Arc<Task>, max_steps: Option<u32>) -> Env {
        let n = task.joint_count();
        let mut env = Env {
            y: task.start.clone(),
            task,
            t: 0.0,
            steps: 0,
            max_steps,
            target: (0.0, 0.0),
            random: Random::unpredictable(),
            input: vec![0.0; n],
            stages: Rk4Stages::default(),
        };
        env.reset(None);
        env
    }

    pub fn task(&self) -> &Arc<Task> {
        &self.task
    }

    /// Starts an episode: from seed `seed`, or continuing this environment's stream.
    pub fn reset(&mut self, seed: Option<u64>) {
        if let Some(seed) = seed {
            self.random = Random::new(seed);
        }
        let task = &*self.task;
        let n = task.joint_count();
        let coordinates = task.coordinates();
        self.y.copy_from_slice(&task.start);
        // Noise on the joint coordinates, then back to absolute angles and rates.
        let mut previous = (0.0, 0.0);
        for i in 0..n {
            let q = coordinates.angle(&task.start, i) + task.angle_noise * self.random.signed();
            let q_dot = coordinates.rate(&task.start, i) + task.rate_noise * self.random.signed();
            let (theta, omega) = match coordinates {
                Coordinates::Absolute => (q, q_dot),
                Coordinates::Relative => (previous.0 + q, previous.1 + q_dot),
            };
            self.y[2 * i] = theta;
            self.y[2 * i + 1] = omega;
            previous = (theta, omega);
        }
        if let Goal::Reach { .. } = task.goal {
            let (inner, outer) = task.target_radii;
            // Uniform over the annulus's area.
            let r = (inner * inner + (outer * outer - inner * inner) * self.random.unit()).sqrt();
            let phi = std::f64::consts::PI * self.random.signed();
            self.target = (r * phi.cos(), r * phi.sin());
        }
        self.t = 0.0;
        self.steps = 0;
        self.input.fill(0.0);
    }

    /// Moves the arm one control step under `action` (one entry per joint, clipped to the
    /// task's bounds; a NaN is refused, as a policy gone wrong).
    pub fn step(&mut self, action: &[f32]) -> Result<Outcome, EnvError> {
        let task = &*self.task;
        if let Some(i) = action.iter().position(|a| a.is_nan()) {
            return Err(EnvError::Invalid(format!(
                "action[{i}] is NaN (step {} of the episode)",
                self.steps + 1
            )));
        }
        for ((input, &a), &limit) in self.input.iter_mut().zip(action).zip(&task.limits) {
            *input = f64::from(a).clamp(-limit, limit);
        }
        let h = task.dt / f64::from(task.substeps);
        let model = task.model.as_ref();
        let drive = model.drive();
        let input = &self.input;
        for k in 0..task.substeps {
            let t = self.t + f64::from(k) * h;
            rk4_step(
                |t, y, dy| drive.rhs_commanded(model, t, y, input, dy),
                t,
                h,
                &mut self.y,
                &mut self.stages,
            );
        }
        self.steps += 1;
        self.t = f64::from(self.steps) * task.dt;
        if self.y.iter().any(|v| !v.is_finite()) {
            return Err(EnvError::NonFinite {
                t: self.t,
                step: self.steps,
            });
        }
        let (reward, terminated) = self.reward();
        Ok(Outcome {
            reward,
            terminated,
            truncated: !terminated && self.max_steps.is_some_and(|m| self.steps >= m),
        })
    }

    fn reward(&self) -> (f64, bool) {
        let task = &*self.task;
        let n = task.joint_count();
        let effort = self
            .input
            .iter()
            .zip(&task.limits)
            .map(|(u, limit)| (u / limit).powi(2))
            .sum::<f64>()
            / n as f64;
        let reach = task.scenario.arm.reach();
        let tip = self.tip();
        match task.goal {
            Goal::SwingUp => {
                let coordinates = task.coordinates();
                let rates = (0..n)
                    .map(|i| coordinates.rate(&self.y, i).powi(2))
                    .sum::<f64>()
                    / n as f64;
                (tip.1 / reach - 0.1 * effort - 0.001 * rates, false)
            }
            Goal::Reach { tolerance } => {
                let distance = (tip.0 - self.target.0).hypot(tip.1 - self.target.1);
                (
                    -distance / reach - 0.1 * effort,
                    distance < tolerance * reach,
                )
            }
        }
    }

    /// Writes the observation ([module documentation](self)) into `out`
    /// ([`Task::observation_len`] long).
    pub fn observe(&self, out: &mut [f32]) {
        let task = &*self.task;
        let n = task.joint_count();
        let coordinates = task.coordinates();
        for i in 0..n {
            let (sin, cos) = coordinates.angle(&self.y, i).sin_cos();
            out[2 * i] = cos as f32;
            out[2 * i + 1] = sin as f32;
            out[2 * n + i] = coordinates.rate(&self.y, i) as f32;
        }
        if let Goal::Reach { .. } = task.goal {
            let tip = self.tip();
            let extra = &mut out[3 * n..3 * n + 4];
            extra[0] = self.target.0 as f32;
            extra[1] = self.target.1 as f32;
            extra[2] = (tip.0 - self.target.0) as f32;
            extra[3] = (tip.1 - self.target.1) as f32;
        }
    }

    /// The tip's position, m.
    pub fn tip(&self) -> (f64, f64) {
        self.task
            .scenario
            .arm
            .mass_positions(&self.y)
            .last()
            .unwrap_or((0.0, 0.0))
    }

    /// The whole state: [θ₁, θ₁', …] (absolute angles, rad and rad/s), then the drives'.
    pub fn state(&self) -> &[f64] {
        &self.y
    }

    /// Time since the reset, s.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Steps since the reset.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// The reaching target, m (the origin for other goals).
    pub fn target(&self) -> (f64, f64) {
        self.target
    }

    /// The commands held over the last step (N·m or V).
    pub fn input(&self) -> &[f64] {
        &self.input
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            state: self.y.clone(),
            t: self.t,
            steps: self.steps,
            target: self.target,
            random: self.random.state(),
            input: self.input.clone(),
        }
    }

    /// Continues from `snapshot` (one of an environment of the same task).
    pub fn restore(&mut self, snapshot: &Snapshot) -> Result<(), EnvError> {
        if snapshot.state.len() != self.y.len() || snapshot.input.len() != self.input.len() {
            return Err(EnvError::Invalid(format!(
                "a snapshot of {} state and {} input values does not fit this task's {} and {}",
                snapshot.state.len(),
                snapshot.input.len(),
                self.y.len(),
                self.input.len()
            )));
        }
        self.y.copy_from_slice(&snapshot.state);
        self.input.copy_from_slice(&snapshot.input);
        self.t = snapshot.t;
        self.steps = snapshot.steps;
        self.target = snapshot.target;
        self.random = Random::new(snapshot.random);
        Ok(())
    }
}

#[cfg(test)]
mod tests;
