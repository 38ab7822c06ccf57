//! A whole scenario checked: raw values (`raw.rs`) turned into a [`Scenario`], the
//! joints by `joints.rs`, the outputs by `outputs/`, the solver and variants
//! here, on the field checks of `fields.rs`.

use crate::model::Arm;
use crate::ode::{Method, Settings};
use crate::trajectory::FrameClock;

use super::fields::Checker;
use super::raw::{RawMethod, RawScenario, RawSolver, RawVariant};
use super::warning::Quantity;
use super::{
    Joint, MAX_FRAMES, MAX_JOINTS, MAX_VARIANTS, ModelKind, Scenario, ScenarioError, Variant,
    joints, joints_stops, outputs,
};

impl<E: Fn(String, String) -> ScenarioError> Checker<'_, E> {
    /// The whole scenario: every field checked, the arm, joints, outputs and variants built.
    pub(super) fn scenario(&self, raw: RawScenario) -> Result<Scenario, ScenarioError> {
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
        let paper_runs = joints::PaperRuns::of(raw.model, &models);
        let mut initial = Vec::with_capacity(raw.joints.len());
        for (i, joint) in raw.joints.iter().enumerate() {
            let field = |name: &str| format!("joints[{i}].{name}");
            self.notes
                .constant(&field("angle"), Quantity::Angle, joint.angle.as_ref());
            self.notes
                .constant(&field("velocity"), Quantity::Rate, joint.velocity.as_ref());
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
            links.push(self.link(i, joint.link(), paper_runs)?);
            let start = initial[i].0 - if i > 0 { initial[i - 1].0 } else { 0.0 };
            let stop = self.stop(i, joints_stops::RawStop::of(&joint), start, paper_runs)?;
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
                stop,
            });
        }
        let solver = self.solver(raw.solver.unwrap_or_default(), duration)?;
        let context = outputs::Context {
            joints: joints.len(),
            fps,
            end_time: FrameClock::new(duration, fps).end(),
            initial: &initial,
            motors: joints.iter().any(|j| j.drive.motor.is_some()),
            controllers: joints.iter().any(|j| j.drive.controller.is_some()),
            formula_torques: joints
                .iter()
                .map(|j| j.drive.torque.as_constant().is_none())
                .collect(),
            links: &links,
            gravity,
            torques: joints
                .iter()
                .map(|j| j.drive.torque.as_constant())
                .collect(),
            duration,
            notes: &self.notes,
            stops: joints.iter().any(|j| j.stop.is_some()),
        };
        let outputs = outputs::check_outputs(raw.outputs, &context)
            .or_else(|(field, message)| self.fail(field, message))?;
        Ok(Scenario {
            path: self.path.to_path_buf(),
            // Filled in by `Scenario::parse`, which holds the text.
            text: String::new(),
            title: raw.title,
            model: raw.model,
            arm: Arm { links, gravity },
            joints,
            duration,
            fps,
            solver,
            outputs,
            variants,
            warnings: self.notes.warnings(self.path),
        })
    }

    /// `compare` (other models, the scenario's own skipped) then `[[variants]]`.
    pub(super) fn variants(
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
            let field = format!("variants[{i}].angle_offset");
            self.notes
                .constant(&field, Quantity::Angle, variant.angle_offset.as_ref());
            let angle_offset = self.constant(&field, variant.angle_offset.as_ref())?;
            let label = variant
                .label
                .unwrap_or_else(|| super::variant_label(model, kind, angle_offset, false));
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

    pub(super) fn solver(&self, raw: RawSolver, duration: f64) -> Result<Settings, ScenarioError> {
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
        })
    }
}
