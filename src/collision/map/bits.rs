//! The whole map as a bit grid, filled rectangle by rectangle from the build's decided list
//! (a block decided free costs nothing, one decided colliding a run of bits per row), for
//! searches that read every cell (the holds of [`crate::plan::search::holds`]).

use crate::collision::map::CollisionMap;
use crate::collision::map::decided::Kind;
use crate::collision::soa::LEAF;

impl CollisionMap {
    /// Bit `i · cols + j` set when cell `(i, j)` (public orientation) collides.
    #[must_use]
    pub fn collision_bits(&self) -> Vec<u64> {
        let (rows, cols) = self.dims();
        let mut bits = vec![0_u64; (rows * cols).div_ceil(64)];
        let mut set = |i: usize, j: usize| {
            if i < rows && j < cols {
                let n = i * cols + j;
                if let Some(w) = bits.get_mut(n / 64) {
                    *w |= 1 << (n % 64);
                }
            }
        };
        if !self.complete() {
            for i in 0..rows {
                for j in 0..cols {
                    if self.collides(i, j) {
                        set(i, j);
                    }
                }
            }
            return bits;
        }
        let (irows, icols) = (self.core.rows, self.core.cols);
        for d in &self.core.decided {
            match d.kind {
                Kind::Free => {}
                Kind::Collide => {
                    for x in d.i0..d.i1.min(irows) {
                        for y in d.j0..d.j1.min(icols) {
                            let (i, j) = self.internal(x, y);
                            set(i, j);
                        }
                    }
                }
                Kind::Leaf(mask) => {
                    if mask == 0 {
                        continue;
                    }
                    for r in 0..LEAF {
                        for c in 0..LEAF {
                            let (x, y) = (d.i0 + r, d.j0 + c);
                            if x < irows && y < icols && d.collides(x, y) {
                                let (i, j) = self.internal(x, y);
                                set(i, j);
                            }
                        }
                    }
                }
            }
        }
        bits
    }
}
