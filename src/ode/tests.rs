//! The integrators against problems with known answers.

use super::*;
use nalgebra::{Matrix4, Vector4};

/// y' = y cos t, y(0) = 1: y = exp(sin t).
struct ExpSin;
impl System for ExpSin {
    fn dimension(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * t.cos();
    }
}

fn fixed(method: Method, h: f64) -> Settings {
    Settings {
        method,
        rtol: 1e30,
        atol: 1e30,
        max_step: h,
        first_step: Some(h),
        dt: h,
        ..Settings::default()
    }
}

fn run_to_end<S: System + ?Sized>(
    system: &S,
    settings: &Settings,
    y0: &[f64],
    t_end: f64,
) -> (Vec<f64>, Stats) {
    let mut stepper = stepper(system, settings, 0.0, y0, t_end);
    while stepper.t() < t_end {
        stepper.step(system).unwrap();
    }
    assert_eq!(
        stepper.t(),
        t_end,
        "the last step lands exactly on the stop time"
    );
    (stepper.state().to_vec(), stepper.stats())
}

/// Global error at t = 4 with step h.
fn end_error(method: Method, h: f64) -> f64 {
    let (y, stats) = run_to_end(&ExpSin, &fixed(method, h), &[1.0], 4.0);
    assert_eq!(stats.steps_rejected, 0);
    assert_eq!(stats.steps_accepted, (4.0 / h).round() as u64);
    (y[0] - 4f64.sin().exp()).abs()
}

/// Largest error of the dense output at the midpoints of every step, with step h.
fn dense_error(method: Method, h: f64) -> f64 {
    let settings = fixed(method, h);
    let mut stepper = stepper(&ExpSin, &settings, 0.0, &[1.0], 4.0);
    let mut worst: f64 = 0.0;
    let mut out = [0.0];
    while stepper.t() < 4.0 {
        let t0 = stepper.t();
        stepper.step(&ExpSin).unwrap();
        for fraction in [0.3, 0.5, 0.8] {
            let t = t0 + fraction * (stepper.t() - t0);
            stepper.interpolate(&ExpSin, t, &mut out);
            worst = worst.max((out[0] - t.sin().exp()).abs());
        }
    }
    worst
}

fn observed_order(errors: impl Fn(f64) -> f64, h: f64) -> f64 {
    (errors(h) / errors(h / 2.0)).log2()
}

#[test]
fn convergence_orders() {
    let dop853 = observed_order(|h| end_error(Method::Dop853, h), 0.4);
    assert!((7.6..8.6).contains(&dop853), "DOP853 order {dop853}");
    let rk45 = observed_order(|h| end_error(Method::Rk45, h), 0.1);
    assert!((4.7..5.5).contains(&rk45), "RK45 order {rk45}");
    let rk4 = observed_order(|h| end_error(Method::Rk4, h), 0.1);
    assert!((3.8..4.3).contains(&rk4), "RK4 order {rk4}");
}

#[test]
fn dense_output_orders() {
    // Local interpolation error O(h^(p+1)): 7th-order dense output for DOP853 gives 8,
    // 4th-order for RK45 and Hermite for RK4 give 5 and 4 within the step, plus global error.
    let dop853 = observed_order(|h| dense_error(Method::Dop853, h), 0.4);
    assert!(dop853 > 6.7, "DOP853 dense order {dop853}");
    let rk45 = observed_order(|h| dense_error(Method::Rk45, h), 0.2);
    assert!(rk45 > 3.7, "RK45 dense order {rk45}");
    let rk4 = observed_order(|h| dense_error(Method::Rk4, h), 0.2);
    assert!(rk4 > 3.7, "RK4 dense order {rk4}");
}

/// The restricted three-body problem of Hairer, Nørsett & Wanner (I, §II.0, eq. 0.1).
struct Arenstorf;
const MU: f64 = 0.012277471;
/// The period of the orbit with the initial values below (published to 30 digits).
#[allow(clippy::excessive_precision)]
const ARENSTORF_PERIOD: f64 = 17.065_216_560_157_962_558_891_720_624_9;
#[allow(clippy::excessive_precision)]
const ARENSTORF_START: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];
impl System for Arenstorf {
    fn dimension(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let mu_hat = 1.0 - MU;
        let d1 = ((y[0] + MU).powi(2) + y[1].powi(2)).powf(1.5);
        let d2 = ((y[0] - mu_hat).powi(2) + y[1].powi(2)).powf(1.5);
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = y[0] + 2.0 * y[3] - mu_hat * (y[0] + MU) / d1 - MU * (y[0] - mu_hat) / d2;
        dy[3] = y[1] - 2.0 * y[2] - mu_hat * y[1] / d1 - MU * y[1] / d2;
    }
}

