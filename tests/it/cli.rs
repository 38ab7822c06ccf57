//! The `armsim` binary: its contract of arguments, outputs, error lines and exit codes.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use predicates::prelude::*;

fn armsim() -> Command {
    Command::cargo_bin("armsim").unwrap()
}

fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name)
}

fn files_in(folder: &Path) -> Vec<String> {
    let mut names: Vec<_> = std::fs::read_dir(folder)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn simulate_writes_csv_and_summary() {
    let out = tempfile::tempdir().unwrap();
    let csv = out.path().join("run.csv");
    let summary = out.path().join("summary.json");
    armsim()
        .arg("simulate")
        .arg(scenario_path("four_joint.toml"))
        .arg("--csv")
        .arg(&csv)
        .arg("--summary")
        .arg(&summary)
        .assert()
        .success();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,theta1,omega1,theta2,omega2,theta3,omega3,theta4,omega4"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 601);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 9);
        assert_eq!(row[0], k as f64 / 30.0, "frame {k} time");
    }
    // Initial state as written in the scenario.
    assert_eq!(&rows[0][1..], &[0.1, 0.3, 0.1, 0.3, 0.1, 0.3, 0.0, 0.0]);

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(summary["model"], "paper");
    assert_eq!(summary["frames"], 601);
    for key in ["rhs_evaluations", "steps_accepted", "steps_rejected"] {
        assert!(summary[key].as_u64().is_some(), "{key}");
    }
    assert!(
        summary["scenario"]
            .as_str()
            .unwrap()
            .ends_with("four_joint.toml")
    );
    let joints = summary["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 4);
    let last = rows.last().unwrap();
    for (i, joint) in joints.iter().enumerate() {
        assert_eq!(joint["final_angle"].as_f64().unwrap(), last[1 + 2 * i]);
        assert_eq!(joint["final_velocity"].as_f64().unwrap(), last[2 + 2 * i]);
        // (θ(20) − θ(10)) / 10, both of which are frames here (frame 300 is t = 10 s).
        let expected = (last[1 + 2 * i] - rows[300][1 + 2 * i]) / 10.0;
        assert!((joint["terminal_velocity"].as_f64().unwrap() - expected).abs() < 1e-12);
    }
    assert!(summary["energy"]["initial"].as_f64().is_some());
    assert!(summary["energy"]["final"].as_f64().is_some());
}

#[test]
fn summary_goes_to_stdout_by_default() {
    let output = armsim()
        .arg("simulate")
        .arg(scenario_path("damped_driven.toml"))
        .output()
        .unwrap();
    assert!(output.status.success());
    let summary: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert!(summary["joints"][0]["final_velocity"].as_f64().is_some());
}

#[test]
fn invalid_scenario_exits_2_with_one_line_and_writes_nothing() {
    let folder = tempfile::tempdir().unwrap();
    let bad = folder.path().join("bad.toml");
    std::fs::write(&bad, "duration = 5\n[[joints]]\nlength = 1\nmass = -1\n").unwrap();
    let out = folder.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let assert = armsim()
        .arg("simulate")
        .arg(&bad)
        .arg("--csv")
        .arg(out.join("a.csv"))
        .arg("--summary")
        .arg(out.join("a.json"))
        .assert()
        .code(2);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains(&format!(
            "{}: joints[0].mass: must be > 0 (got -1)",
            bad.display()
        )),
        "{stderr}"
    );
    assert!(files_in(&out).is_empty());
}

#[test]
fn failure_while_running_exits_1_and_leaves_no_partial_file() {
    let folder = tempfile::tempdir().unwrap();
    let singular = folder.path().join("singular.toml");
    std::fs::write(
        &singular,
        "duration = 5\n[[joints]]\nlength = 1\nmass = 1\ntorque = \"1/(1 - t)\"\n",
    )
    .unwrap();
    let out = folder.path().join("out");
    std::fs::create_dir(&out).unwrap();
    armsim()
        .arg("simulate")
        .arg(&singular)
        .arg("--csv")
        .arg(out.join("a.csv"))
        .assert()
        .code(1)
        .stderr(
            predicate::str::contains("integration failed")
                .and(predicate::str::contains("at t = 0.99")),
        );
    assert!(files_in(&out).is_empty(), "{:?}", files_in(&out));
}

#[test]
fn unwritable_output_exits_1_naming_the_path() {
    armsim()
        .arg("simulate")
        .arg(scenario_path("one_joint.toml"))
        .arg("--csv")
        .arg("/nonexistent-folder/a.csv")
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "cannot write /nonexistent-folder/a.csv",
        ));
}

