use std::path::Path;
use std::sync::Arc;

use super::*;
use crate::scenario::Scenario;

fn task(text: &str, options: Options) -> Result<Task, EnvError> {
    let text = format!("duration = 1\n{text}");
    Task::from_scenario(
        Scenario::parse(&text, Path::new("t.toml")).unwrap(),
        options,
    )
}

const DOUBLE: &str = "model = \"rigid\"\n\
    [[joints]]\nlength = 1.2\nmass = 0.8\ndamping = 0.3\nangle = 0.4\nvelocity = 0.5\n\
    [[joints]]\nlength = 0.7\nmass = 1.5\ndamping = 0.2\nangle = -0.6\nvelocity = -1\n";

/// The textbook double pendulum in joint coordinates (Spong's two-link manipulator, point
/// masses, angles from +x, gravity along −y): M(q) q̈ = τ − c(q, q̇) − G(q) − b q̇.
fn textbook(y: [f64; 4], torque: [f64; 2]) -> [f64; 4] {
    let (m1, m2, l1, l2, g) = (0.8, 1.5, 1.2, 0.7, 9.81);
    let (b1, b2) = (0.3, 0.2);
    let [q1, w1, q2, w2] = y;
    let h = m2 * l1 * l2 * q2.sin();
    let m11 = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * q2.cos();
    let m12 = m2 * l2 * l2 + m2 * l1 * l2 * q2.cos();
    let m22 = m2 * l2 * l2;
    let c1 = -h * (2.0 * w1 * w2 + w2 * w2);
    let c2 = h * w1 * w1;
    let g1 = (m1 + m2) * g * l1 * q1.cos() + m2 * g * l2 * (q1 + q2).cos();
    let g2 = m2 * g * l2 * (q1 + q2).cos();
    let r1 = torque[0] - c1 - g1 - b1 * w1;
    let r2 = torque[1] - c2 - g2 - b2 * w2;
    let det = m11 * m22 - m12 * m12;
    [
        w1,
        (m22 * r1 - m12 * r2) / det,
        w2,
        (m11 * r2 - m12 * r1) / det,
    ]
}

