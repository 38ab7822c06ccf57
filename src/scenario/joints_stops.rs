//! A joint's stops in a scenario file: `limits = [lo, hi]` on the joint coordinate (rad,
//! or constant formulas with `deg`), `restitution` and `capture_speed` (rigid model only).

use super::ScenarioError;
use super::constant::Constant;
use super::fields::Checker;
use super::joints::PaperRuns;
use super::warning::Quantity;
use crate::model::{DEFAULT_CAPTURE_SPEED, DEFAULT_RESTITUTION, JointStop};

/// The stop fields of a `[[joints]]` table.
pub(super) struct RawStop {
    pub limits: Option<[Constant; 2]>,
    pub restitution: Option<f64>,
    pub capture_speed: Option<f64>,
}

impl RawStop {
    /// The stop fields of `joint`.
    pub fn of(joint: &super::raw::RawJoint) -> Self {
        Self {
            limits: joint.limits.clone(),
            restitution: joint.restitution,
            capture_speed: joint.capture_speed,
        }
    }
}

impl<E: Fn(String, String) -> ScenarioError> Checker<'_, E> {
    /// Joint `index`'s stops, which its start `start` (the joint coordinate qᵢ, rad) must
    /// lie between; `None` without `limits`.
    pub(super) fn stop(
        &self,
        index: usize,
        raw: RawStop,
        start: f64,
        paper: PaperRuns,
    ) -> Result<Option<JointStop>, ScenarioError> {
        let field = |name: &str| format!("joints[{index}].{name}");
        let given = [
            ("limits", raw.limits.is_some()),
            ("restitution", raw.restitution.is_some()),
            ("capture_speed", raw.capture_speed.is_some()),
        ];
        let Some((name, _)) = given.iter().find(|(_, set)| *set) else {
            return Ok(None);
        };
        let remedy = match paper {
            PaperRuns::None => None,
            PaperRuns::Own => Some("set model = \"rigid\""),
            PaperRuns::Variant => {
                Some("use model = \"rigid\" and leave \"paper\" out of compare and variants")
            }
        };
        if let Some(remedy) = remedy {
            return self.fail(
                field(name),
                format!("the paper model has no joint stops; {remedy}"),
            );
        }
        let Some([lower, upper]) = raw.limits else {
            return self.fail(
                field(name),
                "describes the joint's stops; give limits = [lo, hi] (rad) beside it",
            );
        };
        let limits = field("limits");
        for end in [&lower, &upper] {
            self.notes.constant(&limits, Quantity::Angle, Some(end));
        }
        let lower = self.finite(&limits, self.constant(&limits, Some(&lower))?)?;
        let upper = self.finite(&limits, self.constant(&limits, Some(&upper))?)?;
        if lower >= upper {
            return self.fail(
                limits,
                format!("the lower stop must be below the upper one (got [{lower}, {upper}])"),
            );
        }
        if !(lower..=upper).contains(&start) {
            let coordinate = if index == 0 {
                "θ1".to_string()
            } else {
                format!("θ{} − θ{}", index + 1, index)
            };
            return self.fail(
                field("angle"),
                format!(
                    "starts the joint at {start} rad ({coordinate}), outside its limits [{lower}, {upper}]"
                ),
            );
        }
        let restitution = self.finite(
            &field("restitution"),
            raw.restitution.unwrap_or(DEFAULT_RESTITUTION),
        )?;
        if !(0.0..=1.0).contains(&restitution) {
            return self.fail(
                field("restitution"),
                format!(
                    "must be from 0 (a stop that holds) to 1 (a perfect bounce), got {restitution}"
                ),
            );
        }
        let capture_speed = self.positive(
            &field("capture_speed"),
            raw.capture_speed.unwrap_or(DEFAULT_CAPTURE_SPEED),
        )?;
        Ok(Some(JointStop {
            lower,
            upper,
            restitution,
            capture_speed,
        }))
    }
}
