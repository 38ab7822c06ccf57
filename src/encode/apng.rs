//! APNG animations: full colour, lossless. The first frame is the whole image; each later
//! frame is the rectangle that changed ([`Changes`], as GIF frames have it), RGBA with the
//! unchanged pixels in it transparent, blended over the frame before it (`APNG_BLEND_OP_OVER`)
//! and kept (`APNG_DISPOSE_OP_NONE`). Every frame lasts the same exact fraction of a second
//! (`delay_num / delay_den`), and the animation loops forever.
//!
//! Frames are filtered and compressed independently by the `png` crate ([`encode_frame`],
//! safe to run in parallel: its own `Writer` compresses on the writing thread), and written in
//! order by [`ApngWriter`], which streams: nothing is kept per frame.

use std::io::Write;

use super::EncodeError;
use super::changes::{BYTES, Changes};
use crate::deadline::{Cancel, Cancelled};
use crate::geometry::Rect;

/// One frame compressed: where its rectangle is, px, and its zlib stream (the `IDAT` or
/// `fdAT` data).
#[derive(Debug, Clone, Default)]
pub struct ApngFrame {
    pub left: u32,
    pub top: u32,
    pub width: u32,
    pub height: u32,
    /// Whether it replaces its rectangle (the first frame) rather than blending over it.
    pub source: bool,
    pub data: Vec<u8>,
}

/// How the frames are compressed: zlib level 6 (`png`'s `Balanced`). The first frame's rows
/// are filtered as the `png` crate picks row by row; later frames are not filtered: they are
/// mostly transparent runs between sparse changed pixels, which filters only break up (the
/// 8 s spin with a trail: 745 kB unfiltered, 1 025 kB filtered, the GIF 433 kB).
const COMPRESSION: png::Compression = png::Compression::Balanced;

/// The rectangle of `current` (RGBA, `width`×`height`) that differs from `previous` (all
/// of it for the first frame), unchanged pixels transparent, compressed; `Err(Cancelled)`
/// once `cancel` says so (read every 64 rows and before compressing). `window` (left, top,
/// right, bottom), when given, holds every pixel that can differ.
pub fn encode_frame(
    previous: Option<&[u8]>,
    current: &[u8],
    (width, height): (u32, u32),
    window: Option<Rect<usize>>,
    cancel: Cancel,
) -> Result<ApngFrame, Cancelled> {
    let (w, h) = (width as usize, height as usize);
    let changes = Changes::find(previous, current, (w, h), window);
    let (left, top, right, bottom) = changes.rect.sides();
    let row_bytes = BYTES * (right - left);
    let mut rgba = vec![0u8; row_bytes * (bottom - top)];
    for (y, out) in (top..bottom).zip(rgba.chunks_exact_mut(row_bytes)) {
        if y % 64 == 0 {
            cancel.check()?;
        }
        let Some((first, last)) = changes.rows[y] else {
            continue;
        };
        let span = BYTES * (y * w + left)..BYTES * (y * w + right);
        let row = &current[span.clone()];
        match previous {
            None => {
                out.copy_from_slice(row);
                for pixel in out.chunks_exact_mut(BYTES) {
                    pixel[3] = 255;
                }
            }
            Some(previous) => {
                let before = &previous[span];
                for x in first - left..last - left {
                    let pixel = &row[BYTES * x..BYTES * x + BYTES];
                    if pixel != &before[BYTES * x..BYTES * x + BYTES] {
                        out[BYTES * x..BYTES * x + 3].copy_from_slice(&pixel[..3]);
                        out[BYTES * x + 3] = 255;
                    }
                }
            }
        }
    }
    cancel.check()?;
    let (fw, fh) = ((right - left) as u32, (bottom - top) as u32);
    // The png crate fails only on a zero-sized image, which `Changes` never gives; such a
    // failure stops the animation as the limit does, as it always has.
    let data = compress(
        &rgba,
        fw,
        fh,
        if previous.is_none() {
            png::Filter::Adaptive
        } else {
            png::Filter::NoFilter
        },
    )
    .map_err(|_| Cancelled)?;
    Ok(ApngFrame {
        left: left as u32,
        top: top as u32,
        width: fw,
        height: fh,
        source: previous.is_none(),
        data,
    })
}

