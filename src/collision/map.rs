//! The collision map of two robots: the clearance of every (sample of A, sample of B) cell.
//!
//! - `build`: the quadtree over blocks of samples that decides every cell, most of them a
//!   block at a time, the rest with the SIMD kernel and the f64 reference near the threshold.
//! - `delays`: per-diagonal and edge summaries that answer every start delay in O(1).
//! - `cells`: per-cell access for views (which decided block holds each tile).
//!
//! This is Lee & Lee's collision map (1987), the coordination diagram of O'Donnell &
//! Lozano-Pérez (1989): with robot A not delayed and robot B delayed by `d`, global sample `k`
//! pairs A's sample `min(k, T_A)` with B's sample `clamp(k − d, 0, T_B)`, so a delay is a path
//! through the map (down column 0 while B waits, along the diagonal `i − j = d`, then along the
//! last row or column), and one map answers every delay at once. It is computed once per pair
//! and cached in the [`Tracks`]; the delay searches of [`crate::plan::search`] read it.
//!
//! # What each cell holds
//!
//! [`CollisionMap::collides`] is exact for every cell and costs O(1): the build decided every
//! cell. [`CollisionMap::clearance`] is exact too, but the build computes clearance only where
//! it had to (it compares squared distances, and most cells it never touches one by one), so
//! this measures the cell with the scalar reference on demand (a few hundred nanoseconds).
//! [`CollisionMap::clearance_bounds`] is the cheap alternative for drawing a large map: the
//! bounds of the block that decided the cell, in O(1), flagged by their width.
//!
//! ```
//! use workcell::collision::Tracks;
//! use workcell::collision::map::CollisionMap;
//! use workcell::input::scenario::builtin::default_scenario;
//!
//! let scenario = default_scenario().unwrap();
//! let tracks = Tracks::new(&scenario);
//! // Robot 1 (index 0) waits for none, robot 2 (index 1) is delayed.
//! let map = CollisionMap::new(&tracks, 0, 1).unwrap();
//! assert_eq!(map.dims(), (51, 51));
//! assert_eq!(map.free_delays(150), vec![(2, 150)]);
//! assert!(map.collides(36, 36) && !map.is_free(0));
//! assert!(map.clearance(36, 36) < 0.0);
//! ```

mod bits;
pub(crate) mod build;
pub(crate) mod decided;
pub mod summary;
#[cfg(test)]
mod tests;
pub(crate) mod tiles;

use std::ops::Range;
use std::sync::Arc;

use crate::collision::dense::{DenseRows, Robots};
use crate::collision::map::build::MapCore;
use crate::collision::map::decided::Kind;
use crate::collision::map::tiles::TileIndex;
use crate::collision::path::PairPath;
use crate::collision::rules::{Fetch, Rules};
use crate::collision::soa::{LEAF, VolumeTrack};
use crate::collision::{PairDistance, Tracks};
use crate::kernel::simd::{self, Isa, LANES, Lanes, Op};

pub use build::MapStats;

/// Why a map cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum MapError {
    /// A robot index past the last robot.
    #[error("robot {robot} does not exist; the scenario has {robots} robots")]
    NoSuchRobot {
        /// The 1-based robot number asked for.
        robot: usize,
        /// How many robots there are.
        robots: usize,
    },
    /// Both robots are the same.
    #[error("a collision map needs two different robots; both are robot {0}")]
    SameRobot(usize),
}

/// Bounds on one cell's clearance, mm: `lower_mm <= clearance <= upper_mm`.
///
/// Where the build decided the cell one by one the bounds are those of its 8 × 8 leaf; where it
/// decided a whole block they are the block's, which can be wide. Either way the sign is
/// right: `upper_mm < 0` for a colliding cell decided by bounds, `lower_mm >= 0` for a free one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClearanceBounds {
    /// A lower bound, mm (may be −∞).
    pub lower_mm: f64,
    /// An upper bound, mm (may be +∞).
    pub upper_mm: f64,
}

/// The smallest clearance along one delay's path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathMinimum {
    /// The global sample.
    pub k: usize,
    /// The cell `(i, j)`: A's and B's local samples.
    pub cell: (usize, usize),
    /// The volume pair, measured by the reference (lower robot index first).
    pub pair: PairDistance,
}

/// The collision map of robot A (rows, not delayed) against robot B (columns, delayed).
#[derive(Clone, Debug)]
pub struct CollisionMap {
    core: Arc<MapCore>,
    data: Tracks,
    /// A is the higher robot index: public `(i, j)` is internal `(j, i)`.
    transposed: bool,
}

