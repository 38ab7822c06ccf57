//! A joint in a scenario file: its link (`length`, the payload `mass` and the rod's own
//! `link_mass`, `com`, `inertia`), and its drive: the applied torque formula,
//! `[joints.motor]`, `[joints.controller]` and the friction fields beyond the models'
//! viscous terms.

use serde::Deserialize;

use super::ScenarioError;
use super::fields::Checker;
use super::warning::Quantity;
use crate::drive::{
    Controller, DEFAULT_STICK_VELOCITY, DEFAULT_STRIBECK_VELOCITY, Friction, JointDrive, Motor,
};
use crate::expr::{ExprError, Expression};
use crate::model::Link;

/// The link fields of a `[[joints]]` table.
pub(super) struct RawLink {
    pub length: f64,
    pub mass: f64,
    pub link_mass: Option<f64>,
    pub com: Option<f64>,
    pub inertia: Option<f64>,
}

/// Which runs of the scenario use the paper model, whose links are point masses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum PaperRuns {
    None,
    /// `model = "paper"` (the default).
    Own,
    /// Only a `compare` or `[[variants]]` entry.
    Variant,
}

impl PaperRuns {
    /// For a scenario of model `own` whose runs use `models` (its own first).
    pub fn of(own: super::ModelKind, models: &[super::ModelKind]) -> Self {
        if own == super::ModelKind::Paper {
            Self::Own
        } else if models.contains(&super::ModelKind::Paper) {
            Self::Variant
        } else {
            Self::None
        }
    }
}