/// The zlib stream of an RGBA image, filtered and compressed by the `png` crate: the data
/// of the `IDAT` chunks of the PNG it writes.
fn compress(
    rgba: &[u8],
    width: u32,
    height: u32,
    filter: png::Filter,
) -> Result<Vec<u8>, png::EncodingError> {
    let mut png_bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut png_bytes, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(COMPRESSION);
    encoder.set_filter(filter);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgba)?;
    writer.finish()?;
    let mut data = Vec::new();
    let mut at = 8;
    while at + 12 <= png_bytes.len() {
        let length = u32::from_be_bytes([
            png_bytes[at],
            png_bytes[at + 1],
            png_bytes[at + 2],
            png_bytes[at + 3],
        ]) as usize;
        let body = at + 8..(at + 8 + length).min(png_bytes.len());
        if &png_bytes[at + 4..at + 8] == b"IDAT" {
            data.extend_from_slice(&png_bytes[body]);
        }
        at += 12 + length;
    }
    Ok(data)
}

/// The fraction `delay_num / delay_den` of a second closest to `seconds`, both at most
/// 65 535 (exact when it has such a form: 1/30, 2/30 = 1/15, 100/2997).
pub(crate) fn delay_fraction(seconds: f64) -> (u16, u16) {
    const MAX: u64 = u16::MAX as u64;
    if !(seconds.is_finite() && seconds > 0.0) {
        return (0, 1);
    }
    // Continued fractions: convergents p/q until a bound or the value is met.
    let (mut p0, mut q0, mut p1, mut q1) = (0u64, 1u64, 1u64, 0u64);
    let mut x = seconds;
    let mut best = ((seconds.round() as u64).min(MAX), 1u64);
    for _ in 0..64 {
        let a = x.floor();
        if a > MAX as f64 {
            break;
        }
        let a = a as u64;
        let (p2, q2) = (a * p1 + p0, a * q1 + q0);
        if p2 > MAX || q2 > MAX {
            break;
        }
        best = (p2, q2);
        (p0, q0, p1, q1) = (p1, q1, p2, q2);
        if (p2 as f64 / q2 as f64 - seconds).abs() <= 1e-12 * seconds {
            break;
        }
        let fraction = x - a as f64;
        if fraction <= 1e-12 {
            break;
        }
        x = 1.0 / fraction;
    }
    (best.0 as u16, best.1.max(1) as u16)
}

/// Writes compressed frames, in order, as one APNG looping forever.
pub struct ApngWriter<W: Write> {
    out: W,
    delay: (u16, u16),
    frames: u32,
    written: u32,
    /// The next chunk's sequence number (`fcTL` and `fdAT` share one count).
    sequence: u32,
}

fn chunk(out: &mut impl Write, name: &[u8; 4], data: &[u8]) -> std::io::Result<()> {
    out.write_all(&(data.len() as u32).to_be_bytes())?;
    out.write_all(name)?;
    out.write_all(data)?;
    let mut crc = crc32fast::Hasher::new();
    crc.update(name);
    crc.update(data);
    out.write_all(&crc.finalize().to_be_bytes())
}

impl<W: Write> ApngWriter<W> {
    /// Starts a `width`×`height` APNG of `frames` frames, each `delay` (numerator,
    /// denominator) s, at `dpi` pixels per inch (a `pHYs` chunk, as the stills have).
    pub fn new(
        mut out: W,
        (width, height): (u32, u32),
        frames: u32,
        delay: (u16, u16),
        dpi: f64,
    ) -> Result<Self, EncodeError> {
        let fail = |e: std::io::Error| EncodeError {
            what: "APNG",
            reason: e.to_string(),
        };
        let mut header = Vec::with_capacity(13);
        header.extend_from_slice(&width.to_be_bytes());
        header.extend_from_slice(&height.to_be_bytes());
        // 8 bits per channel, RGBA, deflate, adaptive filtering, not interlaced.
        header.extend_from_slice(&[8, 6, 0, 0, 0]);
        let per_metre = (dpi / 0.0254).round() as u32;
        let mut phys = Vec::with_capacity(9);
        phys.extend_from_slice(&per_metre.to_be_bytes());
        phys.extend_from_slice(&per_metre.to_be_bytes());
        phys.push(1);
        let mut actl = Vec::with_capacity(8);
        actl.extend_from_slice(&frames.max(1).to_be_bytes());
        actl.extend_from_slice(&0u32.to_be_bytes()); // plays: 0 is forever
        out.write_all(b"\x89PNG\r\n\x1a\n").map_err(fail)?;
        chunk(&mut out, b"IHDR", &header).map_err(fail)?;
        chunk(&mut out, b"pHYs", &phys).map_err(fail)?;
        chunk(&mut out, b"acTL", &actl).map_err(fail)?;
        Ok(Self {
            out,
            delay,
            frames: frames.max(1),
            written: 0,
            sequence: 0,
        })
    }

