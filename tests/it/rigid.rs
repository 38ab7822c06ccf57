//! The exact rigid-body model against the paper's model where they must agree, and against
//! conservation of energy where the paper's cannot.

use std::path::Path;

use armsim::scenario::Scenario;
use armsim::simulate::{RunError, simulate};

fn scenario(text: &str) -> Scenario {
    Scenario::parse(text, Path::new("test.toml")).unwrap()
}

/// Every frame's state.
fn frames(scenario: &Scenario) -> Vec<Vec<f64>> {
    let mut states = Vec::new();
    simulate(scenario, 10.0, armsim::deadline::Cancel::never(), |frame| {
        states.push(frame.state.to_vec());
        Ok::<(), RunError>(())
    })
    .unwrap();
    states
}

#[test]
fn one_joint_rigid_equals_the_paper_model_with_b_equal_to_b_m_l_squared() {
    // θ'' = (τ − m g L cos θ)/(m L²) − B θ' is the rigid equation with damping b = B m L².
    let (length, mass, friction) = (5.0, 1.0, 0.5);
    let common = "duration = 20\nfps = 30\n[solver]\nrtol = 1e-13\natol = 1e-13\n[[joints]]\nlength = 5\nmass = 1\ntorque = \"50 + 10*sin(t)\"\nangle = 0.3\nvelocity = -1\n";
    let paper = scenario(&format!("{common}friction = {friction}\n"));
    let rigid = scenario(&format!(
        "model = \"rigid\"\n{common}damping = {}\n",
        friction * mass * length * length
    ));
    let (a, b) = (frames(&paper), frames(&rigid));
    assert_eq!(a.len(), 601);
    let worst = a
        .iter()
        .zip(&b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0f64, f64::max);
    assert!(worst < 1e-10, "largest difference {worst:e}");
}

/// A chain of n links, frictionless and without torques, started bent and moving.
fn free_chain(model: &str, n: usize) -> String {
    let mut text = format!(
        "model = \"{model}\"\nduration = 20\nfps = 10\n[solver]\nrtol = 1e-12\natol = 1e-12\n"
    );
    for i in 0..n {
        let angle = 0.4 * i as f64 - 0.9;
        let velocity = if i % 2 == 0 { 0.8 } else { -0.5 };
        text.push_str(&format!(
            "[[joints]]\nlength = {}\nmass = {}\nangle = {angle}\nvelocity = {velocity}\n",
            0.5 + 0.1 * (i % 3) as f64,
            1.0 + 0.5 * (i % 2) as f64
        ));
    }
    text
}

/// The largest |E(t) − E(0)| over the run, relative to the energy scale of the chain
/// (Σ m_k g × height of mass k at full stretch, plus the initial kinetic energy): a total
/// energy can pass through zero, so it cannot be its own scale.
fn energy_drift(scenario: &Scenario) -> f64 {
    let model = scenario.build_model();
    let arm = model.arm();
    let mut height = 0.0;
    let scale: f64 = arm
        .links
        .iter()
        .map(|l| {
            height += l.length;
            l.mass * arm.gravity * height
        })
        .sum::<f64>()
        + arm.energy(&scenario.initial_state()).kinetic;
    let initial = arm.energy(&scenario.initial_state()).total();
    frames(scenario)
        .iter()
        .map(|s| (arm.energy(s).total() - initial).abs() / scale)
        .fold(0.0, f64::max)
}

#[test]
fn frictionless_rigid_chains_conserve_energy() {
    for n in 2..=10 {
        let drift = energy_drift(&scenario(&free_chain("rigid", n)));
        assert!(drift < 1e-9, "n = {n}: relative energy drift {drift:e}");
    }
}

#[test]
fn the_paper_model_does_not_conserve_energy_for_two_joints_or_more() {
    // Its joints ignore the forces between links, so mechanical energy is not a constant of
    // its motion even without friction and torque: the point of the side-by-side figures.
    for n in [2, 4, 7] {
        let drift = energy_drift(&scenario(&free_chain("paper", n)));
        assert!(drift > 1e-3, "n = {n}: paper model drift only {drift:e}");
    }
}

#[test]
fn damping_never_adds_energy() {
    let mut text = free_chain("rigid", 4);
    text = text.replace("velocity = 0.8\n", "velocity = 0.8\ndamping = 0.3\n");
    text = text.replace("velocity = -0.5\n", "velocity = -0.5\ndamping = 0.1\n");
    let scenario = scenario(&text);
    let model = scenario.build_model();
    let energies: Vec<f64> = frames(&scenario)
        .iter()
        .map(|s| model.arm().energy(s).total())
        .collect();
    for pair in energies.windows(2) {
        assert!(
            pair[1] <= pair[0] + 1e-9,
            "energy rose from {} to {}",
            pair[0],
            pair[1]
        );
    }
    assert!(
        energies.last().unwrap() < &(energies[0] - 1.0),
        "damping took energy away"
    );
}
