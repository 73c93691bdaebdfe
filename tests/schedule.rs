//! The N-robot prioritized scheduler against direct checks and exhaustive comparison.
//!
//! Ground truth here is written independently of `src/schedule.rs`: a pair of robots at given
//! delays collides when `Tracks::robots_collide` fires at any global sample from 0 to the end of
//! the later motion (no offset classes, no early stop), and a priority order's schedule scans
//! every delay from 0 to `max_delay`. The scheduler's whole delay vector is also checked with
//! `Tracks::collides`, which tests every pair of robots at every global sample.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::HashMap;
use std::path::Path;

use proptest::prelude::*;

use workcell::collision::Tracks;
use workcell::input::scenario::{Scenario, parse_scenario};
use workcell::plan::search::priority::{OrderResult, Schedule, best_order, schedule_in_order};
use workcell::plan::search::{DelayProblem, exact_search};
use workcell::report::text;

fn load(path: &str) -> Scenario {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    Scenario::load(&full).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Direct pair checks, memoised only to keep the exhaustive comparison fast.
struct Naive<'a> {
    tracks: &'a Tracks,
    memo: HashMap<(usize, usize, usize, usize), bool>,
}

impl<'a> Naive<'a> {
    fn new(tracks: &'a Tracks) -> Self {
        Self {
            tracks,
            memo: HashMap::new(),
        }
    }

    /// Robot `r` at delay `dr` against robot `s` at delay `ds`, every global sample.
    fn collide(&mut self, r: usize, dr: usize, s: usize, ds: usize) -> bool {
        let t = self.tracks;
        *self.memo.entry((r, dr, s, ds)).or_insert_with(|| {
            let end = (dr + t.duration(r)).max(ds + t.duration(s));
            (0..=end)
                .any(|k| t.robots_collide(r, t.local_sample(r, dr, k), s, t.local_sample(s, ds, k)))
        })
    }

    /// The prioritized schedule of `order`, scanning every delay up to `max_delay`.
    fn schedule(&mut self, order: &[usize], max_delay: usize) -> Option<Vec<usize>> {
        let mut delays = vec![0; order.len()];
        let mut done: Vec<(usize, usize)> = Vec::new();
        for &r in order {
            let d = (0..=max_delay)
                .find(|&d| done.iter().all(|&(s, ds)| !self.collide(r, d, s, ds)))?;
            delays[r] = d;
            done.push((r, d));
        }
        Some(delays)
    }
}

/// Every permutation of 0..n, by recursion (independent of the crate's generator).
fn all_orders(n: usize) -> Vec<Vec<usize>> {
    fn go(prefix: &mut Vec<usize>, n: usize, out: &mut Vec<Vec<usize>>) {
        if prefix.len() == n {
            out.push(prefix.clone());
            return;
        }
        for r in 0..n {
            if !prefix.contains(&r) {
                prefix.push(r);
                go(prefix, n, out);
                prefix.pop();
            }
        }
    }
    let mut out = Vec::new();
    go(&mut Vec::new(), n, &mut out);
    out
}

fn makespan(tracks: &Tracks, delays: &[usize]) -> usize {
    delays
        .iter()
        .enumerate()
        .map(|(r, d)| d + tracks.duration(r))
        .max()
        .unwrap()
}

/// Checks one order's result against the direct checks.
fn check_order(scenario: &Scenario, tracks: &Tracks, naive: &mut Naive<'_>, o: &OrderResult) {
    let expected = naive.schedule(&o.order, scenario.max_delay);
    assert_eq!(
        o.full_delays(),
        expected,
        "order {:?}: scheduler {:?} vs direct {:?} ({:?})",
        o.order,
        o.delays,
        expected,
        o.blocked
    );
    let Some(delays) = expected else {
        assert!(o.blocked.is_some() && o.makespan.is_none());
        return;
    };
    assert!(o.blocked.is_none());
    // Collision-free by direct check, every pair including those where neither robot is first.
    assert!(!tracks.collides(&delays), "order {:?} {delays:?}", o.order);
    // Minimal given the robots before it: one sample less collides with one of them.
    for (i, &r) in o.order.iter().enumerate() {
        let d = delays[r];
        let before = &o.order[..i];
        assert!(before.iter().all(|&s| !naive.collide(r, d, s, delays[s])));
        if d > 0 {
            assert!(
                before
                    .iter()
                    .any(|&s| naive.collide(r, d - 1, s, delays[s])),
                "order {:?}: robot {r} at {} is free too",
                o.order,
                d - 1
            );
        }
    }
    if let Some(&first) = o.order.first() {
        assert_eq!(delays[first], 0);
    }
    assert_eq!(o.makespan, Some(makespan(tracks, &delays)));
}

