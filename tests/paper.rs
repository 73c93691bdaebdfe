//! The numbers of PAPER.md §5 ("How we settle what the text leaves open"), through the library.
//!
//! Every expected value here is copied from PAPER.md §5's table, which comes from an independent
//! reference implementation; none is read back from this crate's own output.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use workcell::input::scenario::DelayedRobot;
use workcell::input::scenario::Scenario;
use workcell::input::scenario::builtin::default_scenario;
use workcell::plan::analysis::Analysis as Plan;
use workcell::plan::sweep;
use workcell::report::programme::programme_text;

fn config(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs")
        .join(name)
}

fn load(name: &str) -> Scenario {
    let path = config(name);
    Scenario::load(&path).unwrap_or_else(|e| panic!("{} does not load: {e}", path.display()))
}

/// The scenario with robot `robot` (1-based, as in the paper) delayed.
fn delaying(mut scenario: Scenario, robot: usize) -> Scenario {
    scenario.delayed_robot = DelayedRobot::Fixed(robot - 1);
    scenario
}

/// The plan of `name` with robot `robot` (1-based) delayed, computed once per test binary.
///
/// A plan runs the exact search for every robot over 0..=150, which takes most of a second in a
/// debug build; many tests here ask for the same twelve plans.
fn plan_of(name: &'static str, robot: usize) -> Arc<Plan> {
    type Cell = Arc<OnceLock<Arc<Plan>>>;
    static PLANS: OnceLock<Mutex<HashMap<(&'static str, usize), Cell>>> = OnceLock::new();
    let cell: Cell = PLANS
        .get_or_init(|| Mutex::new(HashMap::new()))
        .lock()
        .unwrap()
        .entry((name, robot))
        .or_default()
        .clone();
    cell.get_or_init(|| Arc::new(Plan::new(&delaying(load(name), robot))))
        .clone()
}

/// Blind, heuristic and exact answers.
#[derive(Debug, PartialEq, Eq)]
struct Answers {
    blind: Option<usize>,
    heuristic: Option<usize>,
    exact: Option<usize>,
}

fn answers(plan: &Plan) -> Answers {
    Answers {
        blind: plan.blind.delay,
        heuristic: plan.heuristic.delay,
        exact: plan.exact.delay,
    }
}

/// Blind search's count is "checks after the initial d = 0 check, which equals the delay found".
fn assert_blind_checks_equal_delay(plan: &Plan) {
    let d = plan.blind.delay.expect("blind found a delay");
    assert_eq!(plan.blind.checks, d, "blind checks must equal the delay");
}

// ---------------------------------------------------------------------------------------------
// Table 1
// ---------------------------------------------------------------------------------------------

#[test]
fn table1_literal_reading_gives_21_with_heuristic_21_in_5_checks() {
    let s = load("paper/table1.toml");
    assert_eq!(s.samples, 50);
    assert_eq!(
        s.delayed_robot,
        DelayedRobot::Fixed(1),
        "robot 2 is delayed"
    );
    let plan = plan_of("paper/table1.toml", 2);
    assert!(!plan.as_programmed.collision_free);
    assert_eq!(
        answers(&plan),
        Answers {
            blind: Some(21),
            heuristic: Some(21),
            exact: Some(21),
        }
    );
    assert_eq!(plan.heuristic.checks, 5);
    assert_eq!(plan.heuristic.trace.len(), 5);
    assert_blind_checks_equal_delay(&plan);
}

#[test]
fn table1_bases_1700_gives_the_papers_17_with_the_exact_heuristic_trace() {
    assert_eq!(
        load("paper/table1-bases-1700.toml").delayed_robot,
        DelayedRobot::Fixed(1)
    );
    let plan = plan_of("paper/table1-bases-1700.toml", 2);
    assert_eq!(
        answers(&plan),
        Answers {
            blind: Some(17),
            heuristic: Some(17),
            exact: Some(17),
        }
    );
    // PAPER.md §5: "heuristic trace 25 free, 13 coll., 19 free, 16 coll., 17 free".
    assert_eq!(
        plan.heuristic.trace,
        vec![
            (25, false),
            (13, true),
            (19, false),
            (16, true),
            (17, false)
        ]
    );
    assert_eq!(plan.heuristic.checks, 5);
    assert_blind_checks_equal_delay(&plan);
    assert!(plan.heuristic_reliable());
}

// ---------------------------------------------------------------------------------------------
// Table 2
// ---------------------------------------------------------------------------------------------

#[test]
fn table2_literal_reading_gives_15_with_robot_2_delayed() {
    let s = load("paper/table2.toml");
    assert_eq!(
        s.delayed_robot,
        DelayedRobot::Fixed(1),
        "the literal reading delays robot 2"
    );
    let plan = plan_of("paper/table2.toml", 2);
    assert_eq!(plan.blind.delay, Some(15));
    assert_eq!(plan.exact.delay, Some(15));
    assert_blind_checks_equal_delay(&plan);
}

#[test]
fn table2_literal_reading_gives_10_with_robot_1_delayed() {
    let plan = plan_of("paper/table2.toml", 1);
    assert_eq!(plan.blind.delay, Some(10));
    assert_eq!(plan.exact.delay, Some(10));
    assert_blind_checks_equal_delay(&plan);
    // The robot-2 plan reports the robot-1 alternative too.
    let plan2 = plan_of("paper/table2.toml", 2);
    let alt: Vec<(usize, Option<usize>)> = plan2
        .other_robots
        .iter()
        .map(|a| (a.delayed_robot, a.delay))
        .collect();
    assert_eq!(alt, vec![(0, Some(10))]);
}

#[test]
fn table2_bases_1700_robot_1_delayed_gives_the_papers_7() {
    let s = load("paper/table2-bases-1700.toml");
    assert_eq!(
        s.delayed_robot,
        DelayedRobot::Fixed(0),
        "this reading delays robot 1"
    );
    let plan = plan_of("paper/table2-bases-1700.toml", 1);
    assert_eq!(plan.blind.delay, Some(7));
    assert_eq!(plan.exact.delay, Some(7));
    assert_eq!(plan.heuristic.delay, Some(7));
    assert_blind_checks_equal_delay(&plan);
    // PAPER.md §5: the paper's "heuristic 4 steps" cannot come from its steps: always 5 at T = 50.
    assert_eq!(plan.heuristic.checks, 5);
}

// ---------------------------------------------------------------------------------------------
// Simulation 1
// ---------------------------------------------------------------------------------------------

#[test]
fn sim1_literal_reading_gives_2_with_robot_2_delayed() {
    let s = load("paper/sim1.toml");
    assert_eq!(s.delayed_robot, DelayedRobot::Fixed(1));
    let plan = plan_of("paper/sim1.toml", 2);
    assert_eq!(plan.blind.delay, Some(2));
    assert_eq!(plan.exact.delay, Some(2));
    assert_blind_checks_equal_delay(&plan);
    assert!(plan.no_delay_reason.is_none());
}

#[test]
fn sim1_literal_reading_has_no_delay_at_all_with_robot_1_delayed() {
    let plan = plan_of("paper/sim1.toml", 1);
    assert_eq!(
        answers(&plan),
        Answers {
            blind: None,
            heuristic: None,
            exact: None,
        },
        "the paper's step 7 would print 0 here; we must say 'no delay found' instead"
    );
    assert!(plan.exact.free_delays.is_empty());
    // The paper's stated limitation: robot 2's final position lies on robot 1's path.
    let why = plan
        .no_delay_reason
        .as_ref()
        .expect("a reason why no delay works");
    let reason =
        &workcell::report::text::no_delay_reason(plan.scenario(), why, 0, plan.max_delay());
    assert!(
        reason.contains("end pose lies on"),
        "reason should say the end pose lies on the path: {reason}"
    );
    assert!(reason.contains("robot 2's end pose"), "{reason}");
    assert!(reason.contains("robot 1's path"), "{reason}");
    assert_eq!(plan.heuristic.checks, 5);
}

#[test]
fn sim1_with_robot_2_theta2_read_as_plus_45_gives_the_papers_11() {
    assert_eq!(
        load("paper/sim1-theta2-plus45.toml").delayed_robot,
        DelayedRobot::Fixed(1)
    );
    let plan = plan_of("paper/sim1-theta2-plus45.toml", 2);
    assert_eq!(
        answers(&plan),
        Answers {
            blind: Some(11),
            heuristic: Some(11),
            exact: Some(11),
        }
    );
    assert_blind_checks_equal_delay(&plan);
}

#[test]
fn heuristic_always_makes_5_checks_at_t_50() {
    // Integer halving from T/2 = 25: Ttmp = 25, 12, 6, 3, 1, so five step-4 checks whatever
    // collides, whenever the plan collides at delay 0.
    for name in [
        "paper/table1.toml",
        "paper/table1-bases-1700.toml",
        "paper/table2.toml",
        "paper/table2-bases-1700.toml",
        "paper/sim1.toml",
        "paper/sim1-theta2-plus45.toml",
    ] {
        for robot in [1, 2] {
            assert_eq!(load(name).samples, 50);
            let plan = plan_of(name, robot);
            assert!(!plan.as_programmed.collision_free, "{name}");
            assert_eq!(plan.heuristic.checks, 5, "{name}, robot {robot} delayed");
            assert_eq!(
                plan.heuristic.trace.len(),
                5,
                "{name}, robot {robot} delayed"
            );
            assert_eq!(
                plan.heuristic.trace[0].0, 25,
                "{name}: the first check is T/2"
            );
        }
    }
}

#[test]
fn blind_check_counts_equal_the_delay_in_every_paper_scenario() {
    for name in [
        "paper/table1.toml",
        "paper/table1-bases-1700.toml",
        "paper/table2.toml",
        "paper/table2-bases-1700.toml",
        "paper/sim1.toml",
        "paper/sim1-theta2-plus45.toml",
    ] {
        for robot in [1, 2] {
            let plan = plan_of(name, robot);
            match plan.blind.delay {
                Some(d) => assert_eq!(plan.blind.checks, d, "{name}, robot {robot}"),
                None => assert_eq!(plan.blind.checks, plan.max_delay(), "{name}, robot {robot}"),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Simulation 2: the sweep
// ---------------------------------------------------------------------------------------------

fn sweep_1000_to_2200(name: &str) -> Vec<sweep::SweepRow> {
    let s = load(name);
    let distances = sweep::distances(1000.0, 2200.0, 100.0).unwrap();
    assert_eq!(distances.len(), 13);
    sweep::sweep(&s, 1, &distances).unwrap()
}

#[test]
fn sweep_of_sim1_literal_reading() {
    let rows = sweep_1000_to_2200("paper/sim1.toml");
    let got: Vec<(f64, Option<usize>)> =
        rows.iter().map(|r| (r.base_distance_mm, r.delay)).collect();
    let mut want = vec![
        (1000.0, None),
        (1100.0, None),
        (1200.0, None),
        (1300.0, Some(8)),
        (1400.0, Some(5)),
        (1500.0, Some(2)),
    ];
    for d in [1600.0, 1700.0, 1800.0, 1900.0, 2000.0, 2100.0, 2200.0] {
        want.push((d, Some(0)));
    }
    assert_eq!(got, want);
    assert_eq!(sweep::collision_free_from_mm(&rows), Some(1600.0));
}

#[test]
fn sweep_of_sim1_theta2_plus45() {
    let rows = sweep_1000_to_2200("paper/sim1-theta2-plus45.toml");
    let got: Vec<(f64, Option<usize>)> =
        rows.iter().map(|r| (r.base_distance_mm, r.delay)).collect();
    let mut want = vec![
        (1000.0, None),
        (1100.0, None),
        (1200.0, None),
        (1300.0, None),
        (1400.0, Some(16)),
        (1500.0, Some(11)),
        (1600.0, Some(7)),
        (1700.0, Some(3)),
    ];
    for d in [1800.0, 1900.0, 2000.0, 2100.0, 2200.0] {
        want.push((d, Some(0)));
    }
    assert_eq!(got, want);
    // Fig. 4.3: "from 1800 mm on there is no collision".
    assert_eq!(sweep::collision_free_from_mm(&rows), Some(1800.0));
}

#[test]
fn sweep_at_the_scenarios_own_distance_agrees_with_the_plan() {
    // Both sim1 files have bases 1500 mm apart: the sweep row there is the plan's delay.
    for (name, delay) in [
        ("paper/sim1.toml", 2),
        ("paper/sim1-theta2-plus45.toml", 11),
    ] {
        let s = load(name);
        let rows = sweep::sweep(&s, 1, &[1500.0]).unwrap();
        assert_eq!(rows[0].delay, Some(delay), "{name}");
        let moved = sweep::with_base_distance(&s, 1500.0).unwrap();
        for (a, b) in moved.robots.iter().zip(&s.robots) {
            assert!((a.base_mm - b.base_mm).norm() < 1e-9, "{name}: bases moved");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Table 4: the rewritten programme
// ---------------------------------------------------------------------------------------------

#[test]
fn programme_of_sim1_theta2_plus45_runs_robot_2_over_11_to_61_in_t_minus_11() {
    let s = load("paper/sim1-theta2-plus45.toml");
    let d = plan_of("paper/sim1-theta2-plus45.toml", 2)
        .exact
        .delay
        .unwrap();
    assert_eq!(d, 11);
    let plan = plan_of("paper/sim1-theta2-plus45.toml", 2);
    let clear = plan.clear_with(&plan.delaying(d));
    assert!(clear, "Table 4's programme is collision-free");
    let text = programme_text(&s, &[0, d], clear);
    assert!(text.starts_with("modified programme for"), "{text}");
    assert!(text.contains("robot 1 (0 ≤ t ≤ 50)"), "{text}");
    assert!(text.contains("robot 2 (11 ≤ t ≤ 61)"), "{text}");
    // Table 4's robot-2 θ1, and robot 1's θ1 of §4 unchanged.
    assert!(
        text.contains("θ1(t) = 0.00168(t-11)³ - 0.126(t-11)² + 30"),
        "{text}"
    );
    assert!(text.contains("θ1(t) = 0.00168t³ - 0.126t² + 135"), "{text}");
    let robot2 = text.split("robot 2 (").nth(1).unwrap();
    for line in robot2.lines().filter(|l| l.trim_start().starts_with('θ')) {
        let poly = line.split('=').nth(1).unwrap().trim();
        assert!(
            poly == "0" || poly.contains("(t-11)"),
            "every non-constant robot-2 polynomial is in (t-11): {line}"
        );
        assert!(!poly.contains("t³") && !poly.contains("t²"), "{line}");
    }
    assert!(
        robot2.contains("θ5(t) = 0"),
        "Table 4's duplicated θ6 row is θ5 = 0"
    );
}

// ---------------------------------------------------------------------------------------------
// Every shipped config, and the built-in default
// ---------------------------------------------------------------------------------------------

fn scenario_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "robots") {
                continue;
            }
            scenario_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") {
            out.push(path);
        }
    }
}

#[test]
fn every_scenario_in_configs_loads() {
    let mut files = Vec::new();
    scenario_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("configs"),
        &mut files,
    );
    assert!(
        files.len() >= 6,
        "expected at least the six paper scenarios: {files:?}"
    );
    for file in &files {
        let s = Scenario::load(file)
            .unwrap_or_else(|e| panic!("{} does not load: {e}", file.display()));
        assert!(s.robots.len() >= 2, "{}", file.display());
        assert_eq!(s.source.as_deref(), Some(file.as_path()));
    }
}

#[test]
fn the_robot_model_file_in_configs_loads_as_a_model() {
    let path = config("robots/puma560.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let model = workcell::input::model::robot_file::parse_robot_model(&path, &text).unwrap();
    assert_eq!(model.name, "puma560");
}

#[test]
fn built_in_default_is_sim1_literal_reading_apart_from_source() {
    let builtin = default_scenario().unwrap();
    assert_eq!(builtin.source, None);
    let mut from_file = load("paper/sim1.toml");
    assert!(from_file.source.is_some());
    from_file.source = None;
    assert_eq!(builtin, from_file);
}
