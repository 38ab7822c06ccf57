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
        .map(|i| Link {
            length: 0.5 + 0.1 * (i % 5) as f64,
            mass: 1.0 + (i % 3) as f64,
        })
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

fn whole_run(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/four_joint.toml");
    let scenario = Scenario::load(&path).unwrap();
    c.bench_function("four_joint_20s_dop853_601_frames", |b| {
        b.iter(|| {
            let mut checksum = 0.0;
            simulate(&scenario, 10.0, |frame| {
                checksum += frame.state[0];
                Ok::<(), RunError>(())
            })
            .unwrap();
            black_box(checksum)
        })
    });
}

criterion_group!(benches, rhs, rigid_rhs, whole_run);
criterion_main!(benches);
