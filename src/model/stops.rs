//! Joint stops of the rigid model: a joint coordinate qᵢ kept in [loᵢ, hiᵢ] by impacts and,
//! at rest against a stop, by a constraint (Pfeiffer & Glocker's rigid unilateral contact,
//! restricted to the joint's own coordinate).
//!
//! # Impact
//!
//! An impulsive torque p at joint i alone (the stop's) changes the joint rates by
//! Δq̇ = M⁻¹ eᵢ p, M the mass matrix at the impact pose (rotor inertias included). Newton's
//! restitution law q̇ᵢ⁺ = −e q̇ᵢ⁻ fixes p = −(1 + e) q̇ᵢ⁻ / (M⁻¹)ᵢᵢ, so
//!
//!   Δq̇ = −(1 + e) q̇ᵢ⁻ M⁻¹eᵢ / (M⁻¹)ᵢᵢ,   ΔT = −(1 − e²) (q̇ᵢ⁻)² / (2 (M⁻¹)ᵢᵢ) ≤ 0:
//!
//! the kinetic energy of the chain's motion along M⁻¹eᵢ loses exactly the fraction 1 − e²
//! and the rest of it keeps its energy; nothing is ever gained for e in [0, 1]. M⁻¹eᵢ is
//! the model's [`Dynamics::response`] to a unit torque at joint i, so no matrix is formed.
//! With other joints already held, their stops act in the same impact: the impulses p on
//! the set C of constrained joints solve (M⁻¹)_CC p = q̇_C⁺ − q̇_C⁻ with the held joints'
//! q̇⁺ = 0, and a held joint whose stop would have to pull (σ p < 0) is let go first. Their
//! rates are zero before and after, so ΔT is still −(1 − e²)/2 times a positive quadratic.
//!
//! # Holding
//!
//! Below the capture speed (or for e = 0) the joint stays at its stop: q̇ᵢ = 0 and the
//! stop's torque λ keeps q̈ᵢ = 0. With q̈⁰ the accelerations without it,
//! λ = −q̈⁰ᵢ / (M⁻¹)ᵢᵢ and q̈ = q̈⁰ + λ M⁻¹eᵢ (for several held joints, (M⁻¹)_HH λ = −q̈⁰_H).
//! A stop can only push: σλ ≥ 0, σ = +1 at the lower stop and −1 at the upper one. The
//! event function of a held joint is σλ; when it reaches zero the joint is let go.

use nalgebra::{DMatrix, DVector};

use super::RigidModel;
use crate::drive::Dynamics;
use crate::ode::{Events, Impact, System};

/// The restitution of a stop when a scenario gives none: a stop that absorbs the impact.
pub const DEFAULT_RESTITUTION: f64 = 0.0;
/// The impact speed below which a stop holds its joint instead of bouncing it, rad/s: it
/// ends the endless series of ever smaller bounces of a joint pressed against its stop.
pub const DEFAULT_CAPTURE_SPEED: f64 = 0.01;

/// One joint's stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointStop {
    /// lo and hi of the joint coordinate qᵢ, rad (lower < upper).
    pub lower: f64,
    pub upper: f64,
    /// e in q̇⁺ = −e q̇⁻, in [0, 1].
    pub restitution: f64,
    /// Impacts slower than this hold the joint (rad/s).
    pub capture_speed: f64,
}

/// Which stop of a joint: event 2i is joint i's lower stop, 2i + 1 its upper one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Lower,
    Upper,
}

impl Side {
    /// The side of event `k`.
    pub fn of(k: usize) -> Self {
        if k.is_multiple_of(2) {
            Side::Lower
        } else {
            Side::Upper
        }
    }

    /// σ: the direction the stop pushes the joint, +1 or −1.
    pub fn sign(self) -> f64 {
        match self {
            Side::Lower => 1.0,
            Side::Upper => -1.0,
        }
    }

    pub fn limit(self, stop: &JointStop) -> f64 {
        match self {
            Side::Lower => stop.lower,
            Side::Upper => stop.upper,
        }
    }
}

