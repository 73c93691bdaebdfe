//! ROS 2 files: bags (MCAP zstd / lz4 / none, SQLite), joint-state resampling, trajectory
//! interpolation against ros2_control's formulas, trajectory files, xacro, and every bad input.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use workcell::input::ros2::bag::read_bag;
use workcell::input::ros2::mcap_out::{Compression, OutTopic, write_mcap};
use workcell::input::ros2::msgs::{
    JOINT_STATE, JOINT_STATE_DEFINITION, JointTrajectory, TrajectoryPoint, encode_joint_state,
};
use workcell::input::ros2::stream::{StreamOptions, sample_joint_states};
use workcell::input::ros2::trajectory::{
    from_samples, map_trajectory, sample_bag_trajectories, sample_trajectory,
};
use workcell::input::ros2::trajectory_file::{parse_trajectory, to_yaml};
use workcell::input::ros2::{JointSpec, Sampled};

const UR5: [&str; 6] = [
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn ur5_joints() -> Vec<JointSpec> {
    UR5.iter()
        .map(|n| JointSpec {
            name: (*n).into(),
            prismatic: false,
        })
        .collect()
}

fn joints(names: &[&str]) -> Vec<JointSpec> {
    names
        .iter()
        .map(|n| JointSpec {
            name: (*n).into(),
            prismatic: false,
        })
        .collect()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("workcell-ros2-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn options<'a>(joints: &'a [JointSpec], prefix: &'a str, period_s: f64) -> StreamOptions<'a> {
    StreamOptions {
        joints,
        prefix,
        period_s,
        from_s: None,
        to_s: None,
        max_samples: 1_000_000,
    }
}

/// The shipped recording's shoulder_pan_joint, written out from its script's docstring.
fn swing_rad(t: f64, t0: f64) -> f64 {
    let u = ((t - t0) / 2.0).clamp(0.0, 1.0);
    PI / 2.0 - PI * (3.0 * u * u - 2.0 * u * u * u)
}

/// Writes messages as given (topic, type, receive time, bytes), in that order, with the mcap
/// crate directly, so that a test can make any bag, bad ones included.
fn write_raw(
    path: &Path,
    messages: &[(&str, &str, u64, Vec<u8>)],
    compression: Option<mcap::Compression>,
) {
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .compression(compression)
        .create(file)
        .unwrap();
    let mut channels = BTreeMap::new();
    for (i, (topic, type_name, t, data)) in messages.iter().enumerate() {
        let id = *channels.entry(*topic).or_insert_with(|| {
            let schema = w
                .add_schema(type_name, "ros2msg", JOINT_STATE_DEFINITION.as_bytes())
                .unwrap();
            w.add_channel(schema, topic, "cdr", &BTreeMap::new())
                .unwrap()
        });
        w.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: id,
                sequence: u32::try_from(i).unwrap(),
                log_time: *t,
                publish_time: *t,
            },
            data,
        )
        .unwrap();
    }
    w.finish().unwrap();
}

fn js(stamp_ns: i64, names: &[&str], positions: &[f64]) -> Vec<u8> {
    encode_joint_state(stamp_ns, "", names, positions)
}

fn load(
    path: &Path,
    topic: &str,
    joints: &[JointSpec],
    prefix: &str,
    period: f64,
) -> Result<Sampled, String> {
    let bag = read_bag(path, &|t, _| t == topic).map_err(|e| e.to_string())?;
    sample_joint_states(&bag, topic, &options(joints, prefix, period)).map_err(|e| e.to_string())
}

// ---- resampling against values derived by hand ----

#[test]
fn joint_states_are_resampled_linearly_between_messages() {
    // Messages at 0, 30 and 50 ms with a = 0, 0.3, 0.1 rad (b = -a); at a 10 ms period the
    // samples are 0, 0.1, 0.2, 0.3, 0.2, 0.1 rad: thirds of the first span, halves of the second.
    let path = tmp("linear.mcap");
    let at = |ms: u64, a: f64| {
        (
            "/joint_states",
            JOINT_STATE,
            ms * 1_000_000,
            js(0, &["a", "b"], &[a, -a]),
        )
    };
    write_raw(&path, &[at(0, 0.0), at(30, 0.3), at(50, 0.1)], None);
    let s = load(&path, "/joint_states", &joints(&["a", "b"]), "", 0.01).unwrap();
    let want: [f64; 6] = [0.0, 0.1, 0.2, 0.3, 0.2, 0.1];
    assert_eq!(s.rows.len(), want.len());
    for (row, w) in s.rows.iter().zip(want) {
        assert!((row[0] - w.to_degrees()).abs() < 1e-9, "{row:?} {w}");
        assert!((row[1] + w.to_degrees()).abs() < 1e-9);
    }
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("resampled from 3 messages")),
        "{:?}",
        s.warnings
    );
}

#[test]
fn header_stamps_give_the_times_and_zero_stamps_fall_back_to_receive_times() {
    // Received at 0, 10 and 20 ms, stamped 5 ms, 0 (unset: its receive time, 10 ms, counts)
    // and 25 ms: the times are 5, 10 and 25 ms.
    let path = tmp("stamps.mcap");
    write_raw(
        &path,
        &[
            ("/j", JOINT_STATE, 0, js(5_000_000, &["a"], &[0.0])),
            ("/j", JOINT_STATE, 10_000_000, js(0, &["a"], &[0.5])),
            (
                "/j",
                JOINT_STATE,
                20_000_000,
                js(25_000_000, &["a"], &[2.0]),
            ),
        ],
        None,
    );
    // Period 5 ms from 5 ms: 5, 10, 15, 20, 25 ms -> 0, 0.5, 1.0, 1.5, 2.0 rad.
    let s = load(&path, "/j", &joints(&["a"]), "", 0.005).unwrap();
    let got: Vec<f64> = s.rows.iter().map(|r| r[0].to_radians()).collect();
    for (g, w) in got.iter().zip([0.0, 0.5, 1.0, 1.5, 2.0]) {
        assert!((g - w).abs() < 1e-12, "{got:?}");
    }
    assert_eq!(got.len(), 5);
}

