//! A render killed (SIGKILL) at any instant leaves manifests that tell the truth: every
//! entry's file is on disk with the listed size and SHA-256. A second render of a changed
//! scenario replaces files the first one listed; it drops the scenario's entries before it
//! replaces any (and keeps what they listed aside, so that the next render still deletes
//! the stale ones), so a kill costs entries, never a wrong one (issue 29, item 2).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use sha2::{Digest, Sha256};

use crate::common::render;

/// Kill instants per scenario, spread over its second render's measured duration.
const INSTANTS: u32 = 12;

/// A one-joint arm driven by `torque` for `duration` s, with `outputs` after it.
fn arm(duration: f64, torque: f64, outputs: &str) -> String {
    format!(
        "duration = {duration}\nfps = 30\n\n[[joints]]\nlength = 1.0\nmass = 1.0\n\
         friction = 0.2\ntorque = {torque}\n\n{outputs}"
    )
}

/// A phase portrait, a strobe and a time series, `sets` times over, as `.ext` files.
fn stills(ext: &str, sets: usize) -> String {
    (0..sets)
        .map(|i| {
            format!(
                "[[outputs]]\nkind = \"phase\"\nfile = \"phase{i}.{ext}\"\nsize = [800, 600]\n\
                 omega = [-10.0, 60.0]\narrows = [32, 22]\ntrajectories = [\n\
                 {{ angle = 0.0, velocity = 0.0 }},\n{{ angle = 0.0, velocity = -3.0 }},\n]\n\n\
                 [[outputs]]\nkind = \"strobe\"\nfile = \"strobe{i}.{ext}\"\nsize = [800, 600]\n\
                 t = [0.0, 5.0]\nevery = 0.05\n\n\
                 [[outputs]]\nkind = \"timeseries\"\nfile = \"series{i}.{ext}\"\nsize = [800, 600]\n\n"
            )
        })
        .collect()
}

/// An MP4 animation, then PNG stills (written after it: the MP4 is replaced about halfway).
fn video() -> String {
    format!(
        "[[outputs]]\nkind = \"animation\"\nfile = \"arm.mp4\"\nsize = [640, 480]\n\n{}",
        stills("png", 4)
    )
}

/// Copies folder `from` to `to`, files and subfolders.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// The entries of every manifest of `out` (`manifest.json`, `manifest-K-of-N.json`).
fn manifest_entries(out: &Path) -> Vec<serde_json::Value> {
    let mut entries = Vec::new();
    for file in std::fs::read_dir(out).unwrap() {
        let name = file.unwrap().file_name().into_string().unwrap();
        if name == "manifest.json" || (name.starts_with("manifest-") && name.ends_with(".json")) {
            let text = std::fs::read_to_string(out.join(&name)).unwrap();
            let list: Vec<serde_json::Value> = serde_json::from_str(&text)
                .unwrap_or_else(|e| panic!("{name} is not a manifest ({e}): {text}"));
            entries.extend(list);
        }
    }
    entries
}

/// Every manifest entry of `out` whose file is missing or differs from it, said in a line;
/// and how many entries there are.
fn lies(out: &Path) -> (usize, Vec<String>) {
    let entries = manifest_entries(out);
    let wrong = entries
        .iter()
        .filter_map(|entry| {
            let path = entry["path"].as_str().unwrap();
            let listed = (
                entry["bytes"].as_u64().unwrap(),
                entry["sha256"].as_str().unwrap(),
            );
            match std::fs::read(out.join(path)) {
                Err(e) => Some(format!("{path}: listed, but {e}")),
                Ok(bytes) => {
                    let sha = format!("{:x}", Sha256::digest(&bytes));
                    (listed != (bytes.len() as u64, sha.as_str())).then(|| {
                        format!(
                            "{path}: listed as {} bytes {}…, on disk {} bytes {}…",
                            listed.0,
                            &listed.1[..12],
                            bytes.len(),
                            &sha[..12]
                        )
                    })
                }
            }
        })
        .collect();
    (entries.len(), wrong)
}

