//! Where each start of one joint ends: at rest in a well, in a steady rotation, or not
//! settled within the horizon; for a grid of starts (a basin map) and for single ones.
//!
//! A one-joint arm whose equation is θ'' = c − k cos θ − β θ̇ (the paper's model and the
//! rigid one with a constant torque and viscous friction; checked numerically against the
//! model) is classified exactly, and a start is stopped as soon as its fate is proven:
//!
//! - **Rest.** E = ½θ̇² + V(θ), V = k sin θ − c θ, only falls (dE/dt = −β θ̇²). Between two
//!   neighbouring saddles, below the lower of their energies, the arm can never leave, so
//!   it comes to rest at the bottom of that well.
//! - **Rotation** (|c| < k). Let u be θ̇ where the unstable manifold of a saddle first comes
//!   round to the saddle's angle one turn on. A trajectory that passes a saddle's angle with
//!   θ̇ ≥ u lies on or above that manifold there, so by uniqueness it passes the next one
//!   with θ̇ ≥ P(u) ≥ u too: it turns forever. (|c| > k: no equilibria; once θ̇ has the
//!   sign of c it never changes.)
//!
//! Both conditions, once true, stay true, so stopping there gives the label a run to the
//! horizon would give; starts that prove nothing by the horizon are `unsettled`. Other arms
//! run to the horizon and are judged by their last stretch.

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use crate::deadline::Deadline;

use crate::model::ArmModel;
use crate::ode::{self, SolverError, Stepper, System};
use crate::scenario::{Basins, Scenario};
use crate::trajectory::RunError;
use crate::trajectory::Trajectory;

use std::f64::consts::{PI, TAU};

/// Where a run ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Attractor {
    /// At rest in well K: K = round((θ_end − θ*)/2π), θ* the stable equilibrium in (−π, π].
    Rest(i64),
    /// Turning steadily, +1 or −1.
    Rotating(i8),
    /// Neither, within the horizon.
    Unsettled,
}

impl Attractor {
    /// `rest:K`, `rotating:+`, `rotating:-` or `unsettled`, as in the CSV.
    pub fn label(&self) -> String {
        match self {
            Attractor::Rest(k) => format!("rest:{k}"),
            Attractor::Rotating(s) if *s > 0 => "rotating:+".into(),
            Attractor::Rotating(_) => "rotating:-".into(),
            Attractor::Unsettled => "unsettled".into(),
        }
    }
}

/// One start's fate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fate {
    pub attractor: Attractor,
    /// The joint's angle and velocity when the fate was proven (or at the horizon), rad
    /// and rad/s.
    pub final_angle: f64,
    pub final_velocity: f64,
    /// When that was, s.
    pub time: f64,
}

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
struct Exact {
    pendulum: Pendulum,
    /// +1, or −1 when c < 0: the proofs then run on the mirrored arm ψ = π − θ, whose
    /// equation has the same form with −c.
    sign: f64,
    /// Stable equilibrium and saddle of the mirrored arm (c ≥ 0), if any.
    equilibria: Option<(f64, f64)>,
    /// θ̇ (mirrored) at which the saddle's unstable manifold returns to the saddle's angle
    /// one turn on; `None` when it falls back into a well (no rotation exists).
    return_velocity: Option<f64>,
}

impl Exact {
    fn new(model: &dyn ArmModel, pendulum: Pendulum, settings: &ode::Settings) -> Self {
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
        let return_velocity = equilibria
            .and_then(|(_, saddle)| unstable_return(model, &mirrored, sign, saddle, settings));
        Self {
            pendulum: mirrored,
            sign,
            equilibria,
            return_velocity,
        }
    }

    /// The mirrored angle of an angle (itself unless c < 0).
    fn mirror(&self, theta: f64) -> f64 {
        if self.sign < 0.0 { PI - theta } else { theta }
    }

    /// The stable equilibrium in (−π, π], rad, in the arm's own angle.
    fn stable(&self) -> Option<f64> {
        self.equilibria.map(|(stable, _)| wrap(self.mirror(stable)))
    }

