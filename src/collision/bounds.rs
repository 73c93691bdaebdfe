//! Hierarchical bounds over blocks of samples: a representative sample and a deviation radius.
//!
//! Level 0 cuts a robot's samples into blocks of [`LEAF`]; each level above pairs up the blocks
//! of the one below, up to a single block. For every block and volume, `rho` bounds how far the
//! volume's core moves from the block's representative sample (its middle one): for a sphere
//! the centre's deviation, for a capsule the larger of its two endpoints' deviations. Because a
//! point of a capsule's axis is a convex combination of the endpoints with the same weights at
//! every sample, the whole axis then stays within `rho` of the representative axis, so for any
//! two blocks
//!
//! `core distance(cell) ∈ [D − rho_a − rho_b, D + rho_a + rho_b]`,
//!
//! with `D` the core distance between the two representatives. That decides whole blocks of the
//! collision map at once: free when the lower end clears the threshold, colliding when the
//! upper end is below it (the bounding-volume hierarchies of Ericson, *Real-Time Collision
//! Detection*, ch. 6, applied over time instead of space).
//!
//! Parents take `rho_parent = max over children (rho_child + |rep_child − rep_parent|)`, which
//! costs O(T) over all levels and is never smaller than the direct maximum.

use crate::collision::soa::{LEAF, RobotSoa, VolumeTrack};

/// One level of blocks.
#[derive(Debug, Clone)]
pub(crate) struct Level {
    /// Samples per block (the last one may be shorter).
    pub size: usize,
    /// The representative sample of each block.
    pub rep: Vec<usize>,
    /// `rho[block * volumes + v]`, mm.
    pub rho: Vec<f64>,
}

impl Level {
    /// Number of blocks.
    pub fn count(&self) -> usize {
        self.rep.len()
    }
}

/// All levels of one robot, finest first; the last level has one block.
#[derive(Debug, Clone)]
pub(crate) struct Hierarchy {
    /// Samples of the robot (`T + 1`).
    pub samples: usize,
    /// Volumes per sample.
    pub volumes: usize,
    /// Level 0 has blocks of [`LEAF`] samples.
    pub levels: Vec<Level>,
}

/// How far volume `track`'s core at sample `s` lies from its core at sample `m`, squared.
pub(crate) fn deviation2(track: &VolumeTrack, s: usize, m: usize) -> f64 {
    match track {
        VolumeTrack::Capsule(c) => {
            let mut start = 0.0;
            let mut end = 0.0;
            for (p, d) in c.start.iter().zip(&c.dir) {
                let ds = p.at(s) - p.at(m);
                let de = ds + (d.at(s) - d.at(m));
                start += ds * ds;
                end += de * de;
            }
            start.max(end)
        }
        VolumeTrack::Sphere(sp) => sp
            .centre
            .iter()
            .map(|c| {
                let d = c.at(s) - c.at(m);
                d * d
            })
            .sum(),
    }
}

/// Largest deviation of each volume over samples `from..to` from sample `rep`, mm: the same
/// arithmetic as [`deviation2`], over each column's contiguous samples.
pub(crate) fn spread(soa: &RobotSoa, from: usize, to: usize, rep: usize, out: &mut Vec<f64>) {
    out.clear();
    let worst_of = |worst: f64, x: f64| if x > worst || x.is_nan() { x } else { worst };
    for track in &soa.volumes {
        let worst = match track {
            VolumeTrack::Capsule(c) => {
                let cols: [&[f64]; 6] = [
                    c.start[0].flat(),
                    c.start[1].flat(),
                    c.start[2].flat(),
                    c.dir[0].flat(),
                    c.dir[1].flat(),
                    c.dir[2].flat(),
                ];
                let run = |k: usize| cols[k].get(from..to);
                let mid = |k: usize| cols[k].get(rep).copied().unwrap_or(f64::NAN);
                let (Some(px), Some(py), Some(pz), Some(dx), Some(dy), Some(dz)) =
                    (run(0), run(1), run(2), run(3), run(4), run(5))
                else {
                    out.push(f64::NAN);
                    continue;
                };
                let m = [mid(0), mid(1), mid(2), mid(3), mid(4), mid(5)];
                let mut worst = 0.0_f64;
                for i in 0..px
                    .len()
                    .min(py.len())
                    .min(pz.len())
                    .min(dx.len())
                    .min(dy.len())
                    .min(dz.len())
                {
                    let (sx, sy, sz) = (px[i] - m[0], py[i] - m[1], pz[i] - m[2]);
                    let (ex, ey, ez) = (
                        sx + (dx[i] - m[3]),
                        sy + (dy[i] - m[4]),
                        sz + (dz[i] - m[5]),
                    );
                    let start = sx * sx + sy * sy + sz * sz;
                    let end = ex * ex + ey * ey + ez * ez;
                    worst = worst_of(worst, f64::max(start, end));
                }
                worst
            }
            VolumeTrack::Sphere(sp) => {
                let cols: [&[f64]; 3] = std::array::from_fn(|k| sp.centre[k].flat());
                let run = |k: usize| cols[k].get(from..to);
                let mid = |k: usize| cols[k].get(rep).copied().unwrap_or(f64::NAN);
                let (Some(cx), Some(cy), Some(cz)) = (run(0), run(1), run(2)) else {
                    out.push(f64::NAN);
                    continue;
                };
                let m = [mid(0), mid(1), mid(2)];
                let mut worst = 0.0_f64;
                for i in 0..cx.len().min(cy.len()).min(cz.len()) {
                    let (x, y, z) = (cx[i] - m[0], cy[i] - m[1], cz[i] - m[2]);
                    worst = worst_of(worst, x * x + y * y + z * z);
                }
                worst
            }
        };
        // Rounding of the squares and the root is far inside the decisions' band.
        out.push(worst.sqrt());
    }
}

