//! `armsim render`: scenario files and folders rendered into an output folder, with
//! progress, shards, the time limit and the Markdown summary.

use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::message::count;
use crate::render::{self, ProgressEvent, Shard};

use super::inputs::collect_scenario_files;
use super::{Failure, capped_jobs};

pub(super) fn render_command(
    paths: &[PathBuf],
    out: &Path,
    jobs: Option<u16>,
    shard: Option<Shard>,
    timeout: Option<f64>,
    quiet: bool,
    markdown: Option<&Path>,
) -> Result<(), Failure> {
    use std::io::IsTerminal;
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
    let scenarios_done = std::sync::atomic::AtomicUsize::new(0);
    let waited = std::sync::atomic::AtomicBool::new(false);
    let scenarios_total = std::sync::atomic::AtomicUsize::new(0);
    let on_progress = |event: ProgressEvent| match event {
        ProgressEvent::Total { units, scenarios } => {
            bar.set_length(units);
            scenarios_total.store(scenarios, std::sync::atomic::Ordering::Relaxed);
            bar.set_prefix(format!("0/{scenarios} scenarios"));
        }
        ProgressEvent::Done(done) => bar.inc(done),
        ProgressEvent::Waiting(folder) => {
            if !waited.swap(true, std::sync::atomic::Ordering::Relaxed) {
                bar.suspend(|| {
                    eprintln!(
                        "armsim: another render is writing {}; waiting for it to finish",
                        folder.display()
                    )
                });
            }
        }
        ProgressEvent::ScenarioFinished => {
            let done = scenarios_done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            let total = scenarios_total.load(std::sync::atomic::Ordering::Relaxed);
            bar.set_prefix(format!("{done}/{total} scenarios"));
        }
    };
    let report = pool
        .install(|| render::render_batch(&files, out, shard, timeout, &on_progress))
        .map_err(|e| Failure::Runtime(e.into()))?;
    bar.finish_and_clear();
    invalid.extend(report.invalid);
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
    if !invalid.is_empty() {
        Err(Failure::Quiet(2))
    } else if !report.failed.is_empty() {
        Err(Failure::Quiet(1))
    } else {
        Ok(())
    }
}
