//! Many segment–segment distances at once: eight pairs to a vector, on the best instruction
//! set this CPU has ([`crate::kernel::simd`]), with the exact scalar query for the pairs a vector
//! cannot promise.
//!
//! Each lane runs the segment–segment of [`crate::kernel::geometry::lanes`], the one every vector
//! kernel uses, with its one near-parallel rule. The batch promises more than the map's
//! kernels need (1e-9 mm), so it reads the lanes' second mask,
//! [`Line::accurate`](super::lanes::Line::accurate): `sin²θ > 1e-6`, where the error is below
//! 1e-9 mm for coordinates up to a few metres (see there). A lane falls back to
//! [`distance_segment_segment`] when that cannot be promised: axes closer to parallel (or of
//! zero length), coordinates outside `[2⁻¹⁰⁰, 2¹⁰⁰]` in magnitude (the scalar query rescales
//! them exactly), or a result that is not finite. For the shared
//! test set of `tests/segment_pairs_accuracy.rs` that is about one pair in eight, and the
//! answers stay within 1e-9 mm of brute force.

use super::Segment;
use super::distance_segment_segment;
use super::lanes::{SegL, dot3, seg_seg_from_line, seg_seg_line, sub3};
use crate::kernel::simd::{self, Isa, LANES, Lanes, Op};

/// Returns the shortest distance between the segments of each pair, in order.
///
/// The same values as [`distance_segment_segment`]`(a, b).distance` to within 1e-9 mm at
/// workcell scale (not bit for bit), several times faster per pair.
///
/// ```
/// use nalgebra::Point3;
/// use workcell::kernel::geometry::{Segment, distances_segment_segment};
///
/// let a = Segment::new(Point3::new(-10.0, 0.0, 0.0), Point3::new(10.0, 0.0, 0.0));
/// let b = Segment::new(Point3::new(0.0, -10.0, 7.0), Point3::new(0.0, 10.0, 7.0));
/// let d = distances_segment_segment(&[(a, b); 9]);
/// assert_eq!(d.len(), 9);
/// assert!(d.iter().all(|&x| (x - 7.0).abs() < 1e-12));
/// ```
#[must_use]
pub fn distances_segment_segment(pairs: &[(Segment, Segment)]) -> Vec<f64> {
    let mut out = Vec::new();
    distances_segment_segment_into(Isa::best(), pairs, &mut out);
    out
}

/// [`distances_segment_segment`] compiled for `isa` (the baseline when this CPU lacks it),
/// into `out` (resized to `pairs.len()`), so that a caller can reuse one buffer.
pub fn distances_segment_segment_into(isa: Isa, pairs: &[(Segment, Segment)], out: &mut Vec<f64>) {
    out.clear();
    out.resize(pairs.len(), 0.0);
    simd::dispatch_on(isa, Batch { pairs, out });
}

struct Batch<'a> {
    pairs: &'a [(Segment, Segment)],
    out: &'a mut [f64],
}

impl Op for Batch<'_> {
    type Output = ();

    #[inline(always)]
    fn run<L: Lanes>(self, l: L) {
        let (groups, tail) = self.pairs.as_chunks::<LANES>();
        let (outs, tail_out) = self.out.as_chunks_mut::<LANES>();
        let (low, high) = (
            l.splat(f64::from_bits(0x39B0_0000_0000_0000)),
            l.splat(f64::from_bits(0x4630_0000_0000_0000)),
        );
        for (group, out) in groups.iter().zip(outs.iter_mut()) {
            let p = segments(l, group, First);
            let q = segments(l, group, Second);
            // The largest coordinate of each lane, for the range check.
            let big = l.max(
                l.max(largest(l, p.start), largest(l, end(l, &p))),
                l.max(largest(l, q.start), largest(l, end(l, &q))),
            );
            let line = seg_seg_line(l, &p, &q);
            let d2 = seg_seg_from_line(l, &p, &q, &line);
            let in_range = l.or(
                l.and(l.le(low, big), l.le(big, high)),
                l.le(big, l.splat(0.0)),
            );
            let sure = l.and(
                l.and(in_range, line.accurate),
                l.lt(d2, l.splat(f64::INFINITY)),
            );
            *out = l.to_array(l.sqrt(d2));
            let unsure = !l.bits(sure) & ((1 << LANES) - 1);
            if unsure != 0 {
                for (lane, (o, (a, b))) in out.iter_mut().zip(group).enumerate() {
                    if unsure & (1 << lane) != 0 {
                        *o = distance_segment_segment(a, b).distance;
                    }
                }
            }
        }
        for (o, (a, b)) in tail_out.iter_mut().zip(tail) {
            *o = distance_segment_segment(a, b).distance;
        }
    }
}

