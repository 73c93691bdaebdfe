//! The ROS 2 messages read and written: `sensor_msgs/msg/JointState`,
//! `trajectory_msgs/msg/JointTrajectory` and `control_msgs/action/FollowJointTrajectory`'s
//! feedback, decoded from and encoded to CDR ([`super::cdr`]).

use super::cdr::{CdrError, CdrReader, CdrWriter};

/// `sensor_msgs/msg/JointState`.
pub const JOINT_STATE: &str = "sensor_msgs/msg/JointState";
/// `trajectory_msgs/msg/JointTrajectory`.
pub const JOINT_TRAJECTORY: &str = "trajectory_msgs/msg/JointTrajectory";
/// The feedback topic's type of a `FollowJointTrajectory` action (`.../_action/feedback`).
pub const FJT_FEEDBACK_MESSAGE: &str = "control_msgs/action/FollowJointTrajectory_FeedbackMessage";
/// The bare feedback type (without the goal id), as some recorders name it.
pub const FJT_FEEDBACK: &str = "control_msgs/action/FollowJointTrajectory_Feedback";

/// What a topic's type is, for the readers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A stream of joint states.
    JointState,
    /// Trajectories: each message a whole plan.
    JointTrajectory,
    /// Action feedback: its `actual` point read as a joint state (`with_goal_id`: the
    /// `FeedbackMessage` wrapper with its 16-byte goal id first).
    Feedback {
        /// Whether the 16-byte goal id comes first.
        with_goal_id: bool,
    },
}

impl Kind {
    /// The reader for a type name (`sensor_msgs/msg/JointState`; `sensor_msgs/JointState` too).
    #[must_use]
    pub fn of(type_name: &str) -> Option<Self> {
        let canonical = type_name.replace("/msg/", "/").replace("/action/", "/");
        match canonical.as_str() {
            "sensor_msgs/JointState" => Some(Self::JointState),
            "trajectory_msgs/JointTrajectory" => Some(Self::JointTrajectory),
            "control_msgs/FollowJointTrajectory_FeedbackMessage" => {
                Some(Self::Feedback { with_goal_id: true })
            }
            "control_msgs/FollowJointTrajectory_Feedback" => Some(Self::Feedback {
                with_goal_id: false,
            }),
            _ => None,
        }
    }
}

/// The types [`Kind::of`] reads, for messages.
pub const READABLE_TYPES: [&str; 3] = [JOINT_STATE, JOINT_TRAJECTORY, FJT_FEEDBACK_MESSAGE];

/// A time in nanoseconds from `builtin_interfaces/Time` or `Duration` (`sec`, `nanosec`).
fn time_ns(r: &mut CdrReader<'_>, what: &str) -> Result<i64, CdrError> {
    let sec = r.i32(what)?;
    let nanosec = r.u32(what)?;
    Ok(i64::from(sec) * 1_000_000_000 + i64::from(nanosec))
}

fn write_time(w: &mut CdrWriter, ns: i64) {
    let sec = ns.div_euclid(1_000_000_000);
    let nanosec = ns.rem_euclid(1_000_000_000);
    w.i32(i32::try_from(sec).unwrap_or(i32::MAX));
    w.u32(u32::try_from(nanosec).unwrap_or(0));
}

/// `std_msgs/Header`: the stamp (ns) and the frame id (skipped).
fn header(r: &mut CdrReader<'_>) -> Result<i64, CdrError> {
    let stamp = time_ns(r, "header.stamp")?;
    r.str("header.frame_id")?;
    Ok(stamp)
}

fn names<'a>(r: &mut CdrReader<'a>, out: &mut Vec<&'a str>, what: &str) -> Result<(), CdrError> {
    // A string takes 5 bytes at least (its length and its NUL).
    let n = r.count(5, what)?;
    out.reserve(n);
    for _ in 0..n {
        out.push(r.str(what)?);
    }
    Ok(())
}

/// One joint state: names borrowed from the message, positions in the model's units of the
/// file (radians, metres).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JointStateRef<'a> {
    /// `header.stamp`, ns (0 when the publisher left it unset).
    pub stamp_ns: i64,
    /// `name`.
    pub names: Vec<&'a str>,
    /// `position`.
    pub positions: Vec<f64>,
}

