//! A [`Scene`] into pixels with tiny-skia: anti-aliased fills and strokes at sub-pixel
//! positions, round joins, glyph outlines filled by the same rasterizer (once per glyph,
//! size and quarter-pixel offset, then copied). The one place where geometry leaves f64.

use tiny_skia::{
    FillRule, FilterQuality, GradientStop, LineJoin, LinearGradient, Mask, Paint, Pattern, Pixmap,
    PixmapMut, SpreadMode, StrokeDash, Transform,
};

use super::glyphs::draw_text;
use super::skia::{paint, skia_cap, skia_color, skia_path};
use crate::deadline::{Cancel, Cancelled};
use crate::draw::scene::{Cap, Color, Item, Path, Point, Scene, Segment, Stroke};
use crate::geometry::Rect;

/// Pixel size of `scene` drawn at `scale`.
pub fn pixel_size(scene: &Scene, scale: f64) -> (u32, u32) {
    crate::geometry::pixel_size((scene.width, scene.height), scale)
}

/// `scene` drawn at `scale` device pixels per logical pixel, as straight RGBA;
/// `Err(Cancelled)` once `cancel` says so (read between items, each at most one fill of
/// the picture).
pub fn render(scene: &Scene, scale: f64, cancel: Cancel) -> Result<Pixmap, Cancelled> {
    let (width, height) = pixel_size(scene, scale);
    // Sides are at most 16384 px, checked when the scenario is loaded.
    let mut pixmap = Pixmap::new(width, height).expect("image sides are checked to be > 0");
    draw(&scene.items, &mut pixmap.as_mut(), scale, cancel)?;
    Ok(pixmap)
}

/// Draws `items` onto `target` at `scale`, stopping between items with `Err(Cancelled)`
/// once `cancel` says so.
pub fn draw(
    items: &[Item],
    target: &mut PixmapMut<'_>,
    scale: f64,
    cancel: Cancel,
) -> Result<(), Cancelled> {
    let base = Transform::from_scale(scale as f32, scale as f32);
    let mut clip: Option<Mask> = None;
    for item in items {
        cancel.check()?;
        let clip_now = clip.as_ref();
        match item {
            Item::Fill { path, color } => {
                if let Some(path) = skia_path(path) {
                    target.fill_path(&path, &paint(*color), FillRule::Winding, base, clip_now);
                }
            }
            Item::Gradient { rect, stops } => gradient(target, *rect, stops, base, clip_now),
            Item::Stroke {
                path,
                color,
                stroke,
                snap,
            } => stroke_path(target, path, *color, stroke, *snap, scale, clip_now),
            Item::Text(run) => draw_text(target, run, scale, clip_now),
            Item::Image {
                rect,
                width,
                height,
                rgb,
            } => image(target, *rect, (*width, *height), rgb, scale, clip_now),
            Item::Clip(rect) => {
                clip = rect.and_then(|rect| {
                    let (l, t, r, b) = rect.sides();
                    let mut mask = Mask::new(target.width(), target.height())?;
                    let path = skia_path(&Path::rect(l, t, r, b))?;
                    mask.fill_path(&path, FillRule::Winding, true, base);
                    Some(mask)
                });
            }
        }
    }
    Ok(())
}

/// Fills `rect` (left, top, right, bottom, logical px) with a vertical gradient through
/// `stops` (at 0 the bottom, at 1 the top).
fn gradient(
    target: &mut PixmapMut<'_>,
    rect: Rect,
    stops: &[(f64, Color)],
    base: Transform,
    clip: Option<&Mask>,
) {
    let (l, t, r, b) = rect.sides();
    let stops: Vec<GradientStop> = stops
        .iter()
        .map(|&(at, c)| GradientStop::new(at as f32, skia_color(c)))
        .collect();
    let shader = LinearGradient::new(
        tiny_skia::Point::from_xy(l as f32, b as f32),
        tiny_skia::Point::from_xy(l as f32, t as f32),
        stops,
        SpreadMode::Pad,
        Transform::identity(),
    );
    if let (Some(shader), Some(path)) = (shader, skia_path(&Path::rect(l, t, r, b))) {
        let paint = Paint {
            shader,
            anti_alias: true,
            ..Paint::default()
        };
        target.fill_path(&path, &paint, FillRule::Winding, base, clip);
    }
}

