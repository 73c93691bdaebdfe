//! The `workcell` binary's headless commands: plan, distances, sweep, check and programme.
//!
//! Expected numbers are PAPER.md §5's; the JSON keys are those the README documents.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::{Value, json};

fn config(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs/paper")
        .join(name)
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs a command that must succeed (for `plan` and `check`, with any verdict: 0, 3 or 4) and
/// returns its stdout.
fn stdout(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success() || matches!(out.status.code(), Some(3 | 4)),
        "workcell {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "workcell {args:?} wrote to stderr");
    String::from_utf8(out.stdout).unwrap()
}

fn json_of(args: &[&str]) -> Value {
    let text = stdout(args);
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("not JSON ({e}): {text}"))
}

/// Runs a command that must fail with status 2 and one line on stderr; returns that line.
fn fails_with_2(args: &[&str]) -> String {
    let out = run(args);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "workcell {args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "workcell {args:?} printed to stdout");
    assert_eq!(stderr.lines().count(), 1, "one line on stderr: {stderr:?}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    stderr
}

fn path(name: &str) -> String {
    config(name).to_str().unwrap().to_string()
}

// ---------------------------------------------------------------------------------------------
// plan
// ---------------------------------------------------------------------------------------------

#[test]
fn plan_json_of_table1_bases_1700() {
    let v = json_of(&["plan", &path("table1-bases-1700.toml"), "--json"]);
    assert_eq!(
        v["scenario"],
        "paper table 1 (bases 1700 mm apart, assumed)"
    );
    assert_eq!(v["samples"], 50);
    assert_eq!(v["margin_mm"], 100.0);
    assert_eq!(v["schema"], "workcell.plan/1");
    assert_eq!(
        v["delayed_robot"],
        json!({ "index": 2, "name": "robot 2" }),
        "1-based"
    );
    assert_eq!(v["delayed_robot_chosen_by"], "scenario");
    assert_eq!(v["verdict"], "delay_fixes");
    assert_eq!(v["max_delay"], 150);
    assert_eq!(v["collision_free_at_zero_delay"], false);
    let clearance = v["min_clearance_at_zero_delay_mm"].as_f64().unwrap();
    assert!(clearance < 0.0, "it collides as programmed: {clearance}");
    assert_eq!(v["blind"], json!({ "delay": 17, "checks": 17 }));
    assert_eq!(v["heuristic"]["delay"], 17);
    assert_eq!(v["heuristic"]["checks"], 5);
    assert_eq!(
        v["heuristic"]["trace"],
        json!([
            { "delay": 25, "free": true },
            { "delay": 13, "free": false },
            { "delay": 19, "free": true },
            { "delay": 16, "free": false },
            { "delay": 17, "free": true }
        ])
    );
    assert_eq!(
        v["exact"],
        json!({ "delay": 17, "free_delays": [{ "from": 17, "to": 150 }] })
    );
    let others = v["other_robots"].as_array().unwrap();
    assert_eq!(others.len(), 1);
    assert_eq!(others[0]["robot"]["index"], 1);
    assert_eq!(others[0]["delay"], 17);
    assert_eq!(v["no_delay_reason"], Value::Null);
    assert_eq!(v["heuristic_reliable"], true);
    // θ1 = ±180 is outside the ±160 range: warned about, not refused.
    assert!(!v["warnings"].as_array().unwrap().is_empty());
}

#[test]
fn plan_json_min_clearance_agrees_with_distances() {
    // The plan's minimum clearance at zero delay is the smallest per-sample clearance.
    let file = path("table1-bases-1700.toml");
    let plan = json_of(&["plan", &file, "--json"]);
    let distances = json_of(&["distances", &file, "--json"]);
    let min = distances["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["clearance_mm"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    let reported = plan["min_clearance_at_zero_delay_mm"].as_f64().unwrap();
    assert!((min - reported).abs() < 1e-5, "{min} vs {reported}");
    let worst = &plan["worst_at_zero_delay"];
    let k = usize::try_from(worst["k"].as_u64().unwrap()).unwrap();
    let at_k = distances["samples"][k]["clearance_mm"].as_f64().unwrap();
    assert!((at_k - reported).abs() < 1e-5);
}

#[test]
fn plan_delayed_robot_flag_switches_the_robot() {
    // Table 2, literal reading: 15 with robot 2 delayed, 10 with robot 1 (PAPER.md §5).
    let file = path("table2.toml");
    let default = json_of(&["plan", &file, "--json"]);
    assert_eq!(default["delayed_robot"]["index"], 2);
    assert_eq!(default["exact"]["delay"], 15);
    assert_eq!(default["blind"]["delay"], 15);
    assert_eq!(default["other_robots"][0]["robot"]["index"], 1);
    assert_eq!(default["other_robots"][0]["delay"], 10);
    for flag in ["1", "robot 1"] {
        let one = json_of(&["plan", &file, "--json", "--delayed-robot", flag]);
        assert_eq!(one["delayed_robot"]["index"], 1, "--delayed-robot {flag}");
        assert_eq!(one["exact"]["delay"], 10);
        assert_eq!(one["blind"], json!({ "delay": 10, "checks": 10 }));
        assert_eq!(one["other_robots"][0]["robot"]["index"], 2);
        assert_eq!(one["other_robots"][0]["delay"], 15);
    }
    let bad = fails_with_2(&["plan", &file, "--delayed-robot", "3"]);
    assert!(bad.contains("--delayed-robot '3'"), "{bad}");
    fails_with_2(&["plan", &file, "--delayed-robot", "robot 9"]);
}

#[test]
fn plan_margin_flag_changes_the_delay_monotonically() {
    // A smaller margin only removes collisions, so the minimal delay cannot grow; a margin of
    // 10 m makes every sample collide, so no delay works.
    let file = path("table1-bases-1700.toml");
    let delay = |margin: &str| {
        let v = json_of(&["plan", &file, "--json", "--margin-mm", margin]);
        assert_eq!(v["margin_mm"], margin.parse::<f64>().unwrap());
        assert_eq!(v["blind"]["delay"], v["exact"]["delay"]);
        v["exact"]["delay"].as_u64()
    };
    let zero = delay("0").unwrap();
    let fifty = delay("50").unwrap();
    let hundred = delay("100").unwrap();
    let one_fifty = delay("150").unwrap();
    assert_eq!(hundred, 17);
    assert!(zero <= fifty && fifty <= hundred && hundred <= one_fifty);
    assert!(
        zero < one_fifty,
        "margin must matter: {zero} vs {one_fifty}"
    );
    let huge = json_of(&["plan", &file, "--json", "--margin-mm", "10000"]);
    assert_eq!(huge["exact"]["delay"], Value::Null);
    assert_eq!(huge["blind"]["delay"], Value::Null);
    assert!(huge["no_delay_reason"]["text"].is_string());
}

#[test]
fn plan_max_delay_flag_limits_blind_and_exact() {
    let v = json_of(&[
        "plan",
        &path("table1-bases-1700.toml"),
        "--json",
        "--max-delay",
        "10",
    ]);
    assert_eq!(v["max_delay"], 10);
    assert_eq!(v["blind"], json!({ "delay": null, "checks": 10 }));
    assert_eq!(v["exact"], json!({ "delay": null, "free_delays": [] }));
    let reason = v["no_delay_reason"]["text"].as_str().unwrap();
    assert!(reason.contains("up to 10"), "{reason}");
    assert_eq!(v["other_robots"][0]["delay"], Value::Null);
    // 17 is exactly the first free delay: a max_delay of 17 finds it.
    let v = json_of(&[
        "plan",
        &path("table1-bases-1700.toml"),
        "--json",
        "--max-delay",
        "17",
    ]);
    assert_eq!(
        v["exact"],
        json!({ "delay": 17, "free_delays": [{ "from": 17, "to": 17 }] })
    );
}

#[test]
fn bad_margin_flags_exit_2() {
    let file = path("sim1.toml");
    let line = fails_with_2(&["plan", &file, "--margin-mm", "-5"]);
    assert!(line.contains("--margin-mm '-5'"), "{line}");
    assert!(line.contains(">= 0"), "{line}");
    fails_with_2(&["plan", &file, "--margin-mm", "NaN"]);
    fails_with_2(&["plan", &file, "--margin-mm", "inf"]);
    fails_with_2(&["distances", &file, "--margin-mm", "-0.5"]);
    fails_with_2(&["sweep", &file, "--margin-mm", "-1"]);
    fails_with_2(&["programme", &file, "--margin-mm", "-1"]);
}

#[test]
fn plan_with_no_delay_says_so_and_never_offers_0() {
    // Simulation 1, literal reading, robot 1 delayed: robot 2's end pose lies on robot 1's path.
    let file = path("sim1.toml");
    let text = stdout(&["plan", &file, "--delayed-robot", "1"]);
    assert!(
        text.lines()
            .any(|l| l.to_lowercase().contains("no delay works")),
        "a plain 'no delay works' line: {text}"
    );
    for line in text.lines() {
        let lower = line.to_lowercase();
        if let Some(at) = lower.find("delay 0") {
            let next = lower[at + "delay 0".len()..].chars().next();
            assert!(
                next.is_some_and(|c| c.is_ascii_digit()),
                "a delay of 0 is offered as an answer: {line}"
            );
        }
    }
    let v = json_of(&["plan", &file, "--delayed-robot", "1", "--json"]);
    assert_eq!(v["blind"]["delay"], Value::Null);
    assert_eq!(v["heuristic"]["delay"], Value::Null);
    assert_eq!(v["exact"]["delay"], Value::Null);
    assert!(
        v["no_delay_reason"]["text"]
            .as_str()
            .unwrap()
            .contains("end pose lies on")
    );
    assert_eq!(v["no_delay_reason"]["kind"], "end_pose_on_path");
    assert_eq!(v["verdict"], "nothing_works");
    assert_eq!(
        run(&["plan", &file, "--delayed-robot", "1"]).status.code(),
        Some(4)
    );
    // Delaying robot 2 instead works.
    assert_eq!(v["other_robots"][0]["delay"], 2);
    // And the programme is not rewritten with a delay of 0.
    let p = json_of(&["programme", &file, "--delayed-robot", "1", "--json"]);
    assert_eq!(p["delay"], Value::Null);
    assert!(p["no_delay_reason"].is_string());
    let text = stdout(&["programme", &file, "--delayed-robot", "1"]);
    assert!(text.to_lowercase().contains("no delay works"), "{text}");
}

#[test]
fn plan_without_a_file_uses_the_built_in_sim1() {
    let v = json_of(&["plan", "--json"]);
    assert_eq!(v["scenario"], "paper simulation 1 (literal reading)");
    assert_eq!(v["exact"]["delay"], 2);
    assert_eq!(v["blind"]["delay"], 2);
    assert_eq!(v["heuristic"]["delay"], 3);
    assert_eq!(v["heuristic_reliable"], false);
    assert!(v["heuristic_warning"]["text"].is_string());
    assert_eq!(v["heuristic_warning"]["kind"], "stepped_over_start");
}

#[test]
fn plan_text_reports_the_three_searches() {
    let text = stdout(&["plan", &path("sim1-theta2-plus45.toml")]);
    assert!(
        text.contains("blind search:     delay 11 (11 checks)"),
        "{text}"
    );
    assert!(
        text.contains("heuristic search: delay 11 (5 checks)"),
        "{text}"
    );
    assert!(text.contains("exact search:     delay 11"), "{text}");
    assert!(text.contains("COLLIDES"), "{text}");
}

// ---------------------------------------------------------------------------------------------
// distances
// ---------------------------------------------------------------------------------------------

#[test]
fn distances_json_with_the_papers_delay_is_collision_free() {
    let v = json_of(&[
        "distances",
        &path("sim1-theta2-plus45.toml"),
        "--delay",
        "11",
        "--json",
    ]);
    assert_eq!(v["delay"], 11);
    assert_eq!(v["delayed_robot"]["index"], 2);
    let samples = v["samples"].as_array().unwrap();
    // Global samples k = 0..=T+d (Table 4: "11 ≤ t ≤ 61").
    assert_eq!(samples.len(), 50 + 11 + 1);
    for (i, s) in samples.iter().enumerate() {
        assert_eq!(s["k"], i);
        let clearance = s["clearance_mm"].as_f64().unwrap();
        assert!(clearance >= 0.0, "sample {i} collides: {clearance}");
        let pairs = s["pairs"].as_array().unwrap();
        assert_eq!(pairs.len(), 4, "2 volumes × 2 volumes");
        let mut min = f64::INFINITY;
        for p in pairs {
            let d = p["distance_mm"].as_f64().unwrap();
            let t = p["threshold_mm"].as_f64().unwrap();
            // r1 + r2 + margin: 134.87·2 + 100, 134.87 + 58 + 100, 58·2 + 100.
            assert!(
                [369.74, 292.87, 216.0].iter().any(|x| (x - t).abs() < 1e-6),
                "threshold {t}"
            );
            assert!(d >= t, "sample {i}: {d} < {t}");
            assert_eq!(p["collided"], false);
            min = min.min(d - t);
        }
        assert!((min - clearance).abs() < 1e-5, "sample {i}");
    }
}

#[test]
fn distances_without_the_delay_collide_somewhere() {
    let v = json_of(&["distances", &path("sim1-theta2-plus45.toml"), "--json"]);
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 51);
    assert!(
        samples
            .iter()
            .any(|s| s["clearance_mm"].as_f64().unwrap() < 0.0)
    );
}

#[test]
fn distances_csv_has_a_header_and_four_rows_per_sample() {
    for (delay, samples) in [(11_usize, 50_usize), (0, 50), (30, 50)] {
        let text = stdout(&[
            "distances",
            &path("sim1-theta2-plus45.toml"),
            "--delay",
            &delay.to_string(),
            "--csv",
        ]);
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("k,a,b,distance_mm,threshold_mm,clearance_mm,collided")
        );
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), (samples + delay + 1) * 4, "delay {delay}");
        for (i, row) in rows.iter().enumerate() {
            let fields: Vec<&str> = row.split(',').collect();
            assert_eq!(fields.len(), 7, "{row}");
            assert_eq!(fields[0].parse::<usize>().unwrap(), i / 4, "{row}");
            let d: f64 = fields[3].parse().unwrap();
            let t: f64 = fields[4].parse().unwrap();
            let c: f64 = fields[5].parse().unwrap();
            assert!((d - t - c).abs() < 1e-5, "{row}");
            assert_eq!(fields[6] == "true", d < t, "{row}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// sweep
// ---------------------------------------------------------------------------------------------

#[test]
fn sweep_csv_of_sim1() {
    let text = stdout(&["sweep", &path("sim1.toml"), "--csv"]);
    let want = "base_distance_mm,delay\n\
                1000,\n1100,\n1200,\n1300,8\n1400,5\n1500,2\n\
                1600,0\n1700,0\n1800,0\n1900,0\n2000,0\n2100,0\n2200,0\n";
    assert_eq!(text, want);
}

#[test]
fn sweep_json_of_sim1_theta2_plus45() {
    let v = json_of(&[
        "sweep",
        &path("sim1-theta2-plus45.toml"),
        "--from",
        "1000",
        "--to",
        "2200",
        "--step",
        "100",
        "--json",
    ]);
    assert_eq!(v["collision_free_from_mm"], 1800.0);
    let rows: Vec<(f64, Option<u64>)> = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r["base_distance_mm"].as_f64().unwrap(), r["delay"].as_u64()))
        .collect();
    let delays: Vec<Option<u64>> = rows.iter().map(|r| r.1).collect();
    assert_eq!(
        delays,
        vec![
            None,
            None,
            None,
            None,
            Some(16),
            Some(11),
            Some(7),
            Some(3),
            Some(0),
            Some(0),
            Some(0),
            Some(0),
            Some(0)
        ]
    );
    assert_eq!(rows.first().unwrap().0, 1000.0);
    assert_eq!(rows.last().unwrap().0, 2200.0);
}

