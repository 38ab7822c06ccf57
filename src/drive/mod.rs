//! What turns each joint and what resists it besides the model's own viscous term: an
//! applied torque formula, a DC motor, a PD/PID controller, and Coulomb, static and quadratic
//! friction. Both models share this: a model only turns net joint torques into accelerations
//! ([`Dynamics`]); [`Drive::rhs`] computes those torques from the state and time first.
//!
//! # State
//!
//! A drive may add state after the arm's: y = [θ₁, θ₁', …, θₙ, θₙ', extra…], one entry per
//! inductive motor (its current, A) and one per PID controller (its error integral, rad·s),
//! in joint order. The arm's part is unchanged, so everything reading [θ, θ'] still does.
//!
//! # Formulas
//!
//! Torque, voltage and target formulas read `t` (s), `theta1` … `thetaN` (absolute angles,
//! rad) and `omega1` … `omegaN` (rad/s): their context is [t, y₀, …, y₂ₙ₋₁].

mod controller;
mod friction;
mod motor;

use std::cell::RefCell;

pub use controller::{Controller, ControllerOutput};
pub use friction::{DEFAULT_STICK_VELOCITY, DEFAULT_STRIBECK_VELOCITY, Friction, STICK_TIME};
pub use motor::{Motor, MotorOutput};

use crate::arm::Arm;
use crate::expr::Expression;

/// The coordinate a model's joint turns: what its motor drives, its controller measures and
/// its friction resists.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coordinates {
    /// qᵢ = θᵢ: the paper model, where joint i is a one-joint problem in its own angle.
    Absolute,
    /// qᵢ = θᵢ − θᵢ₋₁ (q₁ = θ₁): the rigid model, the angle between a link and the one before.
    Relative,
}

impl Coordinates {
    /// qᵢ, rad, from the state y = [θ₁, θ₁', …].
    #[inline]
    pub fn angle(self, y: &[f64], i: usize) -> f64 {
        self.difference(y, 2 * i, 2)
    }

    /// q̇ᵢ, rad/s, from the state y = [θ₁, θ₁', …].
    #[inline]
    pub fn rate(self, y: &[f64], i: usize) -> f64 {
        self.difference(y, 2 * i + 1, 2)
    }

    /// q̈ᵢ, rad/s², from a state derivative dy = [θ₁', θ₁'', …].
    #[inline]
    pub fn acceleration(self, dy: &[f64], i: usize) -> f64 {
        self.rate(dy, i)
    }

    /// Joint value i from absolute values [v₁, v₂, …] (one per joint, e.g. θ̈).
    #[inline]
    pub fn of(self, values: &[f64], i: usize) -> f64 {
        self.difference(values, i, 1)
    }

    #[inline]
    fn difference(self, values: &[f64], index: usize, stride: usize) -> f64 {
        match self {
            Coordinates::Absolute => values[index],
            Coordinates::Relative if index >= stride => values[index] - values[index - stride],
            Coordinates::Relative => values[index],
        }
    }
}

/// A model's equations of motion for given net joint torques.
pub trait Dynamics {
    fn arm(&self) -> &Arm;
    fn coordinates(&self) -> Coordinates;
    /// Writes dy[..2n] = [θ₁', θ₁'', …] for the net joint torques `torques` (N·m, one per
    /// joint), the model's own viscous friction and the motors' rotor inertia included.
    fn accelerations(&self, y: &[f64], torques: &[f64], dy: &mut [f64]);
    /// Writes out[..n] = θ'' (absolute, rad/s²) caused by 1 N·m at joint `j` alone with the
    /// arm at rest without gravity: column j of the inverse mass matrix.
    fn response(&self, y: &[f64], j: usize, out: &mut [f64]);
}

/// What drives one joint. The torques of the formula, the motor and the controller add up;
/// a controller with a motor commands the motor's voltage instead (a servo).
#[derive(Debug, Clone)]
pub struct JointDrive {
    /// An applied torque, N·m (a load or disturbance when there is also a motor or controller).
    pub torque: Expression,
    pub motor: Option<Motor>,
    pub controller: Option<Controller>,
    pub friction: Friction,
}

