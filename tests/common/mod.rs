//! What the integration tests share: the binary, and `render` into a folder.
#![allow(dead_code)] // each test file uses its own subset

use std::path::Path;

use assert_cmd::Command;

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
