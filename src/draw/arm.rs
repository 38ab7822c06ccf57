//! The arm as the paper animates it: a line through base, joints and masses with a dot at
//! each, on equal-aspect axes spanning the arm's reach, with a time and velocity caption.
//!
//! Drawing is split in two layers so that an animation draws the static one once: the
//! background (axes, grid, title) and the pose (trail, links, dots, caption).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::style::{self, BACKGROUND};
use super::{DrawError, draw_mesh, label_font, register_font, title_font};

/// Where the plot sits in an image and how metres map to pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmLayout {
    /// Image size, px.
    pub size: (u32, u32),
    /// Plot rectangle, px: left, top, right, bottom (exclusive).
    pub plot: (i32, i32, i32, i32),
    /// x range shown, m.
    pub x_range: (f64, f64),
    /// y range shown, m.
    pub y_range: (f64, f64),
    has_title: bool,
}

const LEFT_LABELS: i32 = 58;
const BOTTOM_LABELS: i32 = 42;
const RIGHT_MARGIN: i32 = 16;
const TOP_MARGIN: i32 = 12;
const TITLE_BAND: i32 = 34;

impl ArmLayout {
    /// A square view of ±1.1·`reach` (m) centred on the base, widened along the longer
    /// side of the plot so that a metre is as long across as up.
    pub fn new(size: (u32, u32), reach: f64, has_title: bool) -> Self {
        // Margins shrink on small images so that the plot keeps at least half of each side.
        let (width, height) = (size.0 as i32, size.1 as i32);
        let left = LEFT_LABELS.min(width / 5);
        let right = RIGHT_MARGIN.min(width / 20);
        let bottom = BOTTOM_LABELS.min(height / 6);
        let top = (TOP_MARGIN + if has_title { TITLE_BAND } else { 0 }).min(height / 5);
        let plot = (left, top, width - right, height - bottom);
        let (width, height) = (
            f64::from((plot.2 - plot.0).max(1)),
            f64::from((plot.3 - plot.1).max(1)),
        );
        let half_span = 1.1 * reach.max(f64::MIN_POSITIVE);
        let metres_per_pixel = 2.0 * half_span / width.min(height);
        let (half_x, half_y) = (
            0.5 * width * metres_per_pixel,
            0.5 * height * metres_per_pixel,
        );
        Self {
            size,
            plot,
            x_range: (-half_x, half_x),
            y_range: (-half_y, half_y),
            has_title,
        }
    }

    /// The pixel of a point (x, y) in metres.
    pub fn to_pixel(&self, (x, y): (f64, f64)) -> (i32, i32) {
        let (left, top, right, bottom) = self.plot;
        let u = (x - self.x_range.0) / (self.x_range.1 - self.x_range.0);
        let v = (self.y_range.1 - y) / (self.y_range.1 - self.y_range.0);
        (
            left + (u * f64::from(right - left - 1)).round() as i32,
            top + (v * f64::from(bottom - top - 1)).round() as i32,
        )
    }
}

/// What changes from frame to frame.
pub struct ArmPose<'a> {
    /// Base, then each mass, m.
    pub points: &'a [(f64, f64)],
    /// Recent positions of the last mass, oldest first, m (empty for none).
    pub trail: &'a [(f64, f64)],
    /// For example `Time = 12.3 s  Velocity: 4.0 rad/s`.
    pub caption: &'a str,
    /// Other runs' base and masses, m, drawn faintly behind (empty for none).
    pub ghosts: &'a [Vec<(f64, f64)>],
}

/// The caption the paper shows: time and each joint's angular velocity.
pub fn caption(t: f64, velocities: impl ExactSizeIterator<Item = f64>) -> String {
    const SHOWN: usize = 6;
    let count = velocities.len();
    let mut parts: Vec<String> = velocities.take(SHOWN).map(one_decimal).collect();
    if count > SHOWN {
        parts.push("…".into());
    }
    format!("Time = {t:.1} s  Velocity: {} rad/s", parts.join(", "))
}

/// `v` to one decimal, without a minus sign on zero.
fn one_decimal(v: f64) -> String {
    let rounded = (v * 10.0).round() / 10.0;
    format!("{:.1}", if rounded == 0.0 { 0.0 } else { rounded })
}

