//! Work bounded by what is drawn and by the clock (issue 29 items 1–5): each case from the
//! input that ran away, checked by what the command says and writes, never by how long
//! it took (the timings are in the notes).

use crate::common;

use common::armsim;

const TINY: &str = "duration = 0.2\n[[joints]]\nlength = 1.0\nmass = 1.0\n\
                    [[outputs]]\nkind = \"timeseries\"\nfile = \"s.png\"\nsize = [240, 180]\n";

#[test]
fn diff_takes_a_timeout_and_writes_no_report_past_it() {
    let dir = tempfile::tempdir().unwrap();
    for (side, torque) in [("a", "0.0"), ("b", "0.5")] {
        let input = dir.path().join(side);
        std::fs::create_dir(&input).unwrap();
        let text = TINY.replace("mass = 1.0", &format!("mass = 1.0\ntorque = {torque}"));
        std::fs::write(input.join("s.toml"), text).unwrap();
        armsim()
            .args(["render", "--quiet", "--out"])
            .arg(dir.path().join(format!("out_{side}")))
            .arg(input.join("s.toml"))
            .assert()
            .success();
    }
    // Without a limit the two folders compare: the torque changed.
    armsim()
        .arg("diff")
        .arg(dir.path().join("out_a"))
        .arg(dir.path().join("out_b"))
        .assert()
        .code(1)
        .stdout(predicates::str::contains("-torque = 0.0\n+torque = 0.5"));
    let report = dir.path().join("report");
    let run = armsim()
        .arg("diff")
        .arg(dir.path().join("out_a"))
        .arg(dir.path().join("out_b"))
        .arg("--report")
        .arg(&report)
        .args(["--timeout", "0.000001"])
        .assert()
        .code(1);
    let stderr = String::from_utf8_lossy(&run.get_output().stderr).into_owned();
    assert!(stderr.contains("timed out after"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(!report.exists(), "a report was written past the time limit");
}

#[test]
fn the_longest_name_check_takes_renders_and_reports() {
    // Issue 29 item 8: names of 243–255 bytes passed check and failed at render (the
    // temporary name is 13 bytes longer); 230–242 rendered and failed in diff --report.
    let dir = tempfile::tempdir().unwrap();
    let name = format!("{}.png", "n".repeat(armsim::names::MAX_NAME_BYTES - 4));
    for (side, torque) in [("a", "0.0"), ("b", "0.5")] {
        let input = dir.path().join(side);
        std::fs::create_dir(&input).unwrap();
        let text = TINY
            .replace("s.png", &name)
            .replace("mass = 1.0", &format!("mass = 1.0\ntorque = {torque}"));
        std::fs::write(input.join("s.toml"), text).unwrap();
        armsim()
            .args(["render", "--quiet", "--out"])
            .arg(dir.path().join(format!("out_{side}")))
            .arg(input.join("s.toml"))
            .assert()
            .success();
    }
    let report = dir.path().join("report");
    armsim()
        .arg("diff")
        .arg(dir.path().join("out_a"))
        .arg(dir.path().join("out_b"))
        .arg("--report")
        .arg(&report)
        .assert()
        .code(1);
    let picture = report
        .join("images")
        .join("s")
        .join(format!("{name}.baseline.png"));
    assert!(picture.is_file(), "no {}", picture.display());
}
