//! `kind = "figure"`: other still outputs of the same scenario composed as lettered panels
//! of one figure, at the figure's one size.

use std::path::PathBuf;

use super::kind::{Kind, STILL_FORMATS};
use super::{FieldError, Output, OutputKind, RawOutput, check_file};

/// A composed figure: panels in a grid of `layout`, lettered (a), (b) … unless not.
#[derive(Debug, Clone, PartialEq)]
pub struct Composed {
    /// The panels' files, as `panels` lists them.
    pub files: Vec<PathBuf>,
    /// The panels: indices of the scenario's outputs, in `files`' order (filled in once
    /// every output is checked, by `resolve`).
    pub panels: Vec<usize>,
    /// Rows and columns of the grid; panels fill it row by row.
    pub layout: (u32, u32),
    /// Letters (a), (b) … in each panel's top-left corner.
    pub letters: bool,
}

/// The most panels one figure composes.
pub(crate) const MAX_PANELS: usize = 26;

/// `kind = "figure"`.
pub(super) const KIND: Kind = Kind {
    name: "figure",
    fields: &["panels", "layout", "letters"],
    formats: STILL_FORMATS,
    check: |raw, _, field, _| check(raw, field),
};

/// Checks the fields of a composed figure; its panels are resolved later (`resolve`).
pub(super) fn check(
    raw: &RawOutput,
    field: &dyn Fn(&str) -> String,
) -> Result<OutputKind, FieldError> {
    let fail = |name: &str, message: String| Err((field(name), message));
    let Some(value) = &raw.panels else {
        // As a missing required field is told everywhere (and recognised as following from
        // an earlier problem when the panels were taken out for being wrong).
        return fail("panels", "is required but missing".into());
    };
    let Some(list) = value.as_array() else {
        return fail(
            "panels",
            format!("must be a list of the files of other outputs (got {value})"),
        );
    };
    if list.is_empty() || list.len() > MAX_PANELS {
        return fail(
            "panels",
            format!("must list 1 to {MAX_PANELS} panels (got {})", list.len()),
        );
    }
    let mut files: Vec<PathBuf> = Vec::with_capacity(list.len());
    for (k, item) in list.iter().enumerate() {
        let name = format!("panels[{k}]");
        let Some(text) = item.as_str() else {
            return fail(
                &name,
                format!("must be the file of another output (got {item})"),
            );
        };
        let file = check_file(text).map_err(|m| (field(&name), m))?;
        if let Some(j) = files.iter().position(|f| *f == file) {
            return fail(
                &name,
                format!("\"{text}\" is listed twice (panels[{j}] names the same file)"),
            );
        }
        files.push(file);
    }
    let count = files.len() as u64;
    let layout = match raw.layout {
        None => (1, count as u32),
        Some([rows, columns]) => {
            if rows == 0
                || columns == 0
                || u64::from(rows) * u64::from(columns) < count
                || rows as usize > MAX_PANELS
                || columns as usize > MAX_PANELS
            {
                return fail(
                    "layout",
                    format!(
                        "must be [rows, columns] with room for the {count} panels, rows × columns ≥ {count}, each 1 to {MAX_PANELS} (got [{rows}, {columns}])"
                    ),
                );
            }
            (rows, columns)
        }
    };
    Ok(OutputKind::Figure(Composed {
        files,
        panels: Vec::new(),
        layout,
        letters: raw.letters.unwrap_or(true),
    }))
}

/// Finds the panels of the figure `outputs[index]` among `outputs`: each must be another
/// still that is not itself a figure.
pub(super) fn resolve(outputs: &mut [Output], index: usize) -> Result<(), FieldError> {
    let OutputKind::Figure(spec) = &outputs[index].kind else {
        return Ok(());
    };
    let field = |name: String| format!("outputs[{index}].{name}");
    let mut panels = Vec::with_capacity(spec.files.len());
    for (k, file) in spec.files.iter().enumerate() {
        let shown = file.display();
        let Some(found) = outputs.iter().position(|o| &o.file == file) else {
            let files: Vec<String> = outputs
                .iter()
                .filter(|o| !matches!(o.kind, OutputKind::Animation(_) | OutputKind::Figure(_)))
                .map(|o| format!("\"{}\"", o.file.display()))
                .collect();
            let known = if files.is_empty() {
                "none".to_string()
            } else {
                files.join(", ")
            };
            return Err((
                field(format!("panels[{k}]")),
                format!(
                    "\"{shown}\" is not the file of an output of this scenario (stills: {known})"
                ),
            ));
        };
        match &outputs[found].kind {
            OutputKind::Animation(_) => {
                return Err((
                    field(format!("panels[{k}]")),
                    format!(
                        "\"{shown}\" is an animation; a panel is a still (phase, basins, sweep, timeseries, frame or strobe)"
                    ),
                ));
            }
            OutputKind::Figure(_) => {
                return Err((
                    field(format!("panels[{k}]")),
                    format!(
                        "\"{shown}\" is a figure itself; a panel is a still (phase, basins, sweep, timeseries, frame or strobe)"
                    ),
                ));
            }
            _ => {}
        }
        panels.push(found);
    }
    if let OutputKind::Figure(spec) = &mut outputs[index].kind {
        spec.panels = panels;
    }
    Ok(())
}
