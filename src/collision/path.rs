//! One robot pair's cells along the global samples under fixed start delays, checked fast.
//!
//! A start delay turns the pair's motion into a *path* of cells (sample of A, sample of B), one
//! per global sample `k`. These scans run the SIMD kernel over four consecutive `k` at a time
//! (contiguous loads where both robots move, broadcasts where one waits or rests), without a
//! collision map: what one delay check costs.

use wide::f64x4;

use crate::collision::PairDistance;
use crate::collision::bounds::spread;
use crate::collision::kernel::{Fetch, Gather, LANES, Side};
use crate::collision::track::TrackData;

/// Global samples per chunk when bounding a path's clearance.
const CHUNK: usize = 16;

/// Robots `ra` and `rb` (in that order) under delays `da` and `db`, over `k = 0..=horizon`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PairPath {
    /// First robot.
    pub ra: usize,
    /// Its start delay.
    pub da: usize,
    /// Second robot.
    pub rb: usize,
    /// Its start delay.
    pub db: usize,
    /// Last global sample: both have finished by then.
    pub horizon: usize,
}

impl PairPath {
    /// The path of robots `ra`, `rb` with their delays; the horizon is the later finish.
    pub fn new(data: &TrackData, ra: usize, da: usize, rb: usize, db: usize) -> Self {
        Self {
            ra,
            da,
            rb,
            db,
            horizon: (data.duration(ra) + da).max(data.duration(rb) + db),
        }
    }

    /// The cell at global sample `k`.
    pub fn cell(&self, data: &TrackData, k: usize) -> (usize, usize) {
        (
            data.local_sample(self.ra, self.da, k),
            data.local_sample(self.rb, self.db, k),
        )
    }

    fn lanes(&self, data: &TrackData, k0: usize) -> ([usize; LANES], [usize; LANES]) {
        let ks: [usize; LANES] = std::array::from_fn(|l| (k0 + l).min(self.horizon));
        (
            ks.map(|k| data.local_sample(self.ra, self.da, k)),
            ks.map(|k| data.local_sample(self.rb, self.db, k)),
        )
    }

    /// The first global sample where the pair collides, decided exactly as the reference does.
    pub fn first_collision(&self, data: &TrackData) -> Option<usize> {
        let (Some(sa), Some(sb)) = (data.soa.get(self.ra), data.soa.get(self.rb)) else {
            return None;
        };
        let rules = data.rules(self.ra, self.rb);
        for k0 in (0..=self.horizon).step_by(LANES) {
            let (ia, ib) = self.lanes(data, k0);
            let (mut hits, unsure) =
                rules.decide_at(&sa.volumes, Fetch::of(ia), &sb.volumes, Fetch::of(ib));
            for (l, (&i, &j)) in ia.iter().zip(&ib).enumerate() {
                if unsure & (1 << l) != 0 && data.cell_collides(self.ra, i, self.rb, j) {
                    hits |= 1 << l;
                }
            }
            if hits != 0 {
                // Lanes past the horizon repeat its cell, so the lowest set lane is the first.
                return Some(k0 + hits.trailing_zeros() as usize);
            }
        }
        None
    }

    /// The smallest clearance along the path: its global sample and pair, measured by the
    /// reference; the earliest sample and then the first pair win ties.
    ///
    /// Branch and bound: chunks of [`CHUNK`] samples get a lower bound from their
    /// representative cores and deviation radii (see [`crate::collision::bounds`]); chunks are
    /// measured exactly in order of that bound until the bound exceeds the best found.
    pub fn minimum(&self, data: &TrackData) -> Option<(usize, PairDistance)> {
        let (Some(sa), Some(sb)) = (data.soa.get(self.ra), data.soa.get(self.rb)) else {
            return None;
        };
        let rules = data.rules(self.ra, self.rb);
        if rules.pairs.is_empty() {
            return None;
        }
        let chunks = (self.horizon + 1).div_ceil(CHUNK);
        let mut lower = vec![f64::NEG_INFINITY; chunks];
        let (mut rho_a, mut rho_b) = (Vec::new(), Vec::new());
        for c0 in (0..chunks).step_by(LANES) {
            let mut rep_a = [0; LANES];
            let mut rep_b = [0; LANES];
            let mut ra_lanes = vec![[0.0; LANES]; sa.volumes.len()];
            let mut rb_lanes = vec![[0.0; LANES]; sb.volumes.len()];
            for l in 0..LANES {
                let c = (c0 + l).min(chunks - 1);
                let k0 = c * CHUNK;
                let k1 = (k0 + CHUNK - 1).min(self.horizon);
                let (a0, b0) = self.cell(data, k0);
                let (a1, b1) = self.cell(data, k1);
                rep_a[l] = usize::midpoint(a0, a1);
                rep_b[l] = usize::midpoint(b0, b1);
                spread(sa, a0, a1 + 1, rep_a[l], &mut rho_a);
                spread(sb, b0, b1 + 1, rep_b[l], &mut rho_b);
                for (v, r) in rho_a.iter().enumerate() {
                    if let Some(x) = ra_lanes.get_mut(v) {
                        x[l] = *r;
                    }
                }
                for (v, r) in rho_b.iter().enumerate() {
                    if let Some(x) = rb_lanes.get_mut(v) {
                        x[l] = *r;
                    }
                }
            }
            let ra4: Vec<f64x4> = ra_lanes.into_iter().map(f64x4::new).collect();
            let rb4: Vec<f64x4> = rb_lanes.into_iter().map(f64x4::new).collect();
            let bounds = rules.bound(
                Side {
                    tracks: &sa.volumes,
                    fetch: Gather(rep_a),
                },
                &ra4,
                Side {
                    tracks: &sb.volumes,
                    fetch: Gather(rep_b),
                },
                &rb4,
            );
            for (l, x) in bounds.lower.to_array().into_iter().enumerate() {
                if let Some(slot) = lower.get_mut(c0 + l) {
                    *slot = x;
                }
            }
        }
        let mut order: Vec<usize> = (0..chunks).collect();
        order.sort_by(|&x, &y| lower[x].total_cmp(&lower[y]));
        let mut best: Option<(usize, PairDistance)> = None;
        for c in order {
            if best.is_some_and(|(_, p)| lower[c] > p.clearance_mm()) {
                break;
            }
            let k0 = c * CHUNK;
            for k in k0..(k0 + CHUNK).min(self.horizon + 1) {
                let (i, j) = self.cell(data, k);
                for p in data.pairs_between(self.ra, i, self.rb, j) {
                    let better = match best {
                        None => true,
                        Some((bk, bp)) => {
                            p.clearance_mm() < bp.clearance_mm()
                                || (p.clearance_mm() == bp.clearance_mm() && k < bk)
                        }
                    };
                    if better {
                        best = Some((k, p));
                    }
                }
            }
        }
        best
    }
}
