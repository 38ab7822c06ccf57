//! Math symbols in italic as matplotlib's mathtext sets them with its default `dejavusans`
//! font set: θ, θ̇, T in DejaVu Sans Oblique, digits, units and words upright; user text
//! (titles, run labels) as written. Measured on the outputs: the PDF's fonts (`pdffonts`),
//! which face each piece of text is in (`pdftohtml -xml`, which marks an italic font's text
//! `<i>`), the slant of the θ drawn in a PNG (placed by `pdftotext -bbox` on the same
//! figure's PDF), a legend's box around its text, and the SVG's `<title>`.

use crate::common;

use common::pdf::available;

use std::path::{Path, PathBuf};
use std::process::Command;

/// Figure 2 (the paper's phase plane) at a journal's one-column width, 300 dpi, 8 pt text,
/// as PNG, PDF and SVG; the title holds a user's dollar signs and backslash.
const SCENARIO: &str = r#"title = "Cost $x$ \\ $5"
duration = 20.0
fps = 30

[[joints]]
length = 5.0
mass = 1.0
friction = 0.5
torque = 50.0

[[outputs]]
kind = "phase"
file = "fig2.png"
width = "89mm"
height = "66mm"
dpi = 300
font_size = 8
theta = [-2.0, 30.0]
omega = [-4.0, 7.0]
arrows = [32, 22]
trajectories = [{ angle = 0.0, velocity = 0.0 }, { angle = 0.0, velocity = 4.8 }]

[[outputs]]
kind = "phase"
file = "fig2.pdf"
width = "89mm"
height = "66mm"
dpi = 300
font_size = 8
theta = [-2.0, 30.0]
omega = [-4.0, 7.0]
arrows = [32, 22]
trajectories = [{ angle = 0.0, velocity = 0.0 }, { angle = 0.0, velocity = 4.8 }]

[[outputs]]
kind = "phase"
file = "fig2.svg"
width = "89mm"
height = "66mm"
dpi = 300
font_size = 8
theta = [-2.0, 30.0]
omega = [-4.0, 7.0]
arrows = [32, 22]
trajectories = [{ angle = 0.0, velocity = 0.0 }, { angle = 0.0, velocity = 4.8 }]
"#;

/// The title as the user wrote it (TOML's `\\` is one backslash).
const TITLE: &str = r"Cost $x$ \ $5";

/// The scenario rendered by the `armsim` binary; returns the folder and its outputs' folder.
fn rendered() -> (tempfile::TempDir, PathBuf) {
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("italic.toml");
    std::fs::write(&input, SCENARIO).unwrap();
    let out = folder.path().join("out");
    common::render(&input, &out).assert().success();
    (folder, out.join("italic"))
}

/// Standard output of `tool args… file -`, which must succeed.
fn run(tool: &str, args: &[&str], file: &Path) -> String {
    let output = Command::new(tool)
        .args(args)
        .arg(file)
        .arg("-")
        .output()
        .unwrap();
    assert!(output.status.success(), "{tool}: {output:?}");
    String::from_utf8(output.stdout).unwrap()
}

/// `pdftohtml -xml`'s text pieces in reading order, each with whether its font is italic
/// (poppler splits a line where the font changes).
fn pieces(pdf: &Path) -> Vec<(String, bool)> {
    let xml = run("pdftohtml", &["-xml", "-i", "-stdout", "-q"], pdf);
    // pdftohtml's XML declares a DTD, which roxmltree refuses; the elements need none.
    let body = &xml[xml.find("<pdf2xml").expect("a pdf2xml element")..];
    let tree = roxmltree::Document::parse(body).unwrap();
    tree.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            let text: String = n
                .descendants()
                .filter(|d| d.is_text())
                .filter_map(|d| d.text())
                .collect();
            let italic = n.descendants().any(|d| d.has_tag_name("i"));
            (text, italic)
        })
        .collect()
}

