//! Bad input: every fixture in `tests/invalid/` fails to load with its own message, and the
//! binary exits with status 2 and exactly one line on stderr. No input may panic.
//!
//! Each fixture's header comment says what is wrong with it. The `*.robot.toml` files there are
//! robot model files and the `*.csv` files motion CSVs, named by the scenario fixtures; the
//! fixtures in `tests/valid/` are their loadable neighbours.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;

use workcell::input::model::builtin::PUMA560_TOML;
use workcell::input::model::robot_file::parse_robot_model;
use workcell::input::scenario::csv::parse_motion_csv;
use workcell::input::scenario::{Scenario, parse_scenario};

fn tests_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests")
}

fn invalid(name: &str) -> PathBuf {
    tests_dir().join("invalid").join(name)
}

/// What the one-line message for a fixture must say.
struct Expect<'a> {
    /// The file the message names (the scenario, or the model file or CSV it refers to).
    file: &'a str,
    /// `line:column`, where the message has one.
    at: Option<(usize, usize)>,
    /// Key, bad value and the gist of the message.
    says: &'a [&'a str],
}

/// Loading fails with the expected message, and `workcell check` and `workcell plan` exit 2
/// with exactly that message as their only line on stderr and nothing on stdout.
fn assert_rejected(fixture: &str, expect: &Expect<'_>) {
    let path = invalid(fixture);
    let err = match Scenario::load(&path) {
        Ok(_) => panic!("{fixture} loaded, but it is invalid"),
        Err(e) => e,
    };
    let message = err.to_string();
    let named = invalid(expect.file);
    let prefix = match expect.at {
        Some((line, column)) => format!("{}:{line}:{column}: ", named.display()),
        None => format!("{}: ", named.display()),
    };
    assert!(
        message.starts_with(&prefix),
        "{fixture}: message should start with '{prefix}': {message}"
    );
    assert_eq!(err.file(), named.as_path(), "{fixture}");
    for needle in expect.says {
        assert!(
            message.contains(needle),
            "{fixture}: message should contain {needle:?}: {message}"
        );
    }
    assert!(!message.contains('\n'), "{fixture}: one line: {message:?}");

    for command in ["check", "plan"] {
        let out = Command::new(env!("CARGO_BIN_EXE_workcell"))
            .arg(command)
            .arg(&path)
            .output()
            .unwrap();
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(2), "{command} {fixture}: {stderr}");
        assert!(
            out.stdout.is_empty(),
            "{command} {fixture}: nothing on stdout"
        );
        assert_eq!(
            stderr,
            format!("error: {message}\n"),
            "{command} {fixture}: exactly one line on stderr"
        );
    }
}

#[test]
fn not_six_joint_values() {
    assert_rejected(
        "not-six-joints.toml",
        &Expect {
            file: "not-six-joints.toml",
            at: Some((13, 12)),
            says: &[
                "'robot[1].motion.from_deg'",
                "[135, -90, 90, 0, 0]",
                "needs 6 joint angles",
                "found 5",
            ],
        },
    );
}

#[test]
fn nan_joint_angle() {
    assert_rejected(
        "nan-joint.toml",
        &Expect {
            file: "nan-joint.toml",
            at: Some((24, 10)),
            says: &["'robot[2].motion.to_deg'", "NaN", "finite"],
        },
    );
}

#[test]
fn infinite_number() {
    assert_rejected(
        "infinite-base.toml",
        &Expect {
            file: "infinite-base.toml",
            at: Some((9, 11)),
            says: &["'robot[1].base_mm'", "[0, -inf, 0]", "finite"],
        },
    );
}

#[test]
fn zero_samples() {
    assert_rejected(
        "zero-samples.toml",
        &Expect {
            file: "zero-samples.toml",
            at: Some((3, 11)),
            says: &["'samples' = 0", "from 1"],
        },
    );
}

#[test]
fn negative_margin() {
    assert_rejected(
        "negative-margin.toml",
        &Expect {
            file: "negative-margin.toml",
            at: Some((4, 13)),
            says: &["'margin_mm' = -5", ">= 0"],
        },
    );
}

#[test]
fn negative_radius_in_a_model_file() {
    assert_rejected(
        "negative-radius.toml",
        &Expect {
            file: "negative-radius.robot.toml",
            at: Some((69, 13)),
            says: &["'volume[2].radius_mm' = -58", ">= 0"],
        },
    );
}

#[test]
fn unknown_model() {
    assert_rejected(
        "unknown-model.toml",
        &Expect {
            file: "unknown-model.toml",
            at: Some((18, 9)),
            says: &["'robot[2].model' = 'puma650'", "unknown model", "puma560"],
        },
    );
}

#[test]
fn missing_model_file() {
    assert_rejected(
        "missing-model-file.toml",
        &Expect {
            file: "missing-model-file.toml",
            at: Some((18, 9)),
            says: &[
                "'robot[2].model' = 'no-such-arm.robot.toml'",
                "does not exist",
            ],
        },
    );
}

#[test]
fn unknown_motion_kind() {
    assert_rejected(
        "unknown-motion-kind.toml",
        &Expect {
            file: "unknown-motion-kind.toml",
            at: Some((12, 8)),
            says: &[
                "'robot[1].motion.kind' = 'linear'",
                "unknown motion kind",
                "cubic",
            ],
        },
    );
}

#[test]
fn duplicate_robot_names() {
    assert_rejected(
        "duplicate-robot-names.toml",
        &Expect {
            file: "duplicate-robot-names.toml",
            at: Some((17, 8)),
            says: &["'robot[2].name' = 'robot 1'", "duplicate"],
        },
    );
}

#[test]
fn delayed_robot_zero() {
    assert_rejected(
        "delayed-robot-zero.toml",
        &Expect {
            file: "delayed-robot-zero.toml",
            at: Some((5, 17)),
            says: &["'delayed_robot' = 0", "from 1 to 2"],
        },
    );
}

#[test]
fn delayed_robot_three_of_two() {
    assert_rejected(
        "delayed-robot-three.toml",
        &Expect {
            file: "delayed-robot-three.toml",
            at: Some((5, 17)),
            says: &["'delayed_robot' = 3", "from 1 to 2"],
        },
    );
}

#[test]
fn face_index_out_of_range_in_a_model_file() {
    assert_rejected(
        "face-index-out-of-range.toml",
        &Expect {
            file: "face-index-out-of-range.robot.toml",
            at: Some((54, 24)),
            says: &["'link[1].faces[2]'", "[5, 8, 7, 9]", "vertex 9", "1 to 8"],
        },
    );
}

#[test]
fn non_planar_face_in_a_model_file() {
    assert_rejected(
        "non-planar-face.toml",
        &Expect {
            file: "non-planar-face.robot.toml",
            at: Some((54, 10)),
            says: &[
                "'link[1].faces[1]'",
                "[1, 2, 3, 4]",
                "link 'cube'",
                "not planar",
            ],
        },
    );
}

#[test]
fn csv_with_a_wrong_column_count() {
    assert_rejected(
        "csv-wrong-column-count.toml",
        &Expect {
            file: "csv-wrong-column-count.csv",
            at: Some((5, 1)),
            says: &["5 columns", "6 joint angles"],
        },
    );
}

