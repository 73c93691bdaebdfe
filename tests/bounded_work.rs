//! Whatever `check` accepts, every command finishes on it within a time and memory budget and
//! never calls a non-finite clearance free; or `check` and every command refuse it with exit 2.
//!
//! Random scenarios are drawn at and near every limit the file format allows (bases at the
//! edge of the cell, huge margins, polynomials whose angles reach the motion bound, spinning
//! joints, substeps), written to files, and run through the binary under `prlimit --as` (a
//! 3 GiB address-space limit) and a wall-clock timeout.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use proptest::prelude::*;

/// Address space each command may use, bytes.
const MEMORY_LIMIT: u64 = 3 << 30;
/// Wall-clock time each command may take (a debug-profile binary on a shared 2-core machine).
const TIME_LIMIT: Duration = Duration::from_secs(90);

/// One run: exit code and output, or a panic when it exceeds the limits.
fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let bin = env!("CARGO_BIN_EXE_workcell");
    let limited = Path::new("/usr/bin/prlimit").exists();
    let mut cmd = if limited {
        let mut c = Command::new("/usr/bin/prlimit");
        c.arg(format!("--as={MEMORY_LIMIT}")).arg(bin);
        c
    } else {
        Command::new(bin)
    };
    let child = cmd
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    // The output is read as it comes (a full pipe would stall the child), on its own thread.
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    let started = Instant::now();
    let Ok(out) = rx.recv_timeout(TIME_LIMIT) else {
        let _ = Command::new("kill").arg("-9").arg(pid.to_string()).status();
        panic!("workcell {args:?} ran over {TIME_LIMIT:?}");
    };
    let out = out.unwrap();
    assert!(started.elapsed() <= TIME_LIMIT);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A scenario near the limits.
#[derive(Debug, Clone)]
struct Extreme {
    samples: usize,
    substeps: usize,
    margin_mm: f64,
    base_y_mm: f64,
    spin_deg_per_sample: f64,
    runaway: bool,
}

fn extreme() -> impl Strategy<Value = Extreme> {
    (
        prop_oneof![Just(1_usize), 2..60_usize, 200..3_000_usize],
        prop_oneof![Just(0_usize), 1..4_usize, Just(100_usize)],
        prop_oneof![Just(0.0), 0.0..500.0, Just(100_000.0)],
        prop_oneof![Just(100_000.0), 300.0..3_000.0, Just(1e-9)],
        prop_oneof![Just(0.0), 1.0..20.0, Just(30_000.0)],
        any::<bool>(),
    )
        .prop_map(
            |(samples, substeps, margin_mm, base_y_mm, spin, runaway)| Extreme {
                // Substeps at 100 only with short motions: the fine tracks are (n + 1)·T long.
                samples: if substeps == 100 {
                    samples.min(50)
                } else {
                    samples
                },
                substeps,
                margin_mm,
                base_y_mm,
                spin_deg_per_sample: spin,
                runaway,
            },
        )
}

