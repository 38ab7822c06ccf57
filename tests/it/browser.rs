//! The gallery and the diff report opened in a real browser: Debian's Chromium driven by
//! its ChromeDriver over WebDriver, from `file://` URLs as a CI artifact is opened. Every
//! image must load and every link resolve to a file in the folder.
//!
//! `.ci/run` installs `chromium` and `chromium-driver`. Elsewhere a machine without them
//! skips this test, saying so; under `CI=true` a missing browser fails it.

use crate::common;

use std::path::{Path, PathBuf};

use common::webdriver::Browser;
use common::{armsim, render};

/// Waits for every image, then reports each image's state and every link's resolved URL.
const INSPECT: &str = r#"
const images = Array.from(document.images);
Promise.all(images.map(i => i.complete ? Promise.resolve() :
    new Promise(r => { i.onload = r; i.onerror = r; })))
  .then(() => done({
    images: images.map(i => ({ src: i.src, loaded: i.complete && i.naturalWidth > 0,
                               width: i.naturalWidth })),
    links: Array.from(document.links).map(a => a.href),
    scripts: document.scripts.length,
  }));
"#;

/// The file a `file://` URL names (fragments dropped, percent-decoding undone).
fn file_of(url: &str) -> PathBuf {
    let path = url
        .strip_prefix("file://")
        .unwrap_or_else(|| panic!("{url} is not a file:// URL"));
    let path = path.split('#').next().unwrap();
    let bytes = path.as_bytes();
    let mut decoded = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            decoded.push(u8::from_str_radix(&path[i + 1..i + 3], 16).unwrap());
            i += 3;
        } else {
            decoded.push(bytes[i]);
            i += 1;
        }
    }
    PathBuf::from(String::from_utf8(decoded).unwrap())
}

/// Opens `page` and checks that it loaded every image and links only to existing files
/// inside `folder`; returns how many images and links it had.
fn check_page(browser: &Browser, folder: &Path, page: &Path) -> (usize, usize) {
    let url = format!("file://{}", page.display());
    browser.open(&url);
    let found = browser.run(INSPECT);
    assert_eq!(found["scripts"], 0, "the page needs no script");
    let images = found["images"].as_array().unwrap();
    for image in images {
        assert_eq!(image["loaded"], true, "{image} did not load in {url}");
    }
    let links = found["links"].as_array().unwrap();
    for link in links {
        let link = link.as_str().unwrap();
        let file = file_of(link);
        assert!(
            file.starts_with(folder),
            "{link} leaves {}",
            folder.display()
        );
        assert!(file.is_file(), "{link} from {url} resolves to nothing");
    }
    (images.len(), links.len())
}

