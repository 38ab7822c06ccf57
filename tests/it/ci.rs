//! armsim in CI: output folders hold what their manifests say (merged by scenario, stale
//! files removed, scenario paths relative), concurrent renders into one folder, the
//! gallery, `diff` against synthetic folders whose RMS is known, and Markdown summaries.

use crate::common;

use common::{armsim, render};

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde_json::Value;

const SMALL: &str = "duration = 1\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = 3\n[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [120, 100]\n";

fn write(folder: &Path, name: &str, text: &str) -> PathBuf {
    let path = folder.join(name);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(&path, text).unwrap();
    path
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap_or_else(|e| panic!("{path:?}: {e}")))
        .unwrap()
}

/// Every entry of every manifest in `out`.
fn all_entries(out: &Path) -> Vec<Value> {
    let mut entries = Vec::new();
    for entry in std::fs::read_dir(out).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if name.starts_with("manifest") && name.ends_with(".json") {
            entries.extend(read_json(&out.join(name)).as_array().unwrap().clone());
        }
    }
    entries
}

fn paths(entries: &[Value]) -> BTreeSet<String> {
    entries
        .iter()
        .map(|e| e["path"].as_str().unwrap().to_string())
        .collect()
}

fn set(items: &[&str]) -> BTreeSet<String> {
    items.iter().map(|s| s.to_string()).collect()
}

#[test]
fn rendering_some_scenarios_keeps_the_others_and_removes_what_is_no_longer_written() {
    let folder = tempfile::tempdir().unwrap();
    let scenarios = folder.path().join("scenarios");
    for name in ["a", "b", "c"] {
        write(&scenarios, &format!("{name}.toml"), SMALL);
    }
    let out = folder.path().join("out");
    render(&scenarios, &out).assert().success();
    // Render only b, now writing a PNG in a subfolder instead of its GIF.
    let renamed = SMALL.replace(
        "kind = \"animation\"\nfile = \"a.gif\"",
        "kind = \"frame\"\nt = 0.5\nfile = \"stills/b.png\"",
    );
    let b = write(&scenarios, "b.toml", &renamed);
    render(&b, &out).assert().success();
    let entries = all_entries(&out);
    assert_eq!(
        paths(&entries),
        set(&[
            "a/a.gif",
            "a/scenario.toml",
            "a/summary.json",
            "b/scenario.toml",
            "b/stills/b.png",
            "b/summary.json",
            "c/a.gif",
            "c/scenario.toml",
            "c/summary.json"
        ])
    );
    assert!(!out.join("b/a.gif").exists(), "the stale GIF is removed");
    // And back: the subfolder the PNG needed goes with it.
    write(&scenarios, "b.toml", SMALL);
    render(&b, &out).assert().success();
    assert!(!out.join("b/stills").exists());
    assert!(out.join("b/a.gif").exists());
    // Every file in the folder is listed (lock files aside), and every listed file exists.
    let mut on_disk = BTreeSet::new();
    for folder in ["a", "b", "c"] {
        for entry in std::fs::read_dir(out.join(folder)).unwrap() {
            on_disk.insert(format!(
                "{folder}/{}",
                entry.unwrap().file_name().into_string().unwrap()
            ));
        }
    }
    assert_eq!(on_disk, paths(&all_entries(&out)));
}

#[test]
fn a_scenario_moves_between_manifests_and_is_listed_once() {
    let folder = tempfile::tempdir().unwrap();
    let scenarios = folder.path().join("scenarios");
    for name in ["a", "b", "c", "d"] {
        write(&scenarios, &format!("{name}.toml"), SMALL);
    }
    let out = folder.path().join("out");
    for shard in ["1/2", "2/2"] {
        render(&scenarios, &out)
            .args(["--shard", shard])
            .assert()
            .success();
    }
    assert_eq!(
        read_json(&out.join("manifest-1-of-2.json"))
            .as_array()
            .unwrap()
            .len(),
        6
    );
    // A whole render afterwards takes every scenario into manifest.json.
    render(&scenarios, &out).assert().success();
    let entries = all_entries(&out);
    assert_eq!(entries.len(), 12, "each file listed once: {entries:?}");
    assert_eq!(
        read_json(&out.join("manifest-1-of-2.json")),
        Value::Array(vec![])
    );
    let gallery = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert_eq!(gallery.matches("<section").count(), 4);
}

