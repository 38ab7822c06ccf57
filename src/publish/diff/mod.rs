//! `armsim diff`: takes two output folders and gives, artifact by artifact, whether each is
//! identical, within tolerance, changed, missing or added, compared through their manifests
//! ([`compare_folders`]). What the files at a path are is decided once ([`Content`]), and
//! that chooses the comparison, whose findings are one [`Detail`]: pixel by pixel for a
//! PNG ([`raster`]), frame by frame for a GIF or an APNG ([`animation`]) or an MP4
//! ([`video`]), on the arithmetic of [`compare`]; by value for JSON ([`values`]: each
//! number that moved); line by line for the scenario text a render kept ([`text`]: a
//! unified diff); by bytes for the rest. [`report`] writes what changed.

pub mod animation;
pub mod compare;
pub mod content;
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

use crate::deadline::Cancel;
use crate::publish::manifest::{Artifact, ArtifactKind, read_folder};
use crate::publish::output::sha256;
use compare::{Comparison, Side};
pub use content::Content;

/// pytest-mpl's default tolerance: RMS on 0–255.
pub(crate) const DEFAULT_TOLERANCE: f64 = 2.0;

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
#[derive(Debug, Clone)]
pub struct Difference {
    /// Relative to both folders, `/`-separated.
    pub path: String,
    pub status: Status,
    /// The manifest's kind of the artifact (`frame`, `animation`, `scenario`, …).
    pub kind: ArtifactKind,
    /// What its files are, which decided how they were compared.
    pub content: Content,
    pub(crate) baseline_sha256: Option<String>,
    pub(crate) new_sha256: Option<String>,
    /// The pictures in the report folder (changed rasters and SVGs only), relative to it.
    pub images: Option<Images>,
    /// The legend entries a figure gained or lost (`legend: − "…"; + "…"`), from the
    /// manifests.
    pub legend: Option<String>,
    /// The render's warnings about the artifact that appeared or went away
    /// (`warnings: + "…"; − "…"`), from the manifests.
    pub warnings: Option<String>,
    /// What comparing the two files found, by their content.
    pub(crate) detail: Detail,
}

/// What comparing one artifact's two files found.
#[derive(Debug, Clone)]
pub enum Detail {
    /// One of the two files is missing.
    Absent,
    /// The two files are byte-equal (RMS 0, whatever their content).
    Identical,
    /// Rasters of one size and frame count compared pixel by pixel.
    Pixels {
        /// RMS over channels on 0–255 of the frame that differs most.
        rms: f64,
        /// That frame, from 0 (animations and videos).
        frame: Option<u64>,
        /// How a video's frames were judged (the codings' allowance).
        note: Option<String>,
        /// What the two pictures' layouts say about the difference (a plot or a legend
        /// that moved), when their boxes can be found.
        layout: Option<String>,
        /// The differing frames, kept for the report's pictures.
        frames: Option<Box<(image::RgbaImage, image::RgbaImage)>>,
    },
    /// Rasters that cannot be compared pixel by pixel: why (sizes or frame counts differ).
    Incomparable { reason: String },
    /// JSON files compared value by value.
    Values {
        /// How many values differ, or why none counts.
        reason: String,
        /// The values that differ beyond the summary tolerance; `None` when none does.
        changes: Option<Vec<values::ValueChange>>,
    },
    /// The scenario copies compared line by line.
    Text {
        /// That the scenario changed, or only its bytes.
        reason: String,
        /// The unified diff: what the input changed (`None` when only the bytes did).
        unified: Option<String>,
    },
    /// Files compared only by their bytes: why no more.
    Bytes { reason: String },
}

impl Difference {
    /// RMS over channels on 0–255 of the frame that differs most: 0 for byte-equal files,
    /// none when the files were not compared pixel by pixel.
    pub fn rms(&self) -> Option<f64> {
        match &self.detail {
            Detail::Identical => Some(0.0),
            Detail::Pixels { rms, .. } => Some(*rms),
            _ => None,
        }
    }

    /// The frame that differs most, from 0 (animations and videos).
    pub fn frame(&self) -> Option<u64> {
        match &self.detail {
            Detail::Pixels { frame, .. } => *frame,
            _ => None,
        }
    }

