//! Every robot's collision volumes at every sample, computed once per scenario.
//!
//! [`Tracks`] holds them twice: as `Volume` values per sample (what the scalar reference, the
//! reports and the drawing code read) and as structure-of-arrays with block bounds (what the
//! SIMD kernels of the collision map read). It also caches, per robot pair, the
//! [collision map](crate::collision_map) the delay searches answer from, built on first use.
//!
//! The methods here that take a delay vector ([`Tracks::collides`], [`Tracks::first_collision`],
//! [`Tracks::pairs_at`], [`Tracks::clearance_timeline`]) are the plain scalar reference: one
//! `axis_distance` per volume pair per global sample, with no shortcut. The tests hold every fast
//! path to them.

use std::sync::{Arc, OnceLock};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::collision::bounds::Hierarchy;
use crate::collision::rules::Rules;
use crate::collision::soa::RobotSoa;
use crate::collision::{PairDistance, VolumeId};
use crate::collision_map::build::MapCore;
use crate::geometry::{Volume, axis_distance};
use crate::scenario::Scenario;

/// Above this many samples in all, forward kinematics runs on every core.
const PARALLEL_FK_SAMPLES: usize = 2_000;

/// World-frame collision volumes per robot per local sample.
#[derive(Debug, Clone)]
pub struct Tracks {
    data: Arc<TrackData>,
    cache: Arc<Cache>,
}

/// The precomputed volumes, in both layouts.
#[derive(Debug)]
pub(crate) struct TrackData {
    /// Per robot, its volumes at every sample.
    pub volumes: Vec<RobotVolumes>,
    /// The margin, mm.
    pub margin_mm: f64,
    /// Structure-of-arrays per robot.
    pub soa: Vec<RobotSoa>,
    /// Block bounds per robot.
    pub hierarchy: Vec<Hierarchy>,
    /// Half-width of the band around every threshold inside which the reference decides, mm.
    pub band_mm: f64,
    /// Whether the fast kernels may decide (coordinates finite and below 1e50 mm).
    pub fast: bool,
}

/// One robot's volumes at every sample, in one allocation: sample `s` is
/// `flat[s * per_sample..(s + 1) * per_sample]`.
#[derive(Debug, Clone)]
pub(crate) struct RobotVolumes {
    /// Volumes per sample.
    pub per_sample: usize,
    /// Samples, `T + 1`.
    pub samples: usize,
    /// All samples' volumes.
    pub flat: Vec<Volume>,
}

impl RobotVolumes {
    /// The volumes at sample `s`, clamped to the last sample.
    pub fn at(&self, s: usize) -> &[Volume] {
        let s = s.min(self.samples.saturating_sub(1));
        self.flat
            .get(s * self.per_sample..(s + 1) * self.per_sample)
            .unwrap_or(&[])
    }
}

/// Lazily built per-pair results, shared by clones of the same tracks.
#[derive(Debug, Default)]
struct Cache {
    /// `maps[lo * robots + hi]`.
    maps: Vec<OnceLock<Arc<MapCore>>>,
    /// `undelayed_free[lo * robots + hi]`: no collision when neither robot waits.
    undelayed_free: Vec<OnceLock<bool>>,
}

impl Cache {
    fn new(robots: usize) -> Self {
        Self {
            maps: (0..robots * robots).map(|_| OnceLock::new()).collect(),
            undelayed_free: (0..robots * robots).map(|_| OnceLock::new()).collect(),
        }
    }
}

impl TrackData {
    /// Number of robots.
    pub fn robots(&self) -> usize {
        self.volumes.len()
    }

    /// Robot `r`'s duration in samples.
    pub fn duration(&self, r: usize) -> usize {
        self.volumes
            .get(r)
            .map_or(0, |v| v.samples.saturating_sub(1))
    }

    /// Robot `r`'s local sample at global sample `k` when it starts `delay` late.
    pub fn local_sample(&self, r: usize, delay: usize, k: usize) -> usize {
        k.saturating_sub(delay).min(self.duration(r))
    }

    /// Robot `r`'s volumes at local sample `s` (clamped).
    pub fn volumes_at(&self, r: usize, s: usize) -> &[Volume] {
        self.volumes.get(r).map_or(&[], |v| v.at(s))
    }

    /// The kernel rules for robot `ra`'s volumes against `rb`'s.
    pub fn rules(&self, ra: usize, rb: usize) -> Rules {
        match (self.soa.get(ra), self.soa.get(rb)) {
            (Some(a), Some(b)) => Rules::new(
                &a.volumes,
                &b.volumes,
                self.margin_mm,
                self.band_mm,
                self.fast,
            ),
            _ => Rules::new(&[], &[], self.margin_mm, self.band_mm, false),
        }
    }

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

    /// The reference decision for one cell: does any volume pair collide?
    ///
    /// The same arithmetic as [`PairDistance::collided`], without building the pairs.
    pub fn cell_collides(&self, ra: usize, sa: usize, rb: usize, sb: usize) -> bool {
        let va = self.volumes_at(ra, sa);
        let vb = self.volumes_at(rb, sb);
        va.iter().any(|a| {
            vb.iter()
                .any(|b| axis_distance(a, b).distance < a.radius() + b.radius() + self.margin_mm)
        })
    }

