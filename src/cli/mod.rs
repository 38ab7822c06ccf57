//! The command line: takes the process arguments and gives an exit code (0 success,
//! 2 invalid input, 1 failure while running). Here clap's arguments, their checks and the
//! failures; each command's library calls in its own room (`simulate.rs`, `render.rs`,
//! `diff.rs` with `gallery`, `check.rs`), the scenario files that paths name in `inputs.rs`.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::message::count;
use crate::render::Shard;
use crate::scenario::ScenarioError;
use crate::simulate::RunError;

mod check;
mod diff;
mod inputs;
mod render;
mod simulate;

pub use inputs::scenario_files;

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
        /// The scenario file (TOML; `-` reads it from standard input).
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
        /// Set a field of the scenario before it is checked, as if the file said so
        /// (repeatable, applied in order): joints[0].torque=7, duration=20, title=My arm.
        /// VALUE is TOML (7, 7.0, "text", [1, 2], {a = 1}), or else text; a missing key is
        /// added. The kept scenario.toml is the text after the sets.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        sets: Vec<String>,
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
        /// Set a field of the scenario before it is checked, as if the file said so
        /// (repeatable, applied in order): joints[0].torque=7, duration=20, title=My arm.
        /// VALUE is TOML (7, 7.0, "text", [1, 2], {a = 1}), or else text; a missing key is
        /// added. The kept scenario.toml is the text after the sets.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        sets: Vec<String>,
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
        /// Largest relative change |new − old| / max(|old|, |new|) of a number in a
        /// summary.json (or any JSON artifact) that still matches; numbers that moved more
        /// are listed, old → new.
        #[arg(long, value_name = "REL", default_value_t = 0.0, value_parser = relative_tolerance)]
        summary_tolerance: f64,
        /// Write report.json, baseline/new/difference pictures of every changed raster and
        /// an index.html showing them side by side into DIR.
        #[arg(long, value_name = "DIR")]
        report: Option<PathBuf>,
        /// Append a GitHub-flavoured Markdown summary of the differences to FILE (`-`:
        /// standard output).
        #[arg(long, value_name = "FILE")]
        markdown: Option<PathBuf>,
        /// Stop after this many seconds of wall-clock time (exit 1, no report written);
        /// the search for the shortest line diff of a scenario copy also stops at 1 s.
        #[arg(long, value_name = "SECONDS", value_parser = positive_seconds)]
        timeout: Option<f64>,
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
        /// Set a field of the scenario before it is checked, as if the file said so
        /// (repeatable, applied in order): joints[0].torque=7, duration=20, title=My arm.
        /// VALUE is TOML (7, 7.0, "text", [1, 2], {a = 1}), or else text; a missing key is
        /// added. The kept scenario.toml is the text after the sets.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        sets: Vec<String>,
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

fn relative_tolerance(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(value) if value.is_finite() && value >= 0.0 => Ok(value),
        _ => Err(format!(
            "must be a relative change, a number ≥ 0 (0.001 is 0.1 %; got {text})"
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

/// The `--set` arguments as the library takes them.
fn assignments(sets: &[String]) -> Vec<&str> {
    sets.iter().map(String::as_str).collect()
}

/// Refuses a `--set` assignment that is not `PATH=VALUE` (no `=`, no field, a malformed
/// path or value) before any file is read: bad input, one line.
fn check_sets(sets: &[&str]) -> Result<(), Failure> {
    crate::scenario::set::check(sets).map_err(|error| Failure::Invalid(error.into()))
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

/// Most threads `--jobs` starts, per core: more scenarios at once than cores only adds
/// memory (each holds its frame buffers) and contention; four per core leaves room for
/// scenarios waiting on I/O or on another render's lock.
pub const JOBS_PER_CORE: usize = 4;

/// `--jobs` as used: `asked` capped at [`JOBS_PER_CORE`] × `cores`, and the warning to
/// print when it was capped.
pub(crate) fn capped_jobs(asked: Option<u16>, cores: usize) -> (usize, Option<String>) {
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
    ignore_file_size_signal();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate {
            scenario,
            csv,
            summary,
            window,
            timeout,
            signals,
            sets,
        } => simulate::simulate_command(
            &scenario,
            csv.as_deref(),
            summary.as_deref(),
            window,
            timeout,
            signals,
            &assignments(&sets),
        ),
        Command::Render {
            paths,
            out,
            jobs,
            shard,
            timeout,
            quiet,
            markdown,
            sets,
        } => render::render_command(
            inputs::Inputs {
                paths: &paths,
                sets: &assignments(&sets),
            },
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
            summary_tolerance,
            report,
            markdown,
            timeout,
        } => diff::diff_command(
            &baseline,
            &new,
            crate::publish::diff::Tolerances {
                rms: tolerance,
                summary: summary_tolerance,
            },
            report.as_deref(),
            markdown.as_deref(),
            timeout,
        ),
        Command::Gallery { out, markdown } => diff::gallery_command(&out, markdown.as_deref()),
        Command::Check { paths, sets } => check::check_command(inputs::Inputs {
            paths: &paths,
            sets: &assignments(&sets),
        }),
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

/// Past a file-size limit (`ulimit -f`) the kernel sends SIGXFSZ, whose default kills the
/// process without a word; ignored, the write fails with EFBIG instead, and armsim says
/// "cannot write …: File too large" and exits 1 like any other failed write.
fn ignore_file_size_signal() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_IGN, before any thread is started;
    // no handler runs.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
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
