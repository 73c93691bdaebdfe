//! Robot programmes: a start pose and a sequence of moves through via points, with waits.
//!
//! Every move is rest to rest, so every via point (the start, the end of each move, every
//! sample of a wait) is a rest point: a place where the robot may be held. Moves are cubic (the
//! paper's), quintic, or trapezoidal (timed from speed and acceleration limits in seconds, all
//! joints synchronised to the slowest, minimal whole number of samples; see [`trapezoid`]).
//!
//! ```
//! use workcell::input::motion::programme::{Move, Profile, Programme};
//! use workcell::kernel::pose::Pose;
//!
//! let p = Programme::new(
//!     Pose::from([0.0, 0.0]),
//!     vec![
//!         Move::To { to_deg: Pose::from([90.0, 0.0]), samples: 10, profile: Profile::Cubic },
//!         Move::Wait { samples: 5 },
//!         Move::To { to_deg: Pose::from([0.0, 30.0]), samples: 20, profile: Profile::Quintic },
//!     ],
//!     None,
//! )
//! .unwrap();
//! assert_eq!(p.duration(), 35);
//! assert_eq!(p.pose_at_time(10.0)[0], 90.0);
//! assert_eq!(p.rest_samples(), vec![0, 10, 11, 12, 13, 14, 15, 35]);
//! ```

use super::trapezoid::{self, Trapezoid};
use super::{ViaPoint, to_f64};
use crate::kernel::pose::Pose;

/// How a move goes from rest to rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    /// 3u² − 2u³ (the paper's).
    Cubic,
    /// 10u³ − 15u⁴ + 6u⁵ (zero acceleration at both ends).
    Quintic,
}

impl Profile {
    /// The name as written in scenario files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Cubic => "cubic",
            Self::Quintic => "quintic",
        }
    }
}

/// One move of a programme, as written.
#[derive(Debug, Clone, PartialEq)]
pub enum Move {
    /// To a pose over a given number of samples.
    To {
        /// Target pose.
        to_deg: Pose,
        /// Duration, samples (at least 1).
        samples: usize,
        /// Rest-to-rest profile.
        profile: Profile,
    },
    /// Hold the pose.
    Wait {
        /// Duration, samples (at least 1).
        samples: usize,
    },
    /// To a pose as fast as the limits allow (needs the scenario's `period_s`).
    Trapezoidal {
        /// Target pose.
        to_deg: Pose,
        /// Largest joint speed, degrees per second.
        max_speed_deg_s: f64,
        /// Largest joint acceleration, degrees per second².
        max_accel_deg_s2: f64,
    },
}

/// Why a programme cannot be made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ProgrammeError {
    /// A trapezoidal move without a sampling period.
    #[error("a move with max_speed_deg_s needs the scenario's period_s (seconds per sample)")]
    NoPeriod {
        /// The move, 0-based.
        index: usize,
    },
    /// A trapezoidal move whose limits are not positive finite numbers.
    #[error("the move's speed and acceleration limits must be positive finite numbers")]
    BadLimits {
        /// The move, 0-based.
        index: usize,
    },
    /// A trapezoidal move whose limits are positive but so low that it would take more
    /// samples than a motion may have.
    #[error(
        "at these speed and acceleration limits the move takes {} samples, more than the \
         longest motion ({most}); raise the limits or split the move",
        samples.map_or_else(|| "more than 10^12".to_string(), |n| n.to_string())
    )]
    TooLong {
        /// The move, 0-based.
        index: usize,
        /// The samples it would take (`None`: more than 10^12).
        samples: Option<usize>,
        /// The most a motion may have.
        most: usize,
    },
}

/// How one compiled segment moves, per unit of its distance.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    Hold,
    Cubic,
    Quintic,
    Trapezoid(Trapezoid),
}

/// A compiled move: global-to-the-programme samples `start..=start + samples`.
#[derive(Debug, Clone, PartialEq)]
struct Segment {
    start: usize,
    samples: usize,
    from: Pose,
    to: Pose,
    shape: Shape,
}

