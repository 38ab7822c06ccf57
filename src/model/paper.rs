//! The paper's model (§3.1 and §4.1, the `slopes` function of §4.2): each joint a is a
//! 1-joint problem that sees the inertia and gravity torque of the masses beyond it,
//!
//!   I_a = Σ_{k≥a} m_k |u_{a,k}|²,   τ_grav,a = g Σ_{k≥a} m_k x(u_{a,k}),
//!   θ_a'' = (τ_app,a(t) − τ_grav,a) / I_a − B_a θ_a',
//!
//! with u_{a,k} = Σ_{j=a..k} L_j (cos θ_j, sin θ_j) the vector from joint a to mass k.
//! For one joint this is exact; for more it leaves out the coupling between links, so it
//! does not conserve energy (see the rigid model for the exact dynamics).

use super::{Arm, ArmModel, Link};
use crate::drive::{Coordinates, Drive, Dynamics};
use crate::expr::Expression;
use crate::ode::System;

/// The paper's n-joint model with viscous friction B, driven by [`Drive`]s.
#[derive(Debug, Clone)]
pub struct PaperModel {
    arm: Arm,
    /// B_a in θ_a'' + B_a θ_a' = …, 1/s.
    friction: Vec<f64>,
    /// The motors' N² J_m added to I_a, kg·m².
    armature: Vec<f64>,
    drive: Drive,
}

impl PaperModel {
    /// Applied torques τ_app,a(t) only; `friction` and `torques` have one entry per link.
    pub fn new(arm: Arm, friction: Vec<f64>, torques: Vec<Expression>) -> Self {
        Self::driven(arm, friction, Drive::from_torques(torques))
    }

    /// Any drives; `friction` and the drive have one entry per link.
    pub fn driven(arm: Arm, friction: Vec<f64>, drive: Drive) -> Self {
        assert_eq!(arm.links.len(), friction.len());
        assert_eq!(arm.links.len(), drive.joints().len());
        Self {
            arm,
            friction,
            armature: drive.reflected_inertia(),
            drive,
        }
    }
}

impl System for PaperModel {
    fn dimension(&self) -> usize {
        self.drive.dimension()
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.drive.rhs(self, t, y, dy);
    }
}

impl Dynamics for PaperModel {
    fn arm(&self) -> &Arm {
        &self.arm
    }

    fn coordinates(&self) -> Coordinates {
        Coordinates::Absolute
    }

    /// 1/(I_a + N² J_m) at joint j: joints do not push on each other in this model.
    fn response(&self, y: &[f64], j: usize, out: &mut [f64]) {
        let mut sums = SuffixSums::default();
        for a in (j..self.arm.links.len()).rev() {
            sums.add(self.arm.links[a], super::sin_cos(y[2 * a]));
        }
        out.fill(0.0);
        out[j] = 1.0 / (sums.s2 + self.armature[j]);
    }

    /// O(n): the sums over k ≥ a are carried from the tip inwards. Relative to joint a,
    /// with J_a = L_a (cos θ_a, sin θ_a), the suffix sums
    ///   S0_a = Σ m_k,  S1_a = Σ m_k u_{a,k},  S2_a = Σ m_k |u_{a,k}|²
    /// obey S0_a = m_a + S0_{a+1}, S1_a = S1_{a+1} + S0_a J_a and
    /// S2_a = S2_{a+1} + 2 J_a·S1_{a+1} + S0_a |J_a|², since u_{a,k} = J_a + u_{a+1,k}.
    /// Then I_a = S2_a and τ_grav,a = g x(S1_a).
    fn accelerations(&self, y: &[f64], torques: &[f64], dy: &mut [f64]) {
        let mut sums = SuffixSums::default();
        let n = self.arm.links.len();
        if n < super::BLOCKED_TRIG_FROM {
            for a in (0..n).rev() {
                let (sin, cos) = super::sin_cos(y[2 * a]);
                self.joint(a, torques[a], (sin, cos), &mut sums, y, dy);
            }
            return;
        }
        // Long arms go in blocks from the tip: the trigonometry of a whole block first, on
        // SIMD lanes (it is independent from link to link), then the recurrence through it.
        let mut angles = [0.0; BLOCK];
        let mut sines = [0.0; BLOCK];
        let mut cosines = [0.0; BLOCK];
        let mut block_end = n;
        while block_end > 0 {
            let block_start = block_end.saturating_sub(BLOCK);
            let size = block_end - block_start;
            for (angle, value) in angles
                .iter_mut()
                .zip(y[2 * block_start..].iter().step_by(2))
                .take(size)
            {
                *angle = *value;
            }
            super::trig::sin_cos_block(&angles[..size], &mut sines[..size], &mut cosines[..size]);
            for a in (block_start..block_end).rev() {
                let i = a - block_start;
                self.joint(a, torques[a], (sines[i], cosines[i]), &mut sums, y, dy);
            }
            block_end = block_start;
        }
    }
}

/// S0, S1 = (x, y) and S2 of the rhs recurrence, for the joints beyond the current one.
#[derive(Default)]
struct SuffixSums {
    s0: f64,
    s1x: f64,
    s1y: f64,
    s2: f64,
}

