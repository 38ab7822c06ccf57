//! Plain numbers that read like a slip of units, said as warnings: `angle = 90` meant as
//! degrees is a valid scenario that starts from 90 rad, so the run goes on, and one line
//! says what the number means and how to write the other reading (`"90*deg"`). A formula
//! (`"90*deg"`, `"3*pi"`) says its unit and never warns.

use std::cell::RefCell;
use std::f64::consts::TAU;
use std::fmt;
use std::path::PathBuf;

use crate::message::one_line;

use super::constant::Constant;

/// Largest plain angle read as radians without a warning: one turn, 2π rad.
pub const MAX_PLAIN_ANGLE: f64 = TAU;
/// Largest plain angular velocity read as rad/s without a warning (about 955 rpm).
pub const MAX_PLAIN_RATE: f64 = 100.0;
/// Largest plain end of a view's angle range (a phase plane's or basin map's `theta`) read
/// as radians without a warning: eight turns, since the view of an arm that spins over the
/// top spans several (`theta = [-2, 30]`), where a degree range reads 90, 180 or 360.
pub const MAX_PLAIN_VIEW_ANGLE: f64 = 8.0 * TAU;

/// A valid scenario's number that is likely not what was meant.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioWarning {
    /// The scenario file.
    pub file: PathBuf,
    /// The field, such as `joints[0].angle`.
    pub field: String,
    /// What follows the field: `= 90 rad (5157°); write "90*deg" if you meant degrees`.
    pub message: String,
}

impl fmt::Display for ScenarioWarning {
    /// One line: `x.toml: joints[0].angle = 90 rad (5157°); write "90*deg" if …`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {} {}",
            one_line(&self.file.display().to_string()),
            crate::message::brief(&self.field),
            crate::message::brief(&self.message)
        )
    }
}

/// What a plain number stands for, and so how large it may be before it reads as a slip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Quantity {
    /// An angle, rad.
    Angle,
    /// An angular velocity, rad/s.
    Rate,
    /// An end of a view's angle range, rad.
    ViewAngle,
}

/// The warning's text for plain number `value` standing for `quantity`, or `None` when
/// it is within the quantity's bound.
pub(super) fn unit_slip(quantity: Quantity, value: f64) -> Option<String> {
    let (bound, unit, degrees, meant) = match quantity {
        Quantity::Angle => (MAX_PLAIN_ANGLE, "rad", "°", "degrees"),
        Quantity::ViewAngle => (MAX_PLAIN_VIEW_ANGLE, "rad", "°", "degrees"),
        Quantity::Rate => (MAX_PLAIN_RATE, "rad/s", "°/s", "degrees per second"),
    };
    if !value.is_finite() || value.abs() <= bound {
        return None;
    }
    Some(format!(
        "= {value} {unit} ({:.0}{degrees}); write \"{value}*deg\" if you meant {meant}",
        value.to_degrees()
    ))
}

/// The warnings noted while a scenario is checked, field by field, in the order met.
#[derive(Default)]
pub(super) struct Notes(RefCell<Vec<(String, String)>>);

impl Notes {
    /// Notes `field` if its plain number `value` is a likely slip for `quantity`.
    pub(super) fn number(&self, field: &str, quantity: Quantity, value: f64) {
        if let Some(message) = unit_slip(quantity, value) {
            self.0.borrow_mut().push((field.to_string(), message));
        }
    }

    /// [`number`](Self::number) for a field that may also be a formula (never noted).
    pub(super) fn constant(&self, field: &str, quantity: Quantity, value: Option<&Constant>) {
        if let Some(Constant::Number(x)) = value {
            self.number(field, quantity, *x);
        }
    }

    /// [`number`](Self::number) for a field read as a TOML value (a number or a formula).
    pub(super) fn value(&self, field: &str, quantity: Quantity, value: Option<&toml::Value>) {
        match value {
            Some(toml::Value::Integer(i)) => self.number(field, quantity, *i as f64),
            Some(toml::Value::Float(x)) => self.number(field, quantity, *x),
            _ => {}
        }
    }

    /// The warnings noted, for `file`, in the order a file lists its tables: joints, then
    /// variants, then outputs, each by its index (within one, in the order checked).
    pub(super) fn warnings(&self, file: &std::path::Path) -> Vec<ScenarioWarning> {
        let mut noted = self.0.borrow().clone();
        noted.sort_by_key(|(field, _)| table_order(field));
        noted
            .iter()
            .map(|(field, message)| ScenarioWarning {
                file: file.to_path_buf(),
                field: field.clone(),
                message: message.clone(),
            })
            .collect()
    }
}

/// Where the table of `field` ("joints[2].angle") comes in a file: its list's place among
/// joints, variants and outputs, then its index.
fn table_order(field: &str) -> (usize, usize) {
    let (list, rest) = field.split_once('[').unwrap_or((field, ""));
    let index = rest
        .split_once(']')
        .and_then(|(index, _)| index.parse().ok())
        .unwrap_or(0);
    let list = ["joints", "variants", "outputs"]
        .iter()
        .position(|name| *name == list)
        .unwrap_or(3);
    (list, index)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_numbers_past_the_bound_warn() {
        assert_eq!(
            unit_slip(Quantity::Angle, 90.0).as_deref(),
            Some("= 90 rad (5157°); write \"90*deg\" if you meant degrees")
        );
        assert_eq!(
            unit_slip(Quantity::Angle, -180.0).as_deref(),
            Some("= -180 rad (-10313°); write \"-180*deg\" if you meant degrees")
        );
        assert_eq!(
            unit_slip(Quantity::Rate, 360.0).as_deref(),
            Some("= 360 rad/s (20626°/s); write \"360*deg\" if you meant degrees per second")
        );
        assert_eq!(unit_slip(Quantity::Angle, TAU), None);
        assert_eq!(unit_slip(Quantity::Angle, -TAU), None);
        assert!(unit_slip(Quantity::Angle, 6.3).is_some());
        assert_eq!(unit_slip(Quantity::Rate, 100.0), None);
        assert!(unit_slip(Quantity::Rate, -100.5).is_some());
        assert_eq!(unit_slip(Quantity::ViewAngle, 30.0), None);
        assert!(unit_slip(Quantity::ViewAngle, 90.0).is_some());
    }

    #[test]
    fn formulas_are_never_noted() {
        let notes = Notes::default();
        notes.constant(
            "a",
            Quantity::Angle,
            Some(&Constant::Formula("90*deg".into())),
        );
        notes.value(
            "b",
            Quantity::Angle,
            Some(&toml::Value::String("3*pi".into())),
        );
        notes.value("c", Quantity::Angle, Some(&toml::Value::Integer(90)));
        let warnings = notes.warnings(std::path::Path::new("x.toml"));
        assert_eq!(warnings.len(), 1);
        assert_eq!(
            warnings[0].to_string(),
            "x.toml: c = 90 rad (5157°); write \"90*deg\" if you meant degrees"
        );
    }
}
