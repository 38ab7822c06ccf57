//! Explicit Runge–Kutta integrators with dense output.
//!
//! A [`System`] is the right-hand side y' = f(t, y). A [`Stepper`] advances it one accepted
//! step at a time and interpolates anywhere inside the last step, so a caller samples frames
//! by "step while t < t_k, interpolate at t_k" and nothing is stored
//! ([`crate::trajectory`]). Steppers never step past the stop time they were built with.

// Stage loops index k, y and the tableau alike, as the formulas do.
#![allow(clippy::needless_range_loop)]

mod controller;
mod dop853;
mod events;
mod rk4;
mod rk45;
mod tableau;

pub use controller::{Controller, Decision};
pub use dop853::Dop853;
pub use events::{Events, Impact, locate};
pub use rk4::{Rk4, Stages as Rk4Stages, step as rk4_step};
pub use rk45::Rk45;

/// The right-hand side of y' = f(t, y).
pub trait System {
    /// The length of y.
    fn dimension(&self) -> usize;
    /// Writes f(t, y) into `dy` (same length as `y`).
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
    /// Where the state jumps or the equations switch, if anywhere ([`Events`]): a
    /// [`crate::trajectory::Trajectory`] locates and handles them; a bare [`Stepper`] steps
    /// through them.
    fn events(&self) -> Option<&dyn Events> {
        None
    }
}

/// Which integrator runs a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Dormand–Prince 8(5,3), adaptive, 7th-order dense output (Hairer's DOP853).
    #[default]
    Dop853,
    /// Dormand–Prince 5(4), adaptive, 4th-order dense output (Hairer's DOPRI5).
    Rk45,
    /// Classical fixed-step Runge–Kutta 4 with cubic Hermite dense output.
    Rk4,
}

impl Method {
    /// The name used in scenario files and summaries.
    pub fn name(self) -> &'static str {
        match self {
            Method::Dop853 => "dop853",
            Method::Rk45 => "rk45",
            Method::Rk4 => "rk4",
        }
    }
}

/// Solver settings. Adaptive methods keep each component's local error estimate below
/// `atol + rtol·|y|`.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    pub method: Method,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance, in the units of each state component.
    pub atol: f64,
    /// Largest step, s (adaptive methods).
    pub max_step: f64,
    /// First step, s; chosen by Hairer's starting-step algorithm when `None`.
    pub first_step: Option<f64>,
    /// Fixed step of RK4, s.
    pub dt: f64,
    /// Most step attempts (accepted plus rejected) before giving up.
    pub max_steps: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            method: Method::Dop853,
            rtol: 1e-9,
            atol: 1e-9,
            max_step: f64::INFINITY,
            first_step: None,
            dt: 1e-3,
            max_steps: 10_000_000,
        }
    }
}

/// Work done so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub rhs_evaluations: u64,
    pub steps_accepted: u64,
    pub steps_rejected: u64,
}

/// Why integration stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    #[error(
        "step size underflow at t = {t} s (step {h:e} s): the problem is too stiff or singular there"
    )]
    StepSizeUnderflow { t: f64, h: f64 },
    #[error("the state became non-finite (NaN or infinite) at t = {t} s")]
    NonFinite { t: f64 },
    /// [`SolverError::NonFinite`] with what made it so, as the scenario found it (a formula
    /// and the values it was given).
    #[error("the state became non-finite (NaN or infinite) at t = {t} s: {cause}")]
    NonFiniteCause { t: f64, cause: String },
    #[error("gave up at t = {t} s after {max_steps} steps (solver.max_steps)")]
    TooManySteps { t: f64, max_steps: u64 },
    /// The wall-clock limit ran out; `t` is where the run had got to (simulated time).
    #[error("the time limit (--timeout) ran out with the run at t = {t} s")]
    TimedOut { t: f64 },
}

/// An integrator in the middle of a run.
pub trait Stepper<S: System + ?Sized> {
    /// The time of the current state, s.
    fn t(&self) -> f64;
    /// The current state.
    fn state(&self) -> &[f64];
    /// Advances one accepted step, never past the stop time. Calling it at the stop time
    /// does nothing.
    fn step(&mut self, system: &S) -> Result<(), SolverError>;
    /// Writes the state at `t`, which lies in the last step taken, `[t_previous, t]`
    /// (or equals the start time before any step).
    fn interpolate(&mut self, system: &S, t: f64, out: &mut [f64]);
    /// Work done so far.
    fn stats(&self) -> Stats;
}