/// Strokes `path`: on whole device pixels when `snap` allows it, as a hairline when
/// thinner than a device pixel, else by tiny-skia with round joins.
fn stroke_path(
    target: &mut PixmapMut<'_>,
    path: &Path,
    color: Color,
    stroke: &Stroke,
    snap: bool,
    scale: f64,
    clip: Option<&Mask>,
) {
    let snapped = if snap {
        snapped_area(path, stroke, scale)
    } else {
        None
    };
    if let Some(area) = snapped {
        // Already in device px, on whole pixels: filled as the union of one rectangle per
        // segment (tiny-skia draws strokes of ≤ 1 px as anti-aliased hairlines, which
        // smear a pixel-centred line).
        if let Some(path) = skia_path(&area) {
            target.fill_path(
                &path,
                &paint(color),
                FillRule::Winding,
                Transform::identity(),
                clip,
            );
        }
    } else if stroke.width * scale < 1.0 && stroke.dash.is_none() && clip.is_none() {
        hairline(target, path, color, stroke.width * scale, scale);
    } else if let Some(path) = skia_path(path) {
        let skia = tiny_skia::Stroke {
            width: stroke.width as f32,
            line_cap: skia_cap(stroke.cap),
            line_join: LineJoin::Round,
            dash: stroke
                .dash
                .and_then(|(on, off)| StrokeDash::new(vec![on as f32, off as f32], 0.0)),
            ..tiny_skia::Stroke::default()
        };
        let base = Transform::from_scale(scale as f32, scale as f32);
        target.stroke_path(&path, &paint(color), &skia, base, clip);
    }
}

/// Draws the RGB picture `rgb` of `size` over `rect` (logical px) at `scale`, under
/// `clip`: pixel for pixel where its pixels are the device pixels there (within rounding),
/// else stretched, each pixel a flat square (nearest-neighbour sampling).
fn image(
    target: &mut PixmapMut<'_>,
    rect: Rect,
    (width, height): (u32, u32),
    rgb: &[u8],
    scale: f64,
    clip: Option<&Mask>,
) {
    let (l, t, r, b) = rect.sides();
    let device = rect.scaled(scale);
    let whole = device.map(f64::round);
    let near = |v: f64, w: f64| (v - w).abs() < 1e-6;
    let aligned = near(device.left, whole.left)
        && near(device.top, whole.top)
        && near(device.right, whole.right)
        && near(device.bottom, whole.bottom)
        && whole.width() == f64::from(width)
        && whole.height() == f64::from(height);
    if aligned {
        let (x0, y0) = (whole.left as i64, whole.top as i64);
        let (w, h) = (i64::from(width), i64::from(height));
        let (tw, th) = (i64::from(target.width()), i64::from(target.height()));
        let mask = clip.map(Mask::data);
        let pixels = target.data_mut();
        for y in y0.max(0)..(y0 + h).min(th) {
            for x in x0.max(0)..(x0 + w).min(tw) {
                let s = 3 * ((y - y0) * w + (x - x0)) as usize;
                let d = (y * tw + x) as usize;
                // Opaque source over the target by the clip's coverage, premultiplied.
                let a = u32::from(mask.map_or(255, |m| m[d]));
                if a == 0 {
                    continue;
                }
                let source = [rgb[s], rgb[s + 1], rgb[s + 2], 255];
                for c in 0..4 {
                    let below = u32::from(pixels[4 * d + c]) * (255 - a);
                    pixels[4 * d + c] = ((u32::from(source[c]) * a + below + 127) / 255) as u8;
                }
            }
        }
        return;
    }
    let Some(mut picture) = Pixmap::new(width, height) else {
        return;
    };
    for (out, p) in picture
        .data_mut()
        .chunks_exact_mut(4)
        .zip(rgb.chunks_exact(3))
    {
        out.copy_from_slice(&[p[0], p[1], p[2], 255]);
    }
    let Some(area) = tiny_skia::Rect::from_ltrb(l as f32, t as f32, r as f32, b as f32) else {
        return;
    };
    let placed = Transform::from_row(
        ((r - l) / f64::from(width)) as f32,
        0.0,
        0.0,
        ((b - t) / f64::from(height)) as f32,
        l as f32,
        t as f32,
    );
    let paint = Paint {
        shader: Pattern::new(
            picture.as_ref(),
            SpreadMode::Pad,
            FilterQuality::Nearest,
            1.0,
            placed,
        ),
        anti_alias: true,
        ..Paint::default()
    };
    let base = Transform::from_scale(scale as f32, scale as f32);
    target.fill_rect(area, &paint, base, clip);
}

