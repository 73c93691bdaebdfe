//! Editing a scenario through `App::update`, and saving it without ever losing the user's work.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

use workcell::edit::{Editor, FieldId};
use workcell::input::scenario::Scenario;
use workcell::tui::state::{Mode, Question, Typing};
use workcell::tui::view::text_render::{buffer_to_text, render_frame};
use workcell::tui::{Action, App};

/// A fresh folder under the target directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("editing-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
    fn copy_in(&self, from: &str) -> PathBuf {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join(from);
        let dst = self.0.join(src.file_name().unwrap());
        std::fs::copy(&src, &dst).unwrap();
        dst
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::process::Command::new("chattr")
            .arg("-i")
            .arg(&self.0)
            .output();
        let _ = set_mode(&self.0, 0o755);
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[cfg(unix)]
fn set_mode(p: &Path, mode: u32) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode))
}

fn app_on(path: &Path) -> App {
    App::with_editor(Editor::open(path).unwrap())
}

fn select(app: &mut App, id: FieldId) {
    let fields = app.editor().as_ref().unwrap().fields();
    app.update(workcell::tui::Action::SelectField(
        fields
            .iter()
            .position(|f| f.id == id)
            .unwrap_or_else(|| panic!("no field {id:?}")),
    ));
}

/// Types `text` into the selected field and presses Enter.
fn type_value(app: &mut App, text: &str) {
    app.update(Action::StartTyping);
    for _ in 0..64 {
        app.update(Action::Backspace);
    }
    for c in text.chars() {
        app.update(Action::TypeChar(c));
    }
    app.update(Action::Confirm);
}

fn text_of(app: &App) -> String {
    app.editor().as_ref().unwrap().text()
}

#[test]
fn round_trip_edit_save_reload_equals_the_edited_scenario() {
    let dir = TempDir::new("round-trip");
    let path = dir.copy_in("configs/paper/table1.toml");
    let mut app = app_on(&path);
    app.update(Action::EnterEdit);
    select(&mut app, FieldId::Margin);
    app.update(Action::Step {
        up: true,
        large: false,
    });
    select(&mut app, FieldId::Base(1, 1));
    app.update(Action::Step {
        up: true,
        large: true,
    });
    select(&mut app, FieldId::To(0, 2));
    type_value(&mut app, "100");
    select(&mut app, FieldId::RobotName(1));
    type_value(&mut app, "right arm");
    assert!(app.dirty());
    assert_eq!(app.scenario().margin_mm, 110.0);
    assert_eq!(app.scenario().robots[1].base_mm.y, 850.0);
    app.update(Action::Save);
    assert!(!app.dirty(), "{:?}", app.message());
    let reloaded = Scenario::load(&path).unwrap();
    assert_eq!(&reloaded, app.scenario());
    assert_eq!(reloaded.robots[1].name, "right arm");
    assert_eq!(reloaded.robots[0].motion.end_deg()[2], 100.0);
}

