//! The exact dynamics of the planar chain: the Lagrangian of its rigid links, with the
//! motors and joint damping acting at the joints,
//!
//!   M(q) q̈ + C(q, q̇) q̇ + G(q) = τ − b∘q̇,   q₁ = θ₁, qᵢ = θᵢ − θᵢ₋₁,
//!
//! where τᵢ acts between link i−1 (or the base) and link i, and the damping torque of joint
//! i is −bᵢ q̇ᵢ (N·m·s/rad, the URDF and MuJoCo convention).
//!
//! # Algorithm: articulated-body recursion specialised to point masses, O(n)
//!
//! Let Fᵢ be the force the chain before joint i exerts on the sub-chain i…n through the pin
//! at oᵢ (the base for i = 1, mass i−1 otherwise). Body i is mass mᵢ at pᵢ = oᵢ + Lᵢ eᵢ on a
//! massless rod, eᵢ = (cos θᵢ, sin θᵢ), nᵢ = (−sin θᵢ, cos θᵢ). Then
//!
//! * Newton for mass i: mᵢ a(pᵢ) = Fᵢ − Fᵢ₊₁ + mᵢ g, with g = (0, −g);
//! * moments about pᵢ (a point mass has no inertia about itself):
//!   nᵢ·Fᵢ = sᵢ := (τᵢ − τᵢ₊₁)/Lᵢ, the τ being net joint torques (motor minus damping);
//! * kinematics: a(pᵢ) = a(oᵢ) + Lᵢ θ̈ᵢ nᵢ − Lᵢ θ̇ᵢ² eᵢ.
//!
//! Going from the tip inwards, the sub-chain i…n answers an acceleration of its pin with
//! Fᵢ = Aᵢ a(oᵢ) + Bᵢ (Aᵢ a symmetric 2×2 "articulated mass", F_{n+1} = 0). With
//! K = mᵢ I + Aᵢ₊₁, d = Bᵢ₊₁ − mᵢ g and k = K nᵢ, the moment condition gives
//!
//!   θ̈ᵢ = (cᵢ − k·a(oᵢ)) / (Lᵢ nᵢ·k),   cᵢ = sᵢ − nᵢ·d + Lᵢ θ̇ᵢ² k·eᵢ,
//!   Aᵢ = K − k kᵀ/(nᵢ·k),   Bᵢ = d − Lᵢ θ̇ᵢ² K eᵢ + k cᵢ/(nᵢ·k).
//!
//! A second pass from the base (a(o₁) = 0) yields every θ̈ᵢ.
//!
//! # Rotor inertia (armature)
//!
//! A motor's rotor inertia Jᵢ = N² J_m adds ½ Jᵢ q̇ᵢ² to the kinetic energy (the armature
//! term of M(q) + diag(J)), so joint i passes on τᵢ − Jᵢ q̈ᵢ, q̈ᵢ = θ̈ᵢ − θ̈ᵢ₋₁: the joint
//! torque now depends on the parent link's angular acceleration. The sub-chain's answer
//! then needs it too: Fᵢ = Aᵢ a(oᵢ) + bᵢ θ̈ᵢ₋₁ + Bᵢ, and the net torque of joint i is
//! αᵢ·a(oᵢ) + βᵢ θ̈ᵢ₋₁ + γᵢ, with bᵢ = αᵢ (the planar articulated inertia is symmetric).
//! With u = k + α/Lᵢ (α, β, γ of joint i+1) the same moment condition gives
//!
//!   θ̈ᵢ = (cᵢ − u·a(oᵢ) + (Jᵢ/Lᵢ) θ̈ᵢ₋₁) / Dᵢ,   Dᵢ = Lᵢ nᵢ·u + nᵢ·α + (Jᵢ + β)/Lᵢ,
//!   cᵢ = (τᵢ − γ)/Lᵢ − nᵢ·d + Lᵢ θ̇ᵢ² u·eᵢ,
//!   Aᵢ = K − Lᵢ u uᵀ/Dᵢ,  Bᵢ = d − Lᵢ θ̇ᵢ² K eᵢ + Lᵢ u cᵢ/Dᵢ,
//!   αᵢ = Jᵢ u/Dᵢ,  βᵢ = Jᵢ − Jᵢ²/(Lᵢ Dᵢ),  γᵢ = τᵢ − Jᵢ cᵢ/Dᵢ,
//!
//! which is the recursion above when every J is zero. Still O(n). Each joint costs one sin/cos
//! and a few dozen flops; no matrix is formed or factored. The state is kept in absolute
//! angles θ, like the paper model's, so CSV, energy and drawing are shared.
//!
//! # Links with mass and inertia (rods)
//!
//! A link whose rod has mass μᵢ, centre cᵢ along it and inertia Iᵢ about that centre, with
//! the point mass mᵢ at its end, is one rigid body with, about its joint oᵢ, mass
//! Mᵢ = mᵢ + μᵢ, first moment hᵢ = mᵢ Lᵢ + μᵢ cᵢ (centre of mass at oᵢ + (hᵢ/Mᵢ) eᵢ) and
//! rotational inertia Jᵢᵒ = mᵢ Lᵢ² + μᵢ cᵢ² + Iᵢ ([`Link`](super::Link)). Its moments no
//! longer vanish about pᵢ, so they are taken about the joint oᵢ instead:
//!
//! * Newton: Mᵢ a(oᵢ) + hᵢ (θ̈ᵢ nᵢ − θ̇ᵢ² eᵢ) = Fᵢ − Fᵢ₊₁ + Mᵢ g;
//! * moments about oᵢ (the pin force has none; the child's acts at Lᵢ eᵢ, gravity at the
//!   centre of mass): Jᵢᵒ θ̈ᵢ + hᵢ nᵢ·a(oᵢ) = Tᵢ − Tᵢ₊₁ − Lᵢ nᵢ·Fᵢ₊₁ + hᵢ nᵢ·g,
//!
//! with Tᵢ = τᵢ − Jᵢ (θ̈ᵢ − θ̈ᵢ₋₁) the net torque of joint i (τᵢ motor minus damping, Jᵢ the
//! rotor's), Tᵢ₊₁ = α·a(oᵢ₊₁) + β θ̈ᵢ + γ and Fᵢ₊₁ = A a(oᵢ₊₁) + α θ̈ᵢ + B (A, B, α, β, γ of
//! joint i+1) and a(oᵢ₊₁) = a(oᵢ) + Lᵢ θ̈ᵢ nᵢ − Lᵢ θ̇ᵢ² eᵢ. Putting these in, with w = A nᵢ:
//!
//!   u = α + Lᵢ w + hᵢ nᵢ,   Dᵢ = Jᵢᵒ + Jᵢ + β + 2 Lᵢ nᵢ·α + Lᵢ² nᵢ·w,
//!   cᵢ = τᵢ − γ − Lᵢ nᵢ·B + hᵢ nᵢ·g + Lᵢ θ̇ᵢ² (eᵢ·α + Lᵢ eᵢ·w),
//!   θ̈ᵢ = (cᵢ − u·a(oᵢ) + Jᵢ θ̈ᵢ₋₁) / Dᵢ,
//!   Aᵢ = Mᵢ I + A − u uᵀ/Dᵢ,   Bᵢ = B − Mᵢ g − θ̇ᵢ² (hᵢ eᵢ + Lᵢ A eᵢ) + u cᵢ/Dᵢ,
//!   αᵢ = Jᵢ u/Dᵢ,   βᵢ = Jᵢ − Jᵢ²/Dᵢ,   γᵢ = τᵢ − Jᵢ cᵢ/Dᵢ.
//!
//! For a point mass (μ = I = 0: hᵢ = mᵢ Lᵢ, Jᵢᵒ = hᵢ Lᵢ) u, Dᵢ and cᵢ are Lᵢ times the
//! point-mass recursion's, which is that recursion exactly. Arms without rods keep the
//! point-mass form: it is a few flops cheaper, and its rounding is what every stored result
//! of the project was computed with. The same outward pass serves both. Dᵢ ≥ Jᵢᵒ > 0 only
//! if every link has inertia about its joint, which the scenario checks.

