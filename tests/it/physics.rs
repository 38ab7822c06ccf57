//! The paper's cases against independent numbers: a reference integration written here,
//! an analytic equilibrium, and conservation of energy.

use crate::common;

use std::path::Path;

use armsim::simulate::{RunError, simulate};
use common::{load, scenario};

/// θ'' = (τ − m g L cos θ)/(m L²) − B θ', by classical RK4 with step `dt`, written out here
/// independently of armsim's integrators. Returns θ at each multiple of `every` steps.
fn reference_one_joint(
    (length, mass, friction, torque, gravity): (f64, f64, f64, f64, f64),
    (theta0, omega0): (f64, f64),
    dt: f64,
    steps: usize,
    every: usize,
) -> Vec<f64> {
    let f = |theta: f64, omega: f64| {
        (
            omega,
            (torque - mass * gravity * length * theta.cos()) / (mass * length * length)
                - friction * omega,
        )
    };
    let (mut theta, mut omega) = (theta0, omega0);
    let mut samples = vec![theta];
    for step in 1..=steps {
        let (a1, b1) = f(theta, omega);
        let (a2, b2) = f(theta + 0.5 * dt * a1, omega + 0.5 * dt * b1);
        let (a3, b3) = f(theta + 0.5 * dt * a2, omega + 0.5 * dt * b2);
        let (a4, b4) = f(theta + dt * a3, omega + dt * b3);
        theta += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        omega += dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        if step % every == 0 {
            samples.push(theta);
        }
    }
    samples
}

#[test]
fn damped_driven_terminal_velocity_matches_a_reference_integration() {
    let scenario = load("damped_driven.toml");
    let summary = simulate(&scenario, 10.0, armsim::deadline::Cancel::never(), |_| {
        Ok::<(), RunError>(())
    })
    .unwrap();
    // θ at t = 0, 10, 20 s with dt = 1e-4 s.
    let theta = reference_one_joint(
        (5.0, 1.0, 0.5, 50.0, 9.81),
        (0.0, 0.0),
        1e-4,
        200_000,
        100_000,
    );
    let reference = (theta[2] - theta[1]) / 10.0;
    let computed = summary.joints[0].terminal_velocity;
    assert!(
        (computed - reference).abs() < 1e-6,
        "terminal velocity {computed} vs reference {reference}"
    );
    // The paper's 4.0 rad/s is τ/(B m L²), which assumes gravity averages out over time; it
    // does not (the arm is slower climbing than falling), so the true average is lower.
    let paper_estimate = 50.0 / (0.5 * 1.0 * 25.0);
    assert!(computed < paper_estimate - 0.1, "{computed}");
    assert!((summary.joints[0].final_angle - theta[2]).abs() < 1e-5);
}

#[test]
fn every_frame_of_the_driven_arm_matches_the_reference() {
    let scenario = load("damped_driven.toml");
    // Frames at 30 fps are every 1/30 s; the reference steps dt = 1/30000 s, so every
    // 1000th reference step is a frame.
    let theta = reference_one_joint(
        (5.0, 1.0, 0.5, 50.0, 9.81),
        (0.0, 0.0),
        1.0 / 30_000.0,
        600_000,
        1000,
    );
    let mut worst: f64 = 0.0;
    simulate(
        &scenario,
        10.0,
        armsim::deadline::Cancel::never(),
        |frame| {
            worst = worst.max((frame.state[0] - theta[frame.index as usize]).abs());
            Ok::<(), RunError>(())
        },
    )
    .unwrap();
    assert!(worst < 1e-6, "largest frame error {worst:e} rad");
}

#[test]
fn under_powered_arm_settles_where_torque_balances_gravity() {
    // τ = m g L cos θ* with the arm below the horizontal: θ* = −arccos(τ / (m g L)).
    let scenario = scenario(
        "duration = 150\nfps = 1\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\ntorque = 4\nangle = -1.3\n",
    );
    let summary = simulate(&scenario, 10.0, armsim::deadline::Cancel::never(), |_| {
        Ok::<(), RunError>(())
    })
    .unwrap();
    let expected = -(4.0f64 / 9.81).acos();
    let joint = &summary.joints[0];
    assert!(
        (joint.final_angle - expected).abs() < 1e-6,
        "{} vs {expected}",
        joint.final_angle
    );
    assert!(joint.final_velocity.abs() < 1e-6);
}

