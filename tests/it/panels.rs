//! Composed figures (`kind = "figure"`): other stills of a scenario as lettered panels of
//! one figure. Measured on what is written: the PDF's words and their boxes (poppler's
//! `pdftotext -bbox`), its fonts (`pdffonts`), and the PNG's pixels against each panel
//! drawn alone. Bad `panels` and `layout` are in `tests/bad/figure_*.toml`.

use crate::common;

use common::pdf::{Word, available, words};

use std::path::{Path, PathBuf};
use std::process::Command;

/// Five cheap stills of the under-powered arm and two figures of them, 2 × 3.
const SCENARIO: &str = r#"duration = 4.0
fps = 10

[[joints]]
length = 1.0
mass = 1.0
friction = 0.2
torque = 4.0
angle = -1.5707963267948966

[[outputs]]
kind = "phase"
file = "phase.pdf"
theta = [-4.0, 8.0]
omega = [-6.0, 12.0]
arrows = [8, 6]
# Below the plot: the row's other plots must end where this one does.
legend = "best"

[[outputs]]
kind = "basins"
file = "basins.pdf"
theta = [-4.0, 3.0]
omega = [-10.0, 10.0]
resolution = [40, 30]
horizon = 20.0
legend = "none"

[[outputs]]
kind = "sweep"
file = "sweep.pdf"
parameter = "joints[0].torque"
values = [0.3, 12.3]
steps = 9
window = 4.0
legend = "none"

[[outputs]]
kind = "timeseries"
file = "series.pdf"
panels = ["angle", "velocity"]

[[outputs]]
kind = "frame"
file = "frame.pdf"
t = 2.0

[[outputs]]
kind = "strobe"
file = "strobe.pdf"
t = [0.0, 2.0]
every = 0.25
color = "time"

[[outputs]]
kind = "figure"
file = "figure.pdf"
width = "183mm"
height = "110mm"
font_size = 8
panels = ["phase.pdf", "basins.pdf", "sweep.pdf", "series.pdf", "frame.pdf", "strobe.pdf"]
layout = [2, 3]

[[outputs]]
kind = "figure"
file = "figure.png"
width = "183mm"
height = "110mm"
dpi = 150
font_size = 8
panels = ["phase.pdf", "basins.pdf", "sweep.pdf", "series.pdf", "frame.pdf", "strobe.pdf"]
layout = [2, 3]

[[outputs]]
kind = "figure"
file = "square.png"
width = "120mm"
height = "100mm"
dpi = 150
font_size = 8
title = "Four views"
panels = ["phase.pdf", "basins.pdf", "series.pdf", "frame.pdf"]
layout = [2, 2]

[[outputs]]
kind = "figure"
file = "figure.svg"
width = "183mm"
height = "110mm"
font_size = 8
panels = ["phase.pdf", "basins.pdf", "sweep.pdf", "series.pdf", "frame.pdf", "strobe.pdf"]
layout = [2, 3]
"#;

/// Rows and columns of the figures of [`SCENARIO`].
const LAYOUT: (usize, usize) = (2, 3);

/// Words only one panel of [`SCENARIO`] shows, and that panel's place in the figure: the
/// phase plane's colour bar, the basin map's −π tick, the sweep's axis, the time series' −π/4
/// tick, the frame's caption (its time and velocity) and the strobe's colour bar's title.
const OWN_WORDS: [(&str, usize); 7] = [
    ("speed", 0),
    // (−π is panel (a)'s too, since an axis of 20 mm keeps three labelled ticks.)
    ("π/2", 1),
    ("terminal", 2),
    ("−π/4", 3),
    ("Time", 4),
    ("−0.4", 4),
    ("time", 5),
];

/// `text` rendered by the `armsim` binary into a temporary folder; returns the folder and
/// the folder of its outputs.
fn rendered(text: &str) -> (tempfile::TempDir, PathBuf) {
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("small.toml");
    std::fs::write(&input, text).unwrap();
    let out = folder.path().join("out");
    common::render(&input, &out).assert().success();
    (folder, out.join("small"))
}

/// The `k`-th cell (row by row) of a page of `size` cut into `LAYOUT`: left, top, right,
/// bottom.
fn cell(size: (f64, f64), k: usize) -> (f64, f64, f64, f64) {
    let (rows, columns) = LAYOUT;
    let (w, h) = (size.0 / columns as f64, size.1 / rows as f64);
    let (r, c) = (k / columns, k % columns);
    (
        c as f64 * w,
        r as f64 * h,
        (c + 1) as f64 * w,
        (r + 1) as f64 * h,
    )
}