    /// Why the files were compared as they were, or could not be.
    pub fn reason(&self) -> Option<&str> {
        match &self.detail {
            Detail::Pixels { note, .. } => note.as_deref(),
            Detail::Incomparable { reason }
            | Detail::Values { reason, .. }
            | Detail::Text { reason, .. }
            | Detail::Bytes { reason } => Some(reason),
            Detail::Absent | Detail::Identical => None,
        }
    }

    /// The unified diff of a changed `scenario.toml`.
    pub fn text_diff(&self) -> Option<&str> {
        match &self.detail {
            Detail::Text { unified, .. } => unified.as_deref(),
            _ => None,
        }
    }

    /// The values of a JSON file that differ beyond the summary tolerance.
    pub fn values(&self) -> Option<&[values::ValueChange]> {
        match &self.detail {
            Detail::Values { changes, .. } => changes.as_deref(),
            _ => None,
        }
    }

    /// What the pictures' layouts say about the difference.
    pub fn layout(&self) -> Option<&str> {
        match &self.detail {
            Detail::Pixels { layout, .. } => layout.as_deref(),
            _ => None,
        }
    }

    /// The differing frames (baseline, new), taken out for the report's pictures.
    pub(crate) fn take_frames(&mut self) -> Option<(image::RgbaImage, image::RgbaImage)> {
        match &mut self.detail {
            Detail::Pixels { frames, .. } => frames.take().map(|frames| *frames),
            _ => None,
        }
    }
}

/// An entry of `report.json` as it is written: the fields every kind shares, then those
/// of its comparison, absent when it has none.
#[derive(Serialize)]
struct Entry<'a> {
    path: &'a str,
    status: Status,
    kind: &'a ArtifactKind,
    rms: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    frame: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<&'a str>,
    baseline_sha256: Option<&'a str>,
    new_sha256: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    images: Option<&'a Images>,
    #[serde(skip_serializing_if = "Option::is_none")]
    text_diff: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    values: Option<&'a [values::ValueChange]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    layout: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    legend: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    warnings: Option<&'a str>,
}

impl Serialize for Difference {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        Entry {
            path: &self.path,
            status: self.status,
            kind: &self.kind,
            rms: self.rms(),
            frame: self.frame(),
            reason: self.reason(),
            baseline_sha256: self.baseline_sha256.as_deref(),
            new_sha256: self.new_sha256.as_deref(),
            images: self.images.as_ref(),
            text_diff: self.text_diff(),
            values: self.values(),
            layout: self.layout(),
            legend: self.legend.as_deref(),
            warnings: self.warnings.as_deref(),
        }
        .serialize(serializer)
    }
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
/// `cancel` stops the comparison between files (`Err(Stopped::TimedOut)`), and bounds the
/// search for the shortest line diff of a scenario copy ([`text::unified`]).
pub fn compare_folders(
    baseline: &Path,
    new: &Path,
    tolerance: Tolerances,
    cancel: Cancel,
) -> Result<Vec<Difference>, Stopped> {
    let lock = |folder: &Path| {
        crate::publish::lock::folder_shared(folder)
            .map_err(|e| Stopped::Input(vec![InputError(e.to_string())]))
    };
    let _locks = (lock(baseline)?, lock(new)?);
    compare_unlocked(baseline, new, tolerance, cancel)
}

/// Why [`compare_folders`] gave no differences.
#[derive(Debug)]
pub enum Stopped {
    /// Problems with the input, one line each.
    Input(Vec<InputError>),
    /// The time limit ran out.
    TimedOut,
}

