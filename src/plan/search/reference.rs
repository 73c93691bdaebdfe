//! The three searches with the plain scalar check of every delay: the ground truth for tests.
//!
//! Each delay is checked by [`DelayProblem::is_free_reference`], one `axis_distance` per volume
//! pair per global sample ([`crate::collision::Tracks::collides`]), as the searches did before
//! the collision map. Slow (O(T) per delay, O(T²) for the exact search), and kept for that.

use crate::plan::search::blind::blind_by;
use crate::plan::search::exact::{from_intervals, intervals};
use crate::plan::search::heuristic::heuristic_by;
use crate::plan::search::{BlindResult, DelayProblem, ExactResult, HeuristicResult};

/// [`crate::plan::search::blind_search`] with the reference check.
#[must_use]
pub fn blind_search(problem: &DelayProblem<'_>, max_delay: usize) -> BlindResult {
    blind_by(max_delay, |d| problem.is_free_reference(d))
}

/// [`crate::plan::search::heuristic_search`] with the reference check.
#[must_use]
pub fn heuristic_search(problem: &DelayProblem<'_>, samples: usize) -> HeuristicResult {
    heuristic_by(samples, |d| problem.is_free_reference(d))
}

/// [`crate::plan::search::exact_search`] with the reference check of every delay.
#[must_use]
pub fn exact_search(problem: &DelayProblem<'_>, max_delay: usize) -> ExactResult {
    from_intervals(intervals(
        (0..=max_delay).map(|d| problem.is_free_reference(d)),
    ))
}
