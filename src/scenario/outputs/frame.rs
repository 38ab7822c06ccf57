//! `kind = "frame"`: one still of the arm at time `t`.

use super::kind::{Kind, STILL_FORMATS};
use super::{Context, FieldError, OutputKind, RawOutput, number};

/// A `frame` output: the arm at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The time, s.
    pub t: f64,
    /// Whether the controllers' target pose is drawn faint.
    pub show_target: bool,
}

/// `kind = "frame"`.
pub(super) const KIND: Kind = Kind {
    name: "frame",
    fields: &["show_target", "t", "angle_unit", "caption"],
    formats: STILL_FORMATS,
    check: |raw, context, field, _| check(raw, context, field),
};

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
    let show_target = check_show_target(raw, context, field)?;
    Ok(OutputKind::Frame(Frame { t, show_target }))
}

/// `show_target` of an animation or frame: only where some joint has a controller, whose
/// target there is to show.
pub(super) fn check_show_target(
    raw: &RawOutput,
    context: &Context,
    field: &dyn Fn(&str) -> String,
) -> Result<bool, FieldError> {
    let show = raw.show_target.unwrap_or(false);
    if show && !context.controllers {
        return Err((
            field("show_target"),
            "no joint has a controller, so there is no target to show".into(),
        ));
    }
    Ok(show)
}
