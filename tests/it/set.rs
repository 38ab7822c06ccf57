//! `--set PATH=VALUE` on `render`, `simulate` and `check` (issue 33 item 2): the same as
//! editing the file by hand, byte for byte, the kept `scenario.toml` included; checked like
//! the file's own fields; a malformed assignment is bad input (exit 2, one line, nothing
//! written).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::common::armsim;

/// The shipped `scenarios/one_joint.toml`.
fn one_joint() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join("one_joint.toml"),
    )
    .unwrap()
}

/// `one_joint.toml` (with `text`) in a new folder `name` below `root`: renders from there
/// name it `one_joint.toml` alike, so their manifests and summaries can be equal.
fn place(root: &Path, name: &str, text: &str) -> PathBuf {
    let folder = root.join(name);
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("one_joint.toml"), text).unwrap();
    folder
}

/// Every file below `folder`, by path relative to it.
fn files_below(folder: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut folders = vec![folder.to_path_buf()];
    while let Some(current) = folders.pop() {
        for entry in std::fs::read_dir(&current).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                folders.push(path);
            } else {
                let relative = path.strip_prefix(folder).unwrap();
                files.insert(
                    relative.display().to_string(),
                    std::fs::read(&path).unwrap(),
                );
            }
        }
    }
    files
}

/// `armsim render one_joint.toml --out out --quiet ARGS…` run in `folder`.
fn render_in(folder: &Path, args: &[&str]) -> std::process::Output {
    armsim()
        .current_dir(folder)
        .args(["render", "one_joint.toml", "--out", "out", "--quiet"])
        .args(args)
        .output()
        .unwrap()
}

const TORQUE: &str = "torque = 10.0     # N·m";
const DURATION: &str = "duration = 20.0";

#[test]
fn set_renders_what_the_file_edited_by_hand_renders_byte_for_byte() {
    let root = tempfile::tempdir().unwrap();
    let text = one_joint();
    assert!(text.contains(TORQUE) && text.contains(DURATION));
    let by_hand = text
        .replace(TORQUE, "torque = 7.5     # N·m")
        .replace(DURATION, "duration = 1.5");
    let set = place(root.path(), "set", &text);
    let hand = place(root.path(), "hand", &by_hand);
    let sets = ["--set", "joints[0].torque=7.5", "--set", "duration=1.5"];
    let output = render_in(&set, &sets);
    assert!(output.status.success(), "{output:?}");
    let output = render_in(&hand, &[]);
    assert!(output.status.success(), "{output:?}");
    let (a, b) = (
        files_below(&set.join("out")),
        files_below(&hand.join("out")),
    );
    assert!(a.contains_key("one_joint/arm.gif") && a.contains_key("one_joint/series.svg"));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the same files"
    );
    for (path, bytes) in &a {
        assert!(bytes == &b[path], "{path} differs");
    }
    // The kept copy is the text after the sets, the line edited in place.
    assert_eq!(a["one_joint/scenario.toml"], by_hand.as_bytes());
    // The file itself is untouched.
    assert_eq!(
        std::fs::read_to_string(set.join("one_joint.toml")).unwrap(),
        text
    );
}

#[test]
fn diff_shows_what_set_changed() {
    let root = tempfile::tempdir().unwrap();
    let folder = place(root.path(), "a", &one_joint());
    let output = render_in(&folder, &["--set", "duration=1"]);
    assert!(output.status.success(), "{output:?}");
    std::fs::rename(folder.join("out"), folder.join("baseline")).unwrap();
    let output = render_in(
        &folder,
        &["--set", "duration=1", "--set", "joints[0].torque=7.5"],
    );
    assert!(output.status.success(), "{output:?}");
    let diff = armsim()
        .current_dir(&folder)
        .args(["diff", "baseline", "out"])
        .output()
        .unwrap();
    assert_eq!(diff.status.code(), Some(1), "{diff:?}");
    let stdout = String::from_utf8(diff.stdout).unwrap();
    assert!(
        stdout.contains("one_joint/scenario.toml (the scenario changed)"),
        "{stdout}"
    );
    assert!(
        !stdout.contains("-duration") && !stdout.contains("+duration"),
        "{stdout}"
    );
    // One line of the kept copy changed, the rest of the file as written around it.
    assert!(
        stdout.contains(" friction = 0.2    # B, 1/s\n-torque = 10.0     # N·m\n+torque = 7.5     # N·m\n angle = 0.0       # rad\n"),
        "{stdout}"
    );
}

