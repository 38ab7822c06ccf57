//! A diff that explains and a gallery that reads (issue 22, points 2 and 3): a render keeps
//! the scenario it was rendered from, `diff` shows how that text changed and each number of
//! `summary.json` that moved (old → new, as the two files hold them), the report puts what
//! changed first, and the gallery is a grid with a table of contents and key numbers.

use crate::common;

use std::path::Path;

use common::{armsim, render};
use serde_json::Value;

const A: &str = "# One joint under a constant torque.\ntitle = \"Held\"\nduration = 2\nfps = 10\n\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\ntorque = 4.0\nangle = -1.5\nvelocity = 0.0\n\n[[outputs]]\nkind = \"phase\"\nfile = \"plane.png\"\nsize = [240, 180]\n";
const B: &str = "duration = 1\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = 3\n[[outputs]]\nkind = \"phase\"\nfile = \"plane.png\"\nsize = [160, 120]\n";

fn json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// Renders a and b into `base`, then a with torque 4.5 into `new`.
fn two_renders(root: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let scenarios = root.join("scenarios");
    std::fs::create_dir_all(&scenarios).unwrap();
    std::fs::write(scenarios.join("a.toml"), A).unwrap();
    std::fs::write(scenarios.join("b.toml"), B).unwrap();
    let (base, new) = (root.join("base"), root.join("new"));
    render(&scenarios, &base).assert().success();
    std::fs::write(
        scenarios.join("a.toml"),
        A.replace("torque = 4.0", "torque = 4.5"),
    )
    .unwrap();
    render(&scenarios, &new).assert().success();
    (base, new)
}

/// `armsim diff BASE NEW --report ROOT/report --markdown ROOT/summary.md`, which finds
/// changes (exit 1); the report folder and the markdown file.
fn report_and_markdown(
    root: &Path,
    base: &Path,
    new: &Path,
) -> (std::path::PathBuf, std::path::PathBuf) {
    let (report, markdown) = (root.join("report"), root.join("summary.md"));
    armsim()
        .arg("diff")
        .arg(base)
        .arg(new)
        .arg("--report")
        .arg(&report)
        .arg("--markdown")
        .arg(&markdown)
        .assert()
        .code(1);
    (report, markdown)
}

fn stdout(output: &std::process::Output) -> String {
    String::from_utf8(output.stdout.clone()).unwrap()
}

#[test]
fn diff_shows_the_scenario_change_and_each_number_that_moved() {
    let root = tempfile::tempdir().unwrap();
    let (base, new) = two_renders(root.path());
    // The folder keeps the very text it was rendered from.
    assert_eq!(
        std::fs::read_to_string(base.join("a/scenario.toml")).unwrap(),
        A
    );
    let output = armsim().arg("diff").arg(&base).arg(&new).output().unwrap();
    assert_eq!(output.status.code(), Some(1));
    let text = stdout(&output);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines.contains(&"-torque = 4.0"), "{text}");
    assert!(lines.contains(&"+torque = 4.5"), "{text}");
    assert!(lines.contains(&"--- baseline/a/scenario.toml"), "{text}");
    assert!(
        !text.contains("-mass"),
        "only the changed line and its context: {text}"
    );
    // Each number that moved, old → new, as the two summary.json files hold them.
    let (old, new_summary) = (
        json(&base.join("a/summary.json")),
        json(&new.join("a/summary.json")),
    );
    let mut moved = 0;
    for (path, a, b) in [
        (
            "joints[0].final_angle",
            &old["joints"][0]["final_angle"],
            &new_summary["joints"][0]["final_angle"],
        ),
        (
            "energy.final",
            &old["energy"]["final"],
            &new_summary["energy"]["final"],
        ),
    ] {
        assert_ne!(a, b, "{path} should move with the torque");
        let line = format!("    {path}: {a} → {b} (");
        assert!(
            lines.iter().any(|l| l.starts_with(&line)),
            "{line} in {text}"
        );
        moved += 1;
    }
    assert_eq!(moved, 2);
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("changed") && l.contains("a/summary.json")),
        "{text}"
    );
    assert!(!text.contains("b/summary.json"), "b is identical: {text}");

    // A tolerance larger than any relative change hides the numbers; the input still shows.
    let output = armsim()
        .arg("diff")
        .arg(&base)
        .arg(&new)
        .args(["--summary-tolerance", "10"])
        .output()
        .unwrap();
    let text = stdout(&output);
    assert!(!text.contains("final_angle"), "{text}");
    assert!(
        text.lines().any(|l| l.starts_with("within-tolerance")
            && l.ends_with("a/summary.json (every number within the summary tolerance)")),
        "{text}"
    );
    assert!(text.contains("\n+torque = 4.5\n"), "{text}");
    armsim()
        .arg("diff")
        .arg(&base)
        .arg(&new)
        .args(["--summary-tolerance", "-1"])
        .assert()
        .code(2);
}

