//! The command line: clap arguments → checked options → library calls → exit codes
//! (0 success, 2 invalid input, 1 failure while running).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};

use crate::message::count;
use crate::publish::csv;
use crate::publish::output::Sink;
use crate::render::{self, ProgressEvent, Shard};
use crate::scenario::{Scenario, ScenarioError};
use crate::simulate::{self, RunError};

#[derive(Parser)]
#[command(
    name = "armsim",
    version,
    about = "Simulates planar robot arms from first principles"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one scenario: frames as CSV, and a JSON summary of the run.
    Simulate {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Write every frame as CSV to FILE (`-` for standard output).
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
        /// Write the JSON summary to FILE (`-` for standard output; the default when
        /// --csv is not given).
        #[arg(long, value_name = "FILE")]
        summary: Option<PathBuf>,
        /// Averaging window of the terminal velocity, s.
        #[arg(long, value_name = "SECONDS", default_value_t = 10.0, value_parser = positive_seconds)]
        window: f64,
        /// Stop the run after this many seconds of wall-clock time (exit 1).
        #[arg(long, value_name = "SECONDS", value_parser = positive_seconds)]
        timeout: Option<f64>,
        /// Append what each joint's drive does to every CSV row: torque, friction (N·m),
        /// motor current (A) and voltage (V), as torque1,friction1,current1,voltage1,….
        #[arg(long, requires = "csv")]
        signals: bool,
    },
    /// Render every output of scenario files, or of every .toml file in folders, into
    /// OUT/<scenario file stem>/, with OUT/manifest.json listing what was written.
    Render {
        /// Scenario files or folders.
        #[arg(default_value = "scenarios")]
        paths: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
        /// Scenarios rendered at once (and threads used); default: the number of cores.
        /// At most 4 per core: more is capped, with a warning.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
        jobs: Option<u16>,
        /// Render only the K-th of N deterministic slices of the sorted scenario list.
        #[arg(long, value_name = "K/N", value_parser = parse_shard)]
        shard: Option<Shard>,
        /// Stop a scenario whose rendering (simulation, basin maps, sweeps, phase planes,
        /// frames, encoding) takes longer than this many seconds of
        /// wall-clock time, within about a second; it is reported as failed, saying what was
        /// stopped, and no truncated file is left under a final name; the others go on.
        #[arg(long, value_name = "SECONDS", value_parser = positive_seconds)]
        timeout: Option<f64>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Append a GitHub-flavoured Markdown summary (a table of the folder's scenarios and
        /// files, then any problems) to FILE, e.g. "$GITHUB_STEP_SUMMARY" (`-`: standard
        /// output).
        #[arg(long, value_name = "FILE")]
        markdown: Option<PathBuf>,
    },
    /// Compare two output folders through their manifests: identical, within-tolerance,
    /// changed, missing or added, per artifact. Exit 0 when nothing is changed or missing,
    /// 1 otherwise, 2 for invalid input.
    Diff {
        /// The output folder to compare against (e.g. the main branch's).
        baseline: PathBuf,
        /// The output folder to check.
        new: PathBuf,
        /// Largest RMS difference over channels, on 0–255, that still matches (rasters).
        #[arg(long, value_name = "RMS", default_value_t = crate::publish::diff::DEFAULT_TOLERANCE, value_parser = tolerance)]
        tolerance: f64,
        /// Write report.json, baseline/new/difference pictures of every changed raster and
        /// an index.html showing them side by side into DIR.
        #[arg(long, value_name = "DIR")]
        report: Option<PathBuf>,
        /// Append a GitHub-flavoured Markdown summary of the differences to FILE (`-`:
        /// standard output).
        #[arg(long, value_name = "FILE")]
        markdown: Option<PathBuf>,
    },
    /// Rebuild DIR/index.html from every manifest in DIR (after copying shards' outputs into
    /// one folder, say).
    Gallery {
        /// The output folder.
        #[arg(default_value = "out")]
        out: PathBuf,
        /// Append the Markdown summary of the folder to FILE (`-`: standard output).
        #[arg(long, value_name = "FILE")]
        markdown: Option<PathBuf>,
    },
    /// Check scenario files, or every .toml file in folders, and print each problem.
    Check {
        /// Scenario files or folders.
        #[arg(default_value = "scenarios")]
        paths: Vec<PathBuf>,
    },
}

