//! Torque sweeps against the thresholds of the theory: going up, the rest state lasts until
//! the well vanishes at τ = m g L (a saddle-node); going down, the rotation lasts until the
//! homoclinic torque, which Melnikov's method puts at 4 m g L α / π with α = B / √(g/L).

mod common;

use armsim::analysis::sweep::{jumps, sweep};
use armsim::scenario::OutputKind;

#[test]
fn the_hysteresis_loop_jumps_at_the_saddle_node_and_the_homoclinic_torque() {
    let scenario = common::load("underpowered_sweep.toml");
    let OutputKind::Sweep(spec) = &scenario.outputs[0].kind else {
        panic!("the first output is the sweep");
    };
    let steps = sweep(&scenario, spec).unwrap();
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
