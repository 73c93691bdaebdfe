//! One robot's collision volumes at every sample, as the model's forward kinematics gives them.

use crate::kernel::geometry::Volume;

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
    /// The outer level: runs of consecutive volumes (a link's pieces), each held by one
    /// volume of [`Self::outer`]. Empty when every volume stands alone.
    pub groups: Vec<std::ops::Range<usize>>,
    /// The groups' holding volumes at every sample, `groups.len()` per sample.
    pub outer: Vec<Volume>,
}

impl RobotVolumes {
    /// The volumes at sample `s`, clamped to the last sample.
    pub fn at(&self, s: usize) -> &[Volume] {
        let s = s.min(self.samples.saturating_sub(1));
        self.flat
            .get(s * self.per_sample..(s + 1) * self.per_sample)
            .unwrap_or(&[])
    }

    /// The groups' holding volumes at sample `s`, clamped to the last sample.
    pub fn outer_at(&self, s: usize) -> &[Volume] {
        let n = self.groups.len();
        let s = s.min(self.samples.saturating_sub(1));
        self.outer.get(s * n..(s + 1) * n).unwrap_or(&[])
    }
}
