//! The frames CSV: header `t,theta1,omega1,theta2,omega2,…`, then one row per frame with
//! absolute angles (rad) and angular velocities (rad/s) at full f64 precision. With
//! `--signals`, each row goes on with `torque1,friction1,current1,voltage1,…` (N·m, N·m, A,
//! V; see [`Signals`]).

use std::fmt::Write;

use crate::drive::Signals;

/// The header line for `joints` joints, with its newline.
pub fn header(joints: usize) -> String {
    let mut line = String::from("t");
    for j in 1..=joints {
        let _ = write!(line, ",theta{j},omega{j}");
    }
    line.push('\n');
    line
}

/// The signal columns after the state's, starting with a comma, with the newline.
pub(crate) fn signals_header(joints: usize) -> String {
    let mut line = String::new();
    for j in 1..=joints {
        let _ = write!(line, ",torque{j},friction{j},current{j},voltage{j}");
    }
    line.push('\n');
    line
}

/// Appends `,torque,friction,current,voltage` of each joint to `out`, with the newline.
pub(crate) fn push_signals(out: &mut String, signals: &[Signals]) {
    for s in signals {
        for value in [s.torque, s.friction, s.current, s.voltage] {
            out.push(',');
            push_number(out, value);
        }
    }
    out.push('\n');
}

/// Appends the row of time `t` (s) and `state` to `out`, with its newline.
pub(crate) fn push_row(out: &mut String, t: f64, state: &[f64]) {
    push_number(out, t);
    for value in state {
        out.push(',');
        push_number(out, *value);
    }
    out.push('\n');
}

/// The shortest text that reads back as exactly `value`: plain digits for ordinary
/// magnitudes, scientific notation for very large or small ones.
pub(crate) fn push_number(out: &mut String, value: f64) {
    let magnitude = value.abs();
    if magnitude == 0.0 || (1e-5..1e16).contains(&magnitude) || !value.is_finite() {
        let _ = write!(out, "{value}");
    } else {
        let _ = write!(out, "{value:e}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_names_every_joint() {
        assert_eq!(header(2), "t,theta1,omega1,theta2,omega2\n");
    }

    #[test]
    fn numbers_round_trip_exactly() {
        for value in [
            0.0,
            0.1,
            1.0 / 3.0,
            -2.5e-9,
            6.02e23,
            4.0,
            f64::MIN_POSITIVE,
            -f64::MAX,
        ] {
            let mut text = String::new();
            push_number(&mut text, value);
            assert_eq!(text.parse::<f64>().unwrap(), value, "{text}");
            assert!(text.len() < 26, "{text}");
        }
        let mut row = String::new();
        push_row(&mut row, 0.5, &[1.0, -2.0]);
        assert_eq!(row, "0.5,1,-2\n");
    }
}
