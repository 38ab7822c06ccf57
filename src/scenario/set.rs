//! `--set PATH=VALUE`: a field of a scenario's TOML text changed before the text is checked,
//! as if the file said so (`joints[0].torque=7`, `duration=20`, `title=My arm`). The text
//! is edited in place ([`toml_edit`]): comments, order and the other lines stay as written,
//! and a replaced value keeps the spacing and comment around it, so the kept
//! `scenario.toml` reads like the file edited by hand and `diff` shows only that line.
//!
//! PATH is keys joined by dots, with `[i]` indices into arrays (of tables or of values):
//! `joints[0].torque`, `outputs[2].size`, `plane.theta`, `outputs[1].theta[0]`. A missing
//! key is created (a default overridden; a missing table on the way becomes an inline
//! table), but an index must name an element that is there. VALUE is a TOML value (`7`,
//! `7.0`, `"text"`, `[1, 2]`, `true`, `{a = 1}`); anything else is taken as text, so
//! `title=My arm` and `torque=10*sin(t)` need no quotes. What the value means is checked
//! afterwards with the rest of the file, field by field.

use std::fmt;

use toml_edit::{DocumentMut, InlineTable, Item, Value};

use crate::message::brief;

/// An assignment that cannot be applied: the assignment as given and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SetError {
    /// The assignment, `PATH=VALUE`, as given.
    pub assignment: String,
    /// What is wrong with it.
    pub reason: SetProblem,
}

/// What is wrong with an assignment.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SetProblem {
    /// No `=` between PATH and VALUE.
    NoEquals,
    /// Nothing before the `=`.
    EmptyPath,
    /// Nothing after the `=`.
    EmptyValue,
    /// PATH is not keys joined by dots with `[i]` indices; what is wrong with it.
    BadPath(String),
    /// VALUE starts like a TOML string, array or table but is not one; the TOML message.
    BadValue(String),
    /// An index into a field that is not there.
    Missing { array: String },
    /// An index past the end of an array.
    OutOfRange {
        array: String,
        index: usize,
        len: usize,
    },
    /// An index into something that is not an array.
    NotArray { at: String, kind: &'static str },
    /// A dotted step into something that is not a table.
    NotTable { at: String, kind: &'static str },
    /// An element of an array of tables (`[[joints]]`) given a value that is not a table.
    NotTableValue { at: String, kind: &'static str },
    /// The scenario text is not TOML, so no field of it can be set; the TOML message.
    Unreadable(String),
}

impl fmt::Display for SetError {
    /// One line: `--set PATH=VALUE: what is wrong`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "--set {}: ", brief(&self.assignment))?;
        let reason = match &self.reason {
            SetProblem::NoEquals => {
                "has no '=': write PATH=VALUE, e.g. joints[0].torque=7".to_string()
            }
            SetProblem::EmptyPath => {
                "names no field before '=' (PATH=VALUE, e.g. joints[0].torque=7)".to_string()
            }
            SetProblem::EmptyValue => {
                "has no value after '=' (write \"\" for empty text)".to_string()
            }
            SetProblem::BadPath(detail) => format!(
                "the field path {detail}; write keys joined by dots and [i] indices, \
                 e.g. joints[0].torque"
            ),
            SetProblem::BadValue(message) => format!("the value is not TOML: {message}"),
            SetProblem::Missing { array } => {
                format!("there is no {array} to index (write the whole list, {array}=[…])")
            }
            SetProblem::OutOfRange { array, index, len } => {
                let has = match len {
                    0 => "no elements".to_string(),
                    1 => format!("1 element, {array}[0]"),
                    n => format!("{n} elements, {array}[0] to {array}[{}]", n - 1),
                };
                format!("index {index} is past the end: {array} has {has}")
            }
            SetProblem::NotArray { at, kind } => {
                format!("{at} is {}, not an array, so it has no [i]", article(kind))
            }
            SetProblem::NotTable { at, kind } => {
                format!(
                    "{at} is {}, not a table, so it has no fields",
                    article(kind)
                )
            }
            SetProblem::NotTableValue { at, kind } => format!(
                "{at} is a table of an array of tables, so the value must be a table \
                 {{key = value, …}}, not {}",
                article(kind)
            ),
            SetProblem::Unreadable(message) => {
                format!("the scenario does not read as TOML: {message}")
            }
        };
        write!(f, "{}", brief(&reason))
    }
}

impl std::error::Error for SetError {}

/// `kind` with its article: "an integer", "a float".
fn article(kind: &str) -> String {
    let an = kind.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {kind}", if an { "an" } else { "a" })
}

/// One step of a field path: a key of a table or an index into an array.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Step {
    Key(String),
    Index(usize),
}

