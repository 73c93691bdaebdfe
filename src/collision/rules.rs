//! The rules of two robots (each volume pair's collision threshold, and the band around it)
//! and the kernels that decide, bound and measure cells with them, eight cells to a vector on
//! any instruction set ([`crate::kernel::simd::Lanes`]).
//!
//! A *cell* is one sample of robot A against one sample of robot B. Its volume pairs collide
//! when the core distance is strictly below `r_a + r_b + margin` (paper §3.2). Three kernels:
//!
//! - [`Rules::decide`]: whether each of eight cells collides. No square root: squared
//!   distances against squared thresholds widened by a band, and only the cells inside the
//!   band (distance within `band_mm` of a threshold), or whose lane is NaN, are left
//!   undecided, for the caller to send to the scalar f64 reference
//!   ([`TrackData::cell_collides`](crate::collision::tracks::TrackData::cell_collides)). So
//!   every decision equals the reference bit for bit.
//! - [`Rules::bound`]: bounds over eight *block pairs* of the map's quadtree (a representative
//!   cell and deviation radii, [`crate::collision::bounds`]): whether every cell of a block
//!   pair is certainly free or certainly collides, and bounds on its clearance.
//! - [`Rules::clearance`]: the clearance of eight cells, one square root per volume pair.
//!
//! Each is `#[inline(always)]`, written once over [`Lanes`], and runs inside an
//! [`Op`](crate::kernel::simd::Op) that its caller dispatches ([`crate::kernel::simd::dispatch_on`]). The
//! lanes read the volumes' [`Column`]s in one of four ways ([`Load`]): one sample broadcast,
//! an aligned block, a run from any sample, or a gather.
//!
//! # Distances, and why the band is safe
//!
//! Every volume pair's distance comes from [`crate::kernel::geometry::lanes`]: the one segment–segment
//! of the vector kernels (Ericson's stationary point, then two clamped projections, one
//! division), point–segment and point–point. Its error analysis is there; in short, where
//! the stationary point was used ([`Line::well`](crate::kernel::geometry::lanes::Line::well)) the
//! distance is within about `2.2e-10·|r| + 1.1e-9·|d|` of the truth, and on the other lanes
//! (axes within `sin²θ ≤ 1e-12` of parallel, or of zero length) it may be over by up to
//! `min(|da|, |db|)·θ` and is never under beyond rounding.
//!
//! The band is `1e-6·(1 + scene scale)` mm, more than 300 times the first error at any scale
//! (over a thousand times at PUMA scale) and far above the reference's own (≤ 1e-9 mm, see
//! `tests/segment_pairs_accuracy.rs`). On the near-parallel lanes, the "certainly free" side
//! is widened further by a *slack* of [`PARALLEL_SLACK`]` · (|da| + |db|)` (with each axis's
//! longest length over the motion: one value per volume pair), which covers the overestimate
//! about twice over. The "certainly
//! colliding" side needs none, since no lane underestimates. A cell is therefore decided by
//! the kernel only where the reference's comparison cannot come out the other way.

use crate::collision::soa::{CapsuleTrack, Column, RobotSoa, SphereTrack, VolumeTrack};
use crate::kernel::geometry::lanes::{PARALLEL_SLACK, SegL, point_point2, point_seg2, seg_seg2};
use crate::kernel::simd::{LANES, Lanes};

/// Every lane's bit.
pub(crate) const ALL: u32 = (1 << LANES) - 1;

/// How the lanes read one [`Column`]: one type per access pattern, so that each kernel is
/// compiled for its pattern with no branch per load.
pub(crate) trait Load: Copy {
    /// The lanes' values (NaN where a sample is out of range: undecided, never wrong).
    fn load<L: Lanes>(self, l: L, c: &Column) -> L::V;
}

/// Every lane reads this sample.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Splat(pub usize);

/// Lanes read the aligned block `q`: samples `LANES·q..LANES·q + LANES`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Block(pub usize);

/// Lanes read [`LANES`] consecutive samples from this one.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Run(pub usize);

/// Lanes read these samples.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Gather(pub [usize; LANES]);

impl Load for Splat {
    #[inline(always)]
    fn load<L: Lanes>(self, l: L, c: &Column) -> L::V {
        l.splat(c.at(self.0))
    }
}

