//! Properties of the three delay searches on random two-PUMA scenarios.
//!
//! Ground truth is `DelayProblem::is_free`, one collision check over every global sample. The
//! searches are judged against it, and the heuristic also against a re-implementation of the
//! paper's steps 1–7 written here from PAPER.md §3.3 and §5.
//!
//! # What the heuristic really guarantees
//!
//! With integer halving from T/2 (Ts = 1 sample) the step sizes are s₁ = ⌊T/2⌋,
//! s₂ = ⌊s₁/2⌋, …, s_n = 1, and the delays the search can ever check are
//! P(T) = { s₁ ± s₂ ± … ± s_k : k ≤ n } (the nodes of its decision tree). Because
//! s_{k+1} + s_{k+2} + … < s_k, every subtree stays on its own side of its parent, so the tree is
//! a binary search tree over P(T). When the free delays form one interval [m, max_delay] that
//! covers every point of P(T) (max_delay ≥ T is enough), "free" is the monotone predicate d ≥ m
//! on P(T) and the search walks to the *successor* of m in P(T):
//!
//! - heuristic = min { p ∈ P(T) : p ≥ m }, and None when m > max P(T) = s₁ + … + s_n;
//! - so when Some(h): h is free, m ≤ h, and h − m is less than the gap of {0} ∪ P(T) that holds m.
//!
//! It is *not* true that the heuristic lands within one last halving step (1 sample) of the
//! minimum: min P(T) = s₁ − s₂ − … − s_n can exceed 2 (3 at T = 50, 4 at T = 30), and gaps
//! inside P(T) can exceed 2 as well (T = 28, 29, ...). Examples at T = 50: P starts 3, 4, 5, 7,
//! 9, …; m = 1 or 2 gives 3 (sim1's literal reading: minimum 2, heuristic 3); m = 48..=150 gives
//! None even though every delay from m on is free. With several free intervals the heuristic can
//! answer any checked free delay, but it is still a free delay ≥ the minimum, and it always equals
//! the paper's steps run on the true free set.
//!
//! `halving_finds_the_successor_in_its_check_points` below checks this derivation on the bare
//! predicate d ≥ m for every T up to 200; the proptests check it on real scenarios.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeSet;
use std::path::Path;

use proptest::prelude::*;

use workcell::collision::Tracks;
use workcell::input::scenario::{Scenario, parse_scenario};
use workcell::plan::analysis::Analysis as Plan;
use workcell::plan::search::{DelayProblem, ExactResult};
use workcell::plan::sweep::with_base_distance;

// ---------------------------------------------------------------------------------------------
// The paper's halving search, written from PAPER.md, independent of src/search/heuristic.rs
// ---------------------------------------------------------------------------------------------

/// Steps 1–7 with Ttmp ← ⌊Ttmp/2⌋ and Ts = 1: (Ts.d or None, the step-4 checks in order).
fn reference_heuristic(
    t: usize,
    free: impl Fn(usize) -> bool,
) -> (Option<usize>, Vec<(usize, bool)>) {
    // Step 2: check the plan as given; step 3: no collision means no delay is needed.
    if free(0) {
        return (Some(0), Vec::new());
    }
    let (mut t_tmp, mut t_d) = (t / 2, t / 2);
    let mut t_sd = None;
    let mut checks = Vec::new();
    // Step 4: while Ttmp ≥ Ts, check delay Td.
    while t_tmp >= 1 {
        let collides = !free(t_d);
        checks.push((t_d, collides));
        // Step 5.
        t_tmp /= 2;
        if collides {
            t_d += t_tmp;
        } else {
            t_sd = Some(t_d);
            t_d -= t_tmp;
        }
    }
    // Step 7 (None where the paper would print 0).
    (t_sd, checks)
}

/// P(T): every delay the halving can check, from the step sizes alone.
fn halving_points(t: usize) -> BTreeSet<usize> {
    let mut steps = Vec::new();
    let mut s = t / 2;
    while s >= 1 {
        steps.push(s);
        s /= 2;
    }
    let mut points = BTreeSet::new();
    let Some(&first) = steps.first() else {
        return points;
    };
    let mut level = vec![first];
    for &next in steps.iter().skip(1) {
        points.extend(level.iter().copied());
        level = level.iter().flat_map(|&p| [p - next, p + next]).collect();
    }
    points.extend(level);
    points
}

