//! Layout apart from data: the plot frames and legend boxes of two pictures, found in
//! their pixels, say whether a difference is the layout's (a plot resized, a legend moved)
//! or the data's, and the difference picture colours the two apart.
//!
//! Found in the pixels, not read from the renderer, so that a baseline rendered by any
//! earlier armsim is read the same way. A plot frame is a rectangle of four straight runs
//! of the spines' dark ink ([`style::INK`](crate::draw::style::INK)); a legend box one of
//! its edge's light grey ([`style::LEGEND_EDGE`](crate::draw::style::LEGEND_EDGE), as
//! antialiasing leaves it over white). Cheap: one pass for runs, then pairs of runs.

use image::RgbaImage;

use crate::geometry::Rect;

/// The boxes found in one picture.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Boxes {
    /// Plot frames (spines), device px, every side inclusive (the spines' own pixels),
    /// largest first.
    pub plots: Vec<Rect<u32>>,
    /// Legend boxes, device px, every side inclusive, largest first.
    pub legends: Vec<Rect<u32>>,
}

/// The shortest edge of a box, px.
const MIN_SIDE: u32 = 24;
/// The largest picture whose boxes are looked for, px (a 300 dpi figure of 183 × 247 mm
/// has 5.6 M): beyond it `diff` says nothing of the layout, and stays as fast as before.
pub const MAX_PIXELS: u64 = 40_000_000;
/// How far two edges may be apart and be one (antialiasing spreads a line over two px).
const SLACK: u32 = 2;

fn luma(p: &[u8]) -> f64 {
    // Over white, as the pictures are shown.
    let a = f64::from(p[3]) / 255.0;
    let c = |v: u8| f64::from(v) * a + 255.0 * (1.0 - a);
    0.299 * c(p[0]) + 0.587 * c(p[1]) + 0.114 * c(p[2])
}

fn grey(p: &[u8]) -> bool {
    let max = p[0].max(p[1]).max(p[2]);
    let min = p[0].min(p[1]).min(p[2]);
    max - min <= 12
}

/// The spines' ink: dark grey.
fn is_spine(p: &[u8]) -> bool {
    grey(p) && luma(p) < 90.0
}

/// A legend box's edge: light grey (204 at full cover, lighter where antialiased).
fn is_legend_edge(p: &[u8]) -> bool {
    grey(p) && (185.0..=242.0).contains(&luma(p))
}

/// The plot frames and legend boxes of `image` (none beyond [`MAX_PIXELS`]).
pub fn find(image: &RgbaImage) -> Boxes {
    if u64::from(image.width()) * u64::from(image.height()) > MAX_PIXELS {
        return Boxes::default();
    }
    Boxes {
        plots: rectangles(image, is_spine, true),
        legends: rectangles(image, is_legend_edge, false),
    }
}