#[test]
fn scenario_paths_are_relative_and_slash_separated_whatever_was_typed() {
    let folder = tempfile::tempdir().unwrap();
    let scenarios = folder.path().join("scenarios");
    write(&scenarios, "a.toml", SMALL);
    let typed = [
        scenarios.join("a.toml"),
        PathBuf::from("scenarios/a.toml"),
        PathBuf::from("./scenarios//a.toml"),
        PathBuf::from("scenarios/../scenarios/a.toml"),
    ];
    let mut manifests = Vec::new();
    for (i, path) in typed.iter().enumerate() {
        let out = format!("out{i}");
        armsim()
            .current_dir(folder.path())
            .arg("render")
            .arg(path)
            .args(["--out", &out, "--quiet"])
            .assert()
            .success();
        let bytes = std::fs::read(folder.path().join(&out).join("manifest.json")).unwrap();
        let manifest: Value = serde_json::from_slice(&bytes).unwrap();
        assert_eq!(manifest[0]["scenario"], "scenarios/a.toml", "{path:?}");
        manifests.push(bytes);
    }
    assert!(manifests.windows(2).all(|w| w[0] == w[1]));
    // From elsewhere, the path steps up.
    let elsewhere = folder.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    armsim()
        .current_dir(&elsewhere)
        .arg("render")
        .arg(scenarios.join("a.toml"))
        .args(["--out", "out", "--quiet"])
        .assert()
        .success();
    let manifest = read_json(&elsewhere.join("out/manifest.json"));
    assert_eq!(manifest[0]["scenario"], "../scenarios/a.toml");
}

/// A scenario slow enough (about a second) that two renders overlap.
const SLOW: &str = "duration = 6\nfps = 30\n[[joints]]\nlength = 1\nmass = 1\ntorque = 12\n[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [300, 300]\ntrail = true\n";

