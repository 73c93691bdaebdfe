//! The [`Editor`]: a scenario document changed one validated step at a time.
//!
//! Undo and redo store changes, not documents: each step is the one span of text that changed
//! (what was there before and what is there after), so a one-number edit of a 50 MB scenario
//! costs a few bytes. The history keeps at most [`HISTORY_LIMIT`] steps and at most
//! [`HISTORY_BYTES`] of changed text; past either, the oldest steps are dropped (the newest is
//! always kept) and [`Editor::history_note`] says how many.
//!
//! A file's byte-order mark and CRLF line endings are kept: the document is edited with LF
//! and written back as it was.

mod moves;

use std::collections::VecDeque;
use std::path::{Component, Path, PathBuf};

use toml_edit::{Array, DocumentMut, Item, TableLike, Value};

use crate::edit::field::{Field, FieldId, FieldKind, fields};
use crate::edit::save::{OnDisk, SaveError, SaveLock, on_disk, real_path, write_atomically};
use crate::edit::template::TEMPLATE_TOML;
use crate::input::error::InputError;
use crate::input::file_read::read_text;
use crate::input::model::builtin::{BUILTIN_MODELS, builtin_model};
use crate::input::motion::Motion;
use crate::input::scenario::Scenario;
use crate::input::scenario::builtin::DEFAULT_SCENARIO_TOML;
use crate::input::scenario::validate::{parse_scenario_in, same_name};

/// Undo keeps at most this many steps.
pub const HISTORY_LIMIT: usize = 500;

/// Undo and redo together keep at most this much changed text, in bytes (64 MiB).
pub const HISTORY_BYTES: usize = 64 * 1024 * 1024;

/// Why an edit was refused. The document and the scenario are unchanged.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum EditError {
    /// The typed text is not a value of the field's kind.
    #[error("'{text}' is not {expected}")]
    NotAValue { text: String, expected: String },
    /// The value is outside the field's range.
    #[error("{value} is out of range for {field}: {min} to {max}")]
    OutOfRange {
        field: String,
        value: String,
        min: String,
        max: String,
    },
    /// The changed scenario does not validate.
    #[error("refused: {0}")]
    Invalid(String),
    /// The file's layout does not allow this edit.
    #[error("cannot edit this: {0}")]
    Unsupported(String),
}

/// One change of the document's text: at byte `at`, `before` was replaced by `after`.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Patch {
    at: usize,
    before: String,
    after: String,
}

impl Patch {
    /// The one span where `old` and `new` differ (common prefix and suffix left out).
    fn between(old: &str, new: &str) -> Self {
        let (a, b) = (old.as_bytes(), new.as_bytes());
        let mut prefix = a.iter().zip(b).take_while(|(x, y)| x == y).count();
        while !(old.is_char_boundary(prefix) && new.is_char_boundary(prefix)) {
            prefix -= 1;
        }
        let room = a.len().min(b.len()) - prefix;
        let mut suffix = a
            .iter()
            .rev()
            .zip(b.iter().rev())
            .take(room)
            .take_while(|(x, y)| x == y)
            .count();
        while !(old.is_char_boundary(a.len() - suffix) && new.is_char_boundary(b.len() - suffix)) {
            suffix -= 1;
        }
        Self {
            at: prefix,
            before: old
                .get(prefix..a.len() - suffix)
                .unwrap_or_default()
                .to_string(),
            after: new
                .get(prefix..b.len() - suffix)
                .unwrap_or_default()
                .to_string(),
        }
    }

    /// `text` with the change undone, if `text` holds the change's result where expected.
    fn revert(&self, text: &str) -> Option<String> {
        let end = self.at.checked_add(self.after.len())?;
        if text.get(self.at..end)? != self.after {
            return None;
        }
        let mut out = String::with_capacity(text.len() - self.after.len() + self.before.len());
        out.push_str(text.get(..self.at)?);
        out.push_str(&self.before);
        out.push_str(text.get(end..)?);
        Some(out)
    }

    fn inverse(&self) -> Self {
        Self {
            at: self.at,
            before: self.after.clone(),
            after: self.before.clone(),
        }
    }

    fn bytes(&self) -> usize {
        self.before.len() + self.after.len() + std::mem::size_of::<Self>()
    }
}

/// One undo or redo step: the change, and the file that the relative paths of the text it
/// returns to are relative to (a save-as into another folder rewrites them; see
/// [`Editor::save_as`]).
#[derive(Debug, Clone)]
struct Step {
    patch: Patch,
    base: Option<PathBuf>,
}

/// How the file on disk writes its text: the document itself is kept without a byte-order mark
/// and with LF line endings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Style {
    bom: bool,
    crlf: bool,
}

impl Style {
    /// The style of `text`, and the text as the document keeps it. CRLF is converted only when
    /// every line ends so; a file with mixed endings is kept byte for byte as it is.
    fn of(text: &str) -> (Self, String) {
        let (bom, body) = match text.strip_prefix('\u{feff}') {
            Some(body) => (true, body),
            None => (false, text),
        };
        let lines = body.matches('\n').count();
        let crlf = lines > 0 && body.matches("\r\n").count() == lines;
        let body = if crlf {
            body.replace("\r\n", "\n")
        } else {
            body.to_string()
        };
        (Self { bom, crlf }, body)
    }

    /// The document's text as the file writes it.
    fn apply(self, text: &str) -> String {
        let mut out = String::with_capacity(text.len() + text.len() / 32 + 3);
        if self.bom {
            out.push('\u{feff}');
        }
        if self.crlf {
            out.push_str(&text.replace('\n', "\r\n"));
        } else {
            out.push_str(text);
        }
        out
    }
}

/// A scenario being edited: its TOML document (comments and layout kept) and the validated
/// scenario it describes, which always agree.
#[derive(Debug, Clone)]
pub struct Editor {
    doc: DocumentMut,
    /// The document's text, kept in step with `doc`.
    text: String,
    scenario: Scenario,
    path: Option<PathBuf>,
    /// The file that the document's relative model and CSV paths are relative to: `path`,
    /// except after undoing back past a save-as into another folder.
    base: Option<PathBuf>,
    style: Style,
    saved_text: String,
    saved_fields: Vec<Field>,
    /// The file's exact text as last read or written.
    disk_text: Option<String>,
    undo: VecDeque<Step>,
    redo: Vec<Step>,
    history_bytes: usize,
    dropped: usize,
    dropped_reported: usize,
}

