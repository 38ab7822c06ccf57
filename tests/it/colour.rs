//! Colour that survives colour-blind readers: measured on images the real binary renders
//! into a temporary folder. Trajectory colours read from a phase plane stay apart under a
//! simulated deuteranopia; a basin map's trajectories are never in the hue of a region;
//! the scenario's own run lies on top of the runs beside it.

use crate::common;

use std::collections::HashMap;
use std::path::Path;

use armsim::draw::style;

/// A rendered PNG's pixels, RGB.
fn pixels(path: &Path) -> Vec<(u8, u8, u8)> {
    let image = image::open(path).unwrap().to_rgb8();
    image.pixels().map(|p| (p[0], p[1], p[2])).collect()
}

/// How many pixels have each exact colour.
fn histogram(pixels: &[(u8, u8, u8)]) -> HashMap<(u8, u8, u8), usize> {
    let mut counts = HashMap::new();
    for &p in pixels {
        *counts.entry(p).or_insert(0) += 1;
    }
    counts
}

fn chroma((r, g, b): (u8, u8, u8)) -> u8 {
    r.max(g).max(b) - r.min(g).min(b)
}

/// Renders `toml` (as `scenario.toml`) into a temporary folder and returns the folder.
fn render(toml: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("scenario.toml");
    std::fs::write(&input, toml).unwrap();
    common::render(&input, &dir.path().join("out"))
        .assert()
        .success();
    dir
}

