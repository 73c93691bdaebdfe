//! Scenarios: a work cell of robots, their bases and their motions.
//!
//! - [`raw`]: the TOML file as serde reads it, unknown keys refused.
//! - [`validate`]: turning the raw file into a checked [`Scenario`], with clear errors.
//! - [`csv`]: reading `samples` motions from CSV files.
//! - [`builtin`]: the embedded default scenario (the paper's simulation 1, literal reading).

pub mod builtin;
pub mod csv;
pub mod raw;
pub mod validate;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::{InputError, read_text};
use crate::model::RobotModel;
use crate::motion::{Motion, PoseDeg};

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
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Scenario name.
    pub name: String,
    /// T, the motion time in sampling periods.
    pub samples: usize,
    /// Margin added to the radii, mm (the paper's Margin).
    pub margin_mm: f64,
    /// 0-based index of the robot whose start is delayed.
    pub delayed_robot: usize,
    /// The file left the choice to the planner (`delayed_robot` absent or `"auto"`): the robot
    /// whose minimal delay is smaller waits (see [`crate::wait::choose_waiting_robot`]).
    pub choose_waiting_robot: bool,
    /// Extra evenly spaced instants checked inside each sampling period (0: samples only).
    pub substeps: usize,
    /// Largest delay the searches try, in samples.
    pub max_delay: usize,
    /// The robots, at least two.
    pub robots: Vec<Robot>,
    /// The file it was read from, if any (None for the built-in default).
    pub source: Option<PathBuf>,
}

impl Scenario {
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
            for (j, joint) in robot.model.joints.iter().enumerate() {
                let hit = (0..=robot.motion.duration())
                    .map(|s| (s, robot.motion.pose_deg(s)[j]))
                    .find(|&(_, v)| !joint.in_range(v));
                if let Some((sample, value_deg)) = hit {
                    out.push(RangeWarning {
                        robot: r,
                        joint: j,
                        sample,
                        value_deg,
                        range_deg: joint.range_deg,
                    });
                }
            }
        }
        out
    }

    /// The robot's pose at global sample `k` when it starts `delay` samples late.
    #[must_use]
    pub fn pose_at(&self, robot: usize, delay: usize, k: usize) -> PoseDeg {
        self.robots
            .get(robot)
            .map_or([0.0; 6], |r| r.motion.pose_deg(k.saturating_sub(delay)))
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

impl RangeWarning {
    /// The warning as a sentence, with 1-based robot and joint numbers.
    #[must_use]
    pub fn describe(&self, scenario: &Scenario) -> String {
        let name = scenario
            .robots
            .get(self.robot)
            .map_or("?", |r| r.name.as_str());
        format!(
            "{name}: θ{} = {} at sample {} is outside its range {}..{}",
            self.joint + 1,
            crate::programme::format_number((self.value_deg * 100.0).round() / 100.0),
            self.sample,
            self.range_deg[0],
            self.range_deg[1]
        )
    }
}
