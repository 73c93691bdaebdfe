//! The map build and the path scans on every instruction set this CPU has, against the scalar
//! f64 reference, cell by cell: `Tracks::cell_collides` for every decision,
//! `Tracks::cell_clearance` inside every block's bounds, a plain scan for the path scans'
//! first collision and minimum and for every delay's answer from the map's summaries (what the
//! searches read), and `Tracks::collides` for whole delays.
//!
//! Scenes: the paper scenarios, motions of different durations, random scenarios (the
//! strategy of `tests/common/random_scenario.rs`), a long motion whose dense rows span two
//! tiles, and the hand-made hard cases of `tests/common/synthetic.rs` (axes near parallel on
//! both sides of the near-parallel rule, zero-length axes, cells exactly on a threshold, and
//! coordinates near the fast path's limit), with a regression test for the rule's slack.

#[path = "../../../tests/common/random_scenario.rs"]
mod random_scenario;
#[path = "../../../tests/common/synthetic.rs"]
mod synthetic;

use std::path::{Path, PathBuf};

use proptest::prelude::*;

use crate::collision::map::build::{MapCore, MapStats};
use crate::collision::map::decided::Kind;
use crate::collision::map::summary::free_intervals;
use crate::collision::path::PairPath;
use crate::collision::rules::{Rules, Side, Splat, seg};
use crate::collision::soa::VolumeTrack;
use crate::collision::{PairDistance, Tracks};
use crate::input::scenario::{Scenario, parse_scenario};
use crate::kernel::geometry::lanes::seg_seg_line;
use crate::kernel::geometry::{Capsule, Segment, Sphere, Volume, axis_distance};
use crate::kernel::simd::{Isa, Lanes, Op, dispatch_on};

use synthetic::Shape;

fn paper_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 6, "{files:?}");
    files
}

fn load(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs/paper")
        .join(name);
    Scenario::load(&path).unwrap()
}

/// Every motion replaced by a rest-to-rest cubic over its own number of samples.
fn retime(s: &mut Scenario, samples: &[usize]) {
    for (robot, &t) in s.robots.iter_mut().zip(samples) {
        robot.motion = robot.motion.rest_to_rest_over(t);
    }
    s.samples = samples.iter().copied().max().unwrap_or(1);
    s.max_delay = 3 * s.samples;
}

/// Checks every cell of the map of `lo < hi` built on `isa`: the rectangles tile the map
/// exactly once, every decision is the reference's, and every clearance lies inside its
/// block's bounds. `every` > 1 checks only every `every`-th cell of blocks decided whole (the
/// kernel's leaves are always checked in full).
fn check_core(data: &Tracks, lo: usize, hi: usize, isa: Isa, every: usize) -> MapCore {
    let core = MapCore::build_on(isa, data, lo, hi);
    let (rows, cols) = (core.rows, core.cols);
    assert_eq!((rows, cols), (data.duration(lo) + 1, data.duration(hi) + 1));
    let mut covered = vec![0_u8; rows * cols];
    let mut n = 0_usize;
    for d in &core.decided {
        assert!(
            d.i0 < d.i1 && d.i1 <= rows && d.j0 < d.j1 && d.j1 <= cols,
            "{d:?}"
        );
        let leaf = matches!(d.kind, Kind::Leaf(_));
        // A block decided whole by its bounds says so by their sign.
        match d.kind {
            Kind::Free => assert!(d.lower >= 0.0, "{isa:?}: free block {d:?}"),
            Kind::Collide => assert!(d.upper < 0.0, "{isa:?}: colliding block {d:?}"),
            Kind::Leaf(_) => {}
        }
        for i in d.i0..d.i1 {
            for j in d.j0..d.j1 {
                covered[i * cols + j] += 1;
                n += 1;
                if !leaf && !n.is_multiple_of(every) && i != d.i0 && j != d.j0 {
                    continue;
                }
                let want = data.cell_collides(lo, i, hi, j);
                assert_eq!(
                    d.collides(i, j),
                    want,
                    "{isa:?}: cell ({i}, {j}) of {lo} vs {hi}, in {d:?}"
                );
                let c = data.cell_clearance(lo, i, hi, j);
                assert!(
                    d.lower <= c && c <= d.upper,
                    "{isa:?}: ({i}, {j}) clearance {c} outside {d:?}"
                );
            }
        }
    }
    assert!(covered.iter().all(|&c| c == 1), "{isa:?}: not a tiling");
    core
}

