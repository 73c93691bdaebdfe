//! A joint pose: up to [`MAX_JOINTS`] joint values, copied like a number.
//!
//! Arms have from 1 to 12 movable joints (the paper's PUMA560 has six), so a pose is a short
//! list; it lives inline (no allocation per sample) and reads as a slice.
//!
//! ```
//! use workcell::kernel::pose::Pose;
//!
//! let p = Pose::from([30.0, -45.0, 135.0, 30.0, 0.0, 30.0]);
//! assert_eq!((p.len(), p[2]), (6, 135.0));
//! let q = Pose::from_fn(p.len(), |j| p[j] / 2.0);
//! assert_eq!(q.as_slice(), &[15.0, -22.5, 67.5, 15.0, 0.0, 15.0]);
//! ```

/// The most movable joints a model may have.
pub const MAX_JOINTS: usize = 12;

/// Joint values (degrees, or whatever the caller says), `len()` of them.
#[derive(Clone, Copy, PartialEq)]
pub struct Pose {
    len: u8,
    q: [f64; MAX_JOINTS],
}

impl Pose {
    /// `n` zeros (at most [`MAX_JOINTS`]).
    #[must_use]
    pub fn zeros(n: usize) -> Self {
        Self {
            len: clamp_len(n),
            q: [0.0; MAX_JOINTS],
        }
    }

    /// The first [`MAX_JOINTS`] values of `values`.
    #[must_use]
    pub fn from_slice(values: &[f64]) -> Self {
        let mut p = Self::zeros(values.len());
        for (slot, v) in p.q.iter_mut().zip(values) {
            *slot = *v;
        }
        p
    }

    /// `n` values, value `j` being `f(j)`.
    #[must_use]
    pub fn from_fn(n: usize, mut f: impl FnMut(usize) -> f64) -> Self {
        let mut p = Self::zeros(n);
        for (j, slot) in p.q.iter_mut().enumerate().take(usize::from(p.len)) {
            *slot = f(j);
        }
        p
    }

    /// The values.
    #[must_use]
    pub fn as_slice(&self) -> &[f64] {
        self.q.get(..usize::from(self.len)).unwrap_or(&[])
    }

    /// The values, to change.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        let n = usize::from(self.len);
        self.q.get_mut(..n).unwrap_or(&mut [])
    }

    /// Each value mapped through `f`.
    #[must_use]
    pub fn map(&self, mut f: impl FnMut(f64) -> f64) -> Self {
        Self::from_fn(self.len(), |j| f(self[j]))
    }
}

fn clamp_len(n: usize) -> u8 {
    u8::try_from(n.min(MAX_JOINTS)).unwrap_or(0)
}

impl std::ops::Deref for Pose {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        self.as_slice()
    }
}

impl std::ops::DerefMut for Pose {
    fn deref_mut(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
}

impl std::fmt::Debug for Pose {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

impl<const N: usize> From<[f64; N]> for Pose {
    fn from(values: [f64; N]) -> Self {
        Self::from_slice(&values)
    }
}

impl From<&[f64]> for Pose {
    fn from(values: &[f64]) -> Self {
        Self::from_slice(values)
    }
}

impl PartialEq<[f64]> for Pose {
    fn eq(&self, other: &[f64]) -> bool {
        self.as_slice() == other
    }
}

impl<const N: usize> PartialEq<[f64; N]> for Pose {
    fn eq(&self, other: &[f64; N]) -> bool {
        self.as_slice() == other.as_slice()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pose_is_as_long_as_asked_up_to_the_most_joints() {
        assert_eq!(Pose::zeros(3).len(), 3);
        assert_eq!(Pose::zeros(40).len(), MAX_JOINTS);
        let mut p = Pose::from([1.0, 2.0]);
        p[1] = 5.0;
        assert_eq!(p, [1.0, 5.0]);
        assert_eq!(format!("{p:?}"), "[1.0, 5.0]");
        assert_eq!(Pose::from_slice(&[1.0; 20]).len(), MAX_JOINTS);
    }
}
