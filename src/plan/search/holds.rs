//! Holds at via points: the smallest makespan for two robots when either may wait wherever it
//! is at rest, not only at its start.
//!
//! On the collision map of robots A (rows, own sample `i`) and B (columns, own sample `j`),
//! each global sample advances both robots (a diagonal step), or advances one while the other
//! is held (a step along an axis). A robot may be held only at a rest sample (its start, a via
//! point, a wait); a finished robot rests at its end, so once `i = T_A` only B advances, and
//! that is no hold. A plan is a monotone path from `(0, 0)` to `(T_A, T_B)` through free cells;
//! its makespan is its number of steps. A start delay `d` of B is the path that holds B at
//! via point 0 for `d` samples and then runs the diagonal, so the best plan with holds is never
//! worse than the best start delay.
//!
//! [`solve`] finds the shortest path by dynamic programming over the cells (each cell from its
//! three predecessors), with ties broken by fewer holds, then by holding the earlier robot
//! (fewer samples of holds on B), then by the order diagonal, hold A, hold B. The idealized
//! optimum lets either robot stop at *any* sample: a lower bound, not executable on a real arm,
//! which cannot stop dead mid-move without decelerating.

use crate::collision::{CollisionMap, PairDistance, Tracks, VolumeId};
use crate::input::motion::{Motion, ViaPoint};

/// The most map cells the holds are computed for (rows × columns, about 1 byte each).
pub const MAX_HOLD_CELLS: usize = 64_000_000;

/// Without via points, the idealized bound is computed only for maps up to this many cells
/// (512 × 512): it reads every cell, which the rest of the analysis of such robots does not.
pub const IDEAL_CELLS_WITHOUT_VIA_POINTS: usize = 1 << 18;

/// One hold: a robot waits at one of its rest samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Hold {
    /// 0-based robot index in the scenario.
    pub robot: usize,
    /// Which via point (0 = the start), counted over [`Motion::via_points`].
    pub via_point: usize,
    /// The robot's own sample at which it is held.
    pub after_sample: usize,
    /// For how many global samples.
    pub samples: usize,
}

/// A path through the map: the cell of every global sample `0..=makespan`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HoldPath {
    /// `(i, j)` at global sample `k` = index.
    pub cells: Vec<(usize, usize)>,
}

impl HoldPath {
    /// Its makespan: the global sample at which the last robot finishes.
    #[must_use]
    pub fn makespan(&self) -> usize {
        self.cells.len().saturating_sub(1)
    }

    /// The holds along it, as runs of axis steps where the held robot had not finished.
    /// `rows`/`cols` are the map's dimensions (`T + 1`); `robots` the scenario indices of A and B.
    #[must_use]
    pub fn holds(&self, rows: usize, cols: usize, robots: (usize, usize)) -> Vec<Hold> {
        let mut out: Vec<Hold> = Vec::new();
        let mut last: Option<(usize, usize)> = None;
        for w in self.cells.windows(2) {
            let [(i0, j0), (i1, j1)] = [w[0], w[1]];
            let held = if i1 == i0 && i0 + 1 < rows {
                Some((robots.0, i0))
            } else if j1 == j0 && j0 + 1 < cols {
                Some((robots.1, j0))
            } else {
                None
            };
            match (held, out.last_mut()) {
                (Some(h), Some(prev)) if last == Some(h) => prev.samples += 1,
                (Some((robot, s)), _) => out.push(Hold {
                    robot,
                    via_point: 0,
                    after_sample: s,
                    samples: 1,
                }),
                (None, _) => {}
            }
            last = held;
        }
        out
    }
}

/// Lexicographic cost (steps, holds, samples held on B), packed: 22 + 21 + 21 bits.
type Cost = u64;
const INF: Cost = u64::MAX;
const STEP: Cost = 1 << 42;
const RUN: Cost = 1 << 21;
const HELD_B: Cost = 1;

/// The shortest monotone path from `(0, 0)` to `(rows − 1, cols − 1)` through cells that do not
/// `collide`, where A may be held (a step `j + 1`) only where `rest_a[i]` and B only where
/// `rest_b[j]`; None when there is none, or when the map has more than [`MAX_HOLD_CELLS`].
/// The cells are read once into a bit grid, which [`solve_grid`] searches.
#[must_use]
pub fn solve(
    rows: usize,
    cols: usize,
    collides: impl Fn(usize, usize) -> bool,
    rest_a: &[bool],
    rest_b: &[bool],
) -> Option<HoldPath> {
    let cells = rows.checked_mul(cols)?;
    if cells > MAX_HOLD_CELLS {
        return None;
    }
    solve_grid(rows, cols, &grid_of(rows, cols, collides), rest_a, rest_b)
}

/// Bit `i · cols + j` set when `collides(i, j)`.
#[must_use]
pub fn grid_of(rows: usize, cols: usize, collides: impl Fn(usize, usize) -> bool) -> Vec<u64> {
    let mut grid = vec![0_u64; (rows * cols).div_ceil(64)];
    for i in 0..rows {
        for j in 0..cols {
            let n = i * cols + j;
            if collides(i, j)
                && let Some(w) = grid.get_mut(n / 64)
            {
                *w |= 1 << (n % 64);
            }
        }
    }
    grid
}

