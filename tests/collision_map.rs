//! The collision map against brute force, and the searches computed from it against the
//! reference searches (the plain per-delay scalar check of `search::reference`).
//!
//! - every cell's `collides` equals `Tracks::robots_collide`, and `clearance` equals the
//!   minimum of the reference pairs' clearances, bit for bit;
//! - `free_delays` equals checking each delay directly;
//! - blind, heuristic and exact searches equal the reference searches, check counts and trace
//!   included, on every paper scenario with either robot delayed and on random scenarios;
//! - the plan's worst pair at delay 0 and a path's minimum equal a scan of every sample;
//! - all of that for random motions of two Pandas and of two UR5s, whose many volume pairs
//!   the map build drops from its active sets as it finds them free, with each path minimum's
//!   pair checked too;
//! - `workcell map` writes CSV, JSON and PGM and refuses bad `--robots`.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;

use workcell::collision::map::{CollisionMap, MapError};
use workcell::collision::{PairDistance, Tracks};
use workcell::input::scenario::DelayedRobot;
use workcell::input::scenario::{Scenario, parse_scenario};
use workcell::kernel::simd::Isa;
use workcell::plan::analysis::Analysis;
use workcell::plan::search::{self, DelayProblem, reference};
use workcell::plan::sweep::with_base_distance;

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