#[test]
fn set_is_checked_like_the_files_own_fields() {
    let root = tempfile::tempdir().unwrap();
    let text = one_joint();
    // Where --set adds a missing key: after the last field of its table.
    let velocity = "velocity = 0.0    # rad/s\n";
    let by_hand = text.replace(velocity, &format!("{velocity}torqe = 7\n"));
    let set = place(root.path(), "set", &text);
    let hand = place(root.path(), "hand", &by_hand);
    let check = |folder: &Path, args: &[&str]| {
        armsim()
            .current_dir(folder)
            .args(["check", "one_joint.toml"])
            .args(args)
            .output()
            .unwrap()
    };
    let a = check(&set, &["--set", "joints[0].torqe=7"]);
    let b = check(&hand, &[]);
    assert_eq!(a.status.code(), Some(2));
    let stdout = String::from_utf8(a.stdout.clone()).unwrap();
    assert!(
        stdout.starts_with("one_joint.toml: joints[0].torqe: unknown field `torqe`"),
        "{stdout}"
    );
    assert!(stdout.contains("did you mean `torque`?"), "{stdout}");
    assert_eq!(
        a, b,
        "the same lines and exit code as the file edited by hand"
    );

    // render says the same line, writes nothing and exits 2.
    let output = render_in(&set, &["--set", "joints[0].torqe=7"]);
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(
        String::from_utf8(output.stderr).unwrap(),
        format!("armsim: {stdout}")
    );
    assert!(!set.join("out").exists());

    // A value the checks refuse names the field, as in the file.
    let output = check(&set, &["--set", "joints[0].mass=-1"]);
    assert_eq!(output.status.code(), Some(2));
    let stdout = String::from_utf8(output.stdout).unwrap();
    assert!(
        stdout.starts_with("one_joint.toml: joints[0].mass: must be > 0"),
        "{stdout}"
    );
}

#[test]
fn malformed_assignments_are_bad_input_in_one_line() {
    let root = tempfile::tempdir().unwrap();
    let folder = place(root.path(), "a", &one_joint());
    let syntax = [
        (
            "torque7",
            "--set torque7: has no '=': write PATH=VALUE, e.g. joints[0].torque=7",
        ),
        (
            "=7",
            "--set =7: names no field before '=' (PATH=VALUE, e.g. joints[0].torque=7)",
        ),
        (
            "duration=",
            "--set duration=: has no value after '=' (write \"\" for empty text)",
        ),
        (
            "joints[x].torque=7",
            "--set joints[x].torque=7: the field path joints[x].torque has [x], which is not \
             an index 0, 1, …; write keys joined by dots and [i] indices, e.g. joints[0].torque",
        ),
    ];
    for (assignment, message) in syntax {
        for command in ["render", "check", "simulate"] {
            let mut run = armsim();
            run.current_dir(&folder)
                .args([command, "one_joint.toml", "--set", "duration=1"])
                .args(["--set", assignment]);
            if command == "render" {
                run.args(["--out", "out", "--markdown", "summary.md"]);
            } else if command == "simulate" {
                run.args(["--csv", "run.csv"]);
            }
            let output = run.output().unwrap();
            assert_eq!(output.status.code(), Some(2), "{command} {assignment}");
            assert_eq!(
                String::from_utf8(output.stderr).unwrap(),
                format!("armsim: {message}\n"),
                "{command} {assignment}"
            );
            assert!(output.stdout.is_empty(), "{command} {assignment}");
        }
    }
    // Those that do not fit the file name it too.
    let fitting = [
        (
            "joints[1].torque=7",
            "one_joint.toml: --set joints[1].torque=7: index 1 is past the end: joints has \
             1 element, joints[0]",
        ),
        (
            "title[0]=x",
            "one_joint.toml: --set title[0]=x: title is a string, not an array, so it has no [i]",
        ),
        (
            "duration.s=1",
            "one_joint.toml: --set duration.s=1: duration is a float, not a table, so it has \
             no fields",
        ),
        (
            "joints[0]=7",
            "one_joint.toml: --set joints[0]=7: joints[0] is a table of an array of tables, \
             so the value must be a table {key = value, …}, not an integer",
        ),
    ];
    for (assignment, message) in fitting {
        let output = render_in(&folder, &["--set", assignment]);
        assert_eq!(output.status.code(), Some(2), "{assignment}");
        assert_eq!(
            String::from_utf8(output.stderr).unwrap(),
            format!("armsim: {message}\n"),
            "{assignment}"
        );
        let output = armsim()
            .current_dir(&folder)
            .args(["simulate", "one_joint.toml", "--set", assignment])
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(2), "{assignment}");
        assert_eq!(
            String::from_utf8(output.stderr).unwrap(),
            format!("armsim: {message}\n"),
            "{assignment}"
        );
    }
    // Nothing was written by any of them.
    assert_eq!(
        std::fs::read_dir(&folder).unwrap().count(),
        1,
        "only one_joint.toml"
    );
}

