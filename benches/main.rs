//! Benchmarks of workcell's hot path: `cargo bench --bench main` (about 5 minutes in all).
//!
//! Groups, each on fixed inputs, with `BenchmarkId`s by size:
//!
//! - `fk`: `RobotModel::frames_deg` and `world_volumes` of the built-in PUMA560 at one pose.
//! - `distance`: every distance kernel over the 4,096 shared segment pairs of
//!   `tests/common/segment_pairs.rs` per iteration (throughput in pairs): segment–segment one
//!   pair at a time (with the closest points), the batch `distances_segment_segment_into` on
//!   each instruction set (distances only, eight pairs to a vector), its squared form, point–segment (`a.start` against `b`), and `axis_distance` for
//!   capsule–capsule, capsule–sphere (`a` against a sphere at `b.start`) and sphere–sphere.
//! - `parry`: parry3d-f64 0.31 on the same pairs in the same run:
//!   `query::details::distance_segment_segment`, and `query::distance` of two `Capsule`s
//!   (r = 134.87 mm, the PUMA560 forearm's) at identity poses, which goes through parry's
//!   dispatcher to GJK. `tests/segment_pairs_accuracy.rs` measures the accuracy of both.
//! - `throughput`: the square-root and divide throughput of each instruction set this CPU has
//!   (`workcell::kernel::simd::probe`: baseline `wide` on SSE2, AVX2 + FMA, AVX-512, chosen at run
//!   time), over 4,096 values with four independent accumulators: one square root per value,
//!   one division per value, and a cell's share, 4 square roots and 1 division per value. The
//!   last is the bound the map kernel is held to.
//! - `delay_check`: one delay checked on its own, by a SIMD scan of its path
//!   (`DelayProblem::is_free_direct`), at T = 50 (`configs/paper/sim1.toml` as written) and at
//!   T = 1,000 and 5,000 (sim1 with each motion replaced by a rest-to-rest `Motion::Cubic` over
//!   T samples between the same poses; sim1's polynomials are such cubics at T = 50). `free` is
//!   the minimal free delay (the whole horizon is scanned), `colliding` is d = 0 (it stops at the
//!   first collision), `reference_free` is the scalar reference check (`Tracks::collides`).
//! - `map`: `CollisionMap::new` from precomputed tracks with an empty cache (the whole map of
//!   both robots: quadtree, kernel, summaries), throughput in cells; and `clearance_grid`, the
//!   clearance of every cell with no pruning (every cell pays its 4 square roots and 1
//!   division), through the dense kernel on each instruction set into a reused buffer, and
//!   through the gathering kernel (columns in reverse order).
//! - `exact`: `exact_search` over every delay 0..=3T from tracks with an empty map cache, so
//!   each iteration builds the map; `reference` is the old per-delay scan, at T = 50 only.
//! - `plan`: `Plan::new` (tracks, maps, blind, heuristic and exact searches for both robots,
//!   the worst pair at delay 0) at T = 50, 1,000 and 5,000.
//! - `sweep`: `sweep::sweep` of sim1 over the 13 base distances 1000..=2200 mm, step 100.
//! - `holds`: `search::holds::plan_holds` for sim1's two robots each running a programme of 10
//!   cubic moves (T = 2,500 each, 5,000 in all, a 6.25 M-cell map, built beforehand): the bit
//!   grid, the search with holds at via points, the idealized bound and the start-delay
//!   comparison; and `collision_bits`, the grid alone. Measured 2026-12-21 on the shared 2-core
//!   Xeon while other builds ran (load ≈ 2): plan_holds 56.8 ms median (53.8–59.7), above the
//!   50 ms target; collision_bits 0.56 ms. The cost was the dynamic programme over the cells.
//!   2026-12-23, the same Xeon, quiet, after the search moved to the rest rows and columns
//!   (diagonal runs between them): plan_holds 10.4 ms (17.7 ms under load ≈ 5.7);
//!   collision_bits 0.72 ms.
//! - `ros2`: loading a 10-minute `/joint_states` bag at 500 Hz of two UR5s on one topic
//!   (300,000 messages of 12 joints, zstd MCAP, made once in a temporary file) as a scenario
//!   does: one read of the topic, both robots' joints resampled to 0.02 s. Measured
//!   2026-12-24 on the 2-core AMD EPYC under KVM while another build ran (load ≈ 4–6): 313 ms
//!   median (311–315); the target is 1 s.
//! - `frame`: one TUI frame at 160×50 (`text_render::render_buffer` of `App::new` on the
//!   default scenario, hidden lines on), the same frame drawn through ratatui's `Terminal` on a
//!   160×50 `TestBackend` (`terminal_draw`, with the diff against the previous frame), and an
//!   edit at T = 5,000: `Planned::new` (tracks, plan, view bounds) then the frame.
//! - `robots`: the URDF arms: loading the UR5 and the Panda, the exact all-delay search and
//!   the `Analysis` of two Pandas at T = 1,000 (121 volume pairs), and one hidden-line frame
//!   at 160×50 of the Panda pair and of the UR5 pair. Measured 2026-12-23 on the shared 2-core
//!   machine under load ≈ 4–5, two runs each: exact_panda_pair 1.87 / 1.94 ms (34.6 / 38.7 ms
//!   before the map build's active sets, same load); frame_panda_pair 1.33 / 1.98 ms with the
//!   meshes hiding lines (1.17 / 1.00 ms before); frame_ur5_pair 1.66 / 1.81 ms. The same
//!   day, quiet (load ≈ 0.1): load ur5 14.1 ms, panda 7.0 ms; exact_panda_pair 0.92 ms;
//!   analysis_panda_pair 8.6 ms; frame_panda_pair 1.44 ms; frame_ur5_pair 1.73 ms.
//!   Since 2026-12-24 the built-in arms default to the tight fit (up to 5 pieces per shape
//!   under one capsule per link), and the group also times `analysis_panda_pair_single`,
//!   `analysis_ur5_pair` and `analysis_ur5_pair_single` (the same at T = 1,000 with
//!   `fit = "single"` or the UR5s), and `pose_pairs_lanes` / `pose_pairs_one` (4,096 random
//!   two-Panda configuration pairs, bases 1,100 mm apart facing, decided by `PosePairs` eight
//!   to a call or one at a time; throughput in pairs) for each fit. Measured 2026-12-24 on the
//!   2-core AMD EPYC, load 1–2: load ur5 97 ms, panda 84 ms; exact_panda_pair 2.67 ms;
//!   analysis_panda_pair 16.7 ms (22.5 ms in a second run), _single 4.19 ms; analysis_ur5_pair
//!   12.3 ms (13.9), _single 3.31 ms; pose_pairs_lanes tight 0.80 ms (0.19 µs a pair), single
//!   0.94 ms; pose_pairs_one tight 5.07 ms (1.24 µs a pair), single 14.5 ms; frame_panda_pair
//!   0.87 ms; frame_ur5_pair 1.08 ms.
//!
//! Results (median of criterion's estimate, one full `cargo bench --bench main` run; rows
//! marked † re-measured after the port of the deciding kernel, see below):
//!
//! Machine: AMD EPYC (family 25, model 17, Zen 4), 2 cores under KVM, 24 GiB, 2.6 GHz; rustc
//! 1.95.0, baseline x86-64 build (no `-C target-cpu`; AVX2 and AVX-512 paths chosen at run time
//! through `pulp` 0.22); parry3d-f64 0.31.1, wide 1.7.1, rayon 1.12.0. Date: 2026-12-12. Other
//! tenants share the machine's cores, so expect ±10–20 % between runs, more for the FMA-heavy
//! kernels (see the map kernel below). `per item` divides by the 4,096 pairs, by the values,
//! or by the cells.
//!
//! | benchmark                                    | median    | per item  |
//! |----------------------------------------------|-----------|-----------|
//! | fk/frames_deg/puma560                        | 247.4 ns  |           |
//! | fk/world_volumes/puma560                     | 310.6 ns  |           |
//! | distance/segment_segment/4096                | 147.3 µs  | 36.0 ns   |
//! | distance/segment_segment_batch/portable/4096 | 64.38 µs  | 15.7 ns   |
//! | distance/segment_segment_batch/avx2+fma/4096 | 49.14 µs  | 12.0 ns   |
//! | distance/segment_segment_batch/avx512/4096   | 44.76 µs  | 10.9 ns   |
//! | distance/squared_segment_segment/4096        | 125.8 µs  | 30.7 ns   |
//! | distance/point_segment/4096                  | 57.04 µs  | 13.9 ns   |
//! | distance/axis_capsule_capsule/4096           | 135.1 µs  | 33.0 ns   |
//! | distance/axis_capsule_sphere/4096            | 66.13 µs  | 16.1 ns   |
//! | distance/axis_sphere_sphere/4096             | 32.44 µs  | 7.9 ns    |
//! | parry/segment_segment/4096                   | 234.1 µs  | 57.2 ns   |
//! | parry/capsule_capsule/4096                   | 4.916 ms  | 1.200 µs  |
//! | throughput/sqrt/portable/4096                | 4.940 µs  | 1.206 ns  |
//! | throughput/div/portable/4096                 | 2.665 µs  | 0.651 ns  |
//! | throughput/cell_4sqrt_1div/portable/4096     | 22.41 µs  | 5.471 ns  |
//! | throughput/sqrt/avx2+fma/4096                | 2.490 µs  | 0.608 ns  |
//! | throughput/div/avx2+fma/4096                 | 1.292 µs  | 0.316 ns  |
//! | throughput/cell_4sqrt_1div/avx2+fma/4096     | 11.14 µs  | 2.719 ns  |
//! | throughput/sqrt/avx512/4096                  | 2.280 µs  | 0.557 ns  |
//! | throughput/div/avx512/4096                   | 1.305 µs  | 0.319 ns  |
//! | throughput/cell_4sqrt_1div/avx512/4096       | 10.38 µs  | 2.533 ns  |
//! | delay_check/free/50 (d = 2) †                | 1.329 µs  |           |
//! | delay_check/colliding/50 (d = 0) †           | 639.0 ns  |           |
//! | delay_check/reference_free/50                | 4.380 µs  |           |
//! | delay_check/free/1000 (d = 40) †             | 12.72 µs  |           |
//! | delay_check/colliding/1000 †                 | 5.989 µs  |           |
//! | delay_check/reference_free/1000              | 91.08 µs  |           |
//! | delay_check/free/5000 (d = 197) †            | 49.46 µs  |           |
//! | delay_check/colliding/5000 †                 | 28.67 µs  |           |
//! | map/build/50 †                               | 7.884 µs  | 3.03 ns   |
//! | map/clearance_grid/portable/50               | 48.00 µs  | 18.5 ns   |
//! | map/clearance_grid/avx2+fma/50               | 18.42 µs  | 7.08 ns   |
//! | map/clearance_grid/avx512/50                 | 11.71 µs  | 4.50 ns   |
//! | map/clearance_grid/gathered/50 †             | 45.75 µs  | 17.6 ns   |
//! | map/build/1000 †                             | 139.2 µs  | 0.139 ns  |
//! | map/clearance_grid/portable/1000             | 14.08 ms  | 14.1 ns   |
//! | map/clearance_grid/avx2+fma/1000             | 6.187 ms  | 6.17 ns   |
//! | map/clearance_grid/avx512/1000               | 3.253 ms  | 3.25 ns   |
//! | map/clearance_grid/gathered/1000 †           | 15.71 ms  | 15.7 ns   |
//! | map/build/5000 †                             | 505.6 µs  | 0.020 ns  |
//! | exact/exact_search/50 †                      | 8.649 µs  |           |
//! | exact/reference/50                           | 1.743 ms  |           |
//! | exact/exact_search/1000 †                    | 146.6 µs  |           |
//! | exact/exact_search/5000 †                    | 678.7 µs  |           |
//! | plan/plan_new/50 †                           | 49.20 µs  |           |
//! | plan/plan_new/1000 †                         | 680.6 µs  |           |
//! | plan/plan_new/5000 †                         | 3.196 ms  |           |
//! | sweep/base_distance/13                       | 420.2 µs  |           |
//! | frame/render/160x50                          | 470.5 µs  |           |
//! | frame/terminal_draw/160x50 (rerun, see below)| 530.4 µs  |           |
//! | frame/replan_redraw/5000 †                   | 5.913 ms  |           |
//!
//! After writing the dense kernel's whole blocks straight into the output,
//! `map/clearance_grid/avx512/1000` re-measured 3.159 ms (3.15 ns a cell) against a bound of
//! 2.519 ns in the same run; after giving its stationary point the exact denominator (one more
//! multiply a block, for accuracy near parallel), 3.227 and 3.345 ms in two reruns against
//! bounds of 2.525 and 2.532 ns (78 % and 76 %). `frame/terminal_draw` was added after the
//! full run and measured on its own (`render` 455 µs in that rerun).
//!
//! † The decision kernel's port to the dispatched eight-lane stack (2026-12-15; map build,
//! path scans and gathered grid on `collision::rules`, one call per 8 × 8 leaf row, the
//! children of two block pairs bounded per call). Measured on the same machine while another
//! tenant's builds held both cores (the throughput probes ran 1.7 × slower than in the full
//! run above, so every row is pessimistic): the smallest criterion median over 1–4 runs of the
//! groups it touches, with the build before the port run alternately in the same session.
//! The sweep's row above is kept from the full run, which was quieter than the contended
//! session's after (692 µs) and before (848 µs).
//!
//! | benchmark (same session, contended)     | before    | after     | after / before |
//! |-----------------------------------------|-----------|-----------|----------------|
//! | delay_check/free/50 / 1000 / 5000       | 1.464 / 34.85 / 119.7 µs | 1.329 / 12.72 / 49.46 µs | 0.91 / 0.37 / 0.41 |
//! | delay_check/colliding/50 / 1000 / 5000  | 0.823 / 19.17 / 99.94 µs | 0.639 / 5.989 / 28.67 µs | 0.78 / 0.31 / 0.29 |
//! | map/build/50 / 1000 / 5000              | 12.48 / 283.0 / 1291 µs  | 7.884 / 139.2 / 505.6 µs | 0.63 / 0.49 / 0.39 |
//! | map/clearance_grid/gathered/50 / 1000   | 74.79 µs / 23.04 ms      | 45.75 µs / 15.71 ms      | 0.61 / 0.68 |
//! | exact/exact_search/50 / 1000 / 5000     | 16.23 / 316.9 / 1389 µs  | 8.649 / 146.6 / 678.7 µs | 0.53 / 0.46 / 0.49 |
//! | plan/plan_new/50 / 1000 / 5000          | 54.69 / 1041 / 3845 µs   | 49.20 / 680.6 / 3196 µs  | 0.90 / 0.65 / 0.83 |
//! | sweep/base_distance/13                  | 847.7 µs  | 692.4 µs  | 0.82 |
//! | frame/replan_redraw/5000                | 8.701 ms  | 5.913 ms  | 0.68 |
//! | map/clearance_grid/avx512/1000 (dense)  | 4.647 ms  | 4.693 ms  | 1.01 |
//! | throughput/cell_4sqrt_1div/avx512       | 17.04 µs  | 17.34 µs  | 1.02 |
//! | distance/segment_segment_batch/avx512   | 47.45 µs  | 44.14 µs  | 0.93 |
//! | distance/segment_segment_batch/portable | 55.07 µs  | 51.64 µs  | 0.94 (five alternations) |
//! | parry/segment_segment                   | 261.4 µs  | 255.3 µs  | 0.98 |
//!
//! The dense kernel and the batch query changed only in their data layout (columns in blocks
//! of eight) and where their near-parallel rule lives, and measure the same; their rows above
//! are kept from the full run. In the contended session the dense kernel ran at 90 % of the
//! bound measured beside it, before and after alike (the probe suffers more from the other
//! tenant than the kernel does), so the full run's 78 % stands.
//!
//! Against the targets of issue 6:
//!
//! - Exact all-delay analysis: 0.68 ms at T = 5,000 (target 50 ms), 0.15 ms at T = 1,000
//!   (target 2 ms), after the port (1.23 and 0.32 ms before). `Plan::new` at T = 50: 49 µs
//!   (target 100 µs). Edit, re-plan and redraw at T = 5,000: 5.9 ms (target 16 ms). One frame at 160×50: 0.47 ms into a buffer, 0.53 ms
//!   through a `TestBackend` terminal (target 2 ms).
//! - Square-root/divide bound: this CPU's best is AVX-512, 4 × 0.557 + 0.319 ns, measured
//!   together as 2.533 ns a cell (395 M cells/s); AVX2 gives 2.719 ns and SSE2 5.471 ns. The
//!   dense clearance kernel (every cell's clearance, no pruning) runs at 3.25 ns a cell at
//!   T = 1,000 in the full run, **78 %** of the bound (76–80 % in the reruns above).
//!   It is at the mercy of the other tenant on the core: interleaving the bound and the kernel
//!   eight times in one process gives ratios in three bands, about 0.83, 0.65 and 0.42 (the
//!   bound itself moves by 2 %: the neighbour competes for the FMA pipes, which the kernel
//!   fills and the probe does not). At T = 50 (seven blocks a row) it is 56 %: each row fills
//!   and drains the pipeline. The AVX2 build reaches 44 % of its own bound and the SSE2 build
//!   39 %. The map build needs no square root for most cells (only cells near a threshold
//!   reach its kernel, which compares squared distances): 49 G cells/s at T = 5,000 after the
//!   port (20.5 G before), 125 × the bound.
//! - Segment–segment: the batch query is 0.191 × parry's analytic segment–segment and
//!   0.0091 × its capsule–capsule on the same 4,096 pairs (targets 0.5 × and 0.03 ×); the
//!   one-pair-at-a-time query with closest points is 0.63 × and 0.030 ×. Accuracy against
//!   brute force: 9.1e-13 mm at worst for both (target 1e-9 mm; parry 4.3e-6 mm).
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

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Isometry3, Point3, Translation3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::{Capsule as ParryCapsule, Segment as ParrySegment};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use workcell::collision::delays::Delays;
use workcell::collision::map::CollisionMap;
use workcell::collision::{PosePairs, Tracks};
use workcell::input::model::FitMode;
use workcell::input::model::builtin::builtin_model;
use workcell::input::scenario::Scenario;
use workcell::input::scenario::builtin::default_scenario;
use workcell::kernel::geometry::{
    Capsule, Segment, Sphere, Volume, axis_distance, distance_point_segment,
    distance_segment_segment, distance_squared_segment_segment, distances_segment_segment_into,
};
use workcell::kernel::simd::{Isa, Probe, probe};
use workcell::plan::analysis::Analysis;
use workcell::plan::certify::Certifier;
use workcell::plan::search::{DelayProblem, blind_search, exact_search, reference};
use workcell::plan::sweep::{distances, sweep};
use workcell::tui::view::text_render::render_buffer;
use workcell::tui::{Action, App};

