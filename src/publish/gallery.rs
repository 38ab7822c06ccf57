//! The gallery: `index.html` in an output folder, one section per scenario of every
//! manifest there, with each image shown and every other file linked. Self-contained:
//! inline CSS, no script, nothing fetched, links relative to the folder.

use std::path::{Path, PathBuf};

use crate::message::count;
use crate::names::GALLERY_FILE;
use crate::publish::html::{escape, href, number, size};
use crate::publish::manifest::{Artifact, ArtifactKind, ManifestError, read_folder};
use crate::publish::output::{OutputError, write_inside};

/// One scenario as the gallery and the Markdown summary show it.
#[derive(Debug, Clone, Default)]
pub struct Card {
    /// The scenario file, as manifests name it.
    pub scenario: String,
    /// The scenario folder, relative to the output folder.
    pub folder: String,
    /// What `summary.json` says, when the render wrote one.
    pub summary: Option<KeyNumbers>,
    /// Every file of the scenario, in manifest order.
    pub artifacts: Vec<Artifact>,
    /// A sweep's jumps, from the `*.jumps.json` beside its CSV, when it has one.
    pub jumps: Option<SweepJumps>,
}

/// A sweep's jumps as its `*.jumps.json` gives them.
#[derive(Debug, Clone, Default)]
pub struct SweepJumps {
    /// The swept parameter's unit ("N·m").
    pub unit: String,
    /// Each jump: its pass ("up", "down") and the two consecutive parameter values it
    /// falls between, lower first, in `unit`.
    pub jumps: Vec<(String, [f64; 2])>,
}

impl Card {
    /// The scenario's title, or its folder's name when it has none.
    pub fn title(&self) -> String {
        self.summary
            .as_ref()
            .and_then(|s| s.title.clone())
            .unwrap_or_else(|| self.folder.clone())
    }
}

/// The numbers of a run a reader looks for first, from `summary.json`.
#[derive(Debug, Clone, Default)]
pub struct KeyNumbers {
    pub title: Option<String>,
    pub model: String,
    pub frames: u64,
    /// s.
    pub(crate) end_time: f64,
    /// Per joint: terminal velocity (rad/s) and the steady rotation's mean velocity (rad/s)
    /// and period (s) when the run ends in one.
    pub joints: Vec<JointNumbers>,
    /// J, at the start and at the end.
    pub energy: (f64, f64),
    /// θ*, rad, and whether each is stable, where the summary lists them (one-joint arms
    /// under a constant torque).
    pub equilibria: Vec<(f64, bool)>,
}

#[derive(Debug, Clone, Default)]
pub struct JointNumbers {
    /// The mean velocity over the scenario's window, rad/s: only a steady rotation's
    /// speed when `rotation` is set, otherwise Δθ/window and not shown.
    pub terminal_velocity: f64,
    /// The velocity at the end, rad/s (NaN when the summary has none).
    pub final_velocity: f64,
    pub rotation: Option<(f64, f64)>,
    /// The absolute angle at the end, rad (NaN when the summary has none).
    pub final_angle: f64,
    /// The joint's own angle at the end, θᵢ − θᵢ₋₁, rad, where the summary has it.
    pub joint_angle: Option<f64>,
}

/// What writing the gallery did.
#[derive(Debug, Clone, Default)]
pub struct GalleryReport {
    /// The file written (none when the folder has no manifest).
    pub path: Option<PathBuf>,
    pub cards: Vec<Card>,
}

/// Pictures wider than this, px (as the manifest gives them), span the whole row of the
/// grid: a column is at least 640 px, so two columns would shrink them below half.
pub(crate) const WIDE_PX: u32 = 1000;

/// Whether an artifact is shown as an image (GIF, PNG or APNG, SVG) rather than linked.
pub(crate) fn is_image(path: &str) -> bool {
    let lower = path.to_ascii_lowercase();
    [".png", ".gif", ".svg"].iter().any(|e| lower.ends_with(e))
}

/// Whether an artifact is shown as a video (MP4), in a `<video>` element.
pub(crate) fn is_video(path: &str) -> bool {
    path.to_ascii_lowercase().ends_with(".mp4")
}

/// Whether an artifact is shown (an image or a video) rather than linked.
pub(crate) fn is_shown(path: &str) -> bool {
    is_image(path) || is_video(path)
}

