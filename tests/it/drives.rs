//! Motors, friction and controllers (issue 5) against analytic results and conservation
//! laws worked out here, independently of the program.

use crate::common;

use std::f64::consts::{FRAC_PI_3, FRAC_PI_6};

use armsim::drive::Signals;
use armsim::scenario::Scenario;
use armsim::simulate::{RunError, Summary, simulate};
use common::{load, scenario};

/// Every frame of a run: times, whole states and what the drives did.
struct Run {
    t: Vec<f64>,
    states: Vec<Vec<f64>>,
    signals: Vec<Vec<Signals>>,
    summary: Summary,
}

fn run(scenario: &Scenario) -> Run {
    let model = scenario.build_model();
    let (mut t, mut states, mut signals) = (Vec::new(), Vec::new(), Vec::new());
    let summary = simulate(scenario, 1.0, armsim::deadline::Cancel::never(), |frame| {
        t.push(frame.t);
        states.push(frame.full.to_vec());
        signals.push(model.signals(frame.t, frame.full));
        Ok::<(), RunError>(())
    })
    .unwrap();
    Run {
        t,
        states,
        signals,
        summary,
    }
}

const MODELS: [&str; 2] = ["paper", "rigid"];

/// A one-link arm (m = 0.5 kg, L = 0.4 m) in a horizontal plane with the motor of
/// `dc_motor_spinup.toml`; `extra` goes into the motor table.
fn motor_arm(model: &str, duration: f64, fps: f64, extra: &str) -> Scenario {
    scenario(&format!(
        "model = \"{model}\"\ngravity = 0.0\nduration = {duration}\nfps = {fps}\n\
         [solver]\nrtol = 1e-11\natol = 1e-12\n\
         [[joints]]\nlength = 0.4\nmass = 0.5\n\
         [joints.motor]\nvoltage = 12.0\nresistance = 2.0\ntorque_constant = 0.05\n\
         back_emf = 0.05\ngear_ratio = 10.0\nrotor_inertia = 1e-5\n{extra}\n"
    ))
}

#[test]
fn stall_torque_is_n_kt_v_over_r_and_moves_the_reflected_inertia() {
    for model in MODELS {
        let s = motor_arm(model, 1.0, 10.0, "");
        let arm = s.build_model();
        let y0 = s.initial_state();
        let signals = arm.signals(0.0, &y0);
        // N k_t V / R = 10 · 0.05 · 12 / 2.
        assert!((signals[0].torque - 3.0).abs() < 1e-12, "{model}");
        assert!((signals[0].current - 6.0).abs() < 1e-12, "{model}");
        assert_eq!(signals[0].voltage, 12.0);
        let mut dy = vec![0.0; y0.len()];
        arm.rhs(0.0, &y0, &mut dy);
        // θ'' = τ / (m L² + N² J_m) = 3 / (0.08 + 0.001).
        assert!((dy[1] - 3.0 / 0.081).abs() < 1e-10, "{model}: {}", dy[1]);
    }
}

#[test]
fn a_free_motor_reaches_v_over_ke_n_along_its_first_order_response() {
    // I ω' = N k_t (V − k_e N ω) / R: ω = ω₀ (1 − e^{−t/τ}) with ω₀ = V/(k_e N) = 24 rad/s
    // and τ = R I / (N² k_t k_e) = 2 · 0.081 / 0.25 = 0.648 s.
    let (no_load, tau) = (24.0, 0.648);
    for model in MODELS {
        let r = run(&motor_arm(model, 15.0, 20.0, ""));
        for (t, state) in r.t.iter().zip(&r.states) {
            let expected = no_load * (1.0 - (-t / tau).exp());
            assert!(
                (state[1] - expected).abs() < 1e-7,
                "{model} t = {t}: {} vs {expected}",
                state[1]
            );
        }
        let last = r.summary.joints[0].final_velocity;
        assert!((last - no_load).abs() < 1e-6, "{model}: {last}");
        // With inductance the same speed is reached.
        let r = run(&motor_arm(model, 15.0, 2.0, "inductance = 1e-3"));
        let last = r.summary.joints[0].final_velocity;
        assert!((last - no_load).abs() < 1e-6, "{model} with L_a: {last}");
    }
}