/// The motion kinds the form's motion field steps through, in order.
pub const MOTION_KINDS: [&str; 3] = ["cubic", "polynomial", "programme"];

/// The name used for messages and relative paths before a scenario has a file.
const UNSAVED_LABEL: &str = "untitled.toml";

impl Editor {
    /// Opens a scenario file for editing.
    ///
    /// # Errors
    /// The file's [`InputError`].
    pub fn open(path: &Path) -> Result<Self, InputError> {
        let text = read_text(path)?;
        let mut editor = Self::from_text(&text, Some(path.to_path_buf()))?;
        editor.disk_text = Some(text);
        Ok(editor)
    }

    /// The built-in default scenario, which has no file yet.
    ///
    /// # Errors
    /// Only if the embedded file were broken.
    pub fn builtin() -> Result<Self, InputError> {
        Self::from_text(DEFAULT_SCENARIO_TOML, None)
    }

    /// A new scenario from the built-in template, with no file yet.
    ///
    /// # Errors
    /// Only if the embedded template were broken.
    pub fn from_template() -> Result<Self, InputError> {
        Self::from_text(TEMPLATE_TOML, None)
    }

    /// A scenario from text; `path` is where it will be saved.
    ///
    /// # Errors
    /// Syntax or validation errors of the text.
    pub fn from_text(text: &str, path: Option<PathBuf>) -> Result<Self, InputError> {
        let label = path.clone().unwrap_or_else(|| PathBuf::from(UNSAVED_LABEL));
        let (style, text) = Style::of(text);
        let mut scenario = parse_scenario_in(&label, &label, &text)?;
        scenario.source.clone_from(&path);
        let doc: DocumentMut =
            text.parse()
                .map_err(|e: toml_edit::TomlError| InputError::Syntax {
                    file: label.clone(),
                    location: None,
                    message: e.to_string(),
                })?;
        let saved_fields = fields(&scenario);
        // The document's own text is what is compared and saved from now on.
        let text = doc.to_string();
        Ok(Self {
            doc,
            saved_text: text.clone(),
            text,
            scenario,
            base: path.clone(),
            path,
            style,
            saved_fields,
            disk_text: None,
            undo: VecDeque::new(),
            redo: Vec::new(),
            history_bytes: 0,
            dropped: 0,
            dropped_reported: 0,
        })
    }

    /// The validated scenario.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The document's text (LF line endings, no byte-order mark; the file keeps its own).
    #[must_use]
    pub fn text(&self) -> String {
        self.text.clone()
    }

    /// The text exactly as saving writes it: with the file's byte-order mark and line endings.
    #[must_use]
    pub fn file_text(&self) -> String {
        self.style.apply(&self.text)
    }

    /// Where it saves to, if it has a file.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Whether there are unsaved changes.
    #[must_use]
    pub fn dirty(&self) -> bool {
        self.text != self.saved_text
    }

    /// The form's fields.
    #[must_use]
    pub fn fields(&self) -> Vec<Field> {
        fields(&self.scenario)
    }

    /// Whether a field differs from the last loaded or saved version.
    #[must_use]
    pub fn changed(&self, field: &Field) -> bool {
        self.saved_fields
            .iter()
            .find(|f| f.id == field.id)
            .is_none_or(|f| f.value != field.value)
    }

    /// Steps available to undo and redo.
    #[must_use]
    pub fn history(&self) -> (usize, usize) {
        (self.undo.len(), self.redo.len())
    }

    /// Bytes of changed text the undo and redo steps hold.
    #[must_use]
    pub fn history_bytes(&self) -> usize {
        self.history_bytes
    }

    /// How many of the oldest undo steps were dropped to stay within [`HISTORY_LIMIT`] steps
    /// and [`HISTORY_BYTES`].
    #[must_use]
    pub fn dropped_steps(&self) -> usize {
        self.dropped
    }

    /// [`Editor::history_note`] once per change of it: Some right after steps were dropped,
    /// None until more are. For the app to show after an edit.
    pub fn take_history_note(&mut self) -> Option<String> {
        if self.dropped == self.dropped_reported {
            return None;
        }
        self.dropped_reported = self.dropped;
        self.history_note()
    }

    /// A sentence for the user once old steps were dropped, else None.
    #[must_use]
    pub fn history_note(&self) -> Option<String> {
        (self.dropped > 0).then(|| {
            let what = if self.dropped == 1 {
                "the oldest undo step was dropped".to_string()
            } else {
                format!("the oldest {} undo steps were dropped", self.dropped)
            };
            format!(
                "{what} to keep the history within {HISTORY_LIMIT} steps and {} MiB",
                HISTORY_BYTES / (1024 * 1024)
            )
        })
    }

    fn label(&self) -> PathBuf {
        self.path
            .clone()
            .unwrap_or_else(|| PathBuf::from(UNSAVED_LABEL))
    }

    fn parse_at(&self, text: &str, base: Option<&Path>) -> Result<Scenario, InputError> {
        let label = self.label();
        let base = base.map_or_else(|| label.clone(), Path::to_path_buf);
        let mut s = parse_scenario_in(&label, &base, text)?;
        s.source.clone_from(&self.path);
        Ok(s)
    }

    fn parse(&self, text: &str) -> Result<Scenario, InputError> {
        self.parse_at(text, self.base.as_deref())
    }

    /// Applies a change to the document, keeps it only if the result validates.
    fn apply(
        &mut self,
        change: impl FnOnce(&mut DocumentMut) -> Result<(), EditError>,
    ) -> Result<(), EditError> {
        let mut doc = self.doc.clone();
        change(&mut doc)?;
        let after = doc.to_string();
        if after == self.text {
            return Ok(());
        }
        let scenario = self
            .parse(&after)
            .map_err(|e| EditError::Invalid(e.to_string()))?;
        self.commit(doc, after, scenario, self.base.clone());
        Ok(())
    }

