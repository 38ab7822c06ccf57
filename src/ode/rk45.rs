//! Dormand–Prince 5(4) with Shampine's 4th-order dense output, after Hairer's `dopri5.f`
//! (Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., §II.4 and §II.6).

use super::tableau::{DOPRI5_A, DOPRI5_B, DOPRI5_C, DOPRI5_E, DOPRI5_P};
use super::{
    Controller, Decision, Settings, SolverError, Stats, Stepper, System, advance, next_attempt,
    scaled_rms, start_adaptive,
};

/// Stages of one step; the 7th, f(t+h, y_new), is the next step's first.
const STAGES: usize = 6;

/// An adaptive DOPRI5 integration in progress.
pub struct Rk45 {
    settings: Settings,
    controller: Controller,
    n: usize,
    t: f64,
    t_previous: f64,
    t_end: f64,
    h: f64,
    h_last: f64,
    y: Vec<f64>,
    y_previous: Vec<f64>,
    y_new: Vec<f64>,
    y_stage: Vec<f64>,
    error: Vec<f64>,
    /// Stage derivatives, `STAGES + 1` rows of `n`; row 0 is f(t, y), row 6 f(t+h, y_new).
    k: Vec<f64>,
    nonfinite: bool,
    stats: Stats,
}

impl Rk45 {
    pub fn new<S: System + ?Sized>(
        system: &S,
        settings: &Settings,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Self {
        let n = y0.len();
        let (k, h, stats) = start_adaptive(system, settings, (t0, y0, t_end), STAGES + 1, 5);
        Self {
            settings: settings.clone(),
            controller: Controller::dopri5(),
            n,
            t: t0,
            t_previous: t0,
            t_end,
            h,
            h_last: 0.0,
            y: y0.to_vec(),
            y_previous: y0.to_vec(),
            y_new: vec![0.0; n],
            y_stage: vec![0.0; n],
            error: vec![0.0; n],
            k,
            nonfinite: false,
            stats,
        }
    }
}

impl<S: System + ?Sized> Stepper<S> for Rk45 {
    fn t(&self) -> f64 {
        self.t
    }

    fn state(&self) -> &[f64] {
        &self.y
    }

    fn step(&mut self, system: &S) -> Result<(), SolverError> {
        let n = self.n;
        if self.t >= self.t_end {
            return Ok(());
        }
        if self.stats.steps_accepted > 0 {
            self.k.copy_within(STAGES * n..(STAGES + 1) * n, 0);
        }
        loop {
            let h = next_attempt(
                &self.settings,
                &self.stats,
                self.t,
                self.h,
                self.t_end,
                self.nonfinite,
            )?;
            for s in 1..STAGES {
                for i in 0..n {
                    let mut sum = 0.0;
                    for j in 0..s {
                        sum += DOPRI5_A[s][j] * self.k[j * n + i];
                    }
                    self.y_stage[i] = self.y[i] + h * sum;
                }
                let (_, rest) = self.k.split_at_mut(s * n);
                system.rhs(self.t + DOPRI5_C[s] * h, &self.y_stage, &mut rest[..n]);
            }
            for i in 0..n {
                let mut sum = 0.0;
                for (j, b) in DOPRI5_B.iter().enumerate() {
                    sum += b * self.k[j * n + i];
                }
                self.y_new[i] = self.y[i] + h * sum;
            }
            let (_, rest) = self.k.split_at_mut(STAGES * n);
            system.rhs(self.t + h, &self.y_new, &mut rest[..n]);
            self.stats.rhs_evaluations += STAGES as u64;
            for i in 0..n {
                let mut sum = 0.0;
                for (j, e) in DOPRI5_E.iter().enumerate() {
                    sum += e * self.k[j * n + i];
                }
                self.error[i] = h * sum;
            }
            let mut error = scaled_rms(&self.error, &self.y, &self.y_new, &self.settings);
            self.nonfinite = !error.is_finite() || self.y_new.iter().any(|v| !v.is_finite());
            if self.nonfinite {
                error = f64::INFINITY;
            }
            match self.controller.decide(error, h) {
                Decision::Accept { next } => {
                    self.stats.steps_accepted += 1;
                    std::mem::swap(&mut self.y_previous, &mut self.y);
                    std::mem::swap(&mut self.y, &mut self.y_new);
                    self.t_previous = self.t;
                    self.t = advance(self.t, h, self.t_end);
                    self.h_last = h;
                    self.h = next;
                    return Ok(());
                }
                Decision::Reject { retry } => {
                    self.stats.steps_rejected += 1;
                    self.h = retry;
                }
            }
        }
    }

    fn interpolate(&mut self, _system: &S, t: f64, out: &mut [f64]) {
        if t == self.t || self.stats.steps_accepted == 0 {
            out.copy_from_slice(&self.y);
            return;
        }
        let n = self.n;
        let h = self.h_last;
        let x = (t - self.t_previous) / h;
        let powers = [x, x * x, x * x * x, x * x * x * x];
        for i in 0..n {
            let mut sum = 0.0;
            for (j, row) in DOPRI5_P.iter().enumerate() {
                let weight: f64 = row.iter().zip(&powers).map(|(p, x)| p * x).sum();
                sum += weight * self.k[j * n + i];
            }
            out[i] = self.y_previous[i] + h * sum;
        }
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
