//! What a controller needs: each robot's pose at every global sample of a retimed plan (a start
//! delay, or holds at via points), as CSV, and the retimed scenario as programmes with the
//! waits inserted.
//!
//! A CSV has the header `sample`, then `time_s` when the scenario has a `period_s`, then the
//! model's joint names; one row per global sample `0..=makespan`. Angles are written with the
//! shortest text that reads back to the same number, so a CSV read back as a `samples` motion
//! (`time_column = "time_s"`, or its header names alone) has exactly the exported poses.

use std::fmt::Write as _;

use toml_edit::{Array, DocumentMut, InlineTable, Item, Value};

use crate::input::motion::Motion;
use crate::input::scenario::Scenario;
use crate::kernel::pose::Pose;

/// One robot's retiming: its own sample at every global sample.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Retimed {
    /// Own sample at global sample `k` (index).
    pub own: Vec<usize>,
}

impl Retimed {
    /// Waits inserted: `(own sample, samples)` for each run where the robot stays at one own
    /// sample before its end.
    #[must_use]
    pub fn waits(&self, duration: usize) -> Vec<(usize, usize)> {
        let mut out: Vec<(usize, usize)> = Vec::new();
        for w in self.own.windows(2) {
            if w[0] == w[1] && w[0] < duration {
                match out.last_mut() {
                    Some((s, n)) if *s == w[0] => *n += 1,
                    _ => out.push((w[0], 1)),
                }
            }
        }
        out
    }
}

/// The retiming of every robot by start delays: robot `r` starts `delays[r]` samples late;
/// all rows run to the last robot's end.
#[must_use]
pub fn by_delays(s: &Scenario, delays: &[usize]) -> Vec<Retimed> {
    let makespan = s
        .robots
        .iter()
        .enumerate()
        .map(|(r, x)| x.motion.duration() + delays.get(r).copied().unwrap_or(0))
        .max()
        .unwrap_or(0);
    s.robots
        .iter()
        .enumerate()
        .map(|(r, x)| {
            let d = delays.get(r).copied().unwrap_or(0);
            let t = x.motion.duration();
            Retimed {
                own: (0..=makespan).map(|k| k.saturating_sub(d).min(t)).collect(),
            }
        })
        .collect()
}

/// One robot's CSV.
#[must_use]
pub fn csv_text(s: &Scenario, r: usize, retimed: &Retimed) -> String {
    let mut o = String::new();
    let Some(robot) = s.robots.get(r) else {
        return o;
    };
    o.push_str("sample");
    if s.period_s.is_some() {
        o.push_str(",time_s");
    }
    for name in robot.model.joint_names() {
        let _ = write!(o, ",{name}");
    }
    o.push('\n');
    for (k, &own) in retimed.own.iter().enumerate() {
        let _ = write!(o, "{k}");
        if let Some(p) = s.period_s {
            let _ = write!(o, ",{}", crate::input::motion::to_f64(k) * p);
        }
        for v in robot.motion.pose_deg(own).iter() {
            let _ = write!(o, ",{v}");
        }
        o.push('\n');
    }
    o
}

/// A file name for a robot: its name with characters other than letters, digits, `-` and `_`
/// replaced by `_`, then `.csv`.
#[must_use]
pub fn csv_name(name: &str) -> String {
    let stem: String = name
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{stem}.csv")
}

/// Why a scenario cannot be written as programmes.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RetimeError {
    /// The scenario text is not TOML (it was read from it, so this is an internal mismatch).
    #[error("the scenario file is not TOML any more: {0}")]
    NotToml(String),
    /// A motion that no programme reproduces exactly.
    #[error(
        "--toml: the motion of robot '{robot}' is {kind}, which no programme reproduces \
         exactly; --toml writes programme and cubic motions (use --csv for this one)"
    )]
    NotAProgramme {
        /// Robot name.
        robot: String,
        /// Its kind.
        kind: &'static str,
    },
}