use std::cell::RefCell;

use super::stops::JointStop;
use super::{Arm, ArmModel};
use crate::drive::{Coordinates, Drive, Dynamics};
use crate::expr::Expression;
use crate::ode::{Events, System};

/// The exact rigid-link chain with joint damping, driven by [`Drive`]s.
#[derive(Debug, Clone)]
pub struct RigidModel {
    arm: Arm,
    /// 1/Lᵢ, 1/m, so that the right-hand side divides once per joint.
    inverse_lengths: Vec<f64>,
    /// Each link's mass properties about its joint, when any link has a rod of its own
    /// (empty otherwise: the point-mass recursion needs none).
    bodies: Vec<Body>,
    /// bᵢ in −bᵢ q̇ᵢ, N·m·s/rad.
    damping: Vec<f64>,
    /// The motors' N² J_m at each joint, kg·m².
    armature: Vec<f64>,
    /// Whether any joint has a rotor inertia.
    rotors: bool,
    drive: Drive,
    /// Each joint's stops, if any ([`super::stops`]); empty for an arm without any.
    stops: Vec<Option<JointStop>>,
}

/// A link as one rigid body about its joint (see the module documentation).
#[derive(Debug, Clone, Copy)]
struct Body {
    /// Mᵢ = mᵢ + μᵢ, kg.
    mass: f64,
    /// hᵢ = mᵢ Lᵢ + μᵢ cᵢ, kg·m.
    first_moment: f64,
    /// Jᵢᵒ = mᵢ Lᵢ² + μᵢ cᵢ² + Iᵢ, kg·m².
    pivot_inertia: f64,
}