#[test]
fn every_comment_survives_an_edit_and_a_save() {
    let dir = TempDir::new("comments");
    let path = dir.copy_in("tests/editing/commented.toml");
    let original = std::fs::read_to_string(&path).unwrap();
    let mut app = app_on(&path);
    app.update(Action::EnterEdit);
    select(&mut app, FieldId::Samples);
    app.update(Action::Step {
        up: true,
        large: true,
    });
    select(&mut app, FieldId::Base(0, 1));
    app.update(Action::Step {
        up: false,
        large: false,
    });
    select(&mut app, FieldId::From(0, 0));
    type_value(&mut app, "80");
    app.update(Action::Save);
    let saved = std::fs::read_to_string(&path).unwrap();
    for line in original.lines() {
        if let Some(i) = line.find('#') {
            assert!(
                saved.contains(&line[i..]),
                "comment lost: {}\n--- saved ---\n{saved}",
                &line[i..]
            );
        }
    }
    assert!(saved.contains("samples = 30              # T"), "{saved}");
    assert!(
        saved.contains("base_mm = [0.0, -810.0, 0.0]   # where it stands"),
        "{saved}"
    );
    assert!(saved.contains("from_deg = [80.0, -90.0, 90.0"), "{saved}");
    // Untouched lines are byte for byte the same, in the same order.
    let changed: Vec<(&str, &str)> = original
        .lines()
        .zip(saved.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(changed.len(), 3, "{changed:#?}");
}

#[test]
fn refused_input_leaves_the_state_unchanged() {
    let dir = TempDir::new("refused");
    let path = dir.copy_in("configs/paper/table1.toml");
    let mut app = app_on(&path);
    app.update(Action::EnterEdit);
    let before = text_of(&app);
    let cases: &[(FieldId, &str, &str)] = &[
        (FieldId::Margin, "abc", "is not a number"),
        (FieldId::Margin, "NaN", "finite"),
        (FieldId::Margin, "inf", "finite"),
        (FieldId::Margin, "-5", "out of range"),
        (FieldId::Samples, "0", "out of range"),
        (FieldId::Samples, "2.5", "whole number"),
        (FieldId::DelayedRobot, "3", "out of range"),
        (FieldId::RobotModel(0), "no-such-model", "unknown model"),
        (FieldId::RobotModel(0), "missing/arm.toml", "does not exist"),
        (FieldId::RobotName(1), "robot 1", "duplicate robot name"),
        (
            FieldId::MotionKind(0),
            "samples nowhere.csv",
            "does not exist",
        ),
        (
            FieldId::MotionKind(0),
            "spline",
            "'cubic', 'polynomial', 'programme' or 'samples FILE'",
        ),
    ];
    for (id, text, expected) in cases {
        select(&mut app, *id);
        type_value(&mut app, text);
        let message = app.message().unwrap_or_default();
        assert!(
            message.contains(expected),
            "{id:?} = '{text}': message was '{message}'"
        );
        assert!(
            matches!(app.mode(), Mode::Typing { .. }),
            "the typed text stays so it can be corrected"
        );
        app.update(Action::Cancel);
        assert_eq!(
            text_of(&app),
            before,
            "{id:?} = '{text}' changed the document"
        );
        assert!(!app.dirty());
    }
    assert_eq!(app.editor().as_ref().unwrap().history(), (0, 0));
}

#[test]
fn undo_and_redo_restore_the_exact_earlier_states_over_150_steps() {
    let mut app = App::with_editor(Editor::builtin().unwrap());
    app.update(Action::EnterEdit);
    select(&mut app, FieldId::Base(1, 0));
    let mut states = vec![(text_of(&app), app.scenario().clone())];
    for i in 0..150 {
        app.update(Action::Step {
            up: i % 3 != 0,
            large: false,
        });
        states.push((text_of(&app), app.scenario().clone()));
    }
    assert_eq!(app.editor().as_ref().unwrap().history().0, 150);
    for (text, scenario) in states.iter().rev().skip(1) {
        app.update(Action::Undo);
        assert_eq!(&text_of(&app), text);
        assert_eq!(app.scenario(), scenario);
    }
    app.update(Action::Undo);
    assert_eq!(app.message(), Some("nothing to undo"));
    for (text, scenario) in states.iter().skip(1) {
        app.update(Action::Redo);
        assert_eq!(&text_of(&app), text);
        assert_eq!(app.scenario(), scenario);
    }
}

#[test]
fn a_failed_write_keeps_the_original_and_the_edits() {
    let dir = TempDir::new("read-only");
    let path = dir.copy_in("configs/paper/table1.toml");
    let original = std::fs::read(&path).unwrap();
    let mut app = app_on(&path);
    app.update(Action::EnterEdit);
    select(&mut app, FieldId::Margin);
    app.update(Action::Step {
        up: true,
        large: true,
    });
    let edited = text_of(&app);

    // A read-only folder. Root ignores permission bits, so there the folder is also made
    // immutable; where neither holds, the test says so instead of passing silently.
    set_mode(&dir.0, 0o555).unwrap();
    let probe = dir.0.join("probe");
    if std::fs::write(&probe, b"x").is_ok() {
        let _ = std::fs::remove_file(&probe);
        let ok = std::process::Command::new("chattr")
            .arg("+i")
            .arg(&dir.0)
            .status()
            .is_ok_and(|s| s.success());
        if !ok || std::fs::write(&probe, b"x").is_ok() {
            let _ = std::fs::remove_file(&probe);
            eprintln!(
                "a_failed_write_keeps_the_original_and_the_edits: cannot make a read-only folder here"
            );
            return;
        }
    }
    app.update(Action::Save);
    let message = app.message().unwrap_or_default();
    assert!(
        message.contains("could not save") && message.contains("edits are kept"),
        "{message}"
    );
    assert_eq!(
        std::fs::read(&path).unwrap(),
        original,
        "the original is intact"
    );
    assert_eq!(text_of(&app), edited, "the edits are still in memory");
    assert!(app.dirty());
    let leftovers: Vec<_> = std::fs::read_dir(&dir.0)
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.file_name())
        .collect();
    assert_eq!(
        leftovers.len(),
        1,
        "no temporary file is left behind: {leftovers:?}"
    );
}

#[test]
fn writing_onto_a_folder_fails_cleanly() {
    let dir = TempDir::new("onto-folder");
    let target = dir.0.join("a-folder");
    std::fs::create_dir_all(target.join("inside")).unwrap();
    let err = workcell::edit::write_atomically(&target, "x").unwrap_err();
    assert!(err.to_string().contains("could not save"), "{err}");
    assert!(target.join("inside").is_dir());
    assert_eq!(
        std::fs::read_dir(&dir.0).unwrap().count(),
        1,
        "temporary file removed"
    );
}

