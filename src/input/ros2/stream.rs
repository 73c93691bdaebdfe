//! Joint-state streams (`sensor_msgs/msg/JointState`, or the `actual` point of
//! `FollowJointTrajectory` feedback) turned into one pose per sample of the scenario's period.
//!
//! - **Times**: each message's `header.stamp`, or its receive time where the stamp is zero;
//!   they must increase strictly from message to message (a repeated or earlier time is an
//!   error naming both messages).
//! - **Joints** are matched by name: the bag's `<prefix><joint>` to the model's `<joint>`. A
//!   message that names none of the robot's joints is another robot's (several drivers on one
//!   topic) and is skipped; one that names some but not all is an error naming the missing
//!   joint. Names repeated in one message and non-finite positions are errors; names that are
//!   not the robot's are reported once.
//! - **Window**: `from_s` and `to_s` count from the bag's first message (any topic, receive
//!   time). The samples run from the later of `from_s` and the topic's first message to the
//!   earlier of `to_s` and its last, every `period_s`, linearly between the messages on either
//!   side (as timed logs are resampled). Every gap of more than 10 periods between two
//!   messages in the window is a warning with its time and length: nothing is resampled
//!   across one silently.

use std::collections::BTreeSet;

use super::bag::Bag;
use super::msgs::{JointStateRef, Kind};
use super::{JointSpec, Ros2Error, Sampled, secs};

/// How a stream is read for one robot.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamOptions<'a> {
    /// The model's joints, in order.
    pub joints: &'a [JointSpec],
    /// The bag names joint `j` as `<prefix>j`.
    pub prefix: &'a str,
    /// Seconds per sample.
    pub period_s: f64,
    /// Start of the window, seconds from the bag's first message.
    pub from_s: Option<f64>,
    /// End of the window, seconds from the bag's first message.
    pub to_s: Option<f64>,
    /// The most samples a motion may have.
    pub max_samples: usize,
}

/// A gap longer than this many periods is reported.
pub const GAP_PERIODS: f64 = 10.0;

/// Times and poses (ROS units) of the messages that carry the robot's joints.
struct Series {
    times_ns: Vec<i64>,
    /// Row-major, `joints` values per message.
    values: Vec<f64>,
}

/// The robot's joint states on `topic` of `bag`, one row per sample.
///
/// # Errors
/// An unknown topic (the topics present listed), a type that is not a joint state, a corrupt
/// message, times that go back, a joint missing, a name repeated, a non-finite position, an
/// empty window.
pub fn sample_joint_states(
    bag: &Bag,
    topic: &str,
    options: &StreamOptions<'_>,
) -> Result<Sampled, Ros2Error> {
    let info = bag.topic(topic)?;
    let err = |message: String| Ros2Error::topic(&bag.path, topic, message);
    let kind = match Kind::of(&info.type_name) {
        Some(k @ (Kind::JointState | Kind::Feedback { .. })) => k,
        _ => {
            return Err(err(format!(
                "its type is {}; a joint-state stream is {} or {}",
                show_type(&info.type_name),
                super::msgs::JOINT_STATE,
                super::msgs::FJT_FEEDBACK_MESSAGE
            )));
        }
    };
    if info.encoding != "cdr" {
        return Err(err(format!(
            "its messages are encoded as '{}', not cdr",
            info.encoding
        )));
    }
    let empty = super::bag::TopicMessages::default();
    let messages = bag.messages.get(topic).unwrap_or(&empty);
    let origin = bag.span_ns.map_or(0, |(a, _)| a);
    let mut warnings = Vec::new();
    let series = read_series(bag, topic, kind, messages, options, &mut warnings)?;
    let rows = resample(&series, origin, options, &mut warnings).map_err(err)?;
    let rows = rows
        .chunks_exact(options.joints.len().max(1))
        .map(|r| {
            r.iter()
                .zip(options.joints)
                .map(|(&v, j)| j.from_ros(v))
                .collect()
        })
        .collect();
    let warnings = warnings
        .into_iter()
        .map(|w| Ros2Error::topic(&bag.path, topic, w).to_string())
        .collect();
    Ok(Sampled { rows, warnings })
}

fn show_type(t: &str) -> String {
    if t.is_empty() {
        "unknown (no schema)".into()
    } else {
        t.to_owned()
    }
}