#[test]
fn prismatic_joints_become_mm_and_the_window_counts_from_the_bags_first_message() {
    let path = tmp("window.mcap");
    // Another topic's message at 0 is the bag's first; /j runs from 100 ms to 400 ms.
    let mut msgs = vec![(
        "/other",
        "std_msgs/msg/String",
        0u64,
        vec![0, 1, 0, 0, 1, 0, 0, 0, 0],
    )];
    for k in 1..=4u64 {
        #[allow(clippy::cast_precision_loss)]
        let v = k as f64 * 0.1;
        msgs.push(("/j", JOINT_STATE, k * 100_000_000, js(0, &["slide"], &[v])));
    }
    write_raw(&path, &msgs, None);
    let j = [JointSpec {
        name: "slide".into(),
        prismatic: true,
    }];
    let bag = read_bag(&path, &|t, _| t == "/j").unwrap();
    let mut o = options(&j, "", 0.05);
    o.from_s = Some(0.15);
    o.to_s = Some(0.3);
    let s = sample_joint_states(&bag, "/j", &o).unwrap();
    // 150, 200, 250, 300 ms: 0.15, 0.2, 0.25, 0.3 m = 150 .. 300 mm.
    let got: Vec<f64> = s.rows.iter().map(|r| r[0]).collect();
    assert_eq!(got.len(), 4, "{got:?}");
    for (g, w) in got.iter().zip([150.0, 200.0, 250.0, 300.0]) {
        assert!((g - w).abs() < 1e-9, "{got:?}");
    }
}

// ---- the shipped bags: both storages, a zstd MCAP from another project's writer ----

fn check_swing(s: &Sampled, t0: f64, period: f64) {
    for (k, row) in s.rows.iter().enumerate() {
        #[allow(clippy::cast_precision_loss)]
        let t = k as f64 * period;
        assert!(
            (row[0].to_radians() - swing_rad(t, t0)).abs() < 1e-9,
            "sample {k}: {} vs {}",
            row[0].to_radians(),
            swing_rad(t, t0)
        );
        assert!((row[1] + 20.0).abs() < 1e-9 && (row[2] - 20.0).abs() < 1e-9);
    }
}

#[test]
fn the_shipped_mcap_and_db3_bags_read_the_same_two_arms() {
    let mcap = root().join("configs/ros2/two_arms.mcap");
    let db3 = root().join("configs/ros2/two_arms_db3");
    let j = ur5_joints();
    for path in [&mcap, &db3] {
        let left = load(path, "/joint_states", &j, "left_", 0.02).unwrap();
        let right = load(path, "/joint_states", &j, "right_", 0.02).unwrap();
        // 4 s at 20 ms: 201 samples, on the 10 ms messages (no resampling between them).
        assert_eq!(left.rows.len(), 201);
        assert_eq!(right.rows.len(), 201);
        check_swing(&left, 0.5, 0.02);
        check_swing(&right, 0.7, 0.02);
        // The other arm's joints are reported once.
        let extra: Vec<&String> = left
            .warnings
            .iter()
            .filter(|w| w.contains("not this robot's"))
            .collect();
        assert_eq!(extra.len(), 1, "{:?}", left.warnings);
        assert!(extra[0].contains("'right_elbow_joint'"));
    }
    let a = read_bag(&mcap, &|_, _| false).unwrap();
    let b = read_bag(&db3, &|_, _| false).unwrap();
    assert_eq!(a.topics.len(), 3);
    assert_eq!(a.span_ns, b.span_ns);
    for (x, y) in a.topics.iter().zip(&b.topics) {
        assert_eq!(
            (&x.name, &x.type_name, x.count),
            (&y.name, &y.type_name, y.count)
        );
    }
}

#[test]
fn an_lz4_and_an_uncompressed_mcap_read_as_the_zstd_one() {
    // The shipped (zstd) bag's left arm rewritten by workcell's writer, lz4 and uncompressed.
    let j = ur5_joints();
    let zstd = load(
        &root().join("configs/ros2/two_arms.mcap"),
        "/joint_states",
        &j,
        "left_",
        0.01,
    )
    .unwrap();
    let names: Vec<String> = UR5.iter().map(|n| format!("left_{n}")).collect();
    let states = zstd
        .rows
        .iter()
        .enumerate()
        .map(|(k, r)| {
            (
                i64::try_from(k).unwrap() * 10_000_000,
                r.iter().map(|v| v.to_radians()).collect(),
            )
        })
        .collect();
    let topic = OutTopic {
        topic: "/left/joint_states".into(),
        joint_names: names,
        states,
    };
    for (c, name) in [
        (Compression::Lz4, "lz4.mcap"),
        (Compression::None, "plain.mcap"),
        (Compression::Zstd, "zstd.mcap"),
    ] {
        let path = tmp(name);
        write_mcap(
            std::fs::File::create(&path).unwrap(),
            std::slice::from_ref(&topic),
            c,
        )
        .unwrap();
        let back = load(&path, "/left/joint_states", &j, "left_", 0.01).unwrap();
        assert_eq!(back.rows.len(), zstd.rows.len());
        for (a, b) in back.rows.iter().zip(&zstd.rows) {
            for (x, y) in a.iter().zip(b) {
                assert!((x.to_radians() - y.to_radians()).abs() < 1e-9);
            }
        }
    }
    // The lz4 file really holds lz4 chunks.
    let bytes = std::fs::read(tmp("lz4.mcap")).unwrap();
    assert!(bytes.windows(3).any(|w| w == b"lz4"));
}