/// (M⁻¹)_CC of the joints `joints` (relative coordinates) and the columns M⁻¹eⱼ as θ''
/// (absolute), one per joint.
fn coupling<D: Dynamics + ?Sized>(
    model: &D,
    y: &[f64],
    joints: &[usize],
) -> (DMatrix<f64>, Vec<Vec<f64>>) {
    let n = model.arm().links.len();
    let coordinates = model.coordinates();
    let columns: Vec<Vec<f64>> = joints
        .iter()
        .map(|&j| {
            let mut column = vec![0.0; n];
            model.response(y, j, &mut column);
            column
        })
        .collect();
    let matrix = DMatrix::from_fn(joints.len(), joints.len(), |a, b| {
        coordinates.of(&columns[b], joints[a])
    });
    (matrix, columns)
}

/// Torques (or impulses) x at `joints` with (M⁻¹)_CC x = `right`, added to the rates (or
/// accelerations) at y[offset], y[offset + 2], … as Σ x_b M⁻¹e_b. Returns x, or `None` if
/// the joints' coupling is singular (it never is for an arm with inertia in every link).
fn apply<D: Dynamics + ?Sized>(
    model: &D,
    y: &[f64],
    joints: &[usize],
    right: &[f64],
    (target, offset): (&mut [f64], usize),
) -> Option<Vec<f64>> {
    let (matrix, columns) = coupling(model, y, joints);
    let x = if let [single] = right {
        vec![single / matrix[(0, 0)]]
    } else {
        let solution = matrix.lu().solve(&DVector::from_column_slice(right))?;
        solution.iter().copied().collect()
    };
    for (column, &amount) in columns.iter().zip(&x) {
        for (k, value) in column.iter().enumerate() {
            target[2 * k + offset] += amount * value;
        }
    }
    Some(x)
}

/// An impact of joint `joint` on its stop with restitution `restitution`, every joint of
/// `held` kept at rest: the rates in `y` jump (module documentation). Returns the impulse
/// at `joint` (N·m·s) and the held joints that let go because their stop would have had to
/// pull.
pub fn impact<D: Dynamics + ?Sized>(
    model: &D,
    y: &mut [f64],
    joint: usize,
    restitution: f64,
    held: &[(usize, Side)],
) -> (f64, Vec<usize>) {
    let coordinates = model.coordinates();
    let mut held = held.to_vec();
    let mut released = Vec::new();
    let before = y.to_vec();
    loop {
        let joints: Vec<usize> = std::iter::once(joint)
            .chain(held.iter().map(|&(j, _)| j))
            .collect();
        let right: Vec<f64> = joints
            .iter()
            .enumerate()
            .map(|(c, &j)| {
                let rate = coordinates.rate(&before, j);
                if c == 0 {
                    -(1.0 + restitution) * rate
                } else {
                    -rate
                }
            })
            .collect();
        y.copy_from_slice(&before);
        let Some(impulses) = apply(model, &before, &joints, &right, (y, 1)) else {
            return (0.0, released);
        };
        let pulling = held
            .iter()
            .zip(&impulses[1..])
            .position(|(&(_, side), &p)| side.sign() * p < 0.0);
        match pulling {
            Some(c) => released.push(held.remove(c).0),
            None => return (impulses[0], released),
        }
    }
}

/// Sets joint `joint`'s qᵢ (`offset` 0) or q̇ᵢ (`offset` 1) in the absolute state `y` to
/// `value` exactly, moving links i … n (`links` = n) together.
fn set_joint(y: &mut [f64], links: usize, joint: usize, offset: usize, value: f64) {
    let base = if joint > 0 {
        y[2 * (joint - 1) + offset]
    } else {
        0.0
    };
    let old = y[2 * joint + offset];
    let new = base + value;
    y[2 * joint + offset] = new;
    for m in (joint + 1)..links {
        y[2 * m + offset] += new - old;
    }
}

/// The joints held at a stop in mode `engaged` (two flags per joint), with their sides.
fn held_joints(engaged: &[bool]) -> Vec<(usize, Side)> {
    engaged
        .iter()
        .enumerate()
        .filter(|&(_, &on)| on)
        .map(|(k, _)| (k / 2, Side::of(k)))
        .collect()
}