fn parse_shard(text: &str) -> Result<Shard, String> {
    let invalid = || format!("must be K/N with 1 <= K <= N (got {text})");
    let (k, n) = text.split_once('/').ok_or_else(invalid)?;
    let (index, count) = (
        k.trim().parse::<usize>().map_err(|_| invalid())?,
        n.trim().parse::<usize>().map_err(|_| invalid())?,
    );
    if index == 0 || index > count {
        return Err(invalid());
    }
    Ok(Shard { index, count })
}

fn tolerance(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(value) if value.is_finite() && (0.0..=255.0).contains(&value) => Ok(value),
        _ => Err(format!(
            "must be an RMS on 0–255, from 0 to 255 (got {text})"
        )),
    }
}

fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(value) if value.is_finite() && value > 0.0 && value <= 1e9 => Ok(value),
        _ => Err(format!(
            "must be a number of seconds, > 0 and at most 1e9 (got {text})"
        )),
    }
}

/// How a command failed.
enum Failure {
    /// Bad input: exit 2.
    Invalid(anyhow::Error),
    /// Failed while running: exit 1.
    Runtime(anyhow::Error),
    /// Already reported line by line: exit with this code.
    Quiet(u8),
}

impl From<ScenarioError> for Failure {
    fn from(error: ScenarioError) -> Self {
        Failure::Invalid(error.into())
    }
}

impl From<RunError> for Failure {
    fn from(error: RunError) -> Self {
        Failure::Runtime(error.into())
    }
}

impl From<crate::publish::lock::LockError> for Failure {
    fn from(error: crate::publish::lock::LockError) -> Self {
        Failure::Runtime(error.into())
    }
}

impl From<crate::publish::output::OutputError> for Failure {
    fn from(error: crate::publish::output::OutputError) -> Self {
        Failure::Runtime(error.into())
    }
}

/// Why `simulate` stopped: its run failed (a time limit among the reasons), or writing did.
enum Stop {
    Run(RunError),
    Failed(Failure),
}

impl From<RunError> for Stop {
    fn from(error: RunError) -> Self {
        Stop::Run(error)
    }
}

impl From<Failure> for Stop {
    fn from(failure: Failure) -> Self {
        Stop::Failed(failure)
    }
}

/// Most threads `--jobs` starts, per core: more scenarios at once than cores only adds
/// memory (each holds its frame buffers) and contention; four per core leaves room for
/// scenarios waiting on I/O or on another render's lock.
pub const JOBS_PER_CORE: usize = 4;

/// `--jobs` as used: `asked` capped at [`JOBS_PER_CORE`] × `cores`, and the warning to
/// print when it was capped.
pub fn capped_jobs(asked: Option<u16>, cores: usize) -> (usize, Option<String>) {
    let cores = cores.max(1);
    let Some(asked) = asked else {
        return (cores, None);
    };
    let cap = JOBS_PER_CORE * cores;
    let asked = usize::from(asked);
    if asked > cap {
        (
            cap,
            Some(format!(
                "--jobs {asked} is more than {JOBS_PER_CORE} per core ({} here); using {cap}",
                count(cores, "core")
            )),
        )
    } else {
        (asked, None)
    }
}

/// Parses the process arguments and runs the command.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate {
            scenario,
            csv,
            summary,
            window,
            timeout,
            signals,
        } => simulate_command(
            &scenario,
            csv.as_deref(),
            summary.as_deref(),
            window,
            timeout,
            signals,
        ),
        Command::Render {
            paths,
            out,
            jobs,
            shard,
            timeout,
            quiet,
            markdown,
        } => render_command(
            &paths,
            &out,
            jobs,
            shard,
            timeout,
            quiet,
            markdown.as_deref(),
        ),
        Command::Diff {
            baseline,
            new,
            tolerance,
            report,
            markdown,
        } => diff_command(
            &baseline,
            &new,
            tolerance,
            report.as_deref(),
            markdown.as_deref(),
        ),
        Command::Gallery { out, markdown } => gallery_command(&out, markdown.as_deref()),
        Command::Check { paths } => check_command(&paths),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Invalid(error)) => {
            eprintln!("armsim: {error:#}");
            ExitCode::from(2)
        }
        // A reader that stopped early (`armsim simulate … --csv - | head`) is not a failure.
        Err(Failure::Runtime(error)) if is_broken_pipe(&error) => ExitCode::SUCCESS,
        Err(Failure::Runtime(error)) => {
            eprintln!("armsim: {error:#}");
            ExitCode::from(1)
        }
        Err(Failure::Quiet(code)) => ExitCode::from(code),
    }
}

