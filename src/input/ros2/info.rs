//! What `workcell bag FILE` lists, so that a scenario can name what it reads: each topic's
//! type and message count, the bag's span, and the joint names of every topic the readers
//! take (joint states, trajectories, trajectory feedback).

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::Ros2Error;
use super::bag::read_bag;
use super::msgs::{JointStateRef, JointTrajectory, Kind};

/// One topic listed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TopicSummary {
    /// The topic's name.
    pub name: String,
    /// Its message type.
    #[serde(rename = "type")]
    pub type_name: String,
    /// Messages on it.
    pub count: u64,
    /// Whether `ros2_bag` motions read it.
    pub readable: bool,
    /// Its joint names, in order of first appearance (empty for other types).
    pub joint_names: Vec<String>,
    /// First and last message time (stamps, or receive times where zero), seconds from the
    /// bag's first message; `null` for other types.
    pub span_s: Option<[f64; 2]>,
}

/// A bag listed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BagSummary {
    /// `workcell.bag/1`.
    pub schema: &'static str,
    /// The path given.
    pub path: String,
    /// `mcap` or `sqlite3`.
    pub storage: &'static str,
    /// The files read.
    pub files: Vec<String>,
    /// The first receive time over the bag, ns since the epoch (or whatever clock recorded it).
    pub start_ns: Option<i64>,
    /// From the first to the last receive time, seconds.
    pub duration_s: f64,
    /// The topics, as the bag lists them.
    pub topics: Vec<TopicSummary>,
}

/// Lists a bag.
///
/// # Errors
/// The bag cannot be read, or a message of a readable topic is corrupt.
#[allow(clippy::cast_precision_loss)]
pub fn summarize(path: &Path) -> Result<BagSummary, Ros2Error> {
    let bag = read_bag(path, &|_, t| Kind::of(t).is_some())?;
    let origin = bag.span_ns.map_or(0, |(a, _)| a);
    let mut topics = Vec::new();
    for t in &bag.topics {
        let kind = Kind::of(&t.type_name).filter(|_| t.encoding == "cdr");
        let mut names: Vec<String> = Vec::new();
        let mut span: Option<(i64, i64)> = None;
        if let (Some(kind), Some(messages)) = (kind, bag.messages.get(&t.name)) {
            let mut js = JointStateRef::default();
            let mut last: Vec<String> = Vec::new();
            for i in 0..messages.len() {
                let Some((log, data)) = messages.get(i) else {
                    break;
                };
                let err = |e: &dyn std::fmt::Display| {
                    Ros2Error::topic(&bag.path, &t.name, format!("message {i}: {e}"))
                };
                let (stamp, these): (i64, Vec<String>) = if kind == Kind::JointTrajectory {
                    let tr = JointTrajectory::decode(data).map_err(|e| err(&e))?;
                    let end = tr.points.last().map_or(0, |p| p.time_from_start_ns);
                    let start = if tr.stamp_ns == 0 { log } else { tr.stamp_ns };
                    widen(&mut span, start);
                    widen(&mut span, start + end);
                    (start, tr.joint_names)
                } else {
                    js.decode_into(kind, data).map_err(|e| err(&e))?;
                    let same = js.names.len() == last.len()
                        && js.names.iter().zip(&last).all(|(a, b)| *a == b);
                    if !same {
                        last = js.names.iter().map(|s| (*s).to_owned()).collect();
                    }
                    let stamp = if js.stamp_ns == 0 { log } else { js.stamp_ns };
                    (stamp, if same { Vec::new() } else { last.clone() })
                };
                widen(&mut span, stamp);
                for n in these {
                    if !names.contains(&n) {
                        names.push(n);
                    }
                }
            }
        }
        topics.push(TopicSummary {
            name: t.name.clone(),
            type_name: t.type_name.clone(),
            count: t.count,
            readable: kind.is_some(),
            joint_names: names,
            span_s: span.map(|(a, b)| [(a - origin) as f64 / 1e9, (b - origin) as f64 / 1e9]),
        });
    }
    Ok(BagSummary {
        schema: "workcell.bag/1",
        path: path.display().to_string(),
        storage: bag.storage.name(),
        files: bag.files.iter().map(|f| f.display().to_string()).collect(),
        start_ns: bag.span_ns.map(|(a, _)| a),
        duration_s: bag.span_ns.map_or(0.0, |(a, b)| (b - a) as f64 / 1e9),
        topics,
    })
}

fn widen(span: &mut Option<(i64, i64)>, t: i64) {
    *span = Some(match *span {
        None => (t, t),
        Some((a, b)) => (a.min(t), b.max(t)),
    });
}

/// The listing as text.
#[must_use]
pub fn to_text(s: &BagSummary) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} bag, {} file{}, {} s",
        s.path,
        s.storage,
        s.files.len(),
        if s.files.len() == 1 { "" } else { "s" },
        crate::kernel::format::format_number(s.duration_s)
    );
    if s.topics.is_empty() {
        out.push_str("no topics\n");
    }
    for t in &s.topics {
        let _ = writeln!(out, "{}  {}  {} messages", t.name, t.type_name, t.count);
        if let Some([a, b]) = t.span_s {
            let _ = writeln!(
                out,
                "  from {} s to {} s",
                crate::kernel::format::format_number(a),
                crate::kernel::format::format_number(b)
            );
        }
        if !t.joint_names.is_empty() {
            let _ = writeln!(out, "  joints: {}", t.joint_names.join(", "));
        }
    }
    out
}
