//! RGBA frames to planar YUV 4:2:0 (I420) for H.264: BT.709 coefficients, limited range
//! (Y 16–235, Cb/Cr 16–240), what browsers assume for video and what the stream's VUI
//! says. Odd sides are padded to even by repeating the last column or row, so the padding
//! looks like the edge it continues. Integer arithmetic: the same frame gives the same
//! bytes on every machine.

use super::gif::BYTES;
use crate::geometry::Rect;

/// Fixed-point scale of the coefficients (2^16).
const ONE: i32 = 1 << 16;
/// BT.709 luma weights of R, G, B, × [`ONE`] (0.2126, 0.7152, 0.0722; they add up to
/// [`ONE`]).
const KR: i32 = 13933;
const KG: i32 = 46871;
const KB: i32 = ONE - KR - KG;

/// Width and height made even: the size of the encoded picture.
pub fn even(size: (u32, u32)) -> (u32, u32) {
    (size.0 + size.0 % 2, size.1 + size.1 % 2)
}

/// An I420 picture: the Y plane (`width × height`), then U and V (each a quarter).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Yuv420 {
    /// Even width and height, px.
    pub size: (u32, u32),
    pub y: Vec<u8>,
    pub u: Vec<u8>,
    pub v: Vec<u8>,
}

/// `a / b` rounded to the nearest integer (b > 0).
const fn div_round(a: i64, b: i64) -> i32 {
    (2 * a + b).div_euclid(2 * b) as i32
}

/// Y = 16 + 219 Y' / 255: the weights of R, G, B × [`ONE`].
const Y_RGB: [i32; 3] = [
    div_round((KR as i64) * 219, 255),
    div_round((KG as i64) * 219, 255),
    div_round((KB as i64) * 219, 255),
];
/// Cb = 128 + 224 (B − Y') / (1.8556 × 255) and Cr = 128 + 224 (R − Y') / (1.5748 × 255):
/// the weights of R, G, B × [`ONE`].
const CB_RGB: [i32; 3] = [
    div_round(-(KR as i64) * 224 * 10000, 18556 * 255),
    div_round(-(KG as i64) * 224 * 10000, 18556 * 255),
    div_round(((ONE - KB) as i64) * 224 * 10000, 18556 * 255),
];
const CR_RGB: [i32; 3] = [
    div_round(((ONE - KR) as i64) * 224 * 10000, 15748 * 255),
    div_round(-(KG as i64) * 224 * 10000, 15748 * 255),
    div_round(-(KB as i64) * 224 * 10000, 15748 * 255),
];

/// `weights` · (r, g, b).
fn dot(weights: &[i32; 3], r: i32, g: i32, b: i32) -> i32 {
    weights[0] * r + weights[1] * g + weights[2] * b
}

/// Rounds `value / ONE` to the nearest integer and clamps it to `low..=high`.
fn scaled(value: i32, low: i32, high: i32) -> u8 {
    ((value + ONE / 2) >> 16).clamp(low, high) as u8
}

/// Converts an opaque RGBA image of `size` px (row-major, [`BYTES`] per pixel) to I420,
/// padded to [`even`] sides.
pub fn from_rgba(rgba: &[u8], size: (u32, u32)) -> Yuv420 {
    let (ew, eh) = even(size);
    let n = ew as usize * eh as usize;
    let mut picture = Yuv420 {
        size: (ew, eh),
        y: vec![0; n],
        u: vec![0; n / 4],
        v: vec![0; n / 4],
    };
    update(
        &mut picture,
        rgba,
        size,
        Rect::new(0, 0, size.0 as usize, size.1 as usize),
    );
    picture
}

