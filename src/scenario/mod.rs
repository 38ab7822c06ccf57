//! Scenario files (TOML): what is simulated. The raw file is read by serde into `Raw*`
//! structs (unknown fields are errors), then checked field by field into a [`Scenario`].
//! Every error is one line naming the file and the field: see [`ScenarioError`].

use std::fmt;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::drive::{Drive, JointDrive};
use crate::message::one_line;
use crate::model::{Arm, ArmModel, Link, PaperModel, RigidModel};
use crate::ode::{Method, Settings};
use crate::trajectory::FrameClock;

mod constant;
mod joints;
mod outputs;

pub use outputs::{
    Animation, Basins, Direction, Format, Legend, MAX_PIXEL_SIDE, Output, OutputKind, Panel,
    Parameter, Phase, Sweep,
};

/// The most frames one run may have.
pub const MAX_FRAMES: u64 = 10_000_000;
/// The most joints one arm may have.
pub const MAX_JOINTS: usize = 10_000;
/// The largest scenario file read, bytes.
pub const MAX_FILE_BYTES: u64 = 10 * 1024 * 1024;

/// A scenario that cannot be used, with the file and the field at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ScenarioError {
    /// The scenario file.
    pub file: PathBuf,
    /// Where in the file: a field path such as `joints[2].mass`, or `line 3, column 7`.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    /// One line, even when the message quotes a multi-line value from the file.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: ", one_line(&self.file.display().to_string()))?;
        if !self.field.is_empty() {
            write!(f, "{}: ", one_line(&self.field))?;
        }
        write!(f, "{}", one_line(&self.message))
    }
}

/// Which equations of motion move the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// The paper's chain of 1-joint problems.
    #[default]
    Paper,
    /// The exact rigid-body dynamics of the chain.
    Rigid,
}

impl ModelKind {
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Paper => "paper",
            ModelKind::Rigid => "rigid",
        }
    }
}

/// Another run of the same arm drawn beside the scenario's own: a ghost in animations and
/// stills, extra lines in time series.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Names the run in legends.
    pub label: String,
    pub model: ModelKind,
    /// Added to every joint's initial angle, rad.
    pub angle_offset: f64,
}

/// A joint's parameters beyond its link.
#[derive(Debug, Clone)]
pub struct Joint {
    /// The paper's B, 1/s (paper model).
    pub friction: f64,
    /// Joint damping b in −b q̇, N·m·s/rad (rigid model).
    pub damping: f64,
    /// Applied torque, motor, controller and friction beyond `friction`/`damping`.
    pub drive: JointDrive,
    /// Initial absolute angle, rad.
    pub angle: f64,
    /// Initial angular velocity, rad/s.
    pub velocity: f64,
}

/// A checked scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// Shown on figures.
    pub title: Option<String>,
    pub model: ModelKind,
    pub arm: Arm,
    pub joints: Vec<Joint>,
    /// Simulated time, s.
    pub duration: f64,
    /// Frames per simulated second.
    pub fps: f64,
    pub solver: Settings,
    /// What `armsim render` writes.
    pub outputs: Vec<Output>,
    /// Other runs drawn beside this one (from `compare` and `[[variants]]`).
    pub variants: Vec<Variant>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    title: Option<String>,
    #[serde(default)]
    model: ModelKind,
    gravity: Option<f64>,
    duration: f64,
    fps: Option<f64>,
    solver: Option<RawSolver>,
    joints: Vec<RawJoint>,
    outputs: Option<Vec<outputs::RawOutput>>,
    compare: Option<Vec<ModelKind>>,
    variants: Option<Vec<RawVariant>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVariant {
    label: Option<String>,
    model: Option<ModelKind>,
    angle_offset: Option<constant::Constant>,
}

