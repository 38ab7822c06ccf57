//! Hints and suggestions for the slips people make in scenario files: the closest
//! expected name for a misspelt one, and the TOML layout mistakes behind a confusing error.

/// The top-level fields of a scenario file.
pub(super) const TOP_LEVEL: [&str; 10] = [
    "title", "model", "gravity", "duration", "fps", "solver", "joints", "outputs", "compare",
    "variants",
];

/// What serde's derived code said went wrong, read once from its message: toml's error
/// carries only a message and a span, so the message is the one record of the failure's
/// kind. Everything that reacts to a kind (hints, suggestions, the set-aside loop) matches
/// on this, never on the text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Failure<'m> {
    /// `missing field `name``.
    MissingField(&'m str),
    /// `unknown field `name`, expected one of `a`, `b``, or with no list.
    UnknownField {
        name: &'m str,
        expected: Vec<&'m str>,
    },
    /// `unknown variant `name`, expected one of `a`, `b``.
    UnknownVariant {
        name: &'m str,
        expected: Vec<&'m str>,
    },
    /// `invalid type: …, expected a sequence`: one value where a list was wanted.
    NotASequence,
    /// Anything else (a value out of its type's range, a custom message).
    Other,
}

impl<'m> Failure<'m> {
    /// The kind of failure serde's `message` reports (`serde::de::Error`'s default texts).
    pub(super) fn read(message: &'m str) -> Self {
        // serde writes "`{name}`, expected {list}", the list as "one of `a`, `b`" or "`a`".
        let unknown = |rest: &'m str| -> (&'m str, Vec<&'m str>) {
            match rest.split_once("`, expected ") {
                Some((name, list)) => (name, list.split('`').skip(1).step_by(2).collect()),
                None => (
                    rest.split_once('`').map_or(rest, |(name, _)| name),
                    Vec::new(),
                ),
            }
        };
        if let Some(name) = message
            .strip_prefix("missing field `")
            .and_then(|rest| rest.strip_suffix('`'))
        {
            return Failure::MissingField(name);
        }
        if let Some((name, expected)) = message.strip_prefix("unknown field `").map(unknown) {
            return Failure::UnknownField { name, expected };
        }
        if let Some((name, expected)) = message.strip_prefix("unknown variant `").map(unknown) {
            return Failure::UnknownVariant { name, expected };
        }
        if message.contains("expected a sequence") {
            return Failure::NotASequence;
        }
        Failure::Other
    }

    /// The expected name for an unknown field's or variant's: the field a common other name
    /// stands for ([`ALIASES`]: `center_of_mass` is `com`), else the closest expected name
    /// when one is near (Levenshtein distance at most 2, or a third of the name's length).
    pub(super) fn suggestion(&self) -> Option<&'m str> {
        let (Failure::UnknownField { name, expected } | Failure::UnknownVariant { name, expected }) =
            self
        else {
            return None;
        };
        let unknown = name.to_lowercase();
        if let Some(field) = ALIASES
            .iter()
            .find(|(_, names)| names.contains(&unknown.as_str()))
            .and_then(|(field, _)| expected.iter().find(|e| *e == field))
        {
            return Some(field);
        }
        let (distance, candidate) = expected
            .iter()
            .map(|candidate| (strsim::levenshtein(&unknown, candidate), *candidate))
            .min_by_key(|(distance, _)| *distance)?;
        (distance <= 2.max(name.len() / 3)).then_some(candidate)
    }
}

/// Other names people give fields, by the field they mean: suggested when the field is one
/// the table takes (a joint's `payload` is its `mass`, the point mass at the far end).
const ALIASES: [(&str, &[&str]); 5] = [
    (
        "com",
        &[
            "center_of_mass",
            "centre_of_mass",
            "centerofmass",
            "centreofmass",
            "cm",
            "cog",
            "center_of_gravity",
            "centre_of_gravity",
        ],
    ),
    ("mass", &["payload", "tip_mass", "end_mass", "point_mass"]),
    ("link_mass", &["rod_mass", "arm_mass", "linkmass"]),
    (
        "inertia",
        &["moment_of_inertia", "rotational_inertia", "link_inertia"],
    ),
    (
        "limits",
        &[
            "limit",
            "lower_limit",
            "upper_limit",
            "min_angle",
            "max_angle",
            "angle_limits",
            "joint_limits",
        ],
    ),
];

