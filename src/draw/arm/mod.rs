//! The arm as the paper animates it: a line through base, joints and masses with a dot at
//! each, on equal-aspect axes spanning the arm's reach, with a time and velocity caption.
//!
//! Drawing is split in two layers so that an animation draws the static one once: the
//! background (axes, grid, title, note) and the pose (trail, links, dots, caption). Every
//! position is drawn at f64 precision: a quarter-pixel move of the arm moves its ink by a
//! quarter pixel.

use super::DrawError;
use super::axes::{AxesSpec, Frame};
use super::canvas::Canvas;
use super::phase::simplify;
use super::scene::{Color, Path, Point, Stroke};
use super::style::{self, Theme};
use super::text::{self, Align, Baseline};

use crate::geometry::Rect;

mod note;

pub(super) use note::GhostNote;

/// Where the plot sits in an image and how metres map to pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmLayout {
    /// Image size, logical px.
    pub size: (f64, f64),
    /// Device pixels per logical pixel.
    pub scale: f64,
    pub theme: Theme,
    /// The axes: x and y in metres, equal aspect.
    pub frame: Frame,
    /// Where the title is anchored (top centre, px) and its em size.
    title: Option<(f64, f64, f64)>,
}

impl ArmLayout {
    /// A square view of ±1.1·`reach` (m) centred on the base, widened along the longer
    /// side of the plot so that a metre is as long across as up; `title` is measured for
    /// the band above the plot.
    pub fn new(size: (u32, u32), scale: f64, reach: f64, title: Option<&str>) -> Self {
        let extent = (f64::from(size.0), f64::from(size.1));
        Self::sized(extent, Theme::for_size(size), scale, reach, title)
    }

    /// [`ArmLayout::new`] of `extent` logical px (not necessarily whole) in `theme`'s sizes.
    pub fn sized(
        size: (f64, f64),
        theme: Theme,
        scale: f64,
        reach: f64,
        title: Option<&str>,
    ) -> Self {
        let half_span = 1.1 * reach.max(f64::MIN_POSITIVE);
        let square = (-half_span, half_span);
        Self::fitting(size, theme, scale, (square, square), title, 0.0)
    }

    /// A view of `extent` logical px showing at least `bounds` (x and y ranges, m, each
    /// of positive length) with one scale on both axes, centred on the middle of `bounds`;
    /// `right` logical px are kept free right of the axes (for a colour bar).
    pub(crate) fn fitting(
        size: (f64, f64),
        theme: Theme,
        scale: f64,
        bounds: ((f64, f64), (f64, f64)),
        title: Option<&str>,
        right: f64,
    ) -> Self {
        let (width, height) = size;
        // Small images shrink the title, or drop it before the plot gets too small.
        let title_size = title.and_then(|t| {
            text::fitting_size(&text::literal(t), theme.title, width - 2.0 * theme.pad)
        });
        let title_band = title_size
            .map(|size| text::line_height(size) + theme.gap)
            .filter(|band| *band < 0.2 * height);
        let outer = Rect::new(
            theme.pad,
            theme.pad + title_band.unwrap_or(0.0),
            width - theme.pad - right,
            height - theme.pad,
        );
        let mut ranges = bounds;
        let spec = |ranges: ((f64, f64), (f64, f64))| AxesSpec {
            x_range: ranges.0,
            y_range: ranges.1,
            x_title: Some("$x$ (m)"),
            y_title: "$y$ (m)",
            x_tick_labels: true,
            units: (1.0, 1.0),
            angles: (false, false),
        };
        let mut frame = Frame::layout(outer, &spec(ranges), &theme, None);
        for _ in 0..2 {
            ranges = equal_aspect(frame.plot, bounds);
            frame = Frame::layout(outer, &spec(ranges), &theme, None);
        }
        // The final ranges fit the final plot exactly; ticks outside them are dropped.
        let (x_range, y_range) = equal_aspect(frame.plot, bounds);
        for (axis, range) in [(&mut frame.x, x_range), (&mut frame.y, y_range)] {
            axis.range = range;
            let keep: Vec<bool> = axis
                .ticks
                .iter()
                .map(|t| (range.0..=range.1).contains(t))
                .collect();
            let mut k = keep.iter();
            axis.ticks.retain(|_| *k.next().unwrap_or(&false));
            let mut k = keep.iter();
            axis.labels.labels.retain(|_| *k.next().unwrap_or(&false));
        }
        Self {
            size,
            scale,
            theme,
            frame,
            title: title_band
                .and(title_size)
                .map(|size| (0.5 * width, theme.pad, size)),
        }
    }