/// Builds the stepper `settings.method` names, starting from `y0` at `t0` and stopping at
/// `t_end`.
pub fn stepper<'s, S: System + ?Sized + 's>(
    system: &S,
    settings: &Settings,
    t0: f64,
    y0: &[f64],
    t_end: f64,
) -> Box<dyn Stepper<S> + 's> {
    match settings.method {
        Method::Dop853 => Box::new(Dop853::new(system, settings, t0, y0, t_end)),
        Method::Rk45 => Box::new(Rk45::new(system, settings, t0, y0, t_end)),
        Method::Rk4 => Box::new(Rk4::new(system, settings, t0, y0, t_end)),
    }
}

/// Hairer's error norm: the root mean square of `error_i / (atol + rtol·max(|y_i|, |y_new_i|))`.
fn scaled_rms(error: &[f64], y: &[f64], y_new: &[f64], settings: &Settings) -> f64 {
    let mut sum = 0.0;
    for ((e, a), b) in error.iter().zip(y).zip(y_new) {
        let scale = settings.atol + settings.rtol * a.abs().max(b.abs());
        sum += (e / scale).powi(2);
    }
    (sum / error.len().max(1) as f64).sqrt()
}

/// Hairer's starting step (`hinit` of dop853.f / dopri5.f) for a method of order `order`,
/// and the right-hand-side evaluations it took.
fn initial_step<S: System + ?Sized>(
    system: &S,
    settings: &Settings,
    t0: f64,
    y0: &[f64],
    f0: &[f64],
    t_end: f64,
    order: i32,
) -> (f64, u64) {
    let span = (t_end - t0).abs();
    let cap = settings.max_step.min(span);
    if let Some(h) = settings.first_step {
        return (h.min(cap), 0);
    }
    let n = y0.len();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..n {
        let scale = settings.atol + settings.rtol * y0[i].abs();
        dnf += (f0[i] / scale).powi(2);
        dny += (y0[i] / scale).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(cap);
    let y1: Vec<f64> = (0..n).map(|i| y0[i] + h * f0[i]).collect();
    let mut f1 = vec![0.0; n];
    system.rhs(t0 + h, &y1, &mut f1);
    let mut der2 = 0.0;
    for i in 0..n {
        let scale = settings.atol + settings.rtol * y0[i].abs();
        der2 += ((f1[i] - f0[i]) / scale).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 || !der12.is_finite() {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(order))
    };
    ((100.0 * h).min(h1).min(cap), 1)
}

/// The start of an adaptive run: stage storage of `rows` rows of n with f(t0, y0) in row
/// 0, the first step for a method of order `order`, and the evaluations both took.
fn start_adaptive<S: System + ?Sized>(
    system: &S,
    settings: &Settings,
    (t0, y0, t_end): (f64, &[f64], f64),
    rows: usize,
    order: i32,
) -> (Vec<f64>, f64, Stats) {
    let n = y0.len();
    let mut k = vec![0.0; rows * n];
    system.rhs(t0, y0, &mut k[..n]);
    let (h, evaluations) = initial_step(system, settings, t0, y0, &k[..n], t_end, order);
    let stats = Stats {
        rhs_evaluations: 1 + evaluations,
        ..Stats::default()
    };
    (k, h, stats)
}

/// True when `h` is too small to move `t` meaningfully in floating point.
fn step_underflows(t: f64, h: f64) -> bool {
    h.abs() <= 16.0 * f64::EPSILON * t.abs().max(1.0)
}

/// The step an adaptive method attempts next from `t`: the controller's `h` capped by
/// `max_step`, and stretched or cut to land on `t_end` when within 1 % of it (Hairer's
/// rule); or why no step can be attempted: the step budget is spent, or the step has
/// underflowed (reported as a non-finite state if the last attempt produced one).
fn next_attempt(
    settings: &Settings,
    stats: &Stats,
    t: f64,
    h: f64,
    t_end: f64,
    nonfinite: bool,
) -> Result<f64, SolverError> {
    if stats.steps_accepted + stats.steps_rejected >= settings.max_steps {
        return Err(SolverError::TooManySteps {
            t,
            max_steps: settings.max_steps,
        });
    }
    let mut h = h.min(settings.max_step);
    if t + 1.01 * h >= t_end {
        h = t_end - t;
    }
    if step_underflows(t, h) || !h.is_finite() {
        return Err(if nonfinite {
            SolverError::NonFinite { t }
        } else {
            SolverError::StepSizeUnderflow { t, h }
        });
    }
    Ok(h)
}

/// The time after an accepted step `h` from `t`: exactly `t_end` on the last step, rather
/// than one rounding away from it.
fn advance(t: f64, h: f64, t_end: f64) -> f64 {
    if h == t_end - t { t_end } else { t + h }
}

#[cfg(test)]
mod tests;