/// An assignment read: where, and the value.
#[derive(Debug)]
struct Assignment {
    steps: Vec<Step>,
    value: Value,
}

/// Reads `PATH=VALUE`.
fn read_assignment(assignment: &str) -> Result<Assignment, SetProblem> {
    let (path, value) = assignment.split_once('=').ok_or(SetProblem::NoEquals)?;
    let (path, value) = (path.trim(), value.trim());
    if path.is_empty() {
        return Err(SetProblem::EmptyPath);
    }
    if value.is_empty() {
        return Err(SetProblem::EmptyValue);
    }
    Ok(Assignment {
        steps: read_path(path).map_err(SetProblem::BadPath)?,
        value: read_value(value)?,
    })
}

/// Whether `c` may be in a bare TOML key (every field name of a scenario is one).
fn is_key_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '-'
}

/// The steps of `path`: a key, then `.key` and `[i]` in any order.
fn read_path(path: &str) -> Result<Vec<Step>, String> {
    let mut steps = Vec::new();
    let mut rest = path;
    // A key is expected at the start and after each dot.
    let mut want_key = true;
    while !rest.is_empty() || want_key {
        if want_key {
            let end = rest.find(|c: char| !is_key_char(c)).unwrap_or(rest.len());
            if end == 0 {
                return Err(match rest.chars().next() {
                    None => format!("{path} ends with '.'"),
                    Some('.') if steps.is_empty() => format!("{path} starts with '.'"),
                    Some('.') => format!("{path} has '..'"),
                    Some('[') if steps.is_empty() => format!("{path} starts with an index"),
                    Some(c) => format!("{path} has {c:?} where a field name should be"),
                });
            }
            steps.push(Step::Key(rest[..end].to_string()));
            rest = &rest[end..];
            want_key = false;
        } else if let Some(after) = rest.strip_prefix('.') {
            rest = after;
            want_key = true;
        } else if let Some(after) = rest.strip_prefix('[') {
            let Some(close) = after.find(']') else {
                return Err(format!("{path} has '[' without ']'"));
            };
            let digits = &after[..close];
            let index = digits
                .bytes()
                .all(|b| b.is_ascii_digit())
                .then(|| digits.parse::<usize>().ok())
                .flatten()
                .ok_or_else(|| format!("{path} has [{digits}], which is not an index 0, 1, …"))?;
            steps.push(Step::Index(index));
            rest = &after[close + 1..];
        } else {
            let c = rest.chars().next().unwrap_or_default();
            return Err(format!("{path} has {c:?} after a field name or index"));
        }
    }
    Ok(steps)
}

/// VALUE as TOML, or else as text. Text that starts like a TOML string, array or table
/// but is not one is refused rather than taken as text: `[1, 2` is a slip, not a title.
fn read_value(value: &str) -> Result<Value, SetProblem> {
    match value.parse::<Value>() {
        Ok(parsed) => Ok(parsed),
        Err(error) if value.starts_with(['"', '\'', '[', '{']) => Err(SetProblem::BadValue(
            error
                .message()
                .lines()
                .next()
                .unwrap_or_default()
                .to_string(),
        )),
        Err(_) => Ok(Value::from(value)),
    }
}