fn spawn_render(scenarios: &Path, out: &Path, extra: &[&str]) -> std::process::Child {
    std::process::Command::new(assert_cmd::cargo::cargo_bin("armsim"))
        .arg("render")
        .arg(scenarios)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .args(extra)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

#[test]
fn two_renders_of_the_same_scenarios_into_one_folder_both_succeed() {
    let folder = tempfile::tempdir().unwrap();
    let scenarios = folder.path().join("scenarios");
    for name in ["a", "b", "c"] {
        write(&scenarios, &format!("{name}.toml"), SLOW);
    }
    let out = folder.path().join("out");
    // Hold scenario a's lock (as a third render would) so that both start by waiting on it,
    // whatever the machine's speed; once it is released they contend with each other.
    std::fs::create_dir_all(out.join(".armsim-locks")).unwrap();
    let held = std::fs::File::create(out.join(".armsim-locks/a.lock")).unwrap();
    held.lock().unwrap();
    let mut children: Vec<_> = (0..2)
        .map(|_| spawn_render(&scenarios, &out, &["--jobs", "1"]))
        .collect();
    for child in &mut children {
        let mut stderr = std::io::BufReader::new(child.stderr.as_mut().unwrap());
        let mut line = String::new();
        std::io::BufRead::read_line(&mut stderr, &mut line).unwrap();
        assert_eq!(
            line,
            format!(
                "armsim: another render is writing {}; waiting for it to finish\n",
                out.join("a").display()
            )
        );
    }
    drop(held);
    for child in children {
        let output = child.wait_with_output().unwrap();
        let rest = String::from_utf8(output.stderr).unwrap();
        assert!(output.status.success(), "{rest}");
        assert_eq!(rest, "", "a render says once what it waits for");
    }
    let clean = folder.path().join("clean");
    render(&scenarios, &clean).assert().success();
    for name in ["a", "b", "c"] {
        let left: Vec<String> = std::fs::read_dir(out.join(name))
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert_eq!(
            left.iter().filter(|n| n.ends_with(".part")).count(),
            0,
            "{left:?}"
        );
        for file in ["a.gif", "summary.json"] {
            assert!(
                std::fs::read(out.join(name).join(file)).unwrap()
                    == std::fs::read(clean.join(name).join(file)).unwrap(),
                "{name}/{file}"
            );
        }
    }
    assert_eq!(
        std::fs::read(out.join("manifest.json")).unwrap(),
        std::fs::read(clean.join("manifest.json")).unwrap()
    );
    assert_eq!(
        std::fs::read(out.join("index.html")).unwrap(),
        std::fs::read(clean.join("index.html")).unwrap()
    );
}

#[test]
fn shards_into_one_folder_run_side_by_side_and_make_one_gallery() {
    let folder = tempfile::tempdir().unwrap();
    let scenarios = folder.path().join("scenarios");
    for name in ["a", "b", "c", "d"] {
        write(&scenarios, &format!("{name}.toml"), SLOW);
    }
    let out = folder.path().join("out");
    let children: Vec<_> = ["1/2", "2/2"]
        .iter()
        .map(|shard| spawn_render(&scenarios, &out, &["--shard", shard, "--jobs", "1"]))
        .collect();
    for child in children {
        let output = child.wait_with_output().unwrap();
        let stderr = String::from_utf8(output.stderr).unwrap();
        assert!(output.status.success(), "{stderr}");
        assert!(
            !stderr.contains("waiting"),
            "shards share no scenario: {stderr}"
        );
    }
    assert_eq!(all_entries(&out).len(), 12);
    let gallery = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert_eq!(gallery.matches("<section").count(), 4, "{gallery}");
}

#[test]
fn the_gallery_shows_images_links_the_rest_and_escapes_titles() {
    let folder = tempfile::tempdir().unwrap();
    let text = "title = \"Arm <b>&</b> \\\"friends\\\"\"\nduration = 2\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = 30\nfriction = 2\n[[outputs]]\nkind = \"animation\"\nfile = \"arm.gif\"\nsize = [120, 100]\n[[outputs]]\nkind = \"phase\"\nfile = \"plane.svg\"\nsize = [200, 150]\n[[outputs]]\nkind = \"phase\"\nfile = \"plane.pdf\"\nsize = [200, 150]\n[[outputs]]\nkind = \"timeseries\"\nfile = \"my series.png\"\nsize = [200, 150]\n";
    let scenario = write(folder.path(), "arm.toml", text);
    let out = folder.path().join("out");
    render(&scenario, &out).assert().success();
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        page.contains("<h2>Arm &lt;b&gt;&amp;&lt;/b&gt; &quot;friends&quot;</h2>"),
        "{page}"
    );
    for image in ["arm/arm.gif", "arm/plane.svg", "arm/my%20series.png"] {
        assert!(page.contains(&format!("<img src=\"{image}\"")), "{image}");
    }
    for link in ["arm/plane.pdf", "arm/summary.json"] {
        assert!(page.contains(&format!("<a href=\"{link}\">")), "{link}");
    }
    assert_eq!(page.matches("<img ").count(), 3);
    // The key numbers are the summary's.
    let summary = read_json(&out.join("arm/summary.json"));
    let velocity = summary["joints"][0]["terminal_velocity"].as_f64().unwrap();
    // 4 significant digits: these runs end between 1 and 100 rad/s.
    let four = |v: f64| {
        assert!((1.0..100.0).contains(&v), "{v}");
        if v < 10.0 {
            format!("{v:.3}")
        } else {
            format!("{v:.2}")
        }
    };
    assert!(
        page.contains(&format!("{} rad/s", four(velocity))),
        "{velocity} {page}"
    );
    let rotation = summary["joints"][0]["rotation"]["mean_velocity"]
        .as_f64()
        .unwrap();
    assert!(
        page.contains(&format!("{} rad/s mean", four(rotation))),
        "{page}"
    );
    assert!(!page.contains("<script") && !page.contains("http:") && !page.contains("https:"));
}

#[test]
fn markdown_summaries_are_appended() {
    let folder = tempfile::tempdir().unwrap();
    let scenarios = folder.path().join("scenarios");
    write(&scenarios, "a.toml", SMALL);
    write(&scenarios, "bad.toml", "duration = -1\n");
    let out = folder.path().join("out");
    let summary = write(folder.path(), "step-summary.md", "earlier step\n");
    render(&scenarios, &out)
        .arg("--markdown")
        .arg(&summary)
        .assert()
        .code(2);
    let text = std::fs::read_to_string(&summary).unwrap();
    assert!(
        text.starts_with("earlier step\n### armsim render: 1 scenario, 3 files"),
        "{text}"
    );
    assert!(text.contains("| Scenario | Model |"), "{text}");
    assert!(text.contains("`a.gif` (120×100, "), "{text}");
    assert!(
        text.contains("\n- ") && text.contains("bad.toml: "),
        "{text}"
    );
    let rows = text.lines().filter(|l| l.starts_with("| ")).count();
    assert_eq!(rows, 3, "header, rule and one scenario: {text}");
}

