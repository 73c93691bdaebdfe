//! Every free delay in `0..=max_delay`: the ground truth the other searches are judged by.

use serde::Serialize;

use crate::plan::search::DelayProblem;

/// All free delays, as closed intervals.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ExactResult {
    /// The minimal free delay, or None.
    pub delay: Option<usize>,
    /// Free delays as `[from, to]` closed intervals, ascending.
    pub free_delays: Vec<(usize, usize)>,
}

pub use crate::collision::map::summary::intervals;

/// Every free delay from 0 to `max_delay`, read from the collision maps in one pass.
#[must_use]
pub fn exact_search(problem: &DelayProblem<'_>, max_delay: usize) -> ExactResult {
    from_intervals(problem.free_delays(max_delay))
}

/// The result for these free intervals.
pub(crate) fn from_intervals(free_delays: Vec<(usize, usize)>) -> ExactResult {
    ExactResult {
        delay: free_delays.first().map(|&(from, _)| from),
        free_delays,
    }
}
