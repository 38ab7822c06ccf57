//! Legends and layout at the sizes papers print (issue 19, parts 2 and 3), measured on the
//! outputs: the words and their boxes in the PDF (`pdftotext -bbox`), the pixels of the PNG,
//! and what `armsim render` says on stderr. Shipped figures are rendered at their own size,
//! at 89 mm and 183 mm wide (300 dpi, 8 pt) and at 350 × 260 px, scale 3.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

/// A word `pdftotext -bbox` read, its box in pt (y down).
#[derive(Debug, Clone)]
struct Word {
    text: String,
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

/// The sizes tried: a shipped size is kept as the block gives it.
const SIZES: [(&str, &str); 4] = [
    ("shipped", ""),
    (
        "89mm",
        "width = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 8\n",
    ),
    (
        "183mm",
        "width = \"183mm\"\nheight = \"120mm\"\ndpi = 300\nfont_size = 8\n",
    ),
    ("small", "size = [350, 260]\nscale = 3\n"),
];

/// Whether poppler's tools are here; under `CI=true` they must be.
fn available() -> bool {
    common::pdf::available("pdftotext")
}

/// The text of `scenarios/<name>.toml`.
fn shipped(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(format!("{name}.toml")),
    )
    .unwrap()
}

/// The scenario `name` with its outputs replaced by copies of the output that writes
/// `file`, one per (new file, extra fields): the size fields and `legend` of the copy are
/// `fields` when given, the block's own otherwise.
fn variants(name: &str, file: &str, copies: &[(String, String)]) -> String {
    let text = shipped(name);
    let mut parts = text.split("[[outputs]]");
    let head = parts.next().unwrap().to_string();
    let block = parts
        .find(|b| b.contains(&format!("file = \"{file}\"")))
        .unwrap_or_else(|| panic!("{name} has no {file}"));
    let mut out = head;
    for (new_file, fields) in copies {
        out.push_str("[[outputs]]\n");
        out.push_str(&format!("file = \"{new_file}\"\n"));
        let sized = fields.contains("size") || fields.contains("width");
        out.push_str(fields);
        for line in block.lines() {
            let key = line.split('=').next().unwrap_or("").trim();
            let replaced = key == "file"
                || key == "legend"
                || (sized
                    && ["size", "scale", "width", "height", "dpi", "font_size"].contains(&key));
            if !replaced {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}

/// `armsim render` of `text` (as `x.toml`), which must succeed: the folder holding it, the
/// outputs' folder and stderr.
fn render(text: &str) -> (tempfile::TempDir, PathBuf, String) {
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("x.toml");
    std::fs::write(&input, text).unwrap();
    let out = folder.path().join("out");
    let output = common::render(&input, &out).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(output.status.success(), "render failed: {stderr}");
    (folder, out.join("x"), stderr)
}

/// The words of a PDF and its page size (pt).
fn words(pdf: &Path) -> (Vec<Word>, (f64, f64)) {
    let output = Command::new("pdftotext")
        .arg("-bbox")
        .arg(pdf)
        .arg("-")
        .output()
        .unwrap();
    assert!(output.status.success());
    let html = String::from_utf8(output.stdout).unwrap();
    let attribute = |tag: &str, name: &str| -> f64 {
        let start = tag.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        let end = start + tag[start..].find('"').unwrap();
        tag[start..end].parse().unwrap()
    };
    let page = html
        .find("<page ")
        .map(|at| {
            let tag = &html[at..at + html[at..].find('>').unwrap()];
            (attribute(tag, "width"), attribute(tag, "height"))
        })
        .unwrap();
    let mut found = Vec::new();
    for piece in html.split("<word ").skip(1) {
        let close = piece.find('>').unwrap();
        let tag = &piece[..close];
        let text = &piece[close + 1..piece.find("</word>").unwrap()];
        let text = text
            .replace("&amp;", "&")
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&apos;", "'");
        found.push(Word {
            text,
            x0: attribute(tag, "xMin"),
            y0: attribute(tag, "yMin"),
            x1: attribute(tag, "xMax"),
            y1: attribute(tag, "yMax"),
        });
    }
    (found, page)
}

fn find<'a>(words: &'a [Word], text: &str) -> Vec<&'a Word> {
    words.iter().filter(|w| w.text == text).collect()
}

/// The warning lines of stderr about output `index`.
fn warnings_of(stderr: &str, index: usize) -> Vec<String> {
    stderr
        .lines()
        .filter(|l| l.starts_with("armsim: warning: "))
        .filter(|l| l.contains(&format!(": outputs[{index}]: ")))
        .map(str::to_string)
        .collect()
}

/// One copy per size in `SIZES` as PDF, with `legend`.
fn pdf_copies(stem: &str, legend: &str) -> Vec<(String, String)> {
    SIZES
        .iter()
        .map(|(tag, fields)| {
            (
                format!("{stem}_{tag}.pdf"),
                format!("{fields}legend = \"{legend}\"\n"),
            )
        })
        .collect()
}

#[test]
fn axis_titles_and_tick_labels_stay_at_column_size() {
    if !available() {
        return;
    }
    for (name, legend) in [("four_joint", "best"), ("damped_driven", "outside")] {
        let copies = pdf_copies("series", legend);
        let (_folder, out, stderr) = render(&variants(name, "series.png", &copies));
        for (file, _) in &copies {
            let (words, _) = words(&out.join(file));
            for title in ["t", "(s)", "energy", "(J)", "(rad)", "(rad/s)"] {
                assert!(
                    !find(&words, title).is_empty(),
                    "{name} {file}: {title:?} missing; {stderr}"
                );
            }
            let numbers = words
                .iter()
                .filter(|w| w.text.trim_start_matches('−').parse::<f64>().is_ok())
                .count();
            assert!(numbers >= 8, "{name} {file}: {numbers} tick labels");
        }
    }
}

/// The y of the x axis title "(rad)" and the x of the colour bar's title "speed", pt.
fn landmarks(words: &[Word], file: &str) -> (f64, f64) {
    let x_title = find(words, "(rad)");
    let bar = find(words, "speed");
    assert_eq!(x_title.len(), 1, "{file}: {words:?}");
    assert_eq!(bar.len(), 1, "{file}: colour bar title missing");
    (x_title[0].y0, bar[0].x0)
}

#[test]
fn a_legend_is_drawn_or_named_in_a_warning_and_never_between_plot_and_colour_bar() {
    if !available() {
        return;
    }
    for (name, file) in [
        ("free_pendulum", "fig1_phase.png"),
        ("underpowered", "fig3_phase.png"),
        ("underpowered_negative", "fig5_phase.png"),
    ] {
        for legend in ["best", "outside"] {
            let copies = pdf_copies("phase", legend);
            let (_folder, out, stderr) = render(&variants(name, file, &copies));
            for (index, (pdf, _)) in copies.iter().enumerate() {
                let (words, _) = words(&out.join(pdf));
                let labels = find(&words, "θ₀");
                let warned = warnings_of(&stderr, index);
                if labels.is_empty() {
                    assert!(
                        warned
                            .iter()
                            .any(|w| w.contains("legend") && w.contains(" left out: no room at ")),
                        "{name} {pdf} {legend}: no legend and no warning: {stderr}"
                    );
                    continue;
                }
                assert!(warned.iter().all(|w| !w.contains("legend")), "{warned:?}");
                let (x_title_top, bar_left) = landmarks(&words, pdf);
                for word in find(&words, "θ₀")
                    .into_iter()
                    .chain(find(&words, "equilibrium"))
                {
                    let below = word.y0 >= x_title_top;
                    let right = word.x0 >= bar_left;
                    let inside = legend == "best" && word.x1 < bar_left && word.y1 < x_title_top;
                    assert!(
                        below || right || inside,
                        "{name} {pdf} {legend}: legend word {word:?} between the plot and the \
                         colour bar (x title at y {x_title_top}, bar title at x {bar_left})"
                    );
                }
            }
        }
    }
}

#[test]
fn the_warning_names_what_is_left_out_and_the_render_goes_on() {
    if !available() {
        return;
    }
    let copies = vec![(
        "basins.pdf".to_string(),
        "width = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 8\n".to_string(),
    )];
    let (_folder, out, stderr) = render(&variants("underpowered_basins", "basins.png", &copies));
    let warned = warnings_of(&stderr, 0);
    assert_eq!(warned.len(), 1, "{stderr}");
    let line = &warned[0];
    assert!(line.contains("x.toml: outputs[0]: "), "{line}");
    assert!(line.ends_with(" left out: no room at 89×66 mm"), "{line}");
    let (words, _) = words(&out.join("basins.pdf"));
    // What the line names is indeed not drawn; the axis titles are.
    if line.contains("legend") {
        assert!(find(&words, "rest").is_empty(), "{line}");
    }
    if line.contains("title") {
        assert!(find(&words, "Under-powered").is_empty(), "{line}");
    }
    assert!(!find(&words, "θ₀").is_empty() || !find(&words, "(rad)").is_empty());
    assert!(!find(&words, "(rad)").is_empty());
}

#[test]
fn legends_list_only_what_is_in_view() {
    if !available() {
        return;
    }
    // The steady rotation runs at about 20 rad/s: above this view.
    let text = variants(
        "underpowered",
        "fig3_phase.png",
        &[("low.pdf".into(), "legend = \"outside\"\n".into())],
    )
    .replace("omega = [-6.0, 22.0]", "omega = [-6.0, 12.0]");
    assert!(
        text.contains("omega = [-6.0, 12.0]"),
        "the view was not changed"
    );
    let (_folder, out, _) = render(&text);
    let (words, _) = words(&out.join("low.pdf"));
    assert!(!find(&words, "equilibrium").is_empty(), "no legend drawn");
    assert!(
        find(&words, "rotation,").is_empty(),
        "a rotation out of view is listed"
    );
}

#[test]
fn a_time_series_has_one_legend_for_the_figure_or_none() {
    if !available() {
        return;
    }
    // Two runs of two joints on three panels: every "(as given)" entry in one block.
    let copies = pdf_copies("series", "best");
    let (_folder, out, stderr) = render(&variants(
        "double_pendulum_sensitivity",
        "series.png",
        &copies,
    ));
    for (index, (file, _)) in copies.iter().enumerate() {
        let (words, page) = words(&out.join(file));
        let given = find(&words, "given");
        if given.is_empty() {
            let warned = warnings_of(&stderr, index);
            assert!(
                warned.iter().any(|w| w.contains("legend")),
                "{file}: no legend, no warning: {stderr}"
            );
            continue;
        }
        let top = given.iter().map(|w| w.y0).fold(f64::INFINITY, f64::min);
        let bottom = given.iter().map(|w| w.y1).fold(0.0, f64::max);
        assert!(
            bottom - top < 0.25 * page.1,
            "{file}: legend entries spread over {:.0} of {:.0} pt: one legend per panel?",
            bottom - top,
            page.1
        );
        // Factored (2 runs of 2 joints): each joint once and each run once; the energy
        // lines, ink in their run's line style, are those entries' very samples and have
        // none of their own (issue 32: no two entries share a sample).
        assert_eq!(given.len(), 1, "{file}: {given:?}");
        assert!(find(&words, "(as").is_empty(), "{file}: {words:?}");
        assert_eq!(find(&words, "joint").len(), 2, "{file}");
    }
    // One joint, one run: every panel's one line is named by its axis title.
    let single = "duration = 3\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\ntorque = 2\n\
        [[outputs]]\nkind = \"timeseries\"\nfile = \"a.pdf\"\n\
        [[outputs]]\nkind = \"timeseries\"\nfile = \"b.pdf\"\nwidth = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 8\n";
    let (_folder, out, stderr) = render(single);
    assert!(warnings_of(&stderr, 0).is_empty() && warnings_of(&stderr, 1).is_empty());
    for file in ["a.pdf", "b.pdf"] {
        let (words, _) = words(&out.join(file));
        let named: Vec<&Word> = words
            .iter()
            .filter(|w| w.text.contains('₁') || w.text == "E")
            .collect();
        assert!(
            named.is_empty(),
            "{file}: one-line panels with a legend: {named:?}"
        );
    }
}

/// Whether a pixel is data ink: a trajectory's colour (closely: viridis' teals come within
/// 40 of the green), or the near-grey dark of manifolds and markers (arrows are coloured,
/// the grid light).
fn is_data(p: [u8; 3]) -> bool {
    const SERIES: [[u8; 3]; 4] = [[0, 114, 178], [230, 159, 0], [0, 158, 115], [213, 94, 0]];
    let near = |c: [u8; 3]| (0..3).all(|k| (i16::from(p[k]) - i16::from(c[k])).abs() < 12);
    let (max, min) = (
        p.iter().copied().max().unwrap(),
        p.iter().copied().min().unwrap(),
    );
    SERIES.iter().any(|&c| near(c)) || (max < 130 && max - min < 25)
}

#[test]
fn a_best_legend_covers_no_data() {
    if !available() {
        return;
    }
    for (name, file) in [
        ("damped_driven", "fig2_phase.png"),
        ("underpowered_negative", "fig5_phase.png"),
        ("free_pendulum", "fig1_phase.png"),
    ] {
        let mut copies = Vec::new();
        for (tag, fields) in SIZES {
            for (legend, ext) in [("best", "pdf"), ("best", "png"), ("none", "png")] {
                copies.push((
                    format!("{tag}_{legend}.{ext}"),
                    format!("{fields}legend = \"{legend}\"\n"),
                ));
            }
        }
        let (_folder, out, _) = render(&variants(name, file, &copies));
        for (tag, _) in SIZES {
            let (words, page) = words(&out.join(format!("{tag}_best.pdf")));
            let labels: Vec<&Word> = words
                .iter()
                .filter(|w| w.text == "θ₀" || w.text == "rotation," || w.text == "equilibrium")
                .collect();
            if labels.is_empty() {
                continue;
            }
            let (x_title_top, bar_left) = landmarks(&words, tag);
            let inside = labels.iter().all(|w| w.y1 < x_title_top && w.x1 < bar_left);
            if !inside {
                continue;
            }
            // The plot is the same with and without an inside legend: what the legend's
            // text stands on in the figure without it must be background.
            let bare = image::open(out.join(format!("{tag}_none.png")))
                .unwrap()
                .to_rgb8();
            let scale = f64::from(bare.width()) / page.0;
            let left = labels.iter().map(|w| w.x0).fold(f64::INFINITY, f64::min);
            let right = labels.iter().map(|w| w.x1).fold(0.0, f64::max);
            let top = labels.iter().map(|w| w.y0).fold(f64::INFINITY, f64::min);
            let bottom = labels.iter().map(|w| w.y1).fold(0.0, f64::max);
            let mut hidden = 0;
            for y in (top * scale) as u32..(bottom * scale) as u32 {
                for x in (left * scale) as u32..(right * scale) as u32 {
                    if is_data(bare.get_pixel(x, y).0) {
                        hidden += 1;
                    }
                }
            }
            assert!(
                hidden <= 2,
                "{name} {tag}: the best legend hides {hidden} data pixels"
            );
        }
    }
}

#[test]
fn at_16_pt_on_89_mm_the_colour_bar_stays_and_a_missing_legend_is_named() {
    if !available() {
        return;
    }
    let copies = vec![(
        "big.pdf".to_string(),
        "width = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 16\nlegend = \"best\"\n"
            .to_string(),
    )];
    let (folder, out, stderr) = render(&variants("damped_driven", "fig2_phase.png", &copies));
    let (words, _) = words(&out.join("big.pdf"));
    let warned = warnings_of(&stderr, 0);
    // The bar's title in one of its forms (all end in its unit) beside the y axis title.
    let units = words
        .iter()
        .filter(|w| w.text.ends_with("rad/s)") || w.text == "rad/s")
        .count();
    assert!(
        units >= 2 || warned.iter().any(|w| w.contains("colour bar")),
        "colour bar gone without a word: {words:?} {stderr}"
    );
    assert!(
        !find(&words, "θ₀").is_empty() || warned.iter().any(|w| w.contains("legend")),
        "legend gone without a word: {stderr}"
    );
    // --markdown lists the warning among the problems.
    let summary = folder.path().join("summary.md");
    let input = folder.path().join("x.toml");
    common::render(&input, &folder.path().join("again"))
        .arg("--markdown")
        .arg(&summary)
        .assert()
        .success();
    let markdown = std::fs::read_to_string(&summary).unwrap();
    for line in &warned {
        let line = line.trim_start_matches("armsim: ");
        let tail = &line[line.find("outputs[0]").unwrap()..];
        assert!(markdown.contains(tail), "{tail:?} not in {markdown}");
    }
}

#[test]
fn at_89_mm_a_long_legend_is_set_smaller_rather_than_left_out_and_never_under_6_pt() {
    if !available() {
        return;
    }
    let column = "width = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 8\n";
    for (name, file, word) in [
        ("underpowered", "fig3_phase.png", "equilibrium"),
        ("underpowered_negative", "fig5_phase.png", "equilibrium"),
        ("underpowered_basins", "basins.png", "rest"),
    ] {
        let copies = vec![("column.pdf".to_string(), column.to_string())];
        let (_folder, out, stderr) = render(&variants(name, file, &copies));
        assert!(
            warnings_of(&stderr, 0)
                .iter()
                .all(|w| !w.contains("legend")),
            "{name}: {stderr}"
        );
        let (words, _) = words(&out.join("column.pdf"));
        let found = find(&words, word);
        assert!(!found.is_empty(), "{name}: no legend word {word:?}");
        // pdftotext's box of a DejaVu word is its font size × 1.164 (ascender to
        // descender) tall: 6 pt text is 6.98 pt; the 8 pt tick labels 9.3 pt.
        let tick = find(&words, "0").first().map(|w| w.y1 - w.y0).unwrap();
        for w in found {
            let tall = w.y1 - w.y0;
            assert!(tall >= 6.0 * 1.16, "{name}: {word:?} is {tall} pt tall");
            assert!(tall <= tick + 0.01, "{name}: legend larger than the ticks");
        }
    }
}

#[test]
fn a_corner_asked_for_is_drawn_there_over_data_or_left_out_with_a_warning() {
    if !available() {
        return;
    }
    let column = "width = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 8\n";
    let copies = vec![
        (
            "ur.pdf".to_string(),
            format!("{column}legend = \"upper-right\"\n"),
        ),
        (
            "ll.pdf".to_string(),
            format!("{column}legend = \"lower-left\"\n"),
        ),
        (
            "tiny.pdf".to_string(),
            "size = [250, 190]\nscale = 3\nlegend = \"upper-right\"\n".to_string(),
        ),
    ];
    let (_folder, out, stderr) = render(&variants("free_pendulum", "fig1_phase.png", &copies));
    for (index, (pdf, _)) in copies.iter().enumerate() {
        let (words, _) = words(&out.join(pdf));
        let (x_title_top, bar_left) = landmarks(&words, pdf);
        let legend: Vec<&Word> = find(&words, "θ₀")
            .into_iter()
            .chain(find(&words, "equilibrium"))
            .collect();
        let warned = warnings_of(&stderr, index);
        if legend.is_empty() {
            assert!(
                index == 2 && warned.iter().any(|w| w.contains("legend left out")),
                "{pdf}: corner legend gone: {stderr}"
            );
            continue;
        }
        assert!(warned.iter().all(|w| !w.contains("legend")), "{warned:?}");
        // Inside the plot (above the x axis title, left of the colour bar), in the corner.
        let zero = find(&words, "0");
        let plot_left = zero.iter().map(|w| w.x1).fold(f64::INFINITY, f64::min);
        for w in &legend {
            assert!(
                w.y1 < x_title_top && w.x1 < bar_left,
                "{pdf}: corner legend word {w:?} outside the plot"
            );
        }
        let all = |f: fn(&Word) -> f64| legend.iter().map(|w| f(w)).collect::<Vec<f64>>();
        let right = all(|w| w.x1).into_iter().fold(0.0, f64::max);
        let left = all(|w| w.x0).into_iter().fold(f64::INFINITY, f64::min);
        let top = all(|w| w.y0).into_iter().fold(f64::INFINITY, f64::min);
        let bottom = all(|w| w.y1).into_iter().fold(0.0, f64::max);
        let middle = 0.5 * (plot_left + bar_left);
        if pdf.starts_with("ur") {
            assert!(
                right > middle && bar_left - right < right - plot_left,
                "{pdf}: not right"
            );
            assert!(top < 0.3 * x_title_top, "{pdf}: not at the top");
        } else if pdf.starts_with("ll") {
            assert!(
                left < middle && left - plot_left < bar_left - left,
                "{pdf}: not left"
            );
            assert!(bottom > 0.6 * x_title_top, "{pdf}: not at the bottom");
        }
    }
}

#[test]
fn an_outside_legend_at_column_size_leaves_the_plot_most_of_the_figure() {
    if !available() {
        return;
    }
    let column = "width = \"89mm\"\nheight = \"100mm\"\ndpi = 300\nfont_size = 8\n";
    let copies = vec![("column.pdf".to_string(), column.to_string())];
    let (_folder, out, _) = render(&variants("four_joint_compare", "series.png", &copies));
    let (series, page) = words(&out.join("column.pdf"));
    let model: Vec<&Word> = find(&series, "model,")
        .into_iter()
        .chain(find(&series, "model"))
        .chain(find(&series, "joint"))
        .collect();
    assert!(model.len() >= 6, "{model:?}");
    let top = model.iter().map(|w| w.y0).fold(f64::INFINITY, f64::min);
    let bottom = model.iter().map(|w| w.y1).fold(0.0, f64::max);
    assert!(
        bottom - top < 0.25 * page.1,
        "four_joint_compare: the legend takes {:.0} of {:.0} pt",
        bottom - top,
        page.1
    );
    // fig1: the x axis title stands low in the figure, not pushed up by a tall legend.
    let copies = vec![(
        "fig1.pdf".to_string(),
        "width = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 8\nlegend = \"outside\"\n"
            .to_string(),
    )];
    let (_folder, out, _) = render(&variants("free_pendulum", "fig1_phase.png", &copies));
    let (fig1, page) = words(&out.join("fig1.pdf"));
    let (x_title_top, _) = landmarks(&fig1, "fig1.pdf");
    assert!(
        x_title_top > 0.65 * page.1,
        "fig1: the x axis title at {x_title_top:.0} of {:.0} pt",
        page.1
    );
}

#[test]
fn several_runs_of_several_joints_share_a_factored_legend() {
    if !available() {
        return;
    }
    let copies = pdf_copies("series", "outside");
    let (_folder, out, stderr) = render(&variants("four_joint_compare", "series.png", &copies));
    for (index, (file, _)) in copies.iter().enumerate() {
        let (words, _) = words(&out.join(file));
        if find(&words, "joint").is_empty() {
            let warned = warnings_of(&stderr, index);
            assert!(
                warned.iter().any(|w| w.contains("legend")),
                "{file}: {stderr}"
            );
            continue;
        }
        // One entry per joint and one per run: "joint" four times, each run's name once,
        // the paper model's with its energy's note ("paper model, E not conserved"); the
        // energy lines have no entries of their own (their samples are the runs').
        assert_eq!(find(&words, "joint").len(), 4, "{file}: {words:?}");
        for run in ["model", "model,"] {
            assert_eq!(find(&words, run).len(), 1, "{file}: {run:?}");
        }
        assert_eq!(find(&words, "conserved").len(), 1, "{file}");
        assert!(find(&words, "(rigid").is_empty(), "{file}: {words:?}");
    }
}

/// The dark runs (px) along row `y` from `x0` to `x1` of `image` darker than `limit`, and
/// the darkest value seen.
fn runs(image: &image::RgbImage, y: u32, (x0, x1): (u32, u32), limit: u8) -> (Vec<u32>, u8) {
    let (mut found, mut run, mut darkest) = (Vec::new(), 0, 255);
    for x in x0..x1 {
        let p = image.get_pixel(x, y).0;
        let v = *p.iter().max().unwrap();
        darkest = darkest.min(v);
        if v < limit {
            run += 1;
        } else if run > 0 {
            found.push(run);
            run = 0;
        }
    }
    if run > 0 {
        found.push(run);
    }
    (found, darkest)
}

#[test]
fn the_sweep_legend_tells_a_jump_from_the_papers_estimate_and_shows_arrowheads() {
    if !available() {
        return;
    }
    let column = "width = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 8\n";
    let copies = vec![
        ("s.pdf".to_string(), column.to_string()),
        ("s.png".to_string(), column.to_string()),
    ];
    let (_folder, out, _) = render(&variants("underpowered_sweep", "sweep.png", &copies));
    let (words, page) = words(&out.join("s.pdf"));
    let png = image::open(out.join("s.png")).unwrap().to_rgb8();
    let scale = f64::from(png.width()) / page.0;
    let swatch = |word: &str| {
        let w = find(&words, word)[0].clone();
        let em = 8.0;
        let y = (0.5 * (w.y0 + w.y1) * scale) as u32;
        let left = ((w.x0 - 2.3 * em) * scale) as u32;
        let right = ((w.x0 - 0.3 * em) * scale) as u32;
        (y, left, right)
    };
    // The jump: short ink dashes over the swatch's first half, an arrowhead after them
    // (rows above and below the line's middle dark there too).
    let (y, left, right) = swatch("jumps");
    let middle = (left + right) / 2;
    let (jump, jump_dark) = runs(&png, y, (left, middle), 128);
    assert!(jump.len() >= 2 && jump_dark < 70, "{jump:?} {jump_dark}");
    let beside = (y as f64 + 0.04 * 8.0 * scale) as u32;
    let (head, _) = runs(&png, beside, (middle, right), 128);
    assert!(!head.is_empty(), "no arrowhead on the jump's swatch");
    // The estimate: grey, longer dashes.
    let (y, left, right) = swatch("paper's");
    let (estimate, estimate_dark) = runs(&png, y, (left, right), 200);
    assert!(
        estimate.len() >= 2 && estimate_dark > 80,
        "{estimate:?} {estimate_dark}"
    );
    let mean = |r: &[u32]| r.iter().sum::<u32>() as f64 / r.len() as f64;
    assert!(
        mean(&estimate) > 2.0 * mean(&jump),
        "dashes alike: jump {jump:?}, estimate {estimate:?}"
    );
    // Going up: the step dots and arrowheads of its line (thicker than the line where
    // they stand).
    let (y, left, right) = swatch("going");
    let off = (y as f64 + 0.1 * 8.0 * scale) as u32;
    let (marks, _) = runs(&png, off, (left, right), 200);
    assert!(!marks.is_empty(), "the swatch shows no markers");
}

#[test]
fn the_colour_bar_title_is_never_smaller_than_its_tick_labels_above_6_pt() {
    if !available() {
        return;
    }
    let column = "width = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 8\n";
    let copies = vec![("fig1.pdf".to_string(), column.to_string())];
    let (_folder, out, stderr) = render(&variants("free_pendulum", "fig1_phase.png", &copies));
    let (words, _) = words(&out.join("fig1.pdf"));
    let tick = find(&words, "14").first().map(|w| w.y1 - w.y0).unwrap();
    let speed = find(&words, "speed");
    if speed.is_empty() {
        assert!(
            warnings_of(&stderr, 0)
                .iter()
                .any(|w| w.contains("colour bar title"))
        );
        return;
    }
    // Set vertically: the text's height is its box's width; "14"'s box is 8 pt × 1.164.
    let tall = speed[0].x1 - speed[0].x0;
    assert!(
        tall >= tick - 0.01,
        "bar title {tall} pt tall, ticks {tick} pt"
    );
}

#[test]
fn a_steady_rotation_above_the_view_is_named_not_dropped_silently() {
    // The under-powered arm at τ = 4.5 N·m ends in a steady rotation near
    // τ/(B m L²) = 22.5 rad/s: a view up to 22 rad/s cannot show it or its legend entry.
    let scenario = |top: f64| {
        format!(
            "duration = 10\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\ntorque = 4.5\n\
             angle = -1.5707963267948966\n[[outputs]]\nkind = \"phase\"\nfile = \"p.png\"\n\
             size = [400, 300]\ntheta = [-4.0, 26.0]\nomega = [-6.0, {top}]\n\
             trajectories = [{{ angle = -3.141592653589793, velocity = 0.0 }}]\n"
        )
    };
    let (_folder, out, stderr) = render(&scenario(22.0));
    assert!(out.join("p.png").is_file());
    let line: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains("steady rotation"))
        .collect();
    assert_eq!(line.len(), 1, "{stderr}");
    assert!(
        line[0].contains("outputs[0]") && line[0].contains("outside omega"),
        "{stderr}"
    );
    let (_folder, _, stderr) = render(&scenario(30.0));
    assert!(!stderr.contains("steady rotation"), "{stderr}");
}
