//! Text set in the shipped DejaVu Sans: shaped by rustybuzz (kerning, mark placement such as
//! the combining dot of θ̇) at sub-pixel positions, measured with the same numbers that
//! place it, and drawn as glyph outlines, so PNG, SVG and PDF show the same letters in the
//! same places and layout measures exactly what is drawn.
//!
//! armsim's own labels mark math symbols as matplotlib's mathtext does: `$θ$ (rad)` sets θ
//! in DejaVu Sans Oblique and the rest upright (see [`spans`]). Text a user wrote (titles,
//! run labels) goes through [`literal`] first, so a `$` of theirs stays a dollar sign.

use std::sync::OnceLock;

use rustybuzz::ttf_parser::{GlyphId, OutlineBuilder};

pub use super::scene::Font;
use super::scene::{Color, Path, PlacedGlyph, TextRun};
use super::shaping;

/// The fonts text is set in, compiled into the binary (no system fonts): DejaVu Sans and
/// DejaVu Sans Oblique, the faces matplotlib's default mathtext font set uses.
static UPRIGHT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static OBLIQUE: &[u8] = include_bytes!("../../assets/DejaVuSans-Oblique.ttf");

/// The shipped upright font, parsed once (its metrics are the line metrics of all text).
pub fn face() -> &'static rustybuzz::Face<'static> {
    face_of(Font::Upright)
}

/// A shipped font, parsed once.
pub(crate) fn face_of(font: Font) -> &'static rustybuzz::Face<'static> {
    static FACES: [OnceLock<rustybuzz::Face<'static>>; 2] = [OnceLock::new(), OnceLock::new()];
    // The fonts are compiled in and parse (every test draws text with them).
    FACES[font as usize].get_or_init(|| {
        rustybuzz::Face::from_slice(font_data(font), 0).expect("the shipped fonts parse")
    })
}

/// A shipped font file (TrueType), for embedding.
pub(crate) fn font_data(font: Font) -> &'static [u8] {
    match font {
        Font::Upright => UPRIGHT,
        Font::Oblique => OBLIQUE,
    }
}

/// The PostScript name of a shipped font, as a PDF names it.
pub(crate) fn postscript_name(font: Font) -> &'static str {
    match font {
        Font::Upright => "DejaVuSans",
        Font::Oblique => "DejaVuSans-Oblique",
    }
}

/// Font units per em of the shipped fonts (both 2048).
pub(crate) fn units_per_em() -> f64 {
    f64::from(face().units_per_em())
}

/// The runs of `markup`, each with its font, markup removed.
///
/// The markup of armsim's own labels: a pair of `$` marks what lies between as math
/// symbols, set oblique (`$θ$ (rad)`, `$θ̇$₀`, `$T$ = 2.1 s`); everything else, digits, units
/// and words, is upright. `\$` is a dollar sign and `\\` a backslash; a `$` without a
/// partner after it is a dollar sign too. User text goes through [`literal`] before it is
/// put into a label, so it is all upright and all kept.
pub fn spans(markup: &str) -> Vec<(Font, String)> {
    // Characters, with `None` for an unescaped `$`.
    let mut tokens: Vec<Option<char>> = Vec::with_capacity(markup.len());
    let mut chars = markup.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if matches!(chars.peek(), Some('$' | '\\')) => tokens.push(chars.next()),
            '$' => tokens.push(None),
            c => tokens.push(Some(c)),
        }
    }
    let dollars = tokens.iter().filter(|t| t.is_none()).count();
    let mut seen = 0;
    let mut font = Font::Upright;
    let mut out: Vec<(Font, String)> = Vec::new();
    for token in tokens {
        let c = match token {
            Some(c) => c,
            None => {
                seen += 1;
                // The last `$` of an odd count has no partner: a dollar sign.
                if dollars % 2 == 1 && seen == dollars {
                    '$'
                } else {
                    font = match font {
                        Font::Upright => Font::Oblique,
                        Font::Oblique => Font::Upright,
                    };
                    continue;
                }
            }
        };
        match out.last_mut() {
            Some((f, text)) if *f == font => text.push(c),
            _ => out.push((font, c.to_string())),
        }
    }
    out
}

