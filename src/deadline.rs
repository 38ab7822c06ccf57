//! Wall-clock limits (`--timeout`): when one runs out, and the line that says what it
//! stopped. Long work (integration steps, basin-map cells, sweep steps, separatrices,
//! animation frames, drawing and encoding) is handed one [`Cancel`] token and calls
//! `cancel.check()?` in its loops, so a limit holds to well within a second.

use std::time::{Duration, Instant};

/// A wall-clock limit: the instant it runs out and how long it was.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Deadline {
    /// When the limit runs out.
    pub at: Instant,
    /// The limit as given (`--timeout`).
    pub limit: Duration,
}

impl Deadline {
    /// A limit of `limit` from now.
    pub fn after(limit: Duration) -> Self {
        let now = Instant::now();
        Self {
            at: now
                .checked_add(limit)
                .unwrap_or(now + Duration::from_secs(1 << 32)),
            limit,
        }
    }

    /// Whether the limit has run out.
    pub fn passed(&self) -> bool {
        Instant::now() >= self.at
    }
}

/// Whether long work should stop: the one token handed to every loop that can run long
/// (integration, basin-map cells, sweep steps, separatrices, frames, encoders). Copy it
/// freely; [`Cancel::never`] for work without a limit. A loop calls [`Cancel::check`]
/// once per step, row or chunk and returns its [`Cancelled`] with `?`, and the caller that
/// set the limit turns that into [`TimedOut`], which says what was being done:
///
/// ```
/// use armsim::deadline::{Cancel, Cancelled};
///
/// fn count_up(cancel: Cancel) -> Result<u64, Cancelled> {
///     let mut sum = 0;
///     for i in 0..1_000 {
///         cancel.check()?;
///         sum += i;
///     }
///     Ok(sum)
/// }
/// assert_eq!(count_up(Cancel::never()), Ok(499_500));
/// let passed = Cancel::after(std::time::Duration::ZERO);
/// assert_eq!(count_up(passed), Err(Cancelled));
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Cancel {
    deadline: Option<Deadline>,
}

impl Cancel {
    /// No limit: [`Cancel::check`] always passes.
    pub const fn never() -> Self {
        Self { deadline: None }
    }

    /// Cancelled once `limit` (wall-clock) has passed from now.
    pub fn after(limit: Duration) -> Self {
        Self::at(Some(Deadline::after(limit)))
    }

    /// Cancelled at `deadline`, or never when there is none.
    pub const fn at(deadline: Option<Deadline>) -> Self {
        Self { deadline }
    }

    /// `Err(Cancelled)` once the work should stop. Reads the clock (about 25 ns), so a
    /// loop whose steps take less than that checks every few steps.
    pub fn check(&self) -> Result<(), Cancelled> {
        if self.is_cancelled() {
            Err(Cancelled)
        } else {
            Ok(())
        }
    }

    /// Whether the work should stop.
    pub(crate) fn is_cancelled(&self) -> bool {
        self.deadline.is_some_and(|deadline| deadline.passed())
    }

    /// The limit as given (`--timeout`), for the message; zero when there is none.
    pub fn limit(&self) -> Duration {
        self.deadline
            .map_or(Duration::ZERO, |deadline| deadline.limit)
    }

    /// The deadline, for waits that sleep until it (folder locks).
    pub fn deadline(&self) -> Option<Deadline> {
        self.deadline
    }
}

/// Work stopped because its [`Cancel`] token said so; the caller knows what it was doing
/// and says it ([`TimedOut`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("stopped: the time limit (--timeout) ran out")]
pub struct Cancelled;

/// A limit ran out: the file, the limit, and what was being done (with how far it got).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{}: timed out after {} (--timeout) {}",
    crate::message::one_line(file),
    seconds(*limit),
    crate::message::one_line(doing)
)]
pub struct TimedOut {
    pub file: String,
    pub limit: Duration,
    /// "computing the basin map basins.png (41 % of 490000 cells done)".
    pub doing: String,
}

/// "2 s", "0.3 s", "1.25 s".
pub fn seconds(duration: Duration) -> String {
    let text = format!("{:.3}", duration.as_secs_f64());
    let text = text.trim_end_matches('0').trim_end_matches('.');
    format!("{text} s")
}

/// "41 %" of `done` out of `total`, rounded down (never 100 % before the end).
pub fn percent(done: u64, total: u64) -> String {
    let share = (done * 100).checked_div(total).unwrap_or(0);
    format!("{share} %")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_read_as_seconds() {
        assert_eq!(seconds(Duration::from_secs(2)), "2 s");
        assert_eq!(seconds(Duration::from_millis(300)), "0.3 s");
        assert_eq!(seconds(Duration::from_millis(1250)), "1.25 s");
        assert_eq!(percent(41, 100), "41 %");
        assert_eq!(percent(999, 1000), "99 %");
        let passed = Deadline::after(Duration::ZERO);
        assert!(passed.passed() && Cancel::at(Some(passed)).check() == Err(Cancelled));
        assert_eq!(Cancel::never().check(), Ok(()));
        assert_eq!(Cancel::never().limit(), Duration::ZERO);
        assert!(!Deadline::after(Duration::from_secs(1_000_000_000)).passed());
        let long = Cancel::after(Duration::from_secs(1_000_000_000));
        assert!(!long.is_cancelled() && long.limit() == Duration::from_secs(1_000_000_000));
    }
}
