//! Saving without losing anything: the save matrix (a symbolic link, a 0600 file with its own
//! group, a read-only file, a hard link, CRLF, a byte-order mark, save-as into another folder,
//! two writers at once, a deleted file), undo that stores changes, and the messages around it.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::os::unix::fs::{MetadataExt as _, PermissionsExt as _};
use std::path::{Path, PathBuf};

use workcell::edit::{Editor, FieldId, SaveError};
use workcell::input::scenario::Scenario;
use workcell::tui::state::{Mode, Question};
use workcell::tui::{Action, App};

/// A fresh folder under the target directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("saving-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    /// Copies a file of the repository into the folder (or a sub-folder of it).
    fn copy_in(&self, from: &str, sub: &str) -> PathBuf {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join(from);
        let dir = self.0.join(sub);
        std::fs::create_dir_all(&dir).unwrap();
        let dst = dir.join(src.file_name().unwrap());
        std::fs::copy(&src, &dst).unwrap();
        dst
    }

    /// The names in the folder, sorted (leftover temporary or backup files show here).
    fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn mode(p: &Path) -> u32 {
    std::fs::metadata(p).unwrap().permissions().mode() & 0o7777
}

fn set_mode(p: &Path, mode: u32) {
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode)).unwrap();
}

fn is_root() -> bool {
    std::process::Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

/// Opens `path` and raises the margin by 10 mm (100 → 110 in the paper scenarios).
fn edited(path: &Path) -> Editor {
    let mut editor = Editor::open(path).unwrap();
    editor.step(FieldId::Margin, true, false).unwrap();
    editor
}

fn margin_of(path: &Path) -> f64 {
    Scenario::load(path).unwrap().margin_mm
}

#[test]
fn save_through_a_symlink_keeps_the_link() {
    let dir = TempDir::new("symlink");
    let real = dir.copy_in("configs/paper/table1.toml", "");
    let link = dir.0.join("link.toml");
    std::os::unix::fs::symlink("table1.toml", &link).unwrap();
    let mut editor = edited(&link);
    editor.save(false).unwrap();
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink(),
        "the link is still a link"
    );
    assert_eq!(std::fs::read_link(&link).unwrap(), Path::new("table1.toml"));
    assert_eq!(margin_of(&real), 110.0, "the real file holds the edit");
    // A second save through the link sees no change on disk.
    editor.step(FieldId::Margin, true, false).unwrap();
    editor.save(false).unwrap();
    assert_eq!(margin_of(&real), 120.0);
    assert_eq!(dir.names(), ["link.toml", "table1.toml"]);
}

#[test]
fn save_keeps_a_0600_mode_and_the_owner_and_group() {
    let dir = TempDir::new("mode");
    let path = dir.copy_in("configs/paper/table1.toml", "");
    set_mode(&path, 0o600);
    // As root (CI), give the file another group too, so keeping it means something.
    let other_group = 12_345;
    if is_root() {
        std::os::unix::fs::chown(&path, None, Some(other_group)).unwrap();
    }
    let before = std::fs::metadata(&path).unwrap();
    let mut editor = edited(&path);
    editor.save(false).unwrap();
    let after = std::fs::metadata(&path).unwrap();
    assert_eq!(mode(&path), 0o600, "not widened to 0644");
    assert_eq!(after.uid(), before.uid());
    assert_eq!(after.gid(), before.gid(), "the group is kept");
    if is_root() {
        assert_eq!(after.gid(), other_group);
    }
    assert_eq!(margin_of(&path), 110.0);
}

#[test]
fn save_asks_before_writing_a_read_only_file() {
    let dir = TempDir::new("read-only");
    let path = dir.copy_in("configs/paper/table1.toml", "");
    let original = std::fs::read(&path).unwrap();
    set_mode(&path, 0o444);
    let mut editor = edited(&path);
    assert_eq!(
        editor.save(false),
        Err(SaveError::ReadOnly {
            file: path.clone(),
            changed: false
        })
    );
    assert_eq!(std::fs::read(&path).unwrap(), original, "not written");

    // In the app: a question; no keeps the file, yes writes it and it stays read-only.
    let mut app = App::with_editor(editor);
    app.update(Action::Save);
    let Mode::Question(Question::Overwrite { reason, .. }) = &app.mode() else {
        panic!("{:?}", app.mode())
    };
    assert!(
        reason.contains("is read-only; overwrite it anyway?"),
        "{reason}"
    );
    app.update(Action::Answer('n'));
    assert_eq!(std::fs::read(&path).unwrap(), original);
    assert!(app.dirty());
    app.update(Action::Save);
    app.update(Action::Answer('y'));
    assert!(!app.dirty(), "{:?}", app.message());
    assert_eq!(margin_of(&path), 110.0);
    assert_eq!(mode(&path), 0o444, "still read-only");
}