    /// Makes `doc` (with its `text` and `scenario`) the current state, as one undo step.
    fn commit(
        &mut self,
        doc: DocumentMut,
        text: String,
        scenario: Scenario,
        base: Option<PathBuf>,
    ) {
        let step = Step {
            patch: Patch::between(&self.text, &text),
            base: self.base.clone(),
        };
        self.doc = doc;
        self.text = text;
        self.scenario = scenario;
        self.base = base;
        for undone in self.redo.drain(..) {
            self.history_bytes -= undone.patch.bytes();
        }
        self.history_bytes += step.patch.bytes();
        self.undo.push_back(step);
        self.trim_history();
    }

    /// Drops the oldest undo steps past the step or byte budget; the newest is always kept.
    fn trim_history(&mut self) {
        while self.undo.len() > 1
            && (self.undo.len() > HISTORY_LIMIT || self.history_bytes > HISTORY_BYTES)
        {
            if let Some(old) = self.undo.pop_front() {
                self.history_bytes -= old.patch.bytes();
                self.dropped += 1;
            }
        }
    }

    /// Goes back one change. Returns false when there is nothing to undo.
    pub fn undo(&mut self) -> bool {
        self.travel(true)
    }

    /// Goes forward one undone change. Returns false when there is nothing to redo.
    pub fn redo(&mut self) -> bool {
        self.travel(false)
    }

    fn travel(&mut self, back: bool) -> bool {
        let popped = if back {
            self.undo.pop_back()
        } else {
            self.redo.pop()
        };
        let Some(step) = popped else { return false };
        let restored = step.patch.revert(&self.text).and_then(|text| {
            let doc = text.parse::<DocumentMut>().ok()?;
            let scenario = self.parse_at(&text, step.base.as_deref()).ok()?;
            Some((doc, text, scenario))
        });
        let Some((doc, text, scenario)) = restored else {
            // A referenced file changed since; keep the step so nothing is lost.
            if back {
                self.undo.push_back(step);
            } else {
                self.redo.push(step);
            }
            return false;
        };
        let inverse = Step {
            patch: step.patch.inverse(),
            base: self.base.clone(),
        };
        if back {
            self.redo.push(inverse);
        } else {
            self.undo.push_back(inverse);
        }
        self.doc = doc;
        self.text = text;
        self.scenario = scenario;
        self.base = step.base;
        true
    }

    /// Sets a field from typed text.
    ///
    /// # Errors
    /// Text that is not a value of the field's kind, out of range, or a scenario that does not
    /// validate (for example a model or CSV file that does not exist).
    pub fn set_text(&mut self, id: FieldId, text: &str) -> Result<(), EditError> {
        let field = self.field(id)?;
        let text = text.trim();
        // The delayed robot is a number, a robot name or `auto`, as in the file.
        if id == FieldId::DelayedRobot && text.parse::<i64>().is_err() {
            let named = self.scenario.robots.iter().any(|r| r.name == text);
            if text == "auto" || named {
                return self.write(id, Value::from(text));
            }
            return Err(EditError::NotAValue {
                text: text.into(),
                expected: "a robot number, a robot name or 'auto'".into(),
            });
        }
        if matches!(id, FieldId::MotionKind(_)) {
            return self.set_motion_kind(id, text);
        }
        match field.kind {
            FieldKind::Model => self.set_model(id, text),
            FieldKind::Text => {
                if text.is_empty() {
                    return Err(EditError::NotAValue {
                        text: text.into(),
                        expected: "a non-empty text".into(),
                    });
                }
                self.write(id, Value::from(text))
            }
            FieldKind::Integer { min, max, .. } => {
                let v: i64 = text.parse().map_err(|_| EditError::NotAValue {
                    text: text.into(),
                    expected: "a whole number".into(),
                })?;
                if v < min || v > max {
                    return Err(EditError::OutOfRange {
                        field: field.label,
                        value: v.to_string(),
                        min: min.to_string(),
                        max: max.to_string(),
                    });
                }
                self.write(id, Value::from(v))
            }
            FieldKind::Number { min, max, .. } => {
                let v: f64 = text.parse().map_err(|_| EditError::NotAValue {
                    text: text.into(),
                    expected: "a number".into(),
                })?;
                if !v.is_finite() {
                    return Err(EditError::NotAValue {
                        text: text.into(),
                        expected: "a finite number".into(),
                    });
                }
                if v < min || v > max {
                    return Err(EditError::OutOfRange {
                        field: field.label,
                        value: text.into(),
                        min: fmt(min),
                        max: fmt(max),
                    });
                }
                self.write(id, Value::from(v))
            }
            FieldKind::Choice => self.set_motion_kind(id, text),
        }
    }

    /// Sets robot `r`'s model: a built-in model's name in any case (written as the built-in
    /// spells it), or a model file's path. A built-in model with another number of joints
    /// than the motion's resizes the motion's poses (new joints at 0°, extra ones dropped),
    /// in the same undo step; a CSV motion cannot be resized and is refused.
    fn set_model(&mut self, id: FieldId, text: &str) -> Result<(), EditError> {
        let FieldId::RobotModel(r) = id else {
            return Err(EditError::Unsupported("not a model field".into()));
        };
        let text = text.trim();
        if text.is_empty() {
            return Err(EditError::NotAValue {
                text: text.into(),
                expected: format!(
                    "a built-in model ({}) or a model file's path",
                    BUILTIN_MODELS.join(", ")
                ),
            });
        }
        let builtin = BUILTIN_MODELS
            .iter()
            .find(|m| m.eq_ignore_ascii_case(text))
            .copied();
        let name = builtin.unwrap_or(text).to_string();
        let joints = builtin
            .and_then(builtin_model)
            .and_then(Result::ok)
            .map(|m| m.joints.len());
        let now = self.scenario.robots.get(r).map_or(0, |x| x.motion.joints());
        self.apply(move |doc| {
            if let Some(n) = joints
                && n != now
            {
                resize_poses(motion_table(doc, r)?, n);
            }
            set_item(robot_key(doc, r, "model")?, Value::from(name.as_str()));
            Ok(())
        })
    }

