//! Text in vector figures: a PDF's labels are real text in embedded subsets of the
//! shipped fonts (read back by poppler's `pdftotext` and `pdffonts`), its streams are
//! compressed, Figure 2's PDF is no larger than matplotlib's, and an SVG carries its words.

use crate::common;

use common::pdf::available;

use std::path::Path;
use std::process::Command;

use armsim::render::render_scenario;
use armsim::scenario::Format;

/// A small phase plane with a title, as PDF and SVG.
const SCENARIO: &str = r#"title = "Driven arm"
duration = 4.0
fps = 30

[[joints]]
length = 1.0
mass = 1.0
friction = 0.5
torque = 5.0

[[outputs]]
kind = "phase"
file = "phase.pdf"
size = [400, 300]
theta = [-1.0, 5.0]
omega = [-2.0, 4.0]
arrows = [10, 8]

[[outputs]]
kind = "phase"
file = "phase.svg"
size = [400, 300]
theta = [-1.0, 5.0]
omega = [-2.0, 4.0]
arrows = [10, 8]
"#;

/// Words the small phase plane shows: its title, axis labels and tick labels.
const TITLE: &str = "Driven arm";
const AXIS_LABELS: [&str; 3] = ["θ (rad)", "θ̇ (rad/s)", "speed |(θ̇, θ̈·1 s)| (rad/s)"];
/// θ from −1 to 5 rad: multiples of π/4 (angle axes in rad tick at π fractions).
const X_TICKS: [&str; 8] = ["−π/4", "0", "π/4", "π/2", "3π/4", "π", "5π/4", "3π/2"];
const Y_TICKS: [&str; 7] = ["−2", "−1", "0", "1", "2", "3", "4"];

/// matplotlib's Figure 2 PDF (`/work/shared/reference/fig2_phase_89mm_matplotlib.pdf`,
/// written by its `make_reference.py`), bytes.
const MATPLOTLIB_FIGURE_2_BYTES: usize = 86_692;

/// The small scenario rendered by the `armsim` binary into a temporary folder; returns the
/// folder and the folder of its outputs.
fn rendered() -> (tempfile::TempDir, std::path::PathBuf) {
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("small.toml");
    std::fs::write(&input, SCENARIO).unwrap();
    let out = folder.path().join("out");
    common::render(&input, &out).assert().success();
    (folder, out.join("small"))
}

/// Standard output of `tool args… file`, which must succeed.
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

#[test]
fn pdftotext_reads_the_title_axis_labels_and_tick_labels() {
    if !available("pdftotext") {
        return;
    }
    let (_folder, out) = rendered();
    let text = run("pdftotext", &[], &out.join("phase.pdf"));
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    // Reading order: the title comes first.
    assert_eq!(lines.first(), Some(&TITLE), "{text}");
    for label in AXIS_LABELS {
        assert!(lines.contains(&label), "{label:?} not in {lines:?}");
    }
    // Each tick label is a word of its own, as many times as the figure shows it.
    for tick in X_TICKS.iter().chain(&Y_TICKS) {
        let shown = X_TICKS
            .iter()
            .chain(&Y_TICKS)
            .filter(|t| *t == tick)
            .count();
        let read = lines.iter().filter(|l| *l == tick).count();
        assert!(
            read >= shown,
            "{tick:?} read {read} times, not {shown}: {lines:?}"
        );
    }
}

#[test]
fn pdffonts_lists_both_faces_as_embedded_subset_cid_truetype_fonts_with_unicode_maps() {
    if !available("pdffonts") {
        return;
    }
    let (_folder, out) = rendered();
    let output = Command::new("pdffonts")
        .arg(out.join("phase.pdf"))
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let listing = String::from_utf8(output.stdout).unwrap();
    // name, type (two words), encoding, emb, sub, uni, object, generation.
    let fonts: Vec<Vec<&str>> = listing
        .lines()
        .skip(2)
        .map(|l| l.split_whitespace().collect())
        .collect();
    // The words upright, the math symbols (θ) oblique.
    assert_eq!(fonts.len(), 2, "{listing}");
    let mut families = Vec::new();
    for font in &fonts {
        let (tag, family) = font[0].split_once('+').expect(&listing);
        assert!(
            tag.len() == 6 && tag.bytes().all(|b| b.is_ascii_uppercase()),
            "{listing}"
        );
        families.push(family);
        assert_eq!(
            &font[1..7],
            ["CID", "TrueType", "Identity-H", "yes", "yes", "yes"],
            "{listing}"
        );
    }
    families.sort_unstable();
    assert_eq!(families, ["DejaVuSans", "DejaVuSans-Oblique"], "{listing}");
}

#[test]
fn every_pdf_stream_is_flate_compressed_and_no_font_is_type_3() {
    let (_folder, out) = rendered();
    let bytes = std::fs::read(out.join("phase.pdf")).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    let streams = text.matches("\nstream\n").count();
    // The page's content, the font file and the ToUnicode map at least.
    assert!(streams >= 3, "{streams} streams");
    assert_eq!(text.matches("/Filter /FlateDecode").count(), streams);
    assert!(!text.contains("/Type3"));
    assert!(text.contains("/FontFile2") && text.contains("/ToUnicode"));
    assert!(text.contains("/CIDToGIDMap /Identity") && text.contains("/W ["));
}

#[test]
fn the_svg_labels_each_text_with_its_words() {
    let (_folder, out) = rendered();
    let svg = std::fs::read_to_string(out.join("phase.svg")).unwrap();
    let tree = roxmltree::Document::parse(&svg).unwrap();
    let labels: Vec<&str> = tree
        .descendants()
        .filter_map(|n| n.attribute("aria-label"))
        .collect();
    assert!(labels.contains(&TITLE), "{labels:?}");
    for word in AXIS_LABELS.iter().chain(&X_TICKS).chain(&Y_TICKS) {
        assert!(labels.contains(word), "{word:?} not in {labels:?}");
    }
    // Every labelled group holds the glyphs of its text (not an empty stand-in).
    for group in tree.descendants().filter(|n| n.has_attribute("aria-label")) {
        assert!(group.children().any(|c| c.has_tag_name("use")));
    }
}

#[test]
fn figure_2_pdf_is_no_larger_than_matplotlibs_and_the_same_bytes_every_time() {
    let mut scenario = common::load("damped_driven.toml");
    scenario.outputs.retain(|o| o.format == Format::Pdf);
    assert_eq!(scenario.outputs.len(), 1, "Figure 2 as PDF");
    let file = scenario.outputs[0].file.clone();
    let mut renders = Vec::new();
    for _ in 0..2 {
        let folder = tempfile::tempdir().unwrap();
        render_scenario(
            &scenario,
            folder.path(),
            "x",
            armsim::deadline::Cancel::never(),
            &|_| {},
        )
        .unwrap();
        renders.push(std::fs::read(folder.path().join(&file)).unwrap());
    }
    let size = renders[0].len();
    assert!(
        size <= MATPLOTLIB_FIGURE_2_BYTES,
        "{size} bytes, matplotlib's is {MATPLOTLIB_FIGURE_2_BYTES}"
    );
    assert!(renders[0] == renders[1], "two renders differ");
}
