//! The layout of `src/`: the stages import one way, and no two files import each other in a
//! circle. Reads the sources (not the compiled crate), so it sees `use crate::…`,
//! `super::…` and inline `crate::x::y` paths outside comments and `mod tests`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The top-level modules, lowest first: each may use only those before it (and itself).
/// `scenario` builds models, so it comes after the physics it names; `simulate` reads
/// `analysis::rotation`, so it comes after the analyses; `render` writes through `publish`.
const STAGES: &[&str] = &[
    "message",
    "deadline",
    "names",
    "numbers",
    "geometry",
    "polyline",
    "expr",
    "arm",
    "drive",
    "ode",
    "trajectory",
    "model",
    "scenario",
    "analysis",
    "simulate",
    "env",
    "publish",
    "draw",
    "encode",
    "render",
    "cli",
];

/// A source file's module path (`src/render/run.rs` → `["render", "run"]`).
type Module = Vec<String>;

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

fn module_of(src: &Path, file: &Path) -> Module {
    let relative = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Module = relative
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

/// The code of a file without comments and without its `#[cfg(test)] mod tests` (test
/// code may reach anywhere).
fn code(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        if line == "#[cfg(test)]"
            && lines
                .peek()
                .is_some_and(|next| next.starts_with("mod tests"))
        {
            break;
        }
        let line = match line.find("//") {
            Some(at) => &line[..at],
            None => line,
        };
        out.push_str(line);
        out.push('\n');
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Every path a `use` tree or an inline path starting at `text` names, `{a, b::c}` groups
/// expanded: `["a"]`, `["b", "c"]`.
fn tree(text: &[char], at: &mut usize, prefix: &[String], out: &mut Vec<Vec<String>>) {
    let mut path = prefix.to_vec();
    loop {
        while *at < text.len() && text[*at].is_whitespace() {
            *at += 1;
        }
        if *at < text.len() && text[*at] == '{' {
            *at += 1;
            loop {
                tree(text, at, &path, out);
                while *at < text.len() && text[*at].is_whitespace() {
                    *at += 1;
                }
                match text.get(*at) {
                    Some(',') => *at += 1,
                    Some('}') => {
                        *at += 1;
                        return;
                    }
                    _ => return,
                }
                while *at < text.len() && text[*at].is_whitespace() {
                    *at += 1;
                }
                if text.get(*at) == Some(&'}') {
                    *at += 1;
                    return;
                }
            }
        }
        let start = *at;
        while *at < text.len() && is_ident(text[*at]) {
            *at += 1;
        }
        if start == *at {
            out.push(path);
            return;
        }
        path.push(text[start..*at].iter().collect());
        if text.get(*at) == Some(&':') && text.get(*at + 1) == Some(&':') {
            *at += 2;
        } else {
            out.push(path);
            return;
        }
    }
}

/// The paths `code` names from the crate root, resolved from `module`.
fn paths(code: &str, module: &Module) -> Vec<Vec<String>> {
    let text: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts_word = i == 0 || !(is_ident(text[i - 1]) || text[i - 1] == ':');
        if starts_word && is_ident(text[i]) {
            let start = i;
            while i < text.len() && is_ident(text[i]) {
                i += 1;
            }
            let word: String = text[start..i].iter().collect();
            let follows = text.get(i) == Some(&':') && text.get(i + 1) == Some(&':');
            if !follows || !matches!(word.as_str(), "crate" | "super" | "self") {
                continue;
            }
            let mut base = match word.as_str() {
                "crate" => Vec::new(),
                "self" => module.clone(),
                _ => module[..module.len().saturating_sub(1)].to_vec(),
            };
            i += 2;
            // super::super::…
            while text[i..].starts_with(&['s', 'u', 'p', 'e', 'r', ':', ':']) {
                base.pop();
                i += 7;
            }
            tree(&text, &mut i, &base, &mut out);
        } else {
            i += 1;
        }
    }
    out
}

struct Crate {
    /// Each file's module and the modules its code uses (the longest existing prefix of
    /// each path), edges between a module and its own descendants left out: a `mod.rs`
    /// declares and re-exports its children.
    uses: BTreeMap<Module, BTreeSet<Module>>,
}

fn read_crate() -> Crate {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let texts: Vec<(Module, String)> = files
        .iter()
        .map(|f| (module_of(&src, f), std::fs::read_to_string(f).unwrap()))
        .collect();
    let modules: BTreeSet<Module> = texts.iter().map(|(m, _)| m.clone()).collect();
    let mut uses = BTreeMap::new();
    for (module, text) in &texts {
        let mut used = BTreeSet::new();
        for path in paths(&code(text), module) {
            let Some(target) = (1..=path.len())
                .rev()
                .map(|n| path[..n].to_vec())
                .find(|p| modules.contains(p))
            else {
                continue;
            };
            if target.starts_with(module) || module.starts_with(&target) {
                continue;
            }
            used.insert(target);
        }
        uses.insert(module.clone(), used);
    }
    Crate { uses }
}

#[test]
fn stages_import_only_earlier_stages() {
    let krate = read_crate();
    let mut wrong = Vec::new();
    for (module, used) in &krate.uses {
        let Some(top) = module.first() else { continue };
        let Some(floor) = STAGES.iter().position(|s| s == top) else {
            wrong.push(format!("src/{top}: not in STAGES; give it its place"));
            continue;
        };
        for target in used {
            let at = STAGES.iter().position(|s| *s == target[0]);
            if at.is_none_or(|at| at > floor) {
                wrong.push(format!(
                    "{} uses {}, a later stage",
                    module.join("::"),
                    target.join("::")
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn no_files_import_each_other_in_a_circle() {
    let krate = read_crate();
    // Depth-first search; a grey node met again closes a circle.
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        Grey,
        Black,
    }
    fn visit(
        node: &Module,
        krate: &Crate,
        marks: &mut BTreeMap<Module, Mark>,
        stack: &mut Vec<Module>,
        circles: &mut Vec<String>,
    ) {
        marks.insert(node.clone(), Mark::Grey);
        stack.push(node.clone());
        for next in krate.uses.get(node).into_iter().flatten() {
            match marks.get(next) {
                Some(Mark::Grey) => {
                    let from = stack.iter().position(|m| m == next).unwrap();
                    let names: Vec<String> = stack[from..]
                        .iter()
                        .chain([next])
                        .map(|m| m.join("::"))
                        .collect();
                    circles.push(names.join(" → "));
                }
                Some(Mark::Black) => {}
                None => visit(next, krate, marks, stack, circles),
            }
        }
        stack.pop();
        marks.insert(node.clone(), Mark::Black);
    }
    let mut marks = BTreeMap::new();
    let mut circles = Vec::new();
    for node in krate.uses.keys() {
        if !marks.contains_key(node) {
            visit(node, &krate, &mut marks, &mut Vec::new(), &mut circles);
        }
    }
    assert!(circles.is_empty(), "{}", circles.join("\n"));
}

#[test]
fn the_scanner_sees_grouped_and_relative_paths() {
    let module: Module = vec!["render".into(), "frame".into()];
    let found = paths(
        "use crate::{a::b, c::{d, e}};\nuse super::run::{x, y};\nlet v = crate::f::g(1);\n",
        &module,
    );
    let want: Vec<Vec<String>> = [
        vec!["a", "b"],
        vec!["c", "d"],
        vec!["c", "e"],
        vec!["render", "run", "x"],
        vec!["render", "run", "y"],
        vec!["f", "g"],
    ]
    .iter()
    .map(|p| p.iter().map(|s| s.to_string()).collect())
    .collect();
    assert_eq!(found, want);
}
