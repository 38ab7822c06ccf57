//! A stroboscopic still: the arm at many instants on one set of axes, as a multiple
//! exposure. Older poses are drawn lighter (or coloured by their time on viridis, with a
//! colour bar in s), thin, under the newer; the tip's path is a thin line (0.6 pt) under them; the
//! last pose and the base are drawn at a frame's full weight, on top. Other runs' poses are
//! grey and dashed in their runs' line styles behind, named by the frame's note. Positions
//! go through the same [`ArmLayout`] and rasterizer as frames: a pose sits where a frame of
//! that instant would draw the arm.

use super::DrawError;
use super::arm::{self, ArmLayout, ArmPose};
use super::canvas::Canvas;
use super::colourbar::{ColourBar, viridis};
use super::scene::{Color, Path, Point, Stroke};
use super::style::{self, Theme};
use super::text;
use crate::geometry::Rect;
use crate::scenario::Shading;

/// Base and masses of one arm at one instant, m.
pub(crate) type Pose = Vec<(f64, f64)>;

/// One run's poses at the instants and its last mass's path over the window, m.
pub(crate) type Exposure = (Vec<Pose>, Vec<(f64, f64)>);

/// What a strobe shows, sampled.
pub struct StrobePicture<'a> {
    /// The instants drawn, s, increasing.
    pub times: &'a [f64],
    /// The stretch of time the colours span and the tip path covers, s.
    pub window: (f64, f64),
    /// The scenario's arm at each instant.
    pub poses: &'a [Pose],
    /// Its last mass over the window, m, oldest first.
    pub path: &'a [(f64, f64)],
    /// Each other run (`compare`, `variants`): its poses at the instants and its tip path.
    pub ghosts: &'a [Exposure],
    pub shading: Shading,
    /// Top-left note, for example `21 poses, t = 0–2 s every 0.1 s` (empty for none).
    pub caption: &'a str,
}

/// Where a strobe's axes and colour bar go.
pub struct StrobeLayout {
    pub arm: ArmLayout,
    /// The colour bar of `color = "time"` and its left edge, px; `None` without one or
    /// when it did not fit.
    bar: Option<(ColourBar, f64)>,
    /// A colour bar was wanted and left out.
    bar_left_out: bool,
}

/// Titles of the time colour bar, longest first.
fn bar_titles() -> Vec<String> {
    vec!["time $t$ (s)".into(), "$t$ (s)".into(), "s".into()]
}

/// Every finite point of `picture`, m: the poses, the tip path, the other runs'.
fn points<'a>(picture: &'a StrobePicture<'_>) -> impl Iterator<Item = (f64, f64)> + 'a {
    picture
        .poses
        .iter()
        .flatten()
        .chain(picture.path)
        .chain(
            picture
                .ghosts
                .iter()
                .flat_map(|(poses, path)| poses.iter().flatten().chain(path)),
        )
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
}

/// The view holding every point of `picture` with a margin of 6 % of its larger span,
/// ((x low, x high), (y low, y high)), m.
fn view_bounds(picture: &StrobePicture<'_>) -> ((f64, f64), (f64, f64)) {
    let mut bounds = ((0.0f64, 0.0f64), (0.0f64, 0.0f64));
    for (x, y) in points(picture) {
        bounds.0 = (bounds.0.0.min(x), bounds.0.1.max(x));
        bounds.1 = (bounds.1.0.min(y), bounds.1.1.max(y));
    }
    let span = (bounds.0.1 - bounds.0.0)
        .max(bounds.1.1 - bounds.1.0)
        .max(f64::MIN_POSITIVE);
    let margin = 0.06 * span;
    (
        (bounds.0.0 - margin, bounds.0.1 + margin),
        (bounds.1.0 - margin, bounds.1.1 + margin),
    )
}

