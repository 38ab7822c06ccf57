//! A scenario file as serde reads it: `Raw*` structs, unknown fields refused, nothing
//! checked yet (`check.rs` does that).

use serde::Deserialize;

use super::ModelKind;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    pub(super) title: Option<String>,
    #[serde(default)]
    pub(super) model: ModelKind,
    pub(super) gravity: Option<f64>,
    pub(super) duration: f64,
    pub(super) fps: Option<f64>,
    pub(super) solver: Option<RawSolver>,
    pub(super) joints: Vec<RawJoint>,
    pub(super) outputs: Option<Vec<super::outputs::RawOutput>>,
    pub(super) compare: Option<Vec<ModelKind>>,
    pub(super) variants: Option<Vec<RawVariant>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawVariant {
    pub(super) label: Option<String>,
    pub(super) model: Option<ModelKind>,
    pub(super) angle_offset: Option<super::constant::Constant>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
pub(super) enum RawMethod {
    #[default]
    Dop853,
    Rk45,
    Rk4,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSolver {
    #[serde(default)]
    pub(super) method: RawMethod,
    pub(super) rtol: Option<f64>,
    pub(super) atol: Option<f64>,
    pub(super) max_step: Option<f64>,
    pub(super) first_step: Option<f64>,
    pub(super) dt: Option<f64>,
    pub(super) max_steps: Option<i64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawJoint {
    pub(super) length: f64,
    pub(super) mass: f64,
    pub(super) link_mass: Option<f64>,
    pub(super) com: Option<f64>,
    pub(super) inertia: Option<f64>,
    pub(super) friction: Option<f64>,
    pub(super) damping: Option<f64>,
    pub(super) torque: Option<toml::Value>,
    pub(super) angle: Option<super::constant::Constant>,
    pub(super) velocity: Option<super::constant::Constant>,
    #[serde(default, deserialize_with = "super::lists::exactly")]
    pub(super) limits: Option<[super::constant::Constant; 2]>,
    pub(super) restitution: Option<f64>,
    pub(super) capture_speed: Option<f64>,
    pub(super) coulomb: Option<f64>,
    pub(super) breakaway: Option<f64>,
    pub(super) stribeck_velocity: Option<f64>,
    pub(super) drag: Option<f64>,
    pub(super) stick_velocity: Option<f64>,
    pub(super) motor: Option<super::joints::RawMotor>,
    pub(super) controller: Option<super::joints::RawController>,
}

impl RawJoint {
    /// Its link fields.
    pub(super) fn link(&self) -> super::joints::RawLink {
        super::joints::RawLink {
            length: self.length,
            mass: self.mass,
            link_mass: self.link_mass,
            com: self.com,
            inertia: self.inertia,
        }
    }
}
