//! Programmes (`kind = "programme"`), trapezoidal moves and timed logs.
//!
//! The trapezoid is checked against first principles (the minimal time of a bang-cruise-bang
//! move, written out here) and numerically between samples (finite differences of the pose at
//! many instants per sample), never against numbers the code printed.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

use proptest::prelude::*;

use workcell::input::motion::programme::{Move, Profile, Programme};
use workcell::input::motion::{Motion, to_f64};
use workcell::input::scenario::{Scenario, parse_scenario};
use workcell::kernel::pose::Pose;

fn parse(text: &str) -> Result<Scenario, String> {
    parse_scenario(Path::new("prog.toml"), text).map_err(|e| e.to_string())
}

/// The least time, seconds, a joint needs over `d` degrees from rest to rest under `v` and `a`.
fn least_time_s(d: f64, v: f64, a: f64) -> f64 {
    // Accelerate to v (takes v/a, covers v²/2a), cruise, decelerate; if the distance is too
    // short to reach v, accelerate to the middle and back: 2·√(d/a).
    if d >= v * v / a {
        d / v + v / a
    } else {
        2.0 * (d / a).sqrt()
    }
}

fn trapezoid(from: [f64; 3], to: [f64; 3], v: f64, a: f64, period: f64) -> Programme {
    Programme::new(
        Pose::from(from),
        vec![Move::Trapezoidal {
            to_deg: Pose::from(to),
            max_speed_deg_s: v,
            max_accel_deg_s2: a,
        }],
        Some(period),
    )
    .unwrap()
}

