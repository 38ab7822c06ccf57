//! Scenario parsing and validation: any bytes give a scenario or a one-line error, never a
//! panic. Valid scenarios are also run for a moment, to reach the expression evaluator and
//! the integrators with whatever the parser let through.
#![no_main]

use std::path::Path;

use armsim::scenario::Scenario;
use armsim::simulate::{RunError, simulate};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Scenario::parse(text, Path::new("fuzz.toml")) {
        Err(error) => assert!(!error.to_string().contains('\n'), "{error}"),
        Ok(mut scenario) => {
            // Keep each run short whatever the file asks for.
            scenario.duration = scenario.duration.min(0.05);
            scenario.fps = scenario.fps.min(100.0);
            scenario.solver.max_steps = scenario.solver.max_steps.min(2_000);
            if scenario.arm.joint_count() <= 50 {
                let _ = simulate(&scenario, 10.0, armsim::deadline::Cancel::never(), |_| Ok::<(), RunError>(()));
            }
        }
    }
});