/// A fine RK4 of the textbook equations, written here independently of armsim's.
fn reference(mut y: [f64; 4], torque: [f64; 2], duration: f64) -> [f64; 4] {
    let steps = 20_000;
    let h = duration / steps as f64;
    for _ in 0..steps {
        let add = |y: [f64; 4], k: [f64; 4], s: f64| std::array::from_fn(|i| y[i] + s * k[i]);
        let k1 = textbook(y, torque);
        let k2 = textbook(add(y, k1, 0.5 * h), torque);
        let k3 = textbook(add(y, k2, 0.5 * h), torque);
        let k4 = textbook(add(y, k3, h), torque);
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    y
}

#[test]
fn steps_follow_the_textbook_double_pendulum_with_the_torque_held() {
    let options = Options {
        action_limits: Some(vec![5.0, 5.0]),
        substeps: Some(20),
        ..Options::default()
    };
    let mut env = Env::new(Arc::new(task(DOUBLE, options).unwrap()), None);
    env.reset(Some(0));
    // Held 1.5 and −0.7 N·m for 20 steps of 0.05 s; 9 N·m asked of joint 2 is clipped to 5.
    let mut q = [0.4, 0.5, -1.0, -1.5];
    for (actions, torque) in [([1.5f32, -0.7], [1.5, -0.7]), ([-2.0, 9.0], [-2.0, 5.0])] {
        for _ in 0..10 {
            env.step(&actions).unwrap();
        }
        q = reference(q, torque, 0.5);
        let mut observation = [0.0f32; 6];
        env.observe(&mut observation);
        let y = env.state();
        let joint = [y[0], y[1], y[2] - y[0], y[3] - y[1]];
        for (got, want) in joint.iter().zip(q) {
            assert!((got - want).abs() < 1e-6, "{joint:?} vs {q:?}");
        }
        assert!((f64::from(observation[0]) - q[0].cos()).abs() < 1e-6);
        assert!((f64::from(observation[3]) - q[2].sin()).abs() < 1e-6);
        assert!((f64::from(observation[5]) - q[3]).abs() < 1e-5);
    }
    assert_eq!(env.input(), &[-2.0, 5.0]);
    assert!((env.t() - 1.0).abs() < 1e-12);
}

#[test]
fn an_undamped_free_arm_keeps_its_energy_to_the_order_of_rk4() {
    let text = DOUBLE
        .replace("damping = 0.3", "damping = 0")
        .replace("damping = 0.2", "damping = 0");
    let drift = |substeps: u32| {
        let options = Options {
            substeps: Some(substeps),
            ..Options::default()
        };
        let mut env = Env::new(Arc::new(task(&text, options).unwrap()), None);
        env.reset(Some(1));
        let arm = env.task().scenario().arm.clone();
        let start = arm.energy(env.state()).total();
        for _ in 0..100 {
            env.step(&[0.0, 0.0]).unwrap();
        }
        ((arm.energy(env.state()).total() - start) / start).abs()
    };
    // Over 5 s of a chaotic swing: h = 10 ms keeps the energy to 0.5 %, and halving the
    // step divides the drift by about 2⁴.
    let (coarse, fine) = (drift(5), drift(10));
    assert!(coarse < 5e-3, "{coarse}");
    assert!(coarse / fine > 10.0, "{coarse} / {fine}");
}

#[test]
fn swing_up_rewards_the_tip_height() {
    let mut env = Env::new(Arc::new(Task::swing_up()), Some(200));
    env.reset(Some(3));
    let outcome = env.step(&[0.0, 0.0]).unwrap();
    // Hanging within 0.1 rad: tip height ≈ −2 m of a 2 m reach, r ≈ −1.
    assert!(
        outcome.reward < -0.98 && outcome.reward > -1.0,
        "{outcome:?}"
    );
    assert!(!outcome.terminated && !outcome.truncated);
    for _ in 1..199 {
        assert!(!env.step(&[0.0, 0.0]).unwrap().truncated);
    }
    assert!(env.step(&[0.0, 0.0]).unwrap().truncated);
}

#[test]
fn a_seed_gives_the_same_episode_and_another_seed_another() {
    let task = Arc::new(Task::reach());
    let run = |seed: u64| {
        let mut env = Env::new(Arc::clone(&task), None);
        env.reset(Some(seed));
        let mut trace = Vec::new();
        for k in 0..20 {
            let a = (k as f32 * 0.3).sin();
            env.step(&[a, -a]).unwrap();
            let mut observation = [0.0f32; 10];
            env.observe(&mut observation);
            trace.extend(observation);
        }
        trace
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

#[test]
fn reach_ends_at_the_target_and_draws_targets_within_reach() {
    let task = Arc::new(Task::reach());
    let mut env = Env::new(Arc::clone(&task), None);
    for seed in 0..500 {
        env.reset(Some(seed));
        let (x, y) = env.target();
        let r = x.hypot(y);
        assert!((0.2..=0.9).contains(&r), "{r}");
    }
    // One link reaches only its circle: the targets lie on it.
    let options = Options {
        goal: Goal::Reach { tolerance: 0.05 },
        ..Options::default()
    };
    let one =
        Arc::new(super::tests::task("[[joints]]\nlength = 0.4\nmass = 1\n", options).unwrap());
    let mut single = Env::new(one, None);
    for seed in 0..20 {
        single.reset(Some(seed));
        let (x, y) = single.target();
        assert!((x.hypot(y) - 0.4).abs() < 1e-12, "{x}, {y}");
    }
    // Put the target where the tip is: the next step ends the episode.
    env.reset(Some(9));
    env.target = env.tip();
    let outcome = env.step(&[0.0, 0.0]).unwrap();
    assert!(outcome.terminated, "{outcome:?}");
    assert!(outcome.reward > -0.01);
    let mut observation = [0.0f32; 10];
    env.observe(&mut observation);
    let tip = env.tip();
    assert!((f64::from(observation[8]) - (tip.0 - env.target.0)).abs() < 1e-6);
}

#[test]
fn a_motor_joint_takes_a_voltage() {
    // A motor without inductance at a horizontal joint without gravity: at rest the torque
    // is N k_t V / R, so θ'' = N k_t V / (R m L²) (rotor inertia 0).
    let text = "gravity = 0\n[[joints]]\nlength = 0.5\nmass = 2\nfriction = 0\n\
        [joints.motor]\nvoltage = 0\nresistance = 2\ntorque_constant = 0.1\n\
        back_emf = 0.1\ngear_ratio = 10\nvoltage_limit = 6\n";
    let options = Options {
        substeps: Some(1),
        dt: 1e-4,
        ..Options::default()
    };
    let task = task(text, options).unwrap();
    assert!(task.is_motor(0));
    assert_eq!(task.action_limits(), &[6.0]);
    let mut env = Env::new(Arc::new(task), None);
    env.reset(Some(0));
    env.step(&[4.0]).unwrap();
    let acceleration = env.state()[1] / 1e-4;
    let expected = 10.0 * 0.1 * 4.0 / 2.0 / (2.0 * 0.25);
    assert!(
        (acceleration - expected).abs() < 1e-3 * expected,
        "{acceleration}"
    );
}

#[test]
fn an_inductive_motor_gets_steps_shorter_than_its_time_constant() {
    // L/R = 0.5 ms: 10 ms steps make RK4 blow up on the current within a second.
    let text = "gravity = 0\n[[joints]]\nlength = 0.4\nmass = 0.5\n\
        [joints.motor]\nvoltage = 0\nresistance = 2\ntorque_constant = 0.05\n\
        back_emf = 0.05\ngear_ratio = 10\ninductance = 1e-3\n";
    let automatic = task(text, Options::default()).unwrap();
    assert_eq!(automatic.substeps(), 100);
    let mut env = Env::new(Arc::new(automatic), None);
    env.reset(Some(0));
    let mut random = Random::new(3);
    for _ in 0..200 {
        let volts = 12.0 * random.signed() as f32;
        env.step(&[volts]).unwrap();
    }
    // Too few steps, asked for: the state goes non-finite and says so.
    let options = Options {
        substeps: Some(5),
        ..Options::default()
    };
    let mut coarse = Env::new(Arc::new(task(text, options).unwrap()), None);
    let error = (0..200)
        .find_map(|_| coarse.step(&[12.0]).err())
        .expect("blows up");
    assert!(error.to_string().contains("non-finite"), "{error}");
    // The shipped tasks keep 10 ms steps.
    assert_eq!(Task::swing_up().substeps(), 5);
    assert_eq!(Task::reach().substeps(), 5);
}

#[test]
fn a_nan_action_is_refused() {
    let mut env = Env::new(Arc::new(Task::swing_up()), None);
    let error = env.step(&[0.0, f32::NAN]).unwrap_err().to_string();
    assert!(error.contains("action[1] is NaN"), "{error}");
}

#[test]
fn controllers_stops_and_bad_options_are_refused() {
    let controlled = "[[joints]]\nlength = 1\nmass = 1\n[joints.controller]\nkp = 1\ntarget = 0\n";
    let error = task(controlled, Options::default())
        .err()
        .unwrap()
        .to_string();
    assert!(error.contains("joints[0].controller"), "{error}");
    let stopped = "model = \"rigid\"\n[[joints]]\nlength = 1\nmass = 1\nlimits = [-1, 1]\n";
    let error = task(stopped, Options::default()).err().unwrap().to_string();
    assert!(error.contains("joints[0].limits"), "{error}");
    let plain = "[[joints]]\nlength = 1\nmass = 1\n";
    for (options, says) in [
        (
            Options {
                dt: 0.0,
                ..Options::default()
            },
            "dt",
        ),
        (
            Options {
                substeps: Some(0),
                ..Options::default()
            },
            "substeps",
        ),
        (
            Options {
                action_limits: Some(vec![1.0, 2.0]),
                ..Options::default()
            },
            "action_limits",
        ),
        (
            Options {
                angle_noise: f64::NAN,
                ..Options::default()
            },
            "angle_noise",
        ),
    ] {
        let error = task(plain, options).err().unwrap().to_string();
        assert!(error.contains(says), "{error}");
    }
}

#[test]
fn default_bounds_hold_the_arm_out_level() {
    // m g L summed beyond each joint: joint 1 holds 0.8·9.81·1.2 + 1.5·9.81·1.9.
    let task = task(DOUBLE, Options::default()).unwrap();
    let limits = task.action_limits();
    assert!(
        (limits[0] - 9.81 * (0.8 * 1.2 + 1.5 * 1.9)).abs() < 1e-9,
        "{limits:?}"
    );
    assert!((limits[1] - 9.81 * 1.5 * 0.7).abs() < 1e-9, "{limits:?}");
}

/// Steps `vector` and one `Env` per row with the same seeds and actions, the singles reset
/// by hand as gymnasium's `SyncVectorEnv` does in `mode`: equal step by step.
fn compare_with_singles(mode: Autoreset) {
    let task = Arc::new(Task::reach());
    let (n, o) = (5, task.observation_len());
    let mut vector = VecEnv::new(Arc::clone(&task), n, Some(7), mode);
    let mut singles: Vec<Env> = (0..n)
        .map(|_| Env::new(Arc::clone(&task), Some(7)))
        .collect();
    let mut observations = vec![0.0f32; n * o];
    vector.reset(Some(40), None, &mut observations);
    let mut ended = vec![false; n];
    for (i, env) in singles.iter_mut().enumerate() {
        env.reset(Some(40 + i as u64));
    }
    let (mut rewards, mut terminated, mut truncated) =
        (vec![0.0; n], vec![false; n], vec![false; n]);
    let mut finals = vec![0.0f32; n * o];
    let mut resets = 0;
    for k in 0..30 {
        let actions: Vec<f32> = (0..2 * n)
            .map(|j| ((k * 7 + j) as f32 * 0.37).sin())
            .collect();
        if mode == Autoreset::Disabled && k % 10 == 9 {
            let mask: Vec<bool> = (0..n).map(|i| ended[i] || i == 0).collect();
            vector.reset(None, Some(&mask), &mut observations);
            for (i, env) in singles.iter_mut().enumerate() {
                if mask[i] {
                    env.reset(None);
                    ended[i] = false;
                }
            }
        }
        vector
            .step(
                &actions,
                Batch {
                    observations: &mut observations,
                    rewards: &mut rewards,
                    terminated: &mut terminated,
                    truncated: &mut truncated,
                    final_observations: &mut finals,
                },
            )
            .unwrap();
        for (i, env) in singles.iter_mut().enumerate() {
            let mut row = vec![0.0f32; o];
            let (reward, term, trunc) = if mode == Autoreset::NextStep && ended[i] {
                env.reset(None);
                resets += 1;
                ended[i] = false;
                (0.0, false, false)
            } else {
                let outcome = env.step(&actions[2 * i..2 * i + 2]).unwrap();
                ended[i] = outcome.terminated || outcome.truncated;
                (outcome.reward, outcome.terminated, outcome.truncated)
            };
            env.observe(&mut row);
            if mode == Autoreset::SameStep && ended[i] {
                assert_eq!(&finals[i * o..(i + 1) * o], &row[..], "step {k} env {i}");
                env.reset(None);
                env.observe(&mut row);
                resets += 1;
                ended[i] = false;
            }
            assert_eq!(
                &observations[i * o..(i + 1) * o],
                &row[..],
                "step {k} env {i}"
            );
            assert_eq!(
                (rewards[i], terminated[i], truncated[i]),
                (reward, term, trunc),
                "step {k} env {i}"
            );
        }
    }
    if mode != Autoreset::Disabled {
        assert!(resets >= n, "{resets} autoresets");
    }
}

#[test]
fn a_vector_steps_as_single_environments_do_next_step() {
    compare_with_singles(Autoreset::NextStep);
}

#[test]
fn a_vector_steps_as_single_environments_do_same_step() {
    compare_with_singles(Autoreset::SameStep);
}

#[test]
fn a_vector_steps_as_single_environments_do_disabled() {
    compare_with_singles(Autoreset::Disabled);
}

#[test]
fn a_vector_refuses_buffers_of_the_wrong_size() {
    let mut vector = VecEnv::new(Arc::new(Task::swing_up()), 3, None, Autoreset::NextStep);
    let error = vector
        .step(
            &[0.0; 5],
            Batch {
                observations: &mut [0.0; 18],
                rewards: &mut [0.0; 3],
                terminated: &mut [false; 3],
                truncated: &mut [false; 3],
                final_observations: &mut [],
            },
        )
        .unwrap_err();
    assert!(
        error.to_string().contains("actions has 5 entries"),
        "{error}"
    );
}

#[test]
fn a_restored_snapshot_continues_the_same_episode() {
    let task = Arc::new(Task::reach());
    let mut env = Env::new(Arc::clone(&task), Some(100));
    env.reset(Some(8));
    for _ in 0..5 {
        env.step(&[0.3, -0.2]).unwrap();
    }
    let snapshot = env.snapshot();
    let mut copy = Env::new(Arc::clone(&task), Some(100));
    copy.restore(&snapshot).unwrap();
    for k in 0..30 {
        let a = [(k as f32).sin(), 0.5];
        assert_eq!(env.step(&a).unwrap(), copy.step(&a).unwrap());
        if k == 10 {
            // The streams go on alike too.
            env.reset(None);
            copy.reset(None);
        }
        assert_eq!(env.state(), copy.state());
        assert_eq!(env.target(), copy.target());
    }
    let other = Env::new(
        Arc::new(
            Task::from_scenario(
                Scenario::parse(
                    "duration = 1\n[[joints]]\nlength = 1\nmass = 1\n",
                    Path::new("o.toml"),
                )
                .unwrap(),
                Options::default(),
            )
            .unwrap(),
        ),
        None,
    );
    assert!(copy.restore(&other.snapshot()).is_err());
}
