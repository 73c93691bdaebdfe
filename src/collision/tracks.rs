//! Every robot's collision volumes at every sample: geometry over time, computed once per
//! scenario, with no margin in it.
//!
//! [`Tracks`] hold the volumes twice, for two readers: as `Volume` values per sample (what the
//! scalar reference, the reports and the drawing read: exactly the model's forward kinematics)
//! and as structure-of-arrays in blocks of [`crate::kernel::simd::LANES`] samples with their block
//! bounds (what the SIMD kernels read). The margin is not part of the geometry: it enters
//! through the thresholds ([`Tracks::rules`]), so [`Tracks::with_margin`] gives the same
//! geometry at another margin without running forward kinematics again. The collision maps the
//! searches answer from are cached apart ([`crate::collision::MapCache`]), by whoever owns the
//! tracks.
//!
//! The plain scalar reference checks over these tracks are in [`crate::collision::reference`].

use std::sync::Arc;

use nalgebra::Isometry3;

use crate::collision::bounds::Hierarchy;
use crate::collision::delays;
use crate::collision::rules::Rules;
use crate::collision::soa::RobotSoa;
use crate::collision::volumes::RobotVolumes;
use crate::input::scenario::Scenario;
use crate::kernel::geometry::Volume;
use crate::kernel::pose::MAX_JOINTS;

/// Above this many samples in all, forward kinematics runs on every core.
const PARALLEL_FK_SAMPLES: usize = 2_000;

/// A robot at given configurations ([`Tracks::from_poses`]): its model, `world_from_base`, and
/// one list of joint values per sample.
pub type PosedRobot<'a> = (
    &'a crate::input::model::RobotModel,
    Isometry3<f64>,
    &'a [Vec<f64>],
);

/// World-frame collision volumes per robot per local sample, at one margin.
#[derive(Debug, Clone)]
pub struct Tracks {
    /// The margin-free geometry, shared by every margin's tracks.
    pub(crate) geometry: Arc<TrackData>,
    /// The margin the thresholds add, mm.
    margin_mm: f64,
}

/// The precomputed volumes, in both layouts, with their bounds: no margin in any of it.
#[derive(Debug)]
pub(crate) struct TrackData {
    /// Per robot, its volumes at every sample.
    pub volumes: Vec<RobotVolumes>,
    /// Structure-of-arrays per robot.
    pub soa: Vec<RobotSoa>,
    /// Block bounds per robot.
    pub hierarchy: Vec<Hierarchy>,
    /// The largest absolute core coordinate plus twice the largest radius, mm: the scale of
    /// the scene the decision band is sized for.
    pub scale_mm: f64,
    /// Whether every coordinate and radius is finite.
    pub finite: bool,
    /// Volume pairs never checked (the scenario's `ignore_pairs`), sorted.
    pub ignored: Vec<(usize, usize, usize, usize)>,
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

    /// Robot `r`'s volumes at local sample `s` (clamped).
    pub fn volumes_at(&self, r: usize, s: usize) -> &[Volume] {
        self.volumes.get(r).map_or(&[], |v| v.at(s))
    }
}

