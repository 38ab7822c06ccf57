//! A [`Scene`] as a one-page vector PDF: paths for lines and fills, and text as real text
//! in the shipped DejaVu Sans (and DejaVu Sans Oblique for math symbols), each face used
//! embedded as a subset (a CID-keyed TrueType font under a Type 0 font with Identity-H
//! encoding and a ToUnicode map), so a reader can search,
//! select and copy the labels and `pdftotext` reads them. Each glyph is placed where the
//! shaper put it (the same positions the PNG and SVG draw its outline at). Every stream is
//! Flate-compressed, and the bytes depend on the scene alone (the subset tag is a hash of
//! the glyph set). 100 logical pixels to the inch as matplotlib's default figure, so a
//! figure of `size = [350, 260]` is a 3.5 × 2.6 in page.
//!
//! Written with pdf-writer (the typst project's low-level writer) straight from the scene,
//! rather than through svg2pdf or krilla: the scene already is paths and fills, so an SVG
//! parse and re-layout in between would add a dependency tree and a second reading of the
//! same picture without changing a stroke of it.

use std::collections::BTreeMap;

use pdf_writer::types::{FunctionShadingType, LineCapStyle, LineJoinStyle};
use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref};

use super::pdf_fonts::{Fonts, deflate, round, show_run};
use crate::draw::scene::{Cap, Color, Item, Path, Point, Scene, Segment, Stroke};
use crate::geometry::Rect as Sides;

/// Points per logical pixel: 72 pt per inch at 100 px per inch.
pub const POINTS_PER_PIXEL: f64 = 0.72;

/// PDF bytes of `scene`.
pub fn pdf(scene: &Scene) -> Vec<u8> {
    let (width, height) = (
        (scene.width * POINTS_PER_PIXEL) as f32,
        (scene.height * POINTS_PER_PIXEL) as f32,
    );
    let fonts = Fonts::of(scene);
    let page = PageContent::of(scene, &fonts, height);
    let numbers = Numbers::new(&page, &fonts);
    let mut pdf = Pdf::new();
    let (catalog, pages, page_id, contents) = (Ref::new(1), Ref::new(2), Ref::new(3), Ref::new(4));
    pdf.catalog(catalog).pages(pages);
    pdf.pages(pages).kids([page_id]).count(1);
    let mut page_writer = pdf.page(page_id);
    page_writer.media_box(Rect::new(0.0, 0.0, width, height));
    page_writer.parent(pages);
    page_writer.contents(contents);
    write_resources(page_writer.resources(), &page, &fonts, &numbers);
    page_writer.finish();
    pdf.stream(contents, &deflate(&page.stream))
        .filter(Filter::FlateDecode);
    write_objects(&mut pdf, &page, &fonts, &numbers);
    pdf.finish()
}