#[test]
fn frictionless_free_pendulum_conserves_energy() {
    let scenario = scenario(
        "duration = 20\nfps = 30\n[solver]\nrtol = 1e-12\natol = 1e-12\n\
         [[joints]]\nlength = 1\nmass = 1\nfriction = 0\ntorque = 0\nangle = 0.3\nvelocity = 2\n",
    );
    let model = scenario.build_model();
    let initial = 0.5 * 4.0 + 9.81 * 0.3f64.sin();
    let mut worst: f64 = 0.0;
    let summary = simulate(
        &scenario,
        10.0,
        armsim::deadline::Cancel::never(),
        |frame| {
            let energy = model.arm().energy(frame.state).total();
            worst = worst.max(((energy - initial) / initial).abs());
            Ok::<(), RunError>(())
        },
    )
    .unwrap();
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
    assert!((summary.energy.initial - initial).abs() < 1e-12);
}

#[test]
fn friction_only_takes_energy_away() {
    let scenario = load("free_pendulum.toml");
    let model = scenario.build_model();
    let mut previous = f64::INFINITY;
    simulate(
        &scenario,
        10.0,
        armsim::deadline::Cancel::never(),
        |frame| {
            let energy = model.arm().energy(frame.state).total();
            assert!(
                energy <= previous + 1e-9,
                "energy rose to {energy} at t = {}",
                frame.t
            );
            previous = energy;
            Ok::<(), RunError>(())
        },
    )
    .unwrap();
}

#[test]
fn all_methods_agree_on_the_four_joint_arm() {
    let base = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/four_joint.toml"),
    )
    .unwrap();
    let final_angles = |solver: &str| {
        let scenario = scenario(&format!("{base}\n[solver]\n{solver}\n"));
        let summary = simulate(&scenario, 10.0, armsim::deadline::Cancel::never(), |_| {
            Ok::<(), RunError>(())
        })
        .unwrap();
        summary
            .joints
            .iter()
            .map(|j| j.final_angle)
            .collect::<Vec<_>>()
    };
    let dop853 = final_angles("rtol = 1e-12\natol = 1e-12");
    for (solver, allowed) in [
        ("rtol = 1e-9\natol = 1e-9", 1e-5),
        ("method = \"rk45\"\nrtol = 1e-11\natol = 1e-11", 1e-5),
        ("method = \"rk4\"\ndt = 1e-4", 1e-5),
    ] {
        let other = final_angles(solver);
        for (a, b) in dop853.iter().zip(&other) {
            assert!((a - b).abs() < allowed, "{solver}: {a} vs {b}");
        }
    }
}

#[test]
fn frames_are_at_exactly_k_over_fps() {
    let scenario =
        scenario("duration = 7\nfps = 29.97\n[[joints]]\nlength = 1\nmass = 1\ntorque = 3\n");
    let mut count = 0;
    simulate(
        &scenario,
        10.0,
        armsim::deadline::Cancel::never(),
        |frame| {
            assert_eq!(frame.t, frame.index as f64 / 29.97);
            count += 1;
            Ok::<(), RunError>(())
        },
    )
    .unwrap();
    assert_eq!(count, (7.0f64 * 29.97).round() as u64 + 1);
}

#[test]
fn blow_up_is_reported_with_the_time_reached() {
    let scenario =
        scenario("duration = 5\n[[joints]]\nlength = 1\nmass = 1\ntorque = \"1/(1 - t)\"\n");
    let error = simulate(&scenario, 10.0, armsim::deadline::Cancel::never(), |_| {
        Ok::<(), RunError>(())
    })
    .unwrap_err();
    let message = error.to_string();
    assert!(
        message.starts_with("test.toml: integration failed: "),
        "{message}"
    );
    assert!(
        message.contains("t = 0.99") || message.contains("t = 1"),
        "{message}"
    );
}