/// Rectangles whose four edges are runs of pixels `ink` accepts, at least [`MIN_SIDE`] px a
/// side, without repeats, largest first; with `ticks`, rows are first cut back to the sides
/// they meet ([`trim_ticks`]: frames have ticks, legend boxes none, and a grid's lines,
/// the legend edge's grey too, cut back to its outermost lines would make boxes of its
/// cells).
fn rectangles(image: &RgbaImage, ink: fn(&[u8]) -> bool, ticks: bool) -> Vec<Rect<u32>> {
    let (w, h) = image.dimensions();
    let rows = bands(h, w, |y, x| ink(&image.get_pixel(x, y).0));
    let columns = bands(w, h, |x, y| ink(&image.get_pixel(x, y).0));
    if rows.len() > MAX_BANDS || columns.len() > MAX_BANDS {
        // Not a figure of lines (a photograph, noise): no boxes to tell.
        return Vec::new();
    }
    let near = |a: u32, b: u32| a.abs_diff(b) <= SLACK;
    // A side at `x` covering `top..=bottom`, give or take the slack at both ends.
    let side = |x: u32, top: u32, bottom: u32| {
        columns.iter().any(|b| {
            b.across.0 <= x + SLACK
                && b.across.1 + SLACK >= x
                && b.along.0 <= top + SLACK
                && b.along.1 + SLACK >= bottom
        })
    };
    // Pairs of bands that start within the slack of each other: sorted by start, each band
    // is paired only with the few that follow it there.
    let mut rows = rows;
    if ticks {
        trim_ticks(&mut rows, &columns);
    }
    rows.sort_by_key(|b| (b.along, b.across));
    let mut found: Vec<Rect<u32>> = Vec::new();
    for (i, one) in rows.iter().enumerate() {
        let (l, r) = one.along;
        for other in rows[i + 1..].iter().take_while(|b| b.along.0 <= l + SLACK) {
            let (l2, r2) = other.along;
            let top = one.across.0.min(other.across.0);
            let bottom = one.across.1.max(other.across.1);
            let apart = one.across.1 < other.across.0 || other.across.1 < one.across.0;
            if !apart || bottom < top + MIN_SIDE || !near(r, r2) {
                continue;
            }
            if side(l.min(l2), top, bottom) && side(r.max(r2), top, bottom)
                || side(l.max(l2), top, bottom) && side(r.min(r2), top, bottom)
            {
                let rect = Rect::new(l.min(l2), top, r.max(r2), bottom);
                let same = |o: &Rect<u32>| {
                    near(o.left, rect.left)
                        && near(o.top, rect.top)
                        && near(o.right, rect.right)
                        && near(o.bottom, rect.bottom)
                };
                if !found.iter().any(same) {
                    found.push(rect);
                }
            }
        }
    }
    found.sort_by_key(|r| std::cmp::Reverse(area(r)));
    found
}

/// Rows cut back to the frame they are the top or bottom of. Where an axis has a tick at
/// a corner of its frame (a y range from −10 to 10 ticked at both ends, ticks outside),
/// the tick continues the spine's row past the frame's side, so the row starts at the
/// tick's end, where no side is. Such an end is moved in to the outermost side that meets
/// the row within a quarter of its length (a column band of the same ink through the
/// row's lines); a row with no such side is left as it is.
fn trim_ticks(rows: &mut [Band], columns: &[Band]) {
    let mut by_left: Vec<&Band> = columns.iter().collect();
    by_left.sort_by_key(|c| c.across.0);
    let mut by_right: Vec<&Band> = columns.iter().collect();
    by_right.sort_by_key(|c| c.across.1);
    for row in rows.iter_mut() {
        let (l, r) = row.along;
        let reach = (r - l) / 4;
        let meets =
            |c: &Band| c.along.0 <= row.across.0 + SLACK && c.along.1 + SLACK >= row.across.1;
        // The outermost side from each end inwards; one within the slack of the end keeps it.
        let start = by_left.partition_point(|c| c.across.0 < l.saturating_sub(SLACK));
        let left = by_left[start..]
            .iter()
            .take_while(|c| c.across.0 <= l + reach)
            .find(|c| meets(c))
            .map_or(l, |c| {
                if c.across.0 <= l + SLACK {
                    l
                } else {
                    c.across.0
                }
            });
        let end = by_right.partition_point(|c| c.across.1 <= r + SLACK);
        let right = by_right[..end]
            .iter()
            .rev()
            .take_while(|c| c.across.1 + reach >= r)
            .find(|c| meets(c))
            .map_or(r, |c| {
                if c.across.1 + SLACK >= r {
                    r
                } else {
                    c.across.1
                }
            });
        row.along = (left, right);
    }
}

/// The most bands of one direction a picture may have for its boxes to be looked for.
const MAX_BANDS: usize = 20_000;