/// Where ink lies, m: the paths, and each link at tenths of its length.
fn ink_points(picture: &StrobePicture<'_>) -> Vec<(f64, f64)> {
    picture
        .poses
        .iter()
        .chain(picture.ghosts.iter().flat_map(|(poses, _)| poses))
        .flat_map(|pose| {
            pose.windows(2).flat_map(|link| {
                (0..10).map(move |k| {
                    let f = f64::from(k) / 10.0;
                    (
                        link[0].0 + f * (link[1].0 - link[0].0),
                        link[0].1 + f * (link[1].1 - link[0].1),
                    )
                })
            })
        })
        .chain(points(picture))
        .collect()
}

/// Metres per pixel of `layout`'s plot, the larger of its two axes'.
fn metres_per_px(layout: &ArmLayout) -> f64 {
    let (l, t, r, b) = layout.frame.plot.sides();
    ((layout.frame.x.range.1 - layout.frame.x.range.0) / (r - l).max(1.0))
        .max((layout.frame.y.range.1 - layout.frame.y.range.0) / (b - t).max(1.0))
}

/// Whether any of `ink` (m) lies strictly inside `(l, t, r, b)` px of `layout`.
fn inked(ink: &[(f64, f64)], layout: &ArmLayout, rect: Rect) -> bool {
    let (l, t, r, b) = rect.sides();
    ink.iter().any(|&p| {
        let (x, y) = layout.to_px(p);
        x > l && x < r && y > t && y < b
    })
}

impl StrobeLayout {
    /// Axes of `size` logical px holding every pose and path of `picture` with a margin,
    /// one scale on both axes; the caption's corner kept clear of ink, and a bottom corner
    /// for the note naming the other runs (`ghosts`).
    pub fn new(
        size: (f64, f64),
        theme: Theme,
        scale: f64,
        picture: &StrobePicture<'_>,
        title: Option<&str>,
        ghosts: &[String],
    ) -> Self {
        let (width, height) = size;
        let bounds = view_bounds(picture);
        let wanted = picture.shading == Shading::Time;
        let bar = wanted
            .then(|| {
                ColourBar::titled(
                    picture.window.0,
                    picture.window.1,
                    &theme,
                    height - 2.0 * theme.pad,
                    bar_titles(),
                )
            })
            .filter(|bar| bar.width < 0.5 * (width - 2.0 * theme.pad));
        let right = bar.as_ref().map_or(0.0, |bar| bar.width);
        let fit = |bounds| ArmLayout::fitting(size, theme, scale, bounds, title, right);
        let mut layout = fit(bounds);
        let ink = ink_points(picture);
        let clear = theme.dot + theme.gap;
        let mut grown = bounds;
        // The caption's box at the top left: where ink would run under it, the view grows
        // upward by the box's height, twice (the scale changes a little as it does).
        if let Some(font) = arm::caption_size(&layout, picture.caption) {
            let (w, h) = text::measure(picture.caption, font);
            for _ in 0..2 {
                let (x, y) = arm::caption_origin(&layout);
                let under = Rect::new(x - clear, y - clear, x + w + clear, y + h + clear);
                if !inked(&ink, &layout, under) {
                    break;
                }
                grown.1.1 += (h + clear + theme.gap) * metres_per_px(&layout);
                layout = fit(grown);
            }
        }
        // The note naming the other runs goes in a bottom corner: where both have ink
        // under them, the view grows downward by the note's height.
        if !ghosts.is_empty() {
            let note = arm::GhostNote::new(ghosts, false, &theme);
            for _ in 0..2 {
                let (l, _, r, b) = layout.frame.plot.sides();
                let (w, h) = (note.width, note.height);
                let corners = [
                    Rect::new(r - theme.gap - w - clear, b - theme.gap - h - clear, r, b),
                    Rect::new(l, b - theme.gap - h - clear, l + theme.gap + w + clear, b),
                ];
                if corners.iter().any(|&c| !inked(&ink, &layout, c)) {
                    break;
                }
                grown.1.0 -= (h + clear + theme.gap) * metres_per_px(&layout);
                layout = fit(grown);
            }
        }
        let left = layout.frame.outer.right + 2.0 * theme.gap;
        Self {
            bar_left_out: wanted && bar.is_none(),
            bar: bar.map(|bar| (bar, left)),
            arm: layout,
        }
    }
}