#[test]
fn armature_current_rises_with_time_constant_l_over_r() {
    // The joint is held by static friction, so q̇ = 0 and L di/dt = V − R i:
    // i = V/R (1 − e^{−t R/L}), τ_e = 0.01 / 2 = 5 ms.
    for model in MODELS {
        let s = scenario(&format!(
            "model = \"{model}\"\ngravity = 0.0\nduration = 0.05\nfps = 1000\n\
             [solver]\nrtol = 1e-11\natol = 1e-12\n\
             [[joints]]\nlength = 0.4\nmass = 0.5\ncoulomb = 100.0\n\
             [joints.motor]\nvoltage = 12.0\nresistance = 2.0\ntorque_constant = 0.05\n\
             back_emf = 0.05\ngear_ratio = 10.0\ninductance = 0.01\n"
        ));
        let r = run(&s);
        for ((t, state), signals) in r.t.iter().zip(&r.states).zip(&r.signals) {
            let expected = 6.0 * (1.0 - (-t / 0.005).exp());
            assert!((state[2] - expected).abs() < 1e-8, "{model} t = {t}");
            assert_eq!(signals[0].current, state[2]);
            assert!(state[0].abs() < 1e-12, "held: {}", state[0]);
        }
        // One time constant: 1 − 1/e of the final current.
        let at_tau = r.states[5][2];
        assert!((at_tau / 6.0 - (1.0 - (-1.0f64).exp())).abs() < 1e-8);
    }
}

#[test]
fn voltage_and_current_limits_hold() {
    for model in MODELS {
        // 24 V asked, 6 V allowed: no-load speed 6 / 0.5 = 12 rad/s; stall current
        // 6 / 2 = 3 A, clamped to 1.5 A.
        for inductance in ["", "inductance = 1e-3"] {
            let s = scenario(&format!(
                "model = \"{model}\"\ngravity = 0.0\nduration = 20.0\nfps = 50\n\
                 [[joints]]\nlength = 0.4\nmass = 0.5\n\
                 [joints.motor]\nvoltage = 24.0\nresistance = 2.0\ntorque_constant = 0.05\n\
                 back_emf = 0.05\ngear_ratio = 10.0\nvoltage_limit = 6.0\ncurrent_limit = 1.5\n\
                 {inductance}\n"
            ));
            let r = run(&s);
            let peak = r
                .signals
                .iter()
                .map(|s| s[0].current.abs())
                .fold(0.0, f64::max);
            assert!(peak <= 1.5, "{model}: {peak}");
            assert!(
                r.signals[3][0].current == 1.5,
                "{model}: limited at the start"
            );
            assert!(r.signals.iter().all(|s| s[0].voltage == 6.0));
            let last = r.summary.joints[0].final_velocity;
            assert!((last - 12.0).abs() < 1e-4, "{model} {inductance}: {last}");
        }
    }
}

/// A link held out horizontally (gravity torque m g L = 9.81 N·m at its joint).
fn horizontal(model: &str, coulomb: f64, breakaway: f64) -> Scenario {
    scenario(&format!(
        "model = \"{model}\"\nduration = 10.0\nfps = 20\n\
         [[joints]]\nlength = 1.0\nmass = 1.0\nangle = 0.0\n\
         coulomb = {coulomb}\nbreakaway = {breakaway}\n"
    ))
}

#[test]
fn static_friction_holds_below_breakaway_and_lets_go_above_it() {
    for model in MODELS {
        let held = run(&horizontal(model, 8.0, 10.0));
        let drift = held.states.iter().map(|s| s[0].abs()).fold(0.0, f64::max);
        assert!(drift < 1e-6, "{model}: moved {drift} rad");
        // It holds with exactly the gravity torque.
        assert!((held.signals[10][0].friction - 9.81).abs() < 1e-9);
        // No chattering: a held arm takes few, large steps.
        assert!(
            held.summary.steps_accepted < 2000,
            "{:?}",
            held.summary.steps_accepted
        );
        let slips = run(&horizontal(model, 9.0, 0.99 * 9.81));
        let fallen = slips.states[20][0];
        assert!(fallen < -0.1, "{model}: only {fallen} rad after 1 s");
    }
}