#[test]
fn halving_finds_the_successor_in_its_check_points() {
    // The derivation in the module comment, on the bare predicate "free iff d ≥ m".
    for t in 2..=200 {
        let points = halving_points(t);
        for m in 1..=3 * t {
            let (found, checks) = reference_heuristic(t, |d| d >= m);
            let successor = points.range(m..).next().copied();
            assert_eq!(found, successor, "T = {t}, m = {m}");
            assert!(checks.iter().all(|(d, _)| points.contains(d)));
        }
    }
    // The concrete numbers quoted above.
    let p50 = halving_points(50);
    assert_eq!(
        p50.iter().take(5).copied().collect::<Vec<_>>(),
        vec![3, 4, 5, 7, 9]
    );
    assert_eq!(p50.last(), Some(&47));
    assert_eq!(halving_points(30).first(), Some(&4));
    assert_eq!(reference_heuristic(50, |d| d >= 2).0, Some(3));
    assert_eq!(reference_heuristic(50, |d| d >= 48).0, None);
    // A gap wider than 2 inside P(28), away from 0: the error is not bounded by the last step.
    let p28: Vec<usize> = halving_points(28).into_iter().collect();
    assert!(p28.windows(2).any(|w| w[1] - w[0] > 2), "{p28:?}");
}

// ---------------------------------------------------------------------------------------------
// Random two-PUMA scenarios
// ---------------------------------------------------------------------------------------------

/// PAPER.md §5's joint ranges, degrees.
const RANGES: [(f64, f64); 6] = [
    (-160.0, 160.0),
    (-225.0, 45.0),
    (-45.0, 225.0),
    (-110.0, 170.0),
    (-100.0, 100.0),
    (-266.0, 266.0),
];

fn pose() -> impl Strategy<Value = [f64; 6]> {
    RANGES.map(|(lo, hi)| lo..=hi)
}

#[derive(Debug, Clone)]
struct Cell {
    samples: usize,
    margin_mm: f64,
    base_distance_mm: f64,
    direction_deg: f64,
    yaw_deg: [f64; 2],
    from: [[f64; 6]; 2],
    to: [[f64; 6]; 2],
    delayed_robot: usize,
}

/// Any cell: poses and base yaws uniform in their ranges. Most of these never collide or never
/// get free, so [`swinging_cell`] makes the interesting ones.
fn uniform_cell() -> impl Strategy<Value = Cell> {
    (
        8_usize..=30,
        0.0..150.0_f64,
        600.0..1800.0_f64,
        0.0..360.0_f64,
        [-180.0..180.0_f64, -180.0..180.0_f64],
        [pose(), pose()],
        [pose(), pose()],
        1_usize..=2,
    )
        .prop_map(
            |(
                samples,
                margin_mm,
                base_distance_mm,
                direction_deg,
                yaw_deg,
                from,
                to,
                delayed_robot,
            )| {
                Cell {
                    samples,
                    margin_mm,
                    base_distance_mm,
                    direction_deg,
                    yaw_deg,
                    from,
                    to,
                    delayed_robot,
                }
            },
        )
}

/// A pose whose θ1 is `theta1` and whose arm reaches out (θ2 from straight up to a little below
/// horizontal, θ3 from folded to stretched); the wrist joints anywhere in range.
fn reaching_pose(theta1: impl Strategy<Value = f64>) -> impl Strategy<Value = [f64; 6]> {
    (
        theta1,
        -100.0..20.0_f64,
        30.0..200.0_f64,
        RANGES[3].0..=RANGES[3].1,
        RANGES[4].0..=RANGES[4].1,
        RANGES[5].0..=RANGES[5].1,
    )
        .prop_map(|(a, b, c, d, e, f)| [a, b, c, d, e, f])
}

/// Both arms face each other (yaw so that θ1 = 0 points at the other base) and swing θ1 across
/// the line between the bases, from one side to the other: collisions whose timing a delay can
/// change, and sometimes end poses on the other's path.
fn swinging_cell() -> impl Strategy<Value = Cell> {
    let swing = || {
        (any::<bool>(), 15.0..160.0_f64, 15.0..160.0_f64).prop_flat_map(|(left_first, a, b)| {
            let (from, to) = if left_first { (-a, b) } else { (a, -b) };
            (reaching_pose(Just(from)), reaching_pose(Just(to)))
        })
    };
    (
        8_usize..=30,
        0.0..150.0_f64,
        600.0..1800.0_f64,
        0.0..360.0_f64,
        swing(),
        swing(),
        1_usize..=2,
    )
        .prop_map(
            |(samples, margin_mm, base_distance_mm, direction_deg, one, two, delayed_robot)| Cell {
                samples,
                margin_mm,
                base_distance_mm,
                direction_deg,
                yaw_deg: [direction_deg, direction_deg + 180.0],
                from: [one.0, two.0],
                to: [one.1, two.1],
                delayed_robot,
            },
        )
}

