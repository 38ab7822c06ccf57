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

use std::collections::{BTreeMap, BTreeSet};

use pdf_writer::types::{
    CidFontType, FontFlags, FunctionShadingType, LineCapStyle, LineJoinStyle, SystemInfo,
    UnicodeCmap,
};
use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref, Str};
use sha2::{Digest, Sha256};

use crate::draw::scene::{Cap, Color, Font, Item, Path, Point, Scene, Segment, TextRun};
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
    let fonts = Fonts::of(scene);
    let mut clipped = false;
    // One axial shading per gradient, named S0, S1, …: its rectangle and stops.
    let mut shadings: Vec<(Rect4, &[(f64, Color)])> = Vec::new();
    // One image XObject per picture, named I0, I1, …: its size and RGB pixels.
    let mut images: Vec<((u32, u32), &[u8])> = Vec::new();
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
            Item::Gradient { rect, stops } => {
                let (l, t, r, b) = *rect;
                content.save_state();
                content.rect(l as f32, t as f32, (r - l) as f32, (b - t) as f32);
                content.clip_nonzero();
                content.end_path();
                let name = format!("S{}", shadings.len());
                content.shading(Name(name.as_bytes()));
                content.restore_state();
                shadings.push((*rect, stops));
            }
            Item::Stroke {
                path,
                color,
                stroke,
                ..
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
                if run.glyphs.is_empty() {
                    continue;
                }
                content.save_state();
                set_alpha(&mut content, alpha_name(run.color));
                let c = run.color;
                content.set_fill_rgb(channel(c.r), channel(c.g), channel(c.b));
                show_run(&mut content, run, &fonts);
                content.restore_state();
            }
            Item::Image {
                rect: (l, t, r, b),
                width,
                height,
                rgb,
            } => {
                // The unit square, its top row first, onto the rectangle (y down).
                let name = format!("I{}", images.len());
                content.save_state();
                content.transform([
                    (r - l) as f32,
                    0.0,
                    0.0,
                    -(b - t) as f32,
                    *l as f32,
                    *b as f32,
                ]);
                content.x_object(Name(name.as_bytes()));
                content.restore_state();
                images.push(((*width, *height), rgb.as_slice()));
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
    let first_font = first_state + alphas.len() as i32;
    // Five objects for each font; the font used `k`-th is F`k`.
    let font_ref = |k: usize| Ref::new(first_font + 5 * k as i32);
    // After the fonts' objects, each image, then each shading and then its functions.
    let first_image = first_font + 5 * fonts.used.len() as i32;
    let image_ref = |k: usize| Ref::new(first_image + k as i32);
    let first_shading = first_image + images.len() as i32;
    let shading_ref = |k: usize| Ref::new(first_shading + k as i32);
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
        if !fonts.used.is_empty() {
            let mut names = resources.fonts();
            for (k, subset) in fonts.used.iter().enumerate() {
                names.pair(Name(subset.resource.as_bytes()), font_ref(k));
            }
        }
        if !images.is_empty() {
            let mut names = resources.x_objects();
            for k in 0..images.len() {
                let name = format!("I{k}");
                names.pair(Name(name.as_bytes()), image_ref(k));
            }
        }
        if !shadings.is_empty() {
            let mut names = resources.shadings();
            for k in 0..shadings.len() {
                let name = format!("S{k}");
                names.pair(Name(name.as_bytes()), shading_ref(k));
            }
        }
    }
    page_writer.finish();
    pdf.stream(contents, &deflate(&stream))
        .filter(Filter::FlateDecode);
    for (&key, &index) in &alphas {
        let alpha = key as f32 / 1000.0;
        pdf.ext_graphics(Ref::new(first_state + index as i32))
            .non_stroking_alpha(alpha)
            .stroking_alpha(alpha);
    }
    for (k, subset) in fonts.used.iter().enumerate() {
        subset.write(&mut pdf, font_ref(k));
    }
    for (k, &((w, h), rgb)) in images.iter().enumerate() {
        // Flat pixels: no smoothing when a reader scales them.
        let data = deflate(rgb);
        let mut image = pdf.image_xobject(image_ref(k), &data);
        image.filter(Filter::FlateDecode);
        image.width(w as i32).height(h as i32);
        image.color_space().device_rgb();
        image.bits_per_component(8).interpolate(false);
    }
    let mut next = first_shading + shadings.len() as i32;
    for (k, ((l, t, _, b), stops)) in shadings.iter().enumerate() {
        let function = Ref::new(next);
        next += 1;
        write_stops(&mut pdf, function, stops, &mut next);
        let mut shading = pdf.function_shading(shading_ref(k));
        shading.shading_type(FunctionShadingType::Axial);
        shading.color_space().device_rgb();
        // From the bottom edge (fraction 0) to the top, in the content's logical px.
        shading
            .coords([*l as f32, *b as f32, *l as f32, *t as f32])
            .function(function)
            .extend([true, true]);
    }
    pdf.finish()
}

