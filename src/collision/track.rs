//! Every robot's collision volumes at every sample, computed once per scenario.

use crate::collision::{PairDistance, VolumeId};
use crate::geometry::Volume;
use crate::scenario::Scenario;

/// World-frame collision volumes per robot per local sample.
#[derive(Debug, Clone)]
pub struct Tracks {
    /// `volumes[robot][sample][volume]`.
    volumes: Vec<Vec<Vec<Volume>>>,
    /// The margin, mm.
    margin_mm: f64,
}

impl Tracks {
    /// Runs forward kinematics for every robot at every sample of its motion.
    #[must_use]
    pub fn new(scenario: &Scenario) -> Self {
        let volumes = scenario
            .robots
            .iter()
            .map(|robot| {
                let world_from_base = robot.world_from_base();
                (0..=robot.motion.duration())
                    .map(|s| {
                        robot
                            .model
                            .world_volumes(&world_from_base, &robot.motion.pose_deg(s))
                    })
                    .collect()
            })
            .collect();
        Self {
            volumes,
            margin_mm: scenario.margin_mm,
        }
    }

    /// Number of robots.
    #[must_use]
    pub fn robots(&self) -> usize {
        self.volumes.len()
    }

    /// The margin these tracks test against, mm.
    #[must_use]
    pub fn margin_mm(&self) -> f64 {
        self.margin_mm
    }

    /// Robot `r`'s motion duration in samples.
    #[must_use]
    pub fn duration(&self, r: usize) -> usize {
        self.volumes.get(r).map_or(0, |v| v.len().saturating_sub(1))
    }

    /// Robot `r`'s local sample at global sample `k` when it starts `delay` late.
    #[must_use]
    pub fn local_sample(&self, r: usize, delay: usize, k: usize) -> usize {
        k.saturating_sub(delay).min(self.duration(r))
    }

    /// The last global sample to check: every robot has finished by then.
    #[must_use]
    pub fn horizon(&self, delays: &[usize]) -> usize {
        (0..self.robots())
            .map(|r| self.duration(r) + delays.get(r).copied().unwrap_or(0))
            .max()
            .unwrap_or(0)
    }

    /// Robot `r`'s volumes at its local sample `s`.
    #[must_use]
    pub fn volumes_at(&self, r: usize, s: usize) -> &[Volume] {
        self.volumes
            .get(r)
            .and_then(|v| v.get(s.min(v.len().saturating_sub(1))))
            .map_or(&[], Vec::as_slice)
    }

    /// Every volume pair between robots `ra` and `rb` at their local samples `sa`, `sb`.
    pub fn pairs_between(
        &self,
        ra: usize,
        sa: usize,
        rb: usize,
        sb: usize,
    ) -> impl Iterator<Item = PairDistance> + '_ {
        let va = self.volumes_at(ra, sa);
        let vb = self.volumes_at(rb, sb);
        let margin = self.margin_mm;
        va.iter().enumerate().flat_map(move |(i, a)| {
            vb.iter().enumerate().map(move |(j, b)| {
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

    /// Every volume pair between different robots at global sample `k`.
    #[must_use]
    pub fn pairs_at(&self, delays: &[usize], k: usize) -> Vec<PairDistance> {
        let mut out = Vec::new();
        for ra in 0..self.robots() {
            for rb in ra + 1..self.robots() {
                let sa = self.local_sample(ra, delays.get(ra).copied().unwrap_or(0), k);
                let sb = self.local_sample(rb, delays.get(rb).copied().unwrap_or(0), k);
                out.extend(self.pairs_between(ra, sa, rb, sb));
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
        (0..=self.horizon(delays)).find_map(|k| {
            self.pairs_at(delays, k)
                .into_iter()
                .filter(PairDistance::collided)
                .min_by(|p, q| p.clearance_mm().total_cmp(&q.clearance_mm()))
                .map(|p| (k, p))
        })
    }

    /// Whether any pair collides at any global sample under `delays`.
    #[must_use]
    pub fn collides(&self, delays: &[usize]) -> bool {
        let horizon = self.horizon(delays);
        (0..=horizon).any(|k| {
            (0..self.robots()).any(|ra| {
                (ra + 1..self.robots()).any(|rb| {
                    let sa = self.local_sample(ra, delays.get(ra).copied().unwrap_or(0), k);
                    let sb = self.local_sample(rb, delays.get(rb).copied().unwrap_or(0), k);
                    self.robots_collide(ra, sa, rb, sb)
                })
            })
        })
    }

    /// Minimum clearance at each global sample `0..=horizon` under `delays`, mm.
    #[must_use]
    pub fn clearance_timeline(&self, delays: &[usize]) -> Vec<f64> {
        (0..=self.horizon(delays))
            .map(|k| {
                self.pairs_at(delays, k)
                    .iter()
                    .map(PairDistance::clearance_mm)
                    .fold(f64::INFINITY, f64::min)
            })
            .collect()
    }
}