#[test]
fn sweep_json_of_sim1_is_free_from_1600() {
    let v = json_of(&["sweep", &path("sim1.toml"), "--json"]);
    assert_eq!(v["collision_free_from_mm"], 1600.0);
}

#[test]
fn sweep_rejects_bad_ranges() {
    let file = path("sim1.toml");
    fails_with_2(&["sweep", &file, "--step", "0"]);
    fails_with_2(&["sweep", &file, "--from", "2000", "--to", "1000"]);
    fails_with_2(&["sweep", &file, "--from", "-100"]);
}

// ---------------------------------------------------------------------------------------------
// check and programme
// ---------------------------------------------------------------------------------------------

#[test]
fn check_warns_about_theta1_180_on_table1() {
    let text = stdout(&["check", &path("table1.toml")]);
    assert!(text.contains("valid (2 robots, T = 50 samples)"), "{text}");
    assert!(
        text.contains("warning: robot 1: θ1 = 180 at sample 0 is outside its range -160..=160"),
        "{text}"
    );
    assert!(text.contains("warning: robot 2: θ1 = "), "{text}");
    let v = json_of(&["check", &path("table1.toml"), "--json"]);
    assert_eq!(v["valid"], true);
    assert_eq!(v["warnings"].as_array().unwrap().len(), 2);
    // Simulation 1 stays inside the joint ranges.
    let v = json_of(&["check", &path("sim1.toml"), "--json"]);
    assert_eq!(v["warnings"], json!([]));
}