    /// The fate of (θ, θ̇) if proven: mirrored coordinates in, original labels out.
    fn proven(&self, theta: f64, omega: f64) -> Option<Attractor> {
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
    fn proves_rotation(&self, omega_m: f64) -> bool {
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
        if steps.is_multiple_of(crate::trajectory::CLOCK_EVERY)
            && crate::deadline::Deadline::has_passed(settings.deadline)
        {
            return None;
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
fn crossing<S: System + ?Sized>(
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

/// The fates of a grid of starts, row by row from the low end of θ̇.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinMap {
    pub spec: Basins,
    /// `resolution.0 × resolution.1` fates, row-major.
    pub fates: Vec<Fate>,
    /// The joint's stable equilibrium in (−π, π] that wells are counted from, rad.
    pub equilibrium: Option<f64>,
    /// Saddles in view (θ, on θ̇ = 0), rad.
    pub saddles: Vec<f64>,
    /// Saddles in view and one turn either side: their stable manifolds bound the basins
    /// in view too.
    pub nearby_saddles: Vec<f64>,
}

/// The start of cell (i, j): θ₀ = lo + (i + ½)(hi − lo)/cols, rows from the low θ̇.
pub fn start((low, high): (f64, f64), i: u32, count: u32) -> f64 {
    low + (f64::from(i) + 0.5) * (high - low) / f64::from(count)
}

/// Where every start of `spec`'s grid ends; starts run in parallel.
pub fn basin_map(scenario: &Scenario, spec: &Basins) -> Result<BasinMap, RunError> {
    basin_map_counting(scenario, spec, &AtomicU64::new(0))
}

/// [`basin_map`], counting the cells done in `done` (for a message when the time limit
/// runs out: every cell reads the clock before it starts, and its run every few steps).
pub fn basin_map_counting(
    scenario: &Scenario,
    spec: &Basins,
    done: &AtomicU64,
) -> Result<BasinMap, RunError> {
    let classifier = Classifier::new(scenario, spec.joint);
    let (columns, rows) = spec.resolution;
    let deadline = scenario.solver.deadline;
    let fates: Result<Vec<Fate>, SolverError> = (0..rows * columns)
        .into_par_iter()
        .map(|cell| {
            if Deadline::has_passed(deadline) {
                return Err(SolverError::TimedOut { t: 0.0 });
            }
            let (i, j) = (cell % columns, cell / columns);
            let fate = classifier.fate(
                (start(spec.theta, i, columns), start(spec.omega, j, rows)),
                spec.horizon,
            );
            done.fetch_add(1, Ordering::Relaxed);
            fate
        })
        .collect();
    let fates = fates.map_err(|reason| RunError {
        file: scenario.path.clone(),
        reason,
    })?;
    let saddles = classifier.saddles_in(spec.theta);
    let nearby_saddles = classifier.saddles_in((spec.theta.0 - TAU, spec.theta.1 + TAU));
    Ok(BasinMap {
        spec: spec.clone(),
        fates,
        equilibrium: classifier.equilibrium(),
        saddles,
        nearby_saddles,
    })
}

/// Decides where starts of one joint end.
pub struct Classifier<'a> {
    scenario: &'a Scenario,
    model: Box<dyn ArmModel>,
    joint: usize,
    exact: Option<Exact>,
}

impl<'a> Classifier<'a> {
    pub fn new(scenario: &'a Scenario, joint: usize) -> Self {
        let model = scenario.build_model();
        let exact = (scenario.joints.len() == 1)
            .then(|| Pendulum::of(model.as_ref()))
            .flatten()
            .map(|p| Exact::new(model.as_ref(), p, &scenario.solver));
        Self {
            scenario,
            model,
            joint,
            exact,
        }
    }

    /// Whether fates are proven (one-joint pendulum form) rather than judged at the horizon.
    pub fn is_exact(&self) -> bool {
        self.exact.is_some()
    }

    /// The stable equilibrium in (−π, π], rad.
    pub fn equilibrium(&self) -> Option<f64> {
        self.exact.as_ref()?.stable()
    }

    /// The saddles (θ on θ̇ = 0) within `view`, rad.
    pub fn saddles_in(&self, (low, high): (f64, f64)) -> Vec<f64> {
        let Some(exact) = &self.exact else {
            return Vec::new();
        };
        let Some((_, saddle)) = exact.equilibria else {
            return Vec::new();
        };
        let saddle = exact.mirror(saddle);
        let from = ((low - saddle) / TAU).ceil() as i64;
        let to = ((high - saddle) / TAU).floor() as i64;
        (from..=to).map(|n| saddle + TAU * n as f64).collect()
    }

    /// Where the arm started with joint `joint` at (θ₀, θ̇₀), the others at the scenario's
    /// initial state, ends within `horizon` s.
    pub fn fate(&self, (theta, omega): (f64, f64), horizon: f64) -> Result<Fate, SolverError> {
        let mut y0 = self.scenario.initial_state();
        let j = self.joint;
        (y0[2 * j], y0[2 * j + 1]) = (theta, omega);
        match &self.exact {
            Some(exact) => self.exact_fate(exact, &y0, horizon),
            None => self.judged_fate(&y0, horizon),
        }
    }

    fn exact_fate(&self, exact: &Exact, y0: &[f64], horizon: f64) -> Result<Fate, SolverError> {
        let model = self.model.as_ref();
        let done = |attractor, state: &[f64], time| Fate {
            attractor,
            final_angle: state[0],
            final_velocity: state[1],
            time,
        };
        if let Some(attractor) = exact.proven(y0[0], y0[1]) {
            return Ok(done(attractor, y0, 0.0));
        }
        let mut stepper = ode::stepper(model, &self.scenario.solver, 0.0, y0, horizon);
        let mut buffer = [0.0; 2];
        let saddle = exact.equilibria.map(|(_, s)| s);
        let deadline = self.scenario.solver.deadline;
        let mut steps = 0u32;
        while stepper.t() < horizon {
            let before = stepper.t();
            let theta_before = exact.mirror(stepper.state()[0]);
            stepper.step(model)?;
            steps = steps.wrapping_add(1);
            if steps.is_multiple_of(crate::trajectory::CLOCK_EVERY)
                && Deadline::has_passed(deadline)
            {
                return Err(SolverError::TimedOut { t: stepper.t() });
            }
            let state = stepper.state();
            if let Some(attractor) = exact.proven(state[0], state[1]) {
                return Ok(done(attractor, state, stepper.t()));
            }
            // Passing a saddle's angle upwards (mirrored): compare θ̇ there with u.
            if let Some(saddle) = saddle {
                let theta_m = exact.mirror(state[0]);
                let turns = |theta: f64| ((theta - saddle) / TAU).floor();
                if turns(theta_m) > turns(theta_before) {
                    let target = saddle + TAU * turns(theta_m);
                    let mirror = |theta: f64| exact.mirror(theta);
                    let t = crossing(&mut *stepper, model, before, &mirror, target, &mut buffer);
                    stepper.interpolate(model, t, &mut buffer);
                    if exact.proves_rotation(exact.sign * buffer[1]) {
                        let state = stepper.state().to_vec();
                        return Ok(done(
                            Attractor::Rotating(exact.sign as i8),
                            &state,
                            stepper.t(),
                        ));
                    }
                }
            }
        }
        let state = stepper.state().to_vec();
        Ok(done(Attractor::Unsettled, &state, stepper.t()))
    }

    /// Any other arm: run to the horizon, then judge the last stretch (the last tenth of
    /// the horizon, at least a second): at rest if every joint's velocity stayed below
    /// 1e-3 rad/s, rotating if the joint turned at least once one way without stopping.
    fn judged_fate(&self, y0: &[f64], horizon: f64) -> Result<Fate, SolverError> {
        let model = self.model.as_ref();
        let mut run = Trajectory::new(model, &self.scenario.solver, 0.0, y0, horizon);
        let stretch = (0.1 * horizon).max(1.0).min(horizon);
        let samples = 200;
        let j = self.joint;
        let joints = self.scenario.joints.len();
        let (mut still, mut same_sign) = (true, true);
        let mut first: Option<(f64, f64)> = None;
        let mut last = y0.to_vec();
        for k in 0..=samples {
            let t = horizon - stretch + stretch * f64::from(k) / f64::from(samples);
            let state = run.state_at(t)?;
            still &= (0..joints).all(|i| state[2 * i + 1].abs() < 1e-3);
            let (theta, omega) = (state[2 * j], state[2 * j + 1]);
            match first {
                None => first = Some((theta, omega)),
                Some((_, w)) => same_sign &= omega * w > 0.0,
            }
            last.clear();
            last.extend_from_slice(state);
        }
        let (theta, omega) = (last[2 * j], last[2 * j + 1]);
        let turned = first.map_or(0.0, |(t0, _)| theta - t0);
        let attractor = if still {
            let reference = self.equilibrium().unwrap_or_else(|| wrap(theta));
            Attractor::Rest(((theta - reference) / TAU).round() as i64)
        } else if same_sign && turned.abs() >= TAU {
            Attractor::Rotating(if turned > 0.0 { 1 } else { -1 })
        } else {
            Attractor::Unsettled
        };
        Ok(Fate {
            attractor,
            final_angle: theta,
            final_velocity: omega,
            time: horizon,
        })
    }
}

/// `theta` in (−π, π].
fn wrap(theta: f64) -> f64 {
    let wrapped = theta - TAU * (theta / TAU).round();
    if wrapped <= -PI {
        wrapped + TAU
    } else {
        wrapped
    }
}

/// The CSV of a basin map: `theta0,omega0,attractor,final_angle,final_velocity`, one row
/// per start, rows from the low θ̇.
pub fn csv(map: &BasinMap) -> String {
    let (columns, rows) = map.spec.resolution;
    let mut text = String::from("theta0,omega0,attractor,final_angle,final_velocity\n");
    for j in 0..rows {
        for i in 0..columns {
            let fate = &map.fates[(j * columns + i) as usize];
            text.push_str(&format!(
                "{},{},{},{},{}\n",
                start(map.spec.theta, i, columns),
                start(map.spec.omega, j, rows),
                fate.attractor.label(),
                fate.final_angle,
                fate.final_velocity
            ));
        }
    }
    text
}
