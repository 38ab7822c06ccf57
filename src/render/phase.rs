//! A `phase` output: the phase portrait of one joint (field, trajectories, equilibria,
//! separatrices) as a still.

use crate::analysis::phase::{PhasePortrait, portrait_at};
use crate::scenario::{Output, Phase};

use super::figure::{Figure, Picture};
use super::{Drawing, RenderError, Sheet};

/// A phase portrait computed for one sheet, ready to draw.
pub struct Prepared {
    portrait: PhasePortrait,
    title: Option<String>,
}

impl Prepared {
    pub fn figure(&self) -> Picture<'_> {
        Picture::Phase(&self.portrait, self.title.as_deref())
    }
}

/// Computes the phase portrait `spec` of `drawing`'s scenario for `sheet` (its field and
/// curves at the sheet's device pixels), titled `title`.
pub(crate) fn prepare(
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

/// Computes and draws the phase portrait `spec` of `drawing`'s scenario.
pub fn draw(drawing: &Drawing<'_>, output: &Output, spec: &Phase) -> Result<Figure, RenderError> {
    let title = output.title.as_ref().or(drawing.scenario.title.as_ref());
    let prepared = prepare(drawing, output, spec, &Sheet::of(output), title.cloned())?;
    drawing.figure(output, &prepared.figure())
}
