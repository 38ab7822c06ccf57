//! Speed of the learning environments (issue 30): one swing-up step (5 RK4 substeps of the
//! 2-link rigid model), and N = 1024 arms stepped together over the cores.

use std::hint::black_box;
use std::sync::Arc;

use armsim::env::{Autoreset, Batch, Env, Task, VecEnv};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

fn single(c: &mut Criterion) {
    let mut group = c.benchmark_group("env_step");
    for (name, task) in [("swing_up", Task::swing_up()), ("reach", Task::reach())] {
        let mut env = Env::new(Arc::new(task), Some(200));
        env.reset(Some(0));
        let mut observation = vec![0.0f32; env.task().observation_len()];
        group.bench_function(name, |b| {
            b.iter(|| {
                let outcome = env.step(black_box(&[1.0, -0.5])).unwrap();
                if outcome.terminated || outcome.truncated {
                    env.reset(None);
                }
                env.observe(&mut observation);
                black_box(&observation);
            })
        });
    }
    group.finish();
}

fn vector(c: &mut Criterion) {
    let mut group = c.benchmark_group("vec_env_step");
    for n in [16, 1024] {
        let task = Arc::new(Task::swing_up());
        let o = task.observation_len();
        let mut envs = VecEnv::new(task, n, Some(200), Autoreset::NextStep);
        let mut observations = vec![0.0f32; n * o];
        envs.reset(Some(0), None, &mut observations);
        let actions = vec![0.5f32; 2 * n];
        let (mut rewards, mut terminated, mut truncated) =
            (vec![0.0; n], vec![false; n], vec![false; n]);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                envs.step(
                    &actions,
                    Batch {
                        observations: &mut observations,
                        rewards: &mut rewards,
                        terminated: &mut terminated,
                        truncated: &mut truncated,
                        final_observations: &mut [],
                    },
                )
                .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, single, vector);
criterion_main!(benches);