fn load(path: &Path) -> Scenario {
    Scenario::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The reference clearance of a cell: the minimum over the reference pairs.
fn brute_clearance(tracks: &Tracks, a: usize, i: usize, b: usize, j: usize) -> f64 {
    let (lo, si, hi, sj) = if a < b { (a, i, b, j) } else { (b, j, a, i) };
    tracks
        .pairs_between(lo, si, hi, sj)
        .map(|p| p.clearance_mm())
        .fold(f64::INFINITY, f64::min)
}

fn brute_collides(tracks: &Tracks, a: usize, i: usize, b: usize, j: usize) -> bool {
    let (lo, si, hi, sj) = if a < b { (a, i, b, j) } else { (b, j, a, i) };
    tracks.robots_collide(lo, si, hi, sj)
}

/// Every cell of the map against brute force, and the clearance grids within `grid_mm` of it
/// (`None`: the grids are not checked); returns how many cells collide.
fn check_cells(tracks: &Tracks, map: &CollisionMap, grid_mm: Option<f64>) -> usize {
    let (a, b) = map.robots();
    assert_eq!(map.dims(), (tracks.duration(a) + 1, tracks.duration(b) + 1));
    let mut colliding = 0;
    for i in 0..map.rows() {
        for j in 0..map.cols() {
            let want = brute_collides(tracks, a, i, b, j);
            assert_eq!(map.collides(i, j), want, "cell ({i}, {j}) of {a} vs {b}");
            let c = map.clearance(i, j);
            assert_eq!(
                c.to_bits(),
                brute_clearance(tracks, a, i, b, j).to_bits(),
                "({i}, {j})"
            );
            assert_eq!(c < 0.0, want, "clearance sign at ({i}, {j})");
            let bounds = map.clearance_bounds(i, j);
            assert!(
                bounds.lower_mm <= c && c <= bounds.upper_mm,
                "({i}, {j}): {c} outside {bounds:?}"
            );
            colliding += usize::from(want);
        }
    }
    let Some(tolerance) = grid_mm else {
        return colliding;
    };
    // The SIMD clearance grid (for drawing) agrees with the reference to far below 1e-3 mm.
    let rows: Vec<usize> = (0..map.rows()).collect();
    let cols: Vec<usize> = (0..map.cols()).rev().collect();
    let grid = map.clearance_grid(&rows, &cols);
    assert_eq!(grid.len(), rows.len() * cols.len());
    for (n, g) in grid.iter().enumerate() {
        let (i, j) = (rows[n / cols.len()], cols[n % cols.len()]);
        let c = map.clearance(i, j);
        assert!(
            (g - c).abs() <= tolerance,
            "grid ({i}, {j}): {g} against {c}"
        );
    }
    // The dense kernel (consecutive columns), on every instruction set this CPU has, for the
    // whole map and for a run that starts off the vector boundary and ends inside a vector.
    let all_cols: Vec<usize> = (0..map.cols()).collect();
    let part: Vec<usize> = (map.cols().min(3)..map.cols().saturating_sub(2)).collect();
    for isa in Isa::available() {
        for cols in [&all_cols, &part] {
            let grid = map.clearance_grid_on(isa, &rows, cols);
            assert_eq!(grid.len(), rows.len() * cols.len());
            for (n, g) in grid.iter().enumerate() {
                let (i, j) = (rows[n / cols.len()], cols[n % cols.len()]);
                let c = map.clearance(i, j);
                assert!(
                    (g - c).abs() <= tolerance,
                    "{isa:?} dense grid ({i}, {j}): {g} against {c}"
                );
            }
        }
    }
    colliding
}

/// Free delays of the map against the per-delay reference check, over `0..=max_delay`.
fn check_free_delays(tracks: &Tracks, map: &CollisionMap, max_delay: usize) {
    let (_, b) = map.robots();
    let problem = DelayProblem {
        tracks,
        delayed_robot: b,
    };
    let want = search::exact::intervals((0..=max_delay).map(|d| problem.is_free_reference(d)));
    if tracks.robots() == 2 {
        assert_eq!(
            map.free_delays(max_delay),
            want,
            "map of {:?}",
            map.robots()
        );
    }
    assert_eq!(problem.free_delays(max_delay), want);
    for d in [0, 1, max_delay / 2, max_delay] {
        assert_eq!(
            problem.is_free_direct(d),
            problem.is_free_reference(d),
            "delay {d}"
        );
    }
}

/// Blind, heuristic and exact from the map against the reference searches.
fn check_searches(scenario: &Scenario, tracks: &Tracks) {
    let problem = DelayProblem {
        tracks,
        delayed_robot: scenario.delayed_robot.fixed().unwrap_or(1),
    };
    let max = scenario.max_delay;
    assert_eq!(
        search::exact_search(&problem, max),
        reference::exact_search(&problem, max)
    );
    assert_eq!(
        search::blind_search(&problem, max),
        reference::blind_search(&problem, max)
    );
    assert_eq!(
        search::heuristic_search(&problem, scenario.samples),
        reference::heuristic_search(&problem, scenario.samples)
    );
    assert_eq!(
        search::explain_no_delay(&problem, max),
        reference_explain(&problem, max),
    );
}

/// The worst pair at delay 0 by scanning every sample and pair, as the plan did before.
fn brute_worst(tracks: &Tracks) -> Option<(usize, PairDistance)> {
    let zero = vec![0; tracks.robots()];
    let mut worst: Option<(usize, PairDistance)> = None;
    for k in 0..=tracks.horizon(&zero) {
        for p in tracks.pairs_at(&zero, k) {
            if worst.is_none_or(|(_, w)| p.clearance_mm() < w.clearance_mm()) {
                worst = Some((k, p));
            }
        }
    }
    worst
}

/// `explain_no_delay` as it was, on `Tracks::first_collision`.
fn reference_explain(
    problem: &DelayProblem<'_>,
    max_delay: usize,
) -> Option<search::NoDelayReason> {
    use search::NoDelayReason as R;
    let tracks = problem.tracks;
    let delayed = problem.delayed_robot;
    let (k, pair) = tracks.first_collision(&problem.delays(max_delay))?;
    let other = if pair.a.robot == delayed {
        pair.b.robot
    } else {
        pair.a.robot
    };
    if pair.a.robot != delayed && pair.b.robot != delayed {
        return Some(R::OthersCollide { k, pair });
    }
    let sample = tracks.local_sample(delayed, max_delay, k);
    if k >= tracks.duration(other) {
        return Some(R::EndPoseOnPath {
            resting: other,
            sample,
            pair,
        });
    }
    if k < max_delay {
        return Some(R::StartPoseOnPath {
            moving: other,
            sample: tracks.local_sample(other, 0, k),
            pair,
        });
    }
    Some(R::Other { k, pair })
}

/// The minimum along one delay's path by scanning it.
fn brute_path_minimum(tracks: &Tracks, map: &CollisionMap, d: usize) -> (usize, f64) {
    let (a, b) = map.robots();
    let mut best = (0, f64::INFINITY);
    for (k, (i, j)) in map.path(d).enumerate() {
        let c = brute_clearance(tracks, a, i, b, j);
        if c < best.1 {
            best = (k, c);
        }
    }
    best
}

/// Every map of `tracks` in both orientations: its cells, free delays and path scans against
/// brute force, the grids within `grid_mm` (see [`check_cells`]).
fn check_maps(tracks: &Tracks, max_delay: usize, samples: usize, grid_mm: Option<f64>) {
    for a in 0..tracks.robots() {
        for b in 0..tracks.robots() {
            if a == b {
                continue;
            }
            let map = CollisionMap::new(tracks, a, b).unwrap();
            check_cells(tracks, &map, grid_mm);
            let horizon = tracks.duration(a) + tracks.duration(b) + 2;
            check_free_delays(tracks, &map, max_delay.max(horizon));
            for d in [0, 1, samples / 2, max_delay] {
                let want = brute_path_minimum(tracks, &map, d);
                let got = map.path_min_clearance(d).unwrap();
                assert_eq!((got.k, got.pair.clearance_mm()), want, "path of delay {d}");
                assert_eq!(got.cell, map.path_cell(d, got.k));
                let first = map.path(d).position(|(i, j)| map.collides(i, j));
                assert_eq!(map.first_collision(d), first, "delay {d}");
            }
        }
    }
}

/// Everything above for one scenario.
fn check_scenario(scenario: &Scenario) {
    let tracks = Tracks::new(scenario);
    check_maps(&tracks, scenario.max_delay, scenario.samples, Some(1e-3));
    for delayed in 0..tracks.robots() {
        let mut s = scenario.clone();
        s.delayed_robot = DelayedRobot::Fixed(delayed);
        check_searches(&s, &tracks);
    }
    assert_eq!(
        Analysis::with_tracks(scenario, tracks.clone())
            .as_programmed
            .worst,
        brute_worst(&tracks)
    );
}

#[test]
fn map_and_searches_equal_brute_force_on_every_paper_scenario() {
    for file in paper_files() {
        let scenario = load(&file);
        check_scenario(&scenario);
    }
}

#[test]
fn tracks_hold_the_models_forward_kinematics_bit_for_bit() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/table2.toml");
    let mut long = load(&path);
    // Over 2,000 samples in all, so the tracks run forward kinematics on every core.
    retime(&mut long, &[1_500, 1_200]);
    let mut scenarios: Vec<Scenario> = paper_files().iter().map(|f| load(f)).collect();
    scenarios.push(long);
    for s in &scenarios {
        let tracks = Tracks::new(s);
        for (r, robot) in s.robots.iter().enumerate() {
            assert_eq!(tracks.duration(r), robot.motion.duration());
            for sample in (0..=robot.motion.duration()).step_by(7) {
                let want = robot
                    .model
                    .world_volumes(&robot.world_from_base(), &robot.motion.pose_deg(sample));
                assert_eq!(
                    tracks.volumes_at(r, sample),
                    want.as_slice(),
                    "{} robot {r}",
                    s.name
                );
            }
        }
    }
}

