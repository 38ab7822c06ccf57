//! `kind = "frame"`: one still of the arm at time `t`.

use super::{Context, FieldError, OutputKind, RawOutput, number};

/// Checks the fields of a frame.
pub(super) fn check(
    raw: &RawOutput,
    context: &Context,
    field: &dyn Fn(&str) -> String,
) -> Result<OutputKind, FieldError> {
    let fail = |name: &str, message: String| Err((field(name), message));
    let t = match &raw.t {
        None => 0.0,
        Some(value) => match number(value) {
            Some(t) => t,
            None => {
                return fail(
                    "t",
                    format!("must be a time in s (got a {})", value.type_str()),
                );
            }
        },
    };
    if !(t.is_finite() && (0.0..=context.end_time).contains(&t)) {
        return fail(
            "t",
            format!(
                "must be within the run, 0 to {} s (got {t})",
                context.end_time
            ),
        );
    }
    Ok(OutputKind::Frame { t })
}
