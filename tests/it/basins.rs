//! Basin maps and separatrices against independent numbers: the shares an independent
//! scipy integration of 30 000 starts gives, a reference RK4 written here, the energy
//! argument for a free damped pendulum, and starts either side of a stable manifold.

use crate::common;

use std::f64::consts::{PI, TAU};

use armsim::analysis::basins::{Attractor, Classifier, basin_map, csv, start};
use armsim::analysis::separatrix::separatrices;
use armsim::scenario::{Basins, OutputKind, Scenario};
use std::path::Path;

/// Figures 3–5's arm: L = 1 m, m = 1 kg, B = 0.2, τ = 4 N·m.
const UNDERPOWERED: &str =
    "duration = 80.0\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\ntorque = 4.0\n";

fn spec(resolution: (u32, u32), horizon: f64) -> Basins {
    Basins {
        joint: 0,
        theta: (-4.0, 3.0),
        omega: (-10.0, 10.0),
        resolution,
        horizon,
        trajectories: Vec::new(),
        data: None,
        separatrices: true,
    }
}

#[test]
fn the_shipped_map_has_the_shares_an_independent_integration_finds() {
    // scipy (DOP853, all 30 000 starts of the 200 × 150 grid as one vectorized system,
    // 80 s): 74 % rotating, 22 % at rest in the well at θ*, the rest in the wells 2π and 4π
    // lower (the numbers).
    let scenario = common::load("underpowered_basins.toml");
    let OutputKind::Basins(spec) = &scenario.outputs[0].kind else {
        panic!("the first output is the basin map");
    };
    let map = basin_map(&scenario, spec, armsim::deadline::Cancel::never()).unwrap();
    let share = |a: Attractor| {
        map.fates.iter().filter(|f| f.attractor == a).count() as f64 / map.fates.len() as f64
    };
    assert!((share(Attractor::Rotating(1)) - 0.74).abs() < 0.01);
    assert!((share(Attractor::Rest(0)) - 0.22).abs() < 0.01);
    let lower = share(Attractor::Rest(-1)) + share(Attractor::Rest(-2));
    assert!((0.03..0.05).contains(&lower), "{lower}");
    assert_eq!(share(Attractor::Unsettled), 0.0);
    // θ* = −arccos(τ / m g L).
    assert!((map.equilibrium.unwrap() + (4.0f64 / 9.81).acos()).abs() < 1e-12);
    // The paper's (0, 3.5) and (0, −5) lie outside the well's basin.
    let classifier = Classifier::new(&scenario, 0, armsim::deadline::Cancel::never());
    for start in [(0.0, 3.5), (0.0, -5.0)] {
        let fate = classifier.fate(start, 80.0).unwrap();
        assert_eq!(fate.attractor, Attractor::Rotating(1), "{start:?}");
    }
}

/// θ'' = (τ − m g L cos θ)/(m L²) − B θ' by RK4 (dt = 1e-3 s), written here; the state at
/// `horizon`.
fn reference((theta, omega): (f64, f64), torque: f64, horizon: f64) -> (f64, f64) {
    let f = |theta: f64, omega: f64| (omega, torque - 9.81 * theta.cos() - 0.2 * omega);
    let dt = 1e-3;
    let (mut th, mut om) = (theta, omega);
    for _ in 0..(horizon / dt).round() as usize {
        let (a1, b1) = f(th, om);
        let (a2, b2) = f(th + 0.5 * dt * a1, om + 0.5 * dt * b1);
        let (a3, b3) = f(th + 0.5 * dt * a2, om + 0.5 * dt * b2);
        let (a4, b4) = f(th + dt * a3, om + dt * b3);
        th += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        om += dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
    }
    (th, om)
}

