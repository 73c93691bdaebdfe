//! `JointTrajectory` points interpolated as ros2_control's joint_trajectory_controller does,
//! then sampled at the scenario's period.
//!
//! Between two points `a` (at `ta`) and `b` (at `tb`), with `T = tb − ta` and `t` the time
//! since `ta` (the controller's `interpolate_between_points`):
//! - positions only (either point lacks velocities): linear,
//!   `p(t) = pa + (pb − pa)·t/T`;
//! - velocities on both, accelerations not: the cubic Hermite spline through both positions
//!   and velocities, `p(t) = c0 + c1 t + c2 t² + c3 t³` with `c0 = pa`, `c1 = va`,
//!   `c2 = (−3pa + 3pb − 2va T − vb T)/T²`, `c3 = (2pa − 2pb + va T + vb T)/T³`;
//! - accelerations on both too: the quintic through positions, velocities and accelerations,
//!   `c0 = pa`, `c1 = va`, `c2 = aa/2`,
//!   `c3 = (−20pa + 20pb − 3aa T² + ab T² − 12va T − 8vb T)/(2T³)`,
//!   `c4 = (30pa − 30pb + 3aa T² − 2ab T² + 16va T + 14vb T)/(2T⁴)`,
//!   `c5 = (−12pa + 12pb − aa T² + ab T² − 6va T − 6vb T)/(2T⁵)`.
//!
//! The rule is chosen per segment, as the controller does. Before the first point the motion
//! holds it (the state before the trajectory is unknown offline; a warning says so when the
//! first point is later than 0), after the last it holds the last. Points are checked as the
//! controller checks a goal: every field empty or one value per joint, times increasing
//! strictly, accelerations only with velocities; and every value finite.

use super::msgs::{JointTrajectory, TrajectoryPoint};
use super::{JointSpec, Sampled, secs};

/// A trajectory checked and put in the model's joint order (ROS units, times in ns from its
/// start).
#[derive(Debug, Clone, PartialEq)]
pub struct Mapped {
    /// Each point's time from the start, ns.
    pub times_ns: Vec<i64>,
    /// Each point's positions, model order.
    pub positions: Vec<Vec<f64>>,
    /// Each point's velocities, when given.
    pub velocities: Vec<Option<Vec<f64>>>,
    /// Each point's accelerations, when given.
    pub accelerations: Vec<Option<Vec<f64>>>,
}

