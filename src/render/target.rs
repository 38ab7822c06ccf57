//! The pose a scenario's controllers aim at (`show_target`): each controlled joint at its
//! target r(t, state), the others where they are, as base and mass positions. A controller
//! targets its joint coordinate, which is the absolute angle in the paper model and the
//! angle relative to the link before in the rigid model, so the pose follows the same rule.

use crate::drive::Coordinates;
use crate::expr::Expression;
use crate::scenario::Scenario;

use super::run::arm_points;

/// What the target pose needs of a scenario, read once.
#[derive(Clone)]
pub(crate) struct TargetPose {
    coordinates: Coordinates,
    /// Each joint's controller target, rad (`None`: no controller).
    targets: Vec<Option<Expression>>,
}

impl TargetPose {
    pub fn new(scenario: &Scenario) -> Self {
        Self {
            coordinates: scenario.build_model().coordinates(),
            targets: scenario
                .joints
                .iter()
                .map(|j| j.drive.controller.as_ref().map(|c| c.target.clone()))
                .collect(),
        }
    }

    /// Base and masses, m, of the arm of `scenario` in the pose aimed at, at `t` (s) in
    /// state `state` = [θ₁, θ₁', …] (the arm's part; target formulas may read it); none
    /// where a target is not a number.
    pub fn points(&self, scenario: &Scenario, t: f64, state: &[f64]) -> Vec<(f64, f64)> {
        let n = self.targets.len();
        let mut context = Vec::with_capacity(1 + 2 * n);
        context.push(t);
        context.extend_from_slice(&state[..2 * n]);
        let mut absolute = vec![0.0; 2 * n];
        let mut before = 0.0;
        for (i, target) in self.targets.iter().enumerate() {
            let q = match target {
                Some(target) => target.eval(&context),
                None => self.coordinates.angle(state, i),
            };
            let theta = match self.coordinates {
                Coordinates::Absolute => q,
                Coordinates::Relative => before + q,
            };
            absolute[2 * i] = theta;
            before = theta;
        }
        let points = arm_points(&scenario.arm, &absolute);
        // A target formula undefined here (√ of a negative …) draws no target pose.
        if points.iter().all(|(x, y)| x.is_finite() && y.is_finite()) {
            points
        } else {
            Vec::new()
        }
    }
}
