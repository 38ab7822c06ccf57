//! The paper's averaging window of the terminal velocity.

/// The paper's terminal velocity (§3.3): the average velocity over the last `window` seconds
/// of a run that ends at `t_end`, (θ(T) − θ(T − window)) / window. A run shorter than the
/// window is averaged over its whole length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AveragingWindow {
    /// Where the window starts, s.
    pub start: f64,
    /// Where it ends, s.
    pub end: f64,
}

impl AveragingWindow {
    /// The last `window` seconds of a run over `[t_start, t_end]`.
    pub fn last(window: f64, t_start: f64, t_end: f64) -> Self {
        Self {
            start: (t_end - window).max(t_start),
            end: t_end,
        }
    }

    /// Its length, s.
    pub fn length(&self) -> f64 {
        self.end - self.start
    }

    /// The average angular velocity, rad/s, from the angles at the window's ends.
    pub(crate) fn average_velocity(&self, angle_at_start: f64, angle_at_end: f64) -> f64 {
        if self.length() > 0.0 {
            (angle_at_end - angle_at_start) / self.length()
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_is_the_last_seconds_or_the_whole_run() {
        let w = AveragingWindow::last(10.0, 0.0, 20.0);
        assert_eq!((w.start, w.length()), (10.0, 10.0));
        assert_eq!(w.average_velocity(1.0, 41.0), 4.0);
        let w = AveragingWindow::last(10.0, 0.0, 4.0);
        assert_eq!((w.start, w.length()), (0.0, 4.0));
    }
}
