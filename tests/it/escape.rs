//! Nothing outside the output folder is written, deleted or read, and the manifest always
//! tells the truth about the folder: scenario stems that are not plain names, symbolic
//! links planted inside output and report folders, files `diff` must not read (links,
//! FIFOs, devices, pictures declaring huge sizes), and renders that fail part way; text
//! is escaped for the format it goes into.
#![cfg(unix)]

use crate::common;

use common::{armsim, render};

use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// A quick valid scenario: one 64 × 64 PNG frame (and the summary every render writes).
fn tiny(torque: f64, file: &str) -> String {
    format!(
        "duration = 0.2\nfps = 10\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\n\
         torque = {torque}\n[[outputs]]\nkind = \"frame\"\nfile = \"{file}\"\nt = 0.1\n\
         size = [64, 64]\n"
    )
}

fn write(path: &Path, text: &[u8]) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

/// Every file and folder below `folder`, relative, sorted (links not followed).
fn listing(folder: &Path) -> Vec<String> {
    let mut found = Vec::new();
    let mut stack = vec![folder.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let entry = entry.unwrap();
            let path = entry.path();
            found.push(
                path.strip_prefix(folder)
                    .unwrap()
                    .to_string_lossy()
                    .into_owned(),
            );
            if entry.file_type().unwrap().is_dir() {
                stack.push(path);
            }
        }
    }
    found.sort();
    found
}

fn stderr_text(assert: &assert_cmd::assert::Assert) -> String {
    String::from_utf8(assert.get_output().stderr.clone()).unwrap()
}