/// Bits `start..start + len` of `grid` (`len ≤ 64`), bit `start` lowest; missing words read
/// as set (colliding), as cells outside the grid do.
pub(crate) fn bits_at(grid: &[u64], start: usize, len: usize) -> u64 {
    let (w, s) = (start / 64, start % 64);
    let lo = grid.get(w).copied().unwrap_or(u64::MAX) >> s;
    let hi = if s > 0 {
        grid.get(w + 1).copied().unwrap_or(u64::MAX) << (64 - s)
    } else {
        0
    };
    let v = lo | hi;
    if len >= 64 {
        v
    } else {
        v & ((1_u64 << len) - 1)
    }
}

/// Clears in `v` the bits of `bits` shifted up to bit `at`.
fn clear_bits(v: &mut [u64], at: usize, bits: u64) {
    let (w, s) = (at / 64, at % 64);
    if let Some(x) = v.get_mut(w) {
        *x &= !(bits << s);
    }
    if s > 0
        && let Some(x) = v.get_mut(w + 1)
    {
        *x &= !(bits >> (64 - s));
    }
}

/// One cell of the dynamic programme of [`solve_dense`], from its predecessors: `diag` the
/// best of `(i − 1, j − 1)` with its state, `left` the states of `(i, j − 1)` when B may
/// advance alone into the cell, `up` those of `(i − 1, j)` when A may; `hold_a`/`hold_b`
/// whether a step along that axis holds an unfinished robot.
fn cell_of(
    diag: Option<(Cost, u8)>,
    left: Option<[Cost; 3]>,
    up: Option<[Cost; 3]>,
    hold_a: bool,
    hold_b: bool,
) -> ([Cost; 3], [u8; 3]) {
    let mut best = [INF; 3];
    let mut pick = [3_u8; 3];
    if let Some((c, t)) = diag {
        (best[0], pick[0]) = (c.saturating_add(STEP), t);
    }
    if let Some(p) = left {
        (best[1], pick[1]) = min_of(p, |t| STEP + if hold_a && t != 1 { RUN } else { 0 });
    }
    if let Some(p) = up {
        (best[2], pick[2]) = min_of(p, |t| {
            STEP + if hold_b {
                HELD_B + if t != 2 { RUN } else { 0 }
            } else {
                0
            }
        });
    }
    (best, pick)
}

const NO_SLOT: u32 = u32::MAX;