/// The cell holding all of `word`'s box, if one does.
fn cell_of(size: (f64, f64), word: &Word) -> Option<usize> {
    (0..LAYOUT.0 * LAYOUT.1).find(|&k| {
        let (l, t, r, b) = cell(size, k);
        word.x.0 >= l - 0.5 && word.x.1 <= r + 0.5 && word.y.0 >= t - 0.5 && word.y.1 <= b + 0.5
    })
}

#[test]
fn letters_stand_in_the_top_left_corner_of_their_own_cells_clear_of_other_words() {
    if !available("pdftotext") {
        return;
    }
    let (_folder, out) = rendered(SCENARIO);
    let (size, words) = words(&out.join("figure.pdf"));
    for (k, letter) in ["(a)", "(b)", "(c)", "(d)", "(e)", "(f)"]
        .iter()
        .enumerate()
    {
        let found: Vec<&Word> = words.iter().filter(|w| w.text == *letter).collect();
        assert_eq!(found.len(), 1, "{letter}: {words:?}");
        let word = found[0];
        let (l, t, r, b) = cell(size, k);
        // Within the top-left tenth of the cell's width and the top eighth of its height.
        assert!(
            word.x.0 >= l && word.x.1 <= l + 0.1 * (r - l),
            "{letter} at x {:?}, cell {l}..{r}",
            word.x
        );
        assert!(
            word.y.0 >= t && word.y.1 <= t + 0.125 * (b - t),
            "{letter} at y {:?}, cell {t}..{b}",
            word.y
        );
        // No tick label, axis title or caption touches it.
        for other in words.iter().filter(|w| !std::ptr::eq(*w, word)) {
            let apart = other.x.0 > word.x.1
                || other.x.1 < word.x.0
                || other.y.0 > word.y.1
                || other.y.1 < word.y.0;
            assert!(apart, "{letter} {word:?} touches {other:?}");
        }
    }
    assert!(!words.iter().any(|w| w.text == "(g)"), "no seventh panel");
}

#[test]
fn every_word_of_a_panel_stays_inside_its_cell() {
    if !available("pdftotext") {
        return;
    }
    let (_folder, out) = rendered(SCENARIO);
    let (size, words) = words(&out.join("figure.pdf"));
    assert!(words.len() > 60, "{words:?}");
    for word in &words {
        assert!(cell_of(size, word).is_some(), "{word:?} straddles cells");
    }
    for (text, k) in OWN_WORDS {
        let found: Vec<&Word> = words.iter().filter(|w| w.text == text).collect();
        assert!(!found.is_empty(), "{text:?} not in {words:?}");
        for word in found {
            assert_eq!(cell_of(size, word), Some(k), "{word:?}");
        }
    }
    // The panels' own titles are left out: the letters name them.
    assert!(!words.iter().any(|w| w.text == "small"), "{words:?}");
}

#[test]
fn the_pdf_has_real_text_in_embedded_fonts() {
    if !available("pdffonts") {
        return;
    }
    let (_folder, out) = rendered(SCENARIO);
    let output = Command::new("pdffonts")
        .arg(out.join("figure.pdf"))
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let listing = String::from_utf8(output.stdout).unwrap();
    let fonts: Vec<Vec<&str>> = listing
        .lines()
        .skip(2)
        .map(|l| l.split_whitespace().collect())
        .collect();
    // Both faces, each once for the whole figure, embedded with a Unicode map.
    assert_eq!(fonts.len(), 2, "{listing}");
    for font in &fonts {
        assert_eq!(
            &font[1..7],
            ["CID", "TrueType", "Identity-H", "yes", "yes", "yes"]
        );
    }
    let svg = std::fs::read_to_string(out.join("figure.svg")).unwrap();
    for letter in ["(a)", "(e)", "terminal"] {
        assert!(svg.contains(letter), "{letter} not in the SVG's text");
    }
}

/// An RGB image.
fn png(path: &Path) -> image::RgbImage {
    image::open(path).unwrap().to_rgb8()
}

/// Whether a pixel is the frames' ink (dark grey), not data or background.
fn frame_ink(p: &image::Rgb<u8>) -> bool {
    p.0.iter().all(|&c| c < 90)
}