#[test]
fn paper_maps_have_the_papers_delays() {
    // configs/paper/sim1-theta2-plus45.toml: robot 2 delayed, minimum 11 (PAPER.md §5).
    let s =
        load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/sim1-theta2-plus45.toml"));
    let tracks = Tracks::new(&s);
    let map = CollisionMap::new(&tracks, 0, 1).unwrap();
    assert_eq!(map.free_delays(150).first().map(|r| r.0), Some(11));
    assert!(map.is_free(11) && !map.is_free(10));
    // The transposed map is robot 1 delayed; the literal sim1 has no delay for robot 1.
    let literal = load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/sim1.toml"));
    let tracks = Tracks::new(&literal);
    let map = CollisionMap::new(&tracks, 1, 0).unwrap();
    assert_eq!(map.robots(), (1, 0));
    assert_eq!(map.free_delays(150), vec![]);
    assert_eq!(map.transposed().free_delays(150), vec![(2, 150)]);
}

#[test]
fn bad_robot_indices_are_refused() {
    let s = workcell::input::scenario::builtin::default_scenario().unwrap();
    let tracks = Tracks::new(&s);
    assert_eq!(
        CollisionMap::new(&tracks, 0, 2).unwrap_err(),
        MapError::NoSuchRobot {
            robot: 3,
            robots: 2
        }
    );
    assert_eq!(
        CollisionMap::new(&tracks, 1, 1).unwrap_err(),
        MapError::SameRobot(2)
    );
}

