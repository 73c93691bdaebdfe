//! Which robot waits when the scenario leaves it open: the one with the shorter wait.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use workcell::scenario::parse_scenario;

fn table2_without_delayed_robot(extra: &str) -> workcell::scenario::Scenario {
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
        assert!(s.choose_waiting_robot);
        let prepared = workcell::cli::prepare(s, &workcell::cli::Overrides::default()).unwrap();
        assert_eq!(
            prepared.delayed_robot, 0,
            "PAPER.md: 10 with robot 1 delayed, 15 with robot 2"
        );
        let plan = workcell::plan::Plan::new(&prepared);
        assert_eq!(plan.exact.delay, Some(10));
        assert_eq!(plan.other_robots[0].delay, Some(15));
    }
}

#[test]
fn a_named_robot_or_the_flag_forces_the_choice() {
    let s = table2_without_delayed_robot("delayed_robot = 2");
    assert!(!s.choose_waiting_robot);
    let s = table2_without_delayed_robot("");
    let overrides = workcell::cli::Overrides {
        delayed_robot: Some("2".into()),
        ..Default::default()
    };
    let prepared = workcell::cli::prepare(s, &overrides).unwrap();
    assert_eq!(prepared.delayed_robot, 1);
    assert_eq!(workcell::plan::Plan::new(&prepared).exact.delay, Some(15));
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
    use workcell::certify::check_substeps;
    use workcell::collision::Tracks;
    use workcell::plan::Plan;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/sim1-theta2-plus45.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let plain = parse_scenario(&path, &text).unwrap();
    let fine = parse_scenario(
        &path,
        &text.replace("samples = 50", "samples = 50\nsubsteps = 4"),
    )
    .unwrap();
    assert_eq!(fine.substeps, 4);
    let (p0, p4) = (Plan::new(&plain), Plan::new(&fine));
    assert_eq!(p0.exact.delay, Some(11));
    // Every delay called free with substeps is free at the samples and at the substeps too.
    let tracks = Tracks::new(&fine);
    for &(lo, hi) in &p4.exact.free_delays {
        for d in lo..=hi {
            let delays = [0, d];
            assert!(!tracks.collides(&delays), "{d}");
            assert!(check_substeps(&fine, &delays, 4).is_none(), "{d}");
        }
    }
    assert!(p4.exact.delay >= p0.exact.delay);
    assert_eq!(p4.blind.delay, p4.exact.delay);
    // At zero delay the instants between samples collide too, so nothing free is lost or gained there.
    assert!(check_substeps(&fine, &[0, 0], 4).is_some());
}
