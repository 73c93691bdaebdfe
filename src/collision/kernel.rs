//! The SIMD cell kernel: squared core distances of four cells at once, and exact decisions.
//!
//! A *cell* is one sample of robot A against one sample of robot B. Its volume pairs collide
//! when the core distance is strictly below `r_a + r_b + margin` (paper §3.2). Deciding that
//! needs no square root: the kernel compares squared distances against squared thresholds
//! widened by a small band, and only the cells inside the band (distance within `band_mm` of the
//! threshold) are sent to the scalar f64 reference ([`crate::geometry::axis_distance`]), so every
//! decision equals the reference bit for bit.
//!
//! # Segment–segment without branches
//!
//! The squared distance between `a(s) = a0 + s·da` and `b(t) = b0 + t·db` over the unit square
//! is a convex quadratic. Its minimum is the stationary point of the two lines when that lies
//! inside the square, and otherwise lies on an edge of the square, where it is the distance from
//! one segment's endpoint to the other segment (Ericson, *Real-Time Collision Detection*, 2005,
//! §5.1.9; the reference kernel takes the same five candidates). Here all five are computed in
//! every lane and combined with masks:
//!
//! - the four endpoint–segment distances, with the projections' divisions replaced by the
//!   per-sample reciprocals `1/|d|²` that [`super::soa`] precomputes;
//! - the line–line distance `(r·n)²/|n|²` with `n = da × db`, used only where the stationary
//!   point `s* = ((r × db)·n)/|n|²`, `t* = ((r × da)·n)/|n|²` lies inside: the one division
//!   per cell.
//!
//! # Error bound, and why the band is safe
//!
//! With `sin²θ = |n|²/(|da|²|db|²) > 1e-12` the line solution's rounding error is below
//! `ε·|r|/sinθ` (about 1e-7 mm at PUMA scale), and misplacing the stationary point by rounding
//! changes the squared distance only to second order. Below that angle the interior candidate
//! is dropped; the edges then overestimate the true distance by at most
//! `min(|da|, |db|)·θ` (slide the closest pair along the nearly common direction to the
//! boundary), so those lanes carry a *slack* of `2e-6·(|da| + |db|)` that widens the "certainly
//! free" side of their band. The band itself is `1e-6·(1 + scene scale)` mm, four orders of
//! magnitude above these errors and above the reference's own (≤ 1e-9 mm, see
//! `tests/segment_pairs_accuracy.rs`).

use wide::f64x4;

use crate::collision::soa::{CapsuleTrack, SphereTrack, VolumeTrack};

/// Lanes per vector.
pub(crate) const LANES: usize = 4;

/// Below this `sin²θ` the interior candidate is dropped (see the module doc).
const PARALLEL_SIN2: f64 = 1e-12;

/// Slack per mm of axis length where the interior candidate is dropped.
const PARALLEL_SLACK: f64 = 2e-6;

/// Four segments (capsule axes), one per lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SegLanes {
    start: [f64x4; 3],
    dir: [f64x4; 3],
    len2: f64x4,
    inv_len2: f64x4,
    len: f64x4,
}

/// Four points (sphere centres), one per lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PointLanes {
    centre: [f64x4; 3],
}

/// Which samples the four lanes read.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Fetch {
    /// All four lanes read one sample.
    Splat(usize),
    /// Lanes read `s, s + 1, s + 2, s + 3` (arrays are padded, so this never runs off the end).
    Run(usize),
    /// Lanes read these samples.
    Gather([usize; LANES]),
}

impl Fetch {
    /// The cheapest way to read these sample indices.
    #[inline]
    pub fn of(idx: [usize; LANES]) -> Self {
        let [a, b, c, d] = idx;
        if a == b && b == c && c == d {
            Self::Splat(a)
        } else if b == a + 1 && c == a + 2 && d == a + 3 {
            Self::Run(a)
        } else {
            Self::Gather(idx)
        }
    }
}

/// How four lanes read one per-sample array; one type per [`Fetch`] kind, so that each kernel
/// is compiled for its access pattern with no branch per load.
pub(crate) trait Load: Copy {
    /// The four lanes' values from `v` (NaN where out of range: undecided, never wrong).
    fn load(self, v: &[f64]) -> f64x4;
}

/// All lanes read one sample.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Splat(pub usize);

/// Lanes read four consecutive samples from this one.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Run(pub usize);

/// Lanes read these samples.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Gather(pub [usize; LANES]);

impl Load for Splat {
    #[inline(always)]
    fn load(self, v: &[f64]) -> f64x4 {
        f64x4::splat(v.get(self.0).copied().unwrap_or(f64::NAN))
    }
}

impl Load for Run {
    #[inline(always)]
    fn load(self, v: &[f64]) -> f64x4 {
        match v.get(self.0..self.0 + LANES) {
            Some(&[a, b, c, d]) => f64x4::new([a, b, c, d]),
            _ => f64x4::splat(f64::NAN),
        }
    }
}