/// `color` lightened toward the background: `strength` 1 keeps it, 0 is the background.
fn lighten(color: Color, strength: f64) -> Color {
    let mix = |c: u8| {
        let bg = 255.0;
        (bg + (f64::from(c) - bg) * strength.clamp(0.0, 1.0)).round() as u8
    };
    Color::rgb(mix(color.r), mix(color.g), mix(color.b))
}

/// Strength of the oldest pose when fading: 35 %, which print keeps (22 % washed out).
const OLDEST: f64 = 0.35;
/// Link width and dot radius of the earlier poses, as fractions of the frame's.
const THIN: (f64, f64) = (0.4, 0.4);
/// Dot radius of the last pose, as a fraction of the frame's: many poses share the
/// plot, and a frame's dots would cover their neighbours.
const LAST_DOT: f64 = 0.75;

/// Line weights of a strobe, px.
struct Weights {
    /// A trail's hairline at the output's scale.
    hairline: f64,
    /// Tip paths: thin lines of their own weight (0.6 pt at matplotlib's sizes), at least
    /// a hairline, the same for every run, so that no path outweighs another.
    path: f64,
    /// Earlier poses' links: thin, but at least a device pixel, so that they stay solid.
    thin: f64,
}

impl Weights {
    fn of(layout: &ArmLayout) -> Self {
        let theme = layout.theme;
        let hairline = arm::TRAIL_WIDTH / layout.scale;
        Self {
            hairline,
            path: (0.4 * theme.line).max(hairline),
            thin: (THIN.0 * theme.link).max(1.0 / layout.scale),
        }
    }
}

/// How strong pose `i` of `picture` is drawn when fading: by its age, oldest [`OLDEST`],
/// newest 1.
fn strength(picture: &StrobePicture<'_>, i: usize) -> f64 {
    let (first, last) = (
        picture.times.first().copied().unwrap_or(0.0),
        picture.times.last().copied().unwrap_or(0.0),
    );
    let t = picture.times.get(i).copied().unwrap_or(last);
    if last > first {
        OLDEST + (1.0 - OLDEST) * (t - first) / (last - first)
    } else {
        1.0
    }
}

/// `pose` (m) in px of `layout`.
fn px(layout: &ArmLayout, pose: &[(f64, f64)]) -> Vec<Point> {
    pose.iter().map(|&p| layout.to_px(p)).collect()
}

/// Draws `picture` on `layout`; `title` and the other runs' names (`ghosts`) are user text.
pub(crate) fn draw_strobe(
    canvas: &Canvas,
    layout: &StrobeLayout,
    title: Option<&str>,
    ghosts: &[String],
    picture: &StrobePicture<'_>,
) -> Result<(), DrawError> {
    let arm_layout = &layout.arm;
    let theme = arm_layout.theme;
    draw_background(canvas, arm_layout, title, ghosts, picture)?;
    let weights = Weights::of(arm_layout);
    draw_ghost_runs(canvas, arm_layout, picture, &weights);
    // The tip's path: a thin line under the poses.
    if picture.path.len() > 1 {
        let color: Color = match picture.shading {
            Shading::Time => style::MANIFOLD.into(),
            _ => style::TRAIL.into(),
        };
        canvas.stroke(
            Path::polyline(super::phase::simplify(
                &px(arm_layout, picture.path),
                0.1 / arm_layout.scale,
            )),
            color,
            Stroke::round(weights.path),
        );
    }
    draw_poses(canvas, arm_layout, picture, &weights);
    // The base, at full weight, on top.
    canvas.fill(
        Path::circle(arm_layout.to_px((0.0, 0.0)), theme.dot),
        style::BASE.into(),
    );
    arm::draw_caption(canvas, arm_layout, picture.caption);
    if layout.bar_left_out {
        canvas.leave_out("colour bar");
    }
    if let Some((bar, left)) = &layout.bar {
        bar.draw(canvas, &arm_layout.frame, *left, &theme);
    }
    Ok(())
}