#[test]
fn map_of_a_long_motion_matches_the_reference_searches() {
    // T = 400 makes the quadtree decide most cells by bounds, several levels deep.
    let mut s =
        load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/sim1-theta2-plus45.toml"));
    retime(&mut s, &[400, 400]);
    let tracks = Tracks::new(&s);
    let map = CollisionMap::new(&tracks, 0, 1).unwrap();
    let stats = map.stats();
    assert_eq!(stats.cells, 401 * 401);
    assert!(
        stats.free_by_bounds + stats.colliding_by_bounds > stats.cells / 2,
        "{stats:?}"
    );
    let problem = DelayProblem {
        tracks: &tracks,
        delayed_robot: 1,
    };
    let want = reference::exact_search(&problem, 1_200);
    assert_eq!(search::exact_search(&problem, 1_200), want);
    assert_eq!(map.free_delays(1_200), want.free_delays);
    // Spot-check cells along and beside the boundary of the colliding region.
    let d = want.delay.unwrap();
    for (i, j) in map.path(d - 1).chain(map.path(d)).step_by(3) {
        assert_eq!(
            map.collides(i, j),
            brute_collides(&tracks, 0, i, 1, j),
            "({i}, {j})"
        );
    }
}

#[test]
fn dense_grid_across_tiles_and_in_both_orientations() {
    // T = 9,000: more than one tile of 1,024 blocks of eight samples, so a row is swept in two
    // tiles; a few rows only, so that the test stays cheap. Robot 2 as the rows exercises the
    // transposed orientation (the map's internal rows are always robot 1's samples).
    let mut s = load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/sim1.toml"));
    retime(&mut s, &[9_000, 8_500]);
    let tracks = Tracks::new(&s);
    for (a, b) in [(0, 1), (1, 0)] {
        let map = CollisionMap::new(&tracks, a, b).unwrap();
        let rows = [0, 1, 4_321, map.rows() - 1];
        let runs: [std::ops::Range<usize>; 4] =
            [0..map.cols(), 8_180..8_210, 8_192..map.cols(), 5..13];
        for isa in Isa::available() {
            for run in &runs {
                let cols: Vec<usize> = run.clone().filter(|&j| j < map.cols()).collect();
                let grid = map.clearance_grid_on(isa, &rows, &cols);
                assert_eq!(grid.len(), rows.len() * cols.len());
                for (n, g) in grid.iter().enumerate() {
                    let (i, j) = (rows[n / cols.len()], cols[n % cols.len()]);
                    if n % 7 != 0 && cols.len() > 100 {
                        continue;
                    }
                    let want = brute_clearance(&tracks, a, i, b, j);
                    assert!(
                        (g - want).abs() <= 1e-6,
                        "{isa:?} map {a}→{b} ({i}, {j}): {g} against {want}"
                    );
                }
            }
        }
    }
}

/// Every motion replaced by a rest-to-rest cubic over its own number of samples.
fn retime(s: &mut Scenario, samples: &[usize]) {
    for (robot, &t) in s.robots.iter_mut().zip(samples) {
        robot.motion = robot.motion.rest_to_rest_over(t);
    }
    s.samples = samples.iter().copied().max().unwrap_or(1);
    s.max_delay = 3 * s.samples;
}

