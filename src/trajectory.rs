//! Sampling a run at given times by dense output: "step while t < t_k, interpolate at t_k".
//! Nothing is stored, so memory does not depend on how many samples are taken.

use std::path::PathBuf;

use crate::deadline::Cancel;
use crate::ode::{self, Events, Impact, Settings, SolverError, Stats, Stepper, System};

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

/// A run that hands out its state at non-decreasing times. A system with [`Events`] (joint
/// stops) has each event located in the dense output of the step that crossed it, handled,
/// and the integration restarted there.
pub struct Trajectory<'s, S: System + ?Sized> {
    system: Moded<'s, S>,
    stepper: Box<dyn Stepper<Moded<'s, S>> + 's>,
    settings: Settings,
    t_start: f64,
    t_end: f64,
    last_sample: f64,
    buffer: Vec<f64>,
    cancel: Cancel,
    /// Steps between readings of the clock: every step for large systems, whose steps are
    /// slow, else every [`CLOCK_EVERY`].
    clock_every: u32,
    /// Work of the steppers before the last restart.
    earlier: Stats,
    /// The guards at the end of the last step (with events).
    guards: Vec<f64>,
    guards_new: Vec<f64>,
    /// Their rates there, where known ([`Events::guard_rates`]).
    rates: Vec<f64>,
    /// The first event inside the last step, (time, event), not handled yet.
    pending: Option<(f64, usize)>,
    impacts: Vec<u64>,
    log: Vec<Impact>,
}

/// Steps of a small system between readings of the clock (a reading costs about as much as
/// a tenth of a one-joint step).
pub const CLOCK_EVERY: u32 = 16;

/// Events are located to within this, s.
pub(crate) const EVENT_TOLERANCE: f64 = 1e-12;

/// The impacts a trajectory keeps the record of ([`Trajectory::impacts`]); it counts all.
pub const IMPACT_LOG: usize = 10_000;

/// The system in its current mode: its own right-hand side while no constraint is engaged.
struct Moded<'s, S: System + ?Sized> {
    system: &'s S,
    events: Option<&'s dyn Events>,
    engaged: Vec<bool>,
    any_engaged: bool,
}

