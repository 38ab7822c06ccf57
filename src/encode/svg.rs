//! A [`Scene`] as SVG text: paths for everything, glyphs as outlines (defined once in
//! `<defs>`, placed with `<use>`) as matplotlib writes them, so every viewer shows the
//! shipped font with the PNG's layout. Each run of glyphs is a group whose `aria-label` is
//! its text, so the words are in the file for screen readers and text search without a
//! second, font-dependent drawing of them. The width and height are the PNG's pixel size
//! (or, for a figure given a physical size, that size in pt); the view box is the figure's
//! logical size.

use std::collections::BTreeSet;
use std::fmt::Write;

use crate::deadline::Cancel;
use crate::draw::scene::{Cap, Color, Font, Item, Path, Scene, Segment, Stroke, TextRun};
use crate::draw::text;
use crate::geometry::Rect;

/// SVG text of `scene` at `scale` device pixels per logical pixel.
pub fn svg(scene: &Scene, scale: f64) -> String {
    let (width, height) = crate::encode::raster::pixel_size(scene, scale);
    sized(scene, scale, (width.to_string(), height.to_string()))
}

/// SVG text of `scene` whose width and height are its physical size, pt (as the PDF page);
/// frames and ticks are snapped for `scale` device pixels per logical pixel (its `dpi`).
pub(crate) fn svg_in_points(scene: &Scene, scale: f64) -> String {
    let points = |px: f64| format!("{}pt", number(px * crate::encode::pdf::POINTS_PER_PIXEL));
    sized(scene, scale, (points(scene.width), points(scene.height)))
}