#[test]
fn usage_errors_exit_2() {
    armsim().assert().code(2);
    armsim().arg("simulate").assert().code(2);
    armsim().arg("frobnicate").assert().code(2);
    armsim()
        .arg("simulate")
        .arg("no-such-file.toml")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no-such-file.toml: cannot read"));
    armsim()
        .args(["simulate", "x.toml", "--window", "0"])
        .assert()
        .code(2);
}

#[test]
fn check_accepts_the_shipped_scenarios() {
    armsim()
        .arg("check")
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios"))
        .assert()
        .success()
        .stdout("");
}

#[test]
fn check_prints_one_line_per_problem() {
    let folder = tempfile::tempdir().unwrap();
    std::fs::write(
        folder.path().join("a_good.toml"),
        "duration = 1\n[[joints]]\nlength = 1\nmass = 1\n",
    )
    .unwrap();
    std::fs::write(
        folder.path().join("b_bad.toml"),
        "duration = 1\n[[joints]]\nlength = 0\nmass = 1\n",
    )
    .unwrap();
    std::fs::write(folder.path().join("c_bad.toml"), "duration = \n").unwrap();
    let assert = armsim().arg("check").arg(folder.path()).assert().code(2);
    let stdout = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    let lines: Vec<_> = stdout.lines().collect();
    assert_eq!(lines.len(), 2, "{stdout}");
    assert!(
        lines[0].ends_with("b_bad.toml: joints[0].length: must be > 0 (got 0)"),
        "{}",
        lines[0]
    );
    assert!(
        lines[1].contains("c_bad.toml: line 1, column"),
        "{}",
        lines[1]
    );
}

#[test]
fn simulate_runs_the_rigid_model_with_the_same_contract() {
    // The free double pendulum conserves energy under the rigid model: the summary says so.
    let output = armsim()
        .arg("simulate")
        .arg(scenario_path("double_pendulum.toml"))
        .output()
        .unwrap();
    assert!(output.status.success());
    let summary: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(summary["model"], "rigid");
    assert_eq!(summary["joints"].as_array().unwrap().len(), 2);
    let (initial, last) = (
        summary["energy"]["initial"].as_f64().unwrap(),
        summary["energy"]["final"].as_f64().unwrap(),
    );
    // Released from rest at the horizontal: E = 0; the scale is m g L of the chain (~30 J).
    assert_eq!(initial, 0.0);
    assert!(last.abs() < 1e-7, "final energy {last}");
}

#[cfg(unix)]
#[test]
fn writing_to_dev_null_leaves_it_a_device() {
    // Outputs are written by temporary file and rename; a device must be written in place,
    // or the rename would replace /dev/null with a regular file for the whole machine.
    use std::os::unix::fs::FileTypeExt;
    armsim()
        .arg("simulate")
        .arg(scenario_path("one_joint.toml"))
        .args(["--csv", "/dev/null", "--summary", "/dev/null"])
        .assert()
        .success();
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
}

#[test]
fn signals_extend_each_csv_row_after_the_state() {
    let output = armsim()
        .arg("simulate")
        .arg(scenario_path("dc_motor_spinup.toml"))
        .args(["--csv", "-", "--signals"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(output).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,theta1,omega1,torque1,friction1,current1,voltage1"
    );
    // At rest at t = 0 the inductive motor has no current yet; the voltage is applied.
    assert_eq!(lines.next().unwrap(), "0,0,0,0,0,0,12");
    // Every row: the same seven columns, torque = N k_t i = 0.5 i.
    for line in lines {
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(values.len(), 7);
        assert!((values[3] - 0.5 * values[5]).abs() < 1e-12, "{line}");
    }
    // Without --csv the flag has nothing to extend: a usage error.
    armsim()
        .arg("simulate")
        .arg(scenario_path("dc_motor_spinup.toml"))
        .arg("--signals")
        .assert()
        .code(2);
}

#[test]
fn check_reads_scenarios_by_default_and_counts_in_english() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let shipped = std::fs::read_dir(root.join("scenarios"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "toml")
        })
        .count();
    armsim()
        .current_dir(root)
        .arg("check")
        .assert()
        .success()
        .stderr(format!("armsim: {shipped} scenario files are valid\n"));
    armsim()
        .current_dir(root)
        .args(["check", "scenarios/one_joint.toml"])
        .assert()
        .success()
        .stderr("armsim: 1 scenario file is valid\n");
    let bad = root.join("tests/bad/formula_sinn.toml");
    armsim()
        .arg("check")
        .arg(&bad)
        .assert()
        .code(2)
        .stderr("armsim: 1 problem in 1 scenario file\n");
}

