//! docs/quickstart.md's commands, run as written in a temporary folder (issue 33 item 1): a
//! stale quick start fails here. Its ```toml blocks are saved under the name their first
//! line gives (`# my_arm.toml: …`); each line of its ```sh blocks that starts with
//! `armsim ` runs with this build's binary (`cargo install` is left to the reader), from
//! the folder, with the shipped scenarios beside it.

use std::path::Path;

use crate::common::armsim;

/// The fenced blocks of `markdown`: (language, lines).
fn blocks(markdown: &str) -> Vec<(String, Vec<String>)> {
    let mut found = Vec::new();
    let mut open: Option<(String, Vec<String>)> = None;
    for line in markdown.lines() {
        match (line.strip_prefix("```"), open.take()) {
            (Some(_), Some(block)) => found.push(block),
            (Some(language), None) => open = Some((language.trim().to_owned(), Vec::new())),
            (None, Some(mut block)) => {
                block.1.push(line.to_owned());
                open = Some(block);
            }
            (None, None) => {}
        }
    }
    found
}

/// A command line split as a POSIX shell splits words with single quotes.
fn words(line: &str) -> Vec<String> {
    let mut words = Vec::new();
    let (mut word, mut quoted, mut started) = (String::new(), false, false);
    for c in line.chars() {
        match c {
            '\'' => {
                quoted = !quoted;
                started = true;
            }
            c if c.is_whitespace() && !quoted => {
                if started {
                    words.push(std::mem::take(&mut word));
                    started = false;
                }
            }
            c => {
                word.push(c);
                started = true;
            }
        }
    }
    if started {
        words.push(word);
    }
    words
}

#[test]
fn quick_start_words_split_as_a_shell_splits_them() {
    assert_eq!(
        words("armsim render a.toml --set 'title=My arm' --out  out"),
        [
            "armsim",
            "render",
            "a.toml",
            "--set",
            "title=My arm",
            "--out",
            "out"
        ]
    );
}

#[test]
fn the_quick_start_runs_as_written() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("docs/quickstart.md")).unwrap();
    assert!(text.lines().count() <= 80, "the quick start is one page");
    let folder = tempfile::tempdir().unwrap();
    let here = folder.path();
    std::fs::create_dir(here.join("scenarios")).unwrap();
    for entry in std::fs::read_dir(root.join("scenarios")).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(
            &path,
            here.join("scenarios").join(path.file_name().unwrap()),
        )
        .unwrap();
    }
    let mut commands = 0;
    for (language, lines) in blocks(&text) {
        match language.as_str() {
            "toml" => {
                let name = lines[0]
                    .strip_prefix("# ")
                    .and_then(|l| l.split(':').next())
                    .expect("a toml block names its file on its first line");
                std::fs::write(here.join(name), lines.join("\n") + "\n").unwrap();
            }
            "sh" => {
                for line in lines.iter().filter(|l| l.starts_with("armsim ")) {
                    let words = words(line);
                    let output = armsim()
                        .current_dir(here)
                        .args(&words[1..])
                        .output()
                        .unwrap();
                    let code = output.status.code();
                    // `diff` says so when something changed (exit 1).
                    let expected = if words[1] == "diff" { Some(1) } else { Some(0) };
                    assert_eq!(
                        code,
                        expected,
                        "{line}\n{}",
                        String::from_utf8_lossy(&output.stderr)
                    );
                    commands += 1;
                }
            }
            _ => {}
        }
    }
    assert!(commands >= 8, "{commands} commands");
    for made in [
        "out/damped_driven/arm.gif",
        "out/index.html",
        "out/my_arm/arm.gif",
        "out/my_arm/series.pdf",
        "new/my_arm/arm.mp4",
        "report/index.html",
    ] {
        assert!(here.join(made).is_file(), "{made} was not made");
    }
}
