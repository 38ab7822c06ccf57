//! Stroboscopic stills (`kind = "strobe"`): poses where an independent integration puts
//! the arm, measured on the image; the time colour bar's labels in the PDF; bad fields
//! refused in one line; the same bytes on every render.

use crate::common;

use common::pdf::{Word, available, words};

use std::path::{Path, PathBuf};

/// One joint of the paper's model (exact for one joint), swinging down from 0.5 rad under
/// a torque too weak to hold it, drawn at t = 0.2, 0.5, …, 2.0 s in one colour.
const SWING: &str = r#"duration = 3.0
fps = 30

[[joints]]
length = 1.0
mass = 1.0
friction = 0.3
torque = 2.0
angle = 0.5

[[outputs]]
kind = "strobe"
file = "s.png"
size = [500, 500]
scale = 2
t = [0.2, 2.0]
every = 0.3
fade = false
caption = false

[[outputs]]
kind = "strobe"
file = "s.pdf"
size = [500, 500]
t = [0.2, 2.0]
every = 0.3
fade = false
caption = false
"#;

const L: f64 = 1.0;
const M: f64 = 1.0;
const B: f64 = 0.3;
const TAU: f64 = 2.0;
const G: f64 = 9.81;
const THETA0: f64 = 0.5;
/// The instants drawn, s.
const TIMES: [f64; 7] = [0.2, 0.5, 0.8, 1.1, 1.4, 1.7, 2.0];

/// θ(t) of θ'' = (τ − m g L cos θ)/(m L²) − B θ' from (θ₀, 0), by RK4 with a 10 µs step.
fn theta_at(t: f64) -> f64 {
    let f = |(theta, omega): (f64, f64)| {
        (
            omega,
            (TAU - M * G * L * theta.cos()) / (M * L * L) - B * omega,
        )
    };
    let h = 1e-5;
    let steps = (t / h).round() as usize;
    let mut y = (THETA0, 0.0);
    for _ in 0..steps {
        let k1 = f(y);
        let k2 = f((y.0 + 0.5 * h * k1.0, y.1 + 0.5 * h * k1.1));
        let k3 = f((y.0 + 0.5 * h * k2.0, y.1 + 0.5 * h * k2.1));
        let k4 = f((y.0 + h * k3.0, y.1 + h * k3.1));
        y.0 += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        y.1 += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
    }
    y.0
}

/// Renders `text` as `name.toml` with the binary; the folder and its outputs' folder.
fn rendered(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join(format!("{name}.toml"));
    std::fs::write(&input, text).unwrap();
    let out = folder.path().join("out");
    common::render(&input, &out).assert().success();
    (folder, out.join(name))
}

/// A tick label's value (with a Unicode minus).
fn value(text: &str) -> Option<f64> {
    text.replace('\u{2212}', "-").parse().ok()
}

/// The x axis' tick labels: the numbers of the lowest row holding three or more.
fn x_ticks(words: &[Word]) -> Vec<(f64, &Word)> {
    let numbers: Vec<(f64, &Word)> = words
        .iter()
        .filter_map(|w| Some((value(&w.text)?, w)))
        .collect();
    let lowest = numbers
        .iter()
        .filter(|(_, w)| {
            numbers
                .iter()
                .filter(|(_, o)| (o.y.0 - w.y.0).abs() < 0.01)
                .count()
                >= 3
        })
        .map(|(_, w)| w.y.0)
        .fold(f64::NEG_INFINITY, f64::max);
    numbers
        .into_iter()
        .filter(|(_, w)| (w.y.0 - lowest).abs() < 0.01)
        .collect()
}

/// Least-squares line through `points`: intercept and slope.
fn fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    let slope = sxy / sxx;
    (my - slope * mx, slope)
}

/// How close a pixel is to the masses' vermilion, 0 (far) to 1.
fn mass_likeness(p: &image::Rgb<u8>) -> f64 {
    let [r, g, b] = p.0.map(f64::from);
    let target = [213.0, 94.0, 0.0];
    let d = ((r - target[0]).powi(2) + (g - target[1]).powi(2) + (b - target[2]).powi(2)).sqrt();
    (1.0 - d / 60.0).max(0.0)
}

