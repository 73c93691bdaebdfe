//! Every start delay's answer from a few summaries of the map.
//!
//! Take the map with rows = robot A (not delayed, duration `T_A`) and columns = robot B
//! (delayed by `d`, duration `T_B`). Global sample `k` is cell `(min(k, T_A), clamp(k − d, 0,
//! T_B))`, so the path of delay `d` is, in order:
//!
//! 1. column 0, rows `0 ..= min(d − 1, T_A)`: B waits at its start while A moves;
//! 2. the diagonal `i − j = d`, from `(d, 0)` until it meets the last row or the last column;
//! 3. the rest of row `T_A` (A rests at its end while B finishes), or of column `T_B` (B has
//!    finished and A goes on).
//!
//! So delay `d` is free exactly when no cell collides in that column prefix, on that diagonal
//! and in that row or column suffix: four O(1) tests against the first colliding row of column
//! 0, whether each diagonal has a collision, and the last colliding cell of the last row and of
//! the last column. Delaying A instead transposes everything (row 0 prefix, diagonal `j − i =
//! d`, suffixes swapped). One map therefore answers both robots' delays, each in O(1), after one
//! O(cells) pass (Lee & Lee's collision map; O'Donnell & Lozano-Pérez's coordination diagram,
//! where a delay is a straight path through the diagram).

use crate::collision::map::decided::{Decided, Kind};
use crate::collision::soa::LEAF;

/// What every delay's answer needs from one map (internal orientation).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Summary {
    /// `diag[i − j + cols − 1]`: whether that diagonal has a colliding cell.
    pub diag: Vec<bool>,
    /// The first colliding row of column 0.
    pub first_in_first_col: Option<usize>,
    /// The first colliding column of row 0.
    pub first_in_first_row: Option<usize>,
    /// The last colliding column of the last row.
    pub last_in_last_row: Option<usize>,
    /// The last colliding row of the last column.
    pub last_in_last_col: Option<usize>,
    /// Rows (`T_rows + 1`).
    pub rows: usize,
    /// Columns (`T_cols + 1`).
    pub cols: usize,
}

fn lower(slot: &mut Option<usize>, x: usize) {
    *slot = Some(slot.map_or(x, |y| y.min(x)));
}

fn raise(slot: &mut Option<usize>, x: usize) {
    *slot = Some(slot.map_or(x, |y| y.max(x)));
}

impl Summary {
    /// Summarises decided rectangles that tile a `rows` × `cols` map.
    pub fn new(decided: &[Decided], rows: usize, cols: usize) -> Self {
        let mut s = Self {
            diag: vec![false; (rows + cols).saturating_sub(1)],
            rows,
            cols,
            ..Self::default()
        };
        if rows == 0 || cols == 0 {
            return s;
        }
        let (last_row, last_col) = (rows - 1, cols - 1);
        // Whole colliding blocks mark a run of diagonals; a difference array adds them in O(1).
        let mut runs = vec![0_i64; rows + cols];
        let mark = |s: &mut Self, i: usize, j: usize| {
            if let Some(x) = s.diag.get_mut(i + last_col - j) {
                *x = true;
            }
            if j == 0 {
                lower(&mut s.first_in_first_col, i);
            }
            if i == 0 {
                lower(&mut s.first_in_first_row, j);
            }
            if i == last_row {
                raise(&mut s.last_in_last_row, j);
            }
            if j == last_col {
                raise(&mut s.last_in_last_col, i);
            }
        };
        for d in decided {
            match d.kind {
                Kind::Free => {}
                Kind::Collide => {
                    if d.i0 >= d.i1 || d.j0 >= d.j1 {
                        continue;
                    }
                    let from = d.i0 + last_col - (d.j1 - 1);
                    let to = d.i1 - 1 + last_col - d.j0;
                    if let Some(x) = runs.get_mut(from) {
                        *x += 1;
                    }
                    if let Some(x) = runs.get_mut(to + 1) {
                        *x -= 1;
                    }
                    if d.j0 == 0 {
                        lower(&mut s.first_in_first_col, d.i0);
                    }
                    if d.i0 == 0 {
                        lower(&mut s.first_in_first_row, d.j0);
                    }
                    if d.i1 == rows {
                        raise(&mut s.last_in_last_row, d.j1 - 1);
                    }
                    if d.j1 == cols {
                        raise(&mut s.last_in_last_col, d.i1 - 1);
                    }
                }
                Kind::Leaf(mut mask) => {
                    while mask != 0 {
                        let bit = mask.trailing_zeros() as usize;
                        mask &= mask - 1;
                        mark(&mut s, d.i0 + bit / LEAF, d.j0 + bit % LEAF);
                    }
                }
            }
        }
        let mut depth = 0;
        for (o, x) in s.diag.iter_mut().enumerate() {
            depth += runs.get(o).copied().unwrap_or(0);
            *x |= depth > 0;
        }
        s
    }

    /// Whether delaying the column robot by `d` is free.
    pub fn column_delay_free(&self, d: usize) -> bool {
        let (ta, tb) = (self.rows - 1, self.cols - 1);
        let prefix = self.first_in_first_col.is_none_or(|f| f >= d);
        let diagonal = d > ta || !self.diag.get(d + tb).copied().unwrap_or(true);
        let row = self.last_in_last_row.is_none_or(|l| l + d < ta);
        let col = self.last_in_last_col.is_none_or(|l| l <= tb + d);
        prefix && diagonal && row && col
    }

    /// Whether delaying the row robot by `d` is free (the transposed case).
    pub fn row_delay_free(&self, d: usize) -> bool {
        let (ta, tb) = (self.rows - 1, self.cols - 1);
        let prefix = self.first_in_first_row.is_none_or(|f| f >= d);
        let diagonal = d > tb || !self.diag.get(tb - d).copied().unwrap_or(true);
        let col = self.last_in_last_col.is_none_or(|l| l + d < tb);
        let row = self.last_in_last_row.is_none_or(|l| l <= ta + d);
        prefix && diagonal && row && col
    }
}

/// Closed intervals of the delays `0..=max_delay` for which `free` holds.
pub(crate) fn free_intervals(
    max_delay: usize,
    free: impl Fn(usize) -> bool,
) -> Vec<(usize, usize)> {
    intervals((0..=max_delay).map(free))
}

/// Closed ascending intervals of the indices for which `free` yields true.
#[must_use]
pub fn intervals(free: impl IntoIterator<Item = bool>) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for (d, is_free) in free.into_iter().enumerate() {
        if !is_free {
            continue;
        }
        match out.last_mut() {
            Some((_, to)) if *to + 1 == d => *to = d,
            _ => out.push((d, d)),
        }
    }
    out
}