// ---- diff, on folders made by hand so that every RMS is known ----

/// An output folder holding `files` (path, bytes) and a manifest listing them.
fn folder_of(root: &Path, name: &str, files: &[(&str, Vec<u8>)]) -> PathBuf {
    let folder = root.join(name);
    let mut manifest = Vec::new();
    for (path, bytes) in files {
        write_bytes(&folder.join(path), bytes);
        manifest.push(serde_json::json!({
            "scenario": "s.toml", "kind": "phase", "path": path, "bytes": bytes.len(),
            "width": 0, "height": 0, "sha256": "not checked by diff"
        }));
    }
    write_bytes(
        &folder.join("manifest.json"),
        serde_json::to_string(&manifest).unwrap().as_bytes(),
    );
    folder
}

fn write_bytes(path: &Path, bytes: &[u8]) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, bytes).unwrap();
}

fn png(image: &image::RgbaImage) -> Vec<u8> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .unwrap();
    bytes
}

fn gif(frames: &[image::RgbaImage]) -> Vec<u8> {
    let mut bytes = Vec::new();
    {
        let mut encoder = image::codecs::gif::GifEncoder::new(&mut bytes);
        for frame in frames {
            encoder
                .encode_frame(image::Frame::new(frame.clone()))
                .unwrap();
        }
    }
    bytes
}

/// A 40 × 30 picture of flat colours (a GIF keeps them exactly).
fn picture(shade: u8) -> image::RgbaImage {
    image::RgbaImage::from_fn(40, 30, |x, _| {
        if x < 20 {
            image::Rgba([shade, 0, 0, 255])
        } else {
            image::Rgba([0, 0, 255, 255])
        }
    })
}

fn diff(baseline: &Path, new: &Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    armsim()
        .arg("diff")
        .arg(baseline)
        .arg(new)
        .args(extra)
        .assert()
}