impl JointDrive {
    /// Only the applied torque `torque`.
    pub fn torque(torque: Expression) -> Self {
        Self {
            torque,
            motor: None,
            controller: None,
            friction: Friction::default(),
        }
    }
}

impl JointDrive {
    /// Whether what the drive does depends on time itself (a formula of `t`), not only on
    /// the state.
    pub(crate) fn reads_time(&self) -> bool {
        self.torque.reads_time()
            || self.motor.as_ref().is_some_and(|m| m.voltage.reads_time())
            || self.controller.as_ref().is_some_and(|c| {
                c.target.reads_time() || c.target_rate.as_ref().is_some_and(|r| r.reads_time())
            })
    }

    /// Whether the drive has state of its own beside the arm's (an inductive motor's
    /// current, a controller's error integral).
    pub(crate) fn has_state(&self) -> bool {
        self.motor.as_ref().is_some_and(|m| m.inductance.is_some())
            || self.controller.as_ref().is_some_and(|c| c.integrates())
    }
}

/// What a joint's actuators read: the joint coordinate and the drive's own state.
#[derive(Debug, Clone, Copy)]
struct JointState {
    /// q, rad.
    angle: f64,
    /// q̇, rad/s.
    rate: f64,
    /// The controller's error integral, rad·s (zero without one).
    integral: f64,
    /// The motor current, A, when the motor has inductance.
    current: Option<f64>,
}

/// What a joint's actuators do: torque and the rates of the drive's state.
#[derive(Debug, Clone, Copy, Default)]
struct Actuation {
    /// Formula, motor and controller torque together, N·m.
    torque: f64,
    /// Motor current and voltage, A and V (zero without a motor).
    current: f64,
    voltage: f64,
    /// d/dt of the error integral and of the current.
    integral_rate: f64,
    current_rate: f64,
}

impl JointDrive {
    /// The actuators at `state`, with `gravity` the model's gravity torque at the joint (N·m,
    /// used when the controller compensates it). A controller alone adds a torque; with a
    /// motor it commands the motor's voltage (a servo).
    ///
    /// `input`, when given, is an outside command (a learning agent's action): the motor's
    /// voltage (V) where the joint has a motor, whose `torque` formula stays a load, and the
    /// joint's torque (N·m) in place of the formula otherwise; the controller is not used.
    #[inline]
    fn actuate(
        &self,
        context: &[f64],
        state: JointState,
        gravity: f64,
        input: Option<f64>,
    ) -> Actuation {
        let torque = match (input, &self.motor) {
            (Some(input), None) => input,
            _ => self.torque.eval(context),
        };
        let mut actuation = Actuation {
            torque,
            ..Actuation::default()
        };
        let measured = (state.angle, state.rate, state.integral);
        let mut command = input.filter(|_| self.motor.is_some());
        if let Some(controller) = self.controller.as_ref().filter(|_| input.is_none()) {
            let output = match &self.motor {
                Some(motor) => controller.output(
                    context,
                    measured,
                    gravity / motor.torque_per_volt(),
                    motor.voltage_limit,
                ),
                None => controller.output(context, measured, gravity, controller.torque_limit),
            };
            actuation.integral_rate = output.integral_rate;
            match self.motor {
                Some(_) => command = Some(output.torque),
                None => actuation.torque += output.torque,
            }
        }
        if let Some(motor) = &self.motor {
            let output = motor.output(context, state.rate, state.current, command);
            actuation.torque += output.torque;
            actuation.current = output.current;
            actuation.voltage = output.voltage;
            actuation.current_rate = output.current_rate;
        }
        actuation
    }
}

/// What one joint's drive does at an instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Signals {
    /// Actuator torque: the formula's, the motor's N k_t i and the controller's, N·m.
    pub torque: f64,
    /// Friction torque besides the model's viscous term (Coulomb, static, drag), N·m.
    pub friction: f64,
    /// Motor current, A (zero without a motor).
    pub current: f64,
    /// Motor terminal voltage after its limit, V (zero without a motor).
    pub voltage: f64,
}

