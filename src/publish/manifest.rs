//! The manifests of an output folder: what every render wrote there, one entry per file.
//!
//! A folder holds `manifest.json` and, for shards, `manifest-K-of-N.json`. Each scenario
//! folder (`out/<stem>/`) belongs to exactly one of them: a render replaces its scenarios'
//! entries in its own manifest and takes them out of the others, so the union of every
//! manifest in a folder is what the folder holds. The gallery and `diff` read that union.

use std::path::{Component, Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::names::is_manifest_name;
use crate::publish::output::{OutputError, write_inside};

/// One file written: the manifest's entries (a contract: fields are added, never renamed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Artifact {
    /// The scenario file, relative to the current directory, `/`-separated.
    pub scenario: String,
    /// What the file is: an output's kind, a data file, the summary or the scenario's copy.
    pub kind: ArtifactKind,
    /// Relative to the output folder, with `/` separators.
    pub path: String,
    pub bytes: u64,
    /// Device px (`size × scale`; for a PDF, the PNG it would be; 0 for data).
    pub width: u32,
    /// Device px.
    pub height: u32,
    /// Frames of an animation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frames: Option<u64>,
    /// How long an animation plays, s (one loop, as its file's frame delays add up).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// An MP4's `quality` (0–100), from which `diff` knows its coding error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quality: Option<u8>,
    /// A still figure's legend entries, plain text, in the order drawn (a composed
    /// figure's panel by panel; `[]` for none): what `diff` names when a legend gains or
    /// loses one. Absent for other files (and from renders before the field).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub legend: Option<Vec<String>>,
    /// What the render warned of this output (a legend left out, a rotation outside the
    /// view), one message each without the file and field the printed line starts with; for
    /// the scenario's copy, the scenario's own warnings. Absent when none: what `diff`
    /// names when one appears or goes away.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// SHA-256 of the file, lowercase hex.
    pub sha256: String,
}

/// What a manifest entry's file is, written in `manifest.json` as its name (`"phase"` …).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum ArtifactKind {
    /// An output of the scenario, by its kind's name in scenario files (`animation`,
    /// `phase`, `timeseries`, `frame`, `basins`, `sweep`, `strobe`, `figure`).
    Output(&'static str),
    /// A CSV or JSON file written beside a figure (`data`).
    Data,
    /// The scenario's `summary.json` (`summary`).
    Summary,
    /// `scenario.toml`, the copy of the scenario file it was rendered from (`scenario`).
    Scenario,
    /// A kind this build does not write, read from another version's manifest: kept as
    /// written, so that its entries read, compare and write back unchanged.
    Other(String),
}

impl ArtifactKind {
    /// The name the manifest writes.
    pub fn name(&self) -> &str {
        match self {
            ArtifactKind::Output(name) => name,
            ArtifactKind::Data => "data",
            ArtifactKind::Summary => "summary",
            ArtifactKind::Scenario => crate::names::INPUT_KIND,
            ArtifactKind::Other(name) => name,
        }
    }
}

impl From<String> for ArtifactKind {
    fn from(name: String) -> Self {
        match name.as_str() {
            "data" => ArtifactKind::Data,
            "summary" => ArtifactKind::Summary,
            crate::names::INPUT_KIND => ArtifactKind::Scenario,
            _ => match crate::scenario::OUTPUT_KINDS
                .iter()
                .find(|&&kind| kind == name)
            {
                Some(kind) => ArtifactKind::Output(kind),
                None => ArtifactKind::Other(name),
            },
        }
    }
}

impl Serialize for ArtifactKind {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for ArtifactKind {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        String::deserialize(deserializer).map(ArtifactKind::from)
    }
}

impl std::fmt::Display for ArtifactKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Artifact {
    /// The entry of a file without pixels (a CSV, a JSON summary): no size, no frames.
    pub fn file(scenario: String, kind: ArtifactKind, path: String, bytes: &[u8]) -> Self {
        Artifact {
            scenario,
            kind,
            path,
            bytes: bytes.len() as u64,
            width: 0,
            height: 0,
            frames: None,
            duration: None,
            quality: None,
            legend: None,
            warnings: Vec::new(),
            sha256: crate::publish::output::sha256(bytes),
        }
    }

    /// The scenario folder the file is in: the first component of `path`.
    pub fn folder(&self) -> &str {
        self.path.split('/').next().unwrap_or_default()
    }

    /// The file's path inside its scenario folder.
    pub fn file_name(&self) -> &str {
        self.path
            .split_once('/')
            .map_or(&self.path, |(_, rest)| rest)
    }
}

