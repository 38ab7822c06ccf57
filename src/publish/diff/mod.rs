//! `armsim diff`: takes two output folders and gives, artifact by artifact, whether each is
//! identical, within tolerance, changed, missing or added, compared through their manifests
//! ([`compare_folders`]), pixel by pixel where they are rasters ([`raster`] for a PNG,
//! [`animation`] frame by frame for a GIF, on the arithmetic of [`compare`]), by value
//! where they are JSON ([`values`]: each number that moved), line by line where they are
//! the scenario text a render kept ([`text`]: a unified diff), and the report of what
//! changed ([`report`]).

pub mod animation;
pub mod compare;
pub mod layout;
pub mod legend;
pub mod raster;
pub mod report;
pub mod text;
pub mod values;
pub mod video;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Serialize;

use crate::publish::manifest::{Artifact, read_folder};
use crate::publish::output::sha256;
use compare::{Comparison, Side};

/// pytest-mpl's default tolerance: RMS on 0–255.
pub const DEFAULT_TOLERANCE: f64 = 2.0;

/// How far two artifacts may differ and still match.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Rasters: the largest RMS over channels on 0–255.
    pub rms: f64,
    /// JSON files: the largest relative change of a number, |a − b| / max(|a|, |b|)
    /// (0: exact).
    pub summary: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rms: DEFAULT_TOLERANCE,
            summary: 0.0,
        }
    }
}

/// What happened to one artifact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    Changed,
    Missing,
    Added,
    WithinTolerance,
    Identical,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Identical => "identical",
            Status::WithinTolerance => "within-tolerance",
            Status::Changed => "changed",
            Status::Missing => "missing",
            Status::Added => "added",
        }
    }

    /// Whether this status fails the comparison (exit 1).
    pub fn fails(self) -> bool {
        matches!(self, Status::Changed | Status::Missing)
    }
}

/// One artifact compared: the entries of `report.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Difference {
    /// Relative to both folders, `/`-separated.
    pub path: String,
    pub status: Status,
    pub kind: String,
    /// RMS over channels on 0–255 of the frame that differs most (rasters of one size and
    /// frame count; 0 for identical files).
    pub rms: Option<f64>,
    /// That frame, from 0 (GIFs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame: Option<u64>,
    /// Why a raster could not be compared pixel by pixel, or that a file is not a raster.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    pub baseline_sha256: Option<String>,
    pub new_sha256: Option<String>,
    /// The pictures in the report folder (changed rasters only), relative to it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub images: Option<Images>,
    /// The unified diff of a changed `scenario.toml`: what the input changed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub text_diff: Option<String>,
    /// The values of a JSON file (`summary.json`) that differ beyond the summary tolerance.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<values::ValueChange>>,
    /// What the two pictures' layouts say about the difference (a plot or a legend that
    /// moved), when their boxes can be found.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layout: Option<String>,
    /// The legend entries a figure gained or lost (`legend: − "…"; + "…"`), from the
    /// manifests.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub legend: Option<String>,
    /// The differing frames, kept for the report's pictures.
    #[serde(skip)]
    pub frames: Option<(image::RgbaImage, image::RgbaImage)>,
}

/// Where the report put an artifact's pictures, relative to the report folder.
#[derive(Debug, Clone, Serialize)]
pub struct Images {
    pub baseline: String,
    pub new: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diff: Option<String>,
}

/// A problem with the input: one line naming the file (exit 2).
#[derive(Debug, thiserror::Error)]
#[error("{}", crate::message::one_line(.0))]
pub struct InputError(pub String);

/// Compares every artifact of the manifests of `baseline` and `new`, matched by path, in
/// path order, holding each folder's lock shared so that no render rewrites its manifests
/// or deletes its files meanwhile. Problems with the input are all returned, one line each.
pub fn compare_folders(
    baseline: &Path,
    new: &Path,
    tolerance: Tolerances,
) -> Result<Vec<Difference>, Vec<InputError>> {
    let lock = |folder: &Path| {
        crate::publish::lock::folder_shared(folder).map_err(|e| vec![InputError(e.to_string())])
    };
    let _locks = (lock(baseline)?, lock(new)?);
    compare_unlocked(baseline, new, tolerance)
}

