//! Still images: an RGB buffer to PNG bytes, or a drawing to SVG text.

use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};

use super::EncodeError;

/// PNG bytes of an RGB buffer of `size` (width, height) px, at `dpi` pixels per inch
/// (written in a pHYs chunk, so that the image is placed at its size).
pub fn png(rgb: &[u8], (width, height): (u32, u32), dpi: f64) -> Result<Vec<u8>, EncodeError> {
    let mut bytes = Vec::new();
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Default, FilterType::Adaptive)
        .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| EncodeError {
            what: "PNG",
            reason: e.to_string(),
        })?;
    Ok(with_phys(bytes, dpi))
}

/// The signature and the IHDR chunk: 8 + 4 + 4 + 13 + 4 bytes.
const BEFORE_PHYS: usize = 33;

/// `png` with a pHYs chunk (pixels per metre, unit 1) of `dpi` right after its IHDR.
fn with_phys(png: Vec<u8>, dpi: f64) -> Vec<u8> {
    let per_metre = (dpi / 0.0254).round() as u32;
    let mut chunk = Vec::with_capacity(21);
    chunk.extend_from_slice(&9u32.to_be_bytes());
    chunk.extend_from_slice(b"pHYs");
    chunk.extend_from_slice(&per_metre.to_be_bytes());
    chunk.extend_from_slice(&per_metre.to_be_bytes());
    chunk.push(1);
    let crc = crc32fast::hash(&chunk[4..]);
    chunk.extend_from_slice(&crc.to_be_bytes());
    let mut bytes = Vec::with_capacity(png.len() + chunk.len());
    bytes.extend_from_slice(&png[..BEFORE_PHYS]);
    bytes.extend_from_slice(&chunk);
    bytes.extend_from_slice(&png[BEFORE_PHYS..]);
    bytes
}

/// [`png`] of an owned buffer, given up when `deadline` passes: `Ok(None)` then, at once
/// (the encoder finishes on its own thread and its bytes are dropped; it writes nothing).
pub fn png_until(
    rgb: Vec<u8>,
    size: (u32, u32),
    dpi: f64,
    deadline: Option<crate::deadline::Deadline>,
) -> Result<Option<Vec<u8>>, EncodeError> {
    let Some(deadline) = deadline else {
        return png(&rgb, size, dpi).map(Some);
    };
    let (send, receive) = std::sync::mpsc::channel();
    let spawned = std::thread::Builder::new()
        .name("armsim-png".into())
        .spawn(move || {
            let _ = send.send(png(&rgb, size, dpi));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_phys_chunk_follows_the_header_and_decodes() {
        let bytes = png(&[255; 2 * 3 * 3], (2, 3), 300.0).unwrap();
        assert_eq!(&bytes[12..16], b"IHDR");
        assert_eq!(&bytes[37..41], b"pHYs");
        assert_eq!(u32::from_be_bytes(bytes[41..45].try_into().unwrap()), 11811);
        // The png decoder checks every chunk's CRC.
        let image = image::load_from_memory(&bytes).unwrap();
        assert_eq!((image.width(), image.height()), (2, 3));
    }
}
