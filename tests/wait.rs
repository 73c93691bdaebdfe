//! Which robot waits when the scenario leaves it open: the one with the shorter wait.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use workcell::input::scenario::{DelayedRobot, parse_scenario};
use workcell::plan::analysis::{Analysis, ChosenBy};

fn table2_without_delayed_robot(extra: &str) -> workcell::input::scenario::Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/table2.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("delayed_robot = 2", extra);
    parse_scenario(&path, &text).unwrap()
}

#[test]
fn table_2_literal_lets_robot_1_wait_10_rather_than_robot_2_wait_15() {
    for extra in ["", "delayed_robot = \"auto\""] {
        let s = table2_without_delayed_robot(extra);
        assert_eq!(s.delayed_robot, DelayedRobot::Auto);
        let prepared =
            workcell::cli::scenario::prepare(s, &workcell::cli::shared::Overrides::default())
                .unwrap();
        let plan = Analysis::new(&prepared);
        assert_eq!(
            (plan.delayed_robot(), plan.waiting.chosen_by),
            (0, ChosenBy::Planner),
            "PAPER.md: 10 with robot 1 delayed, 15 with robot 2"
        );
        assert_eq!(plan.exact.delay, Some(10));
        assert_eq!(plan.other_robots[0].delay, Some(15));
        // The choice is the analysis's; the scenario still leaves it open.
        assert_eq!(plan.scenario().delayed_robot, DelayedRobot::Auto);
    }
}

#[test]
fn a_named_robot_or_the_flag_forces_the_choice() {
    let s = table2_without_delayed_robot("delayed_robot = 2");
    assert_eq!(s.delayed_robot, DelayedRobot::Fixed(1));
    let s = table2_without_delayed_robot("");
    let overrides = workcell::cli::shared::Overrides {
        delayed_robot: Some("2".into()),
        ..Default::default()
    };
    let prepared = workcell::cli::scenario::prepare(s, &overrides).unwrap();
    assert_eq!(prepared.delayed_robot, DelayedRobot::Fixed(1));
    let plan = Analysis::new(&prepared);
    assert_eq!(plan.exact.delay, Some(15));
    assert_eq!(plan.waiting.chosen_by, ChosenBy::Scenario);
}

#[test]
fn substeps_are_read_and_bounded() {
    assert_eq!(table2_without_delayed_robot("substeps = 4").substeps, 4);
    let path = Path::new("x.toml");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/table2.toml"),
    )
    .unwrap()
    .replace("delayed_robot = 2", "substeps = 101");
    let err = parse_scenario(path, &text).unwrap_err().to_string();
    assert!(err.contains("'substeps' = 101"), "{err}");
}

#[test]
fn substeps_also_check_instants_inside_each_sampling_period() {
    use workcell::collision::Tracks;
    use workcell::plan::certify::check_substeps;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/sim1-theta2-plus45.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let plain = parse_scenario(&path, &text).unwrap();
    let fine = parse_scenario(
        &path,
        &text.replace("samples = 50", "samples = 50\nsubsteps = 4"),
    )
    .unwrap();
    assert_eq!(fine.substeps, 4);
    let (p0, p4) = (Analysis::new(&plain), Analysis::new(&fine));
    assert_eq!(p0.exact.delay, Some(11));
    // A delay is free with substeps exactly when it is free at the samples and at every
    // substep instant, by the reference checks (the scalar walk and continuous-time poses).
    let tracks = Tracks::new(&fine);
    let free = |d: usize| {
        p4.exact
            .free_delays
            .iter()
            .any(|&(lo, hi)| (lo..=hi).contains(&d))
    };
    for d in 0..=fine.max_delay {
        let delays = [0, d];
        let reference = !tracks.collides(&delays) && check_substeps(&fine, &delays, 4).is_none();
        assert_eq!(free(d), reference, "delay {d}");
    }
    assert!(p4.exact.delay >= p0.exact.delay);
    assert_eq!(p4.blind.delay, p4.exact.delay);
    // At zero delay the instants between samples collide too, so nothing free is lost or gained there.
    assert!(check_substeps(&fine, &[0, 0], 4).is_some());
}

/// Robot 1 turns θ1 by 360° every sample: at every sample its forearm points away from robot 2,
/// in between it sweeps through it. Every delay is free at the samples; with substeps none is,
/// and the analysis says the collision is between samples.
#[test]
fn a_collision_only_between_samples_is_found_and_explained_with_substeps() {
    let text = "name = \"spinner\"\nsamples = 4\nmargin_mm = 100.0\ndelayed_robot = 2\nSUBSTEPS\n\
         [[robot]]\nname = \"spinner\"\nmodel = \"puma560\"\nbase_mm = [0.0, 0.0, 0.0]\n\n\
         [robot.motion]\nkind = \"polynomial\"\ncoefficients = [[180.0, 360.0, 0.0, 0.0], \
         [0.0, 0.0, 0.0, 0.0], [90.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], \
         [0.0, 0.0, 0.0, 0.0]]\n\n\
         [[robot]]\nname = \"bystander\"\nmodel = \"puma560\"\nbase_mm = [1300.0, 0.0, 0.0]\n\n\
         [robot.motion]\nkind = \"cubic\"\nfrom_deg = [180.0, 0.0, 90.0, 0.0, 0.0, 0.0]\n\
         to_deg = [180.0, 0.0, 90.0, 0.0, 0.0, 0.0]\n";
    let at_samples =
        parse_scenario(Path::new("spinner.toml"), &text.replace("SUBSTEPS", "")).unwrap();
    let between = parse_scenario(
        Path::new("spinner.toml"),
        &text.replace("SUBSTEPS", "substeps = 3"),
    )
    .unwrap();
    let coarse = Analysis::new(&at_samples);
    assert_eq!(coarse.exact.free_delays, vec![(0, 12)]);
    let fine = Analysis::new(&between);
    assert_eq!(fine.exact.delay, None);
    assert_eq!((fine.blind.delay, fine.heuristic.delay), (None, None));
    let why = fine.no_delay_reason.as_ref().unwrap();
    assert!(
        matches!(
            why,
            workcell::plan::search::NoDelayReason::BetweenSamples { .. }
        ),
        "{why:?}"
    );
    let words = workcell::report::text::no_delay_reason(&between, why, 1, 12);
    assert!(words.contains("between samples"), "{words}");
    // The reference agrees: an instant between samples collides at every delay.
    for d in 0..=12 {
        assert!(
            workcell::plan::certify::check_substeps(&between, &[0, d], 3).is_some(),
            "{d}"
        );
    }
}