impl<'a> JointStateRef<'a> {
    /// Decodes `bytes` of a topic of `kind` (a joint state or action feedback) into `self`,
    /// reusing its buffers.
    ///
    /// # Errors
    /// The message is truncated or its lengths do not fit.
    pub fn decode_into(&mut self, kind: Kind, bytes: &'a [u8]) -> Result<(), CdrError> {
        self.names.clear();
        self.positions.clear();
        let mut r = CdrReader::new(bytes)?;
        match kind {
            Kind::JointState => {
                self.stamp_ns = header(&mut r)?;
                names(&mut r, &mut self.names, "name")?;
                r.f64_seq_into(&mut self.positions, "position")?;
                r.skip_f64_seq("velocity")?;
                r.skip_f64_seq("effort")?;
            }
            Kind::Feedback { with_goal_id } => {
                if with_goal_id {
                    r.bytes(16, "goal_id")?;
                }
                self.stamp_ns = header(&mut r)?;
                names(&mut r, &mut self.names, "joint_names")?;
                // `desired`, then `actual`: its positions are what the arm did.
                point(&mut r, "desired")?;
                r.f64_seq_into(&mut self.positions, "actual.positions")?;
            }
            Kind::JointTrajectory => {
                return Err(CdrError {
                    offset: 0,
                    message: "a JointTrajectory is not a joint state".into(),
                });
            }
        }
        Ok(())
    }
}

/// One `trajectory_msgs/JointTrajectoryPoint`; positions in radians (metres).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrajectoryPoint {
    /// `positions`.
    pub positions: Vec<f64>,
    /// `velocities` (empty when not given).
    pub velocities: Vec<f64>,
    /// `accelerations` (empty when not given).
    pub accelerations: Vec<f64>,
    /// `time_from_start`, ns.
    pub time_from_start_ns: i64,
}

fn point(r: &mut CdrReader<'_>, what: &str) -> Result<TrajectoryPoint, CdrError> {
    let positions = r.f64_seq(&format!("{what}.positions"))?;
    let velocities = r.f64_seq(&format!("{what}.velocities"))?;
    let accelerations = r.f64_seq(&format!("{what}.accelerations"))?;
    r.f64_seq(&format!("{what}.effort"))?;
    let time_from_start_ns = time_ns(r, &format!("{what}.time_from_start"))?;
    Ok(TrajectoryPoint {
        positions,
        velocities,
        accelerations,
        time_from_start_ns,
    })
}

/// `trajectory_msgs/msg/JointTrajectory`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JointTrajectory {
    /// `header.stamp`, ns: when it starts (0: when it is received).
    pub stamp_ns: i64,
    /// `joint_names`.
    pub joint_names: Vec<String>,
    /// `points`.
    pub points: Vec<TrajectoryPoint>,
}

impl JointTrajectory {
    /// Decodes one message.
    ///
    /// # Errors
    /// The message is truncated or its lengths do not fit.
    pub fn decode(bytes: &[u8]) -> Result<Self, CdrError> {
        let mut r = CdrReader::new(bytes)?;
        let stamp_ns = header(&mut r)?;
        let mut joint_names = Vec::new();
        names(&mut r, &mut joint_names, "joint_names")?;
        // Five empty sequences and a duration: 28 bytes at least per point.
        let n = r.count(28, "points")?;
        let mut points = Vec::with_capacity(n);
        for i in 0..n {
            points.push(point(&mut r, &format!("points[{i}]"))?);
        }
        Ok(Self {
            stamp_ns,
            joint_names: joint_names.into_iter().map(str::to_owned).collect(),
            points,
        })
    }

    /// Encodes it as CDR.
    #[must_use]
    pub fn encode(&self) -> Vec<u8> {
        let mut w = CdrWriter::new();
        write_time(&mut w, self.stamp_ns);
        w.str("");
        w.len(self.joint_names.len());
        for n in &self.joint_names {
            w.str(n);
        }
        w.len(self.points.len());
        for p in &self.points {
            w.f64_seq(&p.positions);
            w.f64_seq(&p.velocities);
            w.f64_seq(&p.accelerations);
            w.f64_seq(&[]);
            write_time(&mut w, p.time_from_start_ns);
        }
        w.finish()
    }
}

