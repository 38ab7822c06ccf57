//! `[[outputs]]` tables: what a scenario renders. Each has a `kind` and a `file` (its
//! extension picks the format); the other fields belong to one kind each.

use std::path::{Component, Path, PathBuf};

use serde::Deserialize;

use super::constant::Constant;

/// Smallest and largest image side, px.
pub const IMAGE_SIDE: (u32, u32) = (64, 4096);
/// Most arrows along one side of a phase-plane grid.
pub const MAX_ARROWS: u32 = 200;
/// Most trajectories on one phase plane.
pub const MAX_TRAJECTORIES: usize = 20;
/// GIF delays are whole centiseconds and viewers slow down frames shorter than 2 cs.
pub const MIN_FRAME_DELAY: f64 = 0.02;

/// Image formats, picked by the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Gif,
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
    /// Width and height, logical px.
    pub size: (u32, u32),
    /// Device pixels per logical pixel: the image is `size × scale` px, and every length
    /// in it scales together (matplotlib's dpi / 100).
    pub scale: f64,
    /// Where the legend goes (phase planes and time series).
    pub legend: Legend,
    /// Whether arm figures show the time and velocity caption.
    pub caption: bool,
    /// The figure's title, instead of the scenario's.
    pub title: Option<String>,
    /// Angle axes in degrees (`angle_unit = "deg"`; phase planes, basin maps, time series).
    pub degrees: bool,
    pub kind: OutputKind,
}

#[derive(Debug, Clone, PartialEq)]
pub enum OutputKind {
    /// The arm moving, as a GIF.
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
    /// One still of the arm at time `t`, s.
    Frame { t: f64 },
    /// Where each start (θ₀, θ̇₀) of one joint ends, as a map coloured by attractor.
    Basins(Basins),
    /// Terminal velocity of one joint against a parameter, by continuation.
    Sweep(Sweep),
}

/// A scenario field a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// g, m/s².
    Gravity,
    /// `joints[i].torque`, N·m (a number, not a formula).
    Torque(usize),
    /// `joints[i].mass`, kg.
    Mass(usize),
    /// `joints[i].length`, m.
    Length(usize),
    /// `joints[i].friction`, the paper's B, 1/s.
    Friction(usize),
    /// `joints[i].damping`, N·m·s/rad.
    Damping(usize),
}

impl Parameter {
    /// The path as written in scenario files and error messages.
    pub fn path(&self) -> String {
        match self {
            Parameter::Gravity => "gravity".into(),
            Parameter::Torque(i) => format!("joints[{i}].torque"),
            Parameter::Mass(i) => format!("joints[{i}].mass"),
            Parameter::Length(i) => format!("joints[{i}].length"),
            Parameter::Friction(i) => format!("joints[{i}].friction"),
            Parameter::Damping(i) => format!("joints[{i}].damping"),
        }
    }

    /// The unit of its values.
    pub fn unit(&self) -> &'static str {
        match self {
            Parameter::Gravity => "m/s²",
            Parameter::Torque(_) => "N·m",
            Parameter::Mass(_) => "kg",
            Parameter::Length(_) => "m",
            Parameter::Friction(_) => "1/s",
            Parameter::Damping(_) => "N·m·s/rad",
        }
    }

    /// Reads `text` ("joints[0].torque", "gravity") against `joints` joints.
    fn parse(text: &str, joints: usize) -> Result<Self, String> {
        let known = "gravity, joints[i].torque, .mass, .length, .friction or .damping";
        if text == "gravity" {
            return Ok(Parameter::Gravity);
        }
        let parsed = text
            .strip_prefix("joints[")
            .and_then(|rest| rest.split_once("]."))
            .and_then(|(index, field)| index.parse::<usize>().ok().map(|i| (i, field)));
        let Some((i, field)) = parsed else {
            return Err(format!(
                "\"{text}\" is not a field a sweep can vary ({known})"
            ));
        };
        if i >= joints {
            return Err(format!(
                "\"{text}\" names joints[{i}], but the scenario has joints[0] to joints[{}]",
                joints - 1
            ));
        }
        Ok(match field {
            "torque" => Parameter::Torque(i),
            "mass" => Parameter::Mass(i),
            "length" => Parameter::Length(i),
            "friction" => Parameter::Friction(i),
            "damping" => Parameter::Damping(i),
            _ => {
                return Err(format!(
                    "\"{text}\" is not a field a sweep can vary ({known})"
                ));
            }
        })
    }
}

