//! Searches for the smallest start delay of one robot that removes every collision (paper §3.3).
//!
//! - [`blind`]: the paper's blind search, d = 1, 2, 3, …
//! - [`heuristic`]: the paper's halving search, steps 1–7, with integer halving.
//! - [`exact`]: every free delay in `0..=max_delay`, as intervals.
//! - [`explain`]: why no delay works, in words.
//! - [`reference`]: the same searches with the plain per-delay scalar check, for tests.
//! - [`waiting_robot`]: which robot should wait, when the scenario leaves it open.
//! - [`priority`]: prioritized start delays for three or more robots, over every order.
//! - [`DelayFreedom`], [`PairFreedom`]: the one freedom predicate every search asks (at every
//!   sample and, with substeps, between them), for one delayed robot or for a pair at any
//!   two delays.
//!
//! The delayed robot waits at its start pose for `d` samples; the others start at 0 and hold
//! their end poses once finished. A delay is *free* when no pair collides at any global sample.
//!
//! Every check here is answered from the [collision maps](crate::collision::map) of the delayed
//! robot against each other robot (built once, on the first check, and cached in the
//! [`Tracks`]): a delay is free when it is free in every one of those maps and the robots that
//! do not wait never collide with each other (which no delay changes, so it is checked once).
//! The searches still *examine* delays one at a time, so their check counts are the paper's.

pub mod blind;
pub mod exact;
pub mod explain;
pub mod heuristic;
pub mod holds;
pub mod priority;
pub mod priority_holds;
pub mod reference;
pub mod waiting_robot;

use std::sync::{Arc, OnceLock};

use serde::Serialize;

use crate::collision::map::build::MapCore;
use crate::collision::path::PairPath;
use crate::collision::substeps::Substeps;
use crate::collision::{CollisionMap, MapCache, Tracks};

pub use blind::{BlindResult, blind_search};
pub use exact::{ExactResult, exact_search};
pub use explain::{NoDelayReason, explain_no_delay};
pub use heuristic::{HeuristicResult, heuristic_search};

/// Which of the paper's searches (or the exact one) produced a delay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SearchKind {
    /// The paper's halving search.
    Heuristic,
    /// The paper's blind search.
    Blind,
    /// Every delay checked.
    Exact,
}