#[test]
fn check_and_simulate_take_set() {
    let root = tempfile::tempdir().unwrap();
    let folder = place(root.path(), "a", &one_joint());
    let output = armsim()
        .current_dir(&folder)
        .args(["check", "one_joint.toml", "--set", "duration=0.5"])
        .args(["--set", "joints[0].torque=10*sin(t)"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    assert_eq!(
        String::from_utf8(output.stderr).unwrap(),
        "armsim: 1 scenario file is valid\n"
    );
    let output = armsim()
        .current_dir(&folder)
        .args(["check", "one_joint.toml", "--set", "duration=-0.5"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(
        String::from_utf8(output.stdout)
            .unwrap()
            .starts_with("one_joint.toml: duration: "),
    );

    let summary = |args: &[&str], stdin: Option<&str>| {
        let mut run = armsim();
        run.current_dir(&folder).arg("simulate").args(args);
        if let Some(text) = stdin {
            run.write_stdin(text);
        }
        let output = run.output().unwrap();
        assert!(output.status.success(), "{output:?}");
        let summary: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        summary
    };
    let sets = [
        "--set",
        "duration=1.5",
        "--set",
        "fps=10",
        "--set",
        "joints[0].torque=0",
        "--set",
        "joints[0].angle=0.5",
    ];
    let file = summary(&[&["one_joint.toml"][..], &sets].concat(), None);
    assert_eq!(file["end_time"], 1.5);
    assert_eq!(file["frames"], 16);
    // The same run as the file edited by hand, read from standard input.
    let hand = one_joint()
        .replace(DURATION, "duration = 1.5")
        .replace("fps = 30", "fps = 10")
        .replace(TORQUE, "torque = 0")
        .replace("angle = 0.0 ", "angle = 0.5 ");
    let mut by_hand = summary(&["-"], Some(&hand));
    by_hand["scenario"] = file["scenario"].clone();
    assert_eq!(by_hand, file);
    // `simulate -` takes --set too.
    let mut stdin = summary(&[&["-"][..], &sets].concat(), Some(&one_joint()));
    assert_eq!(stdin["scenario"], "-");
    stdin["scenario"] = file["scenario"].clone();
    assert_eq!(stdin, file);
}

#[test]
fn set_applies_to_each_scenario_of_a_folder() {
    let root = tempfile::tempdir().unwrap();
    let scenarios = root.path().join("scenarios");
    std::fs::create_dir_all(&scenarios).unwrap();
    for (name, length) in [("a", "1.0"), ("b", "0.5")] {
        std::fs::write(
            scenarios.join(format!("{name}.toml")),
            format!(
                "# {name}\nduration = 4.0\n\n[[joints]]\nlength = {length}\nmass = 1.0\n\n\
                 [[outputs]]\nkind = \"timeseries\"\nfile = \"series.svg\"\nsize = [200, 150]\n"
            ),
        )
        .unwrap();
    }
    let output = armsim()
        .current_dir(root.path())
        .args(["render", "scenarios", "--out", "out", "--quiet"])
        .args(["--set", "duration=0.5", "--set", "joints[0].torque=2"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    for name in ["a", "b"] {
        let folder = root.path().join("out").join(name);
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(folder.join("summary.json")).unwrap()).unwrap();
        assert_eq!(summary["end_time"], 0.5, "{name}");
        let kept = std::fs::read_to_string(folder.join("scenario.toml")).unwrap();
        assert!(
            kept.starts_with(&format!("# {name}\nduration = 0.5\n")),
            "{kept}"
        );
        assert!(kept.contains("mass = 1.0\ntorque = 2\n"), "{kept}");
    }
    // One that does not fit is invalid, the other renders.
    std::fs::write(
        scenarios.join("b.toml"),
        "duration = 4.0\n[[joints]]\nlength = 1.0\nmass = 1.0\n[[joints]]\nlength = 1.0\n\
         mass = 1.0\n",
    )
    .unwrap();
    let output = armsim()
        .current_dir(root.path())
        .args(["render", "scenarios", "--out", "again", "--quiet"])
        .args(["--set", "joints[1].torque=1"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(
        String::from_utf8(output.stderr).unwrap(),
        "armsim: scenarios/a.toml: --set joints[1].torque=1: index 1 is past the end: \
         joints has 1 element, joints[0]\n"
    );
    assert!(
        root.path()
            .join("again")
            .join("b")
            .join("scenario.toml")
            .exists()
    );
}
