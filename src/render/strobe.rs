//! A `strobe` output: the arm at many instants of one run in one still, with its
//! variants' poses behind. Each run is integrated once across the window and read at the
//! instants and along the tip's path by dense output, as frames read theirs.

use crate::draw::strobe::{Exposure, StrobeLayout, StrobePicture};
use crate::model::ArmModel;
use crate::ode::SolverError;
use crate::scenario::{Output, Scenario, Strobe};
use crate::trajectory::{RunError, Trajectory};

use super::figure::Picture;
use super::run::{arm_points, ghost_labels, variant_failure, variant_models};
use super::still::{self, Still};
use super::{Drawing, RenderError, Sheet};

/// Points of the tip's path over the window.
const PATH_SAMPLES: usize = 2000;

/// A run read at the instants and along its path: the poses and the last mass's path, m.
fn sample(
    scenario: &Scenario,
    model: &dyn ArmModel,
    y0: &[f64],
    spec: &Strobe,
    cancel: crate::deadline::Cancel,
) -> Result<Exposure, SolverError> {
    let (from, to) = spec.window;
    let path_times =
        (0..=PATH_SAMPLES).map(|k| (from + k as f64 * (to - from) / PATH_SAMPLES as f64).min(to));
    // Both lists in time order, merged, so that one run serves both.
    let mut wanted: Vec<(f64, bool)> = spec
        .times
        .iter()
        .map(|&t| (t, true))
        .chain(path_times.map(|t| (t, false)))
        .collect();
    wanted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut trajectory = Trajectory::new(
        model,
        &scenario.solver,
        cancel,
        0.0,
        y0,
        scenario.frame_clock().end(),
    );
    let (mut poses, mut path) = (Vec::new(), Vec::new());
    for (t, is_pose) in wanted {
        let points = arm_points(&scenario.arm, trajectory.state_at(t)?);
        if is_pose {
            poses.push(points);
        } else if let Some(&tip) = points.last() {
            path.push(tip);
        }
    }
    Ok((poses, path))
}

/// `21 poses, t = 0–2 s, every 0.1 s`; the step only when the instants are evenly spaced.
fn caption(times: &[f64]) -> String {
    let s = crate::numbers::significant;
    let (Some(&first), Some(&last)) = (times.first(), times.last()) else {
        return String::new();
    };
    if times.len() == 1 {
        return format!("1 pose, $t$ = {} s", s(first));
    }
    let step = (last - first) / (times.len() - 1) as f64;
    let even = times
        .windows(2)
        .all(|w| ((w[1] - w[0]) - step).abs() <= 1e-6 * step.abs().max(1e-12));
    let mut text = format!("{} poses, $t$ = {}–{} s", times.len(), s(first), s(last));
    if even {
        text.push_str(&format!(", every {} s", s(step)));
    }
    text
}

/// A strobe's poses and paths, sampled, and laid out on one sheet.
struct Prepared {
    layout: StrobeLayout,
    title: Option<String>,
    labels: Vec<String>,
    times: Vec<f64>,
    window: (f64, f64),
    shading: crate::scenario::Shading,
    caption: String,
    own: Exposure,
    ghosts: Vec<Exposure>,
}

impl Prepared {
    fn picture(&self) -> StrobePicture<'_> {
        StrobePicture {
            times: &self.times,
            window: self.window,
            poses: &self.own.0,
            path: &self.own.1,
            ghosts: &self.ghosts,
            shading: self.shading,
            caption: &self.caption,
        }
    }
}

impl still::Prepared for Prepared {
    fn figure(&self) -> Picture<'_> {
        Picture::Strobe {
            layout: &self.layout,
            title: self.title.as_deref(),
            ghosts: &self.labels,
            picture: self.picture(),
        }
    }

    /// The same poses laid out on `sheet` instead (a panel shrunk to line its plot up).
    fn on(&self, sheet: &Sheet) -> Option<Box<dyn still::Prepared>> {
        let layout = StrobeLayout::new(
            sheet.extent,
            sheet.theme,
            sheet.scale,
            &self.picture(),
            self.title.as_deref(),
            &self.labels,
        );
        Some(Box::new(Prepared {
            layout,
            title: self.title.clone(),
            labels: self.labels.clone(),
            times: self.times.clone(),
            window: self.window,
            shading: self.shading,
            caption: self.caption.clone(),
            own: self.own.clone(),
            ghosts: self.ghosts.clone(),
        }))
    }
}

impl Still for Strobe {
    /// The poses sampled and laid out on `sheet`.
    fn prepare(
        &self,
        drawing: &Drawing<'_>,
        output: &Output,
        sheet: &Sheet,
        title: Option<String>,
    ) -> Result<Box<dyn still::Prepared>, RenderError> {
        Ok(Box::new(prepare(drawing, output, self, sheet, title)?))
    }
}

/// Samples `spec`'s poses of `drawing`'s scenario and lays them out on `sheet`, titled
/// `title`.
fn prepare(
    drawing: &Drawing<'_>,
    output: &Output,
    spec: &Strobe,
    sheet: &Sheet,
    title: Option<String>,
) -> Result<Prepared, RenderError> {
    let scenario = drawing.scenario;
    let doing = || format!("simulating the strobe {}", output.file.display());
    let model = scenario.build_model();
    let own = sample(
        scenario,
        model.as_ref(),
        &scenario.initial_state(),
        spec,
        drawing.cancel,
    )
    .map_err(|reason| {
        drawing.stopped(
            RunError {
                file: scenario.path.clone(),
                reason,
            },
            doing,
        )
    })?;
    let mut ghosts = Vec::new();
    for (model, variant) in variant_models(scenario).iter().zip(&scenario.variants) {
        let ghost = sample(
            scenario,
            model.as_ref(),
            &scenario.initial_state_of(variant),
            spec,
            drawing.cancel,
        )
        .map_err(|reason| match reason {
            SolverError::TimedOut { .. } => drawing.timed_out(doing()),
            reason => variant_failure(scenario, variant, reason),
        })?;
        ghosts.push(ghost);
    }
    let caption = if output.caption {
        caption(&spec.times)
    } else {
        String::new()
    };
    let labels = ghost_labels(scenario, false);
    let picture = StrobePicture {
        times: &spec.times,
        window: spec.window,
        poses: &own.0,
        path: &own.1,
        ghosts: &ghosts,
        shading: spec.shading,
        caption: &caption,
    };
    let layout = StrobeLayout::new(
        sheet.extent,
        sheet.theme,
        sheet.scale,
        &picture,
        title.as_deref(),
        &labels,
    );
    Ok(Prepared {
        layout,
        title,
        labels,
        times: spec.times.clone(),
        window: spec.window,
        shading: spec.shading,
        caption,
        own,
        ghosts,
    })
}

#[cfg(test)]
mod tests {
    use super::caption;

    #[test]
    fn caption_names_the_step_only_when_even() {
        let plain = |t: &[f64]| crate::draw::text::plain(&caption(t));
        assert_eq!(plain(&[0.0, 0.1, 0.2]), "3 poses, t = 0–0.2 s, every 0.1 s");
        assert_eq!(plain(&[0.0, 0.5, 2.0]), "3 poses, t = 0–2 s");
        assert_eq!(plain(&[1.5]), "1 pose, t = 1.5 s");
    }
}
