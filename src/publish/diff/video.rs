//! Two MP4s compared frame by frame: each H.264 track is read by the `mp4` crate, its
//! pictures decoded by OpenH264's decoder (Cisco's source, the same compiled-in library
//! that codes them), converted back to RGB as BT.709 limited range says (what armsim's
//! coder wrote, [`crate::encode`]'s `yuv`), and judged by the RMS over channels on 0–255 that
//! PNGs and GIF frames are judged by.
//!
//! H.264 is lossy: two MP4s of frames that differ a little differ by more than their
//! frames do, as each coding adds its own error where the pictures differ. So an MP4's
//! tolerance is the one asked for plus [`allowance`], the coding error of both files'
//! quantizers (see there), and the row says so.

#[cfg(feature = "mp4")]
use std::io::Cursor;

use image::RgbaImage;
#[cfg(feature = "mp4")]
use openh264::OpenH264API;
#[cfg(feature = "mp4")]
use openh264::decoder::{Decoder, DecoderConfig};

use crate::scenario::{DEFAULT_MP4_QUALITY, mp4_quantizer as quantizer};

#[cfg(feature = "mp4")]
use super::compare::check_declared;
use super::compare::{Comparison, DecodeError, Side, Sums, size_change};

/// The most frames `diff` decodes from one MP4 (a 120 fps animation of about 40 minutes).
#[cfg(feature = "mp4")]
const MAX_FRAMES: u32 = 300_000;

/// The colour an MP4 loses by keeping one chroma sample per 2 × 2 pixels (4:2:0), as RMS
/// on 0–255: thin coloured lines on paper, armsim's frames, lose up to about 2.6 at any
/// quantizer (`tests/it/mp4.rs` measures it at quality 100).
pub const CHROMA_RMS: f64 = 3.0;

/// The RMS coding error, on 0–255, that armsim's MP4 at quantizer `qp` adds to a frame at
/// most: the chroma subsampling's [`CHROMA_RMS`] and a sixth of the quantizer step
/// 0.625 · 2^(QP/6), independent, so added as √(a² + b²). (Uniform quantization errs by
/// step/√12 on a coefficient it quantizes at all; armsim's frames are mostly flat paper
/// coded exactly.) `tests/it/mp4.rs` decodes a spin's frames with ffmpeg at qualities 0–100
/// against its lossless APNG: every frame is within this and its worst is at least half
/// of it (RMS 4.1 at the default QP 31, against 4.8).
pub fn coding_rms(qp: u8) -> f64 {
    CHROMA_RMS.hypot(0.625 * 2f64.powf(f64::from(qp) / 6.0) / 6.0)
}

/// What the RMS of two MP4s' frames may exceed their frames' own difference by: the two
/// codings' errors, independent, add as √(e₁² + e₂²). `None` quality is the default's.
pub fn allowance(baseline: Option<u8>, new: Option<u8>) -> f64 {
    let e = |q: Option<u8>| coding_rms(quantizer(q.unwrap_or(DEFAULT_MP4_QUALITY)));
    e(baseline).hypot(e(new))
}

/// An MP4's video track, read picture by picture.
#[cfg(feature = "mp4")]
struct Video<'a> {
    reader: mp4::Mp4Reader<Cursor<&'a [u8]>>,
    track: u32,
    samples: u32,
    next: u32,
    decoder: Decoder,
    /// The SPS and PPS with start codes, given to the decoder before the first picture.
    headers: Option<Vec<u8>>,
    width: u32,
    height: u32,
}

#[cfg(feature = "mp4")]
fn unreadable(e: impl std::fmt::Display) -> DecodeError {
    DecodeError::new(format!("not a readable MP4: {e}"))
}

/// Appends a NAL unit to an Annex B stream.
#[cfg(feature = "mp4")]
fn annex_b(stream: &mut Vec<u8>, nal: &[u8]) {
    stream.extend_from_slice(&[0, 0, 0, 1]);
    stream.extend_from_slice(nal);
}

