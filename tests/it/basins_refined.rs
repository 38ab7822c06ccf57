//! Basin maps drawn at device pixels: every pixel of a rendered map against an independent
//! scipy classification of its centre (tests/data/basins_reference.py, run once, its
//! output committed), the adaptive refinement against classifying every pixel, and the
//! one picture in PNG, SVG and PDF.

use crate::common;

use std::collections::HashMap;
use std::f64::consts::TAU;
use std::path::Path;
use std::sync::atomic::AtomicU64;

use armsim::analysis::basins::{Attractor, Classifier, PixelGrid, basin_map, refine_counting};
use armsim::draw::basins::attractor_color;
use armsim::geometry::Rect;
use armsim::scenario::OutputKind;

/// The map the reference classified: the under-powered arm (τ = 4 N·m < m g L), a small
/// PNG with no legend, title, trajectories or separatrices over the map, and a grid far
/// coarser than the pixels (its 40 × 30 cells are 4.7 px wide).
const MAP: &str = "duration = 80.0\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\n\
    torque = 4.0\n[[outputs]]\nkind = \"basins\"\nfile = \"map.png\"\nsize = [240, 180]\n\
    legend = \"none\"\ntheta = [-4.0, 3.0]\nomega = [-10.0, 10.0]\nresolution = [40, 30]\n\
    horizon = 80.0\nseparatrices = false\ntrajectories = []\ndata = \"map.csv\"\n";

/// tests/data/basins_reference.txt: the rectangle the reference assumed, its pixels and
/// each one's fate by its label (`rest:K`, `rotating:+`, or `?` where undecided).
struct Reference {
    rect: Rect,
    /// First column and row, columns and rows.
    pixels: (usize, usize, usize, usize),
    rows: Vec<Vec<String>>,
}

fn reference() -> Reference {
    let text = include_str!("../data/basins_reference.txt");
    let (mut rect, mut pixels) = (None, None);
    let mut keys: HashMap<char, String> = HashMap::new();
    let mut rows = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let (word, rest) = line.split_once(' ').unwrap();
        let numbers = || -> Vec<f64> { rest.split(' ').map(|v| v.parse().unwrap()).collect() };
        match word {
            "rect" => {
                let v = numbers();
                rect = Some(Rect::new(v[0], v[1], v[2], v[3]));
            }
            "pixels" => {
                let v: Vec<usize> = numbers().iter().map(|&v| v as usize).collect();
                pixels = Some((v[0], v[1], v[2], v[3]));
            }
            "key" => {
                let (key, label) = rest.split_once(' ').unwrap();
                keys.insert(key.chars().next().unwrap(), label.to_string());
            }
            "row" => rows.push(rest.chars().map(|c| keys[&c].clone()).collect()),
            _ => {}
        }
    }
    let (rect, pixels) = (rect.unwrap(), pixels.unwrap());
    assert_eq!(rows.len(), pixels.3);
    assert!(rows.iter().all(|r: &Vec<String>| r.len() == pixels.2));
    Reference { rect, pixels, rows }
}

fn attractor(label: &str) -> Option<Attractor> {
    match label {
        "rotating:+" => Some(Attractor::Rotating(1)),
        "rotating:-" => Some(Attractor::Rotating(-1)),
        _ => label
            .strip_prefix("rest:")
            .map(|k| Attractor::Rest(k.parse().unwrap())),
    }
}

fn rgb(attractor: Attractor) -> [f64; 3] {
    let c = attractor_color(attractor);
    [c.r, c.g, c.b].map(f64::from)
}

/// An RGB image read back from a PNG.
struct Image {
    width: usize,
    height: usize,
    rgb: Vec<[u8; 3]>,
}

impl Image {
    fn open(path: &Path) -> Self {
        Self::decoded(image::open(path).unwrap())
    }

    fn decoded(image: image::DynamicImage) -> Self {
        let image = image.to_rgb8();
        let (width, height) = (image.width() as usize, image.height() as usize);
        let rgb = image.pixels().map(|p| p.0).collect();
        Self { width, height, rgb }
    }

    fn at(&self, x: usize, y: usize) -> [u8; 3] {
        self.rgb[y * self.width + x]
    }