    /// The reference clearance of one cell: the minimum over volume pairs of distance − threshold.
    pub fn cell_clearance(&self, ra: usize, sa: usize, rb: usize, sb: usize) -> f64 {
        self.pairs_between(ra, sa, rb, sb)
            .map(|p| p.clearance_mm())
            .fold(f64::INFINITY, f64::min)
    }
}

/// Forward kinematics of one placed arm, specialised for what the tracks need.
///
/// The same operations as [`crate::model::RobotModel::world_volumes`], in the same order, so
/// the volumes are the same bit for bit; only the work that does not depend on the sample is
/// hoisted out: each joint's `Rx(α)` quaternion (half of the model's `sin_cos` calls), the
/// frames past the last one a volume is attached to, and the allocation per sample.
struct Chain<'a> {
    model: &'a crate::model::RobotModel,
    world_from_base: Isometry3<f64>,
    /// Per joint: `Rx(α)`, `a`, `d`.
    joints: Vec<(UnitQuaternion<f64>, f64, f64)>,
}

impl<'a> Chain<'a> {
    fn new(model: &'a crate::model::RobotModel, world_from_base: &Isometry3<f64>) -> Self {
        let last = model.volumes.iter().map(|v| v.frame).max().unwrap_or(0);
        let joints = model
            .joints
            .iter()
            .take(last)
            .map(|j| {
                (
                    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), j.alpha_rad),
                    j.a_mm,
                    j.d_mm,
                )
            })
            .collect();
        Self {
            model,
            world_from_base: *world_from_base,
            joints,
        }
    }

    /// Writes the volumes at joint angles `q_deg` into `out` (one slot per model volume).
    fn write_world_volumes(&self, q_deg: &[f64; crate::model::JOINTS], out: &mut [Volume]) {
        // As `DhJoint::transform` and `forward_kinematics` compute them.
        let mut frames = [Isometry3::identity(); crate::model::JOINTS + 1];
        for (i, (&(rx, a, d), q)) in self.joints.iter().zip(q_deg).enumerate() {
            let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q.to_radians());
            let translation = rz * Vector3::new(a, 0.0, d);
            let joint = Isometry3::from_parts(Translation3::from(translation), rz * rx);
            let prev = frames.get(i).copied().unwrap_or_else(Isometry3::identity);
            if let Some(slot) = frames.get_mut(i + 1) {
                *slot = prev * joint;
            }
        }
        for (slot, v) in out.iter_mut().zip(&self.model.volumes) {
            let world_from_frame = self.world_from_base
                * frames
                    .get(v.frame)
                    .copied()
                    .unwrap_or_else(Isometry3::identity);
            *slot = v.shape.transformed(&world_from_frame);
        }
    }
}

impl Tracks {
    /// Runs forward kinematics for every robot at every sample of its motion.
    #[must_use]
    pub fn new(scenario: &Scenario) -> Self {
        let total: usize = scenario
            .robots
            .iter()
            .map(|r| r.motion.duration() + 1)
            .sum();
        let volumes: Vec<RobotVolumes> = scenario
            .robots
            .iter()
            .map(|robot| {
                let chain = Chain::new(&robot.model, &robot.world_from_base());
                let per_sample = robot.model.volumes.len();
                let samples = robot.motion.duration() + 1;
                let placeholder = Volume::Sphere(crate::geometry::Sphere::new(
                    nalgebra::Point3::origin(),
                    0.0,
                ));
                let mut flat = vec![placeholder; samples * per_sample];
                let fill = |(s, out): (usize, &mut [Volume])| {
                    chain.write_world_volumes(&robot.motion.pose_deg(s), out);
                };
                if per_sample > 0 {
                    if total > PARALLEL_FK_SAMPLES {
                        use rayon::prelude::*;
                        flat.par_chunks_mut(per_sample).enumerate().for_each(fill);
                    } else {
                        flat.chunks_mut(per_sample).enumerate().for_each(fill);
                    }
                }
                RobotVolumes {
                    per_sample,
                    samples,
                    flat,
                }
            })
            .collect();
        Self::from_robots(volumes, scenario.margin_mm)
    }

    /// Tracks from volumes already in the world: `volumes[robot][sample][volume]` (every
    /// sample of a robot with the same volumes, as a model gives them).
    #[must_use]
    pub fn from_volumes(volumes: Vec<Vec<Vec<Volume>>>, margin_mm: f64) -> Self {
        let robots = volumes
            .into_iter()
            .map(|per_sample| RobotVolumes {
                per_sample: per_sample.first().map_or(0, Vec::len),
                samples: per_sample.len(),
                flat: per_sample.into_iter().flatten().collect(),
            })
            .collect();
        Self::from_robots(robots, margin_mm)
    }