#[test]
fn degrees_and_radians_give_the_same_run() {
    let folder = tempfile::tempdir().unwrap();
    let write = |name: &str, angle: &str, target: &str| {
        let path = folder.path().join(name);
        std::fs::write(
            &path,
            format!(
                "duration = 3.0\nmodel = \"rigid\"\n[[joints]]\nlength = 1.0\nmass = 1.0\n\
                 angle = {angle}\nvelocity = \"-30*deg\"\n\
                 [joints.controller]\ntarget = {target}\nkp = 60.0\nkd = 12.0\n"
            ),
        )
        .unwrap();
        path
    };
    let degrees = write("deg.toml", "\"90*deg\"", "\"45*deg*(t >= 1)\"");
    let radians = write(
        "rad.toml",
        "1.5707963267948966",
        "\"0.7853981633974483*(t >= 1)\"",
    );
    let summary = |path: &Path| {
        let output = armsim()
            .args(["simulate"])
            .arg(path)
            .args(["--summary", "-"])
            .output()
            .unwrap();
        assert!(output.status.success(), "{output:?}");
        let mut value: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        value["scenario"] = serde_json::Value::Null;
        value
    };
    let (a, b) = (summary(&degrees), summary(&radians));
    assert_eq!(a, b);
    let start = a["energy"]["initial"].as_f64().unwrap();
    // m g L sin(90°) + ½ m L² (30°/s)²: the angle was read in degrees.
    let expected = 9.81 + 0.5 * (30f64.to_radians()).powi(2);
    assert!((start - expected).abs() < 1e-9, "{start} vs {expected}");
}

#[test]
fn check_reports_every_independent_problem_of_a_file() {
    let folder = tempfile::tempdir().unwrap();
    let file = folder.path().join("three.toml");
    std::fs::write(
        &file,
        "duration = 2.0\n[[joints]]\nlenght = 1.0\nmass = 1.0\ntorque = \"10*sinn(2*t)\"\n\
         [[outputs]]\nkind = \"phase\"\nfile = \"x.jpg\"\n",
    )
    .unwrap();
    let output = armsim().arg("check").arg(&file).output().unwrap();
    assert_eq!(output.status.code(), Some(2));
    let stdout = String::from_utf8(output.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 3, "{stdout}");
    assert!(
        lines[0].contains("joints[0].lenght: unknown field"),
        "{stdout}"
    );
    assert!(lines[1].contains("joints[0].torque: \"10*sinn(2*t)\": unknown function `sinn`"));
    assert!(lines[2].contains("outputs[0].file: a phase is a .png, .svg or .pdf"));
    assert_eq!(
        String::from_utf8(output.stderr).unwrap(),
        "armsim: 3 problems in 1 scenario file\n"
    );
}

#[test]
fn simulate_reads_a_scenario_from_standard_input() {
    // Issue 33 item 3: `simulate -` said "-: cannot read: No such file or directory".
    let text = "duration = 1.0\n[[joints]]\nlength = 1.0\nmass = 1.0\n";
    let run = armsim()
        .args(["simulate", "-"])
        .write_stdin(text)
        .assert()
        .success();
    let summary: serde_json::Value = serde_json::from_slice(&run.get_output().stdout).unwrap();
    assert_eq!(summary["scenario"], "-");
    assert_eq!(summary["end_time"], 1.0);
    // Bad input from standard input is bad input: one line naming the field, exit 2.
    let run = armsim()
        .args(["simulate", "-"])
        .write_stdin("[[joints]]\nlength = 1.0\nmass = 1.0\n")
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&run.get_output().stderr).into_owned();
    assert_eq!(
        stderr.trim(),
        "armsim: -: duration: is required but missing"
    );
}

/// A small valid scenario for the standard-input tests: one joint, one SVG.
const STDIN_SCENARIO: &str = "duration = 1.0\n[[joints]]\nlength = 1.0\nmass = 1.0\n\
    [[outputs]]\nkind = \"timeseries\"\nfile = \"series.svg\"\n";

#[test]
fn check_reads_a_scenario_from_standard_input() {
    // Issue 33 item 3: `-` wherever a scenario path is taken.
    let run = armsim()
        .args(["check", "-"])
        .write_stdin(STDIN_SCENARIO)
        .assert()
        .success();
    assert_eq!(
        String::from_utf8_lossy(&run.get_output().stderr),
        "armsim: 1 scenario file is valid\n"
    );
    // `-` twice reads standard input once: both are the same valid text.
    armsim()
        .args(["check", "-", "-"])
        .write_stdin(STDIN_SCENARIO)
        .assert()
        .success()
        .stderr("armsim: 2 scenario files are valid\n");
    // Bad input: the one line names `-` as `simulate -` does, exit 2.
    let run = armsim()
        .args(["check", "-"])
        .write_stdin("[[joints]]\nlength = 1.0\nmass = 1.0\n")
        .assert()
        .code(2);
    assert_eq!(
        String::from_utf8_lossy(&run.get_output().stdout),
        "-: duration: is required but missing\n"
    );
    assert_eq!(
        String::from_utf8_lossy(&run.get_output().stderr),
        "armsim: 1 problem in 1 scenario file\n"
    );
}