#[test]
fn figure_2s_pdf_embeds_the_upright_and_the_oblique_face() {
    if !available("pdffonts") {
        return;
    }
    let mut scenario = common::load("damped_driven.toml");
    scenario
        .outputs
        .retain(|o| o.format == armsim::scenario::Format::Pdf);
    assert_eq!(scenario.outputs.len(), 1, "Figure 2 as PDF");
    let folder = tempfile::tempdir().unwrap();
    armsim::render::render_scenario(
        &scenario,
        folder.path(),
        "x",
        armsim::deadline::Cancel::never(),
        &|_| {},
    )
    .unwrap();
    let pdf = folder.path().join(&scenario.outputs[0].file);
    let output = Command::new("pdffonts").arg(&pdf).output().unwrap();
    let listing = String::from_utf8(output.stdout).unwrap();
    let mut families: Vec<(String, String)> = listing
        .lines()
        .skip(2)
        .map(|l| {
            let fields: Vec<&str> = l.split_whitespace().collect();
            let (_, family) = fields[0].split_once('+').expect(&listing);
            // emb, sub, uni.
            (family.to_string(), fields[4..7].join(" "))
        })
        .collect();
    families.sort();
    assert_eq!(
        families,
        [
            ("DejaVuSans".to_string(), "yes yes yes".to_string()),
            ("DejaVuSans-Oblique".to_string(), "yes yes yes".to_string())
        ],
        "{listing}"
    );
}

#[test]
fn symbols_are_set_oblique_and_units_words_and_digits_upright() {
    if !available("pdftohtml") || !available("pdftotext") {
        return;
    }
    let (_folder, out) = rendered();
    let pdf = out.join("fig2.pdf");
    let pieces = pieces(&pdf);
    let italic: Vec<&str> = pieces
        .iter()
        .filter(|(_, i)| *i)
        .map(|(t, _)| t.trim())
        .collect();
    let upright: Vec<&str> = pieces
        .iter()
        .filter(|(_, i)| !*i)
        .map(|(t, _)| t.as_str())
        .collect();
    // The x-axis title: θ oblique, " (rad)" upright.
    let x_title = pieces
        .windows(2)
        .find(|w| w[0].0.trim() == "θ" && w[1].0.trim() == "(rad)")
        .unwrap_or_else(|| panic!("no θ then (rad): {pieces:?}"));
    assert!(x_title[0].1 && !x_title[1].1, "{x_title:?}");
    // Every symbol set is a letter (with its dots); nothing else is oblique.
    for symbol in &italic {
        assert!(
            ["θ", "θ\u{307}", "θ\u{308}", "T"].contains(symbol),
            "{symbol:?} is oblique: {pieces:?}"
        );
    }
    for symbol in ["θ", "θ\u{307}", "T"] {
        assert!(
            italic.contains(&symbol),
            "{symbol:?} not oblique: {pieces:?}"
        );
    }
    // Subscripts, units, digits and words upright.
    for word in ["(rad)", "(rad/s)", "₀ = 0, ", " = ", "steady rotation, "] {
        assert!(
            upright.iter().any(|u| u.contains(word)),
            "{word:?} not upright: {pieces:?}"
        );
    }
    // The text still reads whole and in order.
    let text = run("pdftotext", &[], &pdf);
    for line in [
        "θ (rad)",
        "θ̇ (rad/s)",
        "θ₀ = 0, θ̇₀ = 0",
        "θ₀ = 0, θ̇₀ = 4.8",
        TITLE,
    ] {
        assert!(
            text.lines().any(|l| l.trim() == line),
            "{line:?} not in {text}"
        );
    }
    assert!(text.contains("steady rotation, T = "), "{text}");
}

#[test]
fn a_users_dollars_and_backslashes_stay_as_written_and_upright() {
    if !available("pdftohtml") {
        return;
    }
    let (_folder, out) = rendered();
    let pieces = pieces(&out.join("fig2.pdf"));
    assert!(
        pieces.iter().any(|(t, italic)| t == TITLE && !italic),
        "{pieces:?}"
    );
    let svg = std::fs::read_to_string(out.join("fig2.svg")).unwrap();
    let tree = roxmltree::Document::parse(&svg).unwrap();
    assert!(
        tree.descendants()
            .any(|n| n.attribute("aria-label") == Some(TITLE))
    );
}

#[test]
fn the_svg_has_a_document_title() {
    let (_folder, out) = rendered();
    let svg = std::fs::read_to_string(out.join("fig2.svg")).unwrap();
    let tree = roxmltree::Document::parse(&svg).unwrap();
    let root = tree.root_element();
    let title = root
        .children()
        .find(|n| n.is_element())
        .expect("an element in the svg");
    // The first child, as SVG's accessibility mapping reads a document's name.
    assert!(title.has_tag_name("title"), "{:?}", title.tag_name());
    assert_eq!(title.text(), Some(TITLE));

    // Without a title: the file's stem.
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("untitled.toml");
    let text = SCENARIO
        .replace("title = \"Cost $x$ \\\\ $5\"\n", "")
        .replace("fig2.svg", "plain_plane.svg");
    assert!(!text.contains("Cost"));
    std::fs::write(&input, text).unwrap();
    let out = folder.path().join("out");
    common::render(&input, &out).assert().success();
    let svg = std::fs::read_to_string(out.join("untitled/plain_plane.svg")).unwrap();
    let tree = roxmltree::Document::parse(&svg).unwrap();
    let title = tree
        .descendants()
        .find(|n| n.has_tag_name("title"))
        .expect("a title");
    assert_eq!(title.text(), Some("plain_plane"));
}

