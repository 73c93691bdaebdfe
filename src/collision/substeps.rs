//! Checking between samples: the tracks at a finer time step.
//!
//! `substeps = n` asks for `n` evenly spaced instants inside every sampling period,
//! `k + i/(n + 1)` for `i = 1..=n`. Every robot is then sampled `n + 1` times per sampling
//! period: fine sample `σ` is local time `σ/(n + 1)` ([`Motion::pose_at_time`]), and the
//! fine samples that are multiples of `n + 1` are the samples themselves, bit for bit. A start
//! delay of `d` samples is a delay of `d·(n + 1)` fine samples, and a robot still waits at its
//! start and rests at its end exactly as at the samples. So everything the collision maps do
//! for samples (every delay in O(1), the pair offsets of the prioritized schedule) holds
//! between samples too, on the fine tracks' maps.
//!
//! [`Motion::pose_at_time`]: crate::input::motion::Motion::pose_at_time

use crate::collision::Tracks;
use crate::input::motion::to_f64;
use crate::input::scenario::Scenario;

/// Every robot's volumes at `parts` instants per sampling period.
#[derive(Debug, Clone)]
pub struct Substeps {
    /// The fine tracks: robot `r`'s fine sample `σ` is its local time `σ / parts`.
    pub tracks: Tracks,
    /// Fine samples per sample, `n + 1`.
    pub parts: usize,
}

impl Substeps {
    /// The fine tracks for `n` instants between samples, or `None` for `n = 0`.
    #[must_use]
    pub fn new(scenario: &Scenario, n: usize) -> Option<Self> {
        if n == 0 {
            return None;
        }
        let parts = n.checked_add(1)?;
        let denominator = to_f64(parts);
        let volumes = scenario
            .robots
            .iter()
            .map(|robot| {
                let world_from_base = robot.world_from_base();
                let fine = robot.motion.duration().saturating_mul(parts);
                (0..=fine)
                    .map(|sigma| {
                        let pose = robot.motion.pose_at_time(to_f64(sigma) / denominator);
                        robot.model.world_volumes(&world_from_base, &pose)
                    })
                    .collect()
            })
            .collect();
        Some(Self {
            tracks: Tracks::from_volumes(volumes, scenario.margin_mm),
            parts,
        })
    }

    /// The real global time of fine global sample `sigma`, in samples.
    #[must_use]
    pub fn time_of(&self, sigma: usize) -> f64 {
        to_f64(sigma) / to_f64(self.parts)
    }
}