#[test]
fn labels_are_what_a_reference_run_to_the_horizon_gives() {
    let scenario = common::scenario(UNDERPOWERED);
    let classifier = Classifier::new(&scenario, 0, armsim::deadline::Cancel::never());
    assert!(classifier.is_exact());
    let rest = -(4.0f64 / 9.81).acos();
    let mut state = 11u64;
    let mut random = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut compared = 0;
    for _ in 0..60 {
        let start = (-4.0 + 7.0 * random(), -10.0 + 20.0 * random());
        let (theta, omega) = reference(start, 4.0, 80.0);
        let expected = if omega.abs() < 0.05 {
            Attractor::Rest(((theta - rest) / TAU).round() as i64)
        } else if omega > 1.0 {
            Attractor::Rotating(1)
        } else {
            continue;
        };
        let fate = classifier.fate(start, 80.0).unwrap();
        assert_eq!(fate.attractor, expected, "start {start:?}");
        // Proven early: rests well before the horizon, rotations within a few turns.
        assert!(fate.time < 80.0, "{start:?}");
        compared += 1;
    }
    assert!(compared >= 55, "{compared}");
}

#[test]
fn a_free_damped_pendulum_rests_where_its_energy_says() {
    // τ = 0: E = ½θ̇² + (g/L) sin θ only falls. Below the saddles' energy g/L, between the
    // saddles at −3π/2 and π/2, a start stays in the well at −π/2; nothing can turn forever.
    let scenario = common::scenario(
        "duration = 80.0\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\ntorque = 0.0\n",
    );
    let map = basin_map(
        &scenario,
        &spec((70, 50), 80.0),
        armsim::deadline::Cancel::never(),
    )
    .unwrap();
    let mut inside = 0;
    for j in 0..50 {
        for i in 0..70 {
            let (theta, omega) = (start((-4.0, 3.0), i, 70), start((-10.0, 10.0), j, 50));
            let fate = map.fates[(j * 70 + i) as usize];
            assert!(
                matches!(fate.attractor, Attractor::Rest(_)),
                "{theta}, {omega}"
            );
            let energy = 0.5 * omega * omega + 9.81 * theta.sin();
            if energy < 9.81 && theta > -1.5 * PI && theta < 0.5 * PI {
                assert_eq!(fate.attractor, Attractor::Rest(0), "{theta}, {omega}");
                inside += 1;
            }
        }
    }
    assert!(inside > 500, "{inside}");
    assert!((map.equilibrium.unwrap() + PI / 2.0).abs() < 1e-12);
}

#[test]
fn starts_either_side_of_a_stable_manifold_end_in_different_basins() {
    let scenario = common::scenario(UNDERPOWERED);
    let classifier = Classifier::new(&scenario, 0, armsim::deadline::Cancel::never());
    let model = scenario.build_model();
    let saddle = (4.0f64 / 9.81).acos();
    let manifolds = separatrices(
        model.as_ref(),
        &[saddle],
        ((-4.0, 3.0), (-10.0, 10.0)),
        80.0,
        armsim::deadline::Cancel::never(),
    )
    .unwrap();
    assert_eq!(manifolds.len(), 4);
    let mut checked = 0;
    for manifold in manifolds.iter().filter(|m| m.stable) {
        // Points along the branch, away from the saddle, nudged across it both ways.
        for k in [40, 120, 300] {
            let Some(window) = manifold.points.get(k - 1..=k + 1) else {
                continue;
            };
            let (a, p, b) = (window[0], window[1], window[2]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let norm = dx.hypot(dy);
            let (nx, ny) = (-dy / norm, dx / norm);
            let delta = 1e-4;
            let one = classifier
                .fate((p.0 + delta * nx, p.1 + delta * ny), 80.0)
                .unwrap();
            let other = classifier
                .fate((p.0 - delta * nx, p.1 - delta * ny), 80.0)
                .unwrap();
            assert_ne!(one.attractor, other.attractor, "at {p:?}");
            checked += 1;
        }
    }
    assert!(checked >= 4, "{checked}");
}

#[test]
fn the_csv_has_a_row_per_start_at_cell_centres() {
    let scenario = common::scenario(UNDERPOWERED);
    let map = basin_map(
        &scenario,
        &spec((8, 5), 40.0),
        armsim::deadline::Cancel::never(),
    )
    .unwrap();
    let text = csv(&map);
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("theta0,omega0,attractor,final_angle,final_velocity")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 40);
    // Rows from the low end of omega; θ₀ = lo + (i + ½)(hi − lo)/cols.
    let first: Vec<f64> = rows[0][..2].iter().map(|v| v.parse().unwrap()).collect();
    assert_eq!(first, [-4.0 + 0.5 * 7.0 / 8.0, -10.0 + 0.5 * 20.0 / 5.0]);
    let ninth: f64 = rows[8][1].parse().unwrap();
    assert_eq!(ninth, -10.0 + 1.5 * 20.0 / 5.0);
    for row in &rows {
        assert!(
            row[2].starts_with("rest:")
                || row[2] == "rotating:+"
                || row[2] == "rotating:-"
                || row[2] == "unsettled",
            "{row:?}"
        );
        assert!(row[3].parse::<f64>().is_ok() && row[4].parse::<f64>().is_ok());
    }
}