#[test]
fn the_gallery_and_the_diff_report_load_every_image_and_resolve_every_link() {
    let Some(browser) = Browser::start() else {
        return;
    };
    let root = tempfile::tempdir().unwrap();
    let root = root.path().canonicalize().unwrap();
    let scenarios = root.join("scenarios");
    std::fs::create_dir_all(&scenarios).unwrap();
    // Every kind of artifact, a title to escape and file names that need percent-encoding.
    let text = "title = \"Arm <b>&</b> #1\"\nduration = 2\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = 30\nfriction = 2\n[[outputs]]\nkind = \"animation\"\nfile = \"arm.gif\"\nsize = [160, 120]\n[[outputs]]\nkind = \"phase\"\nfile = \"plane #1.svg\"\nsize = [240, 180]\n[[outputs]]\nkind = \"phase\"\nfile = \"plane.pdf\"\nsize = [240, 180]\n[[outputs]]\nkind = \"timeseries\"\nfile = \"séries 50%.png\"\nsize = [240, 180]\n[[outputs]]\nkind = \"basins\"\nfile = \"basins.png\"\nsize = [160, 120]\nresolution = [16, 12]\nhorizon = 10\ndata = \"basins.csv\"\ntrajectories = [[0, 0]]\n";
    std::fs::write(scenarios.join("arm.toml"), text).unwrap();
    std::fs::write(
        scenarios.join("other.toml"),
        text.replace("torque = 30", "torque = 5")
            .replace("<b>&</b> #1", "two"),
    )
    .unwrap();
    let out = root.join("out");
    render(&scenarios, &out).assert().success();
    let (images, links) = check_page(&browser, &out, &out.join("index.html"));
    // Per scenario: GIF, SVG, two PNGs shown; the PDF, the CSV, summary.json and
    // scenario.toml linked, and each image links to itself.
    assert_eq!(images, 8);
    assert_eq!(links, 2 * 4 + 8 + 2, "and a table of contents of two");

    // The report of a change: baseline, new and difference pictures side by side.
    let baseline = root.join("baseline");
    render(&scenarios, &baseline).assert().success();
    std::fs::write(
        scenarios.join("arm.toml"),
        text.replace("torque = 30", "torque = 31"),
    )
    .unwrap();
    render(&scenarios, &out).assert().success();
    let report = root.join("report");
    armsim()
        .arg("diff")
        .arg(&baseline)
        .arg(&out)
        .arg("--report")
        .arg(&report)
        .assert()
        .code(1);
    let (images, links) = check_page(&browser, &report, &report.join("index.html"));
    // The GIF, the two PNGs (3 pictures each) and the SVG (2) changed.
    assert_eq!(images, 3 * 3 + 2, "{images} images, {links} links");
    // One picture at a time, the new one first; the baseline button swaps it in place.
    let shown = browser.run(SWAP);
    assert_eq!(shown["before"], serde_json::json!(["new"]), "{shown}");
    assert_eq!(shown["after"], serde_json::json!(["baseline"]), "{shown}");
    assert_eq!(shown["side_by_side"], 3, "{shown}");
    // Side by side: baseline and new half the row each, in a row of their own under the
    // buttons; the difference under them at the row's full width.
    let at = |figure: &str, key: &str| shown[figure][key].as_f64().unwrap();
    let row = shown["row"].as_f64().unwrap();
    let buttons = shown["buttons"].as_f64().unwrap();
    assert!(at("baseline", "top") >= buttons, "{shown}");
    assert_eq!(at("baseline", "top"), at("new", "top"), "{shown}");
    assert!(at("new", "left") > at("baseline", "left"), "{shown}");
    for figure in ["baseline", "new"] {
        let width = at(figure, "width");
        assert!(
            (0.45 * row..=0.5 * row).contains(&width),
            "{figure}: {shown}"
        );
    }
    assert!(at("difference", "top") > at("baseline", "top"), "{shown}");
    assert!(at("difference", "width") > 0.99 * row, "{shown}");
}

/// Which figures of the report's first picture section are displayed: at first, after a
/// click on its "baseline" label, and after one on "side by side".
const SWAP: &str = r#"
const swap = document.querySelector('.swap');
const shown = () => Array.from(swap.querySelectorAll('figure'))
  .filter(f => getComputedStyle(f).display !== 'none').map(f => f.className);
const before = shown();
swap.querySelector('label[for$="-baseline"]').click();
const after = shown();
swap.querySelector('label[for$="-side-by-side"]').click();
const rect = c => swap.querySelector('figure.' + c).getBoundingClientRect();
const box = c => ({ top: rect(c).top, left: rect(c).left, width: rect(c).width });
done({ before, after, side_by_side: shown().length,
       buttons: swap.querySelector('label[for$="-side-by-side"]').getBoundingClientRect().bottom,
       row: swap.getBoundingClientRect().width,
       baseline: box('baseline'), new: box('new'), difference: box('difference') });
"#;

/// Renders `text` (as `wide.toml`) into a temporary folder's `out/`, opens its gallery in
/// a window `width` px wide and checks that every image loads and every link resolves; the
/// folder (kept while it lives) and `out/`.
fn gallery_in_window(browser: &Browser, text: &str, width: u32) -> (tempfile::TempDir, PathBuf) {
    let root = tempfile::tempdir().unwrap();
    let folder = root.path().canonicalize().unwrap();
    let input = folder.join("wide.toml");
    std::fs::write(&input, text).unwrap();
    let out = folder.join("out");
    render(&input, &out).assert().success();
    browser.command(
        "POST",
        "window/rect",
        serde_json::json!({"width": width, "height": 1000}),
    );
    check_page(browser, &out, &out.join("index.html"));
    (root, out)
}

