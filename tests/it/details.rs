//! Animation details (issue 21): the caption on a light box over the arm, a trail that fades
//! with age (`trail_fade`), the controllers' target pose as a faint ghost (`show_target`),
//! measured on the images; bad fields refused in one line.

use crate::common;

use std::path::PathBuf;

use image::AnimationDecoder;

/// Renders `text` as `name.toml` with the binary; the folder and its outputs' folder.
fn rendered(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join(format!("{name}.toml"));
    std::fs::write(&input, text).unwrap();
    let out = folder.path().join("out");
    common::render(&input, &out).assert().success();
    (folder, out.join(name))
}

fn png(path: &std::path::Path) -> image::RgbImage {
    image::open(path).unwrap().to_rgb8()
}

/// The last frame of a GIF, composited.
fn last_gif_frame(path: &std::path::Path) -> image::RgbImage {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let decoder = image::codecs::gif::GifDecoder::new(file).unwrap();
    let frames = decoder.into_frames().collect_frames().unwrap();
    image::DynamicImage::ImageRgba8(frames.last().unwrap().buffer().clone()).to_rgb8()
}

/// The text's ink: near-black pixels.
fn is_ink(p: &image::Rgb<u8>) -> bool {
    p.0.iter().all(|&c| c < 90)
}

/// The links' blue (0, 114, 178) or the masses' vermilion (213, 94, 0), at any strength
/// above a faint tint.
fn is_link(p: &image::Rgb<u8>) -> bool {
    let [r, g, b] = p.0.map(i32::from);
    b - r > 80 || r - b > 80 && r - g > 50
}

/// A wide, short still: six links of 1/6 m in a line at 1.65 rad, the top of the arm and
/// its last mass passing through the caption (the view is ±1.1 m high, the caption of six
/// velocities long and a tenth of the view high).
fn crossing(caption: bool) -> String {
    let joint = "[[joints]]\nlength = 0.16666666666666666\nmass = 1.0\nangle = 1.65\n";
    format!(
        r#"duration = 1.0
{joints}
[[outputs]]
kind = "frame"
file = "f.png"
size = [600, 240]
scale = 2
caption = {caption}
"#,
        joints = joint.repeat(6)
    )
}

#[test]
fn the_caption_sits_on_a_light_box_over_the_arm() {
    let (_a, with) = rendered("with", &crossing(true));
    let (_b, without) = rendered("without", &crossing(false));
    let (with, without) = (png(&with.join("f.png")), png(&without.join("f.png")));
    let (w, h) = with.dimensions();
    // The caption's ink: the dark pixels of the image's top half that the image without a
    // caption does not have.
    let (mut left, mut top, mut right, mut bottom) = (u32::MAX, u32::MAX, 0, 0);
    for y in 0..h / 2 {
        for x in 0..w {
            if is_ink(with.get_pixel(x, y)) && !is_ink(without.get_pixel(x, y)) {
                (left, top) = (left.min(x), top.min(y));
                (right, bottom) = (right.max(x), bottom.max(y));
            }
        }
    }
    assert!(
        right > left + 200 && bottom > top + 10,
        "no caption ink found"
    );
    // The arm passes there: without the caption, the text's box holds link ink.
    let under: Vec<(u32, u32)> = (top..=bottom)
        .flat_map(|y| (left..=right).map(move |x| (x, y)))
        .filter(|&(x, y)| is_link(without.get_pixel(x, y)))
        .collect();
    assert!(
        under.len() > 100,
        "the arm misses the caption: {}",
        under.len()
    );
    // With it, none of the link's colour is left inside the box: where the arm runs and
    // the text is not, the box's near-white (a faint tint at most).
    let covered: Vec<&(u32, u32)> = under
        .iter()
        .filter(|&&(x, y)| is_link(with.get_pixel(x, y)))
        .collect();
    assert!(
        covered.is_empty(),
        "link colour at {} pixels of the caption's box, first {:?}",
        covered.len(),
        covered.first()
    );
    let boxed = under
        .iter()
        .filter(|&&(x, y)| !is_ink(with.get_pixel(x, y)))
        .map(|&(x, y)| *with.get_pixel(x, y))
        .filter(|p| p.0.iter().all(|&c| c >= 200))
        .count();
    assert!(
        boxed as f64 > 0.7 * under.len() as f64,
        "{boxed} of {} pixels light",
        under.len()
    );
    // A tint, not a hole: the box is 85 % opaque, so the arm shows through faintly.
    let tinted = under
        .iter()
        .map(|&(x, y)| with.get_pixel(x, y))
        .filter(|p| !is_ink(p) && p.0.iter().any(|&c| c < 248))
        .count();
    assert!(tinted > 50, "{tinted} tinted pixels");
    // Outside the box the arm is drawn as before: the images differ only around it.
    for y in bottom + 8..h {
        for x in 0..w {
            assert_eq!(with.get_pixel(x, y), without.get_pixel(x, y), "({x}, {y})");
        }
    }
}

