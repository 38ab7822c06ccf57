//! Torque expressions: parsing any text either fails with an error or gives a formula that
//! evaluates without panicking.
#![no_main]

use armsim::expr::Expression;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(expression) = Expression::parse(text, &["t", "theta1", "omega1"]) {
        for t in [0.0, 1.0, -3.5, 1e300, f64::NAN] {
            let _ = expression.eval(&[t, 0.5, -2.0]);
        }
    }
});
