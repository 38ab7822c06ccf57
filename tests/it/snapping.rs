//! Issue 19, part 4, measured on what the real binary writes: frames and ticks on whole
//! device pixels as matplotlib's Agg snaps them (at scales 1, 1.5 and 2), colour bars as one
//! continuous gradient (PNG, PDF, SVG), and time axes with matplotlib's 5 % x margin.

use crate::common;

use std::path::{Path, PathBuf};

/// Figure 2 of the paper (scenarios/damped_driven.toml) with one phase output.
fn phase_scenario(file: &str, scale: f64) -> String {
    format!(
        r#"title = "Damped-driven 1-joint problem"
duration = 20.0
fps = 30

[[joints]]
length = 5.0
mass = 1.0
friction = 0.5
torque = 50.0
angle = 0.0
velocity = 0.0

[[outputs]]
kind = "phase"
file = "{file}"
size = [800, 600]
scale = {scale}
theta = [-2.0, 30.0]
omega = [-4.0, 7.0]
arrows = [32, 22]
trajectories = [
  {{ angle = 0.0, velocity = 0.0 }},
  {{ angle = 0.0, velocity = -3.0 }},
  {{ angle = 0.0, velocity = 4.8 }},
]
"#
    )
}

/// Renders scenario `text` through the binary; the folder and the path of `file` in it.
fn render(text: &str, file: &str) -> (tempfile::TempDir, PathBuf) {
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("fig.toml");
    std::fs::write(&input, text).unwrap();
    let out = folder.path().join("out");
    common::render(&input, &out).assert().success();
    let path = out.join("fig").join(file);
    assert!(path.exists(), "{} not written", path.display());
    (folder, path)
}

struct Image {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn open(path: &Path) -> Self {
        let image = image::open(path).unwrap().to_rgb8();
        Self {
            width: image.width() as usize,
            height: image.height() as usize,
            rgb: image.into_raw(),
        }
    }

    fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        let i = 3 * (y * self.width + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Grey pixels (the ink, its blends with white, the grid) as their level; coloured
    /// ones (data, arrows, the colour bar) as `None`.
    fn grey(&self, x: usize, y: usize) -> Option<u8> {
        let [r, g, b] = self.pixel(x, y);
        let (lo, hi) = (r.min(g).min(b), r.max(g).max(b));
        (hi - lo <= 6).then_some(hi)
    }

    fn dark(&self, x: usize, y: usize) -> bool {
        self.grey(x, y).is_some_and(|v| v < 200)
    }

    fn coloured(&self, x: usize, y: usize) -> bool {
        let [r, g, b] = self.pixel(x, y);
        r.max(g).max(b) - r.min(g).min(b) > 40
    }
}

/// The ink's grey level (style::INK), what a fully covered frame pixel is.
const INK: u8 = 34;

/// Runs of dark grey pixels along a line of `length` pixels read by `at`: (start, length).
fn dark_runs(length: usize, at: impl Fn(usize) -> bool) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut start = None;
    for i in 0..=length {
        let dark = i < length && at(i);
        match (dark, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                runs.push((s, i - s));
                start = None;
            }
            _ => {}
        }
    }
    runs
}

/// The plot's frame: the first and last columns and rows (device px) where a dark line
/// crosses at least 60 % of the image: (left, top, right, bottom), each the line's first
/// pixel.
fn frame(image: &Image) -> (usize, usize, usize, usize) {
    let columns: Vec<usize> = (0..image.width)
        .filter(|&x| {
            (0..image.height).filter(|&y| image.dark(x, y)).count() * 10 > 6 * image.height
        })
        .collect();
    let rows: Vec<usize> = (0..image.height)
        .filter(|&y| (0..image.width).filter(|&x| image.dark(x, y)).count() * 10 > 6 * image.width)
        .collect();
    assert!(
        columns.len() >= 2 && rows.len() >= 2,
        "no frame: columns {columns:?}, rows {rows:?}"
    );
    (
        columns[0],
        rows[0],
        *columns.last().unwrap(),
        *rows.last().unwrap(),
    )
}