/// [`solve`] on a bit grid of the map (bit `i · cols + j` set where the cell collides).
///
/// The same answer as [`solve_dense`], path and tie-breaks included, without visiting every
/// cell. A step along an axis is allowed only in a row where A may be held (a rest sample of
/// A, or its end) or a column where B may; call those rows and columns (and row 0) the
/// *explicit* ones. Any other cell can be entered only diagonally, so the dense programme
/// gives it one state, the best of its diagonal predecessor plus a step, with that
/// predecessor's best state as its pick when the predecessor is explicit, else the diagonal
/// state. Along a diagonal, then, a run of such cells carries the best cost of the last
/// explicit cell before it, one step more per cell, until a colliding cell ends it. This
/// search computes the explicit cells exactly as the dense one does (full explicit rows, and
/// the explicit columns' cells in the other rows), and keeps for every diagonal its last
/// explicit cell's best cost and state and a bit saying that no cell since collides: each row
/// clears those bits with its collision bits, 64 cells per word. Path recovery walks the same
/// picks back: an implicit cell's pick is its predecessor's best state when that one is
/// explicit, else the diagonal.
#[must_use]
#[allow(clippy::too_many_lines)]
pub fn solve_grid(
    rows: usize,
    cols: usize,
    grid: &[u64],
    rest_a: &[bool],
    rest_b: &[bool],
) -> Option<HoldPath> {
    let cells = rows.checked_mul(cols)?;
    let collides = |i: usize, j: usize| {
        let n = i * cols + j;
        grid.get(n / 64).is_none_or(|w| w & (1 << (n % 64)) != 0)
    };
    if rows == 0 || cols == 0 || cells > MAX_HOLD_CELLS || collides(0, 0) {
        return None;
    }
    let (last_i, last_j) = (rows - 1, cols - 1);
    let rest = |v: &[bool], s: usize| v.get(s).copied().unwrap_or(false);
    let row_moves = |i: usize| i == last_i || rest(rest_a, i);
    let col_moves = |j: usize| j == last_j || rest(rest_b, j);
    // Explicit rows (row 0 and every row with B-alone steps) keep a record per cell; the
    // explicit columns keep one per cell of the other rows.
    let mut row_slot = vec![NO_SLOT; rows];
    let mut other_slot = vec![NO_SLOT; rows];
    let (mut n_rows, mut n_other) = (0_u32, 0_u32);
    for i in 0..rows {
        if i == 0 || row_moves(i) {
            row_slot[i] = n_rows;
            n_rows += 1;
        } else {
            other_slot[i] = n_other;
            n_other += 1;
        }
    }
    let spec: Vec<usize> = (0..cols).filter(|&j| col_moves(j)).collect();
    let mut col_slot = vec![NO_SLOT; cols];
    for (k, &j) in (0_u32..).zip(spec.iter()) {
        col_slot[j] = k;
    }
    let ns = spec.len();
    // A cell's record: its three picks (2 bits each), then its best state (2 bits).
    let mut row_rec = vec![0_u8; n_rows as usize * cols];
    let mut col_rec = vec![0_u8; n_other as usize * ns];
    let pack = |best: &[Cost; 3], pick: &[u8; 3]| {
        pick[0] | pick[1] << 2 | pick[2] << 4 | min_of(*best, |_| 0).1 << 6
    };
    // Per diagonal `c = j + last_i − i`: the last explicit cell's best (cost, state, row), and
    // whether every cell after it so far is free.
    let diags = rows + cols - 1;
    let mut alive = vec![0_u64; diags.div_ceil(64)];
    let mut ray: Vec<(Cost, u8, u32)> = vec![(INF, 3, 0); diags];
    let mut row = vec![[INF; 3]; cols];
    let mut col_prev = vec![[INF; 3]; ns];
    let mut col_cur = vec![[INF; 3]; ns];
    let is_alive =
        |alive: &[u64], c: usize| alive.get(c / 64).is_some_and(|w| w >> (c % 64) & 1 != 0);
    let diag_of = |alive: &[u64], ray: &[(Cost, u8, u32)], i: usize, j: usize| {
        if i == 0 || j == 0 {
            return None;
        }
        let c = j + last_i - i;
        if !is_alive(alive, c) {
            return None;
        }
        let &(m, t, r) = ray.get(c)?;
        let back = (i - 1).checked_sub(r as usize)?;
        let steps = Cost::try_from(back).ok()?;
        let t = if back == 0 { t } else { 0 };
        Some((m.saturating_add(steps.saturating_mul(STEP)), t))
    };
    let set_origin =
        |alive: &mut [u64], ray: &mut [(Cost, u8, u32)], c: usize, best: &[Cost; 3], i: usize| {
            let (m, t) = min_of(*best, |_| 0);
            if let Some(w) = alive.get_mut(c / 64) {
                if m == INF {
                    *w &= !(1 << (c % 64));
                } else {
                    *w |= 1 << (c % 64);
                }
            }
            if let Some(slot) = ray.get_mut(c) {
                *slot = (m, t, u32::try_from(i).unwrap_or(u32::MAX));
            }
        };
    for i in 0..rows {
        let explicit_row = row_slot[i] != NO_SLOT;
        if explicit_row {
            let base = row_slot[i] as usize * cols;
            for j in 0..cols {
                let (best, pick) = if i == 0 && j == 0 {
                    ([0, INF, INF], [0, 3, 3])
                } else if collides(i, j) {
                    ([INF; 3], [3; 3])
                } else {
                    let left = (j > 0 && row_moves(i)).then(|| row[j - 1]);
                    let k = col_slot[j];
                    let up = (i > 0 && k != NO_SLOT).then(|| col_prev[k as usize]);
                    cell_of(
                        diag_of(&alive, &ray, i, j),
                        left,
                        up,
                        i < last_i,
                        j < last_j,
                    )
                };
                row[j] = best;
                row_rec[base + j] = pack(&best, &pick);
                let k = col_slot[j];
                if k != NO_SLOT {
                    col_cur[k as usize] = best;
                }
            }
        } else {
            let base = other_slot[i] as usize * ns;
            for (k, &j) in spec.iter().enumerate() {
                let (best, pick) = if collides(i, j) {
                    ([INF; 3], [3; 3])
                } else {
                    let up = (i > 0).then(|| col_prev[k]);
                    cell_of(
                        diag_of(&alive, &ray, i, j),
                        None,
                        up,
                        i < last_i,
                        j < last_j,
                    )
                };
                col_cur[k] = best;
                col_rec[base + k] = pack(&best, &pick);
            }
        }
        // This row's collisions end the runs through it.
        let at = last_i - i;
        let mut j0 = 0;
        while j0 < cols {
            let len = (cols - j0).min(64);
            let b = bits_at(grid, i * cols + j0, len);
            if b != 0 {
                clear_bits(&mut alive, at + j0, b);
            }
            j0 += 64;
        }
        // Its explicit cells start new runs.
        if explicit_row {
            for (j, best) in row.iter().enumerate() {
                set_origin(&mut alive, &mut ray, j + at, best, i);
            }
        } else {
            for (k, &j) in spec.iter().enumerate() {
                set_origin(&mut alive, &mut ray, j + at, &col_cur[k], i);
            }
        }
        std::mem::swap(&mut col_prev, &mut col_cur);
    }
    // `row` now holds the last row (always explicit).
    let end = row.get(last_j).copied().unwrap_or([INF; 3]);
    let (cost, mut state) = min_of(end, |_| 0);
    if cost == INF || state > 2 {
        return None;
    }
    let record = |i: usize, j: usize| -> Option<u8> {
        let r = *row_slot.get(i)?;
        if r != NO_SLOT {
            return row_rec.get(r as usize * cols + j).copied();
        }
        let k = *col_slot.get(j)?;
        if k == NO_SLOT {
            return None;
        }
        col_rec
            .get(*other_slot.get(i)? as usize * ns + k as usize)
            .copied()
    };
    let mut cells_back = vec![(last_i, last_j)];
    let (mut i, mut j) = (last_i, last_j);
    while (i, j) != (0, 0) {
        let before = match record(i, j) {
            Some(f) => (f >> (2 * state)) & 3,
            None if state == 0 && i > 0 && j > 0 => record(i - 1, j - 1).map_or(0, |f| f >> 6),
            None => return None,
        };
        (i, j) = match state {
            0 => (i.checked_sub(1)?, j.checked_sub(1)?),
            1 => (i, j.checked_sub(1)?),
            _ => (i.checked_sub(1)?, j),
        };
        if before > 2 {
            return None;
        }
        state = before;
        cells_back.push((i, j));
    }
    cells_back.reverse();
    Some(HoldPath { cells: cells_back })
}