/// Checks a trajectory and maps its joints to the model's (`<prefix><joint>`).
///
/// # Errors
/// A joint missing or repeated, a field of the wrong length, a time that does not increase,
/// accelerations without velocities, a non-finite value: the message names the point.
pub fn map_trajectory(
    trajectory: &JointTrajectory,
    joints: &[JointSpec],
    prefix: &str,
    warnings: &mut Vec<String>,
) -> Result<Mapped, String> {
    let names = &trajectory.joint_names;
    for (i, n) in names.iter().enumerate() {
        if names.get(..i).is_some_and(|b| b.contains(n)) {
            return Err(format!("joint name '{n}' appears twice in joint_names"));
        }
    }
    let mut columns = Vec::with_capacity(joints.len());
    for j in joints {
        let want = format!("{prefix}{}", j.name);
        let Some(c) = names.iter().position(|n| *n == want) else {
            let list: Vec<String> = names.iter().map(|n| format!("'{n}'")).collect();
            return Err(format!(
                "joint '{want}' is missing from joint_names [{}]",
                list.join(", ")
            ));
        };
        columns.push(c);
    }
    let extra: Vec<String> = names
        .iter()
        .enumerate()
        .filter(|(c, _)| !columns.contains(c))
        .map(|(_, n)| format!("'{n}'"))
        .collect();
    if !extra.is_empty() {
        warnings.push(format!(
            "joints [{}] are not this robot's; ignored",
            extra.join(", ")
        ));
    }
    if trajectory.points.is_empty() {
        return Err("the trajectory has no points".into());
    }
    let mut out = Mapped {
        times_ns: Vec::new(),
        positions: Vec::new(),
        velocities: Vec::new(),
        accelerations: Vec::new(),
    };
    for (i, p) in trajectory.points.iter().enumerate() {
        let field =
            |values: &[f64], what: &str, required: bool| -> Result<Option<Vec<f64>>, String> {
                if values.is_empty() && !required {
                    return Ok(None);
                }
                if values.len() != names.len() {
                    return Err(format!(
                        "points[{i}].{what} has {} values for {} joint_names",
                        values.len(),
                        names.len()
                    ));
                }
                let mut row = Vec::with_capacity(columns.len());
                for &c in &columns {
                    let v = values.get(c).copied().unwrap_or(f64::NAN);
                    if !v.is_finite() {
                        return Err(format!(
                            "points[{i}].{what} of joint '{}' is {v}",
                            names.get(c).map_or("", String::as_str)
                        ));
                    }
                    row.push(v);
                }
                Ok(Some(row))
            };
        let positions = field(&p.positions, "positions", true)?.unwrap_or_default();
        let velocities = field(&p.velocities, "velocities", false)?;
        let accelerations = field(&p.accelerations, "accelerations", false)?;
        if accelerations.is_some() && velocities.is_none() {
            return Err(format!(
                "points[{i}] has accelerations but no velocities; joint_trajectory_controller \
                 interpolates accelerations only with velocities"
            ));
        }
        if p.time_from_start_ns < 0 {
            return Err(format!(
                "points[{i}].time_from_start is {} s, before the start",
                secs(p.time_from_start_ns)
            ));
        }
        if let Some(&before) = out.times_ns.last()
            && p.time_from_start_ns <= before
        {
            return Err(format!(
                "points[{i}].time_from_start {} s is not after points[{}]'s {} s; times must \
                 increase",
                secs(p.time_from_start_ns),
                i - 1,
                secs(before)
            ));
        }
        out.times_ns.push(p.time_from_start_ns);
        out.positions.push(positions);
        out.velocities.push(velocities);
        out.accelerations.push(accelerations);
    }
    if out.times_ns.first().is_some_and(|&t| t > 0) {
        warnings.push(format!(
            "the first point is at {} s; the motion holds it from 0 (the state before a \
             trajectory is not known offline)",
            out.times_ns.first().map_or_else(String::new, |&t| secs(t))
        ));
    }
    Ok(out)
}

/// The positions between point `a` (at 0) and `b` (at `T` s), `t` s after `a`, by the
/// controller's rule.
#[must_use]
pub fn interpolate(
    (pa, va, aa): (&[f64], Option<&[f64]>, Option<&[f64]>),
    (pb, vb, ab): (&[f64], Option<&[f64]>, Option<&[f64]>),
    duration_s: f64,
    t: f64,
) -> Vec<f64> {
    let big_t = duration_s;
    (0..pa.len())
        .map(|j| {
            let p0 = pa.get(j).copied().unwrap_or(0.0);
            let p1 = pb.get(j).copied().unwrap_or(p0);
            if big_t <= 0.0 {
                return p1;
            }
            let get = |x: Option<&[f64]>| x.and_then(|x| x.get(j).copied());
            match (get(va), get(vb), get(aa), get(ab)) {
                (Some(v0), Some(v1), Some(a0), Some(a1)) => {
                    let t2 = big_t * big_t;
                    let c = [
                        p0,
                        v0,
                        0.5 * a0,
                        (-20.0 * p0 + 20.0 * p1 - 3.0 * a0 * t2 + a1 * t2
                            - 12.0 * v0 * big_t
                            - 8.0 * v1 * big_t)
                            / (2.0 * t2 * big_t),
                        (30.0 * p0 - 30.0 * p1 + 3.0 * a0 * t2 - 2.0 * a1 * t2
                            + 16.0 * v0 * big_t
                            + 14.0 * v1 * big_t)
                            / (2.0 * t2 * t2),
                        (-12.0 * p0 + 12.0 * p1 - a0 * t2 + a1 * t2
                            - 6.0 * v0 * big_t
                            - 6.0 * v1 * big_t)
                            / (2.0 * t2 * t2 * big_t),
                    ];
                    c.iter().rev().fold(0.0, |acc, &ci| acc * t + ci)
                }
                (Some(v0), Some(v1), _, _) => {
                    let c2 =
                        (-3.0 * p0 + 3.0 * p1 - 2.0 * v0 * big_t - v1 * big_t) / (big_t * big_t);
                    let c3 =
                        (2.0 * p0 - 2.0 * p1 + v0 * big_t + v1 * big_t) / (big_t * big_t * big_t);
                    ((c3 * t + c2) * t + v0) * t + p0
                }
                _ => p0 + (p1 - p0) * (t / big_t),
            }
        })
        .collect()
}

