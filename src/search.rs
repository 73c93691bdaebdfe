//! Searches for the smallest start delay of one robot that removes every collision (paper §3.3).
//!
//! - [`blind`]: the paper's blind search, d = 1, 2, 3, …
//! - [`heuristic`]: the paper's halving search, steps 1–7, with integer halving.
//! - [`exact`]: every free delay in `0..=max_delay`, as intervals.
//! - [`explain`]: why no delay works, in words.
//!
//! The delayed robot waits at its start pose for `d` samples; the others start at 0 and hold
//! their end poses once finished. A delay is *free* when no pair collides at any global sample.

pub mod blind;
pub mod exact;
pub mod explain;
pub mod heuristic;

use crate::collision::Tracks;

pub use blind::{BlindResult, blind_search};
pub use exact::{ExactResult, exact_search};
pub use explain::{NoDelayReason, explain_no_delay};
pub use heuristic::{HeuristicResult, heuristic_search};

/// One robot's start delay, to be tested against the others at delay 0.
#[derive(Debug, Clone, Copy)]
pub struct DelayProblem<'a> {
    /// Precomputed volumes of every robot.
    pub tracks: &'a Tracks,
    /// The delayed robot, 0-based.
    pub delayed_robot: usize,
}

impl DelayProblem<'_> {
    /// The delay vector with `d` for the delayed robot and 0 for the others.
    #[must_use]
    pub fn delays(&self, d: usize) -> Vec<usize> {
        let mut delays = vec![0; self.tracks.robots()];
        if let Some(slot) = delays.get_mut(self.delayed_robot) {
            *slot = d;
        }
        delays
    }

    /// Whether delay `d` is free of collisions.
    #[must_use]
    pub fn is_free(&self, d: usize) -> bool {
        !self.tracks.collides(&self.delays(d))
    }
}