    /// The logical pixel of a point (x, y) in metres.
    pub fn to_px(&self, point: (f64, f64)) -> Point {
        self.frame.to_px(point)
    }
}

/// x and y ranges (m) of `plot` with one scale on both, holding `bounds` (m) with their
/// middle at the plot's: the side `bounds` fill tightest spans them exactly.
fn equal_aspect(
    rect: Rect,
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
) -> ((f64, f64), (f64, f64)) {
    let (l, t, r, b) = rect.sides();
    let (width, height) = ((r - l).max(1.0), (b - t).max(1.0));
    let metres_per_pixel = ((x1 - x0) / width).max((y1 - y0) / height);
    let (half_x, half_y) = (
        0.5 * width * metres_per_pixel,
        0.5 * height * metres_per_pixel,
    );
    let (x, y) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    ((x - half_x, x + half_x), (y - half_y, y + half_y))
}

/// Width of the trail in device px: just under one, so that it is drawn as a hairline.
pub(super) const TRAIL_WIDTH: f64 = 0.95;

/// What changes from frame to frame.
#[derive(Default)]
pub struct ArmPose<'a> {
    /// Base, then each mass, m.
    pub points: &'a [(f64, f64)],
    /// Recent positions of the last mass, oldest first, m (empty for none).
    pub trail: &'a [(f64, f64)],
    /// For example `Time = 12.3 s  θ̇₁ = 4.0, θ̇₂ = −1.5 rad/s` (empty for none).
    pub caption: &'a str,
    /// Other runs' base and masses, m, drawn faintly behind (empty for none).
    pub ghosts: &'a [Vec<(f64, f64)>],
    /// Each trail point's age as a fraction of the trail's length (0 newest, 1 oldest): the
    /// trail fades toward the background with age. Empty: one colour throughout.
    pub trail_age: &'a [f64],
    /// The pose the controllers aim at, base and masses, m, drawn faint and dashed under
    /// the arm (empty for none).
    pub target: &'a [(f64, f64)],
    /// Each joint's stops, lo and hi of its joint coordinate (the angle from the link before;
    /// from the horizontal for the first), rad: drawn as two short grey strokes at the joint
    /// (empty, or `None` for a joint, for none).
    pub stops: &'a [Option<(f64, f64)>],
}

/// The strokes of `pose`'s stops, m: from each joint with stops out along its two limits,
/// 0.3 of its link's length.
fn stop_strokes(pose: &ArmPose<'_>) -> Vec<[(f64, f64); 2]> {
    let points = pose.points;
    let mut strokes = Vec::new();
    for (i, stop) in pose.stops.iter().enumerate() {
        let (Some((lower, upper)), Some(&joint), Some(&next)) =
            (stop, points.get(i), points.get(i + 1))
        else {
            continue;
        };
        let before = match i.checked_sub(1).and_then(|k| points.get(k)) {
            Some(&(x, y)) => (joint.1 - y).atan2(joint.0 - x),
            None => 0.0,
        };
        let reach = 0.3 * (next.0 - joint.0).hypot(next.1 - joint.1);
        for limit in [lower, upper] {
            let angle = before + limit;
            let end = (joint.0 + reach * angle.cos(), joint.1 + reach * angle.sin());
            strokes.push([joint, end]);
        }
    }
    strokes
}

