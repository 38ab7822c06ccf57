//! Two GIFs, or two APNGs, compared frame by frame at the cost of what changes between
//! frames.
//!
//! armsim's GIFs and APNGs redraw only the rectangle that changed, so composing every frame onto a
//! whole canvas and comparing whole canvases (what the image crate's decoder and a plain
//! RMS do) costs a full image per frame: about 2 ms for 600 × 600. Here each file's shown
//! frame is kept, and the sums behind the RMS are updated over the rectangles that change:
//! before a rectangle of one file changes its part of the sums is taken out, after it is put
//! back. The RMS of every frame is exactly the whole-frame RMS (`tests/it/ci.rs` checks it
//! against the image crate's frames).
//!
//! Frames are composed as the image crate does: transparent pixels keep what was there;
//! after a frame, disposal `Background` clears its rectangle to transparent and `Previous`
//! restores what was under it. An APNG frame is decoded by the `png` crate and composed as
//! its specification says: `APNG_BLEND_OP_SOURCE` replaces its rectangle, `OVER` blends
//! over it (straight alpha); the default image is skipped when it is not a frame.

use std::io::Cursor;

use image::RgbaImage;

use super::compare::{Comparison, DecodeError, MAX_SIDE, Side, Sums, check_declared, size_change};
use crate::geometry::Rect;

/// The animation formats compared frame by frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Gif,
    /// An APNG (or a still PNG, one frame).
    Png,
}

/// What a frame's disposal does once the next frame comes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Dispose {
    Keep,
    Background,
    Previous,
}

/// One frame as its file holds it: a rectangle of RGBA pixels.
struct RawFrame {
    left: usize,
    top: usize,
    width: usize,
    height: usize,
    rgba: Vec<u8>,
    dispose: Dispose,
    /// Replaces its rectangle (APNG `SOURCE`) rather than blending over it.
    source: bool,
}

/// Where a file's frames come from.
enum Frames<'a> {
    Gif(Box<gif::Decoder<Cursor<&'a [u8]>>>),
    Png {
        reader: Box<png::Reader<Cursor<&'a [u8]>>>,
        buffer: Vec<u8>,
        /// Frames still to read.
        left: u32,
        /// Whether the next frame read is the first.
        first: bool,
    },
}

impl Frames<'_> {
    fn next(&mut self) -> Result<Option<RawFrame>, DecodeError> {
        match self {
            Frames::Gif(decoder) => {
                let Some(frame) = decoder.read_next_frame().map_err(unreadable)? else {
                    return Ok(None);
                };
                Ok(Some(RawFrame {
                    left: usize::from(frame.left),
                    top: usize::from(frame.top),
                    width: usize::from(frame.width),
                    height: usize::from(frame.height),
                    rgba: frame.buffer.to_vec(),
                    dispose: match frame.dispose {
                        gif::DisposalMethod::Background => Dispose::Background,
                        gif::DisposalMethod::Previous => Dispose::Previous,
                        _ => Dispose::Keep,
                    },
                    source: false,
                }))
            }
            Frames::Png {
                reader,
                buffer,
                left,
                first,
            } => {
                if *left == 0 {
                    return Ok(None);
                }
                *left -= 1;
                let output = reader.next_frame(buffer).map_err(png_unreadable)?;
                let control = reader.info().frame_control;
                let (x, y) = control.map_or((0, 0), |c| (c.x_offset, c.y_offset));
                let (dispose, source) = control.map_or((Dispose::Keep, true), |c| {
                    let dispose = match c.dispose_op {
                        png::DisposeOp::Background => Dispose::Background,
                        // On the first frame, `PREVIOUS` is `BACKGROUND`.
                        png::DisposeOp::Previous if *first => Dispose::Background,
                        png::DisposeOp::Previous => Dispose::Previous,
                        png::DisposeOp::None => Dispose::Keep,
                    };
                    (dispose, c.blend_op == png::BlendOp::Source)
                });
                *first = false;
                let (width, height) = (output.width as usize, output.height as usize);
                let rgba = to_rgba(
                    &buffer[..output.line_size * height],
                    output.line_size,
                    width,
                    output.color_type,
                )?;
                Ok(Some(RawFrame {
                    left: x as usize,
                    top: y as usize,
                    width,
                    height,
                    rgba,
                    dispose,
                    source,
                }))
            }
        }
    }
}

