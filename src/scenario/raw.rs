//! The scenario file as serde reads it: plain types, unknown keys refused.

use serde::{Deserialize, Serialize};

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    pub name: String,
    pub samples: i64,
    pub margin_mm: f64,
    pub delayed_robot: Option<RawRobotRef>,
    pub max_delay: Option<i64>,
    pub robot: Vec<RawRobot>,
}

/// A robot named by 1-based index or by name.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(untagged)]
pub enum RawRobotRef {
    Index(i64),
    Name(String),
}

/// One `[[robot]]` table.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRobot {
    pub name: String,
    pub model: String,
    pub base_mm: Vec<f64>,
    pub base_yaw_deg: Option<f64>,
    pub motion: RawMotion,
}

/// A robot's `[robot.motion]` table; which keys apply depends on `kind`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawMotion {
    pub kind: String,
    pub from_deg: Option<Vec<f64>>,
    pub to_deg: Option<Vec<f64>>,
    pub coefficients: Option<Vec<Vec<f64>>>,
    pub csv: Option<String>,
}
