//! Links with mass and inertia of their own (the rigid model's rods): forward dynamics
//! against Pinocchio's, a uniform rod pendulum's period against its closed form, energy
//! conserved, and the scenario checks that refuse what the models cannot take.

use crate::common;

use std::f64::consts::PI;
use std::path::Path;

use armsim::expr::Expression;
use armsim::model::{Arm, Link, RigidModel};
use armsim::ode::System;
use armsim::scenario::Scenario;
use armsim::simulate::{RunError, simulate};

/// The problems `check` finds in `text`, as it prints them (file `x.toml`).
fn problem(text: &str) -> String {
    Scenario::parse(text, Path::new("x.toml"))
        .map(|_| String::new())
        .unwrap_or_else(|e| e.to_string())
}

/// Every frame's time and state [θ₁, θ₁', …].
fn frames(scenario: &Scenario) -> Vec<(f64, Vec<f64>)> {
    let mut states = Vec::new();
    simulate(scenario, 1.0, armsim::deadline::Cancel::never(), |frame| {
        states.push((frame.t, frame.state.to_vec()));
        Ok::<(), RunError>(())
    })
    .unwrap();
    states
}

#[test]
fn forward_dynamics_agree_with_pinocchio() {
    // tests/data/pinocchio_links.txt from tools/pinocchio_links.py: relative joint angles
    // q, q̇, torques τ and Pinocchio's q̈ = aba(q, q̇, τ); armsim's state is absolute,
    // θᵢ = q₁ + … + qᵢ, and q̈ᵢ = θ̈ᵢ − θ̈ᵢ₋₁.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pinocchio_links.txt");
    let text = std::fs::read_to_string(path).unwrap();
    let mut cases = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let numbers: Vec<f64> = line
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        let n = numbers[0] as usize;
        assert_eq!(numbers.len(), 2 + 9 * n);
        let gravity = numbers[1];
        let group = |k: usize| &numbers[2 + k * n..2 + (k + 1) * n];
        let links = (0..n)
            .map(|i| Link {
                length: group(0)[i],
                mass: group(1)[i],
                link_mass: group(2)[i],
                center_of_mass: group(3)[i],
                inertia: group(4)[i],
            })
            .collect();
        let (q, q_dot, torques, expected) = (group(5), group(6), group(7), group(8));
        let model = RigidModel::new(
            Arm { links, gravity },
            vec![0.0; n],
            torques.iter().map(|&t| Expression::constant(t)).collect(),
        );
        let (mut theta, mut omega) = (0.0, 0.0);
        let state: Vec<f64> = q
            .iter()
            .zip(q_dot)
            .flat_map(|(a, b)| {
                theta += a;
                omega += b;
                [theta, omega]
            })
            .collect();
        let mut dy = vec![0.0; 2 * n];
        model.rhs(0.0, &state, &mut dy);
        for i in 0..n {
            let got = dy[2 * i + 1] - if i > 0 { dy[2 * i - 1] } else { 0.0 };
            let want = expected[i];
            assert!(
                (got - want).abs() <= 1e-6 * want.abs().max(1.0),
                "case {cases}, joint {i}: q̈ {got} vs Pinocchio's {want}"
            );
        }
        cases += 1;
    }
    assert!(cases >= 40, "only {cases} cases");
}

#[test]
fn a_uniform_rod_pendulum_swings_with_the_period_of_its_closed_form() {
    // A rod of mass m and length L about one end: I = m L²/3, its weight at L/2, so small
    // swings have ω² = m g (L/2) / (m L²/3) = 3g/(2L), T = 2π √(2L/(3g)).
    let (length, gravity): (f64, f64) = (1.2, 9.81);
    let period = 2.0 * PI * (2.0 * length / (3.0 * gravity)).sqrt();
    let scenario = common::scenario(&format!(
        "model = \"rigid\"\nduration = {}\nfps = 400\ngravity = {gravity}\n\
         [solver]\nrtol = 1e-12\natol = 1e-14\n\
         [[joints]]\nlength = {length}\nmass = 0\nlink_mass = 2.5\nangle = {}\n",
        10.0 * period,
        -PI / 2.0 + 1e-3
    ));
    // Crossings of the hanging angle, interpolated between frames: half a period apart.
    let swing: Vec<(f64, f64)> = frames(&scenario)
        .into_iter()
        .map(|(t, state)| (t, state[0] + PI / 2.0))
        .collect();
    let crossings: Vec<f64> = swing
        .windows(2)
        .filter(|pair| pair[0].1 * pair[1].1 < 0.0)
        .map(|pair| {
            let ((t0, a0), (t1, a1)) = (pair[0], pair[1]);
            t0 + (t1 - t0) * a0 / (a0 - a1)
        })
        .collect();
    assert!(crossings.len() >= 19, "{} crossings", crossings.len());
    let measured =
        2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    // Amplitude 10⁻³ rad lengthens T by θ₀²/16 ≈ 6·10⁻⁸; the interpolation errs less.
    assert!(
        (measured - period).abs() < 1e-5 * period,
        "period {measured} s, closed form {period} s"
    );
}