    /// Appends the next frame: its `fcTL`, then its data (`IDAT` for the first frame,
    /// which is also the image viewers without APNG show, else `fdAT`).
    pub fn write(&mut self, frame: &ApngFrame) -> std::io::Result<()> {
        if self.written >= self.frames {
            return Err(std::io::Error::other(format!(
                "more frames than the {} announced",
                self.frames
            )));
        }
        let mut control = Vec::with_capacity(26);
        control.extend_from_slice(&self.sequence.to_be_bytes());
        for value in [frame.width, frame.height, frame.left, frame.top] {
            control.extend_from_slice(&value.to_be_bytes());
        }
        control.extend_from_slice(&self.delay.0.to_be_bytes());
        control.extend_from_slice(&self.delay.1.to_be_bytes());
        // Dispose: none (the frame stays); blend: source for the first, else over.
        control.extend_from_slice(&[0, u8::from(!frame.source)]);
        chunk(&mut self.out, b"fcTL", &control)?;
        self.sequence += 1;
        // Chunks hold at most 2³¹ − 1 bytes.
        const MOST: usize = (1 << 31) - 5;
        if self.written == 0 {
            for part in frame.data.chunks(MOST) {
                chunk(&mut self.out, b"IDAT", part)?;
            }
        } else {
            for part in frame.data.chunks(MOST) {
                let mut data = Vec::with_capacity(4 + part.len());
                data.extend_from_slice(&self.sequence.to_be_bytes());
                data.extend_from_slice(part);
                chunk(&mut self.out, b"fdAT", &data)?;
                self.sequence += 1;
            }
        }
        self.written += 1;
        Ok(())
    }

    /// Writes the end and hands back the output; fails if fewer frames were written than
    /// announced.
    pub fn finish(mut self) -> std::io::Result<W> {
        if self.written != self.frames {
            return Err(std::io::Error::other(format!(
                "{} frames written of the {} announced",
                self.written, self.frames
            )));
        }
        chunk(&mut self.out, b"IEND", &[])?;
        Ok(self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_are_exact_fractions() {
        assert_eq!(delay_fraction(1.0 / 30.0), (1, 30));
        assert_eq!(delay_fraction(2.0 / 30.0), (1, 15));
        assert_eq!(delay_fraction(1.0 / 29.97), (100, 2997));
        assert_eq!(delay_fraction(1.0 / 120.0), (1, 120));
        assert_eq!(delay_fraction(0.5), (1, 2));
        assert_eq!(delay_fraction(3.0), (3, 1));
    }

    #[test]
    fn frames_decode_with_their_rectangles_delays_and_blending() {
        let (w, h) = (8usize, 6usize);
        let before: Vec<u8> = (0..w * h).flat_map(|_| [200, 200, 200, 255]).collect();
        let mut after = before.clone();
        for (x, y) in [(2, 1), (5, 3)] {
            after[BYTES * (y * w + x)..BYTES * (y * w + x) + 3].copy_from_slice(&[0, 10, 20]);
        }
        let first = encode_frame(None, &before, (8, 6), None, Cancel::never()).unwrap();
        let second = encode_frame(Some(&before), &after, (8, 6), None, Cancel::never()).unwrap();
        assert_eq!(
            (second.left, second.top, second.width, second.height),
            (2, 1, 4, 3)
        );
        let mut bytes = Vec::new();
        let mut writer = ApngWriter::new(&mut bytes, (8, 6), 2, (1, 30), 100.0).unwrap();
        writer.write(&first).unwrap();
        writer.write(&second).unwrap();
        writer.finish().unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes))
            .read_info()
            .unwrap();
        let actl = reader.info().animation_control.unwrap();
        assert_eq!((actl.num_frames, actl.num_plays), (2, 0));
        let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buffer).unwrap();
        let control = reader.info().frame_control.unwrap();
        assert_eq!((control.delay_num, control.delay_den), (1, 30));
        assert_eq!(control.blend_op, png::BlendOp::Source);
        assert_eq!(&buffer[..w * h * BYTES], &before[..]);
        let info = reader.next_frame(&mut buffer).unwrap();
        let control = reader.info().frame_control.unwrap();
        assert_eq!(control.blend_op, png::BlendOp::Over);
        assert_eq!((info.width, info.height), (4, 3));
        assert_eq!(&buffer[..4], &[0, 10, 20, 255]);
        assert_eq!(&buffer[4..8], &[0, 0, 0, 0]);
    }
}
