//! Step-size control of Hairer's dopri5.f / dop853.f: a PI controller on the scaled error
//! norm, with the step change per step bounded.

/// What to do with a step whose scaled error norm is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Decision {
    /// Keep the step; try `next` for the following one.
    Accept { next: f64 },
    /// Throw the step away and retry it with `retry`.
    Reject { retry: f64 },
}

/// Proposes step sizes from error norms (1 means exactly at tolerance).
#[derive(Debug, Clone)]
pub struct Controller {
    /// `1/(q+1) − 0.75·beta`, q the order of the error estimator.
    exponent: f64,
    /// Weight of the previous error (the "I" of PI); 0 gives the classic controller.
    beta: f64,
    /// Safety factor on the proposed step.
    safety: f64,
    /// Smallest ratio new/old step.
    min_ratio: f64,
    /// Largest ratio new/old step.
    max_ratio: f64,
    /// The error of the last accepted step, clamped below at 1e-4.
    previous_error: f64,
    /// The last step was rejected: the next accepted one may not grow.
    rejected: bool,
}

impl Controller {
    /// Hairer's DOP853 defaults: error order 7 (exponent 1/8), no PI term, ratio in [1/6, 3].
    pub fn dop853() -> Self {
        Self::new(7, 0.0, 0.9, 1.0 / 6.0, 1.0 / 0.333)
    }

    /// Hairer's DOPRI5 defaults: error order 4, beta = 0.04, ratio in [1/10, 5].
    pub fn dopri5() -> Self {
        Self::new(4, 0.04, 0.9, 0.1, 5.0)
    }

    fn new(error_order: i32, beta: f64, safety: f64, min_ratio: f64, max_ratio: f64) -> Self {
        Self {
            exponent: 1.0 / f64::from(error_order + 1) - 0.75 * beta,
            beta,
            safety,
            min_ratio,
            max_ratio,
            previous_error: 1e-4,
            rejected: false,
        }
    }

    /// Decides on a step of size `h` whose scaled error norm is `error` (NaN counts as
    /// infinitely large).
    pub(crate) fn decide(&mut self, error: f64, h: f64) -> Decision {
        let error = if error.is_nan() { f64::INFINITY } else { error };
        let fac11 = error.powf(self.exponent);
        if error <= 1.0 {
            let fac = fac11 / self.previous_error.powf(self.beta) / self.safety;
            let ratio = (1.0 / fac).clamp(self.min_ratio, self.max_ratio);
            let mut next = h * ratio;
            if self.rejected {
                next = next.min(h);
            }
            self.previous_error = error.max(1e-4);
            self.rejected = false;
            Decision::Accept { next }
        } else {
            self.rejected = true;
            let ratio = (self.safety / fac11).max(1.0 / self.max_ratio);
            Decision::Reject { retry: h * ratio }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_within_tolerance_and_grows_boundedly() {
        let mut c = Controller::dop853();
        match c.decide(0.0, 1.0) {
            Decision::Accept { next } => assert!((next - 1.0 / 0.333).abs() < 1e-12),
            d => panic!("{d:?}"),
        }
        // At exactly the tolerance the step shrinks by the safety factor.
        match c.decide(1.0, 1.0) {
            Decision::Accept { next } => assert!((next - 0.9).abs() < 1e-12),
            d => panic!("{d:?}"),
        }
    }

    #[test]
    fn rejects_and_shrinks_then_does_not_grow_at_once() {
        let mut c = Controller::dop853();
        let retry = match c.decide(2f64.powi(8), 1.0) {
            Decision::Reject { retry } => retry,
            d => panic!("{d:?}"),
        };
        assert!((retry - 0.45).abs() < 1e-12, "{retry}");
        match c.decide(1e-12, retry) {
            Decision::Accept { next } => assert_eq!(next, retry),
            d => panic!("{d:?}"),
        }
        match c.decide(f64::NAN, 1.0) {
            Decision::Reject { retry } => assert!((retry - 0.333).abs() < 1e-12),
            d => panic!("{d:?}"),
        }
    }
}
