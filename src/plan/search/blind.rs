//! The paper's blind search: try d = 1, 2, 3, … until no collision remains.

use serde::Serialize;

use crate::plan::search::DelayProblem;

/// What the blind search found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct BlindResult {
    /// The minimal free delay, or None when none up to `max_delay` is free.
    pub delay: Option<usize>,
    /// Checks after the initial d = 0 check (equal to the delay when one is found).
    pub checks: usize,
}

/// Runs the blind search up to `max_delay`.
#[must_use]
pub fn blind_search(problem: &DelayProblem<'_>, max_delay: usize) -> BlindResult {
    let checker = problem.checker();
    blind_by(max_delay, |d| checker.is_free(d))
}

/// The blind search over any freedom predicate.
pub(crate) fn blind_by(max_delay: usize, mut is_free: impl FnMut(usize) -> bool) -> BlindResult {
    if is_free(0) {
        return BlindResult {
            delay: Some(0),
            checks: 0,
        };
    }
    for d in 1..=max_delay {
        if is_free(d) {
            return BlindResult {
                delay: Some(d),
                checks: d,
            };
        }
    }
    BlindResult {
        delay: None,
        checks: max_delay,
    }
}