    /// Moves a field by one small or large step up (`up`) or down.
    ///
    /// # Errors
    /// A step past the field's range, or a result that does not validate.
    pub fn step(&mut self, id: FieldId, up: bool, large: bool) -> Result<(), EditError> {
        let field = self.field(id)?;
        // The delayed robot steps through auto, 1, …, n and round again.
        if id == FieldId::DelayedRobot {
            let n = self.scenario.robots.len();
            let current = field.value.parse::<usize>().unwrap_or(0).min(n);
            let next = if up {
                (current + 1) % (n + 1)
            } else {
                (current + n) % (n + 1)
            };
            let text = if next == 0 {
                "auto".to_string()
            } else {
                next.to_string()
            };
            return self.set_text(id, &text);
        }
        match field.kind {
            FieldKind::Text => Err(EditError::Unsupported(format!(
                "{} is text; press Enter to type it",
                field.label
            ))),
            FieldKind::Integer {
                step,
                large: big,
                min,
                max,
            } => {
                let current: i64 = field.value.parse().unwrap_or(min);
                let delta = if large { big } else { step };
                let next = if up {
                    current.saturating_add(delta)
                } else {
                    current.saturating_sub(delta)
                }
                .clamp(min, max);
                self.set_text(id, &next.to_string())
            }
            FieldKind::Number {
                step,
                large: big,
                min,
                max,
            } => {
                let current: f64 = field.value.parse().unwrap_or(0.0);
                let delta = if large { big } else { step };
                let next = if up { current + delta } else { current - delta };
                // Round away the binary noise of repeated decimal steps.
                let next = (next / step).round() * step;
                self.set_text(id, &fmt(next.clamp(min, max)))
            }
            FieldKind::Choice => {
                // cubic → polynomial → programme → cubic (up), the other way down; a CSV
                // motion steps to the cubic between its ends.
                let at = MOTION_KINDS.iter().position(|k| *k == field.value);
                let next = match at {
                    Some(i) if up => MOTION_KINDS[(i + 1) % MOTION_KINDS.len()],
                    Some(i) => MOTION_KINDS[(i + MOTION_KINDS.len() - 1) % MOTION_KINDS.len()],
                    None => "cubic",
                };
                self.set_motion_kind(id, next)
            }
            FieldKind::Model => {
                // Through the built-in models and round again; a model file steps to the first
                // (or, down, the last) built-in model.
                let n = BUILTIN_MODELS.len();
                let at = BUILTIN_MODELS
                    .iter()
                    .position(|m| m.eq_ignore_ascii_case(field.value.trim()));
                let next = match at {
                    Some(i) if up => (i + 1) % n,
                    Some(i) => (i + n - 1) % n,
                    None if up => 0,
                    None => n - 1,
                };
                let name = BUILTIN_MODELS.get(next).copied().unwrap_or("puma560");
                self.set_model(id, name)
            }
        }
    }

    fn field(&self, id: FieldId) -> Result<Field, EditError> {
        self.fields()
            .into_iter()
            .find(|f| f.id == id)
            .ok_or_else(|| {
                EditError::Unsupported(format!("{id:?} is not a field of this scenario"))
            })
    }

    /// Writes one value into the document at the field's place.
    fn write(&mut self, id: FieldId, value: Value) -> Result<(), EditError> {
        match id {
            FieldId::MoveSamples(r, k) => {
                let n = value
                    .as_integer()
                    .and_then(|n| usize::try_from(n).ok())
                    .ok_or_else(|| EditError::NotAValue {
                        text: value.to_string(),
                        expected: "a whole number of samples".into(),
                    })?;
                return self.set_move_samples(r, k, n);
            }
            FieldId::MoveTarget(r, k, j) => {
                let v = value.as_float().ok_or_else(|| EditError::NotAValue {
                    text: value.to_string(),
                    expected: "an angle in degrees".into(),
                })?;
                let mut pose = self.move_target(r, k)?;
                let slot = pose.get_mut(j).ok_or_else(|| {
                    EditError::Unsupported(format!("move {} has no joint {}", k + 1, j + 1))
                })?;
                *slot = v;
                return self.set_move_target(r, k, &pose);
            }
            _ => {}
        }
        self.apply(|doc| {
            let slot = match id {
                FieldId::Name => top(doc, "name"),
                FieldId::Samples => top(doc, "samples"),
                FieldId::Margin => top(doc, "margin_mm"),
                FieldId::DelayedRobot => top(doc, "delayed_robot"),
                FieldId::MaxDelay => top(doc, "max_delay"),
                FieldId::Substeps => top(doc, "substeps"),
                FieldId::RobotName(r) => robot_key(doc, r, "name")?,
                FieldId::RobotModel(r) => robot_key(doc, r, "model")?,
                FieldId::Yaw(r) => robot_key(doc, r, "base_yaw_deg")?,
                FieldId::Base(r, axis) => {
                    return set_in_array(robot_key(doc, r, "base_mm")?, axis, value);
                }
                FieldId::From(r, j) => {
                    return set_in_array(motion_key(doc, r, "from_deg")?, j, value);
                }
                FieldId::To(r, j) => return set_in_array(motion_key(doc, r, "to_deg")?, j, value),
                FieldId::Coefficient(r, j, k) => {
                    let rows = motion_key(doc, r, "coefficients")?;
                    let row = rows
                        .as_array_mut()
                        .and_then(|a| a.get_mut(j))
                        .and_then(Value::as_array_mut)
                        .ok_or_else(|| {
                            EditError::Unsupported("coefficients are not rows of numbers".into())
                        })?;
                    return set_value_in(row, k, value);
                }
                FieldId::Csv(r) => motion_key(doc, r, "csv")?,
                FieldId::MotionKind(_) => {
                    return Err(EditError::Unsupported("use set_motion_kind".into()));
                }
                FieldId::MoveSamples(..) | FieldId::MoveTarget(..) => {
                    return Err(EditError::Unsupported(
                        "a move's field is written above".into(),
                    ));
                }
            };
            set_item(slot, value);
            Ok(())
        })
    }