impl Segment {
    /// Fraction of the distance covered at local time `t` in `[0, samples]`.
    fn fraction(&self, t: f64) -> f64 {
        let n = to_f64(self.samples.max(1));
        let u = (t / n).clamp(0.0, 1.0);
        match self.shape {
            Shape::Hold => 0.0,
            Shape::Cubic => u * u * (3.0 - 2.0 * u),
            Shape::Quintic => u * u * u * (10.0 + u * (-15.0 + 6.0 * u)),
            Shape::Trapezoid(p) => p.fraction(t),
        }
    }

    /// d(fraction)/dt at local time `t` (per sample).
    fn rate(&self, t: f64) -> f64 {
        let n = to_f64(self.samples.max(1));
        let u = (t / n).clamp(0.0, 1.0);
        match self.shape {
            Shape::Hold => 0.0,
            Shape::Cubic => 6.0 * u * (1.0 - u) / n,
            Shape::Quintic => 30.0 * u * u * (1.0 - u) * (1.0 - u) / n,
            Shape::Trapezoid(p) => p.rate(t),
        }
    }

    fn pose(&self, t: f64) -> Pose {
        if t >= to_f64(self.samples) {
            return self.to;
        }
        let f = self.fraction(t);
        Pose::from_fn(self.from.len(), |j| {
            self.from[j] + (self.to[j] - self.from[j]) * f
        })
    }
}

/// A programme: the moves as written and their compiled timing.
#[derive(Debug, Clone, PartialEq)]
pub struct Programme {
    from_deg: Pose,
    moves: Vec<Move>,
    /// Seconds per sample, when the scenario gives it (trapezoidal moves need it).
    period_s: Option<f64>,
    segments: Vec<Segment>,
}

impl Programme {
    /// Compiles `moves` from `from_deg`.
    ///
    /// # Errors
    /// A trapezoidal move without `period_s`, or with limits that are not positive.
    pub fn new(
        from_deg: Pose,
        moves: Vec<Move>,
        period_s: Option<f64>,
    ) -> Result<Self, ProgrammeError> {
        let mut segments = Vec::with_capacity(moves.len());
        let mut at = from_deg;
        let mut start = 0_usize;
        for (index, m) in moves.iter().enumerate() {
            let (to, samples, shape) = match m {
                Move::To {
                    to_deg,
                    samples,
                    profile,
                } => (
                    *to_deg,
                    *samples,
                    match profile {
                        Profile::Cubic => Shape::Cubic,
                        Profile::Quintic => Shape::Quintic,
                    },
                ),
                Move::Wait { samples } => (at, *samples, Shape::Hold),
                Move::Trapezoidal {
                    to_deg,
                    max_speed_deg_s,
                    max_accel_deg_s2,
                } => {
                    let period = period_s.ok_or(ProgrammeError::NoPeriod { index })?;
                    let distance = at
                        .iter()
                        .zip(to_deg.iter())
                        .map(|(a, b)| (b - a).abs())
                        .fold(0.0, f64::max);
                    let (speed, accel) =
                        (max_speed_deg_s * period, max_accel_deg_s2 * period * period);
                    let positive = |x: f64| x.is_finite() && x > 0.0;
                    if !positive(speed) || !positive(accel) {
                        return Err(ProgrammeError::BadLimits { index });
                    }
                    let most = crate::input::limits::MAX_CSV_ROWS;
                    let p = Trapezoid::fastest(distance, speed, accel)
                        .filter(|p| p.samples <= most)
                        .ok_or_else(|| ProgrammeError::TooLong {
                            index,
                            samples: Trapezoid::fastest(distance, speed, accel).map(|p| p.samples),
                            most,
                        })?;
                    (*to_deg, p.samples, Shape::Trapezoid(p))
                }
            };
            segments.push(Segment {
                start,
                samples,
                from: at,
                to,
                shape,
            });
            start = start.saturating_add(samples);
            at = to;
        }
        Ok(Self {
            from_deg,
            moves,
            period_s,
            segments,
        })
    }

