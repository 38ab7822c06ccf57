//! Our drawing values as tiny-skia's: caps, colours, paints and paths (f32).

use tiny_skia::{LineCap, Paint, PathBuilder};

use crate::draw::scene::{Cap, Color, Path, Segment};

/// Our cap as tiny-skia's.
pub(super) fn skia_cap(cap: Cap) -> LineCap {
    match cap {
        Cap::Butt => LineCap::Butt,
        Cap::Round => LineCap::Round,
        Cap::Square => LineCap::Square,
    }
}

/// Our colour as tiny-skia's, the alpha as [`alpha_byte`].
pub(super) fn skia_color(color: Color) -> tiny_skia::Color {
    tiny_skia::Color::from_rgba8(color.r, color.g, color.b, alpha_byte(color))
}

/// The alpha on 0–255.
pub(super) fn alpha_byte(color: Color) -> u8 {
    (color.a * 255.0).round() as u8
}

/// An anti-aliased solid paint of `color`.
pub(super) fn paint(color: Color) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color_rgba8(color.r, color.g, color.b, alpha_byte(color));
    paint.anti_alias = true;
    paint
}

/// Our path as tiny-skia's (f32), or `None` for an empty one.
pub(super) fn skia_path(path: &Path) -> Option<tiny_skia::Path> {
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