    /// Changes a robot's motion kind, converting the motion so it stays the same where it can.
    ///
    /// `cubic` ↔ `polynomial` is exact for a rest-to-rest cubic; a general polynomial becomes the
    /// rest-to-rest cubic between its start and end poses. A cubic (or a rest-to-rest
    /// polynomial) becomes a `programme` of one cubic move over the same samples, exactly; a
    /// programme goes back only when that loses nothing: one cubic move (no waits) over the
    /// scenario's T. `samples FILE` switches to a CSV. The kind may be typed in any case, and
    /// `program` is `programme`.
    fn set_motion_kind(&mut self, id: FieldId, text: &str) -> Result<(), EditError> {
        let FieldId::MotionKind(r) = id else {
            return Err(EditError::Unsupported("not a motion kind field".into()));
        };
        let Some(robot) = self.scenario.robots.get(r) else {
            return Err(EditError::Unsupported(format!(
                "there is no robot {}",
                r + 1
            )));
        };
        let motion = robot.motion.clone();
        let name = robot.name.clone();
        let samples = self.scenario.samples;
        let mut words = text.split_whitespace();
        let kind = words.next().unwrap_or("").to_lowercase();
        let kind = match kind.as_str() {
            "program" => "programme".to_string(),
            _ => kind,
        };
        let rest: Vec<&str> = words.collect();
        if kind == motion.kind_name() && kind != "samples" {
            return Ok(());
        }
        let new = match kind.as_str() {
            "cubic" | "polynomial" => {
                if let Motion::Programme(p) = &motion {
                    one_move_programme(p, &name, &kind, samples)?;
                }
                if kind == "cubic" {
                    NewMotion::Cubic {
                        from: motion.start_deg().as_slice().to_vec(),
                        to: motion.end_deg().as_slice().to_vec(),
                    }
                } else {
                    NewMotion::Polynomial(match &motion {
                        Motion::Polynomial { coefficients, .. } => coefficients.clone(),
                        other => other
                            .rest_to_rest_over(other.duration().max(1))
                            .coefficients()
                            .unwrap_or_default(),
                    })
                }
            }
            "programme" => {
                match &motion {
                    Motion::Samples { .. } => {
                        return Err(EditError::Invalid(format!(
                            "{name}'s motion is read from a CSV, whose rows a programme cannot \
                             hold; make it a cubic first (the rest-to-rest move between the \
                             CSV's ends), then a programme"
                        )));
                    }
                    Motion::Polynomial { .. } if !rest_to_rest(&motion) => {
                        return Err(EditError::Invalid(format!(
                            "{name}'s polynomial is not a rest-to-rest cubic, so a programme \
                             move cannot follow it exactly; make it a cubic first (the same \
                             start and end poses, at rest at both), then a programme"
                        )));
                    }
                    _ => {}
                }
                NewMotion::Programme {
                    from: motion.start_deg().as_slice().to_vec(),
                    to: motion.end_deg().as_slice().to_vec(),
                    samples: motion.duration().max(1),
                }
            }
            "samples" => {
                let path = rest.join(" ");
                if path.is_empty() {
                    return Err(EditError::NotAValue {
                        text: kind,
                        expected: "'samples FILE' with the CSV's path".into(),
                    });
                }
                NewMotion::Samples(path)
            }
            other => {
                return Err(EditError::NotAValue {
                    text: other.into(),
                    expected: "'cubic', 'polynomial', 'programme' or 'samples FILE'".into(),
                });
            }
        };
        // A cubic or polynomial takes its duration from the scenario's samples; a file that
        // leaves samples out (every motion timed by itself) gets it written, as the T it
        // already has (so T, max_delay's default and the other motions stay as they are).
        let needs_samples = matches!(new, NewMotion::Cubic { .. } | NewMotion::Polynomial(_));
        let kind_name = new.kind();
        let table = move |doc: &mut DocumentMut| -> Result<(), EditError> {
            if needs_samples && !doc.contains_key("samples") {
                let n = i64::try_from(samples).unwrap_or(i64::MAX);
                set_item(top(doc, "samples"), Value::from(n));
            }
            let motion_table = motion_table(doc, r)?;
            for key in [
                "from_deg",
                "to_deg",
                "coefficients",
                "csv",
                "moves",
                "time_column",
                "rest_speed_deg_s",
            ] {
                motion_table.remove(key);
            }
            match new {
                NewMotion::Cubic { from, to } => {
                    motion_table.insert("from_deg", Item::Value(pose_array(&from)));
                    motion_table.insert("to_deg", Item::Value(pose_array(&to)));
                }
                NewMotion::Polynomial(coefficients) => {
                    let mut rows = Array::new();
                    for c in coefficients {
                        let mut row = Array::new();
                        for v in c {
                            row.push(v);
                        }
                        let mut value = Value::Array(row);
                        value.decor_mut().set_prefix("\n  ");
                        rows.push_formatted(value);
                    }
                    rows.set_trailing("\n");
                    rows.set_trailing_comma(true);
                    motion_table.insert("coefficients", Item::Value(Value::Array(rows)));
                }
                NewMotion::Programme { from, to, samples } => {
                    motion_table.insert("from_deg", Item::Value(pose_array(&from)));
                    let mut step = toml_edit::InlineTable::new();
                    step.insert("to_deg", pose_array(&to));
                    step.insert(
                        "samples",
                        Value::from(i64::try_from(samples).unwrap_or(i64::MAX)),
                    );
                    let mut value = Value::InlineTable(step);
                    value.decor_mut().set_prefix("\n  ");
                    let mut moves = Array::new();
                    moves.push_formatted(value);
                    moves.set_trailing("\n");
                    moves.set_trailing_comma(true);
                    motion_table.insert("moves", Item::Value(Value::Array(moves)));
                }
                NewMotion::Samples(path) => {
                    motion_table.insert("csv", Item::Value(Value::from(path)));
                }
            }
            if let Some(slot) = motion_table.get_mut("kind") {
                set_item(slot, Value::from(kind_name));
            } else {
                motion_table.insert("kind", Item::Value(Value::from(kind_name)));
            }
            Ok(())
        };
        self.apply(table)
    }