/// Converts again the part of `picture` that `rgba` (of `size` px, the picture's image)
/// may have changed inside `(left, top, right, bottom)` px: widened to even bounds, and to
/// the padding when it reaches the last column or row. Outside, `picture` is kept, so a
/// frame that differs from a background only there is the background's picture updated.
pub(crate) fn update(picture: &mut Yuv420, rgba: &[u8], size: (u32, u32), window: Rect<usize>) {
    let (left, top, right, bottom) = window.sides();
    let (w, h) = (size.0 as usize, size.1 as usize);
    let (ew, eh) = (picture.size.0 as usize, picture.size.1 as usize);
    let widen = |end: usize, side: usize, padded: usize| {
        if end >= side { padded } else { (end + 1) & !1 }
    };
    let (x0, y0) = (left.min(w) & !1, top.min(h) & !1);
    let (x1, y1) = (widen(right, w, ew), widen(bottom, h, eh));
    if x0 >= x1 || y0 >= y1 {
        return;
    }
    // Row y of the image, the last one repeated below it.
    let row = |y: usize| &rgba[BYTES * w * y.min(h - 1)..][..BYTES * w];
    // Columns x0..x1 of the image: those inside it, then the last one repeated.
    let inside = x1.min(w);
    for y in y0..y1 {
        let line = row(y);
        let out = &mut picture.y[y * ew..][x0..x1];
        let pixels = line[BYTES * x0..BYTES * inside].chunks_exact(BYTES);
        let (within, padding) = out.split_at_mut(inside - x0);
        for (value, p) in within.iter_mut().zip(pixels) {
            *value = luma(p);
        }
        padding.fill(luma(&line[BYTES * (w - 1)..]));
    }
    let half = ew / 2;
    for y in (y0..y1).step_by(2) {
        let (top, bottom) = (row(y), row(y + 1));
        let at = (y / 2) * half;
        for x in (x0..x1).step_by(2) {
            // The sums of the 2 × 2 block (4 × its mean), the last column repeated.
            let (a, b) = (BYTES * x.min(w - 1), BYTES * (x + 1).min(w - 1));
            let sum = |c: usize| {
                i32::from(top[a + c])
                    + i32::from(top[b + c])
                    + i32::from(bottom[a + c])
                    + i32::from(bottom[b + c])
            };
            let (r, g, b) = (sum(0), sum(1), sum(2));
            // 4 × 128 + weights · sums, over 4 ONE.
            let cb = 512 * ONE + dot(&CB_RGB, r, g, b);
            let cr = 512 * ONE + dot(&CR_RGB, r, g, b);
            picture.u[at + x / 2] = scaled(cb >> 2, 16, 240);
            picture.v[at + x / 2] = scaled(cr >> 2, 16, 240);
        }
    }
}

