//! `armsim render`: every shipped scenario renders, artifacts decode with an independent
//! decoder (the image crate) and say what the manifest says, and batches behave.

use crate::common;

use common::{armsim, render};

use std::collections::BTreeSet;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use armsim::draw::arm::ArmLayout;
use armsim::draw::style;
use armsim::encode::palette::Palette;
use armsim::scenario::{Format, OutputKind, Scenario};
use image::AnimationDecoder;
use image::codecs::gif::GifDecoder;
use sha2::{Digest, Sha256};

fn scenarios_folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// The shipped scenarios rendered once, shared by the tests that read them (in cargo's
/// temporary folder for integration tests, so nothing is left in /tmp).
fn rendered() -> &'static Path {
    static OUT: OnceLock<PathBuf> = OnceLock::new();
    OUT.get_or_init(|| {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rendered-scenarios");
        let _ = std::fs::remove_dir_all(&out);
        render(&scenarios_folder(), &out).assert().success();
        out
    })
}

fn manifest(out: &Path) -> Vec<serde_json::Value> {
    serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap()
}

/// The scenario folders `out`'s manifest lists, each with its animation and summary.
fn scenarios_listed(out: &Path) -> Vec<String> {
    let entries = manifest(out);
    let folders: BTreeSet<String> = entries
        .iter()
        .map(|e| {
            e["path"]
                .as_str()
                .unwrap()
                .split('/')
                .next()
                .unwrap()
                .to_string()
        })
        .collect();
    for folder in &folders {
        for file in ["a.gif", "summary.json", "scenario.toml"] {
            let path = format!("{folder}/{file}");
            assert!(entries.iter().any(|e| e["path"] == path.as_str()), "{path}");
        }
    }
    assert_eq!(entries.len(), 3 * folders.len());
    folders.into_iter().collect()
}

fn shipped() -> Vec<Scenario> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(scenarios_folder())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files.iter().map(|f| Scenario::load(f).unwrap()).collect()
}

fn gif_frames(path: &Path) -> Vec<image::Frame> {
    let decoder = GifDecoder::new(BufReader::new(File::open(path).unwrap())).unwrap();
    decoder.into_frames().collect_frames().unwrap()
}