    /// Adds a copy of robot `r`, 1500 mm further along y, named uniquely.
    ///
    /// # Errors
    /// A robot that does not exist, or a file whose robots are not `[[robot]]` tables.
    pub fn add_robot(&mut self, r: usize) -> Result<usize, EditError> {
        let names: Vec<String> = self
            .scenario
            .robots
            .iter()
            .map(|x| x.name.clone())
            .collect();
        let mut n = names.len() + 1;
        while names.iter().any(|x| same_name(x, &format!("robot {n}"))) {
            n += 1;
        }
        let new_name = format!("robot {n}");
        let base = self.scenario.robots.get(r).map(|x| x.base_mm);
        let Some(base) = base else {
            return Err(EditError::Unsupported(format!(
                "there is no robot {}",
                r + 1
            )));
        };
        self.apply(|doc| {
            let robots = robots(doc)?;
            let mut copy = robots
                .get(r)
                .cloned()
                .ok_or_else(|| EditError::Unsupported(format!("there is no robot {}", r + 1)))?;
            copy.insert("name", Item::Value(Value::from(new_name.as_str())));
            let mut base_array = Array::new();
            for v in [base.x, base.y + 1500.0, base.z] {
                base_array.push(v);
            }
            copy.insert("base_mm", Item::Value(Value::Array(base_array)));
            // The copy's tables keep the original's document positions; move them past every
            // existing table so the copy is written after the last robot, not inside it.
            let last = robots.iter().filter_map(max_position).max().unwrap_or(0);
            let by = last + 1 - copy.position().unwrap_or(0);
            shift_positions(&mut copy, by);
            robots.push(copy);
            Ok(())
        })?;
        Ok(self.scenario.robots.len() - 1)
    }

    /// Removes robot `r`; a scenario never drops below two robots.
    ///
    /// # Errors
    /// Removing one of the last two robots, or a robot that does not exist.
    pub fn remove_robot(&mut self, r: usize) -> Result<(), EditError> {
        let n = self.scenario.robots.len();
        if n <= 2 {
            return Err(EditError::Invalid(
                "a scenario needs at least two robots".into(),
            ));
        }
        if r >= n {
            return Err(EditError::Unsupported(format!(
                "there is no robot {}",
                r + 1
            )));
        }
        let delayed = self.scenario.delayed_robot.fixed().unwrap_or(usize::MAX);
        let removed_name = self.scenario.robots[r].name.clone();
        self.apply(|doc| {
            robots(doc)?.remove(r);
            // Keep delayed_robot pointing at the same robot, or at a valid one.
            if let Some(item) = doc.get_mut("delayed_robot") {
                let new = if delayed == r {
                    (n - 2).min(r)
                } else if delayed > r {
                    delayed - 1
                } else {
                    delayed
                };
                let by_name = item.as_str().is_some_and(|s| s == removed_name);
                if item.as_integer().is_some() || by_name {
                    set_item(item, Value::from(i64::try_from(new + 1).unwrap_or(1)));
                }
            }
            Ok(())
        })
    }

    /// Saves to the scenario's own file (through a symbolic link to the real file).
    ///
    /// Under a lock on the file's folder (see [`SaveLock`]), the file on disk is compared with
    /// what was loaded or last saved, so a change by another program or another instance is
    /// never overwritten without asking, even when both save at the same moment.
    ///
    /// # Errors
    /// [`SaveError::NoPath`] without a file; unless `force`, [`SaveError::Deleted`] when the
    /// file is gone, [`SaveError::ReadOnly`] when it has no write permission,
    /// [`SaveError::ChangedOnDisk`] when someone else changed it; [`SaveError::Io`] when writing
    /// fails (the edits are kept).
    pub fn save(&mut self, force: bool) -> Result<PathBuf, SaveError> {
        let Some(path) = self.path.clone() else {
            return Err(SaveError::NoPath);
        };
        let real = real_path(&path);
        let _lock = SaveLock::acquire(&real)?;
        if !force {
            match on_disk(&real) {
                OnDisk::Missing if self.disk_text.is_some() => {
                    return Err(SaveError::Deleted { file: path });
                }
                OnDisk::Missing => {}
                OnDisk::File { text, read_only } => {
                    let changed = text != self.disk_text;
                    if read_only {
                        return Err(SaveError::ReadOnly {
                            file: path,
                            changed,
                        });
                    }
                    if changed {
                        return Err(SaveError::ChangedOnDisk { file: path });
                    }
                }
            }
        }
        self.write_to(&path)
    }

    /// Saves to a new path, which becomes the scenario's file. Relative model and CSV paths
    /// are rewritten relative to the new file's folder (absolute when the two folders share
    /// nothing but the root), so the saved file loads; the rewrite is one undo step.
    ///
    /// # Errors
    /// Unless `force`, [`SaveError::Exists`] for an existing file and [`SaveError::ReadOnly`]
    /// for a read-only one; [`SaveError::Io`] on failure.
    pub fn save_as(&mut self, path: &Path, force: bool) -> Result<PathBuf, SaveError> {
        let own = self.path.as_deref().map(real_path);
        let real = real_path(path);
        if own.as_deref() == Some(real.as_path()) {
            let result = self.save(force);
            if result.is_ok() {
                self.path = Some(path.to_path_buf());
            }
            return result;
        }
        let _lock = SaveLock::acquire(&real)?;
        if !force && let OnDisk::File { read_only, .. } = on_disk(&real) {
            return Err(if read_only {
                SaveError::ReadOnly {
                    file: path.to_path_buf(),
                    changed: false,
                }
            } else {
                SaveError::Exists {
                    file: path.to_path_buf(),
                }
            });
        }
        self.write_to(path)
    }

