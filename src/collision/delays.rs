//! Per-robot start delays, and the global time they imply.
//!
//! Time follows the paper's rewritten schedule (Lee & Lee, §3.3 and Fig. 3.7): a robot delayed
//! by `d` holds its start pose for `d` samples, then runs its motion of duration `T` over global
//! samples `d..=d + T`, then holds its end pose. A check runs over global samples `0..=horizon`, where the horizon is the last
//! robot's finish, `max_r(d_r + T_r)`. Those three rules are written here once.
//!
//! ```
//! use workcell::collision::delays::Delays;
//!
//! let d = Delays::only(2, 1, 11);
//! assert_eq!((d.of(0), d.of(1), d.of(7)), (0, 11, 0));
//! // Robot 2 (index 1) waits at its start for 11 samples, then runs its 50.
//! assert_eq!(d.local_sample(1, 5, 50), 0);
//! assert_eq!(d.local_sample(1, 30, 50), 19);
//! assert_eq!(d.local_sample(1, 99, 50), 50);
//! assert_eq!(d.horizon([50, 50]), 61);
//! ```

use serde::Serialize;

/// Start delays in samples, indexed by robot; a robot past the end of the list starts at 0.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(transparent)]
pub struct Delays(Vec<usize>);

impl Delays {
    /// Every one of `robots` robots starts at once.
    #[must_use]
    pub fn none(robots: usize) -> Self {
        Self(vec![0; robots])
    }

    /// Robot `robot` starts `delay` samples late; the other `robots − 1` start at once.
    #[must_use]
    pub fn only(robots: usize, robot: usize, delay: usize) -> Self {
        let mut v = vec![0; robots.max(robot + 1)];
        if let Some(slot) = v.get_mut(robot) {
            *slot = delay;
        }
        Self(v)
    }

    /// Robot `r`'s delay (0 when the list does not reach it).
    #[must_use]
    pub fn of(&self, r: usize) -> usize {
        of(&self.0, r)
    }

    /// Sets robot `r`'s delay, growing the list with zeros where needed.
    pub fn set(&mut self, r: usize, delay: usize) {
        if self.0.len() <= r {
            self.0.resize(r + 1, 0);
        }
        if let Some(slot) = self.0.get_mut(r) {
            *slot = delay;
        }
    }

    /// The delays as listed.
    #[must_use]
    pub fn as_slice(&self) -> &[usize] {
        &self.0
    }

    /// Whether every robot starts at once.
    #[must_use]
    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|&d| d == 0)
    }

    /// The sum of all delays.
    #[must_use]
    pub fn sum(&self) -> usize {
        self.0.iter().fold(0, |a, &d| a.saturating_add(d))
    }

    /// Robot `r`'s own sample at global sample `k`, for a motion of `duration` samples: 0 while
    /// it waits, then `k − d`, then `duration` once it has finished.
    #[must_use]
    pub fn local_sample(&self, r: usize, k: usize, duration: usize) -> usize {
        local_sample(self.of(r), k, duration)
    }

    /// The global sample at which the last robot finishes, `max_r(d_r + T_r)`, for the robots'
    /// durations in index order. Saturates instead of wrapping (a delay near `usize::MAX` is
    /// refused long before it gets here, but arithmetic on it must not wrap).
    #[must_use]
    pub fn horizon(&self, durations: impl IntoIterator<Item = usize>) -> usize {
        horizon(&self.0, durations)
    }
}

/// Robot `r`'s delay in a plain list of delays: 0 when the list does not reach it.
#[must_use]
pub fn of(delays: &[usize], r: usize) -> usize {
    delays.get(r).copied().unwrap_or(0)
}

/// A robot's own sample at global sample `k` when it starts `delay` late and runs for
/// `duration` samples.
#[must_use]
pub fn local_sample(delay: usize, k: usize, duration: usize) -> usize {
    k.saturating_sub(delay).min(duration)
}

/// `max_r(d_r + T_r)` for a plain list of delays and the robots' durations, saturating.
#[must_use]
pub fn horizon(delays: &[usize], durations: impl IntoIterator<Item = usize>) -> usize {
    durations
        .into_iter()
        .enumerate()
        .map(|(r, t)| t.saturating_add(of(delays, r)))
        .max()
        .unwrap_or(0)
}

impl AsRef<[usize]> for Delays {
    fn as_ref(&self) -> &[usize] {
        &self.0
    }
}

impl From<Vec<usize>> for Delays {
    fn from(v: Vec<usize>) -> Self {
        Self(v)
    }
}

impl From<&[usize]> for Delays {
    fn from(v: &[usize]) -> Self {
        Self(v.to_vec())
    }
}

impl<const N: usize> From<[usize; N]> for Delays {
    fn from(v: [usize; N]) -> Self {
        Self(v.to_vec())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_robots_start_at_once_and_the_horizon_saturates() {
        let d = Delays::from(vec![3]);
        assert_eq!(d.of(5), 0);
        assert_eq!(d.horizon([10, 20]), 20);
        assert_eq!(Delays::from([usize::MAX, 0]).horizon([5, 5]), usize::MAX);
        let mut e = Delays::none(1);
        e.set(3, 4);
        assert_eq!(e.as_slice(), &[0, 0, 0, 4]);
        assert_eq!(e.sum(), 4);
        assert!(!e.is_zero() && Delays::none(4).is_zero());
    }
}
