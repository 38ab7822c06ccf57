//! No silent wrong start (issue 22, point 4): a plain number that reads like degrees in a
//! field of radians (or rad/s) is a warning — exit 0, one line on stderr, the run goes on
//! and writes its outputs — said the same by `render` (and its `--markdown`), `check` and
//! `simulate`. The refusals of point 4 (`"90°"`, every problem of a formula, joint fields at
//! the top level) are in `tests/bad/` and checked by `tests/it/reliability.rs`.

use crate::common;

use std::path::{Path, PathBuf};

use common::{armsim, render};

fn write(folder: &Path, name: &str, text: &str) -> PathBuf {
    let path = folder.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The warning line for `field` holding plain `value` of an angle (`rate`: rad/s), worked
/// out here from the value: degrees = value · 180/π, rounded.
fn expected(file: &Path, field: &str, value: f64, rate: bool) -> String {
    let degrees = (value * 180.0 / std::f64::consts::PI).round();
    let (unit, per, meant) = if rate {
        ("rad/s", "°/s", "degrees per second")
    } else {
        ("rad", "°", "degrees")
    };
    format!(
        "armsim: warning: {}: {field} = {value} {unit} ({degrees}{per}); write \"{value}*deg\" if you meant {meant}",
        file.display()
    )
}

fn warnings(stderr: &[u8]) -> Vec<String> {
    String::from_utf8(stderr.to_vec())
        .unwrap()
        .lines()
        .filter(|line| line.starts_with("armsim: warning: "))
        .map(str::to_string)
        .collect()
}

const NINETY: &str = "duration = 1.0\nmodel = \"rigid\"\n[[joints]]\nlength = 1.0\nmass = 1.0\n\
                      angle = 90\n[[outputs]]\nkind = \"phase\"\nfile = \"p.png\"\n";

#[test]
fn a_plain_angle_past_a_turn_warns_and_the_run_goes_on() {
    let folder = tempfile::tempdir().unwrap();
    let file = write(folder.path(), "ninety.toml", NINETY);
    let out = folder.path().join("out");
    let markdown = folder.path().join("summary.md");
    let output = render(&file, &out)
        .arg("--markdown")
        .arg(&markdown)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    let line = expected(&file, "joints[0].angle", 90.0, false);
    assert!(line.contains("(5157°)"), "{line}");
    assert_eq!(warnings(&output.stderr), std::slice::from_ref(&line));
    // The run went on from 90 rad: the PNG is written, and the summary's initial energy is
    // m g L sin(90 rad) (m = L = 1, at rest), not m g L sin(90°).
    let png = std::fs::read(out.join("ninety/p.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("ninety/summary.json")).unwrap()).unwrap();
    let initial = summary["energy"]["initial"].as_f64().unwrap();
    let from_radians = 9.81 * 90f64.sin();
    assert!(
        (initial - from_radians).abs() < 1e-9,
        "{initial} vs {from_radians}"
    );
    // --markdown lists it as a warning, not as a problem that failed the render.
    let text = std::fs::read_to_string(&markdown).unwrap();
    assert!(text.contains("**1 warning:**"), "{text}");
    let tail = line.trim_start_matches("armsim: ");
    assert!(
        // As code, so that nothing in it reads as Markdown (issue 29 item 12).
        text.contains(&format!("- ` {tail} `")),
        "{tail:?} not in {text}"
    );
}

#[test]
fn check_and_simulate_say_the_same_warning() {
    let folder = tempfile::tempdir().unwrap();
    let file = write(folder.path(), "ninety.toml", NINETY);
    let line = expected(&file, "joints[0].angle", 90.0, false);
    let check = armsim().arg("check").arg(&file).output().unwrap();
    assert_eq!(check.status.code(), Some(0), "{check:?}");
    assert!(check.stdout.is_empty(), "{check:?}");
    assert_eq!(
        String::from_utf8(check.stderr).unwrap(),
        format!("{line}\narmsim: 1 scenario file is valid\n")
    );
    let simulate = armsim()
        .arg("simulate")
        .arg(&file)
        .args(["--summary", "-"])
        .output()
        .unwrap();
    assert_eq!(simulate.status.code(), Some(0), "{simulate:?}");
    assert_eq!(
        String::from_utf8(simulate.stderr.clone()).unwrap(),
        format!("{line}\n")
    );
    let summary: serde_json::Value = serde_json::from_slice(&simulate.stdout).unwrap();
    assert!(summary["energy"]["initial"].is_number(), "{summary}");
}

#[test]
fn every_field_of_radians_or_rad_per_second_warns_in_file_order() {
    let folder = tempfile::tempdir().unwrap();
    let file = write(
        folder.path(),
        "many.toml",
        "duration = 1.0\n[[joints]]\nlength = 1.0\nmass = 1.0\nvelocity = 101\n\
         [joints.controller]\ntarget = 45\ntarget_rate = -200.5\nkp = 1.0\n\
         [[variants]]\nangle_offset = -7\n\
         [[outputs]]\nkind = \"phase\"\nfile = \"p.png\"\ntheta = [-180, 180]\nomega = [-3, 300]\n\
         trajectories = [{ angle = 10, velocity = 150 }, { angle = 1, velocity = 1 }]\n",
    );
    let check = armsim().arg("check").arg(&file).output().unwrap();
    assert_eq!(check.status.code(), Some(0), "{check:?}");
    let wanted = [
        expected(&file, "joints[0].velocity", 101.0, true),
        expected(&file, "joints[0].controller.target", 45.0, false),
        expected(&file, "joints[0].controller.target_rate", -200.5, true),
        expected(&file, "variants[0].angle_offset", -7.0, false),
        expected(&file, "outputs[0].theta[0]", -180.0, false),
        expected(&file, "outputs[0].theta[1]", 180.0, false),
        expected(&file, "outputs[0].omega[1]", 300.0, true),
        expected(&file, "outputs[0].trajectories[0].angle", 10.0, false),
        expected(&file, "outputs[0].trajectories[0].velocity", 150.0, true),
    ];
    assert_eq!(warnings(&check.stderr), wanted);
}

#[test]
fn formulas_and_numbers_within_bounds_do_not_warn() {
    let folder = tempfile::tempdir().unwrap();
    // 2π rad, 100 rad/s, a view of the arm over the top, and formulas of any size.
    let file = write(
        folder.path(),
        "quiet.toml",
        "duration = 1.0\n[[joints]]\nlength = 1.0\nmass = 1.0\nangle = 6.283185307179586\n\
         velocity = -100\n[joints.controller]\ntarget = \"90*deg\"\ntarget_rate = \"300*deg\"\nkp = 1.0\n\
         [[joints]]\nlength = 1.0\nmass = 1.0\nangle = \"3*pi\"\nvelocity = \"200*deg\"\n\
         [[variants]]\nangle_offset = \"-180*deg\"\n\
         [[outputs]]\nkind = \"phase\"\nfile = \"p.png\"\ntheta = [-2, 30]\nomega = [\"-120*deg\", 100]\n",
    );
    let check = armsim().arg("check").arg(&file).output().unwrap();
    assert_eq!(check.status.code(), Some(0), "{check:?}");
    assert_eq!(
        String::from_utf8(check.stderr).unwrap(),
        "armsim: 1 scenario file is valid\n"
    );
}

#[test]
fn a_wrong_start_is_still_said_when_its_run_fails() {
    let folder = tempfile::tempdir().unwrap();
    // 1e6 rad/s with stiff friction: the solver gives up at max_steps (exit 1).
    let file = write(
        folder.path(),
        "fast.toml",
        "duration = 20\n[solver]\nmax_steps = 2000\n[[joints]]\nlength = 1\nmass = 0.001\n\
         friction = 1e9\nvelocity = 1e6\n[[outputs]]\nkind = \"frame\"\nfile = \"f.png\"\nsize = [64, 64]\n",
    );
    let out = folder.path().join("out");
    let output = render(&file, &out).output().unwrap();
    assert_eq!(output.status.code(), Some(1), "{output:?}");
    assert_eq!(
        warnings(&output.stderr),
        [expected(&file, "joints[0].velocity", 1e6, true)]
    );
}