#[test]
fn every_artifact_decodes_as_asked_and_matches_the_manifest() {
    let out = rendered();
    let entries = manifest(out);
    let mut expected_paths = BTreeSet::new();
    for scenario in shipped() {
        let stem = scenario
            .path
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let clock = scenario.frame_clock();
        // Every scenario's summary.json is `simulate --summary`'s, the scenario named
        // relative to the current directory although the render was given an absolute path.
        let relative = format!("{stem}/summary.json");
        let entry = entries
            .iter()
            .find(|e| e["path"] == relative.as_str())
            .unwrap_or_else(|| panic!("{relative} is not in the manifest"));
        assert_eq!(entry["kind"], "summary");
        let written: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join(&relative)).unwrap()).unwrap();
        let simulated = armsim()
            .arg("simulate")
            .arg(&scenario.path)
            .output()
            .unwrap();
        let mut simulated: serde_json::Value = serde_json::from_slice(&simulated.stdout).unwrap();
        simulated["scenario"] = format!("scenarios/{stem}.toml").into();
        assert_eq!(written, simulated, "{relative}");
        assert_eq!(entry["scenario"], simulated["scenario"]);
        expected_paths.insert(relative);
        // Beside it, the very bytes the scenario was rendered from.
        let input = format!("{stem}/scenario.toml");
        // (A URDF arm's copy has the file's joints written out, and checks alone.)
        let file = std::fs::read_to_string(&scenario.path).unwrap();
        let kept = std::fs::read_to_string(out.join(&input)).unwrap();
        if file.lines().any(|line| line.starts_with("arm = ")) {
            assert_eq!(kept, scenario.text, "{input}");
            assert!(Scenario::parse(&kept, Path::new("kept.toml")).is_ok());
        } else {
            assert_eq!(kept, file, "{input}");
        }
        let entry = entries
            .iter()
            .find(|e| e["path"] == input.as_str())
            .unwrap();
        assert_eq!(entry["kind"], "scenario");
        expected_paths.insert(input);
        for output in &scenario.outputs {
            let data = match &output.kind {
                OutputKind::Basins(spec) => spec
                    .data
                    .as_ref()
                    .map(|d| (d, "theta0,omega0,attractor,final_angle,final_velocity\n")),
                OutputKind::Sweep(spec) => spec.data.as_ref().map(|d| {
                    (
                        d,
                        "direction,value,terminal_velocity,final_angle,final_velocity\n",
                    )
                }),
                _ => None,
            };
            if let Some((data, header)) = data {
                // The CSV beside a basin map or a sweep is listed as data.
                let relative = format!("{stem}/{}", data.display());
                let bytes = std::fs::read(out.join(&relative)).unwrap();
                let entry = entries
                    .iter()
                    .find(|e| e["path"] == relative.as_str())
                    .unwrap_or_else(|| panic!("{relative} is not in the manifest"));
                assert_eq!(entry["kind"], "data");
                assert_eq!(
                    entry["sha256"].as_str().unwrap(),
                    hex(&Sha256::digest(&bytes))
                );
                assert!(bytes.starts_with(header.as_bytes()), "{relative}");
                expected_paths.insert(relative);
            }
            // Beside a sweep's CSV, its jumps: `sweep.csv` → `sweep.jumps.json`, also data.
            if let OutputKind::Sweep(spec) = &output.kind
                && let Some(data) = &spec.data
            {
                let relative = format!("{stem}/{}", data.with_extension("jumps.json").display());
                let bytes = std::fs::read(out.join(&relative)).unwrap();
                let entry = entries
                    .iter()
                    .find(|e| e["path"] == relative.as_str())
                    .unwrap_or_else(|| panic!("{relative} is not in the manifest"));
                assert_eq!(entry["kind"], "data");
                assert_eq!(
                    entry["sha256"].as_str().unwrap(),
                    hex(&Sha256::digest(&bytes))
                );
                let json: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                assert!(json["jumps"].is_array(), "{relative}");
                expected_paths.insert(relative);
            }
            let relative = format!("{stem}/{}", output.file.display());
            expected_paths.insert(relative.clone());
            let path = out.join(&relative);
            let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{relative}: {e}"));
            let entry = entries
                .iter()
                .find(|e| e["path"] == relative.as_str())
                .unwrap_or_else(|| panic!("{relative} is not in the manifest"));
            assert_eq!(
                entry["bytes"].as_u64().unwrap(),
                bytes.len() as u64,
                "{relative}"
            );
            assert_eq!(
                entry["sha256"].as_str().unwrap(),
                hex(&Sha256::digest(&bytes)),
                "{relative}"
            );
            assert_eq!(entry["kind"], output.kind.name());
            // Device pixels: the extent (inches × 100) times the scale (dpi / 100).
            let device = {
                let (w, h) = output.extent();
                let side = |v: f64| armsim::geometry::pixel_side(v, output.scale);
                (side(w), side(h))
            };
            assert_eq!(
                (
                    entry["width"].as_u64().unwrap(),
                    entry["height"].as_u64().unwrap()
                ),
                (u64::from(device.0), u64::from(device.1))
            );
            match (&output.kind, output.format) {
                (OutputKind::Animation(animation), Format::Gif) => {
                    let frames = gif_frames(&path);
                    let expected = (clock.count - 1) / animation.every + 1;
                    assert_eq!(
                        frames.len() as u64,
                        expected,
                        "{relative}: one frame per k = 0, every, 2·every, …"
                    );
                    assert_eq!(entry["frames"].as_u64().unwrap(), expected);
                    for frame in &frames {
                        assert_eq!(frame.buffer().dimensions(), device, "{relative}");
                    }
                    let total_ms: f64 = frames
                        .iter()
                        .map(|f| {
                            let (numerator, denominator) = f.delay().numer_denom_ms();
                            f64::from(numerator) / f64::from(denominator)
                        })
                        .sum();
                    let playback_ms = 1000.0 * clock.end() / animation.speed;
                    assert!(
                        (total_ms - playback_ms).abs() <= 10.0,
                        "{relative}: delays sum to {total_ms} ms, want {playback_ms}"
                    );
                }
                (_, Format::Png) => {
                    let image =
                        image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
                            .unwrap();
                    assert_eq!((image.width(), image.height()), device, "{relative}");
                }
                (_, Format::Svg) => {
                    let text = String::from_utf8(bytes).unwrap();
                    let document = roxmltree::Document::parse(&text)
                        .unwrap_or_else(|e| panic!("{relative}: {e}"));
                    let root = document.root_element();
                    assert_eq!(root.tag_name().name(), "svg");
                    assert_eq!(
                        root.attribute("width"),
                        Some(output.size.0.to_string().as_str())
                    );
                }
                (_, Format::Pdf) => {
                    assert!(bytes.starts_with(b"%PDF-"), "{relative}");
                    assert!(bytes.ends_with(b"%%EOF") || bytes.ends_with(b"%%EOF\n"));
                }
                (kind, format) => panic!("{relative}: unexpected {kind:?} as {format:?}"),
            }
        }
    }
    let listed: BTreeSet<String> = entries
        .iter()
        .map(|e| e["path"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(listed, expected_paths);
}

#[test]
fn a_frame_puts_the_mass_where_the_simulation_puts_it() {
    let out = rendered();
    let scenario = Scenario::load(&scenarios_folder().join("one_joint.toml")).unwrap();
    let frames = gif_frames(&out.join("one_joint/arm.gif"));
    // The state of frame 150 (t = 5 s), from the CSV of `armsim simulate`.
    let row = simulated_frame(&scenarios_folder().join("one_joint.toml"), 150);
    assert_eq!(row[0], 5.0);
    let theta = row[1];
    let length = scenario.arm.links[0].length;
    let layout = ArmLayout::new(
        (600, 600),
        1.0,
        scenario.arm.reach(),
        scenario.title.as_deref(),
    );
    let image = frames[150].buffer();
    let pixel = |(x, y): (f64, f64)| {
        let p = image.get_pixel(x as u32, y as u32);
        (p[0], p[1], p[2])
    };
    let mass = layout.to_px((length * theta.cos(), length * theta.sin()));
    assert_eq!(
        pixel(mass),
        (style::MASS.0, style::MASS.1, style::MASS.2),
        "mass dot at {mass:?}"
    );
    // Half a reach away on the opposite side, off the grid lines: background.
    let far = layout.to_px((
        -0.5 * length * theta.cos() + 0.013,
        -0.5 * length * theta.sin() + 0.017,
    ));
    assert_eq!(
        pixel(far),
        (
            style::BACKGROUND.0,
            style::BACKGROUND.1,
            style::BACKGROUND.2
        ),
        "far pixel at {far:?}"
    );
    // The base sits at the origin.
    let base = layout.to_px((0.0, 0.0));
    assert_eq!(pixel(base), (style::BASE.0, style::BASE.1, style::BASE.2));
}

#[test]
fn animation_frames_equal_stills_of_the_same_time() {
    // The GIF path draws poses over a reused background and keeps only changed pixels; a
    // still is drawn afresh. After the palette, both must show the same pixels.
    let folder = tempfile::tempdir().unwrap();
    let scenario = folder.path().join("pair.toml");
    let mut text = std::fs::read_to_string(scenarios_folder().join("four_joint.toml")).unwrap();
    text.truncate(text.find("[[outputs]]").unwrap());
    text.push_str("[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [300, 240]\n");
    for k in [0, 1, 17, 33, 200, 600] {
        text.push_str(&format!(
            "[[outputs]]\nkind = \"frame\"\nfile = \"f{k}.png\"\nsize = [300, 240]\nt = {}\n",
            k as f64 / 30.0
        ));
    }
    std::fs::write(&scenario, text).unwrap();
    let out = folder.path().join("out");
    render(&scenario, &out).assert().success();
    let frames = gif_frames(&out.join("pair/a.gif"));
    let palette = Palette::arm();
    for k in [0, 1, 17, 33, 200, 600] {
        let still = image::open(out.join(format!("pair/f{k}.png")))
            .unwrap()
            .to_rgb8();
        let frame = frames[k].buffer();
        for (x, y, p) in still.enumerate_pixels() {
            let expected = palette.color(palette.index([p[0], p[1], p[2]]));
            let got = frame.get_pixel(x, y);
            assert_eq!(
                [got[0], got[1], got[2]],
                expected,
                "frame {k} pixel ({x}, {y})"
            );
        }
    }
}

#[test]
fn rendering_is_deterministic() {
    let again = tempfile::tempdir().unwrap();
    armsim()
        .arg("render")
        .arg(scenarios_folder())
        .arg("--out")
        .arg(again.path())
        .args(["--quiet", "--jobs", "1"])
        .assert()
        .success();
    let first = rendered();
    assert_eq!(
        std::fs::read(first.join("manifest.json")).unwrap(),
        std::fs::read(again.path().join("manifest.json")).unwrap()
    );
    for entry in manifest(first) {
        let path = entry["path"].as_str().unwrap();
        assert!(
            std::fs::read(first.join(path)).unwrap()
                == std::fs::read(again.path().join(path)).unwrap(),
            "{path} differs"
        );
    }
}

fn batch_folder(extra: &[(&str, &str)]) -> tempfile::TempDir {
    let folder = tempfile::tempdir().unwrap();
    let small = "duration = 1\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = 3\n[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [120, 100]\n";
    for name in ["a", "b", "c", "d", "e"] {
        std::fs::write(folder.path().join(format!("{name}.toml")), small).unwrap();
    }
    for (name, text) in extra {
        std::fs::write(folder.path().join(name), text).unwrap();
    }
    folder
}

#[test]
fn one_failing_scenario_does_not_stop_the_rest() {
    let folder = batch_folder(&[(
        "broken.toml",
        "duration = 5\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = \"1/(1 - t)\"\n",
    )]);
    let out = folder.path().join("out");
    let assert = render(folder.path(), &out).assert().code(1);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("broken.toml: integration failed"),
        "{stderr}"
    );
    for name in ["a", "b", "c", "d", "e"] {
        assert!(
            out.join(name).join("a.gif").exists(),
            "{name} was not rendered"
        );
    }
    assert!(!out.join("broken").join("arm.gif").exists());
    assert_eq!(scenarios_listed(&out), ["a", "b", "c", "d", "e"]);
}