/// The axes and the background a frame would draw under the poses of `picture`: the
/// note naming the other runs goes where the poses put least ink.
fn draw_background(
    canvas: &Canvas,
    arm_layout: &ArmLayout,
    title: Option<&str>,
    ghosts: &[String],
    picture: &StrobePicture<'_>,
) -> Result<(), DrawError> {
    let empty: Vec<Pose> = Vec::new();
    let ghosts_at: Vec<Vec<Pose>> = (0..picture.poses.len())
        .map(|i| {
            picture
                .ghosts
                .iter()
                .map(|(poses, _)| poses.get(i).cloned().unwrap_or_default())
                .collect()
        })
        .collect();
    let probes: Vec<ArmPose<'_>> = picture
        .poses
        .iter()
        .zip(&ghosts_at)
        .enumerate()
        .map(|(i, (points, ghosts))| ArmPose {
            points,
            trail: if i == 0 { picture.path } else { &[] },
            caption: if i == 0 { picture.caption } else { "" },
            ghosts: if ghosts.is_empty() { &empty } else { ghosts },
            ..ArmPose::default()
        })
        .collect();
    arm::draw_background(canvas, arm_layout, title, ghosts, false, &probes)
}

/// The other runs, behind: their tip paths, then their poses, grey and dashed.
fn draw_ghost_runs(
    canvas: &Canvas,
    arm_layout: &ArmLayout,
    picture: &StrobePicture<'_>,
    weights: &Weights,
) {
    let theme = arm_layout.theme;
    let count = picture.poses.len();
    for (k, (poses, path)) in picture.ghosts.iter().enumerate() {
        if path.len() > 1 {
            let width = weights.path;
            canvas.stroke(
                Path::polyline(px(arm_layout, path)),
                lighten(style::GHOST.into(), 0.8),
                Stroke {
                    dash: style::line_dash(k + 1, width),
                    ..Stroke::round(width)
                },
            );
        }
        for (i, pose) in poses.iter().enumerate() {
            let newest = i + 1 == count;
            // Grey is light already: the oldest ghost keeps half its strength.
            let shade = match picture.shading {
                Shading::Plain => 1.0,
                _ => 0.5 + 0.5 * strength(picture, i),
            };
            let color = lighten(style::GHOST.into(), shade);
            let stroke = if newest {
                arm::ghost_stroke(k, &theme)
            } else {
                let width = weights.thin;
                Stroke {
                    dash: style::line_dash(k + 1, width),
                    ..Stroke::round(width)
                }
            };
            let pixels = px(arm_layout, pose);
            canvas.stroke(Path::polyline(pixels.iter().copied()), color, stroke);
            let radius = if newest {
                0.67 * LAST_DOT
            } else {
                THIN.1 * 0.67
            } * theme.dot;
            for &pixel in pixels.iter().skip(1) {
                canvas.fill(Path::circle(pixel, radius), color);
            }
        }
    }
}