/// Rows of 8-bit pixels of `color` (`line` bytes each) as RGBA.
fn to_rgba(
    rows: &[u8],
    line: usize,
    width: usize,
    color: png::ColorType,
) -> Result<Vec<u8>, DecodeError> {
    let channels = match color {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => {
            return Err(DecodeError::new(
                "not a readable PNG: palette left unexpanded".into(),
            ));
        }
    };
    let mut rgba = Vec::with_capacity(width * 4 * rows.len() / line.max(1));
    for row in rows.chunks_exact(line.max(1)) {
        for pixel in row[..width * channels].chunks_exact(channels) {
            rgba.extend_from_slice(&match channels {
                1 => [pixel[0], pixel[0], pixel[0], 255],
                2 => [pixel[0], pixel[0], pixel[0], pixel[1]],
                3 => [pixel[0], pixel[1], pixel[2], 255],
                _ => [pixel[0], pixel[1], pixel[2], pixel[3]],
            });
        }
    }
    Ok(rgba)
}

/// `source` over `target`, straight alpha, on 0–255.
fn over(target: &mut [u8], source: &[u8]) {
    let (sa, da) = (f64::from(source[3]) / 255.0, f64::from(target[3]) / 255.0);
    let alpha = sa + da * (1.0 - sa);
    if alpha <= 0.0 {
        target.copy_from_slice(&[0, 0, 0, 0]);
        return;
    }
    for c in 0..3 {
        let value = (f64::from(source[c]) * sa + f64::from(target[c]) * da * (1.0 - sa)) / alpha;
        target[c] = value.round().clamp(0.0, 255.0) as u8;
    }
    target[3] = (255.0 * alpha).round() as u8;
}

/// One file's frames as shown, one at a time.
struct Player<'a> {
    decoder: Frames<'a>,
    width: usize,
    height: usize,
    /// The frame shown, RGBA.
    shown: Vec<u8>,
    /// What the last frame's disposal does before the next frame: the rectangle and, for
    /// `Previous`, the pixels to put back (none: clear to transparent).
    pending: Option<(Rect<usize>, Option<Vec<u8>>)>,
}

/// A rectangle's new pixels, RGBA, row by row.
struct Change {
    rect: Rect<usize>,
    pixels: Vec<u8>,
}

impl<'a> Player<'a> {
    fn new(bytes: &'a [u8], kind: Kind) -> Result<Self, DecodeError> {
        if kind == Kind::Png {
            return Self::png(bytes);
        }
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        // A frame's RGBA buffer is at most a whole canvas of the largest size allowed.
        let per_frame = u64::from(MAX_SIDE) * u64::from(MAX_SIDE) * 4;
        if let Some(bytes) = std::num::NonZeroU64::new(per_frame) {
            options.set_memory_limit(gif::MemoryLimit::Bytes(bytes));
        }
        let decoder = options.read_info(Cursor::new(bytes)).map_err(unreadable)?;
        // The canvas is allocated whole: its declared size is checked first.
        check_declared(
            "GIF",
            u32::from(decoder.width()),
            u32::from(decoder.height()),
        )?;
        let (width, height) = (usize::from(decoder.width()), usize::from(decoder.height()));
        Ok(Self {
            decoder: Frames::Gif(Box::new(decoder)),
            width,
            height,
            shown: vec![0; width * height * 4],
            pending: None,
        })
    }