#[test]
fn static_friction_holds_every_joint_of_a_coupled_chain() {
    // Joint 1 carries both masses (g (m₁ L₁ + m₂ (L₁ + L₂)) = 9.81 · 3 N·m), joint 2 one.
    // A held joint's residual motion is at the level of the tolerances (about 10·atol rad
    // here: the explicit integrator's step hunts around the stability limit of the stuck
    // joint's q̈ = −q̇/T), so they are tight for the torque check.
    let s = scenario(
        "model = \"rigid\"\nduration = 10.0\nfps = 20\n[solver]\nrtol = 1e-12\natol = 1e-12\n\
         [[joints]]\nlength = 1.0\nmass = 1.0\ncoulomb = 25.0\nbreakaway = 30.0\n\
         [[joints]]\nlength = 1.0\nmass = 1.0\ncoulomb = 9.0\nbreakaway = 10.0\n",
    );
    let r = run(&s);
    for state in &r.states {
        assert!(state[0].abs() < 1e-6 && state[2].abs() < 1e-6, "{state:?}");
    }
    let held = &r.signals[5];
    assert!((held[0].friction - 9.81 * 3.0).abs() < 1e-8, "{held:?}");
    assert!((held[1].friction - 9.81).abs() < 1e-8, "{held:?}");
    // Joint 2 too weak: it lets go, while joint 1 is still held.
    let s = scenario(
        "model = \"rigid\"\nduration = 0.5\nfps = 20\n\
         [[joints]]\nlength = 1.0\nmass = 1.0\ncoulomb = 40.0\nbreakaway = 50.0\n\
         [[joints]]\nlength = 1.0\nmass = 1.0\ncoulomb = 5.0\nbreakaway = 6.0\n",
    );
    let r = run(&s);
    let last = r.states.last().unwrap();
    assert!(last[0].abs() < 1e-6, "joint 1 moved {}", last[0]);
    assert!(last[2] < -0.1, "joint 2 only {}", last[2]);
}

/// Dry friction as written in the README, transcribed here: the torque while sliding.
fn sliding_friction(rate: f64, coulomb: f64, breakaway: f64, stribeck: f64, drag: f64) -> f64 {
    let level = coulomb + (breakaway - coulomb) * (-(rate / stribeck).powi(2)).exp();
    -level * rate.signum() - drag * rate.abs() * rate
}

/// ∫ f(t) dt over equally spaced samples by the trapezoidal rule.
fn integrate(dt: f64, values: &[f64]) -> f64 {
    let sum: f64 = values.iter().sum();
    dt * (sum - 0.5 * (values[0] + values[values.len() - 1]))
}

#[test]
fn energy_lost_equals_the_work_of_friction() {
    let (coulomb, breakaway, stribeck, drag) = (0.5, 0.8, 0.2, 0.05);
    let fps = 4000.0;
    // A pendulum (exact in both models) and a rigid double pendulum, released from the
    // horizontal with dry friction and drag at every joint (and damping in the last case).
    let cases = [
        ("paper", 1, ""),
        ("rigid", 1, ""),
        ("rigid", 2, "damping = 0.3\n"),
    ];
    for (model, joints, extra) in cases {
        let mut text = format!(
            "model = \"{model}\"\nduration = 6.0\nfps = {fps}\n[solver]\nrtol = 1e-11\natol = 1e-12\n"
        );
        for _ in 0..joints {
            text += &format!(
                "[[joints]]\nlength = 1.0\nmass = 1.0\ncoulomb = {coulomb}\nbreakaway = {breakaway}\n\
                 stribeck_velocity = {stribeck}\ndrag = {drag}\n{extra}"
            );
        }
        let s = scenario(&text);
        let r = run(&s);
        let arm = &s.arm;
        let lost = arm.energy(&r.states[0]).total() - arm.energy(r.states.last().unwrap()).total();
        // Friction power Σ f(q̇) q̇ (q̇ relative in the rigid model), from the states alone;
        // inside the 1e-3 rad/s stick band the power is below 1e-3 W and left out.
        let power: Vec<f64> = r
            .states
            .iter()
            .map(|state| {
                (0..joints)
                    .map(|i| {
                        let rate = state[2 * i + 1] - if i > 0 { state[2 * i - 1] } else { 0.0 };
                        let damping = if extra.is_empty() { 0.0 } else { 0.3 };
                        let friction = if rate.abs() < 1e-3 {
                            0.0
                        } else {
                            sliding_friction(rate, coulomb, breakaway, stribeck, drag)
                        };
                        (friction - damping * rate) * rate
                    })
                    .sum()
            })
            .collect();
        let work = -integrate(1.0 / fps, &power);
        assert!(lost > 1.0, "{model}/{joints}: {lost}");
        assert!(
            // Measured: 3e-8 (one joint) and 2e-7 (two) relative.
            (lost - work).abs() < 1e-6 * lost,
            "{model}/{joints}: lost {lost} J, friction work {work} J"
        );
    }
}

