//! Editing a programme's moves: change a target or a duration, add, remove and reorder moves.
//! Each edit is one undo step and changes only the move it names in the file (the other moves,
//! their comments and layout are kept as written), like every other edit.

use toml_edit::{Array, DocumentMut, InlineTable, Value};

use super::{EditError, Editor, motion_table, pose_array};

/// Inserts `{ wait = n }` before move `k` of `moves` (`k` = the count: at the end), laid out
/// like the move it goes before; false when `k` is past the end.
fn wait_before(moves: &mut Array, k: usize, n: usize) -> bool {
    if k > moves.len() {
        return false;
    }
    let mut wait = InlineTable::new();
    wait.insert("wait", Value::from(i64::try_from(n).unwrap_or(i64::MAX)));
    let mut value = Value::InlineTable(wait);
    if let Some(next) = moves.get(k.min(moves.len().saturating_sub(1))) {
        *value.decor_mut() = next.decor().clone();
    }
    moves.insert_formatted(k, value);
    true
}

/// The `moves` array of robot `r`.
fn moves_of(doc: &mut DocumentMut, r: usize) -> Result<&mut Array, EditError> {
    motion_table(doc, r)?
        .get_mut("moves")
        .and_then(toml_edit::Item::as_array_mut)
        .ok_or_else(|| {
            EditError::Unsupported(format!(
                "robot {}'s motion has no moves = [...] array",
                r + 1
            ))
        })
}

fn move_table(moves: &mut Array, k: usize) -> Result<&mut InlineTable, EditError> {
    moves
        .get_mut(k)
        .and_then(Value::as_inline_table_mut)
        .ok_or_else(|| {
            EditError::Unsupported(format!("move {} is not an inline table {{ ... }}", k + 1))
        })
}

/// Replaces `key`'s value in an inline table, keeping its spacing.
fn set_in(table: &mut InlineTable, key: &str, value: Value) {
    let mut value = value;
    if let Some(old) = table.get(key) {
        *value.decor_mut() = old.decor().clone();
    }
    table.insert(key, value);
}

impl Editor {
    /// How many moves robot `r`'s programme has (0 when it is no programme).
    #[must_use]
    pub fn move_count(&self, r: usize) -> usize {
        match self.scenario.robots.get(r).map(|x| &x.motion) {
            Some(crate::input::motion::Motion::Programme(p)) => p.moves().len(),
            _ => 0,
        }
    }

    /// Move `k`'s target pose, degrees (a wait has none).
    ///
    /// # Errors
    /// No such move, or a wait.
    pub fn move_target(&self, r: usize, k: usize) -> Result<Vec<f64>, EditError> {
        use crate::input::motion::{Motion, programme::Move};
        let Some(Motion::Programme(p)) = self.scenario.robots.get(r).map(|x| &x.motion) else {
            return Err(EditError::Unsupported(format!(
                "robot {}'s motion is no programme",
                r + 1
            )));
        };
        match p.moves().get(k) {
            Some(Move::To { to_deg, .. } | Move::Trapezoidal { to_deg, .. }) => {
                Ok(to_deg.as_slice().to_vec())
            }
            Some(Move::Wait { .. }) => Err(EditError::Unsupported(format!(
                "move {} is a wait, which has no target",
                k + 1
            ))),
            None => Err(EditError::Unsupported(format!(
                "there is no move {}",
                k + 1
            ))),
        }
    }

    /// Sets move `k`'s target pose (not a wait).
    ///
    /// # Errors
    /// No such move, a wait, or a pose the scenario refuses.
    pub fn set_move_target(&mut self, r: usize, k: usize, pose: &[f64]) -> Result<(), EditError> {
        let pose = pose.to_vec();
        self.apply(move |doc| {
            let table = move_table(moves_of(doc, r)?, k)?;
            if table.contains_key("wait") {
                return Err(EditError::Unsupported(format!(
                    "move {} is a wait, which has no target",
                    k + 1
                )));
            }
            set_in(table, "to_deg", pose_array(&pose));
            Ok(())
        })
    }

    /// Sets move `k`'s duration: `samples` of a move, `wait` of a wait (a trapezoidal move is
    /// timed by its limits and is refused).
    ///
    /// # Errors
    /// No such move, a trapezoidal move, or a duration the scenario refuses.
    pub fn set_move_samples(&mut self, r: usize, k: usize, n: usize) -> Result<(), EditError> {
        let n = i64::try_from(n).unwrap_or(i64::MAX);
        self.apply(move |doc| {
            let table = move_table(moves_of(doc, r)?, k)?;
            if table.contains_key("wait") {
                set_in(table, "wait", Value::from(n));
            } else if table.contains_key("max_speed_deg_s") {
                return Err(EditError::Unsupported(format!(
                    "move {} is timed by its speed limits; change max_speed_deg_s instead",
                    k + 1
                )));
            } else {
                set_in(table, "samples", Value::from(n));
            }
            Ok(())
        })
    }

