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

/// [`png`] of an owned buffer, given up when `deadline` passes: `Ok(None)` then, at once
/// (the encoder finishes on its own thread and its bytes are dropped; it writes nothing).
pub fn png_until(
    rgb: Vec<u8>,
    size: (u32, u32),
    deadline: Option<crate::deadline::Deadline>,
) -> Result<Option<Vec<u8>>, EncodeError> {
    let Some(deadline) = deadline else {
        return png(&rgb, size).map(Some);
    };
    let (send, receive) = std::sync::mpsc::channel();
    let spawned = std::thread::Builder::new()
        .name("armsim-png".into())
        .spawn(move || {
            let _ = send.send(png(&rgb, size));
        });
    if let Err(reason) = spawned {
        return Err(EncodeError {
            what: "PNG",
            reason: format!("cannot start the encoder's thread: {reason}"),
        });
    }
    let wait = deadline
        .at
        .saturating_duration_since(std::time::Instant::now());
    match receive.recv_timeout(wait) {
        Ok(result) => result.map(Some),
        Err(std::sync::mpsc::RecvTimeoutError::Timeout) => Ok(None),
        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => Err(EncodeError {
            what: "PNG",
            reason: "the encoder stopped without a result".into(),
        }),
    }
}
