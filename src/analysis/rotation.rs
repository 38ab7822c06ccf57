//! The steady rotation of a one-joint arm, exactly: the periodic orbit θ(t + T) = θ(t) ± 2π
//! as a fixed point of the return map on the section θ ≡ θ₀ (mod 2π), found by a secant
//! iteration on ω with crossings located in the integrator's dense output. The paper's
//! estimate τ/(B m L²) and a window average both miss it (by 0.76 % and 4 % for Figure 2).

use serde::Serialize;

use crate::model::ArmModel;
use crate::ode::{self, Settings};

/// A periodic rotation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rotation {
    /// Time of one turn, s.
    pub period: f64,
    /// 2π / period with the turn's sign, rad/s.
    pub mean_velocity: f64,
    /// A point (θ, θ̇) of the orbit, rad and rad/s, at `time` s (not in the summary).
    #[serde(skip)]
    pub point: (f64, f64),
    #[serde(skip)]
    pub time: f64,
}

/// Tolerances of the orbit's own runs: tighter than any scenario's.
const TOLERANCE: f64 = 1e-13;
/// Secant iterations at most.
const ITERATIONS: usize = 60;

/// The rotation the run of a one-joint arm ends in, from its last state `y` (at time
/// `t`), or `None` when it does not end rotating, when the arm has several joints or a
/// drive with state of its own, or when the drive depends on time (no periodic orbit).
pub(crate) fn steady_rotation(model: &dyn ArmModel, y: &[f64], t: f64) -> Option<Rotation> {
    if model.dimension() != 2 || model.arm().joint_count() != 1 {
        return None;
    }
    if model.drive().joints().iter().any(|j| j.reads_time()) {
        return None;
    }
    let (theta, omega) = (y[0], y[1]);
    if omega == 0.0 || !omega.is_finite() {
        return None;
    }
    let sign = omega.signum();
    let map = |omega: f64| return_map(model, theta, omega, sign, t);
    // A few turns first: a run still far from its orbit, or one that stops, is not rotating.
    let (mut a, mut pa) = (omega, map(omega)?);
    for _ in 0..3 {
        let next = pa.0;
        let p = map(next)?;
        (a, pa) = (next, p);
    }
    let (mut b, mut pb) = (pa.0, map(pa.0)?);
    for _ in 0..ITERATIONS {
        let (ga, gb) = (pa.0 - a, pb.0 - b);
        if gb.abs() <= 1e-14 * b.abs() || ga == gb {
            break;
        }
        let next = b - gb * (b - a) / (gb - ga);
        let p = map(next)?;
        (a, pa, b, pb) = (b, pb, next, p);
    }
    if (pb.0 - b).abs() > 1e-10 * b.abs() {
        return None;
    }
    Some(Rotation {
        period: pb.1,
        mean_velocity: sign * std::f64::consts::TAU / pb.1,
        point: (theta, b),
        time: t,
    })
}

/// `count` + 1 points (θ, θ̇) of one turn of `rotation`, evenly spaced in time.
pub fn orbit(model: &dyn ArmModel, rotation: &Rotation, count: usize) -> Vec<(f64, f64)> {
    let settings = Settings {
        rtol: TOLERANCE,
        atol: TOLERANCE,
        ..Settings::default()
    };
    let (t0, t1) = (rotation.time, rotation.time + rotation.period);
    let start = [rotation.point.0, rotation.point.1];
    let mut run = crate::trajectory::Trajectory::new(
        model,
        &settings,
        crate::deadline::Cancel::never(),
        t0,
        &start,
        t1,
    );
    (0..=count)
        .filter_map(|k| {
            let t = t0 + (t1 - t0) * k as f64 / count as f64;
            run.state_at(t).ok().map(|s| (s[0], s[1]))
        })
        .collect()
}

/// From (θ₀, ω) at `t0`, the velocity and the time when θ first reaches θ₀ + 2π·`sign`;
/// `None` if the arm turns back first or the run fails.
fn return_map(
    model: &dyn ArmModel,
    theta: f64,
    omega: f64,
    sign: f64,
    t0: f64,
) -> Option<(f64, f64)> {
    let settings = Settings {
        rtol: TOLERANCE,
        atol: TOLERANCE,
        ..Settings::default()
    };
    let target = theta + sign * std::f64::consts::TAU;
    // A turn slower than this is no steady rotation.
    let horizon = t0 + 1e3;
    let mut stepper = ode::stepper(model, &settings, t0, &[theta, omega], horizon);
    let mut buffer = [0.0; 2];
    loop {
        let before = stepper.t();
        stepper.step(model).ok()?;
        let state = stepper.state();
        if state[1] * sign <= 0.0 || stepper.t() >= horizon {
            return None;
        }
        if (state[0] - target) * sign >= 0.0 {
            // The crossing lies in this step: bisection on θ(t) − target in dense output.
            let (mut low, mut high) = (before, stepper.t());
            for _ in 0..200 {
                let middle = 0.5 * (low + high);
                if middle <= low || middle >= high {
                    break;
                }
                stepper.interpolate(model, middle, &mut buffer);
                if (buffer[0] - target) * sign >= 0.0 {
                    high = middle;
                } else {
                    low = middle;
                }
            }
            stepper.interpolate(model, high, &mut buffer);
            return Some((buffer[1], high - t0));
        }
    }
}
