//! Holds at via points: checked against a brute force over every hold (each via point, every
//! length up to a bound), against the start-delay searches, and by exporting the plan and
//! reading the CSVs back as plain `samples` motions.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;

use workcell::collision::CollisionMap;
use workcell::input::scenario::{Scenario, parse_scenario};
use workcell::plan::analysis::Analysis;
use workcell::report::holds::holds_of;

const BOUND: usize = 15;

fn configs(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs")
        .join(name)
}

/// A robot's own sample at each global sample when it is held `holds[v]` samples at its inner
/// via point `v` (samples `vias[v]`, 0 = the start), then runs on to `t`.
fn timeline(vias: &[usize], holds: &[usize], t: usize) -> Vec<usize> {
    let mut own = Vec::new();
    let mut s = 0;
    for (&v, &h) in vias.iter().zip(holds) {
        while s < v {
            own.push(s);
            s += 1;
        }
        own.extend(std::iter::repeat_n(v, h));
    }
    while s <= t {
        own.push(s);
        s += 1;
    }
    own
}

/// The smallest (makespan, number of holds) over every combination of holds of up to `BOUND`
/// samples at each via point before the end, by walking every global sample.
fn brute_force(map: &CollisionMap, vias_a: &[usize], vias_b: &[usize]) -> Option<(usize, usize)> {
    let (rows, cols) = map.dims();
    let (ta, tb) = (rows - 1, cols - 1);
    let mut best: Option<(usize, usize)> = None;
    let combos = |n: usize| -> Vec<Vec<usize>> {
        let mut out = vec![vec![]];
        for _ in 0..n {
            out = out
                .into_iter()
                .flat_map(|v| {
                    (0..=BOUND).map(move |h| {
                        let mut w = v.clone();
                        w.push(h);
                        w
                    })
                })
                .collect();
        }
        out
    };
    let (ca, cb) = (combos(vias_a.len()), combos(vias_b.len()));
    let timelines_b: Vec<Vec<usize>> = cb.iter().map(|h| timeline(vias_b, h, tb)).collect();
    for ha in &ca {
        let own_a = timeline(vias_a, ha, ta);
        let na = ha.iter().filter(|&&h| h > 0).count();
        for (hb, own_b) in cb.iter().zip(&timelines_b) {
            let n = na + hb.iter().filter(|&&h| h > 0).count();
            let len = own_a.len().max(own_b.len());
            let makespan = len - 1;
            if best.is_some_and(|b| (makespan, n) >= b) {
                continue;
            }
            let free = (0..len).all(|k| {
                let i = own_a.get(k).copied().unwrap_or(ta);
                let j = own_b.get(k).copied().unwrap_or(tb);
                !map.collides(i, j)
            });
            if free {
                best = Some((makespan, n));
            }
        }
    }
    best
}

/// Inner via points (rest samples before the end, one per run).
fn vias(s: &Scenario, r: usize) -> Vec<usize> {
    let m = &s.robots[r].motion;
    let end = m.duration();
    m.via_points()
        .iter()
        .map(|v| v.first)
        .filter(|&v| v < end)
        .collect()
}

fn waist_programme(name: &str, y: f64, from: f64, moves: &[(f64, usize)]) -> String {
    let moves: Vec<String> = moves
        .iter()
        .map(|(t, n)| format!("{{ to_deg = [{t}, 0, 90, 0, 0, 0], samples = {n} }}"))
        .collect();
    format!(
        "[[robot]]\nname = \"{name}\"\nmodel = \"puma560\"\nbase_mm = [0.0, {y}, 0.0]\n\
         [robot.motion]\nkind = \"programme\"\nfrom_deg = [{from}, 0, 90, 0, 0, 0]\n\
         moves = [{}]\n\n",
        moves.join(", ")
    )
}