#[cfg(feature = "mp4")]
impl<'a> Video<'a> {
    fn new(bytes: &'a [u8]) -> Result<Self, DecodeError> {
        let reader = mp4::Mp4Reader::read_header(Cursor::new(bytes), bytes.len() as u64)
            .map_err(unreadable)?;
        let Some(track) = reader
            .tracks()
            .values()
            .find(|t| matches!(t.track_type(), Ok(mp4::TrackType::Video)))
        else {
            return Err(DecodeError::new("the MP4 has no video track".into()));
        };
        let (width, height) = (u32::from(track.width()), u32::from(track.height()));
        check_declared("MP4", width, height)?;
        let samples = track.sample_count();
        if samples > MAX_FRAMES {
            return Err(DecodeError::new(format!(
                "the MP4 declares {samples} frames, more than the {MAX_FRAMES} armsim compares"
            )));
        }
        let mut headers = Vec::new();
        annex_b(
            &mut headers,
            track.sequence_parameter_set().map_err(unreadable)?,
        );
        annex_b(
            &mut headers,
            track.picture_parameter_set().map_err(unreadable)?,
        );
        let decoder = Decoder::with_api_config(OpenH264API::from_source(), DecoderConfig::new())
            .map_err(unreadable)?;
        Ok(Self {
            track: track.track_id(),
            reader,
            samples,
            next: 1,
            decoder,
            headers: Some(headers),
            width,
            height,
        })
    }

    /// The next picture as opaque RGBA, or `None` after the last.
    fn next(&mut self) -> Result<Option<RgbaImage>, DecodeError> {
        if self.next > self.samples {
            return Ok(None);
        }
        let sample = self
            .reader
            .read_sample(self.track, self.next)
            .map_err(unreadable)?
            .ok_or_else(|| DecodeError::new(format!("frame {} is missing", self.next)))?;
        let mut stream = self.headers.take().unwrap_or_default();
        // A sample is NAL units, each after its 4-byte big-endian length.
        let mut rest: &[u8] = &sample.bytes;
        while !rest.is_empty() {
            let (length, tail) = rest
                .split_at_checked(4)
                .ok_or_else(|| DecodeError::new(format!("frame {} is cut short", self.next)))?;
            let length = u32::from_be_bytes([length[0], length[1], length[2], length[3]]) as usize;
            let nal = tail
                .get(..length)
                .ok_or_else(|| DecodeError::new(format!("frame {} is cut short", self.next)))?;
            annex_b(&mut stream, nal);
            rest = &tail[length..];
        }
        let frame = self.next;
        self.next += 1;
        let picture = self
            .decoder
            .decode(&stream)
            .map_err(unreadable)?
            .ok_or_else(|| DecodeError::new(format!("frame {frame} decodes to no picture")))?;
        Ok(Some(to_rgba(&picture, (self.width, self.height))?))
    }
}

/// A decoded I420 picture as opaque RGBA, BT.709 limited range, each chroma sample
/// spread over its 2 × 2 pixels (as armsim's coder averaged them).
#[cfg(feature = "mp4")]
fn to_rgba(
    picture: &openh264::decoder::DecodedYUV<'_>,
    (w, h): (u32, u32),
) -> Result<RgbaImage, DecodeError> {
    use openh264::formats::YUVSource;
    let (pw, ph) = picture.dimensions();
    if (pw as u32, ph as u32) != (w, h) {
        return Err(DecodeError::new(format!(
            "a picture is {pw}×{ph} px in a {w}×{h} px track"
        )));
    }
    let (ys, us, _) = picture.strides();
    let (y_plane, u_plane, v_plane) = (picture.y(), picture.u(), picture.v());
    let mut image = RgbaImage::new(w, h);
    for (row, line) in image.rows_mut().enumerate() {
        for (column, pixel) in line.enumerate() {
            let l = f64::from(y_plane[row * ys + column]) - 16.0;
            let at = (row / 2) * us + column / 2;
            let cb = f64::from(u_plane[at]) - 128.0;
            let cr = f64::from(v_plane[at]) - 128.0;
            // R' = Y' + 2(1 − Kr) Cr, B' = Y' + 2(1 − Kb) Cb, G' from Y' = Kr R' + Kg G' + Kb B',
            // with Y' = 255 (Y − 16)/219 and Cb, Cr scaled by 255/224.
            let y = l * 255.0 / 219.0;
            let (cb, cr) = (cb * 255.0 / 224.0, cr * 255.0 / 224.0);
            let r = y + 1.5748 * cr;
            let b = y + 1.8556 * cb;
            let g = (y - 0.2126 * r - 0.0722 * b) / 0.7152;
            let byte = |v: f64| v.round().clamp(0.0, 255.0) as u8;
            pixel.0 = [byte(r), byte(g), byte(b), 255];
        }
    }
    Ok(image)
}