#[test]
fn energy_is_conserved_by_a_free_chain_of_distributed_links() {
    // No damping, no torques: the rods' kinetic and potential energy included, the total
    // is a constant of the motion.
    let scenario = common::scenario(
        "model = \"rigid\"\nduration = 10\nfps = 20\n[solver]\nrtol = 1e-13\natol = 1e-13\n\
         [[joints]]\nlength = 0.4\nmass = 0.5\nlink_mass = 1.2\nangle = 0.3\nvelocity = 1.5\n\
         [[joints]]\nlength = 0.3\nmass = 0\nlink_mass = 0.8\ncom = 0.1\ninertia = 0.02\nangle = 1.1\nvelocity = -2\n\
         [[joints]]\nlength = 0.5\nmass = 0.3\nlink_mass = 0.6\ncom = 0.4\ninertia = 0\nangle = -0.4\n",
    );
    assert!(scenario.arm.has_rods());
    let energies: Vec<_> = frames(&scenario)
        .iter()
        .map(|(_, state)| scenario.arm.energy(state))
        .collect();
    let start = energies[0].total();
    let scale = energies
        .iter()
        .map(|e| e.kinetic.abs() + e.potential.abs())
        .fold(0.0, f64::max);
    let drift = energies
        .iter()
        .map(|e| (e.total() - start).abs())
        .fold(0.0, f64::max);
    assert!(
        energies.iter().any(|e| e.kinetic > 1.0),
        "the chain barely moves"
    );
    assert!(drift <= 1e-8 * scale, "drift {drift:e} J of {scale} J");
}

#[test]
fn defaults_are_a_uniform_rod_and_a_point_mass_link_is_unchanged() {
    let scenario = common::scenario(
        "model = \"rigid\"\nduration = 1\n[[joints]]\nlength = 0.6\nmass = 0.2\nlink_mass = 3\n\
         [[joints]]\nlength = 0.5\nmass = 1\n",
    );
    let rod = scenario.arm.links[0];
    assert_eq!(rod.center_of_mass, 0.3);
    assert!((rod.inertia - 3.0 * 0.36 / 12.0).abs() < 1e-15);
    assert_eq!(scenario.arm.links[1], Link::point_mass(0.5, 1.0));
}

#[test]
fn the_paper_model_refuses_link_mass_in_one_line() {
    let joint = "[[joints]]\nlength = 1\nmass = 0.5\nlink_mass = 1.2\n";
    assert_eq!(
        problem(&format!("duration = 1\n{joint}")),
        "x.toml: joints[0].link_mass: the paper model's links are massless rods with a point mass at the end; set model = \"rigid\""
    );
    assert_eq!(
        problem(&format!(
            "model = \"rigid\"\ncompare = [\"paper\"]\nduration = 1\n{joint}"
        )),
        "x.toml: joints[0].link_mass: the paper model's links are massless rods with a point mass at the end; use model = \"rigid\" and leave \"paper\" out of compare and variants"
    );
    assert_eq!(
        problem("duration = 1\n[[joints]]\nlength = 1\nmass = 1\ninertia = 0.1\n"),
        "x.toml: joints[0].inertia: the paper model's links are massless rods with a point mass at the end; set model = \"rigid\""
    );
}

#[test]
fn bad_link_fields_are_one_line_errors_naming_the_field() {
    let rigid = |fields: &str| {
        problem(&format!(
            "model = \"rigid\"\nduration = 1\n[[joints]]\nlength = 0.4\n{fields}"
        ))
    };
    for (fields, expected) in [
        (
            "mass = 0.5\nlink_mass = -1\n",
            "joints[0].link_mass: must be > 0 (got -1)",
        ),
        (
            "mass = 0.5\nlink_mass = 1\ncom = -0.1\n",
            "joints[0].com: must lie on the link, from 0 to its length 0.4 m (got -0.1)",
        ),
        (
            "mass = 0.5\nlink_mass = 1\ninertia = -0.01\n",
            "joints[0].inertia: must be >= 0 (got -0.01)",
        ),
        (
            "mass = 0.5\nlink_mass = 1\ninertia = nan\n",
            "joints[0].inertia: must be a finite number (got NaN)",
        ),
        (
            "mass = 0.5\ncom = 0.2\n",
            "joints[0].com: describes the rod's own mass; give it as link_mass (kg) beside it",
        ),
        (
            "mass = -0.5\nlink_mass = 1\n",
            "joints[0].mass: must be >= 0 (got -0.5)",
        ),
        // No mass at all is still refused, as before rods.
        ("mass = 0\n", "joints[0].mass: must be > 0 (got 0)"),
        (
            "mass = 0\nlink_mass = 1\ncom = 0\ninertia = 0\n",
            "joints[0].com: puts all the link's mass on its joint (mass, com and inertia all 0): it would turn without inertia",
        ),
    ] {
        assert_eq!(rigid(fields), format!("x.toml: {expected}"), "{fields}");
    }
}