/// What the inward pass leaves for the outward one, per joint.
#[derive(Debug, Clone, Copy, Default)]
struct Joint {
    /// k = K n (u with rotors or rods).
    kx: f64,
    ky: f64,
    /// cᵢ.
    c: f64,
    /// 1/(Lᵢ nᵢ·k) (1/Dᵢ with rotors or rods).
    inverse_denominator: f64,
}

/// What the sub-chain beyond a joint hands the link before it, carried by the inward pass.
#[derive(Debug, Clone, Copy, Default)]
struct Carry {
    /// A_{i+1} (symmetric: xx, xy, yy), kg.
    axx: f64,
    axy: f64,
    ayy: f64,
    /// B_{i+1}, N.
    bx: f64,
    by: f64,
    /// Joint i+1's net torque as the link before it feels it, α·a(oᵢ₊₁) + β θ̈ᵢ + γ: just
    /// γ (motor minus damping) without rotor inertia.
    alpha_x: f64,
    alpha_y: f64,
    beta: f64,
    gamma: f64,
}

/// One joint of the inward pass: which link, its angle's sine and cosine, θ̇ᵢ (rad/s), the
/// net joint torque τᵢ (motor minus damping, N·m) and gravity (m/s²).
#[derive(Debug, Clone, Copy)]
struct Step {
    index: usize,
    sin: f64,
    cos: f64,
    omega: f64,
    torque: f64,
    gravity: f64,
}

/// Scratch of the passes, reused across calls (the right-hand side takes `&self`).
#[derive(Default)]
struct Scratch {
    angles: Vec<f64>,
    sines: Vec<f64>,
    cosines: Vec<f64>,
    joints: Vec<Joint>,
    /// How θ̈ᵢ₋₁ enters θ̈ᵢ through the rotor, times the joint's inverse denominator
    /// (Jᵢ/Lᵢ for point masses, Jᵢ with rods; with rotors only).
    couplings: Vec<f64>,
    /// Unit torque and state derivative of a response.
    unit: Vec<f64>,
    response: Vec<f64>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

impl RigidModel {
    /// Applied torques τᵢ(t) only; `damping` and `torques` have one entry per link.
    pub fn new(arm: Arm, damping: Vec<f64>, torques: Vec<Expression>) -> Self {
        Self::driven(arm, damping, Drive::from_torques(torques))
    }

    /// Any drives; `damping` and the drive have one entry per link.
    pub fn driven(arm: Arm, damping: Vec<f64>, drive: Drive) -> Self {
        assert_eq!(arm.links.len(), damping.len());
        assert_eq!(arm.links.len(), drive.joints().len());
        let armature = drive.reflected_inertia();
        let bodies = if arm.has_rods() {
            arm.links
                .iter()
                .map(|link| Body {
                    mass: link.total_mass(),
                    first_moment: link.first_moment(),
                    pivot_inertia: link.pivot_inertia(),
                })
                .collect()
        } else {
            Vec::new()
        };
        Self {
            inverse_lengths: arm.links.iter().map(|l| 1.0 / l.length).collect(),
            bodies,
            arm,
            damping,
            rotors: armature.iter().any(|&j| j > 0.0),
            armature,
            drive,
            stops: Vec::new(),
        }
    }

    /// With joint stops, one entry per link (`None` for a joint without).
    pub(crate) fn with_stops(mut self, stops: Vec<Option<JointStop>>) -> Self {
        assert_eq!(stops.len(), self.arm.links.len());
        self.stops = if stops.iter().any(Option::is_some) {
            stops
        } else {
            Vec::new()
        };
        self
    }

    /// Each joint's stops (empty when no joint has any).
    pub fn stops(&self) -> &[Option<JointStop>] {
        &self.stops
    }

    /// With scratch space of this thread.
    fn with_scratch<R>(&self, f: impl FnOnce(&mut Scratch) -> R) -> R {
        SCRATCH.with(|scratch| match scratch.try_borrow_mut() {
            Ok(mut scratch) => f(&mut scratch),
            // Only if a right-hand side ever called another on the same thread.
            Err(_) => f(&mut Scratch::default()),
        })
    }

