//! Two JSON files (a scenario's `summary.json`) compared by value: both trees walked
//! together, each number that moved by more than a relative tolerance, each other value
//! that changed, and each key or element one side has and the other has not, named by its
//! path (`joints[0].final_angle`).

use serde::Serialize;
use serde_json::Value;

/// One value that differs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValueChange {
    /// Where, as `energy.final` or `joints[1].rotation.period`; empty for the whole file.
    pub path: String,
    /// The baseline's value (none: the new file added it).
    pub old: Option<Value>,
    /// The new value (none: the new file removed it).
    pub new: Option<Value>,
    /// |new − old| / max(|old|, |new|), for two numbers.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative: Option<f64>,
}

impl ValueChange {
    /// `path: old → new`, `path: added new` or `path: removed (was old)`, values as JSON
    /// writes them, with the relative change of numbers.
    pub fn line(&self) -> String {
        let path = if self.path.is_empty() {
            "(whole file)"
        } else {
            &self.path
        };
        let show = |v: &Value| crate::message::one_line(&v.to_string()).to_string();
        match (&self.old, &self.new) {
            (Some(old), Some(new)) => {
                let change = self.change().map(|c| format!(" ({c})")).unwrap_or_default();
                format!("{path}: {} → {}{change}", show(old), show(new))
            }
            (None, Some(new)) => format!("{path}: added {}", show(new)),
            (Some(old), None) => format!("{path}: removed (was {})", show(old)),
            (None, None) => path.to_string(),
        }
    }
}

impl ValueChange {
    /// How a number moved, for people: the signed change and its share of the baseline,
    /// `+0.1486, +947 %`, `-0.0100, -1.25 %`; `+0.16, from 0` when the baseline is 0, and
    /// `sign flips` when the two have opposite signs. (The tolerance is judged on the
    /// symmetric [`ValueChange::relative`] instead.)
    pub fn change(&self) -> Option<String> {
        let (x, y) = (self.old.as_ref()?.as_f64()?, self.new.as_ref()?.as_f64()?);
        self.relative?;
        let signed = |v: f64| {
            let text = crate::publish::html::number(v.abs()).replace('\u{2212}', "-");
            format!("{}{text}", if v < 0.0 { "-" } else { "+" })
        };
        let d = y - x;
        Some(if x == 0.0 {
            format!("{}, from 0", signed(d))
        } else {
            let share = format!("{} %", signed(100.0 * d / x.abs()));
            if x.signum() != y.signum() && y != 0.0 {
                format!("{}, {share}, sign flips", signed(d))
            } else {
                format!("{}, {share}", signed(d))
            }
        })
    }
}

/// Every value of `old` and `new` that differs, keys in sorted order (as serde_json holds
/// them), the baseline's keys first: numbers whose relative
/// difference |a − b| / max(|a|, |b|) is more than `tolerance` (0: any difference), any
/// other value that is not equal, keys and array elements on one side only.
pub fn compare(old: &Value, new: &Value, tolerance: f64) -> Vec<ValueChange> {
    let mut changes = Vec::new();
    walk(old, new, String::new(), tolerance, &mut changes);
    changes
}