#[test]
fn pd_with_gravity_compensation_reaches_the_set_point() {
    let r = run(&load("two_joint_pd_swing_up.toml"));
    let last = r.states.last().unwrap();
    let (q1, q2) = (last[0], last[2] - last[0]);
    assert!((q1 - FRAC_PI_3).abs() < 1e-6, "{q1}");
    assert!((q2 - FRAC_PI_6).abs() < 1e-6, "{q2}");
    // Saturation holds, and is reached while the error is large.
    for signals in &r.signals {
        assert!(signals[0].torque.abs() <= 40.0 && signals[1].torque.abs() <= 15.0);
    }
    assert_eq!(r.signals[0][0].torque, 40.0);
    // Holding the pose, the controller gives exactly the gravity torque:
    // joint 2 holds mass 2 at 0.8 cos(π/2) = 0 m out; joint 1 also mass 1 at cos(π/3) m.
    let holding = &r.signals.last().unwrap();
    let joint1 = 9.81 * (1.0 * 0.5 + 0.5 * 0.5);
    assert!(
        (holding[0].torque - joint1).abs() < 1e-5,
        "{}",
        holding[0].torque
    );
    assert!(holding[1].torque.abs() < 1e-5, "{}", holding[1].torque);
}

#[test]
fn pd_without_compensation_sags_by_the_gravity_torque_over_kp() {
    for model in MODELS {
        let text = |compensate: bool| {
            format!(
                "model = \"{model}\"\nduration = 30.0\nfps = 10\n\
                 [[joints]]\nlength = 1.0\nmass = 1.0\ndamping = 0.0\n\
                 [joints.controller]\ntarget = 0.5\nkp = 100.0\nkd = 20.0\n\
                 gravity_compensation = {compensate}\n"
            )
            .replace(
                if model == "paper" {
                    "damping = 0.0\n"
                } else {
                    ""
                },
                "",
            )
        };
        let with = run(&scenario(&text(true))).summary.joints[0].final_angle;
        assert!((with - 0.5).abs() < 1e-7, "{model}: {with}");
        // Without it the arm rests where k_p (0.5 − θ) = m g L cos θ: solved here by Newton.
        let mut theta: f64 = 0.5;
        for _ in 0..50 {
            let f = 100.0 * (0.5 - theta) - 9.81 * theta.cos();
            let df = -100.0 + 9.81 * theta.sin();
            theta -= f / df;
        }
        let without = run(&scenario(&text(false))).summary.joints[0].final_angle;
        assert!(
            (without - theta).abs() < 1e-7,
            "{model}: {without} vs {theta}"
        );
        assert!(0.5 - theta > 0.07);
    }
}

#[test]
fn pid_removes_a_constant_disturbance_that_pd_leaves() {
    for model in MODELS {
        // No gravity; a 3 N·m disturbance on a unit inertia. PD rests at r + d/k_p.
        let text = |ki: f64| {
            format!(
                "model = \"{model}\"\ngravity = 0.0\nduration = 40.0\nfps = 10\n\
                 [[joints]]\nlength = 1.0\nmass = 1.0\ntorque = 3.0\n\
                 [joints.controller]\ntarget = 0.5\nkp = 50.0\nki = {ki}\nkd = 10.0\n"
            )
        };
        let pd = run(&scenario(&text(0.0))).summary.joints[0].final_angle;
        assert!((pd - (0.5 + 3.0 / 50.0)).abs() < 1e-8, "{model}: {pd}");
        let pid = run(&scenario(&text(40.0)));
        let last = pid.states.last().unwrap();
        assert!((last[0] - 0.5).abs() < 1e-7, "{model}: {}", last[0]);
        // The integral holds the disturbance: k_i ∫e = −3 N·m.
        assert!((40.0 * last[2] + 3.0).abs() < 1e-6, "{}", last[2]);
    }
}

#[test]
fn a_torque_formula_of_the_state_equals_the_same_controller() {
    for model in MODELS {
        let common = format!("model = \"{model}\"\nduration = 5.0\nfps = 20\n");
        let formula = scenario(&format!(
            "{common}[[joints]]\nlength = 1.0\nmass = 1.0\n\
             torque = \"50*(0.5 - theta1) - 10*omega1 + 9.81*cos(theta1)\"\n"
        ));
        let controller = scenario(&format!(
            "{common}[[joints]]\nlength = 1.0\nmass = 1.0\n\
             [joints.controller]\ntarget = 0.5\nkp = 50.0\nkd = 10.0\ngravity_compensation = true\n"
        ));
        let (a, b) = (run(&formula), run(&controller));
        for (x, y) in a.states.iter().zip(&b.states) {
            assert!((x[0] - y[0]).abs() < 1e-9 && (x[1] - y[1]).abs() < 1e-8);
        }
    }
}