/// The drives of all joints and where their state lives.
#[derive(Debug, Clone)]
pub struct Drive {
    joints: Vec<JointDrive>,
    /// Per joint, the index in y of its motor current (inductive motors only).
    current_index: Vec<Option<usize>>,
    /// Per joint, the index in y of its controller's error integral (PID only).
    integral_index: Vec<Option<usize>>,
    dimension: usize,
    /// Only applied torques of t: the fast path.
    plain: bool,
    /// Only constant applied torques: these, N·m.
    constants: Option<Vec<f64>>,
    /// Some formula reads the state.
    reads_state: bool,
    /// Some controller compensates gravity.
    gravity: bool,
    /// No motor, controller or friction beyond viscous: commanded joint torques are the net
    /// torques ([`Self::rhs_commanded`]).
    torques_only: bool,
}

/// Scratch of the right-hand side, reused across calls.
#[derive(Default)]
struct Work {
    context: Vec<f64>,
    torques: Vec<f64>,
    gravity: Vec<f64>,
    stuck: Vec<usize>,
    limits: Vec<f64>,
    held: Vec<f64>,
    column: Vec<f64>,
}

thread_local! {
    static WORK: RefCell<Work> = RefCell::new(Work::default());
}

/// Applied torques of t on arms up to this long use a stack buffer.
const STACK_JOINTS: usize = 16;

impl Drive {
    pub fn new(joints: Vec<JointDrive>) -> Self {
        let n = joints.len();
        let mut next = 2 * n;
        let mut slot = |used: bool| {
            used.then(|| {
                next += 1;
                next - 1
            })
        };
        let current_index: Vec<Option<usize>> = joints
            .iter()
            .map(|j| slot(j.motor.as_ref().is_some_and(|m| m.inductance.is_some())))
            .collect();
        let integral_index: Vec<Option<usize>> = joints
            .iter()
            .map(|j| slot(j.controller.as_ref().is_some_and(Controller::integrates)))
            .collect();
        let reads_state = joints.iter().any(|j| {
            j.torque.reads_beyond_time()
                || j.motor
                    .as_ref()
                    .is_some_and(|m| m.voltage.reads_beyond_time())
                || j.controller.as_ref().is_some_and(|c| {
                    c.target.reads_beyond_time()
                        || c.target_rate
                            .as_ref()
                            .is_some_and(Expression::reads_beyond_time)
                })
        });
        let torques_only = joints
            .iter()
            .all(|j| j.motor.is_none() && j.controller.is_none() && j.friction.is_viscous_only());
        let plain = !reads_state && torques_only;
        let constants = if plain {
            joints.iter().map(|j| j.torque.as_constant()).collect()
        } else {
            None
        };
        Self {
            constants,
            gravity: joints.iter().any(|j| {
                j.controller
                    .as_ref()
                    .is_some_and(|c| c.gravity_compensation)
            }),
            joints,
            current_index,
            integral_index,
            dimension: next,
            plain,
            reads_state,
            torques_only,
        }
    }

    /// Applied torques only.
    pub(crate) fn from_torques(torques: Vec<Expression>) -> Self {
        Self::new(torques.into_iter().map(JointDrive::torque).collect())
    }

    pub fn joints(&self) -> &[JointDrive] {
        &self.joints
    }

    /// The length of the state: 2n plus the drive's own entries.
    pub(crate) fn dimension(&self) -> usize {
        self.dimension
    }

