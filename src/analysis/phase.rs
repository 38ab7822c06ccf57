//! Phase-plane portraits (the paper's Figures 1–5): the direction field of one joint's
//! (θ, θ̇) plane, trajectories from chosen starts, and the equilibria on θ' = 0 (with static
//! friction at the joint, the stretches of θ' = 0 where it holds the arm instead: dry
//! friction turns isolated equilibria into intervals).
//!
//! For an arm of several joints the plane is a slice: the other joints are held at the
//! scenario's initial state while the field is sampled, and the trajectories are full runs
//! of the arm from that state with the chosen joint's start replaced.

use crate::analysis::rotation::{Rotation, orbit, steady_rotation};
use crate::analysis::separatrix::{Separatrix, in_view};
use crate::deadline::Cancel;
use crate::model::ArmModel;
use crate::ode::SolverError;
use crate::scenario::{Phase, Scenario};
use crate::trajectory::RunError;
use crate::trajectory::Trajectory;

/// One arrow of the field: its foot and the derivative (θ', θ'') there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrow {
    /// θ, rad.
    pub theta: f64,
    /// θ', rad/s.
    pub omega: f64,
    /// dθ/dt, rad/s.
    pub(crate) d_theta: f64,
    /// dθ'/dt, rad/s².
    pub(crate) d_omega: f64,
}

/// A point on θ' = 0 where θ'' = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// θ, rad.
    pub theta: f64,
    /// θ'' falls through zero here: a well's centre rather than a saddle.
    pub stable: bool,
}

/// A trajectory in the plane.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseCurve {
    /// Initial (θ, θ'), rad and rad/s.
    pub start: (f64, f64),
    /// (θ, θ̇) samples in time order.
    pub points: Vec<(f64, f64)>,
    /// The time of each sample, s.
    pub times: Vec<f64>,
}

/// Everything a phase-plane figure shows.
#[derive(Debug, Clone, PartialEq)]
pub struct PhasePortrait {
    pub spec: Phase,
    pub arrows: Vec<Arrow>,
    pub curves: Vec<PhaseCurve>,
    pub equilibria: Vec<Equilibrium>,
    /// Intervals [θ_low, θ_high] of θ' = 0 where static friction holds the joint, rad.
    pub held: Vec<(f64, f64)>,
    /// Stable and unstable manifolds of the saddles in view (one-joint arms).
    pub separatrices: Vec<Separatrix>,
    /// One turn (θ, θ̇) of each steady rotation the trajectories end in (one-joint arms).
    pub rotations: Vec<(Rotation, Vec<(f64, f64)>)>,
    /// What the field is a slice of, when it is one ("field at $t$ = 0 s; joint 2 held at
    /// its start"): a time-varying drive, other joints, or a drive's own state. Written as a
    /// figure's label markup, `$…$` around math symbols (see `draw::text::spans`).
    pub slice: Option<String>,
}

/// Samples of each trajectory per simulated second, at least.
const CURVE_SAMPLES_PER_SECOND: f64 = 200.0;
/// Sample times (s) and (θ, θ̇) of a trajectory.
type Samples = (Vec<f64>, Vec<(f64, f64)>);

/// Samples of one turn of a steady rotation.
const ORBIT_SAMPLES: usize = 2000;
/// Most samples of one trajectory.
const MAX_CURVE_SAMPLES: f64 = 1_000_000.0;

