//! The names armsim gives things inside an output folder, checked in one place so that what
//! `check` accepts, what `render` writes and what a manifest may list cannot drift apart.
//!
//! An output folder holds `manifest.json` (and `manifest-K-of-N.json` for shards), the
//! gallery `index.html`, the lock folder `.armsim-locks`, and one folder per scenario named
//! after the scenario file's stem. Inside a scenario folder, outputs are relative paths.

use std::ffi::OsStr;

/// The gallery's file name in the output folder.
pub(crate) const GALLERY_FILE: &str = "index.html";

/// The copy of the scenario file a render keeps in each scenario folder.
pub const INPUT_FILE: &str = "scenario.toml";

/// The manifest kind of [`INPUT_FILE`].
pub(crate) const INPUT_KIND: &str = "scenario";

/// What an `.mp4` output or an MP4 in `diff` meets in an armsim built without the `mp4`
/// cargo feature (no OpenH264).
pub(crate) const WITHOUT_MP4: &str = "this armsim was built without MP4 (the `mp4` feature)";

/// `Ok` unless an MP4 is `wanted` and this armsim was built without the `mp4` feature:
/// the scenario check's one line for an `.mp4` output's `file`.
pub(crate) fn mp4_built(wanted: bool) -> Result<(), String> {
    if wanted && !cfg!(feature = "mp4") {
        Err(WITHOUT_MP4.to_string())
    } else {
        Ok(())
    }
}

/// Whether `name` is a manifest's file name: `manifest.json` or `manifest-K-of-N.json`.
pub(crate) fn is_manifest_name(name: &str) -> bool {
    if name == "manifest.json" {
        return true;
    }
    let Some(middle) = name
        .strip_prefix("manifest-")
        .and_then(|rest| rest.strip_suffix(".json"))
    else {
        return false;
    };
    let Some((k, n)) = middle.split_once("-of-") else {
        return false;
    };
    let number = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    number(k) && number(n)
}

/// The longest name (bytes) of a file or folder armsim writes: a file system's 255 less
/// the 13 that `diff --report`'s pictures add (`<name>.baseline.png`) and the 13 that the
/// temporary name each file is written under adds to that (`.<…>.XXXXXX.part`).
pub const MAX_NAME_BYTES: usize = 255 - 13 - 13;

/// Why `part` cannot be one component of a path inside an output folder, if it cannot:
/// empty, `.` or `..`, a `/` or `\` in it (a separator here or on Windows), a control
/// character (a line break in a name breaks every one-line message and table row), or
/// longer than [`MAX_NAME_BYTES`].
pub fn component_problem(part: &str) -> Option<&'static str> {
    if part.is_empty() {
        Some("has an empty component")
    } else if part == "." || part == ".." {
        Some("has a `.` or `..` component")
    } else if part.contains('/') {
        Some("has a `/` (a folder separator)")
    } else if part.contains('\\') {
        Some("has a backslash (armsim paths are separated by `/`)")
    } else if part.chars().any(char::is_control) {
        Some("has a control character (a line break, a tab, …)")
    } else if part.len() > MAX_NAME_BYTES {
        Some(
            "has a name longer than 229 bytes (file systems hold 255; diff --report's \
             `<name>.baseline.png` adds 13 and a temporary `.<…>.XXXXXX.part` 13 more)",
        )
    } else {
        None
    }
}

/// Checks a `/`-separated path relative to an output folder: a manifest entry's `path`,
/// or a scenario output's `file` as the manifest will list it. Not absolute, no empty,
/// `.` or `..` components, no backslashes or control characters.
pub fn check_relative(path: &str) -> Result<(), String> {
    if path.is_empty() {
        return Err("is empty".into());
    }
    if path.starts_with('/') {
        return Err("is absolute".into());
    }
    match path.split('/').find_map(component_problem) {
        Some(problem) => Err(problem.into()),
        None => Ok(()),
    }
}

/// The scenario path that names standard input (`check -`, `render -`, `simulate -`).
pub const STANDARD_INPUT: &str = "-";

/// The stem of the scenario file `path`, which names its folder in an output folder:
/// `stdin` for standard input ([`STANDARD_INPUT`]), else the file's own stem.
pub fn scenario_stem(path: &std::path::Path) -> Option<&OsStr> {
    if path.as_os_str() == STANDARD_INPUT {
        Some(OsStr::new("stdin"))
    } else {
        path.file_stem()
    }
}

/// Checks a scenario file's stem as the name of its folder inside the output folder, and
/// returns it: UTF-8, a plain name ([`component_problem`]), not hidden (`.` first: the lock
/// folder and temporary files are hidden), and none of the names the output folder itself
/// uses (`manifest.json`, `manifest-K-of-N.json`, `index.html`).
pub fn check_stem(stem: Option<&OsStr>) -> Result<String, String> {
    let Some(stem) = stem else {
        return Err("has no file name to name its output folder after".into());
    };
    let Some(text) = stem.to_str() else {
        return Err("has a name that is not UTF-8; its output folder could not be named".into());
    };
    let refuse = |why: &str| {
        Err(format!(
            "cannot name its output folder \"{}\": {why}; rename the file",
            text.escape_debug()
        ))
    };
    if let Some(problem) = component_problem(text) {
        return refuse(problem);
    }
    if text.starts_with('.') {
        return refuse("a hidden name (armsim's own files there start with `.`)");
    }
    if text == GALLERY_FILE || is_manifest_name(text) {
        return refuse("the output folder's own manifest or gallery has that name");
    }
    Ok(text.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stems_that_are_not_plain_names_are_refused() {
        for stem in ["one_joint", "arm.v2", "débattement", "a b"] {
            assert_eq!(check_stem(Some(OsStr::new(stem))).unwrap(), stem);
        }
        for stem in [
            "",
            ".",
            "..",
            ".hidden",
            ".armsim-locks",
            "manifest.json",
            "manifest-1-of-2.json",
            "index.html",
            "a\\b",
            "a/b",
            "a\nb",
            "a\u{7f}b",
        ] {
            assert!(check_stem(Some(OsStr::new(stem))).is_err(), "{stem:?}");
        }
        assert!(check_stem(None).is_err());
    }

    #[test]
    fn relative_paths_are_checked_component_by_component() {
        for path in ["a/b.png", "a/sub/c.gif", "a/.b.png"] {
            assert!(check_relative(path).is_ok(), "{path}");
        }
        for path in [
            "",
            "/etc/passwd",
            "../x.png",
            "a/../../x",
            "a//b",
            "./a",
            "a\\b",
            "a/..\\x.png",
            "a/b\nc.png",
            "a/",
        ] {
            assert!(check_relative(path).is_err(), "{path:?}");
        }
    }
}