#[test]
fn robots_with_different_durations_and_touching_volumes() {
    // Different T per robot exercise the last row and column of the map.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/table1-bases-1700.toml");
    for durations in [[23, 41], [41, 23], [9, 64], [1, 17], [0, 5]] {
        let mut s = load(&path);
        retime(&mut s, &durations);
        check_scenario(&s);
    }
    // A margin that makes the closest pair touch exactly: not a collision (strict <).
    let s = with_base_distance(&load(&path), 2_200.0).unwrap();
    let tracks = Tracks::new(&s);
    let (k, worst) = Analysis::with_tracks(&s, tracks.clone())
        .as_programmed
        .worst
        .unwrap();
    let zero = [0, 0];
    let radius = |id: workcell::collision::VolumeId| {
        tracks.volumes_at(id.robot, tracks.local_sample(id.robot, 0, k))[id.volume].radius()
    };
    let radii = radius(worst.a) + radius(worst.b);
    let mut margin = worst.distance_mm - radii;
    for _ in 0..8 {
        if radii + margin == worst.distance_mm {
            break;
        }
        margin = if radii + margin < worst.distance_mm {
            margin.next_up()
        } else {
            margin.next_down()
        };
    }
    let mut touching = s.clone();
    touching.margin_mm = margin;
    let t = Tracks::new(&touching);
    let pair = t
        .pairs_at(&zero, k)
        .into_iter()
        .find(|p| p.a == worst.a && p.b == worst.b)
        .unwrap();
    assert_eq!(
        pair.distance_mm, pair.threshold_mm,
        "set-up: the pair touches"
    );
    check_scenario(&touching);
    touching.margin_mm = margin.next_up();
    check_scenario(&touching);
}

#[test]
fn three_robots_intersect_their_maps() {
    // A third arm beside robot 2 of simulation 1, with its own motion.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/sim1-theta2-plus45.toml");
    let mut s = load(&path);
    let mut third = s.robots[1].clone();
    third.name = "robot 3".into();
    third.base_mm = nalgebra::Vector3::new(1_300.0, 0.0, 0.0);
    third.base_yaw_deg = 180.0;
    s.robots.push(third);
    retime(&mut s, &[50, 37, 44]);
    check_scenario(&s);
    // And with the two undelayed robots colliding with each other: nothing is free.
    let mut crowded = s.clone();
    // Robot 3 becomes a copy of robot 1: identical start poses collide.
    crowded.robots[2] = crowded.robots[0].clone();
    crowded.robots[2].name = "robot 3".into();
    crowded.delayed_robot = DelayedRobot::Fixed(1);
    let tracks = Tracks::new(&crowded);
    let problem = DelayProblem {
        tracks: &tracks,
        delayed_robot: 1,
    };
    assert!(!problem.others_clear());
    assert_eq!(search::exact_search(&problem, 150).free_delays, vec![]);
    check_scenario(&crowded);
}

#[test]
fn absurd_coordinates_fall_back_to_the_reference() {
    // Bases 1e120 mm out: the fast kernels step aside and every cell is the reference's.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/sim1.toml");
    let mut s = load(&path);
    for r in &mut s.robots {
        r.base_mm.x += 1e120;
    }
    retime(&mut s, &[20, 20]);
    check_scenario(&s);
}

// ---------------------------------------------------------------------------------------------
// Random scenarios
// ---------------------------------------------------------------------------------------------

#[path = "common/random_scenario.rs"]
mod random_scenario;

use random_scenario::{Cell, cell};

fn scenario(c: &Cell) -> Scenario {
    let mut s = parse_scenario(Path::new("random.toml"), &random_scenario::toml(c)).unwrap();
    retime(&mut s, &c.samples);
    s
}

proptest! {
    // Each case checks every cell and every delay up to 3T against brute force: a few
    // milliseconds at T ≤ 24 in the dev profile.
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn random_maps_equal_brute_force(c in cell()) {
        check_scenario(&scenario(&c));
    }
}

// ---------------------------------------------------------------------------------------------
// Random URDF arms: many volumes per robot (the build's active sets)
// ---------------------------------------------------------------------------------------------

