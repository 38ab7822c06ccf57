//! Tick values and their labels as matplotlib picks them: `MaxNLocator` (steps of 1, 2, 2.5,
//! 5 and 10 times a power of ten covering the axis with at most N intervals) and
//! `ScalarFormatter` (one number of decimals per axis, the fewest that tell the ticks
//! apart, no "−0", an offset or a ×10ⁿ factor when the values differ only far from zero).

/// The steps `MaxNLocator` chooses from, times a power of ten.
const STEPS: [f64; 5] = [1.0, 2.0, 2.5, 5.0, 10.0];

/// Ticks of an axis shown over `low..high`, at most `bins` intervals apart, as matplotlib's
/// `MaxNLocator(nbins=bins, steps=[1, 2, 2.5, 5, 10]).tick_values`, kept to those in view.
pub fn locate(low: f64, high: f64, bins: usize) -> Vec<f64> {
    let (low, high) = if low <= high {
        (low, high)
    } else {
        (high, low)
    };
    if !(low.is_finite() && high.is_finite()) || high - low <= 0.0 {
        return vec![low];
    }
    let bins = bins.max(1) as f64;
    let (scale, offset) = scale_range(low, high, bins);
    let (lo, hi) = (low - offset, high - offset);
    // matplotlib's _extended_steps: one decade below and the next step above.
    let mut steps: Vec<f64> = STEPS[..STEPS.len() - 1].iter().map(|s| 0.1 * s).collect();
    steps.extend(STEPS);
    steps.push(10.0 * STEPS[1]);
    let steps: Vec<f64> = steps.iter().map(|s| s * scale).collect();
    let raw = (hi - lo) / bins;
    let first = steps
        .iter()
        .position(|&s| s >= raw)
        .unwrap_or(steps.len() - 1);
    let mut ticks = Vec::new();
    for &step in steps[..=first].iter().rev() {
        let best = (lo / step).floor() * step;
        let edge = Edge { step, offset };
        let (from, to) = (edge.le(lo - best), edge.ge(hi - best));
        ticks = (from as i64..=to as i64)
            .map(|k| k as f64 * step + best)
            .collect();
        let inside = ticks.iter().filter(|&&t| t >= lo && t <= hi).count();
        if inside >= 2 {
            break;
        }
    }
    let span = high - low;
    let slack = 1e-10 * span;
    ticks
        .into_iter()
        .map(|t| t + offset)
        .filter(|&t| t >= low - slack && t <= high + slack)
        .collect()
}

/// The widest angle span (rad) that gets π ticks: past 40π, multiples of 8π and more read
/// worse than round numbers.
pub const PI_TICKS_UP_TO: f64 = 40.0 * std::f64::consts::PI;

/// Ticks of an angle axis in radians over `low..high` at multiples of π, at most `bins`
/// intervals apart: where a step of π or less covers the axis, π/4, π/2 or π (the smallest
/// that covers it, smaller while fewer than two ticks are in view); beyond, [`locate`]'s
/// steps in units of π (2π, 2.5π, 5π, 10π, 20π …, matplotlib's `MaxNLocator` on the axis
/// divided by π), so that 0–14.5π reads 0, 5π, 10π rather than 0, 8π. `None` where π
/// multiples do not help: fewer than two multiples of π/4 in view, or a span beyond
/// [`PI_TICKS_UP_TO`].
pub fn locate_pi(low: f64, high: f64, bins: usize) -> Option<Vec<f64>> {
    use std::f64::consts::{FRAC_PI_4, PI};
    let (low, high) = if low <= high {
        (low, high)
    } else {
        (high, low)
    };
    let span = high - low;
    if !(low.is_finite() && high.is_finite() && span > 0.0 && span <= PI_TICKS_UP_TO) {
        return None;
    }
    let slack = 1e-10 * span;
    let in_view = |step: f64| -> Vec<f64> {
        let from = ((low - slack) / step).ceil() as i64;
        let to = ((high + slack) / step).floor() as i64;
        (from..=to).map(|k| k as f64 * step).collect()
    };
    let raw = span / bins.max(1) as f64;
    if raw > PI {
        let ticks: Vec<f64> = locate(low / PI, high / PI, bins)
            .into_iter()
            // Whole multiples of the step, exactly (k × step × π, not a sum's rounding).
            .map(|t| (t * 4.0).round() / 4.0 * PI)
            .collect();
        if ticks.len() >= 2 {
            return Some(ticks);
        }
    }
    // The first of π/4, π/2, π at least `raw`, then smaller ones until two are in view.
    let mut power = 0;
    while FRAC_PI_4 * f64::from(1u32 << power) < raw && power < 2 {
        power += 1;
    }
    (0..=power)
        .rev()
        .map(|p| in_view(FRAC_PI_4 * f64::from(1u32 << p)))
        .find(|ticks| ticks.len() >= 2)
}

