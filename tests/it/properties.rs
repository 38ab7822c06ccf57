//! Properties over random input: valid scenarios never panic and give finite states or an
//! error; renders of any size within the limits never panic.

use std::path::Path;

use armsim::render::render_scenario;
use armsim::scenario::Scenario;
use armsim::simulate::{RunError, simulate};
use proptest::prelude::*;

/// A torque: a number or one of a few formula shapes with random constants.
fn torque() -> impl Strategy<Value = String> {
    prop_oneof![
        (-500.0..500.0f64).prop_map(|v| format!("{v}")),
        (-100.0..100.0f64, 0.1..10.0f64).prop_map(|(a, w)| format!("\"{a}*sin({w}*t)\"")),
        (-100.0..100.0f64).prop_map(|a| format!("\"{a}*t\"")),
        (0.0..50.0f64, 0.0..2.0f64).prop_map(|(a, s)| format!("\"{a}*(t < {s})\"")),
        (-50.0..50.0f64, 0.0..10.0f64)
            .prop_map(|(k, c)| format!("\"{k}*sin(theta1) - {c}*omega1\"")),
    ]
}

/// What else drives a joint: nothing, dry friction, a DC motor or a controller (the TOML
/// keys that go in the joint's table, then any sub-table).
fn drive() -> impl Strategy<Value = (String, String)> {
    prop_oneof![
        Just((String::new(), String::new())),
        (0.0..20.0f64, 0.0..10.0f64, 0.01..1.0f64, 0.0..2.0f64).prop_map(|(c, extra, v, drag)| (
            format!("coulomb = {c}\nbreakaway = {}\nstribeck_velocity = {v}\ndrag = {drag}\n", c + extra),
            String::new()
        )),
        (
            -50.0..50.0f64,
            0.1..10.0f64,
            0.001..1.0f64,
            0.0..1.0f64,
            1.0..100.0f64,
            proptest::option::of(1e-4..0.1f64),
            proptest::option::of(0.1..10.0f64),
        )
            .prop_map(|(v, r, k, ke, n, l, limit)| {
                let mut motor = format!(
                    "[joints.motor]\nvoltage = {v}\nresistance = {r}\ntorque_constant = {k}\n\
                     back_emf = {ke}\ngear_ratio = {n}\nrotor_inertia = 1e-5\n"
                );
                if let Some(l) = l {
                    motor += &format!("inductance = {l}\n");
                }
                if let Some(limit) = limit {
                    motor += &format!("current_limit = {limit}\n");
                }
                (String::new(), motor)
            }),
        (
            -3.0..3.0f64,
            0.0..500.0f64,
            0.0..50.0f64,
            0.0..50.0f64,
            proptest::option::of(0.1..100.0f64),
            any::<bool>(),
        )
            .prop_map(|(target, kp, ki, kd, limit, gravity)| {
                let mut controller = format!(
                    "[joints.controller]\ntarget = \"{target}*sin(t)\"\nkp = {kp}\nki = {ki}\nkd = {kd}\n\
                     gravity_compensation = {gravity}\n"
                );
                if let Some(limit) = limit {
                    controller += &format!("torque_limit = {limit}\n");
                }
                (String::new(), controller)
            }),
        (0.0..300.0f64, 0.0..30.0f64, 0.0..30.0f64, proptest::option::of(1.0..48.0f64), any::<bool>())
            .prop_map(|(kp, ki, kd, limit, gravity)| {
                let mut servo = "[joints.motor]\nresistance = 1\ntorque_constant = 0.1\nback_emf = 0.1\n\
                                 gear_ratio = 20\ninductance = 1e-3\n"
                    .to_string();
                if let Some(limit) = limit {
                    servo += &format!("voltage_limit = {limit}\n");
                }
                servo += &format!(
                    "[joints.controller]\ntarget = 1\nkp = {kp}\nki = {ki}\nkd = {kd}\ngravity_compensation = {gravity}\n"
                );
                (String::new(), servo)
            }),
    ]
}

prop_compose! {
    fn joint(model: &'static str)(
        length in 0.01..5.0f64,
        mass in 0.01..20.0f64,
        resistance in 0.0..3.0f64,
        torque in torque(),
        angle in -10.0..10.0f64,
        velocity in -20.0..20.0f64,
        (keys, table) in drive(),
    ) -> String {
        let resistance = if model == "paper" { format!("friction = {resistance}") } else { format!("damping = {resistance}") };
        format!("[[joints]]\nlength = {length}\nmass = {mass}\n{resistance}\ntorque = {torque}\nangle = {angle}\nvelocity = {velocity}\n{keys}{table}")
    }
}

