//! The note naming an arm figure's faint arms (other runs, the controllers' target pose):
//! measured, placed in the corner of the plot where the poses put least ink, and drawn.

use super::super::canvas::Canvas;
use super::super::legend::Ink;
use super::super::scene::{Color, Path, Point, Stroke};
use super::super::style::{self, Theme};
use super::super::text::{self, Align, Baseline};
use super::{
    ArmLayout, ArmPose, caption_box, caption_size, draw_pose, ghost_stroke, target_stroke,
};
use crate::geometry::Rect;

/// The note naming the faint arms, measured: `faint:`, then a sample of each one's line
/// style and its name.
pub(crate) struct GhostNote {
    names: Vec<String>,
    /// Each name's line style.
    strokes: Vec<Stroke>,
    widths: Vec<f64>,
    lead: &'static str,
    lead_width: f64,
    space: f64,
    sample: f64,
    /// Its size, logical px.
    pub(crate) width: f64,
    pub(crate) height: f64,
}

impl GhostNote {
    /// The note of runs `ghosts`, then of the controllers' target pose when `target`.
    pub(crate) fn new(ghosts: &[String], target: bool, theme: &Theme) -> Self {
        let sample = 2.0 * theme.font;
        let mut strokes: Vec<Stroke> = (0..ghosts.len()).map(|k| ghost_stroke(k, theme)).collect();
        let mut entries: Vec<String> = ghosts.iter().map(|name| text::literal(name)).collect();
        if target {
            strokes.push(target_stroke(theme));
            entries.push("target".into());
        }
        let count = entries.len();
        let names: Vec<String> = entries
            .into_iter()
            .enumerate()
            .map(|(k, name)| {
                if k + 1 < count {
                    format!("{name},")
                } else {
                    name
                }
            })
            .collect();
        let lead = "faint:";
        let space = text::measure(" ", theme.font).0.max(0.3 * theme.font);
        let widths: Vec<f64> = names
            .iter()
            .map(|n| text::measure(n, theme.font).0)
            .collect();
        let (lead_width, height) = text::measure(lead, theme.font);
        let width = lead_width + widths.iter().map(|w| 2.0 * space + sample + w).sum::<f64>();
        Self {
            names,
            strokes,
            widths,
            lead,
            lead_width,
            space,
            sample,
            width,
            height,
        }
    }
}

/// Draws the note naming `ghosts` (then the target pose when `target`) in the corner of
/// `layout`'s plot where `poses` put the least ink.
pub(super) fn draw_note(
    canvas: &Canvas,
    layout: &ArmLayout,
    ghosts: &[String],
    target: bool,
    poses: &[ArmPose<'_>],
) {
    let theme = &layout.theme;
    let note = GhostNote::new(ghosts, target, theme);
    let anchor = anchor(layout, &note, poses);
    let GhostNote {
        names,
        strokes,
        widths,
        lead,
        lead_width,
        space,
        sample,
        width,
        height,
    } = note;
    let left = anchor.0 - width;
    // On a light box so that grid lines do not cut through it.
    canvas.fill(
        Path::rect(
            left - 0.3 * theme.gap,
            anchor.1 - height,
            anchor.0 + 0.3 * theme.gap,
            anchor.1,
        ),
        Color::from(style::BACKGROUND).alpha(0.85),
    );
    let ink: Color = style::GHOST_TEXT.into();
    let middle = anchor.1 - 0.5 * height;
    canvas.text(
        lead,
        (left, anchor.1),
        theme.font,
        ink,
        (Align::Start, Baseline::Bottom),
        0,
    );
    let mut x = left + lead_width;
    for ((name, w), stroke) in names.iter().zip(&widths).zip(strokes) {
        x += space;
        canvas.stroke(
            Path::polyline([(x, middle), (x + sample, middle)]),
            style::GHOST.into(),
            stroke,
        );
        x += sample + space;
        canvas.text(
            name,
            (x, anchor.1),
            theme.font,
            ink,
            (Align::Start, Baseline::Bottom),
            0,
        );
        x += w;
    }
}

/// The note's bottom-right corner: the first of the corners tried (bottom right, bottom
/// left, top right) with the least ink of `poses` under it, never on a caption's box.
fn anchor(layout: &ArmLayout, note: &GhostNote, poses: &[ArmPose<'_>]) -> Point {
    let theme = &layout.theme;
    let (width, height) = (note.width, note.height);
    let (left, top, right, bottom) = layout.frame.plot.sides();
    // The note's bottom-right corner in each of the corners tried, in turn.
    let corners = [
        (right - theme.gap, bottom - theme.gap),
        (left + theme.gap + width, bottom - theme.gap),
        (right - theme.gap, top + theme.gap + height),
    ];
    let mut ink = Ink::new(layout.frame.plot, theme);
    for pose in poses {
        let probe = Canvas::sized(layout.size, *theme);
        draw_pose(&probe, layout, pose);
        ink.add(&probe.take().items, true);
    }
    // The caption's box (text is no ink to legends): a corner on it is never taken.
    let captions: Vec<Rect> = poses
        .iter()
        .filter_map(|pose| {
            let size = caption_size(layout, pose.caption)?;
            Some(caption_box(layout, pose.caption, size))
        })
        .collect();
    let overlaps = |(x, y): Point| {
        captions.iter().any(|c| {
            x - width - theme.gap < c.right
                && x + theme.gap > c.left
                && y - height - theme.gap < c.bottom
                && y + theme.gap > c.top
        })
    };
    corners
        .into_iter()
        .filter(|&corner| !overlaps(corner))
        .min_by_key(|&(x, y)| {
            // With a clearance of a dot and a gap around the note: ink that only
            // touches it counts.
            let clear = theme.dot + theme.gap;
            ink.count(Rect::new(
                x - width - clear,
                y - height - clear,
                x + clear,
                y + clear,
            ))
            .0
        })
        .unwrap_or(corners[0])
}