/// Background, grid, axes, title, and a note naming the faint arms (`ghosts`) if any.
pub fn draw_background<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &ArmLayout,
    title: Option<&str>,
    ghosts: &[String],
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    register_font();
    root.fill(&BACKGROUND)?;
    if let (Some(title), true) = (title, layout.has_title) {
        let style = title_font().pos(Pos::new(HPos::Center, VPos::Top));
        root.draw(&Text::new(
            title.to_string(),
            (layout.size.0 as i32 / 2, TOP_MARGIN),
            style,
        ))?;
    }
    let (left, top, right, bottom) = layout.plot;
    let (width, height) = (layout.size.0 as i32, layout.size.1 as i32);
    // The chart's plotting area is exactly the layout's plot rectangle.
    let mut chart = ChartBuilder::on(root)
        .margin_top(top as u32)
        .margin_right((width - right) as u32)
        .x_label_area_size((height - bottom) as u32)
        .y_label_area_size(left as u32)
        .build_cartesian_2d(
            layout.x_range.0..layout.x_range.1,
            layout.y_range.0..layout.y_range.1,
        )?;
    draw_mesh(&mut chart, Some("x (m)"), "y (m)")?;
    if !ghosts.is_empty() {
        let note = label_font()
            .color(&style::GHOST)
            .pos(Pos::new(HPos::Right, VPos::Bottom));
        root.draw(&Text::new(
            format!("faint: {}", ghosts.join(", ")),
            (layout.plot.2 - 8, layout.plot.3 - 6),
            note,
        ))?;
    }
    Ok(())
}

/// A pixel rectangle: left, top, right, bottom (exclusive).
pub type Extent = (usize, usize, usize, usize);

/// Where the caption's text starts, px.
fn caption_origin(layout: &ArmLayout) -> (i32, i32) {
    (layout.plot.0 + 8, layout.plot.1 + 6)
}

/// A rectangle holding every pixel [`draw_pose`] can touch, clipped to the image: the
/// points and trail with room for the dots and line widths, and the caption's band across
/// the plot. Frames of an animation restore and compare only this much.
pub fn pose_extent(layout: &ArmLayout, pose: &ArmPose<'_>) -> Extent {
    let margin = (style::DOT_RADIUS + style::LINK_WIDTH + 3) as i32;
    let (mut left, mut top, mut right, mut bottom) = (i32::MAX, i32::MAX, i32::MIN, i32::MIN);
    for &point in pose
        .points
        .iter()
        .chain(pose.trail)
        .chain(pose.ghosts.iter().flatten())
    {
        let (x, y) = layout.to_pixel(point);
        (left, top, right, bottom) = (
            left.min(x - margin),
            top.min(y - margin),
            right.max(x + margin + 1),
            bottom.max(y + margin + 1),
        );
    }
    let (x, y) = caption_origin(layout);
    let caption_height = (2.0 * style::LABEL_SIZE) as i32;
    (left, top) = (left.min(x - 4), top.min(y - 4));
    (right, bottom) = (
        right.max(layout.size.0 as i32),
        bottom.max(y + caption_height),
    );
    let clip = |v: i32, limit: u32| v.clamp(0, limit as i32) as usize;
    (
        clip(left, layout.size.0),
        clip(top, layout.size.1),
        clip(right, layout.size.0),
        clip(bottom, layout.size.1),
    )
}