impl Load for Gather {
    #[inline(always)]
    fn load(self, v: &[f64]) -> f64x4 {
        let [a, b, c, d] = self.0;
        let at = |s: usize| v.get(s).copied().unwrap_or(f64::NAN);
        f64x4::new([at(a), at(b), at(c), at(d)])
    }
}

#[inline(always)]
fn load3<F: Load>(v: &[Vec<f64>; 3], how: F) -> [f64x4; 3] {
    let [x, y, z] = v;
    [how.load(x), how.load(y), how.load(z)]
}

/// One robot's volumes, read at the samples `fetch` names (four cells' worth).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Side<'a, F> {
    /// The robot's volume tracks.
    pub tracks: &'a [VolumeTrack],
    /// Which samples the lanes read.
    pub fetch: F,
}

/// Calls `$body` with `$a`, `$b` bound to the [`Load`] types that `$fa`, `$fb` name.
macro_rules! with_loads {
    ($fa:expr, $fb:expr, |$a:ident, $b:ident| $body:expr) => {
        match ($fa, $fb) {
            (Fetch::Splat(x), Fetch::Splat(y)) => {
                let ($a, $b) = (Splat(x), Splat(y));
                $body
            }
            (Fetch::Splat(x), Fetch::Run(y)) => {
                let ($a, $b) = (Splat(x), Run(y));
                $body
            }
            (Fetch::Splat(x), Fetch::Gather(y)) => {
                let ($a, $b) = (Splat(x), Gather(y));
                $body
            }
            (Fetch::Run(x), Fetch::Splat(y)) => {
                let ($a, $b) = (Run(x), Splat(y));
                $body
            }
            (Fetch::Run(x), Fetch::Run(y)) => {
                let ($a, $b) = (Run(x), Run(y));
                $body
            }
            (Fetch::Run(x), Fetch::Gather(y)) => {
                let ($a, $b) = (Run(x), Gather(y));
                $body
            }
            (Fetch::Gather(x), Fetch::Splat(y)) => {
                let ($a, $b) = (Gather(x), Splat(y));
                $body
            }
            (Fetch::Gather(x), Fetch::Run(y)) => {
                let ($a, $b) = (Gather(x), Run(y));
                $body
            }
            (Fetch::Gather(x), Fetch::Gather(y)) => {
                let ($a, $b) = (Gather(x), Gather(y));
                $body
            }
        }
    };
}

impl SegLanes {
    #[inline(always)]
    fn load<F: Load>(c: &CapsuleTrack, how: F) -> Self {
        Self {
            start: load3(&c.start, how),
            dir: load3(&c.dir, how),
            len2: how.load(&c.len2),
            inv_len2: how.load(&c.inv_len2),
            len: how.load(&c.len),
        }
    }
}

impl PointLanes {
    #[inline(always)]
    fn load<F: Load>(s: &SphereTrack, how: F) -> Self {
        Self {
            centre: load3(&s.centre, how),
        }
    }
}

/// Squared core distance of one volume pair over four cells, and each lane's slack (mm).
#[inline(always)]
fn pair_distance2<A: Load, B: Load>(
    a: &VolumeTrack,
    fa: A,
    b: &VolumeTrack,
    fb: B,
) -> (f64x4, f64x4) {
    match (a, b) {
        (VolumeTrack::Capsule(x), VolumeTrack::Capsule(y)) => {
            seg_seg(&SegLanes::load(x, fa), &SegLanes::load(y, fb))
        }
        (VolumeTrack::Capsule(x), VolumeTrack::Sphere(y)) => (
            point_seg(&PointLanes::load(y, fb), &SegLanes::load(x, fa)),
            f64x4::ZERO,
        ),
        (VolumeTrack::Sphere(x), VolumeTrack::Capsule(y)) => (
            point_seg(&PointLanes::load(x, fa), &SegLanes::load(y, fb)),
            f64x4::ZERO,
        ),
        (VolumeTrack::Sphere(x), VolumeTrack::Sphere(y)) => (
            point_point(&PointLanes::load(x, fa), &PointLanes::load(y, fb)),
            f64x4::ZERO,
        ),
    }
}

type V3 = [f64x4; 3];

#[inline(always)]
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
fn scale(a: V3, s: f64x4) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
fn dot(a: V3, b: V3) -> f64x4 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn clamp_unit(x: f64x4) -> f64x4 {
    x.fast_max(f64x4::ZERO).fast_min(f64x4::ONE)
}

