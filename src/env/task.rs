//! What an environment is made of: the arm (a scenario's), what the agent is rewarded for,
//! the control step and its substeps, the actions' bounds and the start's noise.

use std::path::Path;

use super::EnvError;
use crate::drive::Coordinates;
use crate::model::ArmModel;
use crate::scenario::Scenario;

/// What the agent is rewarded for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Goal {
    /// Bring the tip up above the base and hold it there.
    SwingUp,
    /// Bring the tip to a target drawn at random in the arm's reach each episode, within
    /// `tolerance` × the reach.
    Reach { tolerance: f64 },
}

/// How a [`Task`] is made from a scenario; every field has a default ([`Options::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    pub goal: Goal,
    /// The control step, s.
    pub dt: f64,
    /// RK4 steps per control step; `None`: enough for the arm ([`Task::substeps`]).
    pub substeps: Option<u32>,
    /// Each action's bound, per joint (N·m, or V at a motor); `None`: as the drives allow
    /// ([`Task::from_scenario`]).
    pub action_limits: Option<Vec<f64>>,
    /// The start: the scenario's joint coordinates and rates, each moved by a uniform draw
    /// in ±`angle_noise` (rad) and ±`rate_noise` (rad/s).
    pub angle_noise: f64,
    pub rate_noise: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            goal: Goal::SwingUp,
            dt: 0.05,
            substeps: None,
            action_limits: None,
            angle_noise: 0.0,
            rate_noise: 0.0,
        }
    }
}

/// An arm, what it is rewarded for and how it is stepped; shared by every environment made
/// from it.
pub struct Task {
    pub(super) scenario: Scenario,
    pub(super) model: Box<dyn ArmModel>,
    pub(super) goal: Goal,
    pub(super) dt: f64,
    pub(super) substeps: u32,
    pub(super) limits: Vec<f64>,
    pub(super) start: Vec<f64>,
    pub(super) angle_noise: f64,
    pub(super) rate_noise: f64,
    /// The target's distance from the base is drawn between these, m: 0.2 to 0.9 of the
    /// reach, and beyond what the tip cannot reach near the base.
    pub(super) target_radii: (f64, f64),
}

/// The scenario of `armsim/SwingUp-v0`.
pub const SWING_UP: &str = include_str!("swing_up.toml");
/// The scenario of `armsim/Reach-v0`.
pub const REACH: &str = include_str!("reach.toml");

impl Task {
    /// `armsim/SwingUp-v0`: a double pendulum (rigid model, 1 m and 1 kg a link) hanging at
    /// rest, start ±0.1 rad and ±0.1 rad/s, ±8 N·m a joint, dt 0.05 s in 5 substeps.
    pub fn swing_up() -> Task {
        let scenario = Scenario::parse(SWING_UP, Path::new("SwingUp-v0.toml"))
            .expect("the shipped swing-up scenario is valid");
        Task::from_scenario(
            scenario,
            Options {
                action_limits: Some(vec![8.0, 8.0]),
                angle_noise: 0.1,
                rate_noise: 0.1,
                ..Options::default()
            },
        )
        .expect("the shipped swing-up task is valid")
    }

    /// `armsim/Reach-v0`: two 0.5 m links in a horizontal plane (rigid model, no gravity),
    /// any pose at rest to start, ±1 N·m a joint, a target 5 % of the reach wide.
    pub fn reach() -> Task {
        let scenario = Scenario::parse(REACH, Path::new("Reach-v0.toml"))
            .expect("the shipped reach scenario is valid");
        Task::from_scenario(
            scenario,
            Options {
                goal: Goal::Reach { tolerance: 0.05 },
                action_limits: Some(vec![1.0, 1.0]),
                angle_noise: std::f64::consts::PI,
                ..Options::default()
            },
        )
        .expect("the shipped reach task is valid")
    }

