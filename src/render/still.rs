//! What a still output kind is to the renderer: its checked spec implements [`Still`] in
//! its own room (`render/<kind>.rs`), found by one line in [`still_of`]. A still drawn alone
//! ([`super::api::still`]) and a panel of a composed figure ([`super::composed`]) are both
//! drawn through it, so neither knows the kinds.

use crate::scenario::{Output, OutputKind};

use super::figure::{Figure, Picture};
use super::{Drawing, RenderError, Sheet};

/// A still kind's renderer: how its figure's data is computed for a sheet.
pub(crate) trait Still {
    /// Computes the data of `output`'s figure (this spec's) for `sheet`, whatever is
    /// sampled by pixel at the sheet's device pixels, titled `title`.
    fn prepare(
        &self,
        drawing: &Drawing<'_>,
        output: &Output,
        sheet: &Sheet,
        title: Option<String>,
    ) -> Result<Box<dyn Prepared>, RenderError>;

    /// The still drawn alone: its own sheet and title, finished there, with the data files
    /// its kind writes beside it.
    fn draw(&self, drawing: &Drawing<'_>, output: &Output) -> Result<Figure, RenderError> {
        let title = output.title.as_ref().or(drawing.scenario.title.as_ref());
        let sheet = Sheet::of(output);
        let mut prepared = self.prepare(drawing, output, &sheet, title.cloned())?;
        prepared.finish(drawing, output, &sheet)?;
        let mut figure = drawing.figure(output, &prepared.figure())?;
        figure.data = prepared.data();
        Ok(figure)
    }
}

/// A still's data computed for a sheet, ready to draw.
pub(crate) trait Prepared {
    fn figure(&self) -> Picture<'_>;

    /// The same data laid out on `sheet` instead (a panel shrunk to line its plot up), for
    /// kinds whose layout is their sheet's; `None` where drawing on `sheet` lays it out.
    fn on(&self, _sheet: &Sheet) -> Option<Box<dyn Prepared>> {
        None
    }

    /// Whatever is worked out once the figure's place is final: a basin map refined to
    /// the device pixels of its plot on `sheet`. Gives whether anything changed.
    fn finish(
        &mut self,
        _drawing: &Drawing<'_>,
        _output: &Output,
        _sheet: &Sheet,
    ) -> Result<bool, RenderError> {
        Ok(false)
    }

    /// The data files written beside the still drawn alone: path below the output folder,
    /// and bytes.
    fn data(&self) -> Vec<(std::path::PathBuf, Vec<u8>)> {
        Vec::new()
    }
}

/// The renderer of a still kind; `None` for an animation. The registry of still kinds: a
/// new still is its spec's variant of [`OutputKind`] and one line here.
pub(crate) fn still_of(kind: &OutputKind) -> Option<&dyn Still> {
    Some(match kind {
        OutputKind::Phase(spec) => spec,
        OutputKind::Basins(spec) => spec,
        OutputKind::Sweep(spec) => spec,
        OutputKind::Frame(spec) => spec,
        OutputKind::TimeSeries(spec) => spec,
        OutputKind::Strobe(spec) => spec,
        OutputKind::Figure(spec) => spec,
        OutputKind::Animation(_) => return None,
    })
}