/// Two shipped URDF arms of one kind (`panda`: 11 volumes each, 121 pairs; `ur5`), bases
/// `distance_mm` apart along x, facing each other, each moving between two poses drawn as
/// fractions of its joint ranges, over `samples` samples each.
fn urdf_pair(
    model: &str,
    samples: [usize; 2],
    margin_mm: f64,
    distance_mm: f64,
    yaw_deg: [f64; 2],
    fractions: &[[Vec<f64>; 2]; 2],
) -> Scenario {
    let joints = workcell::input::model::builtin::builtin_model(model)
        .unwrap()
        .unwrap()
        .joints;
    let pose = |f: &[f64]| -> String {
        let deg: Vec<String> = joints
            .iter()
            .zip(f)
            .map(|(j, &t)| {
                format!(
                    "{:?}",
                    j.range_deg[0] + t * (j.range_deg[1] - j.range_deg[0])
                )
            })
            .collect();
        format!("[{}]", deg.join(", "))
    };
    let mut text = format!("name = \"random {model}\"\nsamples = 10\nmargin_mm = {margin_mm:?}\n");
    for r in 0..2 {
        text.push_str(&format!(
            "\n[[robot]]\nname = \"{model} {}\"\nmodel = \"{model}\"\nbase_mm = [{:?}, 0.0, 0.0]\n\
             base_yaw_deg = {:?}\n[robot.motion]\nkind = \"cubic\"\nfrom_deg = {}\nto_deg = {}\n",
            r + 1,
            if r == 0 { 0.0 } else { distance_mm },
            yaw_deg[r],
            pose(&fractions[r][0]),
            pose(&fractions[r][1]),
        ));
    }
    let mut s = parse_scenario(Path::new("random.toml"), &text).unwrap();
    retime(&mut s, &samples);
    s
}

/// A path's minimum names the pair a scan of every pair of its cell finds first.
fn check_path_pairs(tracks: &Tracks, map: &CollisionMap) {
    let (a, b) = map.robots();
    for d in [0, 3, map.cols() / 2, map.rows() + map.cols()] {
        let got = map.path_min_clearance(d).unwrap();
        let (i, j) = got.cell;
        let (lo, si, hi, sj) = if a < b { (a, i, b, j) } else { (b, j, a, i) };
        let want = tracks
            .pairs_between(lo, si, hi, sj)
            .reduce(|best, p| {
                if p.clearance_mm() < best.clearance_mm() {
                    p
                } else {
                    best
                }
            })
            .unwrap();
        assert_eq!(got.pair, want, "delay {d}");
    }
}

fn fractions(joints: usize) -> impl Strategy<Value = [[Vec<f64>; 2]; 2]> {
    let pose = move || proptest::collection::vec(0.0..=1.0_f64, joints);
    [[pose(), pose()], [pose(), pose()]]
}

proptest! {
    // Each case checks every cell of maps of up to 81 × 81 cells, both orientations, and
    // every delay, against brute force over every volume pair.
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// The map of two Pandas (121 volume pairs, most of them dropped from the active sets
    /// near the top of the tree) equals brute force: every cell's decision, its clearance bit
    /// for bit and inside the map's bounds, the grids, every delay, each path's minimum and pair.
    #[test]
    fn random_panda_maps_equal_brute_force(
        samples in [8_usize..=80, 8_usize..=80],
        margin_mm in 0.0..60.0_f64,
        distance_mm in 300.0..1400.0_f64,
        yaw_deg in [-180.0..180.0_f64, -180.0..180.0_f64],
        f in fractions(7),
    ) {
        let s = urdf_pair("panda", samples, margin_mm, distance_mm, yaw_deg, &f);
        let tracks = Tracks::new(&s);
        check_maps(&tracks, s.max_delay, s.samples, Some(1e-3));
        for (a, b) in [(0, 1), (1, 0)] {
            check_path_pairs(&tracks, &CollisionMap::new(&tracks, a, b).unwrap());
        }
    }

    /// The same for two UR5s.
    #[test]
    fn random_ur5_maps_equal_brute_force(
        samples in [8_usize..=80, 8_usize..=80],
        margin_mm in 0.0..60.0_f64,
        distance_mm in 300.0..1400.0_f64,
        yaw_deg in [-180.0..180.0_f64, -180.0..180.0_f64],
        f in fractions(6),
    ) {
        let s = urdf_pair("ur5", samples, margin_mm, distance_mm, yaw_deg, &f);
        let tracks = Tracks::new(&s);
        check_maps(&tracks, s.max_delay, s.samples, Some(1e-3));
        for (a, b) in [(0, 1), (1, 0)] {
            check_path_pairs(&tracks, &CollisionMap::new(&tracks, a, b).unwrap());
        }
    }
}

