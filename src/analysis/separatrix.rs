//! Separatrices of a one-joint arm: the stable and unstable manifolds of each saddle,
//! integrated from the saddle along its eigenvectors (backward in time for the stable
//! ones). The stable manifolds are the boundaries between basins of attraction.

use std::f64::consts::TAU;

use crate::analysis::basins::Pendulum;
use crate::deadline::Cancel;
use crate::model::ArmModel;
use crate::ode::{Settings, SolverError, System};
use crate::trajectory::Trajectory;

/// One branch of a saddle's manifold.
#[derive(Debug, Clone, PartialEq)]
pub struct Separatrix {
    /// A stable manifold (the arm approaches the saddle along it), else unstable.
    pub stable: bool,
    /// The saddle's angle, rad.
    pub saddle: f64,
    /// (θ, θ̇) from the saddle outwards.
    pub points: Vec<(f64, f64)>,
}

/// The arm's field run backwards in time.
struct Backwards<'a>(&'a dyn ArmModel);

impl System for Backwards<'_> {
    fn dimension(&self) -> usize {
        self.0.dimension()
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.0.rhs(-t, y, dy);
        for v in dy.iter_mut() {
            *v = -*v;
        }
    }
}

/// Time step of the manifolds' samples, s.
const STEP: f64 = 2e-3;
/// The least time [`in_view`] follows a branch for, s: with damping as light as 0.2/s an
/// unstable branch comes within 10⁻⁴ of a steady rotation or a well's centre in this.
pub const LEAST_HORIZON: f64 = 100.0;
/// Most samples of one branch.
const MOST: usize = 100_000;

/// The four branches of each saddle in `saddles` (θ on θ̇ = 0, rad) of a one-joint arm
/// with no drive state, followed for at most `horizon` s and until they leave `view`
/// (θ and θ̇ ranges) by a quarter of its size. `Err(TimedOut)` once `cancel` says so
/// (never a branch cut short silently).
pub fn separatrices(
    model: &dyn ArmModel,
    saddles: &[f64],
    view: ((f64, f64), (f64, f64)),
    horizon: f64,
    cancel: Cancel,
) -> Result<Vec<Separatrix>, SolverError> {
    if model.dimension() != 2 {
        return Ok(Vec::new());
    }
    let settings = Settings {
        rtol: 1e-11,
        atol: 1e-11,
        ..Settings::default()
    };
    let ((t0, t1), (w0, w1)) = view;
    let (mt, mw) = (0.25 * (t1 - t0), 0.25 * (w1 - w0));
    let inside = |(theta, omega): (f64, f64)| {
        theta >= t0 - mt && theta <= t1 + mt && omega >= w0 - mw && omega <= w1 + mw
    };
    let mut found = Vec::new();
    for &saddle in saddles {
        found.extend(branches(
            model,
            saddle,
            horizon,
            &settings,
            cancel,
            &|_| Box::new(move |point, _| !inside(point)),
        )?);
    }
    Ok(found)
}

/// Decides, after each sample of a branch (the point and the one before), whether the
/// branch ends there.
type Stop<'a> = Box<dyn FnMut((f64, f64), (f64, f64)) -> bool + 'a>;

/// The four branches of `saddle` (unstable ones first), each sampled every [`STEP`] s for
/// at most `horizon` s or until the stop `ends(stable)` makes for it says so.
fn branches<'a>(
    model: &dyn ArmModel,
    saddle: f64,
    horizon: f64,
    settings: &Settings,
    cancel: Cancel,
    ends: &dyn Fn(bool) -> Stop<'a>,
) -> Result<Vec<Separatrix>, SolverError> {
    let mut found = Vec::new();
    // The Jacobian of (θ̇, θ̈) at the saddle, by central differences.
    let f = |theta: f64, omega: f64| {
        let mut dy = [0.0; 2];
        model.rhs(0.0, &[theta, omega], &mut dy);
        dy[1]
    };
    let h = 1e-6;
    let a = (f(saddle + h, 0.0) - f(saddle - h, 0.0)) / (2.0 * h);
    let b = (f(saddle, h) - f(saddle, -h)) / (2.0 * h);
    // θ̈ ≈ a (θ − θs) + b θ̇: eigenvalues of [[0, 1], [a, b]].
    let discriminant = b * b + 4.0 * a;
    if a <= 0.0 || discriminant <= 0.0 {
        return Ok(found);
    }
    let root = discriminant.sqrt();
    for (stable, lambda) in [(false, 0.5 * (b + root)), (true, 0.5 * (b - root))] {
        for side in [1.0, -1.0] {
            let epsilon = 1e-7 * side;
            let start = [saddle + epsilon, epsilon * lambda];
            let mut points = vec![(saddle, 0.0)];
            let mut stop = ends(stable);
            let mut follow = |system: &dyn System, points: &mut Vec<(f64, f64)>| {
                let mut run = Trajectory::new(system, settings, cancel, 0.0, &start, horizon);
                let mut t = 0.0;
                while t < horizon && points.len() < MOST {
                    if points.len().is_multiple_of(256) {
                        cancel.check().map_err(|_| SolverError::TimedOut { t })?;
                    }
                    t = (t + STEP).min(horizon);
                    let state = match run.state_at(t) {
                        Ok(state) => state,
                        Err(timed_out @ SolverError::TimedOut { .. }) => {
                            return Err(timed_out);
                        }
                        // A branch that blows up ends there.
                        Err(_) => break,
                    };
                    let point = (state[0], state[1]);
                    let before = points[points.len() - 1];
                    points.push(point);
                    if stop(point, before) {
                        break;
                    }
                }
                Ok(())
            };
            if stable {
                follow(&Backwards(model), &mut points)?;
            } else {
                follow(model, &mut points)?;
            }
            found.push(Separatrix {
                stable,
                saddle,
                points,
            });
        }
    }
    Ok(found)
}

