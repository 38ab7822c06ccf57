//! Reading a scenario file: size and UTF-8 limits, TOML and serde errors turned into one
//! line naming the field, and the set-aside retry loop that reports every independent
//! problem of a file rather than the first.

use std::path::Path;

use super::fields::Checker;
use super::hints::{
    Failure, JOINT_FIELDS, degrees_hint, joint_fields_at_top, layout_hint, location,
    with_suggestion,
};
use super::raw::RawScenario;
use super::{MAX_FILE_BYTES, Scenario, ScenarioError};

/// A scenario given as `-`: standard input, at most [`MAX_FILE_BYTES`], as UTF-8. Read once
/// per process: `-` given twice (`check - -`) or loaded again reads the same text.
fn read_standard_input() -> Result<String, String> {
    static TEXT: std::sync::OnceLock<Result<String, String>> = std::sync::OnceLock::new();
    TEXT.get_or_init(read_standard_input_once).clone()
}

fn read_standard_input_once() -> Result<String, String> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::io::stdin()
        .lock()
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read standard input: {e}"))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!(
            "is more than the {MAX_FILE_BYTES} bytes a scenario file may have"
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
}

/// The text of scenario file `path` (`-`: standard input): at most [`MAX_FILE_BYTES`], UTF-8.
fn read_text(path: &Path) -> Result<String, ScenarioError> {
    let fail = |message: String| ScenarioError {
        file: path.to_path_buf(),
        field: String::new(),
        message,
    };
    if path.as_os_str() == crate::names::STANDARD_INPUT {
        return read_standard_input().map_err(fail);
    }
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
    String::from_utf8(bytes).map_err(|e| {
        fail(format!(
            "is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// `text` with the `--set` assignments `sets` applied ([`super::set::apply`]); an
/// assignment that does not fit names the file. A text that is not TOML gets its own
/// located error, as without `--set`.
fn with_sets(text: String, sets: &[&str], path: &Path) -> Result<String, ScenarioError> {
    if sets.is_empty() {
        return Ok(text);
    }
    super::set::apply(&text, sets).map_err(|error| {
        if matches!(error.reason, super::set::SetProblem::Unreadable(_))
            && text.parse::<toml::Table>().is_err()
            && let Err(own) = Scenario::parse(&text, path)
        {
            return own;
        }
        ScenarioError {
            file: path.to_path_buf(),
            field: String::new(),
            message: error.to_string(),
        }
    })
}

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        Self::load_with(path, &[])
    }

    /// [`load`](Self::load), with the `--set PATH=VALUE` assignments `sets` applied to the
    /// file's text before it is checked ([`super::set`]): the checked text, kept as
    /// [`Scenario::text`], is the text after them.
    pub fn load_with(path: &Path, sets: &[&str]) -> Result<Self, ScenarioError> {
        let text = with_sets(read_text(path)?, sets, path)?;
        Self::parse(&text, path)
    }

    /// [`load`](Self::load), reporting every independent problem of the file (up to
    /// [`MAX_PROBLEMS`]) rather than the first: after each one, the field it names is taken
    /// out and the file checked again, until it loads or a problem would only follow from
    /// an earlier one (a required field taken out, a problem with no field).
    pub fn load_all(path: &Path) -> Result<Self, Vec<ScenarioError>> {
        Self::load_all_with(path, &[])
    }

    /// [`load_all`](Self::load_all), with the `--set` assignments `sets` applied first, as
    /// [`load_with`](Self::load_with) does.
    pub fn load_all_with(path: &Path, sets: &[&str]) -> Result<Self, Vec<ScenarioError>> {
        let text = read_text(path)
            .and_then(|text| with_sets(text, sets, path))
            .map_err(|error| vec![error])?;
        Self::parse_all(&text, path)
    }

    /// [`parse`](Self::parse), reporting every independent problem as
    /// [`load_all`](Self::load_all) does, in the order of the fields in the file.
    pub fn parse_all(text: &str, path: &Path) -> Result<Self, Vec<ScenarioError>> {
        let mut problem = match Self::parse_problem(text, path) {
            Ok(scenario) => return Ok(scenario),
            Err(problem) => problem,
        };
        let first = problem.error.clone();
        // Only a text that reads as TOML can be taken apart.
        let Ok(mut value) = text.parse::<toml::Table>() else {
            return Err(vec![first]);
        };
        let mut problems = vec![first];
        // The fields a misspelt one was renamed to, and the names written in the file.
        let mut renamed: Vec<(String, String)> = Vec::new();
        // Each pass takes one field out or renames one: a bound on the passes, so that a
        // check that keeps failing cannot loop.
        for _ in 0..4 * MAX_PROBLEMS {
            if problems.len() > MAX_PROBLEMS {
                break;
            }
            let last = problem.error.field.clone();
            let Some(aside) = set_aside(&mut value, &last, &problem.cause) else {
                break;
            };
            if let Some(to) = aside {
                renamed.push((to, last.clone()));
            }
            let Ok(text) = toml::to_string(&value) else {
                break;
            };
            match Self::parse_problem(&text, path) {
                Ok(_) => break,
                Err(next) => {
                    let field = &next.error.field;
                    // A problem of a field only there because a misspelt one was renamed
                    // to it (`lower_limit = -1.0` as `limits`) follows from the misspelling:
                    // taken out without a word, the rest checked.
                    if *field != last && renamed.iter().any(|(to, _)| to == field) {
                        problem = Problem {
                            cause: Cause::Renamed,
                            ..next
                        };
                        continue;
                    }
                    // A check after reading that fails on the field just set aside, or on
                    // the list or table holding it (a figure's `panels` when one panel was
                    // taken out), follows from it too.
                    let follows = matches!(next.cause, Cause::Located | Cause::Missing)
                        || field.is_empty()
                        || holds(field, &last);
                    if follows {
                        break;
                    }
                    problems.push(next.error.clone());
                    problem = next;
                }
            }
        }
        // serde reads a table's fields in the order of their names: the problems in the
        // order of their fields in the file (a renamed field where its misspelling was).
        let places = FieldPlaces::read(text);
        let place = |error: &ScenarioError| {
            let field = renamed
                .iter()
                .find(|(to, _)| *to == error.field)
                .map_or(error.field.as_str(), |(_, from)| from.as_str());
            places.at(field)
        };
        problems.sort_by_key(|error| place(error).unwrap_or(usize::MAX));
        Err(problems)
    }

    /// Checks the TOML `text` of a scenario; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ScenarioError> {
        Self::parse_problem(text, path).map_err(|problem| problem.error)
    }

    /// [`parse`](Self::parse), with what caused the error.
    fn parse_problem(text: &str, path: &Path) -> Result<Self, Problem> {
        let error = |field: String, message: String| ScenarioError {
            file: path.to_path_buf(),
            field,
            message,
        };
        let problem = |field: String, message: String, cause: Cause| Problem {
            error: error(field, message),
            cause,
        };
        // `arm = "robot.urdf"` written out into the joints' tables, checked as they are.
        let expanded = super::urdf::expand(text, path).map_err(|error| Problem {
            error,
            cause: Cause::Value,
        })?;
        let text = expanded.as_deref().unwrap_or(text);
        let deserializer = toml::Deserializer::parse(text).map_err(|e| {
            let hint = degrees_hint(text, e.span());
            let message = e.message().to_string() + &hint;
            problem(location(text, e.span()), message, Cause::Located)
        })?;
        let raw: RawScenario = serde_path_to_error::deserialize(deserializer).map_err(|e| {
            let path = e.path().to_string();
            let top = path == ".";
            let inner = e.into_inner();
            let message = inner.message();
            let failure = Failure::read(message);
            match &failure {
                Failure::MissingField(name) => {
                    let field = if top {
                        name.to_string()
                    } else {
                        format!("{path}.{name}")
                    };
                    return problem(field, "is required but missing".into(), Cause::Missing);
                }
                Failure::UnknownField { name, .. }
                    if (top || path == *name) && JOINT_FIELDS.contains(name) =>
                {
                    if let Some((fields, message)) = joint_fields_at_top(text) {
                        return problem(fields, message, Cause::Value);
                    }
                }
                _ => {}
            }
            let (field, cause) = if top {
                (location(text, inner.span()), Cause::Located)
            } else {
                let cause = match (&failure, failure.suggestion()) {
                    (Failure::UnknownField { .. }, Some(name)) => Cause::Misspelt(name.into()),
                    _ => Cause::Value,
                };
                (path, cause)
            };
            let hint = layout_hint(&field, &failure);
            problem(field, with_suggestion(message) + &hint, cause)
        })?;
        let mut scenario = Checker {
            path,
            errors: error,
            notes: Default::default(),
        }
        .scenario(raw)
        .map_err(|error| Problem {
            error,
            cause: Cause::Checked,
        })?;
        scenario.text = text.to_string();
        Ok(scenario)
    }
}

/// A scenario error and what caused it, for the set-aside loop of `load_all`.
struct Problem {
    error: ScenarioError,
    cause: Cause,
}

/// What caused a scenario error, as far as setting its field aside goes.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Cause {
    /// Placed by line and column (a TOML syntax error, a problem of the whole file): no
    /// field to take out.
    Located,
    /// A required field is missing.
    Missing,
    /// An unknown field whose name is near an expected one: renamed to it.
    Misspelt(String),
    /// A field's value (or an unknown field with no near name): replaced or removed.
    Value,
    /// A check after reading (`Checker`).
    Checked,
    /// A problem of a field a misspelt one was renamed to: removed.
    Renamed,
}

/// Whether the field at `outer` is the one at `inner` or holds it (`outputs[2].panels`
/// holds `outputs[2].panels[1]`).
fn holds(outer: &str, inner: &str) -> bool {
    inner
        .strip_prefix(outer)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with(['[', '.']))
}

