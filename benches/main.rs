//! Benchmarks of workcell's hot path: `cargo bench --bench main` (about 5 minutes in all).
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
//! - `throughput`: the square-root and divide throughput of this build (`wide::f64x4`, which
//!   is two SSE2 `sqrtpd`/`divpd` on baseline x86-64, and scalar `sqrtsd`) over 4,096
//!   independent values: the bound for the map kernel, which needs 4 square roots and 1
//!   division per cell where it computes a clearance.
//! - `delay_check`: one delay checked on its own, by a SIMD scan of its path
//!   (`DelayProblem::is_free_direct`), at T = 50 (`configs/paper/sim1.toml` as written) and at
//!   T = 1,000 and 5,000 (sim1 with each motion replaced by a rest-to-rest `Motion::Cubic` over
//!   T samples between the same poses; sim1's polynomials are such cubics at T = 50). `free` is
//!   the minimal free delay (the whole horizon is scanned), `colliding` is d = 0 (it stops at the
//!   first collision), `reference_free` is the scalar reference check (`Tracks::collides`).
//! - `map`: `CollisionMap::new` from precomputed tracks with an empty cache (the whole map of
//!   both robots: quadtree, kernel, summaries), throughput in cells; and `clearance_grid`, the
//!   exact-to-the-band clearance of every cell through the SIMD kernel with no pruning (every
//!   cell pays its 4 square roots and 1 division).
//! - `exact`: `exact_search` over every delay 0..=3T from tracks with an empty map cache, so
//!   each iteration builds the map; `reference` is the old per-delay scan, at T = 50 only.
//! - `plan`: `Plan::new` (tracks, maps, blind, heuristic and exact searches for both robots,
//!   the worst pair at delay 0) at T = 50, 1,000 and 5,000.
//! - `sweep`: `sweep::sweep` of sim1 over the 13 base distances 1000..=2200 mm, step 100.
//! - `frame`: one TUI frame at 160×50 (`text_render::render_buffer` of `App::new` on the
//!   default scenario, hidden lines on), and an edit at T = 5,000: `Planned::new` (tracks,
//!   plan, view bounds) then the frame.
//!
//! Results (median of criterion's estimate, one full `cargo bench --bench main` run):
//!
//! Machine: AMD EPYC (family 25, model 17, Zen 4), 2 cores under KVM, 24 GiB; rustc 1.95.0,
//! baseline x86-64 (SSE2, no `-C target-cpu`); parry3d-f64 0.31.1, wide 1.7.1, rayon 1.12.0.
//! Date: 2026-12-12. Other sessions shared the machine, so expect ±10–20 % between runs (the
//! same binary measured segment–segment at 130–160 µs across runs). `per item` divides by the
//! 4,096 pairs, by the values, or by the cells.
//!
//! | benchmark                              | median    | per item  |
//! |----------------------------------------|-----------|-----------|
//! | fk/frames_deg/puma560                  | 230.9 ns  |           |
//! | fk/world_volumes/puma560               | 303.0 ns  |           |
//! | distance/segment_segment/4096          | 151.4 µs  | 37.0 ns   |
//! | distance/squared_segment_segment/4096  | 123.0 µs  | 30.0 ns   |
//! | distance/point_segment/4096            | 51.3 µs   | 12.5 ns   |
//! | distance/axis_capsule_capsule/4096     | 132.2 µs  | 32.3 ns   |
//! | distance/axis_capsule_sphere/4096      | 60.9 µs   | 14.9 ns   |
//! | distance/axis_sphere_sphere/4096       | 31.4 µs   | 7.7 ns    |
//! | parry/segment_segment/4096             | 234.7 µs  | 57.3 ns   |
//! | parry/capsule_capsule/4096             | 4.708 ms  | 1.149 µs  |
//! | throughput/sqrt_f64x4/4096             | 4.918 µs  | 1.201 ns  |
//! | throughput/div_f64x4/4096              | 2.678 µs  | 0.654 ns  |
//! | throughput/sqrt_f64/4096               | 5.089 µs  | 1.242 ns  |
//! | delay_check/free/50 (d = 2)            | 1.789 µs  |           |
//! | delay_check/colliding/50 (d = 0)       | 1.006 µs  |           |
//! | delay_check/reference_free/50          | 5.052 µs  |           |
//! | delay_check/free/1000 (d = 40)         | 30.18 µs  |           |
//! | delay_check/colliding/1000             | 18.47 µs  |           |
//! | delay_check/reference_free/1000        | 86.11 µs  |           |
//! | delay_check/free/5000 (d = 197)        | 131.6 µs  |           |
//! | delay_check/colliding/5000             | 89.36 µs  |           |
//! | map/build/50                           | 17.58 µs  | 6.76 ns   |
//! | map/clearance_grid/50                  | 61.92 µs  | 23.8 ns   |
//! | map/build/1000                         | 243.0 µs  | 0.243 ns  |
//! | map/clearance_grid/1000                | 25.05 ms  | 25.0 ns   |
//! | map/build/5000                         | 1.124 ms  | 0.045 ns  |
//! | exact/exact_search/50                  | 19.73 µs  |           |
//! | exact/reference/50                     | 1.878 ms  |           |
//! | exact/exact_search/1000                | 281.6 µs  |           |
//! | exact/exact_search/5000                | 1.235 ms  |           |
//! | plan/plan_new/50                       | 55.44 µs  |           |
//! | plan/plan_new/1000                     | 848.3 µs  |           |
//! | plan/plan_new/5000                     | 3.593 ms  |           |
//! | sweep/base_distance/13                 | 380.9 µs  |           |
//! | frame/render/160x50                    | 494.0 µs  |           |
//! | frame/replan_redraw/5000               | 5.452 ms  |           |
//!
//! Against the targets of issue 6:
//!
//! - Exact all-delay analysis: 1.24 ms at T = 5,000 (target 50 ms), 0.28 ms at T = 1,000
//!   (target 2 ms). `Plan::new` at T = 50: 55 µs (target 100 µs). Edit, re-plan and redraw at
//!   T = 5,000: 5.5 ms (target 16 ms). One frame at 160×50: 0.49 ms (target 2 ms).
//! - Square-root/divide bound: 4 × 1.201 ns + 0.654 ns = 5.46 ns per cell, 183 M cells/s. The
//!   map build decides 22.3 G cells/s at T = 5,000 (121 × the bound) and 4.1 G cells/s at
//!   T = 1,000 (22 ×), because only the cells near a threshold reach the kernel, and those
//!   compare squared distances: no square root at all. At T = 50 (coarse motion, little
//!   pruning) it is 148 M cells/s, 81 % of the bound. With every cell's clearance computed
//!   (`clearance_grid`, no pruning) the kernel runs at 40 M cells/s, 22 % of the bound: on
//!   baseline SSE2 a cell's ~200 other floating-point operations, not its square roots, are the
//!   limit (the same kernel built for AVX2 + FMA ran at 14.5 ns a cell, 38 %), and calling an
//!   AVX2 copy chosen at run time needs `unsafe`, which the crate forbids.
//! - Segment–segment: 0.645 × parry's analytic segment–segment and 0.032 × its capsule–capsule
//!   in this run (0.53–0.57 × and 0.029 × in quieter runs of the `distance` and `parry` groups
//!   alone), against targets of 0.5 × and 0.03 × (1.85 × and 0.11 × in the previous table,
//!   1.24 × when re-measured before this work). Accuracy on the same pairs against brute force:
//!   ours 9.1e-13 mm at worst (target 1e-9 mm). The kernel is bound by the latency of its
//!   longest chain (products, one `divpd`, the gap, the square root); the four edges and the
//!   line solution now divide in parallel.
//!
//! Before this work (the naive per-delay search, same machine): exact 1.40 s at T = 1,000 and
//! 4.69 s at T = 2,000, `Plan::new` 5.49 ms at T = 50, sweep 7.74 ms, one delay check 782 µs
//! at T = 5,000.