#[test]
fn render_reads_a_scenario_from_standard_input() {
    let out = tempfile::tempdir().unwrap();
    armsim()
        .args(["render", "-", "--quiet", "--out"])
        .arg(out.path())
        .write_stdin(STDIN_SCENARIO)
        .assert()
        .success();
    assert_eq!(
        files_in(out.path()),
        [".armsim-locks", "index.html", "manifest.json", "stdin"]
    );
    assert_eq!(
        files_in(&out.path().join("stdin")),
        ["scenario.toml", "series.svg", "summary.json"]
    );
    assert_eq!(
        std::fs::read_to_string(out.path().join("stdin/scenario.toml")).unwrap(),
        STDIN_SCENARIO
    );
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.path().join("manifest.json")).unwrap()).unwrap();
    let mut paths: Vec<&str> = manifest
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["path"].as_str().unwrap())
        .collect();
    paths.sort();
    assert_eq!(
        paths,
        [
            "stdin/scenario.toml",
            "stdin/series.svg",
            "stdin/summary.json"
        ]
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.path().join("stdin/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["scenario"], "-");
}

#[test]
fn render_of_bad_standard_input_writes_nothing() {
    let folder = tempfile::tempdir().unwrap();
    let out = folder.path().join("out");
    let run = armsim()
        .args(["render", "-", "--quiet", "--out"])
        .arg(&out)
        .write_stdin("[[joints]]\nlength = 1.0\nmass = 1.0\n")
        .assert()
        .code(2);
    assert!(
        String::from_utf8_lossy(&run.get_output().stderr)
            .contains("-: duration: is required but missing"),
        "{}",
        String::from_utf8_lossy(&run.get_output().stderr)
    );
    assert!(!out.exists(), "{:?}", files_in(folder.path()));
}

#[test]
fn check_reports_every_unknown_field_in_one_pass_in_file_order() {
    // Issue 33 item 4: these took four `check` runs, `titel` came last and two unknown
    // fields of one table gave one line; now one run, in file order, each with its
    // suggestion.
    let folder = tempfile::tempdir().unwrap();
    let file = folder.path().join("typos.toml");
    std::fs::write(
        &file,
        "titel = \"six typos\"\nduration = 2.0\nmodel = \"rigid\"\n\
         [[joints]]\nlength = 1.0\nmass = 1.0\nlink_mass = 1.0\n\
         upper_limit = 1.0\ncenter_of_mass = 0.5\npayload = 0.5\nlower_limit = -1.0\n\
         [[joints]]\nlength = 1.0\nmass = 1.0\nlink_mass = 1.0\ncentre_of_mass = 0.5\n",
    )
    .unwrap();
    let output = armsim()
        .current_dir(folder.path())
        .args(["check", "typos.toml"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    let joint = "expected one of `length`, `mass`, `link_mass`, `com`, `inertia`, `friction`, \
                 `damping`, `torque`, `angle`, `velocity`, `limits`, `restitution`, \
                 `capture_speed`, `coulomb`, `breakaway`, `stribeck_velocity`, `drag`, \
                 `stick_velocity`, `motor`, `controller`";
    let top = "expected one of `title`, `model`, `gravity`, `duration`, `fps`, `solver`, \
               `joints`, `outputs`, `compare`, `variants`";
    let expected = [
        format!("typos.toml: titel: unknown field `titel`, {top}; did you mean `title`?"),
        format!(
            "typos.toml: joints[0].upper_limit: unknown field `upper_limit`, {joint}; \
             did you mean `limits`?"
        ),
        format!(
            "typos.toml: joints[0].center_of_mass: unknown field `center_of_mass`, {joint}; \
             did you mean `com`?"
        ),
        format!(
            "typos.toml: joints[0].payload: unknown field `payload`, {joint}; \
             did you mean `mass`?"
        ),
        format!(
            "typos.toml: joints[0].lower_limit: unknown field `lower_limit`, {joint}; \
             did you mean `limits`?"
        ),
        format!(
            "typos.toml: joints[1].centre_of_mass: unknown field `centre_of_mass`, {joint}; \
             did you mean `com`?"
        ),
    ];
    assert_eq!(
        String::from_utf8(output.stdout).unwrap(),
        expected.join("\n") + "\n"
    );
    assert_eq!(
        String::from_utf8(output.stderr).unwrap(),
        "armsim: 6 problems in 1 scenario file\n"
    );
}
