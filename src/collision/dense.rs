//! Dense clearances: every cell of a block of rows of the map, eight cells to a vector, for any
//! instruction set ([`crate::kernel::simd::Lanes`]).
//!
//! Where the map's builder only decides cells (squared distances against squared thresholds,
//! no square root), a clearance needs the real distance of every volume pair: 4 square roots
//! per cell for two robots of one capsule and one sphere each, and the segment–segment
//! distance's one division ([`crate::kernel::geometry::lanes`]). This kernel is built so that those
//! square roots and divisions are nearly all the cost:
//!
//! - *Eight consecutive samples per vector*, each an aligned block of the tracks' columns
//!   ([`crate::collision::soa`]; no gather), with the fixed sample's data in registers.
//! - *Fused*: for the usual pair (one capsule and one sphere each) all four volume pairs are
//!   computed in one pass, software-pipelined so that the division and the square roots, which
//!   share one unit, always have ready work; any other set of volumes goes rule by rule.
//! - *Fused multiply-adds* and 512-bit registers where the CPU has them, chosen at run time.
//!
//! # Error
//!
//! The segment–segment and its one near-parallel rule are [`crate::kernel::geometry::lanes`]'s, as
//! for every other kernel. Axes more than `1e-6` rad from parallel take the stationary point,
//! whose error is rounding-level at ordinary angles (the paper scenarios agree with the f64
//! reference to ~5e-13 mm) and about 1.5e-6 mm at worst just above the threshold at PUMA
//! scale: within [`Rules::band_mm`] of the reference's, the same promise as the map's other
//! kernels, and what the tests hold it to. Closer to parallel `s* = 0` is used, which
//! overestimates the distance by at most `min(|da|, |db|)·θ`, below 1e-3 mm for axes under
//! 1 m.

use crate::collision::rules::{Block, Rule, Rules, Splat, point, seg};
use crate::collision::soa::{CapsuleTrack, SphereTrack, VolumeTrack};
use crate::kernel::geometry::lanes::{
    Line, SegL, point_point2, point_seg2, seg_seg_from_line, seg_seg_line, seg_seg2,
};
use crate::kernel::simd::{LANES, Lanes, Op};

/// Clearances of a block of cells, row-major: for every `fixed` sample, the cells against the
/// swept samples `first..first + width`. Returns `false` (with `out` unspecified) when a
/// sample or volume is missing.
pub(crate) struct DenseRows<'a> {
    /// The two robots and which of them is swept.
    pub robots: Robots<'a>,
    /// The fixed samples, one per output row.
    pub fixed: &'a [usize],
    /// The first swept sample of every row.
    pub first: usize,
    /// Swept samples per row.
    pub width: usize,
    /// Whether the usual pair (one capsule and one sphere each) may take the fused pass; the
    /// rule-by-rule pass gives the same values and is kept for every other set of volumes.
    pub fuse: bool,
    /// `fixed.len() × width` clearances, mm.
    pub out: &'a mut [f64],
}

impl Op for DenseRows<'_> {
    type Output = bool;

    #[inline(always)]
    fn run<L: Lanes>(self, l: L) -> bool {
        if self.width == 0 {
            return true;
        }
        // The blocks of eight that hold the swept samples, taken in tiles of `TILE` blocks so
        // that a tile's swept data (704 bytes a block for two PUMA560s, 720 KB a tile) stays in
        // the L2 cache while every row sweeps it. (Tiles small enough for the L1 cache measured
        // slower: each row's pipeline then fills and drains too often.)
        let end = self.first + self.width;
        let (q0, q1) = (self.first / LANES, end.div_ceil(LANES));
        let mut scratch = vec![[0.0; LANES]; TILE.min(q1 - q0)];
        let robots = self.robots;
        let fused = self.fuse.then(|| Fused::of(robots)).flatten();
        for t0 in (q0..q1).step_by(TILE) {
            let t1 = (t0 + TILE).min(q1);
            let tile = scratch.get_mut(..t1 - t0).unwrap_or_default();
            // The swept samples this tile holds, and where they sit in it and in a row.
            let (s0, s1) = ((LANES * t0).max(self.first), (LANES * t1).min(end));
            let (from, to) = (s0 - LANES * t0, s1 - LANES * t0);
            let (at, until) = (s0 - self.first, s1 - self.first);
            for (&fixed, out) in self.fixed.iter().zip(self.out.chunks_mut(self.width)) {
                let Some(o) = out.get_mut(at..until) else {
                    return false;
                };
                // Where the tile starts on a block boundary of the row, its whole blocks go
                // straight into the row (no second pass over the output); the rest, through
                // the scratch tile.
                let (whole, _) = o.as_chunks_mut::<LANES>();
                let direct = if from == 0 { whole.len() } else { 0 };
                if direct > 0 && !robots.row(l, fused.as_ref(), fixed, t0..t0 + direct, whole) {
                    return false;
                }
                if t0 + direct < t1 {
                    if !robots.row(l, fused.as_ref(), fixed, t0 + direct..t1, tile) {
                        return false;
                    }
                    let done = LANES * direct;
                    let cells = tile.as_flattened().get(from..to - done);
                    match (o.get_mut(done..), cells) {
                        (Some(o), Some(cells)) => o.copy_from_slice(cells),
                        _ => return false,
                    }
                }
            }
        }
        true
    }
}