/// Strokes `path` thinner than a device pixel as anti-aliased lines (Wu's: each step
/// along the major axis shares `width` of coverage between the two pixels across the
/// line). tiny-skia sends each such pixel through its whole pipeline, 8× slower here,
/// and a trail is thousands of pixels long every frame.
fn hairline(target: &mut PixmapMut<'_>, path: &Path, color: Color, width: f64, scale: f64) {
    let (w, h) = (target.width() as i64, target.height() as i64);
    let strength = width.clamp(0.0, 1.0) * color.a;
    let source = [f64::from(color.r), f64::from(color.g), f64::from(color.b)];
    let pixels = target.data_mut();
    let mut plot = |x: i64, y: i64, coverage: f64| {
        if x < 0 || y < 0 || x >= w || y >= h {
            return;
        }
        let a = coverage * strength;
        let i = 4 * (y * w + x) as usize;
        // Premultiplied source over destination.
        for c in 0..3 {
            let d = f64::from(pixels[i + c]);
            pixels[i + c] = (source[c] * a + d * (1.0 - a) + 0.5) as u8;
        }
        let d = f64::from(pixels[i + 3]);
        pixels[i + 3] = (255.0 * a + d * (1.0 - a) + 0.5) as u8;
    };
    let mut segment = |(x0, y0): Point, (x1, y1): Point| {
        // Pixel centres are at i + ½.
        let (x0, y0, x1, y1) = (
            x0 * scale - 0.5,
            y0 * scale - 0.5,
            x1 * scale - 0.5,
            y1 * scale - 0.5,
        );
        let steep = (y1 - y0).abs() > (x1 - x0).abs();
        let (a0, b0, a1, b1) = if steep {
            (y0, x0, y1, x1)
        } else {
            (x0, y0, x1, y1)
        };
        let (a0, b0, a1, b1) = if a0 > a1 {
            (a1, b1, a0, b0)
        } else {
            (a0, b0, a1, b1)
        };
        let slope = if a1 > a0 { (b1 - b0) / (a1 - a0) } else { 0.0 };
        // Steps at whole major coordinates in [a0, a1): joined segments share no pixel.
        let first = a0.ceil() as i64;
        let last = a1.ceil() as i64;
        for a in first..last {
            let b = b0 + slope * (a as f64 - a0);
            let below = b.floor();
            let fraction = b - below;
            let (b_low, b_high) = (below as i64, below as i64 + 1);
            if steep {
                plot(b_low, a, 1.0 - fraction);
                plot(b_high, a, fraction);
            } else {
                plot(a, b_low, 1.0 - fraction);
                plot(a, b_high, fraction);
            }
        }
    };
    let mut current: Option<Point> = None;
    let mut start: Option<Point> = None;
    for s in &path.segments {
        match *s {
            Segment::Move(p) => {
                current = Some(p);
                start = Some(p);
            }
            Segment::Line(p) | Segment::Quad(_, p) | Segment::Cubic(_, _, p) => {
                if let Some(c) = current {
                    segment(c, p);
                }
                current = Some(p);
            }
            Segment::Close => {
                if let (Some(c), Some(s)) = (current, start) {
                    segment(c, s);
                }
                current = start;
            }
        }
    }
}

