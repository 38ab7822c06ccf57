//! Angles as a paper prints them, and arrows as matplotlib's quiver draws them, measured on
//! the outputs: Figure 2's θ axis reads π multiples in the PDF's text (`pdftotext -bbox`)
//! and its θ̇ axis none; a frame with `angle_unit = "deg"` has its caption in °/s; the
//! phase plane's arrows have the shaft, head and length of matplotlib's reference figures
//! at 800×600 and at 89 mm, 300 dpi.

use crate::common;

use common::pdf::{Word, available, words};

use armsim::render::render_scenario;
use armsim::scenario::Format;

#[test]
fn figure_2_reads_pi_multiples_on_its_theta_axis_and_none_on_its_velocity_axis() {
    if !available("pdftotext") {
        return;
    }
    let mut scenario = common::load("damped_driven.toml");
    scenario.outputs.retain(|o| o.format == Format::Pdf);
    assert_eq!(scenario.outputs.len(), 1, "Figure 2 as PDF");
    let folder = tempfile::tempdir().unwrap();
    render_scenario(
        &scenario,
        folder.path(),
        "x",
        armsim::deadline::Cancel::never(),
        &|_| {},
    )
    .unwrap();
    let ((width, height), words) = words(&folder.path().join(&scenario.outputs[0].file));
    // The θ axis title "θ (rad)": its tick labels are the words just above it.
    let title = words
        .iter()
        .filter(|w| w.text == "(rad)")
        .max_by(|a, b| a.y.0.total_cmp(&b.y.0))
        .expect("the θ axis title");
    let above: Vec<&Word> = words
        .iter()
        .filter(|w| w.y.1 <= title.y.0 + 0.5 && w.y.0 > title.y.0 - 0.12 * height)
        .filter(|w| w.x.0 > 0.09 * width && w.x.1 < 0.9 * width)
        .collect();
    // One row: the lowest line of words above the title (a legend may sit higher up).
    let row = above.iter().map(|w| w.y.1).fold(f64::MIN, f64::max);
    let theta_ticks: Vec<&str> = above
        .iter()
        .filter(|w| (w.y.1 - row).abs() < 1.0)
        .map(|w| w.text.as_str())
        .collect();
    // −2 to 30 rad: 0, 2π, 4π, 6π, 8π (main's code wrote 0, 5, 10, …, 30).
    for label in ["0", "2π", "4π", "6π", "8π"] {
        assert!(
            theta_ticks.contains(&label),
            "{label} not in {theta_ticks:?}"
        );
    }
    assert!(
        theta_ticks.iter().all(|t| *t == "0" || t.ends_with('π')),
        "{theta_ticks:?}"
    );
    // The θ̇ axis' labels, left of the plot: numbers, never π.
    let velocity_ticks: Vec<&str> = words
        .iter()
        .filter(|w| w.x.1 < 0.1 * width && w.y.1 < title.y.0)
        .map(|w| w.text.as_str())
        .collect();
    for label in ["−4", "0", "2", "6"] {
        assert!(
            velocity_ticks.contains(&label),
            "{label} not in {velocity_ticks:?}"
        );
    }
    assert!(
        velocity_ticks.iter().all(|t| !t.contains('π')),
        "{velocity_ticks:?}"
    );
}

#[test]
fn angle_ticks_decimal_keeps_round_numbers() {
    if !available("pdftotext") {
        return;
    }
    let text = format!(
        "{}angle_ticks = \"decimal\"\n",
        PHASE.replace("file = \"phase.png\"", "file = \"phase.pdf\"")
    );
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("decimal.toml");
    std::fs::write(&input, text).unwrap();
    common::render(&input, &folder.path().join("out"))
        .assert()
        .success();
    let (_, words) = words(&folder.path().join("out/decimal/phase.pdf"));
    assert!(words.iter().all(|w| !w.text.contains('π')));
    assert!(words.iter().any(|w| w.text == "30"));
}

#[test]
fn a_frame_in_degrees_gives_its_rates_in_degrees_per_second() {
    if !available("pdftotext") {
        return;
    }
    let scenario = r#"duration = 1.0
fps = 10

[[joints]]
length = 1.0
mass = 1.0
angle = 0.0
velocity = 1.5707963267948966

[[variants]]
angle_offset = 0.1

[[outputs]]
kind = "frame"
file = "still.pdf"
t = 0.0
angle_unit = "deg"
"#;
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("still.toml");
    std::fs::write(&input, scenario).unwrap();
    common::render(&input, &folder.path().join("out"))
        .assert()
        .success();
    let pdf = folder.path().join("out/still/still.pdf");
    let (_, words) = words(&pdf);
    let text: Vec<&str> = words.iter().map(|w| w.text.as_str()).collect();
    // π/2 rad/s at t = 0 is 90°/s; the faint arm's start offset of 0.1 rad is 5.73°.
    assert!(text.contains(&"90°/s"), "{text:?}");
    assert!(text.contains(&"5.73°"), "{text:?}");
    assert!(!text.iter().any(|t| t.contains("rad")), "{text:?}");
}