/// sRGB (0–255) to linear light (0–1).
fn linear(c: u8) -> f64 {
    let c = f64::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// CIE L*a*b* (D65) of a colour in linear RGB.
fn lab([r, g, b]: [f64; 3]) -> [f64; 3] {
    let x = 0.4124 * r + 0.3576 * g + 0.1805 * b;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
    let f = |t: f64| {
        if t > 216.0 / 24389.0 {
            t.cbrt()
        } else {
            (24389.0 / 27.0 * t + 16.0) / 116.0
        }
    };
    let (fx, fy, fz) = (f(x / 0.95047), f(y), f(z / 1.08883));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// What a deuteranope sees of `c`: Machado, Oliveira & Fernandes (2009), severity 1.0,
/// applied in linear RGB and clamped to the gamut.
fn deuteranopia((r, g, b): (u8, u8, u8)) -> [f64; 3] {
    const M: [[f64; 3]; 3] = [
        [0.367322, 0.860646, -0.227968],
        [0.280085, 0.672501, 0.047413],
        [-0.011820, 0.042940, 0.968881],
    ];
    let l = [linear(r), linear(g), linear(b)];
    M.map(|row| (row[0] * l[0] + row[1] * l[1] + row[2] * l[2]).clamp(0.0, 1.0))
}

/// CIE76 ΔE between two L*a*b* colours.
fn delta_e(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// ΔE 10 is about four just-noticeable differences (2.3 each): two lines of these
/// colours are told apart at a glance, not only side by side. matplotlib's tab10 green
/// and red come to 7.3 under deuteranopia.
const MIN_DELTA_E: f64 = 10.0;

#[test]
fn the_first_trajectories_stay_apart_under_deuteranopia() {
    const N: usize = 6;
    let starts: Vec<String> = (0..N)
        .map(|k| format!("{{ angle = 0.0, velocity = {} }}", 1.0 + 0.9 * k as f64))
        .collect();
    let toml = |trajectories: &str| {
        format!(
            "duration = 10.0\nfps = 30\n\n[[joints]]\nlength = 1.0\nmass = 1.0\n\n\
             [[outputs]]\nkind = \"phase\"\nfile = \"phase.png\"\nsize = [800, 600]\n\
             theta = [-3.5, 3.5]\nomega = [-8.0, 8.0]\narrows = [1, 1]\nlegend = \"none\"\n\
             separatrices = false\ntrajectories = [{trajectories}]\n"
        )
    };
    let read = |toml: &str| histogram(&pixels(&render(toml).path().join("out/scenario/phase.png")));
    // The plane without trajectories has the same arrow, colour bar and markers: what
    // is new with them is theirs.
    let without = read(&toml(""));
    let counts = read(&toml(&starts.join(", ")));
    // The trajectories' own colours: the commonest exact colours that are new and not
    // grey (anti-aliased edges have few pixels of any one colour).
    let mut colours: Vec<((u8, u8, u8), usize)> = counts
        .into_iter()
        .filter(|&(c, n)| chroma(c) >= 40 && n >= 100 && !without.contains_key(&c))
        .collect();
    colours.sort_by_key(|&(_, n)| std::cmp::Reverse(n));
    assert!(colours.len() >= N, "{colours:?}");
    // Black (the cycle's sixth) has no chroma and is left out of the colours read; it
    // stands apart from every colour under any colour vision.
    let chromatic = style::SERIES[..N]
        .iter()
        .filter(|c| chroma((c.0, c.1, c.2)) >= 40)
        .count();
    let colours: Vec<(u8, u8, u8)> = colours[..chromatic].iter().map(|&(c, _)| c).collect();
    let mut worst = f64::INFINITY;
    for (i, &a) in colours.iter().enumerate() {
        for &b in &colours[i + 1..] {
            let d = delta_e(lab(deuteranopia(a)), lab(deuteranopia(b)));
            eprintln!("{a:?} {b:?}: ΔE {d:.1} for a deuteranope");
            assert!(
                d > MIN_DELTA_E,
                "{a:?} and {b:?} are ΔE {d:.1} apart under deuteranopia"
            );
            worst = worst.min(d);
        }
    }
    eprintln!("least ΔE under deuteranopia: {worst:.1}");
}

#[test]
fn basin_trajectories_are_not_in_the_hue_of_a_region() {
    let shipped = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/underpowered_basins.toml"),
    )
    .unwrap();
    // A coarser grid than the shipped one: the colours are the same, the test quicker.
    let toml = shipped.replace("resolution = [200, 150]", "resolution = [70, 50]");
    assert_ne!(toml, shipped);
    let dir = render(&toml);
    let path = dir.path().join("out/scenario/basins.png");
    let image = pixels(&path);
    let width = image::image_dimensions(&path).unwrap().0 as usize;
    let counts = histogram(&image);
    // A frame edge anti-aliased over a region is one column or row of one colour, not a
    // trajectory.
    let straight = |c: (u8, u8, u8)| {
        let at: Vec<usize> = (0..image.len()).filter(|&i| image[i] == c).collect();
        at.iter().all(|i| i % width == at[0] % width)
            || at.iter().all(|i| i / width == at[0] / width)
    };
    // Regions are the colours of at least 1 % of the image (no line or anti-aliased edge
    // has as many pixels of one colour), trajectories the strong colours (one channel
    // below 130) of 150 px or more. Greys have no hue and are left out.
    let dark = |(r, g, b): (u8, u8, u8)| r.min(g).min(b);
    let regions: Vec<(u8, u8, u8)> = counts
        .iter()
        .filter(|&(&c, &n)| n * 100 >= image.len() && c != (255, 255, 255))
        .filter(|&(&c, _)| style::hue(c).is_some())
        .map(|(&c, _)| c)
        .collect();
    let trajectories: Vec<(u8, u8, u8)> = counts
        .iter()
        .filter(|&(&c, &n)| n >= 150 && dark(c) < 130 && chroma(c) >= 60)
        .filter(|(c, _)| !regions.contains(c) && !straight(**c))
        .map(|(&c, _)| c)
        .collect();
    assert!(regions.len() >= 2, "{regions:?}");
    assert!(trajectories.len() >= 2, "{trajectories:?}");
    for &t in &trajectories {
        let Some(h) = style::hue(t) else { continue };
        for &r in &regions {
            let d = style::hue_distance(h, style::hue(r).unwrap());
            eprintln!("trajectory {t:?} and region {r:?}: {d:.0}° apart in hue");
            assert!(d >= 30.0, "trajectory {t:?} is {d:.0}° from region {r:?}");
        }
    }
}

#[test]
fn the_reference_run_lies_on_top() {
    // double_pendulum_sensitivity's two runs for the first 2 s, where they agree to far
    // below a pixel: wherever they overlap only one can show. Without legends, the plots
    // of the pair and of the reference alone are laid out alike.
    let pair = "model = \"rigid\"\nduration = 2.0\nfps = 30\n\n[solver]\nrtol = 1e-12\n\
                atol = 1e-12\n\n[[joints]]\nlength = 1.0\nmass = 1.0\nangle = 0.0\n\n\
                [[joints]]\nlength = 1.0\nmass = 1.0\nangle = 0.0\n\n[[variants]]\n\
                label = \"start + 1e-6 rad\"\nangle_offset = 1e-6\n\n[[outputs]]\n\
                kind = \"timeseries\"\nfile = \"series.png\"\nsize = [800, 900]\n\
                legend = \"none\"\npanels = [\"angle\", \"velocity\"]\n";
    let (head, tail) = pair.split_once("[[variants]]").unwrap();
    let alone = format!("{head}{}", &tail[tail.find("[[outputs]]").unwrap()..]);
    let of = |toml: &str| {
        histogram(&pixels(
            &render(toml).path().join("out/scenario/series.png"),
        ))
    };
    let (pair, alone) = (of(pair), of(&alone));
    for joint in 0..2 {
        let c = style::run_color(joint, 0);
        let count =
            |h: &HashMap<(u8, u8, u8), usize>| h.get(&(c.0, c.1, c.2)).copied().unwrap_or(0);
        let (shown, all) = (count(&pair), count(&alone));
        eprintln!(
            "joint {joint}: {shown} px of the reference's colour beside the other run, {all} alone"
        );
        assert!(all >= 500, "{all}");
        // Drawn under the other run, the reference would keep only the pixels where the
        // two part by a line's width (none in these 2 s).
        assert!(
            10 * shown >= 9 * all,
            "joint {joint}: {shown} px of the reference's colour beside the other run, {all} alone"
        );
    }
}

#[test]
fn manifolds_lie_under_the_trajectories() {
    // fig5: the orange spiral in the left well lies among the dotted unstable manifolds
    // and the dashed basin boundaries; drawn over it, they hid a third of its pixels.
    let shipped = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/underpowered_negative.toml"),
    )
    .unwrap();
    let with = shipped.replace("arrows = [36, 28]", "arrows = [36, 28]\nlegend = \"none\"");
    let without = with.replace(
        "legend = \"none\"",
        "legend = \"none\"\nseparatrices = false",
    );
    assert!(with != shipped && without != with);
    let of = |toml: &str| {
        histogram(&pixels(
            &render(toml).path().join("out/scenario/fig5_phase.png"),
        ))
    };
    let (with, without) = (of(&with), of(&without));
    for i in 0..3 {
        let c = style::series_color(i);
        let count =
            |h: &HashMap<(u8, u8, u8), usize>| h.get(&(c.0, c.1, c.2)).copied().unwrap_or(0);
        let (shown, all) = (count(&with), count(&without));
        eprintln!("trajectory {i}: {shown} px of its colour among the manifolds, {all} without");
        assert!(all >= 300, "{all}");
        assert!(
            100 * shown >= 97 * all,
            "trajectory {i}: {shown} px of its colour among the manifolds, {all} without"
        );
    }
}

/// Every colour a line can take: trajectories and joints, the runs beside the scenario's
/// own, basin trajectories, rotations, manifolds, ink, the trail and the arm.
fn line_colours() -> Vec<(String, (u8, u8, u8))> {
    let rgb = |c: plotters::style::RGBColor| (c.0, c.1, c.2);
    let mut all = Vec::new();
    for i in 0..style::SERIES.len() {
        for run in 0..4 {
            all.push((
                format!("joint {i}, run {run}"),
                rgb(style::run_color(i, run)),
            ));
        }
    }
    for c in armsim::draw::basins::trajectory_colors() {
        all.push(("basin trajectory".into(), (c.r, c.g, c.b)));
    }
    for (name, c) in [
        ("orbit", style::ORBIT),
        ("manifold", style::MANIFOLD),
        ("ink", style::INK),
        ("trail", style::TRAIL),
        ("arm", style::ARM),
        ("mass", style::MASS),
    ] {
        all.push((name.into(), rgb(c)));
    }
    all
}

#[test]
fn every_line_colour_has_3_to_1_contrast_on_white() {
    // WCAG 2.1 non-text contrast, computed here from its definition (not the program's).
    let luminance =
        |(r, g, b): (u8, u8, u8)| 0.2126 * linear(r) + 0.7152 * linear(g) + 0.0722 * linear(b);
    let ratio = |c| 1.05 / (luminance(c) + 0.05);
    for (name, c) in line_colours() {
        let r = ratio(c);
        eprintln!("{name} {c:?}: {r:.2}:1 on white");
        assert!(r >= 3.0, "{name} {c:?} has {r:.2}:1 on white");
        assert!((style::contrast(c, (255, 255, 255)) - r).abs() < 1e-9);
    }
}

#[test]
fn compared_runs_print_on_white() {
    // four_joint_compare draws the paper model's run beside the rigid one: every line
    // colour on its series (the commonest exact colours with a hue) has 3:1 on white.
    let shipped = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/four_joint_compare.toml"),
    )
    .unwrap();
    // At scale 3 a line is 6 px wide: its core pixels (all four neighbours alike) are its
    // own colour, not an anti-aliased mix with the background.
    let toml = shipped.replace("size = [800, 900]", "size = [800, 900]\nscale = 3");
    assert_ne!(toml, shipped);
    let dir = render(&toml);
    let folder = dir.path().join("out/scenario");
    let file = std::fs::read_dir(&folder)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.extension().is_some_and(|e| e == "png")
                && p.file_name().unwrap().to_string_lossy().contains("series")
        })
        .expect("a series PNG");
    let image = pixels(&file);
    let width = image::image_dimensions(&file).unwrap().0 as usize;
    let mut counts: HashMap<(u8, u8, u8), usize> = HashMap::new();
    for i in width + 1..image.len() - width - 1 {
        let c = image[i];
        if [i - 1, i + 1, i - width, i + width]
            .iter()
            .all(|&j| image[j] == c)
        {
            *counts.entry(c).or_insert(0) += 1;
        }
    }
    let luminance =
        |(r, g, b): (u8, u8, u8)| 0.2126 * linear(r) + 0.7152 * linear(g) + 0.0722 * linear(b);
    let mut lines: Vec<((u8, u8, u8), usize)> = counts
        .into_iter()
        .filter(|&(c, n)| n >= 500 && chroma(c) >= 40)
        .collect();
    lines.sort_by_key(|&(_, n)| std::cmp::Reverse(n));
    assert!(lines.len() >= 8, "{lines:?}");
    for (c, n) in lines {
        let r = 1.05 / (luminance(c) + 0.05);
        eprintln!("{c:?}: {n} px, {r:.2}:1 on white");
        assert!(r >= 3.0, "{c:?} ({n} px) has {r:.2}:1 on white");
    }
}

#[test]
fn neighbouring_joints_differ_in_hue_and_for_deuteranopes() {
    // Joints 1–4 (four_joint, torque_ramp): each next to the other in the legend and
    // often on the same curves. Two oranges (joints 2 and 4) were 18° apart in hue.
    let rgb = |c: plotters::style::RGBColor| (c.0, c.1, c.2);
    let first: Vec<(u8, u8, u8)> = style::SERIES[..4].iter().map(|&c| rgb(c)).collect();
    for (i, &a) in first.iter().enumerate() {
        for &b in &first[i + 1..] {
            let d = delta_e(lab(deuteranopia(a)), lab(deuteranopia(b)));
            assert!(
                d > MIN_DELTA_E,
                "{a:?} and {b:?}: ΔE {d:.1} under deuteranopia"
            );
            let (Some(ha), Some(hb)) = (style::hue(a), style::hue(b)) else {
                continue;
            };
            let h = style::hue_distance(ha, hb);
            assert!(h >= 30.0, "{a:?} and {b:?} are {h:.0}° apart in hue");
        }
    }
}
