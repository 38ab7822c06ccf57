//! The library's drawing, without an output folder: a scenario's arm at any time as RGBA
//! ([`draw_frame`]), an animation's frames in order ([`animation_frames`]) and any still
//! output as a [`Figure`] that gives PNG, SVG or PDF bytes ([`draw_still`]). Rendering a
//! scenario into its folder ([`super::render_scenario`]) draws through the same functions
//! and then writes; the folder, manifest, locks and warning lines stay there.

use crate::deadline::Cancel;
use crate::scenario::{MAX_PIXEL_SIDE, Output, OutputKind, Scenario};

use super::still::still_of;

use super::figure::Figure;
use super::{Drawing, RenderError, Rgba};

/// Draws the still `output` of `scenario` in memory: a frame, strobe, phase plane, basin
/// map, sweep, time series or composed figure, computed as `render` computes it, so that
/// [`Figure::bytes`] are the bytes `render` writes. `output` is one of `scenario.outputs`
/// (warnings and composed figures' panels are found by its place there).
///
/// ```
/// use std::path::Path;
/// let text = r#"
///     duration = 2
///     [[joints]]
///     length = 1
///     mass = 1
///     friction = 0.5
///     angle = 1
///     [[outputs]]
///     kind = "frame"
///     file = "arm.png"
///     size = [200, 150]
///     t = 1
/// "#;
/// let scenario = armsim::scenario::Scenario::parse(text, Path::new("x.toml")).unwrap();
/// let figure = armsim::draw_still(&scenario, &scenario.outputs[0]).unwrap();
/// assert!(figure.png().unwrap().starts_with(b"\x89PNG"));
/// assert!(figure.svg().unwrap().starts_with(b"<svg"));
/// assert!(figure.pdf().unwrap().starts_with(b"%PDF"));
/// assert!(figure.warnings().is_empty());
/// ```
pub fn draw_still(scenario: &Scenario, output: &Output) -> Result<Figure, RenderError> {
    still(&Drawing::new(scenario, Cancel::never()), output)
}

/// [`draw_still`] with `drawing`'s warnings: those noted while drawing go with the figure.
pub fn still(drawing: &Drawing<'_>, output: &Output) -> Result<Figure, RenderError> {
    let Some(still) = still_of(&output.kind) else {
        return Err(drawing.failure(
            output,
            "an animation is not a still (its frames: animation_frames)",
        ));
    };
    let mut figure = still.draw(drawing, output)?;
    figure.noted = drawing.take_noted();
    Ok(figure)
}

/// Draws the arm of `scenario` at `t` (s) as an animation frame of `size` (width, height)
/// device px: the pose over the background, from the same drawing and rasterizer as the
/// frames of a GIF (whose pixels are these, each mapped to its palette). It is drawn with
/// the look of the scenario's first animation (title, caption, angle unit, target pose;
/// the default animation's without one) at scale 1, and without the trail, which needs the
/// samples before `t` ([`animation_frames`] draws it).
///
/// ```
/// use std::path::Path;
/// let text = "duration = 1\n[[joints]]\nlength = 1\nmass = 1\nangle = 1\n";
/// let scenario = armsim::scenario::Scenario::parse(text, Path::new("x.toml")).unwrap();
/// let frame = armsim::draw_frame(&scenario, 0.5, (160, 120)).unwrap();
/// assert_eq!((frame.width, frame.height), (160, 120));
/// assert_eq!(frame.data.len(), 160 * 120 * 4);
/// // Opaque everywhere.
/// assert!(frame.data.chunks(4).all(|pixel| pixel[3] == 255));
/// ```
pub fn draw_frame(scenario: &Scenario, t: f64, size: (u32, u32)) -> Result<Rgba, RenderError> {
    let drawing = Drawing::new(scenario, Cancel::never());
    let output = frame_look(scenario, size);
    check_frame_size(&drawing, &output, size)?;
    if !t.is_finite() {
        return Err(drawing.failure(&output, format!("t must be a number of seconds (got {t})")));
    }
    super::animation::frame_at(&drawing, &output, t)
}