/// Squared distance between four pairs of segments, and each lane's slack (mm, see module doc).
#[inline(always)]
fn seg_seg(a: &SegLanes, b: &SegLanes) -> (f64x4, f64x4) {
    let r = sub(b.start, a.start);
    let c = dot(r, a.dir);
    let f = dot(r, b.dir);
    let ab = dot(a.dir, b.dir);
    // a's endpoints against b, then b's endpoints against a.
    let g1 = add(r, scale(b.dir, clamp_unit(-f * b.inv_len2)));
    let g2 = sub(
        add(r, scale(b.dir, clamp_unit((ab - f) * b.inv_len2))),
        a.dir,
    );
    let g3 = sub(r, scale(a.dir, clamp_unit(c * a.inv_len2)));
    let g4 = sub(
        add(r, b.dir),
        scale(a.dir, clamp_unit((c + ab) * a.inv_len2)),
    );
    // No NaN reaches here while the fast path is on (finite coordinates below 1e50 mm).
    let edges = dot(g1, g1)
        .fast_min(dot(g2, g2))
        .fast_min(dot(g3, g3).fast_min(dot(g4, g4)));
    let n = cross(a.dir, b.dir);
    let nn = dot(n, n);
    let s_num = dot(cross(r, b.dir), n);
    let t_num = dot(cross(r, a.dir), n);
    let rn = dot(r, n);
    let well = nn.simd_gt(f64x4::splat(PARALLEL_SIN2) * a.len2 * b.len2);
    let inside = well
        & s_num.simd_gt(f64x4::ZERO)
        & s_num.simd_lt(nn)
        & t_num.simd_gt(f64x4::ZERO)
        & t_num.simd_lt(nn);
    let line = rn * rn / nn;
    let d2 = inside.select(line.fast_min(edges), edges);
    let slack = well.select(f64x4::ZERO, (a.len + b.len) * f64x4::splat(PARALLEL_SLACK));
    (d2, slack)
}

/// Squared distance from four points to four segments.
#[inline(always)]
fn point_seg(p: &PointLanes, s: &SegLanes) -> f64x4 {
    let w = sub(p.centre, s.start);
    let t = clamp_unit(dot(w, s.dir) * s.inv_len2);
    let g = sub(w, scale(s.dir, t));
    dot(g, g)
}

/// Squared distance between four pairs of points.
#[inline(always)]
fn point_point(p: &PointLanes, q: &PointLanes) -> f64x4 {
    let g = sub(q.centre, p.centre);
    dot(g, g)
}

/// One volume pair's collision threshold and the band around it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rule {
    /// A's volume index.
    pub va: usize,
    /// B's volume index.
    pub vb: usize,
    /// `r_a + r_b + margin`, summed in the reference's order.
    pub threshold: f64,
    /// Squared distances below this certainly collide.
    low2: f64,
    /// Distances at or above this plus the lane's slack are certainly free.
    high: f64,
}

/// The volume-pair rules of two robots, in the reference's order (A's volumes outer).
#[derive(Clone, Debug)]
pub(crate) struct Rules {
    /// One per volume pair.
    pub pairs: Vec<Rule>,
    /// Half-width of the band around each threshold where the reference decides, mm.
    pub band_mm: f64,
    /// Whether the fast path may decide at all (false for absurd coordinates: then every cell
    /// goes to the reference).
    pub fast: bool,
}

impl Rules {
    /// The rules for volumes `a` of one robot against `b` of another.
    pub fn new(
        a: &[VolumeTrack],
        b: &[VolumeTrack],
        margin_mm: f64,
        band_mm: f64,
        fast: bool,
    ) -> Self {
        let mut pairs = Vec::with_capacity(a.len() * b.len());
        for (va, x) in a.iter().enumerate() {
            for (vb, y) in b.iter().enumerate() {
                // The reference sums the radii first, then the margin.
                let threshold = x.radius() + y.radius() + margin_mm;
                let low = threshold - band_mm;
                pairs.push(Rule {
                    va,
                    vb,
                    threshold,
                    low2: if low > 0.0 { low * low } else { -1.0 },
                    high: threshold + band_mm,
                });
            }
        }
        Self {
            pairs,
            band_mm,
            fast,
        }
    }

    /// Decides four cells: bit `l` of the first mask is set when lane `l` certainly collides,
    /// of the second when it is neither certainly colliding nor certainly free.
    #[inline]
    pub fn decide<A: Load, B: Load>(&self, a: Side<'_, A>, b: Side<'_, B>) -> (u32, u32) {
        if !self.fast {
            return (0, 0b1111);
        }
        let mut collide = 0_u32;
        let mut unsure = 0_u32;
        for rule in &self.pairs {
            let (Some(x), Some(y)) = (a.tracks.get(rule.va), b.tracks.get(rule.vb)) else {
                return (0, 0b1111);
            };
            let (d2, slack) = pair_distance2(x, a.fetch, y, b.fetch);
            let high = f64x4::splat(rule.high) + slack;
            let certain_collide = d2.simd_lt(f64x4::splat(rule.low2));
            let certain_free = d2.simd_ge(high * high);
            collide |= certain_collide.to_bitmask();
            // NaN fails both comparisons and so lands here too.
            unsure |= !(certain_collide | certain_free).to_bitmask() & 0b1111;
        }
        (collide, unsure & !collide)
    }

