//! Text into pixels: each glyph filled once per size, turn, colour and quarter-pixel
//! offset from its outline, kept per thread, and copied wherever it is drawn again.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

use tiny_skia::{FillRule, Mask, Pixmap, PixmapMut, PixmapPaint, Transform};

use super::skia::{alpha_byte, paint, skia_path};
use crate::draw::scene::{Color, Font, TextRun};
use crate::draw::text;

/// Draws each glyph of `run` as its cached image, copied at its whole-pixel position.
pub(super) fn draw_text(
    target: &mut PixmapMut<'_>,
    run: &TextRun,
    scale: f64,
    clip: Option<&Mask>,
) {
    let units = text::units_per_em();
    for glyph in &run.glyphs {
        let m = run.glyph_transform(glyph, units);
        let (x, y) = (m[4] * scale, m[5] * scale);
        // Quarter-pixel bins: a glyph is rasterized once per bin and copied.
        let (ix, iy) = (x.floor(), y.floor());
        let (fx, fy) = (
            ((x - ix) * 4.0).round() as i32,
            ((y - iy) * 4.0).round() as i32,
        );
        let key = GlyphKey {
            id: glyph.id,
            font: glyph.font,
            matrix: [m[0], m[1], m[2], m[3]].map(|v| (v * scale).to_bits()),
            fraction: (fx as u8, fy as u8),
            color: [run.color.r, run.color.g, run.color.b, alpha_byte(run.color)],
        };
        let Some(image) = glyph_image(&key, run.color) else {
            continue;
        };
        let (left, top) = (ix as i32 + image.left, iy as i32 + image.top);
        match clip {
            None => blit(target, &image.pixels, left, top),
            Some(mask) => target.draw_pixmap(
                left,
                top,
                image.pixels.as_ref(),
                &PixmapPaint::default(),
                Transform::identity(),
                Some(mask),
            ),
        }
    }
}

/// Draws premultiplied `image` over `target` with its top-left corner at (`left`, `top`):
/// source-over, what tiny-skia's `draw_pixmap` does at whole-pixel offsets, without its
/// float pipeline (glyphs are copied thousands of times a render).
fn blit(target: &mut PixmapMut<'_>, image: &Pixmap, left: i32, top: i32) {
    let (w, h) = (target.width() as i32, target.height() as i32);
    let (iw, ih) = (image.width() as i32, image.height() as i32);
    let source = image.data();
    let pixels = target.data_mut();
    for y in top.max(0)..(top + ih).min(h) {
        for x in left.max(0)..(left + iw).min(w) {
            let s = 4 * ((y - top) * iw + (x - left)) as usize;
            let alpha = u32::from(source[s + 3]);
            if alpha == 0 {
                continue;
            }
            let d = 4 * (y * w + x) as usize;
            for c in 0..4 {
                let below = u32::from(pixels[d + c]) * (255 - alpha);
                pixels[d + c] = (u32::from(source[s + c]) + (below + 127) / 255) as u8;
            }
        }
    }
}

/// A glyph drawn at one size, turn, colour and quarter-pixel offset.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct GlyphKey {
    id: u16,
    font: Font,
    /// The linear part of font units → device px, as f64 bits.
    matrix: [u64; 4],
    /// Offset of the origin inside its pixel, quarters.
    fraction: (u8, u8),
    color: [u8; 4],
}

/// A rasterized glyph and where its image sits from the origin's pixel.
struct GlyphImage {
    pixels: Pixmap,
    left: i32,
    top: i32,
}

/// Glyph images each thread keeps; a thread that has kept this many starts again. A
/// figure uses a few hundred (each glyph at up to 16 quarter-pixel offsets in each
/// colour), a frame's caption a few dozen, so a render rarely fills it.
const KEPT_IMAGES: usize = 4096;

thread_local! {
    /// Per thread, so drawing in parallel (frames, figures) takes no lock.
    static KEPT: RefCell<HashMap<GlyphKey, Option<Rc<GlyphImage>>>> = RefCell::default();
}

/// The glyph of `key`, rasterized once per thread (text repeats: a caption per frame,
/// tick labels).
fn glyph_image(key: &GlyphKey, color: Color) -> Option<Rc<GlyphImage>> {
    KEPT.with(|kept| {
        if let Some(found) = kept.borrow().get(key) {
            return found.clone();
        }
        let image = rasterize_glyph(key, color).map(Rc::new);
        let mut kept = kept.borrow_mut();
        if kept.len() >= KEPT_IMAGES {
            kept.clear();
        }
        kept.insert(key.clone(), image.clone());
        image
    })
}

/// The glyph of `key` filled by tiny-skia from its outline ([`text::outline`], which is
/// kept once per glyph), with a pixel of room on every side.
fn rasterize_glyph(key: &GlyphKey, color: Color) -> Option<GlyphImage> {
    let outline = skia_path(text::outline(key.font, key.id)?)?;
    let [a, b, c, d] = key.matrix.map(f64::from_bits);
    let (fx, fy) = (
        f64::from(key.fraction.0) / 4.0,
        f64::from(key.fraction.1) / 4.0,
    );
    let at_origin = Transform::from_row(a as f32, b as f32, c as f32, d as f32, 0.0, 0.0);
    let bounds = outline.clone().transform(at_origin)?.bounds();
    // One pixel of room for anti-aliasing on every side.
    let left = (f64::from(bounds.left()) + fx).floor() as i32 - 1;
    let top = (f64::from(bounds.top()) + fy).floor() as i32 - 1;
    let right = (f64::from(bounds.right()) + fx).ceil() as i32 + 1;
    let bottom = (f64::from(bounds.bottom()) + fy).ceil() as i32 + 1;
    let mut pixels = Pixmap::new((right - left).max(1) as u32, (bottom - top).max(1) as u32)?;
    let transform = Transform::from_row(
        a as f32,
        b as f32,
        c as f32,
        d as f32,
        (fx - f64::from(left)) as f32,
        (fy - f64::from(top)) as f32,
    );
    pixels.fill_path(&outline, &paint(color), FillRule::Winding, transform, None);
    Some(GlyphImage { pixels, left, top })
}