#[test]
fn an_arm_the_proofs_do_not_cover_is_judged_at_the_horizon() {
    // Static friction: the proofs' equation does not hold; every start is run out.
    let scenario = common::scenario(
        "duration = 10.0\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\ntorque = 4.0\n\
         coulomb = 2.0\nbreakaway = 3.0\n",
    );
    let classifier = Classifier::new(&scenario, 0, armsim::deadline::Cancel::never());
    assert!(!classifier.is_exact());
    // From rest inside the held interval it stays put: at rest in the well.
    let fate = classifier.fate((-1.2, 0.0), 10.0).unwrap();
    assert_eq!(fate.attractor, Attractor::Rest(0));
    assert_eq!(fate.time, 10.0);
}

#[test]
fn a_negative_torque_mirrors_the_map() {
    // τ = −4 N·m: the well is at θ* = −π + arccos(4 / 9.81), rotations turn backwards; the
    // labels agree with the reference run.
    let scenario = common::scenario(
        "duration = 80.0\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\ntorque = -4.0\n",
    );
    let classifier = Classifier::new(&scenario, 0, armsim::deadline::Cancel::never());
    let rest = -PI + (4.0f64 / 9.81).acos();
    assert!((classifier.equilibrium().unwrap() - rest).abs() < 1e-12);
    let mut compared = 0;
    for k in 0..40 {
        let start = (
            -4.0 + 7.0 * f64::from(k % 8) / 8.0,
            -10.0 + 20.0 * f64::from(k / 8) / 5.0,
        );
        let (theta, omega) = reference(start, -4.0, 80.0);
        let expected = if omega.abs() < 0.05 {
            Attractor::Rest(((theta - rest) / TAU).round() as i64)
        } else if omega < -1.0 {
            Attractor::Rotating(-1)
        } else {
            continue;
        };
        assert_eq!(
            classifier.fate(start, 80.0).unwrap().attractor,
            expected,
            "{start:?}"
        );
        compared += 1;
    }
    assert!(compared >= 35, "{compared}");
}

#[test]
fn a_basin_map_draws_no_trajectory_unless_asked() {
    // A phase plane draws the joint's own start by default; a basin map, as the README says,
    // none (issue 33: one was drawn that nobody asked for).
    let text = |extra: &str| {
        format!(
            "duration = 5\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.5\nangle = 1\n\
             [[outputs]]\nkind = \"basins\"\nfile = \"b.png\"\nresolution = [4, 3]\n{extra}"
        )
    };
    let spec = |extra: &str| {
        let scenario = Scenario::parse(&text(extra), Path::new("b.toml")).unwrap();
        let OutputKind::Basins(spec) = &scenario.outputs[0].kind else {
            panic!("a basin map");
        };
        spec.trajectories.clone()
    };
    assert_eq!(spec(""), Vec::<(f64, f64)>::new());
    assert_eq!(spec("trajectories = [[0.5, 1.0]]\n"), vec![(0.5, 1.0)]);
}
