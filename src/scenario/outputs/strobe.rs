//! `kind = "strobe"`: one still of the arm at many instants, a multiple exposure.

use super::kind::{Kind, STILL_FORMATS};
use super::{Context, FieldError, OutputKind, RawOutput, number};

/// Most poses one strobe draws.
pub(crate) const MAX_POSES: usize = 200;

/// How the poses show their time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shading {
    /// Older poses lighter, the newest in the arm's full colour (`fade = true`, the default).
    Fade,
    /// Each pose coloured by its time on viridis, with a colour bar in s (`color = "time"`).
    Time,
    /// Every pose in the arm's colour (`fade = false`).
    Plain,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Strobe {
    /// The instants drawn, s, increasing, within `window`; at least one.
    pub times: Vec<f64>,
    /// The stretch of time whose tip path is drawn, s: `t = [from, to]`, default the run.
    pub window: (f64, f64),
    pub shading: Shading,
}

/// `kind = "strobe"`.
pub(super) const KIND: Kind = Kind {
    name: "strobe",
    fields: &["every", "times", "fade", "color", "t", "caption"],
    formats: STILL_FORMATS,
    check: |raw, context, field, _| check(raw, context, field),
};

/// Checks the fields of a strobe.
pub(super) fn check(
    raw: &RawOutput,
    context: &Context,
    field: &dyn Fn(&str) -> String,
) -> Result<OutputKind, FieldError> {
    let fail = |name: &str, message: String| Err((field(name), message));
    let end = context.end_time;
    let window = match &raw.t {
        None => (0.0, end),
        Some(value) => {
            let ends = value
                .as_array()
                .filter(|a| a.len() == 2)
                .and_then(|a| Some((number(&a[0])?, number(&a[1])?)));
            match ends {
                Some((from, to)) if from < to && from >= 0.0 && to <= end + 1e-9 => {
                    (from, to.min(end))
                }
                _ => {
                    return fail(
                        "t",
                        format!(
                            "must be [from, to] within the run, 0 to {end} s, from < to (got {value})"
                        ),
                    );
                }
            }
        }
    };
    if window.0 >= window.1 {
        return fail(
            "t",
            format!("the run is {end} s long: a strobe needs a window of time"),
        );
    }
    let times = match (&raw.every, &raw.times) {
        (Some(_), Some(_)) => {
            return fail("times", "give every or times, not both".into());
        }
        (Some(value), None) => {
            let every = match number(value) {
                Some(every) if every.is_finite() && every > 0.0 => every,
                _ => {
                    return fail(
                        "every",
                        format!("must be a time step in s, > 0 (got {value})"),
                    );
                }
            };
            let count = ((window.1 - window.0) / every * (1.0 + 1e-12)).floor();
            if count + 1.0 > MAX_POSES as f64 {
                return fail(
                    "every",
                    format!(
                        "gives {} poses in {} s; at most {MAX_POSES}: set every >= {}",
                        count + 1.0,
                        window.1 - window.0,
                        crate::numbers::significant((window.1 - window.0) / (MAX_POSES - 1) as f64)
                    ),
                );
            }
            (0..=count as usize)
                .map(|k| (window.0 + k as f64 * every).min(window.1))
                .collect::<Vec<f64>>()
        }
        (None, Some(times)) => {
            if times.is_empty() {
                return fail("times", "must list at least one time, s".into());
            }
            if times.len() > MAX_POSES {
                return fail(
                    "times",
                    format!("has {} poses; at most {MAX_POSES}", times.len()),
                );
            }
            let mut sorted = times.clone();
            if let Some(bad) = sorted
                .iter()
                .find(|t| !(t.is_finite() && (0.0..=end + 1e-9).contains(*t)))
            {
                return fail(
                    "times",
                    format!("must be times within the run, 0 to {end} s (got {bad})"),
                );
            }
            // Listed as the README asks, rising and each once: a list out of order or with a
            // repeat is a slip (strobe.times = [1.0, 0.5, 0.5] was sorted and thinned
            // silently).
            if let Some(k) = (1..times.len()).find(|&k| times[k] <= times[k - 1]) {
                return fail(
                    &format!("times[{k}]"),
                    format!(
                        "must be later than the time before it (got {} after {}); list times rising, each once",
                        times[k],
                        times[k - 1]
                    ),
                );
            }
            sorted.retain(|t| (window.0..=window.1 + 1e-9).contains(t));
            if sorted.is_empty() {
                return fail(
                    "t",
                    format!(
                        "holds none of times: the window is {} to {} s",
                        window.0, window.1
                    ),
                );
            }
            sorted.into_iter().map(|t| t.min(end)).collect()
        }
        (None, None) => (0..=20)
            .map(|k| window.0 + f64::from(k) * (window.1 - window.0) / 20.0)
            .collect(),
    };
    let shading = match (raw.fade, raw.color.as_deref()) {
        (Some(true), Some("time")) => {
            return fail(
                "fade",
                "color = \"time\" already shows each pose's time; leave out fade".into(),
            );
        }
        (_, Some("time")) => Shading::Time,
        (Some(false), Some("arm") | None) => Shading::Plain,
        (_, Some("arm") | None) => Shading::Fade,
        (_, Some(other)) => {
            return fail(
                "color",
                format!(
                    "must be \"time\" or \"arm\" (got \"{}\")",
                    other.escape_debug()
                ),
            );
        }
    };
    Ok(OutputKind::Strobe(Strobe {
        times,
        window,
        shading,
    }))
}
