//! The terminal app and the `plan` command give the same answers, because both read the same
//! `Analysis`: on every shipped scenario, with and without substeps.
//!
//! The command runs as its own process (the binary), the app in this one; each search key's
//! result, the applied delays, the certification shown and the schedule are compared with the
//! command's JSON.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;
use workcell::input::scenario::Scenario;
use workcell::plan::search::SearchKind;
use workcell::tui::{Action, App};

/// Every scenario under `configs/`, sorted.
fn shipped() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
    let mut out = Vec::new();
    let mut dirs = vec![root];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                // Model files are not scenarios.
                if !p.ends_with("robots") {
                    dirs.push(p);
                }
            } else if p.extension().is_some_and(|x| x == "toml") {
                out.push(p);
            }
        }
    }
    out.sort();
    assert!(out.len() >= 9, "{out:?}");
    out
}

/// `path`'s text with `substeps = n` added (into a temporary file beside the others, so that
/// relative paths still resolve).
fn with_substeps(path: &Path, n: usize, dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(path).unwrap();
    let text = text.replacen("\n[[robot]]", &format!("\nsubsteps = {n}\n\n[[robot]]"), 1);
    // A ROS 2 motion's `file` is relative to the scenario: the copy names it absolutely.
    let folder = path.parent().unwrap().display().to_string();
    let text = text.replace("\nfile = \"", &format!("\nfile = \"{folder}/"));
    let out = dir.join(path.file_name().unwrap());
    std::fs::write(&out, text).unwrap();
    out
}

fn plan_json(path: &Path) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(["plan", path.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success() || matches!(out.status.code(), Some(3..=5)),
        "{}: {}",
        path.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn opt(v: &Value) -> Option<usize> {
    v.as_u64().map(|x| usize::try_from(x).unwrap())
}

fn compare(path: &Path) {
    let name = path.display().to_string();
    let cli = plan_json(path);
    let mut app = App::new(Scenario::load(path).unwrap());
    let analysis = app.analysis().unwrap();
    assert_eq!(
        opt(&cli["delayed_robot"]["index"]),
        Some(app.delayed_robot() + 1),
        "{name}"
    );
    let rows = app.scenario().robots.len();
    let schedule = analysis.schedule_delays();
    // Every search key shows the command's result for that search.
    for (kind, key) in [
        (SearchKind::Blind, "blind"),
        (SearchKind::Heuristic, "heuristic"),
        (SearchKind::Exact, "exact"),
    ] {
        app.update(Action::RunSearch(kind));
        let found = app.found().unwrap();
        assert_eq!(found.delay, opt(&cli[key]["delay"]), "{name}: {key}");
        if kind != SearchKind::Exact {
            assert_eq!(
                Some(found.checks),
                opt(&cli[key]["checks"]),
                "{name}: {key} checks"
            );
        }
        // Applying it gives the command's delays, and the certification the command reports.
        app.update(Action::ToggleDelay);
        if app.delay_applied() {
            let delays = app.delays();
            match &schedule {
                Some(s) => {
                    assert!(rows >= 3);
                    assert_eq!(&delays, s, "{name}: the schedule is applied");
                    let want: Vec<Option<usize>> = cli["schedule"]["best"]["delays"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|d| opt(&d["delay"]))
                        .collect();
                    let got: Vec<Option<usize>> =
                        delays.as_slice().iter().map(|&d| Some(d)).collect();
                    assert_eq!(got, want, "{name}");
                }
                None => {
                    assert_eq!(
                        delays.of(app.delayed_robot()),
                        found.delay.unwrap(),
                        "{name}: {key}"
                    );
                    if kind == SearchKind::Exact {
                        let c = app.certification().unwrap();
                        let want = &cli["certification"]["at_minimal_delay"];
                        assert_eq!(
                            Value::Bool(c.certified_clear),
                            want["certified_clear"],
                            "{name}"
                        );
                        assert_eq!(
                            Value::Bool(c.clear_at_samples),
                            want["clear_at_samples"],
                            "{name}"
                        );
                    }
                }
            }
            app.update(Action::ToggleDelay);
        }
    }
    // As programmed.
    let c = app.certification().unwrap();
    assert_eq!(
        Value::Bool(c.certified_clear),
        cli["certification"]["at_zero_delay"]["certified_clear"],
        "{name}"
    );
    assert_eq!(
        Value::Bool(analysis_free(&app)),
        cli["collision_free_at_zero_delay"],
        "{name}"
    );
    assert_eq!(
        app.analysis().unwrap().certified_delay,
        opt(&cli["certified_delay"]),
        "{name}"
    );
}

fn analysis_free(app: &App) -> bool {
    app.analysis().unwrap().as_programmed.collision_free
}

#[test]
fn the_app_and_plan_agree_on_every_shipped_scenario() {
    for path in shipped() {
        compare(&path);
    }
}

#[test]
fn the_app_and_plan_agree_with_substeps_too() {
    let dir = std::env::temp_dir().join(format!("workcell-same-answers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut compared = 0;
    for path in shipped() {
        // The temporary copy sits elsewhere; scenarios naming model files relative to
        // themselves would not load from there, and the shipped ones name built-in models.
        let fine = with_substeps(&path, 3, &dir);
        let s = Scenario::load(&fine).unwrap();
        assert_eq!(s.substeps, 3, "{}", fine.display());
        compare(&fine);
        compared += 1;
    }
    assert!(compared >= 9);
    let _ = std::fs::remove_dir_all(&dir);
}