/// Checks that across `profile` (grey levels from outside the plot inwards, starting a
/// few pixels outside the line) the line is `width` fully dark pixels with white outside
/// and no grey half-tone on either side; `what` names it.
fn assert_crisp(profile: &[Option<u8>], width: usize, what: &str) {
    let dark: Vec<usize> = (0..profile.len())
        .filter(|&i| profile[i].is_some_and(|v| v < 200))
        .collect();
    assert!(!dark.is_empty(), "{what}: no line in {profile:?}");
    let (first, last) = (dark[0], *dark.last().unwrap());
    assert_eq!(
        last + 1 - first,
        width,
        "{what}: line {} px wide, not {width}: {profile:?}",
        last + 1 - first
    );
    for &i in &dark {
        assert!(
            profile[i].unwrap() <= INK + 6,
            "{what}: half-covered {profile:?}"
        );
    }
    // Outside: white. Inside: data may be drawn, but no grey blend of the ink.
    assert!(
        profile[..first].iter().all(|v| *v == Some(255)),
        "{what}: smear outside {profile:?}"
    );
    if let Some(Some(inside)) = profile.get(last + 1) {
        assert!(*inside >= 235, "{what}: smear inside {profile:?}");
    }
}

/// Every frame line and every tick mark of Figure 2 at `scale` covers whole pixel rows or
/// columns, `width` px across.
fn check_snapped(scale: f64, width: usize) {
    let (_dir, path) = render(&phase_scenario("fig2.png", scale), "fig2.png");
    let image = Image::open(&path);
    let (left, top, right, bottom) = frame(&image);
    let what = |side: &str| format!("scale {scale}: {side} frame line");
    let reach = 4;
    // Ticks: read across them just outside the frame, left of it and under it.
    let x = left - 2;
    let y_ticks = dark_runs(image.height, |y| {
        (top..bottom + width).contains(&y) && image.dark(x, y)
    });
    let y = bottom + width + 1;
    let x_ticks = dark_runs(image.width, |x| {
        (left..right + width).contains(&x) && image.dark(x, y)
    });
    assert!(
        y_ticks.len() >= 4 && x_ticks.len() >= 4,
        "{y_ticks:?} {x_ticks:?}"
    );
    // Across each frame edge a third and two thirds of the way between ticks, where no
    // data is drawn over it (Figure 2's θ axis has five ticks, 0 to 8π).
    let between = |ticks: &[(usize, usize)]| -> Vec<usize> {
        ticks
            .windows(2)
            .flat_map(|w| [(2 * w[0].0 + w[1].0) / 3, (w[0].0 + 2 * w[1].0) / 3])
            .collect()
    };
    let clear = |profile: &[Option<u8>]| profile.iter().all(Option::is_some);
    let mut checked = 0;
    for &x in &between(&x_ticks) {
        let down: Vec<_> = (bottom - reach..bottom + width + reach)
            .rev()
            .map(|y| image.grey(x, y))
            .collect();
        let up: Vec<_> = (top - reach..top + width + reach)
            .map(|y| image.grey(x, y))
            .collect();
        for (profile, side) in [(down, "bottom"), (up, "top")] {
            if clear(&profile) {
                assert_crisp(&profile, width, &what(side));
                checked += 1;
            }
        }
    }
    for &y in &between(&y_ticks) {
        let leftward: Vec<_> = (left - reach..left + width + reach)
            .map(|x| image.grey(x, y))
            .collect();
        let rightward: Vec<_> = (right - reach..right + width + reach)
            .rev()
            .map(|x| image.grey(x, y))
            .collect();
        for (profile, side) in [(leftward, "left"), (rightward, "right")] {
            if clear(&profile) {
                assert_crisp(&profile, width, &what(side));
                checked += 1;
            }
        }
    }
    assert!(
        checked >= 12,
        "scale {scale}: only {checked} places along the frame"
    );
    // Ticks: read across them just outside the frame, left of it and under it.
    let x = left - 2;
    let y_ticks = dark_runs(image.height, |y| {
        (top..bottom + width).contains(&y) && image.dark(x, y)
    });
    let y = bottom + width + 1;
    let x_ticks = dark_runs(image.width, |x| {
        (left..right + width).contains(&x) && image.dark(x, y)
    });
    assert!(
        y_ticks.len() >= 4 && x_ticks.len() >= 4,
        "{y_ticks:?} {x_ticks:?}"
    );
    for (ticks, across) in [(&y_ticks, "y"), (&x_ticks, "x")] {
        for &(start, length) in ticks {
            assert_eq!(
                length, width,
                "scale {scale}: {across} tick at {start}: {ticks:?}"
            );
            let level = |i: usize| {
                if across == "y" {
                    image.grey(x, i)
                } else {
                    image.grey(i, y)
                }
            };
            for i in start..start + length {
                assert!(
                    level(i).unwrap() <= INK + 6,
                    "scale {scale}: {across} tick {start}"
                );
            }
            for i in [start - 1, start + length] {
                assert_eq!(
                    level(i),
                    Some(255),
                    "scale {scale}: {across} tick {start} smears"
                );
            }
        }
    }
}

