//! One scenario's outputs written to its folder: the animations and time series from
//! shared runs of the simulation ([`super::pass`]), then each still drawn in memory by its
//! kind's own room ([`super::api::still`]) and written with its data files.

use crate::deadline::Cancel;
use crate::publish::output::{OutputError, remove_stale_parts};
use crate::scenario::{OutputKind, Scenario};

use super::{Artifact, Context, Drawing, RenderError};

/// Renders every output of `scenario` into `folder`; `progress` is told of each frame or
/// still done. `relative` is the folder's name in the manifest's paths. Every long loop
/// stops with `RenderError::TimedOut` once `cancel` says so.
pub fn render_scenario(
    scenario: &Scenario,
    folder: &std::path::Path,
    relative: &str,
    cancel: Cancel,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<Artifact>, RenderError> {
    render_scenario_warned(scenario, folder, relative, cancel, progress)
        .map(|(artifacts, _)| artifacts)
}

/// [`render_scenario`], and one warning line per output whose figure left something out
/// for want of room (`scenarios/x.toml: outputs[1]: legend left out: no room at 350×260`),
/// in output order.
pub fn render_scenario_warned(
    scenario: &Scenario,
    folder: &std::path::Path,
    relative: &str,
    cancel: Cancel,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(Vec<Artifact>, Vec<String>), RenderError> {
    let mut artifacts: Vec<Option<Artifact>> = vec![None; scenario.outputs.len()];
    // CSV files written beside figures (basin maps' `data`).
    let mut data_artifacts = Vec::new();
    let context = Context {
        drawing: Drawing::new(scenario, cancel),
        folder,
        relative,
        name: crate::publish::manifest::scenario_name(&scenario.path),
    };
    for output in &scenario.outputs {
        let path = folder.join(&output.file);
        // The folders first, none of them a link, so the clean-up stays inside.
        if let Some(parent) = path.parent() {
            crate::publish::confined::create_dirs(folder, parent).map_err(|reason| {
                OutputError {
                    path: parent.to_path_buf(),
                    reason,
                }
            })?;
        }
        remove_stale_parts(&path);
    }
    super::pass::render_moving(&context, &mut artifacts, progress)?;
    let mut warnings = context.drawing.take_noted();
    for (i, output) in scenario.outputs.iter().enumerate() {
        if matches!(
            output.kind,
            OutputKind::Animation(_) | OutputKind::TimeSeries(_)
        ) {
            continue;
        }
        let figure = super::api::still(&context.drawing, output)?;
        warnings.extend(figure.noted.iter().cloned());
        let rendered = context.write_figure(output, figure)?;
        artifacts[i] = Some(rendered.artifact);
        data_artifacts.extend(rendered.data);
        progress(1);
    }
    // Each output's warnings kept in its manifest entry, as messages.
    for (index, line) in &warnings {
        if let Some(artifact) = artifacts.get_mut(*index).and_then(Option::as_mut) {
            let prefix = format!("{}: outputs[{index}]: ", scenario.path.display());
            let message = line.strip_prefix(&prefix).unwrap_or(line).to_string();
            if !artifact.warnings.contains(&message) {
                artifact.warnings.push(message);
            }
        }
    }
    let artifacts = artifacts
        .into_iter()
        .flatten()
        .chain(data_artifacts)
        .collect();
    Ok((artifacts, super::warning_lines(warnings)))
}

/// How much progress `render_scenario` reports for `scenario`.
pub fn work_units(scenario: &Scenario) -> u64 {
    let frames = scenario.frame_clock().count;
    scenario
        .outputs
        .iter()
        .map(|output| match &output.kind {
            OutputKind::Animation(spec) => (frames - 1) / spec.every + 1,
            _ => 1,
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::super::animation::{BATCH, frame_bytes, test_budgets};
    use super::super::pass::buffer_gauge;
    use super::*;

    fn render_text(text: &str, folder: &std::path::Path) -> Vec<Artifact> {
        let scenario = Scenario::parse(text, std::path::Path::new("test.toml")).unwrap();
        render_scenario(&scenario, folder, "test", Cancel::never(), &|_| {}).unwrap()
    }

    fn animations(count: usize, side: u32, duration: f64) -> String {
        let mut text = format!(
            "duration = {duration}\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\ntorque = 10\n"
        );
        for i in 0..count {
            text.push_str(&format!(
                "[[outputs]]\nkind = \"animation\"\nfile = \"a{i}.gif\"\nsize = [{side}, {side}]\n"
            ));
        }
        text
    }

    #[test]
    fn frame_buffers_do_not_grow_with_frames() {
        let folder = tempfile::tempdir().unwrap();
        let mut peaks = Vec::new();
        for duration in [1.0, 10.0, 100.0] {
            buffer_gauge::take();
            render_text(&animations(1, 64, duration), folder.path());
            peaks.push(buffer_gauge::take());
        }
        // 11 frames and the background; 101 and 1001 frames hold the same 16 + 2.
        assert_eq!(peaks, [12, BATCH + 2, BATCH + 2]);
    }

    #[test]
    fn frame_buffers_do_not_grow_with_animations() {
        let folder = tempfile::tempdir().unwrap();
        // A batch of 16 frames of 256 × 256 px is 4 MiB; groups of 12 MiB hold two jobs.
        let group = 12 << 20;
        test_budgets::set(Some((64 << 20, group)));
        buffer_gauge::take();
        let artifacts = render_text(&animations(12, 256, 4.0), folder.path());
        test_budgets::set(None);
        assert_eq!(artifacts.len(), 12);
        let peak = buffer_gauge::take();
        assert!(peak * frame_bytes((256, 256)) <= group, "{peak} buffers");
        assert_eq!(peak, 2 * (BATCH + 2));
    }

    #[test]
    fn batches_and_groups_do_not_change_a_byte() {
        let text = "duration = 3\nfps = 20\ncompare = [\"paper\", \"rigid\"]\n\
            [[joints]]\nlength = 1\nmass = 1\nfriction = 0.3\ntorque = 2\nangle = 1\n\
            [[joints]]\nlength = 0.7\nmass = 0.5\nfriction = 0.1\ntorque = 0\n\
            [[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [200, 160]\n\
            [[outputs]]\nkind = \"animation\"\nfile = \"b.gif\"\nsize = [120, 120]\nscale = 2\nevery = 3\ntrail = false\n\
            [[outputs]]\nkind = \"timeseries\"\nfile = \"s.svg\"\n\
            [[outputs]]\nkind = \"animation\"\nfile = \"c.gif\"\nsize = [90, 100]\ncaption = false\n";
        let (one, two) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let usual = render_text(text, one.path());
        // One frame per batch, one animation per run of the simulation.
        test_budgets::set(Some((1, 1)));
        let small = render_text(text, two.path());
        test_budgets::set(None);
        assert_eq!(usual, small);
        for file in ["a.gif", "b.gif", "c.gif", "s.svg"] {
            let read = |dir: &tempfile::TempDir| std::fs::read(dir.path().join(file)).unwrap();
            assert!(read(&one) == read(&two), "{file}");
        }
    }
}