/// Blocks of eight swept samples per tile.
const TILE: usize = 1024;

/// The two robots of a map: row robot `lo`, column robot `hi`.
#[derive(Clone, Copy)]
pub(crate) struct Robots<'a> {
    /// The pair's rules, in the reference's order (`lo`'s volumes outer).
    pub rules: &'a Rules,
    /// The row robot's volume tracks.
    pub lo: &'a [VolumeTrack],
    /// The column robot's volume tracks.
    pub hi: &'a [VolumeTrack],
    /// Whether `lo` is swept against fixed samples of `hi` (otherwise `hi` is swept).
    pub transposed: bool,
}

impl Robots<'_> {
    /// One row's clearances over the swept blocks `blocks`, into `out`.
    #[inline(always)]
    fn row<L: Lanes>(
        self,
        l: L,
        fused: Option<&Fused<'_>>,
        fixed: usize,
        blocks: std::ops::Range<usize>,
        out: &mut [[f64; LANES]],
    ) -> bool {
        if let Some(f) = fused {
            return f.sweep(l, fixed, blocks, out);
        }
        // Through the flat slice: filling the array of arrays directly compiles to scatter
        // instructions.
        out.as_flattened_mut().fill(f64::INFINITY);
        for rule in &self.rules.pairs {
            let (Some(x), Some(y)) = (self.lo.get(rule.va), self.hi.get(rule.vb)) else {
                return false;
            };
            let (at_fixed, swept) = if self.transposed { (y, x) } else { (x, y) };
            if !sweep(l, rule, at_fixed, fixed, swept, blocks.clone(), out) {
                return false;
            }
        }
        true
    }
}

/// The usual pair of robots, one capsule and one sphere each: all four rules in one pass over
/// the swept blocks, so that the segment–segment arithmetic overlaps the other pairs' square
/// roots instead of waiting its turn.
struct Fused<'a> {
    /// The fixed robot's capsule and sphere.
    fixed: (&'a CapsuleTrack, &'a SphereTrack),
    /// The swept robot's capsule and sphere.
    swept: (&'a CapsuleTrack, &'a SphereTrack),
    /// Thresholds: capsule–capsule, fixed capsule–swept sphere, fixed sphere–swept capsule,
    /// sphere–sphere.
    thresholds: [f64; 4],
}

