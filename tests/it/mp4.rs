//! `.mp4` animations, measured by tools that are not armsim: ffprobe reads the stream
//! (codec, pixel format, colours, frame count, every frame's time), ffmpeg decodes a frame
//! to compare with the same instant rendered as a PNG still, and Chromium plays the file
//! in a `<video>` element and draws a frame into a canvas.
//!
//! `.ci/run` installs `ffmpeg` (and Chromium). Elsewhere a machine without them skips
//! these tests, saying so; under `CI=true` a missing tool fails them. A build without the
//! `mp4` feature writes no MP4, and has no tests here.
#![cfg(feature = "mp4")]

use crate::common;

use common::render;
use common::webdriver::Browser;

use std::path::Path;
use std::process::Command;

/// Whether a tool can be run; under `CI=true` a missing tool fails the test.
fn available(tool: &str) -> bool {
    common::tool_available(tool, "-version", "ffmpeg")
}

/// A one-joint arm spinning up for `duration` s at `fps`, with `outputs` after it.
fn spin(duration: f64, fps: u32, outputs: &str) -> String {
    format!(
        "duration = {duration}\nfps = {fps}\n\n[[joints]]\nlength = 1.0\nmass = 1.0\n\
         friction = 0.2\ntorque = 10.0\n\n{outputs}"
    )
}

/// Renders `text` as `spin.toml` into `folder/out`; the scenario's output folder.
fn render_text(folder: &Path, text: &str) -> std::path::PathBuf {
    let input = folder.join("spin.toml");
    std::fs::write(&input, text).unwrap();
    render(&input, &folder.join("out")).assert().success();
    folder.join("out/spin")
}

/// `ffprobe` of the first video stream: its `key=value` lines.
fn probe(file: &Path, entries: &str) -> Vec<(String, String)> {
    let output = Command::new("ffprobe")
        .args(["-v", "error", "-select_streams", "v:0", "-count_frames"])
        .args([
            "-show_entries",
            entries,
            "-of",
            "default=noprint_wrappers=1",
        ])
        .arg(file)
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    String::from_utf8(output.stdout)
        .unwrap()
        .lines()
        .filter_map(|l| l.split_once('='))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn value<'a>(entries: &'a [(String, String)], key: &str) -> &'a str {
    entries
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
        .unwrap_or_else(|| panic!("no {key} in {entries:?}"))
}

