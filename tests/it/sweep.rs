//! Torque sweeps against the thresholds of the theory: going up, the rest state lasts until
//! the well vanishes at τ = m g L (a saddle-node); going down, the rotation lasts until the
//! homoclinic torque, which Melnikov's method puts at 4 m g L α / π with α = B / √(g/L).

use crate::common;

use std::path::Path;

use armsim::analysis::sweep::{jumps, sweep};
use armsim::scenario::OutputKind;

/// θ'' = (τ − m g L cos θ)/(m L²) − B θ' of the shipped arm (m = L = 1, B = 0.2), one
/// classical RK4 step of `dt`, written out here independently of armsim's integrators.
fn rk4(torque: f64, (theta, omega): (f64, f64), dt: f64) -> (f64, f64) {
    let f = |theta: f64, omega: f64| (omega, torque - 9.81 * theta.cos() - 0.2 * omega);
    let (a1, b1) = f(theta, omega);
    let (a2, b2) = f(theta + 0.5 * dt * a1, omega + 0.5 * dt * b1);
    let (a3, b3) = f(theta + 0.5 * dt * a2, omega + 0.5 * dt * b2);
    let (a4, b4) = f(theta + dt * a3, omega + dt * b3);
    (
        theta + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
        omega + dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4),
    )
}

/// The shipped up pass worked out here: the first step k at which the arm, at rest at the
/// bottom of the well of τ_k (θ* = −arccos(τ_k / (m g L)), analytic), leaves it within the
/// step's 60 s once the torque is τ_(k+1). Not after the saddle-node at m g L, where the
/// well is gone; maybe a step or two before, where the sudden step in torque throws the
/// arm over the saddle. Gives (τ_k, τ_(k+1)).
fn up_jump_bracket(values: &[f64]) -> (f64, f64) {
    for pair in values.windows(2) {
        let mut state = (-(pair[0] / 9.81).acos(), 0.0);
        for _ in 0..60_000 {
            state = rk4(pair[1], state, 1e-3);
            // Past the top and on round: rotating.
            if state.0 > std::f64::consts::PI {
                return (pair[0], pair[1]);
            }
        }
    }
    panic!("no jump up in {values:?}");
}

/// The homoclinic torque of the shipped arm by bisection: the torque at which the branch
/// of the saddle's unstable manifold that leaves it forwards just reaches the next saddle,
/// 2π on. Above it the manifold goes on round (a rotation exists), below it falls back
/// into the well (the rotation is gone).
fn homoclinic_torque() -> f64 {
    let goes_round = |torque: f64| {
        let saddle = (torque / 9.81).acos();
        let mut state = (saddle + 1e-7, 0.0);
        for _ in 0..2_000_000 {
            state = rk4(torque, state, 1e-3);
            if state.0 > saddle + 2.0 * std::f64::consts::PI {
                return true;
            }
            if state.1 < 0.0 {
                return false;
            }
        }
        panic!("undecided at {torque}");
    };
    let (mut low, mut high) = (0.5, 1.0);
    assert!(!goes_round(low) && goes_round(high));
    for _ in 0..30 {
        let middle = 0.5 * (low + high);
        if goes_round(middle) {
            high = middle;
        } else {
            low = middle;
        }
    }
    0.5 * (low + high)
}

#[test]
fn the_jumps_json_and_the_legend_bracket_the_independent_thresholds() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let folder = tempfile::tempdir().unwrap();
    // As a PDF too, whose legend is real text.
    let text = std::fs::read_to_string(root.join("scenarios/underpowered_sweep.toml"))
        .unwrap()
        .replace("file = \"sweep.png\"", "file = \"sweep.pdf\"");
    let file = folder.path().join("underpowered_sweep.toml");
    std::fs::write(&file, text).unwrap();
    let out = folder.path().join("out");
    common::render(&file, &out).assert().success();
    let read = |name: &str| std::fs::read_to_string(out.join("underpowered_sweep").join(name));
    let json: serde_json::Value = serde_json::from_str(&read("sweep.jumps.json").unwrap()).unwrap();
    // 0.3 to 12.3 N·m in 121 steps.
    let values: Vec<f64> = (0..121).map(|k| 0.3 + 0.1 * k as f64).collect();
    assert!(
        (json["step"].as_f64().unwrap() - 0.1).abs() < 1e-12,
        "{json}"
    );
    assert_eq!(json["parameter"], "joints[0].torque");
    assert_eq!(json["unit"], "N·m");
    let jumps = json["jumps"].as_array().unwrap();
    assert_eq!(jumps.len(), 2, "{json}");
    let bracket = |jump: &serde_json::Value| {
        let b = jump["bracket"].as_array().unwrap();
        (b[0].as_f64().unwrap(), b[1].as_f64().unwrap())
    };
    // Up: the bracket found by the independent integration, within a step of m g L.
    let (up, down) = (&jumps[0], &jumps[1]);
    assert_eq!(up["direction"], "up");
    let expected = up_jump_bracket(&values);
    let found = bracket(up);
    assert!(
        (found.0 - expected.0).abs() < 1e-9 && (found.1 - expected.1).abs() < 1e-9,
        "{found:?} vs {expected:?}"
    );
    assert!(found.1 <= 9.81 && 9.81 < found.1 + 0.1, "{found:?}");
    assert!(up["from"].as_f64().unwrap().abs() < 0.01 && up["to"].as_f64().unwrap() > 40.0);
    // Down: the bracket holds the homoclinic torque, by bisection (≈ Melnikov's 0.798).
    assert_eq!(down["direction"], "down");
    let homoclinic = homoclinic_torque();
    assert!((homoclinic - 0.798).abs() < 0.01, "{homoclinic}");
    let found = bracket(down);
    assert!(
        found.0 < homoclinic && homoclinic < found.1 && found.1 - found.0 < 0.1 + 1e-9,
        "{found:?} around {homoclinic}"
    );
    assert!(down["from"].as_f64().unwrap() > 0.5 && down["to"].as_f64().unwrap().abs() < 0.01);
    // The manifest lists the JSON as data beside the CSV.
    let manifest = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    let manifest: serde_json::Value = serde_json::from_str(&manifest).unwrap();
    let listed = common::by_path(&manifest, "underpowered_sweep/sweep.jumps.json");
    assert_eq!(listed["kind"], "data");
    // The legend says both, bracketed to the step as the independent numbers give them.
    if !common::pdf::available("pdftotext") {
        return;
    }
    let (_, words) = common::pdf::words(&out.join("underpowered_sweep/sweep.pdf"));
    let line: String = words.iter().map(|w| w.text.as_str()).collect();
    let around = values
        .windows(2)
        .find(|pair| pair[0] < homoclinic && homoclinic < pair[1])
        .map(|pair| (pair[0], pair[1]))
        .unwrap();
    // One entry for both: "jumps ↑ 9.7–9.8, ↓ 0.7–0.8 N·m".
    let (up, down) = (expected, around);
    let wanted = format!(
        "jumps↑{:.1}–{:.1},↓{:.1}–{:.1}N·m",
        up.0, up.1, down.0, down.1
    );
    assert!(line.contains(&wanted), "{wanted:?} not in {line:?}");
}

