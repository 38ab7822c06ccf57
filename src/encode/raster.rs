//! A [`Scene`] into pixels with tiny-skia: anti-aliased fills and strokes at sub-pixel
//! positions, round joins, glyph outlines filled like any other path. The one place where
//! geometry leaves f64.

use std::sync::OnceLock;

use tiny_skia::{
    FillRule, LineCap, LineJoin, Mask, Paint, PathBuilder, Pixmap, PixmapMut, StrokeDash, Transform,
};

use crate::draw::scene::{Cap, Color, Item, Path, Scene, Segment};
use crate::draw::text;

/// Pixel size of `scene` drawn at `scale`.
pub fn pixel_size(scene: &Scene, scale: f64) -> (u32, u32) {
    (
        (scene.width * scale).round().max(1.0) as u32,
        (scene.height * scale).round().max(1.0) as u32,
    )
}

/// `scene` drawn at `scale` device pixels per logical pixel, as straight RGBA.
pub fn render(scene: &Scene, scale: f64) -> Pixmap {
    let (width, height) = pixel_size(scene, scale);
    // Sides are at most 4096 × 8 px, checked when the scenario is loaded.
    let mut pixmap = Pixmap::new(width, height).expect("image sides are checked to be > 0");
    draw(&scene.items, &mut pixmap.as_mut(), scale);
    pixmap
}

/// Draws `items` onto `target` at `scale`.
pub fn draw(items: &[Item], target: &mut PixmapMut<'_>, scale: f64) {
    let base = Transform::from_scale(scale as f32, scale as f32);
    let mut clip: Option<Mask> = None;
    for item in items {
        match item {
            Item::Fill { path, color } => {
                if let Some(path) = skia_path(path) {
                    target.fill_path(
                        &path,
                        &paint(*color),
                        FillRule::Winding,
                        base,
                        clip.as_ref(),
                    );
                }
            }
            Item::Stroke {
                path,
                color,
                stroke,
            } => {
                if let Some(path) = skia_path(path) {
                    let skia = tiny_skia::Stroke {
                        width: stroke.width as f32,
                        line_cap: match stroke.cap {
                            Cap::Butt => LineCap::Butt,
                            Cap::Round => LineCap::Round,
                            Cap::Square => LineCap::Square,
                        },
                        line_join: LineJoin::Round,
                        dash: stroke.dash.and_then(|(on, off)| {
                            StrokeDash::new(vec![on as f32, off as f32], 0.0)
                        }),
                        ..tiny_skia::Stroke::default()
                    };
                    target.stroke_path(&path, &paint(*color), &skia, base, clip.as_ref());
                }
            }
            Item::Text(run) => {
                let paint = paint(run.color);
                let units = text::units_per_em();
                for glyph in &run.glyphs {
                    let Some(outline) = glyph_path(glyph.id) else {
                        continue;
                    };
                    let [a, b, c, d, e, f] = run.glyph_transform(glyph, units);
                    let transform = Transform::from_row(
                        a as f32, b as f32, c as f32, d as f32, e as f32, f as f32,
                    )
                    .post_concat(base);
                    target.fill_path(outline, &paint, FillRule::Winding, transform, clip.as_ref());
                }
            }
            Item::Clip(rect) => {
                clip = rect.and_then(|(l, t, r, b)| {
                    let mut mask = Mask::new(target.width(), target.height())?;
                    let path = skia_path(&Path::rect(l, t, r, b))?;
                    mask.fill_path(&path, FillRule::Winding, true, base);
                    Some(mask)
                });
            }
        }
    }
}

fn paint(color: Color) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color_rgba8(color.r, color.g, color.b, (color.a * 255.0).round() as u8);
    paint.anti_alias = true;
    paint
}

/// Our path as tiny-skia's (f32), or `None` for an empty one.
fn skia_path(path: &Path) -> Option<tiny_skia::Path> {
    let mut builder = PathBuilder::with_capacity(path.segments.len(), path.segments.len());
    let f = |v: f64| v as f32;
    for segment in &path.segments {
        match *segment {
            Segment::Move((x, y)) => builder.move_to(f(x), f(y)),
            Segment::Line((x, y)) => builder.line_to(f(x), f(y)),
            Segment::Quad((cx, cy), (x, y)) => builder.quad_to(f(cx), f(cy), f(x), f(y)),
            Segment::Cubic((ax, ay), (bx, by), (x, y)) => {
                builder.cubic_to(f(ax), f(ay), f(bx), f(by), f(x), f(y))
            }
            Segment::Close => builder.close(),
        }
    }
    builder.finish()
}

/// A glyph's outline as a tiny-skia path in font units, built once.
fn glyph_path(id: u16) -> Option<&'static tiny_skia::Path> {
    static PATHS: OnceLock<Vec<OnceLock<Option<tiny_skia::Path>>>> = OnceLock::new();
    let table = PATHS.get_or_init(|| {
        (0..text::face().number_of_glyphs())
            .map(|_| OnceLock::new())
            .collect()
    });
    table
        .get(usize::from(id))?
        .get_or_init(|| text::outline(id).and_then(skia_path))
        .as_ref()
}

/// The RGB bytes of an opaque pixmap (its alpha dropped).
pub fn rgb(pixmap: &Pixmap) -> Vec<u8> {
    pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}