/// The most problems of one file `load_all` reports.
pub const MAX_PROBLEMS: usize = 50;

/// Takes the problem at `path` out of `table` so that the rest can be checked: a misspelt
/// key with a suggestion is renamed to it (unless the table has that key already: then it
/// is removed), a bad number becomes 1, an output's bad `file` a valid name, anything else
/// is removed. `None` if nothing changed, else the path of the key renamed to, if any.
fn set_aside(table: &mut toml::Table, path: &str, cause: &Cause) -> Option<Option<String>> {
    let (parent, key) = field_parent(table, path)?;
    if let Cause::Misspelt(suggested) = cause {
        let value = parent.remove(&key)?;
        if parent.contains_key(suggested) {
            return Some(None);
        }
        parent.insert(suggested.clone(), value);
        let to = match path.rsplit_once('.') {
            Some((holder, _)) => format!("{holder}.{suggested}"),
            None => suggested.clone(),
        };
        return Some(Some(to));
    }
    if *cause == Cause::Renamed {
        return parent.remove(&key).map(|_| None);
    }
    let changed = match parent.get(&key) {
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
    };
    changed.then_some(None)
}

/// Where each field of a scenario's text starts (the byte offset of its key), to put its
/// problems in file order.
struct FieldPlaces<'t> {
    table: Option<toml::de::DeTable<'t>>,
}

impl<'t> FieldPlaces<'t> {
    fn read(text: &'t str) -> Self {
        Self {
            table: toml::de::DeTable::parse(text)
                .ok()
                .map(toml::Spanned::into_inner),
        }
    }

    /// The offset of the field at `path` ("joints[0].torque"), or of the innermost table or
    /// list entry holding it that the text has; `None` for a path that names no field (a
    /// line and column).
    fn at(&self, path: &str) -> Option<usize> {
        let mut table = self.table.as_ref()?;
        let mut place = None;
        for part in path.split('.') {
            let (key, index) = match part.split_once('[') {
                Some((key, rest)) => (key, rest.trim_end_matches(']').parse::<usize>().ok()),
                None => (part, None),
            };
            let Some((name, value)) = table.iter().find(|(name, _)| name.get_ref() == key) else {
                return place;
            };
            place = Some(name.span().start);
            let mut value = value;
            if let Some(i) = index {
                let toml::de::DeValue::Array(items) = value.get_ref() else {
                    return place;
                };
                let Some(item) = items.get(i) else {
                    return place;
                };
                place = Some(item.span().start);
                value = item;
            }
            match value.get_ref() {
                toml::de::DeValue::Table(inner) => table = inner,
                _ => return place,
            }
        }
        place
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
