//! The prioritized schedule with holds (three or more robots), against direct checks.
//!
//! Ground truth is written here without the crate's search: a timing is clear when
//! `Tracks::robots_collide` fires for no pair at any global sample; a robot's earliest finish
//! against robots already timed comes from a breadth-first walk over (global sample, own
//! sample) with the same direct pair checks.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeSet;

use proptest::prelude::*;

use workcell::collision::Tracks;
use workcell::input::scenario::{Scenario, parse_scenario};
use workcell::plan::analysis::Analysis;

fn waist_programme(
    name: &str,
    (x, y): (f64, f64),
    from: i32,
    moves: &[(i32, usize, usize)],
) -> String {
    let moves: Vec<String> = moves
        .iter()
        .flat_map(|&(t, n, wait)| {
            let mut v = vec![format!(
                "{{ to_deg = [{t}, 0, 90, 0, 0, 0], samples = {n} }}"
            )];
            if wait > 0 {
                v.push(format!("{{ wait = {wait} }}"));
            }
            v
        })
        .collect();
    format!(
        "[[robot]]\nname = \"{name}\"\nmodel = \"puma560\"\nbase_mm = [{x}, {y}, 0.0]\n\
         [robot.motion]\nkind = \"programme\"\nfrom_deg = [{from}, 0, 90, 0, 0, 0]\n\
         moves = [{}]\n\n",
        moves.join(", ")
    )
}

/// Own sample `g` of a timing (a finished robot rests at its end).
fn at(own: &[usize], g: usize) -> usize {
    own.get(g).or_else(|| own.last()).copied().unwrap_or(0)
}

/// Robot `r`'s earliest finish (the first global sample from which it rests at its end for
/// good) against `timed` robots, walking own samples one global sample at a time, staying
/// only at `rest` samples (at its start at most `max_delay` samples) or at its end.
fn earliest_finish(
    tracks: &Tracks,
    r: usize,
    rest: &BTreeSet<usize>,
    max_delay: usize,
    timed: &[(usize, Vec<usize>)],
) -> Option<usize> {
    let t = tracks.duration(r);
    let end_others = timed.iter().map(|(_, o)| o.len() - 1).max().unwrap_or(0);
    let clear = |g: usize, i: usize| {
        timed
            .iter()
            .all(|(s, o)| !tracks.robots_collide(r, i, *s, at(o, g)))
    };
    let stays_clear = |g: usize| (g..=end_others.max(g)).all(|h| clear(h, t));
    let mut now: BTreeSet<usize> = BTreeSet::new();
    if clear(0, 0) {
        now.insert(0);
    }
    for g in 0..=end_others + t {
        if now.contains(&t) && stays_clear(g) {
            return Some(g);
        }
        let mut next = BTreeSet::new();
        for &i in &now {
            if i < t && clear(g + 1, i + 1) {
                next.insert(i + 1);
            }
            let may_stay = i == t || (rest.contains(&i) && (i > 0 || g < max_delay));
            if may_stay && clear(g + 1, i) {
                next.insert(i);
            }
        }
        now = next;
    }
    None
}

fn rest_set(s: &Scenario, r: usize) -> BTreeSet<usize> {
    s.robots[r].motion.rest_samples().into_iter().collect()
}

