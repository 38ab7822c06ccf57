//! Limits that hold: `--timeout` stops every kind of work soon after the limit with a line
//! that says what it stopped, and `--jobs` is capped. Wall-clock bounds here are generous
//! (the machine may be busy); the messages and exit codes are what is checked.

use crate::common;

use common::{armsim, render};

use std::path::Path;
use std::time::{Duration, Instant};

const PENDULUM: &str = "title = \"t\"\nduration = 20\nfps = 30\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\ntorque = 4\n";

/// Renders `text` (as `name`.toml) with `--timeout limit`; checks exit 1, one line on
/// stderr starting with the file, the limit and `doing`, and that nothing is left in the
/// scenario's folder; returns the line and how long it took.
fn timed_out(name: &str, text: &str, limit: &str, doing: &str) -> (String, Duration) {
    let folder = tempfile::tempdir().unwrap();
    let file = folder.path().join(format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();
    let out = folder.path().join("out");
    let started = Instant::now();
    let assert = render(&file, &out)
        .args(["--timeout", limit])
        .assert()
        .code(1);
    let took = started.elapsed();
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    let wanted = format!(
        "armsim: {}: timed out after {limit} s (--timeout) {doing}",
        file.display()
    );
    assert!(
        lines[0].starts_with(&wanted),
        "{}\nwanted {wanted}",
        lines[0]
    );
    assert_empty(&out.join(name));
    (lines[0].to_string(), took)
}

/// No file at all below `folder` (no output, no `.part` leftover).
fn assert_empty(folder: &Path) {
    let mut left = Vec::new();
    let mut folders = vec![folder.to_path_buf()];
    while let Some(dir) = folders.pop() {
        for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            if entry.path().is_dir() {
                folders.push(entry.path());
            } else {
                left.push(entry.path());
            }
        }
    }
    assert!(left.is_empty(), "left behind: {left:?}");
}

#[test]
fn a_proven_basin_map_stops_at_the_limit_and_says_how_far_it_got() {
    // 4 million proven cells: minutes of work on two cores; the old code ran on for them.
    let text = format!(
        "{PENDULUM}[[outputs]]\nkind = \"basins\"\nfile = \"b.png\"\nresolution = [2000, 2000]\nhorizon = 80\ndata = \"b.csv\"\n"
    );
    let (line, took) = timed_out("map", &text, "1", "computing the basin map b.png (");
    assert!(line.ends_with(" of 4000000 cells done)"), "{line}");
    assert!(took < Duration::from_secs(20), "took {took:?}");
}

#[test]
fn a_judged_basin_map_names_the_map_not_a_simulated_time() {
    // Two joints: every cell runs to the horizon.
    let text = "duration = 20\nfps = 30\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\ntorque = 4\n\
        [[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\n\
        [[outputs]]\nkind = \"basins\"\nfile = \"b.png\"\nresolution = [700, 700]\nhorizon = 60\n";
    let (line, took) = timed_out("judged", text, "0.5", "computing the basin map b.png (");
    assert!(!line.contains("stopped at t ="), "{line}");
    assert!(took < Duration::from_secs(20), "took {took:?}");
}

#[test]
fn refining_a_basin_map_to_its_pixels_stops_at_the_limit() {
    // A 4 × 4 grid is quick; the 4096 × 3000 pixels' lattice of a judged arm (each start
    // run to the horizon) is not.
    let text = "duration = 20\nfps = 30\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\ntorque = 4\n\
        [[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\n\
        [[outputs]]\nkind = \"basins\"\nfile = \"b.png\"\nsize = [4096, 3000]\nresolution = [4, 4]\nhorizon = 60\n";
    let (line, took) = timed_out("refined", text, "2", "refining the basin map b.png to its ");
    assert!(line.ends_with(" starts done)"), "{line}");
    assert!(took < Duration::from_secs(20), "took {took:?}");
}

#[test]
fn a_sweep_stops_at_the_limit() {
    let text = format!(
        "{}[[outputs]]\nkind = \"sweep\"\nfile = \"s.png\"\nparameter = \"joints[0].torque\"\nvalues = [0, 12]\nsteps = 10000\ndirection = \"both\"\nwindow = 10\n",
        PENDULUM.replace("duration = 20", "duration = 200")
    );
    let (line, took) = timed_out("sweep", &text, "0.5", "computing the sweep s.png (");
    assert!(line.ends_with(" of 20000 steps done)"), "{line}");
    assert!(took < Duration::from_secs(20), "took {took:?}");
}

#[test]
fn a_phase_plane_stops_at_the_limit() {
    // Twenty trajectories of 10⁵ s each.
    let mut text = PENDULUM
        .replace("duration = 20", "duration = 100000")
        .replace("fps = 30", "fps = 1");
    text.push_str("[[outputs]]\nkind = \"phase\"\nfile = \"p.png\"\ntrajectories = [");
    for i in 0..20 {
        text.push_str(&format!(
            "{{ angle = {}, velocity = 1 }},",
            f64::from(i) * 0.3
        ));
    }
    text.push_str("]\n");
    let (_, took) = timed_out("phase", &text, "1", "computing the phase plane p.png");
    assert!(took < Duration::from_secs(20), "took {took:?}");
}

