//! `[[outputs]]` tables: what a scenario renders. Each has a `kind` and a `file` (its
//! extension picks the format); the other fields belong to one kind each.

use std::path::{Component, Path, PathBuf};

use serde::Deserialize;

use super::constant;
use super::constant::Constant;

mod animation;
mod basins;
mod figure;
mod frame;
mod phase;
mod sizes;
mod strobe;
mod sweep;
mod timeseries;

pub use animation::{
    Animation, DEFAULT_QUALITY as DEFAULT_MP4_QUALITY, quantizer as mp4_quantizer,
};
pub use basins::Basins;
pub use figure::Composed;
pub use phase::Phase;
pub use strobe::{Shading, Strobe};
pub use sweep::{Direction, Parameter, Start, Sweep};
pub use timeseries::Panel;

/// Smallest and largest image side, px.
pub const IMAGE_SIDE: (u32, u32) = (64, 4096);
/// Image formats, picked by the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Gif,
    /// H.264 in MP4 (animations only).
    Mp4,
    Png,
    Svg,
    Pdf,
}

/// Smallest and largest `scale`.
pub const SCALE: (f64, f64) = (0.5, 8.0);
/// Largest side of an image in device pixels (`size × scale`).
pub const MAX_PIXEL_SIDE: f64 = 16384.0;

/// Where a figure's legend goes.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Legend {
    /// A corner that hides no data, else outside the axes.
    Best,
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
    /// Right of the axes.
    Outside,
    None,
}

/// One artifact a scenario renders.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Relative path below the scenario's output folder.
    pub file: PathBuf,
    pub format: Format,
    /// Width and height, logical px (1/100 in): `size`, or `width` and `height` rounded.
    pub size: (u32, u32),
    /// Device pixels per logical pixel: the image is `extent × scale` px, and every length
    /// in it scales together (`scale`, or `dpi` / 100).
    pub scale: f64,
    /// Width and height, logical px, exact, when `width` and `height` gave them
    /// (`width = "89mm"` is 350.39 px): text and lines are then matplotlib's sizes in pt
    /// (10 pt text, 1.5 pt lines) rather than growing with √size.
    pub physical: Option<(f64, f64)>,
    /// Em size of the text, pt (`font_size`); `None` keeps the default.
    pub font_size: Option<f64>,
    /// Where the legend goes (phase planes and time series).
    pub legend: Legend,
    /// Whether arm figures show the time and velocity caption.
    pub caption: bool,
    /// The figure's title, instead of the scenario's.
    pub title: Option<String>,
    /// Angles in degrees (`angle_unit = "deg"`): the axes of phase planes, basin maps and
    /// time series, and the captions of animations and frames.
    pub degrees: bool,
    /// Ticks of angle axes in radians at multiples of π/4, π/2, π, 2π … written as π
    /// fractions where they help (`angle_ticks = "pi"`, the default), or decimal
    /// (`"decimal"`).
    pub pi_ticks: bool,
    pub kind: OutputKind,
}

#[derive(Debug, Clone, PartialEq)]
pub enum OutputKind {
    /// The arm moving, as a GIF (or an APNG, for a `.png` file).
    Animation(Animation),
    /// θ' against θ for one joint: a vector field with trajectories.
    Phase(Phase),
    /// Quantities against time, one panel each (θᵢ, θᵢ' and energy unless `panels` says).
    TimeSeries {
        panels: Vec<Panel>,
        /// The joints drawn (0-based, in the order given); all when empty.
        joints: Vec<usize>,
        /// The stretch of time shown, s; the whole run when `None`.
        span: Option<(f64, f64)>,
    },
    /// One still of the arm at time `t`, s, with the controllers' target pose drawn faint
    /// when `show_target`.
    Frame { t: f64, show_target: bool },
    /// Where each start (θ₀, θ̇₀) of one joint ends, as a map coloured by attractor.
    Basins(Basins),
    /// Terminal velocity of one joint against a parameter, by continuation.
    Sweep(Sweep),
    /// The arm at many instants in one still, a multiple exposure.
    Strobe(Strobe),
    /// Other stills of the scenario as lettered panels of one figure.
    Figure(Composed),
}

/// The unit figures label angles in.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum AngleUnit {
    Rad,
    Deg,
}

/// How angle axes in radians are ticked.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum AngleTicks {
    /// Multiples of π/4, π/2, π, 2π …, written as π fractions, where they help.
    Pi,
    /// matplotlib's round numbers.
    Decimal,
}