// ---- interpolation against ros2_control's formulas ----

fn point(p: &[f64], v: &[f64], a: &[f64], t_s: f64) -> TrajectoryPoint {
    TrajectoryPoint {
        positions: p.to_vec(),
        velocities: v.to_vec(),
        accelerations: a.to_vec(),
        #[allow(clippy::cast_possible_truncation)]
        time_from_start_ns: (t_s * 1e9).round() as i64,
    }
}

fn sampled(points: Vec<TrajectoryPoint>, period: f64) -> Vec<f64> {
    let t = JointTrajectory {
        stamp_ns: 0,
        joint_names: vec!["a".into()],
        points,
    };
    let j = joints(&["a"]);
    let mut w = Vec::new();
    let m = map_trajectory(&t, &j, "", &mut w).unwrap();
    sample_trajectory(&m, &j, period, 1_000_000, w)
        .unwrap()
        .rows
        .iter()
        .map(|r| r[0].to_radians())
        .collect()
}

#[test]
fn positions_only_are_linear() {
    // 0 at 0 s, 1 at 1 s, 3 at 2 s; quarter seconds: 0, .25, .5, .75, 1, 1.5, 2, 2.5, 3.
    let got = sampled(
        vec![
            point(&[0.0], &[], &[], 0.0),
            point(&[1.0], &[], &[], 1.0),
            point(&[3.0], &[], &[], 2.0),
        ],
        0.25,
    );
    let want = [0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0];
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "{got:?}");
    }
}

#[test]
fn velocities_give_the_cubic_hermite_of_the_controller() {
    // pa = 0.2, va = 0.5, pb = 1.0, vb = -0.3, T = 2 s: the controller's coefficients
    // c2 = (-3pa + 3pb - 2va T - vb T) / T^2, c3 = (2pa - 2pb + va T + vb T) / T^3.
    let (pa, va, pb, vb, tt) = (0.2, 0.5, 1.0, -0.3, 2.0);
    let c2 = (-3.0 * pa + 3.0 * pb - 2.0 * va * tt - vb * tt) / (tt * tt);
    let c3 = (2.0 * pa - 2.0 * pb + va * tt + vb * tt) / (tt * tt * tt);
    let got = sampled(
        vec![point(&[pa], &[va], &[], 0.0), point(&[pb], &[vb], &[], tt)],
        0.1,
    );
    assert_eq!(got.len(), 21);
    for (k, g) in got.iter().enumerate() {
        #[allow(clippy::cast_precision_loss)]
        let t = k as f64 * 0.1;
        let want = pa + va * t + c2 * t * t + c3 * t * t * t;
        assert!((g - want).abs() < 1e-12, "t = {t}: {g} vs {want}");
    }
    // Rest to rest over 1 s, 0 -> 1: 3u^2 - 2u^3, at u = 1/4: 0.15625.
    let got = sampled(
        vec![
            point(&[0.0], &[0.0], &[], 0.0),
            point(&[1.0], &[0.0], &[], 1.0),
        ],
        0.25,
    );
    assert!((got[1] - 0.15625).abs() < 1e-12);
}

#[test]
fn accelerations_give_the_quintic_of_the_controller() {
    let (pa, va, aa, pb, vb, ab, tt) = (0.1, 0.4, -0.2, 0.9, 0.1, 0.3, 1.5);
    let t2 = tt * tt;
    let c = [
        pa,
        va,
        aa / 2.0,
        (-20.0 * pa + 20.0 * pb - 3.0 * aa * t2 + ab * t2 - 12.0 * va * tt - 8.0 * vb * tt)
            / (2.0 * t2 * tt),
        (30.0 * pa - 30.0 * pb + 3.0 * aa * t2 - 2.0 * ab * t2 + 16.0 * va * tt + 14.0 * vb * tt)
            / (2.0 * t2 * t2),
        (-12.0 * pa + 12.0 * pb - aa * t2 + ab * t2 - 6.0 * va * tt - 6.0 * vb * tt)
            / (2.0 * t2 * t2 * tt),
    ];
    let got = sampled(
        vec![
            point(&[pa], &[va], &[aa], 0.0),
            point(&[pb], &[vb], &[ab], tt),
        ],
        0.05,
    );
    assert_eq!(got.len(), 31);
    for (k, g) in got.iter().enumerate() {
        #[allow(clippy::cast_precision_loss)]
        let t = k as f64 * 0.05;
        let want: f64 = c
            .iter()
            .enumerate()
            .map(|(i, ci)| ci * t.powi(i32::try_from(i).unwrap()))
            .sum();
        assert!((g - want).abs() < 1e-12, "t = {t}: {g} vs {want}");
    }
    // Rest to rest 0 -> 1 over 1 s: 10u^3 - 15u^4 + 6u^5, at u = 1/4: 0.103515625.
    let got = sampled(
        vec![
            point(&[0.0], &[0.0], &[0.0], 0.0),
            point(&[1.0], &[0.0], &[0.0], 1.0),
        ],
        0.25,
    );
    assert!((got[1] - 0.103_515_625).abs() < 1e-12);
    // A segment where one end lacks accelerations is cubic, as in the controller.
    let got = sampled(
        vec![
            point(&[0.0], &[0.0], &[0.0], 0.0),
            point(&[1.0], &[0.0], &[], 1.0),
        ],
        0.25,
    );
    assert!((got[1] - 0.15625).abs() < 1e-12);
}