fn compare_unlocked(
    baseline: &Path,
    new: &Path,
    tolerance: Tolerances,
) -> Result<Vec<Difference>, Vec<InputError>> {
    let entries = |folder: &Path| read_folder(folder).map_err(|e| InputError(e.to_string()));
    let (a, b) = match (entries(baseline), entries(new)) {
        (Ok(a), Ok(b)) => (a, b),
        (a, b) => return Err(dedup(a.err().into_iter().chain(b.err()).collect())),
    };
    // Every path of either folder, in path order, with its entry on each side.
    let mut paths: BTreeMap<&str, (Option<&Artifact>, Option<&Artifact>)> = BTreeMap::new();
    for entry in &a {
        paths.entry(&entry.path).or_default().0 = Some(entry);
    }
    for entry in &b {
        paths.entry(&entry.path).or_default().1 = Some(entry);
    }
    let paths: Vec<_> = paths.into_iter().collect();
    let results: Vec<Result<Difference, InputError>> = paths
        .par_iter()
        .map(|(path, (a, b))| compare_one(path, baseline, new, *a, *b, tolerance))
        .collect();
    let mut differences = Vec::new();
    let mut problems = Vec::new();
    for result in results {
        match result {
            Ok(difference) => differences.push(difference),
            Err(problem) => problems.push(problem),
        }
    }
    if problems.is_empty() {
        Ok(differences)
    } else {
        Err(dedup(problems))
    }
}

/// `problems` without repeats (`diff A A` finds each problem of A twice), in order.
fn dedup(problems: Vec<InputError>) -> Vec<InputError> {
    let mut seen = std::collections::HashSet::new();
    problems
        .into_iter()
        .filter(|p| seen.insert(p.0.clone()))
        .collect()
}

/// Reads file `path` of output folder `folder`: only a regular file inside it, following no
/// link, at most [`MAX_READ_BYTES`](crate::publish::confined::MAX_READ_BYTES) (1 GiB).
pub fn read(folder: &Path, path: &str) -> Result<Vec<u8>, InputError> {
    let file: PathBuf = folder.join(path);
    crate::publish::confined::read(folder, &file, crate::publish::confined::MAX_READ_BYTES).map_err(
        |e| {
            InputError(format!(
                "{}: cannot read: {e} (the manifest lists it)",
                file.display()
            ))
        },
    )
}

