//! A `phase` output: the phase portrait of one joint (field, trajectories, equilibria,
//! separatrices) as a still.

use crate::analysis::phase::portrait_at;
use crate::scenario::{Output, Phase};

use super::figure::Figure;
use super::{Context, RenderError, Rendered};

/// Computes and draws the phase portrait `spec` of `context`'s scenario.
pub fn render(
    context: &Context<'_>,
    output: &Output,
    spec: &Phase,
) -> Result<Rendered, RenderError> {
    let scenario = context.scenario;
    let (width, height) = super::pixel_size(output);
    let portrait =
        portrait_at(scenario, spec, (f64::from(width), f64::from(height))).map_err(|e| {
            context.stopped(e, || {
                format!("computing the phase plane {}", output.file.display())
            })
        })?;
    let artifact = context.still(
        output,
        &Figure::Phase(
            &portrait,
            output.title.as_deref().or(scenario.title.as_deref()),
        ),
    )?;
    Ok(Rendered::alone(artifact))
}
