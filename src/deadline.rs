//! Wall-clock limits (`--timeout`): when one runs out, and the line that says what it
//! stopped. Every loop that can run long (integration steps, basin-map cells, sweep steps,
//! separatrices, animation frames, still figures) reads the clock through [`Deadline`], so
//! a limit holds to well within a second.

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

    /// `Err(TimedOut)`-style check for loops: whether `deadline` (if any) has run out.
    pub fn has_passed(deadline: Option<Deadline>) -> bool {
        deadline.is_some_and(|d| d.passed())
    }
}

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
        assert!(passed.passed() && Deadline::has_passed(Some(passed)));
        assert!(!Deadline::has_passed(None));
        assert!(!Deadline::after(Duration::from_secs(1_000_000_000)).passed());
    }
}