/// Every branch of every saddle whose manifolds cross `view`, as the pieces of them inside
/// it (each with one point beyond the edge at either end, so that a clipped line reaches
/// the edge): what a phase plane or basin map draws.
///
/// For an arm of the form θ'' = c − k cos θ − β θ̇ ([`Pendulum`]), which is 2π-periodic in
/// θ, that is the saddle's four branches and all their copies 2πk away, wherever the saddle
/// lies; `saddles` is then not needed. A stable branch is followed (backwards in time)
/// until it has left the view past the θ̇ beyond which it can only run off (θ̇ > (c + k)/β
/// or θ̇ < (c − k)/β), an unstable one for one turn (until it reaches the next copy of
/// the saddle's angle, 2π on: its later turns close in on the steady rotation and, drawn
/// for every copy, would stack into a band) or, where the view's edge comes within the
/// turn after, on to that edge, so that no branch stops in mid-air at the view's end; both for at most `horizon` s and never less
/// than [`LEAST_HORIZON`] (a branch falling into a well spirals in for that long). Other
/// two-state arms get the branches of `saddles`, followed until they
/// leave the view by a quarter of its size. `Err(TimedOut)` once `cancel` says so.
///
/// `pixels` is the view's size in device px (θ across, θ̇ up): each piece keeps the samples
/// that bring it within [`TOLERANCE`] px of the branch ([`thin`]), so a view of many turns
/// costs memory for what can be drawn, not for every sample of every copy.
pub fn in_view(
    model: &dyn ArmModel,
    saddles: &[f64],
    view: ((f64, f64), (f64, f64)),
    pixels: (f64, f64),
    horizon: f64,
    cancel: Cancel,
) -> Result<Vec<Separatrix>, SolverError> {
    if model.dimension() != 2 {
        return Ok(Vec::new());
    }
    let ((t0, t1), (w0, w1)) = view;
    let scale = (pixels.0 / (t1 - t0), pixels.1 / (w1 - w0));
    let Some(pendulum) = Pendulum::of(model) else {
        let raw = separatrices(model, saddles, view, horizon, cancel)?;
        return Ok(raw
            .iter()
            .flat_map(|s| clip(&thin(s, scale), 0.0, view))
            .collect());
    };
    let Some((_, saddle)) = pendulum.equilibria() else {
        return Ok(Vec::new());
    };
    let settings = Settings {
        rtol: 1e-11,
        atol: 1e-11,
        ..Settings::default()
    };
    let horizon = horizon.max(LEAST_HORIZON);
    let Pendulum { c, k, beta } = pendulum;
    let (_, (w0, w1)) = view;
    let escaped = move |(_, omega): (f64, f64)| {
        beta > 0.0
            && ((omega > w1 && omega > (c + k) / beta) || (omega < w0 && omega < (c - k) / beta))
    };
    let ends = |stable: bool| -> Stop<'_> {
        if stable {
            return Box::new(move |point, _| escaped(point));
        }
        // Two turns: a branch that leaves the well goes round to the copy of the saddle's
        // angle two turns on and no further; each copy is then drawn for one turn, or to
        // the view's edge within the next ([`turn_length`]). Its later turns close in on the
        // steady rotation, and with every copy θs + 2πk drawn they would stack into a dark
        // band; a branch that falls into the well never gets there and spirals in for the
        // whole horizon.
        Box::new(move |(theta, _), _| (theta - saddle).abs() >= 2.0 * TAU)
    };
    let raw = branches(model, saddle, horizon, &settings, cancel, &ends)?;
    let mut pieces = Vec::new();
    for branch in &raw {
        let (low, high) = branch
            .points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p.0), h.max(p.0))
            });
        let from = ((t0 - high) / TAU).floor() as i64;
        let to = ((t1 - low) / TAU).ceil() as i64;
        // Most copies are cut after one turn; those the view's edge comes near are cut
        // at the edge (`turn_length`). The one-turn cut is thinned once.
        let once = thin(&cut(branch, TAU), scale);
        for turns in from..=to {
            cancel
                .check()
                .map_err(|_| SolverError::TimedOut { t: 0.0 })?;
            let shift = TAU * turns as f64;
            let keep = turn_length(branch, shift, view);
            if keep == TAU {
                pieces.extend(clip(&once, shift, view));
            } else {
                pieces.extend(clip(&thin(&cut(branch, keep), scale), shift, view));
            }
        }
    }
    Ok(pieces)
}