/// Labels of ticks at multiples of π/4: `0`, `π/4`, `−π/2`, `3π/4`, `2π` (a Unicode minus).
pub(crate) fn format_pi(ticks: &[f64]) -> Labels {
    Labels {
        labels: ticks.iter().map(|&t| radians(t)).collect(),
        offset: String::new(),
    }
}

/// matplotlib's `scale_range`: a power of ten near the step, and an offset when the range
/// is small against its mean.
fn scale_range(low: f64, high: f64, bins: f64) -> (f64, f64) {
    let span = high - low;
    let mean = 0.5 * (low + high);
    let offset = if mean.abs() / span < 100.0 {
        0.0
    } else {
        10f64.powf(mean.abs().log10().floor()).copysign(mean)
    };
    (10f64.powf((span / bins).log10().floor()), offset)
}

/// matplotlib's `_Edge_integer`: whole multiples of `step` with a tolerance for rounding.
struct Edge {
    step: f64,
    offset: f64,
}

impl Edge {
    fn close_to(&self, ms: f64, edge: f64) -> bool {
        let tolerance = if self.offset > 0.0 {
            let digits = (self.offset / self.step).log10();
            10f64.powf(digits - 12.0).clamp(1e-10, 0.4999)
        } else {
            1e-10
        };
        (ms - edge).abs() < tolerance
    }

    fn le(&self, x: f64) -> f64 {
        let (d, m) = div_mod(x, self.step);
        if self.close_to(m / self.step, 1.0) {
            d + 1.0
        } else {
            d
        }
    }

    fn ge(&self, x: f64) -> f64 {
        let (d, m) = div_mod(x, self.step);
        if self.close_to(m / self.step, 0.0) {
            d
        } else {
            d + 1.0
        }
    }
}

/// Python's `divmod` for floats: floor division and a remainder of the divisor's sign.
fn div_mod(x: f64, y: f64) -> (f64, f64) {
    let d = (x / y).floor();
    (d, x - d * y)
}

/// How an axis writes its ticks.
#[derive(Debug, Clone, PartialEq)]
pub struct Labels {
    /// One label per tick.
    pub labels: Vec<String>,
    /// What the labels leave out, to be written once by the axis: "×10⁻⁸ + 24.525", or
    /// empty.
    pub offset: String,
}