    /// θ̈ at 1 N·m at joint `j` alone, at rest, no gravity, into `out`.
    fn unit_response(&self, y: &[f64], j: usize, out: &mut [f64], scratch: &mut Scratch) {
        let n = self.arm.links.len();
        let mut unit = std::mem::take(&mut scratch.unit);
        unit.clear();
        unit.resize(n, 0.0);
        unit[j] = 1.0;
        let mut dy = std::mem::take(&mut scratch.response);
        dy.resize(2 * n, 0.0);
        self.passes::<false>(y, &unit, 0.0, &mut dy, scratch);
        for (value, acceleration) in out.iter_mut().zip(dy.iter().skip(1).step_by(2)) {
            *value = *acceleration;
        }
        scratch.unit = unit;
        scratch.response = dy;
    }

    /// [`Self::recursion`] for this arm: with or without rotors and rods.
    fn passes<const MOVING: bool>(
        &self,
        y: &[f64],
        torques: &[f64],
        gravity: f64,
        dy: &mut [f64],
        scratch: &mut Scratch,
    ) {
        match (self.rotors, !self.bodies.is_empty()) {
            (false, false) => {
                self.recursion::<MOVING, false, false>(y, torques, gravity, dy, scratch)
            }
            (true, false) => {
                self.recursion::<MOVING, true, false>(y, torques, gravity, dy, scratch)
            }
            (false, true) => {
                self.recursion::<MOVING, false, true>(y, torques, gravity, dy, scratch)
            }
            (true, true) => self.recursion::<MOVING, true, true>(y, torques, gravity, dy, scratch),
        }
    }

    /// The inward and outward passes for net joint torques `torques` (before damping) and
    /// gravity `gravity` (m/s²), writing dy = [θ', θ'']; at rest (`MOVING` false) every
    /// velocity is taken as zero. With `ARMATURE` the motors' rotor inertias are included,
    /// with `RODS` the links' own mass and inertia (see the module documentation); without,
    /// they are taken as zero.
    fn recursion<const MOVING: bool, const ARMATURE: bool, const RODS: bool>(
        &self,
        y: &[f64],
        torques: &[f64],
        gravity: f64,
        dy: &mut [f64],
        scratch: &mut Scratch,
    ) {
        let n = self.arm.links.len();
        // Trigonometry first, for all joints at once (independent, so it pipelines).
        scratch.sines.resize(n, 0.0);
        scratch.cosines.resize(n, 0.0);
        if n < super::BLOCKED_TRIG_FROM {
            for (i, (sine, cosine)) in scratch
                .sines
                .iter_mut()
                .zip(&mut scratch.cosines)
                .enumerate()
            {
                (*sine, *cosine) = super::sin_cos(y[2 * i]);
            }
        } else {
            scratch.angles.clear();
            scratch.angles.extend(y.iter().step_by(2));
            super::trig::sin_cos_block(&scratch.angles, &mut scratch.sines, &mut scratch.cosines);
        }
        scratch.joints.resize(n, Joint::default());
        if ARMATURE {
            scratch.couplings.resize(n, 0.0);
        }
        let velocity = |i: usize| if MOVING { y[2 * i + 1] } else { 0.0 };
        let mut carry = Carry::default();
        for i in (0..n).rev() {
            let omega = velocity(i);
            let relative_velocity = omega - if i > 0 { velocity(i - 1) } else { 0.0 };
            let step = Step {
                index: i,
                sin: scratch.sines[i],
                cos: scratch.cosines[i],
                omega,
                torque: torques[i] - self.damping[i] * relative_velocity,
                gravity,
            };
            let (joint, coupling) = if RODS {
                self.body_step::<ARMATURE>(step, &mut carry)
            } else {
                self.point_step::<ARMATURE>(step, &mut carry)
            };
            scratch.joints[i] = joint;
            if ARMATURE {
                scratch.couplings[i] = coupling;
            }
        }
        let (mut ax, mut ay) = (0.0, 0.0);
        let mut previous = 0.0;
        for (i, joint) in scratch.joints.iter().enumerate() {
            let link = self.arm.links[i];
            let (sin, cos) = (scratch.sines[i], scratch.cosines[i]);
            let omega = velocity(i);
            let mut numerator = joint.c - (joint.kx * ax + joint.ky * ay);
            if ARMATURE {
                numerator += scratch.couplings[i] * previous;
            }
            let theta_dd = numerator * joint.inverse_denominator;
            previous = theta_dd;
            let centripetal = link.length * omega * omega;
            ax += link.length * theta_dd * -sin - centripetal * cos;
            ay += link.length * theta_dd * cos - centripetal * sin;
            dy[2 * i] = omega;
            dy[2 * i + 1] = theta_dd;
        }
    }

