//! Per-cell access to a built map: which decided rectangle holds each 8 × 8 tile.
//!
//! The build keeps only the list of decided rectangles (blocks and leaves), which is what the
//! delay summaries need. A view that asks about single cells gets this index, built once on
//! first use in O(tiles): every rectangle's corners are multiples of the tile size, so each tile
//! belongs to exactly one rectangle.

use crate::collision::map::decided::Decided;
use crate::collision::soa::LEAF;

/// Tile → index of its rectangle in the decided list.
#[derive(Clone, Debug)]
pub(crate) struct TileIndex {
    cols: usize,
    entry: Vec<u32>,
}

impl TileIndex {
    /// Indexes `decided`, which tiles a `rows` × `cols` map.
    pub fn new(decided: &[Decided], rows: usize, cols: usize) -> Self {
        let tile_rows = rows.div_ceil(LEAF);
        let tile_cols = cols.div_ceil(LEAF);
        let mut entry = vec![u32::MAX; tile_rows * tile_cols];
        for (n, d) in decided.iter().enumerate() {
            let n = u32::try_from(n).unwrap_or(u32::MAX);
            for tr in d.i0 / LEAF..d.i1.div_ceil(LEAF) {
                let row = tr * tile_cols;
                for tc in d.j0 / LEAF..d.j1.div_ceil(LEAF) {
                    if let Some(slot) = entry.get_mut(row + tc) {
                        *slot = n;
                    }
                }
            }
        }
        Self {
            cols: tile_cols,
            entry,
        }
    }

    /// The rectangle holding cell `(i, j)`.
    pub fn at<'a>(&self, decided: &'a [Decided], i: usize, j: usize) -> Option<&'a Decided> {
        let n = *self.entry.get((i / LEAF) * self.cols + j / LEAF)?;
        decided.get(usize::try_from(n).ok()?)
    }
}