/// Figure 2's phase plane without trajectories or legend, so that the lower part of the
/// plot holds only arrows (its steady rotation runs at θ̇ ≈ 3.4 to 5 rad/s, above).
const PHASE: &str = r#"duration = 20.0
fps = 30

[[joints]]
length = 5.0
mass = 1.0
friction = 0.5
torque = 50.0

[[outputs]]
kind = "phase"
file = "phase.png"
size = [800, 600]
theta = [-2.0, 30.0]
omega = [-4.0, 7.0]
arrows = [32, 22]
legend = "none"
"#;

/// What the arrows measure: medians over arrows, device px.
#[derive(Debug, Clone, Copy)]
struct ArrowSize {
    /// Along the arrow: stations (1 px apart) covered by more than 0.3 px.
    length: f64,
    /// Across the shaft: coverage (px) per station over the tail's first third.
    shaft: f64,
    /// Across the head at its widest station, px.
    head_width: f64,
    /// The head's area beyond the shaft as a triangle as wide as the head: twice that
    /// area over (head width − shaft), px.
    head_length: f64,
}

/// matplotlib's reference figures (`/work/shared/reference/`, made by its
/// `make_reference.py`), measured with this file's [`measure`] ported from the Python
/// script that measured them (a pure-Python PNG reader; arrows in the lower 40 % of the
/// plot, inside its frame, found as 8-connected pixels darker than 15 %):
/// `fig2_phase_matplotlib.png` (800×600, `width=0.0025`) over 249 arrows, and
/// `fig2_phase_89mm_matplotlib.png` (1051×779, 300 dpi, `width=0.003`: 0.5 pt there)
/// over 202 arrows.
const MATPLOTLIB_800: ArrowSize = ArrowSize {
    length: 13.0,
    shaft: 1.58,
    head_width: 3.80,
    head_length: 6.19,
};
const MATPLOTLIB_89MM: ArrowSize = ArrowSize {
    length: 15.0,
    shaft: 2.08,
    head_width: 5.21,
    head_length: 7.92,
};

#[test]
fn arrows_are_shaped_as_matplotlibs_quiver_at_800_by_600_and_at_89_mm() {
    let column = PHASE.replace(
        "size = [800, 600]",
        "width = \"89mm\"\nheight = \"66mm\"\ndpi = 300\nfont_size = 8",
    );
    for (text, reference) in [
        (PHASE.to_string(), MATPLOTLIB_800),
        (column, MATPLOTLIB_89MM),
    ] {
        let folder = tempfile::tempdir().unwrap();
        let input = folder.path().join("arrows.toml");
        std::fs::write(&input, text).unwrap();
        common::render(&input, &folder.path().join("out"))
            .assert()
            .success();
        let image = image::open(folder.path().join("out/arrows/phase.png"))
            .unwrap()
            .to_rgb8();
        let measured = measure(&image);
        eprintln!("{}×{}: {measured:?}", image.width(), image.height());
        let within = |got: f64, want: f64| (got - want).abs() <= 0.15 * want;
        assert!(
            within(measured.shaft, reference.shaft)
                && within(measured.head_width, reference.head_width)
                && within(measured.length, reference.length)
                && within(measured.head_length, reference.head_length),
            "{}×{}: {measured:?}, matplotlib {reference:?}",
            image.width(),
            image.height()
        );
    }
}