    /// One joint of the inward pass for a point mass on a massless rod: the first two
    /// sections of the module documentation. Returns what the outward pass needs and the
    /// rotor's coupling Jᵢ/Lᵢ (0 without `ARMATURE`).
    #[inline(always)]
    fn point_step<const ARMATURE: bool>(&self, step: Step, carry: &mut Carry) -> (Joint, f64) {
        let Step {
            index: i,
            sin,
            cos,
            omega,
            torque,
            gravity,
        } = step;
        let link = self.arm.links[i];
        let inverse_length = self.inverse_lengths[i];
        let Carry {
            axx,
            axy,
            ayy,
            bx,
            by,
            alpha_x,
            alpha_y,
            beta,
            gamma,
        } = *carry;
        let s = (torque - gamma) * inverse_length;
        // K = m I + A, d = B − m g with g = (0, −gravity).
        let (kxx, kxy, kyy) = (axx + link.mass, axy, ayy + link.mass);
        let (dx, dy_) = (bx, by + link.mass * gravity);
        // n = (−sin, cos), e = (cos, sin); k = K n, and u = k + α/L with rotors.
        let (kx, ky) = (-kxx * sin + kxy * cos, -kxy * sin + kyy * cos);
        let (ux, uy) = if ARMATURE {
            (kx + alpha_x * inverse_length, ky + alpha_y * inverse_length)
        } else {
            (kx, ky)
        };
        // 1/Dᵢ, and Lᵢ/Dᵢ for the updates (one division either way).
        let n_u = -sin * ux + cos * uy;
        let (inverse_denominator, scale) = if ARMATURE {
            let denominator = link.length * n_u
                + (-sin * alpha_x + cos * alpha_y)
                + (self.armature[i] + beta) * inverse_length;
            let inverse = 1.0 / denominator;
            (inverse, link.length * inverse)
        } else {
            let inverse_n_u = 1.0 / n_u;
            (inverse_length * inverse_n_u, inverse_n_u)
        };
        let centripetal = link.length * omega * omega;
        let c = s - (-sin * dx + cos * dy_) + centripetal * (ux * cos + uy * sin);
        let (kex, key) = (kxx * cos + kxy * sin, kxy * cos + kyy * sin);
        let (ux_scaled, uy_scaled) = (ux * scale, uy * scale);
        carry.axx = kxx - ux * ux_scaled;
        carry.axy = kxy - ux * uy_scaled;
        carry.ayy = kyy - uy * uy_scaled;
        carry.bx = dx - centripetal * kex + ux_scaled * c;
        carry.by = dy_ - centripetal * key + uy_scaled * c;
        let mut coupling = 0.0;
        if ARMATURE {
            let rotor = self.armature[i];
            carry.alpha_x = rotor * ux * inverse_denominator;
            carry.alpha_y = rotor * uy * inverse_denominator;
            carry.beta = rotor - rotor * rotor * inverse_denominator * inverse_length;
            carry.gamma = torque - rotor * c * inverse_denominator;
            coupling = rotor * inverse_length;
        } else {
            carry.gamma = torque;
        }
        let joint = Joint {
            kx: ux,
            ky: uy,
            c,
            inverse_denominator,
        };
        (joint, coupling)
    }

    /// One joint of the inward pass for a link that is a rigid body (the module
    /// documentation's last section). Returns what the outward pass needs and the rotor's
    /// coupling Jᵢ (0 without `ARMATURE`).
    #[inline(always)]
    fn body_step<const ARMATURE: bool>(&self, step: Step, carry: &mut Carry) -> (Joint, f64) {
        let Step {
            index: i,
            sin,
            cos,
            omega,
            torque,
            gravity,
        } = step;
        let length = self.arm.links[i].length;
        let body = self.bodies[i];
        let Carry {
            axx,
            axy,
            ayy,
            bx,
            by,
            alpha_x,
            alpha_y,
            beta,
            gamma,
        } = *carry;
        // n = (−sin, cos), e = (cos, sin); w = A n and A e.
        let (wx, wy) = (-axx * sin + axy * cos, -axy * sin + ayy * cos);
        let (vx, vy) = (axx * cos + axy * sin, axy * cos + ayy * sin);
        let h = body.first_moment;
        let (ux, uy) = (
            alpha_x + length * wx - h * sin,
            alpha_y + length * wy + h * cos,
        );
        let n_w = -sin * wx + cos * wy;
        let e_w = cos * wx + sin * wy;
        let mut denominator = body.pivot_inertia + length * length * n_w;
        if ARMATURE {
            denominator +=
                self.armature[i] + beta + 2.0 * length * (-sin * alpha_x + cos * alpha_y);
        }
        let inverse_denominator = 1.0 / denominator;
        let centripetal = omega * omega;
        // hᵢ nᵢ·g = −hᵢ g cos θᵢ with g = (0, −gravity).
        let c = torque - gamma - length * (-sin * bx + cos * by) - h * gravity * cos
            + length * centripetal * (cos * alpha_x + sin * alpha_y + length * e_w);
        let (ux_scaled, uy_scaled) = (ux * inverse_denominator, uy * inverse_denominator);
        carry.axx = axx + body.mass - ux * ux_scaled;
        carry.axy = axy - ux * uy_scaled;
        carry.ayy = ayy + body.mass - uy * uy_scaled;
        carry.bx = bx - centripetal * (h * cos + length * vx) + ux_scaled * c;
        carry.by = by + body.mass * gravity - centripetal * (h * sin + length * vy) + uy_scaled * c;
        let mut coupling = 0.0;
        if ARMATURE {
            let rotor = self.armature[i];
            carry.alpha_x = rotor * ux_scaled;
            carry.alpha_y = rotor * uy_scaled;
            carry.beta = rotor - rotor * rotor * inverse_denominator;
            carry.gamma = torque - rotor * c * inverse_denominator;
            coupling = rotor;
        } else {
            carry.gamma = torque;
        }
        let joint = Joint {
            kx: ux,
            ky: uy,
            c,
            inverse_denominator,
        };
        (joint, coupling)
    }
}

impl System for RigidModel {
    fn dimension(&self) -> usize {
        self.drive.dimension()
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.drive.rhs(self, t, y, dy);
    }