    /// [`Self::decide`] for samples named at run time: one compiled kernel per access pattern.
    pub fn decide_at(
        &self,
        ta: &[VolumeTrack],
        fa: Fetch,
        tb: &[VolumeTrack],
        fb: Fetch,
    ) -> (u32, u32) {
        with_loads!(fa, fb, |x, y| self.decide(
            Side {
                tracks: ta,
                fetch: x
            },
            Side {
                tracks: tb,
                fetch: y
            }
        ))
    }

    /// [`Self::clearance`] for samples named at run time.
    pub fn clearance_at(
        &self,
        ta: &[VolumeTrack],
        fa: Fetch,
        tb: &[VolumeTrack],
        fb: Fetch,
    ) -> f64x4 {
        with_loads!(fa, fb, |x, y| self.clearance(
            Side {
                tracks: ta,
                fetch: x
            },
            Side {
                tracks: tb,
                fetch: y
            }
        ))
    }

    /// The clearance of four cells (the minimum over volume pairs of distance − threshold),
    /// with one square root per volume pair; within `band_mm` of the reference's value.
    #[inline]
    pub fn clearance<A: Load, B: Load>(&self, a: Side<'_, A>, b: Side<'_, B>) -> f64x4 {
        let mut out = f64x4::splat(f64::INFINITY);
        for rule in &self.pairs {
            let (Some(x), Some(y)) = (a.tracks.get(rule.va), b.tracks.get(rule.vb)) else {
                return f64x4::splat(f64::NAN);
            };
            let (d2, _) = pair_distance2(x, a.fetch, y, b.fetch);
            out = out.fast_min(d2.sqrt() - f64x4::splat(rule.threshold));
        }
        out
    }

    /// Bounds over four *block pairs*: lane `l` stands for every cell whose cores lie within
    /// `rho_a[v][l]` and `rho_b[w][l]` of the representative cores `a` and `b` read.
    ///
    /// Returns per lane: certainly free everywhere, certainly colliding everywhere, and a lower
    /// and an upper bound on the clearance of every cell.
    pub fn bound(
        &self,
        a: Side<'_, Gather>,
        rho_a: &[f64x4],
        b: Side<'_, Gather>,
        rho_b: &[f64x4],
    ) -> BlockBounds {
        let unknown = BlockBounds {
            free: 0,
            collide: 0,
            lower: f64x4::splat(f64::NEG_INFINITY),
            upper: f64x4::splat(f64::INFINITY),
        };
        if !self.fast {
            return unknown;
        }
        let mut out = BlockBounds {
            free: 0b1111,
            collide: 0,
            lower: f64x4::splat(f64::INFINITY),
            upper: f64x4::splat(f64::INFINITY),
        };
        let band = f64x4::splat(self.band_mm);
        for rule in &self.pairs {
            let (Some(x), Some(y), Some(&ra), Some(&rb)) = (
                a.tracks.get(rule.va),
                b.tracks.get(rule.vb),
                rho_a.get(rule.va),
                rho_b.get(rule.vb),
            ) else {
                return unknown;
            };
            let (d2, slack) = pair_distance2(x, a.fetch, y, b.fetch);
            let d = d2.sqrt();
            let spread = ra + rb;
            let threshold = f64x4::splat(rule.threshold);
            let low = d - slack - spread - threshold - band;
            let high = d + spread - threshold + band;
            out.free &= low.simd_ge(f64x4::ZERO).to_bitmask();
            out.collide |= high.simd_lt(f64x4::ZERO).to_bitmask();
            out.lower = out.lower.min(low);
            out.upper = out.upper.min(high);
        }
        // NaN anywhere leaves a lane undecided with unbounded clearance.
        let nan = out.lower.is_nan() | out.upper.is_nan();
        out.lower = nan.select(f64x4::splat(f64::NEG_INFINITY), out.lower);
        out.upper = nan.select(f64x4::splat(f64::INFINITY), out.upper);
        let nan_bits = nan.to_bitmask();
        out.free &= !nan_bits;
        out.collide &= !nan_bits;
        out.free &= !out.collide;
        out
    }
}

/// What [`Rules::bound`] says about four block pairs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BlockBounds {
    /// Lanes whose every cell is certainly free.
    pub free: u32,
    /// Lanes whose every cell certainly collides.
    pub collide: u32,
    /// Per lane, a lower bound on every cell's clearance, mm.
    pub lower: f64x4,
    /// Per lane, an upper bound on every cell's clearance, mm.
    pub upper: f64x4,
}
