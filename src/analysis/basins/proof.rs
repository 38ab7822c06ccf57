//! The proofs behind a one-joint basin map: the arm as θ'' = c − k cos θ − β θ̇
//! ([`Pendulum`]), and a classifier that stops a start as soon as its fate is proven
//! (at rest in a well below its saddles' energy, or past the return velocity of a saddle's
//! unstable manifold: turning forever). See the parent module for the argument.

use crate::deadline::Cancel;
use std::f64::consts::{PI, TAU};

use crate::model::ArmModel;
use crate::ode::{self, Stepper, System};

use super::{Attractor, wrap};

/// θ'' = c − k cos θ − β θ̇, the one-joint arm in the form the proofs need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pendulum {
    /// Drive over inertia, 1/s².
    pub c: f64,
    /// Gravity over inertia, m g L / I, 1/s².
    pub k: f64,
    /// Damping, 1/s.
    pub beta: f64,
}

impl Pendulum {
    /// The model's equation in this form, if it has it (checked at scattered states to
    /// 1e-12 of its scale): one joint, no drive state, a drive that is constant in time
    /// and state, and viscous friction only.
    pub fn of(model: &dyn ArmModel) -> Option<Self> {
        if model.dimension() != 2 {
            return None;
        }
        let f = |theta: f64, omega: f64| {
            let mut dy = [0.0; 2];
            model.rhs(0.0, &[theta, omega], &mut dy);
            dy[1]
        };
        let c = f(PI / 2.0, 0.0);
        let k = c - f(0.0, 0.0);
        let beta = c - f(PI / 2.0, 1.0);
        let pendulum = Self { c, k, beta };
        let scale = c.abs() + k.abs() + beta.abs() + 1.0;
        let fits = [
            (0.3, -2.0),
            (2.1, 5.5),
            (-4.0, 0.7),
            (7.7, -11.0),
            (1.0, 0.0),
        ]
        .iter()
        .all(|&(theta, omega)| {
            let expected = c - k * f64::cos(theta) - beta * omega;
            (f(theta, omega) - expected).abs() <= 1e-12 * scale * (1.0 + omega.abs())
        });
        let autonomous = !model.drive().joints().iter().any(|j| j.reads_time());
        (fits && autonomous && k > 0.0).then_some(pendulum)
    }

    /// The stable equilibrium in (−π, π] and the saddle, when |c| < k.
    pub fn equilibria(&self) -> Option<(f64, f64)> {
        (self.c.abs() < self.k).then(|| {
            let a = (self.c / self.k).acos();
            (-a, a)
        })
    }

    /// V(θ) = k sin θ − c θ.
    fn potential(&self, theta: f64) -> f64 {
        self.k * theta.sin() - self.c * theta
    }
}

/// A fate-proving classifier for one pendulum.
pub(super) struct Exact {
    pub(super) pendulum: Pendulum,
    /// +1, or −1 when c < 0: the proofs then run on the mirrored arm ψ = π − θ, whose
    /// equation has the same form with −c.
    pub(super) sign: f64,
    /// Stable equilibrium and saddle of the mirrored arm (c ≥ 0), if any.
    pub(super) equilibria: Option<(f64, f64)>,
    /// θ̇ (mirrored) at which the saddle's unstable manifold returns to the saddle's angle
    /// one turn on; `None` when it falls back into a well (no rotation exists).
    pub(super) return_velocity: Option<f64>,
}

impl Exact {
    /// The proof's numbers for `pendulum`; the saddle's return is integrated under
    /// `settings` until `cancel` says stop (no rotation proven then).
    pub(super) fn new(
        model: &dyn ArmModel,
        pendulum: Pendulum,
        settings: &ode::Settings,
        cancel: Cancel,
    ) -> Self {
        // A drive within rounding of zero is zero.
        let sign = if pendulum.c < -1e-12 * pendulum.k {
            -1.0
        } else {
            1.0
        };
        let mirrored = Pendulum {
            c: pendulum.c.abs(),
            ..pendulum
        };
        let equilibria = mirrored.equilibria();
        let return_velocity = equilibria.and_then(|(_, saddle)| {
            unstable_return(model, &mirrored, sign, saddle, settings, cancel)
        });
        Self {
            pendulum: mirrored,
            sign,
            equilibria,
            return_velocity,
        }
    }

    /// The mirrored angle of an angle (itself unless c < 0).
    pub(super) fn mirror(&self, theta: f64) -> f64 {
        if self.sign < 0.0 { PI - theta } else { theta }
    }

