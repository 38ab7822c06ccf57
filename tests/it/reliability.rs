//! Bad input, faults while running, and batches: armsim never panics, never leaves a broken
//! artifact, and always says in one line what is wrong.

use crate::common;

use common::{armsim, render};

use std::path::{Path, PathBuf};
use std::time::Duration;

use predicates::prelude::*;

fn bad_folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("bad")
}

/// `render FILE --out OUT` must exit 2 with one line naming the file and `expected`, and
/// leave OUT uncreated; `check FILE` must print the same line.
fn assert_rejected(file: &Path, expected: &str) {
    let out = tempfile::tempdir().unwrap();
    let target = out.path().join("out");
    let assert = render(file, &target).assert().code(2);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{}: {stderr}", file.display());
    let wanted = format!("armsim: {}: {expected}", file.display());
    assert!(
        lines[0].starts_with(&wanted),
        "{}\n got  {}\n want {wanted}",
        file.display(),
        lines[0]
    );
    assert!(
        !target.exists(),
        "{}: something was written",
        file.display()
    );
    let check = armsim().arg("check").arg(file).assert().code(2);
    let stdout = String::from_utf8(check.get_output().stdout.clone()).unwrap();
    assert_eq!(
        stdout.trim_end(),
        lines[0].trim_start_matches("armsim: "),
        "{}",
        file.display()
    );
}

#[test]
fn every_broken_scenario_is_refused_in_one_line() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(bad_folder())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 40, "the corpus has {} files", files.len());
    for file in files {
        let text = std::fs::read(&file).unwrap();
        let expected = match std::str::from_utf8(&text)
            .ok()
            .and_then(|t| t.lines().next())
        {
            Some(first) if first.starts_with("# expect: ") => {
                first["# expect: ".len()..].to_string()
            }
            _ => "is not UTF-8 text".to_string(),
        };
        assert_rejected(&file, &expected);
    }
}

#[test]
fn a_huge_file_is_refused_without_reading_it() {
    let folder = tempfile::tempdir().unwrap();
    let file = folder.path().join("huge.toml");
    let handle = std::fs::File::create(&file).unwrap();
    handle.set_len(100 * 1024 * 1024).unwrap();
    assert_rejected(
        &file,
        "is 104857600 bytes, more than the 10485760 a scenario file may have",
    );
}

fn write_scenario(folder: &Path, name: &str, text: &str) -> PathBuf {
    let path = folder.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn stiff_friction_stops_at_max_steps_with_the_time_reached() {
    let folder = tempfile::tempdir().unwrap();
    let file = write_scenario(
        folder.path(),
        "stiff.toml",
        "duration = 20\n[solver]\nmax_steps = 20000\n[[joints]]\nlength = 1\nmass = 0.001\nfriction = 1e9\nvelocity = 1\n",
    );
    armsim().arg("simulate").arg(&file).assert().code(1).stderr(
        predicate::str::contains("integration failed: gave up at t = ")
            .and(predicate::str::contains("after 20000 steps")),
    );
}

#[test]
fn timeout_stops_a_run_cleanly() {
    let folder = tempfile::tempdir().unwrap();
    let file = write_scenario(
        folder.path(),
        "stiff.toml",
        "duration = 20\n[[joints]]\nlength = 1\nmass = 0.001\nfriction = 1e9\nvelocity = 1\n[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [64, 64]\n",
    );
    armsim()
        .args(["simulate", "--timeout", "0.3"])
        .arg(&file)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "stiff.toml: timed out after 0.3 s (--timeout) simulating (at t = ",
        ));
    let out = folder.path().join("out");
    armsim()
        .arg("render")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .args(["--quiet", "--timeout", "0.3"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "stiff.toml: timed out after 0.3 s (--timeout) rendering a.gif (frame ",
        ));
    assert!(!out.join("stiff").join("a.gif").exists());
    let leftovers: Vec<_> = std::fs::read_dir(out.join("stiff")).unwrap().collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn an_unusable_output_folder_is_a_failure_naming_the_path() {
    let folder = tempfile::tempdir().unwrap();
    let file = write_scenario(
        folder.path(),
        "ok.toml",
        "duration = 0.2\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\n[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [64, 64]\n",
    );
    // A regular file where the output folder should be.
    let blocker = write_scenario(folder.path(), "blocker", "");
    render(&file, &blocker)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(format!(
            "cannot write {}",
            blocker.display()
        )));
}

