//! Speed of the renderer: one arm frame drawn, one frame compressed, a phase plane, the
//! basin map of Figures 3–5's arm at 600 × 450 (its grid, its refinement to the plot's
//! pixels, the whole render), the §3.2 animation in process, and whole processes: the 8 s
//! spin with a trail, the basin map of Figures 3–5's arm and every shipped scenario on one
//! core.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::AtomicU64;

use armsim::analysis::basins::{PixelGrid, basin_map, refine_counting};
use armsim::analysis::phase::portrait;
use armsim::draw::arm::{self, ArmLayout, ArmPose};
use armsim::draw::canvas::Canvas;
use armsim::encode::gif::encode_frame;
use armsim::encode::palette::Palette;
use armsim::encode::raster;
use armsim::render::animation::draw_pose_pixels;
use armsim::render::render_scenario;
use armsim::scenario::{OutputKind, Scenario};
use criterion::{Criterion, criterion_group, criterion_main};

const SIZE: (u32, u32) = (600, 600);

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scenario(name: &str) -> Scenario {
    Scenario::load(&root().join("scenarios").join(name)).unwrap()
}

fn background(layout: &ArmLayout) -> Vec<u8> {
    let canvas = Canvas::new(SIZE);
    arm::draw_background(&canvas, layout, Some("1-joint problem"), &[], false, &[]).unwrap();
    raster::render(&canvas.take(), 1.0, armsim::deadline::Cancel::never())
        .unwrap()
        .take()
}

fn frame(background: &[u8], layout: &ArmLayout, angle: f64) -> Vec<u8> {
    let mut rgba = background.to_vec();
    let points = [(0.0, 0.0), (angle.cos(), angle.sin())];
    let caption = arm::caption(angle, [4.0].into_iter(), false);
    let pose = ArmPose {
        points: &points,
        trail: &[],
        caption: &caption,
        ghosts: &[],
        ..ArmPose::default()
    };
    draw_pose_pixels(&mut rgba, SIZE, layout, &pose);
    rgba
}

fn drawing_and_encoding(c: &mut Criterion) {
    let layout = ArmLayout::new(SIZE, 1.0, 1.0, Some("1-joint problem"));
    let background = background(&layout);
    c.bench_function("arm_pose_600x600", |b| {
        b.iter(|| black_box(frame(&background, &layout, 0.93)))
    });
    // Consecutive frames 0.15 rad apart, as at 4.5 rad/s and 30 fps.
    let (first, second) = (
        frame(&background, &layout, 0.5),
        frame(&background, &layout, 0.65),
    );
    c.bench_function("gif_frame_changed_rectangle", |b| {
        b.iter(|| {
            black_box(encode_frame(
                Palette::arm(),
                Some(&first),
                &second,
                (600, 600),
                None,
                armsim::deadline::Cancel::never(),
            ))
        })
    });
    c.bench_function("gif_frame_full", |b| {
        b.iter(|| {
            black_box(encode_frame(
                Palette::arm(),
                None,
                &second,
                (600, 600),
                None,
                armsim::deadline::Cancel::never(),
            ))
        })
    });
}

fn phase_plane(c: &mut Criterion) {
    let scenario = scenario("damped_driven.toml");
    let spec = scenario
        .outputs
        .iter()
        .find_map(|o| match &o.kind {
            OutputKind::Phase(spec) => Some(spec.clone()),
            _ => None,
        })
        .unwrap();
    c.bench_function("figure2_phase_portrait_compute", |b| {
        b.iter(|| black_box(portrait(&scenario, &spec, armsim::deadline::Cancel::never()).unwrap()))
    });
    let folder = tempfile::tempdir().unwrap();
    let mut only_phase = scenario.clone();
    only_phase
        .outputs
        .retain(|o| matches!(o.kind, OutputKind::Phase(_)));
    c.bench_function("figure2_phase_plane_png", |b| {
        b.iter(|| {
            black_box(
                render_scenario(
                    &only_phase,
                    folder.path(),
                    "x",
                    armsim::deadline::Cancel::never(),
                    &|_| {},
                )
                .unwrap(),
            )
        })
    });
}

/// The issue's target: a 600 × 450 map refined to its pixels within 3× the time of the
/// 200 × 150 grid alone (what was drawn before, as cells).
fn basin_maps(c: &mut Criterion) {
    let mut scenario = scenario("underpowered_basins.toml");
    scenario.outputs[0].size = (600, 450);
    let output = scenario.outputs[0].clone();
    let OutputKind::Basins(spec) = &output.kind else {
        panic!("the first output is the basin map");
    };
    let mut group = c.benchmark_group("basins");
    group.sample_size(10);
    group.bench_function("underpowered_grid_200x150", |b| {
        b.iter(|| black_box(basin_map(&scenario, spec, armsim::deadline::Cancel::never()).unwrap()))
    });
    let map = basin_map(&scenario, spec, armsim::deadline::Cancel::never()).unwrap();
    let look = armsim::render::figure::basin_look(&output, scenario.title.as_deref());
    let canvas = armsim::render::canvas(&output);
    // The plot without the trajectories' legend entries is a little larger: a fair bound.
    let plot = armsim::draw::basins::plot_rect(&canvas, &map, &[], &[], &look);
    let grid = PixelGrid::covering(plot, spec.theta, spec.omega).unwrap();
    group.bench_function("underpowered_refined_600x450_plot", |b| {
        b.iter(|| {
            black_box(
                refine_counting(
                    &scenario,
                    spec,
                    &grid,
                    armsim::deadline::Cancel::never(),
                    &AtomicU64::new(0),
                )
                .unwrap(),
            )
        })
    });
    let folder = tempfile::tempdir().unwrap();
    group.bench_function("underpowered_600x450_png", |b| {
        b.iter(|| {
            black_box(
                render_scenario(
                    &scenario,
                    folder.path(),
                    "x",
                    armsim::deadline::Cancel::never(),
                    &|_| {},
                )
                .unwrap(),
            )
        })
    });
    group.finish();
}