#[test]
fn arenstorf_orbit_closes_after_one_period() {
    for (method, tolerance, allowed) in [(Method::Dop853, 1e-12, 1e-9), (Method::Rk45, 1e-10, 1e-6)]
    {
        let settings = Settings {
            method,
            rtol: tolerance,
            atol: tolerance,
            ..Settings::default()
        };
        let (y, stats) = run_to_end(&Arenstorf, &settings, &ARENSTORF_START, ARENSTORF_PERIOD);
        let miss =
            ((y[0] - ARENSTORF_START[0]).powi(2) + (y[1] - ARENSTORF_START[1]).powi(2)).sqrt();
        assert!(
            miss < allowed,
            "{method:?}: misses the start by {miss:e} ({stats:?})"
        );
    }
}

#[test]
fn arenstorf_dop853_work_matches_an_independent_implementation() {
    // SciPy 1.17's solve_ivp(method="DOP853", rtol=atol=1e-10), an independent
    // implementation of the same method and controller, takes 176 steps and 2870
    // evaluations (it computes no dense stages) on this orbit. A broken controller or
    // error estimate would be far off.
    let settings = Settings {
        rtol: 1e-10,
        atol: 1e-10,
        ..Settings::default()
    };
    let (_, stats) = run_to_end(&Arenstorf, &settings, &ARENSTORF_START, ARENSTORF_PERIOD);
    assert!((166..=186).contains(&stats.steps_accepted), "{stats:?}");
    assert!((2600..=3100).contains(&stats.rhs_evaluations), "{stats:?}");
}

/// y' = A y, a damped pair of coupled oscillators.
struct Linear(Matrix4<f64>);
impl System for Linear {
    fn dimension(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let v = self.0 * Vector4::from_column_slice(y);
        dy.copy_from_slice(v.as_slice());
    }
}

#[test]
fn linear_system_matches_matrix_exponential_at_dense_times() {
    #[rustfmt::skip]
    let a = Matrix4::new(
        0.0, 1.0, 0.0, 0.0,
        -4.0, -0.3, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        1.0, 0.0, -9.0, -0.1,
    );
    let system = Linear(a);
    let y0 = Vector4::new(1.0, 0.0, -0.5, 2.0);
    for (method, tolerance, allowed) in [
        (Method::Dop853, 1e-11, 1e-8),
        (Method::Rk45, 1e-11, 1e-7),
        (Method::Rk4, 0.0, 1e-7),
    ] {
        let settings = Settings {
            method,
            rtol: tolerance,
            atol: tolerance,
            dt: 1e-3,
            ..Settings::default()
        };
        let mut stepper = stepper(&system, &settings, 0.0, y0.as_slice(), 10.0);
        let mut out = [0.0; 4];
        for k in 0..=137 {
            let t = k as f64 * 10.0 / 137.0;
            while stepper.t() < t {
                stepper.step(&system).unwrap();
            }
            stepper.interpolate(&system, t, &mut out);
            let exact = (a * t).exp() * y0;
            let error = (Vector4::from_column_slice(&out) - exact).amax();
            assert!(error < allowed, "{method:?} at t = {t}: error {error:e}");
        }
    }
}

/// y' = y², y(0) = 1: y = 1/(1 − t), which blows up at t = 1.
struct BlowUp;
impl System for BlowUp {
    fn dimension(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * y[0];
    }
}

#[test]
fn blow_up_is_an_error_at_the_singularity() {
    for method in [Method::Dop853, Method::Rk45] {
        let settings = Settings {
            method,
            ..Settings::default()
        };
        let mut stepper = stepper(&BlowUp, &settings, 0.0, &[1.0], 2.0);
        let error = loop {
            if let Err(e) = stepper.step(&BlowUp) {
                break e;
            }
            assert!(
                stepper.t() < 1.0 + 1e-6,
                "{method:?} t={} y={:?} {:?}",
                stepper.t(),
                stepper.state(),
                stepper.stats()
            );
        };
        let t = match error {
            SolverError::StepSizeUnderflow { t, .. } | SolverError::NonFinite { t } => t,
            SolverError::TooManySteps { t, .. } | SolverError::TimedOut { t } => t,
            SolverError::NonFiniteCause { t, .. } => t,
        };
        assert!((t - 1.0).abs() < 1e-3, "{method:?} stopped at {t}: {error}");
    }
    let settings = Settings {
        method: Method::Rk4,
        dt: 0.01,
        ..Settings::default()
    };
    let mut stepper = stepper(&BlowUp, &settings, 0.0, &[1.0], 2.0);
    let error = loop {
        if let Err(e) = stepper.step(&BlowUp) {
            break e;
        }
    };
    assert!(
        matches!(error, SolverError::NonFinite { t } if t > 0.9 && t < 1.5),
        "{error}"
    );
}

#[test]
fn max_steps_stops_the_run() {
    let settings = Settings {
        max_steps: 5,
        rtol: 1e-12,
        atol: 1e-12,
        ..Settings::default()
    };
    let mut stepper = stepper(
        &Arenstorf,
        &settings,
        0.0,
        &ARENSTORF_START,
        ARENSTORF_PERIOD,
    );
    let error = loop {
        if let Err(e) = stepper.step(&Arenstorf) {
            break e;
        }
    };
    assert!(matches!(error, SolverError::TooManySteps { max_steps: 5, t } if t > 0.0));
}