#[test]
fn the_shipped_trajectory_topic_reproduces_the_recorded_cubic() {
    // Hermite points of a cubic (positions and velocities at u = 0, 1/2, 1) interpolate it
    // exactly; the message is received 0.5 s after the bag starts, its stamp zero.
    let path = root().join("configs/ros2/two_arms.mcap");
    let topic = "/left_arm_controller/joint_trajectory";
    let bag = read_bag(&path, &|t, _| t == topic).unwrap();
    let j = ur5_joints();
    let s = sample_bag_trajectories(&bag, topic, &options(&j, "left_", 0.02)).unwrap();
    assert_eq!(s.rows.len(), 101);
    for (k, row) in s.rows.iter().enumerate() {
        #[allow(clippy::cast_precision_loss)]
        let t = 0.5 + k as f64 * 0.02;
        assert!(
            (row[0].to_radians() - swing_rad(t, 0.5)).abs() < 1e-9,
            "{k}"
        );
    }
}

// ---- trajectory files ----

#[test]
fn a_trajectory_written_as_yaml_reads_back_to_1e_9_rad() {
    let j = ur5_joints();
    let rows: Vec<Vec<f64>> = (0..50)
        .map(|k| {
            let t = f64::from(k) * 0.02;
            (0..6)
                .map(|i| (t * 3.0 + f64::from(i)).sin() * 170.0 + 1e-7)
                .collect()
        })
        .collect();
    let t = from_samples(&rows, &j, "left_", 0.02);
    let yaml = to_yaml(&t);
    let back = parse_trajectory(Path::new("left.yaml"), &yaml).unwrap();
    assert_eq!(back, t);
    let mut w = Vec::new();
    let m = map_trajectory(&back, &j, "left_", &mut w).unwrap();
    let s = sample_trajectory(&m, &j, 0.02, 1_000_000, w).unwrap();
    assert_eq!(s.rows.len(), rows.len());
    for (a, b) in s.rows.iter().zip(&rows) {
        for (x, y) in a.iter().zip(b) {
            assert!((x.to_radians() - y.to_radians()).abs() < 1e-9);
        }
    }
}

#[test]
fn echo_output_json_and_goals_are_read() {
    let echo = "header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: ''\njoint_names:\n- a\npoints:\n- positions:\n  - 0.5\n  velocities: []\n  accelerations: []\n  effort: []\n  time_from_start:\n    sec: 1\n    nanosec: 500000000\n---\n";
    let t = parse_trajectory(Path::new("p.yaml"), echo).unwrap();
    assert_eq!(t.points[0].time_from_start_ns, 1_500_000_000);
    assert_eq!(t.points[0].positions, vec![0.5]);
    let json =
        r#"{"joint_names": ["a"], "points": [{"positions": [0.5], "time_from_start": 1.5}]}"#;
    let u = parse_trajectory(Path::new("p.json"), json).unwrap();
    assert_eq!(u.points, t.points);
    let goal = "trajectory:\n  joint_names: [a]\n  points:\n  - positions: [0.5]\n    time_from_start: {sec: 1, nanosec: 500000000}\n";
    assert_eq!(
        parse_trajectory(Path::new("g.yaml"), goal).unwrap().points,
        t.points
    );
}

// ---- bad input: file, topic and what is wrong ----

fn bad_stream(name: &str, messages: &[(&str, &str, u64, Vec<u8>)], j: &[&str]) -> String {
    let path = tmp(name);
    write_raw(&path, messages, Some(mcap::Compression::Zstd));
    let e = load(&path, "/j", &joints(j), "", 0.01).unwrap_err();
    assert!(e.contains(name) && e.contains("'/j'"), "{e}");
    e
}

#[test]
fn an_unknown_topic_lists_the_topics_with_types_and_counts() {
    let e = load(
        &root().join("configs/ros2/two_arms.mcap"),
        "/joint_state",
        &ur5_joints(),
        "left_",
        0.02,
    )
    .unwrap_err();
    assert!(
        e.contains("two_arms.mcap") && e.contains("'/joint_state'") && e.contains("no such topic"),
        "{e}"
    );
    assert!(
        e.contains("'/joint_states' (sensor_msgs/msg/JointState, 401 messages)"),
        "{e}"
    );
    assert!(
        e.contains("'/rosout_text' (std_msgs/msg/String, 2 messages)"),
        "{e}"
    );
}

#[test]
fn a_topic_of_another_type_is_refused() {
    let e = load(
        &root().join("configs/ros2/two_arms.mcap"),
        "/rosout_text",
        &ur5_joints(),
        "",
        0.02,
    )
    .unwrap_err();
    assert!(
        e.contains("'/rosout_text'")
            && e.contains("std_msgs/msg/String")
            && e.contains("JointState"),
        "{e}"
    );
}

