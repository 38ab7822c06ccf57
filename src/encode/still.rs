//! Still images: an RGB buffer to PNG bytes, or a drawing to SVG text.

use super::{EncodeError, Stop};
use crate::deadline::Cancel;

/// PNG bytes of an RGB buffer of `size` (width, height) px, at `dpi` pixels per inch
/// (written in a pHYs chunk, so that the image is placed at its size), filtered row by
/// row as the png crate picks and compressed at zlib level 6. `cancel` is read before
/// compressing; the compression itself is one step: png's `StreamWriter`, which could be
/// fed a band of rows at a time, sync-flushes its zlib stream before finishing, which
/// would add bytes to every PNG.
pub fn png(
    rgb: &[u8],
    (width, height): (u32, u32),
    dpi: f64,
    cancel: Cancel,
) -> Result<Vec<u8>, Stop> {
    let fail = |e: png::EncodingError| EncodeError {
        what: "PNG",
        reason: e.to_string(),
    };
    let per_metre = (dpi / 0.0254).round() as u32;
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Balanced);
    encoder.set_filter(png::Filter::Adaptive);
    encoder.set_pixel_dims(Some(png::PixelDimensions {
        xppu: per_metre,
        yppu: per_metre,
        unit: png::Unit::Meter,
    }));
    let mut writer = encoder.write_header().map_err(fail)?;
    cancel.check()?;
    writer.write_image_data(rgb).map_err(fail)?;
    writer.finish().map_err(fail)?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_phys_chunk_follows_the_header_and_decodes() {
        let bytes = png(&[255; 2 * 3 * 3], (2, 3), 300.0, Cancel::never()).unwrap();
        assert_eq!(&bytes[12..16], b"IHDR");
        assert_eq!(&bytes[37..41], b"pHYs");
        assert_eq!(u32::from_be_bytes(bytes[41..45].try_into().unwrap()), 11811);
        // The png decoder checks every chunk's CRC.
        let image = image::load_from_memory(&bytes).unwrap();
        assert_eq!((image.width(), image.height()), (2, 3));
    }

    /// The bytes the `image` crate's encoder gave with a pHYs chunk spliced in after the
    /// header, as this module wrote them before the png crate's `set_pixel_dims`.
    fn spliced(rgb: &[u8], (width, height): (u32, u32), dpi: f64) -> Vec<u8> {
        use image::ImageEncoder;
        use image::codecs::png::{CompressionType, FilterType, PngEncoder};
        let mut plain = Vec::new();
        PngEncoder::new_with_quality(&mut plain, CompressionType::Default, FilterType::Adaptive)
            .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
            .unwrap();
        let per_metre = (dpi / 0.0254).round() as u32;
        let mut chunk = Vec::new();
        chunk.extend_from_slice(&9u32.to_be_bytes());
        chunk.extend_from_slice(b"pHYs");
        chunk.extend_from_slice(&per_metre.to_be_bytes());
        chunk.extend_from_slice(&per_metre.to_be_bytes());
        chunk.push(1);
        let crc = crc32fast::hash(&chunk[4..]);
        chunk.extend_from_slice(&crc.to_be_bytes());
        // The signature and the IHDR chunk: 8 + 4 + 4 + 13 + 4 bytes.
        [&plain[..33], &chunk, &plain[33..]].concat()
    }

    #[test]
    fn the_png_crate_writes_the_bytes_the_spliced_chunk_gave() {
        let (width, height) = (301u32, 77u32);
        let mut state = 7u32;
        let rgb: Vec<u8> = (0..3 * width * height)
            .map(|i| {
                state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                // Flat stretches and noise, so that every filter gets picked somewhere.
                if (i / 900) % 2 == 0 {
                    250
                } else {
                    (state >> 24) as u8
                }
            })
            .collect();
        for dpi in [96.0, 100.0, 300.0] {
            assert_eq!(
                png(&rgb, (width, height), dpi, Cancel::never()).unwrap(),
                spliced(&rgb, (width, height), dpi)
            );
        }
        let passed = Cancel::after(std::time::Duration::ZERO);
        assert!(matches!(
            png(&rgb, (width, height), 96.0, passed),
            Err(Stop::Cancelled(_))
        ));
    }
}