use segment_pairs::{PAIRS, Pair, segment_pairs};

/// Simulation 1 delays robot 2.
const SIM1_DELAYED: usize = 1;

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
        robot.motion = robot.motion.rest_to_rest_over(t);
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
            delayed_robot: SIM1_DELAYED,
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
        // Tracks keep no maps: every iteration builds the whole map.
        group.bench_with_input(BenchmarkId::new("build", t), &tracks, |b, tracks| {
            b.iter(|| CollisionMap::new(black_box(tracks), 0, 1).map(|m| m.is_free(0)));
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
        // The search builds its maps (tracks keep none), then reads every delay.
        group.bench_with_input(BenchmarkId::new("exact_search", t), &(3 * t), |b, &max| {
            b.iter(|| {
                let problem = DelayProblem {
                    tracks: black_box(&tracks),
                    delayed_robot: SIM1_DELAYED,
                };
                exact_search(&problem, black_box(max))
            });
        });
        if t == 50 {
            let problem = DelayProblem {
                tracks: &tracks,
                delayed_robot: SIM1_DELAYED,
            };
            group.bench_with_input(BenchmarkId::new("reference", t), &(3 * t), |b, &max| {
                b.iter(|| reference::exact_search(black_box(&problem), black_box(max)));
            });
        }
    }
    group.finish();
}