fn is_broken_pipe(error: &anyhow::Error) -> bool {
    error
        .downcast_ref::<crate::publish::output::OutputError>()
        .is_some_and(|e| e.reason.kind() == std::io::ErrorKind::BrokenPipe)
}

fn simulate_command(
    scenario_path: &Path,
    csv_path: Option<&Path>,
    summary_path: Option<&Path>,
    window: f64,
    timeout: Option<f64>,
    signals: bool,
) -> Result<(), Failure> {
    let mut scenario = Scenario::load(scenario_path)?;
    let model = signals.then(|| scenario.build_model());
    let deadline = timeout.map(|seconds| {
        crate::deadline::Deadline::after(std::time::Duration::from_secs_f64(seconds))
    });
    scenario.solver.deadline = deadline;
    let summary_path = match (csv_path, summary_path) {
        (None, None) => Some(Path::new("-")),
        (_, path) => path,
    };
    let mut csv_sink = csv_path.map(Sink::open).transpose()?;
    let mut row = String::new();
    if let Some(sink) = csv_sink.as_mut() {
        let mut header = csv::header(scenario.arm.joint_count());
        if signals {
            header.pop();
            header.push_str(&csv::signals_header(scenario.arm.joint_count()));
        }
        sink.write_all(header.as_bytes())?;
    }
    let end = scenario.frame_clock().end();
    let timed_out = |error: RunError| match (error.reason.clone(), deadline) {
        (crate::ode::SolverError::TimedOut { t }, Some(deadline)) => {
            Failure::Runtime(anyhow::Error::new(crate::deadline::TimedOut {
                file: scenario_path.display().to_string(),
                limit: deadline.limit,
                doing: format!("simulating (at t = {t:.3} s of {end} s)"),
            }))
        }
        _ => Failure::Runtime(error.into()),
    };
    let summary = simulate::simulate(&scenario, window, |frame| -> Result<(), Stop> {
        if let Some(sink) = csv_sink.as_mut() {
            row.clear();
            csv::push_row(&mut row, frame.t, frame.state);
            if let Some(model) = &model {
                row.pop();
                csv::push_signals(&mut row, &model.signals(frame.t, frame.full));
            }
            sink.write_all(row.as_bytes()).map_err(Failure::from)?;
        }
        Ok(())
    })
    .map_err(|stop| match stop {
        Stop::Run(error) => timed_out(error),
        Stop::Failed(failure) => failure,
    })?;
    if let Some(sink) = csv_sink {
        sink.finish()?;
    }
    if let Some(path) = summary_path {
        let mut json = serde_json::to_string_pretty(&summary)
            .context("cannot encode the summary")
            .map_err(Failure::Runtime)?;
        json.push('\n');
        let mut sink = Sink::open(path)?;
        sink.write_all(json.as_bytes())?;
        sink.finish()?;
    }
    Ok(())
}

