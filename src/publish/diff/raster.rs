//! Pixel comparison of two raster artifacts (PNG, or every frame of a GIF): RMS over
//! channels on 0–255, the frame that differs most, and a picture of where.

use image::RgbaImage;

/// What comparing two rasters found.
#[derive(Debug, Clone)]
pub enum Comparison {
    /// Same size and frame count: the RMS of the frame that differs most, and that frame
    /// (0 for a PNG) as it is in each file.
    Compared {
        rms: f64,
        frame: u64,
        frames: u64,
        baseline: RgbaImage,
        new: RgbaImage,
    },
    /// Not comparable pixel by pixel: why, in words.
    Incomparable(String),
}

/// Decoding failed: the file is not the raster its name says.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct DecodeError(String);

impl DecodeError {
    pub fn new(reason: String) -> Self {
        Self(reason)
    }
}

/// The raster formats compared pixel by pixel, by file name.
pub fn is_raster(path: &str) -> bool {
    is_gif(path) || path.to_ascii_lowercase().ends_with(".png")
}

/// Whether `path` names a GIF, compared frame by frame.
pub fn is_gif(path: &str) -> bool {
    path.to_ascii_lowercase().ends_with(".gif")
}

/// Compares two files of the raster format `path` names, `baseline` and `new` being their
/// bytes. GIF frames are compared one pair at a time ([`super::animation`]), so a long GIF
/// is never held whole.
pub fn compare(path: &str, baseline: &[u8], new: &[u8]) -> Result<Comparison, Side> {
    if is_gif(path) {
        super::animation::compare_gif(baseline, new)
    } else {
        let a = decode_png(baseline).map_err(Side::Baseline)?;
        let b = decode_png(new).map_err(Side::New)?;
        Ok(compare_still(a, b))
    }
}

/// Which file failed to decode.
#[derive(Debug)]
pub enum Side {
    Baseline(DecodeError),
    New(DecodeError),
}

/// The largest picture side `diff` decodes, px: the largest `render` writes
/// ([`MAX_PIXEL_SIDE`](crate::scenario::MAX_PIXEL_SIDE), 16 384 px).
pub const MAX_SIDE: u32 = crate::scenario::MAX_PIXEL_SIDE as u32;

/// The most memory one decoded PNG may take, bytes: a 16 384² picture at 16 bits per
/// channel RGBA (2 GiB); armsim's own PNGs, 8 bits per channel, take half of that.
pub const MAX_DECODE_BYTES: u64 = MAX_SIDE as u64 * MAX_SIDE as u64 * 8;

/// Refuses a picture whose header declares more than [`MAX_SIDE`] px a side, before
/// anything that size is allocated.
pub fn check_declared(format: &str, width: u32, height: u32) -> Result<(), DecodeError> {
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(DecodeError(format!(
            "the {format} declares {width}×{height} px, more than the {MAX_SIDE} px a side \
             armsim renders or compares"
        )));
    }
    Ok(())
}

fn decode_png(bytes: &[u8]) -> Result<RgbaImage, DecodeError> {
    use image::ImageDecoder;
    let unreadable = |e: image::ImageError| DecodeError(format!("not a readable PNG: {e}"));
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

fn compare_still(a: RgbaImage, b: RgbaImage) -> Comparison {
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

/// Why two images of these sizes (px) cannot be compared pixel by pixel, if they cannot.
pub fn size_change((wa, ha): (u32, u32), (wb, hb): (u32, u32)) -> Option<String> {
    ((wa, ha) != (wb, hb)).then(|| format!("{wa}×{ha} px → {wb}×{hb} px"))
}

/// The root mean square difference of two same-sized images over channels, on 0–255
/// (see [`Sums::rms`]).
pub fn rms(a: &RgbaImage, b: &RgbaImage) -> f64 {
    let mut sums = Sums::default();
    for (p, q) in a.pixels().zip(b.pixels()) {
        sums.account(&p.0, &q.0, 1);
    }
    sums.rms(u64::from(a.width()) * u64::from(a.height()))
}

/// The sums behind the RMS of two same-sized images, pixel pair by pixel pair: whole
/// images here, and kept up to date over what each GIF frame changes in
/// [`super::animation`].
#[derive(Default)]
pub struct Sums {
    /// Σ (a − b)² over the red, green and blue channels.
    colour: u64,
    /// Σ (a − b)² over alpha.
    alpha: u64,
    /// Pixels that are not fully opaque, in both files together.
    translucent: u64,
}

impl Sums {
    /// The sums of two fully transparent images of `pixels` pixels.
    pub fn transparent(pixels: u64) -> Self {
        Self {
            translucent: 2 * pixels,
            ..Self::default()
        }
    }

    /// Adds (`sign` = 1) or takes out (−1) one pixel pair's part.
    #[inline]
    pub fn account(&mut self, p: &[u8], q: &[u8], sign: i64) {
        let d = |c: usize| {
            let d = i64::from(p[c]) - i64::from(q[c]);
            d * d
        };
        let colour = d(0) + d(1) + d(2);
        let alpha = d(3);
        let step = |total: &mut u64, part: i64| *total = total.wrapping_add_signed(sign * part);
        step(&mut self.colour, colour);
        step(&mut self.alpha, alpha);
        step(
            &mut self.translucent,
            i64::from(p[3] != 255) + i64::from(q[3] != 255),
        );
    }

    /// The RMS over channels on 0–255. As matplotlib's `calculate_rms` does after
    /// `compare_images` loads them, alpha counts only when either image is not fully opaque.
    pub fn rms(&self, pixels: u64) -> f64 {
        let (sum, channels) = if self.translucent == 0 {
            (self.colour, 3)
        } else {
            (self.colour + self.alpha, 4)
        };
        if pixels == 0 {
            0.0
        } else {
            (sum as f64 / (pixels * channels) as f64).sqrt()
        }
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