fn walk(old: &Value, new: &Value, path: String, tolerance: f64, out: &mut Vec<ValueChange>) {
    let join = |key: &str| {
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    };
    match (old, new) {
        (Value::Object(a), Value::Object(b)) => {
            for (key, value) in a {
                match b.get(key) {
                    Some(other) => walk(value, other, join(key), tolerance, out),
                    None => out.push(ValueChange {
                        path: join(key),
                        old: Some(value.clone()),
                        new: None,
                        relative: None,
                    }),
                }
            }
            for (key, value) in b.iter().filter(|(k, _)| !a.contains_key(*k)) {
                out.push(ValueChange {
                    path: join(key),
                    old: None,
                    new: Some(value.clone()),
                    relative: None,
                });
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            for i in 0..a.len().max(b.len()) {
                let at = format!("{path}[{i}]");
                match (a.get(i), b.get(i)) {
                    (Some(x), Some(y)) => walk(x, y, at, tolerance, out),
                    (x, y) => out.push(ValueChange {
                        path: at,
                        old: x.cloned(),
                        new: y.cloned(),
                        relative: None,
                    }),
                }
            }
        }
        (Value::Number(a), Value::Number(b)) => {
            if a == b {
                return;
            }
            let (Some(x), Some(y)) = (a.as_f64(), b.as_f64()) else {
                return out.push(ValueChange {
                    path,
                    old: Some(old.clone()),
                    new: Some(new.clone()),
                    relative: None,
                });
            };
            let scale = x.abs().max(y.abs());
            let relative = if scale == 0.0 {
                0.0
            } else {
                (x - y).abs() / scale
            };
            // Two spellings of one number (1 and 1.0) are equal.
            if x != y && relative > tolerance {
                out.push(ValueChange {
                    path,
                    old: Some(old.clone()),
                    new: Some(new.clone()),
                    relative: Some(relative),
                });
            }
        }
        (a, b) if a == b => {}
        (a, b) => out.push(ValueChange {
            path,
            old: Some(a.clone()),
            new: Some(b.clone()),
            relative: None,
        }),
    }
}

/// Two JSON files, value by value; `None` when either does not read as JSON.
pub(super) fn compare_files(
    bytes: [&[u8]; 2],
    tolerance: f64,
) -> Option<(super::Status, super::Detail)> {
    let read = |bytes: &[u8]| serde_json::from_slice::<serde_json::Value>(bytes).ok();
    let changes = compare(&read(bytes[0])?, &read(bytes[1])?, tolerance);
    if changes.is_empty() {
        let reason = if tolerance == 0.0 {
            "the same values, written differently".into()
        } else {
            "every number within the summary tolerance".into()
        };
        return Some((
            super::Status::WithinTolerance,
            super::Detail::Values {
                reason,
                changes: None,
            },
        ));
    }
    let verb = if changes.len() == 1 {
        "differs"
    } else {
        "differ"
    };
    let reason = format!("{} {verb}", crate::message::count(changes.len(), "value"));
    Some((
        super::Status::Changed,
        super::Detail::Values {
            reason,
            changes: Some(changes),
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_change_is_signed_and_a_share_of_the_baseline() {
        let change = |a: Value, b: Value| compare(&a, &b, 0.0)[0].change().unwrap();
        // The reviewer's case: 0.0157 → 0.1643 is +947 %, not the symmetric 90 %.
        assert_eq!(change(json!(0.0157), json!(0.1643)), "+0.1486, +946.5 %");
        assert_eq!(
            change(json!(0.0028), json!(-0.0080)),
            "-0.01080, -385.7 %, sign flips"
        );
        assert_eq!(change(json!(0.0), json!(0.5)), "+0.5000, from 0");
        assert_eq!(change(json!(-2.0), json!(0.0)), "+2.000, +100.0 %");
    }

    #[test]
    fn each_moved_number_is_named_by_its_path_and_tolerance_is_relative() {
        let old = json!({"end_time": 20.0, "frames": 601, "joints": [
            {"final_angle": -1.0, "rotation": null}, {"final_angle": 2.0}],
            "energy": {"initial": -9.81, "final": -8.0}, "gone": 1});
        let new = json!({"end_time": 20, "frames": 601, "joints": [
            {"final_angle": -1.1, "rotation": {"period": 0.5}}],
            "energy": {"initial": -9.81, "final": -8.0001}, "extra": "x"});
        let lines: Vec<String> = compare(&old, &new, 0.0).iter().map(|c| c.line()).collect();
        assert_eq!(
            lines,
            [
                "energy.final: -8.0 → -8.0001 (-1.000e-4, -0.001250 %)",
                "gone: removed (was 1)",
                "joints[0].final_angle: -1.0 → -1.1 (-0.1000, -10.00 %)",
                "joints[0].rotation: null → {\"period\":0.5}",
                "joints[1]: removed (was {\"final_angle\":2.0})",
                "extra: added \"x\"",
            ]
        );
        // 1.25e-5 relative is within 1e-4; 0.0909 is not; non-numbers always count.
        let paths: Vec<String> = compare(&old, &new, 1e-4)
            .into_iter()
            .map(|c| c.path)
            .collect();
        assert_eq!(
            paths,
            [
                "gone",
                "joints[0].final_angle",
                "joints[0].rotation",
                "joints[1]",
                "extra"
            ]
        );
        assert!(compare(&old, &old, 0.0).is_empty());
    }
}