/// The scenarios of every manifest in `out`, sorted by scenario file.
pub fn collect(out: &Path) -> Result<Vec<Card>, ManifestError> {
    let mut cards: Vec<Card> = Vec::new();
    for artifact in read_folder(out)? {
        let folder = artifact.folder().to_string();
        match cards.iter_mut().find(|c| c.folder == folder) {
            Some(card) => card.artifacts.push(artifact),
            None => cards.push(Card {
                scenario: artifact.scenario.clone(),
                folder,
                summary: None,
                artifacts: vec![artifact],
                jumps: None,
            }),
        }
    }
    for card in &mut cards {
        // The JSON of the card's first artifact that `wanted` picks, if it reads and parses.
        let json = |wanted: &dyn Fn(&Artifact) -> bool| -> Option<serde_json::Value> {
            let artifact = card.artifacts.iter().find(|a| wanted(a))?;
            let bytes = crate::publish::confined::read(
                out,
                &out.join(&artifact.path),
                crate::publish::confined::MAX_READ_BYTES,
            )
            .ok()?;
            serde_json::from_slice(&bytes).ok()
        };
        card.summary = json(&|a| a.kind == ArtifactKind::Summary).map(|json| key_numbers(&json));
        card.jumps = json(&|a| a.kind == ArtifactKind::Data && a.path.ends_with(".jumps.json"))
            .and_then(|json| sweep_jumps(&json));
    }
    cards.sort_by(|a, b| a.scenario.cmp(&b.scenario).then(a.folder.cmp(&b.folder)));
    Ok(cards)
}

fn key_numbers(json: &serde_json::Value) -> KeyNumbers {
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    KeyNumbers {
        title: json["title"].as_str().map(str::to_string),
        model: json["model"].as_str().unwrap_or_default().to_string(),
        frames: json["frames"].as_u64().unwrap_or_default(),
        end_time: f(&json["end_time"]),
        joints: json["joints"]
            .as_array()
            .map(|joints| {
                joints
                    .iter()
                    .map(|joint| JointNumbers {
                        terminal_velocity: f(&joint["terminal_velocity"]),
                        final_velocity: f(&joint["final_velocity"]),
                        final_angle: f(&joint["final_angle"]),
                        joint_angle: joint["joint_angle"].as_f64(),
                        rotation: joint["rotation"].is_object().then(|| {
                            (
                                f(&joint["rotation"]["mean_velocity"]),
                                f(&joint["rotation"]["period"]),
                            )
                        }),
                    })
                    .collect()
            })
            .unwrap_or_default(),
        energy: (f(&json["energy"]["initial"]), f(&json["energy"]["final"])),
        equilibria: json["equilibria"]
            .as_array()
            .map(|all| {
                all.iter()
                    .filter_map(|e| Some((e["angle"].as_f64()?, e["stable"].as_bool()?)))
                    .collect()
            })
            .unwrap_or_default(),
    }
}

fn sweep_jumps(json: &serde_json::Value) -> Option<SweepJumps> {
    let jumps = json["jumps"]
        .as_array()?
        .iter()
        .filter_map(|jump| {
            Some((
                jump["direction"].as_str()?.to_string(),
                [jump["bracket"][0].as_f64()?, jump["bracket"][1].as_f64()?],
            ))
        })
        .collect();
    Some(SweepJumps {
        unit: json["unit"].as_str().unwrap_or_default().to_string(),
        jumps,
    })
}

/// Rebuilds `out/index.html` from every manifest in `out`, atomically. A folder without a
/// manifest gets no gallery.
pub(crate) fn write_gallery(out: &Path) -> Result<GalleryReport, GalleryError> {
    let cards = match collect(out) {
        Ok(cards) => cards,
        Err(ManifestError::None { .. }) => return Ok(GalleryReport::default()),
        Err(error) => return Err(error.into()),
    };
    write_page(out, cards).map_err(GalleryError::from)
}

/// Writes `out/index.html` showing `cards`, atomically.
pub(crate) fn write_page(out: &Path, cards: Vec<Card>) -> Result<GalleryReport, OutputError> {
    let path = out.join(GALLERY_FILE);
    write_inside(out, &path, page(&cards).as_bytes())?;
    Ok(GalleryReport {
        path: Some(path),
        cards,
    })
}