/// A straight line of ink: runs of at least [`MIN_SIDE`] px along one direction, the same
/// run on neighbouring lines merged into one band (a line drawn 2 px wide, a filled block).
#[derive(Debug, Clone, Copy)]
struct Band {
    /// From, to along the run, px (inclusive).
    along: (u32, u32),
    /// From, to across it: the first and last line it is on (inclusive).
    across: (u32, u32),
}

/// The bands of a picture `lines` lines of `length` px, `ink(line, position)`.
fn bands(lines: u32, length: u32, ink: impl Fn(u32, u32) -> bool) -> Vec<Band> {
    let mut done: Vec<Band> = Vec::new();
    let mut open: std::collections::HashMap<(u32, u32), Band> = Default::default();
    for line in 0..lines {
        let mut next: std::collections::HashMap<(u32, u32), Band> = Default::default();
        let mut at = 0;
        while at < length {
            if !ink(line, at) {
                at += 1;
                continue;
            }
            let start = at;
            while at < length && ink(line, at) {
                at += 1;
            }
            if at - start >= MIN_SIDE {
                let along = (start, at - 1);
                let band = match open.remove(&along) {
                    Some(band) => Band {
                        across: (band.across.0, line),
                        ..band
                    },
                    None => Band {
                        along,
                        across: (line, line),
                    },
                };
                next.insert(along, band);
            }
        }
        done.extend(open.into_values());
        if done.len() > MAX_BANDS {
            return done;
        }
        open = next;
    }
    done.extend(open.into_values());
    done
}

/// Pixels of `r`, its sides included.
fn area(r: &Rect<u32>) -> u64 {
    u64::from(r.width() + 1) * u64::from(r.height() + 1)
}

fn same_rect(a: &Rect<u32>, b: &Rect<u32>) -> bool {
    [
        a.left.abs_diff(b.left),
        a.top.abs_diff(b.top),
        a.right.abs_diff(b.right),
        a.bottom.abs_diff(b.bottom),
    ]
    .iter()
    .all(|d| *d <= SLACK)
}

fn same_set(a: &[Rect<u32>], b: &[Rect<u32>]) -> bool {
    a.len() == b.len() && a.iter().all(|r| b.iter().any(|s| same_rect(r, s)))
}

fn inside(r: &Rect<u32>, x: u32, y: u32) -> bool {
    (r.left..=r.right).contains(&x) && (r.top..=r.bottom).contains(&y)
}

fn size(r: &Rect<u32>) -> String {
    format!(
        "{}×{} px at ({}, {})",
        r.width() + 1,
        r.height() + 1,
        r.left,
        r.top
    )
}

/// Where `legend` is with respect to `plots`: inside one, or beside them.
fn place(legend: &Rect<u32>, plots: &[Rect<u32>]) -> &'static str {
    let (centre_x, centre_y) = (
        (legend.left + legend.right) / 2,
        (legend.top + legend.bottom) / 2,
    );
    if plots.iter().any(|p| inside(p, centre_x, centre_y)) {
        return "inside the plot";
    }
    let Some(p) = plots.first() else {
        return "";
    };
    if legend.top > p.bottom {
        "below the plot"
    } else if legend.bottom < p.top {
        "above the plot"
    } else if legend.left > p.right {
        "right of the plot"
    } else {
        "left of the plot"
    }
}