#[test]
fn save_keeps_hard_links_intact() {
    let dir = TempDir::new("hard-link");
    let path = dir.copy_in("configs/paper/table1.toml", "");
    let other = dir.0.join("other-name.toml");
    std::fs::hard_link(&path, &other).unwrap();
    let inode = std::fs::metadata(&path).unwrap().ino();
    let mut editor = edited(&path);
    editor.save(false).unwrap();
    let meta = std::fs::metadata(&path).unwrap();
    assert_eq!(meta.ino(), inode, "the same file, rewritten in place");
    assert_eq!(meta.nlink(), 2, "still linked");
    assert_eq!(margin_of(&other), 110.0, "the other name sees the edit");
    assert_eq!(
        dir.names(),
        ["other-name.toml", "table1.toml"],
        "no backup left behind"
    );
}

#[test]
fn save_keeps_crlf_line_endings() {
    let dir = TempDir::new("crlf");
    let path = dir.copy_in("configs/paper/table1.toml", "");
    let lf = std::fs::read_to_string(&path).unwrap();
    let crlf = lf.replace('\n', "\r\n");
    std::fs::write(&path, &crlf).unwrap();
    let mut editor = edited(&path);
    editor.save(false).unwrap();
    let saved = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        saved.matches("\r\n").count(),
        saved.matches('\n').count(),
        "every line still ends in CRLF"
    );
    assert_eq!(
        saved,
        crlf.replace("margin_mm = 100.0", "margin_mm = 110.0"),
        "only the edit changed"
    );
    assert_eq!(margin_of(&path), 110.0);
}

#[test]
fn save_keeps_the_bom() {
    let dir = TempDir::new("bom");
    let path = dir.copy_in("configs/paper/table1.toml", "");
    let plain = std::fs::read_to_string(&path).unwrap();
    let with_bom = format!("\u{feff}{plain}");
    std::fs::write(&path, &with_bom).unwrap();
    let mut editor = edited(&path);
    editor.save(false).unwrap();
    let saved = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        saved,
        with_bom.replace("margin_mm = 100.0", "margin_mm = 110.0")
    );
    // And a BOM with CRLF.
    let both = with_bom.replace('\n', "\r\n");
    std::fs::write(&path, &both).unwrap();
    let mut editor = edited(&path);
    editor.save(false).unwrap();
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        both.replace("margin_mm = 100.0", "margin_mm = 110.0")
    );
}

