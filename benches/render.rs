//! Speed of the renderer: one arm frame drawn, one frame compressed, a phase plane, and
//! the §3.2 animation end to end (minus process start-up).

use std::hint::black_box;
use std::path::Path;

use armsim::draw::arm::{self, ArmLayout, ArmPose};
use armsim::encode::gif::encode_frame;
use armsim::encode::palette::Palette;
use armsim::phase::portrait;
use armsim::render::render_scenario;
use armsim::scenario::{OutputKind, Scenario};
use criterion::{Criterion, criterion_group, criterion_main};
use plotters::prelude::*;

const SIZE: (u32, u32) = (600, 600);

fn scenario(name: &str) -> Scenario {
    Scenario::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(name),
    )
    .unwrap()
}

fn background(layout: &ArmLayout) -> Vec<u8> {
    let mut rgb = vec![0u8; 3 * 600 * 600];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
        arm::draw_background(&root, layout, Some("1-joint problem"), &[]).unwrap();
    }
    rgb
}

fn frame(background: &[u8], layout: &ArmLayout, angle: f64) -> Vec<u8> {
    let mut rgb = background.to_vec();
    let points = [(0.0, 0.0), (angle.cos(), angle.sin())];
    let caption = arm::caption(angle, [4.0].into_iter());
    {
        let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
        let pose = ArmPose {
            points: &points,
            trail: &[],
            caption: &caption,
            ghosts: &[],
        };
        arm::draw_pose(&root, layout, &pose).unwrap();
    }
    rgb
}

fn drawing_and_encoding(c: &mut Criterion) {
    let layout = ArmLayout::new(SIZE, 1.0, true);
    let background = background(&layout);
    c.bench_function("arm_pose_600x600", |b| {
        b.iter(|| {
            let points = [(0.0, 0.0), (0.6, 0.8)];
            let mut rgb = background.clone();
            let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
            let pose = ArmPose {
                points: &points,
                trail: &[],
                caption: "Time = 12.3 s  Velocity: 4.0 rad/s",
                ghosts: &[],
            };
            arm::draw_pose(&root, &layout, &pose).unwrap();
            drop(root);
            black_box(rgb)
        })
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
        b.iter(|| black_box(portrait(&scenario, &spec).unwrap()))
    });
    let folder = tempfile::tempdir().unwrap();
    let mut only_phase = scenario.clone();
    only_phase
        .outputs
        .retain(|o| matches!(o.kind, OutputKind::Phase(_)));
    c.bench_function("figure2_phase_plane_png", |b| {
        b.iter(|| black_box(render_scenario(&only_phase, folder.path(), "x", &|_| {}).unwrap()))
    });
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
        b.iter(|| black_box(render_scenario(&scenario, folder.path(), "x", &|_| {}).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, drawing_and_encoding, phase_plane, whole_animation);
criterion_main!(benches);
