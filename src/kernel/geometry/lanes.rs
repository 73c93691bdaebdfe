//! Segment distances eight pairs at a time, for any instruction set ([`crate::kernel::simd::Lanes`]):
//! the one segment–segment every vector kernel uses (the map's decisions and bounds, the path
//! scans, the clearance grids, the batch distance query).
//!
//! # The algorithm
//!
//! Segment–segment takes one division: the stationary point's `s* = (b·f − c·e)/(a·e − b²)`
//! (Ericson, *Real-Time Collision Detection*, 2005, §5.1.9, whose notation this follows),
//! clamped to `[0, 1]`; then `t` is the best for that `s` and `s` the best for that `t`, clamped
//! each time, through the per-segment reciprocals `1/|d|²`. In exact arithmetic that is
//! Ericson's closest pair, parallel and zero-length segments included. The squared distance is
//! then taken from the gap vector itself, so it never cancels: `(s, t)` are a real pair of
//! points, so rounding can only misplace them along the valley of the distance.
//!
//! # The near-parallel rule
//!
//! One rule, for every consumer: where `sin²θ = (a·e − b²)/(a·e) ≤ K = 1e-12` (θ the angle
//! between the axes; `a·e − b²` is computed as it stands, with one fused multiply-add where the
//! instruction set has one), or an axis has zero length, `s* = 0` is used instead of the
//! stationary point. [`Line::well`] marks the lanes where the stationary point was used.
//!
//! # Error
//!
//! - *Well-conditioned lanes* (`sin²θ > K`): rounding misplaces `s*` by about
//!   `ε·|r|/(|d1|·sin²θ)` (`r` the offset between the starts, ε = 2⁻⁵²), and the distance
//!   grows along the valley by at most the valley's slope `|d1|·sinθ` times that, so the
//!   distance is overestimated by at most about `ε·|r|/sinθ`, and never underestimated beyond
//!   the rounding of the gap itself (a few ε times the coordinates). Near `K` the computed
//!   `a·e − b²` also carries the rounding of `a·e` and `b²`, about `5ε·a·e`, a relative error
//!   up to `5ε/K ≈ 1.1e-3`; that moves `s*` along the valley by at most 1.1e-3 of the segment,
//!   costing `|d1|·sinθ·1.1e-3 ≤ 1.1e-9·|d1|`. So: rounding-level at ordinary angles, below
//!   1e-9 mm at PUMA scale for `sin²θ > 1e-6`, and at worst about `2.2e-10·|r| + 1.1e-9·|d1|`
//!   just above `K` (~1.5e-6 mm at PUMA scale, over a thousand times inside the decisions'
//!   band). The instruction sets differ only in rounding (fused or separate multiply-adds),
//!   within these bounds.
//! - *Near-parallel lanes* (`sin²θ ≤ K`, so `θ ≤ 1.0006e-6` with the rounding above), and
//!   zero-length axes: with `s = 0` the two projections give a real pair of points; sliding
//!   the true closest pair along the nearly common direction to the end of the shorter segment
//!   shows that the distance is overestimated by at most `min(|d1|, |d2|)·θ` (0 for exactly
//!   parallel or zero-length axes), plus rounding. It is never underestimated beyond rounding.
//!
//! What the consumers do with it:
//!
//! - The map's decisions ([`crate::collision::rules`]) compare against thresholds widened by a
//!   band of `1e-6·(1 + scene scale)` mm, above the well-conditioned error by more than 300
//!   times at any scale (`|r|` and `|d1|` are at most twice the scale; over a thousand times
//!   at PUMA scale), and give the near-parallel lanes [`PARALLEL_SLACK`]` · (|d1| + |d2|)`
//!   more on the "certainly free" side, which covers `min(|d1|, |d2|)·θ` about twice over. Lanes
//!   that fall in the band go to the scalar reference.
//! - The clearance grids take the distance as it is: within `band_mm` of the reference where
//!   the stationary point was used, within `min(|d1|, |d2|)·θ` (below 1e-3 mm for axes under
//!   1 m) elsewhere.
//! - The batch distance query promises 1e-9 mm, so it also asks for [`Line::accurate`]
//!   (`sin²θ > 1e-6`, both axes of positive length) and sends every other lane to the exact
//!   scalar query.

use crate::kernel::simd::Lanes;

/// `K`: at or below this `sin²θ` the stationary point is not used and `s* = 0` (see the module
/// doc).
pub(crate) const PARALLEL_SIN2: f64 = 1e-12;

/// Slack per mm of axis length (`|d1| + |d2|`) that a decision allows lanes where `s* = 0` was
/// used: covers the overestimate `min(|d1|, |d2|)·θ` with `θ ≤ 1.0006e-6`, about twice over.
pub(crate) const PARALLEL_SLACK: f64 = 2e-6;

/// Above this `sin²θ` the well-conditioned error is below 1e-9 mm for coordinates up to a few
/// metres: what [`Line::accurate`] marks.
pub(crate) const ACCURATE_SIN2: f64 = 1e-6;

/// Eight segments, one per lane.
pub(crate) struct SegL<L: Lanes> {
    /// Start, x y z.
    pub start: [L::V; 3],
    /// `end − start`.
    pub dir: [L::V; 3],
    /// `|dir|²`.
    pub len2: L::V,
    /// `1/|dir|²`, 0 for a zero-length segment.
    pub inv_len2: L::V,
}