#[test]
fn a_corrupt_chunk_and_a_truncated_file_are_refused() {
    let good = std::fs::read(root().join("configs/ros2/two_arms.mcap")).unwrap();
    // A byte in the middle of the (zstd) chunk flipped: the chunk's CRC or its decompression fails.
    // Records after the 8-byte magic: opcode, u64 length, body; the chunk is opcode 0x06.
    let mut at = 8;
    let chunk = loop {
        let len =
            usize::try_from(u64::from_le_bytes(good[at + 1..at + 9].try_into().unwrap())).unwrap();
        if good[at] == 0x06 {
            break (at + 9, len);
        }
        at += 9 + len;
    };
    let mut bad = good.clone();
    bad[chunk.0 + chunk.1 / 2] ^= 0x5a;
    let path = tmp("corrupt.mcap");
    std::fs::write(&path, &bad).unwrap();
    let e = load(&path, "/joint_states", &ur5_joints(), "left_", 0.02).unwrap_err();
    assert!(
        e.contains("corrupt.mcap") && e.contains("corrupt or truncated MCAP"),
        "{e}"
    );
    for cut in [10, good.len() / 3, good.len() - 10] {
        let path = tmp("truncated.mcap");
        std::fs::write(&path, &good[..cut]).unwrap();
        let e = load(&path, "/joint_states", &ur5_joints(), "left_", 0.02).unwrap_err();
        assert!(
            e.contains("truncated.mcap") && e.contains("corrupt or truncated"),
            "{cut}: {e}"
        );
    }
    // Not an SQLite file at all.
    let path = tmp("junk.db3");
    std::fs::write(&path, b"not a database, not at all, not even close to one").unwrap();
    let e = load(&path, "/joint_states", &ur5_joints(), "", 0.02).unwrap_err();
    assert!(e.contains("junk.db3") && e.contains("SQLite"), "{e}");
}

#[test]
fn times_that_go_back_are_refused() {
    let e = bad_stream(
        "back.mcap",
        &[
            ("/j", JOINT_STATE, 0, js(30_000_000, &["a"], &[0.0])),
            (
                "/j",
                JOINT_STATE,
                10_000_000,
                js(20_000_000, &["a"], &[0.0]),
            ),
        ],
        &["a"],
    );
    assert!(
        e.contains("message 1") && e.contains("is before") && e.contains("message 0"),
        "{e}"
    );
}

#[test]
fn a_missing_joint_repeated_names_and_nan_are_refused() {
    let e = bad_stream(
        "missing.mcap",
        &[("/j", JOINT_STATE, 0, js(0, &["a"], &[0.0]))],
        &["b"],
    );
    assert!(
        e.contains("joint 'b' is missing") && e.contains("'a'"),
        "{e}"
    );
    let e = bad_stream(
        "partial.mcap",
        &[("/j", JOINT_STATE, 0, js(0, &["a"], &[0.0]))],
        &["a", "b"],
    );
    assert!(e.contains("joint 'b' is missing"), "{e}");
    let e = bad_stream(
        "twice.mcap",
        &[("/j", JOINT_STATE, 0, js(0, &["a", "a"], &[0.0, 1.0]))],
        &["a"],
    );
    assert!(e.contains("'a' appears twice"), "{e}");
    let e = bad_stream(
        "nan.mcap",
        &[("/j", JOINT_STATE, 0, js(0, &["a"], &[f64::NAN]))],
        &["a"],
    );
    assert!(e.contains("joint 'a' has position NaN"), "{e}");
    // A message cut short (a huge length inside) names the message.
    let mut cut = js(0, &["a"], &[0.0]);
    cut[12] = 0xff;
    cut[13] = 0xff;
    let e = bad_stream("cut.mcap", &[("/j", JOINT_STATE, 0, cut)], &["a"]);
    assert!(e.contains("message 0"), "{e}");
}

#[test]
fn a_gap_longer_than_ten_periods_is_a_warning_with_its_time_and_length() {
    let path = tmp("gap.mcap");
    write_raw(
        &path,
        &[
            ("/j", JOINT_STATE, 0, js(0, &["a"], &[0.0])),
            ("/j", JOINT_STATE, 10_000_000, js(0, &["a"], &[0.0])),
            ("/j", JOINT_STATE, 200_000_000, js(0, &["a"], &[1.0])),
        ],
        None,
    );
    let s = load(&path, "/j", &joints(&["a"]), "", 0.01).unwrap();
    let gap: Vec<&String> = s
        .warnings
        .iter()
        .filter(|w| w.contains("a gap of"))
        .collect();
    assert_eq!(gap.len(), 1, "{:?}", s.warnings);
    assert!(
        gap[0].contains("a gap of 0.19 s") && gap[0].contains("at 0.01 s"),
        "{}",
        gap[0]
    );
}

#[test]
fn bad_trajectories_are_refused_naming_the_point() {
    let j = joints(&["a"]);
    let check = |points: Vec<TrajectoryPoint>, names: &[&str], want: &str| {
        let t = JointTrajectory {
            stamp_ns: 0,
            joint_names: names.iter().map(|s| (*s).into()).collect(),
            points,
        };
        let e = map_trajectory(&t, &j, "", &mut Vec::new()).unwrap_err();
        assert!(e.contains(want), "{e}");
    };
    check(
        vec![point(&[0.0], &[], &[], 1.0), point(&[1.0], &[], &[], 1.0)],
        &["a"],
        "points[1].time_from_start 1 s is not after points[0]",
    );
    check(
        vec![point(&[f64::NAN], &[], &[], 0.0)],
        &["a"],
        "points[0].positions of joint 'a' is NaN",
    );
    check(
        vec![point(&[0.0, 1.0], &[], &[], 0.0)],
        &["a"],
        "points[0].positions has 2 values for 1 joint_names",
    );
    check(
        vec![point(&[0.0], &[], &[1.0], 0.0)],
        &["a"],
        "accelerations but no velocities",
    );
    check(
        vec![point(&[0.0, 0.0], &[], &[], 0.0)],
        &["a", "a"],
        "'a' appears twice",
    );
    check(
        vec![point(&[0.0], &[], &[], 0.0)],
        &["b"],
        "joint 'a' is missing from joint_names ['b']",
    );
    let e = parse_trajectory(
        Path::new("plan.yaml"),
        "joint_names: [a]\npoints:\n- positions: [zero]\n  time_from_start: 0\n",
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("plan.yaml") && e.to_string().contains("line"),
        "{e}"
    );
}