/// A rectangle: left, top, right, bottom.
type Rect4 = (f64, f64, f64, f64);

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

/// The embedded subsets of the faces a scene's text uses, upright first.
struct Fonts {
    used: Vec<Subset>,
}

impl Fonts {
    fn of(scene: &Scene) -> Self {
        let used: Vec<Subset> = [Font::Upright, Font::Oblique]
            .into_iter()
            .filter_map(|font| Subset::of(scene, font))
            .enumerate()
            .map(|(k, mut subset)| {
                subset.resource = format!("F{k}");
                subset
            })
            .collect();
        Self { used }
    }

    /// The subset of `font`; every glyph shown is in its font's subset.
    fn get(&self, font: Font) -> Option<&Subset> {
        self.used.iter().find(|s| s.font == font)
    }
}

/// The glyphs of one face a scene uses, renumbered for the embedded subset, with their text.
struct Subset {
    /// The face.
    font: Font,
    /// Its resource name in the page (F0, F1).
    resource: String,
    /// Old (font) glyph ids to new ones (the CIDs written in the content stream).
    remapper: subsetter::GlyphRemapper,
    /// Advance of each new glyph id, in thousandths of an em (the PDF's W array).
    widths: Vec<f32>,
    /// The text each old glyph id stands for.
    unicode: BTreeMap<u16, String>,
}

impl Subset {
    /// The subset of `font` for the text of `scene`, or `None` if none of it is in `font`.
    fn of(scene: &Scene, font: Font) -> Option<Self> {
        let runs: Vec<&TextRun> = scene
            .items
            .iter()
            .filter_map(|item| match item {
                Item::Text(run) => Some(run),
                _ => None,
            })
            .collect();
        let glyphs: BTreeSet<u16> = runs
            .iter()
            .flat_map(|r| r.glyphs.iter().filter(|g| g.font == font).map(|g| g.id))
            .collect();
        if glyphs.is_empty() {
            return None;
        }
        let remapper = subsetter::GlyphRemapper::new_from_glyphs_sorted(
            &glyphs.iter().copied().collect::<Vec<_>>(),
        );
        let face = text::face_of(font);
        let scale = 1000.0 / text::units_per_em();
        let widths = remapper
            .remapped_gids()
            .map(|old| {
                let advance = face.glyph_hor_advance(rustybuzz::ttf_parser::GlyphId(old));
                round(f64::from(advance.unwrap_or(0)) * scale, 2) as f32
            })
            .collect();
        let mut unicode = BTreeMap::new();
        for run in runs {
            for ((glyph_font, glyph), text) in glyph_texts(run) {
                if glyph_font == font {
                    unicode.entry(glyph).or_insert(text);
                }
            }
        }
        Some(Self {
            font,
            resource: String::new(),
            remapper,
            widths,
            unicode,
        })
    }

    /// The CID of font glyph `id`.
    fn cid(&self, id: u16) -> u16 {
        self.remapper.get(id).unwrap_or(0)
    }

