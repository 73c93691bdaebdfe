//! The decided rectangles a map build leaves: blocks decided by their bounds, and leaves of
//! cells decided one by one.

use crate::collision::soa::LEAF;

/// What a decided block of cells is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// Every cell is free (decided by the block's bounds).
    Free,
    /// Every cell collides (decided by the block's bounds).
    Collide,
    /// A leaf whose cells were decided one by one: bit `8·r + c` set when cell
    /// `(i0 + r, j0 + c)` collides.
    Leaf(u64),
}

/// A rectangle of cells `i0..i1` × `j0..j1` (internal orientation) and what it is.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Decided {
    /// First row.
    pub i0: usize,
    /// One past the last row.
    pub i1: usize,
    /// First column.
    pub j0: usize,
    /// One past the last column.
    pub j1: usize,
    /// Free, colliding, or a leaf mask.
    pub kind: Kind,
    /// A lower bound on every cell's clearance, mm.
    pub lower: f64,
    /// An upper bound on every cell's clearance, mm.
    pub upper: f64,
}

impl Decided {
    /// Whether cell `(i, j)` (inside the rectangle) collides.
    pub fn collides(&self, i: usize, j: usize) -> bool {
        match self.kind {
            Kind::Free => false,
            Kind::Collide => true,
            Kind::Leaf(mask) => {
                let bit = (i - self.i0) * LEAF + (j - self.j0);
                bit < 64 && mask & (1 << bit) != 0
            }
        }
    }
}
