//! Editing the scenario: the form, typed values, moves, saving and quitting.

use std::path::PathBuf;

use crate::edit::{EditError, Editor, FieldId, SaveError};
use crate::input::scenario::Scenario;
use crate::tui::action::Action;
use crate::tui::state::{App, Mode, Question, Typing};

impl App {
    /// Runs an edit; on success the scenario follows the editor and is replanned, on refusal the
    /// message says why and nothing changes.
    pub(in crate::tui) fn edit(
        &mut self,
        change: impl FnOnce(&mut Editor) -> Result<(), EditError>,
    ) -> bool {
        let Some(editor) = self.editor.as_mut() else {
            self.message = Some("this scenario is read-only here".to_string());
            return false;
        };
        match change(editor) {
            Ok(()) => {
                let note = editor.take_history_note();
                self.sync_from_editor();
                if let Some(note) = note {
                    self.message = Some(note);
                }
                true
            }
            Err(e) => {
                self.message = Some(e.to_string());
                false
            }
        }
    }

    /// Takes the editor's scenario and replans if it changed.
    pub(in crate::tui) fn sync_from_editor(&mut self) {
        let Some(editor) = &self.editor else { return };
        let n = editor.fields().len();
        let changed = *editor.scenario() != self.scenario;
        if changed {
            self.scenario = editor.scenario().clone();
        }
        self.selected = self.selected.min(n.saturating_sub(1));
        if changed {
            self.replan();
        }
    }

    pub(in crate::tui) fn selected_robot(&self) -> usize {
        self.editor
            .as_ref()
            .and_then(|e| e.fields().get(self.selected).and_then(|f| f.robot))
            .unwrap_or(self.scenario.robots.len().saturating_sub(1))
    }

    /// Handles the editing actions; returns whether the action was consumed.
    pub(in crate::tui) fn update_editing(&mut self, action: Action) -> bool {
        match self.mode {
            Mode::Typing { .. } => {
                self.update_typing(action);
                return true;
            }
            Mode::Question(_) => {
                self.update_question(action);
                return true;
            }
            Mode::View | Mode::Edit => {}
        }
        match (&self.mode, action) {
            (_, Action::EnterEdit) => {
                if self.editor.is_some() {
                    self.mode = Mode::Edit;
                    self.form_open = true;
                } else {
                    self.message = Some("this scenario is read-only here".to_string());
                }
            }
            (Mode::Edit, Action::Cancel) => {
                self.mode = Mode::View;
                self.form_open = false;
            }
            (Mode::Edit, Action::FieldUp) => self.selected = self.selected.saturating_sub(1),
            (Mode::Edit, Action::SelectField(i)) => {
                let n = self.editor.as_ref().map_or(0, |e| e.fields().len());
                self.selected = i.min(n.saturating_sub(1));
            }
            (Mode::Edit, Action::FieldDown) => {
                let n = self.editor.as_ref().map_or(0, |e| e.fields().len());
                self.selected = (self.selected + 1).min(n.saturating_sub(1));
            }
            (Mode::Edit, Action::Step { up, large }) => {
                if let Some(id) = self.selected_field() {
                    let old = self.scenario.clone();
                    if self.edit(|e| e.step(id, up, large)) && self.message.is_none() {
                        self.message = self.field_note(id, &old);
                    }
                }
            }
            (Mode::Edit, Action::StartTyping) => {
                if let Some(field) = self
                    .editor
                    .as_ref()
                    .and_then(|e| e.fields().get(self.selected).cloned())
                {
                    self.mode = Mode::Typing {
                        purpose: Typing::Field(field.id),
                        line: crate::tui::line_edit::LineEdit::selected(&field.value),
                    };
                }
            }
            (Mode::Edit, Action::AddRobot) => {
                let r = self.selected_robot();
                if self.edit(|e| e.add_robot(r).map(|_| ())) {
                    self.message = Some(format!(
                        "added {}",
                        self.robot_name(self.scenario.robots.len() - 1)
                    ));
                }
            }
            (Mode::Edit, Action::RemoveRobot) => {
                let r = self.selected_robot();
                let name = self.robot_name(r);
                if self.edit(|e| e.remove_robot(r)) {
                    self.message = Some(format!("removed {name}"));
                }
            }
            (Mode::Edit, Action::AddMove | Action::AddWait | Action::RemoveMove) => {
                self.edit_move(action);
            }
            (Mode::Edit, Action::ReorderMove { earlier }) => self.reorder_move(earlier),
            (_, Action::Undo) => {
                if self.editor.as_mut().is_some_and(Editor::undo) {
                    self.sync_from_editor();
                    self.message = Some("undone".to_string());
                } else {
                    self.message = Some("nothing to undo".to_string());
                }
            }
            (_, Action::Redo) => {
                if self.editor.as_mut().is_some_and(Editor::redo) {
                    self.sync_from_editor();
                    self.message = Some("redone".to_string());
                } else {
                    self.message = Some("nothing to redo".to_string());
                }
            }
            (_, Action::Save) => self.save_own(false),
            (_, Action::SaveAs) => self.ask_save_path(),
            (_, Action::NewScenario) => {
                if self.dirty() {
                    self.mode = Mode::Question(Question::NewUnsaved);
                } else {
                    self.new_scenario();
                }
            }
            _ => return false,
        }
        true
    }