/// The idealized optimum: the fewest steps from `(0, 0)` to the far corner when either robot
/// may stop at any sample (each step advances one robot or both); None when no path is free.
#[must_use]
pub fn ideal_makespan(
    rows: usize,
    cols: usize,
    collides: impl Fn(usize, usize) -> bool,
) -> Option<usize> {
    ideal_makespan_grid(rows, cols, &grid_of(rows, cols, collides))
}

/// [`ideal_makespan`] on a bit grid (bit `i · cols + j` set where the cell collides): the same
/// recurrence, `1 + min(up, left, diagonal)`, a row at a time in two passes: the best of the
/// row above (`min(up, diagonal)`, a pass with no dependence between cells), then the run
/// along the row (`min(that, left + 1)`, free cells only).
#[must_use]
pub fn ideal_makespan_grid(rows: usize, cols: usize, grid: &[u64]) -> Option<usize> {
    // Unreachable; sums stay below `u32::MAX` (at most one more per cell, clamped per cell).
    const NONE: u32 = u32::MAX >> 2;
    if rows == 0 || cols == 0 || bits_at(grid, 0, 1) != 0 {
        return None;
    }
    let mut prev = vec![NONE; cols];
    let mut row = vec![NONE; cols];
    for i in 0..rows {
        if i == 0 {
            row.fill(NONE);
            if let Some(c) = row.first_mut() {
                *c = 0;
            }
        } else {
            if let (Some(c), Some(&p)) = (row.first_mut(), prev.first()) {
                *c = p + 1;
            }
            for ((c, &up), &diag) in row.iter_mut().skip(1).zip(prev.iter().skip(1)).zip(&prev) {
                *c = up.min(diag) + 1;
            }
        }
        let mut left = NONE;
        let mut j0 = 0;
        while j0 < cols {
            let len = (cols - j0).min(64);
            let b = bits_at(grid, i * cols + j0, len);
            for (k, c) in row.iter_mut().skip(j0).take(len).enumerate() {
                let v = if b >> k & 1 != 0 {
                    NONE
                } else {
                    (*c).min(left + 1).min(NONE)
                };
                *c = v;
                left = v;
            }
            j0 += 64;
        }
        std::mem::swap(&mut prev, &mut row);
    }
    let end = prev.get(cols - 1).copied().unwrap_or(NONE);
    (end < NONE).then(|| usize::try_from(end).unwrap_or(usize::MAX))
}