#[test]
fn the_report_and_the_markdown_put_what_changed_first_and_explain_it() {
    let root = tempfile::tempdir().unwrap();
    let (base, new) = two_renders(root.path());
    let (report, markdown) = report_and_markdown(root.path(), &base, &new);
    let page = std::fs::read_to_string(report.join("index.html")).unwrap();
    // Changed rows, then the identical ones folded in one <details>.
    let details = page.find("<details").expect("identical rows folded");
    let end = page[details..].find("</details>").unwrap() + details;
    for identical in ["b/plane.png", "b/summary.json", "b/scenario.toml"] {
        let at = page
            .find(&format!("<code>{identical}</code>"))
            .unwrap_or_else(|| panic!("{identical} listed"));
        assert!(details < at && at < end, "{identical} inside <details>");
    }
    for changed in ["a/plane.png", "a/summary.json", "a/scenario.toml"] {
        let at = page
            .find(&format!(">{changed}</a>"))
            .unwrap_or_else(|| panic!("{changed} listed with a link to its section"));
        assert!(at < details, "{changed} before the identical rows");
    }
    assert_eq!(page.matches("<details").count(), 1);
    assert!(
        page.contains("<span class=\"del\">-torque = 4.0</span>"),
        "{page}"
    );
    assert!(page.contains("<span class=\"add\">+torque = 4.5</span>"));
    // The changed scenario's section first, before any picture; each changed artifact of
    // that scenario says, in its row, what its input changed.
    let scenario = page
        .find("<section id=\"artifact-a/scenario.toml\">")
        .expect("the scenario's section");
    assert!(scenario < page.find("<section").unwrap() + 1, "{page}");
    assert!(scenario < page.find("<img").unwrap(), "{page}");
    for changed in ["a/plane.png", "a/summary.json"] {
        let at = page.find(&format!(">{changed}</a>")).unwrap();
        let row = &page[at..at + page[at..].find("</tr>").unwrap()];
        assert!(
            row.contains("input changed: torque = 4.0 → 4.5"),
            "{changed}: {row}"
        );
    }
    // Pictures one at a time, baseline and new swapped by radio buttons, no script.
    assert!(page.contains("type=\"radio\""));
    assert!(!page.contains("<script"));
    let old = json(&base.join("a/summary.json"));
    let new_summary = json(&new.join("a/summary.json"));
    let (a, b) = (
        &old["joints"][0]["final_angle"],
        &new_summary["joints"][0]["final_angle"],
    );
    assert!(
        page.contains(&format!(
            "<tr><td><code>joints[0].final_angle</code></td><td class=\"num\">{a}</td><td class=\"num\">{b}</td>"
        )),
        "{page}"
    );
    // report.json: the same, as data.
    let entries = json(&report.join("report.json"));
    let entry = |path: &str| common::by_path(&entries, path);
    let summary = entry("a/summary.json");
    let value = common::by_path(&summary["values"], "joints[0].final_angle");
    assert_eq!((&value["old"], &value["new"]), (a, b));
    assert!(
        entry("a/scenario.toml")["text_diff"]
            .as_str()
            .unwrap()
            .contains("\n-torque = 4.0\n+torque = 4.5\n")
    );
    // The Markdown: the unified diff in a diff block, and the numbers.
    let md = std::fs::read_to_string(&markdown).unwrap();
    assert!(
        md.contains("```diff\n--- baseline/a/scenario.toml\n"),
        "{md}"
    );
    assert!(md.contains("\n-torque = 4.0\n+torque = 4.5\n"), "{md}");
    assert!(
        // Escaped as Markdown (issue 29 item 12): it reads "joints[0].final_angle".
        md.contains(&format!("- joints\\[0\\].final\\_angle: {a} → {b} \\(")),
        "{md}"
    );
}