impl RigidModel {
    /// dy with the joints `held` kept at q̈ = 0; the stops' torques σλ (N·m, ≥ 0 while they
    /// push), one per held joint.
    fn hold(&self, t: f64, y: &[f64], held: &[(usize, Side)], dy: &mut [f64]) -> Vec<f64> {
        self.rhs(t, y, dy);
        if held.is_empty() {
            return Vec::new();
        }
        let coordinates = self.coordinates();
        let joints: Vec<usize> = held.iter().map(|&(j, _)| j).collect();
        let right: Vec<f64> = joints
            .iter()
            .map(|&j| -coordinates.acceleration(dy, j))
            .collect();
        let lambda =
            apply(self, y, &joints, &right, (dy, 1)).unwrap_or_else(|| vec![0.0; held.len()]);
        held.iter()
            .zip(lambda)
            .map(|(&(_, side), l)| side.sign() * l)
            .collect()
    }
}

impl Events for RigidModel {
    fn count(&self) -> usize {
        2 * self.arm().links.len()
    }

    fn guards(&self, t: f64, y: &[f64], engaged: &[bool], out: &mut [f64]) {
        let coordinates = self.coordinates();
        let held = held_joints(engaged);
        let pushes = if held.is_empty() {
            Vec::new()
        } else {
            let mut dy = vec![0.0; self.dimension()];
            self.hold(t, y, &held, &mut dy)
        };
        for (k, value) in out.iter_mut().enumerate() {
            let side = Side::of(k);
            *value = match (self.stops().get(k / 2).copied().flatten(), engaged[k]) {
                (_, true) => {
                    pushes[held
                        .iter()
                        .position(|&(j, s)| (j, s) == (k / 2, side))
                        .unwrap_or(0)]
                }
                (Some(stop), false) => {
                    side.sign() * (coordinates.angle(y, k / 2) - side.limit(&stop))
                }
                (None, false) => 1.0,
            };
        }
    }

    fn guard_rates(&self, y: &[f64], engaged: &[bool], out: &mut [f64]) {
        let coordinates = self.coordinates();
        for (k, value) in out.iter_mut().enumerate() {
            *value = if engaged[k] || self.stops().get(k / 2).copied().flatten().is_none() {
                f64::NAN
            } else {
                Side::of(k).sign() * coordinates.rate(y, k / 2)
            };
        }
    }

    fn rhs_engaged(&self, t: f64, y: &[f64], engaged: &[bool], dy: &mut [f64]) {
        self.hold(t, y, &held_joints(engaged), dy);
    }

    fn jump(&self, k: usize, _t: f64, y: &mut [f64], engaged: &mut [bool]) -> Option<Impact> {
        let (joint, side) = (k / 2, Side::of(k));
        if engaged[k] {
            engaged[k] = false;
            return None;
        }
        let stop = self.stops().get(joint).copied().flatten()?;
        let coordinates = self.coordinates();
        let rate = coordinates.rate(y, joint);
        if side.sign() * rate > 0.0 {
            // Already leaving the stop: nothing to do.
            return None;
        }
        // Onto the stop exactly (the located time is within the root's tolerance of it).
        let links = self.arm().links.len();
        set_joint(y, links, joint, 0, side.limit(&stop));
        let capture = stop.restitution == 0.0 || rate.abs() < stop.capture_speed;
        let restitution = if capture { 0.0 } else { stop.restitution };
        let (_, released) = impact(self, y, joint, restitution, &held_joints(engaged));
        if capture {
            set_joint(y, links, joint, 1, 0.0);
        }
        for j in released {
            engaged[2 * j] = false;
            engaged[2 * j + 1] = false;
        }
        engaged[k] = capture;
        (rate != 0.0).then(|| Impact {
            event: k,
            time: 0.0,
            rate_before: rate,
            rate_after: coordinates.rate(y, joint),
            engaged: capture,
        })
    }
}