#[test]
fn csv_with_a_non_number() {
    assert_rejected(
        "csv-not-a-number.toml",
        &Expect {
            file: "csv-not-a-number.csv",
            at: Some((4, 8)),
            says: &["θ3 = 'abc'", "not a number"],
        },
    );
}

#[test]
fn missing_csv() {
    assert_rejected(
        "missing-csv.toml",
        &Expect {
            file: "missing-csv.toml",
            at: Some((23, 7)),
            says: &[
                "'robot[2].motion.csv' = 'no-such-motion.csv'",
                "does not exist",
            ],
        },
    );
}

#[test]
fn fewer_than_two_robots() {
    assert_rejected(
        "one-robot.toml",
        &Expect {
            file: "one-robot.toml",
            at: Some((6, 1)),
            says: &["'robot' = 1 [[robot]] table", "at least two robots"],
        },
    );
}

#[test]
fn unknown_top_level_key() {
    assert_rejected(
        "unknown-top-level-key.toml",
        &Expect {
            file: "unknown-top-level-key.toml",
            at: Some((4, 1)),
            says: &["'margn_mm'", "unknown field `margn_mm`", "`margin_mm`"],
        },
    );
}

#[test]
fn unknown_key_in_motion() {
    assert_rejected(
        "unknown-motion-key.toml",
        &Expect {
            file: "unknown-motion-key.toml",
            at: Some((15, 1)),
            says: &["'robot[1].motion.speed'", "unknown field `speed`"],
        },
    );
}

#[test]
fn key_that_does_not_apply_to_the_motion_kind() {
    assert_rejected(
        "key-not-for-kind.toml",
        &Expect {
            file: "key-not-for-kind.toml",
            at: Some((25, 16)),
            says: &[
                "'robot[2].motion.coefficients'",
                "[[0, 0, 0, 0]]",
                "not used by a 'cubic' motion",
            ],
        },
    );
}

#[test]
fn toml_syntax_error() {
    // The unclosed array on line 13 is noticed where the next key starts.
    assert_rejected(
        "toml-syntax-error.toml",
        &Expect {
            file: "toml-syntax-error.toml",
            at: Some((14, 1)),
            says: &["missing comma", "expected `,`"],
        },
    );
}

#[test]
fn wrong_type_for_samples() {
    assert_rejected(
        "wrong-type-samples.toml",
        &Expect {
            file: "wrong-type-samples.toml",
            at: Some((3, 11)),
            says: &["'samples'", "string \"50\"", "expected an integer"],
        },
    );
}

#[test]
fn missing_scenario_file() {
    let path = invalid("no-such-scenario.toml");
    assert!(!path.exists());
    let message = Scenario::load(&path).unwrap_err().to_string();
    assert!(
        message.starts_with(&format!("{}: cannot read file", path.display())),
        "{message}"
    );
    let out = Command::new(env!("CARGO_BIN_EXE_workcell"))
        .arg("plan")
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert_eq!(
        String::from_utf8(out.stderr).unwrap(),
        format!("error: {message}\n")
    );
}

#[test]
fn every_invalid_fixture_is_rejected_and_has_a_header_comment() {
    // Orphans would be fixtures nobody checks: each scenario fixture must fail to load, and
    // every file in tests/invalid/ must say in its first line what is wrong with it.
    // The scenario fixtures the tests above check, one test each.
    let mut expected = vec![
        "csv-not-a-number.toml",
        "csv-wrong-column-count.toml",
        "delayed-robot-three.toml",
        "delayed-robot-zero.toml",
        "duplicate-robot-names.toml",
        "face-index-out-of-range.toml",
        "infinite-base.toml",
        "key-not-for-kind.toml",
        "missing-csv.toml",
        "missing-model-file.toml",
        "nan-joint.toml",
        "negative-margin.toml",
        "negative-radius.toml",
        "non-planar-face.toml",
        "not-six-joints.toml",
        "one-robot.toml",
        "toml-syntax-error.toml",
        "unknown-model.toml",
        "unknown-motion-key.toml",
        "unknown-motion-kind.toml",
        "unknown-top-level-key.toml",
        "wrong-type-samples.toml",
        "zero-samples.toml",
        "csv-bom-in-cell.toml",
        "csv-first-row-mixed.toml",
        "duplicate-names-by-case.toml",
        "duplicate-names-by-normalisation.toml",
        "empty-faces.toml",
        "extra-array-element.toml",
        "extra-range-element.toml",
        "huge-base.toml",
        "huge-capsule-end.toml",
        "huge-coefficient.toml",
        "huge-cubic-angle.toml",
        "huge-dh-length.toml",
        "huge-margin.toml",
        "huge-radius.toml",
        "model-is-a-folder.toml",
        "model-name-with-escape.toml",
        "polynomial-leaves-angle-range.toml",
        "robot-name-with-escape.toml",
        "samples-beyond-64-bits.toml",
        "scenario-name-with-newline.toml",
        "sphere-with-from-mm.toml",
    ];
    expected.sort_unstable();
    let mut found = Vec::new();
    for entry in std::fs::read_dir(tests_dir().join("invalid")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with("# INVALID"),
            "{name} needs a header comment saying what is wrong"
        );
        if name.ends_with(".toml") && !name.ends_with(".robot.toml") {
            assert!(Scenario::load(&path).is_err(), "{name} loads");
            found.push(name);
        }
    }
    found.sort_unstable();
    assert_eq!(found, expected, "every scenario fixture has its own test");
}

#[test]
fn the_valid_neighbours_load() {
    // The fixtures that refer to model files and CSVs differ from these in that one file.
    let custom = Scenario::load(&tests_dir().join("valid/custom-model.toml")).unwrap();
    assert_eq!(custom.robots[1].model.name, "cube arm");
    assert_eq!(custom.robots[1].model.links.len(), 1);
    let csv = Scenario::load(&tests_dir().join("valid/csv-motion.toml")).unwrap();
    let motion = &csv.robots[1].motion;
    assert_eq!(motion.duration(), 4);
    assert_eq!(motion.start_deg(), [30.0, -45.0, 135.0, 30.0, 0.0, 30.0]);
    assert_eq!(motion.end_deg(), [-75.0, 0.0, 45.0, 0.0, 0.0, 0.0]);
}

#[test]
fn negative_margin_flag_exits_2() {
    let out = Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(["plan", "--margin-mm", "-1"])
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/sim1.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("error: --margin-mm '-1'"), "{stderr}");
}

// ---------------------------------------------------------------------------------------------
// Trustworthy under any input: what `check` accepts, every command can run
// ---------------------------------------------------------------------------------------------

/// `assert_rejected`, and the message carries no raw control character.
fn assert_refused_plainly(fixture: &str, expect: &Expect<'_>) {
    assert_rejected(fixture, expect);
    let message = Scenario::load(&invalid(fixture)).unwrap_err().to_string();
    assert!(
        !message.chars().any(|c| c.is_control()),
        "{fixture}: raw control character in {message:?}"
    );
}

