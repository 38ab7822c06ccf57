//! Events: where a system's state jumps or its equations switch (a joint hitting its stop,
//! held there, let go). The integrator knows nothing of joints; a [`System`](super::System)
//! that has events hands out an [`Events`], and [`crate::trajectory`] locates each one in
//! the stepper's dense output and restarts the integration after it.
//!
//! There are [`Events::count`] event functions gₖ(t, y), each either *armed* or *engaged*
//! (a constraint in force); which are engaged is the mode. An event is a gₖ that was > 0 at
//! the start of a step and is ≤ 0 at its end; after [`Events::jump`] at it, an engaged gₖ
//! that is already < 0 is handled at once (a constraint let go as soon as it is taken up).

/// What happened at an event the system counts (an impact), for summaries and tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact {
    /// Which event function, 0 … count − 1.
    pub event: usize,
    /// When, s (set by the caller that located it).
    pub time: f64,
    /// The rate the event is about just before and just after (a joint's q̇, rad/s).
    pub rate_before: f64,
    pub rate_after: f64,
    /// Whether the constraint was engaged by it (the joint now held).
    pub engaged: bool,
}

/// A system's discontinuities.
pub trait Events {
    /// The number of event functions.
    fn count(&self) -> usize;
    /// gₖ(t, y) for every k, in the mode `engaged` (one flag per event function).
    fn guards(&self, t: f64, y: &[f64], engaged: &[bool], out: &mut [f64]);
    /// dgₖ/dt at y where it is known from the state alone (an armed stop's: the joint's
    /// rate), NaN elsewhere. A step in which it changes sign has an extremum of gₖ inside,
    /// where a bounce out and back within one step is found.
    fn guard_rates(&self, y: &[f64], engaged: &[bool], out: &mut [f64]);
    /// f(t, y) with the engaged constraints in force (when none is, the system's own rhs).
    fn rhs_engaged(&self, t: f64, y: &[f64], engaged: &[bool], dy: &mut [f64]);
    /// What happens at event `k` at (t, y): changes `y` and the mode in place; an impact
    /// (not a release, not a touch at rest) is returned with `time` left 0.
    fn jump(&self, k: usize, t: f64, y: &mut [f64], engaged: &mut [bool]) -> Option<Impact>;
}

/// Where in `[a, b]` a continuous g with g(a) > 0 ≥ g(b) crosses zero: the Illinois
/// variant of regula falsi, to within `tolerance` (s). Returns a time where g ≤ 0 (the
/// right end of the last bracket), so the event has happened there.
pub fn locate(
    mut g: impl FnMut(f64) -> f64,
    (mut a, mut b): (f64, f64),
    (mut ga, mut gb): (f64, f64),
    tolerance: f64,
) -> f64 {
    // Which end was kept last time: Illinois halves the value at an end kept twice.
    let mut side = 0i8;
    for _ in 0..200 {
        if b - a <= tolerance || gb == 0.0 {
            break;
        }
        let mut t = (a * gb - b * ga) / (gb - ga);
        // Regula falsi can stall at an end; fall back to bisection there.
        if !(t > a && t < b) {
            t = 0.5 * (a + b);
        }
        let gt = g(t);
        if gt > 0.0 {
            (a, ga) = (t, gt);
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        } else {
            (b, gb) = (t, gt);
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_roots_to_the_tolerance_from_the_right() {
        for (g, root) in [
            (Box::new(|t: f64| 1.0 - t) as Box<dyn Fn(f64) -> f64>, 1.0),
            (
                Box::new(|t: f64| (t * t * t - 0.3).cos()),
                (0.3 + std::f64::consts::FRAC_PI_2).cbrt(),
            ),
            (
                Box::new(|t: f64| (-t * 40.0).exp() - 1e-3),
                1e3f64.ln() / 40.0,
            ),
        ] {
            let (a, b) = (0.0, 1.5);
            let t = locate(&g, (a, b), (g(a), g(b)), 1e-12);
            assert!(g(t) <= 0.0);
            assert!((t - root).abs() < 1e-11, "{t} vs {root}");
        }
    }
}