#[test]
fn save_as_into_another_folder_rebases_relative_paths() {
    let dir = TempDir::new("save-as");
    let scenario = dir.copy_in("tests/valid/custom-model.toml", "cells");
    dir.copy_in("tests/valid/cube-arm.robot.toml", "cells");
    let csv_scenario = dir.copy_in("tests/valid/csv-motion.toml", "cells");
    dir.copy_in("tests/valid/csv-motion.csv", "cells");
    std::fs::create_dir_all(dir.0.join("elsewhere/deeper")).unwrap();

    // A model path.
    let target = dir.0.join("elsewhere/deeper/moved.toml");
    let mut editor = Editor::open(&scenario).unwrap();
    let before = editor.scenario().clone();
    editor.save_as(&target, false).unwrap();
    let loaded = Scenario::load(&target).unwrap();
    assert_eq!(loaded.robots[1].model, before.robots[1].model);
    assert_eq!(
        loaded.robots[1].model_ref,
        "../../cells/cube-arm.robot.toml"
    );
    assert!(!editor.dirty());
    // Later edits are not refused, and save where they should.
    editor.step(FieldId::Margin, true, false).unwrap();
    editor.save(false).unwrap();
    assert_eq!(margin_of(&target), before.margin_mm + 10.0);
    // Undo goes back past the save-as (the old relative path, valid for the old file), and a
    // save from there writes the paths for the new file again.
    assert!(editor.undo());
    assert!(editor.undo(), "undo past the rewrite of the paths");
    assert!(editor.text().contains("model = \"cube-arm.robot.toml\""));
    assert_eq!(editor.scenario().robots[1].model, before.robots[1].model);
    editor.save(false).unwrap();
    assert_eq!(
        Scenario::load(&target).unwrap().robots[1].model_ref,
        "../../cells/cube-arm.robot.toml"
    );
    assert_eq!(
        std::fs::read(&scenario).unwrap(),
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/valid/custom-model.toml"))
            .unwrap(),
        "the original is untouched"
    );

    // A CSV path, through the app's save-as prompt.
    let target = dir.0.join("elsewhere/csv.toml");
    let mut app = App::with_editor(Editor::open(&csv_scenario).unwrap());
    app.update(Action::SaveAs);
    for _ in 0..512 {
        app.update(Action::Backspace);
    }
    for c in target.display().to_string().chars() {
        app.update(Action::TypeChar(c));
    }
    app.update(Action::Confirm);
    assert_eq!(
        app.message(),
        Some(format!("saved {}", target.display()).as_str())
    );
    let loaded = Scenario::load(&target).unwrap();
    let original = Scenario::load(&csv_scenario).unwrap();
    assert_eq!(
        loaded.robots[1].motion.start_deg(),
        original.robots[1].motion.start_deg()
    );
    assert_eq!(
        loaded.robots[1].motion.duration(),
        original.robots[1].motion.duration()
    );
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .contains("csv = \"../cells/csv-motion.csv\"")
    );
    // Saving into the same folder changes nothing.
    let mut editor = Editor::open(&csv_scenario).unwrap();
    let copy = dir.0.join("cells/copy.toml");
    editor.save_as(&copy, false).unwrap();
    assert_eq!(
        std::fs::read_to_string(&copy).unwrap(),
        std::fs::read_to_string(&csv_scenario).unwrap()
    );
}

#[test]
fn two_writers_at_once_never_lose_an_edit() {
    // Two instances of the editor on one file, saving at the same moment: one saves, the other
    // is told the file changed on disk. It used to lose one edit in 12 of 12 trials.
    let dir = TempDir::new("two-writers");
    let path = dir.copy_in("configs/paper/table1.toml", "");
    let original = std::fs::read_to_string(&path).unwrap();
    for trial in 0..12 {
        std::fs::write(&path, &original).unwrap();
        let mut a = Editor::open(&path).unwrap();
        let mut b = Editor::open(&path).unwrap();
        a.step(FieldId::Margin, true, false).unwrap();
        b.step(FieldId::Samples, true, false).unwrap();
        let barrier = std::sync::Arc::new(std::sync::Barrier::new(2));
        let run = |mut e: Editor, barrier: std::sync::Arc<std::sync::Barrier>| {
            std::thread::spawn(move || {
                barrier.wait();
                let result = e.save(false);
                (result, e.text())
            })
        };
        let ha = run(a, barrier.clone());
        let hb = run(b, barrier);
        let (ra, ta) = ha.join().unwrap();
        let (rb, tb) = hb.join().unwrap();
        let on_disk = std::fs::read_to_string(&path).unwrap();
        match (&ra, &rb) {
            (Ok(_), Err(SaveError::ChangedOnDisk { .. })) => assert_eq!(on_disk, ta),
            (Err(SaveError::ChangedOnDisk { .. }), Ok(_)) => assert_eq!(on_disk, tb),
            other => panic!("trial {trial}: one save and one question expected: {other:?}"),
        }
    }
    assert_eq!(
        dir.names(),
        ["table1.toml"],
        "no lock or temporary file left"
    );
}