/// Runs the binary with `args`, killing it after `secs` seconds; returns (status code, stderr).
fn run_within(args: &[&std::ffi::OsStr], secs: u64) -> (Option<i32>, String) {
    use std::io::Read as _;
    let mut child = Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(args)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut stderr = String::new();
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut stderr)
                .unwrap();
            return (status.code(), stderr);
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("workcell {args:?} still running after {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// A fresh folder under the target directory.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("invalid-inputs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A valid two-robot scenario whose robot 2 uses `model` and robot 1 follows `csv`.
fn scenario_naming(model: &str, csv: &str) -> String {
    format!(
        "name = \"refs\"\nsamples = 4\nmargin_mm = 100.0\n\n\
         [[robot]]\nname = \"a\"\nmodel = \"puma560\"\nbase_mm = [0.0, -750.0, 0.0]\n\
         [robot.motion]\nkind = \"samples\"\ncsv = \"{csv}\"\n\n\
         [[robot]]\nname = \"b\"\nmodel = \"{model}\"\nbase_mm = [0.0, 750.0, 0.0]\n\
         [robot.motion]\nkind = \"cubic\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\nto_deg = [10, 0, 0, 0, 0, 0]\n"
    )
}

fn mkfifo(path: &Path) -> bool {
    Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success())
}

#[test]
fn a_base_beyond_100_m_is_refused() {
    assert_refused_plainly(
        "huge-base.toml",
        &Expect {
            file: "huge-base.toml",
            at: Some((9, 11)),
            says: &[
                "'robot[1].base_mm' = [10000000000, -750, 0]",
                "from -100000 to 100000 (mm)",
            ],
        },
    );
}

#[test]
fn a_volume_radius_of_1e308_is_refused() {
    assert_refused_plainly(
        "huge-radius.toml",
        &Expect {
            file: "huge-radius.robot.toml",
            at: Some((69, 13)),
            says: &["'volume[2].radius_mm' = 1e308", ">= 0 and <= 10000 (mm)"],
        },
    );
}

#[test]
fn a_capsule_end_at_1e308_is_refused() {
    assert_refused_plainly(
        "huge-capsule-end.toml",
        &Expect {
            file: "huge-capsule-end.robot.toml",
            at: Some((61, 9)),
            says: &[
                "'volume[1].to_mm' = [0, 0, 1e308]",
                "from -100000 to 100000",
            ],
        },
    );
}

#[test]
fn a_dh_length_of_1_7e308_is_refused() {
    assert_refused_plainly(
        "huge-dh-length.toml",
        &Expect {
            file: "huge-dh-length.robot.toml",
            at: Some((13, 8)),
            says: &["'joint[2].a_mm' = 1.7e308", "from -100000 to 100000"],
        },
    );
}

#[test]
fn cubic_angles_of_1_797e308_are_refused_instead_of_planned_as_nan() {
    assert_refused_plainly(
        "huge-cubic-angle.toml",
        &Expect {
            file: "huge-cubic-angle.toml",
            at: Some((13, 12)),
            says: &[
                "'robot[1].motion.from_deg' = [1.797e308, -90, 90, 0, 0, 0]",
                "from -3600 to 3600 (degrees)",
            ],
        },
    );
}

#[test]
fn a_programme_target_beyond_ten_turns_is_refused() {
    // `to_deg` is a pose the file writes, held to ±3600° like a joint's range.
    let text = "name = \"far\"\nsamples = 20\nmargin_mm = 10.0\n\n[[robot]]\nname = \"a\"\nmodel = \"puma560\"\n\
                base_mm = [0.0, 0.0, 0.0]\n[robot.motion]\nkind = \"programme\"\n\
                from_deg = [0, 0, 0, 0, 0, 0]\n\
                moves = [{ to_deg = [-5000, 0, 0, 0, 0, 0], samples = 10 }]\n\n\
                [[robot]]\nname = \"b\"\nmodel = \"puma560\"\nbase_mm = [3000.0, 0.0, 0.0]\n\
                [robot.motion]\nkind = \"cubic\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\n\
                to_deg = [3601, 0, 0, 0, 0, 0]\n";
    let m = parse_scenario(Path::new("far.toml"), text)
        .unwrap_err()
        .to_string();
    assert!(
        m.starts_with("far.toml:12:")
            && m.contains("to_deg")
            && m.contains("from -3600 to 3600 (degrees); -5000 is not"),
        "{m}"
    );
    let fixed = text.replace("-5000", "-3600");
    let m = parse_scenario(Path::new("far.toml"), &fixed)
        .unwrap_err()
        .to_string();
    assert!(
        m.contains("robot[2].motion.to_deg") && m.contains("3601 is not"),
        "{m}"
    );
    assert!(parse_scenario(Path::new("far.toml"), &fixed.replace("3601", "3600")).is_ok());
}

#[test]
fn a_trapezoidal_move_too_slow_to_fit_says_how_many_samples_it_needs() {
    // 90° at 0.0009 °/s in 0.01 s samples: 10 million samples, ten times the longest motion.
    let text = "name = \"slow\"\nperiod_s = 0.01\nmargin_mm = 10.0\n\n[[robot]]\nname = \"a\"\nmodel = \"puma560\"\n\
                base_mm = [0.0, 0.0, 0.0]\n[robot.motion]\nkind = \"programme\"\n\
                from_deg = [0, 0, 0, 0, 0, 0]\n\
                moves = [{ to_deg = [90, 0, 0, 0, 0, 0], max_speed_deg_s = 0.0009, max_accel_deg_s2 = 1000 }]\n\n\
                [[robot]]\nname = \"b\"\nmodel = \"puma560\"\nbase_mm = [3000.0, 0.0, 0.0]\n\
                [robot.motion]\nkind = \"cubic\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\n\
                to_deg = [10, 0, 0, 0, 0, 0]\n";
    let m = parse_scenario(Path::new("slow.toml"), text)
        .unwrap_err()
        .to_string();
    assert!(
        m.contains("max_speed_deg_s' = 0.0009")
            && m.contains("the move takes 1000000")
            && m.contains("more than the longest motion (1000001)"),
        "{m}"
    );
    let zero = text.replace("0.0009", "0");
    let m = parse_scenario(Path::new("slow.toml"), &zero)
        .unwrap_err()
        .to_string();
    assert!(
        m.contains("max_speed_deg_s' = 0: must be a finite number > 0"),
        "{m}"
    );
}

#[test]
fn two_links_or_two_volumes_of_one_name_in_a_model_file_are_refused() {
    let link = PUMA560_TOML.replacen("name = \"pedestal column\"", "name = \"foot plate\"", 1);
    let m = parse_robot_model(Path::new("p.robot.toml"), &link)
        .unwrap_err()
        .to_string();
    assert!(
        m.starts_with("p.robot.toml:95:")
            && m.contains("'foot plate'")
            && m.contains("another link has this name"),
        "{m}"
    );
    let volume = PUMA560_TOML.replacen("name = \"links 5-6\"", "name = \"links 3-4\"", 1);
    let m = parse_robot_model(Path::new("p.robot.toml"), &volume)
        .unwrap_err()
        .to_string();
    assert!(
        m.starts_with("p.robot.toml:538:")
            && m.contains("'links 3-4'")
            && m.contains("another volume has this name"),
        "{m}"
    );
}

#[test]
fn a_polynomial_coefficient_of_1_7e308_is_refused() {
    assert_refused_plainly(
        "huge-coefficient.toml",
        &Expect {
            file: "huge-coefficient.toml",
            at: Some((14, 3)),
            says: &["'robot[1].motion.coefficients[1]' = [1.7e308, 0, 0, 0]"],
        },
    );
}