/// The top and bottom rows of the plots' frames in the cell `(left, top, right, bottom)`
/// px of `image`: the first and last rows with a dark run across a third of the cell.
fn frame_rows(image: &image::RgbImage, (l, t, r, b): (u32, u32, u32, u32)) -> (u32, u32) {
    let long = (r - l) / 3;
    let rows: Vec<u32> = (t..b)
        .filter(|&y| {
            let mut run = 0;
            let mut best = 0;
            for x in l..r {
                run = if frame_ink(image.get_pixel(x, y)) {
                    run + 1
                } else {
                    0
                };
                best = best.max(run);
            }
            best >= long
        })
        .collect();
    (*rows.first().unwrap(), *rows.last().unwrap())
}

/// Whether no pixel of `image` within 2 px of the edges of `(left, top, right, bottom)`
/// is inked: nothing of a panel reaches its cell's edge (where the cell would clip it).
fn clear_border(image: &image::RgbImage, (l, t, r, b): (u32, u32, u32, u32)) -> Result<(), String> {
    for y in t..b {
        for x in l..r {
            let edge = x < l + 2 || x + 2 >= r || y < t + 2 || y + 2 >= b;
            if edge && image.get_pixel(x, y).0 != [255, 255, 255] {
                return Err(format!(
                    "ink at ({x}, {y}) in the cell ({l}, {t}, {r}, {b})"
                ));
            }
        }
    }
    Ok(())
}

#[test]
fn under_a_title_panels_keep_inside_their_cells_and_line_up_by_row_and_column() {
    let (_folder, out) = rendered(SCENARIO);
    let image = png(&out.join("square.png"));
    let (w, h) = image.dimensions();
    // The title's band: the rows above the first letter's.
    let first_letter_row = (0..h)
        .find(|&y| (0..w / 8).any(|x| image.get_pixel(x, y).0 != [255, 255, 255]))
        .unwrap();
    let title_rows = (0..h)
        .find(|&y| (w / 3..2 * w / 3).any(|x| image.get_pixel(x, y).0 != [255, 255, 255]))
        .unwrap();
    assert!(title_rows < first_letter_row, "a title above the letters");
    // Cells below the title: find the title's bottom as the first blank row after it.
    let below_title = (title_rows..h)
        .find(|&y| (0..w).all(|x| image.get_pixel(x, y).0 == [255, 255, 255]))
        .unwrap();
    let (cw, ch) = (w / 2, (h - below_title) / 2);
    let cells: Vec<(u32, u32, u32, u32)> = (0..4)
        .map(|k| {
            let (r, c) = (k / 2, k % 2);
            let top = below_title + r * ch;
            (c * cw, top, (c + 1) * cw, top + ch)
        })
        .collect();
    for (k, &c) in cells.iter().enumerate() {
        // The cell's edges, less a pixel of rounding of where the cells were cut.
        let inner = (c.0 + 1, c.1 + 1, c.2 - 1, c.3 - 1);
        clear_border(&image, inner).unwrap_or_else(|e| panic!("panel {k}: {e}"));
    }
    // The basin map over the arm: their plots share left and right edges.
    let columns = |cell: (u32, u32, u32, u32)| -> (u32, u32) {
        let (l, t, r, b) = cell;
        let long = (b - t) / 3;
        let xs: Vec<u32> = (l..r)
            .filter(|&x| {
                let (mut run, mut best) = (0, 0);
                for y in t..b {
                    run = if frame_ink(image.get_pixel(x, y)) {
                        run + 1
                    } else {
                        0
                    };
                    best = best.max(run);
                }
                best >= long
            })
            .collect();
        (*xs.first().unwrap(), *xs.last().unwrap())
    };
    let (upper, lower) = (columns(cells[1]), columns(cells[3]));
    assert!(
        upper.0.abs_diff(lower.0) <= 1 && upper.1.abs_diff(lower.1) <= 1,
        "basin map {upper:?}, arm {lower:?}"
    );
}

