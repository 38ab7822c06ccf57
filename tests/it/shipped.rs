//! Every shipped scenario renders byte for byte what `tests/golden/shipped.sha256` lists:
//! every figure, animation and data file, each `summary.json`, the manifest and the gallery
//! (the lock folder aside). The list was written from a render of the tree before the
//! restructuring of issue 18, so a refactoring that changes a byte fails here.
//!
//! When a change is meant to alter what is rendered, look at the new files
//! (`armsim diff` against a render from before the change), then rewrite the list with
//! `ARMSIM_BLESS=1 cargo test --test it shipped::` and say why in the commit.

use crate::common;

use std::collections::BTreeMap;
use std::path::Path;

use sha2::Digest;

fn files(root: &Path, folder: &Path, out: &mut BTreeMap<String, String>) {
    for entry in std::fs::read_dir(folder).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        if path.is_dir() {
            files(root, &path, out);
        } else {
            let relative: Vec<String> = path
                .strip_prefix(root)
                .unwrap()
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            let digest = sha2::Sha256::digest(std::fs::read(&path).unwrap());
            let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
            out.insert(relative.join("/"), hex);
        }
    }
}

#[test]
fn every_shipped_scenario_renders_the_listed_bytes() {
    let crate_root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let golden_path = crate_root.join("tests/golden/shipped.sha256");
    let out = tempfile::tempdir().unwrap();
    // As the README renders them: `scenarios/` from the crate root, names relative to it.
    common::armsim()
        .current_dir(crate_root)
        .args(["render", "--quiet", "--out"])
        .arg(out.path())
        .assert()
        .success();
    let mut rendered = BTreeMap::new();
    files(out.path(), out.path(), &mut rendered);

    if std::env::var_os("ARMSIM_BLESS").is_some() {
        let text: String = rendered
            .iter()
            .map(|(path, hash)| format!("{hash}  {path}\n"))
            .collect();
        std::fs::write(&golden_path, text).unwrap();
        return;
    }
    let golden: BTreeMap<String, String> = std::fs::read_to_string(&golden_path)
        .unwrap()
        .lines()
        .map(|line| {
            let (hash, path) = line.split_once("  ").unwrap();
            (path.to_string(), hash.to_string())
        })
        .collect();
    let mut wrong = Vec::new();
    for (path, hash) in &golden {
        match rendered.get(path) {
            None => wrong.push(format!("{path}: listed, not rendered")),
            Some(new) if new != hash => wrong.push(format!("{path}: changed")),
            Some(_) => {}
        }
    }
    for path in rendered.keys().filter(|p| !golden.contains_key(*p)) {
        wrong.push(format!("{path}: rendered, not listed"));
    }
    assert!(
        wrong.is_empty(),
        "{} of {} files differ from tests/golden/shipped.sha256 (see this file's opening \
         comment to bless an intended change):\n{}",
        wrong.len(),
        golden.len(),
        wrong.join("\n")
    );
}
