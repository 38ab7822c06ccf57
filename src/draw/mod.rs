//! Drawing with plotters, against any `DrawingBackend`: the same functions draw a GIF frame
//! into an RGB buffer, a PNG or an SVG. Nothing here integrates: drawers take sampled data.

pub mod arm;
pub mod phase;
pub mod series;
pub mod style;

use std::sync::Once;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;

use style::{BACKGROUND, GRID, INK};

/// The font every text is set in, compiled into the binary (no system fonts).
pub const FONT_FAMILY: &str = "sans-serif";
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Registers the shipped font with plotters; cheap after the first call.
pub fn register_font() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        // The font is compiled in and known to parse (tests draw text with it).
        let _ = plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT);
    });
}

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

/// Labels, legends and captions.
pub fn label_font() -> TextStyle<'static> {
    (FONT_FAMILY, style::LABEL_SIZE).into_font().color(&INK)
}

/// Figure titles.
pub fn title_font() -> TextStyle<'static> {
    (FONT_FAMILY, style::TITLE_SIZE).into_font().color(&INK)
}

/// A chart over f64 axes, as every figure here has.
pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The grid, axes and axis descriptions every figure shares.
pub fn draw_mesh<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    x_desc: Option<&str>,
    y_desc: &str,
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    let mut mesh = chart.configure_mesh();
    mesh.max_light_lines(0)
        .bold_line_style(GRID)
        .axis_style(INK)
        .label_style(label_font())
        .axis_desc_style(label_font())
        .y_desc(y_desc);
    if let Some(x_desc) = x_desc {
        mesh.x_desc(x_desc);
    }
    mesh.draw()?;
    Ok(())
}

/// The legend of the labelled series, framed, at `position`.
pub fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(BACKGROUND.mix(0.85))
        .border_style(INK)
        .label_font(label_font())
        .draw()?;
    Ok(())
}