#[test]
fn an_invalid_scenario_exits_2_and_the_rest_render() {
    let folder = batch_folder(&[(
        "invalid.toml",
        "duration = 1\n[[joints]]\nlength = -1\nmass = 1\n",
    )]);
    let out = folder.path().join("out");
    render(folder.path(), &out)
        .assert()
        .code(2)
        .stderr(predicates::str::contains(
            "invalid.toml: joints[0].length: must be > 0 (got -1)",
        ));
    assert!(
        !out.join("invalid").exists(),
        "nothing is written for an invalid scenario"
    );
    assert_eq!(scenarios_listed(&out), ["a", "b", "c", "d", "e"]);
}

#[test]
fn shards_are_disjoint_and_cover_the_batch() {
    let folder = batch_folder(&[]);
    let mut seen: Vec<String> = Vec::new();
    for k in 1..=3 {
        let out = folder.path().join(format!("out{k}"));
        armsim()
            .arg("render")
            .arg(folder.path())
            .arg("--out")
            .arg(&out)
            .args(["--quiet", "--shard", &format!("{k}/3")])
            .assert()
            .success();
        let entries: Vec<serde_json::Value> = serde_json::from_str(
            &std::fs::read_to_string(out.join(format!("manifest-{k}-of-3.json"))).unwrap(),
        )
        .unwrap();
        seen.extend(
            entries
                .iter()
                .filter(|e| e["kind"] == "animation")
                .map(|e| e["scenario"].as_str().unwrap().to_string()),
        );
    }
    let unique: BTreeSet<&String> = seen.iter().collect();
    assert_eq!(seen.len(), 5, "{seen:?}");
    assert_eq!(unique.len(), 5, "{seen:?}");
    armsim()
        .arg("render")
        .arg(folder.path())
        .args(["--shard", "4/3"])
        .assert()
        .code(2);
    armsim()
        .arg("render")
        .arg(folder.path())
        .args(["--shard", "0/3"])
        .assert()
        .code(2);
}

