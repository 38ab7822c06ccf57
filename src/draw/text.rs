//! Text set in the shipped DejaVu Sans: shaped by rustybuzz (kerning, mark placement such as
//! the combining dot of θ̇) at sub-pixel positions, measured with the same numbers that
//! place it, and drawn as glyph outlines, so PNG, SVG and PDF show the same letters in the
//! same places and layout measures exactly what is drawn.

use std::sync::OnceLock;

use rustybuzz::ttf_parser::{GlyphId, OutlineBuilder};

use super::scene::{Color, Path, PlacedGlyph, TextRun};

/// The font every text is set in, compiled into the binary (no system fonts).
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The shipped font, parsed once.
pub fn face() -> &'static rustybuzz::Face<'static> {
    static FACE: OnceLock<rustybuzz::Face<'static>> = OnceLock::new();
    // The font is compiled in and parses (every test draws text with it).
    FACE.get_or_init(|| rustybuzz::Face::from_slice(FONT, 0).expect("the shipped font parses"))
}

/// The shipped font file (TrueType), for embedding.
pub fn font_data() -> &'static [u8] {
    FONT
}

/// Font units per em of the shipped font.
pub fn units_per_em() -> f64 {
    f64::from(face().units_per_em())
}

/// Where text sits around its anchor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    Start,
    Centre,
    End,
}

/// Vertical placement of a line around its anchor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Baseline {
    /// The anchor is at the top of the line box (the font's ascender).
    Top,
    /// The anchor is halfway up the line box.
    Middle,
    /// The anchor is on the baseline.
    Alphabetic,
    /// The anchor is at the bottom of the line box (the font's descender).
    Bottom,
}

/// A line of text shaped at an em size: glyphs relative to the start of its baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct Shaped {
    /// The text shaped.
    pub text: String,
    pub glyphs: Vec<PlacedGlyph>,
    /// Advance width, px.
    pub width: f64,
    /// Em size, px.
    pub size: f64,
}

/// Ascender above and descender below the baseline of text at em `size`, px (both ≥ 0).
pub fn line_metrics(size: f64) -> (f64, f64) {
    let face = face();
    let scale = size / units_per_em();
    (
        f64::from(face.ascender()) * scale,
        -f64::from(face.descender()) * scale,
    )
}

/// The height of a line box at em `size`: ascender plus descender, px.
pub fn line_height(size: f64) -> f64 {
    let (ascent, descent) = line_metrics(size);
    ascent + descent
}

/// Shapes `text` at em `size` px.
pub fn shape(text: &str, size: f64) -> Shaped {
    let face = face();
    let mut buffer = rustybuzz::UnicodeBuffer::new();
    buffer.push_str(text);
    let output = rustybuzz::shape(face, &[], buffer);
    let scale = size / units_per_em();
    let mut pen = 0.0;
    let mut glyphs = Vec::with_capacity(output.len());
    for (info, position) in output.glyph_infos().iter().zip(output.glyph_positions()) {
        glyphs.push(PlacedGlyph {
            id: info.glyph_id as u16,
            offset: (
                pen + f64::from(position.x_offset) * scale,
                -f64::from(position.y_offset) * scale,
            ),
            cluster: info.cluster,
        });
        pen += f64::from(position.x_advance) * scale;
    }
    Shaped {
        text: text.to_string(),
        glyphs,
        width: pen,
        size,
    }
}

/// Width and line-box height of `text` at em `size`, px.
pub fn measure(text: &str, size: f64) -> (f64, f64) {
    (shape(text, size).width, line_height(size))
}