// ---------------------------------------------------------------------------------------------
// workcell map
// ---------------------------------------------------------------------------------------------

fn workcell(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(args)
        .output()
        .unwrap()
}

fn paper_path(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs/paper")
        .join(name)
        .display()
        .to_string()
}

#[test]
fn map_csv_has_one_row_per_sample_of_a_and_the_reference_clearances() {
    let out = workcell(&["map", &paper_path("sim1.toml"), "--csv"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // A header, then rows i = 0..=50.
    assert_eq!(lines.len(), 52, "{}", &text[..200.min(text.len())]);
    assert!(lines[0].starts_with("i\\j,0,1,2"), "{}", lines[0]);
    let s = load(Path::new(&paper_path("sim1.toml")));
    let tracks = Tracks::new(&s);
    for (i, line) in lines.iter().skip(1).enumerate().step_by(7) {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), 52);
        assert_eq!(cells[0], i.to_string());
        for (j, value) in cells.iter().skip(1).enumerate().step_by(5) {
            let want = brute_clearance(&tracks, 0, i, 1, j);
            assert_eq!(*value, format!("{want:.3}"), "({i}, {j})");
        }
    }
}

#[test]
fn map_json_has_dims_robots_matrix_and_free_delays() {
    let out = workcell(&["map", &paper_path("table2.toml"), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = load(Path::new(&paper_path("table2.toml")));
    let delayed = s.delayed_robot.fixed().unwrap();
    let partner = 1 - delayed;
    assert_eq!(v["rows"], 51);
    assert_eq!(v["cols"], 51);
    assert_eq!(v["robots"]["a"]["index"], partner + 1);
    assert_eq!(v["robots"]["b"]["index"], delayed + 1);
    assert_eq!(v["robots"]["b"]["name"], s.robots[delayed].name.as_str());
    let matrix = v["clearance_mm"].as_array().unwrap();
    assert_eq!(matrix.len(), 51);
    assert_eq!(matrix[0].as_array().unwrap().len(), 51);
    let tracks = Tracks::new(&s);
    let problem = DelayProblem {
        tracks: &tracks,
        delayed_robot: delayed,
    };
    let want = reference::exact_search(&problem, s.max_delay).free_delays;
    let got: Vec<(usize, usize)> = serde_json::from_value(v["free_delays"].clone()).unwrap();
    assert_eq!(got, want);
    let c = matrix[20][30].as_f64().unwrap();
    assert!((c - brute_clearance(&tracks, partner, 20, delayed, 30)).abs() < 1e-9);
}

#[test]
fn map_pgm_is_a_binary_greyscale_image_with_black_collisions() {
    let out = workcell(&["map", &paper_path("sim1.toml"), "--pgm", "--robots", "1,2"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = out.stdout;
    let header = b"P5\n51 51\n255\n";
    assert!(bytes.starts_with(header), "{:?}", &bytes[..16]);
    let pixels = &bytes[header.len()..];
    assert_eq!(pixels.len(), 51 * 51);
    let s = load(Path::new(&paper_path("sim1.toml")));
    let tracks = Tracks::new(&s);
    for i in 0..51 {
        for j in 0..51 {
            let collides = brute_collides(&tracks, 0, i, 1, j);
            let p = pixels[i * 51 + j];
            assert_eq!(p == 0, collides, "({i}, {j}) = {p}");
        }
    }
}

#[test]
fn map_with_robots_by_name_and_bad_robots_exit_2() {
    let file = paper_path("sim1.toml");
    let ok = workcell(&["map", &file, "--csv", "--robots", "robot 2,robot 1"]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    for bad in ["1,1", "1,3", "0,1", "1", "robot 9,1", "1,2,3"] {
        let out = workcell(&["map", &file, "--csv", "--robots", bad]);
        assert_eq!(out.status.code(), Some(2), "--robots {bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--robots"), "--robots {bad}: {err}");
    }
}

// ---------------------------------------------------------------------------------------------
// Hand-made hard cases for the vector kernels
// ---------------------------------------------------------------------------------------------

#[path = "common/synthetic.rs"]
mod synthetic;

fn synthetic_tracks(
    a: &[Vec<synthetic::Shape>],
    b: &[Vec<synthetic::Shape>],
    margin_mm: f64,
) -> Tracks {
    use workcell::kernel::geometry::{Capsule, Segment, Sphere, Volume};
    let p = nalgebra::Point3::from;
    let volumes = |r: &[Vec<synthetic::Shape>]| -> Vec<Vec<Volume>> {
        r.iter()
            .map(|sample| {
                sample
                    .iter()
                    .map(|&s| match s {
                        synthetic::Shape::Capsule(x, y, r) => {
                            Capsule::new(Segment::new(p(x), p(y)), r).into()
                        }
                        synthetic::Shape::Sphere(c, r) => Sphere::new(p(c), r).into(),
                    })
                    .collect()
            })
            .collect()
    };
    Tracks::from_volumes(vec![volumes(a), volumes(b)], margin_mm)
}

#[test]
fn near_parallel_and_zero_length_axes_on_the_threshold_equal_brute_force() {
    // Axes within 1e-6 rad of parallel on both sides of the kernels' near-parallel rule,
    // parallel and anti-parallel, zero-length, at offsets in and around the band; then with a
    // margin that puts one near-parallel cell exactly on its threshold, and one ulp above.
    let (a, b) = (synthetic::robot_a(), synthetic::robot_b());
    let nominal = synthetic_tracks(&a, &b, 0.0);
    let (i, j) = (6, 16);
    let pair = nominal.pairs_between(0, i, 1, j).next().unwrap();
    let touching = synthetic::touching_margin(pair.distance_mm, 20.0).unwrap();
    let exact = synthetic_tracks(&a, &b, touching);
    let on = exact.pairs_between(0, i, 1, j).next().unwrap();
    assert_eq!(on.distance_mm, on.threshold_mm, "set-up: the pair touches");
    for margin in [0.0, touching, touching.next_up(), touching.next_down()] {
        let tracks = synthetic_tracks(&a, &b, margin);
        // The near-parallel clearances may be over by up to 800 mm·1e-6 rad: the grid is held
        // to 1e-3 mm as everywhere else.
        check_maps(&tracks, 60, 27, Some(1e-3));
    }
}

#[test]
fn coordinates_near_the_fast_path_limit_equal_brute_force() {
    // The same scene scaled by 1e46 and moved 2e49 mm out: below the fast path's 1e50 mm, so
    // the vector kernels decide, with a band that scales with the scene. (The grids' error
    // scales too, so only the decisions are checked.)
    let a = synthetic::scaled(&synthetic::robot_a(), 1e46, 2e49);
    let b = synthetic::scaled(&synthetic::robot_b(), 1e46, 2e49);
    let tracks = synthetic_tracks(&a, &b, 0.0);
    let map = CollisionMap::new(&tracks, 0, 1).unwrap();
    assert!(map.stats().by_kernel > 0, "{:?}", map.stats());
    check_maps(&tracks, 60, 27, None);
}

/// The kernel's clearance timeline against the scalar reference: within the band everywhere,
/// and the same sign (collides or not) at every sample, on every paper scenario at several
/// delays of each robot.
#[test]
fn the_fast_clearance_timeline_agrees_with_the_reference() {
    for file in paper_files() {
        let s = load(&file);
        let tracks = Tracks::new(&s);
        for robot in 0..2 {
            for d in [0, 3, 11, 40, 160] {
                let mut delays = vec![0, 0];
                delays[robot] = d;
                let fast = workcell::collision::timeline::clearance_timeline(&tracks, &delays);
                let slow = tracks.clearance_timeline(&delays);
                assert_eq!(fast.len(), slow.len(), "{}", file.display());
                for (k, (a, b)) in fast.iter().zip(&slow).enumerate() {
                    assert_eq!(
                        *a < 0.0,
                        *b < 0.0,
                        "{} {delays:?} k {k}: {a} vs {b}",
                        file.display()
                    );
                    assert!(
                        (a - b).abs() < 1e-6 * 5_000.0,
                        "{} k {k}: {a} vs {b}",
                        file.display()
                    );
                }
            }
        }
    }
}