impl<'a> Fused<'a> {
    /// The fused form of these robots' rules, when each has exactly one capsule and one sphere.
    fn of(robots: Robots<'a>) -> Option<Self> {
        let Robots {
            rules,
            lo,
            hi,
            transposed,
        } = robots;
        let (lc, ls) = capsule_and_sphere(lo)?;
        let (hc, hs) = capsule_and_sphere(hi)?;
        let threshold = |va: usize, vb: usize| {
            rules
                .pairs
                .iter()
                .find(|r| r.va == va && r.vb == vb)
                .map(|r| r.threshold)
        };
        let cc = threshold(lc, hc)?;
        let (lo_cap_hi_sph, lo_sph_hi_cap) = (threshold(lc, hs)?, threshold(ls, hc)?);
        let ss = threshold(ls, hs)?;
        if rules.pairs.len() != 4 {
            return None;
        }
        let pair = |v: &'a [VolumeTrack], c: usize, s: usize| match (v.get(c), v.get(s)) {
            (Some(VolumeTrack::Capsule(c)), Some(VolumeTrack::Sphere(s))) => Some((c, s)),
            _ => None,
        };
        let lo_pair = pair(lo, lc, ls)?;
        let hi_pair = pair(hi, hc, hs)?;
        Some(if transposed {
            Self {
                fixed: hi_pair,
                swept: lo_pair,
                thresholds: [cc, lo_sph_hi_cap, lo_cap_hi_sph, ss],
            }
        } else {
            Self {
                fixed: lo_pair,
                swept: hi_pair,
                thresholds: [cc, lo_cap_hi_sph, lo_sph_hi_cap, ss],
            }
        })
    }

    /// All four rules over the swept blocks at one fixed sample.
    #[inline(always)]
    fn sweep<L: Lanes>(
        &self,
        l: L,
        fixed: usize,
        blocks: std::ops::Range<usize>,
        out: &mut [[f64; LANES]],
    ) -> bool {
        let (fc, fs) = self.fixed;
        let (sc, ss) = self.swept;
        let held = capsule_has(sc, &blocks) && sphere_has(ss, &blocks);
        if !(held
            && fc.len2.flat().get(fixed).is_some()
            && fs.centre[0].flat().get(fixed).is_some())
        {
            return false;
        }
        let p = seg(l, fc, Splat(fixed));
        let c = point(l, fs, Splat(fixed));
        let [t_cc, t_cs, t_sc, t_ss] = self.thresholds;
        let [t_cc, t_cs, t_sc, t_ss] = [l.splat(t_cc), l.splat(t_cs), l.splat(t_sc), l.splat(t_ss)];
        // Software-pipelined in three stages, so that the square-root unit always has work
        // that is ready: step k takes the square roots of block k − 2, divides for block k
        // (the segment–segment's stationary point) and finishes the squared distances of
        // block k − 1. The division and the square roots share one unit; issued this way
        // neither waits for the long dependent chain between them (measured: 10–20 % faster
        // than one block per step).
        let thresholds = [t_cc, t_cs, t_sc, t_ss];
        type Stage<'s, L> = (usize, &'s mut [f64; LANES], Line<L>);
        let mut divided: Option<Stage<'_, L>> = None;
        let mut squared: Option<(&mut [f64; LANES], [L::V; 4])> = None;
        for (q, o) in blocks.zip(out.iter_mut()) {
            if let Some((done, d)) = squared.take() {
                *done = finish(l, d, thresholds);
            }
            let line = seg_seg_line(l, &p, &seg(l, sc, Block(q)));
            if let Some((pq, po, pline)) = divided.take() {
                squared = Some((po, four_d2(l, &p, c, sc, ss, pq, &pline)));
            }
            divided = Some((q, o, line));
        }
        if let Some((pq, po, pline)) = divided {
            let d2 = four_d2(l, &p, c, sc, ss, pq, &pline);
            if let Some((done, d)) = squared.take() {
                *done = finish(l, d, thresholds);
            }
            squared = Some((po, d2));
        }
        if let Some((done, d)) = squared {
            *done = finish(l, d, thresholds);
        }
        true
    }
}

/// Whether a capsule's columns hold the blocks `range`.
fn capsule_has(c: &CapsuleTrack, range: &std::ops::Range<usize>) -> bool {
    c.len2.blocks(range.clone()).is_some()
}

/// Whether a sphere's columns hold the blocks `range`.
fn sphere_has(s: &SphereTrack, range: &std::ops::Range<usize>) -> bool {
    s.centre[0].blocks(range.clone()).is_some()
}

/// Whether a volume's columns hold the blocks `range` (every column of a track has the same
/// number of blocks, so one check covers the loads of a whole sweep).
fn has_blocks(v: &VolumeTrack, range: &std::ops::Range<usize>) -> bool {
    match v {
        VolumeTrack::Capsule(c) => capsule_has(c, range),
        VolumeTrack::Sphere(s) => sphere_has(s, range),
    }
}

