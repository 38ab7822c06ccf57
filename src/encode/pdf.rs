//! A [`Scene`] as a one-page vector PDF: paths for everything and glyphs as outlines (no
//! fonts to embed, none to go missing), at 100 logical pixels to the inch as matplotlib's
//! default figure, so a figure of `size = [350, 260]` is a 3.5 × 2.6 in page.
//!
//! Written with pdf-writer (the typst project's low-level writer) straight from the scene,
//! rather than through svg2pdf or krilla: the scene already is paths and fills, so an SVG
//! parse and re-layout in between would add a dependency tree and a second reading of the
//! same picture without changing a stroke of it.

use std::collections::BTreeMap;

use pdf_writer::types::{LineCapStyle, LineJoinStyle};
use pdf_writer::{Content, Finish, Name, Pdf, Rect, Ref};

use crate::draw::scene::{Cap, Color, Item, Path, Point, Scene, Segment};
use crate::draw::text;

/// Points per logical pixel: 72 pt per inch at 100 px per inch.
pub const POINTS_PER_PIXEL: f64 = 0.72;

/// PDF bytes of `scene`.
pub fn pdf(scene: &Scene) -> Vec<u8> {
    let (width, height) = (
        (scene.width * POINTS_PER_PIXEL) as f32,
        (scene.height * POINTS_PER_PIXEL) as f32,
    );
    // One graphics state per opacity used, named G0, G1, …
    let mut alphas: BTreeMap<u32, usize> = BTreeMap::new();
    let mut alpha_name = |color: Color| -> Option<String> {
        if color.a >= 1.0 {
            return None;
        }
        let key = (color.a * 1000.0).round() as u32;
        let next = alphas.len();
        Some(format!("G{}", *alphas.entry(key).or_insert(next)))
    };
    let mut content = Content::new();
    // Logical px with y down.
    content.transform([
        POINTS_PER_PIXEL as f32,
        0.0,
        0.0,
        -POINTS_PER_PIXEL as f32,
        0.0,
        height,
    ]);
    let units = text::units_per_em();
    let mut clipped = false;
    for item in &scene.items {
        match item {
            Item::Fill { path, color } => {
                content.save_state();
                set_alpha(&mut content, alpha_name(*color));
                content.set_fill_rgb(channel(color.r), channel(color.g), channel(color.b));
                trace(&mut content, path);
                content.fill_nonzero();
                content.restore_state();
            }
            Item::Stroke {
                path,
                color,
                stroke,
            } => {
                content.save_state();
                set_alpha(&mut content, alpha_name(*color));
                content.set_stroke_rgb(channel(color.r), channel(color.g), channel(color.b));
                content.set_line_width(stroke.width as f32);
                content.set_line_cap(match stroke.cap {
                    Cap::Butt => LineCapStyle::ButtCap,
                    Cap::Round => LineCapStyle::RoundCap,
                    Cap::Square => LineCapStyle::ProjectingSquareCap,
                });
                content.set_line_join(LineJoinStyle::RoundJoin);
                if let Some((on, off)) = stroke.dash {
                    content.set_dash_pattern([on as f32, off as f32], 0.0);
                }
                trace(&mut content, path);
                content.stroke();
                content.restore_state();
            }
            Item::Text(run) => {
                content.save_state();
                set_alpha(&mut content, alpha_name(run.color));
                let c = run.color;
                content.set_fill_rgb(channel(c.r), channel(c.g), channel(c.b));
                for glyph in &run.glyphs {
                    let Some(outline) = text::outline(glyph.id) else {
                        continue;
                    };
                    let m = run.glyph_transform(glyph, units);
                    content.save_state();
                    content.transform(m.map(|v| v as f32));
                    trace(&mut content, outline);
                    content.fill_nonzero();
                    content.restore_state();
                }
                content.restore_state();
            }
            Item::Clip(rect) => {
                if clipped {
                    content.restore_state();
                    clipped = false;
                }
                if let Some((l, t, r, b)) = rect {
                    content.save_state();
                    content.rect(*l as f32, *t as f32, (r - l) as f32, (b - t) as f32);
                    content.clip_nonzero();
                    content.end_path();
                    clipped = true;
                }
            }
        }
    }
    if clipped {
        content.restore_state();
    }
    let stream = content.finish();

    let mut pdf = Pdf::new();
    let (catalog, pages, page, contents) = (Ref::new(1), Ref::new(2), Ref::new(3), Ref::new(4));
    let first_state = 5;
    pdf.catalog(catalog).pages(pages);
    pdf.pages(pages).kids([page]).count(1);
    let mut page_writer = pdf.page(page);
    page_writer.media_box(Rect::new(0.0, 0.0, width, height));
    page_writer.parent(pages);
    page_writer.contents(contents);
    {
        let mut resources = page_writer.resources();
        let mut states = resources.ext_g_states();
        for &index in alphas.values() {
            let name = format!("G{index}");
            states.pair(Name(name.as_bytes()), Ref::new(first_state + index as i32));
        }
        states.finish();
    }
    page_writer.finish();
    pdf.stream(contents, stream.as_slice());
    for (&key, &index) in &alphas {
        let alpha = key as f32 / 1000.0;
        pdf.ext_graphics(Ref::new(first_state + index as i32))
            .non_stroking_alpha(alpha)
            .stroking_alpha(alpha);
    }
    pdf.finish()
}

fn channel(c: u8) -> f32 {
    f32::from(c) / 255.0
}

fn set_alpha(content: &mut Content, name: Option<String>) {
    if let Some(name) = name {
        content.set_parameters(Name(name.as_bytes()));
    }
}

/// Adds `path` to the current path; quadratic pieces become cubic ones (PDF has no
/// quadratic Bézier).
fn trace(content: &mut Content, path: &Path) {
    let f = |v: f64| v as f32;
    let mut current: Point = (0.0, 0.0);
    let mut start: Point = (0.0, 0.0);
    for segment in &path.segments {
        match *segment {
            Segment::Move(p) => {
                content.move_to(f(p.0), f(p.1));
                (current, start) = (p, p);
            }
            Segment::Line(p) => {
                content.line_to(f(p.0), f(p.1));
                current = p;
            }
            Segment::Quad(c, p) => {
                let c1 = (
                    current.0 + 2.0 / 3.0 * (c.0 - current.0),
                    current.1 + 2.0 / 3.0 * (c.1 - current.1),
                );
                let c2 = (p.0 + 2.0 / 3.0 * (c.0 - p.0), p.1 + 2.0 / 3.0 * (c.1 - p.1));
                content.cubic_to(f(c1.0), f(c1.1), f(c2.0), f(c2.1), f(p.0), f(p.1));
                current = p;
            }
            Segment::Cubic(c1, c2, p) => {
                content.cubic_to(f(c1.0), f(c1.1), f(c2.0), f(c2.1), f(p.0), f(p.1));
                current = p;
            }
            Segment::Close => {
                content.close_path();
                current = start;
            }
        }
    }
}