// The frame is 1.1 px wide at 800 × 600 (style::Theme), rounded to whole device pixels.
#[test]
fn frames_and_ticks_cover_whole_pixels_at_scale_1() {
    check_snapped(1.0, 1);
}

#[test]
fn frames_and_ticks_cover_whole_pixels_at_scale_2() {
    check_snapped(2.0, 2);
}

#[test]
fn frames_and_ticks_cover_whole_pixels_at_scale_one_and_a_half() {
    check_snapped(1.5, 2);
}

/// The colour bar's middle column in a PNG: its colours from top to bottom.
fn colour_bar_column(image: &Image) -> Vec<[u8; 3]> {
    let middle = image.height / 2;
    // The rightmost run of coloured pixels at least 8 px wide across the middle row.
    let runs = dark_runs(image.width, |x| image.coloured(x, middle));
    let &(start, length) = runs
        .iter()
        .rev()
        .find(|(_, length)| *length >= 8)
        .expect("a colour bar");
    let x = start + length / 2;
    let (mut top, mut bottom) = (middle, middle);
    while top > 0 && image.coloured(x, top - 1) {
        top -= 1;
    }
    while bottom + 1 < image.height && image.coloured(x, bottom + 1) {
        bottom += 1;
    }
    // Leave out the pixels the frame's edge may blend into.
    (top + 2..bottom - 1).map(|y| image.pixel(x, y)).collect()
}

#[test]
fn the_png_colour_bar_is_a_continuous_gradient() {
    let (_dir, path) = render(&phase_scenario("fig2.png", 1.0), "fig2.png");
    let column = colour_bar_column(&Image::open(&path));
    assert!(column.len() > 400, "bar {} px tall", column.len());
    let mut distinct = column.clone();
    distinct.sort();
    distinct.dedup();
    assert!(distinct.len() >= 200, "{} colours", distinct.len());
    let longest = column
        .chunk_by(|a, b| a == b)
        .map(<[_]>::len)
        .max()
        .unwrap();
    assert!(longest <= 3, "a flat band of {longest} px");
    // Dark violet at the bottom, yellow at the top, as viridis.
    let (first, last) = (column[0], column[column.len() - 1]);
    assert!(
        first[0] > 200 && first[1] > 200 && first[2] < 100,
        "{first:?}"
    );
    assert!(last[0] < 100 && last[1] < 30 && last[2] > 60, "{last:?}");
}

/// Where `needle` first occurs in `haystack` from `from` on.
fn find(haystack: &[u8], needle: &[u8], from: usize) -> Option<usize> {
    haystack[from..]
        .windows(needle.len())
        .position(|w| w == needle)
        .map(|i| i + from)
}

/// The page's content stream of a PDF written by armsim (object 4), inflated.
fn content_stream(pdf: &[u8]) -> String {
    let object = find(pdf, b"\n4 0 obj", 0).expect("the contents object");
    let mut start = find(pdf, b"stream", object).unwrap() + b"stream".len();
    while pdf[start] == b'\r' || pdf[start] == b'\n' {
        start += 1;
    }
    let end = find(pdf, b"endstream", start).unwrap();
    // The stream ends with one end-of-line before `endstream`; the deflated bytes before it
    // may themselves end in bytes that look like white space, so strip only that one.
    let mut data = &pdf[start..end];
    if let Some(rest) = data.strip_suffix(b"\n") {
        data = rest.strip_suffix(b"\r").unwrap_or(rest);
    }
    let inflated = miniz_oxide::inflate::decompress_to_vec_zlib(data).expect("a Flate stream");
    String::from_utf8_lossy(&inflated).into_owned()
}

