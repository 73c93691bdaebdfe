//! Every robot's collision volumes at every sample as structure-of-arrays in blocks of
//! [`LANES`], the one layout every SIMD kernel reads.
//!
//! [`Tracks`](crate::collision::Tracks) keeps the volumes as `Volume` values per sample (what the
//! scalar reference and the drawing code read). The kernels want the opposite layout: for one
//! volume, one [`Column`] per quantity over all samples, stored as blocks of [`LANES`]
//! consecutive samples (padded with NaN to whole blocks). That one layout gives every access a
//! kernel makes:
//!
//! - an aligned block of consecutive samples, one vector load ([`Column::block`]): the leaves
//!   of the map and the dense clearance rows;
//! - a run of consecutive samples from any sample, one unaligned load ([`Column::run`]): the
//!   path scans along a delay's diagonal;
//! - one sample broadcast to every lane ([`Column::at`]): the fixed sample of a row;
//! - a gather of any samples: block representatives, path transitions.
//!
//! The derived quantities every cell needs (`end − start`, its squared length and reciprocal)
//! are computed here once per sample instead of once per cell.

use crate::collision::volumes::RobotVolumes;
use crate::kernel::geometry::Volume;
use crate::kernel::simd::LANES;

/// Samples per leaf block of the map (a leaf is `LEAF × LEAF` cells): one vector, so that one
/// kernel call decides one row of a leaf and a leaf's columns are one aligned block.
pub(crate) const LEAF: usize = LANES;

/// One quantity of one volume at every sample, in blocks of [`LANES`] consecutive samples
/// (samples `LANES·q..LANES·q + LANES` in block `q`); past the last sample, NaN.
#[derive(Debug, Clone, Default)]
pub(crate) struct Column(Vec<[f64; LANES]>);

impl Column {
    /// The column of `values`, padded with NaN to whole blocks (at least one).
    fn new(values: &[f64]) -> Self {
        let blocks = values.len().div_ceil(LANES).max(1);
        Self(
            (0..blocks)
                .map(|q| {
                    std::array::from_fn(|l| values.get(LANES * q + l).copied().unwrap_or(f64::NAN))
                })
                .collect(),
        )
    }

    /// Every sample in order, the padding included.
    #[inline(always)]
    pub fn flat(&self) -> &[f64] {
        self.0.as_flattened()
    }

    /// Block `q`: samples `LANES·q..LANES·q + LANES`.
    #[inline(always)]
    pub fn block(&self, q: usize) -> Option<&[f64; LANES]> {
        self.0.get(q)
    }

    /// The blocks `range`.
    #[inline(always)]
    pub fn blocks(&self, range: std::ops::Range<usize>) -> Option<&[[f64; LANES]]> {
        self.0.get(range)
    }

    /// Samples `s..s + LANES`, from any `s`.
    #[inline(always)]
    pub fn run(&self, s: usize) -> Option<[f64; LANES]> {
        let run: &[f64; LANES] = self.flat().get(s..s + LANES)?.try_into().ok()?;
        Some(*run)
    }

    /// Sample `s`, or NaN past the padding (which the kernels leave undecided).
    #[inline(always)]
    pub fn at(&self, s: usize) -> f64 {
        self.flat().get(s).copied().unwrap_or(f64::NAN)
    }
}

/// One capsule volume of one robot at every sample: its axis, `start + u·dir`, `u ∈ [0, 1]`.
#[derive(Debug, Clone, Default)]
pub(crate) struct CapsuleTrack {
    /// Radius, mm (the same at every sample).
    pub radius: f64,
    /// Axis start, x, y, z.
    pub start: [Column; 3],
    /// Axis direction `end − start`, x, y, z.
    pub dir: [Column; 3],
    /// `|dir|²`.
    pub len2: Column,
    /// `1 / |dir|²`, or 0 for a zero-length axis (the projection then stays at the start).
    pub inv_len2: Column,
    /// The longest `|dir|` at any sample, mm (NaN if any is NaN): what the near-parallel rule's
    /// slack is proportional to.
    pub max_len: f64,
}

/// One sphere volume of one robot at every sample.
#[derive(Debug, Clone, Default)]
pub(crate) struct SphereTrack {
    /// Radius, mm.
    pub radius: f64,
    /// Centre, x, y, z.
    pub centre: [Column; 3],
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

    /// The longest core axis at any sample, mm (0 for a sphere).
    pub fn max_len(&self) -> f64 {
        match self {
            Self::Capsule(c) => c.max_len,
            Self::Sphere(_) => 0.0,
        }
    }
}

