//! `kind = "sweep"`: terminal velocity of one joint against a parameter, by continuation.

use std::path::PathBuf;

use serde::Deserialize;

use super::kind::{Kind, STILL_FORMATS};
use super::{Context, FieldError, OutputKind, RawOutput, check_data, check_joint};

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

/// Subscript digits of `n`.
fn subscript(n: usize) -> String {
    const DIGITS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    n.to_string()
        .chars()
        .map(|c| DIGITS[c as usize - '0' as usize])
        .collect()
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

    /// The symbol a figure prints, joints counted from 1 as in the paper: "τ₁", "m₂", "L₁",
    /// "B₁", "b₁" (damping, as in the rigid model), "g".
    pub fn symbol(&self) -> String {
        let joint = |letter: &str, i: usize| format!("{letter}{}", subscript(i + 1));
        match *self {
            Parameter::Gravity => "g".into(),
            Parameter::Torque(i) => joint("τ", i),
            Parameter::Mass(i) => joint("m", i),
            Parameter::Length(i) => joint("L", i),
            Parameter::Friction(i) => joint("B", i),
            Parameter::Damping(i) => joint("b", i),
        }
    }

    /// The axis title: symbol and unit, "τ₁ (N·m)".
    pub fn label(&self) -> String {
        format!("{} ({})", self.symbol(), self.unit())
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

/// Which way a sweep goes.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    Up,
    Down,
    /// Up, then down from where up ended: the hysteresis loop.
    Both,
}

/// Where each pass of a sweep starts (`start`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// From the scenario's `angle` and `velocity` (the default).
    Scenario,
    /// At rest in the arm's stable equilibrium at the pass's first value: the root of
    /// τ = m g L cos θ below the horizontal (a one-joint arm under a constant torque). The
    /// down pass of `both` still goes on from where up ended.
    Rest,
}

impl Start {
    /// The name in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            Start::Scenario => "scenario",
            Start::Rest => "rest",
        }
    }
}

/// Most steps of a sweep.
pub(crate) const MAX_STEPS: u64 = 10_000;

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
    /// A CSV file beside the figure with one row per step (and its jumps beside it, see
    /// [`Sweep::jumps_file`]).
    pub data: Option<PathBuf>,
    pub start: Start,
}

impl Sweep {
    /// The JSON of the jumps beside the CSV `data`: `sweep.csv` → `sweep.jumps.json`.
    pub fn jumps_file(&self) -> Option<PathBuf> {
        self.data
            .as_ref()
            .map(|data| data.with_extension("jumps.json"))
    }

    /// The parameter's value at which each pass starts, in run order: `from` going up,
    /// `to` going down (only up's for `both`, whose down pass goes on from where up ended).
    pub(crate) fn pass_starts(&self) -> Vec<(bool, f64)> {
        match self.direction {
            Direction::Up | Direction::Both => vec![(true, self.values.0)],
            Direction::Down => vec![(false, self.values.1)],
        }
    }
}

/// `kind = "sweep"`.
pub(super) const KIND: Kind = Kind {
    name: "sweep",
    fields: &[
        "joint",
        "legend",
        "data",
        "parameter",
        "values",
        "steps",
        "direction",
        "window",
        "start",
    ],
    formats: STILL_FORMATS,
    check: |raw, context, field, _| check(raw, context, field),
};

/// Checks the fields of a sweep.
pub(super) fn check(
    raw: &RawOutput,
    context: &Context,
    field: &dyn Fn(&str) -> String,
) -> Result<OutputKind, FieldError> {
    let fail = |name: &str, message: String| Err((field(name), message));
    let Some(text) = &raw.parameter else {
        return fail(
            "parameter",
            "is needed: the field to vary, e.g. \"joints[0].torque\"".into(),
        );
    };
    let parameter = Parameter::parse(text, context.joints).map_err(|m| (field("parameter"), m))?;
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
            format!("must be [from, to], two different finite numbers (got [{from}, {to}])"),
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
    let mut sweep = Sweep {
        parameter,
        values: (from, to),
        steps,
        direction: raw.direction.unwrap_or(Direction::Both),
        window,
        joint: joint as usize - 1,
        data,
        start: Start::Scenario,
    };
    sweep.start =
        check_start(raw.start.as_deref(), &sweep, context).map_err(|m| (field("start"), m))?;
    Ok(OutputKind::Sweep(sweep))
}

/// `start`: "scenario" (the default), or "rest" where every pass's first value leaves the
/// arm a stable rest to start from.
fn check_start(text: Option<&str>, sweep: &Sweep, context: &Context) -> Result<Start, String> {
    let start = match text {
        None | Some("scenario") => return Ok(Start::Scenario),
        Some("rest") => Start::Rest,
        Some(other) => {
            return Err(format!(
                "must be \"scenario\" (the scenario's angle and velocity) or \"rest\" (the arm's stable rest at the first value), got \"{other}\""
            ));
        }
    };
    let instead = "; use start = \"scenario\" and set the joint's angle";
    if context.joints != 1 || context.motors || context.controllers {
        return Err(format!(
            "\"rest\" is the stable rest of a one-joint arm driven by a constant torque alone, not of this arm ({} joint{}{}){instead}",
            context.joints,
            if context.joints == 1 { "" } else { "s" },
            if context.motors || context.controllers {
                ", with a motor or controller"
            } else {
                ""
            }
        ));
    }
    let (mut link, mut gravity) = (context.links[0], context.gravity);
    for (up, value) in sweep.pass_starts() {
        let mut torque = context.torques[0];
        match sweep.parameter {
            Parameter::Gravity => gravity = value,
            Parameter::Torque(_) => torque = Some(value),
            Parameter::Mass(_) => link.mass = value,
            Parameter::Length(_) => link.length = value,
            Parameter::Friction(_) | Parameter::Damping(_) => {}
        }
        let Some(torque) = torque else {
            return Err(format!(
                "\"rest\" needs a constant torque, and joints[0].torque is a formula{instead}"
            ));
        };
        if crate::arm::statics::one_joint_rest(link, gravity, torque).is_none() {
            let weight = link.mass * gravity * link.length;
            return Err(format!(
                "\"rest\": at {} = {value} {} (where the {} pass starts) the arm has no stable rest: τ = {torque} N·m is not below m g L = {weight} N·m in magnitude{instead}",
                sweep.parameter.path(),
                sweep.parameter.unit(),
                if up { "up" } else { "down" },
            ));
        }
    }
    Ok(start)
}