impl Output {
    /// The animation a scenario without `[[outputs]]` renders: `arm.gif`, 600 × 600 px.
    pub fn default_animation() -> Self {
        Output {
            file: PathBuf::from("arm.gif"),
            format: Format::Gif,
            size: (600, 600),
            scale: 1.0,
            physical: None,
            font_size: None,
            legend: Legend::Best,
            caption: true,
            title: None,
            degrees: false,
            pi_ticks: true,
            kind: OutputKind::Animation(Animation {
                trail: false,
                trail_seconds: 2.0,
                trail_fade: false,
                show_target: false,
                speed: 1.0,
                every: 1,
                quality: None,
            }),
        }
    }

    /// Width and height, logical px: exact for a physical size, else `size`.
    pub fn extent(&self) -> (f64, f64) {
        self.physical
            .unwrap_or((f64::from(self.size.0), f64::from(self.size.1)))
    }
}

/// The names of the output kinds, as scenario files and manifests write them.
pub const OUTPUT_KINDS: [&str; 8] = [
    "animation",
    "phase",
    "timeseries",
    "frame",
    "basins",
    "sweep",
    "strobe",
    "figure",
];

impl OutputKind {
    /// The name used in scenario files and the manifest (one of [`OUTPUT_KINDS`]).
    pub fn name(&self) -> &'static str {
        match self {
            OutputKind::Animation(_) => "animation",
            OutputKind::Phase(_) => "phase",
            OutputKind::TimeSeries { .. } => "timeseries",
            OutputKind::Frame { .. } => "frame",
            OutputKind::Basins(_) => "basins",
            OutputKind::Sweep(_) => "sweep",
            OutputKind::Strobe(_) => "strobe",
            OutputKind::Figure(_) => "figure",
        }
    }
}

#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum RawKind {
    Animation,
    Phase,
    Timeseries,
    Frame,
    Basins,
    Sweep,
    Strobe,
    Figure,
}

