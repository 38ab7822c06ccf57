//! GIF animations: a fixed global palette, and each frame after the first reduced to the
//! rectangle that changed, with unchanged pixels inside it transparent. Frames are
//! compressed independently ([`encode_frame`], safe to run in parallel) and written in
//! order by [`GifWriter`], which streams: nothing is kept per frame.

use std::borrow::Cow;
use std::io::Write;

use gif::{DisposalMethod, Encoder, Frame, Repeat};

use super::EncodeError;
use super::changes::Changes;
#[cfg(test)]
use super::changes::changed_columns;
use super::palette::{Palette, TRANSPARENT};
use crate::deadline::{Cancel, Cancelled};
use crate::geometry::Rect;

/// Frame delays in GIF's centiseconds, spread so that `count` frames last `total_cs` in
/// all: frame i lasts round(T(i+1)/N) − round(Ti/N), so 30 fps gives 3, 3, 4, 3, 3, 4, …
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DelaySchedule {
    pub count: u64,
    pub total_cs: u64,
}

impl DelaySchedule {
    /// `count` frames over `seconds` of playback.
    pub fn new(count: u64, seconds: f64) -> Self {
        Self {
            count: count.max(1),
            total_cs: (100.0 * seconds).round().max(1.0) as u64,
        }
    }

    /// The delay of frame `i`, cs.
    pub fn delay(&self, i: u64) -> u16 {
        let boundary = |k: u64| (self.total_cs * k + self.count / 2) / self.count;
        (boundary(i + 1) - boundary(i)).min(u64::from(u16::MAX)) as u16
    }
}

/// Bytes per pixel of the frames given to [`encode_frame`]: RGBA, as tiny-skia draws them
/// (opaque, so premultiplied equals straight).
pub const BYTES: usize = super::changes::BYTES;

/// Quantizes `current` (RGBA, `width`×`height`) against the palette and compresses it: the
/// whole image for the first frame, else the smallest rectangle holding every pixel that
/// differs from `previous`, unchanged pixels in it transparent. `window` (left, top, right,
/// bottom), when given, holds every pixel that can differ; nothing outside it is compared.
/// `Err(Cancelled)` once `cancel` says so (read every 64 rows and while compressing): a
/// frame of the largest size takes about a second.
pub fn encode_frame(
    palette: &Palette,
    previous: Option<&[u8]>,
    current: &[u8],
    (width, height): (u16, u16),
    window: Option<Rect<usize>>,
    cancel: Cancel,
) -> Result<Frame<'static>, Cancelled> {
    let (w, h) = (usize::from(width), usize::from(height));
    let Changes {
        rows: changes,
        rect,
    } = Changes::find(previous, current, (w, h), window);
    let (left, top, right, bottom) = rect.sides();
    let width_in_rect = right - left;
    let mut indices = vec![TRANSPARENT; width_in_rect * (bottom - top)];
    let mut cache = ([0u8; 3], palette.index([0, 0, 0]));
    let mut lookup = |pixel: &[u8]| {
        let color = [pixel[0], pixel[1], pixel[2]];
        if color != cache.0 {
            cache = (color, palette.index(color));
        }
        cache.1
    };
    for (y, out) in (top..bottom).zip(indices.chunks_exact_mut(width_in_rect)) {
        if y % 64 == 0 {
            cancel.check()?;
        }
        let Some((first, last)) = changes[y] else {
            continue;
        };
        let span = BYTES * (y * w + left)..BYTES * (y * w + right);
        let row = &current[span.clone()];
        match previous {
            None => {
                for (index, pixel) in out.iter_mut().zip(row.chunks_exact(BYTES)) {
                    *index = lookup(pixel);
                }
            }
            Some(previous) => {
                let before = &previous[span];
                // Only the changed stretch of the row; the rest stays transparent.
                let (from, to) = (first - left, last - left);
                for x in from..to {
                    let pixel = &row[BYTES * x..BYTES * x + BYTES];
                    if pixel != &before[BYTES * x..BYTES * x + BYTES] {
                        out[x] = lookup(pixel);
                    }
                }
            }
        }
    }
    let buffer = super::lzw::encode(&indices, TRANSPARENT, cancel)?;
    Ok(Frame {
        left: left as u16,
        top: top as u16,
        width: width_in_rect as u16,
        height: (bottom - top) as u16,
        buffer: Cow::Owned(buffer),
        transparent: previous.map(|_| TRANSPARENT),
        dispose: DisposalMethod::Keep,
        ..Frame::default()
    })
}

