//! Hints and suggestions for the slips people make in scenario files: the closest
//! expected name for a misspelt one, and the TOML layout mistakes behind a confusing error.

/// The top-level fields of a scenario file.
pub(super) const TOP_LEVEL: [&str; 10] = [
    "title", "model", "gravity", "duration", "fps", "solver", "joints", "outputs", "compare",
    "variants",
];

/// A hint for the TOML layout slips people make: a top-level field written after a
/// `[[joints]]` header (TOML reads it as part of that joint), or `[outputs]` with single
/// brackets (one table where a list of tables is wanted).
pub(super) fn layout_hint(field: &str, message: &str) -> String {
    if let Some(name) = message
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split_once('`'))
        .map(|(name, _)| name)
    {
        let table = field.split('.').next().unwrap_or_default();
        let in_array = ["joints[", "outputs[", "variants["]
            .iter()
            .any(|prefix| table.starts_with(prefix));
        if in_array
            && TOP_LEVEL.contains(&name)
            && !field.contains(".motor")
            && !field.contains(".controller")
        {
            let header = table.split('[').next().unwrap_or_default();
            return format!(
                "; `{name}` belongs at the top of the file, before the first [[{header}]] \
                 (after it, TOML reads it as part of {table})"
            );
        }
    }
    for list in ["joints", "outputs", "variants"] {
        if field == list && message.contains("expected a sequence") {
            return format!("; write [[{list}]] with double brackets, one table per entry");
        }
    }
    String::new()
}

/// serde's "unknown field `mas`, expected one of `length`, `mass`, …" (or "unknown
/// variant"), with the closest expected name suggested when one is near.
pub(super) fn with_suggestion(message: &str) -> String {
    let Some((head, expected)) = message.split_once(", expected ") else {
        return message.to_string();
    };
    let unknown = head
        .strip_prefix("unknown field `")
        .or_else(|| head.strip_prefix("unknown variant `"))
        .and_then(|rest| rest.strip_suffix('`'));
    let Some(unknown) = unknown else {
        return message.to_string();
    };
    let candidates = expected.split('`').skip(1).step_by(2);
    let best = candidates
        .map(|candidate| {
            (
                crate::message::edit_distance(&unknown.to_lowercase(), candidate),
                candidate,
            )
        })
        .min_by_key(|(distance, _)| *distance);
    match best {
        Some((distance, candidate)) if distance <= 2.max(unknown.len() / 3) => {
            format!("{message}; did you mean `{candidate}`?")
        }
        _ => message.to_string(),
    }
}

/// `line L, column C` of a byte span in `text`, or empty when there is none.
pub(super) fn location(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    let Some(span) = span else {
        return String::new();
    };
    let before = &text[..span.start.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("line {line}, column {column}")
}

/// The fields of a `[[joints]]` table (`raw::RawJoint`'s, in its order).
pub(super) const JOINT_FIELDS: [&str; 17] = [
    "length",
    "mass",
    "link_mass",
    "com",
    "inertia",
    "friction",
    "damping",
    "torque",
    "angle",
    "velocity",
    "coulomb",
    "breakaway",
    "stribeck_velocity",
    "drag",
    "stick_velocity",
    "motor",
    "controller",
];

/// For a file with joint fields at its top level (`length = 1` before any `[[joints]]`, or
/// with none): those fields, in the order a joint lists them, and what to do; `None` when
/// the file has none or does not read as TOML.
pub(super) fn joint_fields_at_top(text: &str) -> Option<(String, String)> {
    let table: toml::Table = text.parse().ok()?;
    let misplaced: Vec<&str> = JOINT_FIELDS
        .iter()
        .copied()
        .filter(|name| table.contains_key(*name))
        .collect();
    if misplaced.is_empty() {
        return None;
    }
    let (what, belong, them, top) = if misplaced.len() == 1 {
        ("a joint field", "it belongs", "it", "a top-level field")
    } else {
        ("joint fields", "these belong", "them", "top-level fields")
    };
    let fix = if table.contains_key("joints") {
        format!(
            "move {them} below a [[joints]] header (above the first one, TOML reads {them} as \
             {top})"
        )
    } else {
        format!("write [[joints]] on a line above {them}, one such table per joint")
    };
    Some((
        misplaced.join(", "),
        format!("{what} at the top level; {belong} in a [[joints]] table: {fix}"),
    ))
}

/// For a TOML error on a line such as `angle = 90°` or `theta = [-90°, 90°]` (degrees that
/// TOML cannot read as a value): how to write it (`; write angle = "90*deg" for degrees`),
/// or empty.
pub(super) fn degrees_hint(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    let Some(span) = span else {
        return String::new();
    };
    let at = span.start.min(text.len());
    let Some(start) = text
        .get(..at)
        .map(|before| before.rfind('\n').map_or(0, |i| i + 1))
    else {
        return String::new();
    };
    let line = text[start..].lines().next().unwrap_or_default();
    let Some((key, value)) = line.split_once('=') else {
        return String::new();
    };
    let (key, value) = (
        key.trim(),
        value.split('#').next().unwrap_or_default().trim(),
    );
    // A number with a degree sign or word after it, as the formula to write; a plain
    // number as it is.
    let item = |item: &str| -> Option<(String, bool)> {
        let item = item.trim();
        let number = ["degrees", "degree", "degs", "deg", "°"]
            .iter()
            .find_map(|suffix| item.strip_suffix(suffix));
        match number {
            Some(number) => {
                let number = number.trim();
                number.parse::<f64>().ok()?;
                Some((format!("\"{number}*deg\""), true))
            }
            None => {
                item.parse::<f64>().ok()?;
                Some((item.to_string(), false))
            }
        }
    };
    let written = match value.strip_prefix('[').and_then(|v| v.strip_suffix(']')) {
        Some(inner) => inner
            .split(',')
            .map(item)
            .collect::<Option<Vec<_>>>()
            .filter(|items| items.iter().any(|(_, degrees)| *degrees))
            .map(|items| {
                let items: Vec<String> = items.into_iter().map(|(text, _)| text).collect();
                format!("[{}]", items.join(", "))
            }),
        None => item(value)
            .filter(|(_, degrees)| *degrees)
            .map(|(text, _)| text),
    };
    match written {
        Some(written) if !key.is_empty() => format!("; write {key} = {written} for degrees"),
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_fields_are_those_a_joints_table_takes() {
        let text = "duration = 1\n[[joints]]\nlength = 1\nmass = 1\nzzz = 1\n";
        let message = super::super::Scenario::parse(text, std::path::Path::new("x.toml"))
            .unwrap_err()
            .message;
        let expected: Vec<&str> = message
            .split_once("expected one of ")
            .unwrap()
            .1
            .split('`')
            .skip(1)
            .step_by(2)
            .collect();
        assert_eq!(expected, JOINT_FIELDS);
    }

    #[test]
    fn degrees_toml_cannot_read_get_the_formula_to_write() {
        let hint = |line: &str| degrees_hint(line, Some(0..1));
        assert_eq!(
            hint("angle = 90°"),
            "; write angle = \"90*deg\" for degrees"
        );
        assert_eq!(
            hint("angle = -45 deg # start"),
            "; write angle = \"-45*deg\" for degrees"
        );
        assert_eq!(
            hint("theta = [-180°, 3.5]"),
            "; write theta = [\"-180*deg\", 3.5] for degrees"
        );
        assert_eq!(hint("angle = ninety"), "");
        assert_eq!(hint("theta = [1, 2"), "");
        assert_eq!(hint("[[joints"), "");
    }
}