fn plan(c: &mut Criterion) {
    let mut group = c.benchmark_group("analysis");
    for t in MAP_T {
        let scenario = sim1_over(t);
        if t > 1_000 {
            group.sample_size(20);
        }
        // Everything `plan` reports: tracks, maps, the three searches for both robots, the
        // waiting robot, the worst pair, every certification and the certified delay.
        group.bench_with_input(BenchmarkId::new("full", t), &scenario, |b, s| {
            b.iter(|| Analysis::new(black_box(s)));
        });
        // One certification between samples at the exact minimal delay, against the exact
        // search (`exact/exact_search`) on the same tracks.
        let tracks = Tracks::new(&scenario);
        let delay = exact_search(
            &DelayProblem {
                tracks: &tracks,
                delayed_robot: SIM1_DELAYED,
            },
            scenario.max_delay,
        )
        .delay
        .expect("sim1 has a free delay at every T");
        let delays = Delays::only(2, SIM1_DELAYED, delay);
        group.bench_with_input(BenchmarkId::new("certify_at_delay", t), &delays, |b, d| {
            b.iter(|| Certifier::new(black_box(&scenario), &tracks).certify(black_box(d)));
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
        |b, points| b.iter(|| sweep(black_box(&scenario), SIM1_DELAYED, black_box(points))),
    );
    group.finish();
}

/// An app on `scenario` with its plan installed (planned in the foreground).
fn app_with_plan(scenario: Scenario) -> App {
    let mut app = App::new(scenario);
    // Drawn at 160 x 50, as every frame bench below: the view's fit made for that size.
    app.update(Action::Resize(160, 50));
    assert!(app.hidden_lines() && app.planned().is_some());
    app
}

fn frame(c: &mut Criterion) {
    let mut group = c.benchmark_group("frame");
    let app = app_with_plan(default_scenario().expect("the built-in scenario loads"));
    group.bench_function(BenchmarkId::new("render", "160x50"), |b| {
        b.iter(|| render_buffer(black_box(&app), 160, 50));
    });
    // The same frame through ratatui's `Terminal` on a `TestBackend`: the widget tree, the diff
    // against the previous frame and the backend's writes, as the app draws on a terminal.
    let mut terminal = Terminal::new(TestBackend::new(160, 50)).expect("a test terminal");
    group.bench_function(BenchmarkId::new("terminal_draw", "160x50"), |b| {
        b.iter(|| {
            terminal
                .draw(|f| f.render_widget(black_box(&app), f.area()))
                .map(|_| ())
        });
    });
    // An edit at T = 5,000: re-plan (tracks, maps, every search, view bounds) and redraw.
    let big = sim1_over(5_000);
    group.sample_size(20);
    group.bench_function(BenchmarkId::new("replan_redraw", 5_000), |b| {
        b.iter(|| {
            let app = app_with_plan(black_box(big.clone()));
            render_buffer(&app, 160, 50)
        });
    });
    group.finish();
}

/// Sim1's two robots each running a programme of 10 cubic moves, back and forth between their
/// start and end poses, of `per_move` samples each.
fn sim1_programmes(per_move: usize) -> Scenario {
    use workcell::input::motion::programme::{Move, Profile, Programme};
    let mut s = sim1();
    for robot in &mut s.robots {
        let (a, b) = (robot.motion.start_deg(), robot.motion.end_deg());
        let moves = (0..10)
            .map(|k| Move::To {
                to_deg: if k % 2 == 0 { b } else { a },
                samples: per_move,
                profile: Profile::Cubic,
            })
            .collect();
        let p = Programme::new(a, moves, None).expect("a programme of cubic moves");
        robot.motion = workcell::input::motion::Motion::Programme(p);
    }
    s.samples = 10 * per_move;
    s.max_delay = 3 * s.samples;
    s
}

/// Holds for two robots with programmes of 10 moves each, T = 2,500 each (5,000 in all), on a
/// built map (the map build is `map`'s): the grid read, the search with holds at via points,
/// the idealized search and the start-delay comparison.
fn holds(c: &mut Criterion) {
    let mut group = c.benchmark_group("holds");
    let scenario = sim1_programmes(250);
    let tracks = Tracks::new(&scenario);
    let map = workcell::collision::CollisionMap::new(&tracks, 0, 1).expect("a map");
    let motions = (&scenario.robots[0].motion, &scenario.robots[1].motion);
    group.sample_size(10);
    group.bench_function(BenchmarkId::new("plan_holds", 5_000), |b| {
        b.iter(|| {
            workcell::plan::search::holds::plan_holds(
                black_box(&tracks),
                black_box(&map),
                motions,
                scenario.max_delay,
            )
        });
    });
    group.bench_function(BenchmarkId::new("collision_bits", 5_000), |b| {
        b.iter(|| black_box(&map).collision_bits());
    });
    group.finish();
}

/// A shipped scenario file, with its motion time set to `t` samples.
fn shipped_over(file: &str, t: usize) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs")
        .join(file);
    let text = std::fs::read_to_string(&path)
        .expect("a shipped scenario")
        .replace("samples = 50", &format!("samples = {t}"));
    workcell::input::scenario::parse_scenario(&path, &text).expect("the shipped scenario loads")
}

/// A shipped scenario over `t` samples with every robot's volumes of `fit`.
fn shipped_fit_over(file: &str, t: usize, fit: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs")
        .join(file);
    let text = std::fs::read_to_string(&path)
        .expect("a shipped scenario")
        .replace("samples = 50", &format!("samples = {t}"))
        .replace("\nmodel = ", &format!("\nfit = \"{fit}\"\nmodel = "));
    workcell::input::scenario::parse_scenario(&path, &text).expect("the shipped scenario loads")
}

/// Configuration pairs in the pose-pair benches.
const POSE_PAIRS: usize = 4_096;

/// `n` random configurations for each of two arms of `model`, within its joint ranges
/// (a fixed linear congruential sequence, so every run sees the same ones).
fn random_configurations(
    model: &workcell::input::model::RobotModel,
    n: usize,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        #[allow(clippy::cast_precision_loss)]
        let u = (state >> 11) as f64 / (1_u64 << 53) as f64;
        u
    };
    let mut one = || -> Vec<f64> {
        model
            .joints
            .iter()
            .map(|j| j.range_deg[0] + (j.range_deg[1] - j.range_deg[0]) * next())
            .collect()
    };
    let a = (0..n).map(|_| one()).collect();
    let b = (0..n).map(|_| one()).collect();
    (a, b)
}