/// One link in a plane without gravity spinning at a steady 2 rad/s from 0 rad, its 2.5 s
/// trail drawn as it fades, or not.
fn spin(fade: bool) -> String {
    format!(
        r#"duration = 3.0
fps = 20
gravity = 0.0

[[joints]]
length = 1.0
mass = 1.0
friction = 0.0
velocity = 2.0

[[outputs]]
kind = "animation"
file = "a.gif"
size = [300, 300]
trail = true
trail_seconds = 2.5
trail_fade = {fade}
caption = false
"#
    )
}

/// The trail's ink by age at the last frame (t = 3 s): for each half second of age, the
/// summed darkness (255 − red: the trail is (0, 158, 115)) of the green pixels on the
/// tip's circle, measured from the base dot's centre.
fn trail_ink_by_age(image: &image::RgbImage) -> Vec<f64> {
    let (w, h) = image.dimensions();
    let base = base_dot(image);
    let green: Vec<(f64, f64, f64)> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter_map(|(x, y)| {
            let p = image.get_pixel(x, y).0.map(f64::from);
            (p[1] > p[0] + 8.0 && p[1] > p[2]).then(|| {
                let (dx, dy) = (x as f64 + 0.5 - base.0, base.1 - (y as f64 + 0.5));
                (dx.hypot(dy), dy.atan2(dx), 255.0 - p[0])
            })
        })
        .collect();
    let mut radii: Vec<f64> = green.iter().map(|g| g.0).collect();
    radii.sort_by(f64::total_cmp);
    let radius = radii[radii.len() / 2];
    let now = 2.0 * 3.0;
    let mut bins = vec![0.0; 5];
    for &(r, angle, ink) in &green {
        if (r - radius).abs() > 3.0 {
            continue;
        }
        let age = (now - angle).rem_euclid(std::f64::consts::TAU) / 2.0;
        // Clear of the link and mass at age 0.
        if (0.5..2.5).contains(&age) {
            bins[((age / 0.5) as usize).min(4)] += ink;
        }
    }
    bins
}

#[test]
fn a_fading_trail_is_darker_near_the_mass() {
    let (_a, faded) = rendered("faded", &spin(true));
    let (_b, plain) = rendered("plain", &spin(false));
    let faded = trail_ink_by_age(&last_gif_frame(&faded.join("a.gif")));
    let plain = trail_ink_by_age(&last_gif_frame(&plain.join("a.gif")));
    // Unfaded, every half second of trail has about the same ink (the first, under the link
    // and mass, is left out).
    let (lo, hi) = plain[1..]
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(lo > 0.0 && hi / lo < 1.6, "plain trail {plain:?}");
    // Faded, each older half second is lighter, the oldest a fraction of the newest.
    for pair in faded[1..].windows(2) {
        assert!(pair[1] < pair[0], "faded trail {faded:?}");
    }
    assert!(
        faded[4] < 0.45 * faded[1] && faded[4] > 0.0,
        "faded trail {faded:?}"
    );
    // Against the unfaded trail: from about four fifths of its ink half a second back
    // (bands of 0.89 to 0.66 of its colour) to about a fifth at the end (0.31 to 0.2).
    let kept: Vec<f64> = faded[1..]
        .iter()
        .zip(&plain[1..])
        .map(|(f, p)| f / p)
        .collect();
    assert!(kept[0] > 0.65 && kept[0] < 0.95, "kept {kept:?}");
    assert!(kept[3] > 0.1 && kept[3] < 0.35, "kept {kept:?}");
}

