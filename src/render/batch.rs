//! Folders of scenarios rendered in parallel, shards of them, and the manifest of
//! everything written.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::{Artifact, RenderError, render_scenario, scenario_folder, work_units};
use crate::output::{OutputError, write_file};
use crate::scenario::{Scenario, ScenarioError};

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

/// How a batch went.
#[derive(Debug, Default)]
pub struct BatchReport {
    /// Scenarios rendered completely.
    pub rendered: usize,
    /// One line per scenario that could not be used (exit 2).
    pub invalid: Vec<String>,
    /// One line per scenario that failed while rendering (exit 1).
    pub failed: Vec<String>,
    /// Every artifact of the scenarios rendered, in scenario and output order.
    pub artifacts: Vec<Artifact>,
}

/// Renders `files` (sorted, then sliced by `shard`) into `out`, `jobs` at a time, and
/// writes the manifest. `progress` receives the total work once, then each unit done.
pub fn render_batch(
    files: &[PathBuf],
    out: &Path,
    shard: Option<Shard>,
    timeout: Option<std::time::Duration>,
    progress: &(dyn Fn(ProgressEvent) + Sync),
) -> Result<BatchReport, OutputError> {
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
        match Scenario::load_all(file) {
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
    if scenarios.is_empty() {
        // Nothing valid to render: nothing is written, not even a manifest.
        return Ok(report);
    }
    std::fs::create_dir_all(out).map_err(|reason| OutputError {
        path: out.to_path_buf(),
        reason,
    })?;
    progress(ProgressEvent::Total {
        units: scenarios.iter().map(work_units).sum(),
        scenarios: scenarios.len(),
    });
    let results: Vec<Result<Vec<Artifact>, RenderError>> = scenarios
        .par_iter()
        .map(|scenario| {
            // Each scenario's time limit starts when its own rendering does.
            let mut scenario = scenario.clone();
            scenario.solver.deadline = timeout.map(|limit| std::time::Instant::now() + limit);
            let scenario = &scenario;
            let folder = scenario_folder(out, &scenario.path);
            let relative = folder
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let result = render_scenario(scenario, &folder, &relative, &|done| {
                progress(ProgressEvent::Done(done))
            });
            progress(ProgressEvent::ScenarioFinished);
            result
        })
        .collect();
    for result in results {
        match result {
            Ok(artifacts) => {
                report.rendered += 1;
                report.artifacts.extend(artifacts);
            }
            Err(error) => report.failed.push(error.to_string()),
        }
    }
    let mut manifest =
        serde_json::to_string_pretty(&report.artifacts).unwrap_or_else(|_| "[]".into());
    manifest.push('\n');
    write_file(&out.join(manifest_name(shard)), manifest.as_bytes())?;
    Ok(report)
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
pub enum ProgressEvent {
    /// The work there is: frames and stills, in this many scenarios.
    Total { units: u64, scenarios: usize },
    /// This much more is done.
    Done(u64),
    /// One more scenario is done.
    ScenarioFinished,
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