/// URDF arms: loading (URDF, meshes, fits, wireframes), the all-delay analysis of two 7-joint
/// Pandas (11 volumes each, 121 volume pairs), and one frame of them and of two UR5s, with
/// hidden lines.
fn robots(c: &mut Criterion) {
    let mut group = c.benchmark_group("robots");
    for name in ["ur5", "panda"] {
        group.bench_function(BenchmarkId::new("load", name), |b| {
            b.iter(|| {
                workcell::input::model::builtin::parse_builtin_model(black_box(name))
                    .expect("built in")
                    .expect("loads")
            });
        });
    }
    let pandas = shipped_over("panda-pair.toml", 1_000);
    // The exact all-delay analysis (map + every delay 0..=3T), as `exact/exact_search` for
    // the PUMAs: tracks built once, the search builds its maps.
    let tracks = Tracks::new(&pandas);
    group.bench_with_input(
        BenchmarkId::new("exact_panda_pair", 1_000),
        &3_000,
        |b, &max| {
            b.iter(|| {
                let problem = DelayProblem {
                    tracks: black_box(&tracks),
                    delayed_robot: 1,
                };
                exact_search(&problem, black_box(max))
            });
        },
    );
    group.bench_with_input(
        BenchmarkId::new("analysis_panda_pair", 1_000),
        &pandas,
        |b, s| {
            b.iter(|| Analysis::new(black_box(s)));
        },
    );
    // The same with one capsule per collision shape (the fit before the tight volumes), and
    // the UR5 pair both ways.
    for (id, file, fit) in [
        ("analysis_panda_pair_single", "panda-pair.toml", "single"),
        ("analysis_ur5_pair", "ur5-pair.toml", "tight"),
        ("analysis_ur5_pair_single", "ur5-pair.toml", "single"),
    ] {
        let scenario = shipped_fit_over(file, 1_000, fit);
        group.bench_with_input(BenchmarkId::new(id, 1_000), &scenario, |b, s| {
            b.iter(|| Analysis::new(black_box(s)));
        });
    }
    // One two-Panda configuration against another, every volume pair decided against the
    // threshold (groups first): 4,096 random configuration pairs near each other (bases
    // 1,100 mm apart facing, random joint values), eight to a kernel call, and one at a time
    // (every lane reading the one pair). Throughput in configuration pairs.
    let panda = builtin_model("panda").expect("built in").expect("loads");
    for fit in [FitMode::Tight, FitMode::Single] {
        let model = panda.clone().with_fit(fit);
        let (qa, qb) = random_configurations(&model, POSE_PAIRS);
        let facing = Isometry3::from_parts(
            Translation3::new(1_100.0, 0.0, 0.0),
            nalgebra::UnitQuaternion::from_axis_angle(
                &nalgebra::Vector3::z_axis(),
                std::f64::consts::PI,
            ),
        );
        let tracks = Tracks::from_poses(
            &[
                (&model, Isometry3::identity(), qa.as_slice()),
                (&model, facing, qb.as_slice()),
            ],
            20.0,
        );
        let pairs = PosePairs::new(&tracks, 0, 1);
        group.throughput(Throughput::Elements(POSE_PAIRS as u64));
        group.bench_function(
            BenchmarkId::new(format!("pose_pairs_lanes/{}", fit.name()), POSE_PAIRS),
            |b| {
                b.iter(|| {
                    (0..POSE_PAIRS / 8)
                        .map(|q| black_box(&pairs).collide_block(q).count_ones())
                        .sum::<u32>()
                });
            },
        );
        group.bench_function(
            BenchmarkId::new(format!("pose_pairs_one/{}", fit.name()), POSE_PAIRS),
            |b| {
                b.iter(|| {
                    (0..POSE_PAIRS)
                        .filter(|&k| black_box(&pairs).collides(k, k))
                        .count()
                });
            },
        );
    }
    group.throughput(Throughput::Elements(1));
    let app = app_with_plan(shipped_over("panda-pair.toml", 50));
    group.bench_function(BenchmarkId::new("frame_panda_pair", "160x50"), |b| {
        b.iter(|| render_buffer(black_box(&app), 160, 50));
    });
    // The UR5s' meshes have the most triangles of the shipped arms (about 5,300 each), all of
    // them hiding lines.
    let app = app_with_plan(shipped_over("ur5-pair.toml", 50));
    group.bench_function(BenchmarkId::new("frame_ur5_pair", "160x50"), |b| {
        b.iter(|| render_buffer(black_box(&app), 160, 50));
    });
    group.finish();
}

