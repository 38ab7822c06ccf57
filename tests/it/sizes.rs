//! Physical sizes (issue 19, part 1): `width` and `height` with units, `dpi` and
//! `font_size`, measured on what the binary writes: the PNG's pixel size and pHYs chunk,
//! the PDF's MediaBox, and the height of the x tick labels' digits found on the image.

use crate::common;

use std::path::{Path, PathBuf};

/// The one-joint arm of `scenarios/damped_driven.toml` and these output tables, written
/// as `fig.toml` in a fresh folder.
fn scenario(outputs: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fig.toml");
    let text = format!(
        "title = \"Damped-driven 1-joint problem\"\nduration = 20.0\nfps = 30\n\n\
         [[joints]]\nlength = 5.0\nmass = 1.0\nfriction = 0.5\ntorque = 50.0\n\
         angle = 0.0\nvelocity = 0.0\n\n{outputs}"
    );
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

/// Figure 2's phase plane as `file` with these size fields.
fn phase(file: &str, sizes: &str) -> String {
    format!(
        "[[outputs]]\nkind = \"phase\"\nfile = \"{file}\"\n{sizes}\n\
         theta = [-2.0, 30.0]\nomega = [-4.0, 7.0]\narrows = [32, 22]\n\
         trajectories = [\n  {{ angle = 0.0, velocity = 0.0 }},\n  \
         {{ angle = 0.0, velocity = -3.0 }},\n  {{ angle = 0.0, velocity = 4.8 }},\n]\n\n"
    )
}

/// Renders `outputs` and returns the folder the files are in (kept alive by the TempDir).
fn render(outputs: &str) -> (tempfile::TempDir, PathBuf) {
    let (dir, path) = scenario(outputs);
    let out = dir.path().join("out");
    common::render(&path, &out).assert().success();
    (dir, out.join("fig"))
}

/// (type, data) of each chunk of a PNG, checked against its CRC.
fn chunks(png: &[u8]) -> Vec<(String, Vec<u8>)> {
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let mut at = 8;
    let mut out = Vec::new();
    while at < png.len() {
        let length = u32::from_be_bytes(png[at..at + 4].try_into().unwrap()) as usize;
        let kind = String::from_utf8(png[at + 4..at + 8].to_vec()).unwrap();
        let data = png[at + 8..at + 8 + length].to_vec();
        let crc = u32::from_be_bytes(png[at + 8 + length..at + 12 + length].try_into().unwrap());
        assert_eq!(crc, crc32(&png[at + 4..at + 8 + length]), "{kind}'s CRC");
        out.push((kind, data));
        at += 12 + length;
    }
    out
}

fn crc32(data: &[u8]) -> u32 {
    let mut crc = u32::MAX;
    for &byte in data {
        crc ^= u32::from(byte);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A pHYs chunk: x and y pixels per unit, and the unit (1: the metre).
type Phys = (u32, u32, u8);

/// (width, height) px from IHDR and the pHYs chunk.
fn png_header(path: &Path) -> ((u32, u32), Option<Phys>) {
    let chunks = chunks(&std::fs::read(path).unwrap());
    assert_eq!(chunks[0].0, "IHDR");
    let be = |d: &[u8], i: usize| u32::from_be_bytes(d[i..i + 4].try_into().unwrap());
    let size = (be(&chunks[0].1, 0), be(&chunks[0].1, 4));
    let idat = chunks.iter().position(|(k, _)| k == "IDAT").unwrap();
    let phys = chunks.iter().position(|(k, _)| k == "pHYs").map(|i| {
        assert!(i < idat, "pHYs must come before IDAT");
        let d = &chunks[i].1;
        (be(d, 0), be(d, 4), d[8])
    });
    (size, phys)
}

/// The PDF's MediaBox, pt.
fn media_box(path: &Path) -> [f64; 4] {
    let bytes = std::fs::read(path).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    let start = text.find("/MediaBox [").expect("a MediaBox") + "/MediaBox [".len();
    let end = start + text[start..].find(']').unwrap();
    let numbers: Vec<f64> = text[start..end]
        .split_whitespace()
        .map(|n| n.parse().unwrap())
        .collect();
    numbers.try_into().unwrap()
}

/// Height, device px, of the ink of the x tick labels: found below the longest dark
/// horizontal run (the bottom of the frame), past the tick marks and the gap under them.
fn tick_label_height(path: &Path) -> u32 {
    let image = image::open(path).unwrap().to_rgb8();
    let (width, height) = image.dimensions();
    // Text and frame ink: dark and grey (not the coloured arrows and curves).
    let ink = |x: u32, y: u32| {
        let [r, g, b] = image.get_pixel(x, y).0;
        let (hi, lo) = (r.max(g).max(b), r.min(g).min(b));
        hi < 110 && hi - lo < 30
    };
    let longest_run = |y: u32| {
        let (mut best, mut start, mut run) = ((0, 0), 0, 0);
        for x in 0..width {
            if ink(x, y) {
                if run == 0 {
                    start = x;
                }
                run += 1;
                if run > best.1 - best.0 {
                    best = (start, x + 1);
                }
            } else {
                run = 0;
            }
        }
        best
    };
    let frame = (height / 3..height)
        .max_by_key(|&y| {
            let (a, b) = longest_run(y);
            (b - a, y)
        })
        .unwrap();
    let (left, right) = longest_run(frame);
    let any_ink = |y: u32| (left..right).any(|x| ink(x, y));
    let mut y = frame;
    // The frame line, then the ticks, then the gap, then the labels.
    while y < height && any_ink(y) {
        y += 1;
    }
    while y < height && !any_ink(y) {
        y += 1;
    }
    let top = y;
    while y < height && any_ink(y) {
        y += 1;
    }
    y - top
}

/// DejaVu Sans' digits 0 to 3 (the tick labels 0, 10, 20, 30) reach from −29 to 1520 font
/// units of 2048 to the em.
const DIGIT_INK_PER_EM: f64 = 1549.0 / 2048.0;

fn digit_height(pt: f64, dpi: f64) -> f64 {
    pt / 72.0 * dpi * DIGIT_INK_PER_EM
}

#[test]
fn an_89_mm_figure_at_300_dpi_is_that_size_with_8_pt_text() {
    let sizes = "width = \"89mm\"\nheight = \"67mm\"\ndpi = 300\nfont_size = 8";
    let sizes16 = "width = \"89mm\"\nheight = \"67mm\"\ndpi = 300\nfont_size = 16";
    let (_dir, folder) = render(&format!(
        "{}{}{}{}",
        phase("a.png", sizes),
        phase("a.pdf", sizes),
        phase("a.svg", sizes),
        phase("b.png", sizes16)
    ));
    let expected = (
        (89.0 / 25.4 * 300.0f64).round() as u32,
        (67.0 / 25.4 * 300.0f64).round() as u32,
    );
    assert_eq!(expected, (1051, 791));
    let (size, phys) = png_header(&folder.join("a.png"));
    assert_eq!(size, expected);
    assert_eq!(phys, Some((11811, 11811, 1)), "300 dpi in px/m");

    let svg = std::fs::read_to_string(folder.join("a.svg")).unwrap();
    let root = roxmltree::Document::parse(&svg).unwrap();
    let root = root.root_element();
    assert_eq!(
        (root.attribute("width"), root.attribute("height")),
        (Some("252.283pt"), Some("189.921pt")),
        "the SVG is placed at its size too"
    );

    let [x0, y0, x1, y1] = media_box(&folder.join("a.pdf"));
    assert_eq!((x0, y0), (0.0, 0.0));
    assert!((x1 - 252.28).abs() < 0.01, "{x1}");
    assert!((y1 - 189.92).abs() < 0.01, "{y1}");

    let eight = f64::from(tick_label_height(&folder.join("a.png")));
    let want = digit_height(8.0, 300.0);
    assert!(
        (eight / want - 1.0).abs() < 0.1,
        "8 pt digits are {eight} px high, not {want:.1}"
    );
    let sixteen = f64::from(tick_label_height(&folder.join("b.png")));
    assert!(
        (sixteen / eight / 2.0 - 1.0).abs() < 0.1,
        "16 pt digits are {sixteen} px, 8 pt ones {eight} px"
    );
}

#[test]
fn a_183_mm_figure_is_that_size_and_keeps_its_point_sizes() {
    let (_dir, folder) = render(&format!(
        "{}{}",
        phase(
            "wide.png",
            "width = \"183mm\"\nheight = \"120mm\"\ndpi = 300\nfont_size = 8"
        ),
        phase(
            "wide.pdf",
            "width = \"7.2047in\"\nheight = \"340.16pt\"\nfont_size = 8"
        ),
    ));
    let (size, phys) = png_header(&folder.join("wide.png"));
    assert_eq!(size, (2161, 1417));
    assert_eq!(phys, Some((11811, 11811, 1)));
    let digits = f64::from(tick_label_height(&folder.join("wide.png")));
    let want = digit_height(8.0, 300.0);
    assert!(
        (digits / want - 1.0).abs() < 0.1,
        "{digits} px, not {want:.1}"
    );
    let [_, _, w, h] = media_box(&folder.join("wide.pdf"));
    assert!(
        (w - 518.74).abs() < 0.01 && (h - 340.16).abs() < 0.01,
        "{w} × {h}"
    );
}

#[test]
fn default_text_is_10_pt_and_every_png_says_its_dpi() {
    let (_dir, folder) = render(&format!(
        "{}{}{}",
        phase(
            "ten.png",
            "width = \"3.5in\"\nheight = \"2.6in\"\ndpi = 300"
        ),
        phase("plain.png", "size = [600, 400]"),
        phase("scaled.png", "size = [350, 260]\nscale = 3"),
    ));
    let (size, phys) = png_header(&folder.join("ten.png"));
    assert_eq!(size, (1050, 780));
    assert_eq!(phys, Some((11811, 11811, 1)));
    let digits = f64::from(tick_label_height(&folder.join("ten.png")));
    let want = digit_height(10.0, 300.0);
    assert!(
        (digits / want - 1.0).abs() < 0.1,
        "{digits} px, not {want:.1}"
    );
    // `size` and `scale` as before: 100 px to the inch, times the scale.
    assert_eq!(
        png_header(&folder.join("plain.png")),
        ((600, 400), Some((3937, 3937, 1)))
    );
    assert_eq!(
        png_header(&folder.join("scaled.png")),
        ((1050, 780), Some((11811, 11811, 1)))
    );
}

#[test]
fn dpi_alone_is_scale_in_other_words() {
    let (_dir, folder) = render(&format!(
        "{}{}",
        phase("dpi.png", "size = [350, 260]\ndpi = 300"),
        phase("scale.png", "size = [350, 260]\nscale = 3"),
    ));
    assert_eq!(
        std::fs::read(folder.join("dpi.png")).unwrap(),
        std::fs::read(folder.join("scale.png")).unwrap()
    );
}

/// The one line `render` prints for `sizes`, which must fail with exit 2.
fn refused(sizes: &str) -> String {
    let (_dir, path) = scenario(&phase("a.png", sizes));
    let output = common::render(&path, &_dir.path().join("out"))
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2), "{sizes}");
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    stderr
}

#[test]
fn lengths_without_units_or_with_wrong_ones_are_refused_by_field() {
    for (sizes, field, says) in [
        ("width = \"89\"\nheight = \"67mm\"", "width", "give a unit"),
        ("width = 89\nheight = \"67mm\"", "width", "give a unit"),
        (
            "width = \"89mm\"\nheight = \"89 furlongs\"",
            "height",
            "\"furlongs\" is not a unit",
        ),
        ("width = \"-3mm\"\nheight = \"67mm\"", "width", "positive"),
        ("width = \"89mm\"", "height", "is needed with width"),
        ("width = \"2mm\"\nheight = \"67mm\"", "width", "must be"),
        (
            "width = \"89mm\"\nheight = \"67mm\"\nfont_size = 0",
            "font_size",
            "pt",
        ),
        (
            "width = \"89mm\"\nheight = \"67mm\"\ndpi = 0",
            "dpi",
            "must be",
        ),
        (
            "width = \"1000mm\"\nheight = \"67mm\"\ndpi = 600",
            "dpi",
            "at most 16384 px a side",
        ),
    ] {
        let stderr = refused(sizes);
        assert!(
            stderr.contains("fig.toml") && stderr.contains(&format!("outputs[0].{field}:")),
            "{sizes}: {stderr}"
        );
        assert!(stderr.contains(says), "{sizes}: {stderr}");
    }
}

#[test]
fn size_with_width_and_scale_with_dpi_are_refused_naming_both() {
    let stderr = refused("size = [350, 260]\nwidth = \"89mm\"\nheight = \"67mm\"");
    assert!(
        stderr.contains("outputs[0].size:") && stderr.contains("width"),
        "{stderr}"
    );
    let stderr = refused("width = \"89mm\"\nheight = \"67mm\"\nscale = 3\ndpi = 300");
    assert!(
        stderr.contains("outputs[0].scale:") && stderr.contains("dpi"),
        "{stderr}"
    );
}

#[test]
fn every_kind_takes_a_physical_size() {
    let sizes = "width = \"89mm\"\nheight = \"67mm\"\nfont_size = 8";
    let (_dir, folder) = render(&format!(
        "[[outputs]]\nkind = \"animation\"\nfile = \"arm.gif\"\n{sizes}\ndpi = 50\nevery = 30\n\n\
         [[outputs]]\nkind = \"frame\"\nfile = \"frame.png\"\nt = 5.0\n{sizes}\ndpi = 300\n\n\
         [[outputs]]\nkind = \"frame\"\nfile = \"frame.pdf\"\nt = 5.0\n{sizes}\n\n\
         [[outputs]]\nkind = \"timeseries\"\nfile = \"series.png\"\n{sizes}\ndpi = 300\n\n"
    ));
    let gif = image::open(folder.join("arm.gif")).unwrap();
    assert_eq!((gif.width(), gif.height()), (175, 132));
    for file in ["frame.png", "series.png"] {
        assert_eq!(
            png_header(&folder.join(file)),
            ((1051, 791), Some((11811, 11811, 1))),
            "{file}"
        );
    }
    let [_, _, w, h] = media_box(&folder.join("frame.pdf"));
    assert!(
        (w - 252.28).abs() < 0.01 && (h - 189.92).abs() < 0.01,
        "{w} × {h}"
    );
}

#[test]
fn the_last_row_and_column_of_a_physical_size_are_background() {
    // 89 × 66 mm at 300 dpi is 1051.2 × 779.5 px: the PNG's last row and column are
    // only partly inside the figure, and must still be its white, not half grey.
    let (_dir, folder) = render(&phase(
        "p.png",
        "width = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 8",
    ));
    let image = image::open(folder.join("p.png")).unwrap().to_rgb8();
    let (w, h) = image.dimensions();
    for x in 0..w {
        assert_eq!(
            image.get_pixel(x, h - 1).0,
            [255, 255, 255],
            "bottom row at x = {x}"
        );
    }
    for y in 0..h {
        assert_eq!(
            image.get_pixel(w - 1, y).0,
            [255, 255, 255],
            "right column at y = {y}"
        );
    }
}
