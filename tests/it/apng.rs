//! `.png` animations are APNGs: decoded here by the `png` crate (frame count, exact delays,
//! looping) and composed by the `image` crate's APNG decoder, each frame must equal, pixel
//! for pixel, a PNG still (`kind = "frame"`) of the same instant: lossless. The manifest's
//! `duration` is what the files' own delays add up to; `diff` finds a changed APNG frame;
//! the gallery shows an APNG as an `<img>`.

use crate::common;

use std::io::Cursor;
use std::path::Path;

use common::{armsim, render};
use image::AnimationDecoder;
use serde_json::Value;

const FPS: u64 = 30;

/// One joint swinging for 1 s at 30 fps, 160 × 120 px: an APNG and a GIF of it, and stills
/// at frames 0, 7 and 30.
fn scenario(torque: f64) -> String {
    let mut text = format!(
        "duration = 1.0\nfps = {FPS}\n\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\n\
         torque = {torque}\nangle = 0.3\n\n[[outputs]]\nkind = \"animation\"\nfile = \"arm.png\"\n\
         size = [160, 120]\n\n[[outputs]]\nkind = \"animation\"\nfile = \"arm.gif\"\n\
         size = [160, 120]\n\n[[outputs]]\nkind = \"animation\"\nfile = \"every2.png\"\n\
         size = [160, 120]\nevery = 2\ntrail = true\n"
    );
    for k in [0, 7, 30] {
        text.push_str(&format!(
            "\n[[outputs]]\nkind = \"frame\"\nfile = \"still{k}.png\"\nsize = [160, 120]\nt = {}\n",
            k as f64 / FPS as f64
        ));
    }
    text
}

fn render_into(folder: &Path, torque: f64) -> std::path::PathBuf {
    std::fs::create_dir_all(folder).unwrap();
    let input = folder.join("swing.toml");
    std::fs::write(&input, scenario(torque)).unwrap();
    let out = folder.join("out");
    render(&input, &out).assert().success();
    out
}

/// (frames, plays, every frame's (delay_num, delay_den)) as the png crate reads them.
fn controls(bytes: &[u8]) -> (u32, u32, Vec<(u16, u16)>) {
    let mut reader = png::Decoder::new(Cursor::new(bytes)).read_info().unwrap();
    let actl = reader.info().animation_control.expect("an acTL chunk");
    let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
    let mut delays = Vec::new();
    for _ in 0..actl.num_frames {
        reader.next_frame(&mut buffer).unwrap();
        let fctl = reader.info().frame_control.expect("an fcTL per frame");
        delays.push((fctl.delay_num, fctl.delay_den));
    }
    (actl.num_frames, actl.num_plays, delays)
}

/// Every frame as shown, composed by the image crate.
fn frames(bytes: &[u8]) -> Vec<image::RgbaImage> {
    image::codecs::png::PngDecoder::new(Cursor::new(bytes))
        .unwrap()
        .apng()
        .unwrap()
        .into_frames()
        .map(|f| f.unwrap().into_buffer())
        .collect()
}

fn manifest(out: &Path) -> Vec<Value> {
    serde_json::from_slice::<Value>(&std::fs::read(out.join("manifest.json")).unwrap())
        .unwrap()
        .as_array()
        .unwrap()
        .clone()
}

fn entry<'a>(entries: &'a [Value], name: &str) -> &'a Value {
    entries
        .iter()
        .find(|e| e["path"].as_str().unwrap().ends_with(name))
        .unwrap_or_else(|| panic!("no {name} in the manifest"))
}

