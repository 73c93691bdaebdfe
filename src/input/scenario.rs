//! Scenarios: a work cell of robots, their bases and their motions.
//!
//! - [`raw`]: the TOML file as serde reads it, unknown keys refused.
//! - [`validate`]: turning the raw file into a checked [`Scenario`], with clear errors.
//! - [`csv`]: reading `samples` motions from CSV files.
//! - [`builtin`]: the embedded default scenario (the paper's simulation 1, literal reading).

pub mod builtin;
pub mod csv;
pub mod raw;
pub mod timed_log;
pub mod validate;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::input::error::InputError;
use crate::input::file_read::read_text;
use crate::input::model::RobotModel;
use crate::input::motion::{Motion, PoseDeg};

pub use validate::parse_scenario;

/// One robot placed in the cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Unique name within the scenario.
    pub name: String,
    /// The model reference as written: a built-in name or a path relative to the scenario file.
    pub model_ref: String,
    /// The resolved model.
    pub model: Arc<RobotModel>,
    /// Base position in the world, mm.
    pub base_mm: Vector3<f64>,
    /// Base rotation about world z, degrees.
    pub base_yaw_deg: f64,
    /// The programmed motion.
    pub motion: Motion,
    /// What a ROS 2 motion's file put before each joint name (`left_`); empty otherwise.
    /// Exports to ROS name the joints with it again.
    pub joint_prefix: String,
}

impl Robot {
    /// The base frame's pose in the world.
    #[must_use]
    pub fn world_from_base(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.base_mm),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.base_yaw_deg.to_radians()),
        )
    }
}

/// A joint value outside its range: reported, not refused (the paper's Table 1 uses θ1 = ±180).
#[derive(Debug, Clone, PartialEq)]
pub struct RangeWarning {
    /// 0-based robot index.
    pub robot: usize,
    /// 0-based joint index.
    pub joint: usize,
    /// First local sample where the joint leaves its range.
    pub sample: usize,
    /// The value there, degrees.
    pub value_deg: f64,
    /// The joint's range, degrees.
    pub range_deg: [f64; 2],
    /// The farthest the joint goes outside its range over the whole motion, degrees.
    pub worst_excess_deg: f64,
    /// The local sample of that farthest value.
    pub worst_sample: usize,
}

/// Beyond this excess over a joint's range (one full turn) a motion has run away.
pub const RUNAWAY_EXCESS_DEG: f64 = 360.0;

impl RangeWarning {
    /// Whether the joint leaves its range by more than a turn: a motion that has run away
    /// (such as a cubic fitted over 50 samples evaluated over 5,000), not a small overshoot.
    #[must_use]
    pub fn runaway(&self) -> bool {
        self.worst_excess_deg > RUNAWAY_EXCESS_DEG || self.worst_excess_deg.is_nan()
    }
}

/// Which robot waits at its start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DelayedRobot {
    /// The file left the choice to the planner (`delayed_robot` absent or `"auto"`): the
    /// analysis picks the robot with the shorter wait ([`crate::plan::search::waiting_robot`]). The
    /// choice is the analysis's, never written back here.
    Auto,
    /// This robot (0-based), as the file, a flag or the user chose.
    Fixed(usize),
}

impl DelayedRobot {
    /// The robot, when one was chosen.
    #[must_use]
    pub fn fixed(self) -> Option<usize> {
        match self {
            Self::Auto => None,
            Self::Fixed(r) => Some(r),
        }
    }
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Scenario name.
    pub name: String,
    /// T, the motion time in sampling periods (the longest motion when the file leaves it out).
    pub samples: usize,
    /// Seconds per sample, when the file gives it.
    pub period_s: Option<f64>,
    /// Warnings from reading the motions (timed logs: ignored columns, resampling).
    pub load_warnings: Vec<String>,
    /// Margin added to the radii, mm (the paper's Margin).
    pub margin_mm: f64,
    /// The robot whose start is delayed, or the planner's choice.
    pub delayed_robot: DelayedRobot,
    /// Extra evenly spaced instants checked inside each sampling period (0: samples only).
    pub substeps: usize,
    /// Largest delay the searches try, in samples.
    pub max_delay: usize,
    /// The robots, at least two.
    pub robots: Vec<Robot>,
    /// Volume pairs never checked (`ignore_pairs`): `(robot a, volume a, robot b, volume b)`,
    /// robot a before robot b, sorted.
    pub ignore_pairs: Vec<(usize, usize, usize, usize)>,
    /// The file it was read from, if any (None for the built-in default).
    pub source: Option<PathBuf>,
}