#[test]
fn a_file_changed_on_disk_is_not_overwritten_without_asking() {
    let dir = TempDir::new("changed");
    let path = dir.copy_in("configs/paper/table1.toml");
    let mut app = app_on(&path);
    app.update(Action::EnterEdit);
    select(&mut app, FieldId::Margin);
    app.update(Action::Step {
        up: true,
        large: false,
    });
    let theirs = std::fs::read_to_string(&path)
        .unwrap()
        .replace("margin_mm = 100.0", "margin_mm = 42.0");
    std::fs::write(&path, &theirs).unwrap();
    app.update(Action::Save);
    assert!(
        matches!(&app.mode(), Mode::Question(Question::Overwrite { .. })),
        "{:?}",
        app.mode()
    );
    app.update(Action::Answer('n'));
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        theirs,
        "kept the other change"
    );
    assert!(app.dirty());
    app.update(Action::Save);
    app.update(Action::Answer('y'));
    assert_eq!(Scenario::load(&path).unwrap().margin_mm, 110.0);
    assert!(!app.dirty());
}

#[test]
fn quitting_with_unsaved_changes_asks_first() {
    let dir = TempDir::new("quit");
    let path = dir.copy_in("configs/paper/table1.toml");
    let mut app = app_on(&path);
    app.update(Action::AdjustMargin(10.0));
    app.update(Action::Quit);
    assert_eq!(*app.mode(), Mode::Question(Question::QuitUnsaved));
    assert!(!app.should_quit());
    app.update(Action::Cancel);
    assert!(!app.should_quit() && app.dirty());
    app.update(Action::Quit);
    app.update(Action::Answer('s'));
    assert!(app.should_quit(), "saved, then quit");
    assert_eq!(Scenario::load(&path).unwrap().margin_mm, 110.0);

    let mut app = app_on(&path);
    app.update(Action::AdjustMargin(10.0));
    app.update(Action::Quit);
    app.update(Action::Answer('d'));
    assert!(app.should_quit());
    assert_eq!(Scenario::load(&path).unwrap().margin_mm, 110.0, "discarded");
}

#[test]
fn the_builtin_scenario_asks_for_a_path_and_refuses_to_overwrite_silently() {
    let dir = TempDir::new("save-as");
    let mut app = App::with_editor(Editor::builtin().unwrap());
    app.update(Action::AdjustMargin(-10.0));
    app.update(Action::Save);
    assert!(matches!(
        app.mode(),
        Mode::Typing {
            purpose: Typing::SavePath,
            ..
        }
    ));
    for _ in 0..64 {
        app.update(Action::Backspace);
    }
    let target = dir.0.join("mine.toml");
    for c in target.display().to_string().chars() {
        app.update(Action::TypeChar(c));
    }
    app.update(Action::Confirm);
    assert!(!app.dirty(), "{:?}", app.message());
    assert_eq!(&Scenario::load(&target).unwrap(), app.scenario());
    // Save as onto an existing other file asks first.
    let other = dir.0.join("other.toml");
    std::fs::write(&other, "keep me").unwrap();
    app.update(Action::SaveAs);
    for _ in 0..256 {
        app.update(Action::Backspace);
    }
    for c in other.display().to_string().chars() {
        app.update(Action::TypeChar(c));
    }
    app.update(Action::Confirm);
    assert!(matches!(
        app.mode(),
        Mode::Question(Question::Overwrite { .. })
    ));
    app.update(Action::Answer('n'));
    assert_eq!(std::fs::read_to_string(&other).unwrap(), "keep me");
}

#[test]
fn robots_are_added_as_copies_and_never_removed_below_two() {
    let mut app = App::with_editor(Editor::builtin().unwrap());
    app.update(Action::EnterEdit);
    select(&mut app, FieldId::Yaw(1));
    app.update(Action::AddRobot);
    assert_eq!(app.scenario().robots.len(), 3, "{:?}", app.message());
    let (a, b) = (&app.scenario().robots[1], &app.scenario().robots[2]);
    assert_eq!(b.name, "robot 3");
    assert_eq!(b.motion, a.motion);
    assert_eq!(b.base_mm.y - a.base_mm.y, 1500.0);
    assert!(app.planned().as_ref().is_some(), "replanned");
    select(&mut app, FieldId::RobotName(2));
    app.update(Action::RemoveRobot);
    assert_eq!(app.scenario().robots.len(), 2);
    app.update(Action::RemoveRobot);
    assert_eq!(app.scenario().robots.len(), 2);
    assert!(app.message().unwrap_or("").contains("at least two robots"));
}

#[test]
fn changing_the_motion_kind_keeps_a_cubic_motion_exactly() {
    let dir = TempDir::new("kind");
    let path = dir.copy_in("configs/paper/table1.toml");
    let mut app = app_on(&path);
    let before = app.scenario().robots[0].motion.clone();
    app.update(Action::EnterEdit);
    select(&mut app, FieldId::MotionKind(0));
    app.update(Action::Step {
        up: true,
        large: false,
    });
    let after = &app.scenario().robots[0].motion;
    assert_eq!(after.kind_name(), "polynomial");
    for s in 0..=50 {
        for j in 0..6 {
            assert!((after.pose_deg(s)[j] - before.pose_deg(s)[j]).abs() < 1e-9);
        }
    }
    // Then a programme of one cubic move over the same 50 samples, the same poses exactly.
    app.update(Action::Step {
        up: true,
        large: false,
    });
    let programme = app.scenario().robots[0].motion.clone();
    assert_eq!(programme.kind_name(), "programme");
    for s in 0..=50 {
        for j in 0..6 {
            assert!((programme.pose_deg(s)[j] - before.pose_deg(s)[j]).abs() < 1e-9);
        }
    }
    // And round to the cubic it was.
    app.update(Action::Step {
        up: true,
        large: false,
    });
    assert_eq!(app.scenario().robots[0].motion, before);
}

