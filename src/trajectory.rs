//! Sampling a run at given times by dense output: "step while t < t_k, interpolate at t_k".
//! Nothing is stored, so memory does not depend on how many samples are taken.

use std::path::PathBuf;

use crate::deadline::Cancel;
use crate::ode::{self, Settings, SolverError, Stats, Stepper, System};

/// Integration of a scenario file failed part way: what every run of it (a simulation, a
/// phase portrait, a basin map, a sweep) returns when the solver gives up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: integration failed: {reason}", crate::message::one_line(&file.display().to_string()))]
pub struct RunError {
    pub file: PathBuf,
    pub reason: SolverError,
}

/// Frame k of a run is the state at exactly t_k = k / fps, k = 0 … round(duration·fps).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameClock {
    /// Frames per simulated second.
    pub fps: f64,
    /// The number of frames, round(duration·fps) + 1.
    pub count: u64,
}

impl FrameClock {
    pub fn new(duration: f64, fps: f64) -> Self {
        Self {
            fps,
            count: (duration * fps).round() as u64 + 1,
        }
    }

    /// t_k, s, computed afresh from k so that no rounding accumulates.
    pub fn time(&self, k: u64) -> f64 {
        k as f64 / self.fps
    }

    /// The time of the last frame, where the run ends, s.
    pub fn end(&self) -> f64 {
        self.time(self.count - 1)
    }
}

/// A run that hands out its state at non-decreasing times.
pub struct Trajectory<'s, S: System + ?Sized> {
    system: &'s S,
    stepper: Box<dyn Stepper<S> + 's>,
    t_start: f64,
    t_end: f64,
    last_sample: f64,
    buffer: Vec<f64>,
    cancel: Cancel,
    /// Steps between readings of the clock: every step for large systems, whose steps are
    /// slow, else every [`CLOCK_EVERY`].
    clock_every: u32,
}

/// Steps of a small system between readings of the clock (a reading costs about as much as
/// a tenth of a one-joint step).
pub const CLOCK_EVERY: u32 = 16;

impl<'s, S: System + ?Sized> Trajectory<'s, S> {
    /// Starts `system` from `y0` at `t_start`; samples may be asked for up to `t_end`. A
    /// sample stops with `Err(TimedOut)` between steps once `cancel` says so.
    pub fn new(
        system: &'s S,
        settings: &Settings,
        cancel: Cancel,
        t_start: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Self {
        Self {
            system,
            stepper: ode::stepper(system, settings, t_start, y0, t_end),
            t_start,
            t_end,
            last_sample: t_start,
            buffer: vec![0.0; y0.len()],
            cancel,
            clock_every: if y0.len() > 16 { 1 } else { CLOCK_EVERY },
        }
    }

    /// The state at `t`. Times must not decrease from one call to the next and must lie in
    /// `[t_start, t_end]`; others are clamped into that range.
    pub fn state_at(&mut self, t: f64) -> Result<&[f64], SolverError> {
        let t = t.clamp(self.last_sample.max(self.t_start), self.t_end);
        let mut steps = 0u32;
        while self.stepper.t() < t {
            self.stepper.step(self.system)?;
            steps = steps.wrapping_add(1);
            // The clock is read on the first step of each sample and every `clock_every`.
            if steps % self.clock_every == 1 || self.clock_every == 1 {
                let t = self.stepper.t();
                self.cancel
                    .check()
                    .map_err(|_| SolverError::TimedOut { t })?;
            }
        }
        self.stepper.interpolate(self.system, t, &mut self.buffer);
        self.last_sample = t;
        Ok(&self.buffer)
    }

    /// Work done so far.
    pub fn stats(&self) -> Stats {
        self.stepper.stats()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_times_are_exactly_k_over_fps() {
        let clock = FrameClock::new(20.0, 30.0);
        assert_eq!(clock.count, 601);
        assert_eq!(clock.end(), 20.0);
        for k in 0..clock.count {
            assert_eq!(clock.time(k), k as f64 / 30.0);
        }
        // Accumulating 1/30 drifts; the clock does not.
        let drifted = (0..600).fold(0.0, |t, _| t + 1.0 / 30.0);
        assert_ne!(drifted, 20.0);
        assert_eq!(FrameClock::new(1.0, 29.97).count, 31);
    }

    struct Uniform;
    impl System for Uniform {
        fn dimension(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, _y: &[f64], dy: &mut [f64]) {
            dy[0] = 1.0;
        }
    }

    #[test]
    fn a_passed_deadline_stops_the_run() {
        let settings = Settings {
            first_step: Some(1e-3),
            max_step: 1e-3,
            ..Settings::default()
        };
        let mut trajectory = Trajectory::new(
            &Uniform,
            &settings,
            Cancel::after(std::time::Duration::ZERO),
            0.0,
            &[0.0],
            10.0,
        );
        assert!(matches!(trajectory.state_at(5.0), Err(SolverError::TimedOut { t }) if t < 1.0));
    }

    #[test]
    fn samples_between_and_on_steps() {
        let settings = Settings::default();
        let mut trajectory =
            Trajectory::new(&Uniform, &settings, Cancel::never(), 0.0, &[2.0], 3.0);
        for t in [0.0, 0.001, 0.5, 0.5, 1.75, 3.0] {
            let y = trajectory.state_at(t).unwrap()[0];
            assert!((y - (2.0 + t)).abs() < 1e-12, "y({t}) = {y}");
        }
    }
}
