//! Figures drawn onto a [`canvas::Canvas`]: plotters composes the charts through the
//! canvas' `DrawingBackend`, data goes onto it in f64 pixels, and the resulting
//! [`scene::Scene`] becomes a PNG, a GIF frame, an SVG or a PDF in [`crate::encode`].
//! Nothing here integrates: drawers take sampled data.

pub mod arm;
pub mod axes;
pub mod basins;
pub mod canvas;
pub mod colourbar;
pub mod legend;
pub mod phase;
pub mod scene;
pub mod series;
pub mod shaping;
pub mod strobe;
pub mod style;
pub mod sweep;
pub mod text;
pub mod ticks;
pub mod viridis;

/// The family name plotters' text styles carry; every text is set in the shipped font
/// ([`text`]) whatever the name.
pub(crate) const FONT_FAMILY: &str = "DejaVu Sans";

/// Drawing failed (a backend error: nothing a scenario can cause).
#[derive(Debug, thiserror::Error)]
#[error("drawing failed: {0}")]
pub struct DrawError(pub String);

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for DrawError
{
    fn from(error: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        DrawError(error.to_string())
    }
}

/// Legend names and notes that read "θ̇" where the font has the combining dot, else "θ'",
/// as markup of a math symbol ([`text::math`]: "$θ̇$").
pub fn dotted(symbol: &str) -> String {
    let dotted = format!("{symbol}\u{307}");
    if text::covers(&text::math(&dotted)) {
        text::math(&dotted)
    } else {
        text::math(&format!("{symbol}'"))
    }
}
