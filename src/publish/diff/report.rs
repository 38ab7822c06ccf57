//! The report folder of `armsim diff`: `report.json`, for each changed raster its baseline,
//! new and difference pictures (for a GIF, of the frame that differs most), and
//! `index.html` showing them side by side. Self-contained, like the gallery: the pictures
//! are copied in, so the folder can be kept as a CI artifact on its own.

use std::path::Path;

use super::{Difference, Images, Status, counts};
use crate::publish::html::{escape, href, number};
use crate::publish::output::OutputError;

/// The report's list of differences.
pub const REPORT_FILE: &str = "report.json";

/// Writes the report of `differences` (baseline `baseline`, new `new`, tolerance
/// `tolerance`) into `folder`. Pictures a previous report there listed are removed first.
pub fn write_report(
    folder: &Path,
    differences: &mut [Difference],
    baseline: &Path,
    new: &Path,
    tolerance: f64,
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
        if let Some((a, b)) = difference.frames.take() {
            let picture = |suffix: &str, image: &image::RgbaImage| -> Result<String, OutputError> {
                let relative = format!("{stem}.{suffix}.png");
                write_inside(folder, &relative, &png(image))?;
                Ok(relative)
            };
            let diff = super::raster::difference_image(&a, &b);
            difference.images = Some(Images {
                baseline: picture("baseline", &a)?,
                new: picture("new", &b)?,
                diff: Some(picture("diff", &diff)?),
            });
        } else if difference.path.to_ascii_lowercase().ends_with(".svg") {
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
pub fn check_folder(folder: &Path) -> Result<(), String> {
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

fn page(differences: &[Difference], baseline: &Path, new: &Path, tolerance: f64) -> String {
    let mut html = crate::publish::html::head("armsim diff");
    html.push_str(&format!(
        "<p class=\"meta\">baseline <code>{}</code>, new <code>{}</code>, tolerance RMS {} on 0–255</p>\n<p>",
        escape(&baseline.display().to_string()),
        escape(&new.display().to_string()),
        tolerance
    ));
    let summary: Vec<String> = counts(differences)
        .into_iter()
        .map(|(status, n)| format!("<span class=\"{0}\">{0}</span>: {1}", status.name(), n))
        .collect();
    html.push_str(&summary.join(" · "));
    html.push_str("</p>\n<table>\n<tr><th>status</th><th>artifact</th><th>kind</th><th>RMS</th><th>note</th></tr>\n");
    let mut sorted: Vec<&Difference> = differences.iter().collect();
    sorted.sort_by(|a, b| a.status.cmp(&b.status).then(a.path.cmp(&b.path)));
    for d in &sorted {
        let target = if d.images.is_some() {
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
            escape(&d.kind),
            d.rms.map(number).unwrap_or_default(),
            escape(&note(d))
        ));
    }
    html.push_str("</table>\n");
    for d in sorted.iter().filter(|d| d.images.is_some()) {
        let Some(images) = &d.images else { continue };
        html.push_str(&format!(
            "<section id=\"{}\">\n<h2><code>{}</code></h2>\n<p class=\"meta\">{}</p>\n<div class=\"side-by-side\">\n",
            escape(&anchor(&d.path)),
            escape(&d.path),
            escape(&note(d))
        ));
        let mut pictures = vec![("baseline", &images.baseline), ("new", &images.new)];
        if let Some(diff) = &images.diff {
            pictures.push(("difference", diff));
        }
        for (label, path) in pictures {
            html.push_str(&format!(
                "<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1} of {2}\"></a><figcaption>{1}</figcaption></figure>\n",
                href(path),
                label,
                escape(&d.path)
            ));
        }
        html.push_str("</div>\n</section>\n");
    }
    html.push_str(crate::publish::html::FOOT);
    html
}

fn anchor(path: &str) -> String {
    format!("artifact-{}", path.replace(['/', ' '], "-"))
}

/// What a reader is told beside the status: the frame, or why it was not compared.
pub fn note(d: &Difference) -> String {
    let mut parts = Vec::new();
    if let Some(frame) = d.frame
        && d.status != Status::Identical
    {
        parts.push(format!("frame {frame} differs most"));
    }
    if let Some(reason) = &d.reason {
        parts.push(reason.clone());
    }
    parts.join("; ")
}