/// The page's content stream and what it names: one graphics state per opacity used
/// (G0, G1, …), one axial shading per gradient (S0, S1, …), one image XObject per picture
/// (I0, I1, …).
struct PageContent<'a> {
    stream: Vec<u8>,
    /// Opacity in thousandths → its graphics state's index.
    alphas: BTreeMap<u32, usize>,
    /// Each shading's rectangle and stops.
    shadings: Vec<(Sides, &'a [(f64, Color)])>,
    /// Each image's size and RGB pixels.
    images: Vec<((u32, u32), &'a [u8])>,
}

impl<'a> PageContent<'a> {
    /// The content of `scene` on a page `height` pt high, in logical px with y down.
    fn of(scene: &'a Scene, fonts: &Fonts, height: f32) -> Self {
        let mut page = Self {
            stream: Vec::new(),
            alphas: BTreeMap::new(),
            shadings: Vec::new(),
            images: Vec::new(),
        };
        let mut content = Content::new();
        content.transform([
            POINTS_PER_PIXEL as f32,
            0.0,
            0.0,
            -POINTS_PER_PIXEL as f32,
            0.0,
            height,
        ]);
        let mut clipped = false;
        for item in &scene.items {
            match item {
                Item::Fill { path, color } => {
                    content.save_state();
                    set_alpha(&mut content, page.alpha_name(*color));
                    content.set_fill_rgb(channel(color.r), channel(color.g), channel(color.b));
                    trace(&mut content, path);
                    content.fill_nonzero();
                    content.restore_state();
                }
                Item::Gradient { rect, stops } => page.gradient(&mut content, *rect, stops),
                Item::Stroke {
                    path,
                    color,
                    stroke,
                    ..
                } => {
                    let alpha = page.alpha_name(*color);
                    stroke_path(&mut content, path, *color, stroke, alpha);
                }
                Item::Text(run) => {
                    if run.glyphs.is_empty() {
                        continue;
                    }
                    content.save_state();
                    set_alpha(&mut content, page.alpha_name(run.color));
                    let c = run.color;
                    content.set_fill_rgb(channel(c.r), channel(c.g), channel(c.b));
                    show_run(&mut content, run, fonts);
                    content.restore_state();
                }
                Item::Image {
                    rect,
                    width,
                    height,
                    rgb,
                } => page.image(&mut content, *rect, (*width, *height), rgb),
                Item::Clip(rect) => {
                    if clipped {
                        content.restore_state();
                        clipped = false;
                    }
                    if let Some(rect) = rect {
                        content.save_state();
                        trace_rect(&mut content, *rect);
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
        page.stream = content.finish().into_vec();
        page
    }

    /// The graphics state of `color`'s opacity (named on first use), or `None` if opaque.
    fn alpha_name(&mut self, color: Color) -> Option<String> {
        if color.a >= 1.0 {
            return None;
        }
        let key = (color.a * 1000.0).round() as u32;
        let next = self.alphas.len();
        Some(format!("G{}", *self.alphas.entry(key).or_insert(next)))
    }

    /// Paints the next shading, clipped to `rect`.
    fn gradient(&mut self, content: &mut Content, rect: Sides, stops: &'a [(f64, Color)]) {
        content.save_state();
        trace_rect(content, rect);
        content.clip_nonzero();
        content.end_path();
        let name = format!("S{}", self.shadings.len());
        content.shading(Name(name.as_bytes()));
        content.restore_state();
        self.shadings.push((rect, stops));
    }

    /// Paints the next image XObject: the unit square, its top row first, onto `rect`
    /// (y down).
    fn image(&mut self, content: &mut Content, rect: Sides, size: (u32, u32), rgb: &'a [u8]) {
        let name = format!("I{}", self.images.len());
        content.save_state();
        content.transform([
            rect.width() as f32,
            0.0,
            0.0,
            -rect.height() as f32,
            rect.left as f32,
            rect.bottom as f32,
        ]);
        content.x_object(Name(name.as_bytes()));
        content.restore_state();
        self.images.push((size, rgb));
    }
}

/// Strokes `path` in `color` (its opacity's graphics state `alpha`, if any) with round
/// joins.
fn stroke_path(
    content: &mut Content,
    path: &Path,
    color: Color,
    stroke: &Stroke,
    alpha: Option<String>,
) {
    content.save_state();
    set_alpha(content, alpha);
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
    trace(content, path);
    content.stroke();
    content.restore_state();
}

/// Object numbers: 1 to 4 the catalog, page tree, page and content stream, then the
/// graphics states, five objects for each font (the font used `k`-th is F`k`), each image,
/// then each shading and, after the shadings, their functions.
struct Numbers {
    first_state: i32,
    first_font: i32,
    first_image: i32,
    first_shading: i32,
    /// The first number after the shadings (their functions start here).
    after_shadings: i32,
}

impl Numbers {
    fn new(page: &PageContent<'_>, fonts: &Fonts) -> Self {
        let first_state = 5;
        let first_font = first_state + page.alphas.len() as i32;
        let first_image = first_font + 5 * fonts.used.len() as i32;
        let first_shading = first_image + page.images.len() as i32;
        Self {
            first_state,
            first_font,
            first_image,
            first_shading,
            after_shadings: first_shading + page.shadings.len() as i32,
        }
    }

    fn state(&self, index: usize) -> Ref {
        Ref::new(self.first_state + index as i32)
    }

    fn font(&self, k: usize) -> Ref {
        Ref::new(self.first_font + 5 * k as i32)
    }

    fn image(&self, k: usize) -> Ref {
        Ref::new(self.first_image + k as i32)
    }

    fn shading(&self, k: usize) -> Ref {
        Ref::new(self.first_shading + k as i32)
    }
}

/// The page's resource dictionary: every name its content uses.
fn write_resources(
    mut resources: pdf_writer::writers::Resources<'_>,
    page: &PageContent<'_>,
    fonts: &Fonts,
    numbers: &Numbers,
) {
    let mut states = resources.ext_g_states();
    for &index in page.alphas.values() {
        let name = format!("G{index}");
        states.pair(Name(name.as_bytes()), numbers.state(index));
    }
    states.finish();
    if !fonts.used.is_empty() {
        let mut names = resources.fonts();
        for (k, subset) in fonts.used.iter().enumerate() {
            names.pair(Name(subset.resource.as_bytes()), numbers.font(k));
        }
    }
    if !page.images.is_empty() {
        let mut names = resources.x_objects();
        for k in 0..page.images.len() {
            let name = format!("I{k}");
            names.pair(Name(name.as_bytes()), numbers.image(k));
        }
    }
    if !page.shadings.is_empty() {
        let mut names = resources.shadings();
        for k in 0..page.shadings.len() {
            let name = format!("S{k}");
            names.pair(Name(name.as_bytes()), numbers.shading(k));
        }
    }
}

/// The objects the resources name, in number order: graphics states, fonts, images,
/// shadings and their functions.
fn write_objects(pdf: &mut Pdf, page: &PageContent<'_>, fonts: &Fonts, numbers: &Numbers) {
    for (&key, &index) in &page.alphas {
        let alpha = key as f32 / 1000.0;
        pdf.ext_graphics(numbers.state(index))
            .non_stroking_alpha(alpha)
            .stroking_alpha(alpha);
    }
    for (k, subset) in fonts.used.iter().enumerate() {
        subset.write(pdf, numbers.font(k));
    }
    for (k, &((w, h), rgb)) in page.images.iter().enumerate() {
        // Flat pixels: no smoothing when a reader scales them.
        let data = deflate(rgb);
        let mut image = pdf.image_xobject(numbers.image(k), &data);
        image.filter(Filter::FlateDecode);
        image.width(w as i32).height(h as i32);
        image.color_space().device_rgb();
        image.bits_per_component(8).interpolate(false);
    }
    let mut next = numbers.after_shadings;
    for (k, (rect, stops)) in page.shadings.iter().enumerate() {
        let function = Ref::new(next);
        next += 1;
        write_stops(pdf, function, stops, &mut next);
        let mut shading = pdf.function_shading(numbers.shading(k));
        shading.shading_type(FunctionShadingType::Axial);
        shading.color_space().device_rgb();
        // From the bottom edge (fraction 0) to the top, in the content's logical px.
        shading
            .coords([
                rect.left as f32,
                rect.bottom as f32,
                rect.left as f32,
                rect.top as f32,
            ])
            .function(function)
            .extend([true, true]);
    }
}

/// Appends `rect` as a rectangle subpath (y down, as the scene's).
fn trace_rect(content: &mut Content, rect: Sides) {
    content.rect(
        rect.left as f32,
        rect.top as f32,
        rect.width() as f32,
        rect.height() as f32,
    );
}

/// Writes `stops` as the function `id` from [0, 1] to RGB: one linear (exponential, N = 1)
/// function between each two neighbouring stops, stitched, so the PDF's colours are the
/// PNG's at every point; new objects take numbers from `next` on.
fn write_stops(pdf: &mut Pdf, id: Ref, stops: &[(f64, Color)], next: &mut i32) {
    let rgb = |c: Color| [channel(c.r), channel(c.g), channel(c.b)];
    if stops.len() < 2 {
        let c = stops.first().map_or([0.0; 3], |&(_, c)| rgb(c));
        pdf.exponential_function(id)
            .domain([0.0, 1.0])
            .c0(c)
            .c1(c)
            .n(1.0);
        return;
    }
    let mut parts = Vec::new();
    for pair in stops.windows(2) {
        let part = Ref::new(*next);
        *next += 1;
        pdf.exponential_function(part)
            .domain([0.0, 1.0])
            .c0(rgb(pair[0].1))
            .c1(rgb(pair[1].1))
            .n(1.0);
        parts.push(part);
    }
    let (first, last) = (stops[0].0 as f32, stops[stops.len() - 1].0 as f32);
    pdf.stitching_function(id)
        .domain([first, last])
        .functions(parts.iter().copied())
        .bounds(stops[1..stops.len() - 1].iter().map(|&(at, _)| at as f32))
        .encode(parts.iter().flat_map(|_| [0.0, 1.0]));
}

/// A colour channel, 0 to 1, to four decimals (enough to tell all 256 levels apart).
fn channel(c: u8) -> f32 {
    round(f64::from(c) / 255.0, 4) as f32
}

fn set_alpha(content: &mut Content, name: Option<String>) {
    if let Some(name) = name {
        content.set_parameters(Name(name.as_bytes()));
    }
}

/// Adds `path` to the current path, to a thousandth of a pixel; quadratic pieces become
/// cubic ones (PDF has no quadratic Bézier).
fn trace(content: &mut Content, path: &Path) {
    let f = |v: f64| round(v, 3) as f32;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::scene::Font;
    use crate::draw::text;
    use crate::draw::text::{Align, Baseline};
    use crate::encode::pdf_fonts::{Subset, glyph_texts};

    #[test]
    fn the_shipped_font_subsets_to_every_glyph_it_has() {
        for font in [Font::Upright, Font::Oblique] {
            let all: Vec<u16> = (0..text::face_of(font).number_of_glyphs()).collect();
            let remapper = subsetter::GlyphRemapper::new_from_glyphs_sorted(&all);
            assert!(subsetter::subset(text::font_data(font), 0, &remapper).is_ok());
        }
    }

    #[test]
    fn a_combining_mark_maps_to_its_own_character() {
        let run = text::shape("$θ\u{307}$ (rad/s)", 10.0).place(
            (0.0, 0.0),
            Align::Start,
            Baseline::Alphabetic,
            0,
            Color::rgb(0, 0, 0),
        );
        let texts: String = glyph_texts(&run).into_iter().map(|(_, t)| t).collect();
        assert_eq!(texts, run.text);
    }

    #[test]
    fn a_scene_without_text_embeds_no_font() {
        let mut scene = Scene::new(10.0, 10.0);
        scene.items.push(Item::Fill {
            path: Path::rect(0.0, 0.0, 5.0, 5.0),
            color: Color::rgb(1, 2, 3),
        });
        let bytes = pdf(&scene);
        assert!(!String::from_utf8_lossy(&bytes).contains("/Font"));
    }

    #[test]
    fn the_subset_tag_follows_the_glyph_set() {
        let mut scene = Scene::new(100.0, 100.0);
        let mut tag = |words: &str| {
            scene.items = vec![Item::Text(text::shape(words, 10.0).place(
                (0.0, 50.0),
                Align::Start,
                Baseline::Alphabetic,
                0,
                Color::rgb(0, 0, 0),
            ))];
            Subset::of(&scene, Font::Upright).unwrap().tag()
        };
        let (a, b, c) = (tag("abc"), tag("cab"), tag("abd"));
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert!(a.len() == 6 && a.bytes().all(|b| b.is_ascii_uppercase()));
    }
}