/// The scenario's poses, oldest first: thin and faded (or coloured by time), the last at
/// a frame's weight.
fn draw_poses(
    canvas: &Canvas,
    arm_layout: &ArmLayout,
    picture: &StrobePicture<'_>,
    weights: &Weights,
) {
    let theme = arm_layout.theme;
    let count = picture.poses.len();
    let last = picture.times.last().copied().unwrap_or(0.0);
    for (i, pose) in picture.poses.iter().enumerate() {
        let newest = i + 1 == count;
        let t = picture.times.get(i).copied().unwrap_or(last);
        let (link, mass): (Color, Color) = match picture.shading {
            Shading::Time => {
                let (from, to) = picture.window;
                let c = viridis((t - from) / (to - from).max(f64::MIN_POSITIVE));
                (c, c)
            }
            Shading::Fade if !newest => (
                lighten(style::ARM.into(), strength(picture, i)),
                lighten(style::MASS.into(), strength(picture, i)),
            ),
            _ => (style::ARM.into(), style::MASS.into()),
        };
        let pixels = px(arm_layout, pose);
        let (width, radius) = if newest {
            (theme.link, LAST_DOT * theme.dot)
        } else {
            (weights.thin, THIN.1 * theme.dot)
        };
        // Coloured by time, the last pose is outlined in ink so that a light colour still
        // reads as the strongest.
        if newest && picture.shading == Shading::Time {
            let edge = theme.edge.max(0.5 * weights.hairline);
            canvas.stroke(
                Path::polyline(pixels.iter().copied()),
                style::INK.into(),
                Stroke::round(width + 2.0 * edge),
            );
            for &pixel in pixels.iter().skip(1) {
                canvas.fill(Path::circle(pixel, radius + edge), style::INK.into());
            }
        }
        canvas.stroke(
            Path::polyline(pixels.iter().copied()),
            link,
            Stroke::round(width),
        );
        for &pixel in pixels.iter().skip(1) {
            canvas.fill(Path::circle(pixel, radius), mass);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_view_holds_every_pose_at_one_scale_and_clears_the_caption() {
        let theme = Theme::for_size((400, 300));
        // A two-link arm swinging over one side, its base at the edge of the poses.
        let poses: Vec<Pose> = (0..12)
            .map(|k| {
                let a = -0.2 * f64::from(k);
                let first = (2.0 * a.cos(), 2.0 * a.sin());
                vec![(0.0, 0.0), first, (first.0 + a.sin(), first.1 - a.cos())]
            })
            .collect();
        let path: Vec<(f64, f64)> = poses.iter().map(|p| p[2]).collect();
        let times: Vec<f64> = (0..12).map(f64::from).collect();
        for (caption, ghosts) in [
            ("", vec![]),
            ("12 poses, $t$ = 0–11 s", vec!["paper model".into()]),
        ] {
            let ghost_runs = vec![(poses.clone(), path.clone())];
            let picture = StrobePicture {
                times: &times,
                window: (0.0, 11.0),
                poses: &poses,
                path: &path,
                ghosts: if ghosts.is_empty() { &[] } else { &ghost_runs },
                shading: Shading::Time,
                caption,
            };
            let layout = StrobeLayout::new((400.0, 300.0), theme, 1.0, &picture, None, &ghosts);
            let frame = &layout.arm.frame;
            let (l, t, r, b) = frame.plot.sides();
            let x_scale = (r - l) / (frame.x.range.1 - frame.x.range.0);
            let y_scale = (b - t) / (frame.y.range.1 - frame.y.range.0);
            assert!((x_scale - y_scale).abs() < 1e-9 * x_scale);
            for &point in poses.iter().flatten() {
                let (x, y) = layout.arm.to_px(point);
                assert!(x > l && x < r && y > t && y < b, "{point:?} at ({x}, {y})");
            }
            // The colour bar is right of the axes, inside the image.
            let (bar, left) = layout.bar.as_ref().expect("a colour bar");
            // (its width counts the gap of two left of it).
            let end = left - 2.0 * theme.gap + bar.width;
            assert!(*left > r && end <= 400.0 - theme.pad + 1e-9, "{left} {end}");
            // No ink under the caption's box.
            if let Some(size) = arm::caption_size(&layout.arm, caption) {
                let (cx, cy) = arm::caption_origin(&layout.arm);
                let (w, h) = text::measure(caption, size);
                for &point in poses.iter().flatten() {
                    let (x, y) = layout.arm.to_px(point);
                    assert!(!(x < cx + w && y < cy + h), "{point:?} under the caption");
                }
            }
        }
    }
}