/// The caption the paper shows: time and each joint's angular velocity (rad/s; shown in °/s
/// when `degrees`), each joint named (counted from 1, as the series legends do) and
/// negatives with a Unicode minus.
pub fn caption(t: f64, velocities: impl ExactSizeIterator<Item = f64>, degrees: bool) -> String {
    const SHOWN: usize = 6;
    let count = velocities.len();
    let theta_dot = super::dotted("θ");
    let mut parts: Vec<String> = velocities
        .take(SHOWN)
        .enumerate()
        .map(|(i, v)| {
            let value = if degrees {
                // Whole degrees per second, each with its unit.
                format!("{}°/s", super::ticks::fixed(v.to_degrees(), 0))
            } else {
                super::ticks::fixed(v, 1)
            };
            format!("{theta_dot}{} = {value}", super::series::subscript(i + 1))
        })
        .collect();
    if count > SHOWN {
        parts.push("…".into());
    }
    format!(
        "Time = {} s  {}{}",
        super::ticks::fixed(t, 1),
        parts.join(", "),
        if degrees { "" } else { " rad/s" }
    )
}

/// The links of faint arm `k` (0-based): the line style of its run (run k + 1) in the
/// time series and phase planes, a second cue besides the faint colour.
pub(super) fn ghost_stroke(k: usize, theme: &Theme) -> Stroke {
    let width = 0.67 * theme.link;
    Stroke {
        dash: style::line_dash(k + 1, width),
        ..Stroke::round(width)
    }
}

/// Bands a fading trail is drawn in, newest (0) to oldest.
pub const TRAIL_BANDS: usize = 8;

/// How much of the trail's colour its oldest band keeps: the rest is the background's.
pub const TRAIL_OLDEST: f64 = 0.2;

/// The band of a trail point `age` (a fraction of the trail's length, 0 newest) old.
fn trail_band(age: f64) -> usize {
    ((age.clamp(0.0, 1.0) * TRAIL_BANDS as f64) as usize).min(TRAIL_BANDS - 1)
}

/// The colour of trail band `band`: the trail's colour mixed with the background, opaque,
/// from all of it (newest) to [`TRAIL_OLDEST`] of it (oldest), on the steps of the GIF
/// palette's ramp between the two (thirtieths) so that a GIF shows it undithered.
pub fn trail_color(band: usize) -> Color {
    let kept = 1.0 - (1.0 - TRAIL_OLDEST) * band as f64 / (TRAIL_BANDS - 1) as f64;
    let f = (kept * 30.0).round() / 30.0;
    let (a, b) = (style::BACKGROUND, style::TRAIL);
    let mix = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * f).round() as u8;
    Color::rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The links of the target pose: faint, thin and short-dashed, unlike any run's style.
pub(super) fn target_stroke(theme: &Theme) -> Stroke {
    let width = 0.5 * theme.link;
    Stroke {
        dash: Some((2.0 * width, 2.0 * width)),
        ..Stroke::round(width)
    }
}