    fn png(bytes: &'a [u8]) -> Result<Self, DecodeError> {
        let limits = png::Limits {
            bytes: usize::try_from(super::compare::MAX_DECODE_BYTES).unwrap_or(usize::MAX),
        };
        let mut decoder = png::Decoder::new_with_limits(Cursor::new(bytes), limits);
        decoder.set_transformations(png::Transformations::normalize_to_color8());
        let header = decoder.read_header_info().map_err(png_unreadable)?;
        check_declared("PNG", header.width, header.height)?;
        let mut reader = decoder.read_info().map_err(png_unreadable)?;
        let (width, height) = (reader.info().width as usize, reader.info().height as usize);
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| DecodeError::new("not a readable PNG: too large".into()))?;
        let mut buffer = vec![0; size];
        let info = reader.info();
        let left = match info.animation_control {
            None => 1,
            Some(control) => {
                let default_is_frame = info.frame_control.is_some();
                if !default_is_frame {
                    // The default image is not part of the animation.
                    reader.next_frame(&mut buffer).map_err(png_unreadable)?;
                }
                control.num_frames
            }
        };
        Ok(Self {
            decoder: Frames::Png {
                reader: Box::new(reader),
                buffer,
                left,
                first: true,
            },
            width,
            height,
            shown: vec![0; width * height * 4],
            pending: None,
        })
    }

    /// The changes that show the next frame, or `None` after the last.
    fn next(&mut self) -> Result<Option<Vec<Change>>, DecodeError> {
        let mut changes = Vec::new();
        if let Some((rect, saved)) = self.pending.take() {
            let pixels = saved.unwrap_or_else(|| vec![0; rect.width() * rect.height() * 4]);
            changes.push(Change { rect, pixels });
        }
        let Some(frame) = self.decoder.next()? else {
            return Ok(None);
        };
        let (left, top) = (frame.left, frame.top);
        let frame_width = frame.width;
        // Clipped to the canvas.
        let (x, y) = (left.min(self.width), top.min(self.height));
        let rect = Rect::new(
            x,
            y,
            x + frame_width.min(self.width.saturating_sub(left)),
            y + frame.height.min(self.height.saturating_sub(top)),
        );
        // What is under the frame once the pending disposal is done.
        let mut under = region(&self.shown, self.width, rect);
        if let Some(first) = changes.first() {
            overlay(&mut under, rect, &first.pixels, first.rect);
        }
        // Only `Previous` needs what was under the frame again, after it.
        let saved = (frame.dispose == Dispose::Previous).then(|| under.clone());
        let mut pixels = under;
        for row in 0..rect.height() {
            for column in 0..rect.width() {
                let source = ((row * frame_width) + column) * 4;
                let target = (row * rect.width() + column) * 4;
                let new = &frame.rgba[source..source + 4];
                if frame.source || new[3] == 255 {
                    pixels[target..target + 4].copy_from_slice(new);
                } else if new[3] != 0 {
                    over(&mut pixels[target..target + 4], new);
                }
            }
        }
        self.pending = match frame.dispose {
            Dispose::Background => Some((rect, None)),
            Dispose::Previous => Some((rect, saved)),
            Dispose::Keep => None,
        };
        changes.push(Change { rect, pixels });
        Ok(Some(changes))
    }

    /// Puts `change` on the frame shown, without keeping any sums.
    fn show(&mut self, change: &Change) {
        let rect = change.rect;
        let row_bytes = rect.width() * 4;
        for row in 0..rect.height() {
            let start = ((rect.top + row) * self.width + rect.left) * 4;
            self.shown[start..start + row_bytes]
                .copy_from_slice(&change.pixels[row * row_bytes..(row + 1) * row_bytes]);
        }
    }

    fn image(&self) -> RgbaImage {
        RgbaImage::from_raw(self.width as u32, self.height as u32, self.shown.clone())
            .unwrap_or_default()
    }
}

/// The pixels of `rect` in `shown` (an RGBA canvas `width` px wide).
fn region(shown: &[u8], width: usize, rect: Rect<usize>) -> Vec<u8> {
    let mut pixels = Vec::with_capacity(rect.width() * rect.height() * 4);
    for row in rect.top..rect.bottom {
        let start = (row * width + rect.left) * 4;
        pixels.extend_from_slice(&shown[start..start + rect.width() * 4]);
    }
    pixels
}

/// Writes the part of `source` (covering `source_rect`) that falls in `rect` into `target`
/// (covering `rect`).
fn overlay(target: &mut [u8], rect: Rect<usize>, source: &[u8], source_rect: Rect<usize>) {
    let x0 = rect.left.max(source_rect.left);
    let x1 = rect.right.min(source_rect.right);
    let y0 = rect.top.max(source_rect.top);
    let y1 = rect.bottom.min(source_rect.bottom);
    for y in y0..y1 {
        for x in x0..x1 {
            let t = ((y - rect.top) * rect.width() + (x - rect.left)) * 4;
            let s = ((y - source_rect.top) * source_rect.width() + (x - source_rect.left)) * 4;
            target[t..t + 4].copy_from_slice(&source[s..s + 4]);
        }
    }
}

fn unreadable(error: gif::DecodingError) -> DecodeError {
    DecodeError::new(format!("not a readable GIF: {error}"))
}

fn png_unreadable(error: png::DecodingError) -> DecodeError {
    DecodeError::new(format!("not a readable PNG: {error}"))
}