impl CollisionMap {
    /// The map of robots `a` (rows) and `b` (columns, the delayed one), 0-based, built now.
    /// ([`crate::collision::MapCache::map`] keeps the maps it builds.)
    ///
    /// # Errors
    /// A robot that does not exist, or `a == b`.
    pub fn new(tracks: &Tracks, a: usize, b: usize) -> Result<Self, MapError> {
        Self::check(tracks, a, b)?;
        let (lo, hi) = (a.min(b), a.max(b));
        Ok(Self::from_core(
            Arc::new(MapCore::build(tracks, lo, hi)),
            tracks,
            a > b,
        ))
    }

    /// The map made of a built core.
    pub(crate) fn from_core(core: Arc<MapCore>, tracks: &Tracks, transposed: bool) -> Self {
        Self {
            core,
            data: tracks.clone(),
            transposed,
        }
    }

    /// Whether `a` and `b` make a map of `tracks`.
    pub(crate) fn check(tracks: &Tracks, a: usize, b: usize) -> Result<(), MapError> {
        let robots = tracks.robots();
        for r in [a, b] {
            if r >= robots {
                return Err(MapError::NoSuchRobot {
                    robot: r + 1,
                    robots,
                });
            }
        }
        if a == b {
            return Err(MapError::SameRobot(a + 1));
        }
        Ok(())
    }

    /// The same map with A and B exchanged (rows become columns): delaying A instead.
    #[must_use]
    pub fn transposed(&self) -> Self {
        Self {
            transposed: !self.transposed,
            ..self.clone()
        }
    }

    /// `(A, B)`: the row robot and the delayed column robot, 0-based.
    #[must_use]
    pub fn robots(&self) -> (usize, usize) {
        if self.transposed {
            (self.core.hi, self.core.lo)
        } else {
            (self.core.lo, self.core.hi)
        }
    }

    /// Rows: A's samples, `T_A + 1`.
    #[must_use]
    pub fn rows(&self) -> usize {
        if self.transposed {
            self.core.cols
        } else {
            self.core.rows
        }
    }

    /// Columns: B's samples, `T_B + 1`.
    #[must_use]
    pub fn cols(&self) -> usize {
        if self.transposed {
            self.core.rows
        } else {
            self.core.cols
        }
    }

    /// `(rows, cols)`.
    #[must_use]
    pub fn dims(&self) -> (usize, usize) {
        (self.rows(), self.cols())
    }

    /// Whether the build decided every cell: false when it ran out of its budget of cells
    /// decided one by one ([`crate::input::limits::MAX_KERNEL_CELLS`]); such a map calls no delay free.
    #[must_use]
    pub fn complete(&self) -> bool {
        self.core.complete()
    }

    /// Where the build's work went.
    #[must_use]
    pub fn stats(&self) -> MapStats {
        self.core.stats
    }

    /// Whether delaying B by `d` samples removes every collision between A and B.
    #[must_use]
    pub fn is_free(&self, d: usize) -> bool {
        if self.transposed {
            self.core.summary.row_delay_free(d)
        } else {
            self.core.summary.column_delay_free(d)
        }
    }

    /// Every free delay of B in `0..=max_delay`, as closed ascending intervals.
    #[must_use]
    pub fn free_delays(&self, max_delay: usize) -> Vec<(usize, usize)> {
        summary::free_intervals(max_delay, |d| self.is_free(d))
    }

    /// The last global sample of delay `d`'s path: `max(T_A, T_B + d)`.
    #[must_use]
    pub fn horizon(&self, d: usize) -> usize {
        (self.rows() - 1).max(self.cols() - 1 + d)
    }

    /// The cell `(i, j)` of delay `d`'s path at global sample `k`.
    #[must_use]
    pub fn path_cell(&self, d: usize, k: usize) -> (usize, usize) {
        (
            k.min(self.rows() - 1),
            k.saturating_sub(d).min(self.cols() - 1),
        )
    }

