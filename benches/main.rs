//! Benchmarks of workcell's hot path: `cargo bench --bench main` (about 4 minutes in all).
//!
//! Groups, each on fixed inputs, with `BenchmarkId`s by size:
//!
//! - `fk`: `RobotModel::frames_deg` and `world_volumes` of the built-in PUMA560 at one pose.
//! - `distance`: every distance kernel over the 4,096 shared segment pairs of
//!   `tests/common/segment_pairs.rs` per iteration (throughput in pairs): segment–segment,
//!   its squared form, point–segment (`a.start` against `b`), and `axis_distance` for
//!   capsule–capsule, capsule–sphere (`a` against a sphere at `b.start`) and sphere–sphere.
//! - `parry`: parry3d-f64 0.31 on the same pairs in the same run:
//!   `query::details::distance_segment_segment`, and `query::distance` of two `Capsule`s
//!   (r = 134.87 mm, the PUMA560 forearm's) at identity poses, which goes through parry's
//!   dispatcher to GJK. `tests/segment_pairs_accuracy.rs` measures the accuracy of both.
//! - `delay_check`: one `DelayProblem::is_free(d)`, at T = 50 (`configs/paper/sim1.toml` as
//!   written) and at T = 1,000 and 5,000 (sim1 with each motion replaced by a rest-to-rest
//!   `Motion::Cubic` over T samples between the same start and end poses; sim1's polynomials
//!   are exactly such cubics at T = 50). `free` is the minimal free delay (found by the blind
//!   search during setup), which scans the whole horizon; `colliding` is d = 0, which stops
//!   at the first colliding sample.
//! - `exact`: `exact_search` over every delay 0..=3T, tracks precomputed, at T = 50, 1,000 and
//!   2,000. T = 2,000 stands in for the intended T = 5,000: the current naive search costs
//!   about T² (1.4 s per iteration at T = 1,000, 4.7 s at T = 2,000 in the run below, 2.0 s and
//!   8.2 s in a first probe on a busier machine), which puts T = 5,000 at 30 to 50 s per
//!   iteration. `sample_size(10)`, flat sampling and a short measurement time keep these runs
//!   bounded; criterion then warns that it cannot finish 10 samples in that time and
//!   takes one iteration per sample.
//! - `plan`: `Plan::new` on sim1 (T = 50): tracks, blind, heuristic and exact searches and the
//!   exact search for the other robot.
//! - `sweep`: `sweep::sweep` of sim1 over the 13 base distances 1000..=2200 mm, step 100.
//!
//! Results (median of criterion's estimate; `cargo bench --bench main`):
//!
//! Machine: AMD EPYC (family 25, model 17, Zen 4), 2 cores under KVM, 24 GiB; rustc 1.95.0;
//! parry3d-f64 0.31.1. Date: 2026-12-12. The run shared the machine with other builds (load
//! average 1.6 to 4), so expect ±10 % noise. `per item` divides by the 4,096 pairs.
//!
//! | benchmark                              | median    | per item |
//! |----------------------------------------|-----------|----------|
//! | fk/frames_deg/puma560                  | 352.5 ns  |          |
//! | fk/world_volumes/puma560               | 510.0 ns  |          |
//! | distance/segment_segment/4096          | 523.3 µs  | 127.8 ns |
//! | distance/squared_segment_segment/4096  | 470.6 µs  | 114.9 ns |
//! | distance/point_segment/4096            | 131.9 µs  |  32.2 ns |
//! | distance/axis_capsule_capsule/4096     | 419.2 µs  | 102.4 ns |
//! | distance/axis_capsule_sphere/4096      |  85.6 µs  |  20.9 ns |
//! | distance/axis_sphere_sphere/4096       |  35.5 µs  |   8.7 ns |
//! | parry/segment_segment/4096             | 282.4 µs  |  68.9 ns |
//! | parry/capsule_capsule/4096             | 4.779 ms  |  1.17 µs |
//! | delay_check/free/50 (d = 2)            | 8.92 µs   |          |
//! | delay_check/colliding/50 (d = 0)       | 6.12 µs   |          |
//! | delay_check/free/1000 (d = 40)         | 181.8 µs  |          |
//! | delay_check/colliding/1000             | 115.6 µs  |          |
//! | delay_check/free/5000 (d = 197)        | 781.6 µs  |          |
//! | delay_check/colliding/5000             | 539.9 µs  |          |
//! | exact/exact_search/50                  | 3.412 ms  |          |
//! | exact/exact_search/1000                | 1.396 s   |          |
//! | exact/exact_search/2000                | 4.685 s   |          |
//! | plan/plan_new/50                       | 5.487 ms  |          |
//! | sweep/base_distance/13                 | 7.735 ms  |          |
//!
//! Our segment–segment takes 1.85× parry's segment–segment and 0.11× (9.1× faster than) parry's
//! capsule–capsule `query::distance`. Accuracy on the same pairs against brute force
//! (`cargo test --test segment_pairs_accuracy -- --nocapture`): ours 9.1e-13 mm at worst
//! (one ulp of a distance above 4,096 mm), parry's segment–segment 4.3e-6 mm (nearly parallel
//! pairs), parry's capsule–capsule + 2r 1.1e-4 mm (GJK, over the 1,996 separated pairs).

