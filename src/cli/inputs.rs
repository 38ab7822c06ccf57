//! The scenario files a command's paths name: files as given, folders by their `.toml`
//! files.

use std::path::{Path, PathBuf};

/// The scenarios a command reads: the files and folders given, and the `--set`
/// assignments applied to each.
pub(super) struct Inputs<'a> {
    pub paths: &'a [PathBuf],
    pub sets: &'a [&'a str],
}

/// The scenario files that `paths` name, and one line per path that names none.
pub(super) fn collect_scenario_files(paths: &[PathBuf]) -> (Vec<PathBuf>, Vec<String>) {
    let mut files = Vec::new();
    let mut problems = Vec::new();
    for path in paths {
        match scenario_files(path) {
            Ok(found) if found.is_empty() => {
                problems.push(format!("{}: no .toml scenario files here", path.display()))
            }
            Ok(found) => files.extend(found),
            Err(error) => problems.push(error),
        }
    }
    (files, problems)
}

/// `path` itself if it is a file, else every `.toml` file below it, sorted. Folders below it
/// that are output folders (they hold a manifest) are skipped: the `scenario.toml` copies a
/// render keeps there are records of earlier renders, not scenarios to render again. Links
/// to folders below it are not followed, so each file is found once. `-` is standard input
/// ([`crate::names::STANDARD_INPUT`]), whatever the current directory holds.
pub fn scenario_files(path: &Path) -> Result<Vec<PathBuf>, String> {
    if path.as_os_str() == crate::names::STANDARD_INPUT {
        return Ok(vec![path.to_path_buf()]);
    }
    let metadata =
        std::fs::metadata(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    if !metadata.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let mut files = Vec::new();
    let mut folders = vec![path.to_path_buf()];
    while let Some(folder) = folders.pop() {
        let entries = std::fs::read_dir(&folder)
            .map_err(|e| format!("{}: cannot read: {e}", folder.display()))?;
        for entry in entries {
            let entry = entry.map_err(|e| format!("{}: cannot read: {e}", folder.display()))?;
            let entry_path = entry.path();
            // The entry's own type: a link to a folder is not followed (a `self -> .` link
            // would list every file again, once per lap), a link to a file is read.
            let file_type = entry
                .file_type()
                .map_err(|e| format!("{}: cannot read: {e}", entry_path.display()))?;
            if file_type.is_symlink() && entry_path.is_dir() {
                continue;
            }
            if file_type.is_dir() {
                let output_folder = crate::publish::manifest::manifest_files(&entry_path)
                    .is_ok_and(|manifests| !manifests.is_empty());
                if !output_folder {
                    folders.push(entry_path);
                }
            } else if entry_path.extension().is_some_and(|e| e == "toml") {
                files.push(entry_path);
            }
        }
    }
    files.sort();
    Ok(files)
}