/// The plot's frame: left, top, right, bottom px (rows and columns that are dark for 90 %
/// of their length).
fn frame(image: &image::RgbImage) -> (u32, u32, u32, u32) {
    let (w, h) = image.dimensions();
    let dark = |x: u32, y: u32| {
        image
            .get_pixel(x, y)
            .0
            .iter()
            .map(|&c| u32::from(c))
            .sum::<u32>()
            < 384
    };
    let rows: Vec<u32> = (0..h)
        .filter(|&y| (w / 4..w / 2).filter(|&x| dark(x, y)).count() as f64 > 0.9 * f64::from(w / 4))
        .collect();
    let (top, bottom) = (rows[0], *rows.last().unwrap());
    let full = |x: u32| {
        (top..=bottom).filter(|&y| dark(x, y)).count() as f64 > 0.9 * f64::from(bottom - top)
    };
    let left = (0..w).find(|&x| full(x)).unwrap();
    let right = (left + w / 3..w).find(|&x| full(x)).unwrap();
    (left, top, right, bottom)
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    assert!(n > 0);
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Median arrow sizes in the lower 40 % of the plot: each arrow is a connected set of
/// pixels darker than 15 %, with its anti-aliased rim; its coverage is its darkness
/// against its darkest pixel's; its axis is the coverage's principal axis, and its
/// profile the coverage summed over 1 px stations along that axis (head last).
fn measure(image: &image::RgbImage) -> ArrowSize {
    let (l, t, r, b) = frame(image);
    let (x0, y0, x1, y1) = (l + 3, b - (0.4 * f64::from(b - t)) as u32, r - 2, b - 2);
    let sum =
        |x: u32, y: u32| -> f64 { image.get_pixel(x, y).0.iter().map(|&c| f64::from(c)).sum() };
    let dark = |x: u32, y: u32| (765.0 - sum(x, y)) / 765.0 > 0.15;
    let inside = |x: i64, y: i64| {
        x >= i64::from(x0) && x < i64::from(x1) && y >= i64::from(y0) && y < i64::from(y1)
    };
    let mut seen = std::collections::HashSet::new();
    let mut sizes = Vec::new();
    for y in y0..y1 {
        for x in x0..x1 {
            if !dark(x, y) || !seen.insert((i64::from(x), i64::from(y))) {
                continue;
            }
            let mut stack = vec![(i64::from(x), i64::from(y))];
            let mut pixels = Vec::new();
            while let Some((a, c)) = stack.pop() {
                pixels.push((a, c));
                for (da, dc) in NEIGHBOURS {
                    let q = (a + da, c + dc);
                    if inside(q.0, q.1) && dark(q.0 as u32, q.1 as u32) && seen.insert(q) {
                        stack.push(q);
                    }
                }
            }
            let (xs, ys): (Vec<i64>, Vec<i64>) = pixels.iter().copied().unzip();
            let span = |v: &[i64]| v.iter().max().unwrap() - v.iter().min().unwrap();
            if pixels.len() < 8 || span(&xs) > 40 || span(&ys) > 40 {
                continue;
            }
            let mut rim: Vec<(i64, i64)> = pixels
                .iter()
                .flat_map(|&(a, c)| {
                    NEIGHBOURS
                        .iter()
                        .chain(&[(0, 0)])
                        .map(move |(da, dc)| (a + da, c + dc))
                })
                .collect();
            rim.sort_unstable();
            rim.dedup();
            let at = |(a, c): (i64, i64)| sum(a as u32, c as u32);
            let core = rim.iter().map(|&p| at(p)).fold(f64::INFINITY, f64::min);
            let cover: Vec<((f64, f64), f64)> = rim
                .iter()
                .map(|&p| {
                    (
                        (p.0 as f64, p.1 as f64),
                        ((765.0 - at(p)) / (765.0 - core)).clamp(0.0, 1.0),
                    )
                })
                .collect();
            let area: f64 = cover.iter().map(|c| c.1).sum();
            let mx = cover.iter().map(|((x, _), c)| x * c).sum::<f64>() / area;
            let my = cover.iter().map(|((_, y), c)| y * c).sum::<f64>() / area;
            let moment = |f: &dyn Fn(f64, f64) -> f64| {
                cover
                    .iter()
                    .map(|((x, y), c)| f(x - mx, y - my) * c)
                    .sum::<f64>()
                    / area
            };
            let (sxx, syy, sxy) = (
                moment(&|x, _| x * x),
                moment(&|_, y| y * y),
                moment(&|x, y| x * y),
            );
            let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
            let (ux, uy) = (angle.cos(), angle.sin());
            let mut stations = std::collections::BTreeMap::new();
            for ((x, y), c) in &cover {
                let s = ((x - mx) * ux + (y - my) * uy).floor() as i64;
                *stations.entry(s).or_insert(0.0) += c;
            }
            let kept: Vec<i64> = stations
                .iter()
                .filter(|(_, v)| **v > 0.05)
                .map(|(k, _)| *k)
                .collect();
            let mut profile: Vec<f64> = (kept[0]..=*kept.last().unwrap())
                .map(|k| stations.get(&k).copied().unwrap_or(0.0))
                .collect();
            let half = profile.len() / 2;
            let head_first = profile[..half].iter().sum::<f64>()
                > profile[profile.len() - half..].iter().sum::<f64>();
            if head_first {
                profile.reverse();
            }
            if profile.len() <= 4 {
                continue;
            }
            let shaft = median(profile[1..profile.len() / 3 + 1].to_vec());
            let head_width = profile.iter().copied().fold(0.0, f64::max);
            if head_width - shaft < 0.2 {
                continue;
            }
            let beyond: f64 = profile.iter().map(|v| (v - shaft).max(0.0)).sum();
            sizes.push(ArrowSize {
                length: profile.iter().filter(|&&v| v > 0.3).count() as f64,
                shaft,
                head_width,
                head_length: 2.0 * beyond / (head_width - shaft),
            });
        }
    }
    assert!(sizes.len() > 100, "{} arrows", sizes.len());
    ArrowSize {
        length: median(sizes.iter().map(|s| s.length).collect()),
        shaft: median(sizes.iter().map(|s| s.shaft).collect()),
        head_width: median(sizes.iter().map(|s| s.head_width).collect()),
        head_length: median(sizes.iter().map(|s| s.head_length).collect()),
    }
}

const NEIGHBOURS: [(i64, i64); 8] = [
    (-1, -1),
    (-1, 0),
    (-1, 1),
    (0, -1),
    (0, 1),
    (1, -1),
    (1, 0),
    (1, 1),
];
