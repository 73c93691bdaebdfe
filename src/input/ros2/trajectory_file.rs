//! A `JointTrajectory` as a file: YAML as `ros2 topic echo` prints it (a FollowJointTrajectory
//! goal's `trajectory:` too), or JSON with the same keys.
//!
//! `time_from_start` is `{sec, nanosec}` or a number of seconds. Written files are YAML in the
//! echo layout, numbers written so that they read back exactly and always as floats (`1.0`,
//! `1.0e-7`: PyYAML reads `1e-7` as text, and ROS 2's Python messages refuse integers in
//! `float64[]`).

use std::fmt::Write as _;
use std::path::Path;

use serde::Deserialize;

use super::Ros2Error;
use super::msgs::{JointTrajectory, TrajectoryPoint};

#[derive(Debug, Deserialize)]
struct FileTrajectory {
    #[serde(default)]
    header: Option<FileHeader>,
    joint_names: Vec<String>,
    points: Vec<FilePoint>,
}

#[derive(Debug, Deserialize)]
struct FileHeader {
    #[serde(default)]
    stamp: Option<FileTime>,
}

#[derive(Debug, Deserialize)]
struct FilePoint {
    positions: Vec<f64>,
    #[serde(default)]
    velocities: Vec<f64>,
    #[serde(default)]
    accelerations: Vec<f64>,
    time_from_start: FileTime,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum FileTime {
    Parts { sec: i64, nanosec: i64 },
    Seconds(f64),
}

impl FileTime {
    #[allow(clippy::cast_possible_truncation)]
    fn ns(&self) -> Option<i64> {
        match *self {
            Self::Parts { sec, nanosec } => sec
                .checked_mul(1_000_000_000)
                .and_then(|s| s.checked_add(nanosec)),
            Self::Seconds(s) if s.is_finite() && s.abs() < 9e9 => Some((s * 1e9).round() as i64),
            Self::Seconds(_) => None,
        }
    }
}

/// Either the trajectory itself or a goal holding it.
#[derive(Debug, Deserialize)]
struct Goal {
    trajectory: FileTrajectory,
}

/// Reads a trajectory file (`.json` as JSON, anything else as YAML).
///
/// # Errors
/// The file cannot be read or parsed (line and column given), holds more than one
/// trajectory, or a time is out of range.
pub fn read_trajectory_file(file: &Path) -> Result<JointTrajectory, Ros2Error> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| Ros2Error::file(file, format!("cannot read: {e}")))?;
    parse_trajectory(file, &text)
}