mod motion_kinds {
    use super::*;
    use workcell::input::motion::Motion;
    use workcell::input::motion::programme::{Move, Profile};

    /// The paper's rest-to-rest cubic, θ0 + (θf − θ0)(3u² − 2u³), u = s/T.
    fn paper_cubic(from: f64, to: f64, s: usize, t: usize) -> f64 {
        let u = s as f64 / t as f64;
        from + (to - from) * (3.0 * u * u - 2.0 * u * u * u)
    }

    #[test]
    fn a_cubic_typed_into_a_programme_is_one_move_and_goes_back_exactly() {
        let dir = TempDir::new("to-programme");
        let path = dir.copy_in("configs/paper/table1.toml");
        let mut app = app_on(&path);
        let before = app.scenario().robots[0].motion.clone();
        let Motion::Cubic {
            from_deg, to_deg, ..
        } = before.clone()
        else {
            panic!("table 1's robot 1 is a cubic");
        };
        app.update(Action::EnterEdit);
        select(&mut app, FieldId::MotionKind(0));
        type_value(&mut app, "Programme");
        let Motion::Programme(p) = &app.scenario().robots[0].motion else {
            panic!("not a programme: {:?}", app.message());
        };
        assert_eq!(p.from_deg(), from_deg);
        assert_eq!(
            p.moves(),
            &[Move::To {
                to_deg,
                samples: 50,
                profile: Profile::Cubic
            }]
        );
        let motion = &app.scenario().robots[0].motion;
        for s in 0..=50 {
            for j in 0..6 {
                let want = paper_cubic(from_deg[j], to_deg[j], s, 50);
                assert!((motion.pose_deg(s)[j] - want).abs() < 1e-9, "s {s} θ{j}");
            }
        }
        let text = text_of(&app);
        assert!(text.contains("kind = \"programme\""), "{text}");
        assert!(text.contains("moves = ["), "{text}");
        // Its move rows are fields of the form now, and `w` adds a wait before the move.
        select(&mut app, FieldId::MoveSamples(0, 0));
        app.update(Action::AddWait);
        assert_eq!(app.scenario().robots[0].motion.duration(), 55);
        // Back to a cubic would lose the wait: refused, with why, and nothing changes.
        let with_wait = text_of(&app);
        select(&mut app, FieldId::MotionKind(0));
        app.update(Action::Step {
            up: false,
            large: false,
        });
        let message = app.message().unwrap_or_default();
        assert!(
            message.contains("stays a programme")
                && message.contains("2 moves (one of them a wait)"),
            "{message}"
        );
        assert_eq!(text_of(&app), with_wait);
        // Without the wait it goes back, the cubic it was (programme → cubic is down).
        app.update(Action::Undo);
        select(&mut app, FieldId::MotionKind(0));
        app.update(Action::Step {
            up: true,
            large: false,
        });
        assert_eq!(
            app.scenario().robots[0].motion,
            before,
            "{:?}",
            app.message()
        );
        // `program` is accepted too, and saving writes a file that loads as the scenario.
        type_value(&mut app, "program");
        assert_eq!(app.scenario().robots[0].motion.kind_name(), "programme");
        app.update(Action::Save);
        assert_eq!(&Scenario::load(&path).unwrap(), app.scenario());
    }

    #[test]
    fn a_programme_that_would_lose_something_stays_a_programme() {
        let dir = TempDir::new("stays");
        let path = dir.copy_in("configs/holds-beat-delay.toml");
        let mut app = app_on(&path);
        app.update(Action::EnterEdit);
        let before = text_of(&app);
        // "left" runs three moves.
        for kind in ["cubic", "polynomial"] {
            select(&mut app, FieldId::MotionKind(0));
            type_value(&mut app, kind);
            let message = app.message().unwrap_or_default();
            assert!(message.contains("has 3 moves"), "{kind}: {message}");
            app.update(Action::Cancel);
            assert_eq!(text_of(&app), before);
        }
        // One move of 20 samples where T (the longest motion, "left") is 40: a cubic would
        // take 40, so it is refused too.
        select(&mut app, FieldId::MoveSamples(1, 1));
        app.update(Action::RemoveMove);
        assert_eq!(app.scenario().robots[1].motion.duration(), 10);
        select(&mut app, FieldId::MotionKind(1));
        type_value(&mut app, "cubic");
        let message = app.message().unwrap_or_default();
        assert!(
            message.contains("its move takes 10 samples, not T = 40"),
            "{message}"
        );
        app.update(Action::Cancel);
        // Retimed to 40 it goes: the file had no samples, so samples = 40 is written (the T
        // it had), and the other robot's programme is untouched.
        type_value_at(&mut app, FieldId::MoveSamples(1, 0), "40");
        select(&mut app, FieldId::MotionKind(1));
        type_value(&mut app, "cubic");
        assert_eq!(
            app.scenario().robots[1].motion.kind_name(),
            "cubic",
            "{:?}",
            app.message()
        );
        assert_eq!(app.scenario().samples, 40);
        assert!(text_of(&app).contains("samples = 40"));
        assert_eq!(app.scenario().robots[0].motion.duration(), 40);
        assert_eq!(app.scenario().robots[0].motion.kind_name(), "programme");
    }

