//! One run of text shaped in one of the shipped fonts, in font units, with the work kept
//! per thread.
//!
//! rustybuzz's `shape` builds a shape plan on every call, which is about two thirds of
//! what a short label costs, and an animation shapes its caption five times per frame: to
//! fit it, to size its box, to bound the frame's changed extent (twice) and to draw it. So
//! each thread keeps the plans it has built (one per font, direction and script) and the
//! last few runs it has shaped. A run is kept in font units, which do not depend on the em
//! size, so what [`super::text::shape`] computes from it is the same, bit for bit, as
//! from a fresh shaping.

use std::cell::RefCell;
use std::rc::Rc;

use rustybuzz::{Direction, Face, GlyphBuffer, Script, ShapePlan, UnicodeBuffer, script};

use super::scene::Font;

/// One glyph of a shaped run, font units (y up), as rustybuzz places it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Glyph {
    /// The glyph in its font.
    pub id: u16,
    /// The byte offset in the run of the character it comes from.
    pub cluster: u32,
    /// How far the pen moves after it.
    pub(crate) x_advance: i32,
    /// Its offset from the pen.
    pub(crate) x_offset: i32,
    pub(crate) y_offset: i32,
}

/// How many shaped runs each thread keeps (a frame's caption, a figure's tick labels).
const KEPT_RUNS: usize = 64;

/// A plan's key: what rustybuzz's `shape` builds a plan from (the language is never set).
type PlanKey = (Font, Direction, Option<Script>);

#[derive(Default)]
struct Kept {
    plans: Vec<(PlanKey, Rc<ShapePlan>)>,
    /// Oldest first; a run found again moves to the end.
    runs: Vec<(Font, String, Rc<[Glyph]>)>,
}

thread_local! {
    static KEPT: RefCell<Kept> = RefCell::default();
}

/// `text` shaped in `font`, whose face is `face`, with no features, as `rustybuzz::shape`
/// shapes it (what is kept is kept under `font`: pass each font its one face).
pub(crate) fn shape_run(font: Font, face: &Face<'_>, text: &str) -> Rc<[Glyph]> {
    KEPT.with(|kept| {
        let mut kept = kept.borrow_mut();
        if let Some(k) = kept
            .runs
            .iter()
            .position(|(f, t, _)| *f == font && t == text)
        {
            let run = kept.runs.remove(k);
            let glyphs = Rc::clone(&run.2);
            kept.runs.push(run);
            return glyphs;
        }
        let glyphs = shape_afresh(&mut kept.plans, font, face, text);
        if kept.runs.len() == KEPT_RUNS {
            kept.runs.remove(0);
        }
        kept.runs.push((font, text.to_owned(), Rc::clone(&glyphs)));
        glyphs
    })
}

/// Shapes `text` with a kept plan, building it when this thread has none for its key.
fn shape_afresh(
    plans: &mut Vec<(PlanKey, Rc<ShapePlan>)>,
    font: Font,
    face: &Face<'_>,
    text: &str,
) -> Rc<[Glyph]> {
    let mut buffer = UnicodeBuffer::new();
    buffer.push_str(text);
    // What `rustybuzz::shape` does first: the script of the first character that has one
    // (none for digits and signs alone), and the direction from it.
    buffer.guess_segment_properties();
    let script = Some(buffer.script()).filter(|s| *s != script::UNKNOWN);
    let key = (font, buffer.direction(), script);
    let plan = match plans.iter().find(|(k, _)| *k == key) {
        Some((_, plan)) => Rc::clone(plan),
        None => {
            let plan = Rc::new(ShapePlan::new(face, key.1, key.2, None, &[]));
            plans.push((key, Rc::clone(&plan)));
            plan
        }
    };
    glyphs(&rustybuzz::shape_with_plan(face, &plan, buffer)).collect()
}

/// The glyphs rustybuzz placed, as kept.
fn glyphs(output: &GlyphBuffer) -> impl Iterator<Item = Glyph> + '_ {
    output
        .glyph_infos()
        .iter()
        .zip(output.glyph_positions())
        .map(|(info, position)| Glyph {
            id: info.glyph_id as u16,
            cluster: info.cluster,
            x_advance: position.x_advance,
            x_offset: position.x_offset,
            y_offset: position.y_offset,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped faces, read here (the module itself is handed them).
    fn face_of(font: Font) -> &'static Face<'static> {
        static FACES: std::sync::OnceLock<[Face<'static>; 2]> = std::sync::OnceLock::new();
        &FACES.get_or_init(|| {
            [
                include_bytes!("../../assets/DejaVuSans.ttf").as_slice(),
                include_bytes!("../../assets/DejaVuSans-Oblique.ttf").as_slice(),
            ]
            .map(|data| Face::from_slice(data, 0).unwrap())
        })[font as usize]
    }

    fn shape_run(font: Font, text: &str) -> Rc<[Glyph]> {
        super::shape_run(font, face_of(font), text)
    }

    /// What rustybuzz's own `shape` gives, without anything kept.
    fn reference(font: Font, text: &str) -> Vec<Glyph> {
        let mut buffer = UnicodeBuffer::new();
        buffer.push_str(text);
        glyphs(&rustybuzz::shape(face_of(font), &[], buffer)).collect()
    }

    #[test]
    fn kept_plans_and_runs_shape_as_rustybuzz_does() {
        // Latin, Greek, digits and signs alone (no script), a combining mark, kerning,
        // subscripts, an empty run; each twice, so the second comes from what was kept.
        let texts = [
            "t = 1.23 s",
            "θ\u{307} (rad/s)",
            "θ",
            "0.5",
            "−1 000",
            "AVATAR",
            "τ₁ = 4.0 N·m",
            "",
            "friction B = 0.2",
            "ω",
        ];
        for _ in 0..2 {
            for font in [Font::Upright, Font::Oblique] {
                for text in texts {
                    assert_eq!(
                        &*shape_run(font, text),
                        &reference(font, text)[..],
                        "{text:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn old_runs_make_way_for_new_ones() {
        for k in 0..3 * KEPT_RUNS {
            let text = format!("t = {k} s");
            assert_eq!(
                &*shape_run(Font::Upright, &text),
                &reference(Font::Upright, &text)[..]
            );
        }
        KEPT.with(|kept| {
            let kept = kept.borrow();
            assert_eq!(kept.runs.len(), KEPT_RUNS);
            // The newest is kept, the oldest gone.
            assert_eq!(
                kept.runs.last().unwrap().1,
                format!("t = {} s", 3 * KEPT_RUNS - 1)
            );
            assert!(kept.runs.iter().all(|(_, t, _)| t != "t = 0 s"));
        });
    }
}
