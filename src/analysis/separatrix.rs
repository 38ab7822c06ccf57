//! Separatrices of a one-joint arm: the stable and unstable manifolds of each saddle,
//! integrated from the saddle along its eigenvectors (backward in time for the stable
//! ones). The stable manifolds are the boundaries between basins of attraction.

use crate::deadline::Deadline;
use crate::model::ArmModel;
use crate::ode::{Settings, SolverError, System};
use crate::trajectory::Trajectory;

/// One branch of a saddle's manifold.
#[derive(Debug, Clone, PartialEq)]
pub struct Separatrix {
    /// A stable manifold (the arm approaches the saddle along it), else unstable.
    pub stable: bool,
    /// The saddle's angle, rad.
    pub saddle: f64,
    /// (θ, θ̇) from the saddle outwards.
    pub points: Vec<(f64, f64)>,
}

/// The arm's field run backwards in time.
struct Backwards<'a>(&'a dyn ArmModel);

impl System for Backwards<'_> {
    fn dimension(&self) -> usize {
        self.0.dimension()
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.0.rhs(-t, y, dy);
        for v in dy.iter_mut() {
            *v = -*v;
        }
    }
}

/// Time step of the manifolds' samples, s.
const STEP: f64 = 2e-3;
/// Most samples of one branch.
const MOST: usize = 100_000;

/// The four branches of each saddle in `saddles` (θ on θ̇ = 0, rad) of a one-joint arm
/// with no drive state, followed for at most `horizon` s and until they leave `view`
/// (θ and θ̇ ranges) by a quarter of its size.
pub fn separatrices(
    model: &dyn ArmModel,
    saddles: &[f64],
    view: ((f64, f64), (f64, f64)),
    horizon: f64,
) -> Vec<Separatrix> {
    separatrices_until(model, saddles, view, horizon, None).unwrap_or_default()
}

/// [`separatrices`] within a wall-clock limit: `Err(TimedOut)` when it runs out (never a
/// branch cut short silently).
pub fn separatrices_until(
    model: &dyn ArmModel,
    saddles: &[f64],
    view: ((f64, f64), (f64, f64)),
    horizon: f64,
    deadline: Option<Deadline>,
) -> Result<Vec<Separatrix>, SolverError> {
    if model.dimension() != 2 {
        return Ok(Vec::new());
    }
    let settings = Settings {
        rtol: 1e-11,
        atol: 1e-11,
        deadline,
        ..Settings::default()
    };
    let ((t0, t1), (w0, w1)) = view;
    let (mt, mw) = (0.25 * (t1 - t0), 0.25 * (w1 - w0));
    let inside = |(theta, omega): (f64, f64)| {
        theta >= t0 - mt && theta <= t1 + mt && omega >= w0 - mw && omega <= w1 + mw
    };
    let mut found = Vec::new();
    for &saddle in saddles {
        // The Jacobian of (θ̇, θ̈) at the saddle, by central differences.
        let f = |theta: f64, omega: f64| {
            let mut dy = [0.0; 2];
            model.rhs(0.0, &[theta, omega], &mut dy);
            dy[1]
        };
        let h = 1e-6;
        let a = (f(saddle + h, 0.0) - f(saddle - h, 0.0)) / (2.0 * h);
        let b = (f(saddle, h) - f(saddle, -h)) / (2.0 * h);
        // θ̈ ≈ a (θ − θs) + b θ̇: eigenvalues of [[0, 1], [a, b]].
        let discriminant = b * b + 4.0 * a;
        if a <= 0.0 || discriminant <= 0.0 {
            continue;
        }
        let root = discriminant.sqrt();
        for (stable, lambda) in [(false, 0.5 * (b + root)), (true, 0.5 * (b - root))] {
            for side in [1.0, -1.0] {
                let epsilon = 1e-7 * side;
                let start = [saddle + epsilon, epsilon * lambda];
                let mut points = vec![(saddle, 0.0)];
                let follow = |system: &dyn System, points: &mut Vec<(f64, f64)>| {
                    let mut run = Trajectory::new(system, &settings, 0.0, &start, horizon);
                    let mut t = 0.0;
                    while t < horizon && points.len() < MOST {
                        if points.len().is_multiple_of(256) && Deadline::has_passed(deadline) {
                            return Err(SolverError::TimedOut { t });
                        }
                        t = (t + STEP).min(horizon);
                        let state = match run.state_at(t) {
                            Ok(state) => state,
                            Err(timed_out @ SolverError::TimedOut { .. }) => {
                                return Err(timed_out);
                            }
                            // A branch that blows up ends there.
                            Err(_) => break,
                        };
                        let point = (state[0], state[1]);
                        points.push(point);
                        if !inside(point) {
                            break;
                        }
                    }
                    Ok(())
                };
                if stable {
                    follow(&Backwards(model), &mut points)?;
                } else {
                    follow(model, &mut points)?;
                }
                found.push(Separatrix {
                    stable,
                    saddle,
                    points,
                });
            }
        }
    }
    Ok(found)
}