/// The Y of one RGBA pixel.
fn luma(p: &[u8]) -> u8 {
    let l = dot(&Y_RGB, i32::from(p[0]), i32::from(p[1]), i32::from(p[2]));
    scaled(16 * ONE + l, 16, 235)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(rgb: [u8; 3], size: (u32, u32)) -> Yuv420 {
        let rgba: Vec<u8> = (0..size.0 * size.1)
            .flat_map(|_| [rgb[0], rgb[1], rgb[2], 255])
            .collect();
        from_rgba(&rgba, size)
    }

    #[test]
    fn limited_range_bt709_values() {
        // Reference values of BT.709 limited range (ITU-R BT.709-6, 8 bit).
        let cases = [
            ([255, 255, 255], (235, 128, 128)),
            ([0, 0, 0], (16, 128, 128)),
            ([255, 0, 0], (63, 102, 240)),
            ([0, 255, 0], (173, 42, 26)),
            ([0, 0, 255], (32, 240, 118)),
        ];
        for (rgb, (y, u, v)) in cases {
            let p = solid(rgb, (2, 2));
            assert_eq!((p.y[0], p.u[0], p.v[0]), (y, u, v), "{rgb:?}");
        }
    }

    #[test]
    fn odd_sides_are_padded_with_the_edge() {
        let (w, h) = (3u32, 5u32);
        let rgba: Vec<u8> = (0..w * h)
            .flat_map(|i| {
                let x = (i % w) as u8;
                [80 * x, 0, 0, 255]
            })
            .collect();
        let p = from_rgba(&rgba, (w, h));
        assert_eq!(p.size, (4, 6));
        assert_eq!((p.y.len(), p.u.len(), p.v.len()), (24, 6, 6));
        for row in p.y.chunks(4) {
            assert_eq!(row[3], row[2], "the padding column repeats the last one");
        }
        assert_eq!(
            p.y[20..24],
            p.y[16..20],
            "the padding row repeats the last one"
        );
    }

    #[test]
    fn updating_a_region_is_converting_the_whole_frame() {
        let size = (37u32, 23u32);
        let image = |seed: u32| -> Vec<u8> {
            (0..size.0 * size.1)
                .flat_map(|i| {
                    let v = (i.wrapping_mul(2654435761).wrapping_add(seed << 24) >> 13) as u8;
                    [v, v.wrapping_mul(3), v ^ 0x5a, 255]
                })
                .collect()
        };
        let background = image(0);
        let base = from_rgba(&background, size);
        // A frame that differs from the background only inside each region (odd bounds,
        // the last column and row too).
        for region in [
            Rect::new(3, 5, 11, 9),
            Rect::new(30, 17, 37, 23),
            Rect::new(0, 0, 1, 1),
            Rect::new(36, 0, 37, 23),
        ] {
            let changed: Vec<u8> = background.iter().map(|v| v ^ 0x80).collect();
            let mut frame = background.clone();
            for y in region.top..region.bottom {
                for x in region.left..region.right {
                    let i = 4 * (y * size.0 as usize + x);
                    frame[i..i + 3].copy_from_slice(&changed[i..i + 3]);
                }
            }
            let mut picture = base.clone();
            update(&mut picture, &frame, size, region);
            assert_eq!(picture, from_rgba(&frame, size), "{region:?}");
            assert_ne!(picture, base, "{region:?}");
        }
    }

    /// The conversion written plainly, pixel by pixel in 64-bit arithmetic (how it was
    /// first written): the fast loops must give the same bytes.
    fn plain(rgba: &[u8], size: (u32, u32)) -> Yuv420 {
        let (w, h) = (size.0 as usize, size.1 as usize);
        let (ew, eh) = (w + w % 2, h + h % 2);
        let pixel = |x: usize, y: usize| {
            let p = &rgba[BYTES * (y.min(h - 1) * w + x.min(w - 1))..];
            [i64::from(p[0]), i64::from(p[1]), i64::from(p[2])]
        };
        let round =
            |v: i64, low: i64, high: i64| ((v + 32768).div_euclid(65536)).clamp(low, high) as u8;
        let weights = |k: &[i32; 3]| k.map(i64::from);
        let (yw, cbw, crw) = (weights(&Y_RGB), weights(&CB_RGB), weights(&CR_RGB));
        let mut out = Yuv420 {
            size: (ew as u32, eh as u32),
            y: vec![],
            u: vec![],
            v: vec![],
        };
        for y in 0..eh {
            for x in 0..ew {
                let [r, g, b] = pixel(x, y);
                out.y.push(round(
                    16 * 65536 + yw[0] * r + yw[1] * g + yw[2] * b,
                    16,
                    235,
                ));
            }
        }
        for y in (0..eh).step_by(2) {
            for x in (0..ew).step_by(2) {
                let mut s = [0i64; 3];
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let p = pixel(x + dx, y + dy);
                    (0..3).for_each(|c| s[c] += p[c]);
                }
                let cb = 512 * 65536 + cbw[0] * s[0] + cbw[1] * s[1] + cbw[2] * s[2];
                let cr = 512 * 65536 + crw[0] * s[0] + crw[1] * s[1] + crw[2] * s[2];
                out.u.push(round(cb.div_euclid(4), 16, 240));
                out.v.push(round(cr.div_euclid(4), 16, 240));
            }
        }
        out
    }

    #[test]
    fn fast_conversion_equals_the_plain_one() {
        for size in [(1u32, 1u32), (2, 2), (37, 23), (64, 9), (5, 40)] {
            for seed in 0..4u32 {
                let rgba: Vec<u8> = (0..size.0 * size.1)
                    .flat_map(|i| {
                        let v = (i.wrapping_add(seed * 977).wrapping_mul(2654435761) >> 11) as u8;
                        let extreme = [0, 255][(i as usize + seed as usize) % 2];
                        [
                            v,
                            if seed == 3 {
                                extreme
                            } else {
                                v.wrapping_mul(7)
                            },
                            v ^ 0xa5,
                            255,
                        ]
                    })
                    .collect();
                assert_eq!(
                    from_rgba(&rgba, size),
                    plain(&rgba, size),
                    "{size:?} {seed}"
                );
            }
        }
    }
}