fn render_command(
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
    if let Some(file) = markdown {
        let problems: Vec<String> = invalid
            .iter()
            .chain(&report.failed)
            .map(|line| crate::message::one_line(line).into_owned())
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

fn diff_command(
    baseline: &Path,
    new: &Path,
    tolerance: f64,
    report: Option<&Path>,
    markdown: Option<&Path>,
) -> Result<(), Failure> {
    if let Some(folder) = report {
        crate::publish::diff::report::check_folder(folder)
            .map_err(|e| Failure::Invalid(anyhow::anyhow!(e)))?;
    }
    if let Some(file) = markdown {
        let mut own = vec![baseline, new];
        own.extend(report);
        crate::publish::markdown::check_target(file, &own)
            .map_err(|e| Failure::Invalid(anyhow::anyhow!(e)))?;
    }
    let mut differences = match crate::publish::diff::compare_folders(baseline, new, tolerance) {
        Ok(differences) => differences,
        Err(problems) => {
            for problem in &problems {
                eprintln!("armsim: {problem}");
            }
            return Err(Failure::Quiet(2));
        }
    };
    for d in differences
        .iter()
        .filter(|d| d.status != crate::publish::diff::Status::Identical)
    {
        let rms = d.rms.map(|r| format!(" rms {r:.3}")).unwrap_or_default();
        let note = crate::publish::diff::report::note(d);
        let note = if note.is_empty() {
            note
        } else {
            format!(" ({note})")
        };
        println!(
            "{:<16} {}{rms}{note}",
            d.status.name(),
            crate::message::one_line(&d.path)
        );
    }
    let counts: Vec<String> = crate::publish::diff::counts(&differences)
        .into_iter()
        .map(|(status, n)| format!("{} {n}", status.name()))
        .collect();
    println!("{}", counts.join(", "));
    if let Some(folder) = report {
        crate::publish::diff::report::write_report(
            folder,
            &mut differences,
            baseline,
            new,
            tolerance,
        )?;
    }
    if let Some(file) = markdown {
        crate::publish::markdown::append(
            file,
            &crate::publish::markdown::diff_summary(&differences, tolerance),
        )?;
    }
    if differences.iter().any(|d| d.status.fails()) {
        Err(Failure::Quiet(1))
    } else {
        Ok(())
    }
}

fn gallery_command(out: &Path, markdown: Option<&Path>) -> Result<(), Failure> {
    // A folder without manifests is bad input, and gets no lock folder either.
    crate::publish::manifest::read_folder(out).map_err(|e| Failure::Invalid(e.into()))?;
    if let Some(file) = markdown {
        crate::publish::markdown::check_target(file, &[out])
            .map_err(|e| Failure::Invalid(anyhow::anyhow!(e)))?;
    }
    let _lock = crate::publish::lock::folder(out, None)?;
    let cards = crate::publish::gallery::collect(out).map_err(|e| Failure::Invalid(e.into()))?;
    let report = crate::publish::gallery::write_page(out, cards)?;
    if let Some(file) = markdown {
        let text = crate::publish::markdown::render_summary(out, &report.cards, &[]);
        crate::publish::markdown::append(file, &text)?;
    }
    eprintln!(
        "armsim: wrote {} ({})",
        report.path.unwrap_or_default().display(),
        count(report.cards.len(), "scenario")
    );
    Ok(())
}

fn check_command(paths: &[PathBuf]) -> Result<(), Failure> {
    let (files, mut problems) = collect_scenario_files(paths);
    for file in &files {
        if let Err(errors) = render::load_for_render(file) {
            let shown = errors.len().min(crate::scenario::MAX_PROBLEMS);
            problems.extend(errors[..shown].iter().map(ToString::to_string));
            if errors.len() > shown {
                problems.push(format!(
                    "{}: … and {} more",
                    file.display(),
                    errors.len() - shown
                ));
            }
        }
    }
    for problem in &problems {
        println!("{}", crate::message::one_line(problem));
    }
    if problems.is_empty() {
        let valid = if files.len() == 1 { "is" } else { "are" };
        eprintln!(
            "armsim: {} {valid} valid",
            count(files.len(), "scenario file")
        );
        Ok(())
    } else {
        Err(Failure::Invalid(anyhow::anyhow!(
            "{} in {}",
            count(problems.len(), "problem"),
            count(files.len(), "scenario file")
        )))
    }
}

/// The scenario files that `paths` name, and one line per path that names none.
fn collect_scenario_files(paths: &[PathBuf]) -> (Vec<PathBuf>, Vec<String>) {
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

/// `path` itself if it is a file, else every `.toml` file below it, sorted.
pub fn scenario_files(path: &Path) -> Result<Vec<PathBuf>, String> {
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
            if entry_path.is_dir() {
                folders.push(entry_path);
            } else if entry_path.extension().is_some_and(|e| e == "toml") {
                files.push(entry_path);
            }
        }
    }
    files.sort();
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jobs_are_capped_at_four_per_core() {
        assert_eq!(capped_jobs(None, 2), (2, None));
        assert_eq!(capped_jobs(Some(8), 2), (8, None));
        let (jobs, warning) = capped_jobs(Some(65535), 2);
        assert_eq!(jobs, 8);
        assert_eq!(
            warning.as_deref(),
            Some("--jobs 65535 is more than 4 per core (2 cores here); using 8")
        );
        assert_eq!(capped_jobs(Some(5), 1).0, 4);
    }
}