/// The reference's first colliding global sample of a path.
fn brute_first(data: &Tracks, p: &PairPath) -> Option<usize> {
    (0..=p.horizon).find(|&k| {
        let (i, j) = p.cell(data, k);
        data.cell_collides(p.ra, i, p.rb, j)
    })
}

/// The reference's minimum along a path: earliest sample, then first pair, win ties.
fn brute_minimum(data: &Tracks, p: &PairPath) -> Option<(usize, PairDistance)> {
    let mut best: Option<(usize, PairDistance)> = None;
    for k in 0..=p.horizon {
        let (i, j) = p.cell(data, k);
        for q in data.pairs_between(p.ra, i, p.rb, j) {
            if best.is_none_or(|(_, b)| q.clearance_mm() < b.clearance_mm()) {
                best = Some((k, q));
            }
        }
    }
    best
}

/// The path scans of every robot pair (in both orders) under each pair of delays, on `isa`.
fn check_paths(tracks: &Tracks, isa: Isa, delays: &[usize]) {
    let data = &tracks;
    for ra in 0..data.robots() {
        for rb in 0..data.robots() {
            if ra == rb {
                continue;
            }
            for &da in delays {
                for &db in delays {
                    let p = PairPath::new(data, ra, da, rb, db);
                    let first = p.first_collision_on(isa, data);
                    assert_eq!(
                        first,
                        brute_first(data, &p),
                        "{isa:?}: first collision of {ra}+{da} vs {rb}+{db}"
                    );
                    if data.robots() == 2 {
                        let mut d = [0, 0];
                        (d[ra], d[rb]) = (da, db);
                        assert_eq!(first.is_some(), tracks.collides(&d), "{isa:?}: {d:?}");
                    }
                    assert_eq!(
                        p.minimum_on(isa, data),
                        brute_minimum(data, &p),
                        "{isa:?}: minimum of {ra}+{da} vs {rb}+{db}"
                    );
                }
            }
        }
    }
}

/// Delays that cover waiting for none, one, half, all and more of the longest motion.
fn delays(tracks: &Tracks) -> Vec<usize> {
    let t = (0..tracks.robots())
        .map(|r| tracks.duration(r))
        .max()
        .unwrap_or(0);
    let mut d = vec![0, 1, 7, t / 2, t, t + 3];
    d.sort_unstable();
    d.dedup();
    d
}

/// Every map and every path scan of `tracks` on every instruction set, and every delay's
/// answer from each map's summaries against the reference scan of that delay's path (what the
/// searches read); the summed stats of the maps on the best instruction set.
fn check_everywhere(tracks: &Tracks) -> MapStats {
    let data = &tracks;
    let mut total = MapStats::default();
    // Per robot pair, whether delaying the second (then the first) by d is free, by the
    // reference: no colliding cell along the path.
    let mut free = Vec::new();
    for lo in 0..data.robots() {
        for hi in lo + 1..data.robots() {
            let max = 2 * (data.duration(lo) + data.duration(hi)) + 2;
            let by = |da: usize, db: usize| {
                brute_first(data, &PairPath::new(data, lo, da, hi, db)).is_none()
            };
            let column: Vec<bool> = (0..=max).map(|d| by(0, d)).collect();
            let row: Vec<bool> = (0..=max).map(|d| by(d, 0)).collect();
            free.push((lo, hi, column, row));
        }
    }
    for isa in Isa::available() {
        for (lo, hi, column, row) in &free {
            let core = check_core(data, *lo, *hi, isa, 1);
            for (d, (&c, &r)) in column.iter().zip(row).enumerate() {
                assert_eq!(
                    core.summary.column_delay_free(d),
                    c,
                    "{isa:?} {lo}-{hi} d {d}"
                );
                assert_eq!(core.summary.row_delay_free(d), r, "{isa:?} {hi}-{lo} d {d}");
            }
            if isa == Isa::best() {
                total.cells += core.stats.cells;
                total.by_kernel += core.stats.by_kernel;
                total.by_reference += core.stats.by_reference;
            }
        }
        check_paths(tracks, isa, &delays(tracks));
    }
    total
}

