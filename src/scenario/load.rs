//! Reading a scenario file: size and UTF-8 limits, TOML and serde errors turned into one
//! line naming the field, and the set-aside retry loop that reports every independent
//! problem of a file rather than the first.

use std::path::Path;

use super::fields::Checker;
use super::hints::{
    JOINT_FIELDS, degrees_hint, joint_fields_at_top, layout_hint, location, with_suggestion,
};
use super::raw::RawScenario;
use super::{MAX_FILE_BYTES, Scenario, ScenarioError};

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let fail = |message: String| ScenarioError {
            file: path.to_path_buf(),
            field: String::new(),
            message,
        };
        let metadata = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?;
        if metadata.is_dir() {
            return Err(fail("is a folder, not a scenario file".into()));
        }
        if metadata.len() > MAX_FILE_BYTES {
            return Err(fail(format!(
                "is {} bytes, more than the {MAX_FILE_BYTES} a scenario file may have",
                metadata.len()
            )));
        }
        let bytes = std::fs::read(path).map_err(|e| fail(format!("cannot read: {e}")))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            fail(format!(
                "is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ))
        })?;
        Self::parse(&text, path)
    }

    /// [`load`](Self::load), reporting every independent problem of the file (up to
    /// [`MAX_PROBLEMS`]) rather than the first: after each one, the field it names is taken
    /// out and the file checked again, until it loads or a problem would only follow from
    /// an earlier one (a required field taken out, a problem with no field).
    pub fn load_all(path: &Path) -> Result<Self, Vec<ScenarioError>> {
        let first = match Self::load(path) {
            Ok(scenario) => return Ok(scenario),
            Err(error) => error,
        };
        // Only a file that reads as TOML can be taken apart.
        let Some(mut value) = std::fs::read_to_string(path)
            .ok()
            .and_then(|text| text.parse::<toml::Table>().ok())
        else {
            return Err(vec![first]);
        };
        let mut problems = vec![first];
        while problems.len() <= MAX_PROBLEMS {
            let Some(problem) = problems.last() else {
                break;
            };
            let last = problem.field.clone();
            if last.is_empty() || !set_aside(&mut value, &last, &problem.message) {
                break;
            }
            let Ok(text) = toml::to_string(&value) else {
                break;
            };
            match Self::parse(&text, path) {
                Ok(_) => break,
                Err(error) => {
                    let follows = error.field.is_empty()
                        || error.field.starts_with("line ")
                        || error.field == last
                        || error.message == "is required but missing";
                    if follows {
                        break;
                    }
                    problems.push(error);
                }
            }
        }
        Err(problems)
    }

    /// Checks the TOML `text` of a scenario; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ScenarioError> {
        let error = |field: String, message: String| ScenarioError {
            file: path.to_path_buf(),
            field,
            message,
        };
        let deserializer = toml::Deserializer::parse(text).map_err(|e| {
            let hint = degrees_hint(text, e.span());
            error(location(text, e.span()), e.message().to_string() + &hint)
        })?;
        let raw: RawScenario = serde_path_to_error::deserialize(deserializer).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            let message = inner.message();
            if let Some(name) = message
                .strip_prefix("missing field `")
                .and_then(|rest| rest.strip_suffix('`'))
            {
                let field = if path == "." {
                    name.to_string()
                } else {
                    format!("{path}.{name}")
                };
                return error(field, "is required but missing".into());
            }
            let top_unknown = message
                .strip_prefix("unknown field `")
                .and_then(|rest| rest.split_once('`'))
                .filter(|(name, _)| (path == "." || path == *name) && JOINT_FIELDS.contains(name));
            if top_unknown.is_some()
                && let Some((fields, message)) = joint_fields_at_top(text)
            {
                return error(fields, message);
            }
            let field = if path == "." {
                location(text, inner.span())
            } else {
                path
            };
            let hint = layout_hint(&field, message);
            error(field, with_suggestion(message) + &hint)
        })?;
        let mut scenario = Checker {
            path,
            errors: error,
            notes: Default::default(),
        }
        .scenario(raw)?;
        scenario.text = text.to_string();
        Ok(scenario)
    }
}

/// The most problems of one file `load_all` reports.
pub const MAX_PROBLEMS: usize = 50;

/// Takes the problem at `path` out of `table` so that the rest can be checked: a misspelt
/// key with a suggestion is renamed to it, a bad number becomes 1, an output's bad `file`
/// a valid name, anything else is removed. Whether anything changed.
fn set_aside(table: &mut toml::Table, path: &str, message: &str) -> bool {
    let Some((parent, key)) = field_parent(table, path) else {
        return false;
    };
    if let Some(suggested) = message
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split_once("did you mean `"))
        .and_then(|(_, rest)| rest.split_once('`'))
        .map(|(name, _)| name.to_string())
    {
        if let Some(value) = parent.remove(&key) {
            parent.insert(suggested, value);
            return true;
        }
        return false;
    }
    match parent.get(&key) {
        Some(toml::Value::Integer(_) | toml::Value::Float(_)) => {
            parent.insert(key, toml::Value::Float(1.0));
            true
        }
        Some(_) if key == "file" => {
            let extension = match parent.get("kind").and_then(|k| k.as_str()) {
                Some("animation") => "gif",
                _ => "png",
            };
            let name = format!("set-aside-{}.{extension}", path.len());
            parent.insert(key, toml::Value::String(name));
            true
        }
        Some(_) => parent.remove(&key).is_some(),
        None => false,
    }
}

/// The table holding the field at `path` ("joints[0].torque", "outputs[1].theta[0]") and
/// the field's key.
fn field_parent<'t>(
    table: &'t mut toml::Table,
    path: &str,
) -> Option<(&'t mut toml::Table, String)> {
    let mut segments: Vec<(String, Option<usize>)> = Vec::new();
    for part in path.split('.') {
        let (key, index) = match part.split_once('[') {
            Some((key, rest)) => (key, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (part, None),
        };
        if key.is_empty() {
            return None;
        }
        segments.push((key.to_string(), index));
    }
    let ((last_key, _), parents) = segments.split_last()?;
    let mut current: &mut toml::Table = table;
    for (key, index) in parents {
        let value = current.get_mut(key)?;
        let value = match (value, index) {
            (toml::Value::Array(items), Some(i)) => items.get_mut(*i)?,
            (value, None) => value,
            _ => return None,
        };
        let toml::Value::Table(inner) = value else {
            return None;
        };
        current = inner;
    }
    Some((current, last_key.clone()))
}