    fn from_robots(volumes: Vec<RobotVolumes>, margin_mm: f64) -> Self {
        let soa: Vec<RobotSoa> = volumes.iter().map(RobotSoa::new).collect();
        let hierarchy = soa.iter().map(Hierarchy::new).collect();
        let largest_radius = soa
            .iter()
            .flat_map(|s| {
                s.volumes
                    .iter()
                    .map(crate::collision::soa::VolumeTrack::radius)
            })
            .fold(0.0_f64, f64::max);
        let extent = soa.iter().map(|s| s.extent_mm).fold(0.0_f64, f64::max);
        let scale = extent + 2.0 * largest_radius + margin_mm.abs();
        let finite = volumes.iter().flat_map(|r| &r.flat).all(|v| match v {
            Volume::Capsule(c) => {
                c.axis
                    .start
                    .iter()
                    .chain(c.axis.end.iter())
                    .all(|x| x.is_finite())
                    && c.radius.is_finite()
            }
            Volume::Sphere(s) => s.centre.iter().all(|x| x.is_finite()) && s.radius.is_finite(),
        });
        // Below 1e50 mm no product in the kernels can overflow: the largest, the segment–segment's
        // |d1|²·|d2|² and b·f, are ~ scale⁴ < 1e201.
        let fast = finite && margin_mm.is_finite() && scale < 1e50;
        let robots = volumes.len();
        Self {
            data: Arc::new(TrackData {
                volumes,
                margin_mm,
                soa,
                hierarchy,
                band_mm: 1e-6 * (1.0 + scale),
                fast,
            }),
            cache: Arc::new(Cache::new(robots)),
        }
    }

    /// The shared precomputed data (for the collision map and the fast searches).
    pub(crate) fn data(&self) -> &Arc<TrackData> {
        &self.data
    }

    /// The collision map core of robots `lo < hi`, built on first use and cached.
    pub(crate) fn map_core(&self, lo: usize, hi: usize) -> Option<Arc<MapCore>> {
        let n = self.robots();
        if lo >= hi || hi >= n {
            return None;
        }
        let slot = self.cache.maps.get(lo * n + hi)?;
        Some(
            slot.get_or_init(|| Arc::new(MapCore::build(&self.data, lo, hi)))
                .clone(),
        )
    }

    /// Whether robots `lo < hi` stay clear when neither waits (cached).
    pub(crate) fn undelayed_free(&self, lo: usize, hi: usize) -> bool {
        let n = self.robots();
        let compute = || {
            let path = crate::collision::path::PairPath::new(&self.data, lo, 0, hi, 0);
            path.first_collision(&self.data).is_none()
        };
        match self.cache.undelayed_free.get(lo * n + hi) {
            Some(slot) => *slot.get_or_init(compute),
            None => compute(),
        }
    }

    /// Forgets every cached collision map, so the next search builds them again.
    ///
    /// For benchmarks of the full analysis; clones made before keep their maps.
    pub fn clear_cache(&mut self) {
        self.cache = Arc::new(Cache::new(self.robots()));
    }

    /// Number of robots.
    #[must_use]
    pub fn robots(&self) -> usize {
        self.data.robots()
    }

    /// The margin these tracks test against, mm.
    #[must_use]
    pub fn margin_mm(&self) -> f64 {
        self.data.margin_mm
    }

    /// Robot `r`'s motion duration in samples.
    #[must_use]
    pub fn duration(&self, r: usize) -> usize {
        self.data.duration(r)
    }

    /// Robot `r`'s local sample at global sample `k` when it starts `delay` late.
    #[must_use]
    pub fn local_sample(&self, r: usize, delay: usize, k: usize) -> usize {
        self.data.local_sample(r, delay, k)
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
        self.data.volumes_at(r, s)
    }

    /// The clearance of robot `ra` at local sample `sa` against `rb` at `sb`: the minimum over
    /// their volume pairs of distance − threshold, mm, as the reference measures it.
    #[must_use]
    pub fn cell_clearance(&self, ra: usize, sa: usize, rb: usize, sb: usize) -> f64 {
        self.data.cell_clearance(ra, sa, rb, sb)
    }

    /// Every volume pair between robots `ra` and `rb` at their local samples `sa`, `sb`.
    pub fn pairs_between(
        &self,
        ra: usize,
        sa: usize,
        rb: usize,
        sb: usize,
    ) -> impl Iterator<Item = PairDistance> + '_ {
        self.data.pairs_between(ra, sa, rb, sb)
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
        let n = self.robots();
        (0..=self.horizon(delays))
            .map(|k| {
                let mut worst = f64::INFINITY;
                for ra in 0..n {
                    let sa = self.local_sample(ra, delays.get(ra).copied().unwrap_or(0), k);
                    for rb in ra + 1..n {
                        let sb = self.local_sample(rb, delays.get(rb).copied().unwrap_or(0), k);
                        worst = worst.min(self.data.cell_clearance(ra, sa, rb, sb));
                    }
                }
                worst
            })
            .collect()
    }
}