/// A 10-minute `/joint_states` recording at 500 Hz of two UR5s on one topic (300,000
/// messages, 12 joints each, names `left_…` and `right_…`), as a zstd MCAP in a temporary
/// file, made once.
fn ros2_bag_file() -> std::path::PathBuf {
    use workcell::input::ros2::mcap_out::{Compression, OutTopic, write_mcap};
    let path = std::env::temp_dir().join(format!("workcell-bench-{}.mcap", std::process::id()));
    let joints = [
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ];
    let names: Vec<String> = ["left_", "right_"]
        .iter()
        .flat_map(|p| joints.iter().map(move |j| format!("{p}{j}")))
        .collect();
    let states = (0..300_000i64)
        .map(|k| {
            let t = k as f64 / 500.0;
            let q = (0..12).map(|j| (t * 0.3 + f64::from(j)).sin()).collect();
            (1_700_000_000_000_000_000 + k * 2_000_000, q)
        })
        .collect();
    let topic = OutTopic {
        topic: "/joint_states".into(),
        joint_names: names,
        states,
    };
    if let Ok(file) = std::fs::File::create(&path) {
        let _ = write_mcap(std::io::BufWriter::new(file), &[topic], Compression::Zstd);
    }
    path
}

/// Loading a bag as a scenario does: one read of the topic, then each robot's joints
/// resampled to period_s = 0.02 s.
fn ros2(c: &mut Criterion) {
    use workcell::input::ros2::JointSpec;
    use workcell::input::ros2::bag::read_bag;
    use workcell::input::ros2::stream::{StreamOptions, sample_joint_states};
    let path = ros2_bag_file();
    let joints: Vec<JointSpec> = [
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ]
    .iter()
    .map(|n| JointSpec {
        name: (*n).into(),
        prismatic: false,
    })
    .collect();
    let mut g = c.benchmark_group("ros2");
    g.sample_size(10);
    g.throughput(Throughput::Elements(300_000));
    g.bench_function(
        BenchmarkId::new("load_joint_states_two_robots", 300_000),
        |b| {
            b.iter(|| {
                let bag = read_bag(black_box(&path), &|t, _| t == "/joint_states").ok();
                let rows: usize = ["left_", "right_"]
                    .iter()
                    .map(|prefix| {
                        let options = StreamOptions {
                            joints: &joints,
                            prefix,
                            period_s: 0.02,
                            from_s: None,
                            to_s: None,
                            max_samples: 1_000_001,
                        };
                        bag.as_ref()
                            .and_then(|b| sample_joint_states(b, "/joint_states", &options).ok())
                            .map_or(0, |s| s.rows.len())
                    })
                    .sum();
                black_box(rows)
            });
        },
    );
    g.finish();
    let _ = std::fs::remove_file(&path);
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = fk, distance, parry, throughput, delay_check, map, exact, plan, sweep_group, frame, robots, holds, ros2
}
criterion_main!(benches);
