//! Joint-space motions: where each joint is at every sample.
//!
//! Time is an integer sample index `s` (one sampling period each). A motion of duration `T`
//! is defined for `s = 0..=T`; before 0 it holds its start pose and after `T` its end pose.

pub mod programme;
pub mod trapezoid;

use std::path::PathBuf;

pub use crate::kernel::pose::Pose;
pub use programme::Programme;

/// A via point: a run of consecutive local samples `first..=last` at which the robot rests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ViaPoint {
    /// Its first local sample.
    pub first: usize,
    /// Its last local sample.
    pub last: usize,
}

/// The runs of consecutive values of a sorted list of samples.
#[must_use]
pub fn runs(samples: &[usize]) -> Vec<ViaPoint> {
    let mut out: Vec<ViaPoint> = Vec::new();
    for &s in samples {
        match out.last_mut() {
            Some(v) if v.last + 1 == s => v.last = s,
            Some(v) if v.last == s => {}
            _ => out.push(ViaPoint { first: s, last: s }),
        }
    }
    out
}

/// A joint pose in degrees, θ1..θn.
pub type PoseDeg = Pose;

/// One robot's programmed motion.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Rest-to-rest cubic per joint, θ(s) = θ0 + (θf − θ0)(3(s/T)² − 2(s/T)³) (paper §4.1).
    Cubic {
        /// Start pose.
        from_deg: PoseDeg,
        /// End pose.
        to_deg: PoseDeg,
        /// Duration T in samples.
        samples: usize,
    },
    /// Explicit per-joint cubic θ(t) = c0 + c1·t + c2·t² + c3·t³, t in samples (Table 3).
    Polynomial {
        /// `[c0, c1, c2, c3]` for each joint, degrees and samples.
        coefficients: Vec<[f64; 4]>,
        /// Duration T in samples.
        samples: usize,
    },
    /// One pose per sample, read from a CSV (paths from another planner or a controller).
    Samples {
        /// The CSV path as written in the scenario (relative to it).
        csv: PathBuf,
        /// Pose at each sample; the duration is `rows.len() - 1`.
        rows: Vec<PoseDeg>,
        /// The samples at which it rests, beyond the start and the end (a log's
        /// `rest_speed_deg_s`); empty for a plain CSV.
        rest_samples: Vec<usize>,
    },
    /// A sequence of rest-to-rest moves and waits through via points.
    Programme(Programme),
}

impl Motion {
    /// How many joints it moves.
    #[must_use]
    pub fn joints(&self) -> usize {
        match self {
            Self::Cubic { from_deg, .. } => from_deg.len(),
            Self::Polynomial { coefficients, .. } => coefficients.len(),
            Self::Samples { rows, .. } => rows.first().map_or(0, |r| r.len()),
            Self::Programme(p) => p.joints(),
        }
    }

    /// The motion's duration T in samples.
    #[must_use]
    pub fn duration(&self) -> usize {
        match self {
            Self::Cubic { samples, .. } | Self::Polynomial { samples, .. } => *samples,
            Self::Samples { rows, .. } => rows.len().saturating_sub(1),
            Self::Programme(p) => p.duration(),
        }
    }

    /// The pose at local sample `s`, clamped to `0..=T`.
    #[must_use]
    pub fn pose_deg(&self, s: usize) -> PoseDeg {
        let s = s.min(self.duration());
        match self {
            // Rows are read directly; analytic motions share `pose_at_time`'s evaluation.
            Self::Samples { rows, .. } => rows
                .get(s)
                .copied()
                .unwrap_or_else(|| Pose::zeros(self.joints())),
            Self::Cubic { .. } | Self::Polynomial { .. } | Self::Programme(_) => {
                self.pose_at_time(to_f64(s))
            }
        }
    }

