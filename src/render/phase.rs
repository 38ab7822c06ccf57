//! A `phase` output: the phase portrait of one joint (field, trajectories, equilibria,
//! separatrices) as a still.

use crate::analysis::phase::{PhasePortrait, portrait_at};
use crate::scenario::{Output, Phase};

use super::figure::Figure;
use super::{Context, RenderError, Rendered, Sheet};

/// A phase portrait computed for one sheet, ready to draw.
pub struct Prepared {
    portrait: PhasePortrait,
    title: Option<String>,
}

impl Prepared {
    pub fn figure(&self) -> Figure<'_> {
        Figure::Phase(&self.portrait, self.title.as_deref())
    }
}

/// Computes the phase portrait `spec` of `context`'s scenario for `sheet` (its field and
/// curves at the sheet's device pixels), titled `title`.
pub fn prepare(
    context: &Context<'_>,
    output: &Output,
    spec: &Phase,
    sheet: &Sheet,
    title: Option<String>,
) -> Result<Prepared, RenderError> {
    let (width, height) = sheet.pixels();
    let portrait = portrait_at(
        context.scenario,
        spec,
        (f64::from(width), f64::from(height)),
    )
    .map_err(|e| {
        context.stopped(e, || {
            format!("computing the phase plane {}", output.file.display())
        })
    })?;
    Ok(Prepared { portrait, title })
}

/// Computes and draws the phase portrait `spec` of `context`'s scenario.
pub fn render(
    context: &Context<'_>,
    output: &Output,
    spec: &Phase,
) -> Result<Rendered, RenderError> {
    let title = output.title.as_ref().or(context.scenario.title.as_ref());
    let prepared = prepare(context, output, spec, &Sheet::of(output), title.cloned())?;
    Ok(Rendered::alone(context.still(output, &prepared.figure())?))
}