#[test]
fn programme_of_sim1_theta2_plus45_is_table_4() {
    let text = stdout(&["programme", &path("sim1-theta2-plus45.toml")]);
    assert!(text.contains("robot 1 (0 ≤ t ≤ 50)"), "{text}");
    assert!(text.contains("robot 2 (11 ≤ t ≤ 61)"), "{text}");
    assert!(
        text.contains("θ1(t) = 0.00168(t-11)³ - 0.126(t-11)² + 30"),
        "{text}"
    );
    assert!(text.contains("θ1(t) = 0.00168t³ - 0.126t² + 135"), "{text}");
    let v = json_of(&["programme", &path("sim1-theta2-plus45.toml"), "--json"]);
    assert_eq!(v["delay"], 11);
    assert_eq!(v["robots"][1]["from"], 11);
    assert_eq!(v["robots"][1]["to"], 61);
    assert_eq!(v["robots"][0]["from"], 0);
    assert_eq!(v["robots"][0]["to"], 50);
    // An explicit delay overrides the search.
    let text = stdout(&[
        "programme",
        &path("sim1-theta2-plus45.toml"),
        "--delay",
        "5",
    ]);
    assert!(text.contains("robot 2 (5 ≤ t ≤ 55)"), "{text}");
    assert!(text.contains("(t-5)³"), "{text}");
}