    /// The start pose.
    #[must_use]
    pub fn from_deg(&self) -> Pose {
        self.from_deg
    }

    /// The moves as written.
    #[must_use]
    pub fn moves(&self) -> &[Move] {
        &self.moves
    }

    /// The sampling period it was compiled with.
    #[must_use]
    pub fn period_s(&self) -> Option<f64> {
        self.period_s
    }

    /// Each move's duration in samples, as compiled (trapezoidal moves timed).
    #[must_use]
    pub fn move_samples(&self) -> Vec<usize> {
        self.segments.iter().map(|s| s.samples).collect()
    }

    /// Joints.
    #[must_use]
    pub fn joints(&self) -> usize {
        self.from_deg.len()
    }

    /// Total duration, samples.
    #[must_use]
    pub fn duration(&self) -> usize {
        self.segments.last().map_or(0, |s| s.start + s.samples)
    }

    /// The segment holding local time `t` (the last one that starts at or before it).
    fn segment_at(&self, t: f64) -> Option<&Segment> {
        let k = self.segments.partition_point(|s| to_f64(s.start) <= t);
        self.segments.get(..k)?.last()
    }

    /// The pose at local time `t` (samples), clamped to `[0, T]`; each via point exactly.
    #[must_use]
    pub fn pose_at_time(&self, t: f64) -> Pose {
        let t = if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, to_f64(self.duration()))
        };
        match self.segment_at(t) {
            Some(seg) => seg.pose(t - to_f64(seg.start)),
            None => self.from_deg,
        }
    }

    /// The largest speed of `joint` over local `[s, s + 1]`, degrees per sample: each profile's
    /// speed rises to the middle of its move and falls after it, so the largest is at the point
    /// of the interval nearest the middle.
    #[must_use]
    pub fn max_speed_deg(&self, joint: usize, s: usize) -> f64 {
        let lo = to_f64(s);
        let Some(seg) = self
            .segments
            .iter()
            .find(|g| g.start <= s && s < g.start + g.samples)
        else {
            return 0.0;
        };
        let (Some(a), Some(b)) = (seg.from.get(joint), seg.to.get(joint)) else {
            return 0.0;
        };
        let local = lo - to_f64(seg.start);
        let mid = to_f64(seg.samples) / 2.0;
        let t = mid.clamp(local, local + 1.0);
        (b - a).abs() * seg.rate(t)
    }

    /// Every local sample at which the robot is at rest: the start, every via point, every
    /// sample of a wait, and the end.
    #[must_use]
    pub fn rest_samples(&self) -> Vec<usize> {
        let mut out = vec![0];
        for seg in &self.segments {
            let range = match seg.shape {
                Shape::Hold => seg.start..=seg.start + seg.samples,
                _ => seg.start + seg.samples..=seg.start + seg.samples,
            };
            for s in range {
                if out.last() != Some(&s) {
                    out.push(s);
                }
            }
        }
        out
    }

    /// The via points: the runs of rest samples, in order (0 = the start).
    #[must_use]
    pub fn via_points(&self) -> Vec<ViaPoint> {
        super::runs(&self.rest_samples())
    }

    /// The programme with `extra` samples of wait inserted after local sample `after`, which
    /// must be a rest sample (otherwise the programme is returned unchanged). A wait at the
    /// start comes first; elsewhere it follows the move or wait that ends at or holds `after`.
    #[must_use]
    pub fn with_wait(&self, after: usize, extra: usize) -> Self {
        if extra == 0 || !self.rest_samples().contains(&after) {
            return self.clone();
        }
        // The index of the first move that starts at or after `after`.
        let index = self
            .segments
            .iter()
            .position(|s| s.start >= after)
            .unwrap_or(self.segments.len());
        let mut moves = self.moves.clone();
        moves.insert(index, Move::Wait { samples: extra });
        Self::new(self.from_deg, moves, self.period_s).unwrap_or_else(|_| self.clone())
    }
}

/// The trapezoid module's profile is re-exported for tests and the README.
pub use trapezoid::Trapezoid as TrapezoidProfile;