fn manifest_paths(out: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    let entries: Vec<serde_json::Value> = serde_json::from_str(&text).unwrap();
    entries
        .iter()
        .map(|e| e["path"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn stems_that_are_not_plain_names_are_refused_and_nothing_is_written() {
    for name in [
        "...toml",
        "..toml",
        ".hidden.toml",
        "manifest.json.toml",
        "manifest-1-of-2.json.toml",
        "index.html.toml",
        "a\\b.toml",
        "a\nb.toml",
    ] {
        let root = tempfile::tempdir().unwrap();
        let scenarios = root.path().join("in");
        let file = scenarios.join(name);
        write(&file, tiny(1.0, "f.png").as_bytes());
        let out = root.path().join("parent").join("out");
        std::fs::create_dir(root.path().join("parent")).unwrap();
        let before = listing(root.path());
        let assert = render(&file, &out).assert().code(2);
        let stderr = stderr_text(&assert);
        assert_eq!(stderr.lines().count(), 1, "{name:?}: {stderr}");
        assert!(
            stderr.starts_with(&format!(
                "armsim: {}: cannot name its output folder",
                armsim::message::one_line(&file.display().to_string())
            )),
            "{name:?}: {stderr}"
        );
        assert_eq!(
            listing(root.path()),
            before,
            "{name:?}: something was written"
        );
        let check = armsim().arg("check").arg(&file).assert().code(2);
        let stdout = String::from_utf8(check.get_output().stdout.clone()).unwrap();
        assert_eq!(
            stdout.trim_end(),
            stderr.trim_end().trim_start_matches("armsim: ")
        );
    }
}

#[test]
fn a_file_field_the_manifest_would_refuse_is_refused_by_check() {
    let root = tempfile::tempdir().unwrap();
    for (file, why) in [
        ("..\\\\x.png", "has a backslash"),
        ("sub\\\\x.png", "has a backslash"),
        ("a\\nb.png", "has a control character"),
    ] {
        let scenario = root.path().join("s.toml");
        write(&scenario, tiny(1.0, file).as_bytes());
        let check = armsim().arg("check").arg(&scenario).assert().code(2);
        let stdout = String::from_utf8(check.get_output().stdout.clone()).unwrap();
        assert!(
            stdout.contains("outputs[0].file: must be a relative path inside the output folder")
                && stdout.contains(why),
            "{file}: {stdout}"
        );
        let out = root.path().join("out");
        render(&scenario, &out).assert().code(2);
        assert!(!out.exists());
    }
}

/// Renders `tiny(1.0)` as `a.toml` into `root/out` and returns (scenario, out).
fn rendered(root: &Path, file: &str) -> (PathBuf, PathBuf) {
    let scenario = root.join("a.toml");
    write(&scenario, tiny(1.0, file).as_bytes());
    let out = root.join("out");
    render(&scenario, &out).assert().success();
    (scenario, out)
}

#[test]
fn a_link_planted_as_an_output_is_replaced_and_its_target_left_alone() {
    let root = tempfile::tempdir().unwrap();
    let (scenario, out) = rendered(root.path(), "f.png");
    let outside = root.path().join("precious.png");
    write(&outside, b"precious");
    for name in ["f.png", "summary.json"] {
        std::fs::remove_file(out.join("a").join(name)).unwrap();
        symlink(&outside, out.join("a").join(name)).unwrap();
    }
    std::fs::remove_file(out.join("index.html")).unwrap();
    symlink(&outside, out.join("index.html")).unwrap();
    render(&scenario, &out).assert().success();
    assert_eq!(std::fs::read(&outside).unwrap(), b"precious");
    for name in ["a/f.png", "a/summary.json", "index.html"] {
        let meta = std::fs::symlink_metadata(out.join(name)).unwrap();
        assert!(meta.is_file(), "{name} is still a link");
    }
}

#[test]
fn a_linked_scenario_folder_or_subfolder_is_refused_and_nothing_outside_changes() {
    for (file, linked) in [("f.png", "a"), ("sub/f.png", "a/sub")] {
        let root = tempfile::tempdir().unwrap();
        let (scenario, out) = rendered(root.path(), file);
        let outside = root.path().join("outside");
        write(&outside.join("keep.txt"), b"keep");
        std::fs::remove_dir_all(out.join(linked)).unwrap();
        symlink(&outside, out.join(linked)).unwrap();
        write(&scenario, tiny(2.0, file).as_bytes());
        let assert = render(&scenario, &out).assert().code(1);
        let stderr = stderr_text(&assert);
        assert!(
            stderr.contains(&format!(
                "{} is a symbolic link",
                out.join(linked).display()
            )),
            "{stderr}"
        );
        assert_eq!(listing(&outside), ["keep.txt"], "{linked}");
    }
}

#[test]
fn stale_files_under_a_linked_folder_are_not_deleted() {
    let root = tempfile::tempdir().unwrap();
    let (scenario, out) = rendered(root.path(), "x/f.png");
    // The next render writes y/f.png, so x/f.png is stale; x now links outside.
    let outside = root.path().join("outside");
    write(&outside.join("f.png"), b"precious");
    std::fs::remove_dir_all(out.join("a/x")).unwrap();
    symlink(&outside, out.join("a/x")).unwrap();
    write(&scenario, tiny(1.0, "y/f.png").as_bytes());
    let assert = render(&scenario, &out).assert().code(1);
    assert!(
        stderr_text(&assert).contains("is a symbolic link"),
        "{}",
        stderr_text(&assert)
    );
    assert_eq!(std::fs::read(outside.join("f.png")).unwrap(), b"precious");
    // The manifest already lists what is there now, not the stale file.
    assert_eq!(
        manifest_paths(&out),
        ["a/y/f.png", "a/summary.json", "a/scenario.toml"]
    );
    render(&scenario, &out).assert().success();
}

/// An output folder made by hand: `files` written and listed in its manifest.
fn folder_of(root: &Path, name: &str, files: &[(&str, &[u8])]) -> PathBuf {
    let folder = root.join(name);
    let mut manifest = Vec::new();
    for (path, bytes) in files {
        write(&folder.join(path), bytes);
        manifest.push(serde_json::json!({
            "scenario": "s.toml", "kind": "frame", "path": path, "bytes": bytes.len(),
            "width": 0, "height": 0, "sha256": "-"
        }));
    }
    write(
        &folder.join("manifest.json"),
        serde_json::to_string(&manifest).unwrap().as_bytes(),
    );
    folder
}

fn png(shade: u8, side: u32) -> Vec<u8> {
    let image = image::RgbaImage::from_pixel(side, side, image::Rgba([shade, 0, 0, 255]));
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .unwrap();
    bytes
}

fn diff(baseline: &Path, new: &Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    armsim()
        .arg("diff")
        .arg(baseline)
        .arg(new)
        .args(extra)
        .timeout(Duration::from_secs(20))
        .assert()
}

#[test]
fn diff_reads_no_link_fifo_device_or_folder_in_place_of_a_listed_file() {
    let root = tempfile::tempdir().unwrap();
    let baseline = folder_of(root.path(), "baseline", &[("s/a.png", &png(10, 8))]);
    let outside = root.path().join("outside.png");
    write(&outside, &png(200, 8));
    let fifo = root.path().join("fifo");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    for (what, target) in [
        ("a link to a PNG outside", outside.as_path()),
        ("a link to /dev/zero", Path::new("/dev/zero")),
        ("a link to a FIFO", fifo.as_path()),
    ] {
        let new = folder_of(root.path(), "new", &[("s/a.png", b"placeholder")]);
        std::fs::remove_file(new.join("s/a.png")).unwrap();
        symlink(target, new.join("s/a.png")).unwrap();
        let report = root.path().join("report");
        let assert = diff(&baseline, &new, &["--report", report.to_str().unwrap()]).code(2);
        let stderr = stderr_text(&assert);
        assert!(
            stderr.contains(&format!("{}: cannot read", new.join("s/a.png").display()))
                && stderr.contains("is a symbolic link"),
            "{what}: {stderr}"
        );
        assert!(!report.exists(), "{what}: a report was written");
        std::fs::remove_dir_all(&new).unwrap();
    }
    // A FIFO itself listed: refused at once, not waited on.
    let new = folder_of(root.path(), "new", &[("s/a.png", b"placeholder")]);
    std::fs::remove_file(new.join("s/a.png")).unwrap();
    std::fs::rename(&fifo, new.join("s/a.png")).unwrap();
    let stderr_fifo = stderr_text(&diff(&baseline, &new, &[]).code(2));
    assert!(
        stderr_fifo.contains("is not a regular file"),
        "{stderr_fifo}"
    );
    // A file longer than the 1 GiB cap (sparse: nothing is stored), refused unread.
    std::fs::remove_file(new.join("s/a.png")).unwrap();
    let long = std::fs::File::create(new.join("s/a.png")).unwrap();
    long.set_len((1 << 30) + 1).unwrap();
    let stderr_long = stderr_text(&diff(&baseline, &new, &[]).code(2));
    assert!(
        stderr_long.contains("is more than 1024 MiB"),
        "{stderr_long}"
    );
    // A linked scenario folder.
    std::fs::remove_dir_all(&new).unwrap();
    let new = folder_of(root.path(), "new", &[]);
    let elsewhere = root.path().join("elsewhere");
    write(&elsewhere.join("a.png"), &png(200, 8));
    symlink(&elsewhere, new.join("s")).unwrap();
    write(
        &new.join("manifest.json"),
        br#"[{"scenario":"s.toml","kind":"frame","path":"s/a.png","bytes":1,"width":0,"height":0,"sha256":"-"}]"#,
    );
    let stderr_linked = stderr_text(&diff(&baseline, &new, &[]).code(2));
    assert!(
        stderr_linked.contains(&format!("{} is a symbolic link", new.join("s").display())),
        "{stderr_linked}"
    );
}

#[test]
fn a_report_writes_nothing_through_a_link_in_the_report_folder() {
    let root = tempfile::tempdir().unwrap();
    let baseline = folder_of(root.path(), "baseline", &[("s/a.png", &png(10, 8))]);
    let new = folder_of(root.path(), "new", &[("s/a.png", &png(200, 8))]);
    let report = root.path().join("report");
    std::fs::create_dir_all(report.join("images")).unwrap();
    let outside = root.path().join("outside");
    std::fs::create_dir(&outside).unwrap();
    symlink(&outside, report.join("images/s")).unwrap();
    let assert = diff(&baseline, &new, &["--report", report.to_str().unwrap()]).code(1);
    assert!(
        stderr_text(&assert).contains("is a symbolic link"),
        "{}",
        stderr_text(&assert)
    );
    assert!(listing(&outside).is_empty(), "{:?}", listing(&outside));
}

#[test]
fn report_and_markdown_refuse_a_folders_own_manifest_and_gallery() {
    let root = tempfile::tempdir().unwrap();
    let (scenario, out) = rendered(root.path(), "f.png");
    let other = folder_of(root.path(), "other", &[("s/a.png", &png(10, 8))]);
    let manifest = std::fs::read(out.join("manifest.json")).unwrap();
    let gallery = std::fs::read(out.join("index.html")).unwrap();
    let assert = diff(&out, &other, &["--report", out.to_str().unwrap()]).code(2);
    assert!(
        stderr_text(&assert).contains("is an output folder"),
        "{}",
        stderr_text(&assert)
    );
    for file in ["manifest.json", "index.html"] {
        let target = out.join(file);
        let target = target.to_str().unwrap();
        let assert = diff(&out, &other, &["--markdown", target]).code(2);
        assert!(
            stderr_text(&assert).contains("--markdown would corrupt it"),
            "{}",
            stderr_text(&assert)
        );
        armsim()
            .args(["gallery", out.to_str().unwrap(), "--markdown", target])
            .assert()
            .code(2);
        render(&scenario, &out)
            .args(["--markdown", target])
            .assert()
            .code(2);
    }
    // A folder that does not exist yet is the render's own all the same.
    let fresh = root.path().join("fresh");
    render(&scenario, &fresh)
        .arg("--markdown")
        .arg(fresh.join("manifest.json"))
        .assert()
        .code(2);
    assert!(!fresh.exists());
    assert_eq!(std::fs::read(out.join("manifest.json")).unwrap(), manifest);
    assert_eq!(std::fs::read(out.join("index.html")).unwrap(), gallery);
}

/// A GIF whose logical screen is `width` × `height` px, with one 1 × 1 frame.
fn declared_gif(width: u16, height: u16) -> Vec<u8> {
    let mut bytes = b"GIF89a".to_vec();
    bytes.extend_from_slice(&width.to_le_bytes());
    bytes.extend_from_slice(&height.to_le_bytes());
    bytes.extend_from_slice(&[0x80, 0, 0, 0, 0, 0, 255, 255, 255]);
    bytes.extend_from_slice(&[0x2c, 0, 0, 0, 0, 1, 0, 1, 0, 0]);
    bytes.extend_from_slice(&[2, 2, 0x4c, 0x01, 0, 0x3b]);
    bytes
}

#[test]
fn diff_refuses_pictures_declaring_more_than_render_writes_before_allocating() {
    let root = tempfile::tempdir().unwrap();
    let baseline = folder_of(root.path(), "baseline", &[("s/a.gif", &declared_gif(2, 2))]);
    let huge = declared_gif(65535, 65535);
    assert!(huge.len() < 120);
    let new = folder_of(root.path(), "new", &[("s/a.gif", &huge)]);
    let assert = diff(&baseline, &new, &[]).code(2);
    let stderr = stderr_text(&assert);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("declares 65535×65535 px, more than the 16384 px a side"),
        "{stderr}"
    );
    // A PNG header declaring 16385 px a side (its pixels never read).
    let mut png_bytes = png(1, 1);
    png_bytes[16..20].copy_from_slice(&16385u32.to_be_bytes());
    let new = folder_of(root.path(), "new2", &[("s/a.png", &png_bytes)]);
    let baseline = folder_of(root.path(), "baseline2", &[("s/a.png", &png(2, 1))]);
    let stderr = stderr_text(&diff(&baseline, &new, &[]).code(2));
    assert!(stderr.contains("PNG"), "{stderr}");
}

/// Figures (debug build, 2 cores): each `render` of a 16 384² px frame (4096 px × scale
/// 4) takes 5.9 s and 1.8 GB; their `diff`, decoding 1 GiB a side, 4.8 s and 2.9 GB, exit 1
/// (changed, RMS 5.5). Before, `diff` refused it ("Memory limit exceeded"). Run with
/// `cargo test --test it escape:: -- --ignored`.
#[test]
#[ignore = "decodes two 16384² pictures: about 3 GB of memory"]
fn diff_accepts_the_largest_png_render_writes() {
    let root = tempfile::tempdir().unwrap();
    let big = |torque: f64| {
        tiny(torque, "f.png").replace("size = [64, 64]", "size = [4096, 4096]\nscale = 4")
    };
    let scenario = root.path().join("a.toml");
    write(&scenario, big(1.0).as_bytes());
    let (a, b) = (root.path().join("a"), root.path().join("b"));
    render(&scenario, &a).assert().success();
    write(&scenario, big(5.0).as_bytes());
    render(&scenario, &b).assert().success();
    let assert = armsim().arg("diff").arg(&a).arg(&b).assert();
    let code = assert.get_output().status.code();
    assert!(
        code == Some(0) || code == Some(1),
        "{}",
        stderr_text(&assert)
    );
    let stdout = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    assert!(stdout.contains("a/f.png"), "{stdout}");
}

#[test]
fn a_failed_render_keeps_the_entries_of_files_still_on_disk() {
    let root = tempfile::tempdir().unwrap();
    let (scenario, out) = rendered(root.path(), "f.png");
    let before = manifest_paths(&out);
    assert_eq!(before, ["a/f.png", "a/summary.json", "a/scenario.toml"]);
    // The next render's f.png is refused by the file system (RLIMIT_FSIZE: 1 KiB, as a disk
    // that is full), so the render fails; the old f.png and summary.json are intact. At
    // 200×200 the picture is well over 1 KiB (at 64×64 it is about 1 KiB).
    let larger = tiny(3.0, "f.png").replace("size = [64, 64]", "size = [200, 200]");
    write(&scenario, larger.as_bytes());
    let binary = assert_cmd::cargo::cargo_bin("armsim");
    let output = std::process::Command::new("bash")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 1; exec \"$0\" render \"$1\" --out \"$2\" --quiet")
        .arg(&binary)
        .arg(&scenario)
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    // Both failures are told: the picture's, and the gallery's after it.
    for failed in ["a/f.png", "index.html"] {
        assert!(
            stderr.contains(&format!("cannot write {}", out.join(failed).display())),
            "{failed}: {stderr}"
        );
    }
    assert_eq!(
        manifest_paths(&out),
        before,
        "the manifest forgot files on disk"
    );
    // Every file listed is there as listed.
    armsim().arg("diff").arg(&out).arg(&out).assert().success();
    // A summary that cannot be written is reported, and the render fails.
    std::fs::remove_file(out.join("a/summary.json")).unwrap();
    std::fs::create_dir(out.join("a/summary.json")).unwrap();
    let assert = render(&scenario, &out).assert().code(1);
    assert!(
        stderr_text(&assert).contains(&format!(
            "cannot write {}",
            out.join("a/summary.json").display()
        )),
        "{}",
        stderr_text(&assert)
    );
    // The new f.png was written, so the old entry is gone; no entry names a missing file.
    // The first render's scenario.toml was not rewritten (the render stopped before it), so
    // its entry stays, as on disk.
    assert_eq!(manifest_paths(&out), ["a/scenario.toml"]);
}

#[test]
fn a_lock_wait_ends_at_the_timeout() {
    let root = tempfile::tempdir().unwrap();
    let (scenario, out) = rendered(root.path(), "f.png");
    // Another render holds the scenario folder's lock.
    let held = std::fs::OpenOptions::new()
        .write(true)
        .open(out.join(".armsim-locks/a.lock"))
        .unwrap();
    held.lock().unwrap();
    let started = std::time::Instant::now();
    let assert = render(&scenario, &out)
        .args(["--timeout", "1"])
        .timeout(Duration::from_secs(20))
        .assert()
        .code(1);
    let waited = started.elapsed();
    assert!(waited < Duration::from_secs(5), "{waited:?}");
    assert!(
        stderr_text(&assert).contains(&format!(
            "timed out after 1 s waiting for the lock on {} held by another render",
            out.join("a").display()
        )),
        "{}",
        stderr_text(&assert)
    );
    drop(held);
}

#[test]
fn diff_waits_while_a_render_rewrites_the_folder() {
    let root = tempfile::tempdir().unwrap();
    let (_, out) = rendered(root.path(), "f.png");
    // A render holds the folder's lock while it rewrites the manifests and deletes files.
    let held = std::fs::OpenOptions::new()
        .write(true)
        .open(out.join(".armsim-locks/.manifest"))
        .unwrap();
    held.lock().unwrap();
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("armsim"))
        .arg("diff")
        .arg(&out)
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(700));
    assert!(
        child.try_wait().unwrap().is_none(),
        "diff read the folder while it was being rewritten"
    );
    drop(held);
    let started = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "diff did not finish"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(status.success());
}