    /// The plot's rectangle as the frame's lines show it: the column (row) of each of the
    /// longest dark runs down (across) the image's left and right (top and bottom)
    /// halves, a one-pixel line on a plot edge at that pixel's centre.
    fn frame(&self) -> Rect {
        let dark = |p: [u8; 3]| p.iter().map(|&v| u32::from(v)).sum::<u32>() < 200;
        let run = |n: usize, pixel: &dyn Fn(usize) -> [u8; 3]| {
            let (mut best, mut current) = (0, 0);
            for i in 0..n {
                current = if dark(pixel(i)) { current + 1 } else { 0 };
                best = best.max(current);
            }
            best
        };
        let longest =
            |range: std::ops::Range<usize>, n: usize, pixel: &dyn Fn(usize, usize) -> [u8; 3]| {
                range
                    .max_by_key(|&i| (run(n, &|k| pixel(i, k)), std::cmp::Reverse(i)))
                    .unwrap()
            };
        let (w, h) = (self.width, self.height);
        let column = |x: usize, y: usize| self.at(x, y);
        let row = |y: usize, x: usize| self.at(x, y);
        let centre = |i: usize| i as f64 + 0.5;
        Rect::new(
            centre(longest(0..w / 2, h, &column)),
            centre(longest(0..h / 2, w, &row)),
            centre(longest(w / 2..w, h, &column)),
            centre(longest(h / 2..h, w, &row)),
        )
    }
}

/// Renders `text` (one output, `file`) and reads the image back.
fn render(text: &str, file: &str) -> (tempfile::TempDir, Image) {
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("map.toml");
    std::fs::write(&input, text).unwrap();
    common::render(&input, &folder.path().join("out"))
        .assert()
        .success();
    let image = Image::open(&folder.path().join("out/map").join(file));
    (folder, image)
}

/// Whether `pixel` is `centre`'s colour mixed with at most half of one other region's:
/// an edge pixel whose centre ends where the reference says (within rounding).
fn blend_of(pixel: [f64; 3], centre: [f64; 3], others: &[[f64; 3]]) -> bool {
    others.iter().any(|&other| {
        // pixel = w·centre + (1 − w)·other, w by least squares.
        let d: Vec<f64> = (0..3).map(|c| centre[c] - other[c]).collect();
        let norm: f64 = d.iter().map(|v| v * v).sum();
        if norm == 0.0 {
            return false;
        }
        let w = (0..3).map(|c| (pixel[c] - other[c]) * d[c]).sum::<f64>() / norm;
        let fits = (0..3).all(|c| (other[c] + w * d[c] - pixel[c]).abs() <= 1.5);
        fits && w >= 0.5 - 1.5 / norm.sqrt()
    })
}