/// Checks that each of `assignments` reads as `PATH=VALUE` (what does not depend on the
/// scenario it is applied to), so that a command can refuse a malformed one before reading
/// any file.
pub fn check(assignments: &[&str]) -> Result<(), SetError> {
    for assignment in assignments {
        read_assignment(assignment).map_err(|reason| SetError {
            assignment: assignment.to_string(),
            reason,
        })?;
    }
    Ok(())
}

/// `text` (a scenario's TOML) with each of `assignments` (`PATH=VALUE`) applied in turn;
/// `text` itself when there are none. The rest of the text is kept as written.
pub fn apply(text: &str, assignments: &[&str]) -> Result<String, SetError> {
    if assignments.is_empty() {
        return Ok(text.to_string());
    }
    let fail = |assignment: &str, reason| SetError {
        assignment: assignment.to_string(),
        reason,
    };
    let read: Vec<Assignment> = assignments
        .iter()
        .map(|a| read_assignment(a).map_err(|reason| fail(a, reason)))
        .collect::<Result<_, _>>()?;
    let mut document = text.parse::<DocumentMut>().map_err(|error| {
        let message = error
            .message()
            .lines()
            .next()
            .unwrap_or_default()
            .to_string();
        fail(assignments[0], SetProblem::Unreadable(message))
    })?;
    for (assignment, Assignment { steps, value }) in assignments.iter().zip(read) {
        set(document.as_item_mut(), &steps, value).map_err(|reason| fail(assignment, reason))?;
    }
    Ok(document.to_string())
}

/// What `item` is, for messages: "float", "table", "array of tables", ….
fn kind(item: &Item) -> &'static str {
    match item {
        Item::None => "nothing",
        Item::Value(value) => value.type_name(),
        Item::Table(_) => "table",
        Item::ArrayOfTables(_) => "array of tables",
    }
}

/// `steps` written as a field path (`joints[0].torque`).
fn path_of(steps: &[Step]) -> String {
    let mut path = String::new();
    for step in steps {
        match step {
            Step::Key(key) if path.is_empty() => path.push_str(key),
            Step::Key(key) => {
                path.push('.');
                path.push_str(key);
            }
            Step::Index(index) => path.push_str(&format!("[{index}]")),
        }
    }
    path
}

/// Sets the field at `steps` below `root` (the document's table) to `value`.
fn set(root: &mut Item, steps: &[Step], value: Value) -> Result<(), SetProblem> {
    let mut node = root;
    for (k, step) in steps.iter().enumerate() {
        let at = || path_of(&steps[..k]);
        let last = k + 1 == steps.len();
        match step {
            Step::Key(key) => {
                if !node.is_table_like() {
                    return Err(SetProblem::NotTable {
                        at: at(),
                        kind: kind(node),
                    });
                }
                let Some(table) = node.as_table_like_mut() else {
                    unreachable!("checked to be table-like");
                };
                if last {
                    match table.get_mut(key) {
                        Some(slot) => replace(slot, value),
                        None => {
                            table.insert(key, Item::Value(value));
                        }
                    }
                    return Ok(());
                }
                if table.get(key).is_none() {
                    // A table on the way that is not there yet: an inline table, which
                    // stays where it is written whatever the file's layout.
                    if let Some(Step::Index(_)) = steps.get(k + 1) {
                        return Err(SetProblem::Missing {
                            array: path_of(&steps[..=k]),
                        });
                    }
                    table.insert(key, Item::Value(Value::InlineTable(InlineTable::new())));
                }
                node = table.get_mut(key).expect("there or just inserted");
            }
            Step::Index(index) => {
                let len = match &*node {
                    Item::ArrayOfTables(tables) => tables.len(),
                    Item::Value(Value::Array(values)) => values.len(),
                    other => {
                        return Err(SetProblem::NotArray {
                            at: at(),
                            kind: kind(other),
                        });
                    }
                };
                if *index >= len {
                    return Err(SetProblem::OutOfRange {
                        array: at(),
                        index: *index,
                        len,
                    });
                }
                if last && let Item::ArrayOfTables(tables) = node {
                    let Value::InlineTable(inline) = value else {
                        return Err(SetProblem::NotTableValue {
                            at: path_of(steps),
                            kind: value.type_name(),
                        });
                    };
                    put_table(tables.get_mut(*index).expect("index checked"), inline);
                    return Ok(());
                }
                node = node.get_mut(*index).expect("index checked");
                if last {
                    replace(node, value);
                    return Ok(());
                }
            }
        }
    }
    Ok(())
}

