//! GitHub-flavoured Markdown summaries of a render and of a diff, for
//! `$GITHUB_STEP_SUMMARY` (or a merge request note): `--markdown FILE` appends them.

use std::io::Write;
use std::path::Path;

use crate::message::count;
use crate::publish::diff::report::note;
use crate::publish::diff::{Difference, Status, Tolerances, counts};
use crate::publish::gallery::{Card, is_shown};
use crate::publish::html::{number, size};
use crate::publish::output::OutputError;

/// `text` safe in a table cell: read as the words it is, never as Markdown. Line breaks
/// become spaces, HTML-significant `<` / `&` entities (GitHub renders inline HTML), and the
/// punctuation of links, images, emphasis and code is backslash-escaped (a title
/// `![x](http://…)` or `[x](javascript:…)` showed an image or a link).
fn cell(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '\n' | '\r' => out.push(' '),
            '|' | '\\' | '[' | ']' | '(' | ')' | '!' | '*' | '_' | '`' | '~' => {
                out.push('\\');
                out.push(c);
            }
            c => out.push(c),
        }
    }
    out
}

/// Inline code in a table cell (backticks inside are replaced, they cannot be escaped; a
/// line break or other control character, which would end the row, is shown as `\n`, …).
fn code(text: &str) -> String {
    let text: String = text
        .chars()
        .map(|c| match c {
            '`' => "'".to_string(),
            '|' => "\\|".to_string(),
            c if c.is_control() => c.escape_default().to_string(),
            c => c.to_string(),
        })
        .collect();
    format!("`{text}`")
}

/// Why `--markdown FILE` must not be appended to, if it must not: it is the manifest or
/// the gallery (`index.html`) of an output folder: of one of `folders` (the command's own,
/// which may not have a manifest yet) or of any folder holding a manifest.
pub(crate) fn check_target(file: &Path, folders: &[&Path]) -> Result<(), String> {
    if file == Path::new("-") {
        return Ok(());
    }
    let Some(name) = file.file_name().and_then(|n| n.to_str()) else {
        return Ok(());
    };
    let manifest = crate::names::is_manifest_name(name);
    if !manifest && name != crate::names::GALLERY_FILE {
        return Ok(());
    }
    let parent = match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let same = |folder: &Path| {
        crate::publish::confined::is_within(folder, parent)
            && crate::publish::confined::is_within(parent, folder)
    };
    let output_folder = folders.iter().any(|f| same(f))
        || crate::publish::manifest::manifest_files(parent).is_ok_and(|files| !files.is_empty());
    if output_folder {
        let what = if manifest { "manifest" } else { "gallery" };
        return Err(format!(
            "{}: is an output folder's {what}; --markdown would corrupt it; choose another file",
            crate::message::one_line(&file.display().to_string())
        ));
    }
    Ok(())
}

/// The summary of a render into `out`: one row per scenario of the folder's manifests, then
/// the problems, if any.
pub(crate) fn render_summary(out: &Path, cards: &[Card], problems: &[String]) -> String {
    let files: usize = cards.iter().map(|c| c.artifacts.len()).sum();
    let mut md = format!(
        "### armsim render: {}, {} in `{}`\n\n",
        count(cards.len(), "scenario"),
        count(files, "file"),
        out.display().to_string().replace('`', "'")
    );
    if !cards.is_empty() {
        md.push_str("| Scenario | Model | Terminal velocity (rad/s) | Steady rotation | Energy (J) | Files |\n");
        md.push_str("| --- | --- | ---: | --- | --- | --- |\n");
    }
    for card in cards {
        let (model, velocity, rotation, energy) = match &card.summary {
            Some(s) => (
                s.model.clone(),
                s.joints
                    .iter()
                    .map(|j| number(j.terminal_velocity))
                    .collect::<Vec<_>>()
                    .join(", "),
                s.joints
                    .iter()
                    .map(|j| {
                        j.rotation.map_or("none".to_string(), |(mean, period)| {
                            format!("{} rad/s, T = {} s", number(mean), number(period))
                        })
                    })
                    .collect::<Vec<_>>()
                    .join(", "),
                format!("{} → {}", number(s.energy.0), number(s.energy.1)),
            ),
            None => Default::default(),
        };
        let files: Vec<String> = card
            .artifacts
            .iter()
            .filter(|a| a.kind != crate::publish::manifest::ArtifactKind::Summary)
            .map(|a| {
                let mut what = if is_shown(&a.path) {
                    format!("{}×{}, ", a.width, a.height)
                } else {
                    String::new()
                };
                if let Some(frames) = a.frames {
                    what.push_str(&format!("{frames} frames, "));
                }
                if let Some(duration) = a.duration {
                    what.push_str(&format!("{} s, ", number(duration)));
                }
                format!("{} ({what}{})", code(a.file_name()), size(a.bytes))
            })
            .collect();
        md.push_str(&format!(
            "| {}<br>{} | {} | {} | {} | {} | {} |\n",
            cell(&card.title()),
            code(&card.scenario),
            cell(&model),
            velocity,
            rotation,
            energy,
            files.join("<br>")
        ));
    }
    problems_list(&mut md, problems);
    md.push('\n');
    md
}