#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../tests/common/segment_pairs.rs"]
mod segment_pairs;

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Isometry3, Point3, Translation3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::{Capsule as ParryCapsule, Segment as ParrySegment};
use workcell::collision::Tracks;
use workcell::collision_map::CollisionMap;
use workcell::geometry::{
    Capsule, Segment, Sphere, Volume, axis_distance, distance_point_segment,
    distance_segment_segment, distance_squared_segment_segment, distances_segment_segment_into,
};
use workcell::model::builtin::builtin_model;
use workcell::motion::Motion;
use workcell::plan::Plan;
use workcell::scenario::Scenario;
use workcell::scenario::builtin::default_scenario;
use workcell::search::{DelayProblem, blind_search, exact_search, reference};
use workcell::simd::{Isa, Probe, probe};
use workcell::sweep::{distances, sweep};
use workcell::tui::App;
use workcell::tui::app::Planned;
use workcell::tui::text_render::render_buffer;

use segment_pairs::{PAIRS, Pair, segment_pairs};

/// The capsule radius used wherever a pair becomes capsules (the PUMA560 forearm's), mm.
const RADIUS_MM: f64 = 134.87;

/// The sphere radius used wherever a point becomes a sphere (the PUMA560 wrist's), mm.
const SPHERE_RADIUS_MM: f64 = 58.0;