/// What the layouts of `baseline` and `new` (same size) say about where they differ, in
/// one sentence; `None` when neither has a plot frame or a legend box, or they do not
/// differ. `tolerance` is the RMS on 0–255 under which the rest counts as unchanged.
pub fn explain(baseline: &RgbaImage, new: &RgbaImage, tolerance: f64) -> Option<String> {
    let (a, b) = (find(baseline), find(new));
    if a.plots.is_empty() && b.plots.is_empty() && a.legends.is_empty() && b.legends.is_empty() {
        return None;
    }
    let legends_moved = !same_set(&a.legends, &b.legends);
    if !same_set(&a.plots, &b.plots) {
        return Some(layout_changed(&a, &b, legends_moved));
    }
    let changed = ChangedPixels::count(baseline, new, &a, &b);
    let total = changed.data + changed.legend + changed.outside;
    if total == 0 {
        return None;
    }
    let share = |n: u64| 100.0 * n as f64 / total as f64;
    if legends_moved {
        let verdict = if changed.rms_outside_legends <= tolerance {
            "only the legend moved"
        } else {
            "the legend moved and the data changed"
        };
        return Some(format!(
            "{verdict}: {}; outside the legend boxes RMS {}",
            legend_move(&a, &b),
            crate::publish::html::number(changed.rms_outside_legends)
        ));
    }
    if share(changed.legend) >= 80.0 {
        return Some(format!(
            "the difference is in the legend box ({:.0} % of changed pixels)",
            share(changed.legend)
        ));
    }
    Some(format!(
        "same layout: {:.0} % of changed pixels in the plot (data), {:.0} % in legends, {:.0} % \
         outside the plot (labels, ticks)",
        share(changed.data),
        share(changed.legend),
        share(changed.outside)
    ))
}

/// `legend 71×31 px at (200, 30) inside the plot → none`: the first legend box of each.
fn legend_move(a: &Boxes, b: &Boxes) -> String {
    let one = |boxes: &Boxes| {
        boxes.legends.first().map_or_else(
            || "none".to_string(),
            |l| format!("{} {}", size(l), place(l, &boxes.plots)),
        )
    };
    format!("legend {} → {}", one(a), one(b))
}

/// The sentence for plot frames that moved, resized, came or went.
fn layout_changed(a: &Boxes, b: &Boxes, legends_moved: bool) -> String {
    let mut words = vec![];
    for (p, q) in a.plots.iter().zip(&b.plots) {
        if !same_rect(p, q) {
            words.push(format!("plot {} → {}", size(p), size(q)));
        }
    }
    if a.plots.len() != b.plots.len() {
        words.push(format!("{} plots → {}", a.plots.len(), b.plots.len()));
    }
    if legends_moved {
        words.push(legend_move(a, b));
    }
    let cause = if legends_moved { " (legend moved)" } else { "" };
    format!(
        "layout changed{cause}: {}; the data cannot be compared pixel by pixel (the \
         difference picture outlines the baseline's boxes in blue, the new in orange)",
        words.join("; ")
    )
}

/// Where the changed pixels of two pictures with the same plot frames are.
struct ChangedPixels {
    /// Inside a plot frame, outside every legend box.
    data: u64,
    /// Inside a legend box (of either picture).
    legend: u64,
    /// Outside the plots and the legend boxes (labels, ticks).
    outside: u64,
    /// RMS on 0–255 over the pixels outside every legend box.
    rms_outside_legends: f64,
}

impl ChangedPixels {
    fn count(baseline: &RgbaImage, new: &RgbaImage, a: &Boxes, b: &Boxes) -> Self {
        let legends: Vec<Rect<u32>> = a.legends.iter().chain(&b.legends).copied().collect();
        let (mut data, mut legend, mut outside) = (0u64, 0u64, 0u64);
        let mut outside_legends = super::compare::Sums::default();
        let mut pixels_outside_legends = 0u64;
        for (x, y, p) in baseline.enumerate_pixels() {
            let q = new.get_pixel(x, y);
            let in_legend = legends.iter().any(|l| inside(l, x, y));
            if !in_legend {
                outside_legends.account(&p.0, &q.0, 1);
                pixels_outside_legends += 1;
            }
            if p == q {
                continue;
            }
            if in_legend {
                legend += 1;
            } else if a.plots.iter().any(|r| inside(r, x, y)) {
                data += 1;
            } else {
                outside += 1;
            }
        }
        Self {
            data,
            legend,
            outside,
            rms_outside_legends: outside_legends.rms(pixels_outside_legends),
        }
    }
}