    /// Delay `d`'s path: the cell at every global sample `k = 0..=horizon(d)`, in order.
    pub fn path(&self, d: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..=self.horizon(d)).map(move |k| self.path_cell(d, k))
    }

    fn pair_path(&self, d: usize) -> PairPath {
        let (da, db) = if self.transposed { (d, 0) } else { (0, d) };
        PairPath::new(&self.data, self.core.lo, da, self.core.hi, db)
    }

    /// The smallest clearance along delay `d`'s path, exact (the reference's numbers); the
    /// earliest sample wins ties. Only chunks of the path whose bounds could beat the best so
    /// far are measured.
    #[must_use]
    pub fn path_min_clearance(&self, d: usize) -> Option<PathMinimum> {
        let (k, pair) = self.pair_path(d).minimum(&self.data)?;
        Some(PathMinimum {
            k,
            cell: self.path_cell(d, k),
            pair,
        })
    }

    /// The first global sample at which delay `d`'s path collides, if any.
    #[must_use]
    pub fn first_collision(&self, d: usize) -> Option<usize> {
        self.pair_path(d).first_collision(&self.data)
    }

    fn internal(&self, i: usize, j: usize) -> (usize, usize) {
        if self.transposed { (j, i) } else { (i, j) }
    }

    fn tiles(&self) -> &TileIndex {
        self.core
            .tiles
            .get_or_init(|| TileIndex::new(&self.core.decided, self.core.rows, self.core.cols))
    }

    /// Whether cell `(i, j)` (A's sample `i`, B's sample `j`) collides: exact, O(1).
    ///
    /// Cells outside the map read as their nearest edge cell, as samples do.
    #[must_use]
    pub fn collides(&self, i: usize, j: usize) -> bool {
        let (i, j) = self.clamped(i, j);
        let (x, y) = self.internal(i, j);
        match self.tiles().at(&self.core.decided, x, y) {
            Some(d) => d.collides(x, y),
            None => self.data.cell_collides(self.core.lo, x, self.core.hi, y),
        }
    }

    fn clamped(&self, i: usize, j: usize) -> (usize, usize) {
        (i.min(self.rows() - 1), j.min(self.cols() - 1))
    }

    /// The clearance of cell `(i, j)`: the minimum over volume pairs of distance − threshold,
    /// mm, exactly as the reference measures it. Computed on demand (see the module doc).
    #[must_use]
    pub fn clearance(&self, i: usize, j: usize) -> f64 {
        let (i, j) = self.clamped(i, j);
        let (x, y) = self.internal(i, j);
        self.data.cell_clearance(self.core.lo, x, self.core.hi, y)
    }

    /// The clearance of every cell `(rows[r], cols[c])`, row-major, mm: a grid for drawing.
    ///
    /// Computed by a SIMD kernel with one square root per volume pair per cell (no bounds, no
    /// shortcuts), compiled for the best instruction set this CPU has. The
    /// values agree with [`Self::clearance`] to about 1e-6 of the scene's size (under 0.002 mm
    /// for a PUMA cell; the tests hold them to 1e-3 mm); where coordinates are too large for the
    /// fast kernels, they are the reference's.
    ///
    /// Consecutive columns (`cols[k] = cols[0] + k`) take the dense kernel (eight cells to a
    /// vector, fused and software-pipelined): for two PUMA560s about 3.2 ns a cell with
    /// AVX-512, 6 ns with AVX2 and 14 ns on baseline x86-64, on one core. Any other column list
    /// takes the gathering kernel (eight cells to a call of `Rules::clearance`, on the same
    /// instruction set), about 16 ns a cell.
    #[must_use]
    pub fn clearance_grid(&self, rows: &[usize], cols: &[usize]) -> Vec<f64> {
        self.clearance_grid_on(Isa::best(), rows, cols)
    }

    /// [`Self::clearance_grid`] compiled for `isa` (the baseline when this CPU lacks it): for
    /// comparing instruction sets.
    #[must_use]
    pub fn clearance_grid_on(&self, isa: Isa, rows: &[usize], cols: &[usize]) -> Vec<f64> {
        let mut out = Vec::new();
        self.clearance_grid_into(isa, rows, cols, &mut out);
        out
    }

    /// [`Self::clearance_grid_on`] into `out` (cleared first), so that a caller drawing many
    /// grids reuses one buffer.
    pub fn clearance_grid_into(
        &self,
        isa: Isa,
        rows: &[usize],
        cols: &[usize],
        out: &mut Vec<f64>,
    ) {
        if self.dense_grid(isa, rows, cols, out).is_none() {
            self.gathered_grid(isa, rows, cols, out);
        }
    }

    /// The dense kernel's grid into `out`, when `cols` is a run of consecutive columns inside
    /// the map; `None` (and `out` unspecified) otherwise.
    fn dense_grid(
        &self,
        isa: Isa,
        rows: &[usize],
        cols: &[usize],
        out: &mut Vec<f64>,
    ) -> Option<()> {
        let (&first, &last_col) = (cols.first()?, cols.last()?);
        let consecutive = cols.iter().enumerate().all(|(k, &j)| j == first + k);
        let last = (self.rows() - 1, self.cols() - 1);
        let data = &self.data;
        let (lo, hi) = (self.core.lo, self.core.hi);
        let rules = data.rules(lo, hi);
        if !consecutive || last_col > last.1 || !rules.fast {
            return None;
        }
        let (s_lo, s_hi) = (data.geometry.soa.get(lo)?, data.geometry.soa.get(hi)?);
        let fixed: Vec<usize> = rows.iter().map(|&i| i.min(last.0)).collect();
        out.clear();
        out.resize(rows.len() * cols.len(), 0.0);
        let done = simd::dispatch_on(
            isa,
            DenseRows {
                robots: Robots {
                    rules: &rules,
                    lo: &s_lo.volumes,
                    hi: &s_hi.volumes,
                    transposed: self.transposed,
                },
                fixed: &fixed,
                first,
                width: cols.len(),
                fuse: true,
                out,
            },
        );
        done.then_some(())
    }

    /// The gathering kernel's grid: any rows and columns, eight cells to a kernel call
    /// (runs and broadcasts where the columns allow).
    fn gathered_grid(&self, isa: Isa, rows: &[usize], cols: &[usize], out: &mut Vec<f64>) {
        out.clear();
        let data = &self.data;
        let (lo, hi) = (self.core.lo, self.core.hi);
        let rules = data.rules(lo, hi);
        let (Some(s_lo), Some(s_hi)) = (data.geometry.soa.get(lo), data.geometry.soa.get(hi))
        else {
            return;
        };
        if !rules.fast {
            for &i in rows {
                out.extend(cols.iter().map(|&j| self.clearance(i, j)));
            }
            return;
        }
        simd::dispatch_on(
            isa,
            Gathered {
                rules: &rules,
                lo: &s_lo.volumes,
                hi: &s_hi.volumes,
                transposed: self.transposed,
                last: (self.rows() - 1, self.cols() - 1),
                rows,
                cols,
                out,
            },
        );
    }

    /// Cheap bounds on cell `(i, j)`'s clearance: those of the block that decided it, O(1).
    #[must_use]
    pub fn clearance_bounds(&self, i: usize, j: usize) -> ClearanceBounds {
        let (i, j) = self.clamped(i, j);
        let (x, y) = self.internal(i, j);
        match self.tiles().at(&self.core.decided, x, y) {
            Some(d) => ClearanceBounds {
                lower_mm: d.lower,
                upper_mm: d.upper,
            },
            None => ClearanceBounds {
                lower_mm: f64::NEG_INFINITY,
                upper_mm: f64::INFINITY,
            },
        }
    }

    /// Whether any cell in rows `rows` × columns `cols` collides (for downsampled views).
    #[must_use]
    pub fn region_collides(&self, rows: Range<usize>, cols: Range<usize>) -> bool {
        let rows = rows.start..rows.end.min(self.rows());
        let cols = cols.start..cols.end.min(self.cols());
        if rows.is_empty() || cols.is_empty() {
            return false;
        }
        let (ri, rj) = if self.transposed {
            (cols, rows)
        } else {
            (rows, cols)
        };
        let decided = &self.core.decided;
        let tiles = self.tiles();
        let leaf = LEAF;
        for ti in ri.start / leaf..ri.end.div_ceil(leaf) {
            for tj in rj.start / leaf..rj.end.div_ceil(leaf) {
                let Some(d) = tiles.at(decided, ti * leaf, tj * leaf) else {
                    continue;
                };
                let hit = match d.kind {
                    Kind::Free => false,
                    Kind::Collide => true,
                    Kind::Leaf(_) => {
                        let i_range = (ti * leaf).max(ri.start)..((ti + 1) * leaf).min(ri.end);
                        i_range.into_iter().any(|x| {
                            ((tj * leaf).max(rj.start)..((tj + 1) * leaf).min(rj.end))
                                .any(|y| d.collides(x, y))
                        })
                    }
                };
                if hit {
                    return true;
                }
            }
        }
        false
    }
}

