//! One robot pair's cells along the global samples under fixed start delays, checked fast.
//!
//! A start delay turns the pair's motion into a *path* of cells (sample of A, sample of B), one
//! per global sample `k`. These scans run the kernels of [`crate::collision::rules`] over eight
//! consecutive `k` at a time (runs of consecutive samples where a robot moves, broadcasts where
//! it waits or rests, gathers where it starts or stops within the eight), without a collision
//! map: what one delay check costs. Each scan is dispatched ([`crate::kernel::simd::dispatch_on`]) to
//! the best instruction set this CPU has, or to the one an `_on` variant names.

use crate::collision::PairDistance;
use crate::collision::Tracks;
use crate::collision::bounds::spread;
use crate::collision::rules::{Fetch, Gather, Rules, Side};
use crate::collision::soa::RobotSoa;
use crate::kernel::simd::{self, Isa, LANES, Lanes, Op};

/// Global samples per chunk when bounding a path's clearance.
pub(crate) const CHUNK: usize = 16;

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
    pub fn new(data: &Tracks, ra: usize, da: usize, rb: usize, db: usize) -> Self {
        Self {
            ra,
            da,
            rb,
            db,
            horizon: (data.duration(ra) + da).max(data.duration(rb) + db),
        }
    }

    /// The cell at global sample `k`.
    pub fn cell(&self, data: &Tracks, k: usize) -> (usize, usize) {
        (
            data.local_sample(self.ra, self.da, k),
            data.local_sample(self.rb, self.db, k),
        )
    }

    /// The cells of global samples `k0..k0 + LANES` (past the horizon, the horizon's).
    fn lanes(&self, data: &Tracks, k0: usize) -> ([usize; LANES], [usize; LANES]) {
        let mut ia = [0; LANES];
        let mut ib = [0; LANES];
        for (l, (a, b)) in ia.iter_mut().zip(&mut ib).enumerate() {
            (*a, *b) = self.cell(data, (k0 + l).min(self.horizon));
        }
        (ia, ib)
    }

    /// The first global sample where the pair collides, decided exactly as the reference does.
    pub fn first_collision(&self, data: &Tracks) -> Option<usize> {
        self.first_collision_on(Isa::best(), data)
    }

    /// [`Self::first_collision`] compiled for `isa` (the baseline when this CPU lacks it).
    pub fn first_collision_on(&self, isa: Isa, data: &Tracks) -> Option<usize> {
        let (Some(sa), Some(sb)) = (
            data.geometry.soa.get(self.ra),
            data.geometry.soa.get(self.rb),
        ) else {
            return None;
        };
        let rules = data.rules(self.ra, self.rb);
        simd::dispatch_on(
            isa,
            FirstCollision {
                path: self,
                data,
                sa,
                sb,
                rules: &rules,
            },
        )
    }

    /// The clearance at every global sample `0..=horizon` (the minimum over volume pairs of
    /// distance − threshold, mm), eight samples to a kernel call. Within the band of the
    /// reference's value, and exactly the reference's wherever it is within the band of zero,
    /// so its sign says what the reference says: negative exactly where the pair collides.
    pub fn clearances(&self, data: &Tracks) -> Vec<f64> {
        let (Some(sa), Some(sb)) = (
            data.geometry.soa.get(self.ra),
            data.geometry.soa.get(self.rb),
        ) else {
            return Vec::new();
        };
        let rules = data.rules(self.ra, self.rb);
        simd::dispatch_on(
            Isa::best(),
            Clearances {
                path: self,
                data,
                sa,
                sb,
                rules: &rules,
            },
        )
    }

    /// A lower bound on the clearance of every cell of every chunk of [`CHUNK`] global samples
    /// (chunk `c` holds `c·CHUNK..(c + 1)·CHUNK`), over every volume pair: −∞ where nothing is
    /// known. What [`Self::minimum`] prunes with, for callers that prune their own way.
    pub fn chunk_lower_bounds(&self, data: &Tracks) -> Vec<f64> {
        let chunks = (self.horizon + 1).div_ceil(CHUNK);
        let (Some(sa), Some(sb)) = (
            data.geometry.soa.get(self.ra),
            data.geometry.soa.get(self.rb),
        ) else {
            return vec![f64::NEG_INFINITY; chunks];
        };
        let rules = data.rules(self.ra, self.rb);
        if rules.pairs.is_empty() {
            return vec![f64::INFINITY; chunks];
        }
        let lower = simd::dispatch_on(
            Isa::best(),
            ChunkBounds {
                path: self,
                data,
                sa,
                sb,
                rules: &rules,
                chunks,
            },
        );
        // Nothing known is no bound at all.
        lower
            .into_iter()
            .map(|x| if x.is_nan() { f64::NEG_INFINITY } else { x })
            .collect()
    }

    /// The smallest clearance along the path: its global sample and pair, measured by the
    /// reference; the earliest sample and then the first pair win ties.
    ///
    /// Branch and bound: chunks of [`CHUNK`] samples get a lower bound from their
    /// representative cores and deviation radii (see [`crate::collision::bounds`]); chunks are
    /// measured exactly in order of that bound until the bound exceeds the best found.
    pub fn minimum(&self, data: &Tracks) -> Option<(usize, PairDistance)> {
        self.minimum_on(Isa::best(), data)
    }

    /// [`Self::minimum`] with the chunks bounded on `isa` (the baseline when this CPU lacks
    /// it); the answer is the reference's either way.
    pub fn minimum_on(&self, isa: Isa, data: &Tracks) -> Option<(usize, PairDistance)> {
        let (Some(sa), Some(sb)) = (
            data.geometry.soa.get(self.ra),
            data.geometry.soa.get(self.rb),
        ) else {
            return None;
        };
        let rules = data.rules(self.ra, self.rb);
        if rules.pairs.is_empty() {
            return None;
        }
        let chunks = (self.horizon + 1).div_ceil(CHUNK);
        let lower = simd::dispatch_on(
            isa,
            ChunkBounds {
                path: self,
                data,
                sa,
                sb,
                rules: &rules,
                chunks,
            },
        );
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

/// [`PairPath::first_collision`]'s scan, eight global samples to a kernel call.
struct FirstCollision<'a> {
    path: &'a PairPath,
    data: &'a Tracks,
    sa: &'a RobotSoa,
    sb: &'a RobotSoa,
    rules: &'a Rules,
}