impl Mapped {
    /// The positions `t_ns` after the start (ROS units, model order).
    #[must_use]
    #[allow(clippy::cast_precision_loss)]
    pub fn at(&self, t_ns: i64) -> Vec<f64> {
        let first = self.positions.first().cloned().unwrap_or_default();
        if self.times_ns.first().is_none_or(|&t0| t_ns <= t0) {
            return first;
        }
        // The segment [i, i + 1) holding t.
        let i = self.times_ns.partition_point(|&t| t <= t_ns);
        if i >= self.times_ns.len() {
            return self.positions.last().cloned().unwrap_or(first);
        }
        let a = i - 1;
        let point = |k: usize| {
            (
                self.positions.get(k).map_or(&[][..], Vec::as_slice),
                self.velocities.get(k).and_then(Option::as_deref),
                self.accelerations.get(k).and_then(Option::as_deref),
            )
        };
        let (ta, tb) = (
            self.times_ns.get(a).copied().unwrap_or(0),
            self.times_ns.get(i).copied().unwrap_or(0),
        );
        interpolate(
            point(a),
            point(i),
            (tb - ta) as f64 / 1e9,
            (t_ns - ta) as f64 / 1e9,
        )
    }

    /// Its last point's time, ns.
    #[must_use]
    pub fn duration_ns(&self) -> i64 {
        self.times_ns.last().copied().unwrap_or(0)
    }
}

/// Samples `period_s` apart from 0 to the last point (the last sample at or before it, and one
/// more when the last point falls between samples, so that the motion reaches it).
///
/// # Errors
/// More samples than `max_samples`.
#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)]
pub fn sample_trajectory(
    mapped: &Mapped,
    joints: &[JointSpec],
    period_s: f64,
    max_samples: usize,
    warnings: Vec<String>,
) -> Result<Sampled, String> {
    let period_ns = period_s * 1e9;
    let duration = mapped.duration_ns();
    let whole = (duration as f64 / period_ns + 1e-9).floor() as usize;
    let t_of = |k: usize| (k as f64 * period_ns).round() as i64;
    let count = if t_of(whole) >= duration {
        whole + 1
    } else {
        whole + 2
    };
    if count > max_samples {
        return Err(format!(
            "{} s at period_s = {} s is {count} samples, more than {max_samples}",
            secs(duration),
            crate::kernel::format::format_number(period_s)
        ));
    }
    let rows = (0..count)
        .map(|k| {
            mapped
                .at(t_of(k))
                .iter()
                .zip(joints)
                .map(|(&v, j)| j.from_ros(v))
                .collect()
        })
        .collect();
    Ok(Sampled { rows, warnings })
}

/// A trajectory of one robot's samples: positions only, one point per sample (so that the
/// controller's linear rule passes through every sample), `time_from_start` = sample ×
/// `period_s`.
#[must_use]
#[allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)]
pub fn from_samples(
    rows: &[Vec<f64>],
    joints: &[JointSpec],
    prefix: &str,
    period_s: f64,
) -> JointTrajectory {
    JointTrajectory {
        stamp_ns: 0,
        joint_names: joints
            .iter()
            .map(|j| format!("{prefix}{}", j.name))
            .collect(),
        points: rows
            .iter()
            .enumerate()
            .map(|(k, row)| TrajectoryPoint {
                positions: row.iter().zip(joints).map(|(&v, j)| j.to_ros(v)).collect(),
                velocities: Vec::new(),
                accelerations: Vec::new(),
                time_from_start_ns: (k as f64 * period_s * 1e9).round() as i64,
            })
            .collect(),
    }
}

