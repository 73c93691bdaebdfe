//! Every robot's collision volumes at every sample as structure-of-arrays, for the SIMD kernels.
//!
//! [`Tracks`](crate::collision::Tracks) keeps the volumes as `Volume` values per sample (what the
//! scalar reference and the drawing code read). The kernels want the opposite layout: for one
//! volume, one array per coordinate over all samples, so that four consecutive samples load as
//! one vector and a fixed sample broadcasts. The derived quantities every cell needs
//! (`end − start`, its squared length, reciprocal and length) are computed here once per sample
//! instead of once per cell.

use crate::collision::track::RobotVolumes;
use crate::geometry::Volume;
use crate::simd::LANES;

/// Samples per leaf block of the map; arrays are padded to a multiple of it.
pub(crate) const LEAF: usize = 8;

/// One capsule volume of one robot at every sample: its axis, `start + u·dir`, `u ∈ [0, 1]`.
#[derive(Debug, Clone, Default)]
pub(crate) struct CapsuleTrack {
    /// Radius, mm (the same at every sample).
    pub radius: f64,
    /// Axis start, x, y, z.
    pub start: [Vec<f64>; 3],
    /// Axis direction `end − start`, x, y, z.
    pub dir: [Vec<f64>; 3],
    /// `|dir|²`.
    pub len2: Vec<f64>,
    /// `1 / |dir|²`, or 0 for a zero-length axis (the projection then stays at the start).
    pub inv_len2: Vec<f64>,
    /// `|dir|`.
    pub len: Vec<f64>,
    /// The same samples eight at a time (samples `8q..8q + 8` in block `q`), for kernels that
    /// sweep consecutive samples.
    pub blocks: Vec<CapsuleBlock>,
}

/// Eight consecutive samples of one capsule, lane by lane.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct CapsuleBlock {
    /// Axis start, x, y, z.
    pub start: [[f64; LANES]; 3],
    /// Axis direction `end − start`.
    pub dir: [[f64; LANES]; 3],
    /// `|dir|²`.
    pub len2: [f64; LANES],
    /// `1 / |dir|²`, or 0.
    pub inv_len2: [f64; LANES],
}

/// Eight consecutive samples of one sphere's centre, lane by lane.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct PointBlock {
    /// Centre, x, y, z.
    pub centre: [[f64; LANES]; 3],
}

/// Samples `8q..8q + 8` of `v` (NaN past its end).
fn block(v: &[f64], q: usize) -> [f64; LANES] {
    std::array::from_fn(|l| v.get(LANES * q + l).copied().unwrap_or(f64::NAN))
}

impl CapsuleTrack {
    fn fill_blocks(&mut self) {
        self.blocks = (0..self.len2.len().div_ceil(LANES))
            .map(|q| CapsuleBlock {
                start: [0, 1, 2].map(|k| block(&self.start[k], q)),
                dir: [0, 1, 2].map(|k| block(&self.dir[k], q)),
                len2: block(&self.len2, q),
                inv_len2: block(&self.inv_len2, q),
            })
            .collect();
    }
}

/// One sphere volume of one robot at every sample.
#[derive(Debug, Clone, Default)]
pub(crate) struct SphereTrack {
    /// Radius, mm.
    pub radius: f64,
    /// Centre, x, y, z.
    pub centre: [Vec<f64>; 3],
    /// The same samples eight at a time.
    pub blocks: Vec<PointBlock>,
}

impl SphereTrack {
    fn fill_blocks(&mut self) {
        self.blocks = (0..self.centre[0].len().div_ceil(LANES))
            .map(|q| PointBlock {
                centre: [0, 1, 2].map(|k| block(&self.centre[k], q)),
            })
            .collect();
    }
}

/// One volume of one robot at every sample.
#[derive(Debug, Clone)]
pub(crate) enum VolumeTrack {
    /// A capsule (the paper's cylinder).
    Capsule(CapsuleTrack),
    /// A sphere.
    Sphere(SphereTrack),
}

impl VolumeTrack {
    /// The volume's radius around its core, mm.
    pub fn radius(&self) -> f64 {
        match self {
            Self::Capsule(c) => c.radius,
            Self::Sphere(s) => s.radius,
        }
    }
}

/// One robot's volumes at every local sample `0..samples`, padded to a multiple of [`LEAF`].
#[derive(Debug, Clone)]
pub(crate) struct RobotSoa {
    /// Number of real samples, `T + 1`.
    pub samples: usize,
    /// One track per volume of the model.
    pub volumes: Vec<VolumeTrack>,
    /// Largest absolute coordinate of any core point at any sample, mm.
    pub extent_mm: f64,
}

impl RobotSoa {
    /// Transposes one robot's volumes (sample-major) into one track per volume.
    ///
    /// A volume whose kind changed between samples (no model does that) would get NaN there,
    /// which the kernels treat as "undecided" and send to the scalar reference.
    pub fn new(robot: &RobotVolumes) -> Self {
        let samples = robot.samples;
        let padded = samples.div_ceil(LEAF).max(1) * LEAF;
        let at = |s: usize| Some(robot.at(s));
        let kinds = robot.at(0);
        let mut extent_mm = 0.0_f64;
        let volumes = kinds
            .iter()
            .enumerate()
            .map(|(v, kind)| match kind {
                Volume::Capsule(first) => {
                    let mut t = CapsuleTrack {
                        radius: first.radius,
                        ..CapsuleTrack::default()
                    };
                    for s in 0..padded {
                        let (start, end) = match at(s).and_then(|vs| vs.get(v)) {
                            Some(Volume::Capsule(c)) => (c.axis.start, c.axis.end),
                            _ => (
                                nalgebra::Point3::new(f64::NAN, f64::NAN, f64::NAN),
                                nalgebra::Point3::new(f64::NAN, f64::NAN, f64::NAN),
                            ),
                        };
                        let dir = end - start;
                        let len2 = dir.norm_squared();
                        for k in 0..3 {
                            t.start[k].push(start[k]);
                            t.dir[k].push(dir[k]);
                            extent_mm = extent_mm.max(start[k].abs()).max(end[k].abs());
                        }
                        t.len2.push(len2);
                        t.inv_len2.push(if len2 > 0.0 { 1.0 / len2 } else { 0.0 });
                        t.len.push(len2.sqrt());
                    }
                    t.fill_blocks();
                    VolumeTrack::Capsule(t)
                }
                Volume::Sphere(first) => {
                    let mut t = SphereTrack {
                        radius: first.radius,
                        ..SphereTrack::default()
                    };
                    for s in 0..padded {
                        let c = match at(s).and_then(|vs| vs.get(v)) {
                            Some(Volume::Sphere(sp)) => sp.centre,
                            _ => nalgebra::Point3::new(f64::NAN, f64::NAN, f64::NAN),
                        };
                        for k in 0..3 {
                            t.centre[k].push(c[k]);
                            extent_mm = extent_mm.max(c[k].abs());
                        }
                    }
                    t.fill_blocks();
                    VolumeTrack::Sphere(t)
                }
            })
            .collect();
        Self {
            samples,
            volumes,
            extent_mm,
        }
    }
}