#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../tests/common/segment_pairs.rs"]
mod segment_pairs;

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{
    BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group, criterion_main,
};
use nalgebra::{Isometry3, Point3, Translation3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::{Capsule as ParryCapsule, Segment as ParrySegment};
use workcell::collision::Tracks;
use workcell::geometry::{
    Capsule, Segment, Sphere, Volume, axis_distance, distance_point_segment,
    distance_segment_segment, distance_squared_segment_segment,
};
use workcell::model::builtin::builtin_model;
use workcell::motion::Motion;
use workcell::plan::Plan;
use workcell::scenario::Scenario;
use workcell::search::{DelayProblem, blind_search, exact_search};
use workcell::sweep::{distances, sweep};

use segment_pairs::{PAIRS, Pair, segment_pairs};

/// The capsule radius used wherever a pair becomes capsules (the PUMA560 forearm's), mm.
const RADIUS_MM: f64 = 134.87;

/// The sphere radius used wherever a point becomes a sphere (the PUMA560 wrist's), mm.
const SPHERE_RADIUS_MM: f64 = 58.0;

/// Motion times of the time-scaled scenarios in `delay_check`.
const DELAY_CHECK_T: [usize; 3] = [50, 1_000, 5_000];

/// Motion times in `exact` (5,000 is out of reach of the current search; see the top comment).
const EXACT_T: [usize; 3] = [50, 1_000, 2_000];

fn sim1() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/paper/sim1.toml");
    Scenario::load(Path::new(path)).expect("configs/paper/sim1.toml loads")
}

/// Sim1 over `t` samples: sim1 itself at its own T, otherwise every motion replaced by a
/// rest-to-rest cubic over `t` samples between the same poses, and max_delay = 3t.
fn sim1_over(t: usize) -> Scenario {
    let mut s = sim1();
    if s.samples == t {
        return s;
    }
    s.samples = t;
    s.max_delay = 3 * t;
    for robot in &mut s.robots {
        robot.motion = Motion::Cubic {
            from_deg: robot.motion.start_deg(),
            to_deg: robot.motion.end_deg(),
            samples: t,
        };
    }
    s
}

fn segment(p: [f64; 3], q: [f64; 3]) -> Segment {
    Segment::new(Point3::from(p), Point3::from(q))
}

fn our_pairs(pairs: &[Pair]) -> Vec<(Segment, Segment)> {
    pairs
        .iter()
        .map(|&[a0, a1, b0, b1]| (segment(a0, a1), segment(b0, b1)))
        .collect()
}

fn fk(c: &mut Criterion) {
    let model = builtin_model("puma560")
        .expect("puma560 is built in")
        .expect("the built-in model parses");
    let q_deg = [30.0, -45.0, 135.0, 30.0, 15.0, 30.0];
    let world_from_base = Isometry3::from_parts(
        Translation3::new(0.0, 750.0, 0.0),
        nalgebra::UnitQuaternion::identity(),
    );
    let mut group = c.benchmark_group("fk");
    group.bench_function(BenchmarkId::new("frames_deg", "puma560"), |b| {
        b.iter(|| black_box(&model).frames_deg(black_box(&q_deg)));
    });
    group.bench_function(BenchmarkId::new("world_volumes", "puma560"), |b| {
        b.iter(|| black_box(&model).world_volumes(black_box(&world_from_base), black_box(&q_deg)));
    });
    group.finish();
}

fn distance(c: &mut Criterion) {
    let pairs = our_pairs(&segment_pairs());
    let capsules: Vec<(Volume, Volume)> = pairs
        .iter()
        .map(|&(a, b)| {
            (
                Capsule::new(a, RADIUS_MM).into(),
                Capsule::new(b, RADIUS_MM).into(),
            )
        })
        .collect();
    let capsule_spheres: Vec<(Volume, Volume)> = pairs
        .iter()
        .map(|&(a, b)| {
            (
                Capsule::new(a, RADIUS_MM).into(),
                Sphere::new(b.start, SPHERE_RADIUS_MM).into(),
            )
        })
        .collect();
    let spheres: Vec<(Volume, Volume)> = pairs
        .iter()
        .map(|&(a, b)| {
            (
                Sphere::new(a.start, SPHERE_RADIUS_MM).into(),
                Sphere::new(b.start, SPHERE_RADIUS_MM).into(),
            )
        })
        .collect();

    let mut group = c.benchmark_group("distance");
    group.throughput(Throughput::Elements(PAIRS as u64));
    group.bench_function(BenchmarkId::new("segment_segment", PAIRS), |b| {
        b.iter(|| {
            black_box(&pairs)
                .iter()
                .map(|(a, b)| distance_segment_segment(a, b).distance)
                .sum::<f64>()
        });
    });
    group.bench_function(BenchmarkId::new("squared_segment_segment", PAIRS), |b| {
        b.iter(|| {
            black_box(&pairs)
                .iter()
                .map(|(a, b)| distance_squared_segment_segment(a, b))
                .sum::<f64>()
        });
    });
    group.bench_function(BenchmarkId::new("point_segment", PAIRS), |b| {
        b.iter(|| {
            black_box(&pairs)
                .iter()
                .map(|(a, b)| distance_point_segment(&a.start, b).distance)
                .sum::<f64>()
        });
    });
    for (name, volumes) in [
        ("axis_capsule_capsule", &capsules),
        ("axis_capsule_sphere", &capsule_spheres),
        ("axis_sphere_sphere", &spheres),
    ] {
        group.bench_function(BenchmarkId::new(name, PAIRS), |b| {
            b.iter(|| {
                black_box(volumes)
                    .iter()
                    .map(|(a, b)| axis_distance(a, b).distance)
                    .sum::<f64>()
            });
        });
    }
    group.finish();
}