/// SVG text of `scene` with these `width` and `height` attributes, snapped at `scale`.
fn sized(scene: &Scene, scale: f64, (width, height): (String, String)) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="{width}" height="{height}" viewBox="0 0 {} {}">"#,
        number(scene.width),
        number(scene.height)
    );
    if let Some(title) = &scene.title {
        let _ = writeln!(out, "<title>{}</title>", xml(title));
    }
    write_defs(&mut out, scene);
    let mut clip = 0usize;
    let mut clipped = false;
    let mut gradients = 0usize;
    for item in &scene.items {
        match item {
            Item::Fill { path, color } => write_fill(&mut out, path, *color),
            Item::Gradient { rect, stops } => {
                write_gradient(&mut out, gradients, *rect, stops);
                gradients += 1;
            }
            Item::Stroke {
                path,
                color,
                stroke,
                snap,
            } => match snap
                .then(|| crate::encode::raster::snapped_area(path, stroke, scale))
                .flatten()
            {
                // The PNG's pixels at the SVG's own pixel size: the area the rasterizer
                // fills, back in logical px.
                Some(area) => write_fill(&mut out, &logical(area, scale), *color),
                None => write_stroke(&mut out, path, *color, stroke),
            },
            Item::Text(run) => write_text(&mut out, run),
            Item::Image {
                rect,
                width,
                height,
                rgb,
            } => write_image(&mut out, *rect, (*width, *height), rgb),
            Item::Clip(rect) => {
                if clipped {
                    out.push_str("</g>\n");
                    clipped = false;
                }
                if rect.is_some() {
                    let _ = writeln!(out, r#"<g clip-path="url(#c{clip})">"#);
                    clip += 1;
                    clipped = true;
                }
            }
        }
    }
    if clipped {
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}

/// The `<defs>`: every glyph outline the scene uses and every clip rectangle, once each.
fn write_defs(out: &mut String, scene: &Scene) {
    let glyphs: BTreeSet<(Font, u16)> = scene
        .items
        .iter()
        .filter_map(|item| match item {
            Item::Text(run) => Some(run.glyphs.iter().map(|g| (g.font, g.id))),
            _ => None,
        })
        .flatten()
        .collect();
    out.push_str("<defs>\n");
    for (font, id) in glyphs {
        if let Some(outline) = text::outline(font, id) {
            let _ = writeln!(
                out,
                r#"<path id="{}" d="{}"/>"#,
                glyph_name(font, id),
                path_data(outline)
            );
        }
    }
    let mut clips = 0usize;
    for item in &scene.items {
        if let Item::Clip(Some(rect)) = item {
            let (l, t, r, b) = rect.sides();
            let _ = writeln!(
                out,
                r#"<clipPath id="c{clips}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath>"#,
                number(l),
                number(t),
                number(r - l),
                number(b - t)
            );
            clips += 1;
        }
    }
    out.push_str("</defs>\n");
}

/// `area` (device px, on whole pixels) back in logical px at `scale`.
fn logical(mut area: Path, scale: f64) -> Path {
    for segment in &mut area.segments {
        if let Segment::Move(p) | Segment::Line(p) = segment {
            *p = (p.0 / scale, p.1 / scale);
        }
    }
    area
}

fn write_fill(out: &mut String, path: &Path, color: Color) {
    let _ = writeln!(
        out,
        r#"<path d="{}" fill="{}"{}/>"#,
        path_data(path),
        color.hex(),
        opacity("fill-opacity", color)
    );
}

/// The `index`th gradient: its `linearGradient`, bottom (fraction 0) to top in the
/// rectangle's own box, and the rectangle filled with it.
fn write_gradient(out: &mut String, index: usize, rect: Rect, stops: &[(f64, Color)]) {
    let (l, t, r, b) = rect.sides();
    let _ = writeln!(
        out,
        r#"<linearGradient id="v{index}" x1="0" y1="1" x2="0" y2="0">"#
    );
    for &(at, color) in stops {
        let _ = writeln!(
            out,
            r#"<stop offset="{}" stop-color="{}"{}/>"#,
            number(at),
            color.hex(),
            opacity("stop-opacity", color)
        );
    }
    out.push_str("</linearGradient>\n");
    let _ = writeln!(
        out,
        r#"<rect x="{}" y="{}" width="{}" height="{}" fill="url(#v{index})"/>"#,
        number(l),
        number(t),
        number(r - l),
        number(b - t)
    );
}

fn write_stroke(out: &mut String, path: &Path, color: Color, stroke: &Stroke) {
    let cap = match stroke.cap {
        Cap::Butt => "butt",
        Cap::Round => "round",
        Cap::Square => "square",
    };
    let dash = stroke
        .dash
        .map(|(on, off)| format!(r#" stroke-dasharray="{} {}""#, number(on), number(off)))
        .unwrap_or_default();
    let _ = writeln!(
        out,
        r#"<path d="{}" fill="none" stroke="{}" stroke-width="{}" stroke-linecap="{cap}" stroke-linejoin="round"{dash}{}/>"#,
        path_data(path),
        color.hex(),
        number(stroke.width),
        opacity("stroke-opacity", color)
    );
}

/// A run of glyphs as a group labelled with its text, each glyph a `<use>` of its outline.
fn write_text(out: &mut String, run: &TextRun) {
    let units = text::units_per_em();
    let _ = writeln!(
        out,
        r#"<g role="img" aria-label="{}" fill="{}"{}>"#,
        xml(&run.text),
        run.color.hex(),
        opacity("fill-opacity", run.color)
    );
    for glyph in &run.glyphs {
        if text::outline(glyph.font, glyph.id).is_none() {
            continue;
        }
        let m = run.glyph_transform(glyph, units);
        let _ = writeln!(
            out,
            r##"<use xlink:href="#{}" transform="matrix({} {} {} {} {} {})"/>"##,
            glyph_name(glyph.font, glyph.id),
            fine(m[0]),
            fine(m[1]),
            fine(m[2]),
            fine(m[3]),
            number(m[4]),
            number(m[5])
        );
    }
    out.push_str("</g>\n");
}

/// A picture as its own pixels in a PNG, each a flat square where viewers scale it.
fn write_image(out: &mut String, rect: Rect, (width, height): (u32, u32), rgb: &[u8]) {
    let (l, t, r, b) = rect.sides();
    let dpi = 100.0 * f64::from(width) / (r - l).max(f64::MIN_POSITIVE);
    // Without a limit the encoder stops only on failing, and then the picture is left out.
    let png = crate::encode::still::png(rgb, (width, height), dpi, Cancel::never());
    if let Ok(png) = png {
        let _ = writeln!(
            out,
            r#"<image x="{}" y="{}" width="{}" height="{}" preserveAspectRatio="none" image-rendering="optimizeSpeed" style="image-rendering:pixelated" xlink:href="data:image/png;base64,{}"/>"#,
            number(l),
            number(t),
            number(r - l),
            number(b - t),
            base64(&png)
        );
    }
}

/// `bytes` in base64 (RFC 4648, padded), as a data: URL holds them.
fn base64(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &b)| n | u32::from(b) << (16 - 8 * i));
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(char::from(DIGITS[(n >> (18 - 6 * i) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// The id of a glyph's outline in `<defs>`: `g` and its index for upright glyphs (as
/// before there were two faces), `o` for oblique ones.
fn glyph_name(font: Font, id: u16) -> String {
    match font {
        Font::Upright => format!("g{id}"),
        Font::Oblique => format!("o{id}"),
    }
}

fn opacity(name: &str, color: Color) -> String {
    if color.a < 1.0 {
        format!(r#" {name}="{}""#, fine(color.a))
    } else {
        String::new()
    }
}

/// A path's `d` attribute.
fn path_data(path: &Path) -> String {
    let mut d = String::new();
    for segment in &path.segments {
        let p = |(x, y): (f64, f64)| format!("{} {}", number(x), number(y));
        let _ = match *segment {
            Segment::Move(a) => write!(d, "M{}", p(a)),
            Segment::Line(a) => write!(d, "L{}", p(a)),
            Segment::Quad(c, a) => write!(d, "Q{} {}", p(c), p(a)),
            Segment::Cubic(c1, c2, a) => write!(d, "C{} {} {}", p(c1), p(c2), p(a)),
            Segment::Close => write!(d, "Z"),
        };
    }
    d
}

/// A coordinate to a thousandth of a pixel, without trailing zeros.
fn number(v: f64) -> String {
    trim(format!("{:.3}", v))
}

/// A matrix coefficient or opacity to six decimals.
fn fine(v: f64) -> String {
    trim(format!("{:.6}", v))
}

fn trim(text: String) -> String {
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    if text == "-0" { "0".into() } else { text }
}

/// `text` as XML character data or an attribute value: escaped as HTML is, and each
/// character XML 1.0 cannot hold at all (the control characters but tab, line feed and
/// carriage return; U+FFFE, U+FFFF) as U+FFFD, so that a stray control character in a
/// title or label cannot make the file unreadable.
fn xml(text: &str) -> String {
    let allowed = |c: char| !matches!(c, '\u{0}'..='\u{8}' | '\u{b}' | '\u{c}' | '\u{e}'..='\u{1f}' | '\u{fffe}' | '\u{ffff}');
    if text.chars().all(allowed) {
        return crate::publish::html::escape(text);
    }
    let kept: String = text
        .chars()
        .map(|c| if allowed(c) { c } else { '\u{fffd}' })
        .collect();
    crate::publish::html::escape(&kept)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_is_rfc_4648s() {
        // The RFC's test vectors.
        for (bytes, text) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(bytes.as_bytes()), text);
        }
        assert_eq!(base64(&[0xfb, 0xff]), "+/8=");
    }

    #[test]
    fn characters_xml_cannot_hold_become_replacement_characters() {
        assert_eq!(
            xml("a\u{1}b\u{1f}\tc\n<&>"),
            "a\u{fffd}b\u{fffd}\tc\n&lt;&amp;&gt;"
        );
        assert_eq!(xml("θ\u{ffff}"), "θ\u{fffd}");
        roxmltree::Document::parse(&format!("<t a=\"{0}\">{0}</t>", xml("a\u{1}\u{7f}b"))).unwrap();
    }
}