/// The most variants one scenario may draw.
pub const MAX_VARIANTS: usize = 8;

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum RawMethod {
    #[default]
    Dop853,
    Rk45,
    Rk4,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    #[serde(default)]
    method: RawMethod,
    rtol: Option<f64>,
    atol: Option<f64>,
    max_step: Option<f64>,
    first_step: Option<f64>,
    dt: Option<f64>,
    max_steps: Option<i64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    length: f64,
    mass: f64,
    friction: Option<f64>,
    damping: Option<f64>,
    torque: Option<toml::Value>,
    angle: Option<constant::Constant>,
    velocity: Option<constant::Constant>,
    coulomb: Option<f64>,
    breakaway: Option<f64>,
    stribeck_velocity: Option<f64>,
    drag: Option<f64>,
    stick_velocity: Option<f64>,
    motor: Option<joints::RawMotor>,
    controller: Option<joints::RawController>,
}

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let fail = |message: String| ScenarioError {
            file: path.to_path_buf(),
            field: String::new(),
            message,
        };
        let metadata = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?;
        if metadata.is_dir() {
            return Err(fail("is a folder, not a scenario file".into()));
        }
        if metadata.len() > MAX_FILE_BYTES {
            return Err(fail(format!(
                "is {} bytes, more than the {MAX_FILE_BYTES} a scenario file may have",
                metadata.len()
            )));
        }
        let bytes = std::fs::read(path).map_err(|e| fail(format!("cannot read: {e}")))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            fail(format!(
                "is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ))
        })?;
        Self::parse(&text, path)
    }

    /// [`load`](Self::load), reporting every independent problem of the file (up to
    /// [`MAX_PROBLEMS`]) rather than the first: after each one, the field it names is taken
    /// out and the file checked again, until it loads or a problem would only follow from
    /// an earlier one (a required field taken out, a problem with no field).
    pub fn load_all(path: &Path) -> Result<Self, Vec<ScenarioError>> {
        let first = match Self::load(path) {
            Ok(scenario) => return Ok(scenario),
            Err(error) => error,
        };
        // Only a file that reads as TOML can be taken apart.
        let Some(mut value) = std::fs::read_to_string(path)
            .ok()
            .and_then(|text| text.parse::<toml::Table>().ok())
        else {
            return Err(vec![first]);
        };
        let mut problems = vec![first];
        while problems.len() <= MAX_PROBLEMS {
            let Some(problem) = problems.last() else {
                break;
            };
            let last = problem.field.clone();
            if last.is_empty() || !set_aside(&mut value, &last, &problem.message) {
                break;
            }
            let Ok(text) = toml::to_string(&value) else {
                break;
            };
            match Self::parse(&text, path) {
                Ok(_) => break,
                Err(error) => {
                    let follows = error.field.is_empty()
                        || error.field.starts_with("line ")
                        || error.field == last
                        || error.message == "is required but missing";
                    if follows {
                        break;
                    }
                    problems.push(error);
                }
            }
        }
        Err(problems)
    }

    /// Checks the TOML `text` of a scenario; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ScenarioError> {
        let error = |field: String, message: String| ScenarioError {
            file: path.to_path_buf(),
            field,
            message,
        };
        let deserializer = toml::Deserializer::parse(text)
            .map_err(|e| error(location(text, e.span()), e.message().to_string()))?;
        let raw: RawScenario = serde_path_to_error::deserialize(deserializer).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            let message = inner.message();
            if let Some(name) = message
                .strip_prefix("missing field `")
                .and_then(|rest| rest.strip_suffix('`'))
            {
                let field = if path == "." {
                    name.to_string()
                } else {
                    format!("{path}.{name}")
                };
                return error(field, "is required but missing".into());
            }
            let field = if path == "." {
                location(text, inner.span())
            } else {
                path
            };
            let hint = layout_hint(&field, message);
            error(field, with_suggestion(message) + &hint)
        })?;
        Checker {
            path,
            errors: error,
        }
        .scenario(raw)
    }

    /// The frames of a run: t_k = k / fps up to round(duration·fps).
    pub fn frame_clock(&self) -> FrameClock {
        FrameClock::new(self.duration, self.fps)
    }

    /// y₀ = [θ₁, θ₁', θ₂, θ₂', …], then the drives' state (motor currents and controller
    /// integrals), which starts at zero.
    pub fn initial_state(&self) -> Vec<f64> {
        self.initial_state_with_offset(0.0)
    }

    fn initial_state_with_offset(&self, angle_offset: f64) -> Vec<f64> {
        let mut state: Vec<f64> = self
            .joints
            .iter()
            .flat_map(|j| [j.angle + angle_offset, j.velocity])
            .collect();
        state.resize(self.drive().dimension(), 0.0);
        state
    }

    /// The joints' drives.
    pub fn drive(&self) -> Drive {
        Drive::new(self.joints.iter().map(|j| j.drive.clone()).collect())
    }

    /// The equations of motion this scenario asks for.
    pub fn build_model(&self) -> Box<dyn ArmModel> {
        self.build_model_of(self.model)
    }

    /// The arm of this scenario under the equations of motion `kind`.
    pub fn build_model_of(&self, kind: ModelKind) -> Box<dyn ArmModel> {
        let drive = self.drive();
        match kind {
            ModelKind::Paper => Box::new(PaperModel::driven(
                self.arm.clone(),
                self.joints.iter().map(|j| j.friction).collect(),
                drive,
            )),
            ModelKind::Rigid => Box::new(RigidModel::driven(
                self.arm.clone(),
                self.joints.iter().map(|j| j.damping).collect(),
                drive,
            )),
        }
    }

    /// This scenario with `parameter` set to `value` (a torque becomes that constant).
    pub fn with_parameter(&self, parameter: Parameter, value: f64) -> Scenario {
        let mut scenario = self.clone();
        match parameter {
            Parameter::Gravity => scenario.arm.gravity = value,
            Parameter::Torque(i) => {
                scenario.joints[i].drive.torque = crate::expr::Expression::constant(value)
            }
            Parameter::Mass(i) => scenario.arm.links[i].mass = value,
            Parameter::Length(i) => scenario.arm.links[i].length = value,
            Parameter::Friction(i) => scenario.joints[i].friction = value,
            Parameter::Damping(i) => scenario.joints[i].damping = value,
        }
        scenario
    }

    /// The initial state of `variant`: the scenario's, every angle offset.
    pub fn initial_state_of(&self, variant: &Variant) -> Vec<f64> {
        self.initial_state_with_offset(variant.angle_offset)
    }
}

