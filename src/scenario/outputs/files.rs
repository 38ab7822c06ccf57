//! An output's file: a relative path that stays inside the output folder, the format its
//! extension names for its kind, and the files written beside it.

use std::path::{Component, Path, PathBuf};

use super::{FieldError, Format, Output, RawOutput};

/// The output's file, checked, and the format its extension names for its kind.
pub(super) fn check_format(
    raw: &RawOutput,
    field: &dyn Fn(&str) -> String,
) -> Result<(PathBuf, Format), FieldError> {
    let kind = raw.kind;
    let file = check_file(&raw.file).map_err(|message| (field("file"), message))?;
    let extension = file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let Some(&(_, format)) = kind.formats.iter().find(|(name, _)| *name == extension) else {
        let article = if kind.name.starts_with(['a', 'e', 'i', 'o', 'u']) {
            "an"
        } else {
            "a"
        };
        let mut names: Vec<String> = kind
            .formats
            .iter()
            .map(|(name, _)| format!(".{name}"))
            .collect();
        let last = names.pop().unwrap_or_default();
        let listed = if names.is_empty() {
            last
        } else {
            format!("{} or {last}", names.join(", "))
        };
        return Err((
            field("file"),
            format!(
                "{article} {} is a {listed} (got \"{}\")",
                kind.name, raw.file
            ),
        ));
    };
    Ok((file, format))
}

/// OpenH264 codes up to level 5.2: 3840 × 2160 px either way round (sides even).
pub(super) fn check_mp4_size(output: &Output) -> Result<(), String> {
    let (width, height) = output.extent();
    let side = |v: f64| {
        let px = f64::from(crate::geometry::pixel_side(v, output.scale));
        px + px % 2.0
    };
    let (w, h) = (side(width), side(height));
    if w.max(h) > 3840.0 || w.min(h) > 2160.0 {
        return Err(format!(
            "an MP4 is at most 3840 × 2160 device px (or 2160 × 3840); this one is {w} × {h}"
        ));
    }
    Ok(())
}

/// A `data` file: a `.csv` path inside the output folder, if given.
pub(super) fn check_data(file: Option<&str>) -> Result<Option<PathBuf>, String> {
    let Some(text) = file else {
        return Ok(None);
    };
    let path = check_file(text)?;
    if path.extension().and_then(|e| e.to_str()) != Some("csv") {
        return Err(format!("must name a .csv file (got \"{text}\")"));
    }
    Ok(Some(path))
}

/// A relative path that stays inside the output folder, and that the manifest will accept.
pub(super) fn check_file(file: &str) -> Result<PathBuf, String> {
    let path = Path::new(file);
    if file.is_empty() || path.file_name().is_none() {
        return Err(format!("must name a file (got \"{file}\")"));
    }
    for component in path.components() {
        match component {
            Component::Normal(_) => {}
            Component::CurDir => {}
            _ => {
                return Err(format!(
                    "must be a relative path inside the output folder (got \"{file}\")"
                ));
            }
        }
    }
    let path: PathBuf = path
        .components()
        .filter(|c| *c != Component::CurDir)
        .collect();
    // As the manifest will list it, checked as the manifest checks it.
    let listed: Vec<String> = path
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    crate::names::check_relative(&listed.join("/")).map_err(|reason| {
        format!(
            "must be a relative path inside the output folder: it {reason} (got \"{}\")",
            file.escape_debug()
        )
    })?;
    Ok(path)
}
