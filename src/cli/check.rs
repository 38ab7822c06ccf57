//! `armsim check`: every problem of each scenario file, one line each.

use std::path::PathBuf;

use crate::message::count;
use crate::render;

use super::Failure;
use super::inputs::collect_scenario_files;

pub(super) fn check_command(paths: &[PathBuf]) -> Result<(), Failure> {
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
