//! The [`Editor`]: a scenario document changed one validated step at a time.

use std::path::{Path, PathBuf};

use toml_edit::{Array, DocumentMut, Item, TableLike, Value};

use crate::edit::field::{Field, FieldId, FieldKind, fields};
use crate::edit::save::{SaveError, write_atomically};
use crate::edit::template::TEMPLATE_TOML;
use crate::error::{InputError, read_text};
use crate::model::JOINTS;
use crate::motion::Motion;
use crate::scenario::builtin::DEFAULT_SCENARIO_TOML;
use crate::scenario::{Scenario, parse_scenario};

/// Undo keeps at least this many steps.
pub const HISTORY_LIMIT: usize = 500;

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

/// A scenario being edited: its TOML document (comments and layout kept) and the validated
/// scenario it describes, which always agree.
#[derive(Debug, Clone)]
pub struct Editor {
    doc: DocumentMut,
    scenario: Scenario,
    path: Option<PathBuf>,
    saved_text: String,
    saved_fields: Vec<Field>,
    disk_text: Option<String>,
    undo: Vec<String>,
    redo: Vec<String>,
}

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
        let mut scenario = parse_scenario(&label, text)?;
        scenario.source.clone_from(&path);
        let doc: DocumentMut =
            text.parse()
                .map_err(|e: toml_edit::TomlError| InputError::Syntax {
                    file: label.clone(),
                    location: None,
                    message: e.to_string(),
                })?;
        let saved_fields = fields(&scenario);
        Ok(Self {
            doc,
            scenario,
            path,
            saved_text: text.to_string(),
            saved_fields,
            disk_text: None,
            undo: Vec::new(),
            redo: Vec::new(),
        })
    }

    /// The validated scenario.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The document's text, as it would be saved.
    #[must_use]
    pub fn text(&self) -> String {
        self.doc.to_string()
    }

    /// Where it saves to, if it has a file.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Whether there are unsaved changes.
    #[must_use]
    pub fn dirty(&self) -> bool {
        self.text() != self.saved_text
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

    fn label(&self) -> PathBuf {
        self.path
            .clone()
            .unwrap_or_else(|| PathBuf::from(UNSAVED_LABEL))
    }

    fn parse(&self, text: &str) -> Result<Scenario, InputError> {
        let mut s = parse_scenario(&self.label(), text)?;
        s.source.clone_from(&self.path);
        Ok(s)
    }

    /// Applies a change to the document, keeps it only if the result validates.
    fn apply(
        &mut self,
        change: impl FnOnce(&mut DocumentMut) -> Result<(), EditError>,
    ) -> Result<(), EditError> {
        let before = self.text();
        let mut doc = self.doc.clone();
        change(&mut doc)?;
        let after = doc.to_string();
        if after == before {
            return Ok(());
        }
        let scenario = self
            .parse(&after)
            .map_err(|e| EditError::Invalid(e.to_string()))?;
        self.doc = doc;
        self.scenario = scenario;
        self.undo.push(before);
        if self.undo.len() > HISTORY_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
        Ok(())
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
            self.undo.pop()
        } else {
            self.redo.pop()
        };
        let Some(text) = popped else { return false };
        let (Ok(doc), Ok(scenario)) = (text.parse::<DocumentMut>(), self.parse(&text)) else {
            // A referenced file changed since; keep the step so nothing is lost.
            if back {
                self.undo.push(text)
            } else {
                self.redo.push(text)
            }
            return false;
        };
        let current = self.doc.to_string();
        if back {
            self.redo.push(current)
        } else {
            self.undo.push(current)
        }
        self.doc = doc;
        self.scenario = scenario;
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
        match field.kind {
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
                let next = match field.value.as_str() {
                    "cubic" => "polynomial",
                    _ => "cubic",
                };
                self.set_motion_kind(id, next)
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
            };
            set_item(slot, value);
            Ok(())
        })
    }

    /// Changes a robot's motion kind, converting the motion so it stays the same where it can.
    ///
    /// `cubic` ↔ `polynomial` is exact for a rest-to-rest cubic; a general polynomial becomes the
    /// rest-to-rest cubic between its start and end poses. `samples FILE` switches to a CSV.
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
        let mut words = text.split_whitespace();
        let kind = words.next().unwrap_or("");
        let rest: Vec<&str> = words.collect();
        let table = move |doc: &mut DocumentMut| -> Result<(), EditError> {
            let motion_table = motion_table(doc, r)?;
            for key in ["from_deg", "to_deg", "coefficients", "csv"] {
                motion_table.remove(key);
            }
            match kind {
                "cubic" => {
                    motion_table.insert("from_deg", Item::Value(pose_array(&motion.start_deg())));
                    motion_table.insert("to_deg", Item::Value(pose_array(&motion.end_deg())));
                }
                "polynomial" => {
                    let coefficients = match &motion {
                        Motion::Polynomial { coefficients, .. } => *coefficients,
                        other => other
                            .rest_to_rest_over(other.duration().max(1))
                            .coefficients()
                            .unwrap_or([[0.0; 4]; JOINTS]),
                    };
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
                "samples" => {
                    let path = rest.join(" ");
                    if path.is_empty() {
                        return Err(EditError::NotAValue {
                            text: kind.into(),
                            expected: "'samples FILE' with the CSV's path".into(),
                        });
                    }
                    motion_table.insert("csv", Item::Value(Value::from(path)));
                }
                other => {
                    return Err(EditError::NotAValue {
                        text: other.into(),
                        expected: "'cubic', 'polynomial' or 'samples FILE'".into(),
                    });
                }
            }
            if let Some(slot) = motion_table.get_mut("kind") {
                set_item(slot, Value::from(kind));
            } else {
                motion_table.insert("kind", Item::Value(Value::from(kind)));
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
        while names.contains(&format!("robot {n}")) {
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

    /// Saves to the scenario's own file.
    ///
    /// # Errors
    /// [`SaveError::NoPath`] without a file, [`SaveError::ChangedOnDisk`] when someone else changed
    /// it (unless `force`), [`SaveError::Io`] when writing fails (the edits are kept).
    pub fn save(&mut self, force: bool) -> Result<PathBuf, SaveError> {
        let Some(path) = self.path.clone() else {
            return Err(SaveError::NoPath);
        };
        if !force {
            let on_disk = std::fs::read_to_string(&path).ok();
            if on_disk != self.disk_text {
                return Err(SaveError::ChangedOnDisk { file: path });
            }
        }
        self.write_to(&path)
    }

    /// Saves to a new path, which becomes the scenario's file.
    ///
    /// # Errors
    /// [`SaveError::Exists`] for an existing file (unless `force`), [`SaveError::Io`] on failure.
    pub fn save_as(&mut self, path: &Path, force: bool) -> Result<PathBuf, SaveError> {
        if !force && path.exists() && Some(path) != self.path.as_deref() {
            return Err(SaveError::Exists {
                file: path.to_path_buf(),
            });
        }
        self.write_to(path)
    }

    fn write_to(&mut self, path: &Path) -> Result<PathBuf, SaveError> {
        let text = self.text();
        write_atomically(path, &text)?;
        self.path = Some(path.to_path_buf());
        self.saved_text.clone_from(&text);
        self.disk_text = Some(text);
        if let Ok(scenario) = self.parse(&self.text()) {
            self.scenario = scenario;
        } else {
            self.scenario.source = Some(path.to_path_buf());
        }
        self.saved_fields = self.fields();
        Ok(path.to_path_buf())
    }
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
    crate::text::format_number(x)
}

fn pose_array(pose: &[f64; JOINTS]) -> Value {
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