    /// A task on the arm of `scenario`. Its joints' actions are bounded as their drives
    /// allow, unless `options.action_limits` says otherwise: a motor's `voltage_limit` (or,
    /// without one, its current limit times its resistance, or else 12 V), and at a torque
    /// joint the torque gravity puts on it with the arm stretched out level (at least
    /// 1 N·m). A scenario whose joints have controllers (the agent is the controller) or
    /// stops (a fixed-step integration cannot place their impacts) is refused.
    pub fn from_scenario(scenario: Scenario, options: Options) -> Result<Task, EnvError> {
        let n = scenario.joints.len();
        for (i, joint) in scenario.joints.iter().enumerate() {
            if joint.drive.controller.is_some() {
                return Err(EnvError::Invalid(format!(
                    "{}: joints[{i}].controller: an environment's agent is the controller; remove it",
                    scenario.path.display()
                )));
            }
            if joint.stop.is_some() {
                return Err(EnvError::Invalid(format!(
                    "{}: joints[{i}].limits: environments step with fixed RK4 steps, which cannot place a stop's impacts yet; remove the limits",
                    scenario.path.display()
                )));
            }
        }
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(EnvError::Invalid(format!(
                    "{name} must be a positive number (got {v})"
                )))
            }
        };
        positive("dt", options.dt)?;
        let substeps = options
            .substeps
            .unwrap_or_else(|| automatic_substeps(&scenario, options.dt));
        if substeps == 0 || substeps > MAX_SUBSTEPS {
            return Err(EnvError::Invalid(format!(
                "substeps must be 1 to {MAX_SUBSTEPS} (got {substeps})"
            )));
        }
        for (name, v) in [
            ("angle_noise", options.angle_noise),
            ("rate_noise", options.rate_noise),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(EnvError::Invalid(format!(
                    "{name} must be a number ≥ 0 (got {v})"
                )));
            }
        }
        if let Goal::Reach { tolerance } = options.goal {
            positive("tolerance", tolerance)?;
        }
        let limits = match options.action_limits {
            Some(limits) => {
                if limits.len() != n {
                    return Err(EnvError::Invalid(format!(
                        "action_limits has {} entries for {n} joints",
                        limits.len()
                    )));
                }
                for &limit in &limits {
                    positive("each action limit", limit)?;
                }
                limits
            }
            None => default_limits(&scenario),
        };
        let model = scenario.build_model();
        let reach = scenario.arm.reach();
        let longest = scenario
            .arm
            .links
            .iter()
            .map(|l| l.length)
            .fold(0.0, f64::max);
        let inner = (2.0 * longest - reach).max(0.0);
        Ok(Task {
            start: scenario.initial_state(),
            model,
            goal: options.goal,
            dt: options.dt,
            substeps,
            limits,
            angle_noise: options.angle_noise,
            rate_noise: options.rate_noise,
            target_radii: {
                // Within what the tip can reach (for one link, the circle it moves on).
                let near = (0.2 * reach).max(inner + 0.05 * reach).min(reach);
                (near, (0.9 * reach).max(near))
            },
            scenario,
        })
    }

    /// The scenario the arm comes from (its look is the frames').
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    pub fn goal(&self) -> Goal {
        self.goal
    }

    /// The control step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// RK4 steps per control step.
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    pub fn joint_count(&self) -> usize {
        self.scenario.joints.len()
    }

    /// Each action's bound, |uᵢ| ≤ Uᵢ (N·m, or V at a motor).
    pub fn action_limits(&self) -> &[f64] {
        &self.limits
    }

    /// Whether joint i's action is a motor voltage (else a torque).
    pub fn is_motor(&self, i: usize) -> bool {
        self.scenario.joints[i].drive.motor.is_some()
    }

    /// The length of an observation.
    pub fn observation_len(&self) -> usize {
        let n = self.joint_count();
        3 * n
            + match self.goal {
                Goal::SwingUp => 0,
                Goal::Reach { .. } => 4,
            }
    }

    pub(super) fn coordinates(&self) -> Coordinates {
        self.model.coordinates()
    }
}

/// The most RK4 steps a control step may take.
pub const MAX_SUBSTEPS: u32 = 10_000;

/// RK4 steps of at most 10 ms, and short enough for the arm's fastest decay: a motor's
/// electrical time constant L/R, and the damping of a joint by its motor's back EMF and its
/// viscous friction, (b + N² k_t k_e / R) / J with J the joint's own link and rotor (less
/// than the arm beyond it ever adds, so the bound is safe). RK4 is stable on a decay rate
/// λ while λ h < 2.78; the step is kept to λ h ≤ 1.
fn automatic_substeps(scenario: &Scenario, dt: f64) -> u32 {
    let mut fastest = 100.0; // 1/s: the 10 ms step
    for (joint, link) in scenario.joints.iter().zip(&scenario.arm.links) {
        let rotor = joint
            .drive
            .motor
            .as_ref()
            .map_or(0.0, |m| m.reflected_inertia());
        let inertia = link.pivot_inertia() + rotor;
        let mut damping = joint.damping.max(0.0);
        if let Some(motor) = &joint.drive.motor {
            if let Some(inductance) = motor.inductance.filter(|l| *l > 0.0) {
                fastest = f64::max(fastest, motor.resistance / inductance);
            } else {
                damping += motor.gear_ratio.powi(2) * motor.torque_constant * motor.back_emf
                    / motor.resistance;
            }
        }
        if inertia > 0.0 {
            fastest = f64::max(fastest, damping / inertia);
        }
        // The paper model's B is a rate already, 1/s.
        fastest = f64::max(fastest, joint.friction.max(0.0));
    }
    // Less a hair, so that 0.05 s at 100/s is 5 steps, not 6 by rounding.
    let steps = (dt * fastest * (1.0 - 1e-12)).ceil();
    if steps.is_finite() {
        steps.clamp(1.0, f64::from(MAX_SUBSTEPS)) as u32
    } else {
        MAX_SUBSTEPS
    }
}

/// The bounds a scenario's drives allow (see [`Task::from_scenario`]).
fn default_limits(scenario: &Scenario) -> Vec<f64> {
    let arm = &scenario.arm;
    // Stretched out level: every absolute angle 0.
    let level = vec![0.0; 2 * arm.joint_count()];
    let mut gravity = Vec::new();
    arm.gravity_torques(&level, &mut gravity);
    scenario
        .joints
        .iter()
        .zip(gravity)
        .map(|(joint, hold)| match &joint.drive.motor {
            Some(motor) => motor
                .voltage_limit
                .or(motor.current_limit.map(|i| i * motor.resistance))
                .unwrap_or(12.0),
            None => hold.abs().max(1.0),
        })
        .collect()
}