/// Two joints of `model` hanging straight down, a controller at each with so little gain
/// that they stay almost there, aiming at q₁ = π/6 + t/2, q₂ = π/3 (q₂ relative to link 1
/// in the rigid model, absolute in the paper model); frames at 0 s and 1 s.
fn aiming(model: &str) -> String {
    let hanging = -std::f64::consts::FRAC_PI_2;
    format!(
        r#"model = "{model}"
duration = 1.0
[[joints]]
length = 1.0
mass = 1.0
angle = {hanging}
[joints.controller]
target = "pi/6 + t/2"
kp = 0.001
kd = 0.0

[[joints]]
length = 0.8
mass = 1.0
angle = {hanging}
[joints.controller]
target = "pi/3"
kp = 0.001
kd = 0.0

[[outputs]]
kind = "frame"
file = "f0.png"
size = [400, 400]
scale = 2
t = 0.0
caption = false

[[outputs]]
kind = "frame"
file = "f1.png"
size = [400, 400]
scale = 2
t = 1.0
caption = false
show_target = true
"#
    )
}

/// The centre of the base's dark dot: the near-black pixels inside the plot (clear of the
/// axes' frame and labels, and of the trail's and the links' colours).
fn base_dot(image: &image::RgbImage) -> (f64, f64) {
    let (w, h) = image.dimensions();
    let (w, h) = (f64::from(w), f64::from(h));
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
    for (x, y, p) in image.enumerate_pixels() {
        let c = (f64::from(x) + 0.5, f64::from(y) + 0.5);
        let inside = c.0 > 0.2 * w && c.0 < 0.95 * w && c.1 > 0.08 * h && c.1 < 0.85 * h;
        if inside && p.0.iter().all(|&v| v < 60) {
            (sx, sy, n) = (sx + c.0, sy + c.1, n + 1.0);
        }
    }
    assert!(n > 10.0, "no base dot");
    (sx / n, sy / n)
}

/// The centroid of pixels for which `like` holds within `radius` px of `at`, and how many.
fn centroid(
    image: &image::RgbImage,
    at: (f64, f64),
    radius: f64,
    like: impl Fn(&image::Rgb<u8>) -> bool,
) -> ((f64, f64), usize) {
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0usize);
    for (x, y, p) in image.enumerate_pixels() {
        let c = (x as f64 + 0.5, y as f64 + 0.5);
        if (c.0 - at.0).hypot(c.1 - at.1) <= radius && like(p) {
            (sx, sy, n) = (sx + c.0, sy + c.1, n + 1);
        }
    }
    ((sx / n.max(1) as f64, sy / n.max(1) as f64), n)
}

/// The masses' vermilion (213, 94, 0).
fn is_mass(p: &image::Rgb<u8>) -> bool {
    let [r, g, b] = p.0.map(i32::from);
    (r - 213).abs() < 30 && (g - 94).abs() < 40 && b < 50
}

/// The faint grey-blue (170, 182, 200) of ghosts and the target.
fn is_faint(p: &image::Rgb<u8>) -> bool {
    let [r, g, b] = p.0.map(i32::from);
    (r - 170).abs() < 25 && (g - 182).abs() < 25 && (b - 200).abs() < 25 && b > r + 10
}