/// `path` (logical px) put on the device-pixel grid at `scale`, as matplotlib's Agg snaps
/// frames, ticks and grid lines: with its width rounded to whole device pixels (at least
/// one; Agg keeps a fractional width and lets a faint fringe show), a line of odd width is
/// centred on a pixel centre and one of even width on a pixel edge, so it covers whole
/// pixel rows or columns. Butt (and round, drawn butt) ends go to pixel edges, square ends
/// to the same grid as the line. Returns the path in device px, its width and cap; `None`
/// (drawn as it is) unless every segment is a straight horizontal or vertical line.
fn snapped(path: &Path, stroke: &Stroke, scale: f64) -> Option<(Path, f64, Cap)> {
    let width = (stroke.width * scale).round().max(1.0);
    let offset = if width % 2.0 == 1.0 { 0.5 } else { 0.0 };
    let grid = |v: f64| (v * scale - offset + 0.5).floor() + offset;
    let edge = |v: f64| (v * scale + 0.5).floor();
    let cap = match stroke.cap {
        Cap::Square => Cap::Square,
        Cap::Butt | Cap::Round => Cap::Butt,
    };
    let aligned = |(x0, y0): Point, (x1, y1): Point| {
        let tiny = 1e-9 * (1.0 + x0.abs().max(y0.abs()));
        (x1 - x0).abs() <= tiny || (y1 - y0).abs() <= tiny
    };
    // Subpaths as their points and whether they are closed.
    let mut subpaths: Vec<(Vec<Point>, bool)> = Vec::new();
    for s in &path.segments {
        match *s {
            Segment::Move(p) => subpaths.push((vec![p], false)),
            Segment::Line(p) => {
                let (points, _) = subpaths.last_mut()?;
                if !aligned(*points.last()?, p) {
                    return None;
                }
                points.push(p);
            }
            Segment::Close => {
                let (points, closed) = subpaths.last_mut()?;
                if !aligned(*points.last()?, points[0]) {
                    return None;
                }
                *closed = true;
            }
            Segment::Quad(..) | Segment::Cubic(..) => return None,
        }
    }
    if stroke.dash.is_some() {
        return None;
    }
    let mut out = Path::new();
    for (points, closed) in subpaths {
        let n = points.len();
        for (i, &(x, y)) in points.iter().enumerate() {
            let (mut sx, mut sy) = (grid(x), grid(y));
            // An open end of a butt line ends on a pixel edge along the line.
            let neighbour = match i {
                _ if closed || cap != Cap::Butt || n < 2 => None,
                0 => Some(points[1]),
                _ if i + 1 == n => Some(points[n - 2]),
                _ => None,
            };
            if let Some((nx, ny)) = neighbour {
                if (ny - y).abs() <= (nx - x).abs() {
                    sx = edge(x);
                } else {
                    sy = edge(y);
                }
            }
            if i == 0 {
                out.move_to((sx, sy));
            } else {
                out.line_to((sx, sy));
            }
        }
        if closed {
            out.close();
        }
    }
    Some((out, width, cap))
}

/// The area (device px) a snapped stroke of `path` covers at `scale`, to be filled: `None`
/// where the path is not snapped (see [`snapped`]).
pub(crate) fn snapped_area(path: &Path, stroke: &Stroke, scale: f64) -> Option<Path> {
    let (path, width, cap) = snapped(path, stroke, scale)?;
    Some(outline(&path, width, cap))
}