    /// Six capital letters from a hash of the glyph set, as PDF subset tags are: the same
    /// glyphs give the same tag, so the same scene gives the same bytes.
    fn tag(&self) -> String {
        let mut hash = Sha256::new();
        hash.update(text::postscript_name(self.font));
        for id in self.remapper.remapped_gids() {
            hash.update(id.to_be_bytes());
        }
        hash.finalize()[..6]
            .iter()
            .map(|b| char::from(b'A' + b % 26))
            .collect()
    }

    /// Writes the Type 0 font as `id` and its descendant CID font, descriptor, font file
    /// and ToUnicode map as the next four objects.
    fn write(&self, pdf: &mut Pdf, id: Ref) {
        let (cid_ref, descriptor_ref, file_ref, cmap_ref) = (
            Ref::new(id.get() + 1),
            Ref::new(id.get() + 2),
            Ref::new(id.get() + 3),
            Ref::new(id.get() + 4),
        );
        let face = text::face_of(self.font);
        let name = format!("{}+{}", self.tag(), text::postscript_name(self.font));
        let base = Name(name.as_bytes());
        let system = SystemInfo {
            registry: Str(b"Adobe"),
            ordering: Str(b"Identity"),
            supplement: 0,
        };
        pdf.type0_font(id)
            .base_font(base)
            .encoding_predefined(Name(b"Identity-H"))
            .descendant_font(cid_ref)
            .to_unicode(cmap_ref);
        let mut cid = pdf.cid_font(cid_ref);
        cid.subtype(CidFontType::Type2)
            .base_font(base)
            .system_info(system)
            .font_descriptor(descriptor_ref)
            .cid_to_gid_map_predefined(Name(b"Identity"));
        cid.widths().consecutive(0, self.widths.iter().copied());
        cid.finish();
        let scale = 1000.0 / text::units_per_em();
        let unit = |v: i16| (f64::from(v) * scale).round() as f32;
        let bbox = face.global_bounding_box();
        let weight = face.weight().to_number();
        pdf.font_descriptor(descriptor_ref)
            .name(base)
            .flags(match self.font {
                Font::Upright => FontFlags::SYMBOLIC,
                Font::Oblique => FontFlags::SYMBOLIC | FontFlags::ITALIC,
            })
            .bbox(Rect::new(
                unit(bbox.x_min),
                unit(bbox.y_min),
                unit(bbox.x_max),
                unit(bbox.y_max),
            ))
            .italic_angle(face.italic_angle())
            .ascent(unit(face.ascender()))
            .descent(unit(face.descender()))
            .cap_height(unit(face.capital_height().unwrap_or(face.ascender())))
            .stem_v((10.0 + 0.244 * (f32::from(weight) - 50.0)).round())
            .font_file2(file_ref);
        // The font is compiled in, and a test subsets it to every glyph it has.
        let file = subsetter::subset(text::font_data(self.font), 0, &self.remapper)
            .expect("the shipped font subsets");
        pdf.stream(file_ref, &deflate(&file))
            .filter(Filter::FlateDecode)
            .pair(Name(b"Length1"), file.len() as i32);
        let mut cmap = UnicodeCmap::new(Name(b"Custom"), system);
        for (&glyph, text) in &self.unicode {
            if !text.is_empty() {
                cmap.pair_with_multiple(self.cid(glyph), text.chars());
            }
        }
        pdf.cmap(cmap_ref, &deflate(&cmap.finish()))
            .filter(Filter::FlateDecode);
    }
}