impl Load for Block {
    #[inline(always)]
    fn load<L: Lanes>(self, l: L, c: &Column) -> L::V {
        match c.block(self.0) {
            Some(&v) => l.load(v),
            None => l.splat(f64::NAN),
        }
    }
}

impl Load for Run {
    #[inline(always)]
    fn load<L: Lanes>(self, l: L, c: &Column) -> L::V {
        match c.run(self.0) {
            Some(v) => l.load(v),
            None => l.splat(f64::NAN),
        }
    }
}

impl Load for Gather {
    #[inline(always)]
    fn load<L: Lanes>(self, l: L, c: &Column) -> L::V {
        // Written out: a closure over the lanes may stay out of line, and code out of line is
        // compiled for the baseline instruction set only.
        let [a, b, d, e, f, g, h, i] = self.0;
        l.load([
            c.at(a),
            c.at(b),
            c.at(d),
            c.at(e),
            c.at(f),
            c.at(g),
            c.at(h),
            c.at(i),
        ])
    }
}

/// Which samples the lanes read, chosen at run time (see [`Rules::decide_at`]).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Fetch {
    /// All lanes read one sample.
    Splat(usize),
    /// Lanes read consecutive samples from this one.
    Run(usize),
    /// Lanes read these samples.
    Gather([usize; LANES]),
}

impl Fetch {
    /// The cheapest way to read these sample indices.
    #[inline(always)]
    pub fn of(idx: [usize; LANES]) -> Self {
        let first = idx[0];
        let mut same = true;
        let mut run = true;
        for (l, &s) in idx.iter().enumerate() {
            same &= s == first;
            run &= s == first + l;
        }
        if same {
            Self::Splat(first)
        } else if run {
            Self::Run(first)
        } else {
            Self::Gather(idx)
        }
    }
}

/// One robot's volumes, read at the samples `fetch` names (eight cells' worth).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Side<'a, F> {
    /// The robot's volume tracks.
    pub tracks: &'a [VolumeTrack],
    /// Which samples the lanes read.
    pub fetch: F,
}

/// Three coordinates' lanes.
#[inline(always)]
fn three<L: Lanes, F: Load>(l: L, c: &[Column; 3], f: F) -> [L::V; 3] {
    let [x, y, z] = c;
    [f.load(l, x), f.load(l, y), f.load(l, z)]
}

/// A capsule's axes in the lanes.
#[inline(always)]
pub(crate) fn seg<L: Lanes, F: Load>(l: L, c: &CapsuleTrack, f: F) -> SegL<L> {
    SegL {
        start: three(l, &c.start, f),
        dir: three(l, &c.dir, f),
        len2: f.load(l, &c.len2),
        inv_len2: f.load(l, &c.inv_len2),
    }
}

/// A sphere's centres in the lanes.
#[inline(always)]
pub(crate) fn point<L: Lanes, F: Load>(l: L, s: &SphereTrack, f: F) -> [L::V; 3] {
    three(l, &s.centre, f)
}

/// Squared core distance of one volume pair over eight cells, and for a capsule pair the
/// lanes where the stationary point was used (elsewhere the slack applies).
#[inline(always)]
fn pair_distance2<L: Lanes, A: Load, B: Load>(
    l: L,
    x: &VolumeTrack,
    fa: A,
    y: &VolumeTrack,
    fb: B,
) -> (L::V, Option<L::M>) {
    match (x, y) {
        (VolumeTrack::Capsule(p), VolumeTrack::Capsule(q)) => {
            let (d2, well) = seg_seg2(l, &seg(l, p, fa), &seg(l, q, fb));
            (d2, Some(well))
        }
        (VolumeTrack::Capsule(p), VolumeTrack::Sphere(q)) => {
            (point_seg2(l, point(l, q, fb), &seg(l, p, fa)), None)
        }
        (VolumeTrack::Sphere(p), VolumeTrack::Capsule(q)) => {
            (point_seg2(l, point(l, p, fa), &seg(l, q, fb)), None)
        }
        (VolumeTrack::Sphere(p), VolumeTrack::Sphere(q)) => {
            (point_point2(l, point(l, p, fa), point(l, q, fb)), None)
        }
    }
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
    /// Squared distances below this certainly collide (−1 when none can).
    low2: f64,
    /// Squared distances at or above this are certainly free.
    free2: f64,
    /// The same on the near-parallel lanes: the band widened by the slack.
    free2_parallel: f64,
    /// The near-parallel lanes' slack, mm.
    slack: f64,
}