/// A hint for the TOML layout slips people make: a top-level field written after a
/// `[[joints]]` header (TOML reads it as part of that joint), or `[outputs]` with single
/// brackets (one table where a list of tables is wanted).
pub(super) fn layout_hint(field: &str, failure: &Failure) -> String {
    match failure {
        Failure::UnknownField { name, .. } => {
            let table = field.split('.').next().unwrap_or_default();
            let in_array = ["joints[", "outputs[", "variants["]
                .iter()
                .any(|prefix| table.starts_with(prefix));
            if in_array
                && TOP_LEVEL.contains(name)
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
        Failure::NotASequence if ["joints", "outputs", "variants"].contains(&field) => {
            return format!("; write [[{field}]] with double brackets, one table per entry");
        }
        _ => {}
    }
    String::new()
}

/// serde's "unknown field `mas`, expected one of `length`, `mass`, …" (or "unknown
/// variant"), with the closest expected name suggested when one is near.
pub(super) fn with_suggestion(message: &str) -> String {
    match Failure::read(message).suggestion() {
        Some(candidate) => format!("{message}; did you mean `{candidate}`?"),
        None => message.to_string(),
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
pub(super) const JOINT_FIELDS: [&str; 20] = [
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
    "limits",
    "restitution",
    "capture_speed",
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
    fn serde_failures_are_read_into_their_kinds() {
        // The texts serde::de::Error's default methods write.
        use serde::de::Error;
        let text = |error: toml::de::Error| error.message().to_string();
        let missing = text(toml::de::Error::missing_field("mass"));
        assert_eq!(Failure::read(&missing), Failure::MissingField("mass"));
        let unknown = text(toml::de::Error::unknown_field("mas", &["length", "mass"]));
        let failure = Failure::read(&unknown);
        assert_eq!(
            failure,
            Failure::UnknownField {
                name: "mas",
                expected: vec!["length", "mass"]
            }
        );
        assert_eq!(failure.suggestion(), Some("mass"));
        let variant = text(toml::de::Error::unknown_variant("rk5", &["rk4"]));
        assert_eq!(Failure::read(&variant).suggestion(), Some("rk4"));
        let none = text(toml::de::Error::unknown_field("zzz", &[]));
        assert_eq!(
            Failure::read(&none),
            Failure::UnknownField {
                name: "zzz",
                expected: vec![]
            }
        );
        let sequence = text(toml::de::Error::invalid_type(
            serde::de::Unexpected::Map,
            &"a sequence",
        ));
        assert_eq!(Failure::read(&sequence), Failure::NotASequence);
    }

    #[test]
    fn other_names_of_joint_fields_are_suggested() {
        use serde::de::Error;
        let suggested = |name: &str| {
            let message = toml::de::Error::unknown_field(name, &JOINT_FIELDS)
                .message()
                .to_string();
            Failure::read(&message).suggestion().map(str::to_string)
        };
        for (name, field) in [
            ("center_of_mass", "com"),
            ("centre_of_mass", "com"),
            ("Center_Of_Mass", "com"),
            ("payload", "mass"),
            ("lower_limit", "limits"),
            ("upper_limit", "limits"),
            ("rod_mass", "link_mass"),
            ("moment_of_inertia", "inertia"),
            ("lenght", "length"),
        ] {
            assert_eq!(suggested(name).as_deref(), Some(field), "{name}");
        }
        // Only for a field the table takes: a top-level `payload` gets no `mass`.
        let message = toml::de::Error::unknown_field("payload", &TOP_LEVEL)
            .message()
            .to_string();
        assert_eq!(Failure::read(&message).suggestion(), None);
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
