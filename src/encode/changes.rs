//! What changed between two frames of an animation: the rows that differ, the columns of
//! each row's first and last changed pixel, and the smallest rectangle holding them all.
//! GIF and APNG frames after the first hold only that rectangle.

use crate::geometry::Rect;

/// Bytes per pixel of the frames compared: RGBA, as tiny-skia draws them.
pub const BYTES: usize = 4;

/// The changes of one frame against the one before it.
pub struct Changes {
    /// Per row: the first changed column and one past the last, or `None` if none changed.
    pub rows: Vec<Option<(usize, usize)>>,
    /// (left, top, right, bottom) of every change, px; (0, 0, 1, 1) when nothing changed
    /// (formats want a frame of at least one pixel).
    pub rect: Rect<usize>,
}

impl Changes {
    /// The changes of `current` (RGBA, `w`×`h`) from `previous` (`None`: the first frame,
    /// all of it). `window` (left, top, right, bottom), when given, holds every pixel that
    /// can differ; nothing outside it is compared.
    pub fn find(
        previous: Option<&[u8]>,
        current: &[u8],
        (w, h): (usize, usize),
        window: Option<Rect<usize>>,
    ) -> Self {
        let (window_left, window_top, window_right, window_bottom) =
            window.unwrap_or(Rect::new(0, 0, w, h)).sides();
        let span = |y: usize| BYTES * (y * w + window_left)..BYTES * (y * w + window_right);
        let rows: Vec<Option<(usize, usize)>> = (0..h)
            .map(|y| match previous {
                None => Some((0, w)),
                Some(_)
                    if !(window_top..window_bottom).contains(&y) || window_left >= window_right =>
                {
                    None
                }
                Some(previous) => changed_columns(&previous[span(y)], &current[span(y)])
                    .map(|(first, last)| (first + window_left, last + window_left)),
            })
            .collect();
        let top = rows.iter().position(Option::is_some);
        let rect = match top {
            None => Rect::new(0, 0, 1, 1),
            Some(top) => {
                let bottom = rows.iter().rposition(Option::is_some).map_or(top, |b| b) + 1;
                let (left, right) = rows[top..bottom]
                    .iter()
                    .flatten()
                    .fold((w, 0), |(l, r), &(a, b)| (l.min(a), r.max(b)));
                Rect::new(left, top, right, bottom)
            }
        };
        Self { rows, rect }
    }
}

/// The first changed pixel and one past the last of an RGBA row, or `None` if none changed.
pub(crate) fn changed_columns(before: &[u8], after: &[u8]) -> Option<(usize, usize)> {
    const CHUNK: usize = 32;
    if before == after {
        return None;
    }
    let chunks = before.len() / CHUNK;
    let differs =
        |i: usize| before[CHUNK * i..CHUNK * (i + 1)] != after[CHUNK * i..CHUNK * (i + 1)];
    // Whole chunks compare as vectors; bytes only inside the first and last changed chunk.
    let first_chunk = (0..chunks).find(|&i| differs(i)).unwrap_or(chunks);
    let last_chunk = (first_chunk..chunks).rev().find(|&i| differs(i));
    let from = CHUNK * first_chunk;
    let first = from
        + before[from..]
            .iter()
            .zip(&after[from..])
            .position(|(a, b)| a != b)?;
    let to = last_chunk
        .map_or(before.len(), |i| CHUNK * (i + 1))
        .max(first + 1);
    let tail_start = if last_chunk.is_some() {
        CHUNK * chunks
    } else {
        to
    };
    let tail_last = before[tail_start..]
        .iter()
        .zip(&after[tail_start..])
        .rposition(|(a, b)| a != b);
    let last = match tail_last {
        Some(offset) => tail_start + offset,
        None => {
            first
                + before[first..to]
                    .iter()
                    .zip(&after[first..to])
                    .rposition(|(a, b)| a != b)?
        }
    };
    Some((first / BYTES, last / BYTES + 1))
}