/// Where two same-sized pictures differ, layout apart from data:
/// - the same plot frames in the same places: changed pixels inside a plot (outside legend
///   boxes) in red, those in a legend box or outside the plots in blue, over the baseline
///   faded to grey;
/// - plot frames that moved or resized (the layout changed, so no pixel compares with its
///   counterpart): the new picture faded to grey, no pixel marked;
/// - no plot frame: every changed pixel red ([`super::raster::difference_image`]).
///
/// The baseline's plot frames and legend boxes are outlined in blue, the new ones in orange.
pub fn difference_image(baseline: &RgbaImage, new: &RgbaImage) -> RgbaImage {
    let (a, b) = (find(baseline), find(new));
    let moved = !same_set(&a.plots, &b.plots);
    let mut out = if moved {
        // Against itself: the faded picture with nothing marked.
        super::raster::difference_image(new, new)
    } else {
        super::raster::difference_image(baseline, new)
    };
    let legends: Vec<Rect<u32>> = a.legends.iter().chain(&b.legends).copied().collect();
    if !a.plots.is_empty() && !moved {
        for (x, y, o) in out.enumerate_pixels_mut() {
            let (p, q) = (baseline.get_pixel(x, y), new.get_pixel(x, y));
            if p == q {
                continue;
            }
            let data =
                a.plots.iter().any(|r| inside(r, x, y)) && !legends.iter().any(|l| inside(l, x, y));
            if !data {
                // Red to blue, at the same strength.
                o.0 = [o.0[2], o.0[1], o.0[0], 255];
            }
        }
    }
    let mut outline = |r: &Rect<u32>, colour: [u8; 4]| {
        for x in r.left..=r.right {
            for y in [r.top, r.bottom] {
                out.put_pixel(x, y, image::Rgba(colour));
            }
        }
        for y in r.top..=r.bottom {
            for x in [r.left, r.right] {
                out.put_pixel(x, y, image::Rgba(colour));
            }
        }
    };
    const BASELINE: [u8; 4] = [31, 95, 168, 255];
    const NEW: [u8; 4] = [230, 120, 0, 255];
    for r in a.plots.iter().chain(&a.legends) {
        outline(r, BASELINE);
    }
    for r in b.plots.iter().chain(&b.legends) {
        outline(r, NEW);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A white picture with a plot frame and a legend box drawn as armsim draws them.
    fn picture(legend: Rect<u32>, plot: Rect<u32>) -> RgbaImage {
        let mut image = RgbaImage::from_pixel(300, 200, image::Rgba([255, 255, 255, 255]));
        let mut rect = |r: Rect<u32>, c: [u8; 4]| {
            for x in r.left..=r.right {
                image.put_pixel(x, r.top, image::Rgba(c));
                image.put_pixel(x, r.bottom, image::Rgba(c));
            }
            for y in r.top..=r.bottom {
                image.put_pixel(r.left, y, image::Rgba(c));
                image.put_pixel(r.right, y, image::Rgba(c));
            }
        };
        rect(plot, [34, 34, 34, 255]);
        rect(legend, [204, 204, 204, 255]);
        // A grid line through the plot, the legend's colour: not a box.
        for x in plot.left + 1..plot.right {
            image.put_pixel(x, 100, image::Rgba([230, 230, 230, 255]));
        }
        // Some "data": a diagonal, and legend text.
        for k in 0..60 {
            image.put_pixel(
                plot.left + 20 + k,
                plot.top + 20 + k,
                image::Rgba([0, 114, 178, 255]),
            );
        }
        for x in legend.left + 5..legend.left + 25 {
            image.put_pixel(x, legend.top + 8, image::Rgba([34, 34, 34, 255]));
        }
        image
    }

    #[test]
    fn frames_and_legend_boxes_are_found_and_a_moved_legend_is_told() {
        let plot = Rect::new(40, 20, 280, 170);
        let a = picture(Rect::new(200, 30, 270, 60), plot);
        let boxes = find(&a);
        assert_eq!(boxes.plots, vec![plot]);
        assert_eq!(boxes.legends, vec![Rect::new(200, 30, 270, 60)]);
        let b = picture(Rect::new(50, 130, 120, 160), plot);
        let said = explain(&a, &b, 0.0).unwrap();
        assert!(said.starts_with("only the legend moved"), "{said}");
        assert!(
            said.contains("71×31 px at (200, 30) inside the plot"),
            "{said}"
        );
        // The plot itself resized (its legend now outside): the layout changed.
        let c = picture(Rect::new(40, 170, 200, 198), Rect::new(40, 20, 280, 165));
        let said = explain(&a, &c, 0.0).unwrap();
        assert!(said.starts_with("layout changed (legend moved)"), "{said}");
        assert!(said.contains("below the plot"), "{said}");
        // The difference picture: legend pixels blue, not red, when the plot stayed.
        let d = difference_image(&a, &b);
        let p = d.get_pixel(205, 38);
        assert!(p[2] > p[0] + 40, "{p:?}");
    }

    #[test]
    fn ticks_at_a_frames_corners_do_not_hide_it() {
        // Ticks outside the frame at its corners (the y axis ticked at both ends, the x
        // axis at its left end), 2 px thick as armsim draws them at 300 dpi, and one at
        // a single corner of a second frame.
        let plot = Rect::new(60, 20, 280, 170);
        let mut image = picture(Rect::new(200, 30, 270, 60), plot);
        let ink = image::Rgba([34, 34, 34, 255]);
        for (x, y) in [(60 - 12, 20), (60 - 12, 169), (60, 170)] {
            for k in 0..12 {
                for w in 0..2 {
                    if y == 170 {
                        image.put_pixel(x + w, y + k, ink);
                    } else {
                        image.put_pixel(x + k, y + w, ink);
                    }
                }
            }
        }
        // A grid in the legend edge's grey across the plot: its cells are no legend boxes.
        let grid = image::Rgba([230, 230, 230, 255]);
        for x in plot.left + 1..plot.right {
            for y in [50, 140] {
                image.put_pixel(x, y, grid);
            }
        }
        for y in plot.top + 1..plot.bottom {
            for x in [80, 170, 260] {
                image.put_pixel(x, y, grid);
            }
        }
        let boxes = find(&image);
        assert_eq!(boxes.plots, vec![plot]);
        assert_eq!(boxes.legends, vec![Rect::new(200, 30, 270, 60)]);
        let mut small = RgbaImage::from_pixel(200, 120, image::Rgba([255, 255, 255, 255]));
        let frame = Rect::new(40, 10, 180, 100);
        for x in frame.left..=frame.right {
            small.put_pixel(x, frame.top, ink);
            small.put_pixel(x, frame.bottom, ink);
        }
        for y in frame.top..=frame.bottom {
            small.put_pixel(frame.left, y, ink);
            small.put_pixel(frame.right, y, ink);
        }
        for k in 1..10 {
            small.put_pixel(frame.left - k, frame.top, ink);
        }
        assert_eq!(find(&small).plots, vec![frame]);
    }

    #[test]
    fn changed_data_in_the_same_layout_is_counted_as_data() {
        let plot = Rect::new(40, 20, 280, 170);
        let a = picture(Rect::new(200, 30, 270, 60), plot);
        let mut b = a.clone();
        for k in 0..40 {
            b.put_pixel(100 + k, 120, image::Rgba([213, 94, 0, 255]));
        }
        let said = explain(&a, &b, 0.0).unwrap();
        assert!(
            said.starts_with("same layout: 100 % of changed pixels in the plot"),
            "{said}"
        );
        let d = difference_image(&a, &b);
        let p = d.get_pixel(110, 120);
        assert!(p[0] > p[2] + 40, "data stays red: {p:?}");
        assert_eq!(explain(&a, &a, 0.0), None);
    }
}