/// One robot's volumes at every local sample `0..samples`, padded to whole blocks of [`LANES`].
#[derive(Debug, Clone)]
pub(crate) struct RobotSoa {
    /// Number of real samples, `T + 1`.
    pub samples: usize,
    /// One track per volume of the model (the first [`Self::pieces`]), then one per group's
    /// holding volume ([`Self::groups`]).
    pub volumes: Vec<VolumeTrack>,
    /// How many of [`Self::volumes`] are the model's own.
    pub pieces: usize,
    /// The outer level: group `g` holds the volumes `groups[g]`, and its holding volume is
    /// track `pieces + g`. Empty when every volume stands alone.
    pub groups: Vec<std::ops::Range<usize>>,
    /// Largest absolute coordinate of any core point at any sample, mm.
    pub extent_mm: f64,
}

/// Three columns from three per-coordinate vectors.
fn columns(v: &[Vec<f64>; 3]) -> [Column; 3] {
    let [x, y, z] = v;
    [Column::new(x), Column::new(y), Column::new(z)]
}

/// The track of one volume over `samples`, `at(s)` giving it at sample `s` (a volume whose kind
/// changed between samples, which no model does, gets NaN there: the kernels leave NaN
/// undecided and send it to the scalar reference). Widens `extent_mm` to its core points.
fn track<'a>(
    first: &Volume,
    samples: usize,
    at: impl Fn(usize) -> Option<&'a Volume>,
    extent_mm: &mut f64,
) -> VolumeTrack {
    let nan = nalgebra::Point3::new(f64::NAN, f64::NAN, f64::NAN);
    match first {
        Volume::Capsule(first) => {
            let mut start: [Vec<f64>; 3] = Default::default();
            let mut dir: [Vec<f64>; 3] = Default::default();
            let (mut len2s, mut inv) = (Vec::new(), Vec::new());
            let mut max_len = 0.0_f64;
            for s in 0..samples {
                let (a, b) = match at(s) {
                    Some(Volume::Capsule(c)) => (c.axis.start, c.axis.end),
                    _ => (nan, nan),
                };
                let d = b - a;
                let len2 = d.norm_squared();
                for k in 0..3 {
                    start[k].push(a[k]);
                    dir[k].push(d[k]);
                    *extent_mm = extent_mm.max(a[k].abs()).max(b[k].abs());
                }
                len2s.push(len2);
                inv.push(if len2 > 0.0 { 1.0 / len2 } else { 0.0 });
                let len = len2.sqrt();
                max_len = if len > max_len || len.is_nan() {
                    len
                } else {
                    max_len
                };
            }
            VolumeTrack::Capsule(CapsuleTrack {
                radius: first.radius,
                start: columns(&start),
                dir: columns(&dir),
                len2: Column::new(&len2s),
                inv_len2: Column::new(&inv),
                max_len,
            })
        }
        Volume::Sphere(first) => {
            let mut centre: [Vec<f64>; 3] = Default::default();
            for s in 0..samples {
                let c = match at(s) {
                    Some(Volume::Sphere(sp)) => sp.centre,
                    _ => nan,
                };
                for k in 0..3 {
                    centre[k].push(c[k]);
                    *extent_mm = extent_mm.max(c[k].abs());
                }
            }
            VolumeTrack::Sphere(SphereTrack {
                radius: first.radius,
                centre: columns(&centre),
            })
        }
    }
}

impl RobotSoa {
    /// Transposes one robot's volumes (sample-major) into one track per volume, then one per
    /// group's holding volume.
    pub fn new(robot: &RobotVolumes) -> Self {
        let samples = robot.samples;
        let mut extent_mm = 0.0_f64;
        let mut volumes: Vec<VolumeTrack> = robot
            .at(0)
            .iter()
            .enumerate()
            .map(|(v, first)| track(first, samples, |s| robot.at(s).get(v), &mut extent_mm))
            .collect();
        let pieces = volumes.len();
        volumes.extend(
            robot.outer_at(0).iter().enumerate().map(|(g, first)| {
                track(first, samples, |s| robot.outer_at(s).get(g), &mut extent_mm)
            }),
        );
        let groups = if volumes.len() > pieces {
            robot.groups.clone()
        } else {
            Vec::new()
        };
        Self {
            samples,
            volumes,
            pieces,
            groups,
            extent_mm,
        }
    }

    /// No robot: no volumes.
    pub fn empty() -> Self {
        Self {
            samples: 0,
            volumes: Vec::new(),
            pieces: 0,
            groups: Vec::new(),
            extent_mm: 0.0,
        }
    }
}