    fn type_value_at(app: &mut App, id: FieldId, text: &str) {
        select(app, id);
        type_value(app, text);
    }

    #[test]
    fn a_polynomial_becomes_a_programme_only_when_it_is_rest_to_rest() {
        let dir = TempDir::new("poly");
        let path = dir.copy_in("configs/paper/table1.toml");
        let mut app = app_on(&path);
        app.update(Action::EnterEdit);
        select(&mut app, FieldId::MotionKind(0));
        type_value(&mut app, "polynomial");
        assert_eq!(app.scenario().robots[0].motion.kind_name(), "polynomial");
        // Not rest to rest any more: c1 of θ1 = 1 (moving at the start).
        type_value_at(&mut app, FieldId::Coefficient(0, 0, 1), "1");
        let before = text_of(&app);
        select(&mut app, FieldId::MotionKind(0));
        type_value(&mut app, "programme");
        let message = app.message().unwrap_or_default();
        assert!(message.contains("not a rest-to-rest cubic"), "{message}");
        app.update(Action::Cancel);
        assert_eq!(text_of(&app), before);
    }
}

mod models {
    use super::*;

    fn model_step(app: &mut App, up: bool) {
        select(app, FieldId::RobotModel(0));
        app.update(Action::Step { up, large: false });
    }

    #[test]
    fn the_model_field_cycles_the_builtin_models_and_resizes_the_poses() {
        let dir = TempDir::new("models");
        let path = dir.copy_in("configs/paper/table1.toml");
        let mut app = app_on(&path);
        let before = app.scenario().robots[0].motion.clone();
        let original = text_of(&app);
        app.update(Action::EnterEdit);
        let mut seen = Vec::new();
        for _ in 0..4 {
            model_step(&mut app, true);
            seen.push(app.scenario().robots[0].model_ref.clone());
            if app.scenario().robots[0].model_ref == "panda" {
                assert_eq!(
                    app.message(),
                    Some("robot 1: model panda; 7 joints: θ7 added at 0° (u undoes)")
                );
                // The Panda has 7 joints: θ7 added at 0°, θ1..θ6 kept.
                let motion = &app.scenario().robots[0].motion;
                assert_eq!(motion.joints(), 7, "{:?}", app.message());
                assert_eq!(
                    motion.start_deg().as_slice()[..6],
                    before.start_deg().as_slice()[..]
                );
                assert_eq!(motion.start_deg().as_slice()[6], 0.0);
                assert_eq!(motion.end_deg().as_slice()[6], 0.0);
            }
        }
        assert_eq!(seen, ["puma560-full", "ur5", "panda", "puma560"]);
        assert_eq!(
            app.message(),
            Some("robot 1: model puma560; 6 joints: θ7 dropped (u undoes)")
        );
        // Round again: the 6-joint motion it had, exactly.
        assert_eq!(app.scenario().robots[0].motion, before);
        // Down from the first goes to the last.
        model_step(&mut app, false);
        assert_eq!(app.scenario().robots[0].model_ref, "panda");
        // Names in any case are the built-in models, written as they are spelled.
        for (typed, written) in [("PUMA560", "puma560"), ("Panda", "panda"), ("UR5", "ur5")] {
            select(&mut app, FieldId::RobotModel(0));
            type_value(&mut app, typed);
            assert_eq!(
                app.scenario().robots[0].model_ref,
                written,
                "{:?}",
                app.message()
            );
            assert!(text_of(&app).contains(&format!("model = \"{written}\"")));
        }
        // Undo walks it all back.
        for _ in 0..1000 {
            let before = app.editor().unwrap().text().to_string();
            app.update(Action::Undo);
            if app.editor().unwrap().text() == before {
                break;
            }
        }
        assert_eq!(app.editor().as_ref().unwrap().text(), original);
    }
}

mod typing {
    use super::*;
    use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
    use workcell::tui::keymap::{KeyContext, action_for};

    fn press(app: &mut App, code: KeyCode, modifiers: KeyModifiers) {
        let action = action_for(app.key_context(), KeyEvent::new(code, modifiers)).unwrap();
        app.update(action);
    }