fn check_against_brute_force(s: &Scenario) {
    let a = Analysis::new(s);
    let h = holds_of(&a).unwrap();
    let map = a.map(0, 1).unwrap();
    let brute = brute_force(&map, &vias(s, 0), &vias(s, 1));
    // The bit grid the holds read is the map, cell for cell.
    let bits = map.collision_bits();
    let (rows, cols) = map.dims();
    for i in 0..rows {
        for j in 0..cols {
            let n = i * cols + j;
            assert_eq!(
                bits[n / 64] & (1 << (n % 64)) != 0,
                map.collides(i, j),
                "({i}, {j})"
            );
        }
    }
    // Never worse than the best start delay (either robot, any delay up to max_delay), which
    // the exact delay search finds independently.
    let delay_makespan = |r: usize, d: Option<usize>| {
        d.map(|d| {
            let other = s.robots[1 - r].motion.duration();
            other.max(s.robots[r].motion.duration() + d)
        })
    };
    let by_waiting = delay_makespan(a.delayed_robot(), a.exact.delay);
    let by_other = a
        .other_robots
        .iter()
        .filter_map(|o| delay_makespan(o.delayed_robot, o.delay))
        .min();
    let start_delay = by_waiting.into_iter().chain(by_other).min();
    assert_eq!(h.start_delay.map(|x| x.2), start_delay);
    if let Some(d) = start_delay {
        assert!(h.makespan().unwrap() <= d);
    }
    // The ideal bound is a lower bound.
    if let Some(m) = h.makespan() {
        assert!(h.ideal_makespan().unwrap() <= m);
    }
    let within = h.holds.iter().all(|x| x.samples <= BOUND);
    match (h.makespan(), brute) {
        (Some(m), Some((bm, bn))) if within => {
            assert_eq!((m, h.holds.len()), (bm, bn));
        }
        (Some(m), Some((bm, _))) => assert!(m <= bm),
        (None, b) => assert_eq!(b, None),
        (Some(_), None) => assert!(!within, "brute force found nothing: {h:?}"),
    }
    // The plan's path is free at every global sample and monotone.
    if let Some(p) = &h.path {
        assert!(p.cells.iter().all(|&(i, j)| !map.collides(i, j)));
        for w in p.cells.windows(2) {
            let (di, dj) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            assert!(di <= 1 && dj <= 1 && di + dj >= 1);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10))]

    #[test]
    fn holds_are_never_worse_than_a_start_delay_and_match_the_brute_force(
        a in (-150_i32..=150, prop::collection::vec((-150_i32..=150, 6_usize..=14), 1..=2)),
        b in (-150_i32..=150, prop::collection::vec((-150_i32..=150, 6_usize..=14), 1..=2)),
    ) {
        let moves = |m: &[(i32, usize)]| -> Vec<(f64, usize)> {
            m.iter().map(|&(t, n)| (f64::from(t), n)).collect()
        };
        let text = format!(
            "name = \"random programmes\"\nmargin_mm = 50.0\n{}{}",
            waist_programme("a", -600.0, f64::from(a.0), &moves(&a.1)),
            waist_programme("b", 600.0, f64::from(b.0), &moves(&b.1)),
        );
        let s = parse_scenario(Path::new("random.toml"), &text).unwrap();
        check_against_brute_force(&s);
    }
}

#[test]
fn the_shipped_pick_and_place_needs_a_hold_and_no_start_delay_works() {
    let s = Scenario::load(&configs("pick-and-place-hold.toml")).unwrap();
    let a = Analysis::new(&s);
    // The delay searches (not the holds) say that no start delay works for either robot.
    assert_eq!(a.exact.delay, None);
    assert!(a.other_robots.iter().all(|o| o.delay.is_none()));
    check_against_brute_force(&s);
    let h = holds_of(&a).unwrap();
    let map = a.map(0, 1).unwrap();
    let (m, n) = brute_force(&map, &vias(&s, 0), &vias(&s, 1)).unwrap();
    assert_eq!((h.makespan(), h.holds.len()), (Some(m), n));
    // The README's worked example.
    assert_eq!((m, n), (27, 1));
}

#[test]
fn the_shipped_holds_beat_the_start_delay() {
    let s = Scenario::load(&configs("holds-beat-delay.toml")).unwrap();
    let a = Analysis::new(&s);
    check_against_brute_force(&s);
    let map = a.map(0, 1).unwrap();
    let (m, _) = brute_force(&map, &vias(&s, 0), &vias(&s, 1)).unwrap();
    // The best start delay: the exact search's minimal delay on top of the delayed robot's T.
    let d = a.exact.delay.unwrap();
    let start = (s.robots[a.delayed_robot()].motion.duration() + d)
        .max(s.robots[1 - a.delayed_robot()].motion.duration());
    assert!(m < start, "holds {m} vs start delay {start}");
    assert_eq!((m, start), (40, 49));
}