/// The unit figures label angles in.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum AngleUnit {
    Rad,
    Deg,
}

/// Which way a sweep goes.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    Up,
    Down,
    /// Up, then down from where up ended: the hysteresis loop.
    Both,
}

/// Most steps of a sweep.
pub const MAX_STEPS: u64 = 10_000;

/// A bifurcation diagram: terminal velocity of `joint` against `parameter`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    pub parameter: Parameter,
    /// From and to.
    pub values: (f64, f64),
    /// Evenly spaced values, ≥ 2.
    pub steps: u64,
    pub direction: Direction,
    /// Averaging window of each step's terminal velocity, s.
    pub window: f64,
    /// Index of the joint (0-based).
    pub joint: usize,
    /// A CSV file beside the figure with one row per step.
    pub data: Option<PathBuf>,
}

impl OutputKind {
    /// The name used in scenario files and the manifest.
    pub fn name(&self) -> &'static str {
        match self {
            OutputKind::Animation(_) => "animation",
            OutputKind::Phase(_) => "phase",
            OutputKind::TimeSeries { .. } => "timeseries",
            OutputKind::Frame { .. } => "frame",
            OutputKind::Basins(_) => "basins",
            OutputKind::Sweep(_) => "sweep",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// Draw the path of the last mass over the last `trail_seconds`.
    pub trail: bool,
    /// Length of the trail, simulated s.
    pub trail_seconds: f64,
    /// Playback speed: simulated seconds per second of GIF.
    pub speed: f64,
    /// Every `every`-th frame of the run is drawn.
    pub every: u64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// Index of the joint whose plane is drawn (0-based; `joint = 1` in the file is 0).
    pub joint: usize,
    /// θ range, rad.
    pub theta: (f64, f64),
    /// θ' range, rad/s.
    pub omega: (f64, f64),
    /// Arrow grid, columns × rows.
    pub arrows: (u32, u32),
    /// Initial (θ, θ') of each trajectory drawn, rad and rad/s.
    pub trajectories: Vec<(f64, f64)>,
    /// Draw the stable and unstable manifolds of the saddles in view (one-joint arms).
    pub separatrices: bool,
}

/// Most cells along one side of a basin map.
pub const MAX_RESOLUTION: u32 = 2000;

/// A basin map: for a grid of starts of one joint, where each run ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Basins {
    /// Index of the joint (0-based).
    pub joint: usize,
    /// θ₀ range, rad.
    pub theta: (f64, f64),
    /// θ̇₀ range, rad/s.
    pub omega: (f64, f64),
    /// Cells, columns × rows; starts are cell centres, rows from the low end of `omega`.
    pub resolution: (u32, u32),
    /// How long a start may be followed, s.
    pub horizon: f64,
    /// Trajectories drawn on top, as on phase planes.
    pub trajectories: Vec<(f64, f64)>,
    /// A CSV file beside the figure with one row per start.
    pub data: Option<PathBuf>,
    /// Draw the stable and unstable manifolds of the saddles in view.
    pub separatrices: bool,
}

/// One panel of a time series: a quantity per joint (or of the whole arm) against t.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Panel {
    /// θᵢ, rad.
    Angle,
    /// θᵢ', rad/s.
    Velocity,
    /// Kinetic plus potential energy, J.
    Energy,
    /// Actuator torque (formula, motor and controller), N·m.
    Torque,
    /// Friction torque besides the viscous term, N·m.
    Friction,
    /// Motor current, A.
    Current,
    /// Motor voltage, V.
    Voltage,
}