/// The reference for [`solve`]: the same answer, path and tie-breaks included, by a dynamic
/// programme over every cell (each from its three predecessors, three entering states per
/// cell). Kept to test the faster search against.
#[must_use]
pub fn solve_dense(
    rows: usize,
    cols: usize,
    collides: impl Fn(usize, usize) -> bool,
    rest_a: &[bool],
    rest_b: &[bool],
) -> Option<HoldPath> {
    let cells = rows.checked_mul(cols)?;
    if rows == 0 || cols == 0 || cells > MAX_HOLD_CELLS || collides(0, 0) {
        return None;
    }
    let (last_i, last_j) = (rows - 1, cols - 1);
    let rest = |v: &[bool], s: usize| v.get(s).copied().unwrap_or(false);
    // Per cell and entering move (0 diagonal, 1 B alone, 2 A alone): the best predecessor
    // state, 2 bits each; 3 = unreachable.
    let mut from = vec![0_u8; cells];
    let mut prev = vec![[INF; 3]; cols];
    let mut row = vec![[INF; 3]; cols];
    for i in 0..rows {
        for j in 0..cols {
            let mut best = [INF; 3];
            let mut pick = [3_u8; 3];
            if i == 0 && j == 0 {
                best[0] = 0;
                pick[0] = 0;
            } else if !collides(i, j) {
                // Diagonal from (i − 1, j − 1).
                if i > 0 && j > 0 {
                    let p = prev.get(j - 1).copied().unwrap_or([INF; 3]);
                    (best[0], pick[0]) = min_of(p, |_| STEP);
                }
                // B alone from (i, j − 1): A held at i, or A finished.
                if j > 0 && (i == last_i || rest(rest_a, i)) {
                    let p = row.get(j - 1).copied().unwrap_or([INF; 3]);
                    let hold = i < last_i;
                    (best[1], pick[1]) = min_of(p, |t| STEP + if hold && t != 1 { RUN } else { 0 });
                }
                // A alone from (i − 1, j): B held at j, or B finished.
                if i > 0 && (j == last_j || rest(rest_b, j)) {
                    let p = prev.get(j).copied().unwrap_or([INF; 3]);
                    let hold = j < last_j;
                    (best[2], pick[2]) = min_of(p, |t| {
                        STEP + if hold {
                            HELD_B + if t != 2 { RUN } else { 0 }
                        } else {
                            0
                        }
                    });
                }
            }
            if let Some(slot) = row.get_mut(j) {
                *slot = best;
            }
            if let Some(f) = from.get_mut(i * cols + j) {
                *f = pick[0] | pick[1] << 2 | pick[2] << 4;
            }
        }
        std::mem::swap(&mut prev, &mut row);
    }
    // `prev` now holds the last row.
    let end = prev.get(last_j).copied().unwrap_or([INF; 3]);
    let (cost, mut state) = min_of(end, |_| 0);
    if cost == INF || state > 2 {
        return None;
    }
    let mut cells_back = vec![(last_i, last_j)];
    let (mut i, mut j) = (last_i, last_j);
    while (i, j) != (0, 0) {
        let f = from.get(i * cols + j).copied().unwrap_or(0xff);
        let before = (f >> (2 * state)) & 3;
        (i, j) = match state {
            0 => (i.checked_sub(1)?, j.checked_sub(1)?),
            1 => (i, j.checked_sub(1)?),
            _ => (i.checked_sub(1)?, j),
        };
        if before > 2 {
            return None;
        }
        state = before;
        cells_back.push((i, j));
    }
    cells_back.reverse();
    Some(HoldPath { cells: cells_back })
}

/// The reference for [`ideal_makespan`]: the same answer, one cell at a time.
#[must_use]
pub fn ideal_makespan_dense(
    rows: usize,
    cols: usize,
    collides: impl Fn(usize, usize) -> bool,
) -> Option<usize> {
    const NONE: u32 = u32::MAX;
    if rows == 0 || cols == 0 || collides(0, 0) {
        return None;
    }
    let mut prev = vec![NONE; cols];
    let mut row = vec![NONE; cols];
    for i in 0..rows {
        for j in 0..cols {
            let v = if i == 0 && j == 0 {
                0
            } else if collides(i, j) {
                NONE
            } else {
                let up = if i > 0 {
                    prev.get(j).copied().unwrap_or(NONE)
                } else {
                    NONE
                };
                let left = if j > 0 {
                    row.get(j - 1).copied().unwrap_or(NONE)
                } else {
                    NONE
                };
                let diag = if i > 0 && j > 0 {
                    prev.get(j - 1).copied().unwrap_or(NONE)
                } else {
                    NONE
                };
                let best = up.min(left).min(diag);
                if best == NONE { NONE } else { best + 1 }
            };
            if let Some(slot) = row.get_mut(j) {
                *slot = v;
            }
        }
        std::mem::swap(&mut prev, &mut row);
    }
    let end = prev.get(cols - 1).copied().unwrap_or(NONE);
    (end != NONE).then(|| usize::try_from(end).unwrap_or(usize::MAX))
}

/// The smallest `p[t] + add(t)` and its `t` (3 when every `p[t]` is unreachable).
fn min_of(p: [Cost; 3], add: impl Fn(u8) -> Cost) -> (Cost, u8) {
    let mut best = (INF, 3_u8);
    for (t, &c) in (0_u8..).zip(p.iter()) {
        if c == INF {
            continue;
        }
        let v = c.saturating_add(add(t));
        if v < best.0 {
            best = (v, t);
        }
    }
    best
}

/// Why no holds work: where the robots block each other.
#[derive(Debug, Clone, PartialEq)]
pub struct Blocked {
    /// Robot A, its via point reached last, and its own sample at the farthest free cell.
    pub a: (usize, usize, usize),
    /// Robot B, likewise.
    pub b: (usize, usize, usize),
    /// The pair of volumes that collide where they would go next.
    pub pair: Option<PairDistance>,
}

/// The holds of two robots, beside their best start delay and the idealized bound.
#[derive(Debug, Clone, PartialEq)]
pub struct HoldsPlan {
    /// The two robots (A, B), 0-based.
    pub robots: (usize, usize),
    /// Their rest samples.
    pub rest_samples: (Vec<usize>, Vec<usize>),
    /// The best path with holds at rest samples, when there is one.
    pub path: Option<HoldPath>,
    /// Its holds (robot, via point, own sample, samples).
    pub holds: Vec<Hold>,
    /// The best start delay: (delayed robot, delay, makespan), by the map at samples.
    pub start_delay: Option<(usize, usize, usize)>,
    /// The idealized optimum's makespan (holds at any sample).
    pub ideal: Option<usize>,
    /// When nothing works: where the robots block each other.
    pub blocked: Option<Blocked>,
    /// The map was too large to search (more than [`MAX_HOLD_CELLS`] cells).
    pub too_large: bool,
    /// Whether `ideal` was computed: false when the map was too large, and for robots without
    /// via points on maps of more than [`IDEAL_CELLS_WITHOUT_VIA_POINTS`] cells (then the holds
    /// come from the start delays alone, see [`from_start_delays`], and the idealized bound
    /// alone would need every cell). None in `ideal` means nothing works only when this holds.
    pub ideal_computed: bool,
}