    fn events(&self) -> Option<&dyn Events> {
        (!self.stops.is_empty()).then_some(self as &dyn Events)
    }
}

impl Dynamics for RigidModel {
    fn arm(&self) -> &Arm {
        &self.arm
    }

    fn coordinates(&self) -> Coordinates {
        Coordinates::Relative
    }

    fn accelerations(&self, y: &[f64], torques: &[f64], dy: &mut [f64]) {
        let gravity = self.arm.gravity;
        self.with_scratch(|scratch| self.passes::<true>(y, torques, gravity, dy, scratch));
    }

    fn response(&self, y: &[f64], j: usize, out: &mut [f64]) {
        self.with_scratch(|scratch| self.unit_response(y, j, out, scratch));
    }
}

impl ArmModel for RigidModel {
    fn name(&self) -> &'static str {
        "rigid"
    }

    fn drive(&self) -> &Drive {
        &self.drive
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Link;
    use nalgebra::DMatrix;

    struct Random(u64);
    impl Random {
        fn between(&mut self, low: f64, high: f64) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            low + (high - low) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    fn random_chain(random: &mut Random, n: usize, gravity: f64) -> Arm {
        Arm {
            links: (0..n)
                .map(|_| Link::point_mass(random.between(0.2, 2.0), random.between(0.2, 5.0)))
                .collect(),
            gravity,
        }
    }

    /// Like [`random_chain`], every link also a rod of its own: centre anywhere on it, any
    /// inertia from none to twice a uniform rod's, and every third payload 0.
    fn random_rod_chain(random: &mut Random, n: usize, gravity: f64) -> Arm {
        let mut arm = random_chain(random, n, gravity);
        for (i, link) in arm.links.iter_mut().enumerate() {
            if i % 3 == 2 {
                link.mass = 0.0;
            }
            link.link_mass = random.between(0.1, 4.0);
            link.center_of_mass = random.between(0.0, link.length);
            link.inertia = random.between(0.0, link.link_mass * link.length * link.length / 6.0);
        }
        arm
    }

    /// Both kinds of chain, point masses first.
    fn chains() -> [fn(&mut Random, usize, f64) -> Arm; 2] {
        [random_chain, random_rod_chain]
    }

    fn model(arm: Arm, torques: &[f64], damping: &[f64]) -> RigidModel {
        RigidModel::new(
            arm,
            damping.to_vec(),
            torques.iter().map(|&t| Expression::constant(t)).collect(),
        )
    }

    /// Absolute angles and velocities from relative q, q̇.
    fn absolute(q: &[f64], q_dot: &[f64]) -> Vec<f64> {
        let (mut theta, mut omega) = (0.0, 0.0);
        q.iter()
            .zip(q_dot)
            .flat_map(|(a, b)| {
                theta += a;
                omega += b;
                [theta, omega]
            })
            .collect()
    }

    /// q̈ (relative) from the model's θ̈ (absolute).
    fn relative_accelerations(dy: &[f64]) -> Vec<f64> {
        let theta_dd: Vec<f64> = dy.iter().skip(1).step_by(2).copied().collect();
        (0..theta_dd.len())
            .map(|i| theta_dd[i] - if i > 0 { theta_dd[i - 1] } else { 0.0 })
            .collect()
    }

    #[test]
    fn double_pendulum_matches_the_textbook_equations() {
        // Angles φ from the downward vertical (φ = θ + π/2):
        // (m1+m2) L1 φ1'' + m2 L2 φ2'' cos Δ + m2 L2 φ2'² sin Δ + (m1+m2) g sin φ1 = 0
        // L2 φ2'' + L1 φ1'' cos Δ − L1 φ1'² sin Δ + g sin φ2 = 0,   Δ = φ1 − φ2.
        let mut random = Random(11);
        for _ in 0..200 {
            let arm = random_chain(&mut random, 2, 9.81);
            let (l1, m1, l2, m2, g) = (
                arm.links[0].length,
                arm.links[0].mass,
                arm.links[1].length,
                arm.links[1].mass,
                9.81,
            );
            let state: Vec<f64> = (0..4).map(|_| random.between(-6.0, 6.0)).collect();
            let mut dy = [0.0; 4];
            model(arm, &[0.0, 0.0], &[0.0, 0.0]).rhs(0.0, &state, &mut dy);
            let (p1, w1, p2, w2) = (
                state[0] + std::f64::consts::FRAC_PI_2,
                state[1],
                state[2] + std::f64::consts::FRAC_PI_2,
                state[3],
            );
            let delta = p1 - p2;
            let a = [
                [(m1 + m2) * l1, m2 * l2 * delta.cos()],
                [l1 * delta.cos(), l2],
            ];
            let b = [
                -m2 * l2 * w2 * w2 * delta.sin() - (m1 + m2) * g * p1.sin(),
                l1 * w1 * w1 * delta.sin() - g * p2.sin(),
            ];
            let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
            let phi1 = (b[0] * a[1][1] - a[0][1] * b[1]) / det;
            let phi2 = (a[0][0] * b[1] - a[1][0] * b[0]) / det;
            for (got, want) in [(dy[1], phi1), (dy[3], phi2)] {
                assert!(
                    (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                    "{got} vs {want}"
                );
            }
        }
    }

    /// M(q)⁻¹ of `model` (relative coordinates) from its responses to unit joint torques.
    fn inverse_mass(model: &RigidModel, q: &[f64]) -> DMatrix<f64> {
        let n = q.len();
        let state = absolute(q, &vec![0.0; n]);
        let mut inverse = DMatrix::zeros(n, n);
        let mut column = vec![0.0; n];
        for j in 0..n {
            model.response(&state, j, &mut column);
            for i in 0..n {
                inverse[(i, j)] = Coordinates::Relative.of(&column, i);
            }
        }
        inverse
    }

    #[test]
    fn rotor_inertia_adds_its_armature_to_the_mass_matrix_and_nothing_else() {
        use crate::drive::{JointDrive, Motor};
        let mut random = Random(9);
        for (n, chain) in (1..=7).flat_map(|n| chains().map(|chain| (n, chain))) {
            let arm = chain(&mut random, n, 9.81);
            let rotors: Vec<f64> = (0..n)
                .map(|i| {
                    if i % 3 == 1 {
                        0.0
                    } else {
                        random.between(0.01, 2.0)
                    }
                })
                .collect();
            let drives = rotors
                .iter()
                .map(|&j| {
                    let mut drive = JointDrive::torque(Expression::constant(0.0));
                    drive.motor = Some(Motor {
                        voltage: Expression::constant(0.0),
                        resistance: 1.0,
                        torque_constant: 1.0,
                        back_emf: 0.0,
                        gear_ratio: 1.0,
                        rotor_inertia: j,
                        inductance: None,
                        current_limit: None,
                        voltage_limit: None,
                    });
                    drive
                })
                .collect();
            let damping = vec![0.2; n];
            let with = RigidModel::driven(arm.clone(), damping.clone(), Drive::new(drives));
            let torques: Vec<f64> = (0..n).map(|_| random.between(-5.0, 5.0)).collect();
            let without = model(arm.clone(), &torques, &damping);
            let q: Vec<f64> = (0..n).map(|_| random.between(-3.0, 3.0)).collect();
            let q_dot: Vec<f64> = (0..n).map(|_| random.between(-2.0, 2.0)).collect();
            // (M + J)⁻¹ from the recursion with rotors against M⁻¹ from the one without.
            let mass = inverse_mass(&without, &q).try_inverse().unwrap();
            let expected = (mass.clone() + DMatrix::from_diagonal(&rotors.clone().into()))
                .try_inverse()
                .unwrap();
            let got = inverse_mass(&with, &q);
            let scale = expected.abs().max();
            assert!((got - &expected).abs().max() < 1e-10 * scale, "n = {n}");
            // And in motion: (M + J) q̈ = τ − b q̇ − h(q, q̇) with h from the model without.
            let state = absolute(&q, &q_dot);
            let mut free = vec![0.0; 2 * n];
            without.accelerations(&state, &vec![0.0; n], &mut free);
            // M q̈₀ = −b q̇ − h at zero torque.
            let bias = -(&mass * nalgebra::DVector::from_vec(relative_accelerations(&free)));
            let rhs = nalgebra::DVector::from_vec(torques.clone()) - bias;
            let q_dd = &expected * rhs;
            let mut dy = vec![0.0; 2 * n];
            with.accelerations(&state, &torques, &mut dy);
            for (i, value) in relative_accelerations(&dy).into_iter().enumerate() {
                assert!(
                    (value - q_dd[i]).abs() < 1e-9 * q_dd.abs().max().max(1.0),
                    "n = {n}"
                );
            }
        }
    }

    #[test]
    fn mass_matrix_is_spd_and_the_hessian_of_kinetic_energy() {
        let mut random = Random(5);
        for (n, chain) in (1..=8).flat_map(|n| chains().map(|chain| (n, chain))) {
            let arm = chain(&mut random, n, 0.0);
            let q: Vec<f64> = (0..n).map(|_| random.between(-3.0, 3.0)).collect();
            // M⁻¹ column by column: q̈ for a unit torque at one joint, at rest, no gravity.
            let mut inverse = DMatrix::zeros(n, n);
            for j in 0..n {
                let mut torques = vec![0.0; n];
                torques[j] = 1.0;
                let mut dy = vec![0.0; 2 * n];
                model(arm.clone(), &torques, &vec![0.0; n]).rhs(
                    0.0,
                    &absolute(&q, &vec![0.0; n]),
                    &mut dy,
                );
                for (i, value) in relative_accelerations(&dy).into_iter().enumerate() {
                    inverse[(i, j)] = value;
                }
            }
            let mass = inverse.clone().try_inverse().unwrap();
            // Kinetic energy as a function of q̇, by the geometry alone (Arm::energy); its
            // Hessian by central differences (exact for a quadratic up to rounding).
            let kinetic = |q_dot: &[f64]| arm.energy(&absolute(&q, q_dot)).kinetic;
            let h = 1e-3;
            for i in 0..n {
                for j in 0..n {
                    let at = |di: f64, dj: f64| {
                        let mut v = vec![0.0; n];
                        v[i] += di;
                        v[j] += dj;
                        kinetic(&v)
                    };
                    let hessian = (at(h, h) - at(h, -h) - at(-h, h) + at(-h, -h)) / (4.0 * h * h);
                    let scale = mass.abs().max();
                    assert!(
                        (mass[(i, j)] - hessian).abs() <= 1e-7 * scale,
                        "n = {n}: M[{i},{j}] = {} vs {hessian}",
                        mass[(i, j)]
                    );
                    assert!((mass[(i, j)] - mass[(j, i)]).abs() <= 1e-9 * scale);
                }
            }
            assert!(
                mass.clone().cholesky().is_some(),
                "n = {n}: not positive definite"
            );
        }
    }

    #[test]
    fn gravity_torques_hold_a_chain_of_rods_at_rest() {
        // At rest the only forces are gravity's, so applying G(q) at the joints leaves q̈ = 0:
        // the geometry's gravity torques (used by gravity compensation and statics) against
        // the recursion's.
        let mut random = Random(13);
        for n in 1..=6 {
            let arm = random_rod_chain(&mut random, n, 9.81);
            let q: Vec<f64> = (0..n).map(|_| random.between(-3.0, 3.0)).collect();
            let state = absolute(&q, &vec![0.0; n]);
            let mut gravity = Vec::new();
            arm.gravity_torques(&state, &mut gravity);
            let scale = gravity.iter().fold(1.0f64, |m, g| m.max(g.abs()));
            let mut dy = vec![0.0; 2 * n];
            model(arm, &gravity, &vec![0.0; n]).rhs(0.0, &state, &mut dy);
            for value in relative_accelerations(&dy) {
                assert!(value.abs() < 1e-10 * scale, "n = {n}: q̈ = {value}");
            }
        }
    }

    #[test]
    fn damping_and_torque_enter_as_joint_torques() {
        // One joint: θ'' = (τ − b θ' − m g L cos θ)/(m L²).
        let arm = Arm {
            links: vec![Link::point_mass(1.3, 2.0)],
            gravity: 9.81,
        };
        let mut dy = [0.0; 2];
        model(arm, &[5.0], &[0.7]).rhs(0.0, &[0.4, -1.1], &mut dy);
        let expected = (5.0 - 0.7 * -1.1 - 2.0 * 9.81 * 1.3 * 0.4f64.cos()) / (2.0 * 1.3 * 1.3);
        assert!((dy[1] - expected).abs() < 1e-13);
        assert_eq!(dy[0], -1.1);
    }
}