    /// The stable equilibrium in (−π, π], rad, in the arm's own angle.
    pub(super) fn stable(&self) -> Option<f64> {
        self.equilibria.map(|(stable, _)| wrap(self.mirror(stable)))
    }

    /// The fate of (θ, θ̇) if proven: mirrored coordinates in, original labels out.
    pub(super) fn proven(&self, theta: f64, omega: f64) -> Option<Attractor> {
        let (theta_m, omega_m) = (self.mirror(theta), self.sign * omega);
        let p = &self.pendulum;
        match self.equilibria {
            None => {
                // No equilibria (c ≥ k): θ̇ keeps the sign of c once it has it.
                (p.c > p.k && omega_m > 0.0).then_some(Attractor::Rotating(self.sign as i8))
            }
            Some((_, saddle)) => {
                if p.beta > 0.0 {
                    let n = ((theta_m - saddle) / TAU).floor();
                    let right = saddle + TAU * (n + 1.0);
                    let energy = 0.5 * omega_m * omega_m + p.potential(theta_m);
                    let barrier = p.potential(right);
                    // A margin for rounding in E.
                    let margin = 1e-9 * (p.k + p.c.abs() * right.abs());
                    if energy < barrier - margin {
                        // The well between the saddles at n and n + 1 has its bottom at
                        // stable + 2π(n + 1), mirrored; K counts from θ* in (−π, π].
                        let (stable_m, _) = self.equilibria?;
                        let bottom = self.mirror(stable_m + TAU * (n + 1.0));
                        let well = ((bottom - self.stable()?) / TAU).round() as i64;
                        return Some(Attractor::Rest(well));
                    }
                }
                None
            }
        }
    }

    /// Whether passing the saddle's angle upwards (mirrored) with `omega` proves rotation.
    pub(super) fn proves_rotation(&self, omega_m: f64) -> bool {
        self.return_velocity
            .is_some_and(|u| omega_m >= u * (1.0 + 1e-9))
    }
}

/// θ̇ where the unstable manifold of the (mirrored) saddle comes round to the saddle's
/// angle one turn on, or `None` if it turns back first.
fn unstable_return(
    model: &dyn ArmModel,
    p: &Pendulum,
    sign: f64,
    saddle: f64,
    settings: &ode::Settings,
    cancel: Cancel,
) -> Option<f64> {
    // Linearized at the saddle: θ'' ≈ k sin θs (θ − θs) − β θ̇, eigenvalue λ > 0.
    let slope = p.k * saddle.sin();
    let lambda = 0.5 * (-p.beta + (p.beta * p.beta + 4.0 * slope).sqrt());
    let epsilon = 1e-9;
    let back = |theta_m: f64| if sign < 0.0 { PI - theta_m } else { theta_m };
    let start = [back(saddle + epsilon), sign * (epsilon * lambda)];
    let target = saddle + TAU;
    let mut stepper = ode::stepper(model, settings, 0.0, &start, 1e4);
    let mut buffer = [0.0; 2];
    let mut steps = 0u32;
    loop {
        let before = stepper.t();
        stepper.step(model).ok()?;
        steps = steps.wrapping_add(1);
        // Out of time: no return velocity, and no cell is classified either (each reads
        // the clock before it starts).
        if steps.is_multiple_of(crate::trajectory::CLOCK_EVERY) {
            cancel.check().ok()?;
        }
        let state = stepper.state();
        let (theta_m, omega_m) = (back(state[0]), sign * state[1]);
        if omega_m <= 0.0 || stepper.t() >= 1e4 {
            return None;
        }
        if theta_m >= target {
            let t = crossing(&mut *stepper, model, before, &back, target, &mut buffer);
            stepper.interpolate(model, t, &mut buffer);
            return Some(sign * buffer[1]);
        }
    }
}

/// The time in the last step `[before, now]` where the mirrored angle `mirror(θ)` reaches
/// `target` (it rises through the step), by bisection in dense output.
pub(super) fn crossing<S: System + ?Sized>(
    stepper: &mut dyn Stepper<S>,
    system: &S,
    before: f64,
    mirror: &dyn Fn(f64) -> f64,
    target: f64,
    buffer: &mut [f64],
) -> f64 {
    let (mut low, mut high) = (before, stepper.t());
    for _ in 0..60 {
        let middle = 0.5 * (low + high);
        if middle <= low || middle >= high {
            break;
        }
        stepper.interpolate(system, middle, buffer);
        if mirror(buffer[0]) >= target {
            high = middle;
        } else {
            low = middle;
        }
    }
    high
}