/// The centroid of mass-coloured ink within `radius` px of `at`, and its weight.
fn mass_ink(image: &image::RgbImage, at: (f64, f64), radius: f64) -> ((f64, f64), f64) {
    let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
    let (w, h) = image.dimensions();
    let r = radius.ceil() as i64;
    for dy in -r..=r {
        for dx in -r..=r {
            let (x, y) = (at.0.floor() as i64 + dx, at.1.floor() as i64 + dy);
            if x < 0 || y < 0 || x >= i64::from(w) || y >= i64::from(h) {
                continue;
            }
            let centre = (x as f64 + 0.5, y as f64 + 0.5);
            if (centre.0 - at.0).hypot(centre.1 - at.1) > radius {
                continue;
            }
            let weight = mass_likeness(image.get_pixel(x as u32, y as u32));
            sx += weight * centre.0;
            sy += weight * centre.1;
            sw += weight;
        }
    }
    ((sx / sw.max(1e-12), sy / sw.max(1e-12)), sw)
}

/// The base's disc, the darkest ink inside the plot: its centroid, px. The plot is the
/// rectangle between the spines (rows and columns mostly dark).
fn base_centre(image: &image::RgbImage) -> (f64, f64) {
    let (w, h) = image.dimensions();
    let dark = |x: u32, y: u32| image.get_pixel(x, y).0.iter().all(|c| *c < 80);
    let rows: Vec<u32> = (0..h)
        .filter(|&y| (0..w).filter(|&x| dark(x, y)).count() > (w / 2) as usize)
        .collect();
    let columns: Vec<u32> = (0..w)
        .filter(|&x| (0..h).filter(|&y| dark(x, y)).count() > (h / 2) as usize)
        .collect();
    let (top, bottom) = (rows[0] + 3, rows[rows.len() - 1] - 3);
    let (left, right) = (columns[0] + 3, columns[columns.len() - 1] - 3);
    // The pixels of the ink's own colour first, for a rough centre; then every grey pixel
    // near it, weighted by darkness (the disc's anti-aliased edge included).
    let inside = (left..right).flat_map(|x| (top..bottom).map(move |y| (x, y)));
    let solid: Vec<(u32, u32)> = inside
        .clone()
        .filter(|&(x, y)| {
            image
                .get_pixel(x, y)
                .0
                .iter()
                .all(|c| (30..=38).contains(c))
        })
        .collect();
    assert!(solid.len() > 10, "no base found");
    let n = solid.len() as f64;
    let rough = solid.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (f64::from(x) + 0.5) / n, b + (f64::from(y) + 0.5) / n)
    });
    let reach = 2.0 * (n / std::f64::consts::PI).sqrt() + 2.0;
    let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
    for (x, y) in inside {
        let centre = (f64::from(x) + 0.5, f64::from(y) + 0.5);
        if (centre.0 - rough.0).hypot(centre.1 - rough.1) > reach {
            continue;
        }
        let p = image.get_pixel(x, y).0;
        // The base is drawn in ink (34, 34, 34) over everything: weight by darkness.
        let grey = p.iter().map(|c| f64::from(*c)).sum::<f64>() / 3.0;
        let spread = p.iter().max().unwrap() - p.iter().min().unwrap();
        if spread < 20 && grey < 200.0 {
            let weight = (255.0 - grey) / (255.0 - 34.0);
            sx += weight * centre.0;
            sy += weight * centre.1;
            sw += weight;
        }
    }
    assert!(sw > 10.0, "no base found");
    (sx / sw, sy / sw)
}