#[test]
fn start_rest_begins_each_pass_at_the_bottom_of_its_well() {
    // Down from 9 N·m: hanging straight down (the scenario's angle) at 9 N·m is far above
    // the saddle's energy, so the arm is thrown into the rotation; from rest it stays in
    // the well, at θ* = −arccos(9 / 9.81).
    let text = |start: &str| {
        format!(
            "duration = 60\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\ntorque = 0.3\nangle = -1.5707963267948966\n[[outputs]]\nkind = \"sweep\"\nfile = \"s.png\"\nparameter = \"joints[0].torque\"\nvalues = [0.3, 9.0]\nsteps = 3\ndirection = \"down\"\nwindow = 20\n{start}"
        )
    };
    let first_step = |start: &str| {
        let scenario = common::scenario(&text(start));
        let OutputKind::Sweep(spec) = &scenario.outputs[0].kind else {
            panic!("a sweep");
        };
        sweep(&scenario, spec, armsim::deadline::Cancel::never()).unwrap()[0]
    };
    let thrown = first_step("");
    assert_eq!(thrown.value, 9.0);
    assert!(thrown.terminal_velocity > 40.0, "{thrown:?}");
    assert_eq!(first_step("start = \"scenario\"\n"), thrown);
    let rested = first_step("start = \"rest\"\n");
    let bottom = -(9.0f64 / 9.81).acos();
    assert!(rested.terminal_velocity.abs() < 1e-6, "{rested:?}");
    assert!(
        (rested.final_angle - bottom).abs() < 1e-6,
        "{rested:?} vs {bottom}"
    );
    // Up, from rest at 0.3 N·m: θ* = −arccos(0.3 / 9.81), not the scenario's −π/2.
    let up = common::scenario(&text("start = \"rest\"\n").replace("\"down\"", "\"up\""));
    let OutputKind::Sweep(spec) = &up.outputs[0].kind else {
        panic!("a sweep");
    };
    let first = sweep(&up, spec, armsim::deadline::Cancel::never()).unwrap()[0];
    assert!(
        (first.final_angle + (0.3f64 / 9.81).acos()).abs() < 1e-6,
        "{first:?}"
    );
}

#[test]
fn the_hysteresis_loop_jumps_at_the_saddle_node_and_the_homoclinic_torque() {
    let scenario = common::load("underpowered_sweep.toml");
    let OutputKind::Sweep(spec) = &scenario.outputs[0].kind else {
        panic!("the first output is the sweep");
    };
    let steps = sweep(&scenario, spec, armsim::deadline::Cancel::never()).unwrap();
    // Both passes run every value: `to` twice, in the middle.
    assert_eq!(steps.len(), 2 * spec.steps as usize);
    assert_eq!(steps[spec.steps as usize - 1].value, spec.values.1);
    assert_eq!(steps[spec.steps as usize].value, spec.values.1);
    let step = (spec.values.1 - spec.values.0) / (spec.steps - 1) as f64;
    let found = jumps(&steps);
    assert_eq!(found.len(), 2, "{found:?}");
    let (up, down) = (found[0], found[1]);
    assert!(up.0.up && !down.0.up);
    // Up: at rest, then rotating, at the last step where the well still holds the arm
    // started at its previous bottom, within two steps below m g L.
    let saddle_node = 9.81;
    assert!(up.0.terminal_velocity.abs() < 1e-3 && up.1.terminal_velocity > 40.0);
    assert!(
        up.1.value <= saddle_node + step && up.1.value > saddle_node - 2.0 * step,
        "{up:?}"
    );
    // Down: rotating, then at rest, across the homoclinic torque.
    let alpha = 0.2 / 9.81f64.sqrt();
    let melnikov = 4.0 * 9.81 * alpha / std::f64::consts::PI;
    assert!((melnikov - 0.798).abs() < 1e-3);
    assert!(down.0.terminal_velocity > 0.5 && down.1.terminal_velocity.abs() < 1e-2);
    assert!(
        down.1.value < melnikov && melnikov < down.0.value + 1e-9,
        "{down:?} around {melnikov}"
    );
    // Far above both, the rotation's mean velocity is near the paper's τ/(B m L²).
    let last = steps[spec.steps as usize - 1];
    assert!((last.terminal_velocity - last.value / 0.2).abs() / (last.value / 0.2) < 0.01);
}
