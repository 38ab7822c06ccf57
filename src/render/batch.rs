//! Folders of scenarios rendered in parallel, shards of them, and the manifest of
//! everything written.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::{
    Artifact, ArtifactKind, RenderError, render_scenario_warned, scenario_folder, work_units,
};
use crate::deadline::Cancel;
use crate::publish::confined;
use crate::publish::lock::{self, Deadline};
use crate::publish::manifest::{manifest_files, read_manifest, scenario_name, write_manifest};
use crate::publish::output::{OutputError, remove_stale_parts, write_inside};
use crate::scenario::{Scenario, ScenarioError};
use crate::simulate::{RunError, simulate};

/// The K-th of N deterministic slices of a scenario list (K from 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Whether the `position`-th scenario of the sorted list is in this shard.
    pub fn contains(&self, position: usize) -> bool {
        position % self.count == self.index - 1
    }
}

/// One scenario's artifacts and the warnings of its outputs.
type Rendered = (Vec<Artifact>, Vec<String>);

/// How a batch went.
#[derive(Debug, Default)]
pub struct BatchReport {
    /// Scenarios rendered completely.
    pub rendered: usize,
    /// One line per scenario that could not be used (exit 2).
    pub invalid: Vec<String>,
    /// One line per scenario that failed while rendering (exit 1).
    pub failed: Vec<String>,
    /// One line per plain number of a scenario that reads like a slip of units
    /// ([`Scenario::warnings`]), then per output that left something out for want of room,
    /// scenario by scenario (exit 0).
    pub warnings: Vec<String>,
    /// Every artifact of the scenarios rendered, in scenario and output order.
    pub artifacts: Vec<Artifact>,
    /// The gallery written: its file and the scenarios it shows.
    pub gallery: crate::publish::gallery::GalleryReport,
}