/// The text each glyph of `run` stands for: the character of its cluster that the font
/// maps to it, or else (the first such glyph of a cluster) the cluster's characters that
/// no glyph took; a glyph for which nothing is left stands for no text.
fn glyph_texts(run: &TextRun) -> Vec<((Font, u16), String)> {
    let starts: BTreeSet<usize> = run.glyphs.iter().map(|g| g.cluster as usize).collect();
    let mut out = Vec::new();
    for &start in &starts {
        let end = starts
            .range(start + 1..)
            .next()
            .copied()
            .unwrap_or(run.text.len());
        let Some(cluster) = run.text.get(start..end) else {
            continue;
        };
        let mut left: Vec<char> = cluster.chars().collect();
        let members: Vec<(Font, u16)> = run
            .glyphs
            .iter()
            .filter(|g| g.cluster as usize == start)
            .map(|g| (g.font, g.id))
            .collect();
        let mut texts: Vec<Option<String>> = members
            .iter()
            .map(|&(font, id)| {
                let face = text::face_of(font);
                let i = left
                    .iter()
                    .position(|&c| face.glyph_index(c).map(|g| g.0) == Some(id))?;
                Some(left.remove(i).to_string())
            })
            .collect();
        if let Some(first) = texts.iter_mut().find(|t| t.is_none()) {
            *first = Some(left.drain(..).collect());
        }
        out.extend(
            members
                .into_iter()
                .zip(texts)
                .map(|(id, text)| (id, text.unwrap_or_default())),
        );
    }
    out
}

/// Shows `run` with the text operators at the shaper's positions: one text matrix per
/// stretch of glyphs on a common baseline in one face (a raised mark or a change of face
/// starts a new one), and within it each glyph moved from where the font's advance leaves
/// it to where the shaper put it.
fn show_run(content: &mut Content, run: &TextRun, fonts: &Fonts) {
    content.begin_text();
    let mut current: Option<Font> = None;
    let mut i = 0;
    while i < run.glyphs.len() {
        let first = run.glyphs[i];
        // Every glyph's face has a subset: `Fonts::of` took them from the same scene.
        let Some(font) = fonts.get(first.font) else {
            i += 1;
            continue;
        };
        if current != Some(first.font) {
            content.set_font(Name(font.resource.as_bytes()), 1.0);
            current = Some(first.font);
        }
        let m = run.glyph_transform(&first, 1.0);
        content.set_text_matrix([
            round(m[0], 5) as f32,
            round(m[1], 5) as f32,
            round(m[2], 5) as f32,
            round(m[3], 5) as f32,
            round(m[4], 3) as f32,
            round(m[5], 3) as f32,
        ]);
        let mut shown = content.show_positioned();
        let mut items = shown.items();
        // Pen along the baseline from `first`, em.
        let mut pen = 0.0;
        let mut codes: Vec<u8> = Vec::new();
        while i < run.glyphs.len()
            && run.glyphs[i].offset.1 == first.offset.1
            && run.glyphs[i].font == first.font
        {
            let glyph = run.glyphs[i];
            let target = (glyph.offset.0 - first.offset.0) / run.size;
            let adjust = round((pen - target) * 1000.0, 2);
            // Moves under a twentieth of a thousandth of an em (under 0.001 px at 20 px)
            // wait until they add up to more.
            if adjust.abs() >= 0.05 {
                if !codes.is_empty() {
                    items.show(Str(&codes));
                    codes.clear();
                }
                items.adjust(adjust as f32);
                pen -= f64::from(adjust as f32) / 1000.0;
            }
            let cid = font.cid(glyph.id);
            codes.extend(cid.to_be_bytes());
            pen += f64::from(font.widths[usize::from(cid)]) / 1000.0;
            i += 1;
        }
        if !codes.is_empty() {
            items.show(Str(&codes));
        }
        items.finish();
        shown.finish();
    }
    content.end_text();
}

/// `v` to `digits` decimals.
fn round(v: f64, digits: i32) -> f64 {
    let scale = 10f64.powi(digits);
    (v * scale).round() / scale
}

/// zlib-wrapped deflate, as PDF's FlateDecode reads.
fn deflate(data: &[u8]) -> Vec<u8> {
    miniz_oxide::deflate::compress_to_vec_zlib(data, 9)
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
    use crate::draw::text::{Align, Baseline};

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
