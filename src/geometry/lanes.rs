//! Segment distances eight pairs at a time, for any instruction set ([`crate::simd::Lanes`]):
//! the arithmetic shared by the map's dense clearance kernel and the batch distance query.
//!
//! Segment–segment takes one division: the stationary point's `s* = (b·f − c·e)/(a·e − b²)`
//! (Ericson, *Real-Time Collision Detection*, 2005, §5.1.9, whose notation this follows),
//! clamped; then `t` is the best for that `s` and `s` the best for that `t`, clamped each time,
//! through the per-segment reciprocals `1/|d|²`. In exact arithmetic that is Ericson's closest
//! pair, parallel and zero-length segments included (`s* = 0` when `a·e − b²` is not clearly
//! positive). The squared distance is then taken from the gap vector itself, so it never
//! cancels: `(s, t)` are a real pair of points, so rounding can only misplace them along the
//! valley of the distance, which moves the distance to second order.
//!
//! Error: with `sin²θ > K` (the caller's parallel threshold) the distance is overestimated by
//! at most about `ε·|r|/sinθ` (`r` the offset between the segments' starts, ε = 2⁻⁵²): below
//! 1e-9 mm at PUMA scale for `K = 1e-6`, and at most ~3e-7 mm just above `K = 1e-12`. Below
//! `K`, `s* = 0` is used, which overestimates by at most `min(|d1|, |d2|)·θ`.

use crate::simd::Lanes;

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

/// Squared distance between eight pairs of segments (see the module doc); `k` is the parallel
/// threshold `K` on sin²θ, splat.
#[inline(always)]
pub(crate) fn seg_seg2<L: Lanes>(l: L, p: &SegL<L>, q: &SegL<L>, k: L::V) -> L::V {
    let line = seg_seg_line(l, p, q, k);
    seg_seg_from_line(l, p, q, &line)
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
    /// Lanes whose axes are more than the threshold from parallel (neither of zero length),
    /// where `s*` was used.
    pub well: L::M,
}

/// The stationary point's `s*` and the dot products the rest needs.
#[inline(always)]
pub(crate) fn seg_seg_line<L: Lanes>(l: L, p: &SegL<L>, q: &SegL<L>, k: L::V) -> Line<L> {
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
    let well = l.gt(denom, l.mul(ae, k));
    let s = l.select(well, s_line, l.splat(0.0));
    Line {
        r,
        b,
        c,
        f,
        s,
        well,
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