/// `text` as markup that [`spans`] reads back as exactly `text`, upright: for text a user
/// wrote (titles, run labels, file names), so none of it is taken for markup.
pub fn literal(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if matches!(c, '$' | '\\') {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// `markup` without its markup: the text a reader sees.
pub fn plain(markup: &str) -> String {
    spans(markup).into_iter().map(|(_, text)| text).collect()
}

/// `symbol` as markup of a math symbol: its letters (and the combining dots over them)
/// oblique, its subscript and superscript digits and primes upright, as mathtext sets
/// `$\dot\theta_0$` or `$\tau_1$`: "τ₁" → "$τ$₁".
pub fn math(symbol: &str) -> String {
    let upright = |c: char| matches!(c, '₀'..='₉' | '⁰'..='⁹' | '¹' | '²' | '³' | '\'' | '′' | '″' | '⁻' | '₋');
    let mut out = String::with_capacity(symbol.len() + 4);
    let mut italic = false;
    for c in symbol.chars() {
        if upright(c) == italic {
            out.push('$');
            italic = !italic;
        }
        if matches!(c, '$' | '\\') {
            out.push('\\');
        }
        out.push(c);
    }
    if italic {
        out.push('$');
    }
    out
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
pub(crate) fn line_metrics(size: f64) -> (f64, f64) {
    let face = face();
    let scale = size / units_per_em();
    (
        f64::from(face.ascender()) * scale,
        -f64::from(face.descender()) * scale,
    )
}

/// The height of a line box at em `size`: ascender plus descender, px.
pub(crate) fn line_height(size: f64) -> f64 {
    let (ascent, descent) = line_metrics(size);
    ascent + descent
}

/// Shapes `markup` (see [`spans`]) at em `size` px: each run in its font, one after the
/// other on the baseline ([`shaping`] keeps the runs a thread shaped lately).
pub fn shape(markup: &str, size: f64) -> Shaped {
    let scale = size / units_per_em();
    let mut pen = 0.0;
    let mut text = String::new();
    let mut glyphs = Vec::new();
    for (font, span) in spans(markup) {
        let start = text.len() as u32;
        for glyph in shaping::shape_run(font, face_of(font), &span).iter() {
            glyphs.push(PlacedGlyph {
                id: glyph.id,
                font,
                offset: (
                    pen + f64::from(glyph.x_offset) * scale,
                    -f64::from(glyph.y_offset) * scale,
                ),
                cluster: start + glyph.cluster,
            });
            pen += f64::from(glyph.x_advance) * scale;
        }
        text.push_str(&span);
    }
    Shaped {
        text,
        glyphs,
        width: pen,
        size,
    }
}

/// Width and line-box height of `markup` at em `size`, px.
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
pub fn outline(font: Font, id: u16) -> Option<&'static Path> {
    static OUTLINES: [OnceLock<Vec<OnceLock<Option<Path>>>>; 2] =
        [OnceLock::new(), OnceLock::new()];
    let table = OUTLINES[font as usize].get_or_init(|| {
        (0..face_of(font).number_of_glyphs())
            .map(|_| OnceLock::new())
            .collect()
    });
    table
        .get(usize::from(id))?
        .get_or_init(|| {
            let mut builder = Outline(Path::new());
            face_of(font).outline_glyph(GlyphId(id), &mut builder)?;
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

/// The em size at which `text` (markup) fits in `width` px: `size`, or smaller down to 60 % of it;
/// `None` when it does not fit even then.
pub(crate) fn fitting_size(text: &str, size: f64, width: f64) -> Option<f64> {
    let natural = shape(text, size).width;
    if natural <= width {
        return Some(size);
    }
    let smaller = size * width / natural;
    (smaller >= 0.6 * size).then_some(smaller)
}

/// Whether the fonts have a glyph for every character of `markup`, each in its run's font.
pub fn covers(markup: &str) -> bool {
    spans(markup).iter().all(|(font, text)| {
        text.chars()
            .all(|c| face_of(*font).glyph_index(c).is_some())
    })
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
        assert!(covers("$θ\u{307}$"));
    }

    #[test]
    fn dollars_mark_math_and_the_rest_is_upright() {
        assert_eq!(
            spans("$θ$ (rad)"),
            vec![
                (Font::Oblique, "θ".to_string()),
                (Font::Upright, " (rad)".to_string())
            ]
        );
        assert_eq!(
            spans("steady rotation, $T$ = 2.1 s"),
            vec![
                (Font::Upright, "steady rotation, ".to_string()),
                (Font::Oblique, "T".to_string()),
                (Font::Upright, " = 2.1 s".to_string())
            ]
        );
        assert_eq!(plain("$θ\u{307}$₀ = 0"), "θ\u{307}₀ = 0");
        assert!(spans("").is_empty());
    }

    #[test]
    fn user_text_stays_literal_and_upright() {
        for user in [
            "costs $5 and $6",
            "$x$",
            "a \\ b \\$ c",
            "$",
            "\\",
            "θ ends in \\",
        ] {
            let markup = literal(user);
            assert_eq!(spans(&markup), vec![(Font::Upright, user.to_string())]);
            // Put into a label beside math, it stays itself.
            let label = format!("$θ$ ({markup})");
            assert_eq!(plain(&label), format!("θ ({user})"));
            assert_eq!(spans(&label)[0], (Font::Oblique, "θ".to_string()));
            assert!(spans(&label)[1..].iter().all(|(f, _)| *f == Font::Upright));
        }
        assert_eq!(math("τ₁"), "$τ$₁");
        assert_eq!(math("θ\u{307}"), "$θ\u{307}$");
        assert_eq!(math("θ'"), "$θ$'");
        assert_eq!(math("₀"), "₀");
        assert_eq!(plain(&math("a$b")), "a$b");
        // A lone `$` in armsim's own text is a dollar sign, not the start of math.
        assert_eq!(spans("5 $"), vec![(Font::Upright, "5 $".to_string())]);
    }

    #[test]
    fn math_is_shaped_in_the_oblique_face_and_measured_as_drawn() {
        let shaped = shape("$θ$ (rad)", 100.0);
        assert_eq!(shaped.text, "θ (rad)");
        assert_eq!(shaped.glyphs[0].font, Font::Oblique);
        assert!(shaped.glyphs[1..].iter().all(|g| g.font == Font::Upright));
        // Clusters index the plain text.
        assert_eq!(shaped.glyphs[1].cluster as usize, "θ".len());
        let upright = shape("θ (rad)", 100.0);
        let theta = |s: &Shaped| s.glyphs[1].offset.0;
        let oblique_theta = f64::from(
            face_of(Font::Oblique)
                .glyph_hor_advance(GlyphId(shaped.glyphs[0].id))
                .unwrap(),
        ) * 100.0
            / units_per_em();
        assert!((theta(&shaped) - oblique_theta).abs() < 1e-9);
        assert!(theta(&upright) > 0.0);
        assert_eq!(measure("$θ$ (rad)", 100.0).0, shaped.width);
    }
}