fn compare_unlocked(
    baseline: &Path,
    new: &Path,
    tolerance: Tolerances,
    cancel: Cancel,
) -> Result<Vec<Difference>, Stopped> {
    let entries = |folder: &Path| read_folder(folder).map_err(|e| InputError(e.to_string()));
    let (a, b) = match (entries(baseline), entries(new)) {
        (Ok(a), Ok(b)) => (a, b),
        (a, b) => {
            return Err(Stopped::Input(dedup(
                a.err().into_iter().chain(b.err()).collect(),
            )));
        }
    };
    let until = text::search_until(cancel);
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
        .map(|(path, (a, b))| {
            cancel.check().map_err(|_| InputError("timed out".into()))?;
            compare_one(path, [baseline, new], [*a, *b], tolerance, until)
        })
        .collect();
    if cancel.is_cancelled() {
        return Err(Stopped::TimedOut);
    }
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
        Err(Stopped::Input(dedup(problems)))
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

/// Compares the files at `path` of the two folders (`a`, `b`: their manifest entries).
fn compare_one(
    path: &str,
    [baseline, new]: [&Path; 2],
    [a, b]: [Option<&Artifact>; 2],
    tolerance: Tolerances,
    until: std::time::Instant,
) -> Result<Difference, InputError> {
    let bytes_a = a.map(|_| read(baseline, path)).transpose()?;
    let bytes_b = b.map(|_| read(new, path)).transpose()?;
    let mut difference = Difference {
        path: path.to_string(),
        status: Status::Identical,
        kind: a
            .or(b)
            .map_or_else(|| ArtifactKind::Other(String::new()), |e| e.kind.clone()),
        content: Content::of(
            path,
            [a.map(|e| &e.kind), b.map(|e| &e.kind)],
            [bytes_a.as_deref(), bytes_b.as_deref()],
        ),
        baseline_sha256: bytes_a.as_deref().map(sha256),
        new_sha256: bytes_b.as_deref().map(sha256),
        images: None,
        legend: None,
        warnings: legend::warnings(a, b),
        detail: Detail::Absent,
    };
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
        difference.detail = Detail::Identical;
        return Ok(difference);
    }
    difference.legend = legend::change(a, b);
    let bytes = [bytes_a.as_slice(), bytes_b.as_slice()];
    let (status, detail) = match difference.content {
        Content::Json => values::compare_files(bytes, tolerance.summary).unwrap_or_else(by_bytes),
        Content::ScenarioText => (Status::Changed, text::compare_copies(path, bytes, until)),
        Content::Still | Content::Animation(_) | Content::Video => {
            let folders = [baseline, new];
            compare_pixels(path, difference.content, folders, [a, b], bytes, tolerance)?
        }
        Content::Vector(_) | Content::Table | Content::Other => by_bytes(),
    };
    difference.status = status;
    difference.detail = detail;
    Ok(difference)
}

/// Files that differ and are compared no further.
fn by_bytes() -> (Status, Detail) {
    let reason = "not a raster: only byte-equal files match".into();
    (Status::Changed, Detail::Bytes { reason })
}

/// Two rasters of `content` at `path`, pixel by pixel (frame by frame for an animation or
/// a video); a file that does not decode is a problem with the input of its folder.
fn compare_pixels(
    path: &str,
    content: Content,
    folders: [&Path; 2],
    entries: [Option<&Artifact>; 2],
    bytes: [&[u8]; 2],
    tolerance: Tolerances,
) -> Result<(Status, Detail), InputError> {
    let [baseline, new] = bytes;
    let compared = match content {
        Content::Video => video::compare(baseline, new),
        Content::Animation(kind) => animation::compare_animation(baseline, new, kind),
        _ => raster::compare_still(baseline, new),
    };
    // An MP4's frames differ by more than its pictures do: each coding adds its error.
    let (rms_tolerance, note) = if content == Content::Video {
        let quality = |side: usize| entries[side].and_then(|entry| entry.quality);
        let allowance = video::allowance(quality(0), quality(1));
        let note = format!(
            "decoded H.264 frames: tolerance {} + {allowance:.1} for the two codings' error",
            crate::publish::html::number(tolerance.rms)
        );
        (tolerance.rms + allowance, Some(note))
    } else {
        (tolerance.rms, None)
    };
    let unreadable = |folder: &Path, e: compare::DecodeError| {
        InputError(format!("{}: {e}", folder.join(path).display()))
    };
    let (rms, frame, baseline, new) = match compared {
        Err(Side::Baseline(e)) => return Err(unreadable(folders[0], e)),
        Err(Side::New(e)) => return Err(unreadable(folders[1], e)),
        Ok(Comparison::Incomparable(reason)) => {
            return Ok((Status::Changed, Detail::Incomparable { reason }));
        }
        Ok(Comparison::Compared {
            rms,
            frame,
            baseline,
            new,
            ..
        }) => (rms, frame, baseline, new),
    };
    let frame = matches!(content, Content::Animation(_) | Content::Video).then_some(frame);
    let detail = |layout, frames| Detail::Pixels {
        rms,
        frame,
        note: note.clone(),
        layout,
        frames,
    };
    if rms <= rms_tolerance {
        return Ok((Status::WithinTolerance, detail(None, None)));
    }
    let layout = layout::explain(&baseline, &new, rms_tolerance);
    Ok((
        Status::Changed,
        detail(layout, Some(Box::new((baseline, new)))),
    ))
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
