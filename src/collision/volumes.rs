//! One robot's collision volumes at every sample, as the model's forward kinematics gives them.

use crate::geometry::Volume;

/// One robot's volumes at every sample, in one allocation: sample `s` is
/// `flat[s * per_sample..(s + 1) * per_sample]`.
#[derive(Debug, Clone)]
pub(crate) struct RobotVolumes {
    /// Volumes per sample.
    pub per_sample: usize,
    /// Samples, `T + 1`.
    pub samples: usize,
    /// All samples' volumes.
    pub flat: Vec<Volume>,
}

impl RobotVolumes {
    /// The volumes at sample `s`, clamped to the last sample.
    pub fn at(&self, s: usize) -> &[Volume] {
        let s = s.min(self.samples.saturating_sub(1));
        self.flat
            .get(s * self.per_sample..(s + 1) * self.per_sample)
            .unwrap_or(&[])
    }
}