/// Which segment of a pair.
#[derive(Clone, Copy)]
struct First;
#[derive(Clone, Copy)]
struct Second;

trait Side: Copy {
    fn of(self, pair: &(Segment, Segment)) -> &Segment;
}

impl Side for First {
    #[inline(always)]
    fn of(self, pair: &(Segment, Segment)) -> &Segment {
        &pair.0
    }
}

impl Side for Second {
    #[inline(always)]
    fn of(self, pair: &(Segment, Segment)) -> &Segment {
        &pair.1
    }
}

/// One coordinate of eight points, lane by lane. (Written out: a closure over the lanes may
/// stay out of line, and code out of line is compiled for the baseline only.)
#[inline(always)]
fn lanes_of<L: Lanes>(l: L, v: [f64; LANES]) -> L::V {
    l.load(v)
}

/// The eight segments of one side of a group, with their squared lengths and reciprocals.
#[inline(always)]
fn segments<L: Lanes, S: Side>(l: L, g: &[(Segment, Segment); LANES], side: S) -> SegL<L> {
    let [g0, g1, g2, g3, g4, g5, g6, g7] = g;
    let segs = [
        side.of(g0),
        side.of(g1),
        side.of(g2),
        side.of(g3),
        side.of(g4),
        side.of(g5),
        side.of(g6),
        side.of(g7),
    ];
    let [s0, s1, s2, s3, s4, s5, s6, s7] = segs;
    let coord = |k: usize, end: bool| -> [f64; LANES] {
        let at = |s: &Segment| if end { s.end[k] } else { s.start[k] };
        [
            at(s0),
            at(s1),
            at(s2),
            at(s3),
            at(s4),
            at(s5),
            at(s6),
            at(s7),
        ]
    };
    let start = [
        lanes_of(l, coord(0, false)),
        lanes_of(l, coord(1, false)),
        lanes_of(l, coord(2, false)),
    ];
    let stop = [
        lanes_of(l, coord(0, true)),
        lanes_of(l, coord(1, true)),
        lanes_of(l, coord(2, true)),
    ];
    let dir = sub3(l, stop, start);
    let len2 = dot3(l, dir, dir);
    // 1/|d|², 0 for a zero-length segment (such lanes take the scalar query anyway).
    let positive = l.gt(len2, l.splat(0.0));
    let inv_len2 = l.select(positive, l.div(l.splat(1.0), len2), l.splat(0.0));
    SegL {
        start,
        dir,
        len2,
        inv_len2,
    }
}

/// The segments' end points.
#[inline(always)]
fn end<L: Lanes>(l: L, s: &SegL<L>) -> [L::V; 3] {
    [
        l.add(s.start[0], s.dir[0]),
        l.add(s.start[1], s.dir[1]),
        l.add(s.start[2], s.dir[2]),
    ]
}

/// The largest absolute coordinate of three lanes of coordinates.
#[inline(always)]
fn largest<L: Lanes>(l: L, v: [L::V; 3]) -> L::V {
    l.max(l.max(l.abs(v[0]), l.abs(v[1])), l.abs(v[2]))
}