/// As [`read_trajectory_file`], from text.
///
/// # Errors
/// As [`read_trajectory_file`].
pub fn parse_trajectory(file: &Path, text: &str) -> Result<JointTrajectory, Ros2Error> {
    let bad = |m: String| Ros2Error::file(file, m);
    let is_json = file
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let goal_like = text
        .lines()
        .any(|l| l.starts_with("trajectory:") || l.trim_start().starts_with("{\"trajectory\""));
    let raw: FileTrajectory = if is_json {
        let parsed = if goal_like {
            serde_json::from_str::<Goal>(text).map(|g| g.trajectory)
        } else {
            serde_json::from_str::<FileTrajectory>(text)
        };
        parsed.map_err(|e| bad(format!("not a JointTrajectory: {e}")))?
    } else {
        // `ros2 topic echo` ends each message with `---`: one document with content is read,
        // from its own lines so that the parser's line numbers are the file's.
        let mut docs: Vec<(usize, usize)> = Vec::new();
        let mut start = 0usize;
        let mut offset = 0usize;
        for line in text.split_inclusive('\n') {
            let t = line.trim_end();
            if t == "---" || t.starts_with("--- ") || t == "..." {
                docs.push((start, offset));
                start = offset + line.len();
            }
            offset += line.len();
        }
        docs.push((start, text.len()));
        let has_content = |(a, b): &(usize, usize)| {
            text.get(*a..*b).is_some_and(|d| {
                d.lines()
                    .any(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
            })
        };
        let filled: Vec<(usize, usize)> = docs.into_iter().filter(has_content).collect();
        if filled.len() > 1 {
            return Err(bad(format!(
                "{} trajectories (YAML documents); keep the one to use",
                filled.len()
            )));
        }
        // Blank lines in place of the documents before it keep the line numbers.
        let doc = filled.first().map_or(String::new(), |&(a, b)| {
            let before = text.get(..a).map_or(0, |t| t.matches('\n').count());
            format!("{}{}", "\n".repeat(before), text.get(a..b).unwrap_or(""))
        });
        let parsed = if goal_like {
            serde_norway::from_str::<Goal>(&doc).map(|g| g.trajectory)
        } else {
            serde_norway::from_str::<FileTrajectory>(&doc)
        };
        parsed.map_err(|e| bad(format!("not a JointTrajectory: {e}")))?
    };
    let mut points = Vec::with_capacity(raw.points.len());
    for (i, p) in raw.points.into_iter().enumerate() {
        let Some(t) = p.time_from_start.ns() else {
            return Err(bad(format!("points[{i}].time_from_start is out of range")));
        };
        points.push(TrajectoryPoint {
            positions: p.positions,
            velocities: p.velocities,
            accelerations: p.accelerations,
            time_from_start_ns: t,
        });
    }
    Ok(JointTrajectory {
        stamp_ns: raw
            .header
            .and_then(|h| h.stamp)
            .and_then(|s| s.ns())
            .unwrap_or(0),
        joint_names: raw.joint_names,
        points,
    })
}

/// A float as YAML 1.1 and 1.2 both read it back exactly, as a float.
#[must_use]
pub fn yaml_float(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_nan() {
            ".nan".into()
        } else if v > 0.0 {
            ".inf".into()
        } else {
            "-.inf".into()
        };
    }
    let s = format!("{v:?}");
    match s.split_once('e') {
        None => s,
        Some((mantissa, exp)) => {
            let mantissa = if mantissa.contains('.') {
                mantissa.to_owned()
            } else {
                format!("{mantissa}.0")
            };
            let exp = if exp.starts_with('-') {
                exp.to_owned()
            } else {
                format!("+{exp}")
            };
            format!("{mantissa}e{exp}")
        }
    }
}

fn yaml_string(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '/')
        && !s.chars().next().is_some_and(|c| c.is_ascii_digit());
    if plain {
        s.to_owned()
    } else {
        format!("'{}'", s.replace('\'', "''"))
    }
}

fn write_time(out: &mut String, indent: &str, ns: i64) {
    let _ = writeln!(out, "{indent}  sec: {}", ns.div_euclid(1_000_000_000));
    let _ = writeln!(out, "{indent}  nanosec: {}", ns.rem_euclid(1_000_000_000));
}

/// `lead` opens the key's line (`- ` for a point's first key); items are indented two spaces.
fn write_list(out: &mut String, lead: &str, key: &str, values: &[f64]) {
    if values.is_empty() {
        let _ = writeln!(out, "{lead}{key}: []");
        return;
    }
    let _ = writeln!(out, "{lead}{key}:");
    for &v in values {
        let _ = writeln!(out, "  - {}", yaml_float(v));
    }
}

/// The trajectory as YAML in `ros2 topic echo`'s layout.
#[must_use]
pub fn to_yaml(t: &JointTrajectory) -> String {
    let mut out = String::new();
    out.push_str("header:\n  stamp:\n");
    write_time(&mut out, "  ", t.stamp_ns);
    out.push_str("  frame_id: ''\njoint_names:\n");
    for n in &t.joint_names {
        let _ = writeln!(out, "- {}", yaml_string(n));
    }
    if t.points.is_empty() {
        out.push_str("points: []\n");
    } else {
        out.push_str("points:\n");
    }
    for p in &t.points {
        write_list(&mut out, "- ", "positions", &p.positions);
        write_list(&mut out, "  ", "velocities", &p.velocities);
        write_list(&mut out, "  ", "accelerations", &p.accelerations);
        out.push_str("  effort: []\n  time_from_start:\n");
        write_time(&mut out, "  ", p.time_from_start_ns);
    }
    out
}