/// The summary of a diff: the counts, then a row for every artifact that is not identical.
pub(crate) fn diff_summary(differences: &[Difference], tolerance: Tolerances) -> String {
    let counts = counts(differences);
    let failed = differences.iter().any(|d| d.status.fails());
    let line: Vec<String> = counts
        .iter()
        .map(|(status, n)| format!("{} {n}", status.name()))
        .collect();
    let images_failed = differences
        .iter()
        .any(|d| d.status.fails() && (d.rms().is_some() || d.images.is_some()));
    let mut md = format!(
        "### armsim diff: {}\n\n{} (tolerance: RMS {} on 0–255; summary: {} relative)\n\n",
        if images_failed {
            "images changed"
        } else if failed {
            "files changed"
        } else {
            "no image changed"
        },
        line.join(" · "),
        tolerance.rms,
        tolerance.summary
    );
    let mut shown: Vec<&Difference> = differences
        .iter()
        .filter(|d| d.status != Status::Identical)
        .collect();
    shown.sort_by(|a, b| a.status.cmp(&b.status).then(a.path.cmp(&b.path)));
    if !shown.is_empty() {
        md.push_str(
            "| Status | Artifact | Kind | RMS | Note |\n| --- | --- | --- | ---: | --- |\n",
        );
        for d in &shown {
            md.push_str(&format!(
                "| {} | {} | {} | {} | {} |\n",
                if d.status.fails() {
                    format!("**{}**", d.status.name())
                } else {
                    d.status.name().to_string()
                },
                code(&d.path),
                cell(d.kind.name()),
                d.rms().map(number).unwrap_or_default(),
                cell(&note(d))
            ));
        }
        md.push('\n');
        for d in shown {
            explained(&mut md, d);
        }
    }
    md.push('\n');
    md
}

/// What changed inside one artifact: the layout and legend notes, the scenario's unified diff (a
/// `diff` code block) and each value that moved, old → new.
fn explained(md: &mut String, d: &Difference) {
    let notes: Vec<&str> = [d.layout(), d.legend.as_deref(), d.warnings.as_deref()]
        .into_iter()
        .flatten()
        .collect();
    if notes.is_empty() && d.text_diff().is_none() && d.values().is_none() {
        return;
    }
    md.push_str(&format!("**{}**", code(&d.path)));
    if !notes.is_empty() {
        md.push_str(&format!(": {}", cell(&notes.join("; "))));
    }
    md.push_str("\n\n");
    if let Some(text) = d.text_diff() {
        let fence = fence(text);
        md.push_str(&format!("{fence}diff\n{text}{fence}\n\n"));
    }
    if let Some(values) = d.values() {
        for change in values {
            md.push_str(&format!("- {}\n", cell(&change.line()).replace('`', "'")));
        }
        md.push('\n');
    }
}

/// A code fence longer than any run of backticks in `text`, so that none ends it.
fn fence(text: &str) -> String {
    let mut longest = 0;
    let mut run = 0;
    for c in text.chars() {
        run = if c == '`' { run + 1 } else { 0 };
        longest = longest.max(run);
    }
    "`".repeat((longest + 1).max(3))
}

fn problems_list(md: &mut String, problems: &[String]) {
    if problems.is_empty() {
        return;
    }
    // Warnings (`warning: …`) are counted apart: they do not fail the render.
    let warnings = problems
        .iter()
        .filter(|p| p.starts_with("warning: "))
        .count();
    let heading = match (problems.len() - warnings, warnings) {
        (errors, 0) => count(errors, "problem"),
        (0, warnings) => count(warnings, "warning"),
        (errors, warnings) => format!(
            "{}, {}",
            count(errors, "problem"),
            count(warnings, "warning")
        ),
    };
    md.push_str(&format!("\n**{heading}:**\n\n"));
    // Each as code: read as written, whatever the file or title it quotes holds.
    for problem in problems {
        md.push_str(&format!("- {}\n", span(problem)));
    }
}

/// `text` as an inline code span on one line: delimited by one backtick more than its
/// longest run of them, with a space inside each end (GitHub strips one), so nothing in
/// it (links, emphasis, HTML) is read as Markdown.
fn span(text: &str) -> String {
    let text = crate::message::one_line(text);
    let (mut longest, mut run) = (0, 0);
    for c in text.chars() {
        run = if c == '`' { run + 1 } else { 0 };
        longest = longest.max(run);
    }
    let ticks = "`".repeat(longest + 1);
    format!("{ticks} {text} {ticks}")
}

/// Appends `text` to `path` (created if missing), as `>> "$GITHUB_STEP_SUMMARY"` would;
/// `-` is standard output.
pub(crate) fn append(path: &Path, text: &str) -> Result<(), OutputError> {
    let fail = |reason| OutputError {
        path: path.to_path_buf(),
        reason,
    };
    if path == Path::new("-") {
        let mut out = std::io::stdout().lock();
        return out
            .write_all(text.as_bytes())
            .and_then(|()| out.flush())
            .map_err(fail);
    }
    let mut file = crate::publish::output::open_without_waiting(
        std::fs::OpenOptions::new().create(true).append(true),
        path,
    )
    .map_err(fail)?;
    file.write_all(text.as_bytes()).map_err(fail)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_cannot_break_the_table() {
        assert_eq!(cell("a | b\nc <i>"), "a \\| b c &lt;i>");
        assert_eq!(
            cell("![x](http://e/p.png)"),
            "\\!\\[x\\]\\(http://e/p.png\\)"
        );
        assert_eq!(
            cell("[x](javascript:alert(1))"),
            "\\[x\\]\\(javascript:alert\\(1\\)\\)"
        );
        assert_eq!(
            cell("*a* _b_ `c` ~d~ \\"),
            "\\*a\\* \\_b\\_ \\`c\\` \\~d\\~ \\\\"
        );
        assert_eq!(code("x`y|z"), "`x'y\\|z`");
        assert_eq!(code("a\nb.png"), "`a\\nb.png`");
        assert_eq!(fence("a ``` b ````x"), "`````");
        assert_eq!(fence("plain"), "```");
        assert_eq!(span("a `b` [c](d)"), "`` a `b` [c](d) ``");
        assert_eq!(span("plain"), "` plain `");
    }
}
