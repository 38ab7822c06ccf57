//! Dormand–Prince 8(5,3) with its 7th-order dense output, after Hairer's `dop853.f`
//! (Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., §II.5 and §II.6).

use super::tableau::{DOP853_A, DOP853_B, DOP853_C, DOP853_D, DOP853_E3, DOP853_E5};
use super::{
    Controller, Decision, Settings, SolverError, Stats, Stepper, System, advance, next_attempt,
    start_adaptive,
};

/// Stages of one step (the 13th, f(t+h, y_new), is the next step's first).
const STAGES: usize = 12;
/// Stages including f(t+h) and the three extra dense-output stages.
const EXTENDED_STAGES: usize = 16;
/// Terms of the dense-output polynomial.
const DENSE_TERMS: usize = 7;

/// An adaptive DOP853 integration in progress.
pub struct Dop853 {
    settings: Settings,
    controller: Controller,
    n: usize,
    t: f64,
    t_previous: f64,
    t_end: f64,
    /// The step to try next, s.
    h: f64,
    /// The size of the last accepted step, s.
    h_last: f64,
    y: Vec<f64>,
    y_previous: Vec<f64>,
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    /// Stage derivatives, `EXTENDED_STAGES` rows of `n`; row 0 is f(t, y).
    k: Vec<f64>,
    /// Coefficients of the dense-output polynomial of the last step, `DENSE_TERMS` rows of `n`.
    dense: Vec<f64>,
    dense_ready: bool,
    /// The last attempted step failed on a non-finite value.
    nonfinite: bool,
    stats: Stats,
}