fn workcell(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(args)
        .output()
        .unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("workcell-holds-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn exported_csvs_read_back_are_collision_free_with_the_reported_makespan() {
    let dir = temp_dir("export");
    let file = configs("pick-and-place-hold.toml");
    let csv = dir.join("csv");
    let toml = dir.join("retimed.toml");
    let out = workcell(&[
        "export",
        file.to_str().unwrap(),
        "--holds",
        "--csv",
        csv.to_str().unwrap(),
        "--toml",
        toml.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let plan = workcell(&["plan", file.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
    let makespan = v["holds"]["makespan"].as_u64().unwrap() as usize;
    assert_eq!(v["holds"]["start_delay_makespan"], serde_json::Value::Null);
    assert_eq!(v["holds"]["computed"], serde_json::Value::Bool(true));
    // The CSVs, read back as timed logs with no holds.
    let back = String::from(
        "name = \"read back\"\nmargin_mm = 50.0\nperiod_s = 0.02\n\
         [[robot]]\nname = \"left\"\nmodel = \"puma560\"\nbase_mm = [0.0, -600.0, 0.0]\n\
         [robot.motion]\nkind = \"samples\"\ncsv = \"csv/left.csv\"\ntime_column = \"time_s\"\n\
         [[robot]]\nname = \"right\"\nmodel = \"puma560\"\nbase_mm = [0.0, 600.0, 0.0]\n\
         [robot.motion]\nkind = \"samples\"\ncsv = \"csv/right.csv\"\ntime_column = \"time_s\"\n",
    );
    let back_file = dir.join("back.toml");
    std::fs::write(&back_file, back).unwrap();
    let s = Scenario::load(&back_file).unwrap();
    for r in &s.robots {
        assert_eq!(r.motion.duration(), makespan);
    }
    // A sample of the extra column `sample` is ignored, with a warning, and nothing resampled.
    assert!(s.load_warnings.iter().all(|w| !w.contains("resampled")));
    let a = Analysis::new(&s);
    assert!(a.as_programmed.collision_free);
    // The retimed scenario: programmes with the wait inserted, collision-free as programmed.
    let retimed = Scenario::load(&toml).unwrap();
    let a = Analysis::new(&retimed);
    assert!(a.as_programmed.collision_free);
    assert_eq!(retimed.longest_motion(), makespan);
    // The original's comments are kept.
    let text = std::fs::read_to_string(&toml).unwrap();
    assert!(
        text.contains("# to the pick") && text.contains("{ wait = 7 }"),
        "{text}"
    );
    // Nothing is overwritten.
    let again = workcell(&[
        "export",
        file.to_str().unwrap(),
        "--delay",
        "3",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("already exists"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn when_nothing_works_it_says_who_blocks_whom_and_which_volumes() {
    // Right ends at waist -45, on left's way back to 60: no hold can help, since a finished
    // robot stays at its end pose.
    let text = format!(
        "name = \"blocked\"\nmargin_mm = 50.0\n{}{}",
        waist_programme("left", -600.0, 45.0, &[(-150.0, 10), (60.0, 15)]),
        waist_programme("right", 600.0, 105.0, &[(-45.0, 15), (-45.0, 10)]),
    );
    let s = parse_scenario(Path::new("blocked.toml"), &text).unwrap();
    check_against_brute_force(&s);
    let a = Analysis::new(&s);
    let map = a.map(0, 1).unwrap();
    assert_eq!(brute_force(&map, &vias(&s, 0), &vias(&s, 1)), None);
    let report = workcell::report::holds::holds_report(&a).unwrap();
    assert_eq!(report.makespan, None);
    assert_eq!(report.start_delay_makespan, None);
    let why = report.blocked.unwrap();
    assert!(why.contains("left") && why.contains("right"), "{why}");
    assert!(why.contains("finished") && why.contains("links"), "{why}");
}

#[test]
fn a_map_too_large_for_the_holds_says_not_computed_rather_than_nothing_works() {
    let dir = std::env::temp_dir().join(format!("workcell-holds-big-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // Two robots 3 m apart, each turning its waist 10° out and back over 8,100 samples: the
    // map has 8,101² > 64 M cells, and delay 0 is plainly free (makespan T = 8,100).
    let robot = |name: &str, y: f64| {
        format!(
            "[[robot]]\nname = \"{name}\"\nmodel = \"puma560\"\nbase_mm = [0.0, {y}, 0.0]\n\
             [robot.motion]\nkind = \"programme\"\nfrom_deg = [0, 0, 0, 0, 0, 0]\n\
             moves = [{{ to_deg = [10, 0, 0, 0, 0, 0], samples = 4050 }}, \
             {{ to_deg = [0, 0, 0, 0, 0, 0], samples = 4050 }}]\n"
        )
    };
    let text = format!(
        "name = \"big\"\nmargin_mm = 50.0\n{}{}",
        robot("a", -1500.0),
        robot("b", 1500.0)
    );
    let file = dir.join("big.toml");
    std::fs::write(&file, text).unwrap();
    let plan = workcell(&["plan", file.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
    assert_eq!(v["holds"]["computed"], serde_json::Value::Bool(false));
    assert_eq!(v["holds"]["makespan"], serde_json::Value::Null);
    assert_eq!(v["holds"]["start_delay_makespan"].as_u64(), Some(8100));
    let text = workcell(&["plan", file.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("holds: not computed"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A random map: `blocks` rectangles of collisions plus scattered cells.
fn random_grid(
    rows: usize,
    cols: usize,
    blocks: &[(usize, usize, usize, usize)],
    scatter: &[(usize, usize)],
) -> Vec<bool> {
    let mut g = vec![false; rows * cols];
    for &(i, j, h, w) in blocks {
        for x in i % rows..(i % rows + h).min(rows) {
            for y in j % cols..(j % cols + w).min(cols) {
                g[x * cols + y] = true;
            }
        }
    }
    for &(i, j) in scatter {
        g[(i % rows) * cols + j % cols] = true;
    }
    g
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// The search that visits only the rows and columns with rest samples returns the dense
    /// programme's path, cell for cell, and the two-pass idealized search its makespan.
    #[test]
    fn the_fast_holds_search_returns_the_dense_programmes_path(
        rows in 1_usize..=70,
        cols in 1_usize..=70,
        blocks in prop::collection::vec((0_usize..70, 0_usize..70, 1_usize..20, 1_usize..20), 0..6),
        scatter in prop::collection::vec((0_usize..70, 0_usize..70), 0..40),
        rest_a in prop::collection::vec(prop::bool::weighted(0.15), 70),
        rest_b in prop::collection::vec(prop::bool::weighted(0.15), 70),
    ) {
        use workcell::plan::search::holds::{ideal_makespan, ideal_makespan_dense, solve, solve_dense};
        let mut g = random_grid(rows, cols, &blocks, &scatter);
        g[0] = false;
        let collides = |i: usize, j: usize| g[i * cols + j];
        let (ra, rb) = (&rest_a[..rows], &rest_b[..cols]);
        prop_assert_eq!(solve(rows, cols, collides, ra, rb), solve_dense(rows, cols, collides, ra, rb));
        prop_assert_eq!(ideal_makespan(rows, cols, collides), ideal_makespan_dense(rows, cols, collides));
        // Every row and column at rest: every cell explicit.
        let all = [true; 70];
        prop_assert_eq!(
            solve(rows, cols, collides, &all[..rows], &all[..cols]),
            solve_dense(rows, cols, collides, &all[..rows], &all[..cols])
        );
        // The start blocked: nothing, both ways.
        g[0] = true;
        let collides = |i: usize, j: usize| g[i * cols + j];
        prop_assert_eq!(solve(rows, cols, collides, ra, rb), None);
        prop_assert_eq!(ideal_makespan(rows, cols, collides), ideal_makespan_dense(rows, cols, collides));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// Robots without via points: the holds from the start delays alone equal the dense
    /// programme's, path and all (ties among delays of equal makespan included).
    #[test]
    fn without_via_points_the_start_delays_give_the_dense_programmes_holds(
        a in (-150_i32..=150, -150_i32..=150, 4_usize..=40),
        b in (-150_i32..=150, -150_i32..=150, 4_usize..=40),
        margin in 0_u32..=300,
    ) {
        use workcell::plan::search::holds::{from_start_delays, rest_mask, solve_dense};
        let text = format!(
            "name = \"one move each\"\nmargin_mm = {margin}.0\n{}{}",
            waist_programme("a", -600.0, f64::from(a.0), &[(f64::from(a.1), a.2)]),
            waist_programme("b", 600.0, f64::from(b.0), &[(f64::from(b.1), b.2)]),
        );
        let s = parse_scenario(Path::new("random.toml"), &text).unwrap();
        let an = Analysis::new(&s);
        let map = an.map(0, 1).unwrap();
        let (ma, mb) = (rest_mask(&s.robots[0].motion), rest_mask(&s.robots[1].motion));
        let (rows, cols) = map.dims();
        let fast = from_start_delays(&map, &ma, &mb).expect("no via points: it applies");
        let dense = solve_dense(rows, cols, |i, j| map.collides(i, j), &ma, &mb);
        prop_assert_eq!(&fast, &dense);
        // And the analysis reports that answer.
        prop_assert_eq!(holds_of(&an).unwrap().path.clone(), dense);
    }
}
