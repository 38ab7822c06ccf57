//! The fonts of a PDF page: each face a scene's text uses embedded as a subset (a
//! CID-keyed TrueType font under a Type 0 font with Identity-H encoding and a ToUnicode
//! map), and runs of glyphs shown with the text operators at the shaper's positions.

use std::collections::{BTreeMap, BTreeSet};

use pdf_writer::types::{CidFontType, FontFlags, SystemInfo, UnicodeCmap};
use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref, Str};
use sha2::{Digest, Sha256};

use crate::draw::scene::{Font, Item, Scene, TextRun};
use crate::draw::text;

/// The embedded subsets of the faces a scene's text uses, upright first.
pub(super) struct Fonts {
    pub(super) used: Vec<Subset>,
}

impl Fonts {
    /// The subsets of the faces `scene`'s text uses, named F0, F1 in that order.
    pub(super) fn of(scene: &Scene) -> Self {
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
pub(super) struct Subset {
    /// The face.
    font: Font,
    /// Its resource name in the page (F0, F1).
    pub(super) resource: String,
    /// Old (font) glyph ids to new ones (the CIDs written in the content stream).
    remapper: subsetter::GlyphRemapper,
    /// Advance of each new glyph id, in thousandths of an em (the PDF's W array).
    widths: Vec<f32>,
    /// The text each old glyph id stands for.
    unicode: BTreeMap<u16, String>,
}

impl Subset {
    /// The subset of `font` for the text of `scene`, or `None` if none of it is in `font`.
    pub(super) fn of(scene: &Scene, font: Font) -> Option<Self> {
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
    pub(super) fn tag(&self) -> String {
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
    pub(super) fn write(&self, pdf: &mut Pdf, id: Ref) {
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
pub(super) fn glyph_texts(run: &TextRun) -> Vec<((Font, u16), String)> {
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
pub(super) fn show_run(content: &mut Content, run: &TextRun, fonts: &Fonts) {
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
pub(super) fn round(v: f64, digits: i32) -> f64 {
    let scale = 10f64.powi(digits);
    (v * scale).round() / scale
}

/// zlib-wrapped deflate, as PDF's FlateDecode reads.
pub(super) fn deflate(data: &[u8]) -> Vec<u8> {
    miniz_oxide::deflate::compress_to_vec_zlib(data, 9)
}