/// The most problems of one file `load_all` reports.
pub const MAX_PROBLEMS: usize = 50;

/// Takes the problem at `path` out of `table` so that the rest can be checked: a misspelt
/// key with a suggestion is renamed to it, a bad number becomes 1, an output's bad `file`
/// a valid name, anything else is removed. Whether anything changed.
fn set_aside(table: &mut toml::Table, path: &str, message: &str) -> bool {
    let Some((parent, key)) = field_parent(table, path) else {
        return false;
    };
    if let Some(suggested) = message
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split_once("did you mean `"))
        .and_then(|(_, rest)| rest.split_once('`'))
        .map(|(name, _)| name.to_string())
    {
        if let Some(value) = parent.remove(&key) {
            parent.insert(suggested, value);
            return true;
        }
        return false;
    }
    match parent.get(&key) {
        Some(toml::Value::Integer(_) | toml::Value::Float(_)) => {
            parent.insert(key, toml::Value::Float(1.0));
            true
        }
        Some(_) if key == "file" => {
            let extension = match parent.get("kind").and_then(|k| k.as_str()) {
                Some("animation") => "gif",
                _ => "png",
            };
            let name = format!("set-aside-{}.{extension}", path.len());
            parent.insert(key, toml::Value::String(name));
            true
        }
        Some(_) => parent.remove(&key).is_some(),
        None => false,
    }
}

/// The table holding the field at `path` ("joints[0].torque", "outputs[1].theta[0]") and
/// the field's key.
fn field_parent<'t>(
    table: &'t mut toml::Table,
    path: &str,
) -> Option<(&'t mut toml::Table, String)> {
    let mut segments: Vec<(String, Option<usize>)> = Vec::new();
    for part in path.split('.') {
        let (key, index) = match part.split_once('[') {
            Some((key, rest)) => (key, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (part, None),
        };
        if key.is_empty() {
            return None;
        }
        segments.push((key.to_string(), index));
    }
    let ((last_key, _), parents) = segments.split_last()?;
    let mut current: &mut toml::Table = table;
    for (key, index) in parents {
        let value = current.get_mut(key)?;
        let value = match (value, index) {
            (toml::Value::Array(items), Some(i)) => items.get_mut(*i)?,
            (value, None) => value,
            _ => return None,
        };
        let toml::Value::Table(inner) = value else {
            return None;
        };
        current = inner;
    }
    Some((current, last_key.clone()))
}

/// The top-level fields of a scenario file.
const TOP_LEVEL: [&str; 10] = [
    "title", "model", "gravity", "duration", "fps", "solver", "joints", "outputs", "compare",
    "variants",
];

/// A hint for the TOML layout slips people make: a top-level field written after a
/// `[[joints]]` header (TOML reads it as part of that joint), or `[outputs]` with single
/// brackets (one table where a list of tables is wanted).
fn layout_hint(field: &str, message: &str) -> String {
    if let Some(name) = message
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split_once('`'))
        .map(|(name, _)| name)
    {
        let table = field.split('.').next().unwrap_or_default();
        let in_array = ["joints[", "outputs[", "variants["]
            .iter()
            .any(|prefix| table.starts_with(prefix));
        if in_array
            && TOP_LEVEL.contains(&name)
            && !field.contains(".motor")
            && !field.contains(".controller")
        {
            let header = table.split('[').next().unwrap_or_default();
            return format!(
                "; `{name}` belongs at the top of the file, before the first [[{header}]] \
                 (after it, TOML reads it as part of {table})"
            );
        }
    }
    for list in ["joints", "outputs", "variants"] {
        if field == list && message.contains("expected a sequence") {
            return format!("; write [[{list}]] with double brackets, one table per entry");
        }
    }
    String::new()
}