/// Labels of `ticks` on an axis showing `low..high`, as matplotlib's `ScalarFormatter`
/// with its defaults (offset threshold 4, Unicode minus) but [`POWER_LIMITS`].
pub fn format(ticks: &[f64], low: f64, high: f64) -> Labels {
    if ticks.is_empty() {
        return Labels {
            labels: Vec::new(),
            offset: String::new(),
        };
    }
    let offset = compute_offset(ticks);
    let magnitude = order_of_magnitude(ticks, offset, low, high);
    let power = 10f64.powi(magnitude);
    // The ticks and the view limits, as written: (v − offset) / 10^magnitude.
    let limits = if ticks.len() < 2 {
        Vec::new()
    } else {
        vec![low, high]
    };
    let scaled: Vec<f64> = ticks
        .iter()
        .chain(&limits)
        .map(|&v| (v - offset) / power)
        .collect();
    let (min, max) = scaled
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let mut range = max - min;
    if range == 0.0 {
        range = scaled.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    }
    if range == 0.0 {
        range = 1.0;
    }
    let range_magnitude = range.log10().floor() as i32;
    let threshold = 1e-3 * 10f64.powi(range_magnitude);
    let mut decimals = (3 - range_magnitude).max(0);
    let values: Vec<f64> = ticks.iter().map(|&v| (v - offset) / power).collect();
    while decimals >= 0 {
        let worst = values
            .iter()
            .map(|&v| (v - round_to(v, decimals)).abs())
            .fold(0.0f64, f64::max);
        if worst < threshold {
            decimals -= 1;
        } else {
            break;
        }
    }
    let decimals = (decimals + 1).max(0) as usize;
    Labels {
        labels: values.iter().map(|&v| fixed(v, decimals)).collect(),
        offset: offset_text(offset, magnitude),
    }
}

/// matplotlib's `_compute_offset` (offset threshold 4).
fn compute_offset(ticks: &[f64]) -> f64 {
    let (low, high) = ticks
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if low == high || (low <= 0.0 && 0.0 <= high) {
        return 0.0;
    }
    let (abs_min, abs_max) = if low.abs() < high.abs() {
        (low.abs(), high.abs())
    } else {
        (high.abs(), low.abs())
    };
    let sign = 1f64.copysign(low);
    let top = abs_max.log10().ceil() as i32;
    let differ = |magnitude: i32| {
        let p = 10f64.powi(magnitude);
        (abs_min / p).floor() != (abs_max / p).floor()
    };
    let mut magnitude = 1
        + (i32::MIN + 1..=top)
            .rev()
            .find(|&m| differ(m))
            .unwrap_or(top);
    if (abs_max - abs_min) / 10f64.powi(magnitude) <= 1e-2 {
        magnitude = 1
            + (i32::MIN + 1..=top)
                .rev()
                .find(|&m| abs_max - abs_min >= 10f64.powi(m))
                .unwrap_or(top);
    }
    let p = 10f64.powi(magnitude);
    if (abs_max / p).floor() >= 1e3 {
        sign * (abs_max / p).floor() * p
    } else {
        0.0
    }
}

/// The powers of ten at and beyond which an axis's numbers are written as a factor
/// (`×10⁴` at its end): matplotlib's `set_powerlimits((-4, 4))` rather than its default
/// (−5, 6), whose energy axes read 10000 … 50000 (issue 32: big numbers), as journal
/// styles set it.
const POWER_LIMITS: (i32, i32) = (-4, 4);

/// matplotlib's `_compute_order_of_magnitude` with [`POWER_LIMITS`].
fn order_of_magnitude(ticks: &[f64], offset: f64, low: f64, high: f64) -> i32 {
    let magnitude = if offset != 0.0 {
        (high - low).abs().log10().floor() as i32
    } else {
        let largest = ticks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if largest == 0.0 {
            0
        } else {
            largest.log10().floor() as i32
        }
    };
    if magnitude <= POWER_LIMITS.0 || magnitude >= POWER_LIMITS.1 {
        magnitude
    } else {
        0
    }
}

fn round_to(v: f64, decimals: i32) -> f64 {
    let p = 10f64.powi(decimals);
    (v * p).round() / p
}

use crate::numbers::superscript;
pub use crate::numbers::{fixed, radians, significant};