#[test]
fn poses_sit_where_an_independent_integration_puts_the_arm() {
    if !available("pdftotext") {
        return;
    }
    let (_folder, out) = rendered("swing", SWING);
    let image = image::open(out.join("s.png")).unwrap().to_rgb8();
    // Metres to device px, measured on the figure: the x tick labels' centres (the PDF of
    // the same size) give px per metre, the base's disc where (0, 0) is.
    let ((page_width, _), words) = words(&out.join("s.pdf"));
    let px_per_pt = f64::from(image.width()) / page_width;
    let ticks: Vec<(f64, f64)> = x_ticks(&words)
        .iter()
        .map(|(v, w)| (*v, 0.5 * (w.x.0 + w.x.1) * px_per_pt))
        .collect();
    assert!(ticks.len() >= 3, "x ticks: {ticks:?}");
    let (zero, per_metre) = fit(&ticks);
    let base = base_centre(&image);
    // Two measurements of where x = 0 is agree.
    assert!(
        (base.0 - zero).abs() < 0.5,
        "base {base:?}, x = 0 at {zero}"
    );
    let to_px = |(x, y): (f64, f64)| (base.0 + per_metre * x, base.1 - per_metre * y);
    let tip = |t: f64| {
        let theta = theta_at(t);
        to_px((L * theta.cos(), L * theta.sin()))
    };
    // A small dot's radius: 1.5 px either way of the mass covers it.
    let radius = 6.0;
    let expected: Vec<(f64, f64)> = TIMES.iter().map(|&t| tip(t)).collect();
    let mut worst: f64 = 0.0;
    for (t, at) in TIMES.iter().zip(&expected) {
        let (centre, weight) = mass_ink(&image, *at, radius);
        assert!(weight > 5.0, "no mass at t = {t} s near {at:?}");
        let off = (centre.0 - at.0).hypot(centre.1 - at.1);
        assert!(
            off < 0.5,
            "mass at t = {t} s: ink centred at {centre:?}, computed {at:?} ({off:.2} px off)"
        );
        worst = worst.max(off);
    }
    eprintln!("masses within {worst:.3} device px of the independent integration");
    // Where a time off by half a step or a whole step would put a mass, no mass is drawn
    // (where that place is clear of the true poses).
    let mut checked = 0;
    for t in TIMES {
        for shift in [-0.3, -0.15, 0.15, 0.3] {
            let wrong = tip(t + shift);
            if expected
                .iter()
                .all(|e| (e.0 - wrong.0).hypot(e.1 - wrong.1) > 3.0 * radius)
            {
                let (_, weight) = mass_ink(&image, wrong, radius);
                assert!(weight < 0.5, "mass ink at t = {} s ({wrong:?})", t + shift);
                checked += 1;
            }
        }
    }
    assert!(
        checked >= 8,
        "only {checked} wrong places clear of the poses"
    );
}

/// A double pendulum coloured by time over [0, 2] s, as a PDF.
const COLOURED: &str = r#"model = "rigid"
compare = ["paper"]
duration = 3.0
[[joints]]
length = 1.0
mass = 1.0
[[joints]]
length = 1.0
mass = 1.0
[[outputs]]
kind = "strobe"
file = "s.pdf"
width = "89mm"
height = "66mm"
font_size = 8
t = [0.0, 2.0]
every = 0.1
color = "time"
"#;

#[test]
fn the_time_colour_bar_is_labelled_in_seconds_in_the_pdf() {
    if !available("pdftotext") {
        return;
    }
    let (_folder, out) = rendered("coloured", COLOURED);
    let (_, words) = words(&out.join("s.pdf"));
    let axis = x_ticks(&words);
    let rightmost = axis.iter().map(|(_, w)| w.x.1).fold(0.0, f64::max);
    // The bar's labels: numbers right of the axes, rising upward, spanning the window.
    let mut bar: Vec<(f64, f64)> = words
        .iter()
        .filter(|w| w.x.0 > rightmost)
        .filter_map(|w| Some((value(&w.text)?, 0.5 * (w.y.0 + w.y.1))))
        .collect();
    assert!(bar.len() >= 3, "bar labels: {bar:?}");
    bar.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(bar.first().unwrap().0, 0.0, "{bar:?}");
    assert_eq!(bar.last().unwrap().0, 2.0, "{bar:?}");
    assert!(bar.windows(2).all(|w| w[1].1 < w[0].1), "{bar:?}");
    // Its title names the unit, and sits right of the labels.
    let labels_right = words
        .iter()
        .filter(|w| w.x.0 > rightmost && value(&w.text).is_some())
        .map(|w| w.x.1)
        .fold(0.0, f64::max);
    assert!(
        words
            .iter()
            .any(|w| w.text.contains("(s)") && w.x.0 >= labels_right),
        "no \"(s)\" right of the bar's labels"
    );
    // The compare run is named.
    assert!(
        words.iter().any(|w| w.text == "paper"),
        "no key naming the paper model"
    );
}