#[test]
fn a_polynomial_whose_angle_leaves_the_bound_during_the_motion_is_refused() {
    // Every coefficient is small; the evaluated angle is not.
    assert_refused_plainly(
        "polynomial-leaves-angle-range.toml",
        &Expect {
            file: "polynomial-leaves-angle-range.toml",
            at: Some((14, 3)),
            says: &[
                "'robot[1].motion.coefficients[1]' = [0, 0, 0, 10000]",
                "θ1 reaches 1250000000 degrees at t = 50",
                "over the whole motion",
            ],
        },
    );
}

#[test]
fn a_margin_of_1e308_is_refused() {
    assert_refused_plainly(
        "huge-margin.toml",
        &Expect {
            file: "huge-margin.toml",
            at: Some((4, 13)),
            says: &["'margin_mm' = 1e308", ">= 0 and <= 100000"],
        },
    );
}

#[test]
fn samples_beyond_64_bits_names_the_key() {
    assert_refused_plainly(
        "samples-beyond-64-bits.toml",
        &Expect {
            file: "samples-beyond-64-bits.toml",
            at: Some((3, 11)),
            says: &[
                "'samples' = 9223372036854775808",
                "must be a whole number of samples from 1 to 1000000",
            ],
        },
    );
}

#[test]
fn huge_coordinates_are_refused_before_render_or_plan_runs() {
    // They used to take seconds and gigabytes (a base at 1e10 mm), abort (1e20) or hang (1e308).
    for fixture in [
        "huge-base.toml",
        "huge-radius.toml",
        "huge-capsule-end.toml",
        "huge-dh-length.toml",
        "huge-cubic-angle.toml",
        "huge-coefficient.toml",
    ] {
        let path = invalid(fixture);
        for command in ["render", "plan", "distances", "map"] {
            let (code, stderr) = run_within(&[command.as_ref(), path.as_os_str()], 20);
            assert_eq!(code, Some(2), "{command} {fixture}: {stderr}");
            assert_eq!(stderr.lines().count(), 1, "{command} {fixture}: {stderr}");
        }
    }
}

#[test]
fn a_base_at_1e20_is_refused_too() {
    let text = std::fs::read_to_string(invalid("huge-base.toml"))
        .unwrap()
        .replace("1e10", "1e20");
    let err = parse_scenario(&invalid("huge-base.toml"), &text).unwrap_err();
    assert!(
        err.to_string()
            .contains("'robot[1].base_mm' = [1e20, -750, 0]"),
        "{err}"
    );
}

#[test]
fn a_csv_longer_than_the_samples_limit_is_refused() {
    // One row more than a motion of 1,000,000 samples has. It used to pass `check`.
    let row = "1,2,3,4,5,6\n";
    let ok = row.repeat(1_000_001);
    assert_eq!(
        parse_motion_csv(Path::new("long.csv"), &ok, 6)
            .unwrap()
            .len(),
        1_000_001
    );
    let too_long = row.repeat(1_000_002);
    let message = parse_motion_csv(Path::new("long.csv"), &too_long, 6)
        .unwrap_err()
        .to_string();
    assert!(
        message.starts_with("long.csv:1000002:1: more than 1000001 sample rows"),
        "{message}"
    );
    assert!(message.contains("at most 1000000 samples"), "{message}");
}