/// Writes compressed frames, in order, as one looping GIF.
pub struct GifWriter<W: Write> {
    encoder: Encoder<W>,
    delays: DelaySchedule,
    written: u64,
}

impl<W: Write> GifWriter<W> {
    /// Starts a `width`×`height` GIF with the palette's colour table, looping forever.
    pub fn new(
        out: W,
        width: u16,
        height: u16,
        palette: &Palette,
        delays: DelaySchedule,
    ) -> Result<Self, EncodeError> {
        let fail = |e: gif::EncodingError| EncodeError {
            what: "GIF",
            reason: e.to_string(),
        };
        let mut encoder = Encoder::new(out, width, height, &palette.table()).map_err(fail)?;
        encoder.set_repeat(Repeat::Infinite).map_err(fail)?;
        Ok(Self {
            encoder,
            delays,
            written: 0,
        })
    }

    /// Appends the next frame, with its delay from the schedule.
    pub fn write(&mut self, mut frame: Frame<'_>) -> Result<(), gif::EncodingError> {
        frame.delay = self.delays.delay(self.written);
        self.encoder.write_lzw_pre_encoded_frame(&frame)?;
        self.written += 1;
        Ok(())
    }

    /// Writes the trailer and hands back the output.
    pub fn finish(self) -> Result<W, gif::EncodingError> {
        self.encoder.into_inner()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deadline::Cancel;

    #[test]
    fn delays_spread_the_rounding_and_sum_to_the_duration() {
        let schedule = DelaySchedule::new(601, 20.0);
        let delays: Vec<u16> = (0..601).map(|i| schedule.delay(i)).collect();
        assert_eq!(delays.iter().map(|&d| u64::from(d)).sum::<u64>(), 2000);
        assert!(delays.iter().all(|&d| d == 3 || d == 4));
        // 30 fps: 3.33 cs per frame on average over any stretch.
        let schedule = DelaySchedule::new(30, 1.0);
        let first: Vec<u16> = (0..6).map(|i| schedule.delay(i)).collect();
        assert_eq!(first, [3, 4, 3, 3, 4, 3]);
    }

    #[test]
    fn later_frames_hold_only_the_changed_rectangle() {
        let palette = Palette::new(vec![[255, 255, 255], [0, 0, 0]]);
        let (w, h) = (8usize, 6usize);
        let before = vec![255u8; w * h * BYTES];
        let mut after = before.clone();
        for (x, y) in [(2, 1), (5, 3)] {
            after[BYTES * (y * w + x)..BYTES * (y * w + x) + 3].copy_from_slice(&[0, 0, 0]);
        }
        assert_eq!(
            changed_columns(&before[..BYTES * w], &after[..BYTES * w]),
            None
        );
        assert_eq!(
            changed_columns(
                &before[BYTES * w..2 * BYTES * w],
                &after[BYTES * w..2 * BYTES * w]
            ),
            Some((2, 3))
        );
        // Rows longer than the comparison chunks, changes at every position.
        let long = vec![7u8; BYTES * 100];
        for first in [0, 1, 10, 11, 31, 50, 99] {
            for last in [first, first + 1, 64, 99] {
                if last < first || last >= 100 {
                    continue;
                }
                let mut changed = long.clone();
                changed[BYTES * first + 2] = 0;
                changed[BYTES * last] = 0;
                assert_eq!(
                    changed_columns(&long, &changed),
                    Some((first, last + 1)),
                    "{first} {last}"
                );
            }
        }
        let unchanged = encode_frame(
            &palette,
            Some(&before),
            &before,
            (w as u16, h as u16),
            None,
            Cancel::never(),
        )
        .unwrap();
        assert_eq!((unchanged.width, unchanged.height), (1, 1));
        let frame = encode_frame(
            &palette,
            Some(&before),
            &after,
            (w as u16, h as u16),
            None,
            Cancel::never(),
        )
        .unwrap();
        assert_eq!(
            (frame.left, frame.top, frame.width, frame.height),
            (2, 1, 4, 3)
        );
        assert_eq!(frame.transparent, Some(TRANSPARENT));
        let first = encode_frame(
            &palette,
            None,
            &before,
            (w as u16, h as u16),
            None,
            Cancel::never(),
        )
        .unwrap();
        let windowed = encode_frame(
            &palette,
            Some(&before),
            &after,
            (w as u16, h as u16),
            Some(Rect::new(0, 0, 4, 6)),
            Cancel::never(),
        )
        .unwrap();
        assert_eq!(
            (windowed.left, windowed.top, windowed.width, windowed.height),
            (2, 1, 1, 1)
        );
        assert_eq!((first.width, first.height, first.transparent), (8, 6, None));
    }
}
