//! ROS 2 files read and written directly, without a ROS installation.
//!
//! - [`cdr`]: the CDR primitives of ROS 2 messages, every length bounded by the bytes left.
//! - [`msgs`]: `JointState`, `JointTrajectory` and `FollowJointTrajectory` feedback, decoded
//!   and encoded.
//! - [`bag`]: rosbag2 bags: MCAP (zstd, lz4) or SQLite 3 (`.db3`), with or without
//!   `metadata.yaml`.
//! - [`stream`]: joint-state streams matched to a model's joints and resampled to the
//!   scenario's period.
//! - [`trajectory`]: `JointTrajectory` points interpolated as ros2_control's
//!   joint_trajectory_controller does (linear, cubic Hermite, quintic), then sampled.
//! - [`trajectory_file`]: a `JointTrajectory` as YAML (what `ros2 topic echo` prints) or JSON,
//!   read and written.
//! - [`mcap_out`]: joint-state streams written as one MCAP file, one topic per robot.
//! - [`info`]: what `workcell bag` lists: topics, types, counts, span and joint names.
//! - [`xacro`]: `.urdf.xacro` models expanded in process.

pub mod bag;
pub mod cdr;
pub mod info;
pub mod mcap_out;
pub mod msgs;
pub mod stream;
pub mod trajectory;
pub mod trajectory_file;
pub mod xacro;

use std::fmt;
use std::path::{Path, PathBuf};

use crate::input::error::{quoted, show_path};

/// A ROS 2 file that cannot be used: the file, the topic (when there is one) and what is
/// wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Ros2Error {
    /// The file (or bag folder).
    pub file: PathBuf,
    /// The topic, when the error is about one.
    pub topic: Option<String>,
    /// What is wrong, in words.
    pub message: String,
}

impl Ros2Error {
    /// An error about a file.
    #[must_use]
    pub fn file(file: &Path, message: String) -> Self {
        Self {
            file: file.to_path_buf(),
            topic: None,
            message,
        }
    }

    /// An error about one topic of a bag.
    #[must_use]
    pub fn topic(file: &Path, topic: &str, message: String) -> Self {
        Self {
            file: file.to_path_buf(),
            topic: Some(topic.to_owned()),
            message,
        }
    }

    /// The message without the file: `topic '/joint_states': ...`.
    #[must_use]
    pub fn detail(&self) -> String {
        match &self.topic {
            Some(t) => format!("topic {}: {}", quoted(t), self.message),
            None => self.message.clone(),
        }
    }
}

impl fmt::Display for Ros2Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", show_path(&self.file), self.detail())
    }
}

impl std::error::Error for Ros2Error {}

/// A model joint as the readers match it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JointSpec {
    /// The model's name for it (the bag names it with the prefix in front).
    pub name: String,
    /// A sliding joint: metres in ROS, mm in workcell; otherwise radians and degrees.
    pub prismatic: bool,
}

impl JointSpec {
    /// A ROS value (rad, m) in workcell's units (deg, mm).
    #[must_use]
    pub fn from_ros(&self, v: f64) -> f64 {
        if self.prismatic {
            v * 1000.0
        } else {
            v.to_degrees()
        }
    }

    /// A workcell value (deg, mm) in ROS units (rad, m).
    #[must_use]
    pub fn to_ros(&self, v: f64) -> f64 {
        if self.prismatic {
            v / 1000.0
        } else {
            v.to_radians()
        }
    }
}

/// A model's joints as ROS 2 files name and measure them.
#[must_use]
pub fn joint_specs(model: &crate::input::model::RobotModel) -> Vec<JointSpec> {
    model
        .joints
        .iter()
        .map(|j| JointSpec {
            name: j.name.clone(),
            prismatic: j.kind == crate::input::model::chain::JointKind::Prismatic,
        })
        .collect()
}

/// Motion samples read from a ROS 2 file: one row per sample of the period, in workcell's
/// units, the model's joint order.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampled {
    /// One row per sample, one value per joint (degrees, mm).
    pub rows: Vec<Vec<f64>>,
    /// What was done on the way (resampling, ignored joints, gaps), in words.
    pub warnings: Vec<String>,
}

/// Seconds, for messages.
pub(crate) fn secs(ns: i64) -> String {
    #[allow(clippy::cast_precision_loss)]
    let s = ns as f64 / 1e9;
    crate::kernel::format::format_number(s)
}
