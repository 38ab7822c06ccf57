//! What the integration tests share: the binary, `render` into a folder, and scenarios
//! from text or from `scenarios/`.
#![allow(dead_code)] // each test file uses its own subset

use std::path::Path;

pub mod pdf;
pub mod webdriver;

use armsim::scenario::Scenario;
use assert_cmd::Command;

/// A scenario from TOML text (named `test.toml` in errors); it must be valid.
pub fn scenario(text: &str) -> Scenario {
    Scenario::parse(text, Path::new("test.toml")).unwrap()
}

/// A shipped scenario, `scenarios/<name>`.
pub fn load(name: &str) -> Scenario {
    Scenario::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(name),
    )
    .unwrap()
}

/// The entry of a manifest or of a diff's `report.json` (a JSON array) whose `path` is
/// `path`; it must be there.
pub fn by_path(list: &serde_json::Value, path: &str) -> serde_json::Value {
    list.as_array()
        .unwrap_or_else(|| panic!("not a list: {list}"))
        .iter()
        .find(|e| e["path"] == path)
        .unwrap_or_else(|| panic!("no {path} in {list}"))
        .clone()
}

/// The `armsim` binary built for these tests.
pub fn armsim() -> Command {
    Command::cargo_bin("armsim").unwrap()
}

/// `armsim render INPUT --out OUT --quiet`, more arguments to add before running.
pub fn render(input: &Path, out: &Path) -> Command {
    let mut command = armsim();
    command
        .arg("render")
        .arg(input)
        .arg("--out")
        .arg(out)
        .arg("--quiet");
    command
}

/// Whether `tool` runs (asked for its version with `version_flag`); under `CI=true` a
/// missing tool fails the test, naming the Debian `package` that `.ci/run` installs.
pub fn tool_available(tool: &str, version_flag: &str, package: &str) -> bool {
    let found = std::process::Command::new(tool)
        .arg(version_flag)
        .output()
        .is_ok();
    if !found {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "{tool} is not installed (.ci/run installs {package})"
        );
        eprintln!("skipped: {tool} is not installed");
    }
    found
}
