//! The words a figure prints, read back from the SVG's `aria-label`s after the real binary
//! renders a scenario into a temporary folder: symbols a paper would use, not field paths.

use crate::common;

/// The text runs (`aria-label`s) of `file` after rendering scenario `text`.
fn labels(text: &str, file: &str) -> Vec<String> {
    let folder = tempfile::tempdir().unwrap();
    let input = folder.path().join("words.toml");
    std::fs::write(&input, text).unwrap();
    let out = folder.path().join("out");
    common::render(&input, &out).assert().success();
    let svg = std::fs::read_to_string(out.join("words").join(file)).unwrap();
    svg.split("aria-label=\"")
        .skip(1)
        .map(|rest| {
            rest.split('"')
                .next()
                .unwrap()
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"")
                .replace("&#39;", "'")
                .replace("&amp;", "&")
        })
        .collect()
}

/// A two-joint arm with one output appended.
fn two_joints(output: &str) -> String {
    format!(
        r#"duration = 2.0
fps = 10

[[joints]]
length = 1.0
mass = 1.0
friction = 0.5
torque = 3.0

[[joints]]
length = 0.5
mass = 0.5
friction = 0.5
torque = 0.0

{output}"#
    )
}

#[test]
fn a_sweep_axis_names_its_parameter_by_symbol_and_joint_from_one() {
    for (parameter, title) in [
        ("joints[0].torque", "τ₁ (N·m)"),
        ("joints[1].mass", "m₂ (kg)"),
        ("joints[1].length", "L₂ (m)"),
        ("joints[0].friction", "B₁ (1/s)"),
        ("gravity", "g (m/s²)"),
    ] {
        let text = two_joints(&format!(
            r#"[[outputs]]
kind = "sweep"
file = "sweep.svg"
size = [400, 300]
parameter = "{parameter}"
values = [0.5, 1.5]
steps = 3
window = 1.0
"#
        ));
        let found = labels(&text, "sweep.svg");
        assert!(
            found.iter().any(|l| l == title),
            "{title:?} not in {found:?}"
        );
        assert!(!found.iter().any(|l| l.contains("joints[")), "{found:?}");
    }
}

#[test]
fn a_compared_energy_legend_names_the_paper_model_once() {
    let text = two_joints(
        r#"[[outputs]]
kind = "timeseries"
file = "series.svg"
size = [500, 600]
panels = ["angle", "energy"]
"#,
    )
    .replace(
        "fps = 10",
        "fps = 10\nmodel = \"rigid\"\ncompare = [\"paper\", \"rigid\"]",
    )
    .replace("friction = 0.5", "friction = 0.5\ndamping = 0.5");
    let found = labels(&text, "series.svg");
    let energy: Vec<&String> = found
        .iter()
        .filter(|l| l.contains("not conserved"))
        .collect();
    assert!(!energy.is_empty(), "{found:?}");
    for label in energy {
        assert_eq!(label.matches("paper model").count(), 1, "{label:?}");
    }
}

#[test]
fn a_frame_caption_names_each_joint_and_prints_a_unicode_minus() {
    let text = two_joints(
        r#"[[outputs]]
kind = "frame"
file = "frame.svg"
size = [600, 500]
t = 0.0
"#,
    )
    .replace("torque = 0.0", "torque = 0.0\nvelocity = -1.5");
    let found = labels(&text, "frame.svg");
    let caption = found
        .iter()
        .find(|l| l.starts_with("Time = "))
        .unwrap_or_else(|| panic!("no caption in {found:?}"));
    assert_eq!(caption, "Time = 0.0 s  θ̇₁ = 0.0, θ̇₂ = \u{2212}1.5 rad/s");
    assert!(!found.iter().any(|l| l.contains('-')), "{found:?}");
}

/// A one-joint arm with one output appended.
fn one_joint(output: &str) -> String {
    format!(
        r#"duration = 2.0
fps = 10

[[joints]]
length = 1.0
mass = 1.0
friction = 0.2
torque = 5.0
angle = -1.5707963267948966

{output}"#
    )
}

