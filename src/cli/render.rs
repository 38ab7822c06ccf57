//! `armsim render`: scenario files and folders rendered into an output folder, with
//! progress, shards, the time limit and the Markdown summary.

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use anyhow::Context;

use crate::message::count;
use crate::render::{self, BatchReport, ProgressEvent, Shard};

use super::inputs::{Inputs, collect_scenario_files};
use super::{Failure, capped_jobs};

/// Renders the scenario files and folders of `inputs`, each with its `--set` assignments
/// applied, into `out` on `jobs` threads (capped at the cores), with a progress bar
/// unless `quiet`, then says what came of it and appends the Markdown summary to
/// `markdown`. Exit 2 when a scenario was invalid (or an assignment malformed), 1 when one
/// failed.
pub(super) fn render_command(
    Inputs { paths, sets }: Inputs<'_>,
    out: &Path,
    jobs: Option<u16>,
    shard: Option<Shard>,
    timeout: Option<f64>,
    quiet: bool,
    markdown: Option<&Path>,
) -> Result<(), Failure> {
    super::check_sets(sets)?;
    if let Some(file) = markdown {
        crate::publish::markdown::check_target(file, &[out])
            .map_err(|e| Failure::Invalid(anyhow::anyhow!(e)))?;
    }
    let timeout = timeout.map(std::time::Duration::from_secs_f64);
    let (files, mut invalid) = collect_scenario_files(paths);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (threads, capped) = capped_jobs(jobs, cores);
    if let Some(warning) = capped {
        eprintln!("armsim: warning: {warning}");
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start worker threads")
        .map_err(Failure::Runtime)?;
    let progress = Progress::new(quiet);
    let report = pool
        .install(|| {
            render::render_batch(&files, sets, out, shard, timeout, &|event| {
                progress.on(event)
            })
        })
        .map_err(|e| Failure::Runtime(e.into()))?;
    progress.bar.finish_and_clear();
    invalid.extend(report.invalid.iter().cloned());
    say_outcome(out, &invalid, &report, quiet, markdown)?;
    if !invalid.is_empty() {
        Err(Failure::Quiet(2))
    } else if !report.failed.is_empty() {
        Err(Failure::Quiet(1))
    } else {
        Ok(())
    }
}

/// The progress bar of a render (hidden when quiet or stderr is no terminal) and the
/// scenario counts its prefix shows.
struct Progress {
    bar: indicatif::ProgressBar,
    scenarios_done: AtomicUsize,
    scenarios_total: AtomicUsize,
    /// Whether the wait for another render's lock has been said already.
    waited: AtomicBool,
}

impl Progress {
    /// A bar of frames done, prefixed by scenarios done; hidden when `quiet`.
    fn new(quiet: bool) -> Self {
        use std::io::IsTerminal;
        let bar = if quiet || !std::io::stderr().is_terminal() {
            indicatif::ProgressBar::hidden()
        } else {
            let bar = indicatif::ProgressBar::new(0);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{prefix} [{bar:30}] {pos}/{len} frames {elapsed}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            bar
        };
        Self {
            bar,
            scenarios_done: AtomicUsize::new(0),
            scenarios_total: AtomicUsize::new(0),
            waited: AtomicBool::new(false),
        }
    }

    /// Moves the bar on by one event of the batch; says once that another render holds
    /// the folder.
    fn on(&self, event: ProgressEvent<'_>) {
        match event {
            ProgressEvent::Total { units, scenarios } => {
                self.bar.set_length(units);
                self.scenarios_total.store(scenarios, Ordering::Relaxed);
                self.bar.set_prefix(format!("0/{scenarios} scenarios"));
            }
            ProgressEvent::Done(done) => self.bar.inc(done),
            ProgressEvent::Waiting(folder) => {
                if !self.waited.swap(true, Ordering::Relaxed) {
                    self.bar.suspend(|| {
                        eprintln!(
                            "armsim: another render is writing {}; waiting for it to finish",
                            folder.display()
                        )
                    });
                }
            }
            ProgressEvent::ScenarioFinished => {
                let done = self.scenarios_done.fetch_add(1, Ordering::Relaxed) + 1;
                let total = self.scenarios_total.load(Ordering::Relaxed);
                self.bar.set_prefix(format!("{done}/{total} scenarios"));
            }
        }
    }
}

/// Says the invalid and failed scenarios and the warnings on stderr, appends them with the
/// gallery's cards to the Markdown summary `markdown`, and, unless `quiet`, counts what was
/// rendered into `out`.
fn say_outcome(
    out: &Path,
    invalid: &[String],
    report: &BatchReport,
    quiet: bool,
    markdown: Option<&Path>,
) -> Result<(), Failure> {
    for line in invalid.iter().chain(&report.failed) {
        eprintln!("armsim: {}", crate::message::one_line(line));
    }
    for line in &report.warnings {
        eprintln!("armsim: warning: {}", crate::message::one_line(line));
    }
    if let Some(file) = markdown {
        let problems: Vec<String> = invalid
            .iter()
            .chain(&report.failed)
            .map(|line| crate::message::one_line(line).into_owned())
            .chain(
                report
                    .warnings
                    .iter()
                    .map(|line| format!("warning: {}", crate::message::one_line(line))),
            )
            .collect();
        let text = crate::publish::markdown::render_summary(out, &report.gallery.cards, &problems);
        crate::publish::markdown::append(file, &text)?;
    }
    if !quiet && report.rendered > 0 {
        eprintln!(
            "armsim: rendered {} ({}) into {}; {} invalid, {} failed",
            count(report.rendered, "scenario"),
            count(report.artifacts.len(), "file"),
            out.display(),
            invalid.len(),
            report.failed.len()
        );
        if let Some(gallery) = &report.gallery.path {
            eprintln!("armsim: open {} to see them", gallery.display());
        }
    }
    Ok(())
}