    fn chars(app: &mut App, text: &str) {
        for c in text.chars() {
            press(app, KeyCode::Char(c), KeyModifiers::NONE);
        }
    }

    #[test]
    fn the_first_key_typed_replaces_the_value() {
        let dir = TempDir::new("replace");
        let path = dir.copy_in("configs/paper/table1.toml");
        let mut app = app_on(&path);
        app.update(Action::EnterEdit);
        select(&mut app, FieldId::Margin);
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        chars(&mut app, "150");
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        assert_eq!(app.scenario().margin_mm, 150.0);
        // Enter on 150, then 80: 80 mm, not 15080.
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        chars(&mut app, "80");
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        assert_eq!(app.scenario().margin_mm, 80.0, "{:?}", app.message());
        // End keeps the value: 80 then 5 is 805.
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        press(&mut app, KeyCode::End, KeyModifiers::NONE);
        chars(&mut app, "5");
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        assert_eq!(app.scenario().margin_mm, 805.0);
        // Home, then a digit before it; Left and Right move over the characters.
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        press(&mut app, KeyCode::Home, KeyModifiers::NONE);
        press(&mut app, KeyCode::Right, KeyModifiers::NONE);
        press(&mut app, KeyCode::Delete, KeyModifiers::NONE);
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        assert_eq!(app.scenario().margin_mm, 85.0);
        // Ctrl-U clears what is before the cursor (the whole value, the cursor at its end).
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        press(&mut app, KeyCode::End, KeyModifiers::NONE);
        press(&mut app, KeyCode::Char('u'), KeyModifiers::CONTROL);
        chars(&mut app, "90");
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        assert_eq!(app.scenario().margin_mm, 90.0);
        // A robot's name: Ctrl-W takes the last word.
        select(&mut app, FieldId::RobotName(1));
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        press(&mut app, KeyCode::End, KeyModifiers::NONE);
        press(&mut app, KeyCode::Char('w'), KeyModifiers::CONTROL);
        chars(&mut app, "B");
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        assert_eq!(app.scenario().robots[1].name, "robot B");
    }

    #[test]
    fn save_as_renames_with_one_ctrl_w() {
        let dir = TempDir::new("rename");
        let path = dir.copy_in("configs/paper/table1.toml");
        let mut app = app_on(&path);
        app.update(Action::AdjustMargin(10.0));
        app.update(Action::SaveAs);
        assert_eq!(app.key_context(), KeyContext::Typing);
        // The prompt holds the file's path; End, ^W drops its name, and a new name follows.
        press(&mut app, KeyCode::End, KeyModifiers::NONE);
        press(&mut app, KeyCode::Char('w'), KeyModifiers::CONTROL);
        chars(&mut app, "renamed.toml");
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        let target = path.with_file_name("renamed.toml");
        assert_eq!(
            app.message(),
            Some(format!("saved {}", target.display()).as_str())
        );
        assert_eq!(Scenario::load(&target).unwrap().margin_mm, 110.0);
        // Typing a whole new path replaces the suggestion at the first key.
        let other = dir.0.join("other.toml");
        app.update(Action::AdjustMargin(10.0));
        app.update(Action::SaveAs);
        chars(&mut app, &other.display().to_string());
        press(&mut app, KeyCode::Enter, KeyModifiers::NONE);
        assert_eq!(Scenario::load(&other).unwrap().margin_mm, 120.0);
    }
}

mod samples_warning {
    use super::*;

    #[test]
    fn a_wait_added_to_a_programme_warns_that_samples_no_longer_matches() {
        let dir = TempDir::new("warn");
        let path = dir.copy_in("configs/paper/table1.toml");
        let mut app = app_on(&path);
        app.update(Action::EnterEdit);
        select(&mut app, FieldId::MotionKind(0));
        type_value(&mut app, "programme");
        // One move of 50 samples, T = 50: they agree.
        assert!(
            app.scenario().load_warnings.is_empty(),
            "{:?}",
            app.scenario().load_warnings
        );
        select(&mut app, FieldId::MoveSamples(0, 0));
        app.update(Action::AddWait);
        let w = app.scenario().load_warnings.join("\n");
        assert!(
            w.contains("samples = 50, but the programme of 'robot 1' lasts 55 samples"),
            "{w}"
        );
        // The message says it at once, next to the field and in the status line.
        let message = app.message().unwrap_or_default();
        assert!(
            message.contains("added as move 1")
                && message.contains("warning: samples = 50, but the programme of"),
            "{message}"
        );
        // And the warnings pane, once the form is closed.
        app.update(Action::Cancel);
        let screen = buffer_to_text(&render_frame(&mut app, 200, 60));
        assert!(
            screen.contains("samples = 50, but the programme of"),
            "{screen}"
        );
        app.update(Action::EnterEdit);
        app.update(Action::Undo);
        assert!(app.scenario().load_warnings.is_empty());
    }
}