#[test]
fn an_apng_holds_every_frame_losslessly_with_exact_delays() {
    let root = tempfile::tempdir().unwrap();
    let out = render_into(root.path(), 10.0);
    let folder = out.join("swing");
    let bytes = std::fs::read(folder.join("arm.png")).unwrap();
    let (count, plays, delays) = controls(&bytes);
    assert_eq!(count, 31, "1 s at 30 fps, both ends");
    assert_eq!(plays, 0, "loops forever");
    // Every delay exactly 1/30 s: num / den = 1 / 30.
    for (i, &(num, den)) in delays.iter().enumerate() {
        assert_eq!(
            u64::from(num) * FPS,
            u64::from(den),
            "frame {i}: {num}/{den}"
        );
    }
    let shown = frames(&bytes);
    assert_eq!(shown.len(), 31);
    for k in [0usize, 7, 30] {
        let still = image::open(folder.join(format!("still{k}.png")))
            .unwrap()
            .into_rgba8();
        assert_eq!(still.dimensions(), shown[k].dimensions());
        let differing = still
            .pixels()
            .zip(shown[k].pixels())
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differing, 0,
            "frame {k} differs from the still in {differing} px"
        );
    }
    // Later frames are rectangles smaller than the image (only what changed).
    let mut reader = png::Decoder::new(Cursor::new(&bytes)).read_info().unwrap();
    let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut buffer).unwrap();
    let info = reader.next_frame(&mut buffer).unwrap();
    assert!(
        info.width * info.height < 160 * 120 / 2,
        "{}×{}",
        info.width,
        info.height
    );
    // every = 2: 16 frames of 2/30 s.
    let (count, _, delays) = controls(&std::fs::read(folder.join("every2.png")).unwrap());
    assert_eq!(count, 16);
    for &(num, den) in &delays {
        assert_eq!(u64::from(num) * FPS, 2 * u64::from(den), "{num}/{den}");
    }
    // Deterministic: a second render writes the same bytes.
    let again = render_into(&root.path().join("again"), 10.0);
    assert_eq!(std::fs::read(again.join("swing/arm.png")).unwrap(), bytes);
}

#[test]
fn the_manifest_says_how_long_each_animation_plays_as_its_file_does() {
    let root = tempfile::tempdir().unwrap();
    let out = render_into(root.path(), 10.0);
    let entries = manifest(&out);
    let apng = entry(&entries, "swing/arm.png");
    assert_eq!(apng["kind"], "animation");
    assert_eq!(apng["frames"], 31);
    let (_, _, delays) = controls(&std::fs::read(out.join("swing/arm.png")).unwrap());
    let played: f64 = delays
        .iter()
        .map(|&(n, d)| f64::from(n) / f64::from(d))
        .sum();
    let duration = apng["duration"].as_f64().expect("a duration");
    assert!((duration - played).abs() < 1e-9, "{duration} vs {played}");
    // The GIF's: its centisecond delays, summed.
    let gif = entry(&entries, "swing/arm.gif");
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options
        .read_info(Cursor::new(
            std::fs::read(out.join("swing/arm.gif")).unwrap(),
        ))
        .unwrap();
    let mut centiseconds = 0u64;
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        centiseconds += u64::from(frame.delay);
    }
    let duration = gif["duration"].as_f64().expect("a duration");
    assert!(
        (duration - centiseconds as f64 / 100.0).abs() < 1e-9,
        "{duration} vs {centiseconds} cs"
    );
    // A still has none.
    assert!(
        entry(&entries, "swing/still7.png")
            .get("duration")
            .is_none()
    );
    // The gallery shows the APNG as an image, and says its frames and duration.
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(page.contains("<img src=\"swing/arm.png\""), "{page}");
    assert!(page.contains("31 frames · 1.033 s"), "{page}");
    assert!(!page.contains("<video"), "{page}");
    // --markdown says them too.
    let input = root.path().join("swing.toml");
    let assert = render(&input, &root.path().join("md"))
        .args(["--markdown", "-"])
        .assert()
        .success();
    let markdown = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    assert!(
        markdown.contains("`arm.png` (160×120, 31 frames, 1.033 s, "),
        "{markdown}"
    );
    assert!(
        markdown.contains("`arm.gif` (160×120, 31 frames, 1.000 s, "),
        "{markdown}"
    );
}