/// The area a stroke of `width` covers along `path` (horizontal and vertical lines only),
/// as one rectangle per segment, all wound alike: each reaches half the width past its
/// ends at corners, on closed paths and with square caps (a miter join of right angles).
fn outline(path: &Path, width: f64, cap: Cap) -> Path {
    let half = 0.5 * width;
    let mut out = Path::new();
    let mut rect = |(x0, y0): Point, (x1, y1): Point, start: f64, end: f64| {
        let (dx, dy) = (x1 - x0, y1 - y0);
        let length = dx.hypot(dy);
        if length == 0.0 {
            return;
        }
        let (ux, uy) = (dx / length, dy / length);
        let (a, b) = (
            (x0 - ux * start, y0 - uy * start),
            (x1 + ux * end, y1 + uy * end),
        );
        let (nx, ny) = (-uy * half, ux * half);
        let (l, r) = (a.0.min(b.0) - nx.abs(), a.0.max(b.0) + nx.abs());
        let (t, bottom) = (a.1.min(b.1) - ny.abs(), a.1.max(b.1) + ny.abs());
        out.segments.extend(Path::rect(l, t, r, bottom).segments);
    };
    let cap_reach = if cap == Cap::Square { half } else { 0.0 };
    let mut points: Vec<Point> = Vec::new();
    let mut flush = |points: &mut Vec<Point>, closed: bool| {
        let n = points.len();
        if closed && n > 1 {
            for i in 0..n {
                rect(points[i], points[(i + 1) % n], half, half);
            }
        } else {
            for i in 1..n {
                let start = if i == 1 { cap_reach } else { half };
                let end = if i + 1 == n { cap_reach } else { half };
                rect(points[i - 1], points[i], start, end);
            }
        }
        points.clear();
    };
    for s in &path.segments {
        match *s {
            Segment::Move(p) => {
                flush(&mut points, false);
                points.push(p);
            }
            Segment::Line(p) | Segment::Quad(_, p) | Segment::Cubic(_, _, p) => points.push(p),
            Segment::Close => flush(&mut points, true),
        }
    }
    flush(&mut points, false);
    out
}

/// The RGB bytes of an opaque pixmap (its alpha dropped).
pub fn rgb(pixmap: &Pixmap) -> Vec<u8> {
    pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn picture(rect: Rect, scale: f64) -> Pixmap {
        let mut scene = Scene::new(10.0, 10.0);
        // 4 × 2 pixels: a red and a blue column pair, the lower row green.
        let rgb = [
            [255, 0, 0],
            [255, 0, 0],
            [0, 0, 255],
            [0, 0, 255],
            [0, 255, 0],
            [0, 255, 0],
            [0, 255, 0],
            [0, 255, 0],
        ]
        .concat();
        scene.items.push(Item::Image {
            rect,
            width: 4,
            height: 2,
            rgb,
        });
        render(&scene, scale, Cancel::never()).unwrap()
    }

    fn at(pixmap: &Pixmap, x: u32, y: u32) -> [u8; 4] {
        let c = pixmap.pixel(x, y).unwrap();
        [c.red(), c.green(), c.blue(), c.alpha()]
    }

    #[test]
    fn an_image_on_whole_device_pixels_is_copied_pixel_for_pixel() {
        // 2 logical px at scale 2 is 4 device px: each image pixel one device pixel.
        let pixmap = picture(Rect::new(1.0, 2.0, 3.0, 3.0), 2.0);
        assert_eq!(at(&pixmap, 2, 4), [255, 0, 0, 255]);
        assert_eq!(at(&pixmap, 4, 4), [0, 0, 255, 255]);
        assert_eq!(at(&pixmap, 5, 5), [0, 255, 0, 255]);
        assert_eq!(at(&pixmap, 6, 4)[3], 0);
        assert_eq!(at(&pixmap, 1, 4)[3], 0);
    }

    #[test]
    fn a_stretched_image_keeps_flat_pixels() {
        // Each image pixel two device pixels wide and tall: no smoothing between them.
        let pixmap = picture(Rect::new(0.0, 0.0, 8.0, 4.0), 1.0);
        assert_eq!(at(&pixmap, 3, 1), [255, 0, 0, 255]);
        assert_eq!(at(&pixmap, 4, 1), [0, 0, 255, 255]);
        assert_eq!(at(&pixmap, 4, 2), [0, 255, 0, 255]);
    }

    #[test]
    fn a_clipped_image_is_drawn_inside_the_clip_only() {
        let mut scene = Scene::new(4.0, 4.0);
        scene
            .items
            .push(Item::Clip(Some(Rect::new(0.0, 0.0, 2.0, 4.0))));
        scene.items.push(Item::Image {
            rect: Rect::new(0.0, 0.0, 4.0, 4.0),
            width: 4,
            height: 4,
            rgb: vec![200; 48],
        });
        let pixmap = render(&scene, 1.0, Cancel::never()).unwrap();
        assert_eq!(at(&pixmap, 1, 1), [200, 200, 200, 255]);
        assert_eq!(at(&pixmap, 2, 1)[3], 0);
    }
}
