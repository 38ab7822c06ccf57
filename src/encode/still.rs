//! Still images: an RGB buffer to PNG bytes, or a drawing to SVG text.

use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};

use super::EncodeError;

/// PNG bytes of an RGB buffer of `size` (width, height) px.
pub fn png(rgb: &[u8], (width, height): (u32, u32)) -> Result<Vec<u8>, EncodeError> {
    let mut bytes = Vec::new();
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Default, FilterType::Adaptive)
        .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| EncodeError {
            what: "PNG",
            reason: e.to_string(),
        })?;
    Ok(bytes)
}