#[test]
fn the_gallery_is_a_grid_with_a_table_of_contents_and_key_numbers() {
    let root = tempfile::tempdir().unwrap();
    let (base, _) = two_renders(root.path());
    let page = std::fs::read_to_string(base.join("index.html")).unwrap();
    assert!(
        page.contains("grid-template-columns:repeat(auto-fill,minmax(min(100%,640px),1fr))"),
        "a grid as wide as the window"
    );
    for (folder, title) in [("a", "Held"), ("b", "b")] {
        assert!(
            page.contains(&format!(
                "<li><a href=\"#scenario-{folder}\">{title}</a></li>"
            )),
            "{folder} in the table of contents"
        );
        assert!(page.contains(&format!("<section id=\"scenario-{folder}\">")));
        // The image links to its file, full size.
        assert!(page.contains(&format!(
            "<a href=\"{folder}/plane.png\"><img src=\"{folder}/plane.png\""
        )));
    }
    // Key numbers in each scenario's header, before its pictures.
    let section = &page[page.find("<section id=\"scenario-a\">").unwrap()..];
    let keys = section.find("<ul class=\"keys\">").expect("key numbers");
    assert!(keys < section.find("<img").unwrap());
    for label in ["final angle", "final velocity", "energy"] {
        assert!(
            section[keys..].contains(&format!("<b>{label}</b>")),
            "{label}"
        );
    }
    // The terminal velocity is a mean over the window: shown only for a steady rotation,
    // and a (held at θ*) has none.
    let summary = json(&base.join("a/summary.json"));
    assert!(summary["joints"][0]["rotation"].is_null());
    let a_section = &section[..section.find("</section>").unwrap()];
    assert!(!a_section.contains("terminal velocity"), "{a_section}");
    // The final angle in degrees too, from the summary (4 significant digits).
    let degrees = summary["joints"][0]["final_angle"]
        .as_f64()
        .unwrap()
        .to_degrees();
    let decimals = (3 - degrees.abs().log10().floor() as i32).max(0) as usize;
    let shown = format!("{:.decimals$}°", degrees.abs());
    assert!(section.contains(&shown), "{shown}");
}

#[test]
fn a_folder_render_skips_output_folders_and_their_scenario_copies() {
    let root = tempfile::tempdir().unwrap();
    let scenarios = root.path().join("scenarios");
    std::fs::create_dir_all(&scenarios).unwrap();
    std::fs::write(scenarios.join("b.toml"), B).unwrap();
    // The output folder inside the folder rendered: its copies are not scenarios.
    let out = scenarios.join("out");
    render(&scenarios, &out).assert().success();
    assert!(out.join("b/scenario.toml").is_file());
    render(&scenarios, &out).assert().success();
    let manifest = json(&out.join("manifest.json"));
    let folders: Vec<&str> = manifest
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["path"].as_str().unwrap().split('/').next().unwrap())
        .collect();
    assert!(folders.iter().all(|f| *f == "b"), "{folders:?}");
}

/// A sweep's key line gives its jumps, not the base run's final angle: going up the arm
/// leaves its well where τ passes m g L = 9.81 N·m, coming down it stops rotating below the
/// homoclinic torque ≈ 0.80 N·m; with steps of 1 N·m those fall in 9.5–10.5 and 0.5–1.5.
#[test]
fn a_sweep_shows_its_jumps_in_the_gallery() {
    let root = tempfile::tempdir().unwrap();
    let input = root.path().join("sweep.toml");
    let text = "duration = 30\nfps = 10\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\ntorque = 0.5\nangle = -1.5707963267948966\n[[outputs]]\nkind = \"sweep\"\nfile = \"sweep.png\"\nsize = [400, 300]\nparameter = \"joints[0].torque\"\nvalues = [0.5, 12.5]\nsteps = 13\ndirection = \"both\"\nwindow = 10.0\ndata = \"sweep.csv\"\n";
    std::fs::write(&input, text).unwrap();
    let out = root.path().join("out");
    render(&input, &out).assert().success();
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        page.contains("<li><b>jumps</b> up at 9.5–10.5 N·m, down at 0.5–1.5 N·m</li>"),
        "{page}"
    );
    assert!(!page.contains("final angle"), "{page}");
}

