//! A DC motor behind a gearbox, driving one joint (armature circuit and torque):
//!
//!   V = R i + L_a di/dt + k_e N q̇,   τ = N k_t i,
//!
//! with V the terminal voltage (after its limit), R the armature resistance, k_t the torque
//! constant, k_e the back-EMF constant and N the gear ratio (motor turns per joint turn). The
//! rotor inertia J_m appears at the joint as N² J_m (the model adds it to the joint's inertia).
//! Without inductance the current follows the voltage at once, i = (V − k_e N q̇)/R; with it,
//! i is a state variable. A current limit is the drive's: the current is held at ±i_max
//! (clamped at once without inductance; with it, the drive stops the current from rising
//! further and the torque uses the clamped value).

use crate::expr::Expression;

/// One joint's DC motor.
#[derive(Debug, Clone)]
pub struct Motor {
    /// Terminal voltage before the limit, V: a number or a formula of t and the state
    /// (ignored when a controller at the joint commands the voltage).
    pub voltage: Expression,
    /// Armature resistance R, Ω.
    pub resistance: f64,
    /// Torque constant k_t, N·m/A.
    pub(crate) torque_constant: f64,
    /// Back-EMF constant k_e, V·s/rad.
    pub back_emf: f64,
    /// Gear ratio N (motor turns per joint turn).
    pub gear_ratio: f64,
    /// Rotor inertia J_m, kg·m² (reflected as N² J_m at the joint).
    pub(crate) rotor_inertia: f64,
    /// Armature inductance L_a, H; `None` makes the current algebraic.
    pub inductance: Option<f64>,
    /// Largest armature current magnitude, A.
    pub current_limit: Option<f64>,
    /// Largest terminal voltage magnitude, V.
    pub voltage_limit: Option<f64>,
}

/// What the motor does at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorOutput {
    /// Torque at the joint, N·m.
    pub torque: f64,
    /// Armature current after the limit, A.
    pub current: f64,
    /// Terminal voltage after the limit, V.
    pub voltage: f64,
    /// di/dt, A/s (zero without inductance).
    pub(crate) current_rate: f64,
}

fn limited(value: f64, limit: Option<f64>) -> f64 {
    match limit {
        Some(limit) => value.clamp(-limit, limit),
        None => value,
    }
}

impl Motor {
    /// N² J_m, kg·m².
    pub(crate) fn reflected_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.rotor_inertia
    }

    /// N k_t / R: the torque per volt at rest, N·m/V.
    pub(crate) fn torque_per_volt(&self) -> f64 {
        self.gear_ratio * self.torque_constant / self.resistance
    }

    /// The motor at joint rate `rate` (rad/s), with `current` (A) its state when it has
    /// inductance; `context` is the formula context [t, θ₁, θ₁', …]. `command` (V), when
    /// given, replaces the `voltage` formula (a servo's controller).
    #[inline]
    pub fn output(
        &self,
        context: &[f64],
        rate: f64,
        current: Option<f64>,
        command: Option<f64>,
    ) -> MotorOutput {
        let asked = command.unwrap_or_else(|| self.voltage.eval(context));
        let voltage = limited(asked, self.voltage_limit);
        let back_emf = self.back_emf * self.gear_ratio * rate;
        let (current, current_rate) = match (current, self.inductance) {
            (Some(current), Some(inductance)) => {
                let mut rate = (voltage - self.resistance * current - back_emf) / inductance;
                if let Some(limit) = self.current_limit
                    && ((current >= limit && rate > 0.0) || (current <= -limit && rate < 0.0))
                {
                    rate = 0.0;
                }
                (limited(current, self.current_limit), rate)
            }
            _ => (
                limited((voltage - back_emf) / self.resistance, self.current_limit),
                0.0,
            ),
        };
        MotorOutput {
            torque: self.gear_ratio * self.torque_constant * current,
            current,
            voltage,
            current_rate,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motor() -> Motor {
        Motor {
            voltage: Expression::constant(12.0),
            resistance: 2.0,
            torque_constant: 0.05,
            back_emf: 0.05,
            gear_ratio: 10.0,
            rotor_inertia: 1e-5,
            inductance: None,
            current_limit: None,
            voltage_limit: None,
        }
    }

    #[test]
    fn stall_and_no_load_by_hand() {
        let m = motor();
        let stall = m.output(&[0.0], 0.0, None, None);
        assert!((stall.current - 6.0).abs() < 1e-12);
        assert!((stall.torque - 10.0 * 0.05 * 6.0).abs() < 1e-12);
        // At V / (k_e N) = 24 rad/s the back-EMF cancels the voltage.
        let free = m.output(&[0.0], 24.0, None, None);
        assert!(free.current.abs() < 1e-12 && free.torque.abs() < 1e-12);
        assert!((m.reflected_inertia() - 1e-3).abs() < 1e-15);
    }

    #[test]
    fn limits_clamp_voltage_and_current() {
        let m = Motor {
            voltage_limit: Some(6.0),
            current_limit: Some(2.0),
            ..motor()
        };
        let out = m.output(&[0.0], 0.0, None, None);
        assert_eq!((out.voltage, out.current), (6.0, 2.0));
        let inductive = Motor {
            inductance: Some(0.01),
            ..m
        };
        // At the limit the current may fall but not rise.
        assert_eq!(
            inductive.output(&[0.0], 0.0, Some(2.0), None).current_rate,
            0.0
        );
        let falling = inductive.output(&[0.0], 100.0, Some(2.0), None);
        assert!(falling.current_rate < 0.0);
        // di/dt = (V − R i − k_e N q̇)/L.
        let free = inductive.output(&[0.0], 0.0, Some(1.0), None);
        assert!((free.current_rate - (6.0 - 2.0) / 0.01).abs() < 1e-9);
    }
}