#[test]
fn an_animation_stops_at_the_limit_while_drawing_frames() {
    // 1801 frames of 2048 × 2048 device px: the simulation is quick, the drawing is not.
    // (The frame loop, or the encoder of a batch's frames, stops it.)
    let text = format!(
        "{}[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [1024, 1024]\nscale = 2\n",
        PENDULUM.replace("duration = 20", "duration = 60")
    );
    let (_, took) = timed_out("anim", &text, "1", "rendering a.gif (");
    assert!(took < Duration::from_secs(20), "took {took:?}");
}

#[test]
fn a_large_still_stops_while_drawing_or_encoding() {
    // 8192 × 8192 device px: seconds of drawing and PNG compression.
    let text = format!(
        "{PENDULUM}[[outputs]]\nkind = \"phase\"\nfile = \"p.png\"\nsize = [4096, 4096]\nscale = 2\n"
    );
    let (_, took) = timed_out("still", &text, "0.3", "");
    assert!(took < Duration::from_secs(20), "took {took:?}");
}

#[test]
fn simulate_says_how_far_the_run_got() {
    let folder = tempfile::tempdir().unwrap();
    let file = folder.path().join("long.toml");
    std::fs::write(
        &file,
        PENDULUM
            .replace("duration = 20", "duration = 1000000")
            .replace("fps = 30", "fps = 1"),
    )
    .unwrap();
    let assert = armsim()
        .args(["simulate", "--timeout", "0.5"])
        .arg(&file)
        .assert()
        .code(1);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    let wanted = format!(
        "armsim: {}: timed out after 0.5 s (--timeout) simulating (at t = ",
        file.display()
    );
    assert!(stderr.starts_with(&wanted), "{stderr}");
    assert!(stderr.trim_end().ends_with(" s of 1000000 s)"), "{stderr}");
}

#[test]
fn too_many_jobs_are_capped_with_a_warning() {
    let folder = tempfile::tempdir().unwrap();
    let file = folder.path().join("small.toml");
    std::fs::write(
        &file,
        "duration = 0.2\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\n[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [64, 64]\n",
    )
    .unwrap();
    let out = folder.path().join("out");
    let assert = render(&file, &out)
        .args(["--jobs", "65535"])
        .assert()
        .success();
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert!(
        stderr.contains("armsim: warning: --jobs 65535 is more than 4 per core (")
            && stderr.contains(&format!("; using {}", 4 * cores)),
        "{stderr}"
    );
    assert!(out.join("small").join("a.gif").is_file());
    // Within the cap: no warning.
    let assert = render(&file, &out).args(["--jobs", "2"]).assert().success();
    assert!(assert.get_output().stderr.is_empty());
}

/// Peak resident memory (KiB) of `armsim render FILE --jobs 1`, by `/usr/bin/time -v`.
fn peak_kib(file: &Path, out: &Path) -> u64 {
    let binary = assert_cmd::cargo::cargo_bin("armsim");
    let output = std::process::Command::new("/usr/bin/time")
        .arg("-v")
        .arg(binary)
        .arg("render")
        .arg(file)
        .arg("--out")
        .arg(out)
        .args(["--quiet", "--jobs", "1"])
        .output()
        .expect("/usr/bin/time (apt-get install time)");
    assert!(output.status.success(), "{output:?}");
    let report = String::from_utf8_lossy(&output.stderr);
    report
        .lines()
        .find_map(|line| {
            line.trim()
                .strip_prefix("Maximum resident set size (kbytes): ")
        })
        .and_then(|kib| kib.parse().ok())
        .expect("a maximum resident set size")
}

fn animations(count: usize, side: u32, scale: f64, frames: u64) -> String {
    let mut text = format!(
        "duration = {}\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\nfriction = 0.2\ntorque = 10\n",
        (frames - 1) as f64 / 10.0
    );
    for i in 0..count {
        text.push_str(&format!(
            "[[outputs]]\nkind = \"animation\"\nfile = \"a{i}.gif\"\nsize = [{side}, {side}]\nscale = {scale}\n"
        ));
    }
    text
}

/// Memory bounded by the picture, not the work: run with `cargo test --release --test
/// limits -- --ignored --nocapture` (it needs `/usr/bin/time`); prints the figures.
#[test]
#[ignore = "measures memory: slow, and needs /usr/bin/time"]
fn memory_does_not_grow_with_frames_or_outputs() {
    let folder = tempfile::tempdir().unwrap();
    let measure = |name: &str, text: String| {
        let file = folder.path().join(format!("{name}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = folder.path().join(format!("out-{name}"));
        let kib = peak_kib(&file, &out);
        std::fs::remove_dir_all(&out).unwrap();
        println!("{name}: {} MiB", kib / 1024);
        kib
    };
    // 4096 × 4096 device px (64 MiB a frame): one frame per batch.
    let frames: Vec<u64> = [11, 101, 401]
        .iter()
        .map(|&n| measure(&format!("frames-{n}"), animations(1, 2048, 2.0, n)))
        .collect();
    let smallest = frames[0];
    assert!(
        frames.iter().all(|&kib| kib < smallest + smallest / 5),
        "{frames:?} KiB"
    );
    // 600 × 600 (1.4 MiB a frame, 24 MiB a job): groups of 256 MiB.
    let outputs: Vec<u64> = [1, 30, 300]
        .iter()
        .map(|&n| measure(&format!("outputs-{n}"), animations(n, 600, 1.0, 21)))
        .collect();
    assert!(outputs[2] < 400 * 1024, "{outputs:?} KiB");
    assert!(outputs[2] < outputs[1] + outputs[1] / 5, "{outputs:?} KiB");
}