impl Op for FirstCollision<'_> {
    type Output = Option<usize>;

    #[inline(always)]
    fn run<L: Lanes>(self, l: L) -> Option<usize> {
        let Self {
            path,
            data,
            sa,
            sb,
            rules,
        } = self;
        for k0 in (0..=path.horizon).step_by(LANES) {
            let (ia, ib) = path.lanes(data, k0);
            let (mut hits, mut unsure) =
                rules.decide_at(l, &sa.volumes, Fetch::of(ia), &sb.volumes, Fetch::of(ib));
            while unsure != 0 {
                let lane = unsure.trailing_zeros() as usize;
                unsure &= unsure - 1;
                if let (Some(&i), Some(&j)) = (ia.get(lane), ib.get(lane))
                    && data.cell_collides(path.ra, i, path.rb, j)
                {
                    hits |= 1 << lane;
                }
            }
            if hits != 0 {
                // Lanes past the horizon repeat its cell, so the lowest set lane is the first.
                return Some(k0 + hits.trailing_zeros() as usize);
            }
        }
        None
    }
}

/// [`PairPath::clearances`]'s scan.
struct Clearances<'a> {
    path: &'a PairPath,
    data: &'a Tracks,
    sa: &'a RobotSoa,
    sb: &'a RobotSoa,
    rules: &'a Rules,
}

impl Op for Clearances<'_> {
    type Output = Vec<f64>;

    #[inline(always)]
    fn run<L: Lanes>(self, l: L) -> Vec<f64> {
        let Self {
            path,
            data,
            sa,
            sb,
            rules,
        } = self;
        let mut out = Vec::with_capacity(path.horizon + 1);
        for k0 in (0..=path.horizon).step_by(LANES) {
            let (ia, ib) = path.lanes(data, k0);
            let c = if rules.fast {
                rules.clearance_at(l, &sa.volumes, Fetch::of(ia), &sb.volumes, Fetch::of(ib))
            } else {
                [f64::NAN; LANES]
            };
            for (lane, &x) in c.iter().enumerate() {
                if k0 + lane > path.horizon {
                    break;
                }
                // Near zero (or undefined) the reference decides, so the sign is exact.
                let exact = x.is_nan() || x.abs() <= rules.band_mm;
                out.push(match (exact, ia.get(lane), ib.get(lane)) {
                    (true, Some(&i), Some(&j)) => data.cell_clearance(path.ra, i, path.rb, j),
                    _ => x,
                });
            }
        }
        out
    }
}

/// [`PairPath::minimum`]'s lower bound on every chunk's clearance, eight chunks to a call.
struct ChunkBounds<'a> {
    path: &'a PairPath,
    data: &'a Tracks,
    sa: &'a RobotSoa,
    sb: &'a RobotSoa,
    rules: &'a Rules,
    chunks: usize,
}

impl Op for ChunkBounds<'_> {
    type Output = Vec<f64>;

    #[inline(always)]
    fn run<L: Lanes>(self, l: L) -> Vec<f64> {
        let Self {
            path,
            data,
            sa,
            sb,
            rules,
            chunks,
        } = self;
        let mut lower = vec![f64::NEG_INFINITY; chunks];
        let (mut rho_a, mut rho_b) = (Vec::new(), Vec::new());
        let mut ra_lanes = vec![[0.0; LANES]; sa.volumes.len()];
        let mut rb_lanes = vec![[0.0; LANES]; sb.volumes.len()];
        for c0 in (0..chunks).step_by(LANES) {
            let mut rep_a = [0; LANES];
            let mut rep_b = [0; LANES];
            for lane in 0..LANES {
                let c = (c0 + lane).min(chunks - 1);
                let k0 = c * CHUNK;
                let k1 = (k0 + CHUNK - 1).min(path.horizon);
                let (a0, b0) = path.cell(data, k0);
                let (a1, b1) = path.cell(data, k1);
                let (ma, mb) = (usize::midpoint(a0, a1), usize::midpoint(b0, b1));
                rep_a[lane] = ma;
                rep_b[lane] = mb;
                spread(sa, a0, a1 + 1, ma, &mut rho_a);
                spread(sb, b0, b1 + 1, mb, &mut rho_b);
                for (x, r) in ra_lanes.iter_mut().zip(&rho_a) {
                    x[lane] = *r;
                }
                for (x, r) in rb_lanes.iter_mut().zip(&rho_b) {
                    x[lane] = *r;
                }
            }
            let bounds = rules.bound(
                l,
                Side {
                    tracks: &sa.volumes,
                    fetch: Gather(rep_a),
                },
                &ra_lanes,
                Side {
                    tracks: &sb.volumes,
                    fetch: Gather(rep_b),
                },
                &rb_lanes,
            );
            for (slot, &x) in lower.iter_mut().skip(c0).zip(&bounds.lower) {
                *slot = x;
            }
        }
        lower
    }
}