/// Checks speed and acceleration limits by finite differences at `per` instants per sample.
fn check_limits(p: &Programme, v: f64, a: f64, period: f64) {
    let per = 40;
    let dt = 1.0 / to_f64(per);
    let n = p.duration() * per;
    let at = |k: usize| p.pose_at_time(to_f64(k) * dt);
    for k in 0..n {
        let (x, y) = (at(k), at(k + 1));
        for j in 0..x.len() {
            let speed = (y[j] - x[j]).abs() / (dt * period);
            assert!(speed <= v * (1.0 + 1e-6) + 1e-9, "speed {speed} > {v}");
        }
    }
    for k in 1..n {
        let (x, y, z) = (at(k - 1), at(k), at(k + 1));
        for j in 0..x.len() {
            let accel = (z[j] - 2.0 * y[j] + x[j]).abs() / (dt * period).powi(2);
            assert!(accel <= a * (1.0 + 1e-4) + 1e-6, "accel {accel} > {a}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn trapezoids_reach_the_target_within_the_limits_in_the_least_whole_samples(
        d in prop::array::uniform3(-170.0_f64..170.0),
        v in 10.0_f64..200.0,
        a in 20.0_f64..1000.0,
        period in prop::sample::select(vec![0.01, 0.02, 0.05]),
    ) {
        let from = [5.0, -10.0, 20.0];
        let to = [from[0] + d[0], from[1] + d[1], from[2] + d[2]];
        let p = trapezoid(from, to, v, a, period);
        let n = p.duration();
        // Exactly the target at the end, and from the start at 0.
        let (end, start) = (p.pose_at_time(to_f64(n)), p.pose_at_time(0.0));
        prop_assert_eq!(end.as_slice(), &to[..]);
        prop_assert_eq!(start.as_slice(), &from[..]);
        check_limits(&p, v, a, period);
        // The slowest joint sets the time: no whole number of samples fewer would do.
        let longest = d.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let least = least_time_s(longest, v, a);
        prop_assert!(to_f64(n) * period >= least * (1.0 - 1e-9));
        prop_assert!(to_f64(n.saturating_sub(1)) * period < least);
        // Every joint arrives together: each is at the same fraction of its distance.
        let mid = p.pose_at_time(to_f64(n) / 3.0);
        let f = |j: usize| (mid[j] - from[j]) / d[j];
        if d.iter().all(|x| x.abs() > 1.0) {
            prop_assert!((f(0) - f(1)).abs() < 1e-9 && (f(1) - f(2)).abs() < 1e-9);
        }
    }
}

#[test]
fn a_worked_trapezoid_cruises_at_the_limit() {
    // 90 degrees at 90 deg/s and 360 deg/s², 0.02 s per sample: 90/90 + 90/360 = 1.25 s,
    // 62.5 samples, so 63 whole samples.
    let p = trapezoid([0.0; 3], [90.0, 45.0, 0.0], 90.0, 360.0, 0.02);
    assert_eq!(p.duration(), 63);
    check_limits(&p, 90.0, 360.0, 0.02);
}

#[test]
fn cubic_and_quintic_moves_rest_at_each_via_point() {
    let p = Programme::new(
        Pose::from([0.0, 0.0]),
        vec![
            Move::To {
                to_deg: Pose::from([60.0, -30.0]),
                samples: 12,
                profile: Profile::Cubic,
            },
            Move::Wait { samples: 3 },
            Move::To {
                to_deg: Pose::from([0.0, 30.0]),
                samples: 10,
                profile: Profile::Quintic,
            },
        ],
        None,
    )
    .unwrap();
    assert_eq!(p.duration(), 25);
    assert_eq!(p.pose_at_time(12.0).as_slice(), &[60.0, -30.0]);
    assert_eq!(p.pose_at_time(14.5).as_slice(), &[60.0, -30.0]);
    assert_eq!(p.pose_at_time(25.0).as_slice(), &[0.0, 30.0]);
    // Cubic midpoint is half way; the quintic's too (both are symmetric).
    assert!((p.pose_at_time(6.0)[0] - 30.0).abs() < 1e-12);
    assert!((p.pose_at_time(20.0)[1] - 0.0).abs() < 1e-12);
    // Quintic: 10u³ − 15u⁴ + 6u⁵ at u = 0.3 is 0.16308.
    let q = p.pose_at_time(15.0 + 3.0)[0];
    assert!((q - 60.0 * (1.0 - 0.16308)).abs() < 1e-9, "{q}");
    let m = Motion::Programme(p);
    assert_eq!(m.rest_samples(), vec![0, 12, 13, 14, 15, 25]);
    assert_eq!(m.via_points().len(), 3);
    // Speed bounds hold between samples: never below the finite differences.
    for s in 0..25 {
        for j in 0..2 {
            let bound = m.max_speed_deg(j, s);
            for k in 0..20 {
                let t = to_f64(s) + to_f64(k) / 20.0;
                let x = m.pose_at_time(t)[j];
                let y = m.pose_at_time(t + 0.05)[j];
                assert!((y - x).abs() / 0.05 <= bound + 1e-9, "s {s} j {j}");
            }
        }
    }
}

const HEAD: &str = r#"
name = "programmes"
margin_mm = 50.0
"#;

fn two_programmes(extra: &str, moves_a: &str) -> String {
    format!(
        r#"{HEAD}{extra}
[[robot]]
name = "a"
model = "puma560"
base_mm = [0.0, -1500.0, 0.0]
[robot.motion]
kind = "programme"
from_deg = [0, 0, 0, 0, 0, 0]
moves = [{moves_a}]

[[robot]]
name = "b"
model = "puma560"
base_mm = [0.0, 1500.0, 0.0]
[robot.motion]
kind = "programme"
from_deg = [0, 0, 0, 0, 0, 0]
moves = [{{ to_deg = [10, 0, 0, 0, 0, 0], samples = 40 }}]
"#
    )
}

#[test]
fn samples_are_optional_and_max_delay_is_three_times_the_longest() {
    let s = parse(&two_programmes(
        "",
        "{ to_deg = [90, 0, 0, 0, 0, 0], samples = 20 }, { wait = 5 }, \
         { to_deg = [0, 0, 0, 0, 0, 0], samples = 30, profile = \"quintic\" }",
    ))
    .unwrap();
    assert_eq!(s.robots[0].motion.duration(), 55);
    assert_eq!(s.samples, 55);
    assert_eq!(s.max_delay, 165);
    assert_eq!(s.period_s, None);
}

#[test]
fn a_trapezoidal_move_without_period_s_names_the_key() {
    let e = parse(&two_programmes(
        "",
        "{ to_deg = [90, 0, 0, 0, 0, 0], max_speed_deg_s = 90, max_accel_deg_s2 = 360 }",
    ))
    .unwrap_err();
    assert!(
        e.contains("'period_s'") && e.contains("max_speed_deg_s"),
        "{e}"
    );
    let s = parse(&two_programmes(
        "period_s = 0.02\n",
        "{ to_deg = [90, 0, 0, 0, 0, 0], max_speed_deg_s = 90, max_accel_deg_s2 = 360 }",
    ))
    .unwrap();
    // 1.25 s at 0.02 s per sample: 62.5, so 63 samples.
    assert_eq!(s.robots[0].motion.duration(), 63);
}

#[test]
fn bad_moves_say_which_move_and_key() {
    let cases = [
        ("{ to_deg = [90, 0, 0, 0, 0, 0] }", "moves[1].samples"),
        ("{ wait = 0 }", "moves[1].wait"),
        (
            "{ wait = 3 }, { to_deg = [90, 0, 0, 0, 0, 0], samples = 5, profile = \"septic\" }",
            "moves[2].profile",
        ),
        ("{ to_deg = [90, 0, 0], samples = 5 }", "moves[1].to_deg"),
        ("{ wait = 3, samples = 4 }", "moves[1].samples"),
        (
            "{ to_deg = [90, 0, 0, 0, 0, 0], samples = 5, speed = 3 }",
            "speed",
        ),
    ];
    for (moves, key) in cases {
        let e = parse(&two_programmes("", moves)).unwrap_err();
        assert!(e.contains(key), "{moves}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
    // A cubic motion needs the scenario's samples.
    let text = two_programmes("", "{ wait = 3 }").replace(
        "kind = \"programme\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\nmoves = [{ to_deg = [10, 0, 0, 0, 0, 0], samples = 40 }]",
        "kind = \"cubic\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\nto_deg = [1, 0, 0, 0, 0, 0]",
    );
    let e = parse(&text).unwrap_err();
    assert!(e.contains("'samples'") && e.contains("cubic"), "{e}");
}

#[test]
fn the_editor_edits_moves_with_undo_and_saves_them_without_loss() {
    use workcell::edit::Editor;
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/pick-and-place-hold.toml");
    let dir = std::env::temp_dir().join(format!("workcell-moves-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("cell.toml");
    std::fs::copy(&src, &file).unwrap();
    let original = std::fs::read_to_string(&file).unwrap();
    let mut e = Editor::open(&file).unwrap();
    assert_eq!(e.move_count(0), 2);
    let t0 = e.scenario().robots[0].motion.duration();
    e.set_move_samples(0, 0, 14).unwrap();
    assert_eq!(e.scenario().robots[0].motion.duration(), t0 + 4);
    e.set_move_target(0, 1, &[45.0, 0.0, 90.0, 0.0, 0.0, 0.0])
        .unwrap();
    assert_eq!(e.scenario().robots[0].motion.end_deg()[0], 45.0);
    e.insert_wait(0, 1, 5).unwrap();
    assert_eq!(e.move_count(0), 3);
    assert_eq!(e.scenario().robots[0].motion.duration(), t0 + 9);
    e.swap_moves(0, 0).unwrap();
    assert_eq!(
        e.scenario().robots[0].motion.rest_samples()[..6],
        [0, 1, 2, 3, 4, 5]
    );
    e.duplicate_move(0, 2).unwrap();
    assert_eq!(e.move_count(0), 4);
    e.remove_move(0, 3).unwrap();
    assert_eq!(e.move_count(0), 3);
    // A refused value leaves the scenario as it was.
    assert!(e.set_move_samples(0, 1, 0).is_err());
    // Everything outside the moves is as written: every comment line is still there.
    let text = e.text();
    for line in original.lines().filter(|l| l.starts_with('#')) {
        assert!(text.contains(line), "{line}");
    }
    assert!(text.contains("# back to the place"));
    e.save(false).unwrap();
    let saved = std::fs::read_to_string(&file).unwrap();
    assert_eq!(saved, text);
    let reloaded = Scenario::load(&file).unwrap();
    assert_eq!(reloaded.robots[0].motion, e.scenario().robots[0].motion);
    // Undo all six edits: the original text, byte for byte.
    for _ in 0..6 {
        assert!(e.undo());
    }
    assert_eq!(e.text(), original);
    assert!(e.remove_move(1, 0).is_ok());
    assert!(e.remove_move(1, 0).is_err(), "the last move stays");
    let _ = std::fs::remove_dir_all(&dir);
}

fn log_scenario(dir: &Path, period: Option<f64>, motion_extra: &str, csv: &str) -> PathBuf {
    std::fs::write(dir.join("log.csv"), csv).unwrap();
    let period = period.map_or_else(String::new, |p| format!("period_s = {p}\n"));
    let text = format!(
        "name = \"log\"\nmargin_mm = 50.0\n{period}\
         [[robot]]\nname = \"a\"\nmodel = \"puma560\"\nbase_mm = [0.0, -1500.0, 0.0]\n\
         [robot.motion]\nkind = \"samples\"\ncsv = \"log.csv\"\n{motion_extra}\n\
         [[robot]]\nname = \"b\"\nmodel = \"puma560\"\nbase_mm = [0.0, 1500.0, 0.0]\n\
         [robot.motion]\nkind = \"programme\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\n\
         moves = [{{ to_deg = [10, 0, 0, 0, 0, 0], samples = 4 }}]\n"
    );
    let file = dir.join("log.toml");
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn timed_logs_through_the_scenario_file() {
    let dir = std::env::temp_dir().join(format!("workcell-logs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // Joints in another order, an extra column, rows every 0.1 s read at 0.05 s.
    let csv = "t,joint6,joint5,joint4,joint3,joint2,joint1,gripper\n\
               0,0,0,0,0,0,0,1\n0.1,0,0,0,0,0,10,1\n0.2,0,0,0,0,0,10,0\n0.3,0,0,0,0,0,10,0\n";
    let file = log_scenario(
        &dir,
        Some(0.05),
        "time_column = \"t\"\nrest_speed_deg_s = 1.0",
        csv,
    );
    let s = Scenario::load(&file).unwrap();
    let m = &s.robots[0].motion;
    // 0.3 s at 0.05 s: 7 samples; joint1 is column 7 of the file.
    assert_eq!(m.duration(), 6);
    assert!((m.pose_deg(1)[0] - 5.0).abs() < 1e-9 && m.pose_deg(2)[0] == 10.0);
    // At rest from 0.1 s (sample 2) on: samples 3, 4, 5 are slow on both sides, and the end.
    assert_eq!(m.rest_samples(), vec![0, 3, 4, 5, 6]);
    assert!(s.load_warnings.iter().any(|w| w.contains("'gripper'")));
    assert!(s.load_warnings.iter().any(|w| w.contains("resampled")));
    // Without period_s, the time column is refused, naming the key.
    let file = log_scenario(&dir, None, "time_column = \"t\"", csv);
    let e = Scenario::load(&file).unwrap_err().to_string();
    assert!(e.contains("time_column") && e.contains("period_s"), "{e}");
    // A time that goes back names its line.
    let bad = "t,joint1,joint2,joint3,joint4,joint5,joint6\n0,0,0,0,0,0,0\n0.1,1,0,0,0,0,0\n0.05,2,0,0,0,0,0\n";
    let file = log_scenario(&dir, Some(0.1), "time_column = \"t\"", bad);
    let e = Scenario::load(&file).unwrap_err().to_string();
    assert!(e.contains("log.csv:4:") && e.contains("is before"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_timed_logs_warnings_reach_check_and_the_plan_json() {
    let dir = std::env::temp_dir().join(format!("workcell-log-warn-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let csv = "t,joint1,joint2,joint3,joint4,joint5,joint6,gripper\n\
               0,0,0,0,0,0,0,1\n0.1,10,0,0,0,0,0,1\n0.2,10,0,0,0,0,0,0\n";
    let file = log_scenario(&dir, Some(0.05), "time_column = \"t\"", csv);
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_workcell"))
            .args(args)
            .arg(&file)
            .output()
            .unwrap();
        String::from_utf8(out.stdout).unwrap()
    };
    let check = run(&["check", "--exit-zero"]);
    assert!(
        check.contains("warning:") && check.contains("'gripper'") && check.contains("resampled"),
        "{check}"
    );
    let check_json: serde_json::Value =
        serde_json::from_str(&run(&["check", "--exit-zero", "--json"])).unwrap();
    let texts = check_json["warnings"].as_array().unwrap();
    assert!(
        texts
            .iter()
            .any(|w| w.as_str().unwrap().contains("'gripper'"))
    );
    let plan: serde_json::Value =
        serde_json::from_str(&run(&["plan", "--exit-zero", "--json"])).unwrap();
    let load = plan["load_warnings"].as_array().unwrap();
    assert!(
        load.iter()
            .any(|w| w.as_str().unwrap().contains("resampled")),
        "{load:?}"
    );
    assert!(
        load.iter()
            .any(|w| w.as_str().unwrap().contains("'gripper'")),
        "{load:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