fn cell() -> impl Strategy<Value = Cell> {
    prop_oneof![1 => uniform_cell(), 3 => swinging_cell()]
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// The scenario file text for a random cell: robot 1 at the origin, robot 2 `base_distance_mm`
/// away in direction `direction_deg`, both on the floor plane z = 0.
fn scenario_text(c: &Cell) -> String {
    let (s, co) = c.direction_deg.to_radians().sin_cos();
    let bases = [
        [0.0, 0.0, 0.0],
        [c.base_distance_mm * co, c.base_distance_mm * s, 0.0],
    ];
    let mut text = format!(
        "name = \"random cell\"\nsamples = {}\nmargin_mm = {:?}\ndelayed_robot = {}\n",
        c.samples, c.margin_mm, c.delayed_robot
    );
    for (r, base) in bases.iter().enumerate() {
        text.push_str(&format!(
            "\n[[robot]]\nname = \"robot {}\"\nmodel = \"puma560\"\nbase_mm = {}\n\
             base_yaw_deg = {:?}\n[robot.motion]\nkind = \"cubic\"\nfrom_deg = {}\nto_deg = {}\n",
            r + 1,
            list(base),
            c.yaw_deg[r],
            list(&c.from[r]),
            list(&c.to[r]),
        ));
    }
    text
}

fn scenario(c: &Cell) -> Scenario {
    parse_scenario(Path::new("random.toml"), &scenario_text(c)).unwrap()
}

/// A few delays from each free interval, and from each gap between them, with whether they
/// should be free.
fn sample_delays(exact: &ExactResult, max_delay: usize) -> Vec<(usize, bool)> {
    let mut out = Vec::new();
    let mut previous_end: Option<usize> = None;
    for &(from, to) in &exact.free_delays {
        out.extend([(from, true), (to, true), (from + (to - from) / 2, true)]);
        // The delays just outside the interval collide.
        if from > 0 {
            out.push((from - 1, false));
            let gap_start = previous_end.map_or(0, |e| e + 1);
            out.push((gap_start + (from - 1 - gap_start) / 2, false));
        }
        if to < max_delay {
            out.push((to + 1, false));
        }
        previous_end = Some(to);
    }
    if exact.free_delays.is_empty() {
        out.extend([(0, false), (max_delay / 2, false), (max_delay, false)]);
    }
    out
}

proptest! {
    // Each case plans a scenario with T ≤ 30 (exact search over 0..=3T for both robots): about
    // a tenth of a second in a debug build.
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn searches_agree_with_the_collision_check(c in cell()) {
        let s = scenario(&c);
        prop_assert_eq!(s.max_delay, 3 * s.samples);
        let tracks = Tracks::new(&s);
        let problem = DelayProblem { tracks: &tracks, delayed_robot: s.delayed_robot.fixed().unwrap() };
        let plan = Plan::new(&s);
        let free0 = problem.is_free(0);

        // Exact: disjoint, ascending, separated, inside 0..=max_delay, and right about a few
        // delays in and between the intervals.
        let intervals = &plan.exact.free_delays;
        for &(from, to) in intervals {
            prop_assert!(from <= to && to <= s.max_delay, "{:?}", intervals);
        }
        for w in intervals.windows(2) {
            prop_assert!(
                w[0].1 + 1 < w[1].0,
                "intervals must be disjoint, ascending and not touching: {:?}",
                intervals
            );
        }
        prop_assert_eq!(plan.exact.delay, intervals.first().map(|&(from, _)| from));
        for (d, want_free) in sample_delays(&plan.exact, s.max_delay) {
            prop_assert_eq!(
                problem.is_free(d),
                want_free,
                "delay {} against {:?}",
                d,
                intervals
            );
        }

        // Blind: the minimal free delay, d free and d − 1 not, and as many checks as the delay.
        prop_assert_eq!(plan.blind.delay, plan.exact.delay);
        match plan.blind.delay {
            Some(0) => {
                prop_assert!(free0);
                prop_assert_eq!(plan.blind.checks, 0);
            }
            Some(d) => {
                prop_assert!(problem.is_free(d));
                prop_assert!(!problem.is_free(d - 1));
                prop_assert_eq!(plan.blind.checks, d);
            }
            None => {
                prop_assert!(!problem.is_free(s.max_delay));
                prop_assert_eq!(plan.blind.checks, s.max_delay);
                prop_assert!(plan.no_delay_reason.is_some());
            }
        }

        // Heuristic: exactly the paper's steps run on the true free set ...
        let free_set = |d: usize| intervals.iter().any(|&(a, b)| (a..=b).contains(&d));
        let (want, want_trace) = reference_heuristic(s.samples, free_set);
        prop_assert_eq!(plan.heuristic.delay, want);
        prop_assert_eq!(&plan.heuristic.trace, &want_trace);
        prop_assert_eq!(plan.heuristic.checks, want_trace.len());
        if !free0 {
            prop_assert_eq!(plan.heuristic.checks, halving_steps(s.samples));
        }
        // ... so when it answers, the answer is free and at least the minimum.
        if let Some(h) = plan.heuristic.delay {
            prop_assert!(problem.is_free(h), "heuristic {} is not free", h);
            prop_assert!(plan.exact.delay.is_some_and(|m| m <= h));
        }
        // One free interval reaching max_delay (which covers all of P(T)): the successor of the
        // minimum among the check points, as derived in the module comment.
        if let [(m, to)] = intervals.as_slice()
            && *to == s.max_delay
        {
            let points = halving_points(s.samples);
            prop_assert!(points.last().is_none_or(|&p| p <= s.max_delay));
            let successor = if *m == 0 {
                Some(0)
            } else {
                points.range(*m..).next().copied()
            };
            prop_assert_eq!(plan.heuristic.delay, successor);
            if let (Some(h), true) = (successor, *m > 0) {
                // Its last free check is the answer.
                prop_assert!(plan.heuristic.trace.contains(&(h, false)));
            }
            // It equals blind exactly when the minimum is a check point (or 0).
            prop_assert_eq!(
                plan.heuristic.delay == plan.blind.delay,
                *m == 0 || points.contains(m)
            );
        }
        prop_assert_eq!(plan.heuristic_reliable(), plan.heuristic.delay == plan.exact.delay);
    }

    #[test]
    fn zero_delay_answers_agree(c in cell()) {
        let s = scenario(&c);
        let tracks = Tracks::new(&s);
        let problem = DelayProblem { tracks: &tracks, delayed_robot: s.delayed_robot.fixed().unwrap() };
        let plan = Plan::new(&s);
        let free0 = problem.is_free(0);
        prop_assert_eq!(plan.as_programmed.collision_free, free0);
        // Collision is distance < threshold, strictly; clearance is distance − threshold. For
        // finite floats a − b < 0 exactly when a < b, so the minimum clearance is ≥ 0 exactly
        // when nothing collides (touching, clearance 0, is free).
        prop_assert_eq!(
            plan.as_programmed.min_clearance_mm() >= 0.0,
            free0,
            "min clearance {}",
            plan.as_programmed.min_clearance_mm()
        );
        prop_assert_eq!(plan.blind.delay == Some(0), free0);
        prop_assert_eq!(plan.exact.delay == Some(0), free0);
        prop_assert_eq!(plan.heuristic.delay == Some(0), free0);
        prop_assert_eq!(plan.heuristic.checks == 0, free0);
        // The worst pair at zero delay is the minimum over every sample's pairs.
        let zero = [0, 0];
        let mut min = f64::INFINITY;
        for k in 0..=tracks.horizon(&zero) {
            for p in tracks.pairs_at(&zero, k) {
                min = min.min(p.clearance_mm());
                prop_assert_eq!(p.collided(), p.distance_mm < p.threshold_mm);
            }
        }
        prop_assert_eq!(plan.as_programmed.min_clearance_mm(), min);
        let timeline = tracks.clearance_timeline(&zero);
        prop_assert_eq!(timeline.len(), s.samples + 1);
        prop_assert_eq!(timeline.iter().copied().fold(f64::INFINITY, f64::min), min);
    }
}

/// The number of step-4 checks for T when delay 0 collides: ⌊log₂(T/2)⌋ + 1.
fn halving_steps(t: usize) -> usize {
    let mut n = 0;
    let mut s = t / 2;
    while s >= 1 {
        n += 1;
        s /= 2;
    }
    n
}

// ---------------------------------------------------------------------------------------------
// Deterministic cases
// ---------------------------------------------------------------------------------------------

fn paper(name: &str) -> Scenario {
    Scenario::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("configs/paper")
            .join(name),
    )
    .unwrap()
}