/// Times and (θ, θ̇) of joint `j` from `y0` over [0, `end`], at steps h that keep the sag
/// of a chord, |p''| h² / 8 with p the point in pixels (`per_unit` px per rad and per
/// rad/s), within a quarter pixel; |p''| is estimated from the last step's change of
/// velocity.
fn sample_curve(
    scenario: &Scenario,
    model: &dyn ArmModel,
    y0: &[f64],
    j: usize,
    end: f64,
    per_unit: (f64, f64),
    cancel: Cancel,
) -> Result<Samples, RunError> {
    let fail = |reason| RunError {
        file: scenario.path.clone(),
        reason,
    };
    // Over 5000 s the sample cap wins over the rate (and clamping stays well-formed).
    let shortest = end / MAX_CURVE_SAMPLES;
    let longest = (1.0 / CURVE_SAMPLES_PER_SECOND).max(shortest);
    let mut trajectory = Trajectory::new(model, &scenario.solver, cancel, 0.0, y0, end);
    let mut derivative = vec![0.0; y0.len()];
    // Velocity on screen, px/s.
    let mut velocity = |t: f64, state: &[f64]| {
        model.rhs(t, state, &mut derivative);
        (
            derivative[2 * j] * per_unit.0,
            derivative[2 * j + 1] * per_unit.1,
        )
    };
    let first = trajectory.state_at(0.0).map_err(fail)?;
    let mut points = vec![(first[2 * j], first[2 * j + 1])];
    let mut times = vec![0.0];
    let mut last_velocity = velocity(0.0, first);
    let (mut t, mut h) = (0.0, shortest.max(1e-4 * longest));
    while t < end {
        // Samples that need no step do not read the clock in the trajectory.
        if points.len().is_multiple_of(256) {
            cancel
                .check()
                .map_err(|_| fail(SolverError::TimedOut { t }))?;
        }
        let next = (t + h).min(end);
        let state = trajectory.state_at(next).map_err(fail)?;
        points.push((state[2 * j], state[2 * j + 1]));
        times.push(next);
        let v = velocity(next, state);
        let step = next - t;
        let acceleration = (v.0 - last_velocity.0).hypot(v.1 - last_velocity.1) / step;
        // Sag ≤ ¼ px: h ≤ √(2 / |p''|), growing by at most 2× a step.
        let allowed = if acceleration > 0.0 {
            (2.0 / acceleration).sqrt()
        } else {
            longest
        };
        h = allowed.min(2.0 * step).clamp(shortest, longest);
        (t, last_velocity) = (next, v);
    }
    Ok((times, points))
}
/// Points on θ' = 0 scanned for sign changes of θ'': at least this many, and at least
/// [`SCAN_PER_TURN`] a turn, so a view of many turns finds every well and saddle (a fixed
/// 4000 missed most of them over 10 000 turns).
const EQUILIBRIUM_SCAN: usize = 4000;
const SCAN_PER_TURN: f64 = 64.0;

/// Computes the portrait `spec` asks for, at t = 0 of `scenario`; `Err(TimedOut)` once
/// `cancel` says so.
pub fn portrait(
    scenario: &Scenario,
    spec: &Phase,
    cancel: Cancel,
) -> Result<PhasePortrait, RunError> {
    portrait_at(scenario, spec, (4096.0, 4096.0), cancel)
}

/// The portrait for a plane drawn at most `pixels` (device px across θ and θ̇) large: its
/// trajectories are sampled so that chords stay within a quarter pixel of the curve there.
pub fn portrait_at(
    scenario: &Scenario,
    spec: &Phase,
    pixels: (f64, f64),
    cancel: Cancel,
) -> Result<PhasePortrait, RunError> {
    let model = scenario.build_model();
    let model: &dyn ArmModel = model.as_ref();
    let base = scenario.initial_state();
    let j = spec.joint;
    let mut state = base.clone();
    let mut derivative = vec![0.0; base.len()];
    let mut acceleration = |theta: f64, omega: f64| {
        state[2 * j] = theta;
        state[2 * j + 1] = omega;
        model.rhs(0.0, &state, &mut derivative);
        (derivative[2 * j], derivative[2 * j + 1])
    };
    let arrows = field_arrows(spec, &mut acceleration);
    let (equilibria, held) = if scenario.joints[j].drive.friction.sticks() {
        (Vec::new(), held_intervals(scenario, model, &base, spec))
    } else {
        let equilibria = equilibria_on_axis(spec.theta, |theta| acceleration(theta, 0.0).1);
        (equilibria, Vec::new())
    };
    let end = scenario.frame_clock().end();
    let per_unit = (
        pixels.0 / (spec.theta.1 - spec.theta.0),
        pixels.1 / (spec.omega.1 - spec.omega.0),
    );
    let (curves, rotations) = trace_curves(scenario, model, &base, spec, per_unit, cancel)?;
    let time_varying = scenario.joints.iter().any(|joint| joint.drive.reads_time());
    let manifolds = if spec.separatrices && scenario.joints.len() == 1 && !time_varying {
        let saddles: Vec<f64> = equilibria
            .iter()
            .filter(|e| !e.stable)
            .map(|e| e.theta)
            .collect();
        in_view(
            model,
            &saddles,
            (spec.theta, spec.omega),
            pixels,
            end,
            cancel,
        )
        .map_err(|reason| RunError {
            file: scenario.path.clone(),
            reason,
        })?
    } else {
        Vec::new()
    };
    Ok(PhasePortrait {
        spec: spec.clone(),
        arrows,
        curves,
        equilibria,
        held,
        slice: slice_note(scenario, j),
        rotations,
        separatrices: manifolds,
    })
}