/// The least error, device px, a thinned branch keeps from the branch: a fifth of what
/// the drawers' own simplification allows (0.05 px), so thinning never shows.
pub const TOLERANCE: f64 = 0.01;

/// `branch` with the samples dropped that lie within [`TOLERANCE`] px of the chord through
/// their kept neighbours, at `scale` px per rad and per rad/s.
fn thin(branch: &Separatrix, scale: (f64, f64)) -> Separatrix {
    Separatrix {
        stable: branch.stable,
        saddle: branch.saddle,
        points: crate::polyline::thinned(&branch.points, TOLERANCE, scale),
    }
}

/// How far an unstable `branch` (followed for up to two turns) is drawn, as its copy moved
/// by `shift` is drawn: one turn, to the next copy of its saddle's angle, unless the view's
/// edge comes within the turn after; then on to that edge, so that the last copy in view
/// runs out of the frame rather than stopping in mid-air. (Every copy drawn for two turns
/// would stack near the steady rotation.) Stable branches and branches that never turn are
/// kept whole ([`cut`] keeps them for any length).
fn turn_length(branch: &Separatrix, shift: f64, view: ((f64, f64), (f64, f64))) -> f64 {
    let Some(&(last, _)) = branch.points.last() else {
        return TAU;
    };
    let turned = last - branch.saddle;
    if branch.stable || turned.abs() < TAU {
        return TAU;
    }
    let direction = turned.signum();
    let ((t0, t1), _) = view;
    let edge = if direction > 0.0 { t1 } else { t0 };
    // How far past the saddle's copy the view's edge stands, along the turning.
    let to_edge = direction * (edge - (branch.saddle + shift));
    if to_edge > TAU && to_edge <= 2.0 * TAU {
        to_edge
    } else {
        TAU
    }
}

/// An unstable `branch` up to the first sample `keep` rad past its saddle along its
/// turning; stable branches and branches that never turn a whole turn whole.
fn cut(branch: &Separatrix, keep: f64) -> Separatrix {
    let Some(&(last, _)) = branch.points.last() else {
        return branch.clone();
    };
    let turned = last - branch.saddle;
    if branch.stable || turned.abs() < TAU {
        return branch.clone();
    }
    let direction = turned.signum();
    let end = branch
        .points
        .iter()
        .position(|&(theta, _)| direction * (theta - branch.saddle) >= keep)
        .map_or(branch.points.len(), |i| i + 1);
    Separatrix {
        points: branch.points[..end].to_vec(),
        ..branch.clone()
    }
}

/// The pieces of `branch`, moved by `shift` in θ, inside `view`, each with its neighbours
/// beyond the edge.
fn clip(branch: &Separatrix, shift: f64, view: ((f64, f64), (f64, f64))) -> Vec<Separatrix> {
    let ((t0, t1), (w0, w1)) = view;
    let inside =
        |(theta, omega): (f64, f64)| theta >= t0 && theta <= t1 && omega >= w0 && omega <= w1;
    let points: Vec<(f64, f64)> = branch
        .points
        .iter()
        .map(|&(theta, omega)| (theta + shift, omega))
        .collect();
    let mut pieces = Vec::new();
    let mut i = 0;
    while i < points.len() {
        if !inside(points[i]) {
            i += 1;
            continue;
        }
        let first = i.saturating_sub(1);
        while i < points.len() && inside(points[i]) {
            i += 1;
        }
        let last = i.min(points.len() - 1);
        pieces.push(Separatrix {
            stable: branch.stable,
            saddle: branch.saddle + shift,
            points: points[first..=last].to_vec(),
        });
    }
    pieces
}