#[test]
fn a_control_character_in_a_title_leaves_the_svg_well_formed() {
    let root = tempfile::tempdir().unwrap();
    let scenario = root.path().join("x.toml");
    // A TOML basic string may hold any control character as an escape.
    let text =
        tiny(0.0, "a.svg").replacen("duration", "title = \"a\\u0001b \\u001F <c>\"\nduration", 1);
    write(&scenario, text.as_bytes());
    render(&scenario, &root.path().join("out"))
        .assert()
        .success();
    let svg = std::fs::read_to_string(root.path().join("out/x/a.svg")).unwrap();
    let document = roxmltree::Document::parse(&svg).expect("the SVG is well-formed XML");
    let title = document
        .descendants()
        .find(|n| n.has_tag_name("title"))
        .and_then(|n| n.text());
    assert_eq!(title, Some("a\u{fffd}b \u{fffd} <c>"));
}

#[test]
fn report_ids_are_one_per_artifact() {
    // Issue 29 item 10: `a-b.png`, `a/b.png` and `a b.png` got one id and one radio group,
    // so one section's buttons switched another's pictures.
    let dir = tempfile::tempdir().unwrap();
    let names = ["a-b.png", "a/b.png", "a b.png"];
    for (side, torque) in [("old", 0.0), ("new", 3.0)] {
        let mut text = tiny(torque, names[0]);
        for name in &names[1..] {
            text.push_str(&format!(
                "[[outputs]]\nkind = \"frame\"\nfile = \"{name}\"\nt = 0.1\nsize = [64, 64]\n"
            ));
        }
        let scenario = dir.path().join(side).join("s.toml");
        write(&scenario, text.as_bytes());
        render(&scenario, &dir.path().join(format!("out_{side}")))
            .assert()
            .success();
    }
    let report = dir.path().join("report");
    armsim()
        .arg("diff")
        .arg(dir.path().join("out_old"))
        .arg(dir.path().join("out_new"))
        .arg("--report")
        .arg(&report)
        .assert()
        .code(1);
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    let ids: Vec<&str> = html
        .split("<section id=\"")
        .skip(1)
        .map(|rest| &rest[..rest.find('"').unwrap()])
        .collect();
    let pictures: Vec<&str> = ids
        .iter()
        .copied()
        .filter(|id| id.ends_with(".png"))
        .collect();
    assert_eq!(pictures.len(), 3, "{ids:?}");
    let distinct: std::collections::HashSet<&&str> = ids.iter().collect();
    assert_eq!(distinct.len(), ids.len(), "{ids:?}");
    assert!(ids.iter().all(|id| !id.contains(' ')), "{ids:?}");
}