/// Renders `files` (sorted, then sliced by `shard`), each with the `--set` assignments
/// `sets` applied, into `out`, `jobs` at a time, and updates the manifests and the gallery.
/// `progress` receives the total work once, then each unit done.
pub fn render_batch(
    files: &[PathBuf],
    sets: &[&str],
    out: &Path,
    shard: Option<Shard>,
    timeout: Option<std::time::Duration>,
    progress: &(dyn Fn(ProgressEvent<'_>) + Sync),
) -> Result<BatchReport, RenderError> {
    let mut files: Vec<PathBuf> = files.to_vec();
    files.sort();
    files.dedup();
    let selected: Vec<PathBuf> = files
        .into_iter()
        .enumerate()
        .filter(|(position, _)| shard.is_none_or(|s| s.contains(*position)))
        .map(|(_, file)| file)
        .collect();
    let mut report = BatchReport::default();
    let mut scenarios = Vec::new();
    let mut folders: HashMap<PathBuf, PathBuf> = HashMap::new();
    for file in &selected {
        match super::load_for_render(file, sets) {
            Err(errors) => report
                .invalid
                .extend(errors.iter().map(ToString::to_string)),
            Ok(scenario) => {
                let folder = scenario_folder(out, file);
                if let Some(first) = folders.get(&folder) {
                    report.invalid.push(
                        ScenarioError {
                            file: file.clone(),
                            field: String::new(),
                            message: format!(
                                "renders into {} like {}; rename one of them",
                                folder.display(),
                                first.display()
                            ),
                        }
                        .to_string(),
                    );
                    continue;
                }
                folders.insert(folder, file.clone());
                scenarios.push(scenario);
            }
        }
    }
    render_loaded(&scenarios, out, shard, timeout, progress, report)
}

/// Renders scenarios already loaded (from files or from text) into `out` as
/// [`render_batch`] renders files: each into its folder (named after its file's stem), with
/// its summary, its kept scenario text, the manifest entries and the gallery. Scenarios
/// whose folders coincide are the caller's to keep apart.
pub fn render_scenarios(
    scenarios: &[Scenario],
    out: &Path,
    timeout: Option<std::time::Duration>,
    progress: &(dyn Fn(ProgressEvent<'_>) + Sync),
) -> Result<BatchReport, RenderError> {
    render_loaded(
        scenarios,
        out,
        None,
        timeout,
        progress,
        BatchReport::default(),
    )
}

fn render_loaded(
    scenarios: &[Scenario],
    out: &Path,
    shard: Option<Shard>,
    timeout: Option<std::time::Duration>,
    progress: &(dyn Fn(ProgressEvent<'_>) + Sync),
    mut report: BatchReport,
) -> Result<BatchReport, RenderError> {
    if scenarios.is_empty() {
        // Nothing valid to render: nothing is written, not even a manifest.
        return Ok(report);
    }
    std::fs::create_dir_all(out).map_err(|reason| OutputError {
        path: out.to_path_buf(),
        reason: match std::fs::metadata(out) {
            Ok(m) if !m.is_dir() => std::io::Error::other(
                "is a file, not a folder (--out names the folder the render goes in)",
            ),
            _ => reason,
        },
    })?;
    progress(ProgressEvent::Total {
        units: scenarios.iter().map(work_units).sum(),
        scenarios: scenarios.len(),
    });
    let own_manifest = out.join(manifest_name(shard));
    let results: Vec<Result<Rendered, RenderError>> = scenarios
        .par_iter()
        .map(|scenario| {
            // Each scenario's time limit starts when its own rendering does, and covers
            // waiting for another render's locks.
            let cancel = Cancel::at(timeout.map(Deadline::after));
            let result = render_locked(scenario, out, &own_manifest, cancel, progress);
            progress(ProgressEvent::ScenarioFinished);
            result
        })
        .collect();
    for (scenario, result) in scenarios.iter().zip(results) {
        // Said whether or not the run went well: a wrong start may be why it failed.
        report
            .warnings
            .extend(scenario.warnings.iter().map(ToString::to_string));
        match result {
            Ok((artifacts, warnings)) => {
                report.rendered += 1;
                report.artifacts.extend(artifacts);
                report.warnings.extend(warnings);
            }
            Err(error) => report.failed.push(error.to_string()),
        }
    }
    // A gallery that cannot be written fails the batch beside the scenarios' own failures,
    // which are still told (a full disk fails both).
    match write_gallery_locked(out, timeout.map(Deadline::after)) {
        Ok(gallery) => report.gallery = gallery,
        Err(error) => report.failed.push(error.to_string()),
    }
    Ok(report)
}

/// Rebuilds the gallery of `out` under the folder's lock.
fn write_gallery_locked(
    out: &Path,
    deadline: Option<Deadline>,
) -> Result<crate::publish::gallery::GalleryReport, RenderError> {
    let _lock = lock::folder(out, deadline)?;
    Ok(crate::publish::gallery::write_gallery(out)?)
}

/// Renders one scenario under its folder's lock: the folder's entries are taken out of the
/// manifests before any of its files is replaced (kept aside in [`set_aside`]'s file, so
/// that a render after a kill still knows them), leftover `.part` files are removed, the
/// outputs and `summary.json` written, the manifests updated, and only then files the
/// previous render of this folder wrote and this one did not deleted. So a manifest never
/// lists a file that is gone or that differs from its entry, whenever the render is killed
/// (it may miss entries). After a failure the folder keeps the previous entries whose
/// files are still on disk as listed. Waits for other renders' locks end when `cancel`
/// says so, as the rendering does.
fn render_locked(
    scenario: &Scenario,
    out: &Path,
    own_manifest: &Path,
    cancel: Cancel,
    progress: &(dyn Fn(ProgressEvent<'_>) + Sync),
) -> Result<Rendered, RenderError> {
    let folder = scenario_folder(out, &scenario.path);
    let relative = folder
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    confined::create_dirs(out, &folder).map_err(|reason| OutputError {
        path: folder.clone(),
        reason,
    })?;
    let deadline = cancel.deadline();
    let _lock = lock::scenario(out, &relative, deadline, |folder| {
        progress(ProgressEvent::Waiting(folder))
    })?;
    let aside = set_aside(out, &relative);
    let previous = {
        let _lock = lock::folder(out, deadline)?;
        let previous = previous_entries(out, &relative, &aside)?;
        if !previous.is_empty() {
            // Before any file is replaced, under the lock: the entries go from the
            // manifests (a render killed from here on leaves none that lies), and what
            // they listed stays known, for the stale files' deletion.
            write_manifest(&aside, &previous)?;
            drop_folder(out, &relative)?;
        }
        previous
    };
    let result = render_scenario_warned(scenario, &folder, &relative, cancel, &|done| {
        progress(ProgressEvent::Done(done))
    })
    .and_then(|(mut artifacts, warnings)| {
        artifacts.push(write_summary(scenario, cancel, out, &folder, &relative)?);
        artifacts.push(write_input(scenario, out, &folder, &relative)?);
        Ok((artifacts, warnings))
    });
    let listed = match &result {
        Ok((artifacts, _)) => artifacts.clone(),
        Err(_) => still_on_disk(out, &previous),
    };
    // The work is done: this wait has no deadline, so the manifest always follows the disk
    // (it is only as long as another render's manifest update or a `diff` reading).
    let _lock = lock::folder(out, None)?;
    update_manifests(out, own_manifest, &relative, &listed)?;
    let stale = remove_stale_files(out, &folder, &previous, &listed);
    // Kept until now for a kill; a deletion refused (under a linked folder) is forgotten,
    // as the manifest forgot it, or every next render would fail on it again.
    let forgotten = confined::remove_file(out, &aside).map_err(|reason| OutputError {
        path: aside.clone(),
        reason,
    });
    stale?;
    forgotten?;
    result
}

/// Where a render keeps the entries it took out of the manifests of `out` for scenario
/// folder `relative` while it replaces their files (a manifest's format, in the folder of
/// the locks); removed once the render has put its own entries in place and deleted the
/// stale files. Its 11 bytes after the name and the 13 of its temporary name fit the
/// longest name ([`crate::names::MAX_NAME_BYTES`]) in 255.
fn set_aside(out: &Path, relative: &str) -> PathBuf {
    out.join(lock::LOCKS).join(format!("{relative}.prior.json"))
}

/// The entries of scenario folder `relative` in every manifest of `out`, then those a
/// killed render set aside in `aside` that no manifest lists: every file a previous render
/// of the folder may have left.
fn previous_entries(
    out: &Path,
    relative: &str,
    aside: &Path,
) -> Result<Vec<Artifact>, RenderError> {
    let mut entries = folder_entries(out, relative)?;
    let listed: std::collections::HashSet<String> =
        entries.iter().map(|e| e.path.clone()).collect();
    let kept = read_manifest(aside)?
        .into_iter()
        .filter(|e| e.folder() == relative && !listed.contains(&e.path));
    entries.extend(kept);
    Ok(entries)
}

/// Takes scenario folder `relative` out of every manifest of `out` that lists it.
fn drop_folder(out: &Path, relative: &str) -> Result<(), RenderError> {
    for file in manifest_files(out)? {
        let entries = read_manifest(&file)?;
        let kept: Vec<Artifact> = entries
            .iter()
            .filter(|e| e.folder() != relative)
            .cloned()
            .collect();
        if kept.len() != entries.len() {
            remove_stale_parts(&file);
            write_manifest(&file, &kept)?;
        }
    }
    Ok(())
}

/// The entries of `previous` whose files are still in `out` as listed (same size and
/// SHA-256): what a failed render leaves the manifest.
fn still_on_disk(out: &Path, previous: &[Artifact]) -> Vec<Artifact> {
    previous
        .iter()
        .filter(|entry| {
            confined::read(out, &out.join(&entry.path), confined::MAX_READ_BYTES).is_ok_and(
                |bytes| {
                    bytes.len() as u64 == entry.bytes
                        && crate::publish::output::sha256(&bytes) == entry.sha256
                },
            )
        })
        .cloned()
        .collect()
}

/// The scenario's `summary.json`: the `simulate --summary` contract (10 s window), with
/// the scenario named as manifests name it.
fn write_summary(
    scenario: &Scenario,
    cancel: Cancel,
    out: &Path,
    folder: &Path,
    relative: &str,
) -> Result<Artifact, RenderError> {
    let mut summary = simulate(scenario, SUMMARY_WINDOW, cancel, |_| Ok::<(), RunError>(()))
        .map_err(|error| match error.reason {
            crate::ode::SolverError::TimedOut { t } => {
                RenderError::TimedOut(crate::deadline::TimedOut {
                    file: scenario.path.display().to_string(),
                    limit: cancel.limit(),
                    doing: format!(
                        "simulating {SUMMARY_FILE} (at t = {t:.3} s of {} s)",
                        scenario.frame_clock().end()
                    ),
                })
            }
            _ => RenderError::Run(error),
        })?;
    summary.scenario = scenario_name(&scenario.path);
    let mut json = serde_json::to_string_pretty(&summary).map_err(|e| RenderError::Artifact {
        file: scenario.path.display().to_string(),
        output: SUMMARY_FILE.into(),
        reason: e.to_string(),
    })?;
    json.push('\n');
    write_inside(out, &folder.join(SUMMARY_FILE), json.as_bytes())?;
    let path = format!("{relative}/{SUMMARY_FILE}");
    Ok(Artifact::file(
        summary.scenario,
        ArtifactKind::Summary,
        path,
        json.as_bytes(),
    ))
}

/// The scenario's `scenario.toml`: a byte-for-byte copy of the text it was rendered from,
/// so that the folder says what made it and `diff` can show how two inputs differ. A
/// file rather than text inside `summary.json`: it reads (and renders) as the scenario
/// itself, and the manifest's SHA-256 of it is the input's hash.
fn write_input(
    scenario: &Scenario,
    out: &Path,
    folder: &Path,
    relative: &str,
) -> Result<Artifact, RenderError> {
    let bytes = scenario.text.as_bytes();
    let name = crate::names::INPUT_FILE;
    write_inside(out, &folder.join(name), bytes)?;
    let mut artifact = Artifact::file(
        scenario_name(&scenario.path),
        ArtifactKind::Scenario,
        format!("{relative}/{name}"),
        bytes,
    );
    // The scenario's own warnings, without the file their printed lines start with.
    let prefix = format!("{}: ", scenario.path.display());
    artifact.warnings = scenario
        .warnings
        .iter()
        .map(|w| {
            let line = w.to_string();
            line.strip_prefix(&prefix).unwrap_or(&line).to_string()
        })
        .collect();
    Ok(artifact)
}

/// The file every render writes beside a scenario's outputs.
pub(crate) const SUMMARY_FILE: &str = "summary.json";

/// The averaging window of `summary.json`'s terminal velocities, s (`simulate`'s default).
pub(crate) const SUMMARY_WINDOW: f64 = 10.0;

/// The entries of scenario folder `relative` in every manifest of `out`.
fn folder_entries(out: &Path, relative: &str) -> Result<Vec<Artifact>, RenderError> {
    let mut entries = Vec::new();
    for file in manifest_files(out)? {
        entries.extend(
            read_manifest(&file)?
                .into_iter()
                .filter(|e| e.folder() == relative),
        );
    }
    Ok(entries)
}

/// Deletes what `previous` lists and `written` does not, and folders that leaves empty
/// inside the scenario folder, following no link ([`confined::remove_file`]: an entry
/// under a linked folder is refused, a link itself removed). A file already gone is fine.
fn remove_stale_files(
    out: &Path,
    folder: &Path,
    previous: &[Artifact],
    written: &[Artifact],
) -> Result<(), OutputError> {
    let kept: std::collections::HashSet<&str> = written.iter().map(|a| a.path.as_str()).collect();
    for entry in previous {
        if kept.contains(entry.path.as_str()) {
            continue;
        }
        let path = out.join(&entry.path);
        confined::remove_file(out, &path).map_err(|reason| OutputError {
            path: path.clone(),
            reason,
        })?;
        let mut parent = path.parent();
        while let Some(dir) = parent {
            // `remove_dir` removes only an empty folder, never a link's target.
            if dir == folder || !dir.starts_with(folder) || std::fs::remove_dir(dir).is_err() {
                break;
            }
            parent = dir.parent();
        }
    }
    Ok(())
}

/// Puts `artifacts` as folder `relative`'s entries in `own_manifest`, and takes that folder
/// out of every other manifest of `out`.
fn update_manifests(
    out: &Path,
    own_manifest: &Path,
    relative: &str,
    artifacts: &[Artifact],
) -> Result<(), RenderError> {
    // What a killed earlier write of the manifest or the gallery left, under the lock.
    remove_stale_parts(own_manifest);
    remove_stale_parts(&out.join(crate::names::GALLERY_FILE));
    let mut files = manifest_files(out)?;
    if !files.iter().any(|f| f == own_manifest) {
        files.push(own_manifest.to_path_buf());
    }
    for file in files {
        let entries = read_manifest(&file)?;
        let mut kept: Vec<Artifact> = entries
            .iter()
            .filter(|e| e.folder() != relative)
            .cloned()
            .collect();
        if file == own_manifest {
            kept.extend(artifacts.iter().cloned());
        } else if kept.len() == entries.len() {
            continue;
        }
        write_manifest(&file, &kept)?;
    }
    Ok(())
}

/// `manifest.json`, or `manifest-K-of-N.json` for a shard so that shards sharing an output
/// folder do not overwrite each other's.
pub fn manifest_name(shard: Option<Shard>) -> String {
    match shard {
        None => "manifest.json".into(),
        Some(s) => format!("manifest-{}-of-{}.json", s.index, s.count),
    }
}

/// What a batch tells its progress display.
#[derive(Debug, Clone, Copy)]
pub enum ProgressEvent<'a> {
    /// The work there is: frames and stills, in this many scenarios.
    Total { units: u64, scenarios: usize },
    /// This much more is done.
    Done(u64),
    /// One more scenario is done.
    ScenarioFinished,
    /// Another render is writing this scenario folder; this one waits for it.
    Waiting(&'a Path),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_are_disjoint_and_cover_the_list() {
        for count in 1..6 {
            let mut seen = vec![0; 23];
            for index in 1..=count {
                let shard = Shard { index, count };
                for (position, hits) in seen.iter_mut().enumerate() {
                    if shard.contains(position) {
                        *hits += 1;
                    }
                }
            }
            assert!(seen.iter().all(|&hits| hits == 1), "{count}: {seen:?}");
        }
    }
}