/// Writing the gallery failed.
#[derive(Debug, thiserror::Error)]
pub enum GalleryError {
    #[error(transparent)]
    Manifest(#[from] ManifestError),
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// The whole page.
pub fn page(cards: &[Card]) -> String {
    let files: usize = cards.iter().map(|c| c.artifacts.len()).sum();
    // Saturating: sizes come from manifests, and a hand-made one may list u64::MAX (the
    // total wrapped round).
    let bytes: u64 = cards
        .iter()
        .flat_map(|c| &c.artifacts)
        .fold(0u64, |total, a| total.saturating_add(a.bytes));
    let mut html = crate::publish::html::head("armsim gallery");
    html.push_str(&format!(
        "<p class=\"meta\">{}, {}, {}</p>\n<nav><ul>\n",
        count(cards.len(), "scenario"),
        count(files, "file"),
        size(bytes)
    ));
    for card in cards {
        html.push_str(&format!(
            "<li><a href=\"#{}\">{}</a></li>\n",
            escape(&anchor(&card.folder)),
            escape(&card.title())
        ));
    }
    html.push_str("</ul></nav>\n");
    for card in cards {
        section(&mut html, card);
    }
    html.push_str(crate::publish::html::FOOT);
    html
}

/// An id for a scenario's section: its folder name, which is unique in an output folder.
fn anchor(folder: &str) -> String {
    crate::publish::html::id("scenario-", folder)
}

fn section(html: &mut String, card: &Card) {
    html.push_str(&format!(
        "<section id=\"{}\">\n<h2>{}</h2>\n",
        escape(&anchor(&card.folder)),
        escape(&card.title())
    ));
    let mut meta = vec![format!("<code>{}</code>", escape(&card.scenario))];
    if let Some(summary) = &card.summary {
        meta.push(format!("model {}", escape(&summary.model)));
        meta.push(format!(
            "{}, {} s",
            count(summary.frames as usize, "frame"),
            number(summary.end_time)
        ));
    }
    html.push_str(&format!("<p class=\"meta\">{}</p>\n", meta.join(" · ")));
    if let Some(jumps) = &card.jumps {
        jump_list(html, jumps);
    } else if let Some(summary) = &card.summary {
        key_list(html, summary);
    }
    let (images, others): (Vec<&Artifact>, Vec<&Artifact>) =
        card.artifacts.iter().partition(|a| is_shown(&a.path));
    if !images.is_empty() {
        html.push_str("<div class=\"images\">\n");
        for image in images {
            let name = image.file_name();
            let mut caption = vec![escape(name), escape(image.kind.name())];
            caption.push(format!("{}×{}", image.width, image.height));
            if let Some(frames) = image.frames {
                caption.push(format!("{frames} frames"));
            }
            if let Some(duration) = image.duration {
                caption.push(format!("{} s", number(duration)));
            }
            caption.push(size(image.bytes));
            let alt = escape(&format!("{} of {}", image.kind, name));
            let shown = if is_video(&image.path) {
                // Muted, so that browsers let it play; its own controls, no script.
                format!(
                    "<video src=\"{0}\" width=\"{1}\" height=\"{2}\" controls loop muted playsinline preload=\"metadata\" aria-label=\"{3}\"><a href=\"{0}\">{3}</a></video>",
                    href(&image.path),
                    image.width,
                    image.height,
                    alt
                )
            } else {
                format!(
                    "<a href=\"{0}\"><img src=\"{0}\" width=\"{1}\" height=\"{2}\" alt=\"{3}\"></a>",
                    href(&image.path),
                    image.width,
                    image.height,
                    alt
                )
            };
            // A composite wider than two columns spans the row rather than shrinking.
            let class = if image.width > WIDE_PX {
                " class=\"wide\""
            } else {
                ""
            };
            html.push_str(&format!(
                "<figure{class}>{shown}<figcaption>{}</figcaption></figure>\n",
                caption.join(" · ")
            ));
        }
        html.push_str("</div>\n");
    }
    if !others.is_empty() {
        html.push_str("<ul class=\"files\">\n");
        for other in others {
            html.push_str(&format!(
                "<li><a href=\"{}\">{}</a> · {} · {}</li>\n",
                href(&other.path),
                escape(other.file_name()),
                escape(other.kind.name()),
                size(other.bytes)
            ));
        }
        html.push_str("</ul>\n");
    }
    html.push_str("</section>\n");
}

/// The scenario's key numbers, one line of labelled values: each joint's final angle (and
/// its own angle, θᵢ − θᵢ₋₁, when the summary has it), final velocity, the terminal
/// velocity only when the run ends in a steady rotation, the equilibria, the energy at the start and the end.
fn key_list(html: &mut String, summary: &KeyNumbers) {
    let mut items: Vec<String> = Vec::new();
    let degrees = |rad: f64| format!("{} rad ({}°)", number(rad), number(rad.to_degrees()));
    let many = summary.joints.len() > 1;
    for (i, joint) in summary.joints.iter().enumerate() {
        let who = |what: &str| {
            if many {
                format!("{what} θ<sub>{}</sub>", i + 1)
            } else {
                what.to_string()
            }
        };
        if joint.final_angle.is_finite() {
            items.push(format!(
                "<b>{}</b> {}",
                who("final angle"),
                degrees(joint.final_angle)
            ));
        }
        if let Some(q) = joint.joint_angle
            && many
        {
            items.push(format!(
                "<b>joint angle q<sub>{}</sub></b> {}",
                i + 1,
                degrees(q)
            ));
        }
        if joint.final_velocity.is_finite() {
            items.push(format!(
                "<b>{}</b> {} rad/s",
                who("final velocity"),
                number(joint.final_velocity)
            ));
        }
        // The terminal velocity is the mean over the scenario's window: a speed only
        // when the summary finds a steady rotation, Δθ/window of a transient otherwise.
        if let Some((mean, period)) = joint.rotation {
            items.push(format!(
                "<b>{}</b> {} rad/s (steady rotation, {} rad/s mean, period {} s)",
                who("terminal velocity"),
                number(joint.terminal_velocity),
                number(mean),
                number(period)
            ));
        }
    }
    if !summary.equilibria.is_empty() {
        let all: Vec<String> = summary
            .equilibria
            .iter()
            .map(|(angle, stable)| {
                format!(
                    "{} rad ({})",
                    number(*angle),
                    if *stable { "stable" } else { "unstable" }
                )
            })
            .collect();
        items.push(format!("<b>θ*</b> {}", all.join(", ")));
    }
    items.push(format!(
        "<b>energy</b> {} → {} J",
        number(summary.energy.0),
        number(summary.energy.1)
    ));
    html.push_str("<ul class=\"keys\">\n");
    for item in items {
        html.push_str(&format!("<li>{item}</li>\n"));
    }
    html.push_str("</ul>\n");
}

/// A sweep's key line: where its settled branch jumps, each to the step ("jumps up at
/// 9.8–9.9 N·m, down at 0.7–0.8 N·m"). Not the summary's numbers: those are of the
/// single run at the scenario's own parameter value, not of the sweep.
fn jump_list(html: &mut String, sweep: &SweepJumps) {
    let text = if sweep.jumps.is_empty() {
        "none".to_string()
    } else {
        sweep
            .jumps
            .iter()
            .map(|(direction, [low, high])| {
                format!(
                    "{} at {} {}",
                    escape(direction),
                    crate::numbers::bracket(*low, *high),
                    escape(&sweep.unit)
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    html.push_str(&format!(
        "<ul class=\"keys\">\n<li><b>jumps</b> {text}</li>\n</ul>\n"
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn artifact(path: &str, kind: &str) -> Artifact {
        Artifact {
            scenario: "scenarios/<a & b>.toml".into(),
            kind: kind.to_string().into(),
            path: path.into(),
            bytes: 1234,
            width: 60,
            height: 40,
            frames: None,
            duration: None,
            quality: None,
            legend: None,
            warnings: Vec::new(),
            sha256: String::new(),
        }
    }

    #[test]
    fn images_are_shown_and_other_files_linked_escaped() {
        let card = Card {
            scenario: "scenarios/<a & b>.toml".into(),
            folder: "a b".into(),
            summary: Some(KeyNumbers {
                title: Some("<script>x</script>".into()),
                joints: vec![JointNumbers {
                    terminal_velocity: 3.9,
                    rotation: Some((3.9699724, 1.5826773)),
                    ..JointNumbers::default()
                }],
                ..KeyNumbers::default()
            }),
            artifacts: vec![
                artifact("a b/arm.gif", "animation"),
                artifact("a b/arm.png", "animation"),
                artifact("a b/arm.mp4", "animation"),
                artifact("a b/plane.svg", "phase"),
                artifact("a b/plane.pdf", "phase"),
                artifact("a b/basins.csv", "data"),
            ],
            jumps: None,
        };
        let page = page(&[card]);
        assert!(!page.contains("<script>"), "{page}");
        assert!(page.contains("&lt;script&gt;x&lt;/script&gt;"));
        assert!(page.contains("scenarios/&lt;a &amp; b&gt;.toml"));
        assert_eq!(page.matches("<img ").count(), 3);
        assert!(page.contains("src=\"a%20b/arm.gif\""));
        // An APNG is an image, an MP4 a video with its controls, looping, muted.
        assert!(page.contains("<img src=\"a%20b/arm.png\""), "{page}");
        assert_eq!(page.matches("<video ").count(), 1);
        assert!(
            page.contains("<video src=\"a%20b/arm.mp4\" width=\"60\" height=\"40\" controls loop muted playsinline"),
            "{page}"
        );
        assert!(!page.contains("<img src=\"a%20b/arm.mp4\""));
        assert!(page.contains("<a href=\"a%20b/plane.pdf\">plane.pdf</a>"));
        assert!(page.contains("<a href=\"a%20b/basins.csv\">basins.csv</a>"));
        assert!(page.contains("3.970 rad/s mean, period 1.583 s"));
        assert!(page.contains("<ul class=\"keys\">"), "{page}");
        assert!(!page.contains("http"), "nothing is fetched");
    }
}
