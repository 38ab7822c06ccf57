//! Faults of the machine a command meets, each a one-line message and an exit code: a
//! file-size limit, a named pipe nobody reads, a folder that links to itself.

use crate::common;

use common::armsim;

use std::path::Path;
use std::time::Duration;

fn copy_scenario(folder: &Path, name: &str) {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    std::fs::copy(shipped, folder.join(name)).unwrap();
}

#[cfg(unix)]
#[test]
fn a_folder_linking_to_itself_is_walked_once() {
    let dir = tempfile::tempdir().unwrap();
    copy_scenario(dir.path(), "underpowered.toml");
    std::os::unix::fs::symlink(".", dir.path().join("self")).unwrap();
    let check = armsim().arg("check").arg(dir.path()).assert().success();
    let stderr = String::from_utf8_lossy(&check.get_output().stderr).into_owned();
    assert!(stderr.contains("1 scenario file is valid"), "{stderr}");
    // render takes the folder (it was refused: the same file 41 times).
    let out = dir.path().join("out");
    armsim()
        .args(["render", "--quiet", "--out"])
        .arg(&out)
        .arg(dir.path())
        .assert()
        .success();
    assert!(out.join("underpowered").is_dir());
}

/// `sh -c 'ulimit -f N; exec armsim …'`: the status and standard error.
#[cfg(unix)]
fn under_file_limit(blocks: u32, args: &str) -> (Option<i32>, String) {
    let binary = assert_cmd::cargo::cargo_bin("armsim");
    let output = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -f {blocks}; exec '{}' {args}",
            binary.display()
        ))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[cfg(unix)]
#[test]
fn a_file_size_limit_is_a_failed_write_not_a_silent_death() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    // 1 block of 512 bytes: the CSV of a 20 s run is far larger.
    let (code, stderr) = under_file_limit(
        1,
        &format!(
            "simulate scenarios/underpowered.toml --csv '{}'",
            csv.display()
        ),
    );
    assert_eq!(code, Some(1), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    assert!(
        lines[0].contains("cannot write") && lines[0].contains("File too large"),
        "{stderr}"
    );
    // The destination is named, never the temporary file beside it.
    assert!(!lines[0].contains(".part"), "{stderr}");
    assert!(!csv.exists(), "a truncated CSV was left");
}

#[cfg(unix)]
#[test]
fn a_named_pipe_with_no_reader_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe");
    let status = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(status.success());
    let csv = armsim()
        .args([
            "simulate",
            "scenarios/underpowered.toml",
            "--timeout",
            "5",
            "--csv",
        ])
        .arg(&fifo)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .timeout(Duration::from_secs(30))
        .assert()
        .code(1);
    let stderr = String::from_utf8_lossy(&csv.get_output().stderr).into_owned();
    assert!(stderr.contains("a named pipe with no reader"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    // The diff's Markdown summary appends to its file the same way.
    let out = dir.path().join("out");
    common::render(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/underpowered.toml"),
        &out,
    )
    .assert()
    .success();
    let markdown = armsim()
        .arg("diff")
        .arg(&out)
        .arg(&out)
        .arg("--markdown")
        .arg(&fifo)
        .timeout(Duration::from_secs(30))
        .assert()
        .code(1);
    let stderr = String::from_utf8_lossy(&markdown.get_output().stderr).into_owned();
    assert!(stderr.contains("a named pipe with no reader"), "{stderr}");
}

#[test]
fn destinations_are_named_as_given_never_by_their_temporary_names() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/underpowered.toml");
    let run = |args: &[&std::ffi::OsStr]| {
        let assert = armsim().args(args).assert().code(1);
        String::from_utf8_lossy(&assert.get_output().stderr).into_owned()
    };
    let missing = dir.path().join("missing/x.csv");
    let stderr = run(&[
        "simulate".as_ref(),
        scenario.as_os_str(),
        "--csv".as_ref(),
        missing.as_os_str(),
    ]);
    let folder = dir.path().join("missing");
    assert_eq!(
        stderr.trim_end(),
        format!(
            "armsim: cannot write {}: folder {}/ does not exist",
            missing.display(),
            folder.display()
        )
    );
    let afile = dir.path().join("afile");
    std::fs::write(&afile, "not a folder").unwrap();
    let below = afile.join("x.csv");
    let stderr = run(&[
        "simulate".as_ref(),
        scenario.as_os_str(),
        "--csv".as_ref(),
        below.as_os_str(),
    ]);
    assert!(stderr.contains("is a file, not a folder"), "{stderr}");
    let stderr = run(&[
        "render".as_ref(),
        scenario.as_os_str(),
        "--out".as_ref(),
        afile.as_os_str(),
    ]);
    assert_eq!(
        stderr.trim_end(),
        format!(
            "armsim: cannot write {}: is a file, not a folder (--out names the folder the render goes in)",
            afile.display()
        )
    );
    assert_eq!(std::fs::read_to_string(&afile).unwrap(), "not a folder");
}

#[test]
fn a_formula_that_goes_nan_is_named_with_the_values_that_made_it() {
    // sqrt(θ₁) of a pendulum falling from 0.5 rad: θ₁ passes 0 on the way down, where the
    // square root leaves its domain. The message names the joint's field, the formula and
    // θ₁ there (at or just below 0), for `simulate` and `render` alike.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("nan.toml");
    std::fs::write(
        &file,
        "duration = 2\n[[joints]]\nlength = 1\nmass = 1\nangle = 0.5\ntorque = \"sqrt(theta1)\"\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    for args in [
        vec!["simulate".as_ref(), file.as_os_str()],
        vec![
            "render".as_ref(),
            file.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ],
    ] {
        let assert = armsim().args(&args).assert().code(1);
        let stderr = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
        let line = stderr.lines().next().unwrap_or_default();
        assert!(
            line.contains("the state became non-finite (NaN or infinite) at t = ")
                && line.contains(
                    ": joints[0].torque = \"sqrt(theta1)\" is NaN just after, where theta1 = "
                ),
            "{stderr}"
        );
        let theta: String = line.rsplit("theta1 = ").next().unwrap().replace(" rad", "");
        // −2.982×10⁻¹² as the message writes numbers: negative and tiny.
        assert!(theta.starts_with('−') && theta.contains("×10⁻"), "{theta}");
    }
}