fn parry(c: &mut Criterion) {
    let pairs = segment_pairs();
    let segments: Vec<(ParrySegment, ParrySegment)> = pairs
        .iter()
        .map(|pair| {
            let [a0, a1, b0, b1] = pair.map(Vector::from);
            (ParrySegment::new(a0, a1), ParrySegment::new(b0, b1))
        })
        .collect();
    let capsules: Vec<(ParryCapsule, ParryCapsule)> = pairs
        .iter()
        .map(|pair| {
            let [a0, a1, b0, b1] = pair.map(Vector::from);
            (
                ParryCapsule::new(a0, a1, RADIUS_MM),
                ParryCapsule::new(b0, b1, RADIUS_MM),
            )
        })
        .collect();
    let identity = Pose::IDENTITY;

    let mut group = c.benchmark_group("parry");
    group.throughput(Throughput::Elements(PAIRS as u64));
    group.bench_function(BenchmarkId::new("segment_segment", PAIRS), |b| {
        b.iter(|| {
            black_box(&segments)
                .iter()
                .map(|(a, b)| {
                    parry3d_f64::query::details::distance_segment_segment(
                        black_box(&identity),
                        a,
                        b,
                    )
                })
                .sum::<f64>()
        });
    });
    group.bench_function(BenchmarkId::new("capsule_capsule", PAIRS), |b| {
        b.iter(|| {
            black_box(&capsules)
                .iter()
                .map(|(a, b)| {
                    parry3d_f64::query::distance(black_box(&identity), a, &identity, b)
                        .map_or(f64::NAN, |d| d.distance)
                })
                .sum::<f64>()
        });
    });
    group.finish();
}

fn delay_check(c: &mut Criterion) {
    let mut group = c.benchmark_group("delay_check");
    for t in DELAY_CHECK_T {
        let scenario = sim1_over(t);
        let tracks = Tracks::new(&scenario);
        let problem = DelayProblem {
            tracks: &tracks,
            delayed_robot: scenario.delayed_robot,
        };
        let free = blind_search(&problem, scenario.max_delay)
            .delay
            .expect("sim1 has a free delay at every T");
        assert!(free > 0, "sim1 collides at delay 0");
        group.bench_with_input(BenchmarkId::new("free", t), &free, |b, &d| {
            b.iter(|| problem.is_free(black_box(d)));
        });
        group.bench_with_input(BenchmarkId::new("colliding", t), &0, |b, &d| {
            b.iter(|| problem.is_free(black_box(d)));
        });
    }
    group.finish();
}

fn exact(c: &mut Criterion) {
    let mut group = c.benchmark_group("exact");
    for t in EXACT_T {
        let scenario = sim1_over(t);
        let tracks = Tracks::new(&scenario);
        let problem = DelayProblem {
            tracks: &tracks,
            delayed_robot: scenario.delayed_robot,
        };
        if t > 100 {
            group
                .sample_size(10)
                .sampling_mode(SamplingMode::Flat)
                .warm_up_time(Duration::from_millis(500))
                .measurement_time(Duration::from_secs(5));
        }
        group.bench_with_input(BenchmarkId::new("exact_search", t), &(3 * t), |b, &max| {
            b.iter(|| exact_search(black_box(&problem), black_box(max)));
        });
    }
    group.finish();
}

fn plan(c: &mut Criterion) {
    let scenario = sim1();
    let mut group = c.benchmark_group("plan");
    group.bench_with_input(
        BenchmarkId::new("plan_new", scenario.samples),
        &scenario,
        |b, s| b.iter(|| Plan::new(black_box(s))),
    );
    group.finish();
}

fn sweep_group(c: &mut Criterion) {
    let scenario = sim1();
    let points = distances(1000.0, 2200.0, 100.0).expect("a valid range");
    assert_eq!(points.len(), 13);
    let mut group = c.benchmark_group("sweep");
    group.bench_with_input(
        BenchmarkId::new("base_distance", points.len()),
        &points,
        |b, points| b.iter(|| sweep(black_box(&scenario), black_box(points))),
    );
    group.finish();
}

// The `frame` group (one TUI frame rendered) is added here by the lead, next to the others.

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = fk, distance, parry, delay_check, exact, plan, sweep_group
}
criterion_main!(benches);
