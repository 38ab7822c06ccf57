//! What comparing two rasters finds, and the arithmetic both comparisons share: the
//! decode errors and size limits, and the sums behind the RMS over channels on 0–255 that a
//! PNG ([`super::raster`]) and every frame of a GIF ([`super::animation`]) are judged by.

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
pub(crate) const MAX_DECODE_BYTES: u64 = MAX_SIDE as u64 * MAX_SIDE as u64 * 8;

/// Refuses a picture whose header declares more than [`MAX_SIDE`] px a side, before
/// anything that size is allocated.
pub(crate) fn check_declared(format: &str, width: u32, height: u32) -> Result<(), DecodeError> {
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(DecodeError::new(format!(
            "the {format} declares {width}×{height} px, more than the {MAX_SIDE} px a side \
             armsim renders or compares"
        )));
    }
    Ok(())
}

/// Why two images of these sizes (px) cannot be compared pixel by pixel, if they cannot.
pub(crate) fn size_change((wa, ha): (u32, u32), (wb, hb): (u32, u32)) -> Option<String> {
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
    pub(crate) fn account(&mut self, p: &[u8], q: &[u8], sign: i64) {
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
