//! The time budget of a run (`--timeout`), as an instant that every long loop checks: grounding
//! (static pruning), the sampling engine while it fills a key, and the search between
//! contract checks. Checking costs one clock read.

use std::time::{Duration, Instant};

/// When the run must stop; `Deadline::none()` never passes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Deadline(Option<Instant>);

impl Deadline {
    /// No deadline.
    pub fn none() -> Deadline {
        Deadline(None)
    }

    /// The deadline `budget` after `start` (none if the instant cannot be represented).
    pub fn after(start: Instant, budget: Duration) -> Deadline {
        Deadline(start.checked_add(budget))
    }

    /// The deadline at `at`.
    pub fn at(at: Instant) -> Deadline {
        Deadline(Some(at))
    }

    /// The instant, if there is one.
    pub fn instant(&self) -> Option<Instant> {
        self.0
    }

    /// Whether the deadline has passed.
    pub fn passed(&self) -> bool {
        self.0.is_some_and(|t| Instant::now() >= t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_deadline_in_the_past_has_passed_and_none_never_does() {
        let past = Instant::now();
        assert!(Deadline::at(past).passed());
        assert!(!Deadline::none().passed());
        assert!(!Deadline::after(Instant::now(), Duration::from_secs(3600)).passed());
        // An instant past the clock's range is no deadline, not a panic.
        assert_eq!(
            Deadline::after(Instant::now(), Duration::MAX).instant(),
            None
        );
    }
}