impl RawKind {
    fn name(self) -> &'static str {
        match self {
            RawKind::Animation => "animation",
            RawKind::Phase => "phase",
            RawKind::Timeseries => "timeseries",
            RawKind::Frame => "frame",
            RawKind::Basins => "basins",
            RawKind::Sweep => "sweep",
            RawKind::Strobe => "strobe",
            RawKind::Figure => "figure",
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutput {
    kind: RawKind,
    file: String,
    size: Option<[u32; 2]>,
    width: Option<toml::Value>,
    height: Option<toml::Value>,
    dpi: Option<f64>,
    font_size: Option<f64>,
    trail: Option<bool>,
    trail_seconds: Option<f64>,
    trail_fade: Option<bool>,
    show_target: Option<bool>,
    speed: Option<f64>,
    /// Frames for an animation (a whole number), s for a strobe.
    every: Option<toml::Value>,
    times: Option<Vec<f64>>,
    fade: Option<bool>,
    color: Option<String>,
    joint: Option<u64>,
    theta: Option<[Constant; 2]>,
    omega: Option<[Constant; 2]>,
    arrows: Option<[u32; 2]>,
    trajectories: Option<Vec<RawInitial>>,
    t: Option<toml::Value>,
    /// A time series' quantities (`Panel` names), or a figure's panels (files).
    panels: Option<toml::Value>,
    layout: Option<[u32; 2]>,
    letters: Option<bool>,
    joints: Option<Vec<u64>>,
    title: Option<String>,
    angle_unit: Option<AngleUnit>,
    angle_ticks: Option<AngleTicks>,
    scale: Option<f64>,
    legend: Option<Legend>,
    caption: Option<bool>,
    resolution: Option<[u32; 2]>,
    horizon: Option<f64>,
    data: Option<String>,
    separatrices: Option<bool>,
    parameter: Option<String>,
    values: Option<[f64; 2]>,
    steps: Option<u64>,
    direction: Option<Direction>,
    window: Option<f64>,
    /// A sweep's start: "scenario" or "rest".
    start: Option<String>,
    /// An MP4 animation's quality, 0–100.
    quality: Option<toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    angle: Constant,
    velocity: Constant,
}

/// What `check_outputs` needs to know of the rest of the scenario.
pub(super) struct Context<'a> {
    pub joints: usize,
    pub fps: f64,
    pub end_time: f64,
    /// Initial (θ, θ') of each joint.
    pub initial: &'a [(f64, f64)],
    /// Whether some joint has a motor.
    pub motors: bool,
    /// Whether some joint has a controller (and so a target).
    pub controllers: bool,
    /// Whether each joint's applied torque is a formula (a sweep cannot vary it).
    pub formula_torques: Vec<bool>,
    /// Simulated time, s.
    pub duration: f64,
    /// Where plain numbers that read like a slip of units are noted.
    pub notes: &'a super::warning::Notes,
    /// The links and g, m/s² (a sweep's `start = "rest"` is worked out from them).
    pub links: &'a [crate::arm::Link],
    pub gravity: f64,
    /// Each joint's applied torque where it is a number, N·m.
    pub torques: Vec<Option<f64>>,
}

/// A field error: field path and message.
pub(super) type FieldError = (String, String);

/// Checks every `[[outputs]]` table; none gives the default animation `arm.gif`.
pub(super) fn check_outputs(
    raw: Option<Vec<RawOutput>>,
    context: &Context,
) -> Result<Vec<Output>, FieldError> {
    let Some(raw) = raw else {
        return Ok(vec![Output::default_animation()]);
    };
    let mut outputs: Vec<Output> = Vec::with_capacity(raw.len());
    for (i, output) in raw.into_iter().enumerate() {
        let checked = check_output(output, context, &|name: &str| {
            format!("outputs[{i}].{name}")
        })?;
        if let Some(other) = outputs.iter().position(|o| o.file == checked.file) {
            return Err((
                format!("outputs[{i}].file"),
                format!(
                    "\"{}\" is already written by outputs[{other}]",
                    checked.file.display()
                ),
            ));
        }
        outputs.push(checked);
    }
    for i in 0..outputs.len() {
        figure::resolve(&mut outputs, i)?;
    }
    Ok(outputs)
}

fn check_output(
    raw: RawOutput,
    context: &Context,
    field: &dyn Fn(&str) -> String,
) -> Result<Output, FieldError> {
    let fail = |name: &str, message: String| Err((field(name), message));
    let kind_name = raw.kind.name();
    // Fields of the other kinds are mistakes, not silently ignored.
    use RawKind::{
        Animation as A, Basins as B, Figure as C, Frame as F, Phase as P, Strobe as St, Sweep as S,
        Timeseries as T,
    };
    let owners: [(&str, bool, &[RawKind]); 34] = [
        ("trail", raw.trail.is_some(), &[A]),
        ("trail_seconds", raw.trail_seconds.is_some(), &[A]),
        ("trail_fade", raw.trail_fade.is_some(), &[A]),
        ("show_target", raw.show_target.is_some(), &[A, F]),
        ("speed", raw.speed.is_some(), &[A]),
        ("every", raw.every.is_some(), &[A, St]),
        ("times", raw.times.is_some(), &[St]),
        ("fade", raw.fade.is_some(), &[St]),
        ("color", raw.color.is_some(), &[St]),
        ("joint", raw.joint.is_some(), &[P, B, S]),
        ("theta", raw.theta.is_some(), &[P, B]),
        ("omega", raw.omega.is_some(), &[P, B]),
        ("arrows", raw.arrows.is_some(), &[P]),
        ("trajectories", raw.trajectories.is_some(), &[P, B]),
        ("t", raw.t.is_some(), &[F, T, St]),
        ("joints", raw.joints.is_some(), &[T]),
        ("angle_unit", raw.angle_unit.is_some(), &[P, B, T, A, F]),
        ("angle_ticks", raw.angle_ticks.is_some(), &[P, B, T]),
        ("panels", raw.panels.is_some(), &[T, C]),
        ("layout", raw.layout.is_some(), &[C]),
        ("letters", raw.letters.is_some(), &[C]),
        ("legend", raw.legend.is_some(), &[P, T, B, S]),
        ("caption", raw.caption.is_some(), &[A, F, St]),
        ("resolution", raw.resolution.is_some(), &[B]),
        ("horizon", raw.horizon.is_some(), &[B]),
        ("data", raw.data.is_some(), &[B, S]),
        ("parameter", raw.parameter.is_some(), &[S]),
        ("values", raw.values.is_some(), &[S]),
        ("steps", raw.steps.is_some(), &[S]),
        ("direction", raw.direction.is_some(), &[S]),
        ("window", raw.window.is_some(), &[S]),
        ("start", raw.start.is_some(), &[S]),
        ("quality", raw.quality.is_some(), &[A]),
        ("separatrices", raw.separatrices.is_some(), &[P, B]),
    ];
    for (name, set, kinds) in owners {
        if set && !kinds.contains(&raw.kind) {
            let names: Vec<String> = kinds.iter().map(|k| format!("\"{}\"", k.name())).collect();
            return fail(
                name,
                format!(
                    "belongs to kind = {}, not \"{kind_name}\"",
                    names.join(" or ")
                ),
            );
        }
    }
    let file = check_file(&raw.file).map_err(|message| (field("file"), message))?;
    let extension = file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let format = match (raw.kind, extension.as_str()) {
        (RawKind::Animation, "gif") => Format::Gif,
        // A `.png` animation is an APNG.
        (RawKind::Animation, "png") => Format::Png,
        (RawKind::Animation, "mp4") => Format::Mp4,
        (RawKind::Animation, _) => {
            return fail(
                "file",
                format!(
                    "an animation is a .gif, .png or .mp4 (got \"{}\")",
                    raw.file
                ),
            );
        }
        (_, "png") => Format::Png,
        (_, "svg") => Format::Svg,
        (_, "pdf") => Format::Pdf,
        (_, _) => {
            return fail(
                "file",
                format!(
                    "a {kind_name} is a .png, .svg or .pdf (got \"{}\")",
                    raw.file
                ),
            );
        }
    };
    let sizes = sizes::check(&raw, field)?;
    let kind = match raw.kind {
        RawKind::Animation => animation::check(&raw, context, field, format)?,
        RawKind::Phase => phase::check(&raw, context, field)?,
        RawKind::Basins => basins::check(&raw, context, field)?,
        RawKind::Sweep => sweep::check(&raw, context, field)?,
        RawKind::Timeseries => timeseries::check(&raw, context, field)?,
        RawKind::Frame => frame::check(&raw, context, field)?,
        RawKind::Strobe => strobe::check(&raw, context, field)?,
        RawKind::Figure => figure::check(&raw, field)?,
    };
    let output = Output {
        file,
        format,
        size: sizes.size,
        scale: sizes.scale,
        physical: sizes.physical,
        font_size: sizes.font_size,
        legend: raw.legend.unwrap_or(Legend::Best),
        caption: raw.caption.unwrap_or(true),
        title: raw.title,
        degrees: raw.angle_unit == Some(AngleUnit::Deg),
        pi_ticks: raw.angle_ticks != Some(AngleTicks::Decimal),
        kind,
    };
    if output.format == Format::Mp4 {
        // OpenH264 codes up to level 5.2: 3840 × 2160 px either way round (sides even).
        let (width, height) = output.extent();
        let side = |v: f64| {
            let px = (v * output.scale).round().max(1.0);
            px + px % 2.0
        };
        let (w, h) = (side(width), side(height));
        if w.max(h) > 3840.0 || w.min(h) > 2160.0 {
            return fail(
                "size",
                format!(
                    "an MP4 is at most 3840 × 2160 device px (or 2160 × 3840); this one is {w} × {h}"
                ),
            );
        }
    }
    Ok(output)
}

/// A joint number as written (from 1) of an arm of `joints` joints.
pub(super) fn check_joint(joint: u64, joints: usize) -> Result<(), String> {
    if joint < 1 || joint as usize > joints {
        return Err(format!(
            "must be 1 to {joints} (the scenario's joints; got {joint})"
        ));
    }
    Ok(())
}

/// A TOML number as f64.
pub(super) fn number(value: &toml::Value) -> Option<f64> {
    match value {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(x) => Some(*x),
        _ => None,
    }
}

/// A `data` file: a `.csv` path inside the output folder, if given.
pub(super) fn check_data(file: Option<&str>) -> Result<Option<PathBuf>, String> {
    let Some(text) = file else {
        return Ok(None);
    };
    let path = check_file(text)?;
    if path.extension().and_then(|e| e.to_str()) != Some("csv") {
        return Err(format!("must name a .csv file (got \"{text}\")"));
    }
    Ok(Some(path))
}

/// A relative path that stays inside the output folder, and that the manifest will accept.
fn check_file(file: &str) -> Result<PathBuf, String> {
    let path = Path::new(file);
    if file.is_empty() || path.file_name().is_none() {
        return Err(format!("must name a file (got \"{file}\")"));
    }
    for component in path.components() {
        match component {
            Component::Normal(_) => {}
            Component::CurDir => {}
            _ => {
                return Err(format!(
                    "must be a relative path inside the output folder (got \"{file}\")"
                ));
            }
        }
    }
    let path: PathBuf = path
        .components()
        .filter(|c| *c != Component::CurDir)
        .collect();
    // As the manifest will list it, checked as the manifest checks it.
    let listed: Vec<String> = path
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    crate::names::check_relative(&listed.join("/")).map_err(|reason| {
        format!(
            "must be a relative path inside the output folder: it {reason} (got \"{}\")",
            file.escape_debug()
        )
    })?;
    Ok(path)
}
