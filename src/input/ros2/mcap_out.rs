//! Joint-state streams written as one MCAP file (rosbag2's `ros2` profile, `cdr` messages with
//! their `ros2msg` schema), so that Foxglove or rviz replay a plan, and so that
//! [`super::bag::read_bag`] reads it back.

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use super::msgs::{JOINT_STATE, JOINT_STATE_DEFINITION, encode_joint_state};

/// One topic: its name, the joint names and one row of positions (ROS units) per stamp.
#[derive(Debug, Clone, PartialEq)]
pub struct OutTopic {
    /// `/left/joint_states`.
    pub topic: String,
    /// The joint names as the messages carry them.
    pub joint_names: Vec<String>,
    /// Each message's stamp (and receive time), ns, and positions.
    pub states: Vec<(i64, Vec<f64>)>,
}

/// How chunks are compressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compression {
    /// zstd (rosbag2's default for MCAP).
    Zstd,
    /// lz4.
    Lz4,
    /// None.
    None,
}

/// Writes the topics as one MCAP to `w`, messages in time order.
///
/// # Errors
/// The writer fails.
pub fn write_mcap<W: Write + Seek>(
    w: W,
    topics: &[OutTopic],
    compression: Compression,
) -> Result<(), mcap::McapError> {
    let options = mcap::WriteOptions::new()
        .profile("ros2")
        .library("workcell")
        .compression(match compression {
            Compression::Zstd => Some(mcap::Compression::Zstd),
            Compression::Lz4 => Some(mcap::Compression::Lz4),
            Compression::None => None,
        });
    let mut writer = options.create(w)?;
    let schema = writer.add_schema(JOINT_STATE, "ros2msg", JOINT_STATE_DEFINITION.as_bytes())?;
    let mut ids = Vec::with_capacity(topics.len());
    for t in topics {
        ids.push(writer.add_channel(schema, &t.topic, "cdr", &BTreeMap::new())?);
    }
    // Merge by time so that readers that stream see one timeline.
    let mut events: Vec<(i64, usize, usize)> = topics
        .iter()
        .enumerate()
        .flat_map(|(ti, t)| t.states.iter().enumerate().map(move |(k, s)| (s.0, ti, k)))
        .collect();
    events.sort_unstable();
    let mut sequence = vec![0u32; topics.len()];
    for (stamp, ti, k) in events {
        let (Some(t), Some(&id), Some(seq)) = (topics.get(ti), ids.get(ti), sequence.get_mut(ti))
        else {
            continue;
        };
        let Some((_, positions)) = t.states.get(k) else {
            continue;
        };
        let names: Vec<&str> = t.joint_names.iter().map(String::as_str).collect();
        let data = encode_joint_state(stamp, "", &names, positions);
        let time = u64::try_from(stamp).unwrap_or(0);
        writer.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: id,
                sequence: *seq,
                log_time: time,
                publish_time: time,
            },
            &data,
        )?;
        *seq += 1;
    }
    writer.finish()?;
    Ok(())
}
