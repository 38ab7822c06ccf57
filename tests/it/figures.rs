//! Figure quality: anti-aliased sub-pixel ink, clear borders at every size, one picture in
//! PNG, SVG (rasterized by resvg) and PDF (rasterized by poppler's pdftoppm), and `scale`
//! as resolution only.

use crate::common;

use std::path::{Path, PathBuf};

use armsim::draw::arm::{self, ArmLayout, ArmPose};
use armsim::draw::canvas::Canvas;
use armsim::draw::style;
use armsim::encode::raster;
use armsim::render::render_scenario;
use armsim::scenario::{Format, Output, OutputKind, Scenario};

/// RGB pixels of an image.
struct Image {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn open(path: &Path) -> Self {
        let image = image::open(path).unwrap().to_rgb8();
        Self {
            width: image.width() as usize,
            height: image.height() as usize,
            rgb: image.into_raw(),
        }
    }

    fn from_rgba(width: u32, height: u32, rgba: &[u8]) -> Self {
        Self {
            width: width as usize,
            height: height as usize,
            rgb: rgba
                .chunks_exact(4)
                .flat_map(|p| {
                    // Unpremultiply over white where not opaque (resvg leaves no background).
                    let a = f64::from(p[3]) / 255.0;
                    [0, 1, 2].map(|c| (f64::from(p[c]) + 255.0 * (1.0 - a)).round() as u8)
                })
                .collect(),
        }
    }

    fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        let i = 3 * (y * self.width + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Root mean square difference over every channel, on 0–255.
    fn rms(&self, other: &Image) -> f64 {
        assert_eq!((self.width, self.height), (other.width, other.height));
        let sum: f64 = self
            .rgb
            .iter()
            .zip(&other.rgb)
            .map(|(&a, &b)| (f64::from(a) - f64::from(b)).powi(2))
            .sum();
        (sum / self.rgb.len() as f64).sqrt()
    }

    /// Each `factor` × `factor` block averaged.
    fn box_filtered(&self, factor: usize) -> Image {
        let (width, height) = (self.width / factor, self.height / factor);
        let mut rgb = Vec::with_capacity(3 * width * height);
        for y in 0..height {
            for x in 0..width {
                for c in 0..3 {
                    let mut sum = 0u32;
                    for dy in 0..factor {
                        for dx in 0..factor {
                            sum += u32::from(self.pixel(factor * x + dx, factor * y + dy)[c]);
                        }
                    }
                    rgb.push((f64::from(sum) / (factor * factor) as f64).round() as u8);
                }
            }
        }
        Image { width, height, rgb }
    }

    /// The image moved right by `dx` px (the left columns repeated).
    fn shifted(&self, dx: usize) -> Image {
        let mut rgb = self.rgb.clone();
        for y in 0..self.height {
            for x in 0..self.width {
                let p = self.pixel(x.saturating_sub(dx), y);
                rgb[3 * (y * self.width + x)..3 * (y * self.width + x) + 3].copy_from_slice(&p);
            }
        }
        Image {
            width: self.width,
            height: self.height,
            rgb,
        }
    }

    /// RMS difference of the two images box-filtered by 4: blind to how each renderer
    /// anti-aliases an edge, not to a mark moved by a pixel.
    fn structure_rms(&self, other: &Image) -> f64 {
        self.box_filtered(4).rms(&other.box_filtered(4))
    }

    /// Whether anything but background lies within `band` px of the edge.
    fn ink_at_border(&self, band: usize) -> Option<(usize, usize)> {
        let white = [255, 255, 255];
        for y in 0..self.height {
            for x in 0..self.width {
                let near =
                    x < band || y < band || x >= self.width - band || y >= self.height - band;
                if near && self.pixel(x, y) != white {
                    return Some((x, y));
                }
            }
        }
        None
    }
}

/// A pose drawn alone on white at `size`, as RGB.
fn pose_image(size: (u32, u32), points: &[(f64, f64)]) -> (Image, ArmLayout) {
    let layout = ArmLayout::new(size, 1.0, 1.0, None);
    let canvas = Canvas::new(size);
    canvas.clear(style::BACKGROUND.into());
    arm::draw_pose(
        &canvas,
        &layout,
        &ArmPose {
            points,
            trail: &[],
            caption: "",
            ghosts: &[],
            ..ArmPose::default()
        },
    );
    let pixmap = raster::render(&canvas.take(), 1.0, armsim::deadline::Cancel::never()).unwrap();
    (
        Image::from_rgba(pixmap.width(), pixmap.height(), pixmap.data()),
        layout,
    )
}

#[test]
fn a_steep_link_has_part_covered_pixels_along_both_edges() {
    // About 79° from the horizontal: aliased drawing had whole-pixel staircases here.
    let (image, layout) = pose_image((600, 600), &[(0.0, 0.0), (0.2, 1.0)]);
    let arm = [style::ARM.0, style::ARM.1, style::ARM.2];
    let (mut partial_left, mut partial_right, mut rows) = (0, 0, 0);
    let (_, top) = layout.to_px((0.2, 0.8));
    let (_, bottom) = layout.to_px((0.04, 0.2));
    for y in (top as usize)..(bottom as usize) {
        let row: Vec<[u8; 3]> = (0..image.width).map(|x| image.pixel(x, y)).collect();
        let Some(first) = row.iter().position(|p| *p != [255, 255, 255]) else {
            continue;
        };
        let last = row.iter().rposition(|p| *p != [255, 255, 255]).unwrap();
        rows += 1;
        // The outermost inked pixels of the 3 px link are blends, not the link's colour.
        partial_left += usize::from(row[first] != arm);
        partial_right += usize::from(row[last] != arm);
    }
    // Where an edge happens to fall on a pixel boundary its pixel is whole; aliased
    // drawing has no blends at all.
    assert!(rows > 100, "{rows}");
    assert!(partial_left * 10 >= rows * 7, "{partial_left} of {rows}");
    assert!(partial_right * 10 >= rows * 7, "{partial_right} of {rows}");
}

/// The centroid of everything that is not background, weighted by how far from white.
fn ink_centroid(image: &Image) -> (f64, f64) {
    let (mut sx, mut sy, mut total) = (0.0, 0.0, 0.0);
    for y in 0..image.height {
        for x in 0..image.width {
            let p = image.pixel(x, y);
            let ink: f64 = p.iter().map(|&c| 255.0 - f64::from(c)).sum();
            sx += ink * x as f64;
            sy += ink * y as f64;
            total += ink;
        }
    }
    (sx / total, sy / total)
}

#[test]
fn a_quarter_pixel_move_moves_the_ink_by_a_quarter_pixel() {
    let size = (300, 300);
    let points = [(0.0, 0.0), (0.55, 0.31), (0.2, 0.83)];
    let (before, layout) = pose_image(size, &points);
    // A quarter pixel in metres, along x and along y.
    let armsim::geometry::Rect { left, right, .. } = layout.frame.plot;
    let metre = (right - left) / (layout.frame.x.range.1 - layout.frame.x.range.0);
    for (dx, dy) in [(0.25, 0.0), (0.0, 0.25), (0.25, 0.25)] {
        let moved: Vec<(f64, f64)> = points
            .iter()
            .map(|&(x, y)| (x + dx / metre, y - dy / metre))
            .collect();
        // The base moves with the rest here: the whole drawing shifts.
        let (after, _) = pose_image(size, &moved);
        let (a, b) = (ink_centroid(&before), ink_centroid(&after));
        let shift = (b.0 - a.0, b.1 - a.1);
        assert!(
            (shift.0 - dx).abs() < 0.04 && (shift.1 - dy).abs() < 0.04,
            "moved ({dx}, {dy}) px, ink moved {shift:?}"
        );
    }
}

/// `scenario` with its outputs replaced.
fn with_outputs(mut scenario: Scenario, outputs: Vec<Output>) -> Scenario {
    scenario.outputs = outputs;
    scenario
}

/// An output like `base` written as `file` (its extension picks the format).
fn output_like(base: &Output, file: &str, size: (u32, u32), scale: f64) -> Output {
    let format = match Path::new(file).extension().and_then(|e| e.to_str()) {
        Some("png") => Format::Png,
        Some("svg") => Format::Svg,
        Some("pdf") => Format::Pdf,
        _ => Format::Gif,
    };
    Output {
        file: PathBuf::from(file),
        format,
        size,
        scale,
        ..base.clone()
    }
}

/// The three still kinds of `damped_driven.toml` (phase plane, time series, frame).
fn still_outputs() -> (Scenario, Vec<(&'static str, Output)>) {
    let scenario = common::load("damped_driven.toml");
    let phase = scenario
        .outputs
        .iter()
        .find(|o| matches!(o.kind, OutputKind::Phase(_)))
        .unwrap()
        .clone();
    let series = scenario
        .outputs
        .iter()
        .find(|o| matches!(o.kind, OutputKind::TimeSeries(_)))
        .unwrap()
        .clone();
    let frame = Output {
        kind: OutputKind::Frame(armsim::scenario::Frame {
            t: 7.3,
            show_target: false,
        }),
        ..series.clone()
    };
    (
        scenario,
        vec![("phase", phase), ("series", series), ("frame", frame)],
    )
}

#[test]
fn nothing_is_drawn_near_the_edge_at_any_size() {
    let (scenario, stills) = still_outputs();
    let folder = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for (name, base) in &stills {
        for size in [
            (64, 64),
            (100, 80),
            (150, 200),
            (200, 120),
            (350, 250),
            (1800, 1000),
        ] {
            let file = format!("{name}_{}x{}.png", size.0, size.1);
            outputs.push(output_like(base, &file, size, 1.0));
        }
    }
    let scenario = with_outputs(scenario, outputs.clone());
    render_scenario(
        &scenario,
        folder.path(),
        "x",
        armsim::deadline::Cancel::never(),
        &|_| {},
    )
    .unwrap();
    for output in &outputs {
        let image = Image::open(&folder.path().join(&output.file));
        assert_eq!(image.ink_at_border(2), None, "{}", output.file.display());
    }
}

#[test]
fn the_svg_rasterized_by_resvg_is_the_png() {
    let (scenario, stills) = still_outputs();
    let folder = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for (name, base) in &stills {
        outputs.push(output_like(base, &format!("{name}.png"), (500, 400), 1.0));
        outputs.push(output_like(base, &format!("{name}.svg"), (500, 400), 1.0));
    }
    let scenario = with_outputs(scenario, outputs);
    render_scenario(
        &scenario,
        folder.path(),
        "x",
        armsim::deadline::Cancel::never(),
        &|_| {},
    )
    .unwrap();
    for (name, _) in &stills {
        let png = Image::open(&folder.path().join(format!("{name}.png")));
        let text = std::fs::read_to_string(folder.path().join(format!("{name}.svg"))).unwrap();
        let tree = resvg::usvg::Tree::from_str(&text, &resvg::usvg::Options::default()).unwrap();
        // Width and height are the PNG's pixel size.
        assert_eq!(
            (tree.size().width(), tree.size().height()),
            (png.width as f32, png.height as f32)
        );
        let mut pixmap =
            resvg::tiny_skia::Pixmap::new(png.width as u32, png.height as u32).unwrap();
        resvg::render(
            &tree,
            resvg::tiny_skia::Transform::default(),
            &mut pixmap.as_mut(),
        );
        let svg = Image::from_rgba(pixmap.width(), pixmap.height(), pixmap.data());
        let (rms, structure) = (png.rms(&svg), png.structure_rms(&svg));
        assert!(
            rms < 5.0 && structure < 2.5,
            "{name}: RMS {rms:.2}, {structure:.2} filtered, between SVG and PNG"
        );
        // The bound tells a one-pixel shift apart.
        assert!(png.structure_rms(&png.shifted(1)) > 2.5, "{name}");
    }
}

/// Whether a poppler tool can be run; under `CI=true` a missing tool fails the test.
fn available(tool: &str) -> bool {
    common::pdf::available(tool)
}

#[test]
fn the_pdf_rasterized_by_pdftoppm_is_the_png() {
    if !available("pdftoppm") {
        return;
    }
    let (scenario, stills) = still_outputs();
    let folder = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for (name, base) in &stills {
        outputs.push(output_like(base, &format!("{name}.png"), (500, 400), 1.0));
        outputs.push(output_like(base, &format!("{name}.pdf"), (500, 400), 1.0));
    }
    let scenario = with_outputs(scenario, outputs);
    render_scenario(
        &scenario,
        folder.path(),
        "x",
        armsim::deadline::Cancel::never(),
        &|_| {},
    )
    .unwrap();
    for (name, _) in &stills {
        let pdf = folder.path().join(format!("{name}.pdf"));
        let bytes = std::fs::read(&pdf).unwrap();
        // Vector only: no raster image, and text in the embedded font (none to go missing).
        let text = String::from_utf8_lossy(&bytes);
        assert!(!text.contains("/Image"), "{name}");
        assert!(text.contains("/FontFile2"), "{name}");
        // 100 logical px per inch: a 500 × 400 figure is a 5 × 4 in page.
        let prefix = folder.path().join(format!("{name}-page"));
        let status = std::process::Command::new("pdftoppm")
            .args(["-r", "100", "-png", "-singlefile"])
            .arg(&pdf)
            .arg(&prefix)
            .status()
            .unwrap();
        assert!(status.success());
        let raster = Image::open(&prefix.with_extension("png"));
        let png = Image::open(&folder.path().join(format!("{name}.png")));
        // poppler draws hairlines at least a pixel wide and anti-aliases otherwise: the
        // same marks in the same places, with other edges.
        let structure = png.structure_rms(&raster);
        assert!(
            structure < 5.5,
            "{name}: RMS {structure:.2} filtered between PDF and PNG"
        );
        assert!(png.structure_rms(&png.shifted(1)) > 5.5, "{name}");
    }
}

#[test]
fn a_scale_2_render_box_filtered_is_the_scale_1_render() {
    let (scenario, stills) = still_outputs();
    let folder = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for (name, base) in &stills {
        outputs.push(output_like(base, &format!("{name}_1.png"), (400, 300), 1.0));
        outputs.push(output_like(base, &format!("{name}_2.png"), (400, 300), 2.0));
    }
    let scenario = with_outputs(scenario, outputs);
    render_scenario(
        &scenario,
        folder.path(),
        "x",
        armsim::deadline::Cancel::never(),
        &|_| {},
    )
    .unwrap();
    for (name, _) in &stills {
        let one = Image::open(&folder.path().join(format!("{name}_1.png")));
        let two = Image::open(&folder.path().join(format!("{name}_2.png")));
        assert_eq!((two.width, two.height), (800, 600), "{name}");
        let two = two.box_filtered(2);
        let (rms, structure) = (one.rms(&two), one.structure_rms(&two));
        // Frame, tick and grid lines are snapped to each render's own pixels (as Agg
        // does), so at the two scales a line may sit half a logical pixel apart, and a
        // 1 px line at scale 1 against a 2 px one box-filtered to two half-tones: more
        // pixel-exact difference (under 6.0 before snapping; 7.8, 16.0 and 8.2 for the
        // phase plane, series and frame with it) and in the structure (2.6 to 3.7), still
        // well short of what a one-pixel shift of the picture makes (8 to 10).
        assert!(
            rms < 17.0 && structure < 4.0,
            "{name}: RMS {rms:.2}, {structure:.2} filtered"
        );
        let shifted = one.structure_rms(&one.shifted(1));
        assert!(shifted > 6.0, "{name}: {shifted:.2} for a shift");
    }
}

#[test]
fn phase_trajectories_stay_within_half_a_pixel_of_their_chords() {
    // A fast spin (about 50 rad/s) seen whole and zoomed into its velocity ripple (where a
    // fixed 200 samples per second strays a pixel), and Figure 2's arm, on 800 × 600.
    for (text, theta, omega) in [
        (
            "duration = 30.0\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\ntorque = 10.0\n",
            (0.0, 1400.0),
            (49.5, 50.5),
        ),
        (
            "duration = 6.0\n[[joints]]\nlength = 1.0\nmass = 1.0\nfriction = 0.2\ntorque = 10.0\n",
            (-2.0, 250.0),
            (-5.0, 55.0),
        ),
        (
            "duration = 20.0\n[[joints]]\nlength = 5.0\nmass = 1.0\nfriction = 0.5\ntorque = 50.0\n",
            (-2.0, 30.0),
            (-4.0, 7.0),
        ),
    ] {
        let scenario = common::scenario(text);
        let spec = armsim::scenario::Phase {
            joint: 0,
            theta,
            omega,
            arrows: (4, 4),
            trajectories: vec![(0.0, 0.0)],
            separatrices: false,
        };
        let pixels = (800.0, 600.0);
        let portrait = armsim::analysis::phase::portrait_at(
            &scenario,
            &spec,
            pixels,
            armsim::deadline::Cancel::never(),
        )
        .unwrap();
        let curve = &portrait.curves[0];
        let to_px = |(th, om): (f64, f64)| {
            (
                (th - theta.0) / (theta.1 - theta.0) * pixels.0,
                (om - omega.0) / (omega.1 - omega.0) * pixels.1,
            )
        };
        // The curve halfway between samples, from a run of its own.
        let model = scenario.build_model();
        let end = scenario.frame_clock().end();
        let mut reference = armsim::trajectory::Trajectory::new(
            model.as_ref(),
            &scenario.solver,
            armsim::deadline::Cancel::never(),
            0.0,
            &scenario.initial_state(),
            end,
        );
        let mut worst: f64 = 0.0;
        for k in 1..curve.points.len() {
            let middle = 0.5 * (curve.times[k - 1] + curve.times[k]);
            let state = reference.state_at(middle).unwrap();
            let (a, b, m) = (
                to_px(curve.points[k - 1]),
                to_px(curve.points[k]),
                to_px((state[0], state[1])),
            );
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let length = dx.hypot(dy);
            let distance = if length > 0.0 {
                ((m.0 - a.0) * dy - (m.1 - a.1) * dx).abs() / length
            } else {
                (m.0 - a.0).hypot(m.1 - a.1)
            };
            worst = worst.max(distance);
        }
        assert!(worst < 0.5, "a chord strays {worst:.3} px from the curve");
    }
}

#[test]
fn degrees_on_the_axes_draw_the_same_figure_with_other_labels() {
    // The same phase plane in rad and in deg: the data land on the same pixels, only the
    // tick labels and axis titles differ, so most of the image is the same.
    let (scenario, stills) = still_outputs();
    let base = &stills[0].1;
    let folder = tempfile::tempdir().unwrap();
    let rad = output_like(base, "rad.png", (500, 400), 1.0);
    let deg = Output {
        degrees: true,
        ..output_like(base, "deg.png", (500, 400), 1.0)
    };
    let scenario = with_outputs(scenario, vec![rad, deg]);
    render_scenario(
        &scenario,
        folder.path(),
        "x",
        armsim::deadline::Cancel::never(),
        &|_| {},
    )
    .unwrap();
    let (a, b) = (
        Image::open(&folder.path().join("rad.png")),
        Image::open(&folder.path().join("deg.png")),
    );
    assert!(a.rms(&b) > 0.5, "the labels differ");
    assert!(a.structure_rms(&b) < 25.0, "{}", a.structure_rms(&b));
}