#[test]
fn diff_sorts_every_artifact_into_its_status_with_the_rms_it_should_have() {
    let root = tempfile::tempdir().unwrap();
    let base = picture(200);
    // 8 of 1200 pixels, one channel each, off by 40: RMS = √(8 · 40² / (1200 · 3)) = 1.89.
    let mut slightly = base.clone();
    for x in 0..8 {
        slightly.get_pixel_mut(x, 3).0[0] = 160;
    }
    let slight_rms = (8.0f64 * 1600.0 / 3600.0).sqrt();
    // Every pixel of the left half, red off by 30: RMS = √(600 · 30² / 3600).
    let strongly = picture(170);
    let strong_rms = (600.0f64 * 900.0 / 3600.0).sqrt();
    let three = [base.clone(), base.clone(), base.clone()];
    let mut three_changed = three.clone();
    three_changed[1] = strongly.clone();
    let baseline = folder_of(
        root.path(),
        "baseline",
        &[
            ("s/same.png", png(&base)),
            ("s/slight.png", png(&base)),
            ("s/strong.png", png(&base)),
            ("s/resized.png", png(&base)),
            ("s/anim.gif", gif(&three)),
            ("s/shorter.gif", gif(&three)),
            ("s/plane.svg", b"<svg/>".to_vec()),
            ("s/data.csv", b"a,b\n1,2\n".to_vec()),
            ("s/gone.png", png(&base)),
        ],
    );
    let resized = image::RgbaImage::from_pixel(41, 30, image::Rgba([0, 0, 0, 255]));
    let new = folder_of(
        root.path(),
        "new",
        &[
            ("s/same.png", png(&base)),
            ("s/slight.png", png(&slightly)),
            ("s/strong.png", png(&strongly)),
            ("s/resized.png", png(&resized)),
            ("s/anim.gif", gif(&three_changed)),
            ("s/shorter.gif", gif(&three[..2])),
            ("s/plane.svg", b"<svg />".to_vec()),
            ("s/data.csv", b"a,b\n1,2\n".to_vec()),
            ("s/new.png", png(&base)),
        ],
    );
    let report = root.path().join("report");
    let assert = diff(&baseline, &new, &["--report", report.to_str().unwrap()]).code(1);
    let stdout = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    assert!(
        stdout.ends_with("changed 5, missing 1, added 1, within-tolerance 1, identical 2\n"),
        "{stdout}"
    );
    let entries = read_json(&report.join("report.json"));
    let by_path = |path: &str| common::by_path(&entries, path);
    let expect = [
        ("s/same.png", "identical"),
        ("s/data.csv", "identical"),
        ("s/slight.png", "within-tolerance"),
        ("s/strong.png", "changed"),
        ("s/resized.png", "changed"),
        ("s/anim.gif", "changed"),
        ("s/shorter.gif", "changed"),
        ("s/plane.svg", "changed"),
        ("s/gone.png", "missing"),
        ("s/new.png", "added"),
    ];
    for (path, status) in expect {
        assert_eq!(by_path(path)["status"], status, "{path}");
    }
    let close = |v: &Value, want: f64| (v.as_f64().unwrap() - want).abs() < 1e-9;
    assert!(close(&by_path("s/slight.png")["rms"], slight_rms));
    assert!(close(&by_path("s/strong.png")["rms"], strong_rms));
    // The GIF's frame that differs most is the middle one, at the strong RMS.
    let anim = by_path("s/anim.gif");
    assert!(close(&anim["rms"], strong_rms), "{anim}");
    assert_eq!(anim["frame"], 1);
    assert_eq!(by_path("s/shorter.gif")["reason"], "3 frames → 2 frames");
    assert_eq!(by_path("s/resized.png")["reason"], "40×30 px → 41×30 px");
    // Changed rasters have their three pictures, and the difference marks the left half.
    for path in ["s/strong.png", "s/anim.gif"] {
        let images = &by_path(path)["images"];
        for key in ["baseline", "new", "diff"] {
            let file = report.join(images[key].as_str().unwrap());
            let picture = image::open(&file).unwrap().to_rgba8();
            assert_eq!(picture.dimensions(), (40, 30), "{file:?}");
        }
        let difference = image::open(report.join(images["diff"].as_str().unwrap()))
            .unwrap()
            .to_rgba8();
        for (x, _, p) in difference.enumerate_pixels() {
            let red = p[0] > p[1].saturating_add(60);
            assert_eq!(red, x < 20, "{path} at x = {x}: {p:?}");
        }
    }
    let page = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(page.contains("images/s/anim.gif.diff.png"));
    // A larger tolerance lets the strong change pass; the rest still fails.
    let assert = diff(&baseline, &new, &["--tolerance", "16"]).code(1);
    let stdout = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    assert!(stdout.contains("within-tolerance 3"), "{stdout}");
}

#[test]
fn diff_passes_when_nothing_changed_or_went_missing() {
    let root = tempfile::tempdir().unwrap();
    let base = picture(200);
    let baseline = folder_of(root.path(), "baseline", &[("s/a.png", png(&base))]);
    let new = folder_of(
        root.path(),
        "new",
        &[("s/a.png", png(&base)), ("s/extra.png", png(&base))],
    );
    let markdown = root.path().join("summary.md");
    diff(&baseline, &new, &["--markdown", markdown.to_str().unwrap()]).success();
    let text = std::fs::read_to_string(&markdown).unwrap();
    assert!(
        text.starts_with("### armsim diff: no image changed"),
        "{text}"
    );
    assert!(text.contains("| added | `s/extra.png` |"), "{text}");
    assert!(
        !text.contains("s/a.png"),
        "identical files are counted, not listed"
    );
}