#[test]
fn every_paper_scenario_on_every_instruction_set() {
    for file in paper_files() {
        let s = Scenario::load(&file).unwrap();
        check_everywhere(&Tracks::new(&s));
    }
}

#[test]
fn motions_of_different_durations_on_every_instruction_set() {
    for durations in [[23, 41], [41, 23], [9, 64], [1, 17], [0, 5], [130, 70]] {
        let mut s = load("table1-bases-1700.toml");
        retime(&mut s, &durations);
        check_everywhere(&Tracks::new(&s));
    }
}

#[test]
fn three_robots_on_every_instruction_set() {
    let mut s = load("sim1-theta2-plus45.toml");
    let mut third = s.robots[1].clone();
    third.name = "robot 3".into();
    third.base_mm = nalgebra::Vector3::new(1_300.0, 0.0, 0.0);
    s.robots.push(third);
    retime(&mut s, &[50, 37, 44]);
    check_everywhere(&Tracks::new(&s));
}

#[test]
fn shipped_urdf_pairs_on_every_instruction_set() {
    // Two Pandas (121 volume pairs) and two UR5s: most pairs leave the active sets near the
    // top of the tree, the rest decide the leaves near the contact.
    for file in ["panda-pair.toml", "ur5-pair.toml"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("configs")
            .join(file);
        let mut s = Scenario::load(&path).unwrap();
        retime(&mut s, &[120, 97]);
        let stats = check_everywhere(&Tracks::new(&s));
        assert!(stats.by_kernel > 0, "{file}: {stats:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn random_scenarios_on_every_instruction_set(c in random_scenario::cell()) {
        let mut s = parse_scenario(Path::new("random.toml"), &random_scenario::toml(&c)).unwrap();
        retime(&mut s, &c.samples);
        check_everywhere(&Tracks::new(&s));
    }
}

#[test]
fn panda_pair_on_the_parallel_frontier_on_every_instruction_set() {
    // T = 600 and 560: over the cells that go to rayon, so the frontier hands each subtree its
    // active set. Blocks decided whole are spot-checked; every leaf in full. Every delay's
    // answer from the summaries is the same on every instruction set, and a few against a
    // scan of their paths.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/panda-pair.toml");
    let mut s = Scenario::load(&path).unwrap();
    retime(&mut s, &[600, 560]);
    let tracks = Tracks::new(&s);
    let data = &tracks;
    let mut free = Vec::new();
    for isa in Isa::available() {
        let core = check_core(data, 0, 1, isa, 97);
        assert!(core.rows * core.cols >= 1 << 18);
        let stats = core.stats;
        assert!(stats.by_kernel > 0 && stats.free_by_bounds > 0, "{stats:?}");
        free.push(free_intervals(1_800, |d| core.summary.column_delay_free(d)));
        for d in [0, 1, 150, 300, 600] {
            let p = PairPath::new(data, 0, 0, 1, d);
            assert_eq!(
                core.summary.column_delay_free(d),
                brute_first(data, &p).is_none(),
                "{isa:?} delay {d}"
            );
        }
    }
    assert!(free.windows(2).all(|w| w[0] == w[1]));
}

#[test]
fn long_motion_across_two_tiles_on_every_instruction_set() {
    // T = 9,000 and 8,500: deep trees, parallel subtrees on the rayon frontier, and rows of
    // more than one dense tile. Blocks decided whole are spot-checked; every leaf in full.
    let mut s = load("sim1.toml");
    retime(&mut s, &[9_000, 8_500]);
    let tracks = Tracks::new(&s);
    let data = &tracks;
    let mut free = Vec::new();
    for isa in Isa::available() {
        let core = check_core(data, 0, 1, isa, 4_099);
        let stats = core.stats;
        assert!(stats.by_kernel > 0 && stats.free_by_bounds > 0, "{stats:?}");
        free.push(free_intervals(27_000, |d| {
            core.summary.column_delay_free(d)
        }));
        let t = 9_000;
        for isa_delays in [[0, 0], [0, 1], [0, 4_321], [0, t], [3, 0], [t + 17, 0]] {
            let [da, db] = isa_delays;
            let p = PairPath::new(data, 0, da, 1, db);
            assert_eq!(p.first_collision_on(isa, data), brute_first(data, &p));
            assert_eq!(p.minimum_on(isa, data), brute_minimum(data, &p));
        }
    }
    assert!(free.windows(2).all(|w| w[0] == w[1]));
}

/// Tracks from the synthetic shapes, with `margin_mm`.
fn tracks_of(a: &[Vec<Shape>], b: &[Vec<Shape>], margin_mm: f64) -> Tracks {
    let volumes = |r: &[Vec<Shape>]| -> Vec<Vec<Volume>> {
        r.iter()
            .map(|sample| sample.iter().map(|&s| volume(s)).collect())
            .collect()
    };
    Tracks::from_volumes(vec![volumes(a), volumes(b)], margin_mm)
}

fn volume(s: Shape) -> Volume {
    let p = nalgebra::Point3::from;
    match s {
        Shape::Capsule(a, b, r) => Capsule::new(Segment::new(p(a), p(b)), r).into(),
        Shape::Sphere(c, r) => Sphere::new(p(c), r).into(),
    }
}

#[test]
fn near_parallel_zero_length_and_far_out_axes_on_every_instruction_set() {
    let (a, b) = (synthetic::robot_a(), synthetic::robot_b());
    // The margin that puts one near-parallel cell exactly on its threshold.
    let tracks = tracks_of(&a, &b, 0.0);
    let (i, j) = (6, 16); // 9.9e-7 rad in the plane, 6e-4 mm along the axis
    let d = axis_distance(&tracks.volumes_at(0, i)[0], &tracks.volumes_at(1, j)[0]).distance;
    let touching = synthetic::touching_margin(d, 20.0).unwrap();
    for (name, tracks) in [
        ("nominal", tracks),
        ("touching", tracks_of(&a, &b, touching)),
        ("touching + 1 ulp", tracks_of(&a, &b, touching.next_up())),
        (
            "scaled by 1e46 and moved 2e49 mm out",
            tracks_of(
                &synthetic::scaled(&a, 1e46, 2e49),
                &synthetic::scaled(&b, 1e46, 2e49),
                0.0,
            ),
        ),
    ] {
        assert!(tracks.fast(), "{name}: the fast path must be on");
        let stats = check_everywhere(&tracks);
        // The cases sit on the thresholds: the reference decides a good share of the cells.
        assert!(stats.by_reference > stats.cells / 20, "{name}: {stats:?}");
    }
    let pair = |t: &Tracks| {
        t.pairs_between(0, i, 1, j)
            .next()
            .map(|p| (p.distance_mm, p.threshold_mm))
    };
    let exact = tracks_of(&a, &b, touching);
    let (d, threshold) = pair(&exact).unwrap();
    assert_eq!(d, threshold, "set-up: cell ({i}, {j}) touches");
    assert!(!exact.cell_collides(0, i, 1, j));
}

/// One cell as the vector kernel sees it on `isa`: its clearance, decision (collides,
/// unsure), and whether the capsules' stationary point was used.
struct LaneCell<'a> {
    rules: &'a Rules,
    a: &'a [VolumeTrack],
    i: usize,
    b: &'a [VolumeTrack],
    j: usize,
}