#[test]
fn phase_legends_print_pi_fractions_and_four_significant_digits() {
    let text = one_joint(
        r#"[[outputs]]
kind = "phase"
file = "phase.svg"
size = [600, 450]
theta = [-4.0, 4.0]
omega = [-4.0, 10.0]
arrows = [8, 6]
trajectories = [[-1.5707963267948966, 0.0], ["3*pi/4", 1.234567]]
"#,
    );
    let found = labels(&text, "phase.svg");
    for label in ["θ₀ = −π/2, θ̇₀ = 0", "θ₀ = 3π/4, θ̇₀ = 1.235"] {
        assert!(
            found.iter().any(|l| l == label),
            "{label:?} not in {found:?}"
        );
    }
    let degrees = one_joint(
        r#"[[outputs]]
kind = "phase"
file = "phase.svg"
size = [600, 450]
angle_unit = "deg"
theta = [-4.0, 4.0]
omega = [-4.0, 10.0]
arrows = [8, 6]
trajectories = [[0.5, 8.0]]
"#,
    );
    let found = labels(&degrees, "phase.svg");
    let label = "θ₀ = 28.65°, θ̇₀ = 458.4°/s";
    assert!(
        found.iter().any(|l| l == label),
        "{label:?} not in {found:?}"
    );
}

#[test]
fn a_variant_label_armsim_writes_prints_a_power_of_ten_and_a_users_is_kept() {
    let series = |variant: &str| {
        one_joint(&format!(
            r#"[[variants]]
angle_offset = 1e-6
{variant}

[[outputs]]
kind = "timeseries"
file = "series.svg"
size = [500, 600]
"#
        ))
    };
    let found = labels(&series(""), "series.svg");
    assert!(
        found.iter().any(|l| l.contains("(start + 10⁻⁶ rad)")),
        "{found:?}"
    );
    let found = labels(&series("label = \"start + 1e-6 rad\""), "series.svg");
    assert!(
        found.iter().any(|l| l.contains("(start + 1e-6 rad)")),
        "{found:?}"
    );
}

#[test]
fn basin_wells_are_named_by_their_offset_and_theta_star_is_given() {
    let text = r#"duration = 20.0
fps = 30

[[joints]]
length = 1.0
mass = 1.0
friction = 0.2
torque = 4.0

[[outputs]]
kind = "basins"
file = "basins.svg"
size = [900, 600]
theta = [-4.0, 3.0]
omega = [-10.0, 10.0]
resolution = [40, 30]
horizon = 80.0
"#;
    let found = labels(text, "basins.svg");
    let wells: Vec<&String> = found.iter().filter(|l| l.contains("in the well")).collect();
    assert!(
        wells
            .iter()
            .any(|l| l.contains("θ* − 2π ") || l.contains("θ* − 2π,")),
        "{wells:?}"
    );
    assert!(wells.iter().any(|l| l.contains("θ* − 4π")), "{wells:?}");
    assert!(!wells.iter().any(|l| l.contains("2π·")), "{wells:?}");
    // The stable equilibrium, −acos(τ / m g L) = −1.1508 rad, to 4 significant digits.
    assert!(((4.0f64 / 9.81).acos() - 1.1508).abs() < 1e-4);
    let given = "θ* = −1.151 rad";
    assert_eq!(
        wells.iter().filter(|l| l.contains(given)).count(),
        1,
        "{given:?} once in {wells:?}"
    );
}

#[test]
fn the_colour_bar_names_the_planes_speed_in_one_unit() {
    let text = one_joint(
        r#"[[outputs]]
kind = "phase"
file = "phase.svg"
size = [600, 450]
theta = [-4.0, 4.0]
omega = [-4.0, 10.0]
arrows = [8, 6]
"#,
    );
    let found = labels(&text, "phase.svg");
    let bar = "speed |(θ̇, θ̈·1 s)| (rad/s)";
    assert!(found.iter().any(|l| l == bar), "{bar:?} not in {found:?}");
    assert!(!found.iter().any(|l| l == "|(θ̇, θ̈)|"), "{found:?}");
}

#[test]
fn shipped_titles_and_labels_read_as_printed() {
    // User-written words of the shipped scenarios: powers as 10⁻⁶, not 1e-6; symbols
    // with subscript indices (τ₁), not τ1.
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut checked = 0;
    for entry in std::fs::read_dir(folder).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        for line in text.lines() {
            let line = line.trim();
            if !(line.starts_with("title") || line.starts_with("label")) {
                continue;
            }
            checked += 1;
            let chars: Vec<char> = line.chars().collect();
            let e_power = chars.windows(3).any(|w| {
                w[0].is_ascii_digit() && w[1] == 'e' && (w[2] == '-' || w[2].is_ascii_digit())
            });
            let plain_index = chars
                .windows(2)
                .any(|w| "τθωBLm".contains(w[0]) && w[1].is_ascii_digit());
            assert!(!e_power, "{}: {line}", path.display());
            assert!(!plain_index, "{}: {line}", path.display());
        }
    }
    assert!(checked >= 15, "{checked}");
}