impl<S: System + ?Sized> System for Moded<'_, S> {
    fn dimension(&self) -> usize {
        self.system.dimension()
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        match self.events {
            Some(events) if self.any_engaged => events.rhs_engaged(t, y, &self.engaged, dy),
            _ => self.system.rhs(t, y, dy),
        }
    }
}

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
        let events = system.events();
        let count = events.map_or(0, |e| e.count());
        let moded = Moded {
            system,
            events,
            engaged: vec![false; count],
            any_engaged: false,
        };
        let mut trajectory = Self {
            stepper: ode::stepper(&moded, settings, t_start, y0, t_end),
            system: moded,
            settings: settings.clone(),
            t_start,
            t_end,
            last_sample: t_start,
            buffer: vec![0.0; y0.len()],
            cancel,
            clock_every: if y0.len() > 16 { 1 } else { CLOCK_EVERY },
            earlier: Stats::default(),
            guards: vec![0.0; count],
            guards_new: vec![0.0; count],
            rates: vec![f64::NAN; count],
            pending: None,
            impacts: vec![0; count],
            log: Vec::new(),
        };
        if count > 0 {
            // A joint that starts on its stop: held, bounced or left as it goes.
            let mut y = y0.to_vec();
            if trajectory.settle(t_start, &mut y, true) {
                trajectory.restart(t_start, &y);
            }
        }
        trajectory
    }

    /// The state at `t`. Times must not decrease from one call to the next and must lie in
    /// `[t_start, t_end]`; others are clamped into that range.
    pub fn state_at(&mut self, t: f64) -> Result<&[f64], SolverError> {
        let t = t.clamp(self.last_sample.max(self.t_start), self.t_end);
        let mut steps = 0u32;
        loop {
            if let Some((event_time, event)) = self.pending {
                if t <= event_time {
                    break;
                }
                self.handle(event_time, event);
                continue;
            }
            if self.stepper.t() >= t {
                break;
            }
            let t_before = self.stepper.t();
            self.stepper.step(&self.system)?;
            if self.system.events.is_some() {
                self.find_event(t_before);
            }
            steps = steps.wrapping_add(1);
            // The clock is read on the first step of each sample and every `clock_every`.
            if steps % self.clock_every == 1 || self.clock_every == 1 {
                let t = self.stepper.t();
                self.cancel
                    .check()
                    .map_err(|_| SolverError::TimedOut { t })?;
            }
        }
        self.stepper.interpolate(&self.system, t, &mut self.buffer);
        self.last_sample = t;
        Ok(&self.buffer)
    }

    /// Work done so far.
    pub fn stats(&self) -> Stats {
        let now = self.stepper.stats();
        Stats {
            rhs_evaluations: self.earlier.rhs_evaluations + now.rhs_evaluations,
            steps_accepted: self.earlier.steps_accepted + now.steps_accepted,
            steps_rejected: self.earlier.steps_rejected + now.steps_rejected,
        }
    }

    /// Impacts so far, per event function (for joint stops, 2i the lower stop of joint i
    /// and 2i + 1 its upper one); empty for a system without events.
    pub fn impact_counts(&self) -> &[u64] {
        &self.impacts
    }

    /// The first [`IMPACT_LOG`] impacts, in order.
    pub fn impacts(&self) -> &[Impact] {
        &self.log
    }

    /// After a step from `t_before`: the first guard that crossed zero in it, located in
    /// the step's dense output, becomes the pending event. A guard is looked at between the
    /// step's ends and, where its rate changes sign, its extremum inside the step (a joint
    /// that leaves its stop and comes back within one step).
    fn find_event(&mut self, t_before: f64) {
        let Some(events) = self.system.events else {
            return;
        };
        let t_after = self.stepper.t();
        let engaged = self.system.engaged.clone();
        let count = self.guards.len();
        let end = self.stepper.state().to_vec();
        events.guards(t_after, &end, &engaged, &mut self.guards_new);
        let mut rates_after = vec![0.0; count];
        events.guard_rates(&end, &engaged, &mut rates_after);
        let mut first: Option<(f64, usize)> = None;
        let mut state = vec![0.0; self.buffer.len()];
        let mut values = vec![0.0; count];
        for k in 0..count {
            let mut points = vec![(t_before, self.guards[k])];
            let (rate_before, rate_after) = (self.rates[k], rates_after[k]);
            if rate_before * rate_after < 0.0 {
                // The extremum where the rate crosses zero, found like an event of ±rate.
                let sign = rate_before.signum();
                let (stepper, system) = (&mut self.stepper, &self.system);
                let rate = |time: f64| {
                    stepper.interpolate(system, time, &mut state);
                    events.guard_rates(&state, &engaged, &mut values);
                    sign * values[k]
                };
                let time = ode::locate(
                    rate,
                    (t_before, t_after),
                    (sign * rate_before, sign * rate_after),
                    EVENT_TOLERANCE,
                );
                self.stepper.interpolate(&self.system, time, &mut state);
                events.guards(time, &state, &engaged, &mut values);
                points.push((time, values[k]));
            }
            points.push((t_after, self.guards_new[k]));
            let crossing = points
                .windows(2)
                .find(|pair| pair[0].1 > 0.0 && pair[1].1 <= 0.0);
            let Some(&[(a, ga), (b, gb)]) = crossing else {
                continue;
            };
            let (stepper, system) = (&mut self.stepper, &self.system);
            let guard = |time: f64| {
                stepper.interpolate(system, time, &mut state);
                events.guards(time, &state, &engaged, &mut values);
                values[k]
            };
            let time = ode::locate(guard, (a, b), (ga, gb), EVENT_TOLERANCE);
            if first.is_none_or(|(t, _)| time < t) {
                first = Some((time, k));
            }
        }
        self.pending = first;
        std::mem::swap(&mut self.guards, &mut self.guards_new);
        self.rates = rates_after;
    }

    /// The pending event at `time`: the jump, whatever follows from it at once, and a new
    /// stepper from there.
    fn handle(&mut self, time: f64, event: usize) {
        self.pending = None;
        let mut y = vec![0.0; self.buffer.len()];
        self.stepper.interpolate(&self.system, time, &mut y);
        self.jump(event, time, &mut y);
        self.settle(time, &mut y, false);
        self.restart(time, &y);
    }

    fn jump(&mut self, event: usize, time: f64, y: &mut [f64]) {
        let Some(events) = self.system.events else {
            return;
        };
        if let Some(mut impact) = events.jump(event, time, y, &mut self.system.engaged) {
            impact.time = time;
            self.impacts[event] += 1;
            if self.log.len() < IMPACT_LOG {
                self.log.push(impact);
            }
        }
        self.system.any_engaged = self.system.engaged.iter().any(|&on| on);
    }

    /// Lets go of every engaged constraint whose guard is already negative at (t, y), and
    /// at the start (`initial`) also handles once each armed guard already at zero.
    /// Returns whether anything changed.
    fn settle(&mut self, t: f64, y: &mut [f64], initial: bool) -> bool {
        let Some(events) = self.system.events else {
            return false;
        };
        let mut tried = vec![false; self.guards.len()];
        let mut changed = false;
        for _ in 0..=2 * self.guards.len() {
            events.guards(t, y, &self.system.engaged, &mut self.guards);
            let engaged = &self.system.engaged;
            let due = (0..self.guards.len()).find(|&k| {
                if engaged[k] {
                    self.guards[k] < 0.0
                } else {
                    initial && !tried[k] && self.guards[k] <= 0.0
                }
            });
            let Some(k) = due else {
                break;
            };
            tried[k] = true;
            self.jump(k, t, y);
            changed = true;
        }
        events.guards(t, y, &self.system.engaged, &mut self.guards);
        events.guard_rates(y, &self.system.engaged, &mut self.rates);
        changed
    }

    /// A new stepper from (t, y), the earlier one's work kept in the stats.
    fn restart(&mut self, t: f64, y: &[f64]) {
        let done = self.stepper.stats();
        self.earlier.rhs_evaluations += done.rhs_evaluations;
        self.earlier.steps_accepted += done.steps_accepted;
        self.earlier.steps_rejected += done.steps_rejected;
        // A restart within rounding of the end has nothing left to integrate.
        let start = if self.t_end - t <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
            self.t_end
        } else {
            t
        };
        // One step budget for the whole run, however often it restarts.
        let mut settings = self.settings.clone();
        let used = self.earlier.steps_accepted + self.earlier.steps_rejected;
        settings.max_steps = settings.max_steps.saturating_sub(used).max(1);
        self.stepper = ode::stepper(&self.system, &settings, start, y, self.t_end);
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
