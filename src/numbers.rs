//! How armsim writes a number in words a figure prints: a Unicode minus, never "−0",
//! 4 significant digits in legends, powers of ten as 10⁻⁶, multiples of π as π fractions.
//! A small helper every stage may use (scenario names its variants with it, draw its
//! ticks and legends).

/// `v` rounded to `decimals` decimals.
fn round_to(v: f64, decimals: i32) -> f64 {
    let p = 10f64.powi(decimals);
    (v * p).round() / p
}

/// `v` with `decimals` decimals, a Unicode minus, and never "−0".
pub fn fixed(v: f64, decimals: usize) -> String {
    let text = format!("{v:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        Some(rest) => format!("\u{2212}{rest}"),
        None => text,
    }
}

/// `v` to 4 significant digits for legends and labels, with a Unicode minus and no
/// trailing zeros ("458.4", "−1.571", "0.25"); below 10⁻³ or from 10⁵ on as a power of
/// ten ("10⁻⁶", "2.5×10⁻⁶", "1.235×10⁵").
pub fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return fixed(v, 0);
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-3..5).contains(&magnitude) {
        let mut exponent = magnitude;
        let mut mantissa = round_to(v / 10f64.powi(exponent), 3);
        if mantissa.abs() >= 10.0 {
            exponent += 1;
            mantissa /= 10.0;
        }
        let power = format!("10{}", superscript(exponent));
        return match mantissa {
            1.0 => power,
            -1.0 => format!("\u{2212}{power}"),
            _ => format!("{}×{power}", trimmed(fixed(mantissa, 3))),
        };
    }
    let decimals = (3 - magnitude).max(0) as usize;
    trimmed(fixed(round_to(v, decimals as i32), decimals))
}

/// `v` (> 0) rounded up to 4 significant digits, for a bound a message asks for ("set
/// speed >= 0.00001526"): at least `v`, and as short as a person would type it.
pub fn up_to_significant(v: f64) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return v;
    }
    let step = 10f64.powi(v.log10().floor() as i32 - 3);
    let up = (v / step).ceil() * step;
    // `step` is not exact in binary: the shortest decimal of `up` may read a hair low.
    let printed: f64 = format!("{:.*e}", 3, up).parse().unwrap_or(up);
    if printed >= v { printed } else { up }
}

/// The interval [`low`, `high`] as "9.7–9.8" (an en dash): both ends with the fewest
/// decimals (at most 12) that write each of them to a millionth of `high − low`, so a
/// bracket of a step 0.01 wide reads "15.69–15.70" and one of 0.25 "9.75–10.00".
pub fn bracket(low: f64, high: f64) -> String {
    let width = (high - low).abs();
    let decimals = (0..=12)
        .find(|&d| {
            [low, high]
                .iter()
                .all(|v| (round_to(*v, d) - v).abs() <= 1e-6 * width)
        })
        .unwrap_or(12);
    format!(
        "{}–{}",
        fixed(low, decimals as usize),
        fixed(high, decimals as usize)
    )
}

/// `text` without trailing zeros after its decimal point, nor the point itself then.
fn trimmed(text: String) -> String {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// An angle or angular rate in radians: a multiple of π as a fraction of it ("−π/2",
/// "3π/4", "2π") where `v` is one to 1e-9, else [`significant`].
pub fn radians(v: f64) -> String {
    use std::f64::consts::PI;
    if v == 0.0 {
        return "0".into();
    }
    for q in 1..=12i64 {
        let p = (v / PI * q as f64).round();
        if p == 0.0 || (v - p * PI / q as f64).abs() > 1e-9 {
            continue;
        }
        let p = p as i64;
        let sign = if p < 0 { "\u{2212}" } else { "" };
        let numerator = match p.abs() {
            1 => "π".to_string(),
            n => format!("{n}π"),
        };
        return match q {
            1 => format!("{sign}{numerator}"),
            _ => format!("{sign}{numerator}/{q}"),
        };
    }
    significant(v)
}

/// Superscript digits of `n`, with a superscript minus.
pub fn superscript(n: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut text = String::new();
    if n < 0 {
        text.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        text.push(DIGITS[c as usize - '0' as usize]);
    }
    text
}

#[cfg(test)]
mod tests {
    #[test]
    fn brackets_keep_the_decimals_of_their_step() {
        assert_eq!(bracket(9.700000000000001, 9.8), "9.7–9.8");
        assert_eq!(bracket(15.69, 15.700000000000001), "15.69–15.70");
        assert_eq!(bracket(9.75, 10.0), "9.75–10.00");
        assert_eq!(bracket(-0.5, 0.5), "\u{2212}0.5–0.5");
        assert_eq!(bracket(1.0, 2.0), "1–2");
    }

    use super::*;

    #[test]
    fn bounds_round_up_to_four_digits() {
        assert_eq!(up_to_significant(1.525_878_9e-5), 1.526e-5);
        assert_eq!(up_to_significant(30.0), 30.0);
        assert_eq!(up_to_significant(0.123_41), 0.1235);
        for v in [1.000_01, 7.777_777e8, 3.3e-7, 655.351] {
            assert!(up_to_significant(v) >= v, "{v}");
        }
    }

    #[test]
    fn significant_keeps_four_digits_and_writes_powers_of_ten() {
        assert_eq!(significant(458.366_236_1), "458.4");
        assert_eq!(significant(-1.234_567), "\u{2212}1.235");
        assert_eq!(significant(0.25), "0.25");
        assert_eq!(significant(3.0), "3");
        assert_eq!(significant(12_345.6), "12346");
        assert_eq!(significant(1e-6), "10⁻⁶");
        assert_eq!(significant(-2.5e-6), "\u{2212}2.5×10⁻⁶");
        assert_eq!(significant(123_456.0), "1.235×10⁵");
        assert_eq!(significant(0.0), "0");
    }

    #[test]
    fn radians_prints_multiples_of_pi_as_fractions() {
        use std::f64::consts::PI;
        assert_eq!(radians(-PI / 2.0), "\u{2212}π/2");
        assert_eq!(radians(3.0 * PI / 4.0), "3π/4");
        assert_eq!(radians(2.0 * PI), "2π");
        assert_eq!(radians(PI), "π");
        assert_eq!(radians(0.0), "0");
        // Off a multiple by more than 1e-9: a number.
        assert_eq!(radians(PI / 2.0 + 1e-6), "1.571");
        assert_eq!(radians(0.1), "0.1");
    }
}