#[test]
fn the_target_pose_is_drawn_where_the_controllers_aim() {
    for (model, relative) in [("rigid", true), ("paper", false)] {
        let (_folder, out) = rendered(model, &aiming(model));
        let (still, aimed) = (png(&out.join("f0.png")), png(&out.join("f1.png")));
        // The metres-to-pixels map from the still at 0 s, where the masses hang at
        // (0, −1) and (0, −1.8): the base's dark dot and the lower mass.
        let base = base_dot(&still);
        let lowest = still
            .enumerate_pixels()
            .filter(|(_, _, p)| is_mass(p))
            .map(|(x, y, _)| (f64::from(x) + 0.5, f64::from(y) + 0.5))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("no mass");
        let (low, _) = centroid(&still, (lowest.0, lowest.1 - 6.0), 15.0, is_mass);
        let px = (low.1 - base.1) / 1.8;
        let (high, _) = centroid(&still, (base.0, base.1 + px), 15.0, is_mass);
        let (high, _) = centroid(&still, high, 15.0, is_mass);
        assert!(
            (high.1 - base.1 - px).abs() < 1.5,
            "{model}: masses at {high:?} {low:?}"
        );
        let to_px = |(x, y): (f64, f64)| (base.0 + px * x, base.1 - px * y);
        // The aim at 1 s: q₁ = π/6 + 1/2, q₂ = π/3, as absolute angles.
        let q1 = std::f64::consts::FRAC_PI_6 + 0.5;
        let q2 = std::f64::consts::FRAC_PI_3;
        let theta2 = if relative { q1 + q2 } else { q2 };
        let first = (q1.cos(), q1.sin());
        let second = (first.0 + 0.8 * theta2.cos(), first.1 + 0.8 * theta2.sin());
        for (name, at) in [("first", first), ("second", second)] {
            let at = to_px(at);
            let ((x, y), n) = centroid(&aimed, at, 8.0, is_faint);
            assert!(
                n > 15,
                "{model}: no target ink at the {name} mass {at:?}: {n}"
            );
            assert!(
                (x - at.0).hypot(y - at.1) < 2.0,
                "{model}: the {name} target mass at ({x:.1}, {y:.1}), expected {at:?}"
            );
        }
        // Named in the note.
        let faint = aimed.pixels().filter(|p| is_faint(p)).count();
        let still_faint = still.pixels().filter(|p| is_faint(p)).count();
        assert!(
            faint > still_faint + 100,
            "{model}: {faint} vs {still_faint}"
        );
    }
}

#[test]
fn bad_detail_fields_are_refused_in_one_line() {
    let controlled = "[joints.controller]\ntarget = 0.5\nkp = 1.0\nkd = 0.1\n";
    for (joint, output, field, message) in [
        (
            "",
            "kind = \"animation\"\nfile = \"a.gif\"\ntrail_fade = true",
            "outputs[0].trail_fade",
            "needs trail = true",
        ),
        (
            "",
            "kind = \"frame\"\nfile = \"a.png\"\ntrail_fade = true",
            "outputs[0].trail_fade",
            "belongs to kind = \"animation\", not \"frame\"",
        ),
        (
            "",
            "kind = \"animation\"\nfile = \"a.gif\"\nshow_target = true",
            "outputs[0].show_target",
            "no target to show",
        ),
        (
            "",
            "kind = \"frame\"\nfile = \"a.png\"\nshow_target = true",
            "outputs[0].show_target",
            "no target to show",
        ),
        (
            controlled,
            "kind = \"strobe\"\nfile = \"a.png\"\nshow_target = true",
            "outputs[0].show_target",
            "belongs to kind = \"animation\" or \"frame\", not \"strobe\"",
        ),
        (
            controlled,
            "kind = \"animation\"\nfile = \"a.gif\"\nshow_target = 1",
            "outputs[0].show_target",
            "",
        ),
    ] {
        let folder = tempfile::tempdir().unwrap();
        let input = folder.path().join("bad.toml");
        std::fs::write(
            &input,
            format!(
                "duration = 1.0\n[[joints]]\nlength = 1.0\nmass = 1.0\n{joint}[[outputs]]\n{output}\n"
            ),
        )
        .unwrap();
        let out = folder.path().join("out");
        let run = common::render(&input, &out).assert().code(2);
        let stderr = String::from_utf8(run.get_output().stderr.clone()).unwrap();
        let lines: Vec<&str> = stderr.lines().collect();
        assert_eq!(lines.len(), 1, "{output}: {stderr}");
        assert!(
            lines[0].contains("bad.toml")
                && lines[0].contains(field)
                && lines[0].ends_with(message),
            "{output}: {stderr}"
        );
        assert!(!out.join("bad").exists(), "{output}: something was written");
    }
}

#[test]
fn every_band_of_a_fading_trail_is_a_colour_of_the_gif_palette() {
    use armsim::draw::arm::{TRAIL_BANDS, trail_color};
    use armsim::encode::palette::Palette;
    let palette = Palette::arm();
    let mut last = 0;
    for band in 0..TRAIL_BANDS {
        let c = trail_color(band);
        let rgb = [c.r, c.g, c.b];
        // Drawn exactly, not the nearest of its neighbours (no odd colours in the GIF).
        assert_eq!(palette.color(palette.index(rgb)), rgb, "band {band}");
        // Lighter with age.
        assert!(u32::from(c.r) > last || band == 0, "band {band}: {rgb:?}");
        last = u32::from(c.r);
    }
    assert_eq!(trail_color(0).hex(), "#009e73");
}