impl HoldsPlan {
    /// The makespan with holds.
    #[must_use]
    pub fn makespan(&self) -> Option<usize> {
        self.path.as_ref().map(HoldPath::makespan)
    }

    /// The idealized makespan (a lower bound).
    #[must_use]
    pub fn ideal_makespan(&self) -> Option<usize> {
        self.ideal
    }

    /// The holds of robot `r`.
    pub fn holds_of(&self, r: usize) -> impl Iterator<Item = &Hold> {
        self.holds.iter().filter(move |h| h.robot == r)
    }

    /// The global-to-own sample map of robot `r` along the path: own sample at each global
    /// sample `0..=makespan`.
    #[must_use]
    pub fn own_samples(&self, r: usize) -> Option<Vec<usize>> {
        let path = self.path.as_ref()?;
        if r == self.robots.0 {
            Some(path.cells.iter().map(|c| c.0).collect())
        } else if r == self.robots.1 {
            Some(path.cells.iter().map(|c| c.1).collect())
        } else {
            None
        }
    }
}

/// Whether a rest mask marks nothing at rest but its first and last sample.
fn start_and_end_only(mask: &[bool]) -> bool {
    mask.len() < 3 || mask.iter().skip(1).take(mask.len() - 2).all(|&m| !m)
}

/// The answer of [`solve`] for robots without via points, from the map's start delays alone
/// (O(T) reads of its per-delay summaries, no cell visited); None when it does not apply:
/// a robot at rest at some sample other than its start and its end, a motion of no samples,
/// or a map the build did not decide completely (its delays then read as colliding).
///
/// # Why it is the same answer
/// With rest samples only at `0` and `T`, an axis step is allowed only in row 0, column 0,
/// the last row and the last column. A path that leaves row 0 and column 0 by a diagonal step
/// can take no axis step until it reaches the last row or column, where the robot that has
/// finished rests and only the other advances. From `(0, 0)` a path is therefore: `d` steps
/// along row 0 (A held at its start: A delayed by `d`) or along column 0 (B delayed by `d`),
/// then the diagonal, then the edge. That is exactly the path of a start delay; delays of B
/// beyond `T_A` (of A beyond `T_B`) visit the same cells as `T_A` (`T_B`). The costs, as
/// (steps, holds, samples B is held): delay 0 costs `(max(T_A, T_B), 0, 0)`, the least, so it
/// wins when free. Otherwise B delayed by `d ≥ 1` costs `(max(T_A, T_B + d), 1, d)` and A
/// delayed by `d ≥ 1` costs `(max(T_B, T_A + d), 1, 0)`. The least steps come from the
/// smallest free delay of each; on equal steps A's delay wins (0 samples of B held); among
/// B's delays of equal steps the smallest `d` wins. The one remaining tie: several free
/// delays `d ≤ T_B − T_A` of A all cost `(T_B, 1, 0)`. The dense programme then recovers the
/// path from the far corner back along the last row, taking the diagonal predecessor first
/// on equal costs, so it returns the largest of them; so does this.
#[must_use]
pub fn from_start_delays(
    map: &CollisionMap,
    rest_a: &[bool],
    rest_b: &[bool],
) -> Option<Option<HoldPath>> {
    let (rows, cols) = map.dims();
    if rows < 2
        || cols < 2
        || !map.complete()
        || !start_and_end_only(rest_a)
        || !start_and_end_only(rest_b)
    {
        return None;
    }
    let (ta, tb) = (rows - 1, cols - 1);
    // Own samples at global sample k when `held` is delayed by `d`.
    let path = |a_held: bool, d: usize, makespan: usize| HoldPath {
        cells: (0..=makespan)
            .map(|k| {
                if a_held {
                    (k.saturating_sub(d).min(ta), k.min(tb))
                } else {
                    (k.min(ta), k.saturating_sub(d).min(tb))
                }
            })
            .collect(),
    };
    if map.is_free(0) {
        return Some(Some(path(false, 0, ta.max(tb))));
    }
    let first_from_1 = |iv: &[(usize, usize)]| {
        iv.iter()
            .find(|&&(_, hi)| hi >= 1)
            .map(|&(lo, _)| lo.max(1))
    };
    let b_free = map.free_delays(ta);
    let a_free = map.transposed().free_delays(tb);
    let b = first_from_1(&b_free).map(|d| (ta.max(tb + d), d));
    let a = first_from_1(&a_free).map(|d| (tb.max(ta + d), d));
    Some(match (a, b) {
        (Some((ma, da)), b) if b.is_none_or(|(mb, _)| ma <= mb) => {
            // Equal steps for every free delay of A up to T_B − T_A: the largest one.
            let d = if ta + da <= tb {
                a_free
                    .iter()
                    .filter(|&&(lo, _)| lo <= tb - ta)
                    .map(|&(_, hi)| hi.min(tb - ta))
                    .next_back()
                    .unwrap_or(da)
            } else {
                da
            };
            Some(path(true, d, ma))
        }
        (_, Some((mb, db))) => Some(path(false, db, mb)),
        (_, None) => None,
    })
}