#[test]
fn every_pixel_of_a_refined_map_is_where_an_independent_integration_says_its_centre_ends() {
    let reference = reference();
    let (folder, image) = render(MAP, "map.png");
    let found = image.frame();
    assert_eq!(
        found,
        reference.rect,
        "layout changed: re-run tests/data/basins_reference.py with RECT = {:?}",
        found.sides()
    );
    // The layout's own rectangle, not only the pixels its lines cover.
    let scenario = common::scenario(MAP);
    let output = &scenario.outputs[0];
    let OutputKind::Basins(spec) = &output.kind else {
        panic!("a basin map");
    };
    let map = basin_map(&scenario, spec, armsim::deadline::Cancel::never()).unwrap();
    let look = armsim::render::figure::basin_look(output, None);
    let canvas = armsim::render::canvas(output);
    let plot = armsim::draw::basins::plot_rect(&canvas, &map, &[], &[], &look);
    assert_eq!(
        plot,
        reference.rect,
        "layout changed: re-run tests/data/basins_reference.py with RECT = {:?}",
        plot.sides()
    );
    // The CSV stays on the grid: a row per cell.
    let csv = std::fs::read_to_string(folder.path().join("out/map/map.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 40 * 30);

    let (l, t, r, b) = reference.rect.sides();
    let to_px = |(theta, omega): (f64, f64)| {
        (
            l + (theta + 4.0) / 7.0 * (r - l),
            t + (10.0 - omega) / 20.0 * (b - t),
        )
    };
    // The equilibria's markers: θ* and the saddle, on θ̇ = 0, every turn.
    let star = (4.0f64 / 9.81).acos();
    let markers: Vec<(f64, f64)> = (-2..=2)
        .flat_map(|k| [-star, star].map(|e| to_px((e + TAU * f64::from(k), 0.0))))
        .collect();
    let regions: Vec<[f64; 3]> = (-4..=4)
        .map(Attractor::Rest)
        .chain([Attractor::Rotating(1), Attractor::Rotating(-1)])
        .map(rgb)
        .collect();
    let (x0, y0, columns, rows) = reference.pixels;
    let (mut exact, mut mixed, mut boundary) = (0, 0, 0);
    let mut wrong = Vec::new();
    for j in 0..rows {
        for i in 0..columns {
            let (x, y) = (x0 + i, y0 + j);
            let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
            // The frame's lines lie on the outermost pixels; the markers over the map.
            let on_frame = [l, r].iter().any(|&e| (cx - e).abs() < 1.0)
                || [t, b].iter().any(|&e| (cy - e).abs() < 1.0);
            let on_marker = markers
                .iter()
                .any(|&(mx, my)| (cx - mx).hypot(cy - my) < 6.0);
            let Some(expected) = attractor(&reference.rows[j][i]) else {
                continue;
            };
            if on_frame || on_marker {
                continue;
            }
            let near = [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)]
                .iter()
                .any(|&(dx, dy)| {
                    let (a, b) = (i as i64 + dx, j as i64 + dy);
                    a >= 0
                        && b >= 0
                        && (a as usize) < columns
                        && (b as usize) < rows
                        && reference.rows[b as usize][a as usize] != reference.rows[j][i]
                });
            boundary += usize::from(near);
            let pixel = image.at(x, y).map(f64::from);
            let colour = rgb(expected);
            let others: Vec<[f64; 3]> = regions.iter().copied().filter(|&c| c != colour).collect();
            if pixel == colour {
                exact += 1;
            } else if !others.contains(&pixel) && blend_of(pixel, colour, &others) {
                mixed += 1;
            } else {
                let (theta, omega) = (
                    -4.0 + (cx - l) / (r - l) * 7.0,
                    10.0 - (cy - t) / (b - t) * 20.0,
                );
                wrong.push(format!(
                    "({x}, {y}) at θ₀ = {theta:.4}, θ̇₀ = {omega:.4}: {} expected, {:?} drawn",
                    reference.rows[j][i],
                    image.at(x, y)
                ));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} of {} pixels are not where their centres end:\n{}",
        wrong.len(),
        exact + mixed + wrong.len(),
        wrong[..wrong.len().min(12)].join("\n")
    );
    // Most pixels are inside a region, and many were on an edge.
    assert!(exact > 20_000, "{exact}");
    assert!(boundary > 600 && mixed > 300, "{boundary} {mixed}");
}

#[test]
fn the_refinement_finds_what_classifying_every_pixel_finds() {
    let scenario = common::scenario(MAP);
    let OutputKind::Basins(spec) = &scenario.outputs[0].kind else {
        panic!("a basin map");
    };
    // A grid whose sides are not multiples of the coarse lattice's spacing.
    let grid =
        PixelGrid::covering(Rect::new(0.3, 0.0, 173.3, 131.0), spec.theta, spec.omega).unwrap();
    let refined = refine_counting(
        &scenario,
        spec,
        &grid,
        armsim::deadline::Cancel::never(),
        &AtomicU64::new(0),
    )
    .unwrap();
    let (columns, rows) = grid.size;
    assert_eq!((columns, rows), (174, 131));
    let classifier = Classifier::new(&scenario, 0, armsim::deadline::Cancel::never());
    let mut differ = Vec::new();
    for j in 0..rows {
        for i in 0..columns {
            let fate = classifier.fate(grid.centre(i, j), spec.horizon).unwrap();
            let k = (j * columns + i) as usize;
            if refined.centre(k) != Some(fate.attractor) {
                differ.push((i, j));
            }
        }
    }
    assert!(
        differ.is_empty(),
        "{} pixels differ: {differ:?}",
        differ.len()
    );
    // Adaptively: well under half the pixels' centres classified, corners included.
    let pixels = u64::from(columns * rows);
    assert!(
        refined.classified < pixels / 2,
        "{} of {pixels}",
        refined.classified
    );
    assert!(refined.edges.len() > 400, "{}", refined.edges.len());
}

#[test]
fn the_svg_and_the_pdf_hold_the_pngs_pixels() {
    let (folder, png) = render(MAP, "map.png");
    let svg_text = MAP.replace("map.png", "map.svg");
    common::render(
        &{
            let input = folder.path().join("svg.toml");
            std::fs::write(&input, &svg_text).unwrap();
            input
        },
        &folder.path().join("out"),
    )
    .assert()
    .success();
    let svg = std::fs::read_to_string(folder.path().join("out/svg/map.svg")).unwrap();
    let at = svg.find("<image ").expect("the map as an image");
    let element = &svg[at..at + svg[at..].find("/>").unwrap()];
    assert!(element.contains("image-rendering:pixelated"), "{element}");
    let data = element
        .split("base64,")
        .nth(1)
        .unwrap()
        .trim_end_matches('"');
    let picture = Image::decoded(image::load_from_memory(&decode_base64(data)).unwrap());
    // Its pixels are the PNG's, where nothing is drawn over them.
    let (x0, y0, columns, rows) = reference().pixels;
    assert_eq!((picture.width, picture.height), (columns, rows));
    let mut same = 0;
    for j in 2..rows - 2 {
        for i in 2..columns - 2 {
            same += usize::from(picture.at(i, j) == png.at(x0 + i, y0 + j));
        }
    }
    let inside = (columns - 4) * (rows - 4);
    assert!(same as f64 > 0.99 * inside as f64, "{same} of {inside}");
    if !pdftoppm() {
        return;
    }
    let input = folder.path().join("pdf.toml");
    std::fs::write(&input, MAP.replace("map.png", "map.pdf")).unwrap();
    common::render(&input, &folder.path().join("out"))
        .assert()
        .success();
    let pdf = folder.path().join("out/pdf/map.pdf");
    let bytes = std::fs::read(&pdf).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("/Subtype /Image") && text.contains("/Interpolate false"));
    // 72 pt to the inch and 0.72 pt to the pixel: 100 dpi is the PNG's pixels.
    let stem = folder.path().join("page");
    let status = std::process::Command::new("pdftoppm")
        .args(["-r", "100", "-png", "-singlefile"])
        .arg(&pdf)
        .arg(&stem)
        .status()
        .unwrap();
    assert!(status.success());
    let page = Image::open(&stem.with_extension("png"));
    // Readers resample images as they place them (poppler a pixel's width or so off): inside
    // each region, away from its edges, the page has the PNG's colour.
    let (mut deep, mut off) = (0, Vec::new());
    for y in y0 + 2..y0 + rows - 2 {
        for x in x0 + 2..x0 + columns - 2 {
            let colour = png.at(x, y);
            let around = (y - 2..=y + 2).all(|v| (x - 2..=x + 2).all(|u| png.at(u, v) == colour));
            if !around {
                continue;
            }
            deep += 1;
            let p = page.at(x, y);
            if (0..3).any(|c| p[c].abs_diff(colour[c]) > 2) {
                off.push((x, y, p, colour));
            }
        }
    }
    assert!(
        deep > 15_000 && off.is_empty(),
        "{deep}: {:?}",
        &off[..off.len().min(10)]
    );
}

#[test]
fn a_grid_as_fine_as_the_pixels_is_drawn_as_its_cells() {
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("map.toml");
    let text = MAP
        .replace("map.png", "map.svg")
        .replace("[40, 30]", "[200, 150]");
    std::fs::write(&input, text).unwrap();
    common::render(&input, &folder.path().join("out"))
        .assert()
        .success();
    let svg = std::fs::read_to_string(folder.path().join("out/map/map.svg")).unwrap();
    assert!(!svg.contains("<image "));
}

/// Whether poppler's pdftoppm can be run; under `CI=true` a missing one fails the test.
fn pdftoppm() -> bool {
    let found = std::process::Command::new("pdftoppm")
        .arg("-v")
        .output()
        .is_ok();
    assert!(
        found || std::env::var("CI").as_deref() != Ok("true"),
        "pdftoppm is not installed (.ci/run installs poppler-utils)"
    );
    found
}

/// Base64 (RFC 4648) to bytes.
fn decode_base64(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        _ => 63,
    };
    let mut out = Vec::new();
    for chunk in text.as_bytes().chunks(4) {
        let digits: Vec<u8> = chunk
            .iter()
            .filter(|&&c| c != b'=')
            .map(|&c| value(c))
            .collect();
        let n = digits
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &d)| n | u32::from(d) << (18 - 6 * i));
        for i in 0..digits.len().saturating_sub(1) {
            out.push((n >> (16 - 8 * i)) as u8);
        }
    }
    out
}
