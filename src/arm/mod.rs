//! The chain itself: link lengths, masses and gravity, and what follows from geometry alone
//! (positions, velocities, energy), whatever the equations of motion. Models and drives
//! both build on it; it depends on neither.
//!
//! A link is a rigid body turning about its joint: a point mass at its far end (the
//! payload, where the next joint sits) and, optionally, the rod's own mass μ with its
//! centre of mass c along the rod and its rotational inertia I about that centre. About
//! the joint the body then has mass M = m + μ, first moment h = m L + μ c (its centre of
//! mass at h/M along the rod) and rotational inertia J = m L² + μ c² + I (parallel axes).
//! Without a rod (μ = I = 0) every sum below adds exact zeros, so a point-mass arm's
//! numbers are bit for bit what they were before rods existed.

pub mod statics;
pub mod trig;

/// One link: a rod of length L with a point mass m at its far end and, optionally, a mass
/// of its own (a uniform rod by default: see [`Link::uniform_rod`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Rod length L, m.
    pub length: f64,
    /// Point mass m at the rod's far end (a payload; may be 0 when the rod has mass), kg.
    pub mass: f64,
    /// The rod's own mass μ, kg (0: a massless rod).
    pub link_mass: f64,
    /// The rod's centre of mass c, m along the rod from the joint (0 ≤ c ≤ L).
    pub center_of_mass: f64,
    /// The rod's rotational inertia I about its centre of mass, kg·m².
    pub inertia: f64,
}

impl Link {
    /// A massless rod of `length` (m) with the point mass `mass` (kg) at its end.
    pub const fn point_mass(length: f64, mass: f64) -> Self {
        Self {
            length,
            mass,
            link_mass: 0.0,
            center_of_mass: 0.0,
            inertia: 0.0,
        }
    }

    /// A uniform rod of `length` (m) and mass `link_mass` (kg), centre of mass at L/2 and
    /// I = μ L²/12 about it, with the point mass `mass` (kg) at its end.
    pub fn uniform_rod(length: f64, mass: f64, link_mass: f64) -> Self {
        Self {
            length,
            mass,
            link_mass,
            center_of_mass: 0.5 * length,
            inertia: link_mass * length * length / 12.0,
        }
    }

    /// Whether the rod carries mass or inertia of its own (the rigid model only).
    pub(crate) fn has_rod(&self) -> bool {
        self.link_mass != 0.0 || self.inertia != 0.0
    }

    /// M = m + μ, kg.
    pub(crate) fn total_mass(&self) -> f64 {
        self.mass + self.link_mass
    }

    /// h = m L + μ c, kg·m: the body's first moment about its joint, along the rod.
    pub(crate) fn first_moment(&self) -> f64 {
        self.mass * self.length + self.link_mass * self.center_of_mass
    }

    /// J = m L² + μ c² + I, kg·m²: the body's rotational inertia about its joint.
    pub(crate) fn pivot_inertia(&self) -> f64 {
        self.mass * self.length * self.length
            + self.link_mass * self.center_of_mass * self.center_of_mass
            + self.inertia
    }
}

/// A planar chain, base first, joint 1 at the origin, gravity along −y.
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    pub links: Vec<Link>,
    /// Gravitational acceleration g, m/s².
    pub gravity: f64,
}