    /// The pose at real local time `t` (samples), clamped to `[0, T]`.
    ///
    /// Cubic and polynomial motions are evaluated at `t` itself; `samples` motions are
    /// linearly interpolated between rows, which is the least a controller does between two
    /// set points. At whole `t` it is what [`Motion::pose_deg`] returns (which calls it), so checks
    /// between samples agree with the checks at samples. A NaN `t` reads as 0.
    #[must_use]
    pub fn pose_at_time(&self, t: f64) -> PoseDeg {
        let duration = to_f64(self.duration());
        let t = if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, duration)
        };
        match self {
            Self::Cubic {
                from_deg,
                to_deg,
                samples,
            } => {
                let u = if *samples == 0 {
                    1.0
                } else {
                    t / to_f64(*samples)
                };
                let blend = u * u * (3.0 - 2.0 * u);
                Pose::from_fn(from_deg.len(), |j| {
                    from_deg[j] + (to_deg[j] - from_deg[j]) * blend
                })
            }
            Self::Programme(p) => p.pose_at_time(t),
            Self::Polynomial { coefficients, .. } => Pose::from_fn(coefficients.len(), |j| {
                let [c0, c1, c2, c3] = coefficients.get(j).copied().unwrap_or_default();
                c0 + t * (c1 + t * (c2 + t * c3))
            }),
            Self::Samples { rows, .. } => {
                let below = t.floor();
                let frac = t - below;
                let i = float_to_index(below);
                let lower = rows
                    .get(i)
                    .copied()
                    .unwrap_or_else(|| Pose::zeros(self.joints()));
                match rows.get(i + 1) {
                    Some(upper) if frac > 0.0 => {
                        Pose::from_fn(lower.len(), |j| lower[j] + (upper[j] - lower[j]) * frac)
                    }
                    _ => lower,
                }
            }
        }
    }

    /// The largest joint speed |dθ/dt| of `joint` over local time `[s, s + 1]`, degrees per sample.
    ///
    /// Cubic and polynomial motions: the derivative c1 + 2c2·t + 3c3·t² is a quadratic, so its
    /// largest magnitude on the interval is at an end or at its vertex t = −c2/(3c3). `samples`
    /// motions move linearly between rows, at |θ[s+1] − θ[s]|. Zero once the motion has ended
    /// (`s ≥ T`), where the robot holds its end pose, and for a joint index out of range.
    #[must_use]
    pub fn max_speed_deg(&self, joint: usize, s: usize) -> f64 {
        if s >= self.duration() || joint >= self.joints() {
            return 0.0;
        }
        match self {
            Self::Cubic { .. } | Self::Polynomial { .. } => self
                .coefficients()
                .and_then(|c| c.get(joint).copied())
                .map_or(0.0, |c| cubic_max_speed(&c, s)),
            Self::Samples { rows, .. } => match (rows.get(s), rows.get(s + 1)) {
                (Some(a), Some(b)) => (b[joint] - a[joint]).abs(),
                _ => 0.0,
            },
            Self::Programme(p) => p.max_speed_deg(joint, s),
        }
    }

    /// [`Self::max_speed_deg`] of every joint over every local interval `[s, s + 1]`,
    /// `s = 0..T`, computed once (the same values bit for bit).
    #[must_use]
    pub fn speed_bounds_deg(&self) -> Vec<PoseDeg> {
        let intervals = 0..self.duration();
        match self {
            Self::Cubic { .. } | Self::Polynomial { .. } => {
                let Some(c) = self.coefficients() else {
                    return intervals.map(|_| Pose::zeros(self.joints())).collect();
                };
                intervals
                    .map(|s| Pose::from_fn(c.len(), |j| cubic_max_speed(&c[j], s)))
                    .collect()
            }
            Self::Samples { rows, .. } => intervals
                .map(|s| match (rows.get(s), rows.get(s + 1)) {
                    (Some(a), Some(b)) => Pose::from_fn(a.len(), |j| (b[j] - a[j]).abs()),
                    _ => Pose::zeros(self.joints()),
                })
                .collect(),
            Self::Programme(p) => intervals
                .map(|s| Pose::from_fn(p.joints(), |j| p.max_speed_deg(j, s)))
                .collect(),
        }
    }

    /// The start pose.
    #[must_use]
    pub fn start_deg(&self) -> PoseDeg {
        self.pose_deg(0)
    }

    /// The end pose.
    #[must_use]
    pub fn end_deg(&self) -> PoseDeg {
        self.pose_deg(self.duration())
    }

    /// A rest-to-rest cubic from this motion's start pose to its end pose over `samples`
    /// sampling periods: the same move at another sampling rate (whatever path it took in
    /// between).
    #[must_use]
    pub fn rest_to_rest_over(&self, samples: usize) -> Self {
        Self::Cubic {
            from_deg: self.start_deg(),
            to_deg: self.end_deg(),
            samples,
        }
    }

    /// A short name of the motion kind, as written in scenario files.
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Cubic { .. } => "cubic",
            Self::Polynomial { .. } => "polynomial",
            Self::Samples { .. } => "samples",
            Self::Programme(_) => "programme",
        }
    }

    /// Every local sample at which the robot is at rest and may be held: the start (before it
    /// moves), its via points, and the end (where a finished robot rests), sorted.
    #[must_use]
    pub fn rest_samples(&self) -> Vec<usize> {
        let end = self.duration();
        let mut out = match self {
            Self::Programme(p) => p.rest_samples(),
            Self::Samples { rest_samples, .. } => {
                let mut v = vec![0];
                v.extend(rest_samples.iter().copied().filter(|&s| s <= end));
                v
            }
            Self::Cubic { .. } | Self::Polynomial { .. } => vec![0],
        };
        out.push(end);
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The via points: runs of rest samples, 0 = the start, the last one the end.
    #[must_use]
    pub fn via_points(&self) -> Vec<ViaPoint> {
        runs(&self.rest_samples())
    }

    /// Per-joint cubic coefficients `[c0, c1, c2, c3]` in local samples, where the motion has them.
    ///
    /// A rest-to-rest cubic over T has c0 = θ0, c1 = 0, c2 = 3Δ/T², c3 = −2Δ/T³.
    #[must_use]
    pub fn coefficients(&self) -> Option<Vec<[f64; 4]>> {
        match self {
            Self::Cubic {
                from_deg,
                to_deg,
                samples,
            } => {
                let t = to_f64((*samples).max(1));
                Some(
                    (0..from_deg.len())
                        .map(|j| {
                            let delta = to_deg[j] - from_deg[j];
                            [
                                from_deg[j],
                                0.0,
                                3.0 * delta / (t * t),
                                -2.0 * delta / (t * t * t),
                            ]
                        })
                        .collect(),
                )
            }
            Self::Polynomial { coefficients, .. } => Some(coefficients.clone()),
            Self::Samples { .. } | Self::Programme(_) => None,
        }
    }
}