fn read_series(
    bag: &Bag,
    topic: &str,
    kind: Kind,
    messages: &super::bag::TopicMessages,
    options: &StreamOptions<'_>,
    warnings: &mut Vec<String>,
) -> Result<Series, Ros2Error> {
    let err = |message: String| Ros2Error::topic(&bag.path, topic, message);
    let joints = options.joints;
    let n = joints.len();
    let wanted: Vec<String> = joints
        .iter()
        .map(|j| format!("{}{}", options.prefix, j.name))
        .collect();
    let mut series = Series {
        times_ns: Vec::with_capacity(messages.len()),
        values: Vec::with_capacity(messages.len() * n),
    };
    let mut decoded = JointStateRef::default();
    // The names of the last message decoded, as owned text, and the column of each joint in it
    // (`None`: the message is another robot's): most streams repeat one name list.
    let mut last_names: Vec<String> = Vec::new();
    let mut columns: Option<Vec<usize>> = None;
    let mut extra: BTreeSet<String> = BTreeSet::new();
    let mut seen_names: BTreeSet<String> = BTreeSet::new();
    let mut last_time: Option<(i64, usize)> = None;
    for i in 0..messages.len() {
        let Some((log_ns, data)) = messages.get(i) else {
            break;
        };
        decoded
            .decode_into(kind, data)
            .map_err(|e| err(format!("message {i} (received at {} s): {e}", secs(log_ns))))?;
        let same = decoded.names.len() == last_names.len()
            && decoded.names.iter().zip(&last_names).all(|(a, b)| *a == b);
        if !same {
            last_names = decoded.names.iter().map(|s| (*s).to_owned()).collect();
            columns = match_columns(&decoded.names, &wanted, &mut extra, &mut seen_names)
                .map_err(|m| err(format!("message {i}: {m}")))?;
        }
        let Some(cols) = &columns else {
            continue;
        };
        if decoded.positions.len() != decoded.names.len() {
            return Err(err(format!(
                "message {i} names {} joints but has {} positions",
                decoded.names.len(),
                decoded.positions.len()
            )));
        }
        let t = if decoded.stamp_ns == 0 {
            log_ns
        } else {
            decoded.stamp_ns
        };
        if let Some((before, j)) = last_time
            && t <= before
        {
            let how = if t == before { "repeats" } else { "is before" };
            return Err(err(format!(
                "message {i}: time {} s {how} the time {} s of message {j}; times must \
                 increase (header stamps, or receive times where the stamps are zero)",
                secs(t),
                secs(before)
            )));
        }
        last_time = Some((t, i));
        for (c, name) in cols.iter().zip(&wanted) {
            let v = decoded.positions.get(*c).copied().unwrap_or(f64::NAN);
            if !v.is_finite() {
                return Err(err(format!(
                    "message {i} (at {} s): joint '{name}' has position {v}",
                    secs(t)
                )));
            }
            series.values.push(v);
        }
        series.times_ns.push(t);
    }
    if series.times_ns.is_empty() {
        let present: Vec<String> = seen_names.iter().map(|s| format!("'{s}'")).collect();
        let missing = wanted.first().cloned().unwrap_or_default();
        return Err(err(format!(
            "joint '{missing}' is missing: no message names it{}; names on the topic: [{}]",
            if options.prefix.is_empty() {
                String::new()
            } else {
                format!(" (joint_prefix '{}')", options.prefix)
            },
            present.join(", ")
        )));
    }
    if !extra.is_empty() {
        let list: Vec<String> = extra.iter().map(|s| format!("'{s}'")).collect();
        warnings.push(format!(
            "joints [{}] are not this robot's{}; ignored",
            list.join(", "),
            if options.prefix.is_empty() {
                String::new()
            } else {
                format!(" (joint_prefix '{}')", options.prefix)
            }
        ));
    }
    Ok(series)
}

