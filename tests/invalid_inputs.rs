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

use workcell::model::builtin::PUMA560_TOML;
use workcell::model::robot_file::parse_robot_model;
use workcell::scenario::csv::parse_motion_csv;
use workcell::scenario::{Scenario, parse_scenario};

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
        let _ = parse_motion_csv(Path::new("fuzz.csv"), &text);
    }

    #[test]
    fn random_text_never_panics(text in "\\PC{0,300}") {
        parse_returns(&invalid("fuzz.toml"), &text)?;
        let _ = parse_motion_csv(Path::new("fuzz.csv"), &text);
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
        if let Err(e) = parse_motion_csv(Path::new("mutated.csv"), &mutated) {
            prop_assert!(!e.to_string().contains('\n'), "multi-line message: {}", e);
        }
    }
}
