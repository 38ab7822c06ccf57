//! Joint friction beyond the model's own viscous term: Coulomb, static break-away with a
//! Stribeck curve, and quadratic drag, acting on the joint rate q̇ (rad/s).
//!
//! # Sticking: a switch model
//!
//! While a joint slides (|q̇| ≥ v_stick) its friction is
//!
//!   τ_f = −sgn(q̇) [τ_c + (τ_s − τ_c) exp(−(q̇/v_s)²)] − c |q̇| q̇.
//!
//! Inside the band |q̇| < v_stick the joint is stuck: the friction is the torque h that makes
//! q̈ = −q̇ / T_stick (so a joint caught at speed v_stick stops within about T_stick and moves
//! at most v_stick·T_stick further), as long as |h| ≤ τ_s; beyond that the joint breaks away
//! with h = ±τ_s. This is the "switch model" of Leine et al. (1998), with the velocity inside
//! the band driven to zero instead of frozen, so a held joint does not creep. Unlike a
//! regularised sgn(q̇) there is no stiff slope to integrate through and no chattering: the
//! stuck torque is a smooth function of the state. For several stuck joints of a coupled
//! chain the torques come from one small linear solve (see [`hold`]).

use super::Dynamics;

/// The time constant with which a stuck joint's residual speed is taken to zero, s.
pub const STICK_TIME: f64 = 0.01;
/// The default width of the stick band, rad/s.
pub const DEFAULT_STICK_VELOCITY: f64 = 1e-3;
/// The default Stribeck velocity, rad/s.
pub const DEFAULT_STRIBECK_VELOCITY: f64 = 0.1;

/// One joint's friction besides the model's viscous term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// Coulomb (kinetic) friction τ_c, N·m.
    pub coulomb: f64,
    /// Static break-away torque τ_s ≥ τ_c, N·m.
    pub breakaway: f64,
    /// Stribeck velocity v_s: how fast the friction falls from τ_s to τ_c, rad/s.
    pub stribeck_velocity: f64,
    /// Quadratic drag c in −c |q̇| q̇, N·m·s²/rad².
    pub drag: f64,
    /// Half-width of the stick band, rad/s.
    pub(crate) stick_velocity: f64,
}

impl Default for Friction {
    fn default() -> Self {
        Self {
            coulomb: 0.0,
            breakaway: 0.0,
            stribeck_velocity: DEFAULT_STRIBECK_VELOCITY,
            drag: 0.0,
            stick_velocity: DEFAULT_STICK_VELOCITY,
        }
    }
}

impl Friction {
    /// Whether the joint can stick (it has Coulomb or static friction).
    pub(crate) fn sticks(&self) -> bool {
        self.breakaway > 0.0
    }

    /// Whether there is nothing beyond the model's viscous friction.
    pub(crate) fn is_viscous_only(&self) -> bool {
        !self.sticks() && self.drag == 0.0
    }

    /// Quadratic drag at joint rate `rate`, N·m (+0, not −0, at rest).
    #[inline]
    pub(crate) fn drag_torque(&self, rate: f64) -> f64 {
        -self.drag * rate.abs() * rate + 0.0
    }

    /// The friction torque while sliding at `rate` (N·m), drag included, or `None` inside the
    /// stick band, where [`hold`] decides it.
    #[inline]
    pub fn sliding(&self, rate: f64) -> Option<f64> {
        if !self.sticks() {
            return Some(self.drag_torque(rate));
        }
        if rate.abs() < self.stick_velocity {
            return None;
        }
        let excess = self.breakaway - self.coulomb;
        let level = if excess > 0.0 {
            let x = rate / self.stribeck_velocity;
            self.coulomb + excess * (-x * x).exp()
        } else {
            self.coulomb
        };
        Some(-level.copysign(rate) + self.drag_torque(rate))
    }
}

/// The joints inside their stick band and what the rest of the drive gave them.
pub(super) struct Stuck<'a> {
    /// Indices of the stuck joints.
    pub joints: &'a [usize],
    /// τ_s of each, N·m.
    pub limits: &'a [f64],
}