/// Checks a whole [`Schedule`]: every order, and the best by exhaustive comparison.
fn check_schedule(scenario: &Scenario, tracks: &Tracks, schedule: &Schedule) {
    let n = tracks.robots();
    let mut naive = Naive::new(tracks);
    assert!(schedule.exhaustive);
    let orders = all_orders(n);
    assert_eq!(schedule.orders.len(), orders.len());
    for o in &schedule.orders {
        check_order(scenario, tracks, &mut naive, o);
    }
    // The best order by a naive loop over every permutation.
    let mut best: Option<(usize, usize, Vec<usize>, Vec<usize>)> = None;
    for order in orders {
        let Some(delays) = naive.schedule(&order, scenario.max_delay) else {
            continue;
        };
        let key = (
            makespan(tracks, &delays),
            delays.iter().sum::<usize>(),
            order,
            delays,
        );
        if best
            .as_ref()
            .is_none_or(|b| (key.0, key.1, &key.2) < (b.0, b.1, &b.2))
        {
            best = Some(key);
        }
    }
    match (&schedule.best, best) {
        (None, None) => {}
        (Some(got), Some((m, sum, order, delays))) => {
            assert_eq!(got.makespan, Some(m));
            assert_eq!(got.delay_sum(), Some(sum));
            assert_eq!(got.order, order);
            assert_eq!(got.full_delays(), Some(delays));
        }
        (got, want) => panic!("best {got:?}, exhaustive {want:?}"),
    }
}

#[test]
fn shipped_three_arms_collide_as_programmed_and_the_best_order_fixes_them() {
    let s = load("configs/three-arms.toml");
    let tracks = Tracks::new(&s);
    assert_eq!(tracks.robots(), 3);
    assert!(tracks.collides(&[0, 0, 0]));
    let schedule = best_order(&s, &tracks);
    check_schedule(&s, &tracks, &schedule);
    let best = schedule.best.clone().unwrap();
    // The figures in the file's header comment.
    assert_eq!(best.order, vec![1, 0, 2]);
    assert_eq!(best.full_delays(), Some(vec![5, 0, 11]));
    assert_eq!(best.makespan, Some(61));
    let index = schedule_in_order(&s, &tracks, &[0, 1, 2]);
    assert_eq!(index.full_delays(), Some(vec![0, 11, 13]));
    assert_eq!(index.makespan, Some(63));
    assert_eq!(schedule.orders.iter().filter(|o| o.feasible()).count(), 6);
}