/// The clearance of every cell `(rows[r], cols[c])`, row-major, through [`Rules::clearance`].
struct Gathered<'a> {
    rules: &'a Rules,
    lo: &'a [VolumeTrack],
    hi: &'a [VolumeTrack],
    /// Whether the public rows are `hi`'s samples.
    transposed: bool,
    /// The last public row and column.
    last: (usize, usize),
    rows: &'a [usize],
    cols: &'a [usize],
    out: &'a mut Vec<f64>,
}

impl Op for Gathered<'_> {
    type Output = ();

    #[inline(always)]
    fn run<L: Lanes>(self, l: L) {
        let Self {
            rules,
            lo,
            hi,
            transposed,
            last,
            rows,
            cols,
            out,
        } = self;
        out.reserve(rows.len() * cols.len());
        for &i in rows {
            let i = i.min(last.0);
            for group in cols.chunks(LANES) {
                let mut idx = [0; LANES];
                for (slot, &j) in idx.iter_mut().zip(
                    group
                        .iter()
                        .chain(std::iter::repeat(group.last().unwrap_or(&0))),
                ) {
                    *slot = j.min(last.1);
                }
                let (lo_fetch, hi_fetch) = if transposed {
                    (Fetch::of(idx), Fetch::Splat(i))
                } else {
                    (Fetch::Splat(i), Fetch::of(idx))
                };
                let c = rules.clearance_at(l, lo, lo_fetch, hi, hi_fetch);
                out.extend_from_slice(c.get(..group.len()).unwrap_or_default());
            }
        }
    }
}