/// Which via point holds own sample `s`.
#[must_use]
pub fn via_point_of(vias: &[ViaPoint], s: usize) -> usize {
    vias.iter()
        .position(|v| v.first <= s && s <= v.last)
        .unwrap_or_else(|| {
            vias.iter()
                .filter(|v| v.first <= s)
                .count()
                .saturating_sub(1)
        })
}

/// A boolean per own sample `0..=T`: whether it is a rest sample.
#[must_use]
pub fn rest_mask(motion: &Motion) -> Vec<bool> {
    let mut mask = vec![false; motion.duration() + 1];
    for s in motion.rest_samples() {
        if let Some(m) = mask.get_mut(s) {
            *m = true;
        }
    }
    mask
}

/// Holds for robots `a` and `b` on their collision map `map` (A = rows), with the start-delay
/// comparison up to `max_delay` for either robot.
#[must_use]
pub fn plan_holds(
    tracks: &Tracks,
    map: &CollisionMap,
    motions: (&Motion, &Motion),
    max_delay: usize,
) -> HoldsPlan {
    let robots = map.robots();
    let (rows, cols) = map.dims();
    let rest_samples = (motions.0.rest_samples(), motions.1.rest_samples());
    let too_large = rows.saturating_mul(cols) > MAX_HOLD_CELLS;
    let (mask_a, mask_b) = (rest_mask(motions.0), rest_mask(motions.1));
    let (ta, tb) = (rows - 1, cols - 1);
    let shortcut = if too_large {
        None
    } else {
        from_start_delays(map, &mask_a, &mask_b)
    };
    let (path, ideal, ideal_computed) = match shortcut {
        Some(path) => {
            // No via points: the idealized bound needs every cell, so only small maps get it.
            let m = path.as_ref().map(HoldPath::makespan);
            if m == Some(ta.max(tb)) {
                (path, m, true)
            } else if rows * cols <= IDEAL_CELLS_WITHOUT_VIA_POINTS {
                let ideal = ideal_makespan_grid(rows, cols, &map.collision_bits());
                (path, ideal, true)
            } else {
                (path, None, false)
            }
        }
        None if too_large => (None, None, false),
        None => {
            // Every cell read once from the map into a bit grid, which both searches read.
            let grid = map.collision_bits();
            let path = solve_grid(rows, cols, &grid, &mask_a, &mask_b);
            // No plan finishes before the longer motion does: when the holds reach that, so
            // does the idealized bound, without a second search.
            let ideal = match path.as_ref().map(HoldPath::makespan) {
                Some(m) if m == ta.max(tb) => Some(m),
                _ => ideal_makespan_grid(rows, cols, &grid),
            };
            (path, ideal, true)
        }
    };
    let b_late = map
        .free_delays(max_delay)
        .first()
        .map(|&(d, _)| (robots.1, d, ta.max(tb + d)));
    let a_late = map
        .transposed()
        .free_delays(max_delay)
        .first()
        .map(|&(d, _)| (robots.0, d, tb.max(ta + d)));
    let start_delay = match (b_late, a_late) {
        (Some(b), Some(a)) => Some(if a.2 < b.2 { a } else { b }),
        (b, a) => b.or(a),
    };
    let vias = (motions.0.via_points(), motions.1.via_points());
    let holds = path.as_ref().map_or_else(Vec::new, |p| {
        p.holds(rows, cols, robots)
            .into_iter()
            .map(|mut h| {
                let v = if h.robot == robots.0 {
                    &vias.0
                } else {
                    &vias.1
                };
                h.via_point = via_point_of(v, h.after_sample);
                h
            })
            .collect()
    });
    let blocked = if path.is_none() && !too_large {
        Some(blocked(tracks, map, &mask_a, &mask_b, &vias))
    } else {
        None
    };
    HoldsPlan {
        robots,
        rest_samples,
        path,
        holds,
        start_delay,
        ideal,
        blocked,
        too_large,
        ideal_computed,
    }
}