#[test]
fn files_over_64_mib_are_refused_before_they_are_read() {
    let dir = scratch("big");
    let big = |name: &str| {
        let path = dir.join(name);
        let f = std::fs::File::create(&path).unwrap();
        // Sparse: no disk space, but 65 MiB long.
        f.set_len(65 * 1024 * 1024).unwrap();
        path
    };
    let scenario = big("big.toml");
    let message = Scenario::load(&scenario).unwrap_err().to_string();
    assert!(
        message.contains("cannot read file: is 68157440 bytes"),
        "{message}"
    );
    assert!(
        message.contains("larger than 64 MiB are not read"),
        "{message}"
    );

    big("big.robot.toml");
    big("big.csv");
    let refs = dir.join("refs.toml");
    std::fs::write(
        &refs,
        scenario_naming(
            "big.robot.toml",
            &tests_dir()
                .join("valid/csv-motion.csv")
                .display()
                .to_string(),
        ),
    )
    .unwrap();
    let message = Scenario::load(&refs).unwrap_err().to_string();
    assert!(
        message.contains("'robot[2].model' = 'big.robot.toml'"),
        "{message}"
    );
    assert!(message.contains("larger than 64 MiB"), "{message}");
    std::fs::write(&refs, scenario_naming("puma560", "big.csv")).unwrap();
    let message = Scenario::load(&refs).unwrap_err().to_string();
    assert!(
        message.contains("'robot[1].motion.csv' = 'big.csv'"),
        "{message}"
    );
    assert!(message.contains("larger than 64 MiB"), "{message}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_fifo_as_scenario_path_is_refused_without_blocking() {
    let dir = scratch("fifo");
    let fifo = dir.join("pipe.toml");
    if !mkfifo(&fifo) {
        eprintln!("a_fifo_as_scenario_path_is_refused_without_blocking: no mkfifo here");
        return;
    }
    // Nobody ever writes to it: opening it for reading would block forever.
    for command in ["check", "plan"] {
        let (code, stderr) = run_within(&[command.as_ref(), fifo.as_os_str()], 10);
        assert_eq!(code, Some(2), "{stderr}");
        assert_eq!(
            stderr,
            format!(
                "error: {}: cannot read file: is a FIFO (named pipe), not a regular file\n",
                fifo.display()
            )
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dev_zero_as_scenario_path_is_refused_at_once() {
    // It used to read 2 GB of zeros.
    let (code, stderr) = run_within(&["check".as_ref(), "/dev/zero".as_ref()], 10);
    assert_eq!(code, Some(2), "{stderr}");
    assert_eq!(
        stderr,
        "error: /dev/zero: cannot read file: is a character device, not a regular file\n"
    );
}

#[test]
fn a_directory_as_model_path_says_it_is_a_directory() {
    assert_refused_plainly(
        "model-is-a-folder.toml",
        &Expect {
            file: "model-is-a-folder.toml",
            at: Some((18, 9)),
            says: &[
                "'robot[2].model' = '../valid/'",
                "is a directory, not a file",
            ],
        },
    );
    let message = Scenario::load(&invalid("model-is-a-folder.toml"))
        .unwrap_err()
        .to_string();
    assert!(!message.contains("does not exist"), "{message}");
}

#[test]
fn a_fifo_as_model_or_csv_path_says_it_is_not_a_regular_file() {
    let dir = scratch("fifo-refs");
    if !mkfifo(&dir.join("arm.robot.toml")) || !mkfifo(&dir.join("motion.csv")) {
        eprintln!("a_fifo_as_model_or_csv_path_says_it_is_not_a_regular_file: no mkfifo here");
        return;
    }
    std::fs::copy(tests_dir().join("valid/csv-motion.csv"), dir.join("ok.csv")).unwrap();
    let refs = dir.join("refs.toml");
    std::fs::write(&refs, scenario_naming("arm.robot.toml", "ok.csv")).unwrap();
    let (code, stderr) = run_within(&["check".as_ref(), refs.as_os_str()], 10);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("'robot[2].model' = 'arm.robot.toml': model file")
            && stderr.contains("is a FIFO (named pipe), not a regular file"),
        "{stderr}"
    );
    std::fs::write(&refs, scenario_naming("puma560", "motion.csv")).unwrap();
    let (code, stderr) = run_within(&["check".as_ref(), refs.as_os_str()], 10);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("'robot[1].motion.csv' = 'motion.csv': CSV file")
            && stderr.contains("is a FIFO (named pipe), not a regular file"),
        "{stderr}"
    );
    // A dangling symbolic link says so, too.
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(dir.join("gone.csv"), dir.join("link.csv")).unwrap();
        std::fs::write(&refs, scenario_naming("puma560", "link.csv")).unwrap();
        let message = Scenario::load(&refs).unwrap_err().to_string();
        assert!(
            message.contains("is a symbolic link to a file that does not exist"),
            "{message}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_path_with_a_newline_gives_a_one_line_error() {
    let dir = scratch("newline");
    let path = dir.join("two\nlines.toml");
    let (code, stderr) = run_within(&["check".as_ref(), path.as_os_str()], 10);
    assert_eq!(code, Some(2));
    assert_eq!(stderr.lines().count(), 1, "{stderr:?}");
    let quoted = format!("\"{}\"", path.display().to_string().replace('\n', "\\n"));
    assert!(
        stderr.starts_with(&format!("error: {quoted}: cannot read file")),
        "{stderr:?}"
    );
    // An escape in a path is escaped too.
    let path = dir.join("esc\u{1b}[2J.toml");
    let (_, stderr) = run_within(&["plan".as_ref(), path.as_os_str()], 10);
    assert!(
        !stderr.contains('\u{1b}') && stderr.contains("\\u{1b}[2J"),
        "{stderr:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn control_characters_in_names_are_refused() {
    // check and plan print names; an escape sequence in one would reach the terminal.
    assert_refused_plainly(
        "robot-name-with-escape.toml",
        &Expect {
            file: "robot-name-with-escape.toml",
            at: Some((7, 8)),
            says: &[
                "'robot[1].name' = 'robot \\u{1b}[2J1'",
                "holds U+001B, a control or invisible character",
            ],
        },
    );
    assert_refused_plainly(
        "scenario-name-with-newline.toml",
        &Expect {
            file: "scenario-name-with-newline.toml",
            at: Some((2, 8)),
            says: &["'name' = 'two\\nlines'", "holds U+000A"],
        },
    );
    assert_refused_plainly(
        "model-name-with-escape.toml",
        &Expect {
            file: "model-name-with-escape.robot.toml",
            at: Some((3, 8)),
            says: &[
                "'name' = 'cube\\u{1b}]0;pwned\\u{7} arm'",
                "a model name holds U+001B",
            ],
        },
    );
    // Invisible characters too: a bidirectional override, a zero-width space, a BOM.
    let text = std::fs::read_to_string(tests_dir().join("valid/custom-model.toml")).unwrap();
    for hidden in ['\u{202e}', '\u{200b}', '\u{feff}', '\u{a0}', '\t'] {
        let bad = text.replacen(
            "name = \"robot 1\"",
            &format!("name = \"robot{hidden}1\""),
            1,
        );
        assert_ne!(bad, text);
        let message = parse_scenario(&tests_dir().join("valid/custom-model.toml"), &bad)
            .unwrap_err()
            .to_string();
        assert!(message.contains("a robot name holds U+"), "{message}");
        assert!(!message.contains(hidden), "{message:?}");
    }
}

#[test]
fn extra_elements_in_a_fixed_length_array_are_refused() {
    assert_refused_plainly(
        "extra-array-element.toml",
        &Expect {
            file: "extra-array-element.robot.toml",
            at: Some((68, 13)),
            says: &[
                "'volume[2].centre_mm' = [0, 0, 58, 99999, \"junk\"]",
                "needs exactly 3 values (x, y, z), found 5",
            ],
        },
    );
    assert_refused_plainly(
        "extra-range-element.toml",
        &Expect {
            file: "extra-range-element.robot.toml",
            at: Some((9, 13)),
            says: &["'joint[1].range_deg' = [-160, 160, 5]", "found 3"],
        },
    );
    // In scenarios too: a base with a fourth coordinate, a pose with a seventh angle, a
    // coefficient row with a fifth coefficient.
    let path = tests_dir().join("valid/csv-motion.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    for (from, to, says) in [
        (
            "base_mm = [0.0, -750.0, 0.0]",
            "base_mm = [0.0, -750.0, 0.0, 5]",
            "'robot[1].base_mm' = [0, -750, 0, 5]: needs 3 values (x, y, z), found 4",
        ),
        (
            "to_deg = [30.0, 0.0, 120.0, 0.0, 0.0, 0.0]",
            "to_deg = [30.0, 0.0, 120.0, 0.0, 0.0, 0.0, \"junk\"]",
            "'robot[1].motion.to_deg' = [30, 0, 120, 0, 0, 0, \"junk\"]: needs 6 joint angles (θ1..θ6, one per joint of the model), found 7",
        ),
        (
            "base_mm = [0.0, -750.0, 0.0]",
            "base_mm = [0.0, \"x\", 0.0]",
            "'robot[1].base_mm' = [0, \"x\", 0]: element 2 is a string \"x\", not a number",
        ),
    ] {
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text);
        let message = parse_scenario(&path, &bad).unwrap_err().to_string();
        assert!(message.contains(says), "{message}");
    }
}

#[test]
fn a_sphere_with_a_from_mm_key_is_refused() {
    assert_refused_plainly(
        "sphere-with-from-mm.toml",
        &Expect {
            file: "sphere-with-from-mm.robot.toml",
            at: Some((69, 11)),
            says: &[
                "'volume[2].from_mm' = [0, 0, 0]",
                "is not used by a 'sphere' volume; remove it or change 'kind'",
            ],
        },
    );
}

#[test]
fn robot_names_differing_only_in_case_are_duplicates() {
    assert_refused_plainly(
        "duplicate-names-by-case.toml",
        &Expect {
            file: "duplicate-names-by-case.toml",
            at: Some((17, 8)),
            says: &[
                "'robot[2].name' = 'robot 1'",
                "duplicate robot name",
                "robot[1] is 'Robot 1'",
            ],
        },
    );
}

#[test]
fn robot_names_differing_only_in_unicode_normalisation_are_duplicates() {
    assert_refused_plainly(
        "duplicate-names-by-normalisation.toml",
        &Expect {
            file: "duplicate-names-by-normalisation.toml",
            at: Some((17, 8)),
            says: &[
                "'robot[2].name'",
                "duplicate robot name",
                "Unicode normalisation",
            ],
        },
    );
    assert!(workcell::input::scenario::validate::same_name(
        "Straße", "STRASSE"
    ));
    assert!(!workcell::input::scenario::validate::same_name(
        "robot 1", "robot 2"
    ));
}

#[test]
fn delayed_robot_by_name_ignores_case_and_normalisation() {
    let path = tests_dir().join("valid/delayed-robot-by-folded-name.toml");
    let s = Scenario::load(&path).unwrap();
    assert_eq!(
        s.delayed_robot,
        workcell::input::scenario::DelayedRobot::Fixed(0)
    );
    // The flag resolves names the same way.
    let out = Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args([
            "plan",
            "--json",
            "--exit-zero",
            "--delayed-robot",
            "ROBOT 2",
        ])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["delayed_robot"]["index"], 2, "{v}");
}

#[test]
fn empty_faces_are_not_called_clockwise() {
    assert_refused_plainly(
        "empty-faces.toml",
        &Expect {
            file: "empty-faces.robot.toml",
            at: Some((54, 9)),
            says: &["'link[1].faces' = []", "link 'cube' has no faces"],
        },
    );
    let message = Scenario::load(&invalid("empty-faces.toml"))
        .unwrap_err()
        .to_string();
    assert!(!message.contains("clockwise"), "{message}");
    // A closed but flat solid (a triangle and its back) encloses no volume: said so.
    let model = std::fs::read_to_string(tests_dir().join("valid/cube-arm.robot.toml")).unwrap();
    let flat = model.replace(
        "faces = [[1, 2, 3, 4], [5, 8, 7, 6], [1, 4, 8, 5], [3, 7, 8, 4], [2, 6, 7, 3], [1, 5, 6, 2]]",
        "faces = [[1, 2, 3], [3, 2, 1]]",
    );
    assert_ne!(flat, model);
    let message = parse_robot_model(Path::new("flat.robot.toml"), &flat)
        .unwrap_err()
        .to_string();
    assert!(message.contains("enclose no volume"), "{message}");
    assert!(!message.contains("clockwise"), "{message}");
}

#[test]
fn a_small_off_plane_distance_is_printed_with_its_digits() {
    let model = std::fs::read_to_string(tests_dir().join("valid/cube-arm.robot.toml")).unwrap();
    let bent = model.replace("[100.0, 0.0, 0.0],    # 1", "[100.0, 0.0, 0.001],    # 1");
    assert_ne!(bent, model);
    let message = parse_robot_model(Path::new("bent.robot.toml"), &bent)
        .unwrap_err()
        .to_string();
    assert!(message.contains("not planar"), "{message}");
    assert!(!message.contains("0.000 mm"), "{message}");
    assert!(message.contains("e-4 mm off its plane"), "{message}");
}

#[test]
fn an_unknown_command_says_no_such_command_or_file() {
    let (code, stderr) = run_within(&["frobnicate".as_ref()], 10);
    assert_eq!(code, Some(2));
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with(
            "error: 'frobnicate': no such command or file; the commands are run, new,"
        ),
        "{stderr}"
    );
    assert!(
        stderr.contains("plan") && stderr.contains("check"),
        "{stderr}"
    );
    assert!(!stderr.contains("cannot read file"), "{stderr}");
}

// ---------------------------------------------------------------------------------------------
// The CSV reader
// ---------------------------------------------------------------------------------------------

#[test]
fn a_csv_with_a_bom_crlf_quotes_and_comments_reads_like_the_plain_one() {
    let plain = Scenario::load(&tests_dir().join("valid/csv-motion.toml")).unwrap();
    let exported = Scenario::load(&tests_dir().join("valid/csv-quoted-bom-crlf.toml")).unwrap();
    let rows = |s: &Scenario| match &s.robots[1].motion {
        workcell::input::motion::Motion::Samples { rows, .. } => rows.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(rows(&exported), rows(&plain));
}

#[test]
fn a_first_row_of_quoted_numbers_is_a_sample_not_a_header() {
    // It used to be taken as the header ("no sample rows" for a one-row CSV).
    let s = Scenario::load(&tests_dir().join("valid/csv-quoted-no-header.toml")).unwrap();
    assert_eq!(s.robots[1].motion.duration(), 4);
    assert_eq!(
        s.robots[1].motion.start_deg(),
        [30.0, -45.0, 135.0, 30.0, 0.0, 30.0]
    );
    let one = parse_motion_csv(
        Path::new("one.csv"),
        "\"1\",\"2\",\"3\",\"4\",\"5\",\"6\"\n",
        6,
    )
    .unwrap();
    assert_eq!(one, vec![[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]]);
}

#[test]
fn a_first_row_mixing_numbers_and_text_is_refused_not_skipped() {
    assert_refused_plainly(
        "csv-first-row-mixed.toml",
        &Expect {
            file: "csv-first-row-mixed.csv",
            at: Some((2, 8)),
            says: &[
                "θ3 = 'l35' is not a number",
                "a header only when none of its cells is a number",
            ],
        },
    );
}

#[test]
fn an_invisible_character_in_a_csv_cell_is_quoted_visibly() {
    assert_refused_plainly(
        "csv-bom-in-cell.toml",
        &Expect {
            file: "csv-bom-in-cell.csv",
            at: Some((4, 1)),
            says: &["θ1 = '\\u{feff}20' is not a number"],
        },
    );
    let message = parse_motion_csv(Path::new("zw.csv"), "1,2,3,4,5,6\n1,2,3\u{200b},4,5,6\n", 6)
        .unwrap_err()
        .to_string();
    assert_eq!(message, "zw.csv:2:5: θ3 = '3\\u{200b}' is not a number");
}

#[test]
fn ragged_csv_rows_are_reported_with_their_line_numbers() {
    let text = "# motion\r\nj1,j2,j3,j4,j5,j6\r\n1,2,3,4,5,6\r\n\r\n1,2,3,4,5\r\n";
    let message = parse_motion_csv(Path::new("r.csv"), text, 6)
        .unwrap_err()
        .to_string();
    assert_eq!(
        message,
        "r.csv:5:1: row has 5 columns; each row needs 6 joint angles θ1..θ6 in degrees"
    );
    // A quoted cell across a line break counts its lines (and its spaces are trimmed).
    let text = "\"1\n\",2,3,4,5,6\n7,8\n";
    let message = parse_motion_csv(Path::new("q.csv"), text, 6)
        .unwrap_err()
        .to_string();
    assert!(
        message.starts_with("q.csv:3:1: row has 2 columns"),
        "{message}"
    );
    let text = "1,2,3,4,5,6\n1,\"x\ny\",3,4,5,6\n";
    let message = parse_motion_csv(Path::new("q.csv"), text, 6)
        .unwrap_err()
        .to_string();
    assert_eq!(message, "q.csv:2:3: θ2 = 'x\\ny' is not a number");
    let text = "1,2,3,4,5,6\n\"7\n\",8\n";
    let message = parse_motion_csv(Path::new("q.csv"), text, 6)
        .unwrap_err()
        .to_string();
    assert!(
        message.starts_with("q.csv:2:1: row has 2 columns"),
        "{message}"
    );
}

#[test]
fn csv_angles_beyond_the_motion_bound_are_refused() {
    let message = parse_motion_csv(Path::new("a.csv"), "1,2,3,4,5,1000000001\n", 6)
        .unwrap_err()
        .to_string();
    assert_eq!(
        message,
        "a.csv:1:11: θ6 = '1000000001' must be a finite number from -1000000000 to 1000000000 (degrees)"
    );
}

// ---------------------------------------------------------------------------------------------
// No input panics
// ---------------------------------------------------------------------------------------------

/// Snippets that tend to break parsers and validators.
const SNIPPETS: &[&str] = &[
    "[",
    "]",
    "[[",
    "]]",
    "{",
    "}",
    "=",
    "\"",
    "'",
    "'''",
    "\"\"\"",
    ",",
    ".",
    "#",
    "\n",
    "\r\n",
    "\t",
    "\\",
    "\\u0000",
    "é",
    "θ",
    "🤖",
    "0",
    "-0",
    "-1",
    "1e309",
    "-1e309",
    "nan",
    "-inf",
    "inf",
    "+inf",
    "99999999999999999999",
    "9223372036854775807",
    "-9223372036854775808",
    "1.5",
    "true",
    "[]",
    "[[]]",
    "{}",
    "1979-05-27T07:32:00Z",
    "[[robot]]\n",
    "[robot.motion]\n",
    "samples = 1000000\n",
    "samples = 1\n",
    "max_delay = 10000000\n",
    "delayed_robot = 0\n",
    "delayed_robot = \"robot 9\"\n",
    "kind = \"samples\"\n",
    "kind = \"polynomial\"\n",
    "csv = \"../valid/csv-motion.csv\"\n",
    "csv = \"/\"\n",
    "csv = \"\"\n",
    "model = \"../valid/cube-arm.robot.toml\"\n",
    "model = \"non-planar-face.robot.toml\"\n",
    "model = \"/\"\n",
    "model = \".toml\"\n",
    "coefficients = [[1.0], [], [1,2,3,4,5]]\n",
    "base_mm = []\n",
    "from_deg = [1, 2, 3, 4, 5, 6, 7]\n",
    "name = \"\"\n",
    // Finite numbers far outside every limit, and names that are not plain text.
    "1e10",
    "1e308",
    "-1.797e308",
    "1.7e308",
    "100001",
    "3601",
    "1000000001",
    "0.1",
    "name = \"\\u001b[2J\"\n",
    "name = \"ROBOT 1\"\n",
    "radius_mm = 1e308\n",
    "centre_mm = [0, 0, 58, 1]\n",
];

#[derive(Debug, Clone)]
enum Edit {
    Delete { at: f64, len: usize },
    Insert { at: f64, snippet: usize },
    DuplicateLine { at: f64 },
    DeleteLine { at: f64 },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0_f64, 1_usize..40).prop_map(|(at, len)| Edit::Delete { at, len }),
        (0.0..1.0_f64, 0..SNIPPETS.len()).prop_map(|(at, snippet)| Edit::Insert { at, snippet }),
        (0.0..1.0_f64).prop_map(|at| Edit::DuplicateLine { at }),
        (0.0..1.0_f64).prop_map(|at| Edit::DeleteLine { at }),
    ]
}

