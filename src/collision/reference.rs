//! The plain scalar reference checks: one `axis_distance` per volume pair per cell, with no
//! shortcut. Every fast path (the SIMD kernels, the collision map, the path scans) is held to
//! these by the tests, and decides the cells within its band by calling them.
//!
//! The methods that take a delay vector ([`Tracks::collides`], [`Tracks::first_collision`],
//! [`Tracks::pairs_at`], [`Tracks::clearance_timeline`]) walk every global sample of the plan;
//! a robot without an entry in the vector starts at once.

use crate::collision::delays;
use crate::collision::{PairDistance, Tracks, VolumeId, collides};
use crate::kernel::geometry::axis_distance;

impl Tracks {
    /// Every volume pair of `ra` at `sa` against `rb` at `sb`, measured by the reference.
    pub fn pairs_between(
        &self,
        ra: usize,
        sa: usize,
        rb: usize,
        sb: usize,
    ) -> impl Iterator<Item = PairDistance> + '_ {
        let va = self.volumes_at(ra, sa);
        let vb = self.volumes_at(rb, sb);
        let margin = self.margin_mm();
        va.iter().enumerate().flat_map(move |(i, a)| {
            vb.iter()
                .enumerate()
                .filter(move |(j, _)| !self.ignored(ra, i, rb, *j))
                .map(move |(j, b)| {
                    PairDistance::measure(
                        VolumeId {
                            robot: ra,
                            volume: i,
                        },
                        a,
                        VolumeId {
                            robot: rb,
                            volume: j,
                        },
                        b,
                        margin,
                    )
                })
        })
    }

    /// The reference decision for one cell: does any volume pair collide?
    ///
    /// The same arithmetic as [`PairDistance::collided`], without building the pairs.
    pub fn cell_collides(&self, ra: usize, sa: usize, rb: usize, sb: usize) -> bool {
        let va = self.volumes_at(ra, sa);
        let vb = self.volumes_at(rb, sb);
        let margin = self.margin_mm();
        va.iter().enumerate().any(|(i, a)| {
            vb.iter().enumerate().any(|(j, b)| {
                !self.ignored(ra, i, rb, j)
                    && collides(
                        axis_distance(a, b).distance,
                        a.radius() + b.radius() + margin,
                    )
            })
        })
    }

    /// The reference clearance of one cell: the minimum over volume pairs of distance − threshold.
    pub fn cell_clearance(&self, ra: usize, sa: usize, rb: usize, sb: usize) -> f64 {
        self.pairs_between(ra, sa, rb, sb)
            .map(|p| p.clearance_mm())
            .fold(f64::INFINITY, f64::min)
    }

    /// Every volume pair between different robots at global sample `k`.
    #[must_use]
    pub fn pairs_at(&self, delays: &[usize], k: usize) -> Vec<PairDistance> {
        let mut out = Vec::new();
        for ra in 0..self.robots() {
            for rb in ra + 1..self.robots() {
                let sa = self.local_sample(ra, delays::of(delays, ra), k);
                let sb = self.local_sample(rb, delays::of(delays, rb), k);
                out.extend(self.pairs_between(ra, sa, rb, sb));
            }
        }
        out
    }

    /// Like [`Self::pairs_at`], with one pair per pair of volume groups (a link's pieces against
    /// another link's): the nearest of its member pairs, the first of equal ones. This is the
    /// distance table's view; robots without groups keep every pair.
    #[must_use]
    pub fn group_pairs_at(&self, delays: &[usize], k: usize) -> Vec<PairDistance> {
        // Each volume's group, numbered from 0 per robot (a lone volume is a group of its own).
        let group_of = |r: usize| -> (Vec<usize>, usize) {
            let Some(v) = self.geometry.volumes.get(r) else {
                return (Vec::new(), 0);
            };
            if v.groups.is_empty() {
                return ((0..v.per_sample).collect(), v.per_sample);
            }
            let mut of = vec![0; v.per_sample];
            for (g, m) in v.groups.iter().enumerate() {
                for i in m.clone() {
                    if let Some(slot) = of.get_mut(i) {
                        *slot = g;
                    }
                }
            }
            (of, v.groups.len())
        };
        let mut out: Vec<PairDistance> = Vec::new();
        for ra in 0..self.robots() {
            let (ga, na) = group_of(ra);
            for rb in ra + 1..self.robots() {
                let (gb, nb) = group_of(rb);
                let sa = self.local_sample(ra, delays::of(delays, ra), k);
                let sb = self.local_sample(rb, delays::of(delays, rb), k);
                let mut nearest: Vec<Option<PairDistance>> = vec![None; na * nb];
                for p in self.pairs_between(ra, sa, rb, sb) {
                    let (Some(&x), Some(&y)) = (ga.get(p.a.volume), gb.get(p.b.volume)) else {
                        continue;
                    };
                    if let Some(slot) = nearest.get_mut(x * nb + y) {
                        match slot {
                            Some(best) if p.clearance_mm() >= best.clearance_mm() => {}
                            _ => *slot = Some(p),
                        }
                    }
                }
                out.extend(nearest.into_iter().flatten());
            }
        }
        out
    }

    /// Whether robots `ra` at `sa` and `rb` at `sb` collide anywhere.
    #[must_use]
    pub fn robots_collide(&self, ra: usize, sa: usize, rb: usize, sb: usize) -> bool {
        self.pairs_between(ra, sa, rb, sb).any(|p| p.collided())
    }

    /// The first global sample with a collision, and its worst pair, under `delays`.
    #[must_use]
    pub fn first_collision(&self, delays: &[usize]) -> Option<(usize, PairDistance)> {
        (0..=self.horizon(delays)).find_map(|k| self.worst_collided_at(delays, k))
    }

    /// The worst colliding pair at global sample `k` (the first of equal ones), if any collides.
    pub(crate) fn worst_collided_at(
        &self,
        delays: &[usize],
        k: usize,
    ) -> Option<(usize, PairDistance)> {
        self.pairs_at(delays, k)
            .into_iter()
            .filter(PairDistance::collided)
            .min_by(|p, q| p.clearance_mm().total_cmp(&q.clearance_mm()))
            .map(|p| (k, p))
    }

    /// Whether any pair collides at any global sample under `delays`.
    #[must_use]
    pub fn collides(&self, delays: &[usize]) -> bool {
        let horizon = self.horizon(delays);
        (0..=horizon).any(|k| {
            (0..self.robots()).any(|ra| {
                (ra + 1..self.robots()).any(|rb| {
                    let sa = self.local_sample(ra, delays::of(delays, ra), k);
                    let sb = self.local_sample(rb, delays::of(delays, rb), k);
                    self.robots_collide(ra, sa, rb, sb)
                })
            })
        })
    }

    /// Minimum clearance at each global sample `0..=horizon` under `delays`, mm.
    #[must_use]
    pub fn clearance_timeline(&self, delays: &[usize]) -> Vec<f64> {
        let n = self.robots();
        (0..=self.horizon(delays))
            .map(|k| {
                let mut worst = f64::INFINITY;
                for ra in 0..n {
                    let sa = self.local_sample(ra, delays::of(delays, ra), k);
                    for rb in ra + 1..n {
                        let sb = self.local_sample(rb, delays::of(delays, rb), k);
                        worst = worst.min(self.cell_clearance(ra, sa, rb, sb));
                    }
                }
                worst
            })
            .collect()
    }
}