/// The field's arrows at the centres of `spec.arrows` cells, row by row from the lowest
/// θ̇; `acceleration(θ, θ̇)` gives (θ', θ'').
fn field_arrows(spec: &Phase, acceleration: &mut impl FnMut(f64, f64) -> (f64, f64)) -> Vec<Arrow> {
    let (columns, rows) = spec.arrows;
    let mut arrows = Vec::with_capacity((columns * rows) as usize);
    for row in 0..rows {
        for column in 0..columns {
            let theta = cell_centre(spec.theta, column, columns);
            let omega = cell_centre(spec.omega, row, rows);
            let (d_theta, d_omega) = acceleration(theta, omega);
            arrows.push(Arrow {
                theta,
                omega,
                d_theta,
                d_omega,
            });
        }
    }
    arrows
}

/// The stretches of θ' = 0 where static friction at the plane's joint holds the arm at
/// rest: the holding torque stays below the breakaway torque.
fn held_intervals(
    scenario: &Scenario,
    model: &dyn ArmModel,
    base: &[f64],
    spec: &Phase,
) -> Vec<(f64, f64)> {
    let j = spec.joint;
    let breakaway = scenario.joints[j].drive.friction.breakaway;
    let mut at_rest = base.to_vec();
    intervals_on_axis(spec.theta, |theta| {
        at_rest[2 * j] = theta;
        at_rest[2 * j + 1] = 0.0;
        let holding = model.signals(0.0, &at_rest)[j].friction;
        holding.abs() < breakaway * (1.0 - 1e-9)
    })
}

/// Steady rotations found at the trajectories' ends, one per direction, each with one
/// turn of its orbit.
type Rotations = Vec<(Rotation, Vec<(f64, f64)>)>;

/// Each trajectory of `spec` from `base` with the plane's joint started at its start,
/// sampled for `per_unit` px per rad and per rad/s, and the steady rotations they end in.
fn trace_curves(
    scenario: &Scenario,
    model: &dyn ArmModel,
    base: &[f64],
    spec: &Phase,
    per_unit: (f64, f64),
    cancel: Cancel,
) -> Result<(Vec<PhaseCurve>, Rotations), RunError> {
    let j = spec.joint;
    let end = scenario.frame_clock().end();
    let mut curves = Vec::with_capacity(spec.trajectories.len());
    let mut rotations: Rotations = Vec::new();
    for &start in &spec.trajectories {
        let mut y0 = base.to_vec();
        y0[2 * j] = start.0;
        y0[2 * j + 1] = start.1;
        let (times, points) = sample_curve(scenario, model, &y0, j, end, per_unit, cancel)?;
        let mut last = y0.clone();
        if let Some(&(theta, omega)) = points.last() {
            (last[2 * j], last[2 * j + 1]) = (theta, omega);
        }
        if let Some(rotation) = steady_rotation(model, &last, end)
            && !rotations
                .iter()
                .any(|(r, _)| r.mean_velocity.signum() == rotation.mean_velocity.signum())
        {
            rotations.push((rotation, orbit(model, &rotation, ORBIT_SAMPLES)));
        }
        curves.push(PhaseCurve {
            start,
            points,
            times,
        });
    }
    Ok((curves, rotations))
}