/// `v` with at most 4 decimals and no trailing zeros ("4.8", "0", "−3"), for legends.
pub fn number(v: f64) -> String {
    let text = fixed(v, 4);
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The axis' note of what its labels leave out.
fn offset_text(offset: f64, magnitude: i32) -> String {
    let mut text = String::new();
    if magnitude != 0 {
        text.push_str("×10");
        text.push_str(&superscript(magnitude));
    }
    if offset != 0.0 {
        if !text.is_empty() {
            text.push(' ');
        }
        text.push(if offset < 0.0 { '\u{2212}' } else { '+' });
        text.push(' ');
        text.push_str(&shortest(offset.abs()));
    }
    text
}

/// `v` with up to 12 significant digits and no trailing zeros.
fn shortest(v: f64) -> String {
    let digits = (11 - v.abs().log10().floor() as i32).clamp(0, 15) as usize;
    let text = format!("{v:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(ticks: &[f64], low: f64, high: f64) -> Vec<String> {
        format(ticks, low, high).labels
    }

    // Expected values are what matplotlib 3.11 gives (tools/mpl_ticks.py) for the same limits (MaxNLocator with
    // the steps above, and ScalarFormatter defaults).
    #[test]
    fn ticks_match_matplotlib() {
        assert_eq!(
            locate(0.0, 20.0, 9),
            vec![0.0, 2.5, 5.0, 7.5, 10.0, 12.5, 15.0, 17.5, 20.0]
        );
        assert_eq!(
            locate(-2.0, 30.0, 9),
            vec![0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0]
        );
        assert_eq!(locate(-4.0, 7.0, 6), vec![-4.0, -2.0, 0.0, 2.0, 4.0, 6.0]);
        assert_eq!(locate(0.0, 600.0, 5), vec![0.0, 200.0, 400.0, 600.0]);
        assert_eq!(locate(-1.1, 1.1, 4), vec![-1.0, 0.0, 1.0]);
    }

    #[test]
    fn labels_have_one_count_of_decimals_and_no_needless_ones() {
        assert_eq!(
            labels(&[0.0, 200.0, 400.0, 600.0], 0.0, 600.0),
            ["0", "200", "400", "600"]
        );
        assert_eq!(
            labels(&[0.0, 2.5, 5.0, 7.5, 10.0], 0.0, 10.0),
            ["0.0", "2.5", "5.0", "7.5", "10.0"]
        );
        assert_eq!(
            labels(&[-1.0, -0.5, 0.0, 0.5, 1.0], -1.1, 1.1),
            ["\u{2212}1.0", "\u{2212}0.5", "0.0", "0.5", "1.0"]
        );
    }

    #[test]
    fn big_and_small_numbers_get_a_factor_at_ten_to_the_fourth() {
        // matplotlib 3.11's ScalarFormatter(useMathText=True) with set_powerlimits((-4, 4))
        // (tools/mpl_ticks.py): 0 … 50000 as 0 … 5 ×10⁴, 0 … 8000 as written, 0 … 0.0005
        // as 0 … 5 ×10⁻⁴, 0 … 0.005 as written.
        let ticks = [0.0, 10000.0, 20000.0, 30000.0, 40000.0, 50000.0];
        let written = format(&ticks, 0.0, 52000.0);
        assert_eq!(written.labels, ["0", "1", "2", "3", "4", "5"]);
        assert_eq!(written.offset, "×10⁴");
        let ticks = [0.0, 2000.0, 4000.0, 6000.0, 8000.0];
        let written = format(&ticks, 0.0, 9000.0);
        assert_eq!(written.labels, ["0", "2000", "4000", "6000", "8000"]);
        assert_eq!(written.offset, "");
        let ticks = [0.0, 1e-4, 2e-4, 3e-4, 4e-4, 5e-4];
        let written = format(&ticks, 0.0, 5e-4);
        assert_eq!(written.labels, ["0", "1", "2", "3", "4", "5"]);
        assert_eq!(written.offset, "×10⁻⁴");
        let ticks = [0.0, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3];
        assert_eq!(
            format(&ticks, 0.0, 5e-3).labels,
            ["0.000", "0.001", "0.002", "0.003", "0.004", "0.005"]
        );
    }

    #[test]
    fn never_minus_zero() {
        assert_eq!(fixed(-0.0, 1), "0.0");
        assert_eq!(fixed(-1e-17, 0), "0");
        assert_eq!(labels(&[-2e-17, 1.0], -0.1, 1.1), ["0", "1"]);
    }

    #[test]
    fn a_near_constant_quantity_gets_an_offset_and_a_power() {
        // Energy constant to 1e-8 J around −24.525 J.
        let (low, high) = (-24.525_000_03, -24.524_999_97);
        let ticks = locate(low, high, 5);
        assert!(ticks.len() >= 3, "{ticks:?}");
        let written = format(&ticks, low, high);
        assert!(written.offset.contains("×10⁻⁸"), "{written:?}");
        assert!(written.offset.contains("24.525"), "{written:?}");
        // The labels tell the ticks apart.
        let mut unique = written.labels.clone();
        unique.dedup();
        assert_eq!(unique.len(), ticks.len(), "{written:?}");
        assert!(written.labels.iter().all(|l| l.len() <= 5), "{written:?}");
    }

    #[test]
    fn large_values_far_from_zero_get_an_offset() {
        let ticks = [100_000.0, 100_001.0, 100_002.0];
        let written = format(&ticks, 99_999.5, 100_002.5);
        assert_eq!(written.offset, "+ 100000");
        assert_eq!(written.labels, ["0", "1", "2"]);
    }

    #[test]
    fn angle_ticks_are_pi_fractions_stepped_as_max_n_locator_steps() {
        use std::f64::consts::PI;
        let pi = |ticks: Vec<f64>| -> Vec<f64> { ticks.iter().map(|t| t / PI).collect() };
        // −π..π in 4 bins: steps of π/2.
        assert_eq!(
            pi(locate_pi(-PI, PI, 4).unwrap()),
            vec![-1.0, -0.5, 0.0, 0.5, 1.0]
        );
        // Figure 2's −2..30 rad in 9 bins: 3.6 rad each, so steps of 2π (6.28).
        assert_eq!(
            pi(locate_pi(-2.0, 30.0, 9).unwrap()),
            vec![0.0, 2.0, 4.0, 6.0, 8.0]
        );
        assert_eq!(
            format_pi(&locate_pi(-2.0, 30.0, 9).unwrap()).labels,
            ["0", "2π", "4π", "6π", "8π"]
        );
        // Fewer bins, larger steps: MaxNLocator's 1, 2, 2.5, 5, 10 in units of π. The
        // numbers below are matplotlib 3.11's MaxNLocator(nbins, steps=[1, 2, 2.5, 5, 10])
        // on the same axes divided by π: −0.64..9.55 in 3 bins gives 0, 5; 0..14.5 in 3
        // bins 0, 5, 10 and in 2 bins 0, 10.
        assert_eq!(pi(locate_pi(-2.0, 30.0, 3).unwrap()), vec![0.0, 5.0]);
        assert_eq!(
            format_pi(&locate_pi(-2.0, 30.0, 3).unwrap()).labels,
            ["0", "5π"]
        );
        // The damped-driven series at 89 mm (issue 32): 0–14.5π in 3 bins is 0, 5π, 10π,
        // not 0, 8π; in 2 bins (matplotlib: 0, 10) still two labels.
        assert_eq!(
            pi(locate_pi(0.0, 14.5 * PI, 3).unwrap()),
            vec![0.0, 5.0, 10.0]
        );
        assert_eq!(pi(locate_pi(0.0, 14.5 * PI, 2).unwrap()), vec![0.0, 10.0]);
        // A span of less than π/4 has no two multiples: decimal ticks instead.
        assert_eq!(locate_pi(0.1, 0.7, 5), None);
        // Past 40π, round numbers.
        assert_eq!(locate_pi(0.0, 130.0, 9), None);
        assert!(locate_pi(0.0, 125.0, 9).is_some());
        let labels = format_pi(&locate_pi(-2.4, 2.4, 8).unwrap()).labels;
        assert_eq!(
            labels,
            [
                "\u{2212}3π/4",
                "\u{2212}π/2",
                "\u{2212}π/4",
                "0",
                "π/4",
                "π/2",
                "3π/4"
            ]
        );
    }
}