impl Tracks {
    /// Runs forward kinematics for every robot at every sample of its motion (through each
    /// model's one prepared chain, [`crate::input::model::Chain`]), at the scenario's margin.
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
                robot_volumes(
                    &robot.model,
                    &robot.world_from_base(),
                    robot.motion.duration() + 1,
                    &|s| robot.motion.pose_deg(s),
                    total > PARALLEL_FK_SAMPLES,
                )
            })
            .collect();
        let mut tracks = Self::from_robots(volumes, scenario.margin_mm);
        if !scenario.ignore_pairs.is_empty()
            && let Some(data) = Arc::get_mut(&mut tracks.geometry)
        {
            data.ignored.clone_from(&scenario.ignore_pairs);
        }
        tracks
    }

    /// Whether volume `va` of robot `ra` against `vb` of `rb` is never checked.
    #[must_use]
    pub fn ignored(&self, ra: usize, va: usize, rb: usize, vb: usize) -> bool {
        crate::input::scenario::is_ignored(&self.geometry.ignored, ra, va, rb, vb)
    }

    /// Tracks of robots at given configurations rather than along motions: robot `r` is
    /// `robots[r].0` with its base at `robots[r].1`, and its sample `s` is the joint values
    /// `robots[r].2[s]` (degrees; mm for sliding joints). Every robot needs the same number
    /// of configurations for [`Self::decide_pose_pairs`] to pair them.
    #[must_use]
    pub fn from_poses(robots: &[PosedRobot<'_>], margin_mm: f64) -> Self {
        let volumes = robots
            .iter()
            .map(|(model, world_from_base, poses)| {
                robot_volumes(
                    model,
                    world_from_base,
                    poses.len(),
                    &|s| {
                        crate::kernel::pose::Pose::from_slice(
                            poses.get(s).map_or(&[], Vec::as_slice),
                        )
                    },
                    false,
                )
            })
            .collect();
        Self::from_robots(volumes, margin_mm)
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
                groups: Vec::new(),
                outer: Vec::new(),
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
        Self {
            geometry: Arc::new(TrackData {
                volumes,
                soa,
                hierarchy,
                scale_mm: extent + 2.0 * largest_radius,
                finite,
                ignored: Vec::new(),
            }),
            margin_mm,
        }
    }

    /// The same geometry at another margin: no forward kinematics is run again.
    #[must_use]
    pub fn with_margin(&self, margin_mm: f64) -> Self {
        Self {
            geometry: Arc::clone(&self.geometry),
            margin_mm,
        }
    }

    /// Whether `other` holds the very same geometry (whatever its margin).
    #[must_use]
    pub fn same_geometry(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.geometry, &other.geometry)
    }

    /// Half-width of the band around every threshold inside which the reference decides, mm:
    /// `1e-6·(1 + scale)`, with the margin counted in the scale.
    #[must_use]
    pub(crate) fn band_mm(&self) -> f64 {
        1e-6 * (1.0 + self.geometry.scale_mm + self.margin_mm.abs())
    }

    /// Whether the fast kernels may decide: coordinates and margin finite and the scene below
    /// 1e50 mm, where no product in the kernels can overflow (the largest, the
    /// segment–segment's |d1|²·|d2|² and b·f, are ~ scale⁴ < 1e201).
    #[must_use]
    pub(crate) fn fast(&self) -> bool {
        let scale = self.geometry.scale_mm + self.margin_mm.abs();
        self.geometry.finite && self.margin_mm.is_finite() && scale < 1e50
    }

    /// The kernel rules (thresholds and band) for robot `ra`'s volumes against `rb`'s.
    pub(crate) fn rules(&self, ra: usize, rb: usize) -> Rules {
        let g = &self.geometry;
        match (g.soa.get(ra), g.soa.get(rb)) {
            (Some(a), Some(b)) => Rules::new(
                a,
                b,
                self.margin_mm,
                self.band_mm(),
                self.fast(),
                &|va, vb| !g.ignored.is_empty() && self.ignored(ra, va, rb, vb),
            ),
            _ => Rules::new(
                &RobotSoa::empty(),
                &RobotSoa::empty(),
                self.margin_mm,
                self.band_mm(),
                false,
                &|_, _| false,
            ),
        }
    }

    /// Number of robots.
    #[must_use]
    pub fn robots(&self) -> usize {
        self.geometry.robots()
    }

    /// The margin these tracks test against, mm.
    #[must_use]
    pub fn margin_mm(&self) -> f64 {
        self.margin_mm
    }

    /// Robot `r`'s motion duration in samples.
    #[must_use]
    pub fn duration(&self, r: usize) -> usize {
        self.geometry.duration(r)
    }

    /// Robot `r`'s local sample at global sample `k` when it starts `delay` late.
    #[must_use]
    pub fn local_sample(&self, r: usize, delay: usize, k: usize) -> usize {
        delays::local_sample(delay, k, self.duration(r))
    }

    /// The last global sample to check under `delays` (by robot; missing ones are 0): every
    /// robot has finished by then.
    #[must_use]
    pub fn horizon(&self, delays: &[usize]) -> usize {
        delays::horizon(delays, (0..self.robots()).map(|r| self.duration(r)))
    }

    /// Robot `r`'s volumes at its local sample `s`.
    #[must_use]
    pub fn volumes_at(&self, r: usize, s: usize) -> &[Volume] {
        self.geometry.volumes_at(r, s)
    }
}

/// One robot's volumes (and its groups' holding volumes) at `samples` samples, sample `s` at
/// the joint values `pose_at(s)`, the base at `world_from_base`; on every core if `parallel`.
pub(crate) fn robot_volumes(
    model: &crate::input::model::RobotModel,
    world_from_base: &Isometry3<f64>,
    samples: usize,
    pose_at: &(dyn Fn(usize) -> crate::kernel::pose::Pose + Sync),
    parallel: bool,
) -> RobotVolumes {
    let frames_needed = model.last_volume_frame() + 1;
    let per_sample = model.volumes.len();
    // The outer level only where some group has more than one member.
    let groups = model.volume_groups();
    let grouped = groups.iter().any(|g| g.members.len() > 1);
    let n_outer = if grouped { groups.len() } else { 0 };
    let stride = per_sample + n_outer;
    let mut flat: Vec<Volume> = (0..samples)
        .flat_map(|_| {
            model
                .volumes
                .iter()
                .map(|v| v.shape)
                .chain(groups.iter().take(n_outer).map(|g| g.shape))
        })
        .collect();
    let fill = |(s, out): (usize, &mut [Volume])| {
        let mut frames = [Isometry3::identity(); MAX_JOINTS + 1];
        let frames = frames.get_mut(..frames_needed).unwrap_or_default();
        let (pieces, outer) = out.split_at_mut(per_sample.min(out.len()));
        model.write_world_volumes(world_from_base, &pose_at(s), frames, pieces);
        for (slot, g) in outer.iter_mut().zip(&groups) {
            let world_from_frame = world_from_base
                * frames
                    .get(g.frame)
                    .copied()
                    .unwrap_or_else(Isometry3::identity);
            *slot = g.shape.transformed(&world_from_frame);
        }
    };
    if stride > 0 {
        if parallel {
            use rayon::prelude::*;
            flat.par_chunks_mut(stride).enumerate().for_each(fill);
        } else {
            flat.chunks_mut(stride).enumerate().for_each(fill);
        }
    }
    let (flat, outer) = if n_outer > 0 {
        let mut pieces = Vec::with_capacity(samples * per_sample);
        let mut outer = Vec::with_capacity(samples * n_outer);
        for chunk in flat.chunks(stride) {
            let (p, o) = chunk.split_at(per_sample.min(chunk.len()));
            pieces.extend_from_slice(p);
            outer.extend_from_slice(o);
        }
        (pieces, outer)
    } else {
        (flat, Vec::new())
    };
    RobotVolumes {
        per_sample,
        samples,
        flat,
        groups: if n_outer > 0 {
            groups.iter().map(|g| g.members.clone()).collect()
        } else {
            Vec::new()
        },
        outer,
    }
}