impl Scenario {
    /// Whether volume `va` of robot `ra` against volume `vb` of robot `rb` is never checked.
    #[must_use]
    pub fn ignored(&self, ra: usize, va: usize, rb: usize, vb: usize) -> bool {
        is_ignored(&self.ignore_pairs, ra, va, rb, vb)
    }

    /// Reads and validates a scenario file.
    ///
    /// # Errors
    /// Any [`InputError`]: unreadable file, TOML syntax, a bad value, a broken model or CSV.
    pub fn load(path: &Path) -> Result<Self, InputError> {
        let text = read_text(path)?;
        parse_scenario(path, &text)
    }

    /// Joint values outside their ranges, the first sample per robot and joint.
    #[must_use]
    pub fn range_warnings(&self) -> Vec<RangeWarning> {
        let mut out = Vec::new();
        for (r, robot) in self.robots.iter().enumerate() {
            let mut first: Vec<Option<(usize, f64)>> = vec![None; robot.model.joints.len()];
            let mut worst: Vec<(f64, usize)> = vec![(0.0, 0); robot.model.joints.len()];
            for s in 0..=robot.motion.duration() {
                let pose = robot.motion.pose_deg(s);
                for (j, joint) in robot.model.joints.iter().enumerate() {
                    let v = pose.get(j).copied().unwrap_or(0.0);
                    if joint.in_range(v) {
                        continue;
                    }
                    let [lo, hi] = joint.range_deg;
                    // NaN counts as the worst excess of all.
                    let excess = if v < lo { lo - v } else { v - hi };
                    let excess = if excess.is_nan() {
                        f64::INFINITY
                    } else {
                        excess
                    };
                    if let Some(slot) = first.get_mut(j) {
                        slot.get_or_insert((s, v));
                    }
                    if let Some(w) = worst.get_mut(j)
                        && excess > w.0
                    {
                        *w = (excess, s);
                    }
                }
            }
            for (j, joint) in robot.model.joints.iter().enumerate() {
                if let (Some(Some((sample, value_deg))), Some(&(excess, at))) =
                    (first.get(j), worst.get(j))
                {
                    out.push(RangeWarning {
                        robot: r,
                        joint: j,
                        sample: *sample,
                        value_deg: *value_deg,
                        range_deg: joint.range_deg,
                        worst_excess_deg: excess,
                        worst_sample: at,
                    });
                }
            }
        }
        out
    }

    /// The robot's pose at global sample `k` when it starts `delay` samples late.
    #[must_use]
    pub fn pose_at(&self, robot: usize, delay: usize, k: usize) -> PoseDeg {
        self.robots.get(robot).map_or_else(
            || PoseDeg::zeros(0),
            |r| r.motion.pose_deg(k.saturating_sub(delay)),
        )
    }

    /// The longest motion, in samples.
    #[must_use]
    pub fn longest_motion(&self) -> usize {
        self.robots
            .iter()
            .map(|r| r.motion.duration())
            .max()
            .unwrap_or(0)
    }
}

/// Whether `(ra, va)` against `(rb, vb)`, in either order, is in `pairs` (sorted, robot a first).
#[must_use]
pub fn is_ignored(
    pairs: &[(usize, usize, usize, usize)],
    ra: usize,
    va: usize,
    rb: usize,
    vb: usize,
) -> bool {
    if pairs.is_empty() {
        return false;
    }
    let key = if ra <= rb {
        (ra, va, rb, vb)
    } else {
        (rb, vb, ra, va)
    };
    pairs.binary_search(&key).is_ok()
}