/// Trail, links, dots and caption.
pub fn draw_pose<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &ArmLayout,
    pose: &ArmPose<'_>,
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    register_font();
    // The trail is a 1 px anti-aliased line; thick ones are filled polygons, several times
    // slower, which dominated animations with long trails.
    if pose.trail.len() > 1 {
        let trail: Vec<_> = pose.trail.iter().map(|&p| layout.to_pixel(p)).collect();
        root.draw(&PathElement::new(trail, style::TRAIL.stroke_width(1)))?;
    }
    // Links are drawn one by one: plotters joins a thick polyline with unbounded miters,
    // which spike far out where the path turns sharply.
    for ghost in pose.ghosts {
        let pixels: Vec<_> = ghost.iter().map(|&p| layout.to_pixel(p)).collect();
        for segment in pixels.windows(2) {
            root.draw(&PathElement::new(
                segment.to_vec(),
                style::GHOST.stroke_width(2),
            ))?;
        }
        for &pixel in &pixels[1..] {
            root.draw(&Circle::new(
                pixel,
                style::DOT_RADIUS - 2,
                style::GHOST.filled(),
            ))?;
        }
    }
    let pixels: Vec<_> = pose.points.iter().map(|&p| layout.to_pixel(p)).collect();
    for segment in pixels.windows(2) {
        root.draw(&PathElement::new(
            segment.to_vec(),
            style::ARM.stroke_width(style::LINK_WIDTH),
        ))?;
    }
    for (i, &pixel) in pixels.iter().enumerate() {
        let color = if i == 0 { style::BASE } else { style::MASS };
        root.draw(&Circle::new(pixel, style::DOT_RADIUS, color.filled()))?;
    }
    let caption = label_font().pos(Pos::new(HPos::Left, VPos::Top));
    root.draw(&Text::new(
        pose.caption.to_string(),
        caption_origin(layout),
        caption,
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chart_fills_exactly_the_layouts_plot_at_every_size() {
        for size in [(64, 64), (64, 4096), (300, 200), (600, 600), (1000, 700)] {
            for has_title in [false, true] {
                let layout = ArmLayout::new(size, 1.0, has_title);
                let mut rgb = vec![0u8; 3 * size.0 as usize * size.1 as usize];
                let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
                let (left, top, right, bottom) = layout.plot;
                let chart = ChartBuilder::on(&root)
                    .margin_top(top as u32)
                    .margin_right((size.0 as i32 - right) as u32)
                    .x_label_area_size((size.1 as i32 - bottom) as u32)
                    .y_label_area_size(left as u32)
                    .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                    .unwrap();
                assert_eq!(
                    chart.plotting_area().get_pixel_range(),
                    (left..right, top..bottom),
                    "{size:?}"
                );
                assert!(right - left >= size.0 as i32 / 2 && bottom - top >= size.1 as i32 / 2);
            }
        }
    }

    #[test]
    fn layout_has_equal_aspect_and_centres_the_base() {
        for size in [(600, 600), (800, 400), (300, 700)] {
            let layout = ArmLayout::new(size, 2.0, true);
            let (left, top, right, bottom) = layout.plot;
            let x_scale = f64::from(right - left) / (layout.x_range.1 - layout.x_range.0);
            let y_scale = f64::from(bottom - top) / (layout.y_range.1 - layout.y_range.0);
            assert!((x_scale - y_scale).abs() < 1e-9, "{size:?}");
            // The reach fits along the shorter side.
            assert!(layout.x_range.1 >= 2.0 && layout.y_range.1 >= 2.0);
            let (x, y) = layout.to_pixel((0.0, 0.0));
            assert!(
                (x - (left + right - 1) / 2).abs() <= 1 && (y - (top + bottom - 1) / 2).abs() <= 1
            );
            // +y is up.
            assert!(layout.to_pixel((0.0, 1.0)).1 < y);
        }
    }

    #[test]
    fn pose_extent_holds_every_pixel_the_pose_draws() {
        let size = (320u32, 240u32);
        let layout = ArmLayout::new(size, 2.5, true);
        let mut background = vec![0u8; 3 * 320 * 240];
        {
            let root = BitMapBackend::with_buffer(&mut background, size).into_drawing_area();
            draw_background(&root, &layout, Some("title"), &[]).unwrap();
        }
        let mut state = 3u64;
        let mut random = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..40 {
            let points: Vec<(f64, f64)> = (0..4)
                .map(|_| (5.0 * random() - 2.5, 5.0 * random() - 2.5))
                .collect();
            let trail: Vec<(f64, f64)> = (0..5)
                .map(|_| (5.0 * random() - 2.5, 5.0 * random() - 2.5))
                .collect();
            let caption = caption(99.9 * random(), [-40.0 * random(), 1.0, 2.0].into_iter());
            let ghosts = vec![points.iter().map(|(x, y)| (-y, *x)).collect::<Vec<_>>()];
            let pose = ArmPose {
                points: &points,
                trail: &trail,
                caption: &caption,
                ghosts: &ghosts,
            };
            let mut rgb = background.clone();
            {
                let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
                draw_pose(&root, &layout, &pose).unwrap();
            }
            let (left, top, right, bottom) = pose_extent(&layout, &pose);
            for y in 0..240 {
                for x in 0..320 {
                    let i = 3 * (y * 320 + x);
                    if rgb[i..i + 3] != background[i..i + 3] {
                        assert!(
                            (left..right).contains(&x) && (top..bottom).contains(&y),
                            "pixel ({x}, {y}) outside {:?}: {:?} {:?}",
                            (left, top, right, bottom),
                            points
                                .iter()
                                .map(|&p| layout.to_pixel(p))
                                .collect::<Vec<_>>(),
                            trail
                                .iter()
                                .map(|&p| layout.to_pixel(p))
                                .collect::<Vec<_>>()
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn caption_reads_like_the_papers() {
        assert_eq!(
            caption(12.34, [4.04].into_iter()),
            "Time = 12.3 s  Velocity: 4.0 rad/s"
        );
        assert_eq!(
            caption(0.0, [-0.01, 2.0].into_iter()),
            "Time = 0.0 s  Velocity: 0.0, 2.0 rad/s"
        );
        let many = caption(1.0, [1.0; 8].into_iter());
        assert!(many.ends_with("1.0, 1.0, … rad/s"), "{many}");
    }
}
