//! `arm = "…"` written into a scenario's text: each `[[joints]]` table given its joint's
//! fields from the URDF file, read from the scenario's folder.

use std::path::Path;

use super::{UrdfJoint, names, read};
use crate::scenario::{MAX_FILE_BYTES, ScenarioError};

/// The fields the URDF gives each `[[joints]]` table; the scenario may not give them too.
const GIVEN: [&str; 8] = [
    "length",
    "mass",
    "link_mass",
    "com",
    "inertia",
    "limits",
    "damping",
    "coulomb",
];

/// `text` with its `arm = "…"` written out: each `[[joints]]` table given the fields of its
/// joint of the URDF ([`GIVEN`]; `limits`, `damping` and `coulomb` where the file has them)
/// and, without an `angle`, the URDF's zero pose. `None` without an `arm` (or for a text that
/// is not TOML, which the scenario's own check reports). `path` names the scenario: the URDF's
/// path is relative to its folder.
pub(crate) fn expand(text: &str, path: &Path) -> Result<Option<String>, ScenarioError> {
    if !text.contains("arm") {
        return Ok(None);
    }
    let Ok(mut document) = text.parse::<toml_edit::DocumentMut>() else {
        return Ok(None);
    };
    let Some(arm) = document.get("arm") else {
        return Ok(None);
    };
    let error = |field: &str, message: String| ScenarioError {
        file: path.to_path_buf(),
        field: field.into(),
        message,
    };
    let Some(file) = arm.as_str().map(str::to_owned) else {
        return Err(error(
            "arm",
            "must be the path of a URDF file, such as \"robot.urdf\"".into(),
        ));
    };
    if document.get("model").and_then(|m| m.as_str()) != Some("rigid") {
        return Err(error(
            "arm",
            "a URDF arm's links have mass and inertia, which the paper model's massless rods \
             do not: set model = \"rigid\""
                .into(),
        ));
    }
    let folder = path.parent().unwrap_or(Path::new(""));
    let urdf = read_file(&folder.join(&file)).map_err(|m| error("arm", format!("{file}: {m}")))?;
    let chain = read(&urdf).map_err(|m| error("arm", format!("{file} {m}")))?;
    let count = chain.len();
    if document.get("joints").is_none() {
        let mut tables = toml_edit::ArrayOfTables::new();
        for _ in 0..count {
            tables.push(toml_edit::Table::new());
        }
        document.insert("joints", toml_edit::Item::ArrayOfTables(tables));
    }
    let tables = document
        .get_mut("joints")
        .and_then(toml_edit::Item::as_array_of_tables_mut)
        .ok_or_else(|| error("joints", "must be [[joints]] tables".into()))?;
    if tables.len() != count {
        return Err(error(
            "joints",
            format!(
                "{file} has {} ({}): give one [[joints]] table for each, or none",
                crate::message::count(count, "joint"),
                names(chain.iter().map(|j| j.name.as_str()))
            ),
        ));
    }
    for (index, (table, joint)) in tables.iter_mut().zip(&chain).enumerate() {
        if let Some(name) = GIVEN.iter().find(|name| table.contains_key(name)) {
            return Err(error(
                &format!("joints[{index}].{name}"),
                format!(
                    "comes from arm = \"{file}\" (joint `{}`): leave it out here",
                    joint.name
                ),
            ));
        }
        write_joint(table, joint);
    }
    document.remove("arm");
    let mut expanded = format!(
        "# The joints of arm = \"{}\", written out by armsim.\n",
        file.replace(['\n', '\r'], " ")
    );
    expanded.push_str(&document.to_string());
    Ok(Some(expanded))
}

/// `joint`'s fields into its `[[joints]]` table, after the table's own.
fn write_joint(table: &mut toml_edit::Table, joint: &UrdfJoint) {
    let angle = !table.contains_key("angle");
    let mut put = |name: &str, value: toml_edit::Value| {
        table.insert(name, toml_edit::Item::Value(value));
    };
    // 12 significant digits: 0.3, not the 0.29999999999999993 that sums of the file's
    // numbers give (1e-12 of each value, far below what any check here resolves).
    let round = |x: f64| -> f64 { format!("{x:.11e}").parse().unwrap_or(x) };
    put("length", round(joint.length).into());
    put("mass", 0.0.into());
    put("link_mass", round(joint.link_mass).into());
    put("com", round(joint.com).into());
    put("inertia", round(joint.inertia).into());
    if let Some([lower, upper]) = joint.limits {
        put(
            "limits",
            toml_edit::Array::from_iter([round(lower), round(upper)]).into(),
        );
    }
    if joint.damping != 0.0 {
        put("damping", round(joint.damping).into());
    }
    if joint.coulomb != 0.0 {
        put("coulomb", round(joint.coulomb).into());
    }
    if angle {
        put("angle", round(joint.angle).into());
    }
}

/// The text of URDF file `path`: at most [`MAX_FILE_BYTES`], UTF-8.
fn read_file(path: &Path) -> Result<String, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read: {}", plain(&e)))?;
    let mut bytes = Vec::new();
    use std::io::Read;
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read: {}", plain(&e)))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!("is over {} MiB", MAX_FILE_BYTES >> 20));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
}

/// An I/O error's words without Rust's "(os error 2)".
fn plain(error: &std::io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(at) => text[..at].to_string(),
        None => text,
    }
}