    /// Writes the document to `path` (relative paths rebased onto it first) and makes `path`
    /// the scenario's file. The caller holds the lock.
    fn write_to(&mut self, path: &Path) -> Result<PathBuf, SaveError> {
        let rebased = self.rebased_for(path);
        let text = rebased.as_ref().map_or(&self.text, |(_, text)| text);
        let file_text = self.style.apply(text);
        write_atomically(path, &file_text)?;
        self.path = Some(path.to_path_buf());
        if let Some((doc, text)) = rebased {
            let scenario = self.parse_at(&text, Some(path)).unwrap_or_else(|_| {
                let mut s = self.scenario.clone();
                s.source = Some(path.to_path_buf());
                s
            });
            self.commit(doc, text, scenario, Some(path.to_path_buf()));
        } else {
            self.base = Some(path.to_path_buf());
            if let Ok(scenario) = self.parse(&self.text) {
                self.scenario = scenario;
            } else {
                self.scenario.source = Some(path.to_path_buf());
            }
        }
        self.saved_text.clone_from(&self.text);
        self.disk_text = Some(file_text);
        self.saved_fields = self.fields();
        Ok(path.to_path_buf())
    }

    /// The document with every relative model, CSV and ROS 2 file path rewritten for a file at `target`,
    /// when any changes.
    fn rebased_for(&self, target: &Path) -> Option<(DocumentMut, String)> {
        let from = self
            .base
            .clone()
            .unwrap_or_else(|| PathBuf::from(UNSAVED_LABEL));
        let from_dir = absolute_folder(&from)?;
        let to_dir = absolute_folder(target)?;
        if from_dir == to_dir {
            return None;
        }
        let mut doc = self.doc.clone();
        let mut changed = false;
        let robots = doc
            .get_mut("robot")
            .and_then(Item::as_array_of_tables_mut)?;
        for robot in robots.iter_mut() {
            if let Some(item) = robot.get_mut("model")
                && let Some(model) = item.as_str()
                && builtin_model(model).is_none()
                && let Some(new) = rebase(model, &from_dir, &to_dir)
            {
                set_item(item, Value::from(new));
                changed = true;
            }
            // `csv` of a samples motion, `file` of a ROS 2 motion (bag or trajectory).
            for key in ["csv", "file"] {
                if let Some(item) = robot
                    .get_mut("motion")
                    .and_then(Item::as_table_like_mut)
                    .and_then(|m| m.get_mut(key))
                    && let Some(path) = item.as_str()
                    && let Some(new) = rebase(path, &from_dir, &to_dir)
                {
                    set_item(item, Value::from(new));
                    changed = true;
                }
            }
        }
        if !changed {
            return None;
        }
        let text = doc.to_string();
        Some((doc, text))
    }
}

/// The absolute, symlink-free folder of `file` (its parent must exist).
fn absolute_folder(file: &Path) -> Option<PathBuf> {
    let dir = match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::canonicalize(dir).ok()
}

/// `written` (relative to `from_dir`) as a path relative to `to_dir`; absolute when the two
/// folders share nothing but the root. None when `written` is absolute already.
fn rebase(written: &str, from_dir: &Path, to_dir: &Path) -> Option<String> {
    let p = Path::new(written);
    if p.is_absolute() {
        return None;
    }
    let joined = from_dir.join(p);
    let target = std::fs::canonicalize(&joined).unwrap_or(joined);
    let common = target
        .components()
        .zip(to_dir.components())
        .take_while(|(a, b)| a == b)
        .count();
    let shares_more_than_root = target
        .components()
        .take(common)
        .any(|c| matches!(c, Component::Normal(_)));
    if !shares_more_than_root {
        return target.to_str().map(str::to_string);
    }
    let mut out = PathBuf::new();
    for _ in to_dir.components().skip(common) {
        out.push("..");
    }
    for c in target.components().skip(common) {
        out.push(c);
    }
    // Written with `/` whatever the platform, like the files this crate ships.
    out.to_str().map(|s| s.replace('\\', "/"))
}

/// The largest document position of a table and its sub-tables.
fn max_position(table: &toml_edit::Table) -> Option<isize> {
    let own = table.position();
    let nested = table
        .iter()
        .filter_map(|(_, item)| item.as_table().and_then(max_position))
        .max();
    own.max(nested)
}

/// Moves a table and its sub-tables by `by` document positions.
fn shift_positions(table: &mut toml_edit::Table, by: isize) {
    if let Some(p) = table.position() {
        table.set_position(Some(p + by));
    }
    for (_, item) in table.iter_mut() {
        if let Some(t) = item.as_table_mut() {
            shift_positions(t, by);
        }
    }
}

fn fmt(x: f64) -> String {
    crate::kernel::format::format_number(x)
}

fn pose_array(pose: &[f64]) -> Value {
    let mut a = Array::new();
    for v in pose {
        a.push((v * 1e9).round() / 1e9);
    }
    Value::Array(a)
}

/// Replaces an item's value, keeping the comments and spacing around it.
fn set_item(item: &mut Item, value: Value) {
    let mut value = value;
    if let Some(old) = item.as_value() {
        *value.decor_mut() = old.decor().clone();
    } else {
        value.decor_mut().set_prefix(" ");
    }
    *item = Item::Value(value);
}

fn set_value_in(array: &mut Array, index: usize, value: Value) -> Result<(), EditError> {
    let Some(slot) = array.get_mut(index) else {
        return Err(EditError::Unsupported(format!(
            "the array has no element {}",
            index + 1
        )));
    };
    let mut value = value;
    *value.decor_mut() = slot.decor().clone();
    *slot = value;
    Ok(())
}

fn set_in_array(item: &mut Item, index: usize, value: Value) -> Result<(), EditError> {
    let array = item
        .as_array_mut()
        .ok_or_else(|| EditError::Unsupported("expected an array of numbers".into()))?;
    set_value_in(array, index, value)
}

/// The top-level item `key`, created (as an empty placeholder) when missing.
fn top<'a>(doc: &'a mut DocumentMut, key: &str) -> &'a mut Item {
    if !doc.contains_key(key) {
        // New keys go before the [[robot]] tables, like the ones the user wrote.
        doc.insert(key, Item::Value(Value::from(0)));
    }
    &mut doc[key]
}

