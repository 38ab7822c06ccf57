//! Scenario: takes a TOML file and gives a checked [`Scenario`] (the arm, its joints and
//! drives, the solver settings, the outputs to render and the variants), or one-line errors
//! that name the file and the field. Rooms: the checked types (here), the file as serde
//! reads it (`raw.rs`), loading and the retry loop that reports every problem (`load.rs`),
//! hints and suggestions (`hints.rs`), the Checker (`fields.rs`, `check.rs`, `joints.rs`),
//! the `[[outputs]]` by kind (`outputs/`) and the `--set PATH=VALUE` assignments applied to
//! the text before it is read (`set.rs`). Formulas are [`crate::expr`]'s.
//!
//! Scenario files (TOML): what is simulated. The raw file is read by serde into `Raw*`
//! structs (unknown fields are errors), then checked field by field into a [`Scenario`].
//! Every error is one line naming the file and the field: see [`ScenarioError`].

use std::fmt;
use std::path::PathBuf;

use serde::Deserialize;

use crate::drive::{Drive, JointDrive};
use crate::message::{brief, one_line};
use crate::model::{Arm, ArmModel, PaperModel, RigidModel};
use crate::ode::Settings;
use crate::trajectory::FrameClock;

mod check;
mod constant;
mod fields;
mod hints;
mod joints;
mod joints_stops;
mod lists;
mod load;
mod outputs;
mod raw;
pub mod set;
mod urdf;
mod warning;

pub use load::MAX_PROBLEMS;
pub use warning::{MAX_PLAIN_ANGLE, MAX_PLAIN_RATE, MAX_PLAIN_VIEW_ANGLE, ScenarioWarning};

pub use outputs::{
    Animation, Basins, Composed, DEFAULT_MP4_QUALITY, Direction, Format, Frame, Legend,
    MAX_PIXEL_SIDE, OUTPUT_KINDS, Output, OutputKind, Panel, Parameter, Phase, Series, Shading,
    Start, Strobe, Sweep, mp4_quantizer,
};

/// The most frames one run may have.
pub(crate) const MAX_FRAMES: u64 = 10_000_000;
/// The most joints one arm may have.
pub(crate) const MAX_JOINTS: usize = 10_000;
/// The largest scenario file read, bytes.
pub(crate) const MAX_FILE_BYTES: u64 = 10 * 1024 * 1024;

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
            write!(f, "{}: ", brief(&self.field))?;
        }
        write!(f, "{}", brief(&self.message))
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

/// The name a variant of model `kind`, its start offset by `angle_offset` (rad), gets when
/// its scenario of model `own` gives it none, as a paper prints it: "start + 10⁻⁶ rad",
/// "rigid model, start − π/4 rad", or in degrees ("start − 45°").
pub(crate) fn variant_label(
    own: ModelKind,
    kind: ModelKind,
    angle_offset: f64,
    degrees: bool,
) -> String {
    let start = |offset: f64| {
        let sign = if offset < 0.0 { '\u{2212}' } else { '+' };
        if degrees {
            let size = crate::numbers::significant(offset.abs().to_degrees());
            format!("start {sign} {size}°")
        } else {
            let size = crate::numbers::radians(offset.abs());
            format!("start {sign} {size} rad")
        }
    };
    match (kind == own, angle_offset) {
        (true, offset) => start(offset),
        (false, 0.0) => format!("{} model", kind.name()),
        (false, offset) => format!("{} model, {}", kind.name(), start(offset)),
    }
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
    /// The joint's stops (`limits`, rigid model), if any.
    pub stop: Option<crate::model::JointStop>,
}

/// A checked scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// The file's text, as it was read and checked: `render` keeps a copy of it beside the
    /// outputs (`scenario.toml`), so that `diff` can show what the input changed.
    pub text: String,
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
    /// Plain numbers that read like a slip of units (`angle = 90`), joints' first, then
    /// variants' and outputs': the scenario runs, and commands print these.
    pub warnings: Vec<ScenarioWarning>,
}
/// The most variants one scenario may draw.
pub(crate) const MAX_VARIANTS: usize = 8;

impl Scenario {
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
    pub(crate) fn build_model_of(&self, kind: ModelKind) -> Box<dyn ArmModel> {
        let drive = self.drive();
        match kind {
            ModelKind::Paper => Box::new(PaperModel::driven(
                self.arm.clone(),
                self.joints.iter().map(|j| j.friction).collect(),
                drive,
            )),
            ModelKind::Rigid => Box::new(
                RigidModel::driven(
                    self.arm.clone(),
                    self.joints.iter().map(|j| j.damping).collect(),
                    drive,
                )
                .with_stops(self.joints.iter().map(|j| j.stop).collect()),
            ),
        }
    }

    /// This scenario with `parameter` set to `value` (a torque becomes that constant).
    pub(crate) fn with_parameter(&self, parameter: Parameter, value: f64) -> Scenario {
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

    /// θ*, the equilibria of a one-joint arm driven by a constant torque alone (no motor,
    /// no controller), lowest angle first (see [`crate::arm::statics`]). `None` where that
    /// is not the question: two or more joints, a torque formula (of time or state), a
    /// motor or a controller (whose rest depends on its own state), or no gravity.
    pub fn equilibria(&self) -> Option<Vec<crate::arm::statics::Equilibrium>> {
        let [joint] = self.joints.as_slice() else {
            return None;
        };
        if joint.drive.motor.is_some() || joint.drive.controller.is_some() {
            return None;
        }
        let torque = joint.drive.torque.as_constant()?;
        crate::arm::statics::one_joint_equilibria(self.arm.links[0], self.arm.gravity, torque)
    }

    /// The initial state of `variant`: the scenario's, every angle offset.
    pub(crate) fn initial_state_of(&self, variant: &Variant) -> Vec<f64> {
        self.initial_state_with_offset(variant.angle_offset)
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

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
                    label: "start + 10⁻⁶ rad".into(),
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
                "x.toml: joints[0].lenght: unknown field `lenght`, expected one of `length`, `mass`, `link_mass`, `com`, `inertia`, `friction`, `damping`, `torque`, `angle`, `velocity`, `limits`, `restitution`, `capture_speed`, `coulomb`, `breakaway`, `stribeck_velocity`, `drag`, `stick_velocity`, `motor`, `controller`; did you mean `length`?",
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
                format!("{ONE_JOINT}[[outputs]]\nkind = \"animation\"\nfile = \"a.svg\"\n"),
                "x.toml: outputs[0].file: an animation is a .gif, .png or .mp4",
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

    #[test]
    fn an_mp4_needs_the_mp4_feature() {
        let text = format!("{ONE_JOINT}[[outputs]]\nkind = \"animation\"\nfile = \"a.mp4\"\n");
        let checked = Scenario::parse(&text, Path::new("x.toml")).map_err(|e| e.to_string());
        if cfg!(feature = "mp4") {
            assert!(checked.is_ok(), "{checked:?}");
        } else {
            assert_eq!(
                checked.err().as_deref(),
                Some(
                    "x.toml: outputs[0].file: this armsim was built without MP4 (the `mp4` feature)"
                )
            );
        }
    }
}