/// The largest |dθ/dt| of `c0 + c1·t + c2·t² + c3·t³` over `[s, s + 1]`: the derivative is a
/// quadratic, so at an end or at its vertex `t = −c2/(3c3)`.
fn cubic_max_speed(c: &[f64; 4], s: usize) -> f64 {
    let speed = |t: f64| (c[1] + t * (2.0 * c[2] + t * 3.0 * c[3])).abs();
    let (lo, hi) = (to_f64(s), to_f64(s + 1));
    let mut best = speed(lo).max(speed(hi));
    if c[3] != 0.0 {
        let vertex = -c[2] / (3.0 * c[3]);
        if vertex > lo && vertex < hi {
            best = best.max(speed(vertex));
        }
    }
    best
}

/// Sample counts are far below 2^52, so the conversion is exact.
#[allow(clippy::cast_precision_loss)]
#[must_use]
pub fn to_f64(n: usize) -> f64 {
    n as f64
}

/// A non-negative whole float (a floored, clamped time) as an index; out-of-range values saturate.
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn float_to_index(x: f64) -> usize {
    // `as` saturates and maps NaN to 0, which is what a clamped time needs.
    x as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_matches_the_papers_printed_theta1() {
        // Paper §4.1: robot 1 θ1(t) = 0.00168t³ − 0.126t² + 135 for 135 → 30 over 50 samples.
        let m = Motion::Cubic {
            from_deg: Pose::from([135.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            to_deg: Pose::from([30.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            samples: 50,
        };
        let c = m.coefficients().unwrap_or_default();
        assert!((c[0][3] - 0.00168).abs() < 1e-12);
        assert!((c[0][2] + 0.126).abs() < 1e-12);
        for s in 0..=50 {
            let t = to_f64(s);
            let printed = 0.00168 * t * t * t - 0.126 * t * t + 135.0;
            assert!((m.pose_deg(s)[0] - printed).abs() < 1e-9);
        }
        assert_eq!(m.end_deg()[0], 30.0);
        assert_eq!(m.pose_deg(80)[0], 30.0);
    }
}