/// Mechanical energy of the point masses and the rods, J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    /// ½ Σ (m_k |v_k|² + μ_k |v_ck|² + I_k θ̇_k²), v_ck the velocity of rod k's centre.
    pub kinetic: f64,
    /// Σ (m_k y_k + μ_k y_ck) g, zero at the height of the base.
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
    pub(crate) fn mass_positions<'a>(
        &'a self,
        state: &'a [f64],
    ) -> impl Iterator<Item = (f64, f64)> + 'a {
        let mut position = (0.0, 0.0);
        self.links.iter().enumerate().map(move |(i, link)| {
            let (sin, cos) = state[2 * i].sin_cos();
            position.0 += link.length * cos;
            position.1 += link.length * sin;
            position
        })
    }

    /// Whether any link's rod has mass or inertia of its own.
    pub fn has_rods(&self) -> bool {
        self.links.iter().any(Link::has_rod)
    }

    /// The torque gravity exerts about each joint, as the joint's motor feels it, N·m: joint a
    /// holds up the masses beyond it, G_a = g Σ_{k≥a} [m_k (x_k − x(o_a)) + μ_k (x_ck − x(o_a))],
    /// with o_a the joint's position and x_ck = x(o_k) + c_k cos θ_k rod k's centre. This is
    /// the paper model's τ_grav,a and the rigid model's ∂V/∂q_a alike. `out` is resized to
    /// one entry per joint.
    pub(crate) fn gravity_torques(&self, state: &[f64], out: &mut Vec<f64>) {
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
            let link = self.links[i];
            let joint_x = if i > 0 { out[i - 1] } else { 0.0 };
            mass += link.mass;
            moment += link.mass * out[i];
            if link.link_mass != 0.0 {
                // The rod's centre, c_k along the link from its joint.
                let center_x = joint_x + link.center_of_mass * trig::sin_cos(state[2 * i]).1;
                mass += link.link_mass;
                moment += link.link_mass * center_x;
            }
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
            if link.has_rod() {
                // The rod's centre, c along the link from the joint (whose motion the sums
                // hold so far); its spin adds ½ I θ̇² (König).
                let center = link.center_of_mass;
                let center_x_velocity = x_velocity - center * sin * angular_velocity;
                let center_y_velocity = y_velocity + center * cos * angular_velocity;
                energy.kinetic += 0.5
                    * (link.link_mass
                        * (center_x_velocity * center_x_velocity
                            + center_y_velocity * center_y_velocity)
                        + link.inertia * angular_velocity * angular_velocity);
                energy.potential += link.link_mass * self.gravity * (height + center * sin);
            }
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
            links: vec![Link::point_mass(1.0, 2.0), Link::point_mass(0.5, 3.0)],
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

    #[test]
    fn a_rod_adds_its_centre_s_motion_and_its_spin() {
        // Link 1 a 2 kg rod (centre 0.25 m out, 0.05 kg·m² about it) with 1 kg at its end,
        // straight up and turning at 2 rad/s; link 2 a 3 kg point along +x, not turning.
        let rod = Link {
            length: 1.0,
            mass: 1.0,
            link_mass: 2.0,
            center_of_mass: 0.25,
            inertia: 0.05,
        };
        let arm = Arm {
            links: vec![rod, Link::point_mass(0.5, 3.0)],
            gravity: 9.81,
        };
        assert!(arm.has_rods());
        assert_eq!(rod.pivot_inertia(), 1.0 + 2.0 * 0.0625 + 0.05);
        let state = [std::f64::consts::FRAC_PI_2, 2.0, 0.0, 0.0];
        let energy = arm.energy(&state);
        // About the fixed joint: ½ J θ̇² for link 1; mass 2 moves with link 1's end, (−2, 0).
        let kinetic = 0.5 * (1.0 + 2.0 * 0.0625 + 0.05) * 4.0 + 0.5 * 3.0 * 4.0;
        let potential = 9.81 * (2.0 * 0.25 + 1.0 * 1.0 + 3.0 * 1.0);
        assert!((energy.kinetic - kinetic).abs() < 1e-12);
        assert!((energy.potential - potential).abs() < 1e-12);
        // Tilted to 30°: joint 1 holds the rod's weight at 0.25 cos 30° too.
        let mut gravity = Vec::new();
        let tilted = [std::f64::consts::FRAC_PI_6, 0.0, 0.0, 0.0];
        arm.gravity_torques(&tilted, &mut gravity);
        let cos = std::f64::consts::FRAC_PI_6.cos();
        let expected = 9.81 * (2.0 * 0.25 * cos + 1.0 * cos + 3.0 * (cos + 0.5));
        assert!((gravity[0] - expected).abs() < 1e-12);
        assert!((gravity[1] - 9.81 * 3.0 * 0.5).abs() < 1e-12);
    }
}