#[test]
fn the_plots_of_one_row_share_their_top_and_bottom_edges_and_every_cell_has_ink() {
    let (_folder, out) = rendered(SCENARIO);
    let image = png(&out.join("figure.png"));
    let size = (f64::from(image.width()), f64::from(image.height()));
    let cells: Vec<(u32, u32, u32, u32)> = (0..6)
        .map(|k| {
            let (l, t, r, b) = cell(size, k);
            (l as u32, t as u32, r as u32, b as u32)
        })
        .collect();
    for (k, &(l, t, r, b)) in cells.iter().enumerate() {
        let inked = (t..b)
            .flat_map(|y| (l..r).map(move |x| (x, y)))
            .filter(|&(x, y)| image.get_pixel(x, y).0 != [255, 255, 255])
            .count();
        // A strobe's thin links ink least: about 5 %.
        assert!(
            inked as f64 > 0.03 * f64::from((r - l) * (b - t)),
            "cell {k}: {inked} px inked"
        );
    }
    for row in [&cells[0..3], &cells[3..6]] {
        let edges: Vec<(u32, u32)> = row.iter().map(|&c| frame_rows(&image, c)).collect();
        for pair in edges.windows(2) {
            let ((t0, b0), (t1, b1)) = (pair[0], pair[1]);
            assert!(t0.abs_diff(t1) <= 1 && b0.abs_diff(b1) <= 1, "{edges:?}");
        }
    }
}

/// Two phase planes of 200 × 150 px alone and side by side as a 400 × 150 figure without
/// letters, at scale 2.
const SIDE_BY_SIDE: &str = r#"duration = 2.0
fps = 10

[[joints]]
length = 1.0
mass = 1.0
friction = 0.3
torque = 2.0

[[outputs]]
kind = "phase"
file = "left.png"
size = [200, 150]
scale = 2
theta = [-1.0, 5.0]
omega = [-2.0, 4.0]
arrows = [8, 6]
legend = "none"

[[outputs]]
kind = "phase"
file = "right.png"
size = [200, 150]
scale = 2
theta = [-3.0, 3.0]
omega = [-3.0, 3.0]
arrows = [6, 6]
legend = "none"
trajectories = [{ angle = 1.0, velocity = 0.0 }]

[[outputs]]
kind = "figure"
file = "both.png"
size = [400, 150]
scale = 2
letters = false
panels = ["left.png", "right.png"]
"#;

#[test]
fn each_half_of_a_figure_is_its_panel_drawn_alone_at_the_cells_size() {
    let (_folder, out) = rendered(SIDE_BY_SIDE);
    let both = png(&out.join("both.png"));
    assert_eq!(both.dimensions(), (800, 300));
    for (file, left) in [("left.png", 0), ("right.png", 400)] {
        let alone = png(&out.join(file));
        assert_eq!(alone.dimensions(), (400, 300));
        let mut differing = 0;
        let mut worst = 0;
        for (x, y, p) in alone.enumerate_pixels() {
            let q = both.get_pixel(x + left, y);
            let d =
                p.0.iter()
                    .zip(q.0)
                    .map(|(a, b)| a.abs_diff(b))
                    .max()
                    .unwrap();
            worst = worst.max(d);
            differing += usize::from(d > 2);
        }
        // The very same pixels, but for a few where moving the paths by 200 px rounds
        // their coordinates differently (a dotted line's dots fall a hair apart): a panel
        // placed one device pixel off would differ in thousands.
        assert!(
            differing < 60 && worst <= 64,
            "{file}: {differing} px differ by more than 2, by up to {worst}"
        );
    }
}

#[test]
fn a_figure_renders_to_the_same_bytes_every_time() {
    let (_one, first) = rendered(SCENARIO);
    let (_two, second) = rendered(SCENARIO);
    for file in ["figure.pdf", "figure.png", "figure.svg"] {
        let read = |folder: &Path| std::fs::read(folder.join(file)).unwrap();
        assert!(read(&first) == read(&second), "{file}");
    }
}

#[test]
fn a_time_series_still_takes_its_quantities_as_panels() {
    // The same key names quantities for a time series and files for a figure.
    let scenario = common::scenario(
        "duration = 1\n[[joints]]\nlength = 1\nmass = 1\n\
         [[outputs]]\nkind = \"timeseries\"\nfile = \"s.png\"\npanels = [\"energy\", \"angle\"]\n\
         [[outputs]]\nkind = \"figure\"\nfile = \"f.pdf\"\npanels = [\"s.png\"]\n",
    );
    match &scenario.outputs[0].kind {
        armsim::scenario::OutputKind::TimeSeries(series) => assert_eq!(
            &series.panels,
            &[
                armsim::scenario::Panel::Energy,
                armsim::scenario::Panel::Angle
            ]
        ),
        other => panic!("{other:?}"),
    }
    match &scenario.outputs[1].kind {
        armsim::scenario::OutputKind::Figure(spec) => {
            assert_eq!(spec.panels, [0]);
            assert_eq!(spec.layout, (1, 1));
            assert!(spec.letters);
        }
        other => panic!("{other:?}"),
    }
}