/// The trajectories on a bag topic, one robot's joints, sampled: each message starts at its
/// `header.stamp` (its receive time where the stamp is zero) and replaces the one before from
/// then on, as the controller replaces a running goal; its first point is reached from the
/// state the one before had then, linearly (the first message holds its first point).
///
/// # Errors
/// A corrupt message, a bad trajectory (as [`map_trajectory`]), starts that go back, an empty
/// window, too many samples.
#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)]
pub fn sample_bag_trajectories(
    bag: &super::bag::Bag,
    topic: &str,
    options: &super::stream::StreamOptions<'_>,
) -> Result<Sampled, super::Ros2Error> {
    let err = |m: String| super::Ros2Error::topic(&bag.path, topic, m);
    let empty = super::bag::TopicMessages::default();
    let messages = bag.messages.get(topic).unwrap_or(&empty);
    let mut warnings = Vec::new();
    let mut pieces: Vec<(i64, Mapped)> = Vec::new();
    for i in 0..messages.len() {
        let Some((log_ns, data)) = messages.get(i) else {
            break;
        };
        let t = JointTrajectory::decode(data)
            .map_err(|e| err(format!("message {i} (received at {} s): {e}", secs(log_ns))))?;
        let start = if t.stamp_ns == 0 { log_ns } else { t.stamp_ns };
        let mut w = Vec::new();
        let mut mapped = map_trajectory(&t, options.joints, options.prefix, &mut w)
            .map_err(|m| err(format!("message {i}: {m}")))?;
        if let Some((before, _)) = pieces.last() {
            if start <= *before {
                return Err(err(format!(
                    "message {i} starts at {} s, not after the message before ({} s)",
                    secs(start),
                    secs(*before)
                )));
            }
            if mapped.times_ns.first().is_some_and(|&t0| t0 > 0) {
                let now = pieces
                    .last()
                    .map(|(s, m)| m.at(start - s))
                    .unwrap_or_default();
                mapped.times_ns.insert(0, 0);
                mapped.positions.insert(0, now);
                mapped.velocities.insert(0, None);
                mapped.accelerations.insert(0, None);
            }
        } else {
            warnings.extend(w);
        }
        pieces.push((start, mapped));
    }
    let (Some((first, _)), Some((last_start, last))) = (pieces.first(), pieces.last()) else {
        return Err(err("the topic has no messages".into()));
    };
    let origin = bag.span_ns.map_or(0, |(a, _)| a);
    let to_ns = |s: f64| origin.saturating_add((s * 1e9).round() as i64);
    let begin = options.from_s.map_or(*first, |s| to_ns(s).max(*first));
    let finish = last_start + last.duration_ns();
    let end = options.to_s.map_or(finish, |s| to_ns(s).min(finish));
    if end < begin {
        return Err(err(
            "the window from_s..to_s holds no part of the trajectories".into(),
        ));
    }
    let period_ns = options.period_s * 1e9;
    let count = ((end - begin) as f64 / period_ns + 1e-9).floor() as usize + 1;
    if count > options.max_samples {
        return Err(err(format!(
            "{count} samples of period_s, more than {}",
            options.max_samples
        )));
    }
    let rows = (0..count)
        .map(|k| {
            let t = begin + (k as f64 * period_ns).round() as i64;
            let piece = pieces.partition_point(|(s, _)| *s <= t).saturating_sub(1);
            let values = pieces
                .get(piece)
                .map(|(s, m)| m.at(t - s))
                .unwrap_or_default();
            values
                .iter()
                .zip(options.joints)
                .map(|(&v, j)| j.from_ros(v))
                .collect()
        })
        .collect();
    if pieces.len() > 1 {
        warnings.push(format!(
            "{} trajectories, each replacing the one before from its start",
            pieces.len()
        ));
    }
    let warnings = warnings.into_iter().map(|w| err(w).to_string()).collect();
    Ok(Sampled { rows, warnings })
}
