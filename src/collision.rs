//! Collision detection between robots (paper §3.2).
//!
//! - [`tracks`]: every robot's collision volumes in the world at every one of its samples,
//!   computed once, margin-free; delays only change which sample is read.
//! - `volumes`: one robot's volumes per sample, as the model's kinematics gives them.
//! - `soa`: the same volumes as structure-of-arrays in blocks of eight samples, with per-sample
//!   reciprocals: the one layout the SIMD kernels read.
//! - `bounds`: hierarchical bounds over blocks of samples (representative core, deviation).
//! - `rules`: each volume pair's threshold and band, and the SIMD kernels that decide, bound and
//!   measure eight cells at a time with them (exact decisions with an f64 re-check), on every
//!   instruction set.
//! - [`reference`]: the plain scalar checks every fast path is held to.
//! - `path`: one robot pair along one delay's global samples: first collision, minimum.
//! - `dense`: every cell's clearance over blocks of rows, fused and software-pipelined.
//! - [`timeline`]: the smallest clearance at every global sample of a plan, through the kernel.
//! - [`map`]: the collision map of two robots, which answers every delay in O(1); and
//!   [`MapCache`], the maps of one set of tracks, built on first use.
//! - [`delays`]: per-robot start delays, local samples and the horizon.
//! - [`substeps`]: the tracks at a finer time step, for checks between samples.
//! - [`PairDistance`]: one volume pair's distance, threshold, clearance and closest points.
//!
//! A pair collides when the distance between the core shapes (capsule axes, sphere centres)
//! is strictly below `r_a + r_b + margin`; a NaN distance is never clear.

pub(crate) mod bounds;
mod cache;
pub mod delays;
pub(crate) mod dense;
pub mod map;
pub(crate) mod path;
pub mod pose_pairs;
pub mod reference;
pub(crate) mod rules;
pub(crate) mod soa;
pub mod substeps;
pub mod timeline;
pub mod tracks;
pub(crate) mod volumes;

use crate::kernel::geometry::{ClosestPoints, Volume, axis_distance};

pub use cache::MapCache;
pub use map::{CollisionMap, MapError};
pub use pose_pairs::PosePairs;
pub use tracks::Tracks;

/// Identifies one collision volume of one robot (0-based indices).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VolumeId {
    /// Robot index.
    pub robot: usize,
    /// Volume index within the robot's model.
    pub volume: usize,
}

/// The distance between two volumes of different robots, against its collision threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairDistance {
    /// The first volume (lower robot index).
    pub a: VolumeId,
    /// The second volume.
    pub b: VolumeId,
    /// Distance between the core shapes (axes and centres), mm.
    pub distance_mm: f64,
    /// `r_a + r_b + margin`, mm.
    pub threshold_mm: f64,
    /// Closest points: `on_first` on `a`'s core, `on_second` on `b`'s.
    pub closest: ClosestPoints,
}

impl PairDistance {
    /// Measures one pair.
    #[must_use]
    pub fn measure(a: VolumeId, va: &Volume, b: VolumeId, vb: &Volume, margin_mm: f64) -> Self {
        let closest = axis_distance(va, vb);
        Self {
            a,
            b,
            distance_mm: closest.distance,
            threshold_mm: va.radius() + vb.radius() + margin_mm,
            closest,
        }
    }

    /// `distance − threshold`: negative when colliding.
    #[must_use]
    pub fn clearance_mm(&self) -> f64 {
        self.distance_mm - self.threshold_mm
    }

    /// Whether the pair collides (strict `<`, as in the paper; a NaN distance collides).
    #[must_use]
    pub fn collided(&self) -> bool {
        collides(self.distance_mm, self.threshold_mm)
    }
}

/// The paper's test, `distance < threshold`, except that a distance that is not comparable
/// (NaN) never counts as clear: only `distance >= threshold` does.
pub(crate) fn collides(distance_mm: f64, threshold_mm: f64) -> bool {
    !matches!(
        distance_mm.partial_cmp(&threshold_mm),
        Some(std::cmp::Ordering::Greater | std::cmp::Ordering::Equal)
    )
}
