//! Collision detection between robots (paper §3.2).
//!
//! - [`track`]: every robot's collision volumes in the world at every one of its samples,
//!   computed once; delays only change which sample is read. Also the scalar reference checks.
//! - `soa`: the same volumes as structure-of-arrays in blocks of eight samples, with per-sample
//!   reciprocals: the one layout the SIMD kernels read.
//! - `rules`: each volume pair's threshold and band, and the SIMD kernels that decide, bound and
//!   measure eight cells at a time with them (exact decisions with an f64 re-check), on every
//!   instruction set.
//! - `dense`: every cell's clearance over blocks of rows, fused and software-pipelined.
//! - `bounds`: hierarchical bounds over blocks of samples (representative core, deviation).
//! - `path`: one robot pair along one delay's global samples: first collision, minimum.
//! - [`PairDistance`]: one volume pair's distance, threshold, clearance and closest points.
//!
//! A pair collides when the distance between the core shapes (capsule axes, sphere centres)
//! is strictly below `r_a + r_b + margin`.

pub(crate) mod bounds;
pub(crate) mod dense;
pub(crate) mod path;
pub(crate) mod rules;
pub(crate) mod soa;
pub mod track;

use crate::geometry::{ClosestPoints, Volume, axis_distance};

pub use track::Tracks;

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

    /// Whether the pair collides (strict `<`, as in the paper).
    #[must_use]
    pub fn collided(&self) -> bool {
        self.distance_mm < self.threshold_mm
    }
}