/// serde's "unknown field `mas`, expected one of `length`, `mass`, …" (or "unknown
/// variant"), with the closest expected name suggested when one is near.
fn with_suggestion(message: &str) -> String {
    let Some((head, expected)) = message.split_once(", expected ") else {
        return message.to_string();
    };
    let unknown = head
        .strip_prefix("unknown field `")
        .or_else(|| head.strip_prefix("unknown variant `"))
        .and_then(|rest| rest.strip_suffix('`'));
    let Some(unknown) = unknown else {
        return message.to_string();
    };
    let candidates = expected.split('`').skip(1).step_by(2);
    let best = candidates
        .map(|candidate| {
            (
                crate::message::edit_distance(&unknown.to_lowercase(), candidate),
                candidate,
            )
        })
        .min_by_key(|(distance, _)| *distance);
    match best {
        Some((distance, candidate)) if distance <= 2.max(unknown.len() / 3) => {
            format!("{message}; did you mean `{candidate}`?")
        }
        _ => message.to_string(),
    }
}

/// `line L, column C` of a byte span in `text`, or empty when there is none.
fn location(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    let Some(span) = span else {
        return String::new();
    };
    let before = &text[..span.start.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("line {line}, column {column}")
}

/// Turns raw values into checked ones, one field at a time.
struct Checker<'a, E: Fn(String, String) -> ScenarioError> {
    path: &'a Path,
    errors: E,
}