/// The four volume pairs' squared distances for swept block `q`, given its segment–segment
/// first half: capsule–capsule, fixed capsule–swept sphere, fixed sphere–swept capsule,
/// sphere–sphere.
#[inline(always)]
fn four_d2<L: Lanes>(
    l: L,
    p: &SegL<L>,
    c: [L::V; 3],
    sc: &CapsuleTrack,
    ss: &SphereTrack,
    q: usize,
    line: &Line<L>,
) -> [L::V; 4] {
    let qc = seg(l, sc, Block(q));
    let centre = point(l, ss, Block(q));
    [
        seg_seg_from_line(l, p, &qc, line),
        point_seg2(l, centre, p),
        point_seg2(l, c, &qc),
        point_point2(l, c, centre),
    ]
}

/// The clearance of eight cells from their four volume pairs' squared distances.
#[inline(always)]
fn finish<L: Lanes>(l: L, d2: [L::V; 4], thresholds: [L::V; 4]) -> [f64; LANES] {
    let [cc, cs, sc, ss] = d2;
    let [t_cc, t_cs, t_sc, t_ss] = thresholds;
    let cc = l.sub(l.sqrt(cc), t_cc);
    let cs = l.sub(l.sqrt(cs), t_cs);
    let sc = l.sub(l.sqrt(sc), t_sc);
    let ss = l.sub(l.sqrt(ss), t_ss);
    l.to_array(l.min(l.min(cc, cs), l.min(sc, ss)))
}

/// The indices of a robot's only capsule and only sphere, if that is what it has.
fn capsule_and_sphere(volumes: &[VolumeTrack]) -> Option<(usize, usize)> {
    let capsules: Vec<usize> = (0..volumes.len())
        .filter(|&v| matches!(volumes.get(v), Some(VolumeTrack::Capsule(_))))
        .collect();
    let spheres: Vec<usize> = (0..volumes.len())
        .filter(|&v| matches!(volumes.get(v), Some(VolumeTrack::Sphere(_))))
        .collect();
    match (capsules.as_slice(), spheres.as_slice()) {
        (&[c], &[s]) => Some((c, s)),
        _ => None,
    }
}

/// One rule over the swept blocks: `out[q] = min(out[q], distance − threshold)` lane by lane.
#[inline(always)]
fn sweep<L: Lanes>(
    l: L,
    rule: &Rule,
    at_fixed: &VolumeTrack,
    fixed: usize,
    swept: &VolumeTrack,
    blocks: std::ops::Range<usize>,
    out: &mut [[f64; LANES]],
) -> bool {
    let fixed_held = match at_fixed {
        VolumeTrack::Capsule(c) => c.len2.flat().get(fixed).is_some(),
        VolumeTrack::Sphere(c) => c.centre[0].flat().get(fixed).is_some(),
    };
    if !(fixed_held && has_blocks(swept, &blocks)) {
        return false;
    }
    let threshold = l.splat(rule.threshold);
    let f = Splat(fixed);
    match (at_fixed, swept) {
        (VolumeTrack::Capsule(a), VolumeTrack::Capsule(b)) => {
            let p = seg(l, a, f);
            each(l, threshold, blocks, out, |q| {
                seg_seg2(l, &p, &seg(l, b, Block(q))).0
            });
        }
        (VolumeTrack::Capsule(a), VolumeTrack::Sphere(b)) => {
            let p = seg(l, a, f);
            each(l, threshold, blocks, out, |q| {
                point_seg2(l, point(l, b, Block(q)), &p)
            });
        }
        (VolumeTrack::Sphere(a), VolumeTrack::Capsule(b)) => {
            let c = point(l, a, f);
            each(l, threshold, blocks, out, |q| {
                point_seg2(l, c, &seg(l, b, Block(q)))
            });
        }
        (VolumeTrack::Sphere(a), VolumeTrack::Sphere(b)) => {
            let c = point(l, a, f);
            each(l, threshold, blocks, out, |q| {
                point_point2(l, c, point(l, b, Block(q)))
            });
        }
    }
    true
}