fn scenario_text() -> impl Strategy<Value = String> {
    (
        prop_oneof![Just("paper"), Just("rigid")],
        prop_oneof![Just("dop853"), Just("rk45"), Just("rk4")],
        0.05..1.5f64,
        1.0..40.0f64,
    )
        .prop_flat_map(|(model, method, duration, fps)| {
            (
                proptest::collection::vec(joint(model), 1..6),
                Just((model, method, duration, fps)),
            )
        })
        .prop_map(|(joints, (model, method, duration, fps))| {
            let solver = if method == "rk4" {
                "[solver]\nmethod = \"rk4\"\ndt = 0.001\n".to_string()
            } else {
                format!("[solver]\nmethod = \"{method}\"\nmax_steps = 200000\n")
            };
            format!(
                "model = \"{model}\"\nduration = {duration}\nfps = {fps}\n{}{solver}",
                joints.concat()
            )
        })
}

proptest! {
    // A fixed seed keeps CI reproducible; PROPTEST_RNG_SEED=<n> explores other inputs.
    // Nothing is written into the source tree on failure: the seed reproduces it.
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(
            std::env::var("PROPTEST_RNG_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(20_261_212),
        ),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn valid_scenarios_give_finite_states_or_an_error(text in scenario_text()) {
        let scenario = Scenario::parse(&text, Path::new("random.toml")).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let result = simulate(&scenario, 10.0, armsim::deadline::Cancel::never(), |frame| {
            assert!(frame.full.iter().all(|v| v.is_finite()), "non-finite state at t = {}", frame.t);
            Ok::<(), RunError>(())
        });
        if let Err(error) = result {
            prop_assert!(error.to_string().starts_with("random.toml: integration failed: "));
        }
    }

    #[test]
    fn renders_of_any_size_never_panic(
        width in 64u32..600,
        height in 64u32..600,
        title in proptest::option::of("[a-zA-Z0-9 ()§θ-]{0,40}"),
        joints in 1usize..5,
    ) {
        let title = title.map(|t| format!("title = \"{t}\"\n")).unwrap_or_default();
        let mut text = format!("{title}duration = 0.3\nfps = 10\n");
        for i in 0..joints {
            text.push_str(&format!("[[joints]]\nlength = {}\nmass = 1\ntorque = 5\nangle = {}\ncoulomb = 1\n", 0.5 + i as f64, 0.3 * i as f64));
        }
        text.push_str("[joints.motor]\nvoltage = 12\nresistance = 2\ntorque_constant = 0.1\nback_emf = 0.1\n");
        for (kind, file, extra) in [
            ("animation", "a.gif", "trail = true\n"),
            ("frame", "f.png", "t = 0.2\n"),
            ("frame", "f.svg", ""),
            ("phase", "p.png", "arrows = [7, 5]\n"),
            ("timeseries", "s.png", ""),
            ("timeseries", "d.svg", "panels = [\"angle\", \"velocity\", \"energy\", \"torque\", \"friction\", \"current\", \"voltage\"]\n"),
        ] {
            text.push_str(&format!("[[outputs]]\nkind = \"{kind}\"\nfile = \"{file}\"\nsize = [{width}, {height}]\n{extra}"));
        }
        let scenario = Scenario::parse(&text, Path::new("sizes.toml")).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let folder = tempfile::tempdir().unwrap();
        let artifacts = render_scenario(&scenario, folder.path(), "sizes", armsim::deadline::Cancel::never(), &|_| {}).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(artifacts.len(), 6);
    }
}

#[test]
fn renders_at_the_size_limits() {
    for (width, height) in [(64, 64), (64, 4096), (4096, 64), (4096, 4096)] {
        let text = format!(
            "duration = 0.2\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\n\
             [[outputs]]\nkind = \"frame\"\nfile = \"f.png\"\nsize = [{width}, {height}]\n\
             [[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [{width}, {height}]\n"
        );
        let scenario = Scenario::parse(&text, Path::new("limits.toml")).unwrap();
        let folder = tempfile::tempdir().unwrap();
        let artifacts = render_scenario(
            &scenario,
            folder.path(),
            "limits",
            armsim::deadline::Cancel::never(),
            &|_| {},
        )
        .unwrap();
        assert_eq!(artifacts.len(), 2, "{width}×{height}");
    }
}