/// An arm drawn in any state, as an animation frame of the scenario draws it, on a
/// background rasterized once: for states that do not come from the scenario's own run (an
/// environment stepped by an agent, a state computed elsewhere). Its frames are
/// [`draw_frame`]'s, without the scenario's variants.
pub struct ArmPainter {
    arm: crate::model::Arm,
    layout: crate::draw::arm::ArmLayout,
    size: (u32, u32),
    background: Vec<u8>,
    caption: bool,
    degrees: bool,
    stops: Vec<Option<(f64, f64)>>,
}

impl ArmPainter {
    /// Frames of `size` (width, height) device px in the look of the scenario's first
    /// animation (the default animation's without one); `target` names a target pose in
    /// the figure's note.
    pub fn new(scenario: &Scenario, size: (u32, u32), target: bool) -> Result<Self, RenderError> {
        let drawing = Drawing::new(scenario, Cancel::never());
        let mut output = frame_look(scenario, size);
        check_frame_size(&drawing, &output, size)?;
        let OutputKind::Animation(spec) = &mut output.kind else {
            unreachable!("frame_look gives an animation");
        };
        spec.show_target = target;
        // Only the background's note reads the variants: a painter draws none.
        let mut alone = scenario.clone();
        alone.variants.clear();
        let drawing = Drawing::new(&alone, Cancel::never());
        let OutputKind::Animation(spec) = &output.kind else {
            unreachable!("frame_look gives an animation");
        };
        let plan = super::animation::AnimationPlan::new(&drawing, 0, &output, spec);
        let background = plan.background(&drawing)?;
        Ok(Self {
            arm: scenario.arm.clone(),
            layout: plan.layout.clone(),
            size: plan.size,
            background,
            caption: output.caption,
            degrees: output.degrees,
            stops: super::run::joint_stops(scenario),
        })
    }

    /// Whether this painter's frames of `scenario` are [`draw_frame`]'s: the scenario has
    /// no variants to draw faint and its animation no target pose.
    pub fn draws_alone(scenario: &Scenario) -> bool {
        let target = scenario.outputs.iter().find_map(|o| match &o.kind {
            OutputKind::Animation(spec) => Some(spec.show_target),
            _ => None,
        });
        scenario.variants.is_empty() && !target.unwrap_or(false)
    }

    /// The arm of `scenario` (the one this painter was made for) at `t` (s), run there as
    /// [`draw_frame`] runs it: its pixels for a scenario that [`Self::draws_alone`].
    pub fn frame_of(&self, scenario: &Scenario, t: f64) -> Result<Rgba, RenderError> {
        let model = scenario.build_model();
        let state = super::run::state_at(
            scenario,
            model.as_ref(),
            &scenario.initial_state(),
            t,
            Cancel::never(),
        )
        .map_err(|reason| crate::trajectory::RunError {
            file: scenario.path.clone(),
            reason,
        })?;
        Ok(self.paint(t, &state, &[]))
    }

    /// The arm in `state` ([θ₁, θ₁', …], absolute angles) at `t` (s, for the caption), with
    /// the faint dashed pose `target` (base first, m; empty for none).
    pub fn paint(&self, t: f64, state: &[f64], target: &[(f64, f64)]) -> Rgba {
        let points = super::run::arm_points(&self.arm, state);
        let caption = if self.caption {
            crate::draw::arm::caption(
                t,
                state[..2 * self.arm.joint_count()]
                    .iter()
                    .skip(1)
                    .step_by(2)
                    .copied(),
                self.degrees,
            )
        } else {
            String::new()
        };
        let pose = crate::draw::arm::ArmPose {
            points: &points,
            caption: &caption,
            target,
            stops: &self.stops,
            ..Default::default()
        };
        let mut data = self.background.clone();
        super::animation::draw_pose_pixels(&mut data, self.size, &self.layout, &pose);
        Rgba {
            width: self.size.0,
            height: self.size.1,
            data,
        }
    }
}

/// The look of a frame of `size`: the scenario's first animation's (the default
/// animation's without one) at scale 1.
fn frame_look(scenario: &Scenario, size: (u32, u32)) -> Output {
    let look = scenario
        .outputs
        .iter()
        .find(|o| matches!(o.kind, OutputKind::Animation(_)))
        .cloned()
        .unwrap_or_else(Output::default_animation);
    Output {
        size,
        scale: 1.0,
        physical: None,
        ..look
    }
}

