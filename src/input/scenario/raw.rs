//! The scenario file as serde reads it: plain types, unknown keys refused.

use serde::{Deserialize, Serialize};

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    pub name: String,
    /// Wider than any TOML integer, so that every whole number reaches the range check and
    /// its message (18446744073709551615 included).
    /// Optional when every motion carries its own duration (programmes, CSVs).
    pub samples: Option<i128>,
    /// Seconds per sample (needed by trapezoidal moves and timed logs).
    pub period_s: Option<f64>,
    pub margin_mm: f64,
    pub delayed_robot: Option<RawRobotRef>,
    pub max_delay: Option<i128>,
    pub substeps: Option<i128>,
    /// Folders searched for URDF `package://` meshes, relative to the scenario file.
    pub package_paths: Option<Vec<String>>,
    /// Volume pairs of two robots never checked: `[["robot 1/base_link", "robot 2/base_link"]]`,
    /// each side a robot name and one of its volumes' names or links.
    pub ignore_pairs: Option<Vec<Vec<String>>>,
    pub robot: Vec<RawRobot>,
}

/// A robot named by 1-based index or by name.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum RawRobotRef {
    Index(i128),
    Name(String),
}

/// Written by hand so that a value of the wrong type (`delayed_robot = 1.5`) says what is
/// expected, instead of serde's "data did not match any variant of untagged enum".
impl<'de> Deserialize<'de> for RawRobotRef {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct RobotRefVisitor;

        impl serde::de::Visitor<'_> for RobotRefVisitor {
            type Value = RawRobotRef;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a robot number (1 is the first [[robot]]) or a robot name")
            }

            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<RawRobotRef, E> {
                Ok(RawRobotRef::Index(i128::from(v)))
            }

            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<RawRobotRef, E> {
                Ok(RawRobotRef::Index(i128::from(v)))
            }

            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<RawRobotRef, E> {
                Ok(RawRobotRef::Name(v.to_owned()))
            }
        }

        deserializer.deserialize_any(RobotRefVisitor)
    }
}

/// One `[[robot]]` table.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRobot {
    pub name: String,
    pub model: String,
    /// Fixed-length lists are read as plain values, so that their length is checked first.
    pub base_mm: Vec<toml::Value>,
    pub base_yaw_deg: Option<f64>,
    /// `tight` (the default) or `single`: which collision volumes a URDF arm gets.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<String>,
    /// A `.xacro` model's arguments (`$(arg name)`), as `xacro name:=value` takes them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xacro_args: Option<std::collections::BTreeMap<String, toml::Value>>,
    pub motion: RawMotion,
}

/// A robot's `[robot.motion]` table; which keys apply depends on `kind`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawMotion {
    pub kind: String,
    pub from_deg: Option<Vec<toml::Value>>,
    pub to_deg: Option<Vec<toml::Value>>,
    pub coefficients: Option<Vec<Vec<toml::Value>>>,
    pub csv: Option<String>,
    /// A programme's moves.
    pub moves: Option<Vec<RawMove>>,
    /// A timed log's time column (seconds), by header name.
    pub time_column: Option<String>,
    /// A log's samples where every joint is slower than this are rest points.
    pub rest_speed_deg_s: Option<f64>,
    /// A ROS 2 motion's file: a rosbag2 folder, a `.mcap` or `.db3` (`ros2_bag`), or a
    /// `JointTrajectory` YAML or JSON (`joint_trajectory`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// A bag's topic.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub topic: Option<String>,
    /// The file names this robot's joints `<joint_prefix><joint>`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_prefix: Option<String>,
    /// A bag's window: seconds from its first message.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_s: Option<f64>,
    /// A bag's window: seconds from its first message.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to_s: Option<f64>,
}

/// One move of a programme: `{ to_deg, samples, profile }`, `{ wait }` or
/// `{ to_deg, max_speed_deg_s, max_accel_deg_s2 }`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawMove {
    pub to_deg: Option<Vec<toml::Value>>,
    pub samples: Option<i128>,
    pub profile: Option<String>,
    pub wait: Option<i128>,
    pub max_speed_deg_s: Option<f64>,
    pub max_accel_deg_s2: Option<f64>,
}