    /// A key while a value or a path is typed: every key stays with the line.
    fn update_typing(&mut self, action: Action) {
        match action {
            Action::TypeChar(c) => {
                if let Mode::Typing { line, .. } = &mut self.mode {
                    line.insert(c);
                }
            }
            Action::Backspace => {
                if let Mode::Typing { line, .. } = &mut self.mode {
                    line.backspace();
                }
            }
            Action::Line(key) => {
                if let Mode::Typing { line, .. } = &mut self.mode {
                    line.key(key);
                }
            }
            Action::Cancel => {
                self.mode = self.base_mode();
                self.quit_after_save = false;
                self.message = Some("cancelled".to_string());
            }
            Action::Confirm => {
                let Mode::Typing { purpose, line } = &self.mode else {
                    return;
                };
                let (purpose, buffer) = (*purpose, line.text());
                match purpose {
                    Typing::Field(id) => {
                        let before = self.editor.as_ref().map(Editor::text);
                        let old = self.scenario.clone();
                        if self.edit(|e| e.set_text(id, &buffer)) {
                            self.mode = self.base_mode();
                            let same = self.editor.as_ref().map(Editor::text) == before;
                            if self.message.is_none() {
                                self.message = self.field_note(id, &old);
                            }
                            if self.message.is_none() {
                                self.message =
                                    Some(if same { "unchanged" } else { "changed" }.to_string());
                            }
                        }
                        // A refused value keeps the typed text so it can be corrected.
                    }
                    Typing::SavePath => {
                        self.mode = self.base_mode();
                        if buffer.trim().is_empty() {
                            self.message = Some("no path given; not saved".to_string());
                        } else {
                            self.save_as(PathBuf::from(buffer.trim()), false);
                        }
                    }
                }
            }
            Action::Quit => self.update_quit_request(),
            _ => {}
        }
    }

    /// A key while a question waits for its answer: every key stays with it.
    fn update_question(&mut self, action: Action) {
        match action {
            Action::Answer(c) => {
                let Mode::Question(q) = self.mode.clone() else {
                    return;
                };
                self.mode = self.base_mode();
                match (q, c) {
                    (Question::Overwrite { path: None, .. }, 'y') => self.save_own(true),
                    (Question::Overwrite { path: Some(p), .. }, 'y') => self.save_as(p, true),
                    (Question::QuitUnsaved, 's' | 'y') => {
                        self.quit_after_save = true;
                        self.save_own(false);
                    }
                    (Question::QuitUnsaved, 'd') => self.should_quit = true,
                    (Question::NewUnsaved, 'y' | 'd') => self.new_scenario(),
                    _ => {
                        self.quit_after_save = false;
                        self.message = Some("cancelled".to_string());
                    }
                }
            }
            Action::Cancel => {
                self.mode = self.base_mode();
                self.quit_after_save = false;
                self.message = Some("cancelled".to_string());
            }
            Action::Quit => self.update_quit_request(),
            _ => {}
        }
    }