/// In a window 1400 px wide the gallery's figures fill more than one column, and a
/// 800 px figure is shown wider than 600 px (the old column held it to 560 px).
#[test]
fn the_gallery_uses_the_width_of_a_1400_px_window() {
    let Some(browser) = Browser::start() else {
        return;
    };
    let (_root, _out) = gallery_in_window(
        &browser,
        "duration = 1\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = 3\n[[outputs]]\nkind = \"phase\"\nfile = \"plane.png\"\nsize = [800, 600]\n[[outputs]]\nkind = \"timeseries\"\nfile = \"series.png\"\nsize = [800, 600]\n",
        1400,
    );
    let found = browser.run(
        r#"const figures = Array.from(document.querySelectorAll('.images figure'));
        done({ window: window.innerWidth,
               lefts: figures.map(f => Math.round(f.getBoundingClientRect().left)),
               tops: figures.map(f => Math.round(f.getBoundingClientRect().top)),
               widths: figures.map(f => f.querySelector('img').getBoundingClientRect().width) });"#,
    );
    let window = found["window"].as_f64().unwrap();
    assert!((1300.0..=1400.0).contains(&window), "{found}");
    let tops = found["tops"].as_array().unwrap();
    let lefts = found["lefts"].as_array().unwrap();
    assert_eq!(tops.len(), 2, "{found}");
    assert_eq!(tops[0], tops[1], "two figures side by side: {found}");
    assert_ne!(lefts[0], lefts[1], "{found}");
    for width in found["widths"].as_array().unwrap() {
        assert!(width.as_f64().unwrap() > 600.0, "{found}");
    }
}

/// In a window 1920 px wide two 800 px figures share a row at their native width (three
/// 480 px columns held them to ~615 px), and a 1200 px composite spans a row of its own.
#[test]
fn the_gallery_keeps_800_px_figures_whole_at_1920_px_and_wide_ones_span_the_row() {
    let Some(browser) = Browser::start() else {
        return;
    };
    let (_root, _out) = gallery_in_window(
        &browser,
        "duration = 1\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = 3\n[[outputs]]\nkind = \"phase\"\nfile = \"plane.png\"\nsize = [800, 600]\n[[outputs]]\nkind = \"timeseries\"\nfile = \"series.png\"\nsize = [800, 600]\n[[outputs]]\nkind = \"phase\"\nfile = \"wide.png\"\nsize = [1200, 400]\n",
        1920,
    );
    let found = browser.run(
        r#"const figures = Array.from(document.querySelectorAll('.images figure'));
        done({ window: window.innerWidth,
               tops: figures.map(f => Math.round(f.getBoundingClientRect().top)),
               lefts: figures.map(f => Math.round(f.getBoundingClientRect().left)),
               figures: figures.map(f => f.getBoundingClientRect().width),
               widths: figures.map(f => f.querySelector('img').getBoundingClientRect().width) });"#,
    );
    let window = found["window"].as_f64().unwrap();
    assert!((1800.0..=1920.0).contains(&window), "{found}");
    let at = |key: &str, i: usize| found[key][i].as_f64().unwrap();
    assert_eq!(at("tops", 0), at("tops", 1), "two in a row: {found}");
    assert!(
        at("widths", 0) > 799.0 && at("widths", 1) > 799.0,
        "{found}"
    );
    assert!(at("tops", 2) > at("tops", 0), "the wide one below: {found}");
    assert_eq!(at("lefts", 2), at("lefts", 0), "{found}");
    assert!(
        at("figures", 2) > at("figures", 0) * 2.0,
        "a whole row: {found}"
    );
    assert!(at("widths", 2) > 1199.0, "{found}");
}

/// An APNG animation (`.png`) shows inline in the gallery: Chromium decodes it, at its size.
#[test]
fn the_gallery_shows_an_apng_inline() {
    let Some(browser) = Browser::start() else {
        return;
    };
    let root = tempfile::tempdir().unwrap();
    let root = root.path().canonicalize().unwrap();
    let input = root.join("spin.toml");
    let text = "duration = 1\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = 30\nfriction = 2\n[[outputs]]\nkind = \"animation\"\nfile = \"arm.png\"\nsize = [160, 120]\ntrail = true\n";
    std::fs::write(&input, text).unwrap();
    let out = root.join("out");
    render(&input, &out).assert().success();
    let (images, _) = check_page(&browser, &out, &out.join("index.html"));
    assert_eq!(images, 1);
    let found = browser.run(INSPECT);
    let image = &found["images"][0];
    assert!(
        image["src"].as_str().unwrap().ends_with("spin/arm.png"),
        "{image}"
    );
    assert_eq!(image["width"], 160, "{image}");
}
