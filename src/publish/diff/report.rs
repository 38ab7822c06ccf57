//! The report folder of `armsim diff`: `report.json`, for each changed raster its baseline,
//! new and difference pictures (for a GIF, of the frame that differs most), and
//! `index.html`: what changed first (the identical rows folded away), then each changed
//! artifact with its pictures at full size (baseline, new and difference swapped in place,
//! or side by side), the scenario's unified diff and the values that moved. Self-contained, like the gallery: the pictures
//! are copied in, so the folder can be kept as a CI artifact on its own.

use std::path::Path;

use super::content::{Content, Vector};
use super::{Difference, Images, Status, Tolerances, counts};
use crate::publish::html::{escape, href, number};
use crate::publish::output::OutputError;

/// The report's list of differences.
pub(crate) const REPORT_FILE: &str = "report.json";

/// Writes the report of `differences` (baseline `baseline`, new `new`, tolerance
/// `tolerance`) into `folder`. Pictures a previous report there listed are removed first.
pub(crate) fn write_report(
    folder: &Path,
    differences: &mut [Difference],
    baseline: &Path,
    new: &Path,
    tolerance: Tolerances,
) -> Result<(), OutputError> {
    std::fs::create_dir_all(folder).map_err(|reason| OutputError {
        path: folder.to_path_buf(),
        reason,
    })?;
    remove_previous_pictures(folder);
    for difference in differences.iter_mut() {
        if difference.status != Status::Changed {
            continue;
        }
        let stem = format!("images/{}", difference.path);
        if let Some((a, b)) = difference.take_frames() {
            let picture = |suffix: &str, image: &image::RgbaImage| -> Result<String, OutputError> {
                let relative = format!("{stem}.{suffix}.png");
                write_inside(folder, &relative, &png(image))?;
                Ok(relative)
            };
            let diff = super::layout::difference_image(&a, &b);
            difference.images = Some(Images {
                baseline: picture("baseline", &a)?,
                new: picture("new", &b)?,
                diff: Some(picture("diff", &diff)?),
            });
        } else if difference.content == Content::Vector(Vector::Svg) {
            // Vector files are changed unless byte-equal; both are shown as they are.
            let copy = |suffix: &str, from: &Path| -> Result<String, OutputError> {
                let relative = format!("{stem}.{suffix}.svg");
                let path = from.join(&difference.path);
                let bytes = crate::publish::confined::read(
                    from,
                    &path,
                    crate::publish::confined::MAX_READ_BYTES,
                )
                .map_err(|reason| OutputError { path, reason })?;
                write_inside(folder, &relative, &bytes)?;
                Ok(relative)
            };
            difference.images = Some(Images {
                baseline: copy("baseline", baseline)?,
                new: copy("new", new)?,
                diff: None,
            });
        }
    }
    let mut json = serde_json::to_string_pretty(&*differences).unwrap_or_else(|_| "[]".into());
    json.push('\n');
    write_inside(folder, REPORT_FILE, json.as_bytes())?;
    let page = page(differences, baseline, new, tolerance);
    write_inside(folder, crate::names::GALLERY_FILE, page.as_bytes())
}

/// Writes `relative` inside `folder`, making the folders it needs, following no link
/// ([`crate::publish::output::write_inside`]).
fn write_inside(folder: &Path, relative: &str, bytes: &[u8]) -> Result<(), OutputError> {
    crate::publish::output::write_inside(folder, &folder.join(relative), bytes)
}

/// Why `folder` cannot take a report, if it cannot: it is an output folder (it has a
/// manifest), whose `index.html` is its gallery.
pub(crate) fn check_folder(folder: &Path) -> Result<(), String> {
    let named = crate::message::one_line(&folder.display().to_string()).into_owned();
    if folder.exists() && !folder.is_dir() {
        return Err(format!(
            "{named}: is a file, not a folder; choose a --report folder"
        ));
    }
    // Nor inside an output folder: its pictures would be files no manifest lists
    // (--report out/<scenario> left them there).
    let absolute = std::path::absolute(folder).unwrap_or_else(|_| folder.to_path_buf());
    for above in absolute.ancestors().skip(1) {
        // An armsim manifest (another program's manifest.json is not one).
        let listed = crate::publish::manifest::manifest_files(above).is_ok_and(|files| {
            files
                .iter()
                .any(|file| crate::publish::manifest::read_manifest(file).is_ok())
        });
        if listed {
            return Err(format!(
                "{named}: is inside the output folder {}; its pictures would be files no \
                 manifest lists; choose a --report folder outside it",
                crate::message::one_line(&above.display().to_string())
            ));
        }
    }
    match crate::publish::manifest::manifest_files(folder) {
        Ok(files) if !files.is_empty() => Err(format!(
            "{}: is an output folder (it has {}); a report there would replace its gallery \
             index.html; choose another --report folder",
            crate::message::one_line(&folder.display().to_string()),
            files[0]
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default()
        )),
        _ => Ok(()),
    }
}

