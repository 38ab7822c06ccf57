//! `armsim check`: every problem of each scenario file, one line each on stdout; the
//! warnings of valid ones ([`crate::scenario::Scenario::warnings`]) on stderr.

use crate::message::count;
use crate::render;

use super::Failure;
use super::inputs::{Inputs, collect_scenario_files};

pub(super) fn check_command(Inputs { paths, sets }: Inputs<'_>) -> Result<(), Failure> {
    super::check_sets(sets)?;
    let (files, mut problems) = collect_scenario_files(paths);
    let mut warnings = Vec::new();
    for file in &files {
        match render::load_for_render(file, sets) {
            Ok(scenario) => warnings.extend(scenario.warnings.iter().map(ToString::to_string)),
            Err(errors) => {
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
    }
    // Warnings do not make a file invalid: stderr, as `render` and `simulate` say them.
    for warning in &warnings {
        eprintln!("armsim: warning: {}", crate::message::one_line(warning));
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