/// Applies `change` to player `mine` (0 or 1), keeping `sums` right: one pass over the
/// rectangle, skipping the pixels it does not change (most of a redrawn rectangle).
fn apply(players: &mut [Player<'_>; 2], mine: usize, change: &Change, sums: &mut Sums) {
    let width = players[0].width;
    let rect = change.rect;
    let [first, second] = players;
    let (shown, other) = if mine == 0 {
        (&mut first.shown, &second.shown)
    } else {
        (&mut second.shown, &first.shown)
    };
    for row in 0..rect.height() {
        let start = ((rect.top + row) * width + rect.left) * 4;
        let end = start + rect.width() * 4;
        let new = &change.pixels[row * rect.width() * 4..(row + 1) * rect.width() * 4];
        for ((old, new), other) in shown[start..end]
            .chunks_exact_mut(4)
            .zip(new.chunks_exact(4))
            .zip(other[start..end].chunks_exact(4))
        {
            if old == new {
                continue;
            }
            // Sums are symmetric in the two files, so "mine" may stand first.
            sums.account(old, other, -1);
            sums.account(new, other, 1);
            old.copy_from_slice(new);
        }
    }
}

/// Compares two animations of `kind` frame by frame; see the module's comment.
pub(crate) fn compare_animation(
    baseline: &[u8],
    new: &[u8],
    kind: Kind,
) -> Result<Comparison, Side> {
    let per_frame = match frame_rms(baseline, new, kind)? {
        Ok(per_frame) => per_frame,
        Err(reason) => return Ok(Comparison::Incomparable(reason)),
    };
    // The first of the frames that differ most; its pictures are made by playing both
    // files again up to it, so that a growing difference costs no copies.
    let mut worst: Option<(f64, u64)> = None;
    for (frame, &value) in per_frame.iter().enumerate() {
        if worst.is_none_or(|(w, _)| value > w) {
            worst = Some((value, frame as u64));
        }
    }
    let Some((rms, frame)) = worst else {
        return Ok(Comparison::Incomparable("no frames".into()));
    };
    Ok(Comparison::Compared {
        rms,
        frame,
        frames: per_frame.len() as u64,
        baseline: frame_image(baseline, frame, kind).map_err(Side::Baseline)?,
        new: frame_image(new, frame, kind).map_err(Side::New)?,
    })
}

/// The RMS of every pair of frames, or why the two cannot be compared frame by frame.
fn frame_rms(baseline: &[u8], new: &[u8], kind: Kind) -> Result<Result<Vec<f64>, String>, Side> {
    let a = Player::new(baseline, kind).map_err(Side::Baseline)?;
    let b = Player::new(new, kind).map_err(Side::New)?;
    let size = |p: &Player<'_>| (p.width as u32, p.height as u32);
    if let Some(reason) = size_change(size(&a), size(&b)) {
        return Ok(Err(reason));
    }
    let pixels = (a.width * a.height) as u64;
    let mut players = [a, b];
    // Both start fully transparent.
    let mut sums = Sums::transparent(pixels);
    let mut per_frame = Vec::new();
    loop {
        let changes_a = players[0].next().map_err(Side::Baseline)?;
        let changes_b = players[1].next().map_err(Side::New)?;
        let (changes_a, changes_b) = match (changes_a, changes_b) {
            (None, None) => break,
            (Some(a), Some(b)) => (a, b),
            (a, b) => {
                let rest = |player: &mut Player<'_>, started: bool| -> Result<u64, DecodeError> {
                    let mut count = u64::from(started);
                    while player.next()?.is_some() {
                        count += 1;
                    }
                    Ok(count)
                };
                let [pa, pb] = &mut players;
                let more_a = rest(pa, a.is_some()).map_err(Side::Baseline)?;
                let more_b = rest(pb, b.is_some()).map_err(Side::New)?;
                let frames = per_frame.len() as u64;
                return Ok(Err(format!(
                    "{} frames → {} frames",
                    frames + more_a,
                    frames + more_b
                )));
            }
        };
        for change in &changes_a {
            apply(&mut players, 0, change, &mut sums);
        }
        for change in &changes_b {
            apply(&mut players, 1, change, &mut sums);
        }
        per_frame.push(sums.rms(pixels));
    }
    Ok(Ok(per_frame))
}