/// The pairs of one group of A against one group of B (a link's pieces against another's):
/// their holding volumes' rule, tested first, and the range of [`Rules::pairs`] beneath it.
#[derive(Clone, Debug)]
pub(crate) struct GroupRule {
    /// The rule of the two groups' holding volumes (track indices past the pieces); `None`
    /// when the groups hold one pair only, which is then tested directly.
    pub outer: Option<Rule>,
    /// The member pairs: indices into [`Rules::pairs`].
    pub pairs: std::ops::Range<usize>,
}

/// The volume-pair rules of two robots, group pair by group pair (for robots without groups,
/// the reference's order: A's volumes outer).
#[derive(Clone, Debug)]
pub(crate) struct Rules {
    /// One per volume pair.
    pub pairs: Vec<Rule>,
    /// The outer level: every pair of [`Self::pairs`] lies in exactly one group pair's range,
    /// in order. A member pair can only collide where its group pair's holding volumes come
    /// within their threshold (they contain the members), so [`Self::decide`] and
    /// [`Self::clearance`] skip the members of a group pair certainly free on every lane.
    pub groups: Vec<GroupRule>,
    /// Half-width of the band around each threshold where the reference decides, mm.
    pub band_mm: f64,
    /// Whether the fast path may decide at all (false for absurd coordinates: then every cell
    /// goes to the reference).
    pub fast: bool,
}

/// What [`Rules::bound`] says about eight block pairs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BlockBounds {
    /// Lanes whose every cell is certainly free.
    pub free: u32,
    /// Lanes whose every cell certainly collides.
    pub collide: u32,
    /// Per lane, a lower bound on every cell's clearance, mm.
    pub lower: [f64; LANES],
    /// Per lane, an upper bound on every cell's clearance, mm.
    pub upper: [f64; LANES],
    /// Per lane, a lower bound on the clearance of every pair found certainly free here, mm
    /// (never below 0; +∞ when none was): what the pairs that leave a block pair's active set
    /// leave behind ([`Rules::bound_active`]).
    pub floor: [f64; LANES],
}

impl BlockBounds {
    /// Nothing known.
    const UNKNOWN: Self = Self {
        free: 0,
        collide: 0,
        lower: [f64::NEG_INFINITY; LANES],
        upper: [f64::INFINITY; LANES],
        floor: [f64::NEG_INFINITY; LANES],
    };
}

/// What [`Rules::decide`] has found so far over eight cells.
#[derive(Clone, Copy, Debug, Default)]
struct Decision {
    /// Lanes that certainly collide.
    collide: u32,
    /// Lanes some pair left undecided.
    unsure: u32,
    /// A volume is missing: every lane undecided.
    broken: bool,
}

impl Decision {
    /// Adds one volume pair; false when nothing more can change (every lane collides, or a
    /// volume is missing).
    #[inline(always)]
    fn add<L: Lanes, A: Load, B: Load>(
        &mut self,
        l: L,
        rule: &Rule,
        a: Side<'_, A>,
        b: Side<'_, B>,
    ) -> bool {
        let (Some(x), Some(y)) = (a.tracks.get(rule.va), b.tracks.get(rule.vb)) else {
            self.broken = true;
            return false;
        };
        let (d2, well) = pair_distance2(l, x, a.fetch, y, b.fetch);
        let free2 = match well {
            Some(well) => l.select(well, l.splat(rule.free2), l.splat(rule.free2_parallel)),
            None => l.splat(rule.free2),
        };
        let certain_collide = l.lt(d2, l.splat(rule.low2));
        let certain_free = l.le(free2, d2);
        self.collide |= l.bits(certain_collide);
        // NaN fails both comparisons and so lands here too.
        self.unsure |= !l.bits(l.or(certain_collide, certain_free)) & ALL;
        // Once every lane collides, the other pairs cannot change that.
        self.collide != ALL
    }

