//! Where a one-joint arm rests under a constant applied torque: the angles θ* at which the
//! torque balances gravity's,
//!
//!   τ = g h cos θ*   (θ from the horizontal, gravity along −y),
//!
//! with h = m L + μ c the link's first moment about the joint (m L for a point mass), and
//! whether each is stable. Linearised about θ*, the equation of motion of either model
//! (J θ'' = τ − g h cos θ − friction, J the link's inertia about the joint) gives
//! J δ'' = g h sin θ* δ − friction, so θ* is stable where sin θ* < 0 (the root below the
//! horizontal, −arccos(τ / (g h))) and a saddle where sin θ* > 0. At |τ| = g h the two meet
//! in one root (the saddle-node, not stable); beyond it there is none. Friction vanishes at rest, so Coulomb and static
//! friction leave these equilibria where they are (they add neighbouring rest states).

use serde::Serialize;

use super::Link;

/// One angle where the arm can rest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Equilibrium {
    /// θ*, absolute angle in (−π, π], rad.
    pub angle: f64,
    /// Whether a small push dies away (sin θ* < 0) rather than grows.
    pub stable: bool,
}

/// The equilibria of one link `link` under gravity `gravity` (m/s²) and the constant torque
/// `torque` (N·m), lowest angle first: two for |τ| < g h, the saddle-node for |τ| = g h,
/// none beyond. `None` where there is no weight (g h = 0) to balance: then every angle or
/// none is an equilibrium.
pub fn one_joint_equilibria(link: Link, gravity: f64, torque: f64) -> Option<Vec<Equilibrium>> {
    // m g L + μ g c, the point mass's product first so that a point-mass link's is as before.
    let weight_moment =
        link.mass * gravity * link.length + link.link_mass * gravity * link.center_of_mass;
    if !(weight_moment.is_finite() && weight_moment > 0.0 && torque.is_finite()) {
        return None;
    }
    let ratio = torque / weight_moment;
    if ratio.abs() > 1.0 {
        return Some(Vec::new());
    }
    let angle = ratio.acos();
    if angle == 0.0 || angle == std::f64::consts::PI {
        return Some(vec![Equilibrium {
            angle,
            stable: false,
        }]);
    }
    Some(vec![
        Equilibrium {
            angle: -angle,
            stable: true,
        },
        Equilibrium {
            angle,
            stable: false,
        },
    ])
}

/// The stable equilibrium of [`one_joint_equilibria`], rad, if there is one.
pub(crate) fn one_joint_rest(link: Link, gravity: f64, torque: f64) -> Option<f64> {
    one_joint_equilibria(link, gravity, torque)?
        .into_iter()
        .find(|e| e.stable)
        .map(|e| e.angle)
}

#[cfg(test)]
mod tests {
    use super::*;

    const LINK: Link = Link::point_mass(1.0, 1.0);

    #[test]
    fn roots_balance_the_torque_and_the_hanging_one_is_stable() {
        let found = one_joint_equilibria(LINK, 9.81, 4.0).unwrap();
        assert_eq!(found.len(), 2);
        for e in &found {
            assert!((9.81 * e.angle.cos() - 4.0).abs() < 1e-12);
        }
        assert!(found[0].stable && found[0].angle < 0.0);
        assert!(!found[1].stable && found[1].angle > 0.0);
        // No torque: hanging straight down, balanced straight up.
        let free = one_joint_equilibria(LINK, 9.81, 0.0).unwrap();
        assert!((free[0].angle + std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!(one_joint_equilibria(LINK, 9.81, 9.82).unwrap().is_empty());
        assert_eq!(one_joint_equilibria(LINK, 9.81, 9.81).unwrap().len(), 1);
        assert_eq!(one_joint_rest(LINK, 9.81, 9.81), None);
        assert_eq!(one_joint_equilibria(LINK, 0.0, 1.0), None);
    }

    #[test]
    fn a_uniform_rod_balances_at_its_centre() {
        // 2 kg rod of 1.5 m, no payload: its weight acts at 0.75 m, g h = 2·9.81·0.75.
        let rod = Link::uniform_rod(1.5, 0.0, 2.0);
        let found = one_joint_equilibria(rod, 9.81, 5.0).unwrap();
        for e in &found {
            assert!((2.0 * 9.81 * 0.75 * e.angle.cos() - 5.0).abs() < 1e-12);
        }
        assert!(
            one_joint_equilibria(rod, 9.81, 2.0 * 9.81 * 0.75 + 1e-9)
                .unwrap()
                .is_empty()
        );
    }
}