fn png(image: &image::RgbaImage) -> Vec<u8> {
    let mut bytes = Vec::new();
    // Encoding an in-memory RGBA buffer to memory cannot fail.
    let _ = image.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    );
    bytes
}

/// Removes the pictures an earlier report in `folder` listed, so none is left stale.
fn remove_previous_pictures(folder: &Path) {
    let Ok(text) = crate::publish::confined::read(
        folder,
        &folder.join(REPORT_FILE),
        crate::publish::confined::MAX_READ_BYTES,
    ) else {
        return;
    };
    let Ok(entries) = serde_json::from_slice::<Vec<serde_json::Value>>(&text) else {
        return;
    };
    for entry in entries {
        for key in ["baseline", "new", "diff"] {
            if let Some(path) = entry["images"][key].as_str()
                && path.starts_with("images/")
                && !path.split('/').any(|p| p == "..")
            {
                let _ = crate::publish::confined::remove_file(folder, &folder.join(path));
            }
        }
    }
}

fn page(differences: &[Difference], baseline: &Path, new: &Path, tolerance: Tolerances) -> String {
    let mut html = crate::publish::html::head("armsim diff");
    html.push_str(&format!(
        "<p class=\"meta\">baseline <code>{}</code>, new <code>{}</code>, tolerance RMS {} on 0–255, summary tolerance {} (relative)</p>\n<p>",
        escape(&baseline.display().to_string()),
        escape(&new.display().to_string()),
        tolerance.rms,
        tolerance.summary
    ));
    let summary: Vec<String> = counts(differences)
        .into_iter()
        .map(|(status, n)| format!("<span class=\"{0}\">{0}</span>: {1}", status.name(), n))
        .collect();
    html.push_str(&summary.join(" · "));
    html.push_str("</p>\n");
    // Changed, missing and added first, then within tolerance; identical rows folded away.
    let mut sorted: Vec<&Difference> = differences.iter().collect();
    sorted.sort_by(|a, b| a.status.cmp(&b.status).then(a.path.cmp(&b.path)));
    let (identical, shown): (Vec<&Difference>, Vec<&Difference>) =
        sorted.iter().partition(|d| d.status == Status::Identical);
    const HEADER: &str =
        "<tr><th>status</th><th>artifact</th><th>kind</th><th>RMS</th><th>note</th></tr>\n";
    // What each changed scenario's input changed, by folder, for its artifacts' rows.
    let inputs: Vec<(&str, String)> = shown
        .iter()
        .filter_map(|d| Some((folder(&d.path), input_change(d.text_diff()?)?)))
        .collect();
    let input_of = |d: &Difference| {
        inputs
            .iter()
            .find(|(f, _)| d.text_diff().is_none() && *f == folder(&d.path))
            .map(|(_, change)| change.as_str())
    };
    if !shown.is_empty() {
        html.push_str("<table class=\"differences\">\n");
        html.push_str(HEADER);
        for d in &shown {
            row(&mut html, d, input_of(d));
        }
        html.push_str("</table>\n");
    }
    if !identical.is_empty() {
        html.push_str(&format!(
            "<details class=\"identical-rows\"><summary>{} identical</summary>\n<table>\n{HEADER}",
            crate::message::count(identical.len(), "artifact")
        ));
        for d in &identical {
            row(&mut html, d, None);
        }
        html.push_str("</table>\n</details>\n");
    }
    // The changed scenarios first: what the input changed, before the pictures it moved.
    let (scenarios, others): (Vec<&&Difference>, Vec<&&Difference>) = shown
        .iter()
        .filter(|d| has_section(d))
        .partition(|d| d.text_diff().is_some());
    for d in scenarios.into_iter().chain(others) {
        section(&mut html, d);
    }
    html.push_str(crate::publish::html::FOOT);
    html
}

/// Whether an artifact gets a section of its own: pictures, a scenario's diff, values.
fn has_section(d: &Difference) -> bool {
    d.images.is_some()
        || d.text_diff().is_some()
        || d.values().is_some()
        || d.layout().is_some()
        || d.legend.is_some()
        || d.warnings.is_some()
}