#[test]
fn a_deleted_file_is_reported_as_deleted_and_can_be_recreated() {
    let dir = TempDir::new("deleted");
    let path = dir.copy_in("configs/paper/table1.toml", "");
    let mut app = App::with_editor(edited(&path));
    std::fs::remove_file(&path).unwrap();
    app.update(Action::Save);
    let Mode::Question(Question::Overwrite { reason, .. }) = &app.mode() else {
        panic!("{:?}", app.mode())
    };
    assert!(
        reason.contains("was deleted since it was loaded"),
        "{reason}"
    );
    assert!(!reason.contains("changed on disk"), "{reason}");
    app.update(Action::Answer('n'));
    assert!(!path.exists());
    app.update(Action::Save);
    app.update(Action::Answer('y'));
    assert_eq!(margin_of(&path), 110.0, "recreated with the edits");
}

#[test]
fn a_file_changed_on_disk_and_read_only_says_both() {
    let dir = TempDir::new("changed-read-only");
    let path = dir.copy_in("configs/paper/table1.toml", "");
    let mut editor = edited(&path);
    let theirs = std::fs::read_to_string(&path)
        .unwrap()
        .replace("samples = 50", "samples = 60");
    std::fs::write(&path, &theirs).unwrap();
    set_mode(&path, 0o444);
    let err = editor.save(false).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!(
            "{} is read-only and changed on disk since it was loaded; overwrite it anyway?",
            path.display()
        )
    );
    assert_eq!(std::fs::read_to_string(&path).unwrap(), theirs);
}

#[test]
fn undo_stores_changes_not_copies_of_a_large_scenario() {
    // A 4 MB scenario (a long comment): ten edits used to keep ten 4 MB copies.
    let dir = TempDir::new("large-undo");
    let path = dir.copy_in("configs/paper/table1.toml", "");
    let padding: String = (0..60_000)
        .map(|i| format!("# padding line {i:>60}\n"))
        .collect();
    let text = format!("{padding}{}", std::fs::read_to_string(&path).unwrap());
    assert!(text.len() > 4_000_000);
    std::fs::write(&path, &text).unwrap();
    let mut editor = Editor::open(&path).unwrap();
    for i in 0..10 {
        editor.step(FieldId::Base(1, 0), i % 2 == 0, true).unwrap();
    }
    assert_eq!(editor.history(), (10, 0));
    assert!(
        editor.history_bytes() < 10 * 1024,
        "{} bytes of history for ten one-number edits",
        editor.history_bytes()
    );
    for _ in 0..10 {
        assert!(editor.undo());
    }
    assert_eq!(editor.text(), text, "undo restores the exact text");
    for _ in 0..10 {
        assert!(editor.redo());
    }
    editor.save(false).unwrap();
    assert!(
        std::fs::read_to_string(&path)
            .unwrap()
            .starts_with(&padding)
    );
}

#[test]
fn undo_drops_the_oldest_steps_past_its_limit_and_says_so() {
    let mut editor = Editor::builtin().unwrap();
    assert_eq!(editor.history_note(), None);
    for i in 0..=workcell::edit::editor::HISTORY_LIMIT {
        editor.step(FieldId::Base(1, 0), i % 2 == 0, false).unwrap();
    }
    assert_eq!(editor.history().0, workcell::edit::editor::HISTORY_LIMIT);
    assert_eq!(editor.dropped_steps(), 1);
    let note = editor.history_note().unwrap();
    assert!(
        note.contains(
            "the oldest undo step was dropped to keep the history within 500 steps and 64 MiB"
        ),
        "{note}"
    );
    assert!(editor.history_bytes() < 1024 * 1024);
}

#[test]
fn workcell_new_errors_do_not_mention_edits() {
    let dir = TempDir::new("new");
    let target = dir.0.join("no-such-folder/cell.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_workcell"))
        .arg("new")
        .arg(&target)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with(&format!(
            "error: {}: could not write the new scenario: ",
            target.display()
        )),
        "{stderr}"
    );
    assert!(stderr.contains("nothing was written"), "{stderr}");
    assert!(!stderr.contains("edits"), "{stderr}");
    // And never over anything, not even a dangling symbolic link.
    let link = dir.0.join("link.toml");
    std::os::unix::fs::symlink(dir.0.join("gone.toml"), &link).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_workcell"))
        .arg("new")
        .arg(&link)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("already exists"));
    assert!(!dir.0.join("gone.toml").exists());
}