#[test]
fn sine_tracking_follows_the_target() {
    let r = run(&load("three_joint_sine_tracking.toml"));
    // After the start-up transient joint 1 stays within 0.01 rad of π/4 sin t, and the other
    // joints stay straight.
    for (t, state) in r.t.iter().zip(&r.states) {
        if *t > 2.0 {
            let error = state[0] - std::f64::consts::FRAC_PI_4 * t.sin();
            assert!(error.abs() < 0.01, "t = {t}: {error}");
            assert!((state[2] - state[0]).abs() < 0.01 && (state[4] - state[2]).abs() < 0.01);
        }
    }
}

#[test]
fn rotor_inertia_stores_energy_as_half_n2_jm_q_dot_squared() {
    // Motors at 0 V without back-EMF give no torque, only rotor inertia: a frictionless
    // three-link rigid chain then keeps arm energy + ½ Σ N² J_m q̇ᵢ² constant.
    let mut text =
        "model = \"rigid\"\nduration = 10.0\nfps = 50\n[solver]\nrtol = 1e-12\natol = 1e-12\n"
            .to_string();
    let reflected = [0.2, 0.05, 0.01];
    for (i, j) in reflected.iter().enumerate() {
        text += &format!(
            "[[joints]]\nlength = {}\nmass = {}\nangle = {}\n\
             [joints.motor]\nvoltage = 0\nresistance = 1\ntorque_constant = 1\nback_emf = 0\n\
             gear_ratio = 10\nrotor_inertia = {}\n",
            1.0 - 0.2 * i as f64,
            1.0 + i as f64,
            0.3 * i as f64,
            j / 100.0
        );
    }
    let s = scenario(&text);
    let r = run(&s);
    let energy = |state: &[f64]| {
        let rotors: f64 = (0..3)
            .map(|i| {
                let rate = state[2 * i + 1] - if i > 0 { state[2 * i - 1] } else { 0.0 };
                0.5 * reflected[i] * rate * rate
            })
            .sum();
        s.arm.energy(state).total() + rotors
    };
    let start = energy(&r.states[0]);
    let scale = 9.81 * 6.0 * 3.0;
    for state in &r.states {
        assert!((energy(state) - start).abs() < 1e-9 * scale);
    }
    // Without the rotors' share the arm's own energy does change.
    let swing = r
        .states
        .iter()
        .map(|state| (s.arm.energy(state).total() - start).abs())
        .fold(0.0, f64::max);
    assert!(swing > 1e-3, "{swing}");
}

#[test]
fn the_phase_plane_marks_where_static_friction_holds() {
    // Held at rest where |τ − m g L cos θ| ≤ τ_s: cos θ between (4 − 3)/9.81 and (4 + 3)/9.81.
    let s = load("underpowered_stiction.toml");
    let spec = s
        .outputs
        .iter()
        .find_map(|o| match &o.kind {
            armsim::scenario::OutputKind::Phase(spec) => Some(spec.clone()),
            _ => None,
        })
        .unwrap();
    let portrait =
        armsim::analysis::phase::portrait(&s, &spec, armsim::deadline::Cancel::never()).unwrap();
    assert!(portrait.equilibria.is_empty());
    assert_eq!(portrait.held.len(), 1, "{:?}", portrait.held);
    let (low, high) = portrait.held[0];
    let expected = (-(1.0f64 / 9.81).acos(), -(7.0f64 / 9.81).acos());
    assert!((low - expected.0).abs() < 1e-6, "{low} vs {}", expected.0);
    assert!((high - expected.1).abs() < 1e-6, "{high} vs {}", expected.1);
    // Every trajectory drawn ends at rest inside it.
    for curve in &portrait.curves {
        let (theta, omega) = *curve.points.last().unwrap();
        assert!(
            omega.abs() < 1e-6 && (low..=high).contains(&theta),
            "{theta}, {omega}"
        );
    }
    // And the scenario's own run stops there too, short of the frictionless θ*.
    let r = run(&s);
    let last = r.summary.joints[0].final_angle;
    assert!(
        (low..=high).contains(&last) && (last + 1.151).abs() > 0.01,
        "{last}"
    );
}

