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
use crate::motion::{Motion, ViaPoint};

/// The most map cells the holds are computed for (rows × columns, about 1 byte each).
pub const MAX_HOLD_CELLS: usize = 64_000_000;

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
#[must_use]
pub fn solve(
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

/// The idealized optimum: the fewest steps from `(0, 0)` to the far corner when either robot
/// may stop at any sample (each step advances one robot or both); None when no path is free.
#[must_use]
pub fn ideal_makespan(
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
    // Every cell read once from the map into a bit grid, which both searches then read.
    let grid = if too_large {
        Vec::new()
    } else {
        map.collision_bits()
    };
    let collides = |i: usize, j: usize| {
        let n = i * cols + j;
        grid.get(n / 64).is_none_or(|w| w & (1 << (n % 64)) != 0)
    };
    let path = solve(rows, cols, collides, &mask_a, &mask_b);
    let (ta, tb) = (rows - 1, cols - 1);
    // No plan finishes before the longer motion does: when the holds reach that, so does the
    // idealized bound, without a second search.
    let ideal = match path.as_ref().map(HoldPath::makespan) {
        Some(m) if m == ta.max(tb) => Some(m),
        _ if too_large => None,
        _ => ideal_makespan(rows, cols, collides),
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