/// Words of `pdftotext -bbox`: text and box (x min, y min, x max, y max), pt, and the
/// page's width, pt.
fn words(pdf: &Path) -> (Vec<(String, [f64; 4])>, f64) {
    let html = run("pdftotext", &["-bbox"], pdf);
    let attribute = |tag: &str, name: &str| -> f64 {
        let at = tag.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        tag[at..tag[at..].find('"').unwrap() + at].parse().unwrap()
    };
    let page = html.find("<page ").unwrap();
    let page_width = attribute(&html[page..], "width");
    let mut out = Vec::new();
    for piece in html.split("<word ").skip(1) {
        let tag = &piece[..piece.find('>').unwrap()];
        let text = &piece[piece.find('>').unwrap() + 1..piece.find("</word>").unwrap()];
        let b = ["xMin", "yMin", "xMax", "yMax"].map(|n| attribute(tag, n));
        out.push((text.to_string(), b));
    }
    (out, page_width)
}

/// Ink (darkness, 0 to 1) of each pixel of `image` in the box, rows top to bottom.
fn ink(image: &image::RgbImage, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> Vec<Vec<f64>> {
    (y0..y1)
        .map(|y| {
            (x0..x1)
                .map(|x| {
                    let p = image.get_pixel(x, y).0;
                    // Text is near-black grey; coloured arrows and light grid lines are not.
                    let (lo, hi) = (*p.iter().min().unwrap(), *p.iter().max().unwrap());
                    if hi - lo > 40 {
                        0.0
                    } else {
                        1.0 - f64::from(hi) / 255.0
                    }
                })
                .collect()
        })
        .collect()
}

/// The ink-weighted mean x of `rows`, px from the box's left, or `None` without ink.
fn centroid(rows: &[Vec<f64>]) -> Option<f64> {
    let (mut sum, mut weight) = (0.0, 0.0);
    for row in rows {
        for (x, &v) in row.iter().enumerate() {
            sum += v * x as f64;
            weight += v;
        }
    }
    (weight > 0.0).then(|| sum / weight)
}

#[test]
fn the_theta_of_the_x_axis_title_leans_right_as_an_oblique_does() {
    if !available("pdftotext") {
        return;
    }
    let (_folder, out) = rendered();
    let (words, page_width) = words(&out.join("fig2.pdf"));
    let image = image::open(out.join("fig2.png")).unwrap().to_rgb8();
    let px = f64::from(image.width()) / page_width;
    // The θ followed by "(rad)" lowest on the page: the x-axis title.
    let theta = words
        .windows(2)
        .filter(|w| w[0].0 == "θ" && w[1].0 == "(rad)")
        .map(|w| w[0].1)
        .max_by(|a, b| a[1].total_cmp(&b[1]))
        .expect("the x-axis title");
    let (x0, y0, x1, y1) = (
        ((theta[0] * px).floor() as u32).saturating_sub(2),
        (theta[1] * px).floor() as u32,
        (theta[2] * px).ceil() as u32 + 4,
        (theta[3] * px).ceil() as u32,
    );
    let rows = ink(&image, (x0, y0, x1, y1));
    // The rows with ink: the glyph's height.
    let inked: Vec<usize> = (0..rows.len())
        .filter(|&r| rows[r].iter().sum::<f64>() > 0.5)
        .collect();
    let (top, bottom) = (inked[0], *inked.last().unwrap());
    let height = bottom - top + 1;
    assert!(height >= 20, "θ is {height} px tall at 300 dpi, 8 pt");
    let quarter = height / 4;
    let upper = centroid(&rows[top..top + quarter]).unwrap();
    let lower = centroid(&rows[bottom + 1 - quarter..=bottom]).unwrap();
    // DejaVu Sans Oblique leans about 11° (tan = 0.2): the top quarter's ink sits about
    // 0.2 × ¾ of the height right of the bottom quarter's; an upright θ is symmetric.
    let lean = (upper - lower) / (0.75 * height as f64);
    eprintln!("θ {height} px tall, lean {lean:.3} (upper {upper:.2} px, lower {lower:.2} px)");
    assert!(
        (0.12..0.3).contains(&lean),
        "lean {lean:.3} (upper {upper:.2} px, lower {lower:.2} px, height {height} px)"
    );
}

#[test]
fn a_legend_box_still_holds_its_text() {
    if !available("pdftotext") {
        return;
    }
    let (_folder, out) = rendered();
    let (words, page_width) = words(&out.join("fig2.pdf"));
    let image = image::open(out.join("fig2.png")).unwrap().to_rgb8();
    let px = f64::from(image.width()) / page_width;
    // The legend's lines: from the first word to the last ("= 0" and "= 4.8" end them).
    let lines: Vec<[f64; 4]> = words
        .windows(2)
        .filter(|w| w[0].0 == "θ₀" && w[1].0 == "=")
        .map(|w| w[0].1)
        .collect();
    assert_eq!(lines.len(), 2, "{words:?}");
    let last = |y: f64| {
        words
            .iter()
            .filter(|(_, b)| (b[1] - y).abs() < 0.5)
            .map(|(_, b)| b[2])
            .fold(f64::MIN, f64::max)
    };
    let rotation = words
        .iter()
        .find(|(t, _)| t == "rotation,")
        .map(|(_, b)| b[1])
        .expect("the steady rotation's entry");
    let text_right = lines
        .iter()
        .map(|b| last(b[1]))
        .chain([last(rotation)])
        .fold(f64::MIN, f64::max);
    let (text_top, text_bottom) = (lines[0][1], last_bottom(&words, rotation));
    // The legend's edge (204, 204, 204): the first such column right of the text, on the
    // text's rows.
    let edge = |x: u32, y: u32| {
        let p = image.get_pixel(x, y).0;
        p.iter().all(|&c| (185..=215).contains(&c))
    };
    let y_mid = ((0.5 * (text_top + text_bottom)) * px) as u32;
    let right_ink = (text_right * px).ceil() as u32;
    let y_range = (text_top * px) as u32..(text_bottom * px) as u32;
    let edge_x = (right_ink.saturating_sub(40)..image.width())
        .find(|&x| y_range.clone().filter(|&y| edge(x, y)).count() * 10 >= 9 * y_range.len())
        .expect("the legend's right edge");
    // All the text's ink lies left of the edge, with room.
    let rows = ink(
        &image,
        (
            edge_x,
            (text_top * px) as u32,
            (edge_x + 60).min(image.width()),
            (text_bottom * px) as u32,
        ),
    );
    eprintln!(
        "legend text to {:.1} px, edge at {edge_x} px",
        text_right * px
    );
    let outside: f64 = rows.iter().flatten().filter(|&&v| v > 0.6).count() as f64;
    assert_eq!(
        outside, 0.0,
        "dark ink right of the legend's edge at {edge_x} px"
    );
    assert!(
        f64::from(edge_x) > text_right * px + 2.0,
        "edge {edge_x} px, text to {:.1} px (y {y_mid})",
        text_right * px
    );
}

/// The bottom of the words on the line at `y`, pt.
fn last_bottom(words: &[(String, [f64; 4])], y: f64) -> f64 {
    words
        .iter()
        .filter(|(_, b)| (b[1] - y).abs() < 0.5)
        .map(|(_, b)| b[3])
        .fold(f64::MIN, f64::max)
}

#[test]
fn a_users_run_labels_stay_as_written_in_legends_and_notes() {
    if !available("pdftohtml") {
        return;
    }
    let label = r"cost $y$ \ z";
    let scenario = r#"duration = 2.0
fps = 30

[[joints]]
length = 1.0
mass = 1.0

[[variants]]
label = "cost $y$ \\ z"
angle_offset = 0.1

[[outputs]]
kind = "timeseries"
file = "series.pdf"
size = [500, 500]

[[outputs]]
kind = "frame"
file = "t1.svg"
t = 1.0
"#;
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("labels.toml");
    std::fs::write(&input, scenario).unwrap();
    let out = folder.path().join("out");
    common::render(&input, &out).assert().success();
    let pieces = pieces(&out.join("labels/series.pdf"));
    // "joint 1 (cost $y$ \ z)" in the figure's one legend: the user's words upright and
    // whole.
    let wanted = format!("({label})");
    assert!(
        pieces
            .iter()
            .any(|(t, italic)| t.trim().ends_with(&wanted) && !italic),
        "{wanted:?} not upright in {pieces:?}"
    );
    let svg = std::fs::read_to_string(out.join("labels/t1.svg")).unwrap();
    let tree = roxmltree::Document::parse(&svg).unwrap();
    // The note is "faint:", a sample of the run's line style, then its name as written.
    assert!(
        tree.descendants()
            .any(|n| n.attribute("aria-label") == Some(label)),
        "{label:?} not in the frame"
    );
}