#[test]
fn shipped_four_arm_cell_collides_as_programmed_and_the_best_order_fixes_it() {
    let s = load("configs/four-arm-cell.toml");
    let tracks = Tracks::new(&s);
    assert_eq!(tracks.robots(), 4);
    assert!(tracks.collides(&[0, 0, 0, 0]));
    let schedule = best_order(&s, &tracks);
    check_schedule(&s, &tracks, &schedule);
    let best = schedule.best.clone().unwrap();
    assert_eq!(best.order, vec![2, 0, 1, 3]);
    assert_eq!(best.full_delays(), Some(vec![5, 7, 0, 10]));
    assert_eq!(best.makespan, Some(60));
    let index = schedule_in_order(&s, &tracks, &[0, 1, 2, 3]);
    assert_eq!(index.full_delays(), Some(vec![0, 2, 20, 21]));
    assert_eq!(index.makespan, Some(71));
    assert_eq!(schedule.orders.iter().filter(|o| o.feasible()).count(), 11);
    // Every order with robot 4 before robot 3 is infeasible, and says who cannot clear whom.
    for o in &schedule.orders {
        let pos = |r: usize| o.order.iter().position(|&x| x == r).unwrap();
        if pos(3) < pos(2) {
            let why = text::blocked(&s, o.blocked.as_ref().unwrap());
            assert!(why.contains("cannot clear robot 4"), "{why}");
            assert!(o.delays[o.order[0]] == Some(0));
        }
    }
    let blocked = schedule_in_order(&s, &tracks, &[3, 2, 0, 1]);
    let why = text::blocked(&s, blocked.blocked.as_ref().unwrap());
    assert!(
        why.starts_with(
            "robot 3 cannot clear robot 4: robot 3's start pose lies on robot 4's path"
        ),
        "{why}"
    );
    assert_eq!(blocked.delays, vec![None, None, None, Some(0)]);
    assert_eq!(blocked.makespan, None);
}

#[test]
fn two_robots_in_index_order_match_the_exact_search() {
    // Where the minimum is pinned here, it is the one PAPER.md §5 gives.
    for (file, pinned) in [
        ("configs/paper/sim1.toml", Some(2)),
        ("configs/paper/table1-bases-1700.toml", Some(17)),
        ("configs/paper/table2-bases-1700.toml", None),
    ] {
        let s = load(file);
        let tracks = Tracks::new(&s);
        let exact = exact_search(
            &DelayProblem {
                tracks: &tracks,
                delayed_robot: 1,
            },
            s.max_delay,
        );
        if let Some(e) = pinned {
            assert_eq!(exact.delay, Some(e), "{file}");
        }
        let o = schedule_in_order(&s, &tracks, &[0, 1]);
        assert_eq!(o.delays, vec![Some(0), exact.delay], "{file}");
        let schedule = best_order(&s, &tracks);
        check_schedule(&s, &tracks, &schedule);
    }
}

#[test]
fn an_order_that_is_not_a_permutation_is_refused_in_words() {
    let s = load("configs/three-arms.toml");
    let tracks = Tracks::new(&s);
    for bad in [vec![0, 0, 1], vec![0, 1], vec![0, 1, 3], vec![0, 1, 2, 2]] {
        let o = schedule_in_order(&s, &tracks, &bad);
        assert!(!o.feasible());
        assert!(text::blocked(&s, &o.blocked.unwrap()).contains("exactly once"));
        assert!(o.delays.iter().all(Option::is_none));
    }
}

#[test]
fn five_robots_at_t50_try_all_120_orders() {
    // A pentagon of PUMA560s 1500 mm apart, each swinging through the centre.
    let text = ring_text(5, 1276.0, 50, |r| {
        let a = [120.0, -130.0, 110.0, -140.0, 125.0][r];
        (
            [a, -20.0, 100.0, 0.0, 0.0, 0.0],
            [-a, -15.0, 95.0, 0.0, 0.0, 0.0],
        )
    });
    let s = parse_scenario(Path::new("pentagon.toml"), &text).unwrap();
    let tracks = Tracks::new(&s);
    let schedule = best_order(&s, &tracks);
    assert_eq!(schedule.orders.len(), 120);
    for o in &schedule.orders {
        if let Some(d) = o.full_delays() {
            assert!(!tracks.collides(&d), "{:?} {d:?}", o.order);
        }
    }
    check_schedule(&s, &tracks, &schedule);
    let best = schedule.best.unwrap();
    assert_eq!(best.order, vec![1, 0, 2, 3, 4]);
    assert_eq!(best.full_delays(), Some(vec![2, 0, 6, 0, 4]));
    assert_eq!(best.makespan, Some(56));
    assert_eq!(schedule.orders.iter().filter(|o| o.feasible()).count(), 34);
}