/// `armsim render --quiet --out OUT FILE`, started in `folder` (so manifests name `FILE` as
/// given), not waited for.
fn start(folder: &Path, file: &str, out: &Path) -> std::process::Child {
    Command::new(assert_cmd::cargo::cargo_bin("armsim"))
        .current_dir(folder)
        .args(["render", "--quiet", "--out"])
        .arg(out)
        .arg(file)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

/// Renders `first` as `<stem>.toml` into a folder, then `second` over copies of it, once
/// to the end (timed) and killed at [`INSTANTS`] instants of that time; the lies found
/// after each kill, and how many kills landed before the render ended.
fn kill_second_render(root: &Path, stem: &str, first: &str, second: &str) -> (u32, Vec<String>) {
    let folder = root.join(stem);
    std::fs::create_dir_all(&folder).unwrap();
    let file = format!("{stem}.toml");
    std::fs::write(folder.join(&file), first).unwrap();
    let pristine = folder.join("pristine");
    render(&folder.join(&file), &pristine)
        .current_dir(&folder)
        .assert()
        .success();
    std::fs::write(folder.join(&file), second).unwrap();
    let whole = folder.join("whole");
    copy_tree(&pristine, &whole);
    let started = Instant::now();
    let status = start(&folder, &file, &whole).wait().unwrap();
    let took = started.elapsed();
    assert!(status.success(), "{stem}: the second render failed");
    let (_, wrong) = lies(&whole);
    assert!(
        wrong.is_empty(),
        "{stem}: a complete render lies: {wrong:#?}"
    );
    // The second render replaced files the first listed, or it would prove nothing.
    let replaced = manifest_entries(&pristine)
        .iter()
        .filter(|old| {
            manifest_entries(&whole)
                .iter()
                .any(|new| new["path"] == old["path"] && new["sha256"] != old["sha256"])
        })
        .count();
    assert!(replaced > 0, "{stem}: the second render replaced nothing");

    let mut killed = 0;
    let mut all = Vec::new();
    for i in 0..INSTANTS {
        let at = took.mul_f64(f64::from(i + 1) / f64::from(INSTANTS + 1));
        let out = folder.join(format!("killed{i}"));
        copy_tree(&pristine, &out);
        let mut child = start(&folder, &file, &out);
        std::thread::sleep(at);
        if child.try_wait().unwrap().is_none() {
            killed += 1;
        }
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        let (entries, wrong) = lies(&out);
        eprintln!(
            "{stem}: killed at {:.0} ms of {:.0}: {entries} entries, {} wrong",
            at.as_secs_f64() * 1e3,
            took.as_secs_f64() * 1e3,
            wrong.len()
        );
        all.extend(
            wrong
                .into_iter()
                .map(|w| format!("{stem} at {at:.2?}: {w}")),
        );
    }
    (killed, all)
}

#[test]
fn a_render_killed_at_any_instant_leaves_no_manifest_entry_that_lies() {
    let root = tempfile::tempdir().unwrap();
    // Each rendered at a torque of 10 N·m, then at 6: every file changes.
    let mut scenarios = vec![
        ("paper", 10.0, stills("pdf", 6)),
        ("stills", 10.0, stills("png", 6)),
    ];
    if cfg!(feature = "mp4") {
        scenarios.insert(0, ("video", 8.0, video()));
    }
    let mut killed = 0;
    let mut wrong = Vec::new();
    for (stem, duration, outputs) in &scenarios {
        let (first, second) = (arm(*duration, 10.0, outputs), arm(*duration, 6.0, outputs));
        let (k, w) = kill_second_render(root.path(), stem, &first, &second);
        killed += k;
        wrong.extend(w);
    }
    let kills = INSTANTS as usize * scenarios.len();
    eprintln!(
        "{kills} kills ({killed} before the render ended): {} entries wrong",
        wrong.len()
    );
    assert!(
        killed as usize * 2 >= kills,
        "most kills should land while rendering: {killed} of {kills}"
    );
    assert!(
        wrong.is_empty(),
        "{} entries wrong: {wrong:#?}",
        wrong.len()
    );
}

/// A render killed after it dropped its entries leaves the previous render's files
/// unlisted; the next render still knows them, and deletes those it no longer writes.
#[test]
fn the_render_after_a_kill_still_deletes_the_stale_files() {
    let root = tempfile::tempdir().unwrap();
    let folder: PathBuf = root.path().to_path_buf();
    let gone = "[[outputs]]\nkind = \"frame\"\nfile = \"gone.png\"\nsize = [320, 240]\nt = 1.0\n";
    let (file, body) = if cfg!(feature = "mp4") {
        ("spin.toml", video())
    } else {
        ("spin.toml", stills("png", 6))
    };
    std::fs::write(folder.join(file), arm(20.0, 10.0, &format!("{body}{gone}"))).unwrap();
    let out = folder.join("out");
    render(&folder.join(file), &out)
        .current_dir(&folder)
        .assert()
        .success();
    assert!(out.join("spin/gone.png").exists());
    std::fs::write(folder.join(file), arm(20.0, 6.0, &body)).unwrap();
    let mut child = start(&folder, file, &out);
    std::thread::sleep(Duration::from_millis(400));
    let running = child.try_wait().unwrap().is_none();
    child.kill().unwrap();
    child.wait().unwrap();
    let (_, wrong) = lies(&out);
    assert!(wrong.is_empty(), "{wrong:#?}");
    if running {
        assert!(
            !manifest_entries(&out)
                .iter()
                .any(|e| e["path"] == "spin/gone.png"),
            "a render that is replacing files lists none of its folder's old ones"
        );
    }
    render(&folder.join(file), &out)
        .current_dir(&folder)
        .assert()
        .success();
    assert!(
        !out.join("spin/gone.png").exists(),
        "the output removed from the scenario is deleted"
    );
    let (entries, wrong) = lies(&out);
    assert!(wrong.is_empty() && entries > 0, "{wrong:#?}");
}
