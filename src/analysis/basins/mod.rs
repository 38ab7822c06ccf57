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

use crate::deadline::Cancel;

use crate::model::ArmModel;
use crate::ode::{self, SolverError};
use crate::scenario::{Basins, Scenario};
use crate::trajectory::RunError;
use crate::trajectory::Trajectory;

use std::f64::consts::{PI, TAU};

mod proof;
pub mod refine;

pub use proof::Pendulum;
use proof::{Exact, crossing};
pub use refine::{PixelGrid, RefinedMap, refine_counting};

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
    /// Saddles in view and one turn either side. (The manifolds drawn come from
    /// `separatrix::in_view`, which takes every copy 2πk of the saddle whose branches
    /// cross the view, however far away.)
    pub(crate) nearby_saddles: Vec<f64>,
}

/// The start of cell (i, j): θ₀ = lo + (i + ½)(hi − lo)/cols, rows from the low θ̇.
pub fn start((low, high): (f64, f64), i: u32, count: u32) -> f64 {
    low + (f64::from(i) + 0.5) * (high - low) / f64::from(count)
}

/// Where every start of `spec`'s grid ends; starts run in parallel. `Err(TimedOut)` once
/// `cancel` says so.
pub fn basin_map(scenario: &Scenario, spec: &Basins, cancel: Cancel) -> Result<BasinMap, RunError> {
    basin_map_counting(scenario, spec, cancel, &AtomicU64::new(0))
}

/// [`basin_map`], counting the cells done in `done` (for a message when the time limit
/// runs out: every cell reads the clock before it starts, and its run every few steps).
pub(crate) fn basin_map_counting(
    scenario: &Scenario,
    spec: &Basins,
    cancel: Cancel,
    done: &AtomicU64,
) -> Result<BasinMap, RunError> {
    let classifier = Classifier::new(scenario, spec.joint, cancel);
    let (columns, rows) = spec.resolution;
    let fates: Result<Vec<Fate>, SolverError> = (0..rows * columns)
        .into_par_iter()
        .map(|cell| {
            cancel
                .check()
                .map_err(|_| SolverError::TimedOut { t: 0.0 })?;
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
    /// Stops a start's run (`Err(TimedOut)`).
    cancel: Cancel,
}

impl<'a> Classifier<'a> {
    /// Classifies starts of `joint`; each run stops with `Err(TimedOut)` once `cancel`
    /// says so.
    pub fn new(scenario: &'a Scenario, joint: usize, cancel: Cancel) -> Self {
        let model = scenario.build_model();
        let exact = (scenario.joints.len() == 1)
            .then(|| Pendulum::of(model.as_ref()))
            .flatten()
            .map(|p| Exact::new(model.as_ref(), p, &scenario.solver, cancel));
        Self {
            scenario,
            model,
            joint,
            exact,
            cancel,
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
    pub(crate) fn saddles_in(&self, (low, high): (f64, f64)) -> Vec<f64> {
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
        let mut steps = 0u32;
        while stepper.t() < horizon {
            let before = stepper.t();
            let theta_before = exact.mirror(stepper.state()[0]);
            stepper.step(model)?;
            steps = steps.wrapping_add(1);
            if steps.is_multiple_of(crate::trajectory::CLOCK_EVERY) {
                let t = stepper.t();
                self.cancel
                    .check()
                    .map_err(|_| SolverError::TimedOut { t })?;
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
        let mut run = Trajectory::new(model, &self.scenario.solver, self.cancel, 0.0, y0, horizon);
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
