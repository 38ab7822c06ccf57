//! `armsim diff` and `armsim gallery`: two output folders compared, and a folder's gallery
//! rebuilt from its manifests.

use std::path::Path;

use std::time::Duration;

use crate::deadline::Cancel;
use crate::message::count;
use crate::publish::diff::Stopped;

use super::Failure;

pub(super) fn diff_command(
    baseline: &Path,
    new: &Path,
    tolerance: crate::publish::diff::Tolerances,
    report: Option<&Path>,
    markdown: Option<&Path>,
    timeout: Option<f64>,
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
    let cancel = timeout.map_or(Cancel::never(), |seconds| {
        Cancel::after(Duration::from_secs_f64(seconds))
    });
    let timed_out = || {
        Failure::Runtime(anyhow::anyhow!(
            "timed out after {} (--timeout) comparing {} with {}",
            crate::deadline::seconds(cancel.limit()),
            baseline.display(),
            new.display()
        ))
    };
    let compared = crate::publish::diff::compare_folders(baseline, new, tolerance, cancel);
    let mut differences = match compared {
        Ok(differences) => differences,
        Err(Stopped::TimedOut) => return Err(timed_out()),
        Err(Stopped::Input(problems)) => {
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
        let rms = d.rms().map(|r| format!(" rms {r:.3}")).unwrap_or_default();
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
        // What changed inside: the scenario's unified diff, as `diff -u` prints it, and
        // each value of a JSON file that moved, indented under its line.
        if let Some(text) = d.text_diff() {
            print!("{text}");
        }
        for change in d.values().into_iter().flatten() {
            println!("    {}", change.line());
        }
        if let Some(layout) = d.layout() {
            println!("    {layout}");
        }
        for note in [&d.legend, &d.warnings].into_iter().flatten() {
            println!("    {note}");
        }
    }
    let counts: Vec<String> = crate::publish::diff::counts(&differences)
        .into_iter()
        .map(|(status, n)| format!("{} {n}", status.name()))
        .collect();
    println!("{}", counts.join(", "));
    if cancel.is_cancelled() {
        return Err(timed_out());
    }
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

pub(super) fn gallery_command(out: &Path, markdown: Option<&Path>) -> Result<(), Failure> {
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