#[test]
fn the_pdf_colour_bar_is_one_axial_shading() {
    let (_dir, path) = render(&phase_scenario("fig2.pdf", 1.0), "fig2.pdf");
    let pdf = std::fs::read(path).unwrap();
    let text = String::from_utf8_lossy(&pdf);
    assert!(text.contains("/Shading"), "no /Shading resource");
    assert!(text.contains("/ShadingType 2"), "no axial shading");
    let content = content_stream(&pdf);
    let painted = content
        .lines()
        .filter(|l| l.trim_end().ends_with(" sh"))
        .count();
    assert_eq!(painted, 1, "shadings painted");
    // The bands were 64 filled rectangles; the only rectangles left are clips and the
    // few boxes of the figure.
    let rects = content
        .lines()
        .filter(|l| l.trim_end().ends_with(" re"))
        .count();
    assert!(rects < 20, "{rects} rectangles");
}

#[test]
fn the_svg_colour_bar_is_a_linear_gradient() {
    let (_dir, path) = render(&phase_scenario("fig2.svg", 1.0), "fig2.svg");
    let svg = std::fs::read_to_string(path).unwrap();
    let tree = roxmltree::Document::parse(&svg).unwrap();
    let gradients: Vec<_> = tree
        .descendants()
        .filter(|n| n.has_tag_name("linearGradient"))
        .collect();
    assert_eq!(gradients.len(), 1);
    let stops = gradients[0]
        .children()
        .filter(|n| n.has_tag_name("stop"))
        .count();
    assert!(stops >= 8, "{stops} stops");
    let id = gradients[0].attribute("id").unwrap();
    assert!(svg.contains(&format!("fill=\"url(#{id})\"")));
    // Rasterized by resvg, the bar is as continuous as the PNG's.
    let tree = resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default()).unwrap();
    let (w, h) = (tree.size().width() as u32, tree.size().height() as u32);
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w, h).unwrap();
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(&tree, Default::default(), &mut pixmap.as_mut());
    let image = Image {
        width: w as usize,
        height: h as usize,
        rgb: pixmap
            .data()
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect(),
    };
    let mut column = colour_bar_column(&image);
    column.sort();
    column.dedup();
    assert!(column.len() >= 200, "{} colours", column.len());
}

#[test]
fn time_series_start_clear_of_the_frame() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/dc_motor_spinup.toml"),
    )
    .unwrap();
    let (_dir, path) = render(&text, "series.png");
    let image = Image::open(&path);
    let (left, _, right, _) = frame(&image);
    // The panels' top and bottom frame lines; the second panel (torque, its legend at the
    // right) is read.
    let lines: Vec<usize> = (0..image.height)
        .filter(|&y| (left..right).filter(|&x| image.dark(x, y)).count() * 10 > 8 * (right - left))
        .collect();
    let edges: Vec<usize> = lines
        .iter()
        .enumerate()
        .filter(|&(i, &y)| i == 0 || lines[i - 1] + 1 != y)
        .map(|(_, &y)| y)
        .collect();
    assert!(edges.len() >= 4, "panels' frame lines at {edges:?}");
    let (top, bottom) = (edges[2], edges[3]);
    let mut leftmost = usize::MAX;
    for y in top + 3..bottom - 1 {
        if let Some(x) = (left..right).find(|&x| image.coloured(x, y)) {
            leftmost = leftmost.min(x);
        }
    }
    // matplotlib's 5 % margin: t = 0 at 1/22 of the plot's width.
    let inside = leftmost - left;
    let expected = (right - left) as f64 / 22.0;
    assert!(
        inside as f64 > 0.8 * expected,
        "first sample {inside} px inside the frame, not ~{expected:.0}"
    );
    // The torque panel's step at t = 0 is a vertical coloured run there, off the frame.
    let column = leftmost + 1;
    let runs = dark_runs(image.height, |y| {
        image.coloured(column, y) || image.coloured(column - 1, y)
    });
    assert!(
        runs.iter().any(|&(_, length)| length >= 20),
        "no step at t = 0 in column {column}: {runs:?}"
    );
}