/// Everything the schedule with holds claims, checked directly.
fn check(s: &Scenario) {
    let a = Analysis::new(s);
    let tracks = a.tracks();
    let n = s.robots.len();
    let hs = a.holds_schedule.as_ref().expect("three or more robots");
    let start_delay = a
        .schedule
        .as_ref()
        .and_then(|x| x.best.as_ref())
        .and_then(|b| b.makespan);
    let Some(best) = &hs.best else {
        // Nothing works with holds: then no start-delay schedule works either.
        assert_eq!(
            start_delay, None,
            "holds found nothing where start delays work"
        );
        return;
    };
    let makespan = best.makespan.unwrap();
    // Never worse than the start-delay schedule.
    if let Some(m) = start_delay {
        assert!(makespan <= m, "holds {makespan} > start delays {m}");
    }
    // Every timing is a walk that stays only at rest samples, and all are clear.
    for r in 0..n {
        let own = &best.own[r];
        let t = tracks.duration(r);
        let rest = rest_set(s, r);
        assert_eq!(own.len(), makespan + 1);
        assert_eq!(own[0], 0);
        assert_eq!(*own.last().unwrap(), t);
        let mut start_stay = 0;
        for (g, w) in own.windows(2).enumerate() {
            assert!(w[1] == w[0] || w[1] == w[0] + 1, "robot {r} jumps at {g}");
            if w[1] == w[0] && w[0] < t {
                assert!(
                    rest.contains(&w[0]),
                    "robot {r} stays at {} (not at rest)",
                    w[0]
                );
                if w[0] == 0 {
                    start_stay += 1;
                }
            }
        }
        assert!(start_stay <= s.max_delay);
        // The holds listed are exactly the stays before the end.
        let held: usize = hs.holds_of(r).map(|h| h.samples).sum();
        let stays = own.windows(2).filter(|w| w[0] == w[1] && w[0] < t).count();
        assert_eq!(held, stays, "robot {r}");
    }
    for g in 0..=makespan {
        for r in 0..n {
            for q in r + 1..n {
                assert!(
                    !tracks.robots_collide(r, best.own[r][g], q, best.own[q][g]),
                    "robots {r} and {q} collide at global sample {g}"
                );
            }
        }
    }
    // Each robot finishes no earlier than a direct walk against the robots before it allows,
    // and, when the timing came from the search with holds, exactly then.
    let mut timed: Vec<(usize, Vec<usize>)> = Vec::new();
    for &r in &best.order {
        let own = &best.own[r];
        let t = tracks.duration(r);
        let finish = own.iter().position(|&i| i == t).unwrap();
        let finish = (finish..own.len())
            .find(|&g| own[g..].iter().all(|&i| i == t))
            .unwrap();
        let direct = earliest_finish(tracks, r, &rest_set(s, r), s.max_delay, &timed)
            .expect("a clear timing exists, so a direct walk does");
        if best.from_start_delays {
            assert!(direct <= finish, "robot {r}: direct {direct} > {finish}");
        } else {
            assert_eq!(direct, finish, "robot {r}");
        }
        timed.push((r, own.clone()));
    }
}

fn three(moves: &[Vec<(i32, usize, usize)>; 3], froms: [i32; 3], margin: u32) -> Scenario {
    let bases = [(0.0, -700.0), (0.0, 700.0), (900.0, 0.0)];
    let mut text = format!("name = \"three programmes\"\nmargin_mm = {margin}.0\nmax_delay = 40\n");
    for (k, name) in ["a", "b", "c"].iter().enumerate() {
        text.push_str(&waist_programme(name, bases[k], froms[k], &moves[k]));
    }
    parse_scenario(std::path::Path::new("three.toml"), &text).unwrap()
}

