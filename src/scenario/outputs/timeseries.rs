//! `kind = "timeseries"`: quantities against time, one panel each.

use serde::Deserialize;

use super::kind::{Kind, STILL_FORMATS};
use super::{Context, FieldError, OutputKind, RawOutput, check_joint, number};

/// A `timeseries` output: quantities against time, one panel each.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub panels: Vec<Panel>,
    /// The joints drawn (0-based, in the order given); all when empty.
    pub joints: Vec<usize>,
    /// The stretch of time shown, s; the whole run when `None`.
    pub span: Option<(f64, f64)>,
}

/// One panel of a time series: a quantity per joint (or of the whole arm) against t.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Panel {
    /// θᵢ, rad.
    Angle,
    /// θᵢ', rad/s.
    Velocity,
    /// Kinetic plus potential energy, J.
    Energy,
    /// Actuator torque (formula, motor and controller), N·m.
    Torque,
    /// Friction torque besides the viscous term, N·m.
    Friction,
    /// Motor current, A.
    Current,
    /// Motor voltage, V.
    Voltage,
}

impl Panel {
    /// The panels of a time series that does not say.
    pub(crate) const DEFAULT: [Panel; 3] = [Panel::Angle, Panel::Velocity, Panel::Energy];

    /// Whether the panel shows what a joint's drive does (not the state).
    pub(crate) fn is_signal(self) -> bool {
        !matches!(self, Panel::Angle | Panel::Velocity | Panel::Energy)
    }
}

/// The quantities a time series' `panels` names, each checked as serde would (with the
/// closest name suggested for a misspelt one).
fn quantities(
    value: &toml::Value,
    field: &dyn Fn(&str) -> String,
) -> Result<Vec<Panel>, FieldError> {
    let Some(list) = value.as_array() else {
        return Err((
            field("panels"),
            format!("must be a list of quantities such as [\"angle\", \"velocity\"] (got {value})"),
        ));
    };
    list.iter()
        .enumerate()
        .map(|(k, item)| {
            Panel::deserialize(item.clone()).map_err(|e| {
                (
                    field(&format!("panels[{k}]")),
                    crate::scenario::hints::with_suggestion(e.message()),
                )
            })
        })
        .collect()
}

/// The most panels one time series draws.
pub(crate) const MAX_PANELS: usize = 7;

/// `kind = "timeseries"`.
pub(super) const KIND: Kind = Kind {
    name: "timeseries",
    fields: &[
        "t",
        "joints",
        "angle_unit",
        "angle_ticks",
        "panels",
        "legend",
    ],
    formats: STILL_FORMATS,
    check: |raw, context, field, _| check(raw, context, field),
};

/// Checks the fields of a time series.
pub(super) fn check(
    raw: &RawOutput,
    context: &Context,
    field: &dyn Fn(&str) -> String,
) -> Result<OutputKind, FieldError> {
    let fail = |name: &str, message: String| Err((field(name), message));
    let panels = match &raw.panels {
        None => Panel::DEFAULT.to_vec(),
        Some(value) => quantities(value, field)?,
    };
    if panels.is_empty() || panels.len() > MAX_PANELS {
        return fail(
            "panels",
            format!("must list 1 to {MAX_PANELS} panels (got {})", panels.len()),
        );
    }
    for (k, panel) in panels.iter().enumerate() {
        if panels[..k].contains(panel) {
            return fail(
                &format!("panels[{k}]"),
                format!("{panel:?} is listed twice").to_lowercase(),
            );
        }
        if matches!(panel, Panel::Current | Panel::Voltage) && !context.motors {
            return fail(
                &format!("panels[{k}]"),
                format!("{panel:?} needs a joint with a [joints.motor]").to_lowercase(),
            );
        }
    }
    let joints = match &raw.joints {
        None => Vec::new(),
        Some(list) => {
            if list.is_empty() {
                return fail("joints", "must list at least one joint".into());
            }
            let mut checked = Vec::with_capacity(list.len());
            for (k, &joint) in list.iter().enumerate() {
                check_joint(joint, context.joints)
                    .map_err(|m| (field(&format!("joints[{k}]")), m))?;
                checked.push(joint as usize - 1);
            }
            checked
        }
    };
    let span = match &raw.t {
        None => None,
        Some(value) => {
            let ends = value
                .as_array()
                .filter(|a| a.len() == 2)
                .and_then(|a| Some((number(&a[0])?, number(&a[1])?)));
            match ends {
                Some((from, to)) if from < to && from >= 0.0 && to <= context.end_time + 1e-9 => {
                    Some((from, to))
                }
                _ => {
                    return fail(
                        "t",
                        format!(
                            "must be [from, to] within the run, 0 to {} s, from < to (got {value})",
                            context.end_time
                        ),
                    );
                }
            }
        }
    };
    Ok(OutputKind::TimeSeries(Series {
        panels,
        joints,
        span,
    }))
}