#[test]
fn six_robots_use_the_index_order_and_say_so() {
    let text = ring_text(6, 1500.0, 10, |r| {
        let a = if r % 2 == 0 { 60.0 } else { -60.0 };
        (
            [a, -20.0, 100.0, 0.0, 0.0, 0.0],
            [-a, -20.0, 100.0, 0.0, 0.0, 0.0],
        )
    });
    let s = parse_scenario(Path::new("hexagon.toml"), &text).unwrap();
    let tracks = Tracks::new(&s);
    let schedule = best_order(&s, &tracks);
    assert!(!schedule.exhaustive);
    assert_eq!(schedule.orders.len(), 1);
    assert_eq!(schedule.orders[0].order, (0..6).collect::<Vec<_>>());
    assert!(
        schedule
            .notes
            .iter()
            .any(|n| text::schedule_note(n).contains("only the index order"))
    );
    let mut naive = Naive::new(&tracks);
    check_order(&s, &tracks, &mut naive, &schedule.orders[0]);
}

/// A scenario of `n` PUMA560s on a circle of `radius` mm around the origin, each base turned
/// so θ1 = 0 points at the centre, with cubic motions from `motion(r)`.
fn ring_text(
    n: usize,
    radius: f64,
    samples: usize,
    motion: impl Fn(usize) -> ([f64; 6], [f64; 6]),
) -> String {
    ring_text_with(n, &vec![radius; n], samples, None, motion)
}

fn ring_text_with(
    n: usize,
    radii: &[f64],
    samples: usize,
    max_delay: Option<usize>,
    motion: impl Fn(usize) -> ([f64; 6], [f64; 6]),
) -> String {
    let list = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        format!("[{}]", items.join(", "))
    };
    let mut text = format!("name = \"ring\"\nsamples = {samples}\nmargin_mm = 100.0\n");
    if let Some(m) = max_delay {
        text.push_str(&format!("max_delay = {m}\n"));
    }
    for (r, radius) in radii.iter().enumerate().take(n) {
        let angle = 360.0 * r as f64 / n as f64;
        let (x, y) = (
            radius * angle.to_radians().cos(),
            radius * angle.to_radians().sin(),
        );
        let (from, to) = motion(r);
        text.push_str(&format!(
            "\n[[robot]]\nname = \"robot {}\"\nmodel = \"puma560\"\nbase_mm = [{x:?}, {y:?}, 0.0]\n\
             base_yaw_deg = {:?}\n\n[robot.motion]\nkind = \"cubic\"\nfrom_deg = {}\nto_deg = {}\n",
            r + 1,
            angle - 180.0,
            list(&from),
            list(&to)
        ));
    }
    text
}

/// One random robot: distance from the centre and its motion.
#[derive(Debug, Clone)]
struct RandomArm {
    radius: f64,
    from: [f64; 6],
    to: [f64; 6],
}

fn random_arm() -> impl Strategy<Value = RandomArm> {
    (
        700.0..1000.0f64,
        prop::bool::ANY,
        40.0..150.0f64,
        40.0..150.0f64,
        (-40.0..10.0f64, 80.0..130.0f64),
        (-40.0..10.0f64, 80.0..130.0f64),
    )
        .prop_map(|(radius, sign, a, b, (f2, f3), (t2, t3))| {
            let s = if sign { 1.0 } else { -1.0 };
            RandomArm {
                radius,
                from: [s * a, f2, f3, 0.0, 0.0, 0.0],
                to: [-s * b, t2, t3, 0.0, 0.0, 0.0],
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn random_cells_schedule_clear_minimal_and_optimal(
        arms in prop::collection::vec(random_arm(), 3..=4),
        samples in 10usize..=20,
    ) {
        let radii: Vec<f64> = arms.iter().map(|a| a.radius).collect();
        let text = ring_text_with(arms.len(), &radii, samples, Some(2 * samples), |r| {
            (arms[r].from, arms[r].to)
        });
        let s = parse_scenario(Path::new("random.toml"), &text).unwrap();
        let tracks = Tracks::new(&s);
        let schedule = best_order(&s, &tracks);
        check_schedule(&s, &tracks, &schedule);
    }
}