/// The friction fields of a `[[joints]]` table.
#[derive(Default)]
pub(super) struct RawFriction {
    pub coulomb: Option<f64>,
    pub breakaway: Option<f64>,
    pub stribeck_velocity: Option<f64>,
    pub drag: Option<f64>,
    pub(crate) stick_velocity: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMotor {
    voltage: Option<toml::Value>,
    resistance: f64,
    torque_constant: f64,
    back_emf: f64,
    gear_ratio: Option<f64>,
    rotor_inertia: Option<f64>,
    inductance: Option<f64>,
    current_limit: Option<f64>,
    voltage_limit: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawController {
    target: toml::Value,
    target_rate: Option<toml::Value>,
    kp: f64,
    ki: Option<f64>,
    kd: Option<f64>,
    torque_limit: Option<f64>,
    gravity_compensation: Option<bool>,
}

/// What a formula in joint `index`'s table may read and where the run starts.
pub(super) struct FormulaContext {
    /// `t`, `theta1`, `omega1`, …: the names, in the order of the context slice.
    pub names: Vec<String>,
    /// [0, θ₁(0), θ₁'(0), …]: the context at the start, to check formulas there.
    pub start: Vec<f64>,
}

impl FormulaContext {
    pub fn new(initial: &[(f64, f64)]) -> Self {
        let mut names = vec!["t".to_string()];
        let mut start = vec![0.0];
        for (j, (angle, velocity)) in initial.iter().enumerate() {
            names.push(format!("theta{}", j + 1));
            names.push(format!("omega{}", j + 1));
            start.extend([angle, velocity]);
        }
        Self { names, start }
    }

    fn available(&self) -> String {
        let n = (self.names.len() - 1) / 2;
        if n <= 2 {
            let list = |name: &str| {
                (1..=n)
                    .map(|j| format!("{name}{j}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            format!("t (s), {} (rad), {} (rad/s)", list("theta"), list("omega"))
        } else {
            format!("t (s), theta1…theta{n} (rad), omega1…omega{n} (rad/s)")
        }
    }
}

impl<E: Fn(String, String) -> ScenarioError> Checker<'_, E> {
    /// Joint `index`'s link. The payload `mass` may be 0 beside a `link_mass`, but a link
    /// needs some mass; `com` (default L/2) lies on the rod, in [0, L]; `inertia` about the
    /// centre of mass defaults to a uniform rod's μ L²/12. `com` and `inertia` describe the
    /// rod's mass, so they need `link_mass`; the paper model takes none of the three.
    pub(super) fn link(
        &self,
        index: usize,
        raw: RawLink,
        paper: PaperRuns,
    ) -> Result<Link, ScenarioError> {
        let field = |name: &str| format!("joints[{index}].{name}");
        let length = self.positive(&field("length"), raw.length)?;
        let rod = [
            ("link_mass", raw.link_mass),
            ("com", raw.com),
            ("inertia", raw.inertia),
        ];
        if let Some((name, _)) = rod.iter().find(|(_, value)| value.is_some()) {
            let runs = match paper {
                PaperRuns::None => None,
                PaperRuns::Own => Some("set model = \"rigid\""),
                PaperRuns::Variant => {
                    Some("use model = \"rigid\" and leave \"paper\" out of compare and variants")
                }
            };
            if let Some(remedy) = runs {
                return self.fail(
                    field(name),
                    format!("the paper model's links are massless rods with a point mass at the end; {remedy}"),
                );
            }
        }
        let Some(link_mass) = raw.link_mass else {
            if let Some((name, _)) = rod.iter().find(|(_, value)| value.is_some()) {
                return self.fail(
                    field(name),
                    "describes the rod's own mass; give it as link_mass (kg) beside it",
                );
            }
            let mass = self.positive(&field("mass"), raw.mass)?;
            return Ok(Link::point_mass(length, mass));
        };
        let link_mass = self.positive(&field("link_mass"), link_mass)?;
        let mass = self.non_negative(&field("mass"), raw.mass)?;
        let center_of_mass = match raw.com {
            None => 0.5 * length,
            Some(com) => {
                let com = self.finite(&field("com"), com)?;
                if !(0.0..=length).contains(&com) {
                    return self.fail(
                        field("com"),
                        format!(
                            "must lie on the link, from 0 to its length {length} m (got {com})"
                        ),
                    );
                }
                com
            }
        };
        let inertia = match raw.inertia {
            None => link_mass * length * length / 12.0,
            Some(inertia) => self.non_negative(&field("inertia"), inertia)?,
        };
        let link = Link {
            length,
            mass,
            link_mass,
            center_of_mass,
            inertia,
        };
        // A link with no inertia about its joint has no angular acceleration to answer a
        // torque with (M(q) would be singular): all its mass at the joint itself.
        if link.pivot_inertia() <= 0.0 {
            return self.fail(
                field("com"),
                "puts all the link's mass on its joint (mass, com and inertia all 0): it would turn without inertia",
            );
        }
        Ok(link)
    }

    /// A number, or a formula of `t` and the state in quotes; `unit` names what it is.
    pub(super) fn formula(
        &self,
        field: &str,
        value: Option<toml::Value>,
        unit: &str,
        context: &FormulaContext,
    ) -> Result<Expression, ScenarioError> {
        let value = match value {
            None => return Ok(Expression::constant(0.0)),
            Some(toml::Value::Integer(i)) => i as f64,
            Some(toml::Value::Float(x)) => x,
            Some(toml::Value::String(text)) => {
                let names: Vec<&str> = context.names.iter().map(String::as_str).collect();
                let expression = Expression::parse_described(&text, &names, &context.available())
                    .or_else(|e| match e {
                    ExprError::UnknownName { name, .. } => self.fail(
                        field,
                        format!(
                            "unknown name '{name}' in \"{text}\" (a formula may read {})",
                            context.available()
                        ),
                    ),
                    other => self.fail(field, other.to_string()),
                })?;
                // A formula that is already undefined where the run starts is a mistake in
                // the file (later singularities are reported by the run, with their time).
                let at_start = expression.eval(&context.start);
                if !at_start.is_finite() {
                    return self.fail(field, format!("\"{text}\" is {at_start} at t = 0 s"));
                }
                return Ok(expression);
            }
            Some(other) => {
                return self.fail(
                    field,
                    format!(
                        "must be a number ({unit}) or a formula of t and the state in quotes (got a {})",
                        other.type_str()
                    ),
                );
            }
        };
        Ok(Expression::constant(self.finite(field, value)?))
    }

    /// Joint `index`'s drive: `torque`, `motor`, `controller` and friction.
    pub(super) fn drive(
        &self,
        index: usize,
        torque: Option<toml::Value>,
        motor: Option<RawMotor>,
        controller: Option<RawController>,
        friction: RawFriction,
        context: &FormulaContext,
    ) -> Result<JointDrive, ScenarioError> {
        let field = |name: &str| format!("joints[{index}].{name}");
        let torque = self.formula(&field("torque"), torque, "N·m", context)?;
        // With a controller the motor is a servo: the controller commands its voltage.
        let servo = controller.is_some();
        if let (Some(motor), Some(controller)) = (&motor, &controller) {
            if motor.voltage.is_some() {
                return self.fail(
                    field("motor.voltage"),
                    "the joint's controller sets the motor's voltage; remove one of the two",
                );
            }
            if controller.torque_limit.is_some() {
                return self.fail(
                    field("controller.torque_limit"),
                    "with a motor the controller's output is the motor's voltage; limit it with motor.voltage_limit",
                );
            }
        }
        let motor = motor
            .map(|raw| self.motor(&field("motor"), raw, servo, context))
            .transpose()?;
        let controller = controller
            .map(|raw| self.controller(&field("controller"), raw, context))
            .transpose()?;
        Ok(JointDrive {
            torque,
            motor,
            controller,
            friction: self.friction(index, friction)?,
        })
    }

    fn friction(&self, index: usize, raw: RawFriction) -> Result<Friction, ScenarioError> {
        let field = |name: &str| format!("joints[{index}].{name}");
        let coulomb = self.non_negative(&field("coulomb"), raw.coulomb.unwrap_or(0.0))?;
        let breakaway = self.non_negative(&field("breakaway"), raw.breakaway.unwrap_or(coulomb))?;
        if breakaway < coulomb {
            return self.fail(
                field("breakaway"),
                format!(
                    "the static break-away torque must be >= coulomb ({coulomb} N·m), got {breakaway}"
                ),
            );
        }
        let stick_velocity = self.positive(
            &field("stick_velocity"),
            raw.stick_velocity.unwrap_or(DEFAULT_STICK_VELOCITY),
        )?;
        let stribeck_velocity = self.positive(
            &field("stribeck_velocity"),
            raw.stribeck_velocity.unwrap_or(DEFAULT_STRIBECK_VELOCITY),
        )?;
        Ok(Friction {
            coulomb,
            breakaway,
            stribeck_velocity,
            drag: self.non_negative(&field("drag"), raw.drag.unwrap_or(0.0))?,
            stick_velocity,
        })
    }

    /// A `[joints.motor]`; a servo's voltage comes from the joint's controller.
    fn motor(
        &self,
        field: &str,
        raw: RawMotor,
        servo: bool,
        context: &FormulaContext,
    ) -> Result<Motor, ScenarioError> {
        let field = |name: &str| format!("{field}.{name}");
        let optional_positive = |name: &str, value: Option<f64>| {
            value.map(|v| self.positive(&field(name), v)).transpose()
        };
        if raw.voltage.is_none() && !servo {
            return self.fail(
                field("voltage"),
                "is required but missing (or add a [joints.controller] to command it)",
            );
        }
        Ok(Motor {
            voltage: self.formula(&field("voltage"), raw.voltage, "V", context)?,
            resistance: self.positive(&field("resistance"), raw.resistance)?,
            torque_constant: self.positive(&field("torque_constant"), raw.torque_constant)?,
            back_emf: self.non_negative(&field("back_emf"), raw.back_emf)?,
            gear_ratio: self.positive(&field("gear_ratio"), raw.gear_ratio.unwrap_or(1.0))?,
            rotor_inertia: self
                .non_negative(&field("rotor_inertia"), raw.rotor_inertia.unwrap_or(0.0))?,
            inductance: optional_positive("inductance", raw.inductance)?,
            current_limit: optional_positive("current_limit", raw.current_limit)?,
            voltage_limit: optional_positive("voltage_limit", raw.voltage_limit)?,
        })
    }

    fn controller(
        &self,
        field: &str,
        raw: RawController,
        context: &FormulaContext,
    ) -> Result<Controller, ScenarioError> {
        let field = |name: &str| format!("{field}.{name}");
        self.notes
            .value(&field("target"), Quantity::Angle, Some(&raw.target));
        self.notes.value(
            &field("target_rate"),
            Quantity::Rate,
            raw.target_rate.as_ref(),
        );
        Ok(Controller {
            target: self.formula(&field("target"), Some(raw.target), "rad", context)?,
            target_rate: raw
                .target_rate
                .map(|rate| self.formula(&field("target_rate"), Some(rate), "rad/s", context))
                .transpose()?,
            kp: self.non_negative(&field("kp"), raw.kp)?,
            ki: self.non_negative(&field("ki"), raw.ki.unwrap_or(0.0))?,
            kd: self.non_negative(&field("kd"), raw.kd.unwrap_or(0.0))?,
            torque_limit: raw
                .torque_limit
                .map(|v| self.positive(&field("torque_limit"), v))
                .transpose()?,
            gravity_compensation: raw.gravity_compensation.unwrap_or(false),
        })
    }
}
