//! The classical 4th-order Runge–Kutta method with a fixed step, and cubic Hermite dense
//! output between steps (4th-order accurate locally, like the method).

use super::{Settings, SolverError, Stats, Stepper, System};

/// A fixed-step RK4 integration in progress.
pub struct Rk4 {
    dt: f64,
    max_steps: u64,
    n: usize,
    t0: f64,
    t: f64,
    t_previous: f64,
    t_end: f64,
    y: Vec<f64>,
    y_previous: Vec<f64>,
    /// f(t, y) at the current state (the next step's k1).
    f: Vec<f64>,
    f_previous: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    y_stage: Vec<f64>,
    stats: Stats,
}

impl Rk4 {
    pub fn new<S: System + ?Sized>(
        system: &S,
        settings: &Settings,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Self {
        let n = y0.len();
        let mut f = vec![0.0; n];
        system.rhs(t0, y0, &mut f);
        Self {
            dt: settings.dt,
            max_steps: settings.max_steps,
            n,
            t0,
            t: t0,
            t_previous: t0,
            t_end,
            y: y0.to_vec(),
            y_previous: y0.to_vec(),
            f,
            f_previous: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            y_stage: vec![0.0; n],
            stats: Stats {
                rhs_evaluations: 1,
                ..Stats::default()
            },
        }
    }
}

/// Scratch of [`step`]: four stages and a stage state, reused from step to step.
#[derive(Debug, Clone, Default)]
pub struct Stages {
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
}

/// One classical RK4 step of length `h` from (`t`, `y`) in place, for `rhs(t, y, dy)`: the
/// same tableau as [`Rk4`], without its dense output or allocation (an environment's control
/// step runs several of these with the input held).
pub fn step(
    mut rhs: impl FnMut(f64, &[f64], &mut [f64]),
    t: f64,
    h: f64,
    y: &mut [f64],
    stages: &mut Stages,
) {
    let n = y.len();
    for k in &mut stages.k {
        k.resize(n, 0.0);
    }
    stages.stage.resize(n, 0.0);
    let Stages {
        k: [k1, k2, k3, k4],
        stage,
    } = stages;
    rhs(t, y, k1);
    for i in 0..n {
        stage[i] = y[i] + 0.5 * h * k1[i];
    }
    rhs(t + 0.5 * h, stage, k2);
    for i in 0..n {
        stage[i] = y[i] + 0.5 * h * k2[i];
    }
    rhs(t + 0.5 * h, stage, k3);
    for i in 0..n {
        stage[i] = y[i] + h * k3[i];
    }
    rhs(t + h, stage, k4);
    for i in 0..n {
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

impl<S: System + ?Sized> Stepper<S> for Rk4 {
    fn t(&self) -> f64 {
        self.t
    }

    fn state(&self) -> &[f64] {
        &self.y
    }

    fn step(&mut self, system: &S) -> Result<(), SolverError> {
        if self.t >= self.t_end {
            return Ok(());
        }
        if self.stats.steps_accepted >= self.max_steps {
            return Err(SolverError::TooManySteps {
                t: self.t,
                max_steps: self.max_steps,
            });
        }
        // Step i ends at t0 + (i+1)·dt, computed afresh so that no rounding accumulates.
        let mut t_next = self.t0 + (self.stats.steps_accepted + 1) as f64 * self.dt;
        if t_next + 1e-9 * self.dt >= self.t_end {
            t_next = self.t_end;
        }
        let h = t_next - self.t;
        let n = self.n;
        for i in 0..n {
            self.y_stage[i] = self.y[i] + 0.5 * h * self.f[i];
        }
        system.rhs(self.t + 0.5 * h, &self.y_stage, &mut self.k2);
        for i in 0..n {
            self.y_stage[i] = self.y[i] + 0.5 * h * self.k2[i];
        }
        system.rhs(self.t + 0.5 * h, &self.y_stage, &mut self.k3);
        for i in 0..n {
            self.y_stage[i] = self.y[i] + h * self.k3[i];
        }
        system.rhs(t_next, &self.y_stage, &mut self.k4);
        std::mem::swap(&mut self.y_previous, &mut self.y);
        for i in 0..n {
            self.y[i] = self.y_previous[i]
                + h / 6.0 * (self.f[i] + 2.0 * self.k2[i] + 2.0 * self.k3[i] + self.k4[i]);
        }
        if self.y.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NonFinite { t: self.t });
        }
        std::mem::swap(&mut self.f_previous, &mut self.f);
        system.rhs(t_next, &self.y, &mut self.f);
        self.stats.rhs_evaluations += 4;
        self.stats.steps_accepted += 1;
        self.t_previous = self.t;
        self.t = t_next;
        Ok(())
    }

    fn interpolate(&mut self, _system: &S, t: f64, out: &mut [f64]) {
        if t == self.t || self.stats.steps_accepted == 0 {
            out.copy_from_slice(&self.y);
            return;
        }
        let h = self.t - self.t_previous;
        let x = (t - self.t_previous) / h;
        let (x2, x3) = (x * x, x * x * x);
        let h00 = 2.0 * x3 - 3.0 * x2 + 1.0;
        let h10 = x3 - 2.0 * x2 + x;
        let h01 = -2.0 * x3 + 3.0 * x2;
        let h11 = x3 - x2;
        for i in 0..self.n {
            out[i] = h00 * self.y_previous[i]
                + h10 * h * self.f_previous[i]
                + h01 * self.y[i]
                + h11 * h * self.f[i];
        }
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