/// Bad strobe fields: (field text, expected message after `file: `).
const BAD: [(&str, &str); 6] = [
    (
        "every = 0.001",
        "outputs[0].every: gives 2001 poses in 2 s; at most 200: set every >= 0.01005",
    ),
    (
        "t = [1.0, 1.0]",
        "outputs[0].t: must be [from, to] within the run, 0 to 2 s, from < to (got [1.0, 1.0])",
    ),
    (
        "every = 0.5\ntimes = [0.5]",
        "outputs[0].times: give every or times, not both",
    ),
    (
        "times = [0.5, 3.0]",
        "outputs[0].times: must be times within the run, 0 to 2 s (got 3)",
    ),
    (
        "t = [0.0, 0.5]\ntimes = [1.0, 1.5]",
        "outputs[0].t: holds none of times: the window is 0 to 0.5 s",
    ),
    (
        "color = \"time\"\nfade = true",
        "outputs[0].fade: color = \"time\" already shows each pose's time; leave out fade",
    ),
];

#[test]
fn bad_fields_are_refused_in_one_line_naming_file_and_field() {
    for (fields, message) in BAD {
        let folder = tempfile::tempdir().unwrap();
        let input = folder.path().join("bad.toml");
        std::fs::write(
            &input,
            format!(
                "duration = 2.0\n[[joints]]\nlength = 1.0\nmass = 1.0\n[[outputs]]\nkind = \"strobe\"\nfile = \"s.png\"\n{fields}\n"
            ),
        )
        .unwrap();
        let out = folder.path().join("out");
        let run = common::render(&input, &out).assert().code(2);
        let stderr = String::from_utf8(run.get_output().stderr.clone()).unwrap();
        let lines: Vec<&str> = stderr.lines().collect();
        assert_eq!(lines.len(), 1, "{fields}: {stderr}");
        assert!(
            lines[0].contains("bad.toml") && lines[0].ends_with(message),
            "{fields}: {stderr}"
        );
        assert!(
            !out.join("bad/s.png").exists(),
            "{fields}: a file was written"
        );
    }
}