    /// Adds a copy of move `k` right after it.
    ///
    /// # Errors
    /// No such move.
    pub fn duplicate_move(&mut self, r: usize, k: usize) -> Result<(), EditError> {
        self.apply(move |doc| {
            let moves = moves_of(doc, r)?;
            let copy = moves
                .get(k)
                .cloned()
                .ok_or_else(|| EditError::Unsupported(format!("there is no move {}", k + 1)))?;
            moves.insert_formatted(k + 1, copy);
            Ok(())
        })
    }

    /// Adds `{ wait = n }` before move `k` (`k` = the count: at the end).
    ///
    /// # Errors
    /// `k` past the end, or a wait the scenario refuses.
    pub fn insert_wait(&mut self, r: usize, k: usize, n: usize) -> Result<(), EditError> {
        self.apply(move |doc| {
            if wait_before(moves_of(doc, r)?, k, n) {
                Ok(())
            } else {
                Err(EditError::Unsupported(format!(
                    "there is no move {}",
                    k + 1
                )))
            }
        })
    }

    /// Removes move `k` (a programme keeps at least one move).
    ///
    /// # Errors
    /// No such move, or the last one.
    pub fn remove_move(&mut self, r: usize, k: usize) -> Result<(), EditError> {
        self.apply(move |doc| {
            let moves = moves_of(doc, r)?;
            if moves.len() <= 1 {
                return Err(EditError::Invalid(
                    "a programme needs at least one move".into(),
                ));
            }
            if k >= moves.len() {
                return Err(EditError::Unsupported(format!(
                    "there is no move {}",
                    k + 1
                )));
            }
            moves.remove(k);
            Ok(())
        })
    }

    /// Exchanges moves `k` and `k + 1`.
    ///
    /// # Errors
    /// No such moves.
    pub fn swap_moves(&mut self, r: usize, k: usize) -> Result<(), EditError> {
        self.apply(move |doc| {
            let moves = moves_of(doc, r)?;
            if k + 1 >= moves.len() {
                return Err(EditError::Unsupported(format!(
                    "there is no move {} to exchange with move {}",
                    k + 2,
                    k + 1
                )));
            }
            let (Some(a), Some(b)) = (moves.get(k).cloned(), moves.get(k + 1).cloned()) else {
                return Err(EditError::Unsupported("no such moves".into()));
            };
            // Each position keeps its own spacing and comments.
            let (da, db) = (a.decor().clone(), b.decor().clone());
            let (mut a, mut b) = (a, b);
            *a.decor_mut() = db;
            *b.decor_mut() = da;
            moves.replace_formatted(k, b);
            moves.replace_formatted(k + 1, a);
            Ok(())
        })
    }
}

impl Editor {
    /// Inserts waits into the programmes, all as one undo step: each `(robot, after_sample,
    /// samples)` holds that robot `samples` more samples at its own rest sample
    /// `after_sample` (a wait at the start comes first; elsewhere it follows the move or wait
    /// that ends at or holds that sample, as [`crate::input::motion::Programme::with_wait`]).
    ///
    /// # Errors
    /// A robot whose motion is no programme, a sample at which it is not at rest, or a
    /// programme the scenario refuses; nothing is changed then.
    pub fn insert_waits(&mut self, waits: &[(usize, usize, usize)]) -> Result<(), EditError> {
        use crate::input::motion::Motion;
        // (robot, move index, samples), from the programmes as they are now.
        let mut at: Vec<(usize, usize, usize)> = Vec::new();
        for &(r, after, samples) in waits {
            if samples == 0 {
                continue;
            }
            let Some(Motion::Programme(p)) = self.scenario.robots.get(r).map(|x| &x.motion) else {
                return Err(EditError::Unsupported(format!(
                    "robot {}'s motion is no programme, so a wait cannot be written into it \
                     (workcell export --holds --toml writes the scenario as programmes)",
                    r + 1
                )));
            };
            if !p.rest_samples().contains(&after) {
                return Err(EditError::Invalid(format!(
                    "robot {} is not at rest at its sample {after}",
                    r + 1
                )));
            }
            let mut start = 0;
            let mut index = p.moves().len();
            for (k, n) in p.move_samples().into_iter().enumerate() {
                if start >= after {
                    index = k;
                    break;
                }
                start += n;
            }
            at.push((r, index, samples));
        }
        if at.is_empty() {
            return Ok(());
        }
        // Later places first, so that each index still names the move it was computed for.
        at.sort_by(|x, y| (x.0, y.1).cmp(&(y.0, x.1)));
        self.apply(move |doc| {
            for (r, k, n) in at {
                if !wait_before(moves_of(doc, r)?, k, n) {
                    return Err(EditError::Unsupported(format!(
                        "robot {} has no move {}",
                        r + 1,
                        k + 1
                    )));
                }
            }
            Ok(())
        })
    }
}