/// The scenario `source` with every robot's waits inserted as `{ wait = N }` moves: programmes
/// gain moves in place (the rest of the file, comments included, is kept as written); a cubic
/// motion becomes the programme of its one move. Robots without waits are left as they are.
///
/// # Errors
/// A polynomial or samples motion that needs a wait.
pub fn retimed_toml(
    s: &Scenario,
    source: &str,
    retimed: &[Retimed],
) -> Result<String, RetimeError> {
    let mut doc: DocumentMut = source
        .parse()
        .map_err(|e: toml_edit::TomlError| RetimeError::NotToml(e.to_string()))?;
    for (r, robot) in s.robots.iter().enumerate() {
        let Some(rt) = retimed.get(r) else { continue };
        let waits = rt.waits(robot.motion.duration());
        if waits.is_empty() {
            continue;
        }
        let Some(table) = doc
            .get_mut("robot")
            .and_then(Item::as_array_of_tables_mut)
            .and_then(|a| a.get_mut(r))
            .and_then(|t| t.get_mut("motion"))
            .and_then(Item::as_table_like_mut)
        else {
            continue;
        };
        match &robot.motion {
            Motion::Programme(p) => {
                // Insert from the last so that earlier indices stay right.
                let starts = move_starts(p);
                let Some(moves) = table.get_mut("moves").and_then(Item::as_array_mut) else {
                    continue;
                };
                for &(after, n) in waits.iter().rev() {
                    let index = starts
                        .iter()
                        .position(|&s| s >= after)
                        .unwrap_or(starts.len());
                    let mut wait = InlineTable::new();
                    wait.insert("wait", Value::from(to_i64(n)));
                    moves.insert(index, Value::InlineTable(wait));
                }
            }
            Motion::Cubic {
                from_deg,
                to_deg,
                samples,
            } => {
                // Only a start delay can apply to a cubic: its only rest before the end is 0.
                let mut moves = Array::new();
                for &(_, n) in &waits {
                    let mut wait = InlineTable::new();
                    wait.insert("wait", Value::from(to_i64(n)));
                    moves.push(Value::InlineTable(wait));
                }
                let mut mv = InlineTable::new();
                mv.insert("to_deg", Value::Array(pose_array(to_deg)));
                mv.insert("samples", Value::from(to_i64(*samples)));
                moves.push(Value::InlineTable(mv));
                table.remove("to_deg");
                table.insert("kind", Item::Value(Value::from("programme")));
                table.insert("from_deg", Item::Value(Value::Array(pose_array(from_deg))));
                table.insert("moves", Item::Value(Value::Array(moves)));
            }
            other => {
                return Err(RetimeError::NotAProgramme {
                    robot: robot.name.clone(),
                    kind: other.kind_name(),
                });
            }
        }
    }
    Ok(doc.to_string())
}

/// The first own sample of each move.
fn move_starts(p: &crate::input::motion::Programme) -> Vec<usize> {
    let mut at = 0;
    p.move_samples()
        .into_iter()
        .map(|n| {
            let s = at;
            at += n;
            s
        })
        .collect()
}

fn pose_array(p: &Pose) -> Array {
    let mut a = Array::new();
    for v in p.iter() {
        a.push(*v);
    }
    a
}

fn to_i64(n: usize) -> i64 {
    i64::try_from(n).unwrap_or(i64::MAX)
}

/// A file stem for a robot: its name as [`csv_name`] makes it, without the extension.
#[must_use]
pub fn file_stem(name: &str) -> String {
    let mut stem = csv_name(name);
    stem.truncate(stem.len().saturating_sub(".csv".len()));
    stem
}

/// A ROS 2 topic name for a robot: `/<name>/joint_states`, the name's characters other than
/// ASCII letters, digits and `_` replaced by `_` (ROS names allow no others), and `_` put
/// first where it would start with a digit.
#[must_use]
pub fn ros_topic(name: &str) -> String {
    let mut stem: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if stem.is_empty() || stem.starts_with(|c: char| c.is_ascii_digit()) {
        stem.insert(0, '_');
    }
    format!("/{stem}/joint_states")
}

/// One robot's poses at every global sample of its retiming (degrees, mm).
fn rows_of(s: &Scenario, r: usize, retimed: &Retimed) -> Vec<Vec<f64>> {
    let Some(robot) = s.robots.get(r) else {
        return Vec::new();
    };
    retimed
        .own
        .iter()
        .map(|&own| robot.motion.pose_deg(own).iter().copied().collect())
        .collect()
}

/// One robot's plan as a ROS 2 `JointTrajectory`: one point per global sample (holds and the
/// start delay as points that hold still), positions in radians (metres), `time_from_start`
/// = sample × `period_s`, joints named as the model names them, with the motion's
/// `joint_prefix`.
#[must_use]
pub fn joint_trajectory(
    s: &Scenario,
    r: usize,
    retimed: &Retimed,
    period_s: f64,
) -> crate::input::ros2::msgs::JointTrajectory {
    let Some(robot) = s.robots.get(r) else {
        return crate::input::ros2::msgs::JointTrajectory::default();
    };
    let joints = crate::input::ros2::joint_specs(&robot.model);
    crate::input::ros2::trajectory::from_samples(
        &rows_of(s, r, retimed),
        &joints,
        &robot.joint_prefix,
        period_s,
    )
}

/// Every robot's plan as joint states, one MCAP topic per robot ([`ros_topic`]), stamped
/// sample × `period_s` from 0.
#[must_use]
pub fn mcap_topics(
    s: &Scenario,
    retimed: &[Retimed],
    period_s: f64,
) -> Vec<crate::input::ros2::mcap_out::OutTopic> {
    s.robots
        .iter()
        .zip(retimed)
        .enumerate()
        .map(|(r, (robot, rt))| {
            let t = joint_trajectory(s, r, rt, period_s);
            crate::input::ros2::mcap_out::OutTopic {
                topic: ros_topic(&robot.name),
                joint_names: t.joint_names,
                states: t
                    .points
                    .into_iter()
                    .map(|p| (p.time_from_start_ns, p.positions))
                    .collect(),
            }
        })
        .collect()
}