/// A manifest could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    #[error("{}: cannot read: {reason}", crate::message::one_line(&path.display().to_string()))]
    Read {
        path: PathBuf,
        reason: std::io::Error,
    },
    #[error("{}: not an armsim manifest: {reason}", crate::message::one_line(&path.display().to_string()))]
    Parse { path: PathBuf, reason: String },
    #[error(
        "{}: no manifest.json or manifest-K-of-N.json here (not an armsim output folder)",
        crate::message::one_line(&folder.display().to_string())
    )]
    None { folder: PathBuf },
    #[error(
        "{}: entry {path:?} is not a relative path inside the folder: it {reason}",
        crate::message::one_line(&manifest.display().to_string())
    )]
    Escapes {
        manifest: PathBuf,
        path: String,
        reason: String,
    },
    #[error(
        "{}: not an armsim manifest: not valid JSON at line {line}, column {column} ({reason})",
        crate::message::one_line(&path.display().to_string())
    )]
    Json {
        path: PathBuf,
        line: usize,
        column: usize,
        reason: String,
    },
}

/// The manifest files of `folder`, sorted by name; none is an empty list.
pub(crate) fn manifest_files(folder: &Path) -> Result<Vec<PathBuf>, ManifestError> {
    let entries = match std::fs::read_dir(folder) {
        Ok(entries) => entries,
        Err(reason) if reason.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(reason) => {
            return Err(ManifestError::Read {
                path: folder.to_path_buf(),
                reason,
            });
        }
    };
    let mut files: Vec<PathBuf> = entries
        .flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .filter(|e| is_manifest_name(&e.file_name().to_string_lossy()))
        .map(|e| e.path())
        .collect();
    files.sort();
    Ok(files)
}