#[test]
fn diff_of_two_renders_of_the_same_scenarios_is_identical() {
    let folder = tempfile::tempdir().unwrap();
    let scenarios = folder.path().join("scenarios");
    write(&scenarios, "a.toml", SMALL);
    let (one, two) = (folder.path().join("one"), folder.path().join("two"));
    render(&scenarios, &one).assert().success();
    render(&scenarios, &two)
        .args(["--jobs", "1"])
        .assert()
        .success();
    diff(&one, &two, &[])
        .success()
        .stdout("changed 0, missing 0, added 0, within-tolerance 0, identical 3\n");
    // A heavier mass changes the animation and the summary.
    write(
        &scenarios,
        "a.toml",
        &SMALL.replace("mass = 1", "mass = 1.5"),
    );
    render(&scenarios, &two).assert().success();
    let report = folder.path().join("report");
    diff(&one, &two, &["--report", report.to_str().unwrap()])
        .code(1)
        .stdout(predicates::str::contains("changed          a/a.gif rms "));
    // armsim's GIFs redraw changed rectangles; the RMS reported is that of the whole frames
    // the image crate composes, at the frame where it is largest.
    let frames = |folder: &Path| -> Vec<image::RgbaImage> {
        use image::AnimationDecoder;
        let file = std::fs::File::open(folder.join("a/a.gif")).unwrap();
        image::codecs::gif::GifDecoder::new(std::io::BufReader::new(file))
            .unwrap()
            .into_frames()
            .map(|f| f.unwrap().into_buffer())
            .collect()
    };
    let whole: Vec<f64> = frames(&one)
        .iter()
        .zip(&frames(&two))
        .map(|(a, b)| {
            let mut sum = 0.0;
            for (p, q) in a.pixels().zip(b.pixels()) {
                for c in 0..3 {
                    sum += (f64::from(p[c]) - f64::from(q[c])).powi(2);
                }
            }
            (sum / f64::from(a.width() * a.height() * 3)).sqrt()
        })
        .collect();
    let (frame, rms) =
        whole.iter().enumerate().fold(
            (0, -1.0),
            |best, (i, &r)| if r > best.1 { (i, r) } else { best },
        );
    assert!(rms > 2.0, "{whole:?}");
    let entries = read_json(&report.join("report.json"));
    let gif = common::by_path(&entries, "a/a.gif");
    assert!(
        (gif["rms"].as_f64().unwrap() - rms).abs() < 1e-9,
        "{gif} vs {rms}"
    );
    assert_eq!(gif["frame"], frame);
}

#[test]
fn diff_of_bad_input_is_one_line_per_problem_exit_2_and_writes_nothing() {
    let root = tempfile::tempdir().unwrap();
    let base = picture(200);
    let good = folder_of(root.path(), "good", &[("s/a.png", png(&base))]);
    let empty = root.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let report = root.path().join("report");
    let assert = diff(&empty, &good, &["--report", report.to_str().unwrap()]).code(2);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains(&format!("{}: no manifest.json", empty.display())),
        "{stderr}"
    );
    assert!(!report.exists());
    // A listed file that is not there, and one that is not the PNG it claims to be.
    let broken = folder_of(
        root.path(),
        "broken",
        &[("s/a.png", b"not a png".to_vec()), ("s/b.png", png(&base))],
    );
    std::fs::remove_file(broken.join("s/b.png")).unwrap();
    let with_b = folder_of(
        root.path(),
        "with_b",
        &[("s/a.png", png(&base)), ("s/b.png", png(&base))],
    );
    let assert = diff(&with_b, &broken, &["--report", report.to_str().unwrap()]).code(2);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(stderr.lines().count(), 2, "{stderr}");
    assert!(
        stderr.contains(&format!(
            "{}: not a readable PNG",
            broken.join("s/a.png").display()
        )),
        "{stderr}"
    );
    assert!(
        stderr.contains(&format!(
            "{}: cannot read",
            broken.join("s/b.png").display()
        )),
        "{stderr}"
    );
    assert!(!report.exists());
    write_bytes(&good.join("manifest-1-of-2.json"), b"{not json");
    let assert = diff(&good, &good, &[]).code(2);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(
        stderr.contains(
            "manifest-1-of-2.json: not an armsim manifest: not valid JSON at line 1, column 2"
        ),
        "{stderr}"
    );
    // The same folder on both sides: each problem once.
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    diff(&with_b, &with_b, &["--tolerance", "-1"]).code(2);
}

#[test]
fn ci_runs_the_readme_s_two_commands_as_written() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let ci = std::fs::read_to_string(root.join(".ci/run")).unwrap();
    let block: Vec<&str> = readme
        .split("## Two commands")
        .nth(1)
        .expect("a \"Two commands\" section")
        .lines()
        .skip_while(|l| l.trim().is_empty())
        .take_while(|l| l.starts_with("    "))
        .map(str::trim)
        .collect();
    assert_eq!(block.len(), 2, "{block:?}");
    assert!(block[1].starts_with("cargo test"), "{block:?}");
    for command in block {
        assert!(
            ci.lines().any(|l| l.trim() == command),
            ".ci/run does not run the README's `{command}`"
        );
    }
}
