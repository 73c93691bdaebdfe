//! Accuracy of `distance_segment_segment` on the shared segment-pair set
//! (`tests/common/segment_pairs.rs`, the same pairs `benches/main.rs` times), against a
//! brute-force reference, with parry3d-f64's segment–segment and capsule–capsule distances
//! measured on the same pairs for comparison (printed, not asserted).
//!
//! The reference does not share any code or method with the kernel under test:
//!
//! - `f(s) = dist(a(s), b)` is the distance from a point moving linearly along `a` to the convex
//!   set `b`, so it is convex in `s`; a golden-section search on `[0, 1]` run to the end of f64
//!   resolution finds its minimum. Where rounding makes two probes indistinguishable, convexity
//!   bounds what a wrong choice can lose to about two rounding units of `f`.
//! - The same search is run the other way round (`g(t) = dist(b(t), a)`), and the endpoints
//!   `f(0), f(1), g(0), g(1)` are added; the reference is the smallest of all. Every candidate is
//!   the distance between an actual point of `a` and an actual point of `b`, so the reference
//!   cannot undershoot the truth by more than rounding.
//! - A zero-length segment is a point, and the reference is then the closed-form point–segment
//!   (or point–point) distance directly.
//! - Self-checks: the two search directions agree, and a 257-point grid over each parameter
//!   never beats the reference.
//!
//! At ±1500 mm every one of these steps is exact to about 1e-12 mm, three orders below the
//! 1e-9 mm that the kernel is held to.
//!
//! Run with `cargo test --test segment_pairs_accuracy -- --nocapture` to see the report.

#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "common/segment_pairs.rs"]
mod segment_pairs;

use nalgebra::Point3;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::{Capsule as ParryCapsule, Segment as ParrySegment};
use workcell::kernel::geometry::{
    Segment, distance_segment_segment, distances_segment_segment, distances_segment_segment_into,
};
use workcell::kernel::simd::Isa;

use segment_pairs::{PAIRS, Pair, segment_pairs};

/// What the kernel under test must match the reference to, mm.
const TOLERANCE_MM: f64 = 1e-9;

/// The capsule radius used for the parry capsule comparison (the PUMA560 forearm's), mm.
const RADIUS_MM: f64 = 134.87;

type V = [f64; 3];

fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: V) -> f64 {
    dot(a, a).sqrt()
}

/// `p * (1 - s) + q * s`, exact at both ends.
fn lerp(p: V, q: V, s: f64) -> V {
    [0, 1, 2].map(|k| p[k] * (1.0 - s) + q[k] * s)
}