    /// What a change of a robot's motion kind or model did, beyond its field, in words.
    pub(in crate::tui) fn field_note(&self, id: FieldId, old: &Scenario) -> Option<String> {
        let r = match id {
            FieldId::MotionKind(r) | FieldId::RobotModel(r) => r,
            _ => return None,
        };
        let (before, after) = (old.robots.get(r)?, self.scenario.robots.get(r)?);
        let name = &after.name;
        match id {
            FieldId::MotionKind(_) if before.motion.kind_name() != after.motion.kind_name() => {
                let how = match &after.motion {
                    crate::input::motion::Motion::Programme(p) => format!(
                        " of {} move{} (a adds a move, w a wait, on a move's row)",
                        p.moves().len(),
                        if p.moves().len() == 1 { "" } else { "s" }
                    ),
                    _ => String::new(),
                };
                let (a, b) = (&before.motion, &after.motion);
                let same = a.duration() == b.duration()
                    && (0..=a.duration()).all(|k| {
                        let (p, q) = (a.pose_deg(k), b.pose_deg(k));
                        p.len() == q.len()
                            && p.iter().zip(q.iter()).all(|(x, y)| (x - y).abs() <= 1e-9)
                    });
                let kept = if same {
                    "the same poses at every sample"
                } else {
                    "the rest-to-rest move between the same start and end poses (u undoes)"
                };
                Some(format!(
                    "{name}: motion {} → {}{how}; {kept}",
                    a.kind_name(),
                    b.kind_name()
                ))
            }
            FieldId::RobotModel(_) if before.model_ref != after.model_ref => {
                let (was, now) = (before.motion.joints(), after.motion.joints());
                let range = |a: usize, b: usize| {
                    if a == b {
                        format!("θ{a}")
                    } else {
                        format!("θ{a}..θ{b}")
                    }
                };
                let joints = match now.cmp(&was) {
                    std::cmp::Ordering::Greater => format!(
                        "; {now} joints: {} added at 0° (u undoes)",
                        range(was + 1, now)
                    ),
                    std::cmp::Ordering::Less => {
                        format!("; {now} joints: {} dropped (u undoes)", range(now + 1, was))
                    }
                    std::cmp::Ordering::Equal => String::new(),
                };
                Some(format!("{name}: model {}{joints}", after.model_ref))
            }
            _ => None,
        }
    }

    /// The robot and move of the selected form row, or a message saying to select one.
    pub(in crate::tui) fn selected_move(&mut self) -> Option<(usize, usize)> {
        let m = self.selected_field().and_then(FieldId::move_of);
        if m.is_none() {
            self.message =
                Some("select a move's row first (a programme's \"R1 move 1 …\" rows)".to_string());
        }
        m
    }

    /// Adds a copy of the selected move after it, a wait before it, or removes it.
    pub(in crate::tui) fn edit_move(&mut self, action: Action) {
        let Some((r, k)) = self.selected_move() else {
            return;
        };
        let name = self.robot_name(r);
        let (done, message) = match action {
            Action::AddMove => (
                self.edit(|e| e.duplicate_move(r, k)),
                format!("{name}: move {} added, a copy of move {}", k + 2, k + 1),
            ),
            Action::AddWait => (
                self.edit(|e| e.insert_wait(r, k, 5)),
                format!("{name}: a wait of 5 samples added as move {}", k + 1),
            ),
            _ => (
                self.edit(|e| e.remove_move(r, k)),
                format!("{name}: move {} removed", k + 1),
            ),
        };
        if done {
            self.message = Some(message);
            self.select_move(r, k);
        }
    }