fn whole_animation(c: &mut Criterion) {
    let mut scenario = scenario("one_joint.toml");
    scenario
        .outputs
        .retain(|o| matches!(o.kind, OutputKind::Animation(_)));
    let folder = tempfile::tempdir().unwrap();
    let mut group = c.benchmark_group("animation");
    group.sample_size(10);
    group.bench_function("one_joint_601_frames_600x600", |b| {
        b.iter(|| {
            black_box(
                render_scenario(
                    &scenario,
                    folder.path(),
                    "x",
                    armsim::deadline::Cancel::never(),
                    &|_| {},
                )
                .unwrap(),
            )
        })
    });
    group.finish();
}

/// The 1-joint arm of §3.2 for 8 s at 30 fps (241 frames, 600 × 600) with a trail.
const SPIN: &str = r#"title = "1-joint problem (paper §3.2)"
duration = 8.0
fps = 30

[[joints]]
length = 1.0
mass = 1.0
friction = 0.2
torque = 10.0

[[outputs]]
kind = "animation"
file = "arm.gif"
trail = true
"#;

fn armsim(arguments: &[&str], folder: &Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_armsim"))
        .args(arguments)
        .current_dir(folder)
        .status()
        .unwrap();
    assert!(status.success());
}

fn whole_process(c: &mut Criterion) {
    let folder = tempfile::tempdir().unwrap();
    std::fs::write(folder.path().join("spin.toml"), SPIN).unwrap();
    let mut group = c.benchmark_group("process");
    group.sample_size(20);
    group.bench_function("spin_8s_241_frames_trail_600x600", |b| {
        b.iter(|| {
            armsim(
                &["render", "spin.toml", "--out", "out", "--quiet"],
                folder.path(),
            )
        })
    });
    // (Absent when a filter skipped that benchmark.)
    if let Ok(metadata) = std::fs::metadata(folder.path().join("out/spin/arm.gif")) {
        println!("spin_8s GIF: {} bytes", metadata.len());
    }
    // The same frames as an H.264 MP4 (issue 21: compare with the GIF, A/B in one sitting).
    #[cfg(feature = "mp4")]
    {
        std::fs::write(
            folder.path().join("spin_mp4.toml"),
            SPIN.replace("arm.gif", "arm.mp4"),
        )
        .unwrap();
        group.bench_function("spin_8s_241_frames_trail_600x600_mp4", |b| {
            b.iter(|| {
                armsim(
                    &["render", "spin_mp4.toml", "--out", "out", "--quiet"],
                    folder.path(),
                )
            })
        });
        if let Ok(metadata) = std::fs::metadata(folder.path().join("out/spin_mp4/arm.mp4")) {
            println!("spin_8s MP4: {} bytes", metadata.len());
        }
    }
    // Figures 3–5's arm: 200 × 150 starts followed up to 80 s (target ≤ 1 s).
    let basins = root().join("scenarios/underpowered_basins.toml");
    let basins = basins.to_str().unwrap();
    group.bench_function("basins_200x150_horizon_80", |b| {
        b.iter(|| {
            armsim(
                &["render", basins, "--out", "basins", "--quiet"],
                folder.path(),
            )
        })
    });
    let scenarios = root().join("scenarios");
    let scenarios = scenarios.to_str().unwrap();
    group.sample_size(10);
    group.bench_function("every_shipped_scenario_one_core", |b| {
        b.iter(|| {
            armsim(
                &[
                    "render", scenarios, "--out", "all", "--quiet", "--jobs", "1",
                ],
                folder.path(),
            )
        })
    });
    // The same scenarios under a slightly weaker gravity: every raster differs, so `diff`
    // decodes and compares every PNG and every GIF frame.
    let weaker = folder.path().join("weaker");
    std::fs::create_dir_all(&weaker).unwrap();
    for entry in std::fs::read_dir(root().join("scenarios")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&path).unwrap();
            if text.lines().any(|l| l.starts_with("gravity")) {
                continue; // these three show as missing
            }
            std::fs::write(
                weaker.join(path.file_name().unwrap()),
                format!("gravity = 9.78\n{text}"),
            )
            .unwrap();
        }
    }
    armsim(
        &["render", "weaker", "--out", "all-weaker", "--quiet"],
        folder.path(),
    );
    // (Again here, in case a filter skipped the benchmark above.)
    armsim(
        &["render", scenarios, "--out", "all", "--quiet"],
        folder.path(),
    );
    group.bench_function("diff_every_shipped_scenario_all_changed", |b| {
        b.iter(|| {
            let status = Command::new(env!("CARGO_BIN_EXE_armsim"))
                .args(["diff", "all", "all-weaker"])
                .current_dir(folder.path())
                .stdout(std::process::Stdio::null())
                .status()
                .unwrap();
            assert_eq!(status.code(), Some(1));
        })
    });
    group.finish();
}

criterion_group!(
    benches,
    drawing_and_encoding,
    phase_plane,
    basin_maps,
    whole_animation,
    whole_process
);
criterion_main!(benches);
