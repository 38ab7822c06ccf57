//! Pixel comparison of two raster artifacts (PNG, or every frame of a GIF or APNG): RMS
//! over channels on 0–255, the frame that differs most, and a picture of where. A still PNG
//! is compared here; a GIF or an APNG frame by frame in [`super::animation`].

use image::RgbaImage;

use super::compare::{
    Comparison, DecodeError, MAX_DECODE_BYTES, Side, check_declared, rms, size_change,
};

/// Whether `bytes` are an APNG: a PNG with an `acTL` chunk before its image data.
pub(crate) fn is_apng(bytes: &[u8]) -> bool {
    if !bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        return false;
    }
    let mut at = 8;
    while at + 8 <= bytes.len() {
        let length =
            u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]) as usize;
        match &bytes[at + 4..at + 8] {
            b"acTL" => return true,
            b"IDAT" | b"IEND" => return false,
            _ => at = at.saturating_add(12).saturating_add(length),
        }
    }
    false
}

/// Compares two still PNGs, `baseline` and `new` being their bytes.
pub(crate) fn compare_still(baseline: &[u8], new: &[u8]) -> Result<Comparison, Side> {
    let a = decode_png(baseline).map_err(Side::Baseline)?;
    let b = decode_png(new).map_err(Side::New)?;
    Ok(compare_images(a, b))
}

fn decode_png(bytes: &[u8]) -> Result<RgbaImage, DecodeError> {
    use image::ImageDecoder;
    let unreadable = |e: image::ImageError| DecodeError::new(format!("not a readable PNG: {e}"));
    let mut limits = image::Limits::no_limits();
    limits.max_alloc = Some(MAX_DECODE_BYTES);
    let decoder = image::codecs::png::PngDecoder::with_limits(std::io::Cursor::new(bytes), limits)
        .map_err(unreadable)?;
    let (width, height) = decoder.dimensions();
    check_declared("PNG", width, height)?;
    image::DynamicImage::from_decoder(decoder)
        .map(|image| image.into_rgba8())
        .map_err(unreadable)
}

fn compare_images(a: RgbaImage, b: RgbaImage) -> Comparison {
    if let Some(reason) = size_change(a.dimensions(), b.dimensions()) {
        return Comparison::Incomparable(reason);
    }
    Comparison::Compared {
        rms: rms(&a, &b),
        frame: 0,
        frames: 1,
        baseline: a,
        new: b,
    }
}

/// Where two same-sized images differ: the baseline faded to a light grey, and every pixel
/// that differs in red, the stronger the larger the difference.
pub fn difference_image(baseline: &RgbaImage, new: &RgbaImage) -> RgbaImage {
    let mut out = RgbaImage::new(baseline.width(), baseline.height());
    for ((p, q), o) in baseline.pixels().zip(new.pixels()).zip(out.pixels_mut()) {
        let difference = (0..4)
            .map(|c| (i32::from(p[c]) - i32::from(q[c])).unsigned_abs())
            .max()
            .unwrap_or(0);
        // Luma of the baseline over white, then faded to a quarter of its contrast.
        let alpha = f64::from(p[3]) / 255.0;
        let luma = 0.299 * f64::from(p[0]) + 0.587 * f64::from(p[1]) + 0.114 * f64::from(p[2]);
        let grey = 255.0 - (255.0 - (luma * alpha + 255.0 * (1.0 - alpha))) * 0.25;
        o.0 = if difference == 0 {
            let g = grey.round() as u8;
            [g, g, g, 255]
        } else {
            // Even a one-level change shows: at least 40 % red over the grey.
            let strength = (0.4 + 0.6 * f64::from(difference) / 64.0).min(1.0);
            let mix = |target: f64| (grey + (target - grey) * strength).round() as u8;
            [mix(220.0), mix(0.0), mix(40.0), 255]
        };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_counts_channels_as_matplotlib_does() {
        let a = RgbaImage::from_pixel(4, 4, image::Rgba([10, 20, 30, 255]));
        let mut b = a.clone();
        assert_eq!(rms(&a, &b), 0.0);
        // One channel of one pixel off by 48: √(48² / (16 · 3)) = √48.
        b.get_pixel_mut(1, 2).0[0] = 58;
        assert!((rms(&a, &b) - 48f64.sqrt()).abs() < 1e-12);
        // Not opaque: alpha counts, √(48² / (16 · 4)) = 6.
        let mut c = a.clone();
        c.get_pixel_mut(1, 2).0[0] = 58;
        c.get_pixel_mut(3, 3).0[3] = 254;
        let expected = ((48.0f64 * 48.0 + 1.0) / 64.0).sqrt();
        assert!((rms(&a, &c) - expected).abs() < 1e-12);
    }

    #[test]
    fn the_difference_image_marks_exactly_the_changed_pixels() {
        let a = RgbaImage::from_pixel(3, 2, image::Rgba([0, 0, 0, 255]));
        let mut b = a.clone();
        b.get_pixel_mut(2, 1).0 = [1, 0, 0, 255];
        let d = difference_image(&a, &b);
        for (x, y, p) in d.enumerate_pixels() {
            let red = p[0] > p[1] + 40;
            assert_eq!(red, (x, y) == (2, 1), "({x}, {y}) {p:?}");
        }
    }
}
