//! The collision maps of one set of tracks, built on first use and kept.
//!
//! A map depends on the geometry, the robot pair and the margin, so the cache is keyed by the
//! pair and the margin and belongs to one geometry: the [`crate::plan::analysis::Analysis`] that owns
//! the tracks owns their cache, and an analysis at another margin over the same geometry can
//! share it (its maps are simply other entries).

use std::collections::HashMap;
use std::sync::{Arc, Mutex, PoisonError};

use crate::collision::Tracks;
use crate::collision::map::build::{Budget, MapCore};
use crate::collision::map::{CollisionMap, MapError};

/// Collision maps by (lower robot, higher robot, margin), for one geometry.
#[derive(Debug, Default)]
pub struct MapCache {
    /// The geometry the entries belong to, fixed by the first use.
    owner: Mutex<Option<Tracks>>,
    maps: Mutex<HashMap<(usize, usize, u64), Arc<MapCore>>>,
    /// The cells its maps may still decide one by one ([`crate::input::limits::MAX_KERNEL_CELLS`]).
    budget: Budget,
}

impl MapCache {
    /// An empty cache.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The map of robots `a` (rows) and `b` (columns, the delayed one) of `tracks` at their
    /// margin: from the cache, or built now and kept. Tracks of another geometry than the
    /// cache's first get their maps built and not kept.
    ///
    /// # Errors
    /// A robot that does not exist, or `a == b`.
    pub fn map(&self, tracks: &Tracks, a: usize, b: usize) -> Result<CollisionMap, MapError> {
        CollisionMap::check(tracks, a, b)?;
        let (lo, hi) = (a.min(b), a.max(b));
        let core = self.core(tracks, lo, hi);
        Ok(CollisionMap::from_core(core, tracks, a > b))
    }

    /// The map core of `lo < hi`.
    pub(crate) fn core(&self, tracks: &Tracks, lo: usize, hi: usize) -> Arc<MapCore> {
        let mine = {
            let mut owner = self.owner.lock().unwrap_or_else(PoisonError::into_inner);
            match owner.as_ref() {
                Some(t) => t.same_geometry(tracks),
                None => {
                    *owner = Some(tracks.clone());
                    true
                }
            }
        };
        if !mine {
            return Arc::new(MapCore::build_within(&self.budget, tracks, lo, hi));
        }
        let key = (lo, hi, tracks.margin_mm().to_bits());
        if let Some(core) = self
            .maps
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .get(&key)
        {
            return Arc::clone(core);
        }
        // Built outside the lock: another thread may build the same map meanwhile, and the
        // first one stored wins (both are the same map).
        let built = Arc::new(MapCore::build_within(&self.budget, tracks, lo, hi));
        let mut maps = self.maps.lock().unwrap_or_else(PoisonError::into_inner);
        Arc::clone(maps.entry(key).or_insert(built))
    }

    /// Whether a map ran out of the cache's budget of cells decided one by one: its answers
    /// call nothing free, and an analysis that reads it refuses the scenario.
    #[must_use]
    pub fn exceeded(&self) -> bool {
        self.budget.exceeded()
    }

    /// How many maps are kept.
    #[must_use]
    pub fn len(&self) -> usize {
        self.maps
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .len()
    }

    /// Whether none is.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
