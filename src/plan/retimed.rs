//! A plan as each robot's own sample at every global sample: start delays, or the own samples
//! of a plan with holds at via points ([`crate::plan::search::holds::HoldsPlan::own_samples`]).
//!
//! Everything that looks at one global sample (poses, the distance table, a frame's strokes)
//! takes start delays and a sample; [`Retiming::at`] turns any plan at one global sample into
//! such delays (each robot delayed so that it is at its own sample then), so those readers serve
//! a plan with holds unchanged. The clearance over the whole run is [`Retiming::clearances`].
//!
//! ```
//! use workcell::collision::delays::Delays;
//! use workcell::plan::retimed::Retiming;
//! // Robot 0 runs 0, 1, 1, 1, 2 (held twice at its sample 1); robot 1 runs 0..=4.
//! let plan = Retiming::Samples(vec![vec![0, 1, 1, 1, 2], vec![0, 1, 2, 3, 4]]);
//! assert_eq!(plan.own_sample(0, 3, 2), 1);
//! assert_eq!(plan.own_sample(0, 99, 2), 2);
//! let (delays, k) = plan.at(3, &[2, 4]);
//! assert_eq!(delays.local_sample(0, k, 2), 1);
//! assert_eq!(delays.local_sample(1, k, 4), 3);
//! assert_eq!(Retiming::Delays(Delays::only(2, 1, 3)).own_sample(1, 5, 4), 2);
//! ```

use crate::collision::Tracks;
use crate::collision::delays::Delays;
use crate::plan::search::holds::HoldsPlan;

/// How global samples map to each robot's own samples.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Retiming {
    /// Start delays: robot `r` waits `d_r` samples at its start, then runs without stopping.
    Delays(Delays),
    /// Each robot's own sample at every global sample `0..=makespan` (a plan with holds); a
    /// robot past the end of its list rests at its last own sample.
    Samples(Vec<Vec<usize>>),
}

impl Retiming {
    /// The plan with holds of `plan`, for `robots` robots, when it has one covering them all.
    #[must_use]
    pub fn holds(plan: &HoldsPlan, robots: usize) -> Option<Self> {
        let own: Option<Vec<Vec<usize>>> = (0..robots).map(|r| plan.own_samples(r)).collect();
        own.filter(|o| !o.is_empty()).map(Self::Samples)
    }

    /// Robot `r`'s own sample at global sample `k`, for its motion of `duration` samples.
    #[must_use]
    pub fn own_sample(&self, r: usize, k: usize, duration: usize) -> usize {
        match self {
            Self::Delays(d) => d.local_sample(r, k, duration),
            Self::Samples(own) => own
                .get(r)
                .and_then(|s| s.get(k).or_else(|| s.last()))
                .copied()
                .unwrap_or(0)
                .min(duration),
        }
    }

    /// The last global sample: every robot has finished by then. `durations` by robot.
    #[must_use]
    pub fn horizon(&self, durations: &[usize]) -> usize {
        match self {
            Self::Delays(d) => d.horizon(durations.iter().copied()),
            Self::Samples(own) => own
                .iter()
                .map(|s| s.len().saturating_sub(1))
                .max()
                .unwrap_or(0),
        }
    }

    /// Start delays and a global sample at which every robot is at its own sample of global
    /// sample `k` of this plan: robot `r` at own sample `s_r` is delayed `max(s) − s_r` and
    /// looked at at `max(s)`. `durations` by robot.
    #[must_use]
    pub fn at(&self, k: usize, durations: &[usize]) -> (Delays, usize) {
        if let Self::Delays(d) = self {
            return (d.clone(), k);
        }
        let own: Vec<usize> = durations
            .iter()
            .enumerate()
            .map(|(r, &t)| self.own_sample(r, k, t))
            .collect();
        let top = own.iter().copied().max().unwrap_or(0);
        let mut delays = Delays::none(own.len());
        for (r, s) in own.iter().enumerate() {
            delays.set(r, top - s);
        }
        (delays, top)
    }

    /// The durations of every robot of `tracks`.
    #[must_use]
    pub fn durations(tracks: &Tracks) -> Vec<usize> {
        (0..tracks.robots()).map(|r| tracks.duration(r)).collect()
    }

    /// The smallest clearance over robot pairs at each global sample `0..=horizon`, mm, by
    /// the scalar reference (+∞ with fewer than two robots). Start delays take the fast
    /// timeline ([`crate::collision::timeline::clearance_timeline`]).
    #[must_use]
    pub fn clearances(&self, tracks: &Tracks) -> Vec<f64> {
        if let Self::Delays(d) = self {
            return crate::collision::timeline::clearance_timeline(tracks, d.as_slice());
        }
        let durations = Self::durations(tracks);
        (0..=self.horizon(&durations))
            .map(|k| {
                let own: Vec<usize> = durations
                    .iter()
                    .enumerate()
                    .map(|(r, &t)| self.own_sample(r, k, t))
                    .collect();
                let mut worst = f64::INFINITY;
                for (ra, &sa) in own.iter().enumerate() {
                    for (rb, &sb) in own.iter().enumerate().skip(ra + 1) {
                        worst = worst.min(tracks.cell_clearance(ra, sa, rb, sb));
                    }
                }
                worst
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_at_a_sample_are_themselves() {
        let d = Delays::only(2, 1, 4);
        let plan = Retiming::Delays(d.clone());
        assert_eq!(plan.at(7, &[10, 10]), (d, 7));
        assert_eq!(plan.horizon(&[10, 10]), 14);
    }

    #[test]
    fn samples_at_every_global_sample_give_each_robot_its_own_sample() {
        let own = vec![vec![0, 1, 1, 1, 2, 3], vec![0, 1, 2, 3, 3, 3]];
        let plan = Retiming::Samples(own.clone());
        let durations = [3, 3];
        assert_eq!(plan.horizon(&durations), 5);
        for k in 0..=5 {
            let (delays, at) = plan.at(k, &durations);
            for (r, samples) in own.iter().enumerate() {
                assert_eq!(
                    delays.local_sample(r, at, durations[r]),
                    samples[k],
                    "k {k}"
                );
            }
        }
    }
}