impl Dop853 {
    pub fn new<S: System + ?Sized>(
        system: &S,
        settings: &Settings,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Self {
        let n = y0.len();
        let (k, h, stats) = start_adaptive(system, settings, (t0, y0, t_end), EXTENDED_STAGES, 8);
        Self {
            settings: settings.clone(),
            controller: Controller::dop853(),
            n,
            t: t0,
            t_previous: t0,
            t_end,
            h,
            h_last: 0.0,
            y: y0.to_vec(),
            y_previous: y0.to_vec(),
            y_stage: vec![0.0; n],
            y_new: vec![0.0; n],
            k,
            dense: vec![0.0; DENSE_TERMS * n],
            dense_ready: false,
            nonfinite: !k_is_finite(y0),
            stats,
        }
    }

    /// y_stage = base + h Σ_{j<s} A[s][j] k_j.
    fn combine_stage(&mut self, base_is_previous: bool, s: usize, h: f64) {
        let n = self.n;
        let base = if base_is_previous {
            &self.y_previous
        } else {
            &self.y
        };
        let row = &DOP853_A[s];
        for i in 0..n {
            let mut sum = 0.0;
            for (j, a) in row.iter().enumerate().take(s) {
                sum += a * self.k[j * n + i];
            }
            self.y_stage[i] = base[i] + h * sum;
        }
    }

    /// The three extra stages and the polynomial coefficients of the last step (contd8).
    fn prepare_dense<S: System + ?Sized>(&mut self, system: &S) {
        let n = self.n;
        let h = self.h_last;
        for s in (STAGES + 1)..EXTENDED_STAGES {
            self.combine_stage(true, s, h);
            let (_, rest) = self.k.split_at_mut(s * n);
            system.rhs(
                self.t_previous + DOP853_C[s] * h,
                &self.y_stage,
                &mut rest[..n],
            );
            self.stats.rhs_evaluations += 1;
        }
        for i in 0..n {
            let delta = self.y[i] - self.y_previous[i];
            let f_old = self.k[i];
            let f_new = self.k[STAGES * n + i];
            self.dense[i] = delta;
            self.dense[n + i] = h * f_old - delta;
            self.dense[2 * n + i] = 2.0 * delta - h * (f_new + f_old);
            for (r, row) in DOP853_D.iter().enumerate() {
                let mut sum = 0.0;
                for (j, d) in row.iter().enumerate() {
                    sum += d * self.k[j * n + i];
                }
                self.dense[(3 + r) * n + i] = h * sum;
            }
        }
        self.dense_ready = true;
    }

    /// Hairer's DOP853 error norm, mixing the 5th- and 3rd-order estimates.
    fn error_norm(&self, y_new: &[f64], h: f64) -> f64 {
        let n = self.n;
        let (mut err5, mut err3) = (0.0, 0.0);
        for i in 0..n {
            let (mut e5, mut e3) = (0.0, 0.0);
            for j in 0..STAGES {
                let kj = self.k[j * n + i];
                e5 += DOP853_E5[j] * kj;
                e3 += DOP853_E3[j] * kj;
            }
            let scale =
                self.settings.atol + self.settings.rtol * self.y[i].abs().max(y_new[i].abs());
            err5 += (e5 / scale).powi(2);
            err3 += (e3 / scale).powi(2);
        }
        let mut denominator = err5 + 0.01 * err3;
        if denominator <= 0.0 {
            denominator = 1.0;
        }
        h.abs() * err5 * (1.0 / (n as f64 * denominator)).sqrt()
    }
}

fn k_is_finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

impl<S: System + ?Sized> Stepper<S> for Dop853 {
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
            // FSAL: f(t+h, y_new) of the last step is this step's first stage.
            self.k.copy_within(STAGES * n..(STAGES + 1) * n, 0);
        }
        let mut y_new = std::mem::take(&mut self.y_new);
        loop {
            let h = match next_attempt(
                &self.settings,
                &self.stats,
                self.t,
                self.h,
                self.t_end,
                self.nonfinite,
            ) {
                Ok(h) => h,
                Err(error) => {
                    self.y_new = y_new;
                    return Err(error);
                }
            };
            for s in 1..STAGES {
                self.combine_stage(false, s, h);
                let (_, rest) = self.k.split_at_mut(s * n);
                system.rhs(self.t + DOP853_C[s] * h, &self.y_stage, &mut rest[..n]);
            }
            self.stats.rhs_evaluations += (STAGES - 1) as u64;
            for (i, value) in y_new.iter_mut().enumerate() {
                let mut sum = 0.0;
                for (j, b) in DOP853_B.iter().enumerate() {
                    sum += b * self.k[j * n + i];
                }
                *value = self.y[i] + h * sum;
            }
            let mut error = self.error_norm(&y_new, h);
            self.nonfinite = !error.is_finite() || !k_is_finite(&y_new);
            if self.nonfinite {
                error = f64::INFINITY;
            }
            match self.controller.decide(error, h) {
                Decision::Accept { next } => {
                    let (_, rest) = self.k.split_at_mut(STAGES * n);
                    system.rhs(self.t + h, &y_new, &mut rest[..n]);
                    self.stats.rhs_evaluations += 1;
                    self.stats.steps_accepted += 1;
                    std::mem::swap(&mut self.y_previous, &mut self.y);
                    std::mem::swap(&mut self.y, &mut y_new);
                    self.y_new = y_new;
                    self.t_previous = self.t;
                    self.t = advance(self.t, h, self.t_end);
                    self.h_last = h;
                    self.h = next;
                    self.dense_ready = false;
                    return Ok(());
                }
                Decision::Reject { retry } => {
                    self.stats.steps_rejected += 1;
                    self.h = retry;
                }
            }
        }
    }

    fn interpolate(&mut self, system: &S, t: f64, out: &mut [f64]) {
        if t == self.t || self.stats.steps_accepted == 0 {
            out.copy_from_slice(&self.y);
            return;
        }
        if !self.dense_ready {
            self.prepare_dense(system);
        }
        let n = self.n;
        let x = (t - self.t_previous) / self.h_last;
        for i in 0..n {
            let mut value = 0.0;
            for term in (0..DENSE_TERMS).rev() {
                value += self.dense[term * n + i];
                // Terms alternate factors x and (1 − x), highest first.
                value *= if (DENSE_TERMS - 1 - term).is_multiple_of(2) {
                    x
                } else {
                    1.0 - x
                };
            }
            out[i] = self.y_previous[i] + value;
        }
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
