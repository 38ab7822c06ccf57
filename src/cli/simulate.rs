//! `armsim simulate`: one scenario's frames as CSV and the JSON summary of its run.

use std::path::Path;

use anyhow::Context;

use crate::publish::csv;
use crate::publish::output::Sink;
use crate::scenario::Scenario;
use crate::simulate::{self, RunError};

use super::Failure;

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

pub(super) fn simulate_command(
    scenario_path: &Path,
    csv_path: Option<&Path>,
    summary_path: Option<&Path>,
    window: f64,
    timeout: Option<f64>,
    signals: bool,
    sets: &[&str],
) -> Result<(), Failure> {
    super::check_sets(sets)?;
    let scenario = Scenario::load_with(scenario_path, sets)?;
    for warning in &scenario.warnings {
        eprintln!("armsim: warning: {warning}");
    }
    let model = signals.then(|| scenario.build_model());
    let cancel = timeout.map_or(crate::deadline::Cancel::never(), |seconds| {
        crate::deadline::Cancel::after(std::time::Duration::from_secs_f64(seconds))
    });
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
    let timed_out = |error: RunError| match (error.reason.clone(), timeout) {
        (crate::ode::SolverError::TimedOut { t }, Some(_)) => {
            Failure::Runtime(anyhow::Error::new(crate::deadline::TimedOut {
                file: scenario_path.display().to_string(),
                limit: cancel.limit(),
                doing: format!("simulating (at t = {t:.3} s of {end} s)"),
            }))
        }
        _ => Failure::Runtime(error.into()),
    };
    let summary = simulate::simulate(&scenario, window, cancel, |frame| -> Result<(), Stop> {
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