/// `a − b` lane by lane.
#[inline(always)]
pub(crate) fn sub3<L: Lanes>(l: L, a: [L::V; 3], b: [L::V; 3]) -> [L::V; 3] {
    [l.sub(a[0], b[0]), l.sub(a[1], b[1]), l.sub(a[2], b[2])]
}

/// `a·b` lane by lane.
#[inline(always)]
pub(crate) fn dot3<L: Lanes>(l: L, a: [L::V; 3], b: [L::V; 3]) -> L::V {
    l.mul_add(a[2], b[2], l.mul_add(a[1], b[1], l.mul(a[0], b[0])))
}

/// Squared distance between eight pairs of segments, and [`Line::well`] (see the module doc).
#[inline(always)]
pub(crate) fn seg_seg2<L: Lanes>(l: L, p: &SegL<L>, q: &SegL<L>) -> (L::V, L::M) {
    let line = seg_seg_line(l, p, q);
    (seg_seg_from_line(l, p, q, &line), line.well)
}

/// The first half of [`seg_seg2`], up to and including its one division.
pub(crate) struct Line<L: Lanes> {
    /// `p.start − q.start`.
    r: [L::V; 3],
    /// `d1·d2`.
    b: L::V,
    /// `d1·r`.
    c: L::V,
    /// `d2·r`.
    f: L::V,
    /// The clamped stationary `s*`, or 0.
    s: L::V,
    /// Lanes where the stationary point was used: `sin²θ > K` (so neither axis has zero
    /// length). Elsewhere the distance may be over by `min(|d1|, |d2|)·θ`.
    pub well: L::M,
    /// Lanes with `sin²θ > 1e-6` ([`ACCURATE_SIN2`]), where the distance is within 1e-9 mm at
    /// workcell scale; only the batch query asks.
    pub accurate: L::M,
}

/// The stationary point's `s*` and the dot products the rest needs.
#[inline(always)]
pub(crate) fn seg_seg_line<L: Lanes>(l: L, p: &SegL<L>, q: &SegL<L>) -> Line<L> {
    // Ericson's notation: segment 1 is p(s) = p.start + s·d1, segment 2 is q(t) = q.start + t·d2.
    let r = sub3(l, p.start, q.start);
    let (d1, d2) = (p.dir, q.dir);
    let e = q.len2;
    let b = dot3(l, d1, d2);
    let c = dot3(l, d1, r);
    let f = dot3(l, d2, r);
    // The exact denominator a·e − b² = a·e·sin²θ, and the test sin²θ > K apart from it.
    let ae = l.mul(p.len2, e);
    let denom = l.neg_mul_add(b, b, ae);
    // s* = (b·f − c·e)/denom, clamped; 0 where the axes are (nearly) parallel or a point.
    let s_line = l.clamp_unit(l.div(l.mul_sub(b, f, l.mul(c, e)), denom));
    let well = l.gt(denom, l.mul(ae, l.splat(PARALLEL_SIN2)));
    let accurate = l.gt(denom, l.mul(ae, l.splat(ACCURATE_SIN2)));
    let s = l.select(well, s_line, l.splat(0.0));
    Line {
        r,
        b,
        c,
        f,
        s,
        well,
        accurate,
    }
}

/// The second half of [`seg_seg2`]: the best `t` for `s*`, the best `s` for that `t`, and the
/// squared length of the gap between them.
#[inline(always)]
pub(crate) fn seg_seg_from_line<L: Lanes>(l: L, p: &SegL<L>, q: &SegL<L>, line: &Line<L>) -> L::V {
    let Line { r, b, c, f, s, .. } = *line;
    let (d1, d2) = (p.dir, q.dir);
    let t = l.clamp_unit(l.mul(l.mul_add(b, s, f), q.inv_len2));
    let s = l.clamp_unit(l.mul(l.mul_sub(b, t, c), p.inv_len2));
    // gap = p(s) − q(t) = r + s·d1 − t·d2.
    let g = [
        l.neg_mul_add(t, d2[0], l.mul_add(s, d1[0], r[0])),
        l.neg_mul_add(t, d2[1], l.mul_add(s, d1[1], r[1])),
        l.neg_mul_add(t, d2[2], l.mul_add(s, d1[2], r[2])),
    ];
    dot3(l, g, g)
}

/// Squared distance from eight points to eight segments.
#[inline(always)]
pub(crate) fn point_seg2<L: Lanes>(l: L, p: [L::V; 3], s: &SegL<L>) -> L::V {
    let w = sub3(l, p, s.start);
    let t = l.clamp_unit(l.mul(dot3(l, w, s.dir), s.inv_len2));
    let g = [
        l.neg_mul_add(t, s.dir[0], w[0]),
        l.neg_mul_add(t, s.dir[1], w[1]),
        l.neg_mul_add(t, s.dir[2], w[2]),
    ];
    dot3(l, g, g)
}

/// Squared distance between eight pairs of points.
#[inline(always)]
pub(crate) fn point_point2<L: Lanes>(l: L, p: [L::V; 3], q: [L::V; 3]) -> L::V {
    let g = sub3(l, q, p);
    dot3(l, g, g)
}