#[test]
fn report_shows_svgs_as_images_and_never_links_them() {
    // Issue 29 item 12: the report copies listed SVGs as they are; opened through a link,
    // a planted script in one would run. Shown in an <img>, none does.
    let dir = tempfile::tempdir().unwrap();
    for (side, torque) in [("old", 0.0), ("new", 3.0)] {
        let scenario = dir.path().join(side).join("s.toml");
        write(&scenario, tiny(torque, "a.svg").as_bytes());
        render(&scenario, &dir.path().join(format!("out_{side}")))
            .assert()
            .success();
    }
    let report = dir.path().join("report");
    armsim()
        .arg("diff")
        .arg(dir.path().join("out_old"))
        .arg(dir.path().join("out_new"))
        .arg("--report")
        .arg(&report)
        .assert()
        .code(1);
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(
        html.contains("<img src=\"images/s/a.svg.baseline.svg\""),
        "{html}"
    );
    assert!(!html.contains(".svg\" title=\"full size\""), "{html}");
}

#[test]
fn a_report_is_not_written_over_a_file_or_inside_an_output_folder() {
    // Issue 29 item 12: --report on an existing file exited 1, and --report new/<scenario>
    // left pictures no manifest lists inside the output folder.
    let dir = tempfile::tempdir().unwrap();
    for (side, torque) in [("old", 0.0), ("new", 3.0)] {
        let scenario = dir.path().join(side).join("s.toml");
        write(&scenario, tiny(torque, "a.png").as_bytes());
        render(&scenario, &dir.path().join(format!("out_{side}")))
            .assert()
            .success();
    }
    let file = dir.path().join("a_file");
    write(&file, b"x");
    let inside = dir.path().join("out_new").join("s");
    let before = listing(&dir.path().join("out_new"));
    for (report, says) in [
        (&file, "is a file, not a folder"),
        (&inside, "is inside the output folder"),
    ] {
        let run = armsim()
            .arg("diff")
            .arg(dir.path().join("out_old"))
            .arg(dir.path().join("out_new"))
            .arg("--report")
            .arg(report)
            .assert()
            .code(2);
        let stderr = String::from_utf8_lossy(&run.get_output().stderr).into_owned();
        assert!(stderr.contains(says), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
    assert_eq!(listing(&dir.path().join("out_new")), before);
}