    /// Moves the selected move one place earlier or later; the selection follows it.
    pub(in crate::tui) fn reorder_move(&mut self, earlier: bool) {
        let Some((r, k)) = self.selected_move() else {
            return;
        };
        let (first, to) = if earlier {
            if k == 0 {
                self.message = Some("this is the first move already".to_string());
                return;
            }
            (k - 1, k - 1)
        } else {
            (k, k + 1)
        };
        let name = self.robot_name(r);
        if self.edit(|e| e.swap_moves(r, first)) {
            self.message = Some(format!("{name}: move {} is now move {}", k + 1, to + 1));
            self.select_move(r, to);
        }
    }

    /// Selects the first form row of robot `r`'s move `k` (or its last move's).
    pub(in crate::tui) fn select_move(&mut self, r: usize, k: usize) {
        let Some(editor) = &self.editor else { return };
        let fields = editor.fields();
        let row = fields
            .iter()
            .position(|f| f.id.move_of() == Some((r, k)))
            .or_else(|| {
                fields
                    .iter()
                    .rposition(|f| f.id.move_of().is_some_and(|m| m.0 == r))
            });
        if let Some(row) = row {
            self.selected = row;
        }
    }

    pub(in crate::tui) fn update_quit_request(&mut self) {
        // Ctrl-C while typing or asked: the same unsaved-changes question as a plain quit.
        if self.dirty() {
            self.mode = Mode::Question(Question::QuitUnsaved);
        } else {
            self.should_quit = true;
        }
    }

    pub(in crate::tui) fn ask_save_path(&mut self) {
        if self.editor.is_none() {
            self.message = Some("this scenario is read-only here".to_string());
            return;
        }
        let suggestion = self
            .editor
            .as_ref()
            .and_then(|e| e.path().map(|p| p.display().to_string()))
            .unwrap_or_else(|| "scenario.toml".to_string());
        self.mode = Mode::Typing {
            purpose: Typing::SavePath,
            line: crate::tui::line_edit::LineEdit::selected(&suggestion),
        };
    }

    pub(in crate::tui) fn save_own(&mut self, force: bool) {
        let Some(editor) = self.editor.as_mut() else {
            self.message = Some("this scenario is read-only here".to_string());
            return;
        };
        let result = editor.save(force);
        self.after_save(result, None);
    }

    pub(in crate::tui) fn save_as(&mut self, path: PathBuf, force: bool) {
        let Some(editor) = self.editor.as_mut() else {
            return;
        };
        let result = editor.save_as(&path, force);
        self.after_save(result, Some(path));
    }

    pub(in crate::tui) fn after_save(
        &mut self,
        result: Result<PathBuf, SaveError>,
        target: Option<PathBuf>,
    ) {
        match result {
            Ok(path) => {
                self.message = Some(format!("saved {}", path.display()));
                if let Some(editor) = &self.editor {
                    self.scenario.source = editor.scenario().source.clone();
                }
                if self.quit_after_save {
                    self.should_quit = true;
                }
            }
            Err(SaveError::NoPath) => self.ask_save_path(),
            Err(
                e @ (SaveError::ChangedOnDisk { .. }
                | SaveError::Exists { .. }
                | SaveError::ReadOnly { .. }
                | SaveError::Deleted { .. }),
            ) => {
                self.mode = Mode::Question(Question::Overwrite {
                    path: target,
                    reason: e.to_string(),
                });
            }
            Err(e) => {
                self.quit_after_save = false;
                self.message = Some(e.to_string());
            }
        }
    }

    pub(in crate::tui) fn new_scenario(&mut self) {
        match Editor::from_template() {
            Ok(editor) => {
                self.editor = Some(editor);
                self.delay_applied = false;
                self.sample = 0;
                self.selected = 0;
                self.sync_from_editor();
                self.message = Some("new scenario from the template; save it with ^S".to_string());
            }
            Err(e) => self.message = Some(e.to_string()),
        }
    }

    pub(in crate::tui) fn robot_name(&self, r: usize) -> String {
        self.scenario
            .robots
            .get(r)
            .map_or_else(|| format!("robot {}", r + 1), |x| x.name.clone())
    }
}
