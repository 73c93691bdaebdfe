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