#[test]
fn invalid_scenarios_exit_2_from_every_command() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/invalid/negative-margin.toml");
    let file = file.to_str().unwrap();
    for command in ["plan", "distances", "sweep", "check", "programme"] {
        let line = fails_with_2(&[command, file]);
        assert!(line.contains("'margin_mm' = -5"), "{command}: {line}");
    }
}

#[test]
fn sweep_over_base_distance_and_margin_agrees_with_the_one_dimensional_sweep() {
    let sim1 = path("sim1.toml");
    let grid = stdout(&[
        "sweep",
        &sim1,
        "--from",
        "1000",
        "--to",
        "2200",
        "--step",
        "100",
        "--margin-from",
        "50",
        "--margin-to",
        "150",
        "--margin-step",
        "50",
    ]);
    let mut lines = grid.lines();
    assert_eq!(lines.next(), Some("base_distance_mm,margin_mm,delay"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 13 * 3);
    let at_100: Vec<&str> = rows
        .iter()
        .filter(|r| r[1] == "100")
        .map(|r| r[2])
        .collect();
    assert_eq!(
        at_100,
        ["", "", "", "8", "5", "2", "0", "0", "0", "0", "0", "0", "0"],
        "PAPER.md's literal sweep"
    );
    // A larger margin never needs a smaller delay.
    for d in 0..13 {
        let delay = |m: &str| {
            rows.iter()
                .filter(|r| r[1] == m)
                .nth(d)
                .map(|r| r[2].parse::<i64>().unwrap_or(i64::MAX))
        };
        assert!(delay("50") <= delay("100") && delay("100") <= delay("150"));
    }
    let msg = fails_with_2(&[
        "sweep",
        &sim1,
        "--margin-from",
        "50",
        "--margin-to",
        "10",
        "--margin-step",
        "10",
    ]);
    assert!(msg.contains("margin"), "{msg}");
}

#[test]
fn plan_reports_the_smallest_delay_certified_between_samples() {
    use workcell::collision::Tracks;
    use workcell::plan::certify::certify;
    for name in [
        "sim1.toml",
        "sim1-theta2-plus45.toml",
        "table1-bases-1700.toml",
    ] {
        let v = json_of(&["plan", &path(name), "--json"]);
        let exact = v["exact"]["delay"].as_u64().unwrap() as usize;
        let certified = v["certified_delay"].as_u64().unwrap() as usize;
        assert!(certified >= exact, "{name}");
        assert_eq!(v["certified_clear"], json!(certified == exact), "{name}");
        // Independently: the certified delay certifies, and no free delay below it does.
        let s = workcell::input::scenario::Scenario::load(&config(name)).unwrap();
        let tracks = Tracks::new(&s);
        let at = |d: usize| {
            let mut delays = vec![0; s.robots.len()];
            delays[s.delayed_robot.fixed().unwrap()] = d;
            certify(&s, &tracks, &delays)
        };
        assert!(at(certified).certified_clear, "{name}");
        for d in exact..certified {
            assert!(!at(d).certified_clear, "{name}: {d} is certified too");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// exit status and the JSON schema
// ---------------------------------------------------------------------------------------------

#[test]
fn plan_and_check_exit_with_their_verdict() {
    // 3: collides, and a delay fixes it.
    for cmd in ["plan", "check"] {
        let out = run(&[cmd, &path("table1-bases-1700.toml")]);
        assert_eq!(out.status.code(), Some(3), "{cmd}");
        // --exit-zero opts out.
        let out = run(&[cmd, &path("table1-bases-1700.toml"), "--exit-zero"]);
        assert_eq!(out.status.code(), Some(0), "{cmd} --exit-zero");
    }
    // 4: nothing works.
    let out = run(&["plan", &path("sim1.toml"), "--delayed-robot", "1"]);
    assert_eq!(out.status.code(), Some(4));
    // 0: moved apart, nothing collides.
    let dir = std::env::temp_dir().join(format!("workcell-exit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let far = dir.join("far.toml");
    let text = std::fs::read_to_string(config("sim1.toml"))
        .unwrap()
        .replace(
            "base_mm = [0.0, 750.0, 0.0]",
            "base_mm = [0.0, 2750.0, 0.0]",
        );
    std::fs::write(&far, text).unwrap();
    let far = far.to_str().unwrap();
    for cmd in ["plan", "check"] {
        let out = run(&[cmd, far, "--json"]);
        assert_eq!(out.status.code(), Some(0), "{cmd}");
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["verdict"], "collision_free", "{cmd}");
    }
    // Clear at samples is not enough with --certified when the bound says otherwise; here the
    // arms are so far apart that it is certified too.
    assert_eq!(run(&["plan", far, "--certified"]).status.code(), Some(0));
    // Bad input stays 2.
    assert_eq!(run(&["plan", "no-such-file.toml"]).status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn certified_verdict_needs_the_bound_between_samples() {
    // Table 1 with bases 1700 mm apart: the minimal delay 17 is clear at samples only, the
    // smallest certified one is 19; both fix it, so both verdicts are 3, but the certified
    // one counts only certified plans.
    let v = json_of(&[
        "plan",
        &path("table1-bases-1700.toml"),
        "--json",
        "--certified",
    ]);
    assert_eq!(v["verdict"], "delay_fixes");
    assert_eq!(v["certified_delay"], 19);
    assert_eq!(v["certified_clear"], false);
}

#[test]
fn the_committed_json_schema_is_the_one_the_types_make() {
    let schema = stdout(&["plan", "--print-schema"]);
    let committed = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/schema/plan.schema.json"),
    )
    .unwrap();
    assert_eq!(
        schema, committed,
        "regenerate: workcell plan --print-schema > configs/schema/plan.schema.json"
    );
    // And a real document has every key the schema requires at the top.
    let doc = json_of(&["plan", &path("sim1.toml"), "--json"]);
    let schema: Value = serde_json::from_str(&schema).unwrap();
    for key in schema["required"].as_array().unwrap() {
        let key = key.as_str().unwrap();
        assert!(doc.get(key).is_some(), "missing {key}");
    }
    assert_eq!(doc["schema"], "workcell.plan/1");
}

#[test]
fn printed_distances_agree_with_collided() {
    // Every pair of every sample: distance < threshold exactly when collided, and clearance is
    // distance − threshold as printed; never -0.
    for name in ["sim1.toml", "table1-bases-1700.toml", "table2.toml"] {
        let v = json_of(&["distances", &path(name), "--json"]);
        for sample in v["samples"].as_array().unwrap() {
            for p in sample["pairs"].as_array().unwrap() {
                let d = p["distance_mm"].as_f64().unwrap();
                let t = p["threshold_mm"].as_f64().unwrap();
                let c = p["clearance_mm"].as_f64().unwrap();
                assert_eq!(d < t, p["collided"].as_bool().unwrap(), "{name}: {p}");
                assert!(((d - t) - c).abs() < 2e-6, "{name}: {p}");
                for x in [d, t, c] {
                    assert!(!(x == 0.0 && x.is_sign_negative()), "{name}: -0 in {p}");
                }
            }
        }
    }
}

#[test]
fn programme_says_whether_it_is_collision_free() {
    let file = path("sim1-theta2-plus45.toml");
    let good = json_of(&["programme", &file, "--json"]);
    assert_eq!(good["delay"], 11);
    assert_eq!(good["collision_free"], true);
    let text = stdout(&["programme", &file]);
    assert!(text.starts_with("modified programme for"), "{text}");
    assert!(
        text.lines().next().unwrap().ends_with(": collision-free"),
        "{text}"
    );
    let bad = json_of(&["programme", &file, "--delay", "3", "--json"]);
    assert_eq!(bad["collision_free"], false);
    let text = stdout(&["programme", &file, "--delay", "3"]);
    assert!(
        text.lines().next().unwrap().ends_with(": STILL COLLIDES"),
        "{text}"
    );
    // With no delay working, the unchanged programme says so too.
    let none = json_of(&[
        "programme",
        &path("sim1.toml"),
        "--delayed-robot",
        "1",
        "--json",
    ]);
    assert_eq!(none["collision_free"], false);
}

#[test]
fn a_delay_near_the_top_of_the_integers_is_refused_not_wrapped() {
    let file = path("sim1.toml");
    for cmd in ["distances", "render", "programme"] {
        let line = fails_with_2(&[cmd, &file, "--delay", "18446744073709551615"]);
        assert!(
            line.contains("--delay '18446744073709551615'"),
            "{cmd}: {line}"
        );
    }
    let line = fails_with_2(&["plan", &file, "--max-delay", "18446744073709551615"]);
    assert!(line.contains("--max-delay"), "{line}");
    fails_with_2(&["plan", &file, "--max-delay", "1000000000"]);
}

#[test]
fn every_command_refuses_a_delay_beyond_its_limit_in_the_same_words() {
    // One definition of the range (0 to 10,000,000 samples): `export` used to write a robot
    // that never moves for 2^64 − 1 and abort allocating 34 GB for 2^32.
    let file = path("sim1.toml");
    let dir = std::env::temp_dir().join(format!("workcell-delay-{}", std::process::id()));
    let csv = dir.to_str().unwrap().to_string();
    for delay in ["18446744073709551615", "4294967296", "10000001", "-1"] {
        let said = format!(
            "error: --delay '{delay}': must be a whole number of samples from 0 to 10000000\n"
        );
        // `--delay=D`, so that clap reads `-1` as the flag's value too.
        let flag = format!("--delay={delay}");
        for args in [
            vec![
                "export",
                file.as_str(),
                flag.as_str(),
                "--csv",
                csv.as_str(),
            ],
            vec!["distances", file.as_str(), flag.as_str()],
            vec!["render", file.as_str(), flag.as_str()],
            vec!["programme", file.as_str(), flag.as_str()],
        ] {
            assert_eq!(fails_with_2(&args), said, "{args:?}");
        }
        let line = fails_with_2(&["plan", &file, &format!("--max-delay={delay}")]);
        assert_eq!(
            line,
            said.replace("--delay", "--max-delay"),
            "plan --max-delay {delay}"
        );
    }
    assert!(!dir.exists(), "a refused export writes nothing");
}

#[test]
fn distances_beyond_max_delay_say_so_and_stream_every_sample() {
    let out = run(&["distances", &path("sim1.toml"), "--delay", "400", "--csv"]);
    assert!(out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("beyond the scenario's max_delay 150"),
        "{stderr}"
    );
    let text = String::from_utf8(out.stdout).unwrap();
    // Horizon 450: 451 samples of 4 pairs, and the header.
    assert_eq!(text.lines().count(), 1 + 451 * 4);
    let v = json_of(&["distances", &path("sim1.toml"), "--delay", "2", "--json"]);
    assert_eq!(v["samples"].as_array().unwrap().len(), 53);
    assert_eq!(v["delayed_robot"]["index"], 2);
}

#[test]
fn a_sweep_of_too_many_plans_is_refused_up_front() {
    let line = fails_with_2(&[
        "sweep",
        &path("sim1.toml"),
        "--from",
        "0",
        "--to",
        "10000",
        "--step",
        "1",
        "--margin-from",
        "0",
        "--margin-to",
        "100",
        "--margin-step",
        "1",
    ]);
    assert!(line.contains("plans: at most 10000"), "{line}");
}

#[test]
fn a_scenario_too_irregular_to_check_is_refused_with_exit_2_by_every_command() {
    // Both arms spin θ1 by about 83 turns a sample: the collision map's bounds decide almost
    // nothing, and 16,001² cells exceed the budget of cells decided one by one.
    let dir = std::env::temp_dir().join(format!("workcell-irregular-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("spinning.toml");
    let text = |samples: usize| {
        format!(
            "name = \"spinning arms\"\nsamples = {samples}\nmargin_mm = 100.0\ndelayed_robot = 2\nmax_delay = 100\n\n\
             [[robot]]\nname = \"robot 1\"\nmodel = \"puma560\"\nbase_mm = [0.0, -600.0, 0.0]\n\n\
             [robot.motion]\nkind = \"polynomial\"\ncoefficients = [[0.0, 30000.0, 0.0, 0.0], [-45.0, 17.0, 0.0, 0.0], \
             [90.0, 29.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]\n\n\
             [[robot]]\nname = \"robot 2\"\nmodel = \"puma560\"\nbase_mm = [0.0, 600.0, 0.0]\n\n\
             [robot.motion]\nkind = \"polynomial\"\ncoefficients = [[0.0, 29999.0, 0.0, 0.0], [-45.0, 13.0, 0.0, 0.0], \
             [90.0, 31.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]\n"
        )
    };
    std::fs::write(&file, text(16_000)).unwrap();
    let f = file.to_str().unwrap();
    for args in [vec!["plan", f], vec!["render", f], vec!["map", f, "--pgm"]] {
        let line = fails_with_2(&args);
        assert!(line.contains("sample pairs one by one"), "{args:?}: {line}");
    }
    // The same spin over 5,000 samples is within the budget, and planned.
    std::fs::write(&file, text(5_000)).unwrap();
    let v = json_of(&["plan", f, "--json"]);
    assert_eq!(v["verdict"], "delay_fixes");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn with_a_sampling_period_plan_and_check_give_seconds_next_to_samples() {
    // period_s = 0.02: 25 samples are 0.5 s, 75 are 1.5 s, sample 19 is at 0.38 s.
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/pick-and-place-hold.toml");
    let plan = Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(["plan", file.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&plan.stdout);
    for want in [
        "T = 25 samples (0.5 s)",
        "max delay 75 (1.5 s)",
        "at sample 19 (0.38 s)",
        "up to 75 (1.5 s) works",
        "at right's sample 10 (0.2 s)",
        "left holds 7 samples (0.14 s) at via point 1 (its sample 10 (0.2 s))",
    ] {
        assert!(text.contains(want), "missing {want:?} in\n{text}");
    }
    let check = Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(["check", file.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&check.stdout);
    assert!(text.contains("T = 25 samples (0.5 s)"), "{text}");
    assert!(text.contains("makespan 27 samples (0.54 s)"), "{text}");
}

// ---------------------------------------------------------------------------------------------
// help texts, a mistyped command, export's modes, the samples warning
// ---------------------------------------------------------------------------------------------

fn help_of(args: &[&str]) -> String {
    let out = run(args);
    assert!(out.status.success(), "{args:?}");
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn plan_and_check_help_list_every_exit_status_the_readme_does() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    // The README's table: 0, 3, 4, 5 for plan and check, 2 bad input, 1 output.
    for status in ["| 0 |", "| 3 |", "| 4 |", "| 5 |", "| 2 |", "| 1 |"] {
        assert!(readme.contains(status), "README lacks {status}");
    }
    let plan = help_of(&["plan", "--help"])
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    for want in [
        "0 collision-free as programmed",
        "3 it collides and a delay (or schedule) fixes it",
        "4 it collides and nothing up to max_delay works",
        "5 it collides, no start delay works, but holds at via points past the start do",
        "2 bad input",
        "1 the output failed",
    ] {
        assert!(plan.contains(want), "plan --help lacks {want:?}: {plan}");
    }
    let check = help_of(&["check", "--help"])
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    for want in [
        "0 collision-free",
        "3 a delay (or schedule) fixes it",
        "4 nothing works",
        "5 only holds at via points past the start fix it",
        "2 bad input",
    ] {
        assert!(check.contains(want), "check --help lacks {want:?}: {check}");
    }
}

#[test]
fn export_help_and_errors_name_every_mode() {
    let help = help_of(&["export", "--help"])
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        help.contains("three or more: the prioritized schedule with holds"),
        "{help}"
    );
    assert!(
        !help.contains("holds at via points (two robots)."),
        "{help}"
    );
    let dir = std::env::temp_dir().join(format!("workcell-export-mode-{}", std::process::id()));
    let out = run(&["export", &path("sim1.toml"), "--csv", dir.to_str().unwrap()]);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--delay") && stderr.contains("--holds"),
        "both modes named: {stderr}"
    );
    assert!(!dir.exists(), "nothing written");
    // Both at once is refused too.
    let out = run(&[
        "export",
        &path("sim1.toml"),
        "--delay",
        "2",
        "--holds",
        "--csv",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_mistyped_command_gets_a_did_you_mean() {
    let file = path("sim1.toml");
    for (args, meant) in [
        (vec!["exprot", file.as_str()], "export"),
        (vec!["exprot"], "export"),
        (vec!["plna", file.as_str(), "--json"], "plan"),
        (vec!["--color", "never", "chekc", file.as_str()], "check"),
    ] {
        let stderr = fails_with_2(&args);
        assert!(
            stderr.contains(&format!("no such command or file; did you mean '{meant}'?")),
            "{args:?}: {stderr}"
        );
        assert!(!stderr.contains("cannot be used with"), "{stderr}");
    }
    // Far from every command: no guess, the list of commands.
    let stderr = fails_with_2(&["frobnicate", &file]);
    assert!(!stderr.contains("did you mean"), "{stderr}");
    assert!(stderr.contains("the commands are run, new,"), "{stderr}");
    // A real command with a bad flag keeps clap's own message.
    let out = run(&["plan", "--bogus"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(stderr.contains("--bogus"), "{stderr}");
    assert!(!stderr.contains("no such command"), "{stderr}");
}

#[test]
fn check_and_plan_warn_when_samples_no_longer_matches_the_programmes() {
    let dir = std::env::temp_dir().join(format!("workcell-samples-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("stale-samples.toml");
    // The config's programmes last 40 ("left") and 20 ("right") samples; samples says 30.
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/holds-beat-delay.toml"),
    )
    .unwrap()
    .replace("margin_mm = 50.0", "margin_mm = 50.0\nsamples = 30");
    std::fs::write(&file, text).unwrap();
    let file = file.to_str().unwrap();
    let want = "samples = 30, but the programmes last 'left' 40, 'right' 20 samples";
    let out = run(&["check", file]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        stdout
            .lines()
            .any(|l| l.starts_with("warning: ") && l.contains(want)),
        "{stdout}"
    );
    assert!(
        stdout.contains("remove samples (T is then the longest motion, 40) or set samples = 40"),
        "{stdout}"
    );
    let v: Value = serde_json::from_slice(&run(&["check", file, "--json"]).stdout).unwrap();
    let warnings = v["warnings"].as_array().unwrap();
    assert!(
        warnings.iter().any(|w| w.as_str().unwrap().contains(want)),
        "{v}"
    );
    let v: Value = serde_json::from_slice(&run(&["plan", file, "--json"]).stdout).unwrap();
    assert!(
        v["load_warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains(want)),
        "{v}"
    );
    // Without samples (T the longest motion) there is nothing to warn about.
    let v: Value = serde_json::from_slice(
        &run(&[
            "check",
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("configs/holds-beat-delay.toml")
                .to_str()
                .unwrap(),
            "--json",
        ])
        .stdout,
    )
    .unwrap();
    assert_eq!(v["warnings"], json!([]), "{v}");
    let _ = std::fs::remove_dir_all(&dir);
}
