//! The chain itself: link lengths, masses and gravity, and what follows from geometry alone
//! (positions, velocities, energy), whatever the equations of motion. Models and drives
//! both build on it; it depends on neither.

pub mod statics;
pub mod trig;

/// One link: a massless rod with a point mass at its far end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Rod length L, m.
    pub length: f64,
    /// Point mass m at the rod's far end, kg.
    pub mass: f64,
}

/// A planar chain, base first, joint 1 at the origin, gravity along −y.
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    pub links: Vec<Link>,
    /// Gravitational acceleration g, m/s².
    pub gravity: f64,
}

/// Mechanical energy of the point masses, J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    /// ½ Σ m_k |v_k|².
    pub kinetic: f64,
    /// Σ m_k g y_k, zero at the height of the base.
    pub potential: f64,
}

impl Energy {
    /// Kinetic plus potential, J.
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential
    }
}

impl Arm {
    /// The number of joints.
    pub fn joint_count(&self) -> usize {
        self.links.len()
    }

    /// The distance from the base to the last mass when the arm is stretched out, m.
    pub fn reach(&self) -> f64 {
        self.links.iter().map(|l| l.length).sum()
    }

    /// Positions (x, y) of the masses, m, for the state y = [θ₁, θ₁', …].
    pub fn mass_positions<'a>(&'a self, state: &'a [f64]) -> impl Iterator<Item = (f64, f64)> + 'a {
        let mut position = (0.0, 0.0);
        self.links.iter().enumerate().map(move |(i, link)| {
            let (sin, cos) = state[2 * i].sin_cos();
            position.0 += link.length * cos;
            position.1 += link.length * sin;
            position
        })
    }

    /// The torque gravity exerts about each joint, as the joint's motor feels it, N·m: joint a
    /// holds up the masses beyond it, G_a = g Σ_{k≥a} m_k (x_k − x(o_a)), with o_a the joint's
    /// position. This is the paper model's τ_grav,a and the rigid model's ∂V/∂q_a alike.
    /// `out` is resized to one entry per joint.
    pub fn gravity_torques(&self, state: &[f64], out: &mut Vec<f64>) {
        let n = self.links.len();
        out.clear();
        out.resize(n, 0.0);
        // x of each mass, written into `out` first.
        let mut x = 0.0;
        for (i, link) in self.links.iter().enumerate() {
            x += link.length * trig::sin_cos(state[2 * i]).1;
            out[i] = x;
        }
        let (mut mass, mut moment) = (0.0, 0.0);
        for i in (0..n).rev() {
            mass += self.links[i].mass;
            moment += self.links[i].mass * out[i];
            let joint_x = if i > 0 { out[i - 1] } else { 0.0 };
            out[i] = self.gravity * (moment - mass * joint_x);
        }
    }

    /// Kinetic and potential energy of the state y = [θ₁, θ₁', …].
    pub fn energy(&self, state: &[f64]) -> Energy {
        let (mut x_velocity, mut y_velocity, mut height) = (0.0, 0.0, 0.0);
        let mut energy = Energy {
            kinetic: 0.0,
            potential: 0.0,
        };
        for (i, link) in self.links.iter().enumerate() {
            let (angle, angular_velocity) = (state[2 * i], state[2 * i + 1]);
            let (sin, cos) = angle.sin_cos();
            x_velocity -= link.length * sin * angular_velocity;
            y_velocity += link.length * cos * angular_velocity;
            height += link.length * sin;
            energy.kinetic += 0.5 * link.mass * (x_velocity * x_velocity + y_velocity * y_velocity);
            energy.potential += link.mass * self.gravity * height;
        }
        energy
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_pendulum_energy_by_hand() {
        let arm = Arm {
            links: vec![
                Link {
                    length: 1.0,
                    mass: 2.0,
                },
                Link {
                    length: 0.5,
                    mass: 3.0,
                },
            ],
            gravity: 9.81,
        };
        // Link 1 straight up, link 2 pointing along +x; both turning.
        let state = [std::f64::consts::FRAC_PI_2, 2.0, 0.0, -1.0];
        let energy = arm.energy(&state);
        // Mass 1 at (0, 1) moving (−2, 0); mass 2 at (0.5, 1) moving (−2, −0.5).
        let kinetic = 0.5 * 2.0 * 4.0 + 0.5 * 3.0 * (4.0 + 0.25);
        let potential = 2.0 * 9.81 * 1.0 + 3.0 * 9.81 * 1.0;
        assert!((energy.kinetic - kinetic).abs() < 1e-12);
        assert!((energy.potential - potential).abs() < 1e-12);
        let positions: Vec<_> = arm.mass_positions(&state).collect();
        assert!((positions[1].0 - 0.5).abs() < 1e-12 && (positions[1].1 - 1.0).abs() < 1e-12);
        assert_eq!(arm.reach(), 1.5);
        // Joint 2 holds mass 2, 0.5 m out: 3·9.81·0.5; joint 1 also mass 1, on the axis.
        let mut gravity = Vec::new();
        arm.gravity_torques(&state, &mut gravity);
        assert!((gravity[1] - 3.0 * 9.81 * 0.5).abs() < 1e-12);
        assert!((gravity[0] - 3.0 * 9.81 * 0.5).abs() < 1e-12);
    }
}