impl Panel {
    /// The panels of a time series that does not say.
    pub const DEFAULT: [Panel; 3] = [Panel::Angle, Panel::Velocity, Panel::Energy];

    /// Whether the panel shows what a joint's drive does (not the state).
    pub fn is_signal(self) -> bool {
        !matches!(self, Panel::Angle | Panel::Velocity | Panel::Energy)
    }
}

/// The most panels one time series draws.
pub const MAX_PANELS: usize = 7;

#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum RawKind {
    Animation,
    Phase,
    Timeseries,
    Frame,
    Basins,
    Sweep,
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
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutput {
    kind: RawKind,
    file: String,
    size: Option<[u32; 2]>,
    trail: Option<bool>,
    trail_seconds: Option<f64>,
    speed: Option<f64>,
    every: Option<u64>,
    joint: Option<u64>,
    theta: Option<[Constant; 2]>,
    omega: Option<[Constant; 2]>,
    arrows: Option<[u32; 2]>,
    trajectories: Option<Vec<RawInitial>>,
    t: Option<toml::Value>,
    panels: Option<Vec<Panel>>,
    joints: Option<Vec<u64>>,
    title: Option<String>,
    angle_unit: Option<AngleUnit>,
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
    /// Whether each joint's applied torque is a formula (a sweep cannot vary it).
    pub formula_torques: Vec<bool>,
    /// Simulated time, s.
    pub duration: f64,
}

/// A field error: field path and message.
pub(super) type FieldError = (String, String);