fn compare_one(
    path: &str,
    baseline: &Path,
    new: &Path,
    a: Option<&Artifact>,
    b: Option<&Artifact>,
    tolerance: Tolerances,
) -> Result<Difference, InputError> {
    let kind = a.or(b).map(|e| e.kind.to_string()).unwrap_or_default();
    let mut difference = Difference {
        path: path.to_string(),
        status: Status::Identical,
        kind,
        rms: None,
        frame: None,
        reason: None,
        baseline_sha256: None,
        new_sha256: None,
        images: None,
        text_diff: None,
        values: None,
        layout: None,
        legend: None,
        frames: None,
    };
    let bytes_a = a.map(|_| read(baseline, path)).transpose()?;
    let bytes_b = b.map(|_| read(new, path)).transpose()?;
    difference.baseline_sha256 = bytes_a.as_deref().map(sha256);
    difference.new_sha256 = bytes_b.as_deref().map(sha256);
    let (bytes_a, bytes_b) = match (bytes_a, bytes_b) {
        (Some(x), Some(y)) => (x, y),
        (Some(_), None) => {
            difference.status = Status::Missing;
            return Ok(difference);
        }
        _ => {
            difference.status = Status::Added;
            return Ok(difference);
        }
    };
    if difference.baseline_sha256 == difference.new_sha256 {
        difference.rms = Some(0.0);
        return Ok(difference);
    }
    difference.status = Status::Changed;
    difference.legend = legend::change(a, b);
    if is_json(path)
        && let (Ok(x), Ok(y)) = (
            serde_json::from_slice::<serde_json::Value>(&bytes_a),
            serde_json::from_slice::<serde_json::Value>(&bytes_b),
        )
    {
        let changes = values::compare(&x, &y, tolerance.summary);
        if changes.is_empty() {
            difference.status = Status::WithinTolerance;
            difference.reason = Some(if tolerance.summary == 0.0 {
                "the same values, written differently".into()
            } else {
                "every number within the summary tolerance".into()
            });
        } else {
            difference.reason = Some(format!(
                "{} {}",
                crate::message::count(changes.len(), "value"),
                if changes.len() == 1 {
                    "differs"
                } else {
                    "differ"
                }
            ));
            difference.values = Some(changes);
        }
        return Ok(difference);
    }
    if is_scenario(a, b) {
        let text = |bytes: &[u8]| String::from_utf8_lossy(bytes).into_owned();
        let name = |side: &str| format!("{side}/{path}");
        difference.text_diff = text::unified(
            &text(&bytes_a),
            &text(&bytes_b),
            &name("baseline"),
            &name("new"),
        );
        difference.reason = Some(if difference.text_diff.is_some() {
            "the scenario changed".into()
        } else {
            "the scenario's lines are the same, its bytes not (line endings?)".into()
        });
        return Ok(difference);
    }
    // An MP4's frames differ by more than its pictures do: each coding adds its error.
    let mut tolerance = tolerance;
    if raster::is_video(path) {
        let allowance = video::allowance(a.and_then(|e| e.quality), b.and_then(|e| e.quality));
        difference.reason = Some(format!(
            "decoded H.264 frames: tolerance {} + {allowance:.1} for the two codings' error",
            crate::publish::html::number(tolerance.rms)
        ));
        tolerance.rms += allowance;
    } else if !raster::is_raster(path) {
        difference.reason = Some("not a raster: only byte-equal files match".into());
        return Ok(difference);
    }
    let unreadable = |folder: &Path, e: compare::DecodeError| {
        InputError(format!("{}: {e}", folder.join(path).display()))
    };
    match raster::compare(path, &bytes_a, &bytes_b) {
        Err(Side::Baseline(e)) => return Err(unreadable(baseline, e)),
        Err(Side::New(e)) => return Err(unreadable(new, e)),
        Ok(Comparison::Incomparable(reason)) => difference.reason = Some(reason),
        Ok(Comparison::Compared {
            rms,
            frame,
            baseline,
            new,
            ..
        }) => {
            difference.rms = Some(rms);
            difference.frame = raster::is_animation(path, &bytes_a, &bytes_b).then_some(frame);
            if rms <= tolerance.rms {
                difference.status = Status::WithinTolerance;
            } else {
                difference.layout = layout::explain(&baseline, &new, tolerance.rms);
                difference.frames = Some((baseline, new));
            }
        }
    }
    Ok(difference)
}

/// Whether `path` names a JSON file, compared by value.
pub fn is_json(path: &str) -> bool {
    path.to_ascii_lowercase().ends_with(".json")
}

/// Whether the entries are the copy of the scenario a render kept, compared line by line.
fn is_scenario(a: Option<&Artifact>, b: Option<&Artifact>) -> bool {
    [a, b]
        .into_iter()
        .flatten()
        .all(|e| e.kind == crate::publish::manifest::ArtifactKind::Scenario)
}

/// Counts of each status, in the order [`Status`] lists them.
pub fn counts(differences: &[Difference]) -> Vec<(Status, usize)> {
    [
        Status::Changed,
        Status::Missing,
        Status::Added,
        Status::WithinTolerance,
        Status::Identical,
    ]
    .into_iter()
    .map(|s| (s, differences.iter().filter(|d| d.status == s).count()))
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn videos_are_decoded_not_compared_by_bytes() {
        assert!(raster::is_video("s/ARM.mp4") && !raster::is_raster("s/arm.mp4"));
    }
}