impl Op for LaneCell<'_> {
    type Output = (f64, u32, u32, bool);

    fn run<L: Lanes>(self, l: L) -> (f64, u32, u32, bool) {
        let a = Side {
            tracks: self.a,
            fetch: Splat(self.i),
        };
        let b = Side {
            tracks: self.b,
            fetch: Splat(self.j),
        };
        let (collide, unsure) = self.rules.decide(l, a, b);
        let well = match (self.a.first(), self.b.first()) {
            (Some(VolumeTrack::Capsule(p)), Some(VolumeTrack::Capsule(q))) => {
                let line = seg_seg_line(l, &seg(l, p, a.fetch), &seg(l, q, b.fetch));
                l.bits(line.well) & 1 == 1
            }
            _ => false,
        };
        (
            self.rules.clearance(l, a, b)[0],
            collide & 1,
            unsure & 1,
            well,
        )
    }
}

#[test]
fn the_near_parallel_slack_keeps_decisions_exact() {
    let tracks = tracks_of(&synthetic::robot_a(), &synthetic::robot_b(), 0.0);
    let data = &tracks;
    let rules = data.rules(0, 1);
    let (sa, sb) = (&data.geometry.soa[0].volumes, &data.geometry.soa[1].volumes);
    let band = rules.band_mm;
    assert!((4.1e-4..4.3e-4).contains(&band), "band {band}");
    let mut needed = 0;
    for isa in Isa::available() {
        for i in 0..2 * synthetic::ANGLES.len() {
            let a = synthetic::ANGLES[i / 2].abs();
            let sin2 = a.sin().powi(2);
            for j in 0..2 * synthetic::OFFSETS.len() {
                let (lane, collide, unsure, well) = dispatch_on(
                    isa,
                    LaneCell {
                        rules: &rules,
                        a: sa,
                        i,
                        b: sb,
                        j,
                    },
                );
                let reference = data.cell_clearance(0, i, 1, j);
                let want = data.cell_collides(0, i, 1, j);
                // Never certainly wrong: a lane decided by the kernel is the reference's.
                if unsure == 0 {
                    assert_eq!(collide == 1, want, "{isa:?} ({i}, {j})");
                }
                // 1 % from the threshold the rule's side is certain; closer, either is fine.
                if sin2 > 1.01e-12 {
                    assert!(well, "{isa:?} ({i}, {j}) at {a:e} rad");
                } else if sin2 < 0.99e-12 {
                    assert!(!well, "{isa:?} ({i}, {j}) at {a:e} rad");
                }
                if well {
                    // The stationary point: within the documented bound,
                    // 2.2e-10·|r| + 1.1e-9·|d1| (|r| ≤ 801 mm, |d1| = 800 mm).
                    let bound = 2.2e-10 * 801.0 + 1.1e-9 * 800.0;
                    assert!(
                        (lane - reference).abs() <= bound,
                        "{isa:?} ({i}, {j}) at {a:e} rad: {lane} against {reference}"
                    );
                } else {
                    // s* = 0: never under, over by at most min(|d1|, |d2|)·θ.
                    assert!(
                        lane >= reference - 1e-12 && lane <= reference + 800.0 * a + 1e-12,
                        "{isa:?} ({i}, {j}) at {a:e} rad: {lane} against {reference}"
                    );
                    // Where the overestimate carries a colliding cell past the band, only the
                    // slack keeps the kernel from calling it free.
                    if want && lane > band {
                        assert_eq!((collide, unsure), (0, 1), "{isa:?} ({i}, {j})");
                        needed += 1;
                    }
                }
            }
        }
        let core = MapCore::build_on(isa, data, 0, 1);
        for d in &core.decided {
            for i in d.i0..d.i1 {
                for j in d.j0..d.j1 {
                    assert_eq!(
                        d.collides(i, j),
                        data.cell_collides(0, i, 1, j),
                        "({i}, {j})"
                    );
                }
            }
        }
    }
    // At 9.9e-7 rad towards B in the plane (800 mm·θ = 7.92e-4 mm over), offsets 4.5e-4,
    // 6e-4, 7e-4 and 7.9e-4 mm, along the axis and against it; out of the plane (4.75e-4 mm
    // over), 4.5e-4 mm. On every instruction set.
    assert!(
        needed >= 8 * Isa::available().len(),
        "the slack was needed {needed} times"
    );
}
