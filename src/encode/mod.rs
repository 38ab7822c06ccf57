//! Turning drawn pixels into file bytes: GIF animations with a fixed palette and changed
//! rectangles, PNG and SVG stills. Pure functions over buffers; files are written by
//! [`crate::output`].

pub mod gif;
pub mod lzw;
pub mod palette;
pub mod still;

/// Encoding failed.
#[derive(Debug, thiserror::Error)]
#[error("cannot encode {what}: {reason}")]
pub struct EncodeError {
    pub what: &'static str,
    pub reason: String,
}