/// `out[q] = min(out[q], sqrt(d2(block q)) − threshold)` for every block.
#[inline(always)]
fn each<L: Lanes, F: Fn(usize) -> L::V>(
    l: L,
    threshold: L::V,
    blocks: std::ops::Range<usize>,
    out: &mut [[f64; LANES]],
    d2: F,
) {
    for (q, o) in blocks.zip(out.iter_mut()) {
        let c = l.sub(l.sqrt(d2(q)), threshold);
        *o = l.to_array(l.min(c, l.load(*o)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::Tracks;
    use crate::input::scenario::Scenario;
    use crate::input::scenario::builtin::default_scenario;
    use crate::kernel::simd::{Isa, dispatch_on};

    /// The default scenario with every motion a rest-to-rest cubic over `t` samples.
    fn retimed(t: usize) -> Result<Scenario, String> {
        let mut s = default_scenario().map_err(|e| e.to_string())?;
        s.samples = t;
        s.max_delay = 3 * t;
        for robot in &mut s.robots {
            robot.motion = robot.motion.rest_to_rest_over(t);
        }
        Ok(s)
    }

    /// The dense rows for `fixed` over `first..first + width`.
    #[allow(clippy::too_many_arguments)]
    fn rows(
        isa: Isa,
        tracks: &Tracks,
        fixed: &[usize],
        first: usize,
        width: usize,
        transposed: bool,
        fuse: bool,
    ) -> Result<Vec<f64>, String> {
        let data = &tracks;
        let rules = data.rules(0, 1);
        let (Some(lo), Some(hi)) = (data.geometry.soa.first(), data.geometry.soa.get(1)) else {
            return Err("two robots expected".into());
        };
        let mut out = vec![0.0; fixed.len() * width];
        let op = DenseRows {
            robots: Robots {
                rules: &rules,
                lo: &lo.volumes,
                hi: &hi.volumes,
                transposed,
            },
            fixed,
            first,
            width,
            fuse,
            out: &mut out,
        };
        if dispatch_on(isa, op) {
            Ok(out)
        } else {
            Err(format!("{isa:?} refused {first}+{width}"))
        }
    }

    /// Both passes, on every instruction set, in both orientations: equal to each other bit for
    /// bit, and to the reference within the band.
    #[test]
    fn fused_and_rule_by_rule_passes_agree_and_equal_the_reference() -> Result<(), String> {
        let tracks = Tracks::new(&default_scenario().map_err(|e| e.to_string())?);
        let data = &tracks;
        let band = data.rules(0, 1).band_mm;
        let n = data.geometry.soa.first().map_or(0, |s| s.samples);
        for isa in Isa::available() {
            for transposed in [false, true] {
                // Start off the block boundary and stop inside a block.
                let (first, width) = (3, n - 5);
                let fixed: Vec<usize> = (0..n).collect();
                let fused = rows(isa, &tracks, &fixed, first, width, transposed, true)?;
                let plain = rows(isa, &tracks, &fixed, first, width, transposed, false)?;
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                if bits(&fused) != bits(&plain) {
                    return Err(format!("{isa:?} transposed {transposed}: passes differ"));
                }
                for (k, &got) in fused.iter().enumerate() {
                    let (f, w) = (k / width, first + k % width);
                    let (i, j) = if transposed { (w, f) } else { (f, w) };
                    let want = data.cell_clearance(0, i, 1, j);
                    if (got - want).abs() > band {
                        return Err(format!(
                            "{isa:?} transposed {transposed} ({i}, {j}): {got} against {want}"
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// On a long motion (1,126 blocks: two tiles), every way of cutting a row (straight into
    /// the output or through scratch, across the tile boundary, ending inside a block) gives
    /// the full row's values bit for bit, on every instruction set and in both passes.
    #[test]
    fn any_run_of_columns_equals_the_full_row() -> Result<(), String> {
        let tracks = Tracks::new(&retimed(9_000)?);
        let n = 9_001;
        let fixed = [0, 17, 4_500, 9_000];
        let cases = [
            (0, 8_192),
            (0, 8_193),
            (5, 8_200),
            (8_190, 20),
            (8_000, 1_001),
            (3, 1),
        ];
        for isa in Isa::available() {
            for fuse in [true, false] {
                for transposed in [false, true] {
                    let full = rows(isa, &tracks, &fixed, 0, n, transposed, fuse)?;
                    for (first, width) in cases {
                        let part = rows(isa, &tracks, &fixed, first, width, transposed, fuse)?;
                        for (r, row) in part.chunks(width).enumerate() {
                            let want = full.get(r * n + first..r * n + first + width);
                            if want.map(|w| w.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
                                != Some(row.iter().map(|x| x.to_bits()).collect())
                            {
                                return Err(format!(
                                    "{isa:?} fuse {fuse} transposed {transposed}: \
                                     {first}+{width}, row {r} differs"
                                ));
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }
}