/// Background, grid, axes, title, and a note naming the faint arms (`ghosts`, then the
/// controllers' target pose when `target`) if any, each after a sample of its line style;
/// the title and the names are user text, set as written.
/// The note goes in the bottom or top-right corner of the plot where `poses` (those the
/// background will be drawn under, none for an animation's) put the least ink, counted as
/// legends count it; the top-left corner holds the caption.
pub fn draw_background(
    canvas: &Canvas,
    layout: &ArmLayout,
    title: Option<&str>,
    ghosts: &[String],
    target: bool,
    poses: &[ArmPose<'_>],
) -> Result<(), DrawError> {
    let theme = &layout.theme;
    canvas.clear(style::BACKGROUND.into());
    if let (Some(title), Some((x, y, size))) = (title, layout.title) {
        canvas.text(
            &text::literal(title),
            (x, y),
            size,
            style::INK.into(),
            (Align::Centre, Baseline::Top),
            0,
        );
    }
    layout.frame.draw(canvas, theme)?;
    if !ghosts.is_empty() || target {
        note::draw_note(canvas, layout, ghosts, target, poses);
    }
    Ok(())
}

/// Where the caption's top-left corner is, logical px.
pub(super) fn caption_origin(layout: &ArmLayout) -> Point {
    let Rect { left, top, .. } = layout.frame.plot;
    (left + layout.theme.gap, top + layout.theme.gap)
}

/// The em size the caption is drawn at: the label size, smaller on a narrow plot, none
/// when it does not fit at all.
pub(super) fn caption_size(layout: &ArmLayout, caption: &str) -> Option<f64> {
    if caption.is_empty() {
        return None;
    }
    let Rect { left, right, .. } = layout.frame.plot;
    text::fitting_size(
        caption,
        layout.theme.font,
        right - left - 2.0 * layout.theme.gap,
    )
}

/// A rectangle (device px) holding every pixel [`draw_pose`] can touch, clipped to the
/// image: the points and trail with room for the dots, line widths and anti-aliasing, and
/// the caption's box. Frames of an animation restore and compare only this much.
pub(crate) fn pose_extent(layout: &ArmLayout, pose: &ArmPose<'_>) -> Rect<usize> {
    let theme = &layout.theme;
    let margin = theme.dot.max(0.5 * theme.link) + 2.0;
    let (mut left, mut top, mut right, mut bottom) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    let mut include = |(x, y): Point, margin: f64| {
        left = left.min(x - margin);
        top = top.min(y - margin);
        right = right.max(x + margin);
        bottom = bottom.max(y + margin);
    };
    for &point in pose
        .points
        .iter()
        .chain(pose.trail)
        .chain(pose.ghosts.iter().flatten())
        .chain(pose.target)
        .chain(stop_strokes(pose).iter().flatten())
    {
        include(layout.to_px(point), margin);
    }
    if let Some(size) = caption_size(layout, pose.caption) {
        let (left, top, right, bottom) = caption_box(layout, pose.caption, size).sides();
        include((left, top), 2.0);
        include((right, bottom), 2.0);
    }
    let s = layout.scale;
    let (w, h) = crate::geometry::pixel_size(layout.size, s);
    let (w, h) = (f64::from(w), f64::from(h));
    let clip = |v: f64, limit: f64| v.clamp(0.0, limit) as usize;
    if left > right {
        return Rect::default();
    }
    Rect::new(
        clip((left * s).floor() - 1.0, w),
        clip((top * s).floor() - 1.0, h),
        clip((right * s).ceil() + 1.0, w),
        clip((bottom * s).ceil() + 1.0, h),
    )
}

/// Trail, ghosts, links, dots and caption.
pub fn draw_pose(canvas: &Canvas, layout: &ArmLayout, pose: &ArmPose<'_>) {
    let theme = &layout.theme;
    if pose.trail.len() > 1 {
        let pixels: Vec<Point> = pose.trail.iter().map(|&p| layout.to_px(p)).collect();
        // Thinner than a device pixel, tiny-skia draws an anti-aliased hairline, several
        // times faster than stroking an outline; a trail of a long fast spin has thousands
        // of points.
        let stroke = Stroke::round(TRAIL_WIDTH / layout.scale);
        if pose.trail_age.len() == pixels.len() {
            // Oldest band first, so that where the path crosses itself the newer one is
            // on top; neighbouring bands share their end point.
            let band = |age: f64| trail_band(age);
            let mut start = 0;
            while start + 1 < pixels.len() {
                let b = band(pose.trail_age[start + 1]);
                let mut end = start + 1;
                while end + 1 < pixels.len() && band(pose.trail_age[end + 1]) == b {
                    end += 1;
                }
                canvas.stroke(
                    Path::polyline(simplify(&pixels[start..=end], 0.1 / layout.scale)),
                    trail_color(b),
                    stroke,
                );
                start = end;
            }
        } else {
            canvas.stroke(
                Path::polyline(simplify(&pixels, 0.1 / layout.scale)),
                style::TRAIL.into(),
                stroke,
            );
        }
    }
    if pose.target.len() > 1 {
        let pixels: Vec<Point> = pose.target.iter().map(|&p| layout.to_px(p)).collect();
        canvas.stroke(
            Path::polyline(pixels.iter().copied()),
            style::GHOST.into(),
            target_stroke(theme),
        );
        for &pixel in &pixels[1..] {
            canvas.fill(Path::circle(pixel, 0.5 * theme.dot), style::GHOST.into());
        }
    }
    for (k, ghost) in pose.ghosts.iter().enumerate() {
        let pixels: Vec<Point> = ghost.iter().map(|&p| layout.to_px(p)).collect();
        canvas.stroke(
            Path::polyline(pixels.iter().copied()),
            style::GHOST.into(),
            ghost_stroke(k, theme),
        );
        for &pixel in &pixels[1..] {
            canvas.fill(Path::circle(pixel, 0.67 * theme.dot), style::GHOST.into());
        }
    }
    for stroke in stop_strokes(pose) {
        canvas.stroke(
            Path::polyline(stroke.iter().map(|&p| layout.to_px(p))),
            style::MANIFOLD.into(),
            Stroke::round(0.5 * theme.link),
        );
    }
    let pixels: Vec<Point> = pose.points.iter().map(|&p| layout.to_px(p)).collect();
    canvas.stroke(
        Path::polyline(pixels.iter().copied()),
        style::ARM.into(),
        Stroke::round(theme.link),
    );
    for (i, &pixel) in pixels.iter().enumerate() {
        let color = if i == 0 { style::BASE } else { style::MASS };
        canvas.fill(Path::circle(pixel, theme.dot), color.into());
    }
    draw_caption(canvas, layout, pose.caption);
}

/// The light box the caption of em size `size` sits on: its measured box with a small
/// padding, logical px (left, top, right, bottom).
pub(super) fn caption_box(layout: &ArmLayout, caption: &str, size: f64) -> Rect {
    let (x, y) = caption_origin(layout);
    let (width, height) = text::measure(caption, size);
    let pad = 0.4 * layout.theme.gap;
    Rect::new(x - pad, y - pad, x + width + pad, y + height + pad)
}

/// How opaque the caption's box is (matplotlib's `bbox=dict(facecolor="white",
/// alpha=0.85, edgecolor="none")`): what passes under it shows only as a faint tint.
pub(crate) const CAPTION_BOX_ALPHA: f64 = 0.85;

/// The caption at the plot's top-left corner on its light box (drawn over everything
/// before it, so the arm never covers it), or its name left out when it does not fit.
pub(super) fn draw_caption(canvas: &Canvas, layout: &ArmLayout, caption: &str) {
    match caption_size(layout, caption) {
        Some(size) => {
            let (left, top, right, bottom) = caption_box(layout, caption, size).sides();
            canvas.fill(
                Path::rect(left, top, right, bottom),
                Color::from(style::BACKGROUND).alpha(CAPTION_BOX_ALPHA),
            );
            canvas.text(
                caption,
                caption_origin(layout),
                size,
                style::INK.into(),
                (Align::Start, Baseline::Top),
                0,
            );
        }
        None if !caption.is_empty() => canvas.leave_out("caption"),
        None => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_has_equal_aspect_and_centres_the_base() {
        for size in [(600, 600), (800, 400), (300, 700), (64, 64)] {
            let layout = ArmLayout::new(size, 1.0, 2.0, Some("title"));
            let (left, top, right, bottom) = layout.frame.plot.sides();
            let x_scale = (right - left) / (layout.frame.x.range.1 - layout.frame.x.range.0);
            let y_scale = (bottom - top) / (layout.frame.y.range.1 - layout.frame.y.range.0);
            assert!((x_scale - y_scale).abs() < 1e-9, "{size:?}");
            // The reach fits along the shorter side.
            assert!(layout.frame.x.range.1 >= 2.0 && layout.frame.y.range.1 >= 2.0);
            let (x, y) = layout.to_px((0.0, 0.0));
            assert!((x - 0.5 * (left + right)).abs() < 1e-9);
            assert!((y - 0.5 * (top + bottom)).abs() < 1e-9);
            // +y is up.
            assert!(layout.to_px((0.0, 1.0)).1 < y);
            // Every tick is inside its range.
            for axis in [&layout.frame.x, &layout.frame.y] {
                assert_eq!(axis.ticks.len(), axis.labels.labels.len());
                assert!(
                    axis.ticks
                        .iter()
                        .all(|t| (axis.range.0..=axis.range.1).contains(t))
                );
            }
        }
    }

    #[test]
    fn pose_extent_holds_every_pixel_the_pose_draws() {
        use crate::deadline::Cancel;
        use crate::encode::raster;
        for scale in [1.0, 1.5] {
            let size = (320u32, 240u32);
            let layout = ArmLayout::new(size, scale, 2.5, Some("title"));
            let canvas = Canvas::new(size);
            draw_background(&canvas, &layout, Some("title"), &[], false, &[]).unwrap();
            let background = raster::render(&canvas.take(), scale, Cancel::never()).unwrap();
            let mut state = 3u64;
            let mut random = || {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            for _ in 0..30 {
                let points: Vec<(f64, f64)> = (0..4)
                    .map(|_| (5.0 * random() - 2.5, 5.0 * random() - 2.5))
                    .collect();
                let trail: Vec<(f64, f64)> = (0..5)
                    .map(|_| (5.0 * random() - 2.5, 5.0 * random() - 2.5))
                    .collect();
                let caption = caption(
                    99.9 * random(),
                    [-40.0 * random(), 1.0, 2.0].into_iter(),
                    false,
                );
                let ghosts = vec![points.iter().map(|(x, y)| (-y, *x)).collect::<Vec<_>>()];
                let target: Vec<(f64, f64)> = points.iter().map(|(x, y)| (*y, -x)).collect();
                let ages: Vec<f64> = (0..trail.len()).map(|i| 1.0 - i as f64 / 4.0).collect();
                let pose = ArmPose {
                    points: &points,
                    trail: &trail,
                    caption: &caption,
                    ghosts: &ghosts,
                    trail_age: &ages,
                    target: &target,
                    stops: &[Some((-2.0, 2.0)), None, Some((-0.5, 0.5))],
                };
                let mut pixmap = background.clone();
                let canvas = Canvas::new(size);
                draw_pose(&canvas, &layout, &pose);
                raster::draw(
                    &canvas.take().items,
                    &mut pixmap.as_mut(),
                    scale,
                    Cancel::never(),
                )
                .unwrap();
                let (left, top, right, bottom) = pose_extent(&layout, &pose).sides();
                let (w, h) = (pixmap.width() as usize, pixmap.height() as usize);
                for y in 0..h {
                    for x in 0..w {
                        let i = 4 * (y * w + x);
                        if pixmap.data()[i..i + 4] != background.data()[i..i + 4] {
                            assert!(
                                (left..right).contains(&x) && (top..bottom).contains(&y),
                                "scale {scale}: pixel ({x}, {y}) outside {:?}",
                                (left, top, right, bottom)
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn caption_reads_like_the_papers() {
        let plain = |markup: String| text::plain(&markup);
        assert_eq!(
            plain(caption(12.34, [4.04].into_iter(), false)),
            "Time = 12.3 s  θ̇₁ = 4.0 rad/s"
        );
        assert_eq!(
            plain(caption(0.0, [-0.01, 2.0, -1.46].into_iter(), false)),
            "Time = 0.0 s  θ̇₁ = 0.0, θ̇₂ = 2.0, θ̇₃ = \u{2212}1.5 rad/s"
        );
        let many = plain(caption(1.0, [1.0; 8].into_iter(), false));
        assert!(many.ends_with("θ̇₆ = 1.0, … rad/s"), "{many}");
        // In degrees every rate carries °/s: π/2 rad/s is 90°/s.
        assert_eq!(
            plain(caption(
                2.0,
                [std::f64::consts::FRAC_PI_2, -1.0].into_iter(),
                true
            )),
            "Time = 2.0 s  θ̇₁ = 90°/s, θ̇₂ = \u{2212}57°/s"
        );
        // The symbols are math, the subscripts and the rest upright.
        assert_eq!(
            caption(12.34, [4.04].into_iter(), false),
            "Time = 12.3 s  $θ̇$₁ = 4.0 rad/s"
        );
    }
}