impl Shaped {
    /// A run placed so that `anchor` (px) is at the `align` end and `baseline` of the line,
    /// turned `quarter_turns` counter-clockwise about the anchor.
    pub fn place(
        self,
        anchor: (f64, f64),
        align: Align,
        baseline: Baseline,
        quarter_turns: u8,
        color: Color,
    ) -> TextRun {
        let (ascent, descent) = line_metrics(self.size);
        // Offsets of the baseline origin from the anchor, along the line and down.
        let along = match align {
            Align::Start => 0.0,
            Align::Centre => -0.5 * self.width,
            Align::End => -self.width,
        };
        let down = match baseline {
            Baseline::Top => ascent,
            Baseline::Middle => 0.5 * (ascent - descent),
            Baseline::Alphabetic => 0.0,
            Baseline::Bottom => -descent,
        };
        let (cos, sin): (f64, f64) = match quarter_turns % 4 {
            0 => (1.0, 0.0),
            1 => (0.0, -1.0),
            2 => (-1.0, 0.0),
            _ => (0.0, 1.0),
        };
        let origin = (
            anchor.0 + cos * along - sin * down,
            anchor.1 + sin * along + cos * down,
        );
        TextRun {
            text: self.text,
            glyphs: self.glyphs,
            origin,
            size: self.size,
            quarter_turns,
            color,
        }
    }
}

/// A glyph's outline in font units (y up), or `None` for a glyph without one (a space).
pub fn outline(id: u16) -> Option<&'static Path> {
    static OUTLINES: OnceLock<Vec<OnceLock<Option<Path>>>> = OnceLock::new();
    let table = OUTLINES.get_or_init(|| {
        (0..face().number_of_glyphs())
            .map(|_| OnceLock::new())
            .collect()
    });
    table
        .get(usize::from(id))?
        .get_or_init(|| {
            let mut builder = Outline(Path::new());
            face().outline_glyph(GlyphId(id), &mut builder)?;
            Some(builder.0).filter(|p| !p.is_empty())
        })
        .as_ref()
}

struct Outline(Path);

impl OutlineBuilder for Outline {
    fn move_to(&mut self, x: f32, y: f32) {
        self.0.move_to((f64::from(x), f64::from(y)));
    }
    fn line_to(&mut self, x: f32, y: f32) {
        self.0.line_to((f64::from(x), f64::from(y)));
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        self.0
            .quad_to((f64::from(x1), f64::from(y1)), (f64::from(x), f64::from(y)));
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        self.0.cubic_to(
            (f64::from(x1), f64::from(y1)),
            (f64::from(x2), f64::from(y2)),
            (f64::from(x), f64::from(y)),
        );
    }
    fn close(&mut self) {
        self.0.close();
    }
}

/// The em size at which `text` fits in `width` px: `size`, or smaller down to 60 % of it;
/// `None` when it does not fit even then.
pub fn fitting_size(text: &str, size: f64, width: f64) -> Option<f64> {
    let natural = shape(text, size).width;
    if natural <= width {
        return Some(size);
    }
    let smaller = size * width / natural;
    (smaller >= 0.6 * size).then_some(smaller)
}

/// Whether the font has a glyph for every character of `text`.
pub fn covers(text: &str) -> bool {
    text.chars().all(|c| face().glyph_index(c).is_some())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kerning_moves_glyphs_off_their_plain_advances() {
        // "AV" is a kerned pair in DejaVu Sans: shaped, V starts left of A's advance.
        let kerned = shape("AV", 100.0);
        let face = face();
        let a = face.glyph_index('A').unwrap();
        let plain = f64::from(face.glyph_hor_advance(a).unwrap()) * 100.0 / units_per_em();
        assert!(
            kerned.glyphs[1].offset.0 < plain - 1.0,
            "{:?} vs {plain}",
            kerned.glyphs
        );
    }

    #[test]
    fn positions_are_not_rounded_to_pixels() {
        let shaped = shape("1.0", 13.9);
        assert!(
            shaped
                .glyphs
                .iter()
                .any(|g| (g.offset.0 - g.offset.0.round()).abs() > 0.01)
        );
    }

    #[test]
    fn the_combining_dot_sits_over_theta() {
        let shaped = shape("θ\u{307}", 100.0);
        assert_eq!(shaped.glyphs.len(), 2);
        let theta_advance = shaped.width;
        let dot = shaped.glyphs[1];
        // The mark takes no room and is drawn over the base letter, raised above it.
        assert!(
            dot.offset.0 < theta_advance && dot.offset.1 < -1.0,
            "{dot:?}"
        );
        assert!(covers("θ\u{307}"));
    }
}