/// Where the robots stop each other: the farthest cell (most progress `i + j`) that the plans
/// with holds reach, and the pair of volumes in the cell they would step into.
fn blocked(
    tracks: &Tracks,
    map: &CollisionMap,
    rest_a: &[bool],
    rest_b: &[bool],
    vias: &(Vec<ViaPoint>, Vec<ViaPoint>),
) -> Blocked {
    let (rows, cols) = map.dims();
    let (last_i, last_j) = (rows - 1, cols - 1);
    let rest = |v: &[bool], s: usize| v.get(s).copied().unwrap_or(false);
    let mut reach = vec![false; rows * cols];
    let mut far = (0, 0);
    if !map.collides(0, 0) {
        for i in 0..rows {
            for j in 0..cols {
                let here = i == 0 && j == 0
                    || !map.collides(i, j)
                        && (i > 0 && j > 0 && reach[(i - 1) * cols + j - 1]
                            || j > 0
                                && (i == last_i || rest(rest_a, i))
                                && reach[i * cols + j - 1]
                            || i > 0
                                && (j == last_j || rest(rest_b, j))
                                && reach[(i - 1) * cols + j]);
                reach[i * cols + j] = here;
                if here && i + j > far.0 + far.1 {
                    far = (i, j);
                }
            }
        }
    }
    let (i, j) = far;
    // The cell it would go to next: the diagonal, else the one step that is allowed.
    let next = if map.collides(0, 0) {
        (0, 0)
    } else if i < last_i && j < last_j {
        (i + 1, j + 1)
    } else {
        ((i + 1).min(last_i), (j + 1).min(last_j))
    };
    let (ra, rb) = map.robots();
    Blocked {
        a: (ra, via_before(&vias.0, i), i),
        b: (rb, via_before(&vias.1, j), j),
        pair: worst_pair(tracks, (ra, next.0), (rb, next.1)),
    }
}

/// The last via point at or before own sample `s`.
fn via_before(vias: &[ViaPoint], s: usize) -> usize {
    vias.iter()
        .filter(|v| v.first <= s)
        .count()
        .saturating_sub(1)
}

/// The pair of volumes with the smallest clearance between robot `a` at its sample and robot
/// `b` at its, lower robot first.
#[must_use]
pub fn worst_pair(
    tracks: &Tracks,
    (ra, sa): (usize, usize),
    (rb, sb): (usize, usize),
) -> Option<PairDistance> {
    let ((ra, sa), (rb, sb)) = if ra <= rb {
        ((ra, sa), (rb, sb))
    } else {
        ((rb, sb), (ra, sa))
    };
    let va = tracks.volumes_at(ra, sa);
    let vb = tracks.volumes_at(rb, sb);
    let mut best: Option<PairDistance> = None;
    for (x, a) in va.iter().enumerate() {
        for (y, b) in vb.iter().enumerate() {
            let p = PairDistance::measure(
                VolumeId {
                    robot: ra,
                    volume: x,
                },
                a,
                VolumeId {
                    robot: rb,
                    volume: y,
                },
                b,
                tracks.margin_mm(),
            );
            if best.is_none_or(|q| p.clearance_mm() < q.clearance_mm()) {
                best = Some(p);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every monotone hold plan by brute force: the fewest steps over all paths (BFS).
    fn brute(
        rows: usize,
        cols: usize,
        blocked: &[(usize, usize)],
        ra: &[bool],
        rb: &[bool],
    ) -> Option<usize> {
        let free = |i: usize, j: usize| !blocked.contains(&(i, j));
        if !free(0, 0) {
            return None;
        }
        let mut layer = vec![(0, 0)];
        for k in 0..=rows + cols {
            if layer.contains(&(rows - 1, cols - 1)) {
                return Some(k);
            }
            let mut next = Vec::new();
            for &(i, j) in &layer {
                let mut steps = vec![];
                if i + 1 < rows && j + 1 < cols {
                    steps.push((i + 1, j + 1));
                }
                if j + 1 < cols && (i + 1 == rows || ra[i]) {
                    steps.push((i, j + 1));
                }
                if i + 1 < rows && (j + 1 == cols || rb[j]) {
                    steps.push((i + 1, j));
                }
                for c in steps {
                    if free(c.0, c.1) && !next.contains(&c) {
                        next.push(c);
                    }
                }
            }
            layer = next;
        }
        None
    }

    #[test]
    fn a_hold_at_a_via_point_passes_a_block_that_no_diagonal_can() {
        // 6 × 6 map; the block at (3, 3) sits on the main diagonal. A rests at i = 2.
        let blocked = [(3, 3)];
        let ra = [true, false, true, false, false, true];
        let rb = [true, false, false, false, false, true];
        let p = solve(6, 6, |i, j| blocked.contains(&(i, j)), &ra, &rb).unwrap();
        assert_eq!(Some(p.makespan()), brute(6, 6, &blocked, &ra, &rb));
        // Hold A one sample at i = 2 (or B at the start): 6 steps either way; the tie goes
        // to A (the earlier robot).
        assert_eq!(p.makespan(), 6);
        let holds = p.holds(6, 6, (0, 1));
        assert_eq!(holds.len(), 1);
        assert_eq!(holds[0].robot, 0);
        for c in &p.cells {
            assert!(!blocked.contains(c));
        }
    }

    #[test]
    fn nothing_works_when_the_only_rest_is_blocked() {
        // Both start at rest only; the whole column j = 1 is blocked for i ≥ 0 except none.
        let blocked: Vec<(usize, usize)> = (0..4).map(|i| (i, 1)).collect();
        let ra = [true, false, false, true];
        let rb = [true, false, false, true];
        assert!(solve(4, 4, |i, j| blocked.contains(&(i, j)), &ra, &rb).is_none());
        assert_eq!(brute(4, 4, &blocked, &ra, &rb), None);
    }
}