/// The RGB bytes of an image or of a video's frame `frame`, decoded by ffmpeg.
fn rgb(file: &Path, frame: Option<u64>) -> Vec<u8> {
    let mut command = Command::new("ffmpeg");
    command.args(["-v", "error", "-i"]).arg(file);
    if let Some(n) = frame {
        // Decoded as the stream says it is coded (BT.709, limited range), whatever
        // ffmpeg's default.
        let filter = format!("select=eq(n\\,{n}),scale=in_color_matrix=bt709:in_range=tv");
        command.args(["-vf", &filter, "-frames:v", "1"]);
    }
    let output = command
        .args(["-f", "rawvideo", "-pix_fmt", "rgb24", "-"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    output.stdout
}

/// Peak signal-to-noise ratio of two equal-length 8-bit buffers, dB.
fn psnr(a: &[u8], b: &[u8]) -> f64 {
    assert_eq!(a.len(), b.len());
    let se: f64 = a
        .iter()
        .zip(b)
        .map(|(&x, &y)| (f64::from(x) - f64::from(y)).powi(2))
        .sum();
    let mse = se / a.len() as f64;
    10.0 * (255.0 * 255.0 / mse.max(1e-12)).log10()
}

/// An animation and a frame at `t` of the same size: every frame of the video against the
/// still of the same instant.
fn animation_and_still(file: &str, size: (u32, u32), t: f64, extra: &str) -> String {
    format!(
        "[[outputs]]\nkind = \"animation\"\nfile = \"{file}\"\nsize = [{}, {}]\n{extra}\n\
         [[outputs]]\nkind = \"frame\"\nfile = \"still.png\"\nsize = [{}, {}]\nt = {t}\n",
        size.0, size.1, size.0, size.1
    )
}

#[test]
fn ffprobe_reads_h264_yuv420p_every_frame_at_its_exact_time() {
    if !available("ffprobe") {
        return;
    }
    // 60 fps (a GIF refuses it), odd sides (padded to even), and 7 fps (no whole number
    // of ms a frame).
    for (fps, size, frames) in [(60u32, (201u32, 151u32), 121u64), (7, (160, 120), 15)] {
        let folder = tempfile::tempdir().unwrap();
        let text = spin(2.0, fps, &animation_and_still("arm.mp4", size, 1.0, ""));
        let out = render_text(folder.path(), &text);
        let info = probe(
            &out.join("arm.mp4"),
            "stream=codec_name,pix_fmt,width,height,nb_read_frames,duration_ts,time_base,\
             color_range,color_space,color_primaries,color_transfer",
        );
        assert_eq!(value(&info, "codec_name"), "h264");
        assert_eq!(value(&info, "pix_fmt"), "yuv420p");
        assert_eq!(value(&info, "color_range"), "tv");
        for key in ["color_space", "color_primaries", "color_transfer"] {
            assert_eq!(value(&info, key), "bt709", "{key}");
        }
        let (w, h): (u32, u32) = (
            value(&info, "width").parse().unwrap(),
            value(&info, "height").parse().unwrap(),
        );
        assert_eq!((w, h), (size.0 + size.0 % 2, size.1 + size.1 % 2));
        assert_eq!(value(&info, "nb_read_frames"), frames.to_string());
        // duration_ts / timescale = frames / fps, in whole ticks.
        let timescale: u64 = value(&info, "time_base")
            .strip_prefix("1/")
            .unwrap()
            .parse()
            .unwrap();
        let ticks: u64 = value(&info, "duration_ts").parse().unwrap();
        assert_eq!(ticks * u64::from(fps), frames * timescale, "{fps} fps");
        // Every frame starts a whole, equal number of ticks after the one before.
        let packets = Command::new("ffprobe")
            .args(["-v", "error", "-select_streams", "v:0", "-show_entries"])
            .args(["packet=pts,duration", "-of", "csv=p=0"])
            .arg(out.join("arm.mp4"))
            .output()
            .unwrap();
        let text = String::from_utf8(packets.stdout).unwrap();
        let step = timescale / u64::from(fps);
        assert_eq!(step * u64::from(fps), timescale, "{fps} fps: {timescale}");
        let mut count = 0;
        for (i, line) in text.lines().enumerate() {
            let (pts, duration) = line.split_once(',').unwrap();
            assert_eq!(pts.parse::<u64>().unwrap(), i as u64 * step, "{line}");
            assert_eq!(duration.parse::<u64>().unwrap(), step, "{line}");
            count += 1;
        }
        assert_eq!(count, frames);
    }
}

#[test]
fn a_decoded_frame_is_the_png_still_of_its_instant() {
    if !available("ffmpeg") {
        return;
    }
    let folder = tempfile::tempdir().unwrap();
    // Frame 45 of a 30 fps run is t = 1.5 s (the arm is spinning fast by then).
    let text = spin(
        2.0,
        30,
        &animation_and_still("arm.mp4", (320, 240), 1.5, ""),
    );
    let out = render_text(folder.path(), &text);
    let still = rgb(&out.join("still.png"), None);
    let decoded = rgb(&out.join("arm.mp4"), Some(45));
    let db = psnr(&decoded, &still);
    eprintln!("ffmpeg's frame 45 against the still: {db:.1} dB");
    assert!(db >= 35.0, "PSNR {db:.1} dB at the default quality");
    // The bound tells frames apart: the frame before is another picture.
    let before = psnr(&rgb(&out.join("arm.mp4"), Some(44)), &still);
    assert!(
        before < db - 2.0,
        "frame 44 against t = 1.5 s: {before:.1} dB"
    );
    // A higher quality is closer.
    let text = spin(
        2.0,
        30,
        &animation_and_still("arm.mp4", (320, 240), 1.5, "quality = 80"),
    );
    let out = render_text(folder.path(), &text);
    let better = psnr(&rgb(&out.join("arm.mp4"), Some(45)), &still);
    eprintln!("frame 44: {before:.1} dB; quality 80: {better:.1} dB");
    assert!(better > db + 3.0, "{better:.1} dB at 80, {db:.1} at 40");
}

#[test]
fn the_same_scenario_gives_the_same_bytes() {
    let folder = tempfile::tempdir().unwrap();
    let text = spin(
        1.0,
        30,
        "[[outputs]]\nkind = \"animation\"\nfile = \"arm.mp4\"\nsize = [200, 160]\ntrail = true\n",
    );
    let first = std::fs::read(render_text(folder.path(), &text).join("arm.mp4")).unwrap();
    std::fs::remove_dir_all(folder.path().join("out")).unwrap();
    let second = std::fs::read(render_text(folder.path(), &text).join("arm.mp4")).unwrap();
    assert!(first.len() > 1000);
    assert!(first == second, "two renders differ");
    // No wall clock inside: mvhd's creation and modification times are zero.
    let at = first.windows(4).position(|w| w == b"mvhd").unwrap();
    assert_eq!(
        &first[at + 4..at + 12],
        &[0; 8],
        "version, flags, creation time"
    );
    assert_eq!(&first[at + 12..at + 16], &[0; 4], "modification time");
}

#[test]
fn bad_mp4_fields_are_one_line_errors() {
    let folder = tempfile::tempdir().unwrap();
    let cases = [
        (
            30,
            "file = \"a.gif\"\nquality = 50",
            "outputs[0].quality: belongs to .mp4 animations",
        ),
        (
            30,
            "file = \"a.mp4\"\nquality = 101",
            "outputs[0].quality: must be a whole number from 0 to 100",
        ),
        (
            30,
            "file = \"a.mp4\"\nquality = \"high\"",
            "outputs[0].quality: must be a whole number",
        ),
        (
            240,
            "file = \"a.mp4\"",
            "outputs[0].every: the video would play 240.0 frames a second, more than 120",
        ),
        (
            30,
            "file = \"a.webm\"",
            "an animation is a .gif, .png or .mp4",
        ),
        (
            30,
            "file = \"a.mp4\"\nsize = [4000, 600]",
            "outputs[0].size: an MP4 is at most 3840 × 2160 device px",
        ),
        (
            60,
            "file = \"a.gif\"",
            "outputs[0].every: frames would last",
        ),
    ];
    for (fps, fields, message) in cases {
        let input = folder.path().join("bad.toml");
        std::fs::write(
            &input,
            spin(
                1.0,
                fps,
                &format!("[[outputs]]\nkind = \"animation\"\n{fields}\n"),
            ),
        )
        .unwrap();
        let output = render(&input, &folder.path().join("out")).output().unwrap();
        assert_eq!(output.status.code(), Some(2), "{fields}");
        let stderr = String::from_utf8(output.stderr).unwrap();
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(
            stderr.contains("bad.toml") && stderr.contains(message),
            "{fields}: {stderr}"
        );
    }
    // A frame takes no quality; 120 fps is an MP4's limit, accepted.
    let input = folder.path().join("bad.toml");
    std::fs::write(
        &input,
        spin(
            1.0,
            30,
            "[[outputs]]\nkind = \"frame\"\nfile = \"f.png\"\nt = 0.5\nquality = 50\n",
        ),
    )
    .unwrap();
    let output = render(&input, &folder.path().join("out")).output().unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("outputs[0].quality"));
    let ok = spin(
        0.5,
        120,
        "[[outputs]]\nkind = \"animation\"\nfile = \"a.mp4\"\nsize = [100, 100]\n",
    );
    assert!(render_text(folder.path(), &ok).join("a.mp4").exists());
}

/// Loads the video and the still, seeks to the middle of frame `frame` and returns the
/// PSNR of the canvas-drawn frame against the still (over RGB), with what the element
/// said: its duration and size, the time of the frame shown and that of its last frame.
const PLAY: &str = r#"
const [fps, frame] = [FPS, FRAME];
const video = document.getElementById('v');
const still = document.getElementById('s');
const fail = e => done({ error: String(e) });
const loaded = new Promise((r, j) => {
  if (video.readyState >= 1) r(); else { video.onloadedmetadata = r; video.onerror = () => j(video.error && video.error.message); }
});
const pictured = still.complete ? Promise.resolve() : new Promise(r => { still.onload = r; });
let shown = null;
Promise.all([loaded, pictured]).then(() => new Promise(r => {
  // Drawn once the sought frame is presented, not merely once the seek ends.
  video.requestVideoFrameCallback((now, meta) => { shown = meta.mediaTime; r(); });
  video.currentTime = (frame + 0.5) / fps;
})).then(() => {
  const [w, h] = [still.naturalWidth, still.naturalHeight];
  const pixels = source => {
    const c = document.createElement('canvas');
    c.width = w; c.height = h;
    const g = c.getContext('2d');
    g.drawImage(source, 0, 0, w, h, 0, 0, w, h);
    return g.getImageData(0, 0, w, h).data;
  };
  const a = pixels(video), b = pixels(still);
  let se = 0, n = 0;
  for (let i = 0; i < a.length; i += 4) {
    for (let k = 0; k < 3; k++) { const d = a[i + k] - b[i + k]; se += d * d; n++; }
  }
  const psnr = 10 * Math.log10(255 * 255 / Math.max(se / n, 1e-12));
  // The last frame: sought half a frame before the end, it starts at (frames - 1) / fps.
  return new Promise(r => {
    video.requestVideoFrameCallback((now, meta) => r(meta.mediaTime));
    video.currentTime = video.duration - 0.5 / fps;
  }).then(last => done({ duration: video.duration, shown, last, width: video.videoWidth,
                         height: video.videoHeight, psnr }));
}).catch(fail);
"#;

#[test]
fn chromium_plays_the_mp4_and_draws_the_frame_of_the_still() {
    let Some(browser) = Browser::start() else {
        return;
    };
    let folder = tempfile::tempdir().unwrap();
    let text = spin(
        2.0,
        30,
        &animation_and_still("arm.mp4", (320, 240), 1.5, ""),
    );
    let out = render_text(folder.path(), &text);
    let page = out.join("play.html");
    std::fs::write(
        &page,
        "<!doctype html><video id=v src=arm.mp4 muted preload=auto></video>\
         <img id=s src=still.png>",
    )
    .unwrap();
    browser.open(&format!("file://{}", page.display()));
    let reply = browser.run(&PLAY.replace("FPS", "30").replace("FRAME", "45"));
    assert!(reply.get("error").is_none(), "{reply}");
    let duration = reply["duration"].as_f64().unwrap();
    // 61 frames of 1/30 s.
    assert!((duration - 61.0 / 30.0).abs() < 1e-6, "{reply}");
    assert_eq!(
        (reply["width"].as_u64(), reply["height"].as_u64()),
        (Some(320), Some(240))
    );
    // The frame shown is frame 45, t = 1.5 s.
    let shown = reply["shown"].as_f64().unwrap();
    assert!((shown - 1.5).abs() < 1e-6, "{reply}");
    // Its last frame starts at 60/30 s and lasts to the end: 61 frames, as ffprobe counts.
    let last = reply["last"].as_f64().unwrap();
    assert!((last - 60.0 / 30.0).abs() < 1e-6, "{reply}");
    let db = reply["psnr"].as_f64().unwrap();
    eprintln!("Chromium: {reply}");
    assert!(db >= 35.0, "Chromium's frame against the still: {db:.1} dB");
}

/// Every frame of a video or an APNG as RGB, decoded by ffmpeg (a video as the stream says
/// it is coded: BT.709, limited range).
fn all_frames(file: &Path, size: (u32, u32)) -> Vec<Vec<u8>> {
    let mut command = Command::new("ffmpeg");
    command.args(["-v", "error"]);
    if file.extension().is_some_and(|e| e == "png") {
        command.args(["-f", "apng"]);
    }
    command.arg("-i").arg(file);
    if file.extension().is_some_and(|e| e == "mp4") {
        command.args(["-vf", "scale=in_color_matrix=bt709:in_range=tv"]);
    }
    let output = command
        .args([
            "-vsync",
            "passthrough",
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-",
        ])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let frame = (size.0 * size.1 * 3) as usize;
    assert_eq!(output.stdout.len() % frame, 0);
    output.stdout.chunks(frame).map(<[u8]>::to_vec).collect()
}

/// RMS over channels on 0–255 of two equal-length buffers.
fn rms(a: &[u8], b: &[u8]) -> f64 {
    assert_eq!(a.len(), b.len());
    let se: f64 = a
        .iter()
        .zip(b)
        .map(|(&x, &y)| (f64::from(x) - f64::from(y)).powi(2))
        .sum();
    (se / a.len() as f64).sqrt()
}

#[test]
fn the_coding_error_diff_allows_bounds_every_decoded_frame() {
    if !available("ffmpeg") {
        return;
    }
    // The same frames as an MP4 at three qualities and as a lossless APNG: every decoded
    // frame is within `coding_rms` of its lossless original (ffmpeg decodes both).
    let root = tempfile::tempdir().unwrap();
    let size = (300, 300);
    let mut outputs = String::new();
    for quality in [100, 60, 40, 20, 0] {
        outputs += &format!(
            "[[outputs]]\nkind = \"animation\"\nfile = \"q{quality}.mp4\"\nsize = [300, 300]\n\
             trail = true\nquality = {quality}\nfont_size = 8\n"
        );
    }
    // One font size for all (a video's text would otherwise scale with its frame).
    outputs += "[[outputs]]\nkind = \"animation\"\nfile = \"lossless.png\"\nsize = [300, 300]\ntrail = true\nfont_size = 8\n";
    let out = render_text(root.path(), &spin(3.0, 30, &outputs));
    let lossless = all_frames(&out.join("lossless.png"), size);
    assert_eq!(lossless.len(), 91);
    for quality in [100u8, 60, 40, 20, 0] {
        let video = all_frames(&out.join(format!("q{quality}.mp4")), size);
        assert_eq!(video.len(), lossless.len());
        let worst = video
            .iter()
            .zip(&lossless)
            .map(|(a, b)| rms(a, b))
            .fold(0.0, f64::max);
        let bound =
            armsim::publish::diff::video::coding_rms(armsim::scenario::mp4_quantizer(quality));
        eprintln!("quality {quality}: worst frame RMS {worst:.2}, allowance per coding {bound:.2}");
        assert!(
            worst <= bound,
            "quality {quality}: RMS {worst:.2} > {bound:.2}"
        );
        // Not a bound so loose that it says nothing: the worst frame takes a good part of it
        // (at quality 0, QP 51, the coder's error saturates: 17.5 measured).
        assert!(
            quality == 0 || worst >= 0.5 * bound,
            "quality {quality}: RMS {worst:.2} ≪ {bound:.2}"
        );
    }
}

#[test]
fn diff_decodes_mp4_frames_as_ffmpeg_does_and_judges_them_beyond_the_coding_error() {
    if !available("ffmpeg") {
        return;
    }
    let root = tempfile::tempdir().unwrap();
    let size = (240u32, 240u32);
    // One font size for both (a video's text would otherwise scale with its frame).
    let outputs = "[[outputs]]\nkind = \"animation\"\nfile = \"arm.mp4\"\nsize = [240, 240]\nfont_size = 8\n\
                   [[outputs]]\nkind = \"animation\"\nfile = \"arm.png\"\nsize = [240, 240]\nfont_size = 8\n";
    let render_torque = |name: &str, torque: &str| {
        let folder = root.path().join(name);
        std::fs::create_dir_all(&folder).unwrap();
        let text = spin(2.0, 30, outputs).replace("torque = 10.0", &format!("torque = {torque}"));
        render_text(&folder, &text);
        folder.join("out")
    };
    let baseline = render_torque("a", "10.0");
    // armsim's decoding of a frame is ffmpeg's, to rounding.
    let bytes = std::fs::read(baseline.join("spin/arm.mp4")).unwrap();
    let ours = armsim::publish::diff::video::frame(&bytes, 40).unwrap();
    let ours: Vec<u8> = ours.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
    let theirs = &all_frames(&baseline.join("spin/arm.mp4"), size)[40];
    let decoded = rms(&ours, theirs);
    assert!(
        decoded < 1.0,
        "armsim's decoding is {decoded:.2} RMS from ffmpeg's"
    );
    let report_of = |new: &Path, code: i32| -> serde_json::Value {
        let report = new.parent().unwrap().join("report");
        common::armsim()
            .arg("diff")
            .arg(&baseline)
            .arg(new)
            .arg("--report")
            .arg(&report)
            .assert()
            .code(code);
        serde_json::from_slice(&std::fs::read(report.join("report.json")).unwrap()).unwrap()
    };
    let entry = common::by_path;
    let allowance = armsim::publish::diff::video::allowance(Some(40), Some(40));
    // A tiny change moves a few edge pixels: the APNG's frames differ by little, and the
    // MP4's decoded frames by no more than that and the two codings' error.
    let close = report_of(&render_torque("b", "10.001"), 1);
    let (apng, mp4) = (entry(&close, "spin/arm.png"), entry(&close, "spin/arm.mp4"));
    let (lossless, lossy) = (apng["rms"].as_f64().unwrap(), mp4["rms"].as_f64().unwrap());
    assert!(lossy > 0.0 && lossy <= lossless + allowance, "{apng} {mp4}");
    assert_eq!(mp4["status"], "within-tolerance", "{mp4}");
    assert!(
        mp4["reason"].as_str().unwrap().contains("codings' error"),
        "{mp4}"
    );
    // A real change is found, at a frame where the lossless frames differ about most.
    let new = render_torque("c", "14.0");
    let far = report_of(&new, 1);
    let (apng, mp4) = (entry(&far, "spin/arm.png"), entry(&far, "spin/arm.mp4"));
    assert_eq!(mp4["status"], "changed", "{mp4}");
    let (lossless, lossy) = (apng["rms"].as_f64().unwrap(), mp4["rms"].as_f64().unwrap());
    assert!((lossy - lossless).abs() <= allowance, "{apng} {mp4}");
    let per_frame: Vec<f64> = all_frames(&baseline.join("spin/arm.png"), size)
        .iter()
        .zip(&all_frames(&new.join("spin/arm.png"), size))
        .map(|(a, b)| rms(a, b))
        .collect();
    let at = per_frame[mp4["frame"].as_u64().unwrap() as usize];
    assert!(
        at >= lossless - allowance,
        "frame {mp4}: lossless RMS {at:.2} of {lossless:.2}"
    );
}

/// Heights of the runs of rows holding ink (grey < 128) in columns `columns` of `frame`.
fn ink_bands(frame: &armsim::render::Rgba, columns: std::ops::Range<usize>) -> Vec<usize> {
    let width = frame.width as usize;
    let dark = |x: usize, y: usize| {
        let p = &frame.data[4 * (y * width + x)..][..3];
        (u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2])) < 3 * 128
    };
    let mut bands = Vec::new();
    let mut run = 0;
    for y in 0..frame.height as usize {
        if columns.clone().any(|x| dark(x, y)) {
            run += 1;
        } else if run > 0 {
            bands.push(run);
            run = 0;
        }
    }
    bands
}