/// Frame `index` (from 0) of an animation as shown.
pub(crate) fn frame_image(bytes: &[u8], index: u64, kind: Kind) -> Result<RgbaImage, DecodeError> {
    let mut player = Player::new(bytes, kind)?;
    for _ in 0..=index {
        for change in player.next()?.unwrap_or_default() {
            player.show(&change);
        }
    }
    Ok(player.image())
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::AnimationDecoder;

    /// A GIF of sub-rectangle frames with every disposal method and transparent pixels.
    fn gif_file(shift: u8) -> Vec<u8> {
        let palette: Vec<u8> = (0..=255u8).flat_map(|i| [i, 255 - i, i / 2]).collect();
        let mut bytes = Vec::new();
        {
            let mut encoder = gif::Encoder::new(&mut bytes, 30, 20, &palette).unwrap();
            let disposals = [
                gif::DisposalMethod::Keep,
                gif::DisposalMethod::Background,
                gif::DisposalMethod::Previous,
                gif::DisposalMethod::Any,
                gif::DisposalMethod::Previous,
                gif::DisposalMethod::Keep,
            ];
            for (k, dispose) in disposals.into_iter().enumerate() {
                let k8 = k as u8;
                let (left, top, width, height) = if k == 0 {
                    (0, 0, 30, 20)
                } else {
                    (k as u16 * 3, k as u16 * 2, 12, 9)
                };
                let buffer: Vec<u8> = (0..usize::from(width) * usize::from(height))
                    .map(|i| {
                        if i % 7 == 3 {
                            0 // transparent
                        } else {
                            (i as u8).wrapping_mul(13).wrapping_add(k8 * 40 + shift)
                        }
                    })
                    .collect();
                let frame = gif::Frame {
                    left,
                    top,
                    width,
                    height,
                    dispose,
                    transparent: Some(0),
                    buffer: std::borrow::Cow::Owned(buffer),
                    ..gif::Frame::default()
                };
                encoder.write_frame(&frame).unwrap();
            }
        }
        bytes
    }

    fn frames(bytes: &[u8]) -> Vec<RgbaImage> {
        image::codecs::gif::GifDecoder::new(Cursor::new(bytes))
            .unwrap()
            .into_frames()
            .map(|f| f.unwrap().into_buffer())
            .collect()
    }

    /// A GIF header (logical screen) declaring `width`×`height` px, one 1×1 frame.
    pub fn declared_gif(width: u16, height: u16) -> Vec<u8> {
        let mut bytes = b"GIF89a".to_vec();
        bytes.extend_from_slice(&width.to_le_bytes());
        bytes.extend_from_slice(&height.to_le_bytes());
        bytes.extend_from_slice(&[0x80, 0, 0]); // a global table of 2 colours
        bytes.extend_from_slice(&[0, 0, 0, 255, 255, 255]);
        bytes.extend_from_slice(&[0x2c, 0, 0, 0, 0, 1, 0, 1, 0, 0]); // a 1×1 frame at 0, 0
        bytes.extend_from_slice(&[2, 2, 0x4c, 0x01, 0, 0x3b]); // its pixels, the trailer
        bytes
    }

    #[test]
    fn a_huge_declared_canvas_is_refused_before_it_is_allocated() {
        let huge = declared_gif(65535, 65535);
        let Err(Side::Baseline(error)) = compare_animation(&huge, &declared_gif(1, 1), Kind::Gif)
        else {
            panic!("a 65535² canvas was accepted");
        };
        assert!(
            error
                .to_string()
                .contains("declares 65535×65535 px, more than the 16384 px"),
            "{error}"
        );
        assert!(compare_animation(&declared_gif(1, 1), &declared_gif(1, 1), Kind::Gif).is_ok());
    }

    #[test]
    fn every_frame_rms_is_the_whole_frame_rms_of_the_image_crates_frames() {
        let (a, b) = (gif_file(0), gif_file(5));
        let (fa, fb) = (frames(&a), frames(&b));
        assert_eq!(fa.len(), 6);
        let whole: Vec<f64> = fa
            .iter()
            .zip(&fb)
            .map(|(x, y)| super::super::compare::rms(x, y))
            .collect();
        let (frame, rms) =
            whole.iter().enumerate().fold(
                (0, -1.0),
                |best, (i, &r)| if r > best.1 { (i, r) } else { best },
            );
        let Ok(Comparison::Compared {
            rms: got,
            frame: got_frame,
            frames: count,
            baseline,
            new,
        }) = compare_animation(&a, &b, Kind::Gif)
        else {
            panic!("not compared");
        };
        assert_eq!(count, 6);
        let per_frame = frame_rms(&a, &b, Kind::Gif).ok().unwrap().unwrap();
        assert_eq!(per_frame.len(), 6);
        for (k, (x, y)) in per_frame.iter().zip(&whole).enumerate() {
            assert!((x - y).abs() < 1e-12, "frame {k}: {x} vs {y}");
        }
        assert!(whole.iter().all(|&r| r > 0.0));
        assert!((got - rms).abs() < 1e-12, "{got} vs {rms} ({whole:?})");
        assert_eq!(got_frame, frame as u64);
        assert_eq!(baseline, fa[frame]);
        assert_eq!(new, fb[frame]);
        // Each frame's picture is the image crate's.
        for (k, expected) in fa.iter().enumerate() {
            assert_eq!(
                &frame_image(&a, k as u64, Kind::Gif).unwrap(),
                expected,
                "frame {k}"
            );
        }
    }
}
