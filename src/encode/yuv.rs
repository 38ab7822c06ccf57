//! RGBA frames to planar YUV 4:2:0 (I420) for H.264: BT.709 coefficients, limited range
//! (Y 16–235, Cb/Cr 16–240), what browsers assume for video and what the stream's VUI
//! says. Odd sides are padded to even by repeating the last column or row, so the padding
//! looks like the edge it continues. Integer arithmetic: the same frame gives the same
//! bytes on every machine.

use super::gif::BYTES;

/// Fixed-point scale of the coefficients (2^16).
const ONE: i64 = 1 << 16;
/// BT.709 luma weights of R, G, B, × [`ONE`] (0.2126, 0.7152, 0.0722; they add up to
/// [`ONE`]).
const KR: i64 = 13933;
const KG: i64 = 46871;
const KB: i64 = ONE - KR - KG;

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

/// Rounds `value / ONE` to the nearest integer and clamps it to `low..=high`.
fn scaled(value: i64, low: i64, high: i64) -> u8 {
    ((value + ONE / 2).div_euclid(ONE)).clamp(low, high) as u8
}

/// Luma × [`ONE`] × 255 of a gamma-coded pixel (0–255 each).
fn luma(r: i64, g: i64, b: i64) -> i64 {
    KR * r + KG * g + KB * b
}

/// Converts an opaque RGBA image of `size` px (row-major, [`BYTES`] per pixel) to I420,
/// padded to [`even`] sides.
pub fn from_rgba(rgba: &[u8], size: (u32, u32)) -> Yuv420 {
    let (w, h) = (size.0 as usize, size.1 as usize);
    let (ew, eh) = even(size);
    let (ew, eh) = (ew as usize, eh as usize);
    let pixel = |x: usize, y: usize| {
        let i = BYTES * (y.min(h - 1) * w + x.min(w - 1));
        (
            i64::from(rgba[i]),
            i64::from(rgba[i + 1]),
            i64::from(rgba[i + 2]),
        )
    };
    let mut y_plane = Vec::with_capacity(ew * eh);
    for y in 0..eh {
        for x in 0..ew {
            let (r, g, b) = pixel(x, y);
            // Y = 16 + 219 Y' / 255.
            y_plane.push(scaled(16 * ONE + 219 * luma(r, g, b) / 255, 16, 235));
        }
    }
    let mut u_plane = Vec::with_capacity(ew * eh / 4);
    let mut v_plane = Vec::with_capacity(ew * eh / 4);
    for y in (0..eh).step_by(2) {
        for x in (0..ew).step_by(2) {
            // The mean of the 2 × 2 block (sums, 4 × the mean).
            let (mut r, mut g, mut b) = (0, 0, 0);
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let p = pixel(x + dx, y + dy);
                (r, g, b) = (r + p.0, g + p.1, b + p.2);
            }
            let l = luma(r, g, b);
            // Cb = 128 + 224 (B − Y') / (1.8556 × 255), Cr = 128 + 224 (R − Y') /
            // (1.5748 × 255); the sums are 4 × and the weights ONE ×.
            let cb = 224 * (b * ONE - l) * 10000 / (18556 * 255 * 4);
            let cr = 224 * (r * ONE - l) * 10000 / (15748 * 255 * 4);
            u_plane.push(scaled(128 * ONE + cb, 16, 240));
            v_plane.push(scaled(128 * ONE + cr, 16, 240));
        }
    }
    Yuv420 {
        size: (ew as u32, eh as u32),
        y: y_plane,
        u: u_plane,
        v: v_plane,
    }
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
}