// ---- xacro ----

use workcell::input::model::urdf::{Resolver, parse_urdf};
use workcell::input::ros2::xacro::expand_xacro;

fn xacro_dir() -> PathBuf {
    root().join("tests/fixtures/xacro")
}

#[test]
fn a_xacro_expands_to_the_hand_expanded_urdf_frame_for_frame() {
    let dir = xacro_dir();
    let args: BTreeMap<String, String> =
        [("name", "short"), ("prefix", "left_"), ("forearm", "short")]
            .iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect();
    let paths = vec![dir.join("pkgs")];
    let text = expand_xacro(&dir.join("arm.urdf.xacro"), &args, &paths).unwrap();
    let resolver = Resolver::disk(paths);
    let xacro = parse_urdf(&dir.join("arm.urdf.xacro"), &text, &resolver, None).unwrap();
    let hand_path = dir.join("arm_short_expanded.urdf");
    let hand_text = std::fs::read_to_string(&hand_path).unwrap();
    let hand = parse_urdf(&hand_path, &hand_text, &resolver, None).unwrap();
    assert_eq!(xacro.name, "short");
    assert_eq!(xacro.joint_names(), hand.joint_names());
    assert_eq!(
        xacro.joint_names(),
        [
            "left_shoulder_joint",
            "left_upper_arm_joint",
            "left_forearm_joint"
        ]
    );
    for (a, b) in xacro.joints.iter().zip(&hand.joints) {
        assert!(
            (a.range_deg[0] - b.range_deg[0]).abs() < 1e-9
                && (a.range_deg[1] - b.range_deg[1]).abs() < 1e-9
        );
    }
    // Random poses within the ranges (a fixed linear congruential sequence).
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        #[allow(clippy::cast_precision_loss)]
        let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
        u
    };
    for _ in 0..200 {
        let q: Vec<f64> = hand
            .joints
            .iter()
            .map(|j| j.range_deg[0] + (j.range_deg[1] - j.range_deg[0]) * next())
            .collect();
        let fa = xacro.link_frames_deg(&q);
        let fb = hand.link_frames_deg(&q);
        assert_eq!(fa.len(), fb.len());
        for (a, b) in fa.iter().zip(&fb) {
            assert!(
                (a.translation.vector - b.translation.vector).norm() < 1e-9,
                "{a} vs {b}"
            );
            assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
        }
    }
    // The default arguments take the other branch of xacro:if / unless: a longer forearm box.
    let text = expand_xacro(
        &dir.join("arm.urdf.xacro"),
        &BTreeMap::new(),
        &[dir.join("pkgs")],
    )
    .unwrap();
    assert!(
        text.contains("name=\"arm\"") && text.contains("forearm_joint") && text.contains("0.49"),
        "{text}"
    );
    assert!(!text.contains("left_"));
}

#[test]
fn xacro_errors_name_the_file_the_line_and_the_macro_or_property() {
    let dir = xacro_dir();
    let e = expand_xacro(&dir.join("bad_macro.urdf.xacro"), &BTreeMap::new(), &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad_macro.urdf.xacro")
            && e.contains("'radius'")
            && e.contains("'wheel'")
            && e.contains("line 3"),
        "{e}"
    );
    let e = expand_xacro(&dir.join("bad_property.urdf.xacro"), &BTreeMap::new(), &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad_property.urdf.xacro") && e.contains("width") && e.contains("line 6"),
        "{e}"
    );
    let e = expand_xacro(
        &dir.join("arm.urdf.xacro"),
        &BTreeMap::new(),
        std::slice::from_ref(&dir),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("arm_description") && e.contains("package_paths"),
        "{e}"
    );
}

// ---- the command line: scenarios, bag, export ----