/// Says what the plane of joint `j` holds fixed, or `None` when the field is the whole
/// autonomous state of a one-joint arm.
fn slice_note(scenario: &Scenario, j: usize) -> Option<String> {
    let mut parts = Vec::new();
    let reads_time = scenario.joints.iter().any(|joint| joint.drive.reads_time());
    if reads_time {
        parts.push("field at $t$ = 0 s".to_string());
    }
    let joints = scenario.joints.len();
    if joints > 1 {
        let others: Vec<String> = (0..joints)
            .filter(|&i| i != j)
            .map(|i| (i + 1).to_string())
            .collect();
        let noun = if others.len() == 1 { "joint" } else { "joints" };
        parts.push(format!("{noun} {} held at the start", others.join(", ")));
    }
    if scenario.joints.iter().any(|joint| joint.drive.has_state()) {
        parts.push("drive state (current, integral) held at the start".to_string());
    }
    (!parts.is_empty()).then(|| format!("slice: {}", parts.join("; ")))
}

/// The intervals of `range` where `inside` holds, by a scan refined by bisection at the ends.
fn intervals_on_axis(
    (low, high): (f64, f64),
    mut inside: impl FnMut(f64) -> bool,
) -> Vec<(f64, f64)> {
    let at = |k: usize| low + (high - low) * k as f64 / EQUILIBRIUM_SCAN as f64;
    let edge = |mut outside: f64, mut within: f64, inside: &mut dyn FnMut(f64) -> bool| {
        for _ in 0..60 {
            let middle = 0.5 * (outside + within);
            if inside(middle) {
                within = middle;
            } else {
                outside = middle;
            }
        }
        within
    };
    let mut found = Vec::new();
    let mut start: Option<f64> = inside(low).then_some(low);
    for k in 1..=EQUILIBRIUM_SCAN {
        let (a, b) = (at(k - 1), at(k));
        let now = inside(b);
        match (start, now) {
            (None, true) => start = Some(edge(a, b, &mut inside)),
            (Some(from), false) => {
                found.push((from, edge(b, a, &mut inside)));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(from) = start {
        found.push((from, high));
    }
    found
}

/// The centre of cell `i` of `count` equal cells spanning `range`.
fn cell_centre((low, high): (f64, f64), i: u32, count: u32) -> f64 {
    low + (high - low) * (f64::from(i) + 0.5) / f64::from(count)
}

/// Zeros of `f` on `range`, by a scan for sign changes refined by bisection.
fn equilibria_on_axis((low, high): (f64, f64), mut f: impl FnMut(f64) -> f64) -> Vec<Equilibrium> {
    // A view spans at most 10 000 turns (checked), so at most 640 000 points.
    let turns = (high - low) / std::f64::consts::TAU;
    let scan = EQUILIBRIUM_SCAN.max((SCAN_PER_TURN * turns).ceil() as usize);
    let at = |k: usize| low + (high - low) * k as f64 / scan as f64;
    let mut found = Vec::new();
    let mut previous = f(at(0));
    for k in 1..=scan {
        let (a, b) = (at(k - 1), at(k));
        let value = f(b);
        if previous == 0.0 && k == 1 {
            found.push(Equilibrium {
                theta: a,
                stable: value < 0.0,
            });
        }
        if previous * value < 0.0 || (value == 0.0 && previous != 0.0) {
            let stable = previous > 0.0;
            let (mut left, mut right) = (a, b);
            let mut left_value = previous;
            for _ in 0..100 {
                let middle = 0.5 * (left + right);
                if middle <= left || middle >= right {
                    break;
                }
                let middle_value = f(middle);
                if (middle_value < 0.0) == (left_value < 0.0) && middle_value != 0.0 {
                    left = middle;
                    left_value = middle_value;
                } else {
                    right = middle;
                }
            }
            found.push(Equilibrium {
                theta: 0.5 * (left + right),
                stable,
            });
        }
        previous = value;
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;
    use std::path::Path;

    fn one_joint(torque: f64) -> Scenario {
        Scenario::parse(
            &format!("duration = 2\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\ntorque = {torque}\n"),
            Path::new("p.toml"),
        )
        .unwrap()
    }

    fn spec(theta: (f64, f64)) -> Phase {
        Phase {
            joint: 0,
            theta,
            omega: (-3.0, 3.0),
            arrows: (4, 3),
            trajectories: vec![(0.0, 1.0)],
            separatrices: true,
        }
    }

    #[test]
    fn equilibria_are_where_torque_balances_gravity_in_every_period() {
        // τ = m g L cos θ: θ = ±arccos(τ / (m g L)) + 2πk; stable below the horizontal.
        let scenario = one_joint(4.0);
        let portrait = portrait(&scenario, &spec((-7.0, 7.0)), Cancel::never()).unwrap();
        let root = (4.0f64 / 9.81).acos();
        let mut expected: Vec<(f64, bool)> = (-2..=2)
            .flat_map(|k| {
                [
                    (root + 2.0 * PI * f64::from(k), false),
                    (-root + 2.0 * PI * f64::from(k), true),
                ]
            })
            .filter(|(theta, _)| (-7.0..=7.0).contains(theta))
            .collect();
        expected.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(
            portrait.equilibria.len(),
            expected.len(),
            "{:?}",
            portrait.equilibria
        );
        for (found, (theta, stable)) in portrait.equilibria.iter().zip(&expected) {
            assert!((found.theta - theta).abs() < 1e-9, "{found:?} vs {theta}");
            assert_eq!(found.stable, *stable, "{found:?}");
        }
        // A motor stronger than m g L has none.
        assert!(portrait_of(one_joint(50.0)).equilibria.is_empty());
    }

    #[test]
    fn a_view_of_the_most_turns_finds_both_equilibria_of_every_turn() {
        let scenario = one_joint(4.0);
        let half = 10_000.0 * PI;
        let mut plane = spec((-half, half));
        plane.separatrices = false;
        let portrait = portrait(&scenario, &plane, Cancel::never()).unwrap();
        // ±arccos(τ / m g L) + 2πk inside ±10 000π: 10 000 of each (a fixed scan of 4000
        // points, 15.7 rad apart, missed most).
        let stable = portrait.equilibria.iter().filter(|e| e.stable).count();
        assert_eq!(
            (stable, portrait.equilibria.len() - stable),
            (10_000, 10_000)
        );
    }

    fn portrait_of(scenario: Scenario) -> PhasePortrait {
        portrait(&scenario, &spec((-7.0, 7.0)), Cancel::never()).unwrap()
    }

    #[test]
    fn arrows_are_the_right_hand_side_on_a_centred_grid() {
        let portrait = portrait(&one_joint(0.0), &spec((-2.0, 2.0)), Cancel::never()).unwrap();
        assert_eq!(portrait.arrows.len(), 12);
        let first = portrait.arrows[0];
        assert_eq!((first.theta, first.omega), (-1.5, -2.0));
        assert_eq!(first.d_theta, -2.0);
        let expected = -9.81 * (-1.5f64).cos() - 0.2 * -2.0;
        assert!((first.d_omega - expected).abs() < 1e-12);
    }

    #[test]
    fn curves_start_where_asked_and_follow_the_run() {
        let portrait = portrait(&one_joint(0.0), &spec((-2.0, 2.0)), Cancel::never()).unwrap();
        let curve = &portrait.curves[0];
        assert_eq!(curve.points[0], (0.0, 1.0));
        // At least 200 samples a second, in time order, to the end of the run.
        assert!(curve.points.len() >= 401, "{}", curve.points.len());
        assert_eq!(curve.times.len(), curve.points.len());
        assert!(curve.times.windows(2).all(|w| w[0] < w[1]));
        assert!(
            curve
                .times
                .windows(2)
                .all(|w| w[1] - w[0] <= 1.0 / 200.0 + 1e-12)
        );
        assert_eq!(*curve.times.last().unwrap(), 2.0);
    }
}