/// The under-powered arm's phase plane (as `scenarios/underpowered.toml` draws it) at
/// τ = 4.0 N·m and 4.5 N·m. Both have a steady rotation besides the well; its mean speed
/// is near τ/(B m L²) (20 and 22.5 rad/s), so with ω up to 22 rad/s the first is on the
/// plane and named in its legend and the second runs above it, with no entry.
#[test]
fn diff_names_the_legend_entries_a_figure_gained_or_lost() {
    let plane = |torque: &str| {
        format!(
            "duration = 20.0\nfps = 10\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\ntorque = {torque}\nangle = -1.5707963267948966\n[[outputs]]\nkind = \"phase\"\nfile = \"plane.png\"\nsize = [480, 360]\ntheta = [-4.0, 26.0]\nomega = [-6.0, 22.0]\ntrajectories = [\n  {{ angle = -1.5707963267948966, velocity = 0.0 }},\n  {{ angle = -3.141592653589793, velocity = 0.0 }},\n]\n"
        )
    };
    let root = tempfile::tempdir().unwrap();
    let scenarios = root.path().join("scenarios");
    std::fs::create_dir_all(&scenarios).unwrap();
    let (base, new) = (root.path().join("base"), root.path().join("new"));
    std::fs::write(scenarios.join("arm.toml"), plane("4.0")).unwrap();
    render(&scenarios, &base).assert().success();
    std::fs::write(scenarios.join("arm.toml"), plane("4.5")).unwrap();
    render(&scenarios, &new).assert().success();
    let legend = |folder: &Path| -> Vec<String> {
        let entry = common::by_path(&json(&folder.join("manifest.json")), "arm/plane.png");
        serde_json::from_value(entry["legend"].clone()).unwrap()
    };
    let (before, after) = (legend(&base), legend(&new));
    // The rotation's entry, with its period near 2π B m L²/τ = 0.314 s.
    let rotation = before
        .iter()
        .find(|l| l.starts_with("steady rotation"))
        .unwrap_or_else(|| panic!("{before:?}"));
    let period: f64 = rotation
        .split("T = ")
        .nth(1)
        .and_then(|t| t.trim_end_matches(" s").parse().ok())
        .unwrap_or_else(|| panic!("{rotation}"));
    assert!(
        (period / (2.0 * std::f64::consts::PI * 0.2 / 4.0) - 1.0).abs() < 0.02,
        "{rotation}"
    );
    assert!(
        after.iter().all(|l| !l.starts_with("steady rotation")),
        "{after:?}"
    );
    // Every other entry is in both (the same trajectories, equilibria and field).
    let others = |labels: &[String]| -> Vec<String> {
        labels.iter().filter(|l| *l != rotation).cloned().collect()
    };
    assert_eq!(others(&before), after);
    let output = armsim().arg("diff").arg(&base).arg(&new).output().unwrap();
    let text = stdout(&output);
    assert!(
        text.contains(&format!("    legend: − \"{rotation}\"\n")),
        "{text}"
    );
    // The same in the report and the markdown.
    let (report, md) = report_and_markdown(root.path(), &base, &new);
    let row = common::by_path(&json(&report.join("report.json")), "arm/plane.png");
    assert_eq!(row["legend"], format!("legend: − \"{rotation}\""));
    let page = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(
        page.contains(&format!(
            "<p class=\"layout\">legend: − &quot;{rotation}&quot;</p>"
        )),
        "{page}"
    );
    let md = std::fs::read_to_string(md).unwrap();
    assert!(md.contains(&format!("legend: − \"{rotation}\"")), "{md}");
    // Why (issue 33): the render's own warning, kept in the new manifest's entry and shown
    // by every form of the diff as one that appeared.
    let warnings = |folder: &Path| -> Vec<String> {
        let entry = common::by_path(&json(&folder.join("manifest.json")), "arm/plane.png");
        serde_json::from_value(entry["warnings"].clone()).unwrap_or_default()
    };
    assert_eq!(warnings(&base), Vec::<String>::new());
    let warned = warnings(&new);
    assert!(
        warned.len() == 1
            && warned[0].starts_with("steady rotation (T = ")
            && warned[0].contains("is outside omega = [−6, 22]")
            && warned[0].ends_with("widen omega to show it"),
        "{warned:?}"
    );
    let note = format!("warnings: + \"{}\"", warned[0]);
    assert!(text.contains(&format!("    {note}\n")), "{text}");
    assert_eq!(row["warnings"], note);
    assert!(
        page.contains(&format!(
            "<p class=\"layout\">{}</p>",
            note.replace('"', "&quot;")
        )),
        "{page}"
    );
    // (Markdown escapes the brackets and parentheses of the message.)
    assert!(md.contains("warnings: + \"steady rotation \\(T = "), "{md}");
    // The plot moved (its legend lost a line): the pictures side by side from the start.
    assert!(
        row["layout"]
            .as_str()
            .unwrap()
            .starts_with("layout changed"),
        "{row}"
    );
    assert!(
        page.contains("class=\"show-side-by-side\" checked>"),
        "{page}"
    );
}