/// Position `at` (0..1) of `n` items, as an index.
fn index(at: f64, n: usize) -> usize {
    let n_f = f64::from(u32::try_from(n).unwrap());
    // at < 1, so this is below n; the cast cannot wrap.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let i = (at * n_f) as usize;
    i.min(n)
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for e in edits {
        match *e {
            Edit::Delete { at, len } => {
                let start = index(at, chars.len());
                let end = (start + len).min(chars.len());
                chars.drain(start..end);
            }
            Edit::Insert { at, snippet } => {
                let i = index(at, chars.len());
                chars.splice(i..i, SNIPPETS[snippet].chars());
            }
            Edit::DuplicateLine { at } | Edit::DeleteLine { at } => {
                let text: String = chars.iter().collect();
                let mut lines: Vec<&str> = text.split('\n').collect();
                let i = index(at, lines.len()).min(lines.len() - 1);
                if matches!(e, Edit::DuplicateLine { .. }) {
                    lines.insert(i, lines[i]);
                } else {
                    lines.remove(i);
                }
                chars = lines.join("\n").chars().collect();
            }
        }
    }
    chars.into_iter().collect()
}

/// Valid scenario texts to mutate, with the path they are parsed as (relative files resolve
/// against it).
fn seeds() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    [
        "configs/paper/sim1.toml",
        "configs/paper/table2-bases-1700.toml",
        "tests/valid/custom-model.toml",
        "tests/valid/csv-motion.toml",
    ]
    .iter()
    .map(|p| {
        let path = root.join(p);
        let text = std::fs::read_to_string(&path).unwrap();
        (path, text)
    })
    .collect()
}