impl SuffixSums {
    /// Moves the sums from joint a+1 to joint a, whose link is `link` at angle `(sin, cos)`.
    #[inline(always)]
    fn add(&mut self, link: Link, (sin, cos): (f64, f64)) {
        let (jx, jy) = (link.length * cos, link.length * sin);
        self.s0 += link.mass;
        self.s2 += 2.0 * (jx * self.s1x + jy * self.s1y) + self.s0 * link.length * link.length;
        self.s1x += self.s0 * jx;
        self.s1y += self.s0 * jy;
    }
}

impl PaperModel {
    /// One step of the recurrence: joint `a` with net applied torque `applied` (N·m), whose
    /// angle has sine and cosine `sin_cos`.
    #[inline(always)]
    fn joint(
        &self,
        a: usize,
        applied: f64,
        sin_cos: (f64, f64),
        sums: &mut SuffixSums,
        y: &[f64],
        dy: &mut [f64],
    ) {
        sums.add(self.arm.links[a], sin_cos);
        let gravity_torque = self.arm.gravity * sums.s1x;
        let velocity = y[2 * a + 1];
        dy[2 * a] = velocity;
        dy[2 * a + 1] =
            (applied - gravity_torque) / (sums.s2 + self.armature[a]) - self.friction[a] * velocity;
    }
}

/// Links per block of the blocked path.
const BLOCK: usize = 32;

impl ArmModel for PaperModel {
    fn name(&self) -> &'static str {
        "paper"
    }

    fn drive(&self) -> &Drive {
        &self.drive
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Link;

    /// The paper's `slopes` (§4.2), transcribed loop for loop: O(n³).
    fn slopes(arm: &Arm, friction: &[f64], torques: &[f64], input: &[f64]) -> Vec<f64> {
        let sn = arm.links.len();
        let mut output = vec![0.0; 2 * sn];
        for joint_computed in 0..sn {
            let mut rotational_inertia = 0.0;
            let mut net_torque_on_joint = 0.0;
            for mass_computed in (joint_computed..sn).rev() {
                let (mut lx, mut ly) = (0.0, 0.0);
                for y in joint_computed..=mass_computed {
                    lx += arm.links[y].length * input[y * 2].cos();
                    ly += arm.links[y].length * input[y * 2].sin();
                }
                let dist = (lx * lx + ly * ly).sqrt();
                rotational_inertia += arm.links[mass_computed].mass * dist * dist;
                net_torque_on_joint +=
                    arm.links[mass_computed].mass * arm.gravity * dist * (lx / dist);
            }
            output[joint_computed * 2] = input[2 * joint_computed + 1];
            output[joint_computed * 2 + 1] = (torques[joint_computed] - net_torque_on_joint)
                / rotational_inertia
                - friction[joint_computed] * input[2 * joint_computed + 1];
        }
        output
    }

    /// splitmix64, for reproducible random arms without a dependency.
    struct Random(u64);
    impl Random {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn between(&mut self, low: f64, high: f64) -> f64 {
            low + (high - low) * self.next()
        }
    }

    #[test]
    fn linear_time_model_equals_the_papers_cubic_loops_on_random_arms() {
        let mut random = Random(7);
        // Sizes cover the scalar path, the blocked path and arms of several blocks.
        for trial in 0..300 {
            let n = 1 + trial % 75;
            let arm = Arm {
                links: (0..n)
                    .map(|_| Link::point_mass(random.between(0.1, 3.0), random.between(0.1, 10.0)))
                    .collect(),
                gravity: random.between(0.0, 20.0),
            };
            let friction: Vec<f64> = (0..n).map(|_| random.between(0.0, 2.0)).collect();
            let torques: Vec<f64> = (0..n).map(|_| random.between(-300.0, 300.0)).collect();
            let state: Vec<f64> = (0..2 * n).map(|_| random.between(-7.0, 7.0)).collect();
            let model = PaperModel::new(
                arm.clone(),
                friction.clone(),
                torques.iter().map(|&t| Expression::constant(t)).collect(),
            );
            let mut fast = vec![0.0; 2 * n];
            model.rhs(0.0, &state, &mut fast);
            let reference = slopes(&arm, &friction, &torques, &state);
            for (a, b) in fast.iter().zip(&reference) {
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                    "n = {n}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn one_joint_is_the_papers_one_joint_equation() {
        // θ'' = (τ − m g L cos θ)/(m L²) − B θ' (§3.1).
        let (length, mass, friction, torque, gravity) = (5.0, 1.0, 0.5, 50.0, 9.81);
        let model = PaperModel::new(
            Arm {
                links: vec![Link::point_mass(length, mass)],
                gravity,
            },
            vec![friction],
            vec![Expression::constant(torque)],
        );
        let (theta, omega) = (0.7, -1.3);
        let mut dy = [0.0; 2];
        model.rhs(0.0, &[theta, omega], &mut dy);
        let expected = (torque - mass * gravity * length * theta.cos()) / (mass * length * length)
            - friction * omega;
        assert_eq!(dy[0], omega);
        assert!((dy[1] - expected).abs() < 1e-14);
    }

    #[test]
    fn torque_expressions_are_evaluated_at_t() {
        let model = PaperModel::new(
            Arm {
                links: vec![Link::point_mass(1.0, 2.0)],
                gravity: 0.0,
            },
            vec![0.0],
            vec![Expression::parse("100*t", &["t"]).unwrap()],
        );
        let mut dy = [0.0; 2];
        model.rhs(0.5, &[0.0, 0.0], &mut dy);
        assert!((dy[1] - 50.0 / 2.0).abs() < 1e-14);
    }
}