#[test]
fn the_steady_rotation_matches_a_reference_integration() {
    // Figure 2's arm: RK4 (dt = 1e-4 s, written here) for 200 s, so the transient has
    // died out (it decays like e^{−B t}), then the times θ passes 2πk, each found by cubic
    // Hermite interpolation within its step; the period is their spacing.
    let (length, mass, friction, torque, gravity) = (5.0, 1.0, 0.5, 50.0, 9.81);
    let f = |theta: f64, omega: f64| {
        (
            omega,
            (torque - mass * gravity * length * theta.cos()) / (mass * length * length)
                - friction * omega,
        )
    };
    let dt = 1e-4;
    let (mut theta, mut omega, mut t) = (0.0f64, 0.0f64, 0.0f64);
    let mut crossings = Vec::new();
    while t < 230.0 {
        let (a1, b1) = f(theta, omega);
        let (a2, b2) = f(theta + 0.5 * dt * a1, omega + 0.5 * dt * b1);
        let (a3, b3) = f(theta + 0.5 * dt * a2, omega + 0.5 * dt * b2);
        let (a4, b4) = f(theta + dt * a3, omega + dt * b3);
        let (next_theta, next_omega) = (
            theta + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
            omega + dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4),
        );
        let turn = std::f64::consts::TAU;
        let k = (next_theta / turn).floor();
        if t > 200.0 && k > (theta / turn).floor() {
            // Hermite cubic through (θ, ω) at both ends, solved for θ = 2πk by bisection.
            let target = k * turn;
            let h = |s: f64| {
                let (s2, s3) = (s * s, s * s * s);
                (2.0 * s3 - 3.0 * s2 + 1.0) * theta
                    + (s3 - 2.0 * s2 + s) * dt * omega
                    + (-2.0 * s3 + 3.0 * s2) * next_theta
                    + (s3 - s2) * dt * next_omega
            };
            let (mut low, mut high) = (0.0, 1.0);
            for _ in 0..80 {
                let middle = 0.5 * (low + high);
                if h(middle) < target {
                    low = middle;
                } else {
                    high = middle;
                }
            }
            crossings.push(t + low * dt);
        }
        (theta, omega, t) = (next_theta, next_omega, t + dt);
    }
    let periods: Vec<f64> = crossings.windows(2).map(|w| w[1] - w[0]).collect();
    let reference = periods.iter().sum::<f64>() / periods.len() as f64;
    assert!(
        periods.iter().all(|p| (p - reference).abs() < 1e-9),
        "{periods:?}"
    );

    let scenario = load("damped_driven.toml");
    let summary = simulate(&scenario, 10.0, armsim::deadline::Cancel::never(), |_| {
        Ok::<(), RunError>(())
    })
    .unwrap();
    let rotation = summary.joints[0]
        .rotation
        .expect("Figure 2's arm ends rotating");
    assert!(
        (rotation.period - reference).abs() < 1e-9 * reference,
        "period {} vs reference {reference}",
        rotation.period
    );
    let mean = std::f64::consts::TAU / reference;
    assert!((rotation.mean_velocity - mean).abs() < 1e-9 * mean);
    // The paper's τ/(B m L²) = 4.0 rad/s is 0.76 % high; the 10 s window average from rest
    // (3.82) still holds the transient.
    assert!((4.0 / rotation.mean_velocity - 1.0 - 0.0076).abs() < 1e-4);
    assert!((summary.joints[0].terminal_velocity - rotation.mean_velocity).abs() > 0.1);
}