    /// `(collide, unsure)`.
    #[inline(always)]
    fn finish(self) -> (u32, u32) {
        if self.broken {
            (0, ALL)
        } else if self.collide == ALL {
            (ALL, 0)
        } else {
            (self.collide, self.unsure & !self.collide)
        }
    }
}

/// Per lane, −∞ where `lanes` has the lane's bit and +∞ elsewhere: the max with a bound
/// keeps it on those lanes and takes it out of a minimum on the others.
#[inline(always)]
fn active_lanes_floor(lanes: u32) -> [f64; LANES] {
    std::array::from_fn(|k| {
        if lanes & (1 << k) != 0 {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        }
    })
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

impl Rules {
    /// One volume pair's rule: threshold `r_x + r_y + margin` and its band.
    fn rule(
        va: usize,
        vb: usize,
        x: &VolumeTrack,
        y: &VolumeTrack,
        margin_mm: f64,
        band_mm: f64,
    ) -> Rule {
        // The reference sums the radii first, then the margin.
        let threshold = x.radius() + y.radius() + margin_mm;
        let low = threshold - band_mm;
        let high = threshold + band_mm;
        // Only a capsule pair has near-parallel lanes; NaN lengths leave them undecided.
        let slack = match (x, y) {
            (VolumeTrack::Capsule(_), VolumeTrack::Capsule(_)) => {
                PARALLEL_SLACK * (x.max_len() + y.max_len())
            }
            _ => 0.0,
        };
        let wide = high + slack;
        Rule {
            va,
            vb,
            threshold,
            low2: if low > 0.0 { low * low } else { -1.0 },
            free2: high * high,
            free2_parallel: wide * wide,
            slack,
        }
    }

    /// The rules for robot `a`'s volumes against robot `b`'s, the pairs `ignored(va, vb)`
    /// left out, grouped by the robots' outer levels ([`RobotSoa::groups`]).
    pub fn new(
        a: &RobotSoa,
        b: &RobotSoa,
        margin_mm: f64,
        band_mm: f64,
        fast: bool,
        ignored: &dyn Fn(usize, usize) -> bool,
    ) -> Self {
        // Each side's groups, each with the track that holds it: a lone volume holds itself.
        let groups_of = |r: &RobotSoa| -> Vec<(std::ops::Range<usize>, usize)> {
            if r.groups.is_empty() {
                (0..r.pieces).map(|v| (v..v + 1, v)).collect()
            } else {
                r.groups
                    .iter()
                    .enumerate()
                    .map(|(g, m)| {
                        let holder = if m.len() == 1 { m.start } else { r.pieces + g };
                        (m.clone(), holder)
                    })
                    .collect()
            }
        };
        let (ga, gb) = (groups_of(a), groups_of(b));
        let mut pairs = Vec::with_capacity(a.pieces * b.pieces);
        let mut groups = Vec::with_capacity(ga.len() * gb.len());
        for (ma, ha) in &ga {
            for (mb, hb) in &gb {
                let from = pairs.len();
                for va in ma.clone() {
                    for vb in mb.clone() {
                        if ignored(va, vb) {
                            continue;
                        }
                        if let (Some(x), Some(y)) = (a.volumes.get(va), b.volumes.get(vb)) {
                            pairs.push(Self::rule(va, vb, x, y, margin_mm, band_mm));
                        }
                    }
                }
                let to = pairs.len();
                if to == from {
                    continue;
                }
                let outer = if to - from > 1 {
                    match (a.volumes.get(*ha), b.volumes.get(*hb)) {
                        (Some(x), Some(y)) => Some(Self::rule(*ha, *hb, x, y, margin_mm, band_mm)),
                        _ => None,
                    }
                } else {
                    None
                };
                groups.push(GroupRule {
                    outer,
                    pairs: from..to,
                });
            }
        }
        Self {
            pairs,
            groups,
            band_mm,
            fast,
        }
    }

    /// Whether the holding volumes' rule `outer` is certainly free on every lane.
    #[inline(always)]
    fn all_free<L: Lanes, A: Load, B: Load>(
        l: L,
        outer: &Rule,
        a: Side<'_, A>,
        b: Side<'_, B>,
    ) -> bool {
        let (Some(x), Some(y)) = (a.tracks.get(outer.va), b.tracks.get(outer.vb)) else {
            return false;
        };
        let (d2, well) = pair_distance2(l, x, a.fetch, y, b.fetch);
        let free2 = match well {
            Some(well) => l.select(well, l.splat(outer.free2), l.splat(outer.free2_parallel)),
            None => l.splat(outer.free2),
        };
        l.bits(l.le(free2, d2)) == ALL
    }

    /// Decides eight cells: bit `l` of the first mask is set when lane `l` certainly collides,
    /// of the second when it is neither certainly colliding nor certainly free (in the band,
    /// or NaN), for the reference to decide.
    #[inline(always)]
    pub fn decide<L: Lanes, A: Load, B: Load>(
        &self,
        l: L,
        a: Side<'_, A>,
        b: Side<'_, B>,
    ) -> (u32, u32) {
        if !self.fast {
            return (0, ALL);
        }
        let mut acc = Decision::default();
        for g in &self.groups {
            // The members cannot collide where their holders are certainly free.
            if let Some(outer) = &g.outer
                && Self::all_free(l, outer, a, b)
            {
                continue;
            }
            for rule in self.pairs.get(g.pairs.clone()).unwrap_or_default() {
                if !acc.add(l, rule, a, b) {
                    return acc.finish();
                }
            }
        }
        acc.finish()
    }

    /// [`Self::decide`] over the volume pairs `listed` (indices into [`Self::pairs`]) only:
    /// exact when every other pair is certainly free on these cells (the pairs that a block's
    /// bounds left active, [`Self::bound_active`]).
    #[inline(always)]
    pub fn decide_listed<L: Lanes, A: Load, B: Load>(
        &self,
        l: L,
        a: Side<'_, A>,
        b: Side<'_, B>,
        listed: &[usize],
    ) -> (u32, u32) {
        if !self.fast {
            return (0, ALL);
        }
        let mut acc = Decision::default();
        for &i in listed {
            let Some(rule) = self.pairs.get(i) else {
                return (0, ALL);
            };
            if !acc.add(l, rule, a, b) {
                break;
            }
        }
        acc.finish()
    }

    /// [`Self::decide`] for samples named at run time: one compiled kernel per access pattern.
    #[inline(always)]
    pub fn decide_at<L: Lanes>(
        &self,
        l: L,
        ta: &[VolumeTrack],
        fa: Fetch,
        tb: &[VolumeTrack],
        fb: Fetch,
    ) -> (u32, u32) {
        with_loads!(fa, fb, |x, y| self.decide(
            l,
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

    /// The clearance of eight cells (the minimum over volume pairs of distance − threshold),
    /// with one square root per volume pair; within `band_mm` of the reference's value where
    /// no axes are near parallel (see the module doc).
    #[inline(always)]
    pub fn clearance<L: Lanes, A: Load, B: Load>(
        &self,
        l: L,
        a: Side<'_, A>,
        b: Side<'_, B>,
    ) -> [f64; LANES] {
        let mut out = l.splat(f64::INFINITY);
        let band = l.splat(self.band_mm);
        for g in &self.groups {
            // The members' clearance is at least the holders' (they contain them): where the
            // holders' clearance, less the band, is no lower than the minimum so far on every
            // lane, the members cannot lower it.
            if let Some(outer) = &g.outer {
                let (Some(x), Some(y)) = (a.tracks.get(outer.va), b.tracks.get(outer.vb)) else {
                    return [f64::NAN; LANES];
                };
                let (d2, _) = pair_distance2(l, x, a.fetch, y, b.fetch);
                let held = l.sub(
                    l.sub(l.sqrt(d2), l.splat(outer.threshold + outer.slack)),
                    band,
                );
                if l.bits(l.le(out, held)) == ALL {
                    continue;
                }
            }
            for rule in self.pairs.get(g.pairs.clone()).unwrap_or_default() {
                let (Some(x), Some(y)) = (a.tracks.get(rule.va), b.tracks.get(rule.vb)) else {
                    return [f64::NAN; LANES];
                };
                let (d2, _) = pair_distance2(l, x, a.fetch, y, b.fetch);
                out = l.min(out, l.sub(l.sqrt(d2), l.splat(rule.threshold)));
            }
        }
        l.to_array(out)
    }

    /// [`Self::clearance`] for samples named at run time.
    #[inline(always)]
    pub fn clearance_at<L: Lanes>(
        &self,
        l: L,
        ta: &[VolumeTrack],
        fa: Fetch,
        tb: &[VolumeTrack],
        fb: Fetch,
    ) -> [f64; LANES] {
        with_loads!(fa, fb, |x, y| self.clearance(
            l,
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

    /// Bounds over eight *block pairs*: lane `l` stands for every cell whose cores lie within
    /// `rho_a[v][l]` and `rho_b[w][l]` of the representative cores `a` and `b` read.
    ///
    /// Returns per lane: certainly free everywhere, certainly colliding everywhere, and a lower
    /// and an upper bound on the clearance of every cell.
    #[inline(always)]
    pub fn bound<L: Lanes>(
        &self,
        l: L,
        a: Side<'_, Gather>,
        rho_a: &[[f64; LANES]],
        b: Side<'_, Gather>,
        rho_b: &[[f64; LANES]],
    ) -> BlockBounds {
        self.bound_pairs(l, a, rho_a, b, rho_b, None)
    }

    /// [`Self::bound`] over the volume pairs still *active* in each lane: bit `l` of
    /// `active[p]` is set when pair `p` ([`Self::pairs`]) is not yet known to be free on lane
    /// `l`'s cells. Pairs active in no lane are skipped; a pair inactive on a lane (certainly
    /// free there, from an enclosing block pair's bounds) does not keep the lane from being
    /// free. On return `active[p]` keeps the lanes where pair `p` is still not certainly free,
    /// and [`BlockBounds::floor`] bounds from below the clearance of the pairs found free.
    ///
    /// A lane's lower bound then covers only the pairs active on that lane; the caller takes
    /// the minimum with the floor of the pairs skipped (those an enclosing block pair found
    /// free), so that a lane found free keeps a lower bound of at least 0. Its upper bound is
    /// the minimum over every pair computed, and so never below [`Self::bound`]'s: both bound
    /// the same cells' clearance, but not with the same numbers.
    #[inline(always)]
    pub fn bound_active<L: Lanes>(
        &self,
        l: L,
        a: Side<'_, Gather>,
        rho_a: &[[f64; LANES]],
        b: Side<'_, Gather>,
        rho_b: &[[f64; LANES]],
        active: &mut [u32],
    ) -> BlockBounds {
        self.bound_pairs(l, a, rho_a, b, rho_b, Some(active))
    }

    /// [`Self::bound`] with every pair active on every lane (`None`), or
    /// [`Self::bound_active`].
    #[inline(always)]
    fn bound_pairs<L: Lanes>(
        &self,
        l: L,
        a: Side<'_, Gather>,
        rho_a: &[[f64; LANES]],
        b: Side<'_, Gather>,
        rho_b: &[[f64; LANES]],
        mut active: Option<&mut [u32]>,
    ) -> BlockBounds {
        if !self.fast {
            return BlockBounds::UNKNOWN;
        }
        let (zero, band) = (l.splat(0.0), l.splat(self.band_mm));
        let inf = l.splat(f64::INFINITY);
        let mut free = ALL;
        let mut collide = 0_u32;
        let mut nan = 0_u32;
        let mut lower = inf;
        let mut upper = inf;
        let mut floor = inf;
        // The lanes where the current group pair's holding volumes are certainly free: there its
        // members are free too, and are not measured.
        let mut group_free = 0_u32;
        let mut next_group = 0_usize;
        for (p, rule) in self.pairs.iter().enumerate() {
            if let Some(g) = self.groups.get(next_group)
                && g.pairs.start == p
            {
                next_group += 1;
                group_free = 0;
                if let Some(outer) = &g.outer {
                    let any_active = match active.as_deref() {
                        Some(active) => active
                            .get(g.pairs.clone())
                            .map_or(ALL, |s| s.iter().fold(0, |m, &x| m | x)),
                        None => ALL,
                    };
                    if any_active != 0
                        && let (Some(x), Some(y), Some(&ra), Some(&rb)) = (
                            a.tracks.get(outer.va),
                            b.tracks.get(outer.vb),
                            rho_a.get(outer.va),
                            rho_b.get(outer.vb),
                        )
                    {
                        let (d2, well) = pair_distance2(l, x, a.fetch, y, b.fetch);
                        let d = l.sqrt(d2);
                        let slack = match well {
                            Some(well) => l.select(well, zero, l.splat(outer.slack)),
                            None => zero,
                        };
                        let spread = l.add(l.load(ra), l.load(rb));
                        let low = l.sub(
                            l.sub(l.sub(l.sub(d, slack), spread), l.splat(outer.threshold)),
                            band,
                        );
                        let held_free = l.le(zero, low);
                        group_free = l.bits(held_free) & any_active;
                        if group_free != 0 {
                            // The members left out keep a lower bound: the holders'.
                            let kept = l.select(held_free, low, inf);
                            let kept = l.max(kept, l.load(active_lanes_floor(group_free)));
                            floor = l.min(floor, kept);
                            lower = l.min(lower, kept);
                        }
                    }
                }
            }
            let listed = match active.as_deref() {
                Some(active) => active.get(p).copied().unwrap_or(ALL),
                None => ALL,
            };
            let lanes = listed & !group_free;
            if lanes != listed
                && let Some(slot) = active.as_deref_mut().and_then(|a| a.get_mut(p))
            {
                *slot = lanes;
            }
            if lanes == 0 {
                continue;
            }
            let (Some(x), Some(y), Some(&ra), Some(&rb)) = (
                a.tracks.get(rule.va),
                b.tracks.get(rule.vb),
                rho_a.get(rule.va),
                rho_b.get(rule.vb),
            ) else {
                return BlockBounds::UNKNOWN;
            };
            let (d2, well) = pair_distance2(l, x, a.fetch, y, b.fetch);
            let d = l.sqrt(d2);
            let slack = match well {
                Some(well) => l.select(well, zero, l.splat(rule.slack)),
                None => zero,
            };
            let spread = l.add(l.load(ra), l.load(rb));
            let threshold = l.splat(rule.threshold);
            let low = l.sub(l.sub(l.sub(l.sub(d, slack), spread), threshold), band);
            let high = l.add(l.sub(l.add(d, spread), threshold), band);
            let pair_free = l.le(zero, low);
            let free_bits = l.bits(pair_free);
            // A lane where this pair is already known free stays free whatever it says here.
            free &= free_bits | !lanes;
            // A true bound on every lane, active or not.
            collide |= l.bits(l.lt(high, zero));
            // x ≤ x fails only for NaN.
            nan |= !l.bits(l.and(l.le(low, low), l.le(high, high))) & ALL;
            // The lower bound counts the lanes where the pair is active: on the others the
            // caller's floor covers it, and a free lane keeps a lower bound of at least 0.
            let counted = if lanes == ALL {
                low
            } else {
                l.max(low, l.load(active_lanes_floor(lanes)))
            };
            lower = l.min(lower, counted);
            // An upper bound of any pair bounds the minimum over pairs: every lane counts.
            upper = l.min(upper, high);
            floor = l.min(floor, l.select(pair_free, low, inf));
            if let Some(slot) = active.as_deref_mut().and_then(|a| a.get_mut(p)) {
                *slot = lanes & !free_bits;
            }
        }
        // NaN anywhere leaves a lane undecided with unbounded clearance.
        let mut out = BlockBounds {
            free: free & !nan & !collide,
            collide: collide & !nan,
            lower: l.to_array(lower),
            upper: l.to_array(upper),
            floor: l.to_array(floor),
        };
        for (k, ((lo, hi), fl)) in out
            .lower
            .iter_mut()
            .zip(&mut out.upper)
            .zip(&mut out.floor)
            .enumerate()
        {
            if nan & (1 << k) != 0 {
                *lo = f64::NEG_INFINITY;
                *hi = f64::INFINITY;
                *fl = f64::NEG_INFINITY;
            }
        }
        out
    }
}
