//! Joint stops (issue 31 item 2): impacts against independent numbers. The impulse and
//! its energy loss against a mass matrix written out here; a pendulum bouncing onto its
//! stop against the closed-form series of impacts (speeds e^k v₀, flight times by
//! quadrature); energy of random chains never rising across impacts; a 2-link arm against
//! an event-driven RK4 integration of the textbook equations written in this file.

use crate::common;

use armsim::deadline::Cancel;
use armsim::expr::Expression;
use armsim::model::{Arm, Link, RigidModel, Side, impact};
use armsim::trajectory::Trajectory;
use nalgebra::{DMatrix, DVector};

struct Random(u64);
impl Random {
    fn between(&mut self, low: f64, high: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        low + (high - low) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// M(q) in relative coordinates from the links' Jacobians: each point mass w at distance
/// s along link k moves with ∂p/∂θₐ = ℓₐ nₐ (ℓₐ = Lₐ for a < k, s for a = k), so
/// M^θ_ab += w ℓₐ ℓ_b cos(θₐ − θ_b), a rod adds its inertia about its centre to M^θ_kk,
/// and M = Tᵀ M^θ T with θ = T q (T lower triangular of ones).
fn mass_matrix(arm: &Arm, q: &[f64]) -> DMatrix<f64> {
    let n = q.len();
    let theta: Vec<f64> = q
        .iter()
        .scan(0.0, |sum, x| {
            *sum += x;
            Some(*sum)
        })
        .collect();
    let mut absolute = DMatrix::zeros(n, n);
    for (k, link) in arm.links.iter().enumerate() {
        let points = [
            (link.mass, link.length),
            (link.link_mass, link.center_of_mass),
        ];
        for (w, s) in points {
            let arm_of = |a: usize| if a < k { arm.links[a].length } else { s };
            for a in 0..=k {
                for b in 0..=k {
                    absolute[(a, b)] += w * arm_of(a) * arm_of(b) * (theta[a] - theta[b]).cos();
                }
            }
        }
        absolute[(k, k)] += link.inertia;
    }
    let t = DMatrix::from_fn(n, n, |r, c| if c <= r { 1.0 } else { 0.0 });
    t.transpose() * absolute * t
}

fn random_arm(random: &mut Random, n: usize) -> Arm {
    Arm {
        links: (0..n)
            .map(|i| {
                let length = random.between(0.3, 1.5);
                let mut link = Link::point_mass(length, random.between(0.2, 3.0));
                if i % 2 == 1 {
                    link.link_mass = random.between(0.1, 2.0);
                    link.center_of_mass = random.between(0.0, length);
                    link.inertia = link.link_mass * length * length / 12.0;
                }
                link
            })
            .collect(),
        gravity: 9.81,
    }
}

fn free_model(arm: Arm) -> RigidModel {
    let n = arm.links.len();
    RigidModel::new(arm, vec![0.0; n], vec![Expression::constant(0.0); n])
}

/// [θ₁, θ₁', …] from relative q, q̇.
fn absolute(q: &[f64], q_dot: &[f64]) -> Vec<f64> {
    let (mut theta, mut omega) = (0.0, 0.0);
    q.iter()
        .zip(q_dot)
        .flat_map(|(a, b)| {
            theta += a;
            omega += b;
            [theta, omega]
        })
        .collect()
}

/// q̇ from [θ₁, θ₁', …].
fn relative_rates(y: &[f64]) -> Vec<f64> {
    let n = y.len() / 2;
    (0..n)
        .map(|i| y[2 * i + 1] - if i > 0 { y[2 * i - 1] } else { 0.0 })
        .collect()
}

/// ½ vᵀ M v.
fn kinetic(mass: &DMatrix<f64>, v: &[f64]) -> f64 {
    let v = DVector::from_column_slice(v);
    0.5 * v.dot(&(mass * &v))
}

#[test]
fn an_impact_is_the_impulse_of_the_mass_matrix_and_loses_one_minus_e_squared() {
    // Δq̇ = −(1 + e) q̇ᵢ M⁻¹eᵢ/(M⁻¹)ᵢᵢ and ΔT = −(1 − e²) q̇ᵢ²/(2 (M⁻¹)ᵢᵢ), with M from the
    // Jacobians above; for one joint ΔT/T = −(1 − e²) exactly.
    let mut random = Random(31);
    let mut worst: f64 = 0.0;
    for case in 0..300 {
        let n = 1 + case % 3;
        let arm = random_arm(&mut random, n);
        let q: Vec<f64> = (0..n).map(|_| random.between(-3.0, 3.0)).collect();
        let q_dot: Vec<f64> = (0..n).map(|_| random.between(-4.0, 4.0)).collect();
        let joint = case % n;
        let e = random.between(0.0, 1.0);
        let mass = mass_matrix(&arm, &q);
        let inverse = mass.clone().try_inverse().unwrap();
        let rate = q_dot[joint];
        let column: Vec<f64> = inverse.column(joint).iter().copied().collect();
        let expected: Vec<f64> = (0..n)
            .map(|i| q_dot[i] - (1.0 + e) * rate * column[i] / inverse[(joint, joint)])
            .collect();
        let model = free_model(arm.clone());
        let mut y = absolute(&q, &q_dot);
        impact(&model, &mut y, joint, e, &[]);
        let got = relative_rates(&y);
        let scale = expected.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            let error = (got[i] - expected[i]).abs() / scale;
            worst = worst.max(error);
            assert!(
                error < 1e-10,
                "case {case}: q̇{i} {} vs {}",
                got[i],
                expected[i]
            );
        }
        let before = kinetic(&mass, &q_dot);
        let loss = before - kinetic(&mass, &got);
        let expected_loss = (1.0 - e * e) * rate * rate / (2.0 * inverse[(joint, joint)]);
        assert!(
            (loss - expected_loss).abs() <= 1e-10 * before.max(1.0),
            "case {case}: lost {loss} J, expected {expected_loss} J"
        );
        if n == 1 {
            assert!((kinetic(&mass, &got) - e * e * before).abs() <= 1e-12 * before);
        }
    }
    eprintln!("impulse against the hand-written mass matrix: worst {worst:e}");
}

#[test]
fn energy_never_increases_at_an_impact_even_with_joints_held() {
    let mut random = Random(7);
    for case in 0..300 {
        let n = 2 + case % 2;
        let arm = random_arm(&mut random, n);
        let q: Vec<f64> = (0..n).map(|_| random.between(-3.0, 3.0)).collect();
        let joint = case % n;
        // Some other joints held at their stops, at rest.
        let mut held: Vec<(usize, Side)> = Vec::new();
        for j in (0..n).filter(|&j| j != joint) {
            let draw = random.between(0.0, 1.0);
            if draw < 0.25 {
                held.push((j, Side::Lower));
            } else if draw < 0.5 {
                held.push((j, Side::Upper));
            }
        }
        let q_dot: Vec<f64> = (0..n)
            .map(|j| {
                if held.iter().any(|&(h, _)| h == j) {
                    0.0
                } else {
                    random.between(-4.0, 4.0)
                }
            })
            .collect();
        let e = random.between(0.0, 1.0);
        let model = free_model(arm.clone());
        let mut y = absolute(&q, &q_dot);
        let before = arm.energy(&y).kinetic;
        let (_, released) = impact(&model, &mut y, joint, e, &held);
        let after = arm.energy(&y).kinetic;
        assert!(
            after <= before * (1.0 + 1e-12) + 1e-14,
            "case {case}: {before} J -> {after} J"
        );
        let rates = relative_rates(&y);
        assert!((rates[joint] + e * q_dot[joint]).abs() < 1e-9 * q_dot[joint].abs().max(1.0));
        for &(h, _) in held.iter().filter(|(h, _)| !released.contains(h)) {
            assert!(
                rates[h].abs() < 1e-9,
                "case {case}: held joint {h} moves at {}",
                rates[h]
            );
        }
    }
}

/// ∫ from `lower` to the turning point `top` of dθ/θ̇ for a point-mass pendulum
/// (θ̇² = k (sin top − sin θ), k = 2g/L), by Simpson's rule after θ = top − Δu², which
/// takes the turning point's 1/√ singularity away.
fn quarter_flight(lower: f64, top: f64, k: f64) -> f64 {
    let delta = top - lower;
    let f = |u: f64| {
        if u == 0.0 {
            2.0 * (delta / (k * top.cos())).sqrt()
        } else {
            2.0 * delta * u / (k * (top.sin() - (top - delta * u * u).sin())).sqrt()
        }
    };
    let steps = 4000;
    let h = 1.0 / steps as f64;
    let mut sum = f(0.0) + f(1.0);
    for i in 1..steps {
        sum += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

#[test]
fn a_bouncing_pendulum_comes_to_rest_at_its_stop_after_the_predicted_impacts() {
    // A 1 m, 1 kg pendulum let go at 0.5 rad falls onto its stop at −0.3 rad (gravity
    // pushes into it), e = 0.8. Energy is kept between impacts, so impact k comes at the
    // speed e^k v₀, v₀² = k (sin 0.5 − sin(−0.3)), k = 2g/L, and the flight after it takes
    // twice the quarter flight to the turning point sin top = sin lo + (e v)²/k. Below
    // the capture speed (0.01 rad/s, the default) the stop holds: 28 impacts in all.
    let scenario = common::scenario(
        "model = \"rigid\"\nduration = 8.0\nfps = 10\n[[joints]]\nlength = 1.0\nmass = 1.0\n\
         angle = 0.5\nlimits = [-0.3, 1.0]\nrestitution = 0.8\n",
    );
    let (lower, start, e, k) = (-0.3f64, 0.5f64, 0.8, 2.0 * 9.81);
    let mut speed = (k * (start.sin() - lower.sin())).sqrt();
    let mut time = quarter_flight(lower, start, k);
    let mut expected = Vec::new();
    loop {
        expected.push((time, -speed));
        if speed < 0.01 {
            break;
        }
        speed *= e;
        let top = (lower.sin() + speed * speed / k).asin();
        time += 2.0 * quarter_flight(lower, top, k);
    }
    assert_eq!(expected.len(), 28);
    let model = scenario.build_model();
    let y0 = scenario.initial_state();
    let mut run = Trajectory::new(
        model.as_ref(),
        &scenario.solver,
        Cancel::never(),
        0.0,
        &y0,
        8.0,
    );
    let end = run.state_at(8.0).unwrap().to_vec();
    let impacts = run.impacts();
    assert_eq!(impacts.len(), expected.len());
    let (mut worst_time, mut worst_speed): (f64, f64) = (0.0, 0.0);
    for (impact, &(time, rate)) in impacts.iter().zip(&expected) {
        worst_time = worst_time.max((impact.time - time).abs());
        worst_speed = worst_speed.max((impact.rate_before - rate).abs());
        assert!((impact.rate_after + e * impact.rate_before).abs() < 1e-12 || impact.engaged);
    }
    eprintln!(
        "bouncing pendulum: impact times within {worst_time:e} s, speeds within {worst_speed:e} rad/s"
    );
    assert!(worst_time < 1e-6 && worst_speed < 1e-6);
    let last = impacts.last().unwrap();
    assert!(last.engaged && last.time < 6.0);
    assert!((end[0] - lower).abs() < 1e-12, "ends at {} rad", end[0]);
    assert!(end[1].abs() < 1e-12, "still moving at {} rad/s", end[1]);
    assert_eq!(run.impact_counts(), &[28, 0]);
}

#[test]
fn energy_of_random_chains_never_rises_across_their_impacts() {
    let mut random = Random(3);
    for case in 0..6 {
        let n = 2 + case % 2;
        let mut text = String::from(
            "model = \"rigid\"\nduration = 3.0\nfps = 200\n[solver]\nrtol = 1e-12\natol = 1e-12\n",
        );
        for _ in 0..n {
            text += &format!(
                "[[joints]]\nlength = {}\nmass = {}\nlink_mass = {}\nangle = {}\nvelocity = {}\nlimits = [-0.6, 0.6]\nrestitution = {}\n",
                random.between(0.3, 1.0),
                random.between(0.2, 2.0),
                random.between(0.1, 1.0),
                random.between(-0.5, 0.5) / n as f64,
                random.between(-3.0, 3.0),
                random.between(0.0, 1.0),
            );
        }
        let scenario = common::scenario(&text);
        let model = scenario.build_model();
        let y0 = scenario.initial_state();
        let mut run = Trajectory::new(
            model.as_ref(),
            &scenario.solver,
            Cancel::never(),
            0.0,
            &y0,
            3.0,
        );
        let mut previous = scenario.arm.energy(&y0).total();
        for k in 1..=600 {
            let y = run.state_at(k as f64 / 200.0).unwrap();
            let energy = scenario.arm.energy(y).total();
            assert!(
                energy <= previous + 1e-9 * previous.abs().max(1.0),
                "case {case}: {previous} J -> {energy} J at frame {k}"
            );
            previous = energy;
        }
        assert!(
            run.impact_counts().iter().sum::<u64>() > 0,
            "case {case}: no impact"
        );
    }
}

/// The textbook 2-link arm of point masses in relative coordinates, q = (θ₁, θ₂ − θ₁):
/// M q̈ = −h − G.
struct TwoLink {
    l1: f64,
    l2: f64,
    m1: f64,
    m2: f64,
    g: f64,
}

impl TwoLink {
    fn mass(&self, q2: f64) -> [[f64; 2]; 2] {
        let c = self.m2 * self.l1 * self.l2 * q2.cos();
        let m22 = self.m2 * self.l2 * self.l2;
        [
            [
                self.m1 * self.l1 * self.l1 + self.m2 * self.l1 * self.l1 + m22 + 2.0 * c,
                m22 + c,
            ],
            [m22 + c, m22],
        ]
    }

    /// d/dt [q1, q2, q̇1, q̇2].
    fn rhs(&self, s: [f64; 4]) -> [f64; 4] {
        let [q1, q2, w1, w2] = s;
        let m = self.mass(q2);
        let k = self.m2 * self.l1 * self.l2 * q2.sin();
        let h = [-k * (2.0 * w1 * w2 + w2 * w2), k * w1 * w1];
        let g = [
            (self.m1 + self.m2) * self.g * self.l1 * q1.cos()
                + self.m2 * self.g * self.l2 * (q1 + q2).cos(),
            self.m2 * self.g * self.l2 * (q1 + q2).cos(),
        ];
        let b = [-h[0] - g[0], -h[1] - g[1]];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        [
            w1,
            w2,
            (b[0] * m[1][1] - m[0][1] * b[1]) / det,
            (m[0][0] * b[1] - m[1][0] * b[0]) / det,
        ]
    }

    fn rk4(&self, s: [f64; 4], h: f64) -> [f64; 4] {
        let add = |a: [f64; 4], b: [f64; 4], f: f64| std::array::from_fn(|i| a[i] + f * b[i]);
        let k1 = self.rhs(s);
        let k2 = self.rhs(add(s, k1, h / 2.0));
        let k3 = self.rhs(add(s, k2, h / 2.0));
        let k4 = self.rhs(add(s, k3, h));
        std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    /// Fixed steps of `h` to `t_end` with q₂ kept in [lo, hi]: a step that crosses a stop is
    /// redone shorter, bisecting its length until q₂ is at the stop to 1e-13 rad, and the
    /// impulse −(1 + e) q̇₂ M⁻¹e₂/(M⁻¹)₂₂ applied there (M⁻¹e₂ ∝ (−M₁₂, M₁₁)).
    fn run(
        &self,
        mut s: [f64; 4],
        (lo, hi): (f64, f64),
        e: f64,
        h: f64,
        t_end: f64,
    ) -> ([f64; 4], usize) {
        let (mut t, mut impacts) = (0.0, 0);
        while t < t_end - 1e-12 {
            let step = h.min(t_end - t);
            let next = self.rk4(s, step);
            let limit = if next[1] < lo {
                lo
            } else if next[1] > hi {
                hi
            } else {
                f64::NAN
            };
            if limit.is_nan() {
                (s, t) = (next, t + step);
                continue;
            }
            let (mut short, mut long) = (0.0, step);
            for _ in 0..200 {
                let middle = 0.5 * (short + long);
                let at = self.rk4(s, middle);
                if (at[1] - limit) * (s[1] - limit) > 0.0 {
                    short = middle;
                } else {
                    long = middle;
                }
                if long - short < 1e-15 {
                    break;
                }
            }
            let mut at = self.rk4(s, long);
            let m = self.mass(at[1]);
            let direction = [-m[0][1], m[0][0]];
            let rate = at[3];
            let scale = -(1.0 + e) * rate / direction[1];
            at[2] += scale * direction[0];
            at[3] += scale * direction[1];
            at[1] = limit;
            (s, t) = (at, t + long);
            impacts += 1;
            assert!(
                impacts < 1000,
                "the reference bounces without end at t = {t} s"
            );
        }
        (s, impacts)
    }
}

#[test]
fn a_two_link_arm_against_its_stop_matches_an_independent_event_driven_integration() {
    let arm = TwoLink {
        l1: 1.0,
        l2: 0.7,
        m1: 1.5,
        m2: 0.8,
        g: 0.0,
    };
    let (lo, hi, e) = (-1.0, 0.8, 0.6);
    let scenario = common::scenario(
        "model = \"rigid\"\nduration = 2.0\nfps = 4\ngravity = 0.0\n[solver]\nrtol = 1e-12\natol = 1e-12\n\
         [[joints]]\nlength = 1.0\nmass = 1.5\nangle = 0.3\nvelocity = 1.0\n\
         [[joints]]\nlength = 0.7\nmass = 0.8\nangle = 0.3\nvelocity = -2.0\n\
         limits = [-1.0, 0.8]\nrestitution = 0.6\ncapture_speed = 1e-6\n",
    );
    let model = scenario.build_model();
    let y0 = scenario.initial_state();
    let mut run = Trajectory::new(
        model.as_ref(),
        &scenario.solver,
        Cancel::never(),
        0.0,
        &y0,
        2.0,
    );
    let mut reference = [0.3, 0.0, 1.0, -3.0];
    let mut worst: f64 = 0.0;
    let mut total = 0;
    for k in 1..=8 {
        let t = k as f64 * 0.25;
        let y = run.state_at(t).unwrap().to_vec();
        let impacts;
        (reference, impacts) = arm.run(reference, (lo, hi), e, 1e-5, 0.25);
        total += impacts;
        let got = [y[0], y[2] - y[0], y[1], y[3] - y[1]];
        for i in 0..4 {
            worst = worst.max((got[i] - reference[i]).abs());
        }
    }
    eprintln!("2-link arm against its stop: {total} impacts, worst difference {worst:e}");
    assert!(total >= 2, "only {total} impacts");
    assert_eq!(run.impact_counts().iter().sum::<u64>(), total as u64);
    assert!(worst < 1e-6, "worst difference {worst:e}");
}

#[test]
fn the_impulse_agrees_with_pinocchios_impulse_dynamics() {
    // tests/data/pinocchio_stops.txt from tools/pinocchio_stops.py: chains of distributed
    // links, q, q̇ (relative), the stopped joint i, e and Pinocchio's q̇ after the impact,
    // pin.impulseDynamics with the constraint Jacobian eᵢᵀ.
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pinocchio_stops.txt");
    let text = std::fs::read_to_string(path).unwrap();
    let (mut cases, mut worst): (usize, f64) = (0, 0.0);
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let numbers: Vec<f64> = line
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        let n = numbers[0] as usize;
        assert_eq!(numbers.len(), 3 + 8 * n);
        let group = |k: usize| &numbers[1 + k * n..1 + (k + 1) * n];
        let arm = Arm {
            links: (0..n)
                .map(|i| Link {
                    length: group(0)[i],
                    mass: group(1)[i],
                    link_mass: group(2)[i],
                    center_of_mass: group(3)[i],
                    inertia: group(4)[i],
                })
                .collect(),
            gravity: 9.81,
        };
        let (q, q_dot) = (group(5), group(6));
        let joint = numbers[1 + 7 * n] as usize;
        let e = numbers[2 + 7 * n];
        let expected = &numbers[3 + 7 * n..];
        let mut y = absolute(q, q_dot);
        impact(&free_model(arm), &mut y, joint, e, &[]);
        for (got, want) in relative_rates(&y).iter().zip(expected) {
            worst = worst.max((got - want).abs());
        }
        cases += 1;
    }
    eprintln!("impulse against pin.impulseDynamics: {cases} impacts, worst {worst:e} rad/s");
    assert!(cases >= 50);
    assert!(worst < 1e-9, "worst difference {worst:e} rad/s");
}

#[test]
fn a_held_joint_is_let_go_when_its_stop_would_have_to_pull() {
    // A 1 m, 1 kg pendulum starting at rest on its lower stop at −0.3 rad, gravity pressing
    // it in, under τ = 10 t N·m: the stop holds it while it pushes, until
    // τ = m g L cos(−0.3) at t_r = g cos(0.3)/10; from there θ̈ starts at 0 and grows as
    // (10/(m L²)) (t − t_r), so θ − lo = (10/6)(t − t_r)³ to leading order.
    let scenario = common::scenario(
        "model = \"rigid\"\nduration = 2.0\nfps = 10\n[solver]\nrtol = 1e-12\natol = 1e-12\n\
         [[joints]]\nlength = 1.0\nmass = 1.0\nangle = -0.3\ntorque = \"10*t\"\nlimits = [-0.3, 1.0]\n",
    );
    let lower = -0.3f64;
    let release = 9.81 * lower.cos() / 10.0;
    let model = scenario.build_model();
    let y0 = scenario.initial_state();
    let mut run = Trajectory::new(
        model.as_ref(),
        &scenario.solver,
        Cancel::never(),
        0.0,
        &y0,
        2.0,
    );
    let before = run.state_at(release - 1e-3).unwrap().to_vec();
    assert!(
        (before[0] - lower).abs() < 1e-12 && before[1].abs() < 1e-12,
        "{before:?}"
    );
    let delta = 0.01;
    let after = run.state_at(release + delta).unwrap()[0] - lower;
    let expected = 10.0 / 6.0 * delta.powi(3);
    eprintln!("release: θ − lo = {after:e} rad after {delta} s, leading order {expected:e}");
    assert!(
        (after / expected - 1.0).abs() < 1e-3,
        "{after} vs {expected}"
    );
    assert_eq!(run.impact_counts(), &[0, 0]);
}