/// Puts `value` in `slot`, an existing field: a value keeps the spacing and comment
/// around the old one (`torque = 10.0     # N·m` becomes `torque = 7     # N·m`), a table
/// given a table stays a `[table]` where it was, anything else is replaced.
fn replace(slot: &mut Item, value: Value) {
    match (slot, value) {
        (Item::Value(old), mut value) => {
            *value.decor_mut() = old.decor().clone();
            *old = value;
        }
        (Item::Table(old), Value::InlineTable(inline)) => put_table(old, inline),
        (slot, value) => *slot = Item::Value(value),
    }
}

/// Puts the table `inline` in place of `old`, a `[table]` or an element of `[[tables]]`,
/// where it was and with the comment above it.
fn put_table(old: &mut toml_edit::Table, inline: InlineTable) {
    let mut table = inline.into_table();
    table.set_position(old.position());
    *table.decor_mut() = old.decor().clone();
    *old = table;
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "\
# A comment that stays.
title = \"arm\"
duration = 20.0   # s

[[joints]]
length = 1.0      # m
torque = 10.0     # N·m

[[joints]]
length = 0.5
torque = \"sin(t)\"

[plane]
theta = [-3.0, 3.0]
";

    fn set1(assignment: &str) -> Result<String, String> {
        apply(TEXT, &[assignment]).map_err(|e| e.to_string())
    }

    #[test]
    fn no_assignments_give_the_text_itself() {
        let odd = "a=1\n\n\n  b  =  2 # x\r\n";
        assert_eq!(apply(odd, &[]).unwrap(), odd);
    }

    #[test]
    fn a_value_is_replaced_in_place() {
        let out = set1("joints[0].torque=7").unwrap();
        assert_eq!(
            out,
            TEXT.replace("torque = 10.0     # N·m", "torque = 7     # N·m")
        );
        let out = set1("duration=3.5").unwrap();
        assert_eq!(
            out,
            TEXT.replace("duration = 20.0   # s", "duration = 3.5   # s")
        );
        let out = set1("plane.theta[1]=6.5").unwrap();
        assert_eq!(out, TEXT.replace("[-3.0, 3.0]", "[-3.0, 6.5]"));
    }

    #[test]
    fn values_are_toml_or_else_text() {
        let torque = |assignment: &str| {
            let out = apply(TEXT, &[assignment]).unwrap();
            let table: toml::Table = out.parse().unwrap();
            table["joints"][1]["torque"].clone()
        };
        assert_eq!(torque("joints[1].torque=7"), toml::Value::Integer(7));
        assert_eq!(torque("joints[1].torque=7.0"), toml::Value::Float(7.0));
        assert_eq!(torque("joints[1].torque=true"), toml::Value::Boolean(true));
        assert_eq!(
            torque("joints[1].torque=\"cos(t)\""),
            toml::Value::String("cos(t)".into())
        );
        assert_eq!(
            torque("joints[1].torque=10*sin(2*t)"),
            toml::Value::String("10*sin(2*t)".into())
        );
        assert_eq!(
            torque("joints[1].torque=[1, 2]"),
            toml::Value::Array(vec![1.into(), 2.into()])
        );
        let table = torque("joints[1].torque={a = 1}");
        assert_eq!(table["a"], toml::Value::Integer(1));
        let out = set1("title=My arm").unwrap();
        assert!(out.contains("title = \"My arm\"\n"), "{out}");
        // Around `=` and the value, spaces are not kept.
        let out = set1(" duration = 4 ").unwrap();
        assert!(out.contains("duration = 4   # s\n"), "{out}");
    }

    #[test]
    fn a_missing_key_is_created() {
        let out = set1("fps=60").unwrap();
        assert_eq!(
            out,
            TEXT.replace(
                "duration = 20.0   # s\n",
                "duration = 20.0   # s\nfps = 60\n"
            )
        );
        let out = set1("joints[1].mass=2").unwrap();
        assert_eq!(
            out,
            TEXT.replace("torque = \"sin(t)\"\n", "torque = \"sin(t)\"\nmass = 2\n")
        );
        let out = set1("solver.rtol=1e-9").unwrap();
        let table: toml::Table = out.parse().unwrap();
        assert_eq!(table["solver"]["rtol"], toml::Value::Float(1e-9));
        assert!(out.contains("solver = { rtol = 1e-9 }\n"), "{out}");
    }

    #[test]
    fn later_assignments_see_earlier_ones() {
        let out = apply(
            TEXT,
            &[
                "solver.rtol=1e-9",
                "solver.atol=1e-12",
                "duration=1",
                "duration=2",
            ],
        )
        .unwrap();
        let table: toml::Table = out.parse().unwrap();
        assert_eq!(table["solver"]["atol"], toml::Value::Float(1e-12));
        assert_eq!(table["duration"], toml::Value::Integer(2));
    }

    #[test]
    fn whole_tables_and_lists_can_be_set() {
        let out = set1("joints[1]={length = 2.0, torque = 1.0}").unwrap();
        let table: toml::Table = out.parse().unwrap();
        assert_eq!(table["joints"][1]["length"], toml::Value::Float(2.0));
        assert_eq!(table["joints"].as_array().unwrap().len(), 2);
        assert!(
            out.contains("[[joints]]\nlength = 2.0\ntorque = 1.0\n"),
            "{out}"
        );
        let out = set1("plane={theta = [0, 1]}").unwrap();
        assert!(out.ends_with("[plane]\ntheta = [0, 1]\n"), "{out}");
        let out = set1("joints=[{length = 3.0}]").unwrap();
        let table: toml::Table = out.parse().unwrap();
        assert_eq!(table["joints"].as_array().unwrap().len(), 1);
        assert!(out.contains("# A comment that stays.\n"), "{out}");
    }

    #[test]
    fn malformed_assignments_are_refused_before_any_text() {
        let message = |assignment: &str| check(&[assignment]).unwrap_err().to_string();
        assert_eq!(
            message("torque"),
            "--set torque: has no '=': write PATH=VALUE, e.g. joints[0].torque=7"
        );
        assert_eq!(
            message("=7"),
            "--set =7: names no field before '=' (PATH=VALUE, e.g. joints[0].torque=7)"
        );
        assert_eq!(
            message("torque="),
            "--set torque=: has no value after '=' (write \"\" for empty text)"
        );
        for (assignment, detail) in [
            (
                "joints[x].torque=7",
                "joints[x].torque has [x], which is not an index 0, 1, …",
            ),
            (
                "joints[-1].torque=7",
                "joints[-1].torque has [-1], which is not an index 0, 1, …",
            ),
            ("joints[0.torque=7", "joints[0.torque has '[' without ']'"),
            ("joints..torque=7", "joints..torque has '..'"),
            (".torque=7", ".torque starts with '.'"),
            ("joints.=7", "joints. ends with '.'"),
            ("[0].torque=7", "[0].torque starts with an index"),
            (
                "joints[0]torque=7",
                "joints[0]torque has 't' after a field name or index",
            ),
            ("tor que=7", "tor que has ' ' after a field name or index"),
            (
                "joints.#=7",
                "joints.# has '#' where a field name should be",
            ),
        ] {
            assert_eq!(
                message(assignment),
                format!(
                    "--set {assignment}: the field path {detail}; write keys joined by dots \
                     and [i] indices, e.g. joints[0].torque"
                ),
                "{assignment}"
            );
        }
        let bad = message("plane.theta=[1, 2");
        assert!(
            bad.starts_with("--set plane.theta=[1, 2: the value is not TOML: "),
            "{bad}"
        );
        assert!(!bad.contains('\n'));
        assert!(check(&["a=1", "b.c[2].d=x y"]).is_ok());
    }

    #[test]
    fn paths_that_do_not_fit_the_text_are_refused() {
        assert_eq!(
            set1("joints[2].torque=7").unwrap_err(),
            "--set joints[2].torque=7: index 2 is past the end: joints has 2 elements, \
             joints[0] to joints[1]"
        );
        assert_eq!(
            set1("plane.theta[5]=1").unwrap_err(),
            "--set plane.theta[5]=1: index 5 is past the end: plane.theta has 2 elements, \
             plane.theta[0] to plane.theta[1]"
        );
        assert_eq!(
            apply("a = []\n", &["a[0]=1"]).unwrap_err().to_string(),
            "--set a[0]=1: index 0 is past the end: a has no elements"
        );
        assert_eq!(
            apply("[[joints]]\nmass = 1\n", &["joints[1].mass=1"])
                .unwrap_err()
                .to_string(),
            "--set joints[1].mass=1: index 1 is past the end: joints has 1 element, joints[0]"
        );
        assert_eq!(
            set1("outputs[0].size=[1, 2]").unwrap_err(),
            "--set outputs[0].size=[1, 2]: there is no outputs to index (write the whole \
             list, outputs=[…])"
        );
        assert_eq!(
            set1("title[0]=x").unwrap_err(),
            "--set title[0]=x: title is a string, not an array, so it has no [i]"
        );
        assert_eq!(
            set1("plane[0]=x").unwrap_err(),
            "--set plane[0]=x: plane is a table, not an array, so it has no [i]"
        );
        assert_eq!(
            set1("duration.unit=1").unwrap_err(),
            "--set duration.unit=1: duration is a float, not a table, so it has no fields"
        );
        assert_eq!(
            set1("joints.torque=1").unwrap_err(),
            "--set joints.torque=1: joints is an array of tables, not a table, so it has no \
             fields"
        );
        assert_eq!(
            set1("plane.theta[0].x=1").unwrap_err(),
            "--set plane.theta[0].x=1: plane.theta[0] is a float, not a table, so it has no \
             fields"
        );
        assert_eq!(
            set1("joints[0]=7").unwrap_err(),
            "--set joints[0]=7: joints[0] is a table of an array of tables, so the value must \
             be a table {key = value, …}, not an integer"
        );
        let unreadable = apply("a = = 1\n", &["a=1"]).unwrap_err();
        assert!(matches!(unreadable.reason, SetProblem::Unreadable(_)));
        assert!(
            unreadable
                .to_string()
                .starts_with("--set a=1: the scenario does not read as TOML: ")
        );
    }

    #[test]
    fn errors_are_one_line() {
        let error = apply(TEXT, &["title[0]=\"\"\"a\nb\"\"\""])
            .unwrap_err()
            .to_string();
        assert!(!error.contains('\n'), "{error}");
        assert!(
            error.starts_with("--set title[0]=\"\"\"a\\nb\"\"\": "),
            "{error}"
        );
    }

    #[test]
    fn shipped_scenarios_are_kept_byte_for_byte() {
        let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "toml") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let name = path.display();
            assert_eq!(
                text.parse::<DocumentMut>().unwrap().to_string(),
                text,
                "{name}"
            );
            // Only the line of the field set changes.
            let out = apply(&text, &["duration=7.25"]).unwrap();
            let (old, new): (Vec<_>, Vec<_>) = text
                .lines()
                .zip(out.lines())
                .filter(|(old, new)| old != new)
                .unzip();
            assert_eq!(out.lines().count(), text.lines().count(), "{name}");
            // The spacing and comment after the value stay.
            let value = old[0].strip_prefix("duration = ").unwrap();
            let after = &value[value.find(' ').unwrap_or(value.len())..];
            assert_eq!(new, [format!("duration = 7.25{after}")], "{name}");
        }
    }
}