#[test]
fn a_new_scenario_from_the_template_asks_before_discarding() {
    let mut app = App::with_editor(Editor::builtin().unwrap());
    app.update(Action::AdjustMargin(10.0));
    app.update(Action::NewScenario);
    assert_eq!(*app.mode(), Mode::Question(Question::NewUnsaved));
    app.update(Action::Answer('n'));
    assert_eq!(app.scenario().margin_mm, 110.0);
    app.update(Action::NewScenario);
    app.update(Action::Answer('y'));
    assert_eq!(app.scenario().name, "new work cell");
    assert!(app.editor().as_ref().unwrap().path().is_none());
}

#[test]
fn workcell_new_writes_the_template_and_refuses_to_overwrite() {
    let dir = TempDir::new("new");
    let target = dir.0.join("cell.toml");
    let bin = env!("CARGO_BIN_EXE_workcell");
    let out = std::process::Command::new(bin)
        .arg("new")
        .arg(&target)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(Scenario::load(&target).unwrap().name, "new work cell");
    std::fs::write(&target, "mine").unwrap();
    let out = std::process::Command::new(bin)
        .arg("new")
        .arg(&target)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("already exists"));
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "mine");
}

mod snapshots {
    use super::*;

    fn screen(app: &mut App) -> String {
        buffer_to_text(&render_frame(app, 120, 40))
    }

    #[test]
    fn edit_form_with_a_changed_margin() {
        let mut app = App::with_editor(Editor::builtin().unwrap());
        app.update(Action::EnterEdit);
        select(&mut app, FieldId::Margin);
        app.update(Action::Step {
            up: true,
            large: true,
        });
        let s = screen(&mut app);
        assert!(s.contains("● unsaved"));
        insta::assert_snapshot!(s);
    }

    #[test]
    fn refused_value_says_why() {
        let mut app = App::with_editor(Editor::builtin().unwrap());
        app.update(Action::EnterEdit);
        select(&mut app, FieldId::Margin);
        type_value(&mut app, "-5");
        let s = screen(&mut app);
        assert!(s.contains("out of range"));
        insta::assert_snapshot!(s);
    }

    #[test]
    fn save_prompt_for_the_builtin_scenario() {
        let mut app = App::with_editor(Editor::builtin().unwrap());
        app.update(Action::AdjustMargin(10.0));
        app.update(Action::Save);
        insta::assert_snapshot!(screen(&mut app));
    }

    #[test]
    fn unsaved_changes_quit_prompt() {
        let mut app = App::with_editor(Editor::builtin().unwrap());
        app.update(Action::AdjustMargin(10.0));
        app.update(Action::Quit);
        insta::assert_snapshot!(screen(&mut app));
    }
}

mod moves {
    use super::*;
    use workcell::input::motion::Motion;
    use workcell::input::motion::programme::Move;

    /// Robot `r`'s moves as (samples, first target angle or None for a wait).
    fn moves(app: &App, r: usize) -> Vec<(usize, Option<f64>)> {
        let Motion::Programme(p) = &app.scenario().robots[r].motion else {
            panic!("robot {r} runs no programme");
        };
        p.moves()
            .iter()
            .map(|m| match m {
                Move::To {
                    to_deg, samples, ..
                } => (*samples, Some(to_deg.as_slice()[0])),
                Move::Wait { samples } => (*samples, None),
                Move::Trapezoidal { .. } => panic!("no trapezoidal move in this config"),
            })
            .collect()
    }