    /// N² J_m of each joint's motor, kg·m² (zero without one).
    pub(crate) fn reflected_inertia(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| j.motor.as_ref().map_or(0.0, Motor::reflected_inertia))
            .collect()
    }

    /// The state derivative of `model` driven by these drives.
    pub fn rhs<D: Dynamics + ?Sized>(&self, model: &D, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.joints.len();
        if let Some(torques) = &self.constants {
            model.accelerations(y, torques, dy);
            return;
        }
        if self.plain && n <= STACK_JOINTS {
            let mut torques = [0.0; STACK_JOINTS];
            let context = [t];
            for (torque, joint) in torques.iter_mut().zip(&self.joints) {
                *torque = joint.torque.eval(&context);
            }
            model.accelerations(y, &torques[..n], dy);
            return;
        }
        WORK.with(|work| match work.try_borrow_mut() {
            Ok(mut work) => self.evaluate(model, (t, y, None), dy, &mut work, None),
            Err(_) => self.evaluate(model, (t, y, None), dy, &mut Work::default(), None),
        });
    }

    /// The state derivative of `model` with each joint commanded from outside: `inputs` (one
    /// per joint) are motor voltages (V) at joints with a motor and joint torques (N·m) in
    /// place of the `torque` formula elsewhere; controllers are not used. Friction, motor
    /// dynamics and the loads of motor joints' formulas act as in [`Self::rhs`]. This is how
    /// an environment's action drives the arm ([`crate::env`]).
    pub fn rhs_commanded<D: Dynamics + ?Sized>(
        &self,
        model: &D,
        t: f64,
        y: &[f64],
        inputs: &[f64],
        dy: &mut [f64],
    ) {
        debug_assert_eq!(inputs.len(), self.joints.len());
        if self.torques_only {
            model.accelerations(y, inputs, dy);
            return;
        }
        WORK.with(|work| match work.try_borrow_mut() {
            Ok(mut work) => self.evaluate(model, (t, y, Some(inputs)), dy, &mut work, None),
            Err(_) => self.evaluate(model, (t, y, Some(inputs)), dy, &mut Work::default(), None),
        });
    }

    /// What each joint's drive does in state `y` at `t`.
    pub fn signals<D: Dynamics + ?Sized>(&self, model: &D, t: f64, y: &[f64]) -> Vec<Signals> {
        let mut signals = vec![Signals::default(); self.joints.len()];
        let mut dy = vec![0.0; self.dimension];
        self.evaluate(
            model,
            (t, y, None),
            &mut dy,
            &mut Work::default(),
            Some(&mut signals),
        );
        signals
    }

    /// The state derivative at (t, y), the joints commanded by `inputs` if given
    /// ([`Self::rhs_commanded`]), with each joint's signals written if asked for.
    fn evaluate<D: Dynamics + ?Sized>(
        &self,
        model: &D,
        (t, y, inputs): (f64, &[f64], Option<&[f64]>),
        dy: &mut [f64],
        work: &mut Work,
        mut signals: Option<&mut [Signals]>,
    ) {
        let n = self.joints.len();
        let coordinates = model.coordinates();
        work.context.clear();
        work.context.push(t);
        if self.reads_state {
            work.context.extend_from_slice(&y[..2 * n]);
        }
        if self.gravity {
            model.arm().gravity_torques(y, &mut work.gravity);
        }
        work.torques.clear();
        work.stuck.clear();
        work.limits.clear();
        let context = &work.context;
        for (i, joint) in self.joints.iter().enumerate() {
            let rate = coordinates.rate(y, i);
            let gravity = if self.gravity { work.gravity[i] } else { 0.0 };
            let measured = JointState {
                angle: coordinates.angle(y, i),
                rate,
                integral: self.integral_index[i].map_or(0.0, |k| y[k]),
                current: self.current_index[i].map(|k| y[k]),
            };
            let actuation = joint.actuate(context, measured, gravity, inputs.map(|u| u[i]));
            if let Some(k) = self.integral_index[i] {
                dy[k] = actuation.integral_rate;
            }
            if let Some(k) = self.current_index[i] {
                dy[k] = actuation.current_rate;
            }
            let actuator = actuation.torque;
            let friction = match joint.friction.sliding(rate) {
                Some(friction) => friction,
                None => {
                    work.stuck.push(i);
                    work.limits.push(joint.friction.breakaway);
                    0.0
                }
            };
            work.torques.push(actuator + friction);
            if let Some(signals) = signals.as_deref_mut() {
                signals[i] = Signals {
                    torque: actuator,
                    friction,
                    current: actuation.current,
                    voltage: actuation.voltage,
                };
            }
        }
        model.accelerations(y, &work.torques, dy);
        if !work.stuck.is_empty() {
            friction::hold(
                model,
                y,
                friction::Stuck {
                    joints: &work.stuck,
                    limits: &work.limits,
                },
                &mut work.torques,
                dy,
                (&mut work.held, &mut work.column),
            );
            if let Some(signals) = signals {
                for (&j, &h) in work.stuck.iter().zip(&work.held) {
                    signals[j].friction = h;
                }
            }
        }
    }
}