fn scenario_text(e: &Extreme) -> String {
    let t = e.samples as f64;
    // A runaway cubic reaches the motion-angle bound (1e9 degrees) at t = T, no further.
    let c3 = if e.runaway { 9.9e8 / (t * t * t) } else { 0.0 };
    let poly = |spin: f64| {
        format!(
            "[[0.0, {spin:?}, 0.0, {c3:?}], [-45.0, 0.0, 0.0, 0.0], [90.0, 0.0, 0.0, 0.0], \
             [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]"
        )
    };
    format!(
        "name = \"extreme\"\nsamples = {}\nmargin_mm = {:?}\nsubsteps = {}\n\n\
         [[robot]]\nname = \"robot 1\"\nmodel = \"puma560\"\nbase_mm = [0.0, {:?}, 0.0]\n\n\
         [robot.motion]\nkind = \"polynomial\"\ncoefficients = {}\n\n\
         [[robot]]\nname = \"robot 2\"\nmodel = \"puma560\"\nbase_mm = [0.0, {:?}, 0.0]\n\n\
         [robot.motion]\nkind = \"cubic\"\nfrom_deg = [30.0, -45.0, 135.0, 30.0, 0.0, 30.0]\n\
         to_deg = [-75.0, 0.0, 45.0, 0.0, 0.0, 0.0]\n",
        e.samples,
        e.margin_mm,
        e.substeps,
        -e.base_y_mm,
        poly(e.spin_deg_per_sample),
        e.base_y_mm,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn whatever_check_accepts_every_command_finishes_within_the_limits(e in extreme()) {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bounded-work");
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join(format!("extreme-{}.toml", std::process::id()));
        std::fs::write(&file, scenario_text(&e)).unwrap();
        let f = file.to_str().unwrap();
        let (check, _, check_err) = run(&["check", f]);
        prop_assert!(matches!(check, Some(0 | 2 | 3 | 4)), "check: {check:?} {check_err}");
        if check == Some(2) {
            // Refused up front: every command refuses it the same way.
            let (plan, _, _) = run(&["plan", f]);
            prop_assert_eq!(plan, Some(2));
            return Ok(());
        }
        let (plan, json, err) = run(&["plan", f, "--json"]);
        prop_assert_eq!(plan, check, "{}", err);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        prop_assert!(!json.contains("NaN"));
        // A clearance that is not a number is never "free".
        let min = v["min_clearance_at_zero_delay_mm"].as_f64();
        if v["collision_free_at_zero_delay"] == true {
            prop_assert!(min.is_none_or(|m| m >= 0.0), "{min:?}");
            prop_assert!(!v["min_clearance_at_zero_delay_mm"].is_null() || v["worst_at_zero_delay"].is_null());
        }
        let (render, _, err) = run(&["render", f, "--size", "100x30"]);
        prop_assert_eq!(render, Some(0), "{}", err);
        let (map, pgm, err) = run(&["map", f, "--pgm"]);
        prop_assert_eq!(map, Some(0), "{}", err);
        prop_assert!(pgm.starts_with("P5"));
        let _ = std::fs::remove_file(&file);
    }
}

/// A scratch file for one test.
fn scratch(name: &str, text: &str) -> std::path::PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bounded-work");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(format!("{}-{name}", std::process::id()));
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn xml_nested_20000_deep_is_refused_before_parsing() {
    // It used to overflow the parser's stack and abort.
    let urdf = format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"deep\">\n{}{}</robot>\n",
        "<link name=\"a\">".repeat(20_000),
        "</link>".repeat(20_000)
    );
    let file = scratch("deep.urdf", &urdf);
    let (code, out, err) = run(&["model", file.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(out.is_empty());
    assert_eq!(err.lines().count(), 1, "{err}");
    // The 256th <link> opens depth 257: line 3, column 1 + 255 tags of 15 characters.
    assert!(
        err.contains(&format!("deep.urdf:3:{}:", 1 + 255 * 15))
            && err.contains("nest more than 256 deep"),
        "{err}"
    );
}

#[test]
fn substeps_that_would_not_fit_in_memory_are_refused_naming_the_knob() {
    // 100,000 samples with 100 substeps: two arms' volumes at 101 instants a period, about
    // 20 million sets (~50 GB), refused before any is made.
    let text = "name = \"fine\"\nsamples = 100000\nsubsteps = 100\nmargin_mm = 10.0\n\n\
         [[robot]]\nname = \"a\"\nmodel = \"puma560\"\nbase_mm = [0.0, 0.0, 0.0]\n\
         [robot.motion]\nkind = \"cubic\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\nto_deg = [90, 0, 0, 0, 0, 0]\n\n\
         [[robot]]\nname = \"b\"\nmodel = \"puma560\"\nbase_mm = [3000.0, 0.0, 0.0]\n\
         [robot.motion]\nkind = \"cubic\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\nto_deg = [90, 0, 0, 0, 0, 0]\n";
    let file = scratch("fine.toml", text);
    let started = Instant::now();
    let (code, _, err) = run(&["check", file.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "{:?}",
        started.elapsed()
    );
    // Samples: 2 × 100,001; fine instants: 2 × (100,000 × 101 + 1). The most that fits:
    // (4,000,004 − 200,002 − 2) / 200,000 = 19 parts a period, 18 substeps.
    assert!(
        err.contains("fine.toml:3:")
            && err.contains("'substeps' = 100")
            && err.contains("would be 20400004 sets, more than the 4000004")
            && err.contains("lower substeps to at most 18"),
        "{err}"
    );
    let fits = scratch(
        "fits.toml",
        &text.replace("substeps = 100", "substeps = 18"),
    );
    let m = workcell::input::scenario::Scenario::load(&fits).map(|_| ());
    assert!(m.is_ok(), "{m:?}");
    let over = scratch(
        "over.toml",
        &text.replace("substeps = 100", "substeps = 19"),
    );
    assert!(workcell::input::scenario::Scenario::load(&over).is_err());
}

#[test]
fn a_timed_log_of_100000_rows_loads_in_linear_time() {
    // The error-location helper used to run for every row, counting the lines before it: a
    // quadratic load (more than 20 s at 100,000 rows). Lines are now counted only for a
    // message.
    use std::fmt::Write as _;
    let names: Vec<String> = (1..=6).map(|j| format!("joint{j}")).collect();
    let mut text = String::from("t,joint1,joint2,joint3,joint4,joint5,joint6\n");
    for k in 0..100_000 {
        let _ = writeln!(text, "{},{}.5,0,90,0,0,0", k as f64 * 0.01, k % 360);
    }
    let started = Instant::now();
    let log = workcell::input::scenario::timed_log::parse_timed_log(
        Path::new("log.csv"),
        &text,
        &names,
        "t",
        0.01,
    )
    .unwrap();
    let took = started.elapsed();
    assert_eq!(log.rows.len(), 100_000);
    assert_eq!(log.rows[99_999].as_slice()[0], 279.5); // 99,999 mod 360 = 279
    assert!(took < Duration::from_secs(10), "{took:?}");
    // A bad value at the end still names its line.
    text.push_str("1000,x,0,0,0,0,0\n");
    let m = workcell::input::scenario::timed_log::parse_timed_log(
        Path::new("log.csv"),
        &text,
        &names,
        "t",
        0.01,
    )
    .unwrap_err()
    .to_string();
    assert!(m.starts_with("log.csv:100002:6:"), "{m}");
}