/// Encodes a `sensor_msgs/msg/JointState` (no velocities or efforts).
#[must_use]
pub fn encode_joint_state(
    stamp_ns: i64,
    frame_id: &str,
    names: &[&str],
    positions: &[f64],
) -> Vec<u8> {
    let mut w = CdrWriter::new();
    write_time(&mut w, stamp_ns);
    w.str(frame_id);
    w.len(names.len());
    for n in names {
        w.str(n);
    }
    w.f64_seq(positions);
    w.f64_seq(&[]);
    w.f64_seq(&[]);
    w.finish()
}

/// `sensor_msgs/msg/JointState`'s definition as `ros2msg` schemas carry it (the message, then
/// each type it uses after a line of `=`), so that other tools can decode what is written.
pub const JOINT_STATE_DEFINITION: &str = "std_msgs/Header header
string[] name
float64[] position
float64[] velocity
float64[] effort
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_joint_state_laid_out_by_hand_decodes() {
        // stamp 3 s 5 ns, frame "", names ["a"], position [0.5], velocity [], effort [].
        let mut b: Vec<u8> = vec![0, 1, 0, 0];
        b.extend(3i32.to_le_bytes());
        b.extend(5u32.to_le_bytes());
        b.extend(1u32.to_le_bytes());
        b.push(0); // "" with its NUL
        b.extend([0, 0, 0]); // pad to 4
        b.extend(1u32.to_le_bytes());
        b.extend(2u32.to_le_bytes());
        b.extend([b'a', 0]);
        b.extend([0, 0]); // pad to 4: offset 28 from the header
        b.extend(1u32.to_le_bytes()); // position count at 28..32; the f64 at 32, aligned
        b.extend(0.5f64.to_le_bytes());
        b.extend(0u32.to_le_bytes());
        b.extend(0u32.to_le_bytes());
        let mut js = JointStateRef::default();
        js.decode_into(Kind::JointState, &b).unwrap();
        assert_eq!(js.stamp_ns, 3_000_000_005);
        assert_eq!(js.names, vec!["a"]);
        assert_eq!(js.positions, vec![0.5]);
        // The encoder lays it out the same way.
        assert_eq!(encode_joint_state(3_000_000_005, "", &["a"], &[0.5]), b);
    }

    #[test]
    fn a_trajectory_round_trips() {
        let t = JointTrajectory {
            stamp_ns: 0,
            joint_names: vec!["j1".into(), "j2".into()],
            points: vec![
                TrajectoryPoint {
                    positions: vec![0.0, 1.0],
                    velocities: vec![],
                    accelerations: vec![],
                    time_from_start_ns: 0,
                },
                TrajectoryPoint {
                    positions: vec![0.25, -1.0],
                    velocities: vec![0.1, 0.2],
                    accelerations: vec![0.0, 0.0],
                    time_from_start_ns: 1_500_000_000,
                },
            ],
        };
        assert_eq!(JointTrajectory::decode(&t.encode()).unwrap(), t);
    }

    #[test]
    fn every_truncation_of_a_message_is_an_error() {
        let b = encode_joint_state(1, "base", &["shoulder", "elbow"], &[0.1, 0.2]);
        for n in 0..b.len() {
            let mut js = JointStateRef::default();
            // Cutting off only the trailing empty sequences' counts must fail too.
            assert!(js.decode_into(Kind::JointState, &b[..n]).is_err(), "{n}");
        }
    }

    #[test]
    fn type_names_are_recognised_with_or_without_msg() {
        assert_eq!(
            Kind::of("sensor_msgs/msg/JointState"),
            Some(Kind::JointState)
        );
        assert_eq!(Kind::of("sensor_msgs/JointState"), Some(Kind::JointState));
        assert_eq!(
            Kind::of(FJT_FEEDBACK_MESSAGE),
            Some(Kind::Feedback { with_goal_id: true })
        );
        assert_eq!(Kind::of("std_msgs/msg/String"), None);
    }
}