/// The entries of one manifest file; a file that does not exist has none. It is read as a
/// regular file inside its folder (no link followed, at most [`MAX_READ_BYTES`]), and every
/// entry's path is checked as [`crate::names::check_relative`] checks scenario outputs.
///
/// [`MAX_READ_BYTES`]: crate::publish::confined::MAX_READ_BYTES
pub(crate) fn read_manifest(path: &Path) -> Result<Vec<Artifact>, ManifestError> {
    let folder = path.parent().unwrap_or(Path::new("."));
    let bytes = match crate::publish::confined::read(
        folder,
        path,
        crate::publish::confined::MAX_READ_BYTES,
    ) {
        Ok(bytes) => bytes,
        Err(reason) if reason.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(reason) => {
            return Err(ManifestError::Read {
                path: path.to_path_buf(),
                reason,
            });
        }
    };
    // JSON first, so that a syntax error is told as one, with where it is.
    let json: serde_json::Value = serde_json::from_slice(&bytes).map_err(|e| {
        let reason = e.to_string();
        ManifestError::Json {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            reason: reason
                .split(" at line ")
                .next()
                .unwrap_or_default()
                .to_string(),
        }
    })?;
    let entries: Vec<Artifact> =
        serde_json::from_value(json).map_err(|e| ManifestError::Parse {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
    for entry in &entries {
        if let Err(reason) = crate::names::check_relative(&entry.path) {
            return Err(ManifestError::Escapes {
                manifest: path.to_path_buf(),
                path: entry.path.clone(),
                reason,
            });
        }
    }
    Ok(entries)
}

/// Every entry of every manifest in `folder`, in manifest then entry order, with duplicate
/// paths dropped (the first kept). A folder without a manifest is an error.
pub(crate) fn read_folder(folder: &Path) -> Result<Vec<Artifact>, ManifestError> {
    if let Err(reason) = std::fs::read_dir(folder) {
        return Err(ManifestError::Read {
            path: folder.to_path_buf(),
            reason,
        });
    }
    let files = manifest_files(folder)?;
    if files.is_empty() {
        return Err(ManifestError::None {
            folder: folder.to_path_buf(),
        });
    }
    let mut seen = std::collections::HashSet::new();
    let mut all = Vec::new();
    for file in files {
        for entry in read_manifest(&file)? {
            if seen.insert(entry.path.clone()) {
                all.push(entry);
            }
        }
    }
    Ok(all)
}

/// Writes `entries` as the manifest `path`, atomically; grouped by scenario folder in name
/// order, each folder's entries in the order they were written.
pub(crate) fn write_manifest(path: &Path, entries: &[Artifact]) -> Result<(), OutputError> {
    let mut entries = entries.to_vec();
    entries.sort_by(|a, b| a.folder().cmp(b.folder()));
    let mut json = serde_json::to_string_pretty(&entries).map_err(|e| OutputError {
        path: path.to_path_buf(),
        reason: e.into(),
    })?;
    json.push('\n');
    write_inside(
        path.parent().unwrap_or(Path::new(".")),
        path,
        json.as_bytes(),
    )
}

/// How a scenario file is named in manifests: relative to the current directory, `/`
/// separators, no `.` components, whatever was typed (an absolute path inside the current
/// directory becomes relative; one outside it keeps its `..` steps).
pub fn scenario_name(path: &Path) -> String {
    if path.as_os_str() == crate::names::STANDARD_INPUT {
        // Standard input, even with a file named `-` in the current directory.
        return crate::names::STANDARD_INPUT.to_string();
    }
    let absolute = std::fs::canonicalize(path).ok();
    let here = std::env::current_dir()
        .ok()
        .and_then(|d| std::fs::canonicalize(d).ok());
    let relative = match (absolute, here) {
        (Some(file), Some(here)) => relative_to(&file, &here),
        _ => path.to_path_buf(),
    };
    let parts: Vec<String> = relative
        .components()
        .filter(|c| !matches!(c, Component::CurDir))
        .map(|c| match c {
            Component::RootDir => String::new(),
            other => other.as_os_str().to_string_lossy().into_owned(),
        })
        .collect();
    parts.join("/")
}

/// `path` relative to `base` (both absolute and canonical), with `..` where needed.
fn relative_to(path: &Path, base: &Path) -> PathBuf {
    let path: Vec<Component> = path.components().collect();
    let base: Vec<Component> = base.components().collect();
    let common = path.iter().zip(&base).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return path.iter().collect();
    }
    let mut relative = PathBuf::new();
    for _ in common..base.len() {
        relative.push("..");
    }
    for part in &path[common..] {
        relative.push(part);
    }
    relative
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_are_written_as_the_names_they_are_read_from() {
        let names = crate::scenario::OUTPUT_KINDS.iter().copied().chain([
            "data",
            "summary",
            "scenario",
            "a-kind-of-tomorrow",
        ]);
        for name in names {
            let json = format!("\"{name}\"");
            let kind: ArtifactKind = serde_json::from_str(&json).unwrap();
            assert_eq!(serde_json::to_string(&kind).unwrap(), json);
        }
        let read = |name: &str| ArtifactKind::from(name.to_string());
        assert_eq!(read("phase"), ArtifactKind::Output("phase"));
        assert_eq!(read("summary"), ArtifactKind::Summary);
        assert_eq!(read("scenario"), ArtifactKind::Scenario);
        assert_eq!(read("gif"), ArtifactKind::Other("gif".into()));
    }

    #[test]
    fn manifest_names_are_recognised() {
        for name in [
            "manifest.json",
            "manifest-1-of-2.json",
            "manifest-10-of-12.json",
        ] {
            assert!(is_manifest_name(name), "{name}");
        }
        for name in [
            "manifest.json.part",
            "manifest-1-of-.json",
            "manifest-a-of-2.json",
            "manifest-1-2.json",
            "report.json",
        ] {
            assert!(!is_manifest_name(name), "{name}");
        }
    }

    #[test]
    fn a_manifest_that_is_not_json_says_so_and_where() {
        let folder = tempfile::tempdir().unwrap();
        let path = folder.path().join("manifest.json");
        std::fs::write(&path, "{not json").unwrap();
        let message = read_manifest(&path).unwrap_err().to_string();
        assert!(
            message.starts_with(&format!(
                "{}: not an armsim manifest: not valid JSON at line 1, column 2 (",
                path.display()
            )),
            "{message}"
        );
        std::fs::write(&path, "{}").unwrap();
        let message = read_manifest(&path).unwrap_err().to_string();
        assert!(message.contains("not an armsim manifest"), "{message}");
    }

    #[test]
    fn relative_paths_step_up_where_needed() {
        assert_eq!(
            relative_to(Path::new("/w/p/scenarios/a.toml"), Path::new("/w/p")),
            PathBuf::from("scenarios/a.toml")
        );
        assert_eq!(
            relative_to(Path::new("/w/q/a.toml"), Path::new("/w/p/r")),
            PathBuf::from("../../q/a.toml")
        );
    }

    #[test]
    fn a_scenario_is_named_the_same_however_it_is_typed() {
        let here = std::env::current_dir().unwrap();
        let typed = [
            PathBuf::from("scenarios/damped_driven.toml"),
            PathBuf::from("./scenarios/damped_driven.toml"),
            PathBuf::from("scenarios/../scenarios/damped_driven.toml"),
            here.join("scenarios/damped_driven.toml"),
        ];
        for path in typed {
            assert_eq!(
                scenario_name(&path),
                "scenarios/damped_driven.toml",
                "{}",
                path.display()
            );
        }
    }
}