impl<E: Fn(String, String) -> ScenarioError> Checker<'_, E> {
    fn fail<T>(
        &self,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Result<T, ScenarioError> {
        Err((self.errors)(field.into(), message.into()))
    }

    fn finite(&self, field: &str, value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() {
            Ok(value)
        } else {
            self.fail(field, format!("must be a finite number (got {value})"))
        }
    }

    /// A number or constant formula (`"90*deg"`); 0 when left out.
    fn constant(
        &self,
        field: &str,
        value: Option<&constant::Constant>,
    ) -> Result<f64, ScenarioError> {
        match value {
            None => Ok(0.0),
            Some(value) => value.value().or_else(|message| self.fail(field, message)),
        }
    }

    fn positive(&self, field: &str, value: f64) -> Result<f64, ScenarioError> {
        if self.finite(field, value)? > 0.0 {
            Ok(value)
        } else {
            self.fail(field, format!("must be > 0 (got {value})"))
        }
    }

    fn non_negative(&self, field: &str, value: f64) -> Result<f64, ScenarioError> {
        if self.finite(field, value)? >= 0.0 {
            Ok(value)
        } else {
            self.fail(field, format!("must be >= 0 (got {value})"))
        }
    }

    fn scenario(&self, raw: RawScenario) -> Result<Scenario, ScenarioError> {
        let duration = self.positive("duration", raw.duration)?;
        let fps = self.positive("fps", raw.fps.unwrap_or(30.0))?;
        let frames = duration * fps;
        if frames.round() + 1.0 > MAX_FRAMES as f64 {
            return self.fail(
                "fps",
                format!(
                    "duration × fps gives {:.0} frames, more than the {MAX_FRAMES} allowed",
                    frames.round() + 1.0
                ),
            );
        }
        let gravity = self.finite("gravity", raw.gravity.unwrap_or(9.81))?;
        if raw.joints.is_empty() {
            return self.fail("joints", "needs at least one [[joints]] table");
        }
        if raw.joints.len() > MAX_JOINTS {
            return self.fail(
                "joints",
                format!(
                    "has {} joints, more than the {MAX_JOINTS} allowed",
                    raw.joints.len()
                ),
            );
        }
        let variants = self.variants(raw.model, raw.compare, raw.variants)?;
        let models: Vec<ModelKind> = std::iter::once(raw.model)
            .chain(variants.iter().map(|v| v.model))
            .collect();
        let mut initial = Vec::with_capacity(raw.joints.len());
        for (i, joint) in raw.joints.iter().enumerate() {
            let field = |name: &str| format!("joints[{i}].{name}");
            initial.push((
                self.constant(&field("angle"), joint.angle.as_ref())?,
                self.constant(&field("velocity"), joint.velocity.as_ref())?,
            ));
        }
        let formulas = joints::FormulaContext::new(&initial);
        let mut links = Vec::with_capacity(raw.joints.len());
        let mut joints = Vec::with_capacity(raw.joints.len());
        for (i, joint) in raw.joints.into_iter().enumerate() {
            let field = |name: &str| format!("joints[{i}].{name}");
            // Each model's own friction parameter; the other's is a mistake, not ignored.
            for (name, set, owner, other) in [
                (
                    "friction",
                    joint.friction.is_some(),
                    ModelKind::Paper,
                    "damping (N·m·s/rad)",
                ),
                (
                    "damping",
                    joint.damping.is_some(),
                    ModelKind::Rigid,
                    "friction (the paper's B, 1/s)",
                ),
            ] {
                if set && !models.contains(&owner) {
                    return self.fail(
                        field(name),
                        format!(
                            "belongs to model = \"{}\"; the {} model takes {other}",
                            owner.name(),
                            raw.model.name()
                        ),
                    );
                }
            }
            links.push(Link {
                length: self.positive(&field("length"), joint.length)?,
                mass: self.positive(&field("mass"), joint.mass)?,
            });
            joints.push(Joint {
                friction: self.non_negative(&field("friction"), joint.friction.unwrap_or(0.0))?,
                damping: self.non_negative(&field("damping"), joint.damping.unwrap_or(0.0))?,
                drive: self.drive(
                    i,
                    joint.torque,
                    joint.motor,
                    joint.controller,
                    joints::RawFriction {
                        coulomb: joint.coulomb,
                        breakaway: joint.breakaway,
                        stribeck_velocity: joint.stribeck_velocity,
                        drag: joint.drag,
                        stick_velocity: joint.stick_velocity,
                    },
                    &formulas,
                )?,
                angle: initial[i].0,
                velocity: initial[i].1,
            });
        }
        let solver = self.solver(raw.solver.unwrap_or_default(), duration)?;
        let context = outputs::Context {
            joints: joints.len(),
            fps,
            end_time: FrameClock::new(duration, fps).end(),
            initial: &initial,
            motors: joints.iter().any(|j| j.drive.motor.is_some()),
            formula_torques: joints
                .iter()
                .map(|j| j.drive.torque.as_constant().is_none())
                .collect(),
            duration,
        };
        let outputs = outputs::check_outputs(raw.outputs, &context)
            .or_else(|(field, message)| self.fail(field, message))?;
        Ok(Scenario {
            path: self.path.to_path_buf(),
            title: raw.title,
            model: raw.model,
            arm: Arm { links, gravity },
            joints,
            duration,
            fps,
            solver,
            outputs,
            variants,
        })
    }

    /// `compare` (other models, the scenario's own skipped) then `[[variants]]`.
    fn variants(
        &self,
        model: ModelKind,
        compare: Option<Vec<ModelKind>>,
        raw: Option<Vec<RawVariant>>,
    ) -> Result<Vec<Variant>, ScenarioError> {
        let mut variants: Vec<Variant> = Vec::new();
        for kind in compare.unwrap_or_default() {
            if kind != model && !variants.iter().any(|v| v.model == kind) {
                variants.push(Variant {
                    label: format!("{} model", kind.name()),
                    model: kind,
                    angle_offset: 0.0,
                });
            }
        }
        for (i, variant) in raw.unwrap_or_default().into_iter().enumerate() {
            let kind = variant.model.unwrap_or(model);
            let angle_offset = self.constant(
                &format!("variants[{i}].angle_offset"),
                variant.angle_offset.as_ref(),
            )?;
            let label = variant
                .label
                .unwrap_or_else(|| match (kind == model, angle_offset) {
                    (true, offset) => format!("start + {offset} rad"),
                    (false, 0.0) => format!("{} model", kind.name()),
                    (false, offset) => format!("{} model, start + {offset} rad", kind.name()),
                });
            variants.push(Variant {
                label,
                model: kind,
                angle_offset,
            });
        }
        if variants.len() > MAX_VARIANTS {
            return self.fail(
                "variants",
                format!(
                    "{} runs to draw beside the scenario's, more than the {MAX_VARIANTS} allowed",
                    variants.len()
                ),
            );
        }
        Ok(variants)
    }

    fn solver(&self, raw: RawSolver, duration: f64) -> Result<Settings, ScenarioError> {
        let defaults = Settings::default();
        let method = match raw.method {
            RawMethod::Dop853 => Method::Dop853,
            RawMethod::Rk45 => Method::Rk45,
            RawMethod::Rk4 => Method::Rk4,
        };
        let adaptive = method != Method::Rk4;
        let only = |field: &str, used_by: &str| {
            self.fail::<Settings>(
                format!("solver.{field}"),
                format!("is not used by method \"{}\" ({used_by})", method.name()),
            )
        };
        if adaptive && raw.dt.is_some() {
            return only("dt", "dt is the fixed step of \"rk4\"");
        }
        if !adaptive {
            for (field, value) in [
                ("rtol", raw.rtol),
                ("atol", raw.atol),
                ("max_step", raw.max_step),
                ("first_step", raw.first_step),
            ] {
                if value.is_some() {
                    return only(field, "a fixed-step method; set solver.dt");
                }
            }
        }
        let rtol = self.positive("solver.rtol", raw.rtol.unwrap_or(defaults.rtol))?;
        if rtol < 1e-14 {
            return self.fail(
                "solver.rtol",
                format!("must be >= 1e-14, near f64 precision (got {rtol})"),
            );
        }
        let max_steps = match raw.max_steps {
            None => defaults.max_steps,
            Some(n) if n >= 1 => n as u64,
            Some(n) => return self.fail("solver.max_steps", format!("must be >= 1 (got {n})")),
        };
        let dt = self.positive("solver.dt", raw.dt.unwrap_or(defaults.dt))?;
        if !adaptive && (duration / dt).ceil() > max_steps as f64 {
            return self.fail(
                "solver.dt",
                format!(
                    "{dt} s takes {:.0} steps over {duration} s, more than solver.max_steps ({max_steps})",
                    (duration / dt).ceil()
                ),
            );
        }
        Ok(Settings {
            method,
            rtol,
            atol: self.positive("solver.atol", raw.atol.unwrap_or(defaults.atol))?,
            max_step: match raw.max_step {
                Some(h) => self.positive("solver.max_step", h)?,
                None => defaults.max_step,
            },
            first_step: raw
                .first_step
                .map(|h| self.positive("solver.first_step", h))
                .transpose()?,
            dt,
            max_steps,
            deadline: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Scenario, String> {
        Scenario::parse(text, Path::new("x.toml")).map_err(|e| e.to_string())
    }

    const ONE_JOINT: &str = "duration = 2.0\n[[joints]]\nlength = 1.0\nmass = 1.0\n";

    #[test]
    fn defaults_fill_in() {
        let s = parse(ONE_JOINT).unwrap();
        assert_eq!(s.fps, 30.0);
        assert_eq!(s.arm.gravity, 9.81);
        assert_eq!(s.model, ModelKind::Paper);
        assert_eq!(s.solver, Settings::default());
        assert_eq!(s.initial_state(), vec![0.0, 0.0]);
        assert_eq!(s.joints[0].drive.torque.as_constant(), Some(0.0));
        assert_eq!(s.outputs.len(), 1);
        assert_eq!(s.outputs[0].file, Path::new("arm.gif"));
        assert_eq!(s.outputs[0].size, (600, 600));
    }

    #[test]
    fn compare_and_variants_list_the_other_runs() {
        let s = parse(&format!(
            "model = \"rigid\"\ncompare = [\"paper\", \"rigid\"]\n{ONE_JOINT}friction = 0.2\ndamping = 0.2\n\
             [[variants]]\nangle_offset = 1e-6\n"
        ))
        .unwrap();
        assert_eq!(s.model, ModelKind::Rigid);
        assert_eq!(
            s.variants,
            vec![
                Variant {
                    label: "paper model".into(),
                    model: ModelKind::Paper,
                    angle_offset: 0.0
                },
                Variant {
                    label: "start + 0.000001 rad".into(),
                    model: ModelKind::Rigid,
                    angle_offset: 1e-6
                },
            ]
        );
        assert_eq!(s.initial_state_of(&s.variants[1])[0], 1e-6);
        assert_eq!(s.build_model_of(ModelKind::Paper).name(), "paper");
        assert_eq!(s.build_model().name(), "rigid");
    }

    #[test]
    fn outputs_take_their_fields() {
        let s = parse(&format!(
            "{ONE_JOINT}[[outputs]]\nkind = \"phase\"\nfile = \"fig/p.svg\"\ntheta = [-2, 30]\nomega = [-4, 7]\n\
             arrows = [30, 20]\ntrajectories = [{{angle = 0, velocity = -3}}]\n\
             [[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [300, 200]\ntrail = true\nevery = 2\n"
        ))
        .unwrap();
        assert_eq!(s.outputs[0].format, Format::Svg);
        assert_eq!(
            s.outputs[0].kind,
            OutputKind::Phase(Phase {
                joint: 0,
                theta: (-2.0, 30.0),
                omega: (-4.0, 7.0),
                arrows: (30, 20),
                trajectories: vec![(0.0, -3.0)],
                separatrices: true,
            })
        );
        assert_eq!(s.outputs[1].size, (300, 200));
        assert!(matches!(&s.outputs[1].kind, OutputKind::Animation(a) if a.trail && a.every == 2));
    }

    #[test]
    fn integers_and_expressions_are_torques() {
        let s = parse(&format!("{ONE_JOINT}torque = 50\n")).unwrap();
        assert_eq!(s.joints[0].drive.torque.as_constant(), Some(50.0));
        let s = parse(&format!("{ONE_JOINT}torque = \"100*t\"\n")).unwrap();
        assert_eq!(s.joints[0].drive.torque.eval(&[2.0]), 200.0);
    }

    #[test]
    fn errors_name_the_file_and_field() {
        let cases = [
            (
                format!("{ONE_JOINT}[[joints]]\nlength = 1\nmass = -1\n"),
                "x.toml: joints[1].mass: must be > 0 (got -1)",
            ),
            (
                format!("model = \"\"\"ri\ngid\"\"\"\n{ONE_JOINT}"),
                "x.toml: model: unknown variant `ri\\ngid`, expected `paper` or `rigid`",
            ),
            (
                format!("{ONE_JOINT}torque = \"1/t\"\n"),
                "x.toml: joints[0].torque: \"1/t\" is inf at t = 0 s",
            ),
            (
                format!("{ONE_JOINT}lenght = 3\n"),
                "x.toml: joints[0].lenght: unknown field `lenght`, expected one of `length`, `mass`, `friction`, `damping`, `torque`, `angle`, `velocity`, `coulomb`, `breakaway`, `stribeck_velocity`, `drag`, `stick_velocity`, `motor`, `controller`; did you mean `length`?",
            ),
            (
                format!("{ONE_JOINT}[solver]\nmethod = \"dop85\"\n"),
                "x.toml: solver.method: unknown variant `dop85`, expected one of `dop853`, `rk45`, `rk4`; did you mean `dop853`?",
            ),
            (
                format!("{ONE_JOINT}mas = 3\n"),
                "x.toml: joints[0].mas: unknown field `mas`, expected one of `length`, `mass`",
            ),
            (
                format!("{ONE_JOINT}torque = \"10*x\"\n"),
                "x.toml: joints[0].torque: \"10*x\": unknown name `x` at column 4",
            ),
            (
                format!("{ONE_JOINT}torque = \"10*(t\"\n"),
                "x.toml: joints[0].torque: \"10*(t\": the '(' at column 4 is never closed",
            ),
            (
                format!("{ONE_JOINT}torque = true\n"),
                "x.toml: joints[0].torque: must be a number",
            ),
            (
                format!("{ONE_JOINT}angle = nan\n"),
                "x.toml: joints[0].angle: must be a finite number",
            ),
            (
                format!("{ONE_JOINT}friction = -0.1\n"),
                "x.toml: joints[0].friction: must be >= 0",
            ),
            (
                ONE_JOINT.replace("duration = 2.0", "duration = 0"),
                "x.toml: duration: must be > 0",
            ),
            (format!("fps = 0\n{ONE_JOINT}"), "x.toml: fps: must be > 0"),
            (
                format!("fps = 1e6\n{ONE_JOINT}").replace("2.0", "1e3"),
                "x.toml: fps: duration × fps gives",
            ),
            (
                "duration = 1\njoints = []\n".into(),
                "x.toml: joints: needs at least one",
            ),
            (
                "[[joints]]\nlength = 1\nmass = 1\n".into(),
                "x.toml: duration: is required but missing",
            ),
            (
                format!("{ONE_JOINT}length = \"long\"\n"),
                "x.toml: line 5, column 1: duplicate key",
            ),
            (
                ONE_JOINT.replace("mass = 1.0", "mass = \"heavy\""),
                "x.toml: joints[0].mass: invalid type: string",
            ),
            (
                format!("{ONE_JOINT}[solver]\nmethod = \"euler\"\n"),
                "x.toml: solver.method: unknown variant `euler`",
            ),
            (
                format!("{ONE_JOINT}[solver]\ndt = 0.01\n"),
                "x.toml: solver.dt: is not used by method \"dop853\"",
            ),
            (
                format!("{ONE_JOINT}[solver]\nmethod = \"rk4\"\nrtol = 1e-6\n"),
                "x.toml: solver.rtol: is not used by method \"rk4\"",
            ),
            (
                format!("{ONE_JOINT}[solver]\nmethod = \"rk4\"\ndt = 1e-9\n"),
                "x.toml: solver.dt: 0.000000001 s takes",
            ),
            (
                format!("{ONE_JOINT}[solver]\nrtol = 0\n"),
                "x.toml: solver.rtol: must be > 0",
            ),
            (
                format!("model = \"stiff\"\n{ONE_JOINT}"),
                "x.toml: model: unknown variant `stiff`",
            ),
            (
                format!("model = \"rigid\"\n{ONE_JOINT}friction = 0.2\n"),
                "x.toml: joints[0].friction: belongs to model = \"paper\"; the rigid model takes damping",
            ),
            (
                format!("{ONE_JOINT}damping = 0.2\n"),
                "x.toml: joints[0].damping: belongs to model = \"rigid\"; the paper model takes friction",
            ),
            (
                format!("model = \"rigid\"\n{ONE_JOINT}damping = -1\n"),
                "x.toml: joints[0].damping: must be >= 0",
            ),
            (
                format!("compare = [\"paper\", \"wobbly\"]\n{ONE_JOINT}"),
                "x.toml: compare[1]: unknown variant `wobbly`",
            ),
            (
                format!("{ONE_JOINT}[[variants]]\nangle_offset = nan\n"),
                "x.toml: variants[0].angle_offset: must be a finite number",
            ),
            (
                "duration = 1\n[[joints]]\nlength = 1\n".into(),
                "x.toml: joints[0].mass: is required but missing",
            ),
            (
                format!("{ONE_JOINT}[[outputs]]\nkind = \"movie\"\nfile = \"a.gif\"\n"),
                "x.toml: outputs[0].kind: unknown variant `movie`",
            ),
            (
                format!("{ONE_JOINT}[[outputs]]\nkind = \"animation\"\nfile = \"a.png\"\n"),
                "x.toml: outputs[0].file: an animation is a .gif",
            ),
            (
                format!("{ONE_JOINT}[[outputs]]\nkind = \"phase\"\nfile = \"a.gif\"\n"),
                "x.toml: outputs[0].file: a phase is a .png, .svg or .pdf",
            ),
            (
                format!("{ONE_JOINT}[[outputs]]\nkind = \"frame\"\nfile = \"../a.png\"\n"),
                "x.toml: outputs[0].file: must be a relative path inside the output folder",
            ),
            (
                format!("{ONE_JOINT}[[outputs]]\nkind = \"frame\"\nfile = \"/tmp/a.png\"\n"),
                "x.toml: outputs[0].file: must be a relative path",
            ),
            (
                format!("{ONE_JOINT}[[outputs]]\nkind = \"frame\"\nfile = \"a.png\"\nt = 3\n"),
                "x.toml: outputs[0].t: must be within the run, 0 to 2 s",
            ),
            (
                format!(
                    "{ONE_JOINT}[[outputs]]\nkind = \"frame\"\nfile = \"a.png\"\ntrail = true\n"
                ),
                "x.toml: outputs[0].trail: belongs to kind = \"animation\"",
            ),
            (
                format!("{ONE_JOINT}[[outputs]]\nkind = \"phase\"\nfile = \"a.png\"\njoint = 2\n"),
                "x.toml: outputs[0].joint: must be 1 to 1",
            ),
            (
                format!(
                    "{ONE_JOINT}[[outputs]]\nkind = \"phase\"\nfile = \"a.png\"\ntheta = [3, 1]\n"
                ),
                "x.toml: outputs[0].theta: must be [low, high]",
            ),
            (
                format!(
                    "{ONE_JOINT}[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [10, 600]\n"
                ),
                "x.toml: outputs[0].size: sides must be 64 to 4096 px",
            ),
            (
                format!(
                    "{ONE_JOINT}[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [-1, 600]\n"
                ),
                "x.toml: outputs[0].size[0]: invalid value: integer `-1`",
            ),
            (
                format!(
                    "fps = 100\n{ONE_JOINT}[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\n"
                ),
                "x.toml: outputs[0].every: frames would last 10.0 ms",
            ),
            (
                format!(
                    "{ONE_JOINT}[[outputs]]\nkind = \"timeseries\"\nfile = \"a.svg\"\n[[outputs]]\nkind = \"frame\"\nfile = \"./a.svg\"\n"
                ),
                "x.toml: outputs[1].file: \"a.svg\" is already written by outputs[0]",
            ),
            ("duration = = 1".into(), "x.toml: line 1, column 12:"),
        ];
        for (text, expected) in cases {
            let message = parse(&text).map(|_| ()).expect_err(&text);
            assert!(
                message.starts_with(expected),
                "{text:?}\n gave {message:?}\n want {expected:?}"
            );
            assert!(!message.contains('\n'), "one line: {message:?}");
        }
    }
}
