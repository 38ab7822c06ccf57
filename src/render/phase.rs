//! A `phase` output: the phase portrait of one joint (field, trajectories, equilibria,
//! separatrices) as a still.

use crate::analysis::phase::{PhasePortrait, portrait_at};
use crate::scenario::{Output, Phase};

use super::figure::Picture;
use super::still::{self, Still};
use super::{Drawing, RenderError, Sheet};

/// A phase portrait computed for one sheet, ready to draw.
struct Prepared {
    portrait: PhasePortrait,
    title: Option<String>,
}

impl still::Prepared for Prepared {
    fn figure(&self) -> Picture<'_> {
        Picture::Phase(&self.portrait, self.title.as_deref())
    }
}

impl Still for Phase {
    /// The phase portrait for `sheet`: its field and curves at the sheet's device pixels.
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

/// Computes the phase portrait `spec` of `drawing`'s scenario for `sheet`, titled `title`.
fn prepare(
    drawing: &Drawing<'_>,
    output: &Output,
    spec: &Phase,
    sheet: &Sheet,
    title: Option<String>,
) -> Result<Prepared, RenderError> {
    let (width, height) = sheet.pixels();
    let portrait = portrait_at(
        drawing.scenario,
        spec,
        (f64::from(width), f64::from(height)),
        drawing.cancel,
    )
    .map_err(|e| {
        drawing.stopped(e, || {
            format!("computing the phase plane {}", output.file.display())
        })
    })?;
    warn_rotations_out_of_view(drawing, output, &portrait);
    Ok(Prepared { portrait, title })
}

/// A steady rotation the trajectories end in but that runs above or below the view is
/// named, with its speeds, in a warning: the figure cannot show it or its legend entry.
fn warn_rotations_out_of_view(drawing: &Drawing<'_>, output: &Output, portrait: &PhasePortrait) {
    let (low, high) = portrait.spec.omega;
    let (low, high) = (low.min(high), low.max(high));
    for (rotation, turn) in &portrait.rotations {
        let speeds = turn.iter().map(|&(_, omega)| omega);
        let (slowest, fastest) = speeds.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), w| {
            (a.min(w), b.max(w))
        });
        if turn.is_empty() || (fastest >= low && slowest <= high) {
            continue;
        }
        let n = crate::numbers::significant;
        drawing.warn(
            output,
            &format!(
                "steady rotation (T = {} s, θ̇ {} to {} rad/s) is outside omega = [{}, {}]: \
                 not drawn, no legend entry; widen omega to show it",
                n(rotation.period),
                n(slowest),
                n(fastest),
                n(low),
                n(high)
            ),
        );
    }
}