/// Closed-form distance from point `p` to segment `[a, b]`.
fn point_segment(p: V, a: V, b: V) -> f64 {
    let d = sub(b, a);
    let len2 = dot(d, d);
    let t = if len2 > 0.0 {
        (dot(sub(p, a), d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(sub(p, lerp(a, b, t)))
}

/// The minimum over `s` in `[0, 1]` of `dist(lerp(a0, a1, s), [b0, b1])`, by golden section.
fn golden_min(a0: V, a1: V, b0: V, b1: V) -> f64 {
    let f = |s: f64| point_segment(lerp(a0, a1, s), b0, b1);
    let inv_phi = (5.0_f64.sqrt() - 1.0) / 2.0;
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let mut x1 = hi - inv_phi * (hi - lo);
    let mut x2 = lo + inv_phi * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    let mut best = f(0.0).min(f(1.0)).min(f1).min(f2);
    // 0.618^90 < 1e-18: far past the resolution of s in [0, 1].
    for _ in 0..90 {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - inv_phi * (hi - lo);
            f1 = f(x1);
            best = best.min(f1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + inv_phi * (hi - lo);
            f2 = f(x2);
            best = best.min(f2);
        }
    }
    best
}

/// The smallest of a 257-point grid over `s`: a check that the golden search missed nothing.
fn grid_min(a0: V, a1: V, b0: V, b1: V) -> f64 {
    (0..=256)
        .map(|i| point_segment(lerp(a0, a1, f64::from(i) / 256.0), b0, b1))
        .fold(f64::INFINITY, f64::min)
}

/// The brute-force reference distance, and the disagreement between its two search directions.
fn reference(pair: &Pair) -> (f64, f64) {
    let [a0, a1, b0, b1] = *pair;
    let a_point = a0 == a1;
    let b_point = b0 == b1;
    match (a_point, b_point) {
        (true, true) => (norm(sub(b0, a0)), 0.0),
        (true, false) => (point_segment(a0, b0, b1), 0.0),
        (false, true) => (point_segment(b0, a0, a1), 0.0),
        (false, false) => {
            let along_a = golden_min(a0, a1, b0, b1);
            let along_b = golden_min(b0, b1, a0, a1);
            (along_a.min(along_b), (along_a - along_b).abs())
        }
    }
}

/// The class of a pair, measured from its geometry rather than taken from the generator.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Class {
    ZeroLength,
    NearlyParallel,
    General,
}

/// Angle between the two lines (0 for parallel and anti-parallel alike), rad.
fn line_angle(pair: &Pair) -> f64 {
    let da = sub(pair[1], pair[0]);
    let db = sub(pair[3], pair[2]);
    norm(cross(da, db)).atan2(dot(da, db).abs())
}

fn class(pair: &Pair) -> Class {
    if pair[0] == pair[1] || pair[2] == pair[3] {
        Class::ZeroLength
    } else if line_angle(pair) < 1e-6 {
        Class::NearlyParallel
    } else {
        Class::General
    }
}

fn ours(pair: &Pair) -> f64 {
    let [a0, a1, b0, b1] = pair.map(Point3::from);
    distance_segment_segment(&Segment::new(a0, a1), &Segment::new(b0, b1)).distance
}

fn parry_segments(pair: &Pair) -> f64 {
    let [a0, a1, b0, b1] = pair.map(Vector::from);
    parry3d_f64::query::details::distance_segment_segment(
        &Pose::IDENTITY,
        &ParrySegment::new(a0, a1),
        &ParrySegment::new(b0, b1),
    )
}

/// Parry's capsule–capsule surface distance, plus both radii: the axis distance where apart.
fn parry_capsules(pair: &Pair) -> Option<f64> {
    let [a0, a1, b0, b1] = pair.map(Vector::from);
    let a = ParryCapsule::new(a0, a1, RADIUS_MM);
    let b = ParryCapsule::new(b0, b1, RADIUS_MM);
    parry3d_f64::query::distance(&Pose::IDENTITY, &a, &Pose::IDENTITY, &b)
        .ok()
        .map(|d| d.distance + 2.0 * RADIUS_MM)
}

/// Largest error seen, with the pair where it was seen.
#[derive(Clone, Copy, Default)]
struct Worst {
    error: f64,
    pair: usize,
}

impl Worst {
    fn see(&mut self, error: f64, pair: usize) {
        // A NaN error counts as the worst of all.
        if error.is_nan() || error > self.error {
            self.error = error;
            self.pair = pair;
        }
    }
}

#[test]
fn generator_matches_its_description() {
    let pairs = segment_pairs();
    assert_eq!(pairs.len(), PAIRS);
    assert_eq!(pairs, segment_pairs(), "the set must be deterministic");
    let mut counts = [0_usize; 3];
    let (mut exactly_parallel, mut exactly_anti_parallel) = (0, 0);
    for (i, pair) in pairs.iter().enumerate() {
        for p in pair {
            assert!(
                p.iter().all(|c| c.abs() <= 1500.0),
                "pair {i}: {p:?} outside ±1500 mm"
            );
        }
        for (s, e) in [(pair[0], pair[1]), (pair[2], pair[3])] {
            assert!(
                norm(sub(e, s)) < 700.0,
                "pair {i}: a segment of 700 mm or more"
            );
        }
        let c = class(pair);
        counts[c as usize] += 1;
        if c == Class::NearlyParallel {
            let da = sub(pair[1], pair[0]);
            let db = sub(pair[3], pair[2]);
            if cross(da, db) == [0.0; 3] {
                if dot(da, db) > 0.0 {
                    exactly_parallel += 1;
                } else {
                    exactly_anti_parallel += 1;
                }
            }
        }
    }
    let [zero, parallel, _] = counts;
    println!(
        "segment pairs: {PAIRS}, zero-length {zero}, nearly parallel {parallel} \
         (exactly parallel {exactly_parallel}, exactly anti-parallel {exactly_anti_parallel})"
    );
    assert!((70..=95).contains(&zero), "zero-length pairs: {zero}");
    assert!(
        (380..=440).contains(&parallel),
        "nearly parallel pairs: {parallel}"
    );
    assert!(
        exactly_parallel >= 50,
        "exactly parallel: {exactly_parallel}"
    );
    assert!(
        exactly_anti_parallel >= 20,
        "exactly anti-parallel: {exactly_anti_parallel}"
    );
}

#[test]
fn generator_is_pinned() {
    // FNV-1a over every coordinate's bits. The benchmark results are only comparable from run
    // to run while this holds: change it only together with a fresh baseline.
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    for c in segment_pairs().iter().flatten().flatten() {
        for byte in c.to_bits().to_le_bytes() {
            hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    assert_eq!(hash, 0x629c_a424_e2f4_85aa, "fingerprint {hash:#018x}");
}

#[test]
fn distance_segment_segment_matches_brute_force_reference() {
    let pairs = segment_pairs();
    let mut ours_worst = [Worst::default(); 3];
    let mut parry_worst = [Worst::default(); 3];
    let mut capsule_worst = [Worst::default(); 3];
    let mut capsule_compared = 0;
    let mut reference_spread = Worst::default();
    let mut grid_gain = Worst::default();
    for (i, pair) in pairs.iter().enumerate() {
        let (truth, spread) = reference(pair);
        reference_spread.see(spread, i);
        let [a0, a1, b0, b1] = *pair;
        if a0 != a1 && b0 != b1 {
            let grid = grid_min(a0, a1, b0, b1).min(grid_min(b0, b1, a0, a1));
            grid_gain.see(truth - grid, i);
        }
        let c = class(pair) as usize;
        ours_worst[c].see((ours(pair) - truth).abs(), i);
        parry_worst[c].see((parry_segments(pair) - truth).abs(), i);
        // Where the capsules overlap parry reports 0 and the axis distance is lost.
        if truth > 2.0 * RADIUS_MM + 1.0 {
            capsule_compared += 1;
            let d = parry_capsules(pair).unwrap_or(f64::NAN);
            capsule_worst[c].see((d - truth).abs(), i);
        }
    }

    let overall = |w: &[Worst; 3]| {
        w.iter().copied().fold(Worst::default(), |mut acc, x| {
            acc.see(x.error, x.pair);
            acc
        })
    };
    let row = |name: &str, w: &[Worst; 3]| {
        let all = overall(w);
        println!(
            "{name:<34} max |error| {:.3e} mm (pair {}); zero-length {:.3e}, \
             nearly parallel {:.3e}, general {:.3e}",
            all.error, all.pair, w[0].error, w[1].error, w[2].error
        );
    };
    println!("segment–segment distance on {PAIRS} shared pairs, against brute force:");
    row("workcell distance_segment_segment", &ours_worst);
    row("parry3d-f64 distance_segment_segment", &parry_worst);
    println!("capsule–capsule (r = {RADIUS_MM} mm, {capsule_compared} separated pairs):");
    row("parry3d-f64 query::distance + 2r", &capsule_worst);
    println!(
        "reference self-checks: directions agree to {:.3e} mm, grid gains {:.3e} mm",
        reference_spread.error, grid_gain.error
    );

    assert!(
        reference_spread.error < 1e-11,
        "the two reference searches disagree by {:.3e} mm on pair {}: {:?}",
        reference_spread.error,
        reference_spread.pair,
        pairs[reference_spread.pair]
    );
    assert!(
        grid_gain.error < 1e-11,
        "a grid point beats the reference by {:.3e} mm on pair {}: {:?}",
        grid_gain.error,
        grid_gain.pair,
        pairs[grid_gain.pair]
    );
    let all = overall(&ours_worst);
    assert!(
        all.error <= TOLERANCE_MM,
        "distance_segment_segment is off by {:.3e} mm on pair {}: {:?}",
        all.error,
        all.pair,
        pairs[all.pair]
    );
}

#[test]
fn batch_distances_match_brute_force_reference_on_every_instruction_set() {
    let pairs = segment_pairs();
    let segments: Vec<(Segment, Segment)> = pairs
        .iter()
        .map(|pair| {
            let [a0, a1, b0, b1] = pair.map(Point3::from);
            (Segment::new(a0, a1), Segment::new(b0, b1))
        })
        .collect();
    let truth: Vec<f64> = pairs.iter().map(|p| reference(p).0).collect();
    // Every tail length, so that the scalar tail after the last full vector is covered too.
    for isa in Isa::available() {
        let mut out = Vec::new();
        for len in [PAIRS, PAIRS - 1, PAIRS - 7, 9, 8, 1, 0] {
            distances_segment_segment_into(isa, &segments[..len], &mut out);
            assert_eq!(out.len(), len);
            let mut worst = [Worst::default(); 3];
            for (i, (&d, pair)) in out.iter().zip(&pairs).enumerate() {
                worst[class(pair) as usize].see((d - truth[i]).abs(), i);
            }
            for (c, w) in worst.iter().enumerate() {
                assert!(
                    w.error <= TOLERANCE_MM,
                    "{isa:?}, {len} pairs, class {c}: off by {:.3e} mm on pair {}: {:?}",
                    w.error,
                    w.pair,
                    pairs[w.pair]
                );
            }
            if len == PAIRS {
                println!(
                    "batch ({}) max |error|: zero-length {:.3e}, nearly parallel {:.3e}, \
                     general {:.3e} mm",
                    isa.name(),
                    worst[0].error,
                    worst[1].error,
                    worst[2].error
                );
            }
        }
    }
    // The default entry point is the same computation on the best instruction set.
    assert_eq!(distances_segment_segment(&segments), {
        let mut out = Vec::new();
        distances_segment_segment_into(Isa::best(), &segments, &mut out);
        out
    });
}

#[test]
fn batch_distances_fall_back_for_huge_tiny_and_degenerate_coordinates() {
    // Coordinates outside what a vector lane can promise, mixed with ordinary ones in one
    // vector: each must equal the scalar query exactly (the lanes fall back to it).
    let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
    let odd = [
        (
            Segment::new(p(1e200, 0.0, 0.0), p(-1e200, 0.0, 0.0)),
            Segment::new(p(0.0, 1e200, 5.0), p(0.0, -1e200, 5.0)),
        ),
        (
            Segment::new(p(1e-200, 0.0, 0.0), p(-1e-200, 0.0, 0.0)),
            Segment::new(p(0.0, 1e-200, 3e-200), p(0.0, -1e-200, 3e-200)),
        ),
        (
            Segment::new(p(0.0, 0.0, 0.0), p(0.0, 0.0, 0.0)),
            Segment::new(p(1.0, 2.0, 2.0), p(1.0, 2.0, 2.0)),
        ),
        (
            Segment::new(p(0.0, 0.0, 0.0), p(100.0, 0.0, 0.0)),
            Segment::new(p(0.0, 50.0, 0.0), p(100.0, 50.0, 0.0)),
        ),
        (
            Segment::new(p(f64::MAX, 0.0, 0.0), p(f64::MAX, 1.0, 0.0)),
            Segment::new(p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0)),
        ),
    ];
    let ordinary = (
        Segment::new(p(-10.0, 0.0, 0.0), p(10.0, 0.0, 0.0)),
        Segment::new(p(0.0, -10.0, 7.0), p(0.0, 10.0, 7.0)),
    );
    let mut pairs: Vec<(Segment, Segment)> = odd.to_vec();
    pairs.extend([ordinary; 11]);
    for isa in Isa::available() {
        let mut out = Vec::new();
        distances_segment_segment_into(isa, &pairs, &mut out);
        for (i, ((a, b), d)) in pairs.iter().zip(&out).enumerate() {
            let want = distance_segment_segment(a, b).distance;
            if i < odd.len() {
                assert_eq!(
                    d.to_bits(),
                    want.to_bits(),
                    "{isa:?} pair {i}: {d} against {want}"
                );
            } else {
                assert!(
                    (d - want).abs() < 1e-12,
                    "{isa:?} pair {i}: {d} against {want}"
                );
            }
            assert!(!d.is_nan(), "{isa:?} pair {i} is NaN");
        }
    }
}

#[test]
fn batch_distances_hold_their_tolerance_on_both_sides_of_each_parallel_threshold() {
    // The lanes use the stationary point above sin²θ = 1e-12 and promise 1e-9 mm above
    // sin²θ = 1e-6 (their accuracy mask); below that the pair takes the scalar query. Pairs at
    // angles 1 % and 0.1 % either side of both thresholds (θ = 1e-3 and 1e-6 rad), converging
    // so that the closest points are at the far end, crossing, or skew, each within
    // 1e-9 mm of brute force on every instruction set.
    let mut pairs: Vec<Pair> = Vec::new();
    for base in [1e-3_f64, 1e-6] {
        for f in [0.99, 0.999, 1.0, 1.001, 1.01] {
            let a = base * f;
            let (s, c) = (a.sin(), a.cos());
            for (gap, z) in [(7.0, 0.0), (0.3, 0.0), (5.0, 2.0), (-40.0, 0.0)] {
                pairs.push([
                    [-300.0, 0.0, 0.0],
                    [-300.0 + 600.0 * c, 600.0 * s, 600.0 * s * z],
                    [-250.0, gap + 600.0 * s, z],
                    [310.0, gap + 600.0 * s, z],
                ]);
            }
        }
    }
    let segments: Vec<(Segment, Segment)> = pairs
        .iter()
        .map(|pair| {
            let [a0, a1, b0, b1] = pair.map(Point3::from);
            (Segment::new(a0, a1), Segment::new(b0, b1))
        })
        .collect();
    for isa in Isa::available() {
        let mut out = Vec::new();
        distances_segment_segment_into(isa, &segments, &mut out);
        for (i, (d, pair)) in out.iter().zip(&pairs).enumerate() {
            let (truth, _) = reference(pair);
            assert!(
                (d - truth).abs() <= TOLERANCE_MM,
                "{isa:?} pair {i}: {d} against {truth} ({:e} rad)",
                line_angle(pair)
            );
        }
    }
}