fn moves() -> impl Strategy<Value = Vec<(i32, usize, usize)>> {
    prop::collection::vec(
        (
            -150_i32..=150,
            3_usize..=10,
            prop::sample::select(vec![0, 2, 4]),
        ),
        1..=3,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn the_schedule_with_holds_is_clear_and_never_worse_than_start_delays(
        m0 in moves(), m1 in moves(), m2 in moves(),
        froms in (-150_i32..=150, -150_i32..=150, -150_i32..=150),
        margin in 0_u32..=200,
    ) {
        check(&three(&[m0, m1, m2], [froms.0, froms.1, froms.2], margin));
    }
}

#[test]
fn the_searched_walk_is_the_earliest_direct_walk() {
    // Robot c sweeps through where a and b stand still mid-programme; a and b go first.
    let s = three(
        &[
            vec![(60, 6, 2), (-60, 6, 0)],
            vec![(-60, 6, 2), (60, 6, 0)],
            vec![(90, 8, 0), (-90, 8, 0)],
        ],
        [-60, 60, -90],
        100,
    );
    check(&s);
}

fn configs(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs")
        .join(name)
}

fn workcell(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn the_shipped_three_arm_cell_needs_a_hold_and_no_start_delay_schedule_works() {
    let file = configs("three-arm-pick-and-place.toml");
    let s = Scenario::load(&file).unwrap();
    check(&s);
    let a = Analysis::new(&s);
    assert!(!a.as_programmed.collision_free);
    assert_eq!(a.schedule.as_ref().unwrap().best, None);
    let hs = a.holds_schedule.as_ref().unwrap();
    let best = hs.best.as_ref().unwrap();
    // The file's comment: right, then left held 7 at via point 1, then the feeder delayed 4.
    assert_eq!(best.order, vec![1, 0, 2]);
    assert_eq!(best.makespan, Some(27));
    let holds: Vec<(usize, usize, usize, usize)> = best
        .holds
        .iter()
        .map(|h| (h.robot, h.via_point, h.after_sample, h.samples))
        .collect();
    assert_eq!(holds, vec![(0, 1, 10, 7), (2, 0, 0, 4)]);
    // Exit 5: no start delay works, holds at a via point do; `--certified` does not take holds.
    for cmd in ["plan", "check"] {
        assert_eq!(
            workcell(&[cmd, file.to_str().unwrap()]).status.code(),
            Some(5)
        );
    }
    assert_eq!(
        workcell(&["check", file.to_str().unwrap(), "--certified"])
            .status
            .code(),
        Some(4)
    );
    let out = workcell(&["plan", file.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["verdict"], "holds_fix");
    assert_eq!(v["holds"]["makespan"], 27);
    assert_eq!(v["holds"]["start_delay_makespan"], serde_json::Value::Null);
    assert_eq!(
        v["holds"]["order"],
        serde_json::json!(["right", "left", "feeder"])
    );
    assert_eq!(v["holds"]["robots"][0]["holds"][0]["via_point"], 1);
    assert_eq!(
        v["holds"]["robots"][2]["rest_samples"],
        serde_json::json!([0, 8, 16])
    );
}

#[test]
fn three_robots_exported_with_holds_read_back_collision_free() {
    let file = configs("three-arm-pick-and-place.toml");
    let dir = std::env::temp_dir().join(format!("workcell-holds3-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let csv = dir.join("csv");
    let out = workcell(&[
        "export",
        file.to_str().unwrap(),
        "--holds",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let robot = |name: &str, base: &str| {
        format!(
            "[[robot]]\nname = \"{name}\"\nmodel = \"puma560\"\nbase_mm = {base}\n\
             [robot.motion]\nkind = \"samples\"\ncsv = \"csv/{name}.csv\"\ntime_column = \"time_s\"\n"
        )
    };
    let back = format!(
        "name = \"read back\"\nmargin_mm = 50.0\nperiod_s = 0.02\n{}{}{}",
        robot("left", "[0.0, -600.0, 0.0]"),
        robot("right", "[0.0, 600.0, 0.0]"),
        robot("feeder", "[1350.0, 0.0, 0.0]"),
    );
    let back_file = dir.join("back.toml");
    std::fs::write(&back_file, back).unwrap();
    let s = Scenario::load(&back_file).unwrap();
    for r in &s.robots {
        assert_eq!(r.motion.duration(), 27);
    }
    assert!(Analysis::new(&s).as_programmed.collision_free);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_robots_whose_only_fix_is_a_hold_exit_5() {
    let file = configs("pick-and-place-hold.toml");
    assert_eq!(
        workcell(&["plan", file.to_str().unwrap()]).status.code(),
        Some(5)
    );
    assert_eq!(
        workcell(&["plan", file.to_str().unwrap(), "--certified"])
            .status
            .code(),
        Some(4)
    );
    // Robots without via points never exit 5: their holds are start delays.
    let sim1 = configs("paper/sim1.toml");
    let code = workcell(&["plan", sim1.to_str().unwrap(), "--max-delay", "1"])
        .status
        .code();
    assert_eq!(code, Some(4));
}