impl SearchKind {
    /// Name for display.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Heuristic => "heuristic",
            Self::Blind => "blind",
            Self::Exact => "exact",
        }
    }
}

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
    /// for none): one fast scan of each such pair's path.
    #[must_use]
    pub fn others_clear(&self) -> bool {
        let n = self.tracks.robots();
        (0..n).filter(|&p| p != self.delayed_robot).all(|p| {
            (p + 1..n).filter(|&q| q != self.delayed_robot).all(|q| {
                PairPath::new(self.tracks, p, 0, q, 0)
                    .first_collision(self.tracks)
                    .is_none()
            })
        })
    }

    /// Whether delay `d` is free of collisions, from the collision maps (see the module doc).
    #[must_use]
    pub fn is_free(&self, d: usize) -> bool {
        self.checker().is_free(d)
    }

    /// The maps this problem reads, built now (none kept): see [`Self::checker_in`].
    pub(crate) fn checker(&self) -> Checker {
        self.checker_in(&MapCache::new())
    }

    /// The maps this problem reads, from `maps` (built there on first use), fetched once for
    /// many checks.
    pub(crate) fn checker_in(&self, maps: &MapCache) -> Checker {
        let n = self.tracks.robots();
        let r = self.delayed_robot;
        if r >= n {
            return Checker {
                maps: Vec::new(),
                clear: false,
            };
        }
        let cores = (0..n)
            .filter(|&o| o != r)
            .map(|o| (maps.core(self.tracks, o.min(r), o.max(r)), r > o))
            .collect();
        Checker {
            maps: cores,
            clear: self.others_clear(),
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
        let data = self.tracks;
        let n = self.tracks.robots();
        (0..n).all(|ra| {
            (ra + 1..n).all(|rb| {
                let (da, db) = (
                    crate::collision::delays::of(&delays, ra),
                    crate::collision::delays::of(&delays, rb),
                );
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

/// The one freedom predicate for delaying one robot against the others at delay 0: a delay
/// is free when no pair collides at any global sample and, when the scenario asks for
/// substeps, at none of the instants between samples either ([`Substeps`]). Every search, the
/// choice of the waiting robot and the comparison with the other robots ask this, so they
/// can never disagree.
pub struct DelayFreedom {
    coarse: Checker,
    /// The same checks on the tracks sampled between samples, and samples per sample there.
    fine: Option<(Checker, usize)>,
}

impl DelayFreedom {
    /// The predicate for delaying `robot` (0-based), with the maps from `maps` (and, with
    /// substeps, the fine tracks' maps from theirs).
    #[must_use]
    pub fn new(
        tracks: &Tracks,
        maps: &MapCache,
        substeps: Option<(&Substeps, &MapCache)>,
        robot: usize,
    ) -> Self {
        let coarse = DelayProblem {
            tracks,
            delayed_robot: robot,
        }
        .checker_in(maps);
        let fine = substeps.map(|(s, fine_maps)| {
            let checker = DelayProblem {
                tracks: &s.tracks,
                delayed_robot: robot,
            }
            .checker_in(fine_maps);
            (checker, s.parts)
        });
        Self { coarse, fine }
    }

    /// Whether delay `d` is free: O(1) per map.
    #[must_use]
    pub fn is_free(&self, d: usize) -> bool {
        self.coarse.is_free(d)
            && self
                .fine
                .as_ref()
                .is_none_or(|(fine, parts)| fine.is_free(d.saturating_mul(*parts)))
    }

    /// Whether delay `d` is free at the samples themselves (substeps not asked).
    #[must_use]
    pub fn is_free_at_samples(&self, d: usize) -> bool {
        self.coarse.is_free(d)
    }

    /// Every free delay in `0..=max_delay`, as closed ascending intervals.
    #[must_use]
    pub fn free_delays(&self, max_delay: usize) -> Vec<(usize, usize)> {
        exact::intervals((0..=max_delay).map(|d| self.is_free(d)))
    }
}

/// One ordered pair's collision map at the samples, and between them with substeps.
type PairMaps = (CollisionMap, Option<CollisionMap>);

/// The freedom of any two robots at any two delays, from their collision maps: a pair at
/// delays `(d_a, d_b)` collides exactly when the later one delayed by `|d_b − d_a|` against
/// the other at 0 does, since shifting both delays only adds samples where both hold their
/// start poses (see [`priority`]). With substeps the pair must also be clear between samples.
pub struct PairFreedom<'a> {
    tracks: &'a Tracks,
    cache: &'a MapCache,
    substeps: Option<(&'a Substeps, &'a MapCache)>,
    /// `maps[a * n + b]`: rows `a` (at 0), columns `b` (delayed); with the fine maps beside.
    maps: Vec<OnceLock<Option<PairMaps>>>,
}

impl<'a> PairFreedom<'a> {
    /// The freedom of every pair of `tracks`' robots, with their maps from `cache` (and
    /// between samples, with `substeps` and their maps).
    #[must_use]
    pub fn new(
        tracks: &'a Tracks,
        cache: &'a MapCache,
        substeps: Option<(&'a Substeps, &'a MapCache)>,
    ) -> Self {
        let n = tracks.robots();
        Self {
            tracks,
            cache,
            substeps,
            maps: (0..n * n).map(|_| OnceLock::new()).collect(),
        }
    }

    /// The tracks asked about.
    #[must_use]
    pub fn tracks(&self) -> &'a Tracks {
        self.tracks
    }

    fn maps(&self, a: usize, b: usize) -> Option<&PairMaps> {
        let n = self.tracks.robots();
        self.maps
            .get(a.checked_mul(n)?.checked_add(b)?)?
            .get_or_init(|| {
                let coarse = self.cache.map(self.tracks, a, b).ok()?;
                let fine = match self.substeps {
                    Some((s, maps)) => Some(maps.map(&s.tracks, a, b).ok()?),
                    None => None,
                };
                Some((coarse, fine))
            })
            .as_ref()
    }

    /// The pair in the orientation where the later robot is delayed: (rows, columns, offset).
    fn oriented(r: usize, dr: usize, s: usize, ds: usize) -> (usize, usize, usize) {
        if ds >= dr {
            (r, s, ds - dr)
        } else {
            (s, r, dr - ds)
        }
    }

    /// Whether robot `r` at delay `dr` and robot `s` at delay `ds` stay clear: O(1).
    #[must_use]
    pub fn pair_free(&self, r: usize, dr: usize, s: usize, ds: usize) -> bool {
        if r == s {
            return true;
        }
        let (a, b, offset) = Self::oriented(r, dr, s, ds);
        let Some((coarse, fine)) = self.maps(a, b) else {
            return false;
        };
        coarse.is_free(offset)
            && match (fine, self.substeps) {
                (Some(fine), Some((sub, _))) => fine.is_free(offset.saturating_mul(sub.parts)),
                _ => true,
            }
    }

    /// The first global sample at which `r` at `dr` and `s` at `ds` collide at a sample, if any.
    #[must_use]
    pub fn first_collision(&self, r: usize, dr: usize, s: usize, ds: usize) -> Option<usize> {
        if r == s {
            return None;
        }
        let (a, b, offset) = Self::oriented(r, dr, s, ds);
        let (coarse, _) = self.maps(a, b)?;
        let k = coarse.first_collision(offset)?;
        // Before the earlier start both hold their start poses: the offset path's cell at 0.
        Some(if k == 0 { 0 } else { k + dr.min(ds) })
    }
}