#[test]
fn runs_that_do_not_end_rotating_have_no_rotation() {
    // Figure 3's arm settles in its well; a damped free pendulum swings down; two joints are
    // not claimed.
    for name in [
        "underpowered.toml",
        "free_pendulum.toml",
        "double_pendulum.toml",
    ] {
        let scenario = load(name);
        let summary = simulate(&scenario, 10.0, armsim::deadline::Cancel::never(), |_| {
            Ok::<(), RunError>(())
        })
        .unwrap();
        assert!(
            summary.joints.iter().all(|j| j.rotation.is_none()),
            "{name}"
        );
    }
}

/// `armsim simulate` of the scenario `text` (written to a temporary file), its summary as
/// JSON.
fn summary_of(text: &str) -> serde_json::Value {
    let folder = tempfile::tempdir().unwrap();
    let file = folder.path().join("s.toml");
    std::fs::write(&file, text).unwrap();
    let output = common::armsim()
        .arg("simulate")
        .arg(&file)
        .args(["--summary", "-"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    serde_json::from_slice(&output.stdout).unwrap()
}

#[test]
fn the_summary_lists_where_a_constant_torque_balances_gravity() {
    // m g L = 1.5 · 9.81 · 0.8 = 11.772 N·m; τ = 4 N·m balances it at cos θ* = τ/(m g L):
    // below the horizontal (stable, the well's bottom) and above it (the saddle).
    let one_joint = |torque: &str| {
        format!(
            "duration = 150\nfps = 1\n[[joints]]\nlength = 0.8\nmass = 1.5\nfriction = 0.3\ntorque = {torque}\nangle = -1.3\n"
        )
    };
    let summary = summary_of(&one_joint("4"));
    let root = (4.0f64 / (1.5 * 9.81 * 0.8)).acos();
    let equilibria = summary["equilibria"].as_array().expect("equilibria listed");
    let found: Vec<(f64, bool)> = equilibria
        .iter()
        .map(|e| (e["angle"].as_f64().unwrap(), e["stable"].as_bool().unwrap()))
        .collect();
    assert_eq!(found.len(), 2, "{found:?}");
    assert!((found[0].0 + root).abs() < 1e-12 && found[0].1, "{found:?}");
    assert!(
        (found[1].0 - root).abs() < 1e-12 && !found[1].1,
        "{found:?}"
    );
    // The stable one is where the run comes to rest.
    let settled = summary["joints"][0]["final_angle"].as_f64().unwrap();
    assert!((settled + root).abs() < 1e-6, "{settled} vs {}", -root);
    // The saddle is not: started a hundredth of a radian above it, the arm leaves.
    let above =
        summary_of(&one_joint("4").replace("angle = -1.3", &format!("angle = {}", root + 0.01)));
    let left = above["joints"][0]["final_angle"].as_f64().unwrap();
    assert!((left - root).abs() > 0.5, "{left} stayed near {root}");
    // Beyond m g L nothing balances; a torque of time has no fixed balance to list.
    assert_eq!(
        summary_of(&one_joint("12"))["equilibria"],
        serde_json::json!([])
    );
    let varying = summary_of(&one_joint("\"4 + sin(t)\""));
    assert!(varying.get("equilibria").is_none(), "{varying}");
}

#[test]
fn the_summary_gives_each_joints_own_angle_beside_the_absolute_one() {
    // The shipped swing-up reaches q₁ = 60°, q₂ = 30° (link 2 relative to link 1) with zero
    // steady-state error: absolute θ₂ = 90°, its joint angle 30°.
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/two_joint_pd_swing_up.toml"),
    )
    .unwrap();
    let summary = summary_of(&text);
    let joint = |i: usize, field: &str| summary["joints"][i][field].as_f64().unwrap();
    let degree = std::f64::consts::PI / 180.0;
    assert!((joint(0, "joint_angle") - 60.0 * degree).abs() < 1e-4);
    assert_eq!(joint(0, "joint_angle"), joint(0, "final_angle"));
    assert!((joint(1, "final_angle") - 90.0 * degree).abs() < 1e-4);
    assert!((joint(1, "joint_angle") - 30.0 * degree).abs() < 1e-4);
    // Two joints: no one-joint balance to list.
    assert!(summary.get("equilibria").is_none());
}