/// Finds the friction torques `held` (N·m, one per stuck joint) that bring the stuck joints'
/// rates to zero with time constant [`STICK_TIME`], within ±τ_s, adds them to `torques` and
/// recomputes `dy`. Accelerations are affine in the joint torques, q̈ = q̈₀ + W h, with W the
/// joint-space response of the model (its inverse mass matrix); the free torques solve
/// W_FF h_F = target − q̈₀ − W_FX h_X, and any that exceed τ_s are pinned at ±τ_s (the joint
/// breaks away) and the rest solved again. `column` is scratch space.
pub(super) fn hold<D: Dynamics + ?Sized>(
    model: &D,
    y: &[f64],
    stuck: Stuck<'_>,
    torques: &mut [f64],
    dy: &mut [f64],
    (held, column): (&mut Vec<f64>, &mut Vec<f64>),
) {
    let n = torques.len();
    let s = stuck.joints.len();
    let coordinates = model.coordinates();
    // target − q̈₀ of stuck joint j.
    let need_of = |j: usize| -coordinates.rate(y, j) / STICK_TIME - coordinates.acceleration(dy, j);
    column.clear();
    column.resize(n, 0.0);
    held.clear();
    if let [joint] = *stuck.joints {
        // One stuck joint: a scalar, without allocating.
        let need = need_of(joint);
        model.response(y, joint, column);
        let limit = stuck.limits[0];
        held.push((need / coordinates.of(column, joint)).clamp(-limit, limit));
        torques[joint] += held[0];
        model.accelerations(y, torques, dy);
        return;
    }
    let need: Vec<f64> = stuck.joints.iter().map(|&j| need_of(j)).collect();
    // W_ab = q̈ of stuck joint a per unit torque at stuck joint b.
    let mut w = nalgebra::DMatrix::<f64>::zeros(s, s);
    for (b, &jb) in stuck.joints.iter().enumerate() {
        model.response(y, jb, column);
        for (a, &ja) in stuck.joints.iter().enumerate() {
            w[(a, b)] = coordinates.of(column, ja);
        }
    }
    held.resize(s, 0.0);
    let mut pinned = vec![false; s];
    for _ in 0..=s {
        let free: Vec<usize> = (0..s).filter(|&a| !pinned[a]).collect();
        if free.is_empty() {
            break;
        }
        let mut matrix = nalgebra::DMatrix::<f64>::zeros(free.len(), free.len());
        let mut right = nalgebra::DVector::<f64>::zeros(free.len());
        for (r, &a) in free.iter().enumerate() {
            right[r] = need[a]
                - (0..s)
                    .filter(|&b| pinned[b])
                    .map(|b| w[(a, b)] * held[b])
                    .sum::<f64>();
            for (c, &b) in free.iter().enumerate() {
                matrix[(r, c)] = w[(a, b)];
            }
        }
        let Some(solution) = matrix.lu().solve(&right) else {
            break;
        };
        let mut any_pinned = false;
        for (r, &a) in free.iter().enumerate() {
            let limit = stuck.limits[a];
            held[a] = solution[r];
            if held[a].abs() > limit {
                held[a] = limit.copysign(held[a]);
                pinned[a] = true;
                any_pinned = true;
            }
        }
        if !any_pinned {
            break;
        }
    }
    for (&j, &h) in stuck.joints.iter().zip(held.iter()) {
        torques[j] += h;
    }
    model.accelerations(y, torques, dy);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sliding_friction_follows_the_stribeck_curve() {
        let friction = Friction {
            coulomb: 1.0,
            breakaway: 1.5,
            stribeck_velocity: 0.2,
            drag: 0.1,
            stick_velocity: 1e-3,
        };
        assert_eq!(friction.sliding(5e-4), None);
        assert_eq!(friction.sliding(-5e-4), None);
        // Far above v_s: Coulomb plus drag, opposing the motion.
        let fast = friction.sliding(10.0).unwrap();
        assert!((fast - (-1.0 - 0.1 * 100.0)).abs() < 1e-12, "{fast}");
        // At v = v_s: τ_c + (τ_s − τ_c)/e.
        let at_vs = friction.sliding(-0.2).unwrap();
        let expected = 1.0 + 0.5 / std::f64::consts::E + 0.1 * 0.04;
        assert!((at_vs - expected).abs() < 1e-12, "{at_vs}");
        // Just outside the band it is the break-away torque.
        assert!((friction.sliding(1e-3).unwrap() + 1.5).abs() < 1e-4);
        // Only drag when nothing sticks.
        let drag_only = Friction {
            drag: 2.0,
            ..Friction::default()
        };
        assert_eq!(drag_only.sliding(0.0), Some(0.0));
        assert_eq!(drag_only.sliding(-3.0), Some(18.0));
    }
}