/// The column of each wanted joint in `names`; `None` when `names` holds none of them.
fn match_columns(
    names: &[&str],
    wanted: &[String],
    extra: &mut BTreeSet<String>,
    seen: &mut BTreeSet<String>,
) -> Result<Option<Vec<usize>>, String> {
    for (a, name) in names.iter().enumerate() {
        if names.get(..a).is_some_and(|before| before.contains(name)) {
            return Err(format!("joint name '{name}' appears twice"));
        }
        seen.insert((*name).to_owned());
    }
    let cols: Vec<Option<usize>> = wanted
        .iter()
        .map(|w| names.iter().position(|n| n == w))
        .collect();
    if cols.iter().all(Option::is_none) {
        return Ok(None);
    }
    if let Some(k) = cols.iter().position(Option::is_none) {
        let present: Vec<String> = names.iter().map(|s| format!("'{s}'")).collect();
        return Err(format!(
            "joint '{}' is missing; the message names [{}]",
            wanted.get(k).map_or("", String::as_str),
            present.join(", ")
        ));
    }
    for name in names {
        if !wanted.iter().any(|w| w == name) {
            extra.insert((*name).to_owned());
        }
    }
    Ok(Some(cols.into_iter().flatten().collect()))
}

#[allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)]
fn resample(
    series: &Series,
    origin_ns: i64,
    options: &StreamOptions<'_>,
    warnings: &mut Vec<String>,
) -> Result<Vec<f64>, String> {
    let n = options.joints.len();
    let (Some(&first), Some(&last)) = (series.times_ns.first(), series.times_ns.last()) else {
        return Err("no messages".into());
    };
    let to_ns = |s: f64| origin_ns.saturating_add((s * 1e9).round() as i64);
    let start = options.from_s.map_or(first, |s| to_ns(s).max(first));
    let end = options.to_s.map_or(last, |s| to_ns(s).min(last));
    if end < start {
        return Err(format!(
            "the window from_s..to_s holds no messages: the topic's messages run from {} s to \
             {} s after the bag's first message",
            secs(first - origin_ns),
            secs(last - origin_ns)
        ));
    }
    let period_ns = options.period_s * 1e9;
    let count = ((end - start) as f64 / period_ns + 1e-9).floor() as usize + 1;
    if count > options.max_samples {
        return Err(format!(
            "{} s at period_s = {} s is {count} samples, more than {}",
            secs(end - start),
            crate::kernel::format::format_number(options.period_s),
            options.max_samples
        ));
    }
    // Gaps inside the window.
    let gap_ns = GAP_PERIODS * period_ns;
    let mut gaps = Vec::new();
    for w in series.times_ns.windows(2) {
        if let [a, b] = *w
            && b > start
            && a < end
            && (b - a) as f64 > gap_ns
        {
            gaps.push((a, b));
        }
    }
    if let Some(&(a, b)) = gaps.first() {
        warnings.push(format!(
            "a gap of {} s (more than {GAP_PERIODS} periods) at {} s after the bag's first \
             message{}: resampled linearly across it",
            secs(b - a),
            secs(a - origin_ns),
            if gaps.len() > 1 {
                format!(", and {} more gaps", gaps.len() - 1)
            } else {
                String::new()
            }
        ));
    }
    let mut out = Vec::with_capacity(count * n);
    let mut seg = 0usize;
    let times = &series.times_ns;
    for k in 0..count {
        let t = start + (k as f64 * period_ns).round() as i64;
        while seg + 2 < times.len() && times.get(seg + 1).is_some_and(|&u| u <= t) {
            seg += 1;
        }
        let (ta, tb) = (
            times.get(seg).copied().unwrap_or(first),
            times.get(seg + 1).copied().unwrap_or(last),
        );
        let f = if tb > ta && t > ta {
            ((t - ta) as f64 / (tb - ta) as f64).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let a = series.values.get(seg * n..(seg + 1) * n).unwrap_or(&[]);
        let b = series.values.get((seg + 1) * n..(seg + 2) * n).unwrap_or(a);
        for j in 0..n {
            let (x, y) = (
                a.get(j).copied().unwrap_or(0.0),
                b.get(j).copied().unwrap_or(0.0),
            );
            out.push(if f == 0.0 { x } else { x + (y - x) * f });
        }
    }
    let on_period = times.len() == count
        && times.first() == Some(&start)
        && times
            .iter()
            .enumerate()
            .all(|(k, &t)| (t - start - (k as f64 * period_ns).round() as i64).abs() <= 1);
    if !on_period {
        warnings.push(format!(
            "resampled from {} messages over {} s to {count} samples of period_s = {} s \
             (linear between messages)",
            times.len(),
            secs(last - first),
            crate::kernel::format::format_number(options.period_s)
        ));
    }
    Ok(out)
}