/// Checks every `[[outputs]]` table; none gives the default animation `arm.gif`.
pub(super) fn check_outputs(
    raw: Option<Vec<RawOutput>>,
    context: &Context,
) -> Result<Vec<Output>, FieldError> {
    let Some(raw) = raw else {
        return Ok(vec![Output {
            file: PathBuf::from("arm.gif"),
            format: Format::Gif,
            size: (600, 600),
            scale: 1.0,
            legend: Legend::Best,
            caption: true,
            title: None,
            degrees: false,
            kind: OutputKind::Animation(Animation {
                trail: false,
                trail_seconds: 2.0,
                speed: 1.0,
                every: 1,
            }),
        }]);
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
        Animation as A, Basins as B, Frame as F, Phase as P, Sweep as S, Timeseries as T,
    };
    let owners: [(&str, bool, &[RawKind]); 24] = [
        ("trail", raw.trail.is_some(), &[A]),
        ("trail_seconds", raw.trail_seconds.is_some(), &[A]),
        ("speed", raw.speed.is_some(), &[A]),
        ("every", raw.every.is_some(), &[A]),
        ("joint", raw.joint.is_some(), &[P, B, S]),
        ("theta", raw.theta.is_some(), &[P, B]),
        ("omega", raw.omega.is_some(), &[P, B]),
        ("arrows", raw.arrows.is_some(), &[P]),
        ("trajectories", raw.trajectories.is_some(), &[P, B]),
        ("t", raw.t.is_some(), &[F, T]),
        ("joints", raw.joints.is_some(), &[T]),
        ("angle_unit", raw.angle_unit.is_some(), &[P, B, T]),
        ("panels", raw.panels.is_some(), &[T]),
        ("legend", raw.legend.is_some(), &[P, T, B, S]),
        ("caption", raw.caption.is_some(), &[A, F]),
        ("resolution", raw.resolution.is_some(), &[B]),
        ("horizon", raw.horizon.is_some(), &[B]),
        ("data", raw.data.is_some(), &[B, S]),
        ("parameter", raw.parameter.is_some(), &[S]),
        ("values", raw.values.is_some(), &[S]),
        ("steps", raw.steps.is_some(), &[S]),
        ("direction", raw.direction.is_some(), &[S]),
        ("window", raw.window.is_some(), &[S]),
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
        (RawKind::Animation, _) => {
            return fail(
                "file",
                format!("an animation is a .gif (got \"{}\")", raw.file),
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
    let size = match raw.size {
        None => (600, 600),
        Some([w, h]) => {
            for value in [w, h] {
                if !(IMAGE_SIDE.0..=IMAGE_SIDE.1).contains(&value) {
                    return fail(
                        "size",
                        format!(
                            "sides must be {} to {} px (got [{w}, {h}])",
                            IMAGE_SIDE.0, IMAGE_SIDE.1
                        ),
                    );
                }
            }
            (w, h)
        }
    };
    let scale = raw.scale.unwrap_or(1.0);
    if !(scale.is_finite() && (SCALE.0..=SCALE.1).contains(&scale)) {
        return fail(
            "scale",
            format!("must be {} to {} (got {scale})", SCALE.0, SCALE.1),
        );
    }
    if f64::from(size.0.max(size.1)) * scale > MAX_PIXEL_SIDE {
        return fail(
            "scale",
            format!(
                "size × scale must be at most {MAX_PIXEL_SIDE} px a side (got {} × {scale})",
                size.0.max(size.1)
            ),
        );
    }
    let finite_range = |name: &str, [low, high]: [f64; 2]| -> Result<(f64, f64), FieldError> {
        if low.is_finite() && high.is_finite() && low < high {
            Ok((low, high))
        } else {
            Err((
                field(name),
                format!("must be [low, high] with low < high, both finite (got [{low}, {high}])"),
            ))
        }
    };
    let kind = match raw.kind {
        RawKind::Animation => {
            let speed = raw.speed.unwrap_or(1.0);
            if !(speed.is_finite() && speed > 0.0) {
                return fail("speed", format!("must be > 0 (got {speed})"));
            }
            let every = raw.every.unwrap_or(1);
            if every == 0 {
                return fail("every", "must be >= 1 (got 0)".into());
            }
            let delay = every as f64 / context.fps / speed;
            if delay < MIN_FRAME_DELAY {
                let needed = (MIN_FRAME_DELAY * context.fps * speed).ceil();
                return fail(
                    "every",
                    format!(
                        "frames would last {:.1} ms; GIF viewers slow down frames shorter than 20 ms, so set every >= {needed}",
                        1000.0 * delay
                    ),
                );
            }
            let trail_seconds = raw.trail_seconds.unwrap_or(2.0);
            if !(trail_seconds.is_finite() && trail_seconds > 0.0) {
                return fail(
                    "trail_seconds",
                    format!("must be > 0 (got {trail_seconds})"),
                );
            }
            OutputKind::Animation(Animation {
                trail: raw.trail.unwrap_or(false),
                trail_seconds,
                speed,
                every,
            })
        }
        RawKind::Phase | RawKind::Basins => {
            let joint = raw.joint.unwrap_or(1);
            check_joint(joint, context.joints).map_err(|m| (field("joint"), m))?;
            let joint = joint as usize - 1;
            let ends = |name: &str, given: &Option<[Constant; 2]>, default: [f64; 2]| match given {
                None => Ok::<[f64; 2], FieldError>(default),
                Some([low, high]) => Ok([
                    low.value().map_err(|m| (field(&format!("{name}[0]")), m))?,
                    high.value()
                        .map_err(|m| (field(&format!("{name}[1]")), m))?,
                ]),
            };
            let theta = finite_range(
                "theta",
                ends(
                    "theta",
                    &raw.theta,
                    [-2.0 * std::f64::consts::PI, 2.0 * std::f64::consts::PI],
                )?,
            )?;
            let omega = finite_range("omega", ends("omega", &raw.omega, [-10.0, 10.0])?)?;
            let arrows = match raw.arrows {
                None => (30, 20),
                Some([columns, rows]) => {
                    if !(1..=MAX_ARROWS).contains(&columns) || !(1..=MAX_ARROWS).contains(&rows) {
                        return fail(
                            "arrows",
                            format!("must be 1 to {MAX_ARROWS} each (got [{columns}, {rows}])"),
                        );
                    }
                    (columns, rows)
                }
            };
            let trajectories = match raw.trajectories {
                None => vec![context.initial[joint]],
                Some(list) => {
                    if list.len() > MAX_TRAJECTORIES {
                        return fail(
                            "trajectories",
                            format!(
                                "has {} entries, more than the {MAX_TRAJECTORIES} allowed",
                                list.len()
                            ),
                        );
                    }
                    let mut checked = Vec::with_capacity(list.len());
                    for (k, start) in list.iter().enumerate() {
                        let value = |name: &str, c: &Constant| {
                            c.value()
                                .map_err(|m| (field(&format!("trajectories[{k}].{name}")), m))
                        };
                        checked.push((
                            value("angle", &start.angle)?,
                            value("velocity", &start.velocity)?,
                        ));
                    }
                    checked
                }
            };
            let separatrices = raw.separatrices.unwrap_or(true);
            if raw.kind == RawKind::Basins {
                let resolution = match raw.resolution {
                    None => (200, 150),
                    Some([columns, rows]) => {
                        if !(1..=MAX_RESOLUTION).contains(&columns)
                            || !(1..=MAX_RESOLUTION).contains(&rows)
                        {
                            return fail(
                                "resolution",
                                format!(
                                    "must be 1 to {MAX_RESOLUTION} each (got [{columns}, {rows}])"
                                ),
                            );
                        }
                        (columns, rows)
                    }
                };
                let horizon = raw.horizon.unwrap_or(context.end_time);
                if !(horizon.is_finite() && horizon > 0.0) {
                    return fail("horizon", format!("must be > 0 s (got {horizon})"));
                }
                let data = check_data(raw.data.as_deref()).map_err(|m| (field("data"), m))?;
                OutputKind::Basins(Basins {
                    joint,
                    theta,
                    omega,
                    resolution,
                    horizon,
                    trajectories,
                    data,
                    separatrices,
                })
            } else {
                OutputKind::Phase(Phase {
                    joint,
                    theta,
                    omega,
                    arrows,
                    trajectories,
                    separatrices,
                })
            }
        }
        RawKind::Sweep => {
            let Some(text) = &raw.parameter else {
                return fail(
                    "parameter",
                    "is needed: the field to vary, e.g. \"joints[0].torque\"".into(),
                );
            };
            let parameter =
                Parameter::parse(text, context.joints).map_err(|m| (field("parameter"), m))?;
            if let Parameter::Torque(i) = parameter
                && context.formula_torques[i]
            {
                return fail(
                    "parameter",
                    format!("joints[{i}].torque is a formula; a sweep varies a number"),
                );
            }
            let Some([from, to]) = raw.values else {
                return fail("values", "is needed: [from, to]".into());
            };
            if !(from.is_finite() && to.is_finite() && from != to) {
                return fail(
                    "values",
                    format!(
                        "must be [from, to], two different finite numbers (got [{from}, {to}])"
                    ),
                );
            }
            let positive = matches!(parameter, Parameter::Mass(_) | Parameter::Length(_));
            let non_negative = matches!(parameter, Parameter::Friction(_) | Parameter::Damping(_));
            if (positive && from.min(to) <= 0.0) || (non_negative && from.min(to) < 0.0) {
                return fail(
                    "values",
                    format!(
                        "{} must stay {} (got [{from}, {to}])",
                        parameter.path(),
                        if positive { "> 0" } else { ">= 0" }
                    ),
                );
            }
            let steps = raw.steps.unwrap_or(21);
            if !(2..=MAX_STEPS).contains(&steps) {
                return fail("steps", format!("must be 2 to {MAX_STEPS} (got {steps})"));
            }
            let window = raw.window.unwrap_or(10.0_f64.min(context.duration));
            if !(window.is_finite() && window > 0.0 && window <= context.duration) {
                return fail(
                    "window",
                    format!(
                        "must be > 0 and at most the duration, {} s (got {window})",
                        context.duration
                    ),
                );
            }
            let joint = raw.joint.unwrap_or(1);
            check_joint(joint, context.joints).map_err(|m| (field("joint"), m))?;
            let data = check_data(raw.data.as_deref()).map_err(|m| (field("data"), m))?;
            OutputKind::Sweep(Sweep {
                parameter,
                values: (from, to),
                steps,
                direction: raw.direction.unwrap_or(Direction::Both),
                window,
                joint: joint as usize - 1,
                data,
            })
        }
        RawKind::Timeseries => {
            let panels = raw.panels.unwrap_or_else(|| Panel::DEFAULT.to_vec());
            if panels.is_empty() || panels.len() > MAX_PANELS {
                return fail(
                    "panels",
                    format!("must list 1 to {MAX_PANELS} panels (got {})", panels.len()),
                );
            }
            for (k, panel) in panels.iter().enumerate() {
                if panels[..k].contains(panel) {
                    return fail(
                        &format!("panels[{k}]"),
                        format!("{panel:?} is listed twice").to_lowercase(),
                    );
                }
                if matches!(panel, Panel::Current | Panel::Voltage) && !context.motors {
                    return fail(
                        &format!("panels[{k}]"),
                        format!("{panel:?} needs a joint with a [joints.motor]").to_lowercase(),
                    );
                }
            }
            let joints = match &raw.joints {
                None => Vec::new(),
                Some(list) => {
                    if list.is_empty() {
                        return fail("joints", "must list at least one joint".into());
                    }
                    let mut checked = Vec::with_capacity(list.len());
                    for (k, &joint) in list.iter().enumerate() {
                        check_joint(joint, context.joints)
                            .map_err(|m| (field(&format!("joints[{k}]")), m))?;
                        checked.push(joint as usize - 1);
                    }
                    checked
                }
            };
            let span = match &raw.t {
                None => None,
                Some(value) => {
                    let ends = value
                        .as_array()
                        .filter(|a| a.len() == 2)
                        .and_then(|a| Some((number(&a[0])?, number(&a[1])?)));
                    match ends {
                        Some((from, to))
                            if from < to && from >= 0.0 && to <= context.end_time + 1e-9 =>
                        {
                            Some((from, to))
                        }
                        _ => {
                            return fail(
                                "t",
                                format!(
                                    "must be [from, to] within the run, 0 to {} s, from < to (got {value})",
                                    context.end_time
                                ),
                            );
                        }
                    }
                }
            };
            OutputKind::TimeSeries {
                panels,
                joints,
                span,
            }
        }
        RawKind::Frame => {
            let t = match &raw.t {
                None => 0.0,
                Some(value) => match number(value) {
                    Some(t) => t,
                    None => {
                        return fail(
                            "t",
                            format!("must be a time in s (got a {})", value.type_str()),
                        );
                    }
                },
            };
            if !(t.is_finite() && (0.0..=context.end_time).contains(&t)) {
                return fail(
                    "t",
                    format!(
                        "must be within the run, 0 to {} s (got {t})",
                        context.end_time
                    ),
                );
            }
            OutputKind::Frame { t }
        }
    };
    Ok(Output {
        file,
        format,
        size,
        scale,
        legend: raw.legend.unwrap_or(Legend::Best),
        caption: raw.caption.unwrap_or(true),
        title: raw.title,
        degrees: raw.angle_unit == Some(AngleUnit::Deg),
        kind,
    })
}

/// A joint number as written (from 1) of an arm of `joints` joints.
fn check_joint(joint: u64, joints: usize) -> Result<(), String> {
    if joint < 1 || joint as usize > joints {
        return Err(format!(
            "must be 1 to {joints} (the scenario's joints; got {joint})"
        ));
    }
    Ok(())
}

/// A TOML number as f64.
fn number(value: &toml::Value) -> Option<f64> {
    match value {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(x) => Some(*x),
        _ => None,
    }
}

/// A `data` file: a `.csv` path inside the output folder, if given.
fn check_data(file: Option<&str>) -> Result<Option<PathBuf>, String> {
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