impl Hierarchy {
    /// Builds every level for one robot.
    pub fn new(soa: &RobotSoa) -> Self {
        let samples = soa.samples.max(1);
        let volumes = soa.volumes.len();
        let mut levels = Vec::new();
        let count0 = samples.div_ceil(LEAF);
        let mut rep = Vec::with_capacity(count0);
        let mut rho = Vec::with_capacity(count0 * volumes);
        let mut scratch = Vec::new();
        for k in 0..count0 {
            let from = k * LEAF;
            let to = (from + LEAF).min(samples);
            let m = (from + to - 1) / 2;
            spread(soa, from, to, m, &mut scratch);
            rep.push(m);
            rho.extend_from_slice(&scratch);
        }
        levels.push(Level {
            size: LEAF,
            rep,
            rho,
        });
        while let Some(below) = levels.last().filter(|l| l.count() > 1) {
            let size = below.size * 2;
            let count = below.count().div_ceil(2);
            let mut rep = Vec::with_capacity(count);
            let mut rho = Vec::with_capacity(count * volumes);
            for k in 0..count {
                let from = k * size;
                let to = (from + size).min(samples);
                let m = (from + to - 1) / 2;
                rep.push(m);
                for (v, track) in soa.volumes.iter().enumerate() {
                    let mut worst = 0.0_f64;
                    for child in [2 * k, 2 * k + 1] {
                        let (Some(&cm), Some(&cr)) =
                            (below.rep.get(child), below.rho.get(child * volumes + v))
                        else {
                            continue;
                        };
                        let r = cr + deviation2(track, cm, m).sqrt();
                        worst = if r > worst || r.is_nan() { r } else { worst };
                    }
                    rho.push(worst);
                }
            }
            levels.push(Level { size, rep, rho });
        }
        Self {
            samples,
            volumes,
            levels,
        }
    }

    /// The top level (a single block).
    pub fn top(&self) -> usize {
        self.levels.len().saturating_sub(1)
    }

    /// The samples `from..to` of block `k` at `level`.
    pub fn range(&self, level: usize, k: usize) -> (usize, usize) {
        let size = LEAF << level;
        let from = (k * size).min(self.samples);
        (from, (from + size).min(self.samples))
    }

    /// The representative sample of block `k` at `level`.
    pub fn rep(&self, level: usize, k: usize) -> usize {
        self.levels
            .get(level)
            .and_then(|l| l.rep.get(k))
            .copied()
            .unwrap_or(0)
    }

    /// The deviation radius of volume `v` over block `k` at `level`, mm.
    pub fn rho(&self, level: usize, k: usize, v: usize) -> f64 {
        self.levels
            .get(level)
            .and_then(|l| l.rho.get(k * self.volumes + v))
            .copied()
            .unwrap_or(f64::INFINITY)
    }

    /// The blocks one level down that make up block `k` at `level` (itself at level 0).
    pub fn children(&self, level: usize, k: usize) -> ([(usize, usize); 2], usize) {
        if level == 0 {
            return ([(0, k), (0, k)], 1);
        }
        let below = self.levels.get(level - 1).map_or(0, Level::count);
        let first = (level - 1, 2 * k);
        if 2 * k + 1 < below {
            ([first, (level - 1, 2 * k + 1)], 2)
        } else {
            ([first, first], 1)
        }
    }
}