/// Motion times of the time-scaled scenarios in `delay_check`.
const DELAY_CHECK_T: [usize; 3] = [50, 1_000, 5_000];

/// Motion times of the map, exact and plan groups.
const MAP_T: [usize; 3] = [50, 1_000, 5_000];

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
    let mut out = Vec::new();
    for isa in Isa::available() {
        let id = BenchmarkId::new(format!("segment_segment_batch/{}", isa.name()), PAIRS);
        group.bench_function(id, |b| {
            b.iter(|| {
                distances_segment_segment_into(isa, black_box(&pairs), &mut out);
                out.iter().sum::<f64>()
            });
        });
    }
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
        assert!(problem.is_free_direct(free) && !problem.is_free_direct(0));
        group.bench_with_input(BenchmarkId::new("free", t), &free, |b, &d| {
            b.iter(|| problem.is_free_direct(black_box(d)));
        });
        group.bench_with_input(BenchmarkId::new("colliding", t), &0, |b, &d| {
            b.iter(|| problem.is_free_direct(black_box(d)));
        });
        if t <= 1_000 {
            group.bench_with_input(BenchmarkId::new("reference_free", t), &free, |b, &d| {
                b.iter(|| problem.is_free_reference(black_box(d)));
            });
        }
    }
    group.finish();
}

/// Values for the throughput probes: 4,096 positive f64s.
fn throughput_inputs() -> Vec<f64> {
    (0..4096_u32).map(|i| 1.0 + f64::from(i) * 0.731).collect()
}

fn throughput(c: &mut Criterion) {
    let values = throughput_inputs();
    let mut group = c.benchmark_group("throughput");
    group.throughput(Throughput::Elements(values.len() as u64));
    for isa in Isa::available() {
        for (name, kind) in [
            ("sqrt", Probe::Sqrt),
            ("div", Probe::Div),
            ("cell_4sqrt_1div", Probe::Cell),
        ] {
            group.bench_function(
                BenchmarkId::new(format!("{name}/{}", isa.name()), 4096),
                |b| {
                    b.iter(|| probe(isa, kind, black_box(&values)));
                },
            );
        }
    }
    group.finish();
}