#[test]
fn diff_finds_the_apng_frame_that_changed() {
    let root = tempfile::tempdir().unwrap();
    let baseline = render_into(&root.path().join("a"), 10.0);
    let new = render_into(&root.path().join("b"), 10.5);
    let report = root.path().join("report");
    armsim()
        .arg("diff")
        .arg(&baseline)
        .arg(&new)
        .arg("--report")
        .arg(&report)
        .assert()
        .code(1);
    let entries: Value =
        serde_json::from_slice(&std::fs::read(report.join("report.json")).unwrap()).unwrap();
    let of = |path: &str| common::by_path(&entries, path);
    let apng = of("swing/arm.png");
    assert_eq!(apng["status"], "changed", "{apng}");
    // Frame 0 is the same start; the arm then moves apart, most at the end.
    let frame = apng["frame"].as_u64().expect("the frame that differs most");
    assert!(frame > 0, "{apng}");
    // That frame, measured here on the decoded frames: the largest RMS of all.
    let a = frames(&std::fs::read(baseline.join("swing/arm.png")).unwrap());
    let b = frames(&std::fs::read(new.join("swing/arm.png")).unwrap());
    let rms = |x: &image::RgbaImage, y: &image::RgbaImage| {
        let sum: f64 = x
            .pixels()
            .zip(y.pixels())
            .flat_map(|(p, q)| (0..3).map(move |c| (f64::from(p[c]) - f64::from(q[c])).powi(2)))
            .sum();
        (sum / (3 * x.width() * x.height()) as f64).sqrt()
    };
    let per_frame: Vec<f64> = a.iter().zip(&b).map(|(x, y)| rms(x, y)).collect();
    assert_eq!(per_frame[0], 0.0);
    let worst = per_frame.iter().cloned().fold(0.0, f64::max);
    assert!(
        (apng["rms"].as_f64().unwrap() - worst).abs() < 1e-9,
        "{apng} {per_frame:?}"
    );
    assert_eq!(per_frame[frame as usize], worst);
    // The stills compare as stills, with no frame.
    let still = of("swing/still7.png");
    assert_eq!(still["status"], "changed");
    assert!(still.get("frame").is_none(), "{still}");
    // The same folder against itself: every APNG identical.
    armsim()
        .arg("diff")
        .arg(&baseline)
        .arg(&baseline)
        .assert()
        .code(0);
}

#[test]
fn an_apng_plays_60_fps_and_refuses_frames_browsers_would_slow_down() {
    let root = tempfile::tempdir().unwrap();
    let scenario = |fps: u32, every: u32, file: &str| {
        format!(
            "duration = 0.2\nfps = {fps}\n[[joints]]\nlength = 1.0\nmass = 1.0\ntorque = 10.0\n\
             [[outputs]]\nkind = \"animation\"\nfile = \"{file}\"\nsize = [64, 64]\nevery = {every}\n"
        )
    };
    let input = root.path().join("fast.toml");
    std::fs::write(&input, scenario(60, 1, "arm.png")).unwrap();
    render(&input, &root.path().join("out")).assert().success();
    let (count, _, delays) =
        controls(&std::fs::read(root.path().join("out/fast/arm.png")).unwrap());
    assert_eq!(count, 13);
    assert!(
        delays
            .iter()
            .all(|&(n, d)| 60 * u64::from(n) == u64::from(d)),
        "{delays:?}"
    );
    // The GIF of it is refused (2 cs), as it always was.
    std::fs::write(&input, scenario(60, 1, "arm.gif")).unwrap();
    render(&input, &root.path().join("out")).assert().code(2);
    // 120 fps: 8.3 ms frames, shown as 100 ms; every = 2 plays.
    std::fs::write(&input, scenario(120, 1, "arm.png")).unwrap();
    let assert = render(&input, &root.path().join("out")).assert().code(2);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(
        stderr.contains("outputs[0].every") && stderr.contains("every >= 2"),
        "{stderr}"
    );
    std::fs::write(&input, scenario(120, 2, "arm.png")).unwrap();
    render(&input, &root.path().join("out")).assert().success();
}
