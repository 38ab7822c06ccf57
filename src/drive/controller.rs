//! A PD or PID position controller at one joint, acting on the joint coordinate q of the
//! model (see [`Coordinates`](super::Coordinates)):
//!
//!   u = k_p e + k_i ∫e dt + k_d (ṙ − q̇) [+ G(q)],   e = r(t) − q,   τ = sat(u, ±τ_max),
//!
//! Alone at a joint its output is a torque (N·m). With a motor at the joint it is a servo
//! loop: the output is the motor's voltage command (V, gains in V/rad …), saturated at the
//! motor's voltage limit, and gravity compensation adds the voltage R G / (N k_t) that makes
//! the motor hold G at rest.
//!
//! where r is the target, ṙ its rate (`target_rate`, zero unless given, so by default the
//! derivative acts on the measured rate and a set-point step gives no derivative kick), and
//! G(q) the model's own gravity torque at the joint (`gravity_compensation`). The integral is
//! a state variable; while the output is saturated and the error would drive it further into
//! saturation it stops integrating (conditional integration, against wind-up).

use crate::expr::Expression;

/// One joint's position controller.
#[derive(Debug, Clone)]
pub struct Controller {
    /// Target r of the joint coordinate, rad: a number or a formula of t and the state.
    pub target: Expression,
    /// ṙ, rad/s; `None` is zero.
    pub target_rate: Option<Expression>,
    /// Proportional gain k_p, N·m/rad.
    pub kp: f64,
    /// Integral gain k_i, N·m/(rad·s); zero makes it a PD controller.
    pub ki: f64,
    /// Derivative gain k_d, N·m·s/rad.
    pub kd: f64,
    /// Largest output torque magnitude τ_max, N·m (alone at a joint; a servo's limit is the
    /// motor's voltage limit).
    pub torque_limit: Option<f64>,
    /// Add the model's gravity torque at this joint to the output.
    pub gravity_compensation: bool,
}

/// What the controller does at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerOutput {
    /// Output after saturation: torque at the joint (N·m), or the motor voltage (V).
    pub torque: f64,
    /// d/dt of the error integral, rad.
    pub(crate) integral_rate: f64,
}

impl Controller {
    /// Whether it has an integral state.
    pub fn integrates(&self) -> bool {
        self.ki != 0.0
    }

    /// The output at joint angle `angle` (rad) and rate `rate` (rad/s), with `integral` the
    /// error integral (rad·s), `gravity` the gravity compensation (added when asked for) and
    /// `limit` the saturation, both in the output's unit.
    #[inline]
    pub fn output(
        &self,
        context: &[f64],
        (angle, rate, integral): (f64, f64, f64),
        gravity: f64,
        limit: Option<f64>,
    ) -> ControllerOutput {
        let error = self.target.eval(context) - angle;
        let target_rate = self.target_rate.as_ref().map_or(0.0, |r| r.eval(context));
        let mut raw = self.kp * error + self.ki * integral + self.kd * (target_rate - rate);
        if self.gravity_compensation {
            raw += gravity;
        }
        let torque = match limit {
            Some(limit) => raw.clamp(-limit, limit),
            None => raw,
        };
        let winding_up = torque != raw && error * raw > 0.0;
        ControllerOutput {
            torque,
            integral_rate: if winding_up { 0.0 } else { error },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pid_law_saturation_and_anti_windup() {
        let controller = Controller {
            target: Expression::constant(1.0),
            target_rate: None,
            kp: 10.0,
            ki: 2.0,
            kd: 3.0,
            torque_limit: Some(5.0),
            gravity_compensation: true,
        };
        // u = 10·0.5 + 2·0.1 + 3·(0 − 0.2) + 0.3 = 4.9, inside the limit.
        let limit = controller.torque_limit;
        let inside = controller.output(&[0.0], (0.5, 0.2, 0.1), 0.3, limit);
        assert!((inside.torque - 4.9).abs() < 1e-12);
        assert_eq!(inside.integral_rate, 0.5);
        // u = 10 at e = 1: saturated, and the integral stops growing.
        let saturated = controller.output(&[0.0], (0.0, 0.0, 0.0), 0.0, limit);
        assert_eq!(saturated.torque, 5.0);
        assert_eq!(saturated.integral_rate, 0.0);
        // Saturated the other way by the integral while the error is positive: it unwinds.
        let unwinding = controller.output(&[0.0], (0.9, 0.0, -10.0), 0.0, limit);
        assert_eq!(unwinding.torque, -5.0);
        assert!((unwinding.integral_rate - 0.1).abs() < 1e-12);
    }
}