#[test]
fn times_must_rise_each_once() {
    let text = "duration = 2.0\n[[joints]]\nlength = 1.0\nmass = 1.0\n[[outputs]]\nkind = \"strobe\"\nfile = \"s.png\"\ntimes = TIMES\n";
    let scenario = common::scenario(&text.replace("TIMES", "[0.5, 1, 1.5]"));
    match &scenario.outputs[0].kind {
        armsim::scenario::OutputKind::Strobe(strobe) => {
            assert_eq!(strobe.times, [0.5, 1.0, 1.5]);
            assert_eq!(strobe.window, (0.0, 2.0));
            assert_eq!(strobe.shading, armsim::scenario::Shading::Fade);
        }
        other => panic!("{other:?}"),
    }
    // Issue 29 item 12: out of order or repeated, they were sorted and thinned silently.
    for times in ["[1.5, 0.5, 1.5, 1]", "[0.5, 0.5]"] {
        let error = armsim::scenario::Scenario::parse(
            &text.replace("TIMES", times),
            std::path::Path::new("s.toml"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            error.contains("must be later than the time before it"),
            "{error}"
        );
    }
}

#[test]
fn every_format_renders_the_same_bytes_twice() {
    let text = COLOURED.replace("s.pdf", "s.png")
        + "[[outputs]]\nkind = \"strobe\"\nfile = \"s.svg\"\nt = [0.5, 1.5]\nevery = 0.25\n\
           [[outputs]]\nkind = \"strobe\"\nfile = \"s.pdf\"\nt = [0.5, 1.5]\n";
    let (_one, first) = rendered("twice", &text);
    let (_two, second) = rendered("twice", &text);
    for file in ["s.png", "s.svg", "s.pdf"] {
        let read = |dir: &Path| std::fs::read(dir.join(file)).unwrap();
        assert!(read(&first) == read(&second), "{file} differs");
        assert!(!read(&first).is_empty());
    }
}

/// The free double pendulum from horizontal under the rigid model, with the paper model's
/// run as the compare ghost, at two instants in one colour.
const DOUBLE: &str = r#"model = "rigid"
compare = ["paper"]
duration = 2.0
fps = 30

[solver]
rtol = 1e-10
atol = 1e-10

[[joints]]
length = 1.0
mass = 1.0
angle = 0.0

[[joints]]
length = 0.8
mass = 0.5
angle = 0.0

[[outputs]]
kind = "strobe"
file = "s.png"
size = [500, 500]
scale = 2
times = [0.45, 0.9]
fade = false
caption = false

[[outputs]]
kind = "strobe"
file = "s.pdf"
size = [500, 500]
times = [0.45, 0.9]
fade = false
caption = false
"#;

const L1: f64 = 1.0;
const L2: f64 = 0.8;
const M1: f64 = 1.0;
const M2: f64 = 0.5;

/// RK4 with a 10 µs step of `f` on (θ₁, ω₁, θ₂, ω₂) from rest at the horizontal.
fn double_at(t: f64, f: impl Fn([f64; 4]) -> [f64; 4]) -> [f64; 4] {
    let h = 1e-5;
    let add = |y: [f64; 4], k: [f64; 4], s: f64| std::array::from_fn(|i| y[i] + s * k[i]);
    let mut y = [0.0; 4];
    for _ in 0..(t / h).round() as usize {
        let k1 = f(y);
        let k2 = f(add(y, k1, 0.5 * h));
        let k3 = f(add(y, k2, 0.5 * h));
        let k4 = f(add(y, k3, h));
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    y
}

/// The exact (Lagrangian) double pendulum with point masses at the links' ends, absolute
/// angles from the horizontal, y up:
///   (m₁+m₂) L₁² θ₁'' + m₂ L₁ L₂ cos Δ θ₂'' = −m₂ L₁ L₂ sin Δ ω₂² − (m₁+m₂) g L₁ cos θ₁,
///   m₂ L₁ L₂ cos Δ θ₁'' + m₂ L₂² θ₂''      =  m₂ L₁ L₂ sin Δ ω₁² − m₂ g L₂ cos θ₂, Δ = θ₁ − θ₂.
fn rigid([t1, w1, t2, w2]: [f64; 4]) -> [f64; 4] {
    let d = t1 - t2;
    let (a, b, c, e) = (
        (M1 + M2) * L1 * L1,
        M2 * L1 * L2 * d.cos(),
        M2 * L1 * L2 * d.cos(),
        M2 * L2 * L2,
    );
    let r1 = -M2 * L1 * L2 * d.sin() * w2 * w2 - (M1 + M2) * G * L1 * t1.cos();
    let r2 = M2 * L1 * L2 * d.sin() * w1 * w1 - M2 * G * L2 * t2.cos();
    let det = a * e - b * c;
    [w1, (r1 * e - b * r2) / det, w2, (a * r2 - c * r1) / det]
}

/// The paper's model (§3.1): joint a sees the inertia and gravity torque of the masses
/// beyond it, θ_a'' = −g Σ_{k≥a} m_k x(u_{a,k}) / Σ_{k≥a} m_k |u_{a,k}|².
fn paper([t1, w1, t2, w2]: [f64; 4]) -> [f64; 4] {
    let (u1, u2) = (
        (L1 * t1.cos(), L1 * t1.sin()),
        (L2 * t2.cos(), L2 * t2.sin()),
    );
    let u12 = (u1.0 + u2.0, u1.1 + u2.1);
    let inertia1 = M1 * (u1.0 * u1.0 + u1.1 * u1.1) + M2 * (u12.0 * u12.0 + u12.1 * u12.1);
    let gravity1 = G * (M1 * u1.0 + M2 * u12.0);
    let inertia2 = M2 * L2 * L2;
    let gravity2 = G * M2 * u2.0;
    [w1, -gravity1 / inertia1, w2, -gravity2 / inertia2]
}

/// Both masses of a state, m.
fn masses([t1, _, t2, _]: [f64; 4]) -> [(f64, f64); 2] {
    let first = (L1 * t1.cos(), L1 * t1.sin());
    [first, (first.0 + L2 * t2.cos(), first.1 + L2 * t2.sin())]
}

/// How much of the other runs' grey lies within `radius` px of `at`.
fn ghost_ink(image: &image::RgbImage, at: (f64, f64), radius: f64) -> f64 {
    let r = radius.ceil() as i64;
    let mut weight = 0.0;
    for dy in -r..=r {
        for dx in -r..=r {
            let (x, y) = (at.0.floor() as i64 + dx, at.1.floor() as i64 + dy);
            if x < 0 || y < 0 || x >= i64::from(image.width()) || y >= i64::from(image.height()) {
                continue;
            }
            if (x as f64 + 0.5 - at.0).hypot(y as f64 + 0.5 - at.1) > radius {
                continue;
            }
            let [r, g, b] = image.get_pixel(x as u32, y as u32).0.map(f64::from);
            let d = ((r - 170.0).powi(2) + (g - 182.0).powi(2) + (b - 200.0).powi(2)).sqrt();
            weight += (1.0 - d / 30.0).max(0.0);
        }
    }
    weight
}

#[test]
fn double_pendulum_poses_and_the_paper_ghost_sit_where_their_equations_put_them() {
    if !available("pdftotext") {
        return;
    }
    let (_folder, out) = rendered("double", DOUBLE);
    let image = image::open(out.join("s.png")).unwrap().to_rgb8();
    let ((page_width, _), words) = words(&out.join("s.pdf"));
    let px_per_pt = f64::from(image.width()) / page_width;
    let ticks: Vec<(f64, f64)> = x_ticks(&words)
        .iter()
        .map(|(v, w)| (*v, 0.5 * (w.x.0 + w.x.1) * px_per_pt))
        .collect();
    let (zero, per_metre) = fit(&ticks);
    let base = base_centre(&image);
    assert!(
        (base.0 - zero).abs() < 0.5,
        "base {base:?}, x = 0 at {zero}"
    );
    let to_px = |(x, y): (f64, f64)| (base.0 + per_metre * x, base.1 - per_metre * y);
    let radius = 6.0;
    let mut worst: f64 = 0.0;
    let mut ghosts_checked = 0;
    for t in [0.45, 0.9] {
        let own = masses(double_at(t, rigid)).map(to_px);
        let ghost = masses(double_at(t, paper)).map(to_px);
        for (k, at) in own.iter().enumerate() {
            let (centre, weight) = mass_ink(&image, *at, radius);
            assert!(weight > 5.0, "no mass {k} at t = {t} s near {at:?}");
            let off = (centre.0 - at.0).hypot(centre.1 - at.1);
            assert!(
                off < 0.5,
                "mass {k} at t = {t} s: {centre:?}, computed {at:?}"
            );
            worst = worst.max(off);
        }
        // The paper model's masses: grey ink where its equations put them, clear of the
        // rigid arm's (the models part by then).
        for (k, at) in ghost.iter().enumerate() {
            let clear = own
                .iter()
                .all(|o| (o.0 - at.0).hypot(o.1 - at.1) > 3.0 * radius);
            if clear {
                assert!(
                    ghost_ink(&image, *at, 2.0) > 2.0,
                    "no grey mass {k} of the paper model at t = {t} s near {at:?}"
                );
                ghosts_checked += 1;
            }
        }
    }
    assert!(
        ghosts_checked >= 2,
        "only {ghosts_checked} ghost masses clear of the arm"
    );
    eprintln!("rigid masses within {worst:.3} device px of the Lagrangian integration");
    // Where the rigid model's masses would be a little later, no mass is drawn.
    for t in [0.45 + 0.1, 0.9 + 0.1] {
        for at in masses(double_at(t, rigid)).map(to_px) {
            let (_, weight) = mass_ink(&image, at, 2.0);
            assert!(weight < 0.5, "mass ink at t = {t} s ({at:?})");
        }
    }
}