fn map(c: &mut Criterion) {
    let mut group = c.benchmark_group("map");
    for t in MAP_T {
        let scenario = sim1_over(t);
        let tracks = Tracks::new(&scenario);
        let cells = (t as u64 + 1) * (t as u64 + 1);
        group.throughput(Throughput::Elements(cells));
        if t > 1_000 {
            group.sample_size(20);
        }
        group.bench_with_input(BenchmarkId::new("build", t), &tracks, |b, tracks| {
            b.iter_batched(
                || {
                    let mut fresh = tracks.clone();
                    fresh.clear_cache();
                    fresh
                },
                |fresh| CollisionMap::new(&fresh, 0, 1).map(|m| m.is_free(0)),
                BatchSize::SmallInput,
            );
        });
        if t <= 1_000 {
            // Every cell's clearance through the SIMD kernel: 4 square roots and 1 division per
            // cell, the work the throughput bound counts.
            let m = CollisionMap::new(&tracks, 0, 1).unwrap();
            let rows: Vec<usize> = (0..=t).collect();
            let mut out = Vec::new();
            for isa in Isa::available() {
                let id = BenchmarkId::new(format!("clearance_grid/{}", isa.name()), t);
                group.bench_with_input(id, &rows, |b, rows| {
                    b.iter(|| {
                        m.clearance_grid_into(isa, black_box(rows), black_box(rows), &mut out);
                    });
                });
            }
            // Columns in reverse: not consecutive, so the gathering kernel.
            let reversed: Vec<usize> = rows.iter().rev().copied().collect();
            let id = BenchmarkId::new("clearance_grid/gathered", t);
            group.bench_with_input(id, &rows, |b, rows| {
                b.iter(|| m.clearance_grid(black_box(rows), black_box(&reversed)));
            });
        }
    }
    group.finish();
}

fn exact(c: &mut Criterion) {
    let mut group = c.benchmark_group("exact");
    for t in MAP_T {
        let scenario = sim1_over(t);
        let tracks = Tracks::new(&scenario);
        if t > 1_000 {
            group.sample_size(20);
        }
        group.bench_with_input(BenchmarkId::new("exact_search", t), &(3 * t), |b, &max| {
            b.iter_batched(
                || {
                    let mut fresh = tracks.clone();
                    fresh.clear_cache();
                    fresh
                },
                |fresh| {
                    let problem = DelayProblem {
                        tracks: &fresh,
                        delayed_robot: scenario.delayed_robot,
                    };
                    exact_search(&problem, black_box(max))
                },
                BatchSize::SmallInput,
            );
        });
        if t == 50 {
            let problem = DelayProblem {
                tracks: &tracks,
                delayed_robot: scenario.delayed_robot,
            };
            group.bench_with_input(BenchmarkId::new("reference", t), &(3 * t), |b, &max| {
                b.iter(|| reference::exact_search(black_box(&problem), black_box(max)));
            });
        }
    }
    group.finish();
}

fn plan(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan");
    for t in MAP_T {
        let scenario = sim1_over(t);
        if t > 1_000 {
            group.sample_size(20);
        }
        group.bench_with_input(BenchmarkId::new("plan_new", t), &scenario, |b, s| {
            b.iter(|| Plan::new(black_box(s)));
        });
    }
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

/// An app on `scenario` with its plan installed (planned in the foreground).
fn app_with_plan(scenario: Scenario) -> App {
    let mut app = App::new(scenario);
    app.hidden_lines = true;
    if app.planned.is_none() {
        app.planned = Some(Planned::new(&app.scenario));
    }
    app
}

fn frame(c: &mut Criterion) {
    let mut group = c.benchmark_group("frame");
    let app = app_with_plan(default_scenario().expect("the built-in scenario loads"));
    group.bench_function(BenchmarkId::new("render", "160x50"), |b| {
        b.iter(|| render_buffer(black_box(&app), 160, 50));
    });
    // An edit at T = 5,000: re-plan (tracks, maps, every search, view bounds) and redraw.
    let mut big = app_with_plan(sim1_over(5_000));
    group.sample_size(20);
    group.bench_function(BenchmarkId::new("replan_redraw", 5_000), |b| {
        b.iter(|| {
            big.planned = Some(Planned::new(black_box(&big.scenario)));
            render_buffer(black_box(&big), 160, 50)
        });
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = fk, distance, parry, throughput, delay_check, map, exact, plan, sweep_group, frame
}
criterion_main!(benches);
