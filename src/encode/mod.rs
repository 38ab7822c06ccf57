//! Turning drawn scenes into file bytes: pixels with tiny-skia ([`raster`]), GIF
//! animations with a fixed palette and changed rectangles, H.264 MP4 videos, PNG, SVG and PDF stills. Pure
//! functions over buffers; files are written by [`crate::publish::output`].

pub mod apng;
pub mod changes;
pub mod gif;
mod glyphs;
pub(crate) mod lzw;
pub mod mp4;
pub mod palette;
pub mod pdf;
mod pdf_fonts;
pub mod raster;
mod skia;
pub mod still;
pub mod svg;
pub mod yuv;

/// Encoding failed.
#[derive(Debug, thiserror::Error)]
#[error("cannot encode {what}: {reason}")]
pub struct EncodeError {
    pub what: &'static str,
    pub reason: String,
}

/// Why no bytes came out: the encoder failed, or the [`crate::deadline::Cancel`] token
/// stopped it.
#[derive(Debug, thiserror::Error)]
pub enum Stop {
    #[error(transparent)]
    Failed(#[from] EncodeError),
    #[error(transparent)]
    Cancelled(#[from] crate::deadline::Cancelled),
}