#[test]
fn a_full_disk_is_a_failure_and_leaves_no_partial_file() {
    // A 64 KiB tmpfs; where this sandbox may not mount one, there is nothing to test.
    let mount = tempfile::tempdir().unwrap();
    let mounted = std::process::Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs"])
        .arg(mount.path())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("skipped: cannot mount a tmpfs here");
        return;
    }
    let folder = tempfile::tempdir().unwrap();
    let file = write_scenario(
        folder.path(),
        "big.toml",
        "duration = 5\n[[joints]]\nlength = 1\nmass = 1\ntorque = 10\n[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\ntrail = true\n",
    );
    let out = mount.path().join("out");
    let result = render(&file, &out).assert();
    let _ = std::process::Command::new("umount")
        .arg(mount.path())
        .status();
    result.code(1).stderr(
        predicate::str::contains("cannot write").and(predicate::str::contains("No space left")),
    );
}

#[test]
fn a_killed_render_leaves_no_truncated_file_and_a_rerun_gives_the_same_bytes() {
    let folder = tempfile::tempdir().unwrap();
    let file = write_scenario(
        folder.path(),
        "long.toml",
        "duration = 60\n[[joints]]\nlength = 1\nmass = 1\ntorque = 10\n[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\ntrail = true\n",
    );
    let out = folder.path().join("out");
    let binary = assert_cmd::cargo::cargo_bin("armsim");
    let mut child = std::process::Command::new(&binary)
        .arg("render")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(300));
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let gif = out.join("long").join("a.gif");
    if gif.exists() {
        // Only complete files ever carry their final name.
        image::open(&gif).expect("a file under its final name decodes");
    }
    render(&file, &out).assert().success();
    let clean = folder.path().join("clean");
    render(&file, &clean).assert().success();
    assert!(
        std::fs::read(&gif).unwrap() == std::fs::read(clean.join("long").join("a.gif")).unwrap()
    );
    let names: Vec<String> = std::fs::read_dir(out.join("long"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    let mut names = names;
    names.sort();
    assert_eq!(
        names,
        ["a.gif", "scenario.toml", "summary.json"],
        "the rerun cleared what the killed run left"
    );
}

#[test]
fn a_batch_of_200_with_5_broken_renders_195() {
    let folder = tempfile::tempdir().unwrap();
    let good = "duration = 0.2\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = 3\n[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [64, 64]\n";
    // Finite at t = 0, singular at t = 0.05 s: a failure while running.
    let broken = good.replace("torque = 3", "torque = \"1/(0.05 - t)\"");
    for i in 0..200 {
        let text = if i % 40 == 7 { &broken } else { good };
        write_scenario(folder.path(), &format!("s{i:03}.toml"), text);
    }
    let out = folder.path().join("out");
    let assert = render(folder.path(), &out).assert().code(1);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(stderr.lines().count(), 5, "{stderr}");
    assert!(
        stderr.lines().all(|l| l.contains("integration failed")),
        "{stderr}"
    );
    let manifest: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let images = manifest.iter().filter(|e| e["kind"] == "animation").count();
    let summaries = manifest.iter().filter(|e| e["kind"] == "summary").count();
    let inputs = manifest.iter().filter(|e| e["kind"] == "scenario").count();
    assert_eq!(
        (images, summaries, inputs, manifest.len()),
        (195, 195, 195, 585)
    );
}

#[test]
fn a_hundred_joint_arm_runs_a_minute() {
    for model in ["paper", "rigid"] {
        let mut text = format!("model = \"{model}\"\nduration = 60\nfps = 10\n");
        for i in 0..100 {
            let friction = if model == "paper" {
                "friction = 0.5"
            } else {
                "damping = 0.5"
            };
            text.push_str(&format!(
                "[[joints]]\nlength = 0.1\nmass = 0.1\n{friction}\ntorque = {}\nangle = {}\n",
                (i % 3) as f64 * 0.01,
                0.01 * i as f64
            ));
        }
        let folder = tempfile::tempdir().unwrap();
        let file = write_scenario(folder.path(), "hundred.toml", &text);
        let output = armsim().arg("simulate").arg(&file).output().unwrap();
        assert!(
            output.status.success(),
            "{model}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let summary: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        assert_eq!(summary["frames"], 601);
        for joint in summary["joints"].as_array().unwrap() {
            assert!(joint["final_angle"].as_f64().unwrap().is_finite());
        }
    }
}