fn check_frame_size(
    drawing: &Drawing<'_>,
    output: &Output,
    size: (u32, u32),
) -> Result<(), RenderError> {
    let side = |v: u32| v >= 1 && f64::from(v) <= MAX_PIXEL_SIDE;
    if side(size.0) && side(size.1) {
        Ok(())
    } else {
        Err(drawing.failure(
            output,
            format!(
                "a frame is 1 to {MAX_PIXEL_SIDE} px a side (got {} × {})",
                size.0, size.1
            ),
        ))
    }
}

/// Hands every frame of the animation `output` of `scenario` to `on_frame`, in order, as
/// RGBA of the animation's device pixels, trail and all: the frames `render` encodes into
/// its GIF, APNG or MP4, drawn in memory. `output` is one of `scenario.outputs`. Gives how
/// many frames there were.
///
/// ```
/// use std::path::Path;
/// let text = "duration = 1\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\nangle = 1\n\
///     [[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [100, 80]\ntrail = true\n";
/// let scenario = armsim::scenario::Scenario::parse(text, Path::new("x.toml")).unwrap();
/// let mut sizes = Vec::new();
/// let count = armsim::animation_frames(&scenario, &scenario.outputs[0], &mut |frame| {
///     sizes.push((frame.width, frame.height));
/// })
/// .unwrap();
/// assert_eq!(count, 11);
/// assert!(sizes.iter().all(|&size| size == (100, 80)));
/// ```
pub fn animation_frames(
    scenario: &Scenario,
    output: &Output,
    on_frame: &mut dyn FnMut(&Rgba),
) -> Result<u64, RenderError> {
    super::pass::frames(&Drawing::new(scenario, Cancel::never()), output, on_frame)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use image::AnimationDecoder;

    use super::*;
    use crate::encode::palette::Palette;

    /// Two joints, a variant drawn faint, a controller's target: everything a frame shows.
    const ARM: &str = "duration = 2\nfps = 10\ntitle = \"Two links\"\ncompare = [\"paper\", \"rigid\"]\n\
        [[joints]]\nlength = 1\nmass = 1\nfriction = 0.3\ntorque = 2\nangle = 1\n\
        [[joints]]\nlength = 0.7\nmass = 0.5\nfriction = 0.1\nangle = -0.5\n\
        [joints.controller]\ntarget = 0.3\nkp = 20\nkd = 2\n";

    fn rendered(text: &str, folder: &Path) -> Scenario {
        let scenario = Scenario::parse(text, Path::new("x.toml")).unwrap();
        super::super::render_scenario(&scenario, folder, "x", Cancel::never(), &|_| {}).unwrap();
        scenario
    }

    fn gif_frames(path: &Path) -> Vec<image::RgbaImage> {
        let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
        let decoder = image::codecs::gif::GifDecoder::new(file).unwrap();
        let frames = decoder.into_frames().collect_frames().unwrap();
        frames.into_iter().map(|f| f.into_buffer()).collect()
    }

    /// Whether `rgba`, each pixel mapped to the arm palette, is the decoded GIF frame.
    fn same_after_palette(rgba: &Rgba, frame: &image::RgbaImage) -> bool {
        let palette = Palette::arm();
        (rgba.width, rgba.height) == frame.dimensions()
            && rgba.data.chunks(4).zip(frame.pixels()).all(|(p, got)| {
                palette.color(palette.index([p[0], p[1], p[2]])) == [got[0], got[1], got[2]]
            })
    }

    #[test]
    fn a_painter_draws_what_draw_frame_draws_in_the_same_state() {
        let text = "duration = 2\nfps = 10\ntitle = \"Two links\"\n\
            [[joints]]\nlength = 1\nmass = 1\nangle = 0.3\n\
            [[joints]]\nlength = 0.6\nmass = 0.5\nangle = -1\nvelocity = 2\n";
        let scenario = Scenario::parse(text, Path::new("p.toml")).unwrap();
        let t = 1.3;
        let expected = draw_frame(&scenario, t, (240, 180)).unwrap();
        // The state at t from an independent run of the same scenario.
        let mut state = Vec::new();
        crate::simulate::simulate::<crate::trajectory::RunError>(
            &scenario,
            0.0,
            Cancel::never(),
            |frame| {
                if frame.index == 13 {
                    state = frame.state.to_vec();
                }
                Ok(())
            },
        )
        .unwrap();
        let painter = ArmPainter::new(&scenario, (240, 180), false).unwrap();
        let painted = painter.paint(t, &state, &[]);
        assert!(ArmPainter::draws_alone(&scenario));
        assert!(painter.frame_of(&scenario, t).unwrap().data == expected.data);
        assert_eq!((painted.width, painted.height), (240, 180));
        assert!(painted.data == expected.data, "the painted frame differs");
        // A target pose adds faint pixels; a bad size is refused.
        let with_target = ArmPainter::new(&scenario, (240, 180), true).unwrap();
        let marked = with_target.paint(t, &state, &[(0.0, 0.0), (0.5, 0.5)]);
        assert!(marked.data != painted.data);
        assert!(ArmPainter::new(&scenario, (0, 10), false).is_err());
    }

    #[test]
    fn a_frame_drawn_in_memory_is_the_gif_frame_of_that_time() {
        let folder = tempfile::tempdir().unwrap();
        let text = format!(
            "{ARM}[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [240, 180]\n"
        );
        let scenario = rendered(&text, folder.path());
        let frames = gif_frames(&folder.path().join("a.gif"));
        assert_eq!(frames.len(), 21);
        for k in [0, 1, 7, 20] {
            let frame = draw_frame(&scenario, k as f64 / 10.0, (240, 180)).unwrap();
            assert!(same_after_palette(&frame, &frames[k]), "frame {k}");
        }
        // Another time's frame is not.
        let later = draw_frame(&scenario, 0.8, (240, 180)).unwrap();
        assert!(!same_after_palette(&later, &frames[7]));
    }

    #[test]
    fn animation_frames_are_the_gif_frames_trail_and_all() {
        let folder = tempfile::tempdir().unwrap();
        let text = format!(
            "{ARM}[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [200, 160]\n\
             trail = true\ntrail_fade = true\nshow_target = true\n\
             [[outputs]]\nkind = \"animation\"\nfile = \"b.gif\"\nsize = [120, 120]\nevery = 3\n\
             [[outputs]]\nkind = \"timeseries\"\nfile = \"s.svg\"\n"
        );
        let scenario = rendered(&text, folder.path());
        for (index, file) in [(0, "a.gif"), (1, "b.gif")] {
            let expected = gif_frames(&folder.path().join(file));
            let mut drawn = Vec::new();
            let count = animation_frames(&scenario, &scenario.outputs[index], &mut |frame| {
                drawn.push(frame.clone())
            })
            .unwrap();
            assert_eq!(count as usize, expected.len(), "{file}");
            for (k, (frame, gif)) in drawn.iter().zip(&expected).enumerate() {
                assert!(same_after_palette(frame, gif), "{file} frame {k}");
            }
        }
    }

    #[test]
    fn stills_drawn_in_memory_are_the_files_render_writes() {
        let folder = tempfile::tempdir().unwrap();
        let text = format!(
            "{ARM}[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [100, 100]\ntrail = true\n\
             [[outputs]]\nkind = \"timeseries\"\nfile = \"s.png\"\nsize = [300, 200]\n\
             [[outputs]]\nkind = \"frame\"\nfile = \"f.svg\"\nt = 1.5\n\
             [[outputs]]\nkind = \"strobe\"\nfile = \"st.pdf\"\ntimes = [0, 0.5, 1]\n\
             [[outputs]]\nkind = \"figure\"\nfile = \"c.png\"\nsize = [400, 200]\npanels = [\"f.svg\", \"s.png\"]\nlayout = [1, 2]\n"
        );
        let scenario = rendered(&text, folder.path());
        for output in &scenario.outputs[1..] {
            let figure = draw_still(&scenario, output).unwrap();
            let written = std::fs::read(folder.path().join(&output.file)).unwrap();
            assert!(
                figure.bytes().unwrap() == written,
                "{}",
                output.file.display()
            );
        }
        let animation = draw_still(&scenario, &scenario.outputs[0]);
        assert!(animation.is_err());
    }
}
