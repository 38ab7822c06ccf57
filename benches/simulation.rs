//! Speed of the simulation core: both models' right-hand sides, and a whole run.

use std::hint::black_box;
use std::path::Path;

use armsim::expr::Expression;
use armsim::model::{Arm, Link, PaperModel, RigidModel};
use armsim::ode::System;
use armsim::scenario::Scenario;
use armsim::simulate::{RunError, simulate};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn chain(n: usize) -> Arm {
    let links = (0..n)
        .map(|i| Link::point_mass(0.5 + 0.1 * (i % 5) as f64, 1.0 + (i % 3) as f64))
        .collect();
    Arm {
        links,
        gravity: 9.81,
    }
}

fn torques(n: usize) -> Vec<Expression> {
    (0..n)
        .map(|i| Expression::constant(10.0 + i as f64))
        .collect()
}

fn arm_of(n: usize) -> PaperModel {
    PaperModel::new(chain(n), vec![0.3; n], torques(n))
}

fn rhs(c: &mut Criterion) {
    let mut group = c.benchmark_group("paper_rhs");
    for n in [1, 4, 20, 100] {
        let model = arm_of(n);
        let y: Vec<f64> = (0..2 * n).map(|i| 0.1 * i as f64).collect();
        let mut dy = vec![0.0; 2 * n];
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| model.rhs(black_box(1.0), black_box(&y), &mut dy))
        });
    }
    group.finish();
}

fn rigid_rhs(c: &mut Criterion) {
    let mut group = c.benchmark_group("rigid_rhs");
    for n in [1, 4, 7, 10, 100, 1000] {
        let model = RigidModel::new(chain(n), vec![0.3; n], torques(n));
        let y: Vec<f64> = (0..2 * n).map(|i| 0.1 * i as f64).collect();
        let mut dy = vec![0.0; 2 * n];
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| model.rhs(black_box(1.0), black_box(&y), &mut dy))
        });
    }
    group.finish();
}

/// The same chains with every link also a uniform rod of its own (the rigid-body step).
fn rigid_rods_rhs(c: &mut Criterion) {
    let mut group = c.benchmark_group("rigid_rods_rhs");
    for n in [1, 4, 7, 10, 100, 1000] {
        let mut arm = chain(n);
        for link in &mut arm.links {
            *link = Link::uniform_rod(link.length, link.mass, 0.5 * link.mass);
        }
        let model = RigidModel::new(arm, vec![0.3; n], torques(n));
        let y: Vec<f64> = (0..2 * n).map(|i| 0.1 * i as f64).collect();
        let mut dy = vec![0.0; 2 * n];
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| model.rhs(black_box(1.0), black_box(&y), &mut dy))
        });
    }
    group.finish();
}

fn whole_run(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/four_joint.toml");
    let scenario = Scenario::load(&path).unwrap();
    c.bench_function("four_joint_20s_dop853_601_frames", |b| {
        b.iter(|| {
            let mut checksum = 0.0;
            simulate(
                &scenario,
                10.0,
                armsim::deadline::Cancel::never(),
                |frame| {
                    checksum += frame.state[0];
                    Ok::<(), RunError>(())
                },
            )
            .unwrap();
            black_box(checksum)
        })
    });
}

/// The right-hand side with drives: formula torques of t (the evaluated path), then DC
/// motors, PD controllers with gravity compensation and sliding friction, then every joint
/// held by static friction (the stick solve).
fn driven_rhs(c: &mut Criterion) {
    let mut group = c.benchmark_group("driven_rhs");
    for (label, joint) in [
        ("formula", "torque = \"10*sin(t)\"\n"),
        (
            "motor",
            "[joints.motor]\nvoltage = 12\nresistance = 2\ntorque_constant = 0.05\n\
             back_emf = 0.05\ngear_ratio = 10\nrotor_inertia = 1e-5\ninductance = 1e-3\n",
        ),
        (
            "pid",
            "coulomb = 0.5\n[joints.controller]\ntarget = 1\nkp = 50\nki = 5\nkd = 10\n\
             gravity_compensation = true\n",
        ),
        ("stuck", "coulomb = 100\n"),
    ] {
        for model in ["paper", "rigid"] {
            for n in [1, 2, 7] {
                let text = format!(
                    "model = \"{model}\"\nduration = 1\n{}",
                    format!("[[joints]]\nlength = 0.5\nmass = 1\n{joint}").repeat(n)
                );
                let scenario = Scenario::parse(&text, Path::new("bench.toml")).unwrap();
                let model_box = scenario.build_model();
                let y = scenario.initial_state();
                let mut dy = vec![0.0; y.len()];
                // Moving, except when measuring the stuck arm.
                let y: Vec<f64> = if label == "stuck" {
                    y
                } else {
                    y.iter()
                        .enumerate()
                        .map(|(i, v)| v + 0.1 * i as f64)
                        .collect()
                };
                group.bench_function(BenchmarkId::new(format!("{label}/{model}"), n), |b| {
                    b.iter(|| model_box.rhs(black_box(1.0), black_box(&y), &mut dy))
                });
            }
        }
    }
    group.finish();
}

/// Whole runs of the drive scenarios shipped.
fn drive_runs(c: &mut Criterion) {
    for name in [
        "dc_motor_spinup",
        "underpowered_stiction",
        "two_joint_pd_swing_up",
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml"));
        let scenario = Scenario::load(&path).unwrap();
        c.bench_function(&format!("run/{name}"), |b| {
            b.iter(|| {
                let mut checksum = 0.0;
                simulate(
                    &scenario,
                    10.0,
                    armsim::deadline::Cancel::never(),
                    |frame| {
                        checksum += frame.state[0];
                        Ok::<(), RunError>(())
                    },
                )
                .unwrap();
                black_box(checksum)
            })
        });
    }
}

/// Parse time of long formulas: linear in length, so 10^4 and 10^5 terms differ by about 10x.
fn formula_parse(c: &mut Criterion) {
    let mut group = c.benchmark_group("formula_parse");
    group.sample_size(10);
    for n in [10_000, 100_000] {
        let sum = vec!["sin(t+1+1)"; n].join("+");
        let powers = format!("{}^2", vec!["t"; n].join("^"));
        let nested = format!("{}t{}", "min(1, ".repeat(200), ")".repeat(200)).repeat(n / 200);
        let nested = nested.replace(")min", ")+min");
        for (name, text) in [("sum", sum), ("powers", powers), ("nested", nested)] {
            group.bench_function(BenchmarkId::new(name, n), |b| {
                b.iter(|| Expression::parse(black_box(&text), &["t"]).unwrap())
            });
        }
    }
    group.finish();
    // The evaluation a right-hand side pays for a typical torque.
    let torque = Expression::parse("10*sin(t+pi/2+0) - 0.5*t^2 + 3*(t < 5)", &["t"]).unwrap();
    c.bench_function("formula_eval", |b| {
        b.iter(|| torque.eval(black_box(&[1.25])))
    });
}

criterion_group!(
    benches,
    rhs,
    rigid_rhs,
    rigid_rods_rhs,
    whole_run,
    driven_rhs,
    drive_runs,
    formula_parse
);
criterion_main!(benches);