#[test]
fn video_tick_digits_are_a_fortieth_of_the_frame_height() {
    // A 1280 × 720 MP4 (issue 33): the y tick labels' digits, measured in the frame's
    // pixels (the runs of dark rows just left of the plot's frame), at least 2.5 % of the
    // height, 18 px; a GIF of that size keeps a still's smaller text, and `font_size`
    // still rules a video.
    let text = |file: &str, extra: &str| {
        format!(
            "duration = 0.1\n[[joints]]\nlength = 1\nmass = 1\nangle = 0.5\n\
             [[outputs]]\nkind = \"animation\"\nfile = \"{file}\"\nsize = [1280, 720]\n{extra}"
        )
    };
    let digits = |text: String| {
        let scenario = armsim::scenario::Scenario::parse(&text, Path::new("video.toml")).unwrap();
        let mut first = None;
        armsim::animation_frames(&scenario, &scenario.outputs[0], &mut |frame| {
            first.get_or_insert_with(|| frame.clone());
        })
        .unwrap();
        let frame = first.unwrap();
        let width = frame.width as usize;
        // The plot's left edge: the first column dark over half the height.
        let left = (0..width)
            .find(|&x| {
                let dark = (0..frame.height as usize)
                    .filter(|&y| frame.data[4 * (y * width + x)] < 128)
                    .count();
                dark > frame.height as usize / 2
            })
            .unwrap();
        let mut bands = ink_bands(&frame, left.saturating_sub(70)..left - 8);
        bands.retain(|&h| h < 40);
        bands.sort_unstable();
        assert!(bands.len() >= 5, "{bands:?}");
        bands[bands.len() / 2]
    };
    assert!(digits(text("v.mp4", "")) >= 18);
    assert!(digits(text("v.gif", "")) < 15);
    assert!(digits(text("v.mp4", "font_size = 8\n")) < 15);
}