/// A one-link servo under gravity: motor R = 1 Ω, k_t = k_e = 0.1, N = 10 (1 N·m per volt
/// at rest) with a position loop whose output is the motor voltage.
fn servo(model: &str, controller: &str, motor: &str) -> Scenario {
    scenario(&format!(
        "model = \"{model}\"\nduration = 30.0\nfps = 10\n\
         [[joints]]\nlength = 0.5\nmass = 1.0\n\
         [joints.motor]\nresistance = 1.0\ntorque_constant = 0.1\nback_emf = 0.1\n\
         gear_ratio = 10.0\n{motor}\n\
         [joints.controller]\ntarget = 0.6\n{controller}\n"
    ))
}

#[test]
fn a_servo_holds_with_the_voltage_that_balances_gravity() {
    for model in MODELS {
        // With compensation the loop adds R G / (N k_t) volts: no error at all.
        let exact = run(&servo(
            model,
            "kp = 40\nkd = 4\ngravity_compensation = true",
            "",
        ));
        let last = exact.states.last().unwrap();
        assert!((last[0] - 0.6).abs() < 1e-7, "{model}: {}", last[0]);
        // G = m g L cos θ, and V = G / (N k_t / R) = G volts here.
        let signals = exact.signals.last().unwrap();
        let gravity = 9.81 * 0.5 * 0.6f64.cos();
        assert!((signals[0].voltage - gravity).abs() < 1e-6, "{signals:?}");
        assert!((signals[0].torque - gravity).abs() < 1e-6, "{signals:?}");
        // Without it, the rest point solves k_p (0.6 − θ) · N k_t / R = m g L cos θ.
        let mut theta: f64 = 0.6;
        for _ in 0..50 {
            let f = 40.0 * (0.6 - theta) - 9.81 * 0.5 * theta.cos();
            theta -= f / (-40.0 + 9.81 * 0.5 * theta.sin());
        }
        let sags = run(&servo(model, "kp = 40\nkd = 4", ""));
        let last = sags.summary.joints[0].final_angle;
        assert!((last - theta).abs() < 1e-7, "{model}: {last} vs {theta}");
        // An integral takes the sag out, with inductance and a voltage limit too; the
        // voltage never exceeds the limit and reaches it at the start.
        let pid = run(&servo(
            model,
            "kp = 40\nki = 20\nkd = 4",
            "inductance = 1e-3\nvoltage_limit = 5.0",
        ));
        let last = pid.states.last().unwrap();
        assert!((last[0] - 0.6).abs() < 1e-6, "{model}: {}", last[0]);
        assert!(pid.signals.iter().all(|s| s[0].voltage.abs() <= 5.0));
        assert_eq!(pid.signals[1][0].voltage, 5.0);
    }
}

#[test]
fn a_target_line_says_which_angle_it_is_a_target_of() {
    if !common::pdf::available("pdftotext") {
        return;
    }
    // The shipped swing-up aims q₂ = θ₂ − θ₁ at 30°; the angle panel shows absolute angles,
    // so joint 2's target line is θ₁ + r₂ and its legend must say so. In the paper model a
    // controller targets θ₂ itself.
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios/two_joint_pd_swing_up.toml"),
    )
    .unwrap();
    let (arm, _) = text.split_once("[[outputs]]").unwrap();
    let series = "[[outputs]]\nkind = \"timeseries\"\nfile = \"series.pdf\"\nsize = [800, 900]\npanels = [\"angle\", \"velocity\"]\n";
    let legend_of = |text: String| {
        let folder = tempfile::tempdir().unwrap();
        let file = folder.path().join("swing.toml");
        std::fs::write(&file, text).unwrap();
        let out = folder.path().join("out");
        common::render(&file, &out).assert().success();
        let (_, words) = common::pdf::words(&out.join("swing/series.pdf"));
        words.iter().map(|w| w.text.as_str()).collect::<String>()
    };
    let rigid = legend_of(format!("{arm}{series}"));
    assert!(rigid.contains("r₁(targetofθ₁)"), "{rigid}");
    assert!(rigid.contains("θ₁+r₂(θ₂whenq₂=θ₂−θ₁isr₂)"), "{rigid}");
    let paper = legend_of(
        format!("{arm}{series}")
            .replace("model = \"rigid\"", "model = \"paper\"")
            .replace("damping = 0.1", "friction = 0.1"),
    );
    assert!(paper.contains("r₂(targetofθ₂)"), "{paper}");
    assert!(!paper.contains("θ₁+r₂"), "{paper}");
}
