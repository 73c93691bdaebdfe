#!/usr/bin/env python3
"""Writes the shipped two-arm bags: configs/ros2/two_arms.mcap and configs/ros2/two_arms_db3/.

    pip install mcap mcap-ros2-support
    python3 configs/ros2/make_two_arms.py

Both bags hold the same recording, serialized by Foxglove's mcap-ros2-support (not by
workcell), so that the tests read bags from a writer of another project:

- /joint_states (sensor_msgs/msg/JointState): one message every 10 ms for 4 s (401
  messages), the joints of two UR5s named left_<joint> and right_<joint>, stamped from
  START_NS. Each arm swings shoulder_pan_joint from +pi/2 to -pi/2 along the rest-to-rest cubic
  q(t) = q0 + (q1 - q0) (3u^2 - 2u^3), u = clamp((t - t0) / 2 s, 0, 1), the left from
  t0 = 0.5 s, the right from t0 = 0.7 s; shoulder_lift_joint stays at -20 deg and elbow_joint
  at +20 deg, the wrists at 0.
- /left_arm_controller/joint_trajectory (trajectory_msgs/msg/JointTrajectory): one message, the
  left arm's swing as three points (0 s, 1 s, 2 s) with velocities, header stamp zero (the
  receive time, START_NS + 0.5 s, is its start).
- /rosout_text (std_msgs/msg/String): two messages, a topic of another type.
"""
import math
import os
import sqlite3

from mcap_ros2._dynamic import generate_dynamic, serialize_dynamic
from mcap_ros2.writer import Writer

HERE = os.path.dirname(os.path.abspath(__file__))
START_NS = 1_767_000_000 * 1_000_000_000
JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
          "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]

TIME = "int32 sec\nuint32 nanosec\n"
HEADER = "builtin_interfaces/Time stamp\nstring frame_id\n"
SEP = "=" * 80 + "\n"
JOINT_STATE = ("std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
               "float64[] effort\n" + SEP + "MSG: std_msgs/Header\n" + HEADER + SEP
               + "MSG: builtin_interfaces/Time\n" + TIME)
JOINT_TRAJECTORY = ("std_msgs/Header header\nstring[] joint_names\nJointTrajectoryPoint[] points\n"
                    + SEP + "MSG: std_msgs/Header\n" + HEADER + SEP
                    + "MSG: builtin_interfaces/Time\n" + TIME + SEP
                    + "MSG: trajectory_msgs/JointTrajectoryPoint\nfloat64[] positions\n"
                    "float64[] velocities\nfloat64[] accelerations\nfloat64[] effort\n"
                    "builtin_interfaces/Duration time_from_start\n" + SEP
                    + "MSG: builtin_interfaces/Duration\n" + TIME)
STRING = "string data\n"


def swing(t, t0):
    u = min(max((t - t0) / 2.0, 0.0), 1.0)
    return math.pi / 2 + (-math.pi - 0.0) * (3 * u * u - 2 * u ** 3)


def pose(t, t0):
    return [swing(t, t0), math.radians(-20.0), math.radians(20.0), 0.0, 0.0, 0.0]


def stamp(ns):
    return {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000}


def messages():
    """(topic, type, definition, message, receive time ns), in time order."""
    out = []
    for k in range(401):
        t = k * 0.01
        ns = START_NS + k * 10_000_000
        out.append(("/joint_states", "sensor_msgs/msg/JointState", JOINT_STATE, {
            "header": {"stamp": stamp(ns), "frame_id": ""},
            "name": ["left_" + j for j in JOINTS] + ["right_" + j for j in JOINTS],
            "position": pose(t, 0.5) + pose(t, 0.7),
            "velocity": [], "effort": [],
        }, ns))
        if k == 50:
            # Hermite points of the cubic: q and dq/dt at u = 0, 1/2, 1 (T = 2 s).
            points = []
            for i, u in enumerate([0.0, 0.5, 1.0]):
                q = math.pi / 2 - math.pi * (3 * u * u - 2 * u ** 3)
                dq = -math.pi * (6 * u - 6 * u * u) / 2.0
                points.append({
                    "positions": [q, math.radians(-20.0), math.radians(20.0), 0.0, 0.0, 0.0],
                    "velocities": [dq, 0.0, 0.0, 0.0, 0.0, 0.0],
                    "accelerations": [], "effort": [],
                    "time_from_start": {"sec": i, "nanosec": 0},
                })
            out.append(("/left_arm_controller/joint_trajectory",
                        "trajectory_msgs/msg/JointTrajectory", JOINT_TRAJECTORY, {
                            "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
                            "joint_names": ["left_" + j for j in JOINTS],
                            "points": points,
                        }, ns))
        if k in (0, 400):
            out.append(("/rosout_text", "std_msgs/msg/String", STRING,
                        {"data": f"message at {t} s"}, ns))
    return out


def write_mcap(path):
    with open(path, "wb") as f:
        writer = Writer(f)
        schemas = {}
        for topic, type_name, definition, message, ns in messages():
            if type_name not in schemas:
                schemas[type_name] = writer.register_msgdef(type_name, definition)
            writer.write_message(topic, schemas[type_name], message, log_time=ns, publish_time=ns)
        writer.finish()


def write_db3(folder):
    os.makedirs(folder, exist_ok=True)
    db_path = os.path.join(folder, "two_arms_db3_0.db3")
    if os.path.exists(db_path):
        os.remove(db_path)
    db = sqlite3.connect(db_path)
    db.executescript(
        "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
        "INSERT INTO schema VALUES (3, 'humble');"
        "CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL,"
        " metadata TEXT NOT NULL);"
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
        " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
        " timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
        "CREATE INDEX timestamp_idx ON messages (timestamp ASC);")
    topics, encoders, counts = {}, {}, {}
    for topic, type_name, definition, message, ns in messages():
        if topic not in topics:
            topics[topic] = len(topics) + 1
            db.execute("INSERT INTO topics VALUES (?, ?, ?, 'cdr', '')",
                       (topics[topic], topic, type_name))
            encoders[topic] = serialize_dynamic(type_name, definition)[type_name]
        data = encoders[topic](message)
        db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)",
                   (topics[topic], ns, data))
        counts[topic] = counts.get(topic, 0) + 1
    db.commit()
    db.close()
    types = {t: ty for t, ty, *_ in messages()}
    with open(os.path.join(folder, "metadata.yaml"), "w") as f:
        f.write("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                "  duration:\n    nanoseconds: 4000000000\n"
                f"  starting_time:\n    nanoseconds_since_epoch: {START_NS}\n"
                f"  message_count: {sum(counts.values())}\n  topics_with_message_count:\n")
        for topic, n in counts.items():
            f.write(f"    - topic_metadata:\n        name: {topic}\n        type: {types[topic]}\n"
                    "        serialization_format: cdr\n        offered_qos_profiles: ''\n"
                    f"      message_count: {n}\n")
        f.write("  compression_format: ''\n  compression_mode: ''\n  relative_file_paths:\n"
                "    - two_arms_db3_0.db3\n  files:\n    - path: two_arms_db3_0.db3\n"
                f"      starting_time:\n        nanoseconds_since_epoch: {START_NS}\n"
                "      duration:\n        nanoseconds: 4000000000\n"
                f"      message_count: {sum(counts.values())}\n")


if __name__ == "__main__":
    write_mcap(os.path.join(HERE, "two_arms.mcap"))
    write_db3(os.path.join(HERE, "two_arms_db3"))