/// The folder of a `/`-separated artifact path ("" at the top).
fn folder(path: &str) -> &str {
    path.rsplit_once('/').map_or("", |(folder, _)| folder)
}

/// The changed lines of a scenario's unified diff in one short line: "input changed:
/// torque = 4.0 → 4.5" (a line whose key stayed shows old → new of its value), at most
/// three changes, each cut to 60 characters. None when no line changed.
pub(crate) fn input_change(text_diff: &str) -> Option<String> {
    let lines = |sign: char, file: &str| -> Vec<&str> {
        text_diff
            .lines()
            .filter(|l| l.starts_with(sign) && !l.starts_with(file))
            .map(|l| l[1..].trim())
            .filter(|l| !l.is_empty())
            .collect()
    };
    let (removed, added) = (lines('-', "---"), lines('+', "+++"));
    fn key(line: &str) -> Option<(&str, &str)> {
        line.split_once('=').map(|(k, v)| (k.trim(), v.trim()))
    }
    // Each removed `key = value` pairs with the first added line of the same key not yet
    // paired (queues by key: a search per line took 140 s for 80 000 lines).
    let mut by_key: std::collections::HashMap<&str, std::collections::VecDeque<usize>> =
        std::collections::HashMap::new();
    for (i, new) in added.iter().enumerate() {
        if let Some((k, _)) = key(new) {
            by_key.entry(k).or_default().push_back(i);
        }
    }
    let mut paired = vec![false; added.len()];
    let mut changes: Vec<String> = Vec::new();
    for old in &removed {
        let partner = key(old).and_then(|(k, _)| by_key.get_mut(k)?.pop_front());
        match partner {
            Some(i) => {
                paired[i] = true;
                let (k, a) = key(old).unwrap_or_default();
                let b = key(added[i]).map(|(_, v)| v).unwrap_or_default();
                changes.push(format!("{k} = {a} → {b}"));
            }
            None => changes.push(format!("−{old}")),
        }
    }
    changes.extend(
        added
            .iter()
            .zip(&paired)
            .filter(|(_, paired)| !**paired)
            .map(|(new, _)| format!("+{new}")),
    );
    if changes.is_empty() {
        return None;
    }
    let cut = |text: &String| {
        if text.chars().count() > 60 {
            format!("{}…", text.chars().take(59).collect::<String>())
        } else {
            text.clone()
        }
    };
    let mut shown: Vec<String> = changes.iter().take(3).map(cut).collect();
    if changes.len() > 3 {
        shown.push(format!("{} more", changes.len() - 3));
    }
    Some(format!("input changed: {}", shown.join("; ")))
}

fn row(html: &mut String, d: &Difference, input: Option<&str>) {
    let target = if has_section(d) {
        format!(
            "<a href=\"#{}\">{}</a>",
            escape(&anchor(&d.path)),
            escape(&d.path)
        )
    } else {
        escape(&d.path)
    };
    html.push_str(&format!(
        "<tr><td class=\"{0}\">{0}</td><td><code>{1}</code></td><td>{2}</td><td class=\"num\">{3}</td><td>{4}</td></tr>\n",
        d.status.name(),
        target,
        escape(d.kind.name()),
        d.rms().map(number).unwrap_or_default(),
        escape(
            &[note(d), input.unwrap_or_default().to_string()]
                .into_iter()
                .filter(|n| !n.is_empty())
                .collect::<Vec<_>>()
                .join("; ")
        )
    ));
}

/// One artifact's section: its note and layout, the pictures, the scenario's unified
/// diff, and the values that moved.
fn section(html: &mut String, d: &Difference) {
    let id = anchor(&d.path);
    html.push_str(&format!(
        "<section id=\"{}\">\n<h2><span class=\"{}\">{}</span> <code>{}</code></h2>\n<p class=\"meta\">{}</p>\n",
        escape(&id),
        d.status.name(),
        d.status.name(),
        escape(&d.path),
        escape(&note(d))
    ));
    for note in [d.layout(), d.legend.as_deref(), d.warnings.as_deref()]
        .into_iter()
        .flatten()
    {
        html.push_str(&format!("<p class=\"layout\">{}</p>\n", escape(note)));
    }
    if let Some(images) = &d.images {
        // A picture whose layout changed is best seen beside the other: the boxes moved.
        let moved = d.layout().is_some_and(|l| l.starts_with("layout changed"));
        pictures(html, &id, &d.path, images, moved);
    }
    if let Some(text) = d.text_diff() {
        unified(html, text);
    }
    if let Some(values) = d.values() {
        value_table(html, values);
    }
    html.push_str("</section>\n");
}

