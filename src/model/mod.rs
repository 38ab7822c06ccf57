//! Equations of motion of a planar chain of point masses on massless rods.
//!
//! The state of an n-joint arm is y = [θ₁, θ₁', θ₂, θ₂', …, θₙ, θₙ'] with absolute angles
//! (from the +x axis, counter-clockwise, rad) and angular velocities (rad/s), followed by any
//! state of the joints' drives ([`crate::drive`]). A model is an
//! [`ode::System`](crate::ode::System) over that state plus the [`Arm`] it moves. The
//! geometry ([`crate::arm`]) sits below both the models and the drives.

mod paper;
mod rigid;
mod stops;

pub use crate::arm::trig;
pub use crate::arm::{Arm, Energy, Link};
pub use paper::PaperModel;
pub use rigid::RigidModel;
pub use stops::{DEFAULT_CAPTURE_SPEED, DEFAULT_RESTITUTION, JointStop, Side, impact};
pub use trig::sin_cos;

use crate::drive::{Drive, Dynamics, Signals};
use crate::ode::System;

/// Arms with at least this many links compute their sines and cosines in SIMD-friendly
/// blocks ([`trig::sin_cos_block`]); shorter ones one by one (measured: the block's set-up
/// costs more than it saves below 8).
const BLOCKED_TRIG_FROM: usize = 8;

/// An arm's equations of motion: its [`Dynamics`] (the links and gravity it moves, through
/// `arm()`) driven by its joints' [`Drive`].
pub trait ArmModel: System + Dynamics + Send + Sync {
    /// The name used in scenario files and summaries.
    fn name(&self) -> &'static str;
    /// What turns the joints.
    fn drive(&self) -> &Drive;
    /// What each joint's drive does in state `y` at `t` (s).
    fn signals(&self, t: f64, y: &[f64]) -> Vec<Signals> {
        self.drive().signals(self, t, y)
    }
}