    fn key(app: &mut App, c: char) {
        use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
        let action = workcell::tui::keymap::action_for(
            app.key_context(),
            KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE),
        )
        .unwrap();
        app.update(action);
    }

    #[test]
    fn add_wait_remove_reorder_and_retarget_moves_with_undo_and_a_lossless_save() {
        let dir = TempDir::new("moves");
        let path = dir.copy_in("configs/pick-and-place-hold.toml");
        let original = std::fs::read_to_string(&path).unwrap();
        let mut app = app_on(&path);
        app.update(Action::EnterEdit);
        // The file: left runs (10 samples to -90°), (10 samples to 90°).
        assert_eq!(moves(&app, 0), vec![(10, Some(-90.0)), (10, Some(90.0))]);
        let mut states = vec![text_of(&app)];
        select(&mut app, FieldId::MoveSamples(0, 0));
        key(&mut app, 'a'); // a copy of move 1 after it
        assert_eq!(
            moves(&app, 0),
            vec![(10, Some(-90.0)), (10, Some(-90.0)), (10, Some(90.0))]
        );
        states.push(text_of(&app));
        select(&mut app, FieldId::MoveSamples(0, 2));
        key(&mut app, 'w'); // a wait before move 3
        assert_eq!(
            moves(&app, 0),
            vec![
                (10, Some(-90.0)),
                (10, Some(-90.0)),
                (5, None),
                (10, Some(90.0))
            ]
        );
        states.push(text_of(&app));
        // The selection follows the wait; K moves it one earlier.
        assert_eq!(app.selected_field(), Some(FieldId::MoveSamples(0, 2)));
        key(&mut app, 'K');
        assert_eq!(
            moves(&app, 0),
            vec![
                (10, Some(-90.0)),
                (5, None),
                (10, Some(-90.0)),
                (10, Some(90.0))
            ]
        );
        assert_eq!(app.selected_field(), Some(FieldId::MoveSamples(0, 1)));
        states.push(text_of(&app));
        type_value(&mut app, "8");
        assert_eq!(moves(&app, 0)[1], (8, None));
        states.push(text_of(&app));
        select(&mut app, FieldId::MoveTarget(0, 2, 0));
        type_value(&mut app, "-45");
        assert_eq!(moves(&app, 0)[2], (10, Some(-45.0)));
        states.push(text_of(&app));
        select(&mut app, FieldId::MoveSamples(0, 3));
        key(&mut app, 'x'); // remove the last move
        assert_eq!(
            moves(&app, 0),
            vec![(10, Some(-90.0)), (8, None), (10, Some(-45.0))]
        );
        states.push(text_of(&app));
        select(&mut app, FieldId::MoveSamples(0, 0));
        key(&mut app, 'J'); // move 1 one later
        assert_eq!(
            moves(&app, 0),
            vec![(8, None), (10, Some(-90.0)), (10, Some(-45.0))]
        );
        states.push(text_of(&app));
        assert_eq!(app.scenario().robots[0].motion.duration(), 28);
        // The programme's start pose is a field too.
        select(&mut app, FieldId::From(0, 0));
        type_value(&mut app, "80");
        let Motion::Programme(p) = &app.scenario().robots[0].motion else {
            panic!("still a programme");
        };
        assert_eq!(p.from_deg().as_slice()[0], 80.0);
        states.push(text_of(&app));
        // The other robot is untouched.
        assert_eq!(moves(&app, 1), vec![(15, Some(-150.0)), (10, Some(-15.0))]);
        // Undo walks back through every state exactly, redo forward again.
        for want in states.iter().rev().skip(1) {
            key(&mut app, 'u');
            assert_eq!(&text_of(&app), want);
        }
        assert_eq!(text_of(&app), original);
        for want in states.iter().skip(1) {
            key(&mut app, 'U');
            assert_eq!(&text_of(&app), want);
        }
        // Saved and read back: the same scenario, and every comment of the file kept.
        key(&mut app, 's');
        assert!(!app.dirty(), "{:?}", app.message());
        let saved = std::fs::read_to_string(&path).unwrap();
        assert_eq!(&Scenario::load(&path).unwrap(), app.scenario());
        for line in original.lines().filter(|l| l.starts_with('#')) {
            assert!(saved.contains(line), "comment lost: {line}");
        }
        assert!(saved.contains("# to the pick"), "{saved}");
    }

    #[test]
    fn move_keys_off_a_move_row_or_past_the_ends_say_why_and_change_nothing() {
        let dir = TempDir::new("moves-refused");
        let path = dir.copy_in("configs/pick-and-place-hold.toml");
        let mut app = app_on(&path);
        app.update(Action::EnterEdit);
        let before = text_of(&app);
        select(&mut app, FieldId::Margin);
        for c in ['a', 'w', 'x', 'K', 'J'] {
            key(&mut app, c);
            assert!(
                app.message().unwrap_or("").contains("move"),
                "{c}: {:?}",
                app.message()
            );
        }
        select(&mut app, FieldId::MoveSamples(1, 0));
        key(&mut app, 'K'); // the first move has no earlier place
        select(&mut app, FieldId::MoveTarget(1, 1, 3));
        key(&mut app, 'J'); // nor the last a later one
        key(&mut app, 'x');
        select(&mut app, FieldId::MoveSamples(1, 0));
        key(&mut app, 'x'); // the last move left: refused
        // Its first move (15 samples) is all that is left.
        assert_eq!(app.scenario().robots[1].motion.duration(), 15);
        assert!(
            app.message().unwrap_or("").contains("at least one move"),
            "{:?}",
            app.message()
        );
        assert_ne!(text_of(&app), before);
        key(&mut app, 'u');
        assert_eq!(text_of(&app), before);
        assert!(!app.dirty());
    }
}

#[test]
fn the_template_names_every_motion_kind_and_how_a_programme_is_written() {
    use workcell::edit::template::TEMPLATE_TOML;
    for kind in [
        "\"cubic\"",
        "\"polynomial\"",
        "\"samples\"",
        "\"programme\"",
    ] {
        assert!(TEMPLATE_TOML.contains(kind), "{kind}");
    }
    assert!(TEMPLATE_TOML.contains("moves = [{ to_deg = [...], samples = N }"));
    // And a new scenario's robot becomes one, from the form.
    let mut app = App::with_editor(Editor::from_template().unwrap());
    app.update(Action::EnterEdit);
    select(&mut app, FieldId::MotionKind(1));
    type_value(&mut app, "programme");
    assert_eq!(app.scenario().robots[1].motion.kind_name(), "programme");
    assert_eq!(app.scenario().robots[1].motion.duration(), 50);
}
