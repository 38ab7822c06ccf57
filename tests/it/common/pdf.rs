//! Reading PDFs with poppler's tools, for the tests that check the words a PDF holds and
//! where they stand.

use std::path::Path;
use std::process::Command;

/// Whether a poppler tool can be run; under `CI=true` a missing tool fails the test.
pub fn available(tool: &str) -> bool {
    super::tool_available(tool, "-v", "poppler-utils")
}

/// A word of `pdftotext -bbox`: its text and box (pt, y down).
#[derive(Debug)]
pub struct Word {
    pub text: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
}

/// The page size (pt) and words of a PDF, read by poppler.
pub fn words(pdf: &Path) -> ((f64, f64), Vec<Word>) {
    let output = Command::new("pdftotext")
        .arg("-bbox")
        .arg(pdf)
        .arg("-")
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let html = String::from_utf8(output.stdout).unwrap();
    let attribute = |tag: &str, name: &str| -> f64 {
        let start = tag.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        let end = start + tag[start..].find('"').unwrap();
        tag[start..end].parse().unwrap()
    };
    let page = html.find("<page").map(|at| &html[at..]).unwrap();
    let page_size = (attribute(page, "width"), attribute(page, "height"));
    let mut found = Vec::new();
    for piece in html.split("<word ").skip(1) {
        let (tag, rest) = piece.split_once('>').unwrap();
        let text = rest.split_once("</word>").unwrap().0;
        let text = text.replace("&amp;", "&").replace("&lt;", "<");
        found.push(Word {
            text,
            x: (attribute(tag, "xMin"), attribute(tag, "xMax")),
            y: (attribute(tag, "yMin"), attribute(tag, "yMax")),
        });
    }
    (page_size, found)
}