/// Parsing returns; an error is one line naming a file.
fn parse_returns(path: &Path, text: &str) -> Result<(), TestCaseError> {
    if let Err(e) = parse_scenario(path, text) {
        let message = e.to_string();
        prop_assert!(!message.contains('\n'), "multi-line message: {:?}", message);
        prop_assert!(!e.file().as_os_str().is_empty());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        parse_returns(&invalid("fuzz.toml"), &text)?;
        let _ = parse_robot_model(Path::new("fuzz.robot.toml"), &text);
        let _ = parse_motion_csv(Path::new("fuzz.csv"), &text, 6);
    }

    #[test]
    fn random_text_never_panics(text in "\\PC{0,300}") {
        parse_returns(&invalid("fuzz.toml"), &text)?;
        let _ = parse_motion_csv(Path::new("fuzz.csv"), &text, 6);
    }

    #[test]
    fn mutated_scenarios_never_panic(
        seed in 0_usize..4,
        edits in proptest::collection::vec(edit(), 1..6),
    ) {
        let (path, text) = &seeds()[seed];
        let mutated = apply(text, &edits);
        parse_returns(path, &mutated)?;
    }

    #[test]
    fn mutated_robot_models_never_panic(edits in proptest::collection::vec(edit(), 1..6)) {
        let mutated = apply(PUMA560_TOML, &edits);
        if let Err(e) = parse_robot_model(Path::new("mutated.robot.toml"), &mutated) {
            prop_assert!(!e.to_string().contains('\n'), "multi-line message: {}", e);
        }
    }

    #[test]
    fn mutated_csvs_never_panic(edits in proptest::collection::vec(edit(), 1..6)) {
        let csv = std::fs::read_to_string(tests_dir().join("valid/csv-motion.csv")).unwrap();
        let mutated = apply(&csv, &edits);
        if let Err(e) = parse_motion_csv(Path::new("mutated.csv"), &mutated, 6) {
            prop_assert!(!e.to_string().contains('\n'), "multi-line message: {}", e);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Whatever loads is within the limits
// ---------------------------------------------------------------------------------------------

/// Every value of a loaded scenario lies within `workcell::input::limits`, at every sample and between
/// samples: what `check` accepts, every command can run on.
fn within_limits(s: &Scenario) -> Result<(), TestCaseError> {
    use workcell::input::limits::{
        ANGLE_DEG, COORDINATE_MM, MARGIN_MM, MAX_CSV_ROWS, MAX_DELAY, MOTION_ANGLE_DEG, RADIUS_MM,
        ROBOTS, SAMPLES, SUBSTEPS, name_problem,
    };
    use workcell::kernel::geometry::Volume;
    let whole = |n: usize| i128::try_from(n).unwrap();
    prop_assert!(SAMPLES.contains(whole(s.samples)));
    prop_assert!(MARGIN_MM.contains(s.margin_mm));
    prop_assert!(MAX_DELAY.contains(whole(s.max_delay)));
    prop_assert!(SUBSTEPS.contains(whole(s.substeps)));
    prop_assert!(ROBOTS.contains(whole(s.robots.len())));
    prop_assert!(name_problem(&s.name).is_none(), "{:?}", s.name);
    let point = |p: &nalgebra::Point3<f64>| p.iter().all(|&c| COORDINATE_MM.contains(c));
    for (i, r) in s.robots.iter().enumerate() {
        prop_assert!(name_problem(&r.name).is_none(), "{:?}", r.name);
        for other in &s.robots[..i] {
            prop_assert!(!workcell::input::scenario::validate::same_name(
                &r.name,
                &other.name
            ));
        }
        prop_assert!(r.base_mm.iter().all(|&c| COORDINATE_MM.contains(c)));
        prop_assert!(ANGLE_DEG.contains(r.base_yaw_deg));
        let duration = r.motion.duration();
        prop_assert!(duration <= SAMPLES.max_usize());
        if let workcell::input::motion::Motion::Samples { rows, .. } = &r.motion {
            prop_assert!(rows.len() <= MAX_CSV_ROWS);
        }
        for k in 0..=duration {
            let t = workcell::input::motion::to_f64(k);
            for pose in [r.motion.pose_deg(k), r.motion.pose_at_time(t + 0.5)] {
                prop_assert!(
                    pose.iter().all(|&a| MOTION_ANGLE_DEG.contains(a)),
                    "{}: {pose:?} at {k}",
                    r.name
                );
            }
        }
        let m = &r.model;
        prop_assert!(name_problem(&m.name).is_none());
        prop_assert_eq!(m.dh.len(), m.joints.len());
        for j in &m.dh {
            prop_assert!(COORDINATE_MM.contains(j.a_mm) && COORDINATE_MM.contains(j.d_mm));
            prop_assert!(ANGLE_DEG.contains(j.alpha_rad.to_degrees().round()));
            prop_assert!(j.range_deg.iter().all(|&a| ANGLE_DEG.contains(a)));
        }
        for l in &m.links {
            prop_assert!(l.solid.vertices.iter().all(point));
        }
        for v in &m.volumes {
            match &v.shape {
                Volume::Capsule(c) => {
                    prop_assert!(RADIUS_MM.contains(c.radius));
                    prop_assert!(point(&c.axis.start) && point(&c.axis.end));
                }
                Volume::Sphere(sp) => {
                    prop_assert!(RADIUS_MM.contains(sp.radius));
                    prop_assert!(point(&sp.centre));
                }
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn mutated_scenarios_either_fail_with_an_input_error_or_load_within_the_limits(
        seed in 0_usize..4,
        edits in proptest::collection::vec(edit(), 1..6),
    ) {
        let (path, text) = &seeds()[seed];
        let mutated = apply(text, &edits);
        match parse_scenario(path, &mutated) {
            // An input error is exit status 2 (`CliError::Input`), one line.
            Err(e) => prop_assert!(!e.to_string().contains('\n')),
            Ok(scenario) => within_limits(&scenario)?,
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// The same through the binary: `check --exit-zero` exits 0 exactly when the scenario loads, else 2
    /// with one line; never anything else (no panic, no abort, no hang).
    #[test]
    fn mutated_scenarios_make_check_exit_0_or_2(
        seed in 0_usize..2,
        edits in proptest::collection::vec(edit(), 1..6),
    ) {
        let (_, text) = &seeds()[seed];
        let mutated = apply(text, &edits);
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mutated-check");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("m-{}-{}.toml", std::process::id(), rand_suffix(&mutated)));
        std::fs::write(&path, &mutated).unwrap();
        let (code, stderr) =
            run_within(&["check".as_ref(), path.as_os_str(), "--exit-zero".as_ref()], 60);
        let loads = parse_scenario(&path, &mutated).is_ok();
        let _ = std::fs::remove_file(&path);
        prop_assert_eq!(code, Some(if loads { 0 } else { 2 }), "{}", stderr);
        if !loads {
            prop_assert_eq!(stderr.lines().count(), 1, "{}", stderr);
        }
    }
}

/// A file name part that differs between cases.
fn rand_suffix(text: &str) -> u64 {
    use std::hash::{Hash as _, Hasher as _};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    text.hash(&mut h);
    h.finish()
}

#[test]
fn flags_beyond_the_limits_exit_2_with_one_line() {
    // `--delay 18446744073709551615` used to panic with an overflow in the planner.
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/sim1.toml");
    let file = file.as_os_str();
    for (args, says) in [
        (
            &["render", "--delay", "18446744073709551615"][..],
            "--delay '18446744073709551615': must be a whole number of samples from 0 to 10000000",
        ),
        (
            &["distances", "--delay", "10000001"][..],
            "--delay '10000001'",
        ),
        (
            &["programme", "--delay", "18446744073709551615"][..],
            "--delay '18446744073709551615'",
        ),
        (
            &["render", "--sample", "18446744073709551615"][..],
            "--sample '18446744073709551615'",
        ),
        (
            &["plan", "--max-delay", "10000001"][..],
            "--max-delay '10000001'",
        ),
        (&["plan", "--margin-mm", "1e308"][..], "--margin-mm '1e308'"),
        (
            &["sweep", "--from", "0", "--to", "1e12", "--step", "1e7"][..],
            "--to '1000000000000': base distances are at most 200000 mm",
        ),
    ] {
        let mut all: Vec<&std::ffi::OsStr> = vec![args[0].as_ref(), file];
        all.extend(args[1..].iter().map(|a| std::ffi::OsStr::new(*a)));
        let (code, stderr) = run_within(&all, 20);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(
            stderr.starts_with(&format!("error: {says}")),
            "{args:?}: {stderr}"
        );
    }
}

/// `n` robots on a line, each with a cubic motion, as scenario text.
fn many_robots(n: usize, samples: usize, model: &str) -> String {
    let mut text = format!("name = \"many\"\nsamples = {samples}\nmargin_mm = 100.0\n");
    for i in 0..n {
        text.push_str(&format!(
            "\n[[robot]]\nname = \"r{i}\"\nmodel = \"{model}\"\nbase_mm = [0.0, {}.0, 0.0]\n\
             [robot.motion]\nkind = \"cubic\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\nto_deg = [10, 0, 0, 0, 0, 0]\n",
            i * 1500
        ));
    }
    text
}

#[test]
fn robots_times_samples_beyond_the_memory_budget_are_refused() {
    // Planning holds every robot's volumes at every sample: five arms at a million samples
    // would need more memory than the machine has.
    let path = invalid("many.toml");
    let four = parse_scenario(&path, &many_robots(4, 1_000_000, "puma560"));
    assert!(four.is_ok(), "{four:?}");
    let message = parse_scenario(&path, &many_robots(5, 1_000_000, "puma560"))
        .unwrap_err()
        .to_string();
    assert!(message.contains("'robot[5]' = robot 5 of 5"), "{message}");
    assert!(
        message.contains("at most 4000004 samples together"),
        "{message}"
    );
    let message = parse_scenario(&path, &many_robots(101, 50, "puma560"))
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("a scenario has at most 100 robots"),
        "{message}"
    );
}

#[test]
fn robots_naming_one_model_file_share_one_model() {
    let path = tests_dir().join("valid/many-on-one-model.toml");
    let s = parse_scenario(&path, &many_robots(3, 50, "cube-arm.robot.toml")).unwrap();
    assert!(std::sync::Arc::ptr_eq(
        &s.robots[0].model,
        &s.robots[2].model
    ));
}
