//! Searches for the smallest start delay of one robot that removes every collision (paper §3.3).
//!
//! - [`blind`]: the paper's blind search, d = 1, 2, 3, …
//! - [`heuristic`]: the paper's halving search, steps 1–7, with integer halving.
//! - [`exact`]: every free delay in `0..=max_delay`, as intervals.
//! - [`explain`]: why no delay works, in words.
//! - [`reference`]: the same searches with the plain per-delay scalar check, for tests.
//!
//! The delayed robot waits at its start pose for `d` samples; the others start at 0 and hold
//! their end poses once finished. A delay is *free* when no pair collides at any global sample.
//!
//! Every check here is answered from the [collision maps](crate::collision_map) of the delayed
//! robot against each other robot (built once, on the first check, and cached in the
//! [`Tracks`]): a delay is free when it is free in every one of those maps and the robots that
//! do not wait never collide with each other (which no delay changes, so it is checked once).
//! The searches still *examine* delays one at a time, so their check counts are the paper's.

pub mod blind;
pub mod exact;
pub mod explain;
pub mod heuristic;
pub mod reference;

use std::sync::Arc;

use crate::collision::Tracks;
use crate::collision::path::PairPath;
use crate::collision_map::build::MapCore;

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

/// One delayed robot's collision maps against every other robot, fetched once.
pub(crate) struct Checker {
    /// Each map, and whether the delayed robot is its column robot (else its row robot).
    maps: Vec<(Arc<MapCore>, bool)>,
    /// Whether the robots that do not wait stay clear of each other.
    clear: bool,
}

impl Checker {
    /// Whether delay `d` is free: O(1) per map.
    pub fn is_free(&self, d: usize) -> bool {
        self.clear
            && self.maps.iter().all(|(core, delayed_is_column)| {
                if *delayed_is_column {
                    core.summary.column_delay_free(d)
                } else {
                    core.summary.row_delay_free(d)
                }
            })
    }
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

    /// Whether the robots that do not wait stay clear of each other (true for every delay or
    /// for none).
    #[must_use]
    pub fn others_clear(&self) -> bool {
        let n = self.tracks.robots();
        (0..n).filter(|&p| p != self.delayed_robot).all(|p| {
            (p + 1..n)
                .filter(|&q| q != self.delayed_robot)
                .all(|q| self.tracks.undelayed_free(p, q))
        })
    }

    /// Whether delay `d` is free of collisions, from the collision maps (see the module doc).
    #[must_use]
    pub fn is_free(&self, d: usize) -> bool {
        self.checker().is_free(d)
    }

    /// The maps this problem reads, fetched (built on first use) once for many checks.
    pub(crate) fn checker(&self) -> Checker {
        let n = self.tracks.robots();
        let r = self.delayed_robot;
        let mut missing = false;
        let maps = (0..n)
            .filter(|&o| o != r && r < n)
            .filter_map(|o| {
                let map = self.tracks.map_core(o.min(r), o.max(r));
                missing |= map.is_none();
                map.map(|core| (core, r > o))
            })
            .collect();
        Checker {
            maps,
            clear: !missing && self.others_clear(),
        }
    }

    /// Every free delay in `0..=max_delay`, as closed ascending intervals.
    #[must_use]
    pub fn free_delays(&self, max_delay: usize) -> Vec<(usize, usize)> {
        let checker = self.checker();
        if !checker.clear {
            return Vec::new();
        }
        exact::intervals((0..=max_delay).map(|d| checker.is_free(d)))
    }

    /// Whether delay `d` is free, by one fast scan of its path (no map): the cost of one
    /// delay check on its own. Stops at the first collision.
    #[must_use]
    pub fn is_free_direct(&self, d: usize) -> bool {
        let delays = self.delays(d);
        let data = self.tracks.data();
        let n = self.tracks.robots();
        (0..n).all(|ra| {
            (ra + 1..n).all(|rb| {
                let da = delays.get(ra).copied().unwrap_or(0);
                let db = delays.get(rb).copied().unwrap_or(0);
                PairPath::new(data, ra, da, rb, db)
                    .first_collision(data)
                    .is_none()
            })
        })
    }

    /// Whether delay `d` is free, by the scalar reference check ([`Tracks::collides`]).
    #[must_use]
    pub fn is_free_reference(&self, d: usize) -> bool {
        !self.tracks.collides(&self.delays(d))
    }
}