fn workcell(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_shipped_bag_scenario_collides_and_a_delay_fixes_it() {
    let file = root().join("configs/ros2/two-arms-bag.toml");
    let (code, out, err) = workcell(&["check", file.to_str().unwrap()]);
    assert_eq!(code, 3, "{out}{err}");
    assert!(out.contains("T = 200 samples (4 s)"), "{out}");
}

#[test]
fn bag_lists_topics_types_counts_span_and_joints() {
    let file = root().join("configs/ros2/two_arms.mcap");
    let (code, out, _) = workcell(&["bag", file.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["schema"], "workcell.bag/1");
    assert_eq!(v["storage"], "mcap");
    assert_eq!(v["duration_s"], 4.0);
    let topics = v["topics"].as_array().unwrap();
    let js = topics
        .iter()
        .find(|t| t["name"] == "/joint_states")
        .unwrap();
    assert_eq!(js["type"], "sensor_msgs/msg/JointState");
    assert_eq!(js["count"], 401);
    assert_eq!(js["joint_names"].as_array().unwrap().len(), 12);
    assert_eq!(js["joint_names"][0], "left_shoulder_pan_joint");
    let tr = topics
        .iter()
        .find(|t| t["name"] == "/left_arm_controller/joint_trajectory")
        .unwrap();
    assert_eq!(tr["span_s"], serde_json::json!([0.5, 2.5]));
    let (code, out, _) = workcell(&[
        "bag",
        root().join("configs/ros2/two_arms_db3").to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    assert!(
        out.contains("sqlite3 bag")
            && out.contains("/rosout_text  std_msgs/msg/String  2 messages"),
        "{out}"
    );
    let (code, _, err) = workcell(&["bag", "no-such-bag.mcap"]);
    assert_eq!(code, 2);
    assert!(err.contains("no-such-bag.mcap"), "{err}");
}

fn scenario_with(motion: &str, extra: &str) -> PathBuf {
    let bag = root().join("configs/ros2/two_arms.mcap");
    let text = format!(
        "name = \"t\"\n{extra}margin_mm = 20.0\n\n[[robot]]\nname = \"a\"\nmodel = \"ur5\"\nbase_mm = [0.0, 0.0, 0.0]\n\n[robot.motion]\n{motion}\n\n[[robot]]\nname = \"b\"\nmodel = \"ur5\"\nbase_mm = [3000.0, 0.0, 0.0]\n\n[robot.motion]\nkind = \"ros2_bag\"\nfile = \"{}\"\njoint_prefix = \"right_\"\n",
        bag.display()
    );
    let path = tmp(&format!("scenario-{}.toml", text.len()));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn bad_ros_input_in_a_scenario_exits_2_naming_the_file_and_topic() {
    let bag = root().join("configs/ros2/two_arms.mcap");
    let bag = bag.display();
    let cases = [
        (format!("kind = \"ros2_bag\"\nfile = \"{bag}\"\ntopic = \"/nope\"\njoint_prefix = \"left_\""), "period_s = 0.02\n", vec!["two_arms.mcap", "'/nope'", "'/joint_states' (sensor_msgs/msg/JointState, 401 messages)"]),
        (format!("kind = \"ros2_bag\"\nfile = \"{bag}\"\njoint_prefix = \"middle_\""), "period_s = 0.02\n", vec!["'middle_shoulder_pan_joint' is missing"]),
        (format!("kind = \"ros2_bag\"\nfile = \"{bag}\"\njoint_prefix = \"left_\""), "", vec!["period_s"]),
        (format!("kind = \"ros2_bag\"\nfile = \"{bag}\"\ncsv = \"x.csv\""), "period_s = 0.02\n", vec!["motion.csv'", "not used by a 'ros2_bag' motion"]),
        ("kind = \"cubic\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\nto_deg = [0, 0, 0, 0, 0, 0]\ntopic = \"/j\"".to_owned(), "samples = 10\nperiod_s = 0.02\n", vec!["motion.topic'", "not used by a 'cubic' motion"]),
        (format!("kind = \"ros2_bag\"\nfile = \"{bag}\"\nfrom_s = 3.0\nto_s = 2.0\njoint_prefix = \"left_\""), "period_s = 0.02\n", vec!["motion.to_s'", "after from_s"]),
    ];
    for (motion, extra, wants) in cases {
        let path = scenario_with(&motion, extra);
        let (code, out, err) = workcell(&["check", path.to_str().unwrap()]);
        assert_eq!(code, 2, "{motion}: {out}{err}");
        for w in wants {
            assert!(err.contains(w), "{motion}: wanted {w}: {err}");
        }
    }
}

#[test]
fn export_writes_trajectories_and_an_mcap_that_read_back_to_1e_9_rad() {
    let file = root().join("configs/ros2/two-arms-bag.toml");
    let out = tmp("export");
    let _ = std::fs::remove_dir_all(&out);
    let (yaml_dir, csv_dir, mcap) = (out.join("yaml"), out.join("csv"), out.join("plan.mcap"));
    let (code, stdout, err) = workcell(&[
        "export",
        file.to_str().unwrap(),
        "--delay",
        "26",
        "--csv",
        csv_dir.to_str().unwrap(),
        "--joint-trajectory",
        yaml_dir.to_str().unwrap(),
        "--mcap",
        mcap.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}{err}");
    let j = ur5_joints();
    let bag = read_bag(&mcap, &|_, _| true).unwrap();
    for (robot, prefix) in [("left", "left_"), ("right", "right_")] {
        // The CSV export's angles read back exactly: the reference.
        let csv = std::fs::read_to_string(csv_dir.join(format!("{robot}.csv"))).unwrap();
        let want: Vec<Vec<f64>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').skip(2).map(|c| c.parse().unwrap()).collect())
            .collect();
        assert_eq!(want.len(), 227, "makespan 200 + 26, both robots to its end");
        let yaml = std::fs::read_to_string(yaml_dir.join(format!("{robot}.yaml"))).unwrap();
        let t = parse_trajectory(Path::new("x.yaml"), &yaml).unwrap();
        assert_eq!(t.joint_names[0], format!("{prefix}shoulder_pan_joint"));
        assert_eq!(t.points.len(), 227);
        assert_eq!(t.points[226].time_from_start_ns, 4_520_000_000);
        let mut w = Vec::new();
        let m = map_trajectory(&t, &j, prefix, &mut w).unwrap();
        let from_yaml = sample_trajectory(&m, &j, 0.02, 1_000_000, w).unwrap();
        let from_mcap = sample_joint_states(
            &bag,
            &format!("/{robot}/joint_states"),
            &options(&j, prefix, 0.02),
        )
        .unwrap();
        for got in [&from_yaml.rows, &from_mcap.rows] {
            assert_eq!(got.len(), want.len());
            for (a, b) in got.iter().zip(&want) {
                for (x, y) in a.iter().zip(b) {
                    assert!(
                        (x.to_radians() - y.to_radians()).abs() < 1e-9,
                        "{robot}: {x} vs {y}"
                    );
                }
            }
        }
        // The right arm waits 26 samples at its start: 27 points that hold still, then its
        // recording (which starts moving after its sample 35).
        if robot == "right" {
            assert!(
                t.points[..27]
                    .iter()
                    .all(|p| p.positions == t.points[0].positions)
            );
            assert_ne!(t.points[26 + 36].positions, t.points[0].positions);
        }
    }
    // A scenario reads the written trajectories back as joint_trajectory motions.
    let scenario = out.join("back.toml");
    std::fs::write(
        &scenario,
        "name = \"back\"\nperiod_s = 0.02\nmargin_mm = 20.0\n\n[[robot]]\nname = \"left\"\nmodel = \"ur5\"\nbase_mm = [0.0, 0.0, 0.0]\n\n[robot.motion]\nkind = \"joint_trajectory\"\nfile = \"yaml/left.yaml\"\njoint_prefix = \"left_\"\n\n[[robot]]\nname = \"right\"\nmodel = \"ur5\"\nbase_mm = [1300.0, 0.0, 0.0]\nbase_yaw_deg = 180.0\n\n[robot.motion]\nkind = \"ros2_bag\"\nfile = \"plan.mcap\"\ntopic = \"/right/joint_states\"\njoint_prefix = \"right_\"\n",
    )
    .unwrap();
    let (code, stdout, err) = workcell(&["check", scenario.to_str().unwrap()]);
    assert_eq!(
        code, 0,
        "the exported plan is collision-free as programmed: {stdout}{err}"
    );
    // Nothing is overwritten.
    let (code, _, err) = workcell(&[
        "export",
        file.to_str().unwrap(),
        "--delay",
        "26",
        "--mcap",
        mcap.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("already exists"), "{err}");
}

#[test]
fn a_xacro_model_in_a_scenario_takes_its_args_and_package_paths() {
    let dir = xacro_dir();
    let text = format!(
        "name = \"x\"\nsamples = 10\nmargin_mm = 0.0\npackage_paths = [\"{}\"]\n\n[[robot]]\nname = \"a\"\nmodel = \"{}\"\nxacro_args = {{ prefix = \"left_\", forearm = \"short\" }}\nbase_mm = [0.0, 0.0, 0.0]\n\n[robot.motion]\nkind = \"cubic\"\nfrom_deg = [0, 0, 0]\nto_deg = [90, 0, 0]\n\n[[robot]]\nname = \"b\"\nmodel = \"{}\"\nbase_mm = [3000.0, 0.0, 0.0]\n\n[robot.motion]\nkind = \"cubic\"\nfrom_deg = [0, 0, 0]\nto_deg = [0, 0, 0]\n",
        dir.join("pkgs").display(),
        dir.join("arm.urdf.xacro").display(),
        dir.join("arm.urdf.xacro").display(),
    );
    let path = tmp("xacro-scenario.toml");
    std::fs::write(&path, text).unwrap();
    let (code, out, err) = workcell(&["check", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    let bad = tmp("xacro-bad.toml");
    std::fs::write(
        &bad,
        format!(
            "name = \"x\"\nsamples = 10\nmargin_mm = 0.0\n\n[[robot]]\nname = \"a\"\nmodel = \"{}\"\nbase_mm = [0.0, 0.0, 0.0]\n\n[robot.motion]\nkind = \"cubic\"\nfrom_deg = [0]\nto_deg = [0]\n\n[[robot]]\nname = \"b\"\nmodel = \"ur5\"\nxacro_args = {{ a = \"b\" }}\nbase_mm = [3000.0, 0.0, 0.0]\n\n[robot.motion]\nkind = \"cubic\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\nto_deg = [0, 0, 0, 0, 0, 0]\n",
            dir.join("bad_macro.urdf.xacro").display()
        ),
    )
    .unwrap();
    let (code, _, err) = workcell(&["check", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bad_macro.urdf.xacro:3:1") && err.contains("wheel"),
        "{err}"
    );
}

#[test]
fn follow_joint_trajectory_feedback_is_read_by_its_actual_point() {
    use workcell::input::ros2::cdr::CdrWriter;
    use workcell::input::ros2::msgs::FJT_FEEDBACK_MESSAGE;
    // goal_id (16 bytes), header, joint_names, desired (0.9 rad: not what the arm did), actual.
    let feedback = |stamp_s: i32, actual: f64| {
        let mut w = CdrWriter::new();
        for _ in 0..4 {
            w.u32(0xdead_beef);
        }
        w.i32(stamp_s);
        w.u32(0);
        w.str("");
        w.len(1);
        w.str("a");
        for positions in [[0.9], [actual]] {
            w.f64_seq(&positions);
            w.f64_seq(&[]);
            w.f64_seq(&[]);
            w.f64_seq(&[]);
            w.i32(0);
            w.u32(0);
        }
        w.finish()
    };
    let path = tmp("feedback.mcap");
    write_raw(
        &path,
        &[
            (
                "/arm/follow_joint_trajectory/_action/feedback",
                FJT_FEEDBACK_MESSAGE,
                0,
                feedback(1, 0.0),
            ),
            (
                "/arm/follow_joint_trajectory/_action/feedback",
                FJT_FEEDBACK_MESSAGE,
                1,
                feedback(2, 1.0),
            ),
        ],
        None,
    );
    let s = load(
        &path,
        "/arm/follow_joint_trajectory/_action/feedback",
        &joints(&["a"]),
        "",
        0.5,
    )
    .unwrap();
    let got: Vec<f64> = s.rows.iter().map(|r| r[0].to_radians()).collect();
    assert_eq!(got.len(), 3);
    for (g, w) in got.iter().zip([0.0, 0.5, 1.0]) {
        assert!((g - w).abs() < 1e-12, "{got:?}");
    }
}