#[test]
fn sim1_literal_heuristic_answers_3_above_the_minimum_2() {
    // One free interval 2..=150, and integer halving from 25 steps 25, 13, 7, 4, 3 (all free):
    // 2 is not a check point of P(50), whose smallest is 3.
    let s = paper("sim1.toml");
    let plan = Plan::new(&s);
    assert_eq!(plan.exact.free_delays, vec![(2, 150)]);
    assert_eq!(plan.heuristic.delay, Some(3));
    assert_eq!(
        plan.heuristic.trace,
        vec![(25, false), (13, false), (7, false), (4, false), (3, false)]
    );
    assert!(!plan.heuristic_reliable());
    assert!(plan.heuristic_warning.is_some());
    assert_eq!(halving_points(50).range(2..).next(), Some(&3));
}

#[test]
fn touching_is_not_colliding_and_one_ulp_more_margin_is() {
    // The paper's tests are strict: collision when d < r1 + r2 + margin. Put sim1's bases
    // 2000 mm apart (free), then set the margin so that the closest pair's threshold equals its
    // distance exactly.
    let mut s = with_base_distance(&paper("sim1.toml"), 2000.0).unwrap();
    s.margin_mm = 0.0;
    let tracks = Tracks::new(&s);
    let zero = [0, 0];
    let (k, closest) = (0..=tracks.horizon(&zero))
        .flat_map(|k| tracks.pairs_at(&zero, k).into_iter().map(move |p| (k, p)))
        .min_by(|a, b| a.1.clearance_mm().total_cmp(&b.1.clearance_mm()))
        .unwrap();
    assert!(closest.clearance_mm() > 0.0);
    let radii = closest.threshold_mm;
    let mut margin = closest.distance_mm - radii;
    // Nudge by ulps until radii + margin rounds to the distance exactly.
    for _ in 0..8 {
        let threshold = radii + margin;
        if threshold == closest.distance_mm {
            break;
        }
        margin = if threshold < closest.distance_mm {
            margin.next_up()
        } else {
            margin.next_down()
        };
    }
    s.margin_mm = margin;
    let touching = Tracks::new(&s);
    let pair = touching
        .pairs_at(&zero, k)
        .into_iter()
        .find(|p| p.a == closest.a && p.b == closest.b)
        .unwrap();
    assert_eq!(
        pair.distance_mm, pair.threshold_mm,
        "set-up: the pair touches"
    );
    assert!(!pair.collided());
    let plan = Plan::new(&s);
    assert!(plan.as_programmed.collision_free);
    assert_eq!(plan.as_programmed.min_clearance_mm(), 0.0);
    assert_eq!(plan.blind.delay, Some(0));

    s.margin_mm = margin.next_up();
    let plan = Plan::new(&s);
    assert!(!plan.as_programmed.collision_free);
    assert!(plan.as_programmed.min_clearance_mm() < 0.0);
    assert_ne!(plan.blind.delay, Some(0));
}

#[test]
fn heuristic_warning_does_not_deny_a_free_delay_it_found_beyond_max_delay() {
    // With max_delay 10 on table1-bases-1700, blind and exact find nothing up to 10, while the
    // heuristic (which has no max_delay) checks 25, 13, 19, 16, 17 and answers 17, which is
    // free. Any warning may say the heuristic went beyond max_delay, but must not claim that
    // "no delay is free at all": delay 17 is.
    let mut s = paper("table1-bases-1700.toml");
    s.max_delay = 10;
    let tracks = Tracks::new(&s);
    let problem = DelayProblem {
        tracks: &tracks,
        delayed_robot: s.delayed_robot.fixed().unwrap(),
    };
    let plan = Plan::new(&s);
    assert_eq!(plan.blind.delay, None);
    assert_eq!(plan.exact.delay, None);
    assert_eq!(plan.heuristic.delay, Some(17));
    assert!(problem.is_free(17));
    if let Some(w) = &plan.heuristic_warning {
        let w = workcell::report::text::heuristic_warning(w);
        assert!(
            !w.contains("no delay is free at all"),
            "the warning contradicts the free delay 17 the heuristic found: {w}"
        );
    }
}