/// Without the `mp4` feature no MP4 can be read: `diff` says so for each MP4 it meets.
#[cfg(not(feature = "mp4"))]
struct Video {
    width: u32,
    height: u32,
    samples: u32,
    never: std::convert::Infallible,
}

#[cfg(not(feature = "mp4"))]
impl Video {
    fn new(_bytes: &[u8]) -> Result<Self, DecodeError> {
        Err(DecodeError::new(crate::names::WITHOUT_MP4.into()))
    }

    fn next(&mut self) -> Result<Option<RgbaImage>, DecodeError> {
        match self.never {}
    }
}

/// Compares two MP4s frame by frame: the RMS of the frame that differs most, and that
/// frame decoded from each. Two pictures at a time are held, never the whole video.
pub fn compare(baseline: &[u8], new: &[u8]) -> Result<Comparison, Side> {
    let mut a = Video::new(baseline).map_err(Side::Baseline)?;
    let mut b = Video::new(new).map_err(Side::New)?;
    if let Some(reason) = size_change((a.width, a.height), (b.width, b.height)) {
        return Ok(Comparison::Incomparable(reason));
    }
    if a.samples != b.samples {
        return Ok(Comparison::Incomparable(format!(
            "{} frames → {} frames",
            a.samples, b.samples
        )));
    }
    let pixels = u64::from(a.width) * u64::from(a.height);
    let mut worst: Option<(f64, u64, RgbaImage, RgbaImage)> = None;
    let mut frame = 0u64;
    while let (Some(x), Some(y)) = (
        a.next().map_err(Side::Baseline)?,
        b.next().map_err(Side::New)?,
    ) {
        let mut sums = Sums::default();
        for (p, q) in x.pixels().zip(y.pixels()) {
            sums.account(&p.0, &q.0, 1);
        }
        let rms = sums.rms(pixels);
        if worst.as_ref().is_none_or(|(w, ..)| rms > *w) {
            worst = Some((rms, frame, x, y));
        }
        frame += 1;
    }
    match worst {
        Some((rms, frame, baseline, new)) => Ok(Comparison::Compared {
            rms,
            frame,
            frames: u64::from(a.samples),
            baseline,
            new,
        }),
        None => Ok(Comparison::Incomparable("no frames".into())),
    }
}

/// Frame `n` (from 0) of an MP4, decoded as [`compare`] decodes it.
pub fn frame(bytes: &[u8], n: u64) -> Result<RgbaImage, DecodeError> {
    let mut video = Video::new(bytes)?;
    for _ in 0..n {
        video.next()?;
    }
    video
        .next()?
        .ok_or_else(|| DecodeError::new(format!("the MP4 has no frame {n}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantizers_and_allowances() {
        // The step doubles every 6 QP.
        let step = |qp| coding_rms(qp).powi(2) - CHROMA_RMS.powi(2);
        assert!((step(37) / step(31) - 4.0).abs() < 1e-9);
        let one = coding_rms(31);
        assert!((allowance(None, Some(40)) - one * 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn garbage_is_a_decode_error() {
        assert!(matches!(
            compare(b"not a video", b"x"),
            Err(Side::Baseline(_))
        ));
    }
}