fn robots(doc: &mut DocumentMut) -> Result<&mut toml_edit::ArrayOfTables, EditError> {
    doc.get_mut("robot")
        .and_then(Item::as_array_of_tables_mut)
        .ok_or_else(|| {
            EditError::Unsupported("robots must be written as [[robot]] tables to edit them".into())
        })
}

fn robot_key<'a>(doc: &'a mut DocumentMut, r: usize, key: &str) -> Result<&'a mut Item, EditError> {
    let table = robots(doc)?
        .get_mut(r)
        .ok_or_else(|| EditError::Unsupported(format!("there is no robot {}", r + 1)))?;
    if !table.contains_key(key) {
        table.insert(key, Item::Value(Value::from(0.0)));
    }
    table
        .get_mut(key)
        .ok_or_else(|| EditError::Unsupported(format!("no key {key}")))
}

fn motion_table(doc: &mut DocumentMut, r: usize) -> Result<&mut dyn TableLike, EditError> {
    robots(doc)?
        .get_mut(r)
        .and_then(|t| t.get_mut("motion"))
        .and_then(Item::as_table_like_mut)
        .ok_or_else(|| {
            EditError::Unsupported(format!("robot {} has no [robot.motion] table", r + 1))
        })
}

fn motion_key<'a>(
    doc: &'a mut DocumentMut,
    r: usize,
    key: &str,
) -> Result<&'a mut Item, EditError> {
    motion_table(doc, r)?
        .get_mut(key)
        .ok_or_else(|| EditError::Unsupported(format!("robot {}'s motion has no '{key}'", r + 1)))
}

/// A motion as [`Editor::set_motion_kind`] writes it.
enum NewMotion {
    Cubic {
        from: Vec<f64>,
        to: Vec<f64>,
    },
    Polynomial(Vec<[f64; 4]>),
    Programme {
        from: Vec<f64>,
        to: Vec<f64>,
        samples: usize,
    },
    Samples(String),
}

impl NewMotion {
    fn kind(&self) -> &'static str {
        match self {
            Self::Cubic { .. } => "cubic",
            Self::Polynomial(_) => "polynomial",
            Self::Programme { .. } => "programme",
            Self::Samples(_) => "samples",
        }
    }
}

/// Whether a programme is one cubic move (no wait) over `samples`, so that it becomes a cubic
/// or polynomial motion (whose duration is the scenario's T) without losing anything; else why
/// not, in words.
fn one_move_programme(
    p: &crate::input::motion::Programme,
    name: &str,
    kind: &str,
    samples: usize,
) -> Result<(), EditError> {
    use crate::input::motion::programme::{Move, Profile};
    let refuse = |why: String| {
        Err(EditError::Invalid(format!(
            "{name}'s programme stays a programme: {why}; a {kind} motion is one cubic move over \
             the scenario's T ({samples} samples)"
        )))
    };
    let moves = p.moves();
    let waits = moves
        .iter()
        .filter(|m| matches!(m, Move::Wait { .. }))
        .count();
    if moves.len() > 1 {
        let what = match waits {
            0 => String::new(),
            1 => " (one of them a wait)".to_string(),
            n => format!(" ({n} of them waits)"),
        };
        return refuse(format!(
            "it has {} moves{what}, which a {kind} would lose (x on a move's row removes one)",
            moves.len()
        ));
    }
    match moves.first() {
        Some(Move::To {
            samples: n,
            profile: Profile::Cubic,
            ..
        }) if *n == samples => Ok(()),
        Some(Move::To {
            samples: n,
            profile: Profile::Cubic,
            ..
        }) => refuse(format!(
            "its move takes {n} samples, not T = {samples} (set the move's samples to {samples} \
             first)"
        )),
        Some(Move::To { profile, .. }) => refuse(format!(
            "its move has the {} profile, not the cubic one",
            profile.name()
        )),
        Some(Move::Wait { .. }) => refuse("its only move is a wait".to_string()),
        Some(Move::Trapezoidal { .. }) => {
            refuse("its move is timed by speed and acceleration limits, not by samples".to_string())
        }
        None => refuse("it has no move".to_string()),
    }
}

/// Whether a motion is exactly the rest-to-rest cubic between its start and end poses over
/// its duration (to 1e-9 of each coefficient's size).
fn rest_to_rest(motion: &Motion) -> bool {
    let (Some(own), Some(cubic)) = (
        motion.coefficients(),
        motion
            .rest_to_rest_over(motion.duration().max(1))
            .coefficients(),
    ) else {
        return false;
    };
    own.len() == cubic.len()
        && own.iter().zip(&cubic).all(|(a, b)| {
            a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1.0))
        })
}

/// Every pose of a motion table resized to `n` joints: `from_deg`, `to_deg`, each move's
/// `to_deg` and each polynomial's rows (new joints at 0°, extra joints dropped).
fn resize_poses(motion: &mut dyn TableLike, n: usize) {
    let resize = |a: &mut Array, pad: &dyn Fn(&mut Array)| {
        while a.len() > n {
            a.remove(a.len() - 1);
        }
        while a.len() < n {
            pad(a);
        }
    };
    let zero = |a: &mut Array| a.push(0.0);
    for key in ["from_deg", "to_deg"] {
        if let Some(a) = motion.get_mut(key).and_then(Item::as_array_mut) {
            resize(a, &zero);
        }
    }
    if let Some(rows) = motion.get_mut("coefficients").and_then(Item::as_array_mut) {
        let zero_row = |a: &mut Array| {
            let mut row = Array::new();
            for _ in 0..4 {
                row.push(0.0);
            }
            let mut row = Value::Array(row);
            row.decor_mut().set_prefix("\n  ");
            a.push_formatted(row);
        };
        resize(rows, &zero_row);
    }
    if let Some(moves) = motion.get_mut("moves").and_then(Item::as_array_mut) {
        for m in moves.iter_mut() {
            if let Some(a) = m
                .as_inline_table_mut()
                .and_then(|t| t.get_mut("to_deg"))
                .and_then(Value::as_array_mut)
            {
                resize(a, &zero);
            }
        }
    }
}
