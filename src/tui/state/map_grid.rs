//! The collision map's clearance grid: what it was computed for, and the computation (the dense
//! SIMD kernel over the pixels the view shows), run as a job before a frame is drawn.

use std::sync::Arc;

use crate::plan::analysis::{Analysis, Observer};
use crate::tui::jobs::Progress;

/// What a grid was computed for.
#[derive(Debug, Clone)]
pub struct GridKey {
    /// The analysis.
    pub analysis: Arc<Analysis>,
    /// Robot A (columns) and robot B (rows).
    pub robots: (usize, usize),
    /// Columns and pixel rows.
    pub size: (usize, usize),
}

impl PartialEq for GridKey {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.analysis, &other.analysis)
            && self.robots == other.robots
            && self.size == other.size
    }
}

/// The map's clearance at each drawn pixel, and the free delays along its edge.
#[derive(Debug, Clone)]
pub struct MapGrid {
    /// What it was computed for.
    pub key: GridKey,
    /// Clearance, mm, pixel rows top to bottom, `size.0` per row.
    pub values: Vec<f64>,
    /// The largest finite clearance (at least 1), the top of the colour scale.
    pub top: f64,
    /// B's free start delays against A, closed intervals.
    pub free: Vec<(usize, usize)>,
    /// Whether `free` counts only this pair (not every robot and the substeps).
    pub pair_only: bool,
}

/// The sample of cell `cell` of `cells` over samples `0..=t`.
pub(in crate::tui) fn sample_of(cell: usize, cells: usize, t: usize) -> usize {
    (cell * (t + 1) / cells.max(1)).min(t)
}

/// Computes the grid for `key` (None when cancelled or the pair does not exist).
#[must_use]
pub fn compute_grid(key: &GridKey, progress: &Progress) -> Option<MapGrid> {
    let analysis = key.analysis.as_ref();
    let tracks = analysis.tracks();
    let (a, b) = key.robots;
    let (cols, pixel_rows) = key.size;
    // Rows are B's samples, columns A's: consecutive columns take the dense kernel.
    // The analysis keeps its maps: the view's pair is usually one the searches built.
    let map = analysis.map(b, a).ok()?;
    let (ta, tb) = (tracks.duration(a), tracks.duration(b));
    let mut rows: Vec<usize> = (0..pixel_rows)
        .map(|py| sample_of(pixel_rows - 1 - py, pixel_rows, tb))
        .collect();
    let col_samples: Vec<usize> = (0..cols).map(|px| sample_of(px, cols, ta)).collect();
    rows.dedup();
    let mut unique_rows = rows.clone();
    unique_rows.sort_unstable();
    unique_rows.dedup();
    progress.progress(0.1);
    if progress.cancelled() {
        return None;
    }
    // Every column of A when that is not much more work than the drawn ones (the dense
    // kernel is about five times faster per cell than gathering).
    let dense = ta < 5 * cols;
    let columns: Vec<usize> = if dense {
        (0..=ta).collect()
    } else {
        col_samples.clone()
    };
    let grid = map.clearance_grid(&unique_rows, &columns);
    let width = columns.len();
    let mut values = Vec::with_capacity(cols * pixel_rows);
    for py in 0..pixel_rows {
        let j = sample_of(pixel_rows - 1 - py, pixel_rows, tb);
        let r = unique_rows.binary_search(&j).unwrap_or(0);
        for (px, &i) in col_samples.iter().enumerate() {
            let c = if dense { i } else { px };
            values.push(grid.get(r * width + c).copied().unwrap_or(f64::INFINITY));
        }
    }
    progress.progress(0.9);
    let top = values
        .iter()
        .copied()
        .filter(|c| c.is_finite())
        .fold(1.0_f64, f64::max);
    let whole = tracks.robots() == 2 && b == analysis.delayed_robot();
    let free = if whole {
        analysis.exact.free_delays.clone()
    } else {
        analysis
            .map(a, b)
            .map(|m| m.free_delays(analysis.max_delay()))
            .unwrap_or_default()
    };
    Some(MapGrid {
        key: key.clone(),
        values,
        top,
        free,
        pair_only: !whole,
    })
}
