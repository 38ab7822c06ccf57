//! `[[outputs]]` tables: what a scenario renders. Each has a `kind` and a `file` (its
//! extension picks the format); the other fields belong to one kind each.

use std::path::PathBuf;

use serde::Deserialize;

use super::constant;
use super::constant::Constant;

mod animation;
mod basins;
mod figure;
mod files;
use files::{check_data, check_file};
mod frame;
mod kind;
use kind::Kind;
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
pub use frame::Frame;
pub use phase::Phase;
pub use strobe::{Shading, Strobe};
pub use sweep::{Direction, Parameter, Start, Sweep};
pub use timeseries::{Panel, Series};

/// Smallest and largest image side, px.
pub(crate) const IMAGE_SIDE: (u32, u32) = (64, 4096);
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
pub(crate) const SCALE: (f64, f64) = (0.5, 8.0);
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
    TimeSeries(Series),
    /// One still of the arm at one time.
    Frame(Frame),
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
pub(crate) enum AngleUnit {
    Rad,
    Deg,
}

/// How angle axes in radians are ticked.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum AngleTicks {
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

/// Every output kind, each described once in its own module, in the order
/// [`OUTPUT_KINDS`] (and serde's "unknown variant" message) lists them.
const KINDS: [&Kind; 8] = [
    &animation::KIND,
    &phase::KIND,
    &timeseries::KIND,
    &frame::KIND,
    &basins::KIND,
    &sweep::KIND,
    &strobe::KIND,
    &figure::KIND,
];

/// The names of the output kinds, as scenario files and manifests write them.
pub const OUTPUT_KINDS: [&str; KINDS.len()] = {
    let mut names = [""; KINDS.len()];
    let mut i = 0;
    while i < KINDS.len() {
        names[i] = KINDS[i].name;
        i += 1;
    }
    names
};

impl OutputKind {
    /// The name used in scenario files and the manifest (one of [`OUTPUT_KINDS`]).
    pub fn name(&self) -> &'static str {
        match self {
            OutputKind::Animation(_) => animation::KIND.name,
            OutputKind::Phase(_) => phase::KIND.name,
            OutputKind::TimeSeries(_) => timeseries::KIND.name,
            OutputKind::Frame(_) => frame::KIND.name,
            OutputKind::Basins(_) => basins::KIND.name,
            OutputKind::Sweep(_) => sweep::KIND.name,
            OutputKind::Strobe(_) => strobe::KIND.name,
            OutputKind::Figure(_) => figure::KIND.name,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutput {
    #[serde(deserialize_with = "kind::deserialize")]
    kind: &'static Kind,
    file: String,
    #[serde(default, deserialize_with = "crate::scenario::lists::exactly")]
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
    #[serde(default, deserialize_with = "crate::scenario::lists::exactly")]
    theta: Option<[Constant; 2]>,
    #[serde(default, deserialize_with = "crate::scenario::lists::exactly")]
    omega: Option<[Constant; 2]>,
    #[serde(default, deserialize_with = "crate::scenario::lists::exactly")]
    arrows: Option<[u32; 2]>,
    trajectories: Option<Vec<RawInitial>>,
    t: Option<toml::Value>,
    /// A time series' quantities (`Panel` names), or a figure's panels (files).
    panels: Option<toml::Value>,
    #[serde(default, deserialize_with = "crate::scenario::lists::exactly")]
    layout: Option<[u32; 2]>,
    letters: Option<bool>,
    joints: Option<Vec<u64>>,
    title: Option<String>,
    angle_unit: Option<AngleUnit>,
    angle_ticks: Option<AngleTicks>,
    scale: Option<f64>,
    legend: Option<Legend>,
    caption: Option<bool>,
    #[serde(default, deserialize_with = "crate::scenario::lists::exactly")]
    resolution: Option<[u32; 2]>,
    horizon: Option<f64>,
    data: Option<String>,
    separatrices: Option<bool>,
    parameter: Option<String>,
    #[serde(default, deserialize_with = "crate::scenario::lists::exactly")]
    values: Option<[f64; 2]>,
    steps: Option<u64>,
    direction: Option<Direction>,
    window: Option<f64>,
    /// A sweep's start: "scenario" or "rest".
    start: Option<String>,
    /// An MP4 animation's quality, 0–100.
    quality: Option<toml::Value>,
}

/// A trajectory's start: `{ angle = …, velocity = … }`, or the pair `[angle, velocity]`
/// (serde's reading of a struct from a list, kept), exactly two: `[0, 1, 2]` was read as
/// its first two without a word.
struct RawInitial {
    angle: Constant,
    velocity: Constant,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitialTable {
    angle: Constant,
    velocity: Constant,
}

impl<'de> Deserialize<'de> for RawInitial {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Start;
        impl<'de> serde::de::Visitor<'de> for Start {
            type Value = RawInitial;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table { angle = …, velocity = … }")
            }
            fn visit_map<M: serde::de::MapAccess<'de>>(
                self,
                map: M,
            ) -> Result<RawInitial, M::Error> {
                let RawInitialTable { angle, velocity } = RawInitialTable::deserialize(
                    serde::de::value::MapAccessDeserializer::new(map),
                )?;
                Ok(RawInitial { angle, velocity })
            }
            fn visit_seq<S: serde::de::SeqAccess<'de>>(
                self,
                mut seq: S,
            ) -> Result<RawInitial, S::Error> {
                use serde::de::Error;
                let mut values = Vec::new();
                while let Some(value) = seq.next_element::<Constant>()? {
                    values.push(value);
                }
                let length = values.len();
                let mut values = values.into_iter();
                match (values.next(), values.next(), length) {
                    (Some(angle), Some(velocity), 2) => Ok(RawInitial { angle, velocity }),
                    _ => Err(S::Error::custom(format!(
                        "must be {{ angle = …, velocity = … }} or a list of 2 (got {length})"
                    ))),
                }
            }
        }
        deserializer.deserialize_any(Start)
    }
}

/// What `check_outputs` needs to know of the rest of the scenario.
pub(super) struct Context<'a> {
    pub joints: usize,
    pub fps: f64,
    pub(crate) end_time: f64,
    /// Initial (θ, θ') of each joint.
    pub initial: &'a [(f64, f64)],
    /// Whether some joint has a motor.
    pub motors: bool,
    /// Whether some joint has a controller (and so a target).
    pub controllers: bool,
    /// Whether each joint's applied torque is a formula (a sweep cannot vary it).
    pub(crate) formula_torques: Vec<bool>,
    /// Simulated time, s.
    pub duration: f64,
    /// Where plain numbers that read like a slip of units are noted.
    pub notes: &'a super::warning::Notes,
    /// The links and g, m/s² (a sweep's `start = "rest"` is worked out from them).
    pub links: &'a [crate::arm::Link],
    pub gravity: f64,
    /// Each joint's applied torque where it is a number, N·m.
    pub torques: Vec<Option<f64>>,
    /// Whether some joint has stops (`limits`): basin maps and separatrices are
    /// integrated without them, so they are refused.
    pub stops: bool,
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
    kind::check_owners(&raw, field)?;
    let (file, format) = files::check_format(&raw, field)?;
    crate::names::mp4_built(format == Format::Mp4).map_err(|message| (field("file"), message))?;
    let sizes = sizes::check(&raw, field)?;
    let kind = (raw.kind.check)(&raw, context, field, format)?;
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
        files::check_mp4_size(&output).map_err(|message| (field("size"), message))?;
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