#[test]
fn outputs_never_appear_half_written() {
    // Every file in the output folder is complete: no temporary names are left behind.
    let out = rendered();
    let mut stack = vec![out.to_path_buf()];
    while let Some(folder) = stack.pop() {
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let name = path.file_name().unwrap().to_string_lossy().into_owned();
                assert!(!name.ends_with(".part"), "left behind: {}", path.display());
            }
        }
    }
}

/// Row `k` of the frames CSV of `armsim simulate` for `scenario`: t, θ₁, θ₁', …
fn simulated_frame(scenario: &Path, k: usize) -> Vec<f64> {
    let csv = armsim()
        .arg("simulate")
        .arg(scenario)
        .args(["--csv", "-"])
        .output()
        .unwrap();
    let text = String::from_utf8(csv.stdout).unwrap();
    text.lines()
        .nth(1 + k)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect()
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn a_variant_is_drawn_where_its_own_run_puts_it() {
    // The sensitivity scenario draws a second run started 1e-6 rad away. Simulated on its
    // own (the offset written into the file), its last mass must sit under a ghost dot.
    let source = scenarios_folder().join("double_pendulum_sensitivity.toml");
    let scenario = Scenario::load(&source).unwrap();
    let text = std::fs::read_to_string(&source).unwrap();
    let text = text[..text.find("[[variants]]").unwrap()].replace("angle = 0.0", "angle = 1e-6");
    let folder = tempfile::tempdir().unwrap();
    let shifted = folder.path().join("shifted.toml");
    std::fs::write(&shifted, text).unwrap();
    let row = simulated_frame(&shifted, 25 * 30);
    assert_eq!(row[0], 25.0);
    let mut tip = (0.0, 0.0);
    for (i, link) in scenario.arm.links.iter().enumerate() {
        tip.0 += link.length * row[1 + 2 * i].cos();
        tip.1 += link.length * row[1 + 2 * i].sin();
    }
    let layout = ArmLayout::new(
        (600, 600),
        1.0,
        scenario.arm.reach(),
        scenario.title.as_deref(),
    );
    let still = image::open(rendered().join("double_pendulum_sensitivity/t25.png"))
        .unwrap()
        .to_rgb8();
    let (x, y) = layout.to_px(tip);
    let pixel = still.get_pixel(x as u32, y as u32);
    assert_eq!(
        (pixel[0], pixel[1], pixel[2]),
        (style::GHOST.0, style::GHOST.1, style::GHOST.2),
        "ghost tip at ({x}, {y})"
    );
}

#[test]
fn no_shipped_image_has_ink_at_its_border() {
    // Every PNG, and the first and last frame of every GIF: two pixels clear all round.
    let out = rendered();
    let mut checked = 0;
    for entry in manifest(out) {
        let path = out.join(entry["path"].as_str().unwrap());
        let images: Vec<image::RgbImage> = match path.extension().and_then(|e| e.to_str()) {
            Some("png") => vec![image::open(&path).unwrap().to_rgb8()],
            Some("gif") => {
                let frames = gif_frames(&path);
                [frames.first(), frames.last()]
                    .into_iter()
                    .flatten()
                    .map(|f| image::DynamicImage::ImageRgba8(f.buffer().clone()).to_rgb8())
                    .collect()
            }
            _ => continue,
        };
        for image in images {
            let (w, h) = image.dimensions();
            for (x, y, p) in image.enumerate_pixels() {
                let near = x < 2 || y < 2 || x + 2 >= w || y + 2 >= h;
                assert!(
                    !near || p.0 == [255, 255, 255],
                    "{}: ink at ({x}, {y})",
                    path.display()
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 30, "{checked}");
}