/// The pictures of artifact `path` (section `id`): one at a time at full size, baseline /
/// new / difference swapped by radio buttons, no script; or side by side.
fn pictures(html: &mut String, id: &str, path: &str, images: &Images, side_by_side: bool) {
    let mut pictures = vec![("baseline", &images.baseline), ("new", &images.new)];
    if let Some(diff) = &images.diff {
        pictures.push(("difference", diff));
    }
    html.push_str("<div class=\"swap\">\n");
    let mut choices: Vec<&str> = pictures.iter().map(|(label, _)| *label).collect();
    choices.push("side by side");
    // The new picture first, full size (the buttons swap it in place); both side by side
    // when the layout changed.
    let shown = if side_by_side { choices.len() - 1 } else { 1 };
    for (k, label) in choices.iter().enumerate() {
        let key = label.replace(' ', "-");
        html.push_str(&format!(
            "<input type=\"radio\" name=\"{0}\" id=\"{0}-{1}\" class=\"show-{1}\"{2}><label for=\"{0}-{1}\">{3}</label>\n",
            escape(id),
            key,
            if k == shown { " checked" } else { "" },
            label
        ));
    }
    // The pictures in a row of their own under the buttons: side by side, baseline and
    // new share it half and half, the difference under them at full width.
    html.push_str("<div class=\"pictures\">\n");
    for (label, picture) in pictures {
        let img = format!(
            "<img src=\"{}\" alt=\"{label} of {}\">",
            href(picture),
            escape(path)
        );
        // An SVG is copied as the folder holds it: shown as an image (no script runs in an
        // <img>), never linked, since opened as a page its scripts would run.
        let shown = if picture.ends_with(".svg") {
            img
        } else {
            format!(
                "<a href=\"{}\" title=\"full size\">{img}</a>",
                href(picture)
            )
        };
        html.push_str(&format!(
            "<figure class=\"{label}\">{shown}<figcaption>{label}</figcaption></figure>\n"
        ));
    }
    html.push_str("</div>\n</div>\n");
}

/// A scenario's unified diff, each line coloured by what it is.
fn unified(html: &mut String, text: &str) {
    html.push_str("<pre class=\"unified\">");
    for line in text.lines() {
        let class = if line.starts_with("+++") || line.starts_with("---") {
            "file"
        } else if line.starts_with("@@") {
            "hunk"
        } else if line.starts_with('+') {
            "add"
        } else if line.starts_with('-') {
            "del"
        } else {
            "same"
        };
        html.push_str(&format!(
            "<span class=\"{class}\">{}</span>\n",
            escape(line)
        ));
    }
    html.push_str("</pre>\n");
}

/// The values of a JSON file that moved: baseline, new and the change.
fn value_table(html: &mut String, values: &[super::values::ValueChange]) {
    html.push_str(
        "<table class=\"values\">\n<tr><th>value</th><th>baseline</th><th>new</th><th>change</th></tr>\n",
    );
    let show = |v: &Option<serde_json::Value>| {
        v.as_ref()
            .map_or_else(|| "—".to_string(), |v| escape(&v.to_string()))
    };
    for change in values {
        html.push_str(&format!(
            "<tr><td><code>{}</code></td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
            escape(&change.path),
            show(&change.old),
            show(&change.new),
            escape(&change.change().unwrap_or_default())
        ));
    }
    html.push_str("</table>\n");
}

fn anchor(path: &str) -> String {
    crate::publish::html::id("artifact-", path)
}

/// What a reader is told beside the status: the frame, or why it was not compared.
pub fn note(d: &Difference) -> String {
    let mut parts = Vec::new();
    if let Some(frame) = d.frame()
        && d.status != Status::Identical
    {
        parts.push(format!("frame {frame} differs most"));
    }
    if let Some(reason) = d.reason() {
        parts.push(reason.to_string());
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::input_change;

    #[test]
    fn the_input_change_pairs_lines_by_key_and_stays_short() {
        let diff = "--- baseline/a/scenario.toml\n+++ new/a/scenario.toml\n@@ -1,3 +1,3 @@\n title = \"x\"\n-torque = 4.0\n+torque = 4.5\n+fps = 30\n";
        assert_eq!(
            input_change(diff).as_deref(),
            Some("input changed: torque = 4.0 → 4.5; +fps = 30")
        );
        assert_eq!(input_change("--- a\n+++ b\n same\n"), None);
    }
}
