//! Prioritized start delays for three or more robots (issue 5, item 4).
//!
//! Robots are scheduled one after another in a priority order. The first starts at once; each
//! next robot takes the smallest delay in `0..=max_delay` that keeps it clear of every robot
//! already scheduled, at their delays. Robots not yet scheduled are ignored. This is the
//! classical prioritized planning of Erdmann and Lozano-Pérez, "On multiple moving objects"
//! (Algorithmica 2, 1987), restricted, as in Lee and Lee, to start delays along fixed paths.
//! [`best_order`] tries every order for up to [`MAX_EXHAUSTIVE_ROBOTS`] robots and keeps the one
//! with the smallest makespan.
//!
//! Time follows the paper's conventions (PAPER.md §5): a robot delayed by `d` holds its start
//! pose for `d` samples, a finished robot holds its end pose, and a pair collides at a global
//! sample when any of its volume pairs is strictly closer than `r_a + r_b + margin`.
//!
//! # Why the pairwise checks are cheap
//! Whether robots `a` and `b` collide at delays `(d_a, d_b)` depends only on the offset
//! `δ = d_b − d_a`: shifting both delays by the same amount shifts the global time axis and
//! nothing else. Before `min(d_a, d_b)` both hold their start poses and after
//! `max(d_a + T_a, d_b + T_b)` both hold their end poses, so only the samples in between
//! (where at least one moves) plus those two constant poses need checking. Moreover every
//! `δ ≥ T_a` visits the same (sample of `a`, sample of `b`) cells: `a` runs its whole motion
//! while `b` waits at its start, then `b` runs while `a` rests at its end. Likewise every
//! `δ ≤ −T_b`. So each pair has at most `T_a + T_b + 1` distinct answers, and each is computed
//! once, over cells of the pair's collision map (O'Donnell and Lozano-Pérez, "Deadlock-free and
//! collision-free coordination of two robot manipulators", ICRA 1989) that are filled lazily.
//! The same argument bounds each robot's scan: once its delay reaches `d_s + T_s` for every
//! scheduled robot `s`, larger delays cannot change any answer, so the scan stops there.

use std::collections::HashMap;

use crate::collision::{PairDistance, Tracks};
use crate::scenario::Scenario;

/// Up to this many robots, [`best_order`] tries every priority order (5! = 120).
pub const MAX_EXHAUSTIVE_ROBOTS: usize = 5;

/// Larger pair maps are not cached cell by cell (it would take more than 16 MB per pair).
const MAX_CACHED_CELLS: usize = 1 << 24;

/// One priority order's prioritized schedule.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OrderResult {
    /// The priority order, 0-based robot indices, highest priority first.
    pub order: Vec<usize>,
    /// Each robot's delay, indexed by robot; `None` for a robot that could not be scheduled
    /// (the blocked one, and every robot after it in the order).
    pub delays: Vec<Option<usize>>,
    /// The end of the last motion, `max_r(d_r + T_r)`, when every robot was scheduled.
    pub makespan: Option<usize>,
    /// Why the order is infeasible, in words naming the robot that cannot clear another.
    pub blocked: Option<String>,
}

impl OrderResult {
    /// Whether every robot got a delay.
    #[must_use]
    pub fn feasible(&self) -> bool {
        self.blocked.is_none() && self.makespan.is_some()
    }

    /// Every robot's delay, when the order is feasible.
    #[must_use]
    pub fn full_delays(&self) -> Option<Vec<usize>> {
        if !self.feasible() {
            return None;
        }
        self.delays.iter().copied().collect()
    }

    /// The sum of all delays, when the order is feasible (the first tie-break).
    #[must_use]
    pub fn delay_sum(&self) -> Option<usize> {
        self.full_delays().map(|d| d.iter().sum())
    }

    /// One line for the user: the order by name, the delays and the makespan, or why not.
    #[must_use]
    pub fn describe(&self, scenario: &Scenario) -> String {
        let order = self
            .order
            .iter()
            .map(|&r| robot_name(scenario, r))
            .collect::<Vec<_>>()
            .join(" > ");
        let delays = self
            .order
            .iter()
            .map(|&r| {
                let d = self
                    .delays
                    .get(r)
                    .copied()
                    .flatten()
                    .map_or_else(|| "-".to_string(), |d| d.to_string());
                format!("{} {d}", robot_name(scenario, r))
            })
            .collect::<Vec<_>>()
            .join(", ");
        match (&self.blocked, self.makespan) {
            (None, Some(m)) => format!("{order}: delays {delays}; makespan {m}"),
            (Some(why), _) => format!("{order}: infeasible: {why}"),
            (None, None) => format!("{order}: infeasible"),
        }
    }
}

/// Every priority order tried, and the best one.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Schedule {
    /// The best feasible order: smallest makespan, then smallest sum of delays, then the
    /// lexicographically smallest order. `None` when no order tried is feasible.
    pub best: Option<OrderResult>,
    /// Every order tried, in lexicographic order of `order`.
    pub orders: Vec<OrderResult>,
    /// Whether every order was tried (up to [`MAX_EXHAUSTIVE_ROBOTS`] robots).
    pub exhaustive: bool,
    /// What the user should know about how the orders were chosen, if anything.
    pub note: Option<String>,
}

/// Schedules the robots in `order`, each at its smallest delay clear of those before it.
///
/// `order` must list every robot of `tracks` exactly once; otherwise the result is infeasible
/// and `blocked` says why. `tracks` must belong to `scenario`.
#[must_use]
pub fn schedule_in_order(scenario: &Scenario, tracks: &Tracks, order: &[usize]) -> OrderResult {
    let mut cache = PairCache::new(tracks);
    schedule_with(scenario, &mut cache, order)
}

/// Tries every priority order (up to [`MAX_EXHAUSTIVE_ROBOTS`] robots; beyond that only the
/// index order) and picks the best.
#[must_use]
pub fn best_order(scenario: &Scenario, tracks: &Tracks) -> Schedule {
    let n = tracks.robots();
    let mut cache = PairCache::new(tracks);
    let exhaustive = n <= MAX_EXHAUSTIVE_ROBOTS;
    let mut notes = Vec::new();
    let orders: Vec<OrderResult> = if exhaustive {
        permutations(n)
            .iter()
            .map(|order| schedule_with(scenario, &mut cache, order))
            .collect()
    } else {
        notes.push(format!(
            "{n} robots: only the index order was tried (every order is tried up to \
             {MAX_EXHAUSTIVE_ROBOTS} robots)"
        ));
        let order: Vec<usize> = (0..n).collect();
        vec![schedule_with(scenario, &mut cache, &order)]
    };
    let mut best: Option<(usize, usize, usize)> = None;
    for (i, candidate) in orders.iter().enumerate() {
        let (Some(makespan), Some(sum)) = (candidate.makespan, candidate.delay_sum()) else {
            continue;
        };
        // Orders arrive in lexicographic order, so a strict improvement keeps the earliest tie.
        if best.is_none_or(|(m, s, _)| (makespan, sum) < (m, s)) {
            best = Some((makespan, sum, i));
        }
    }
    if best.is_none() {
        notes.push(format!(
            "no priority order tried is feasible with delays up to {}",
            scenario.max_delay
        ));
    }
    Schedule {
        best: best.and_then(|(_, _, i)| orders.get(i).cloned()),
        orders,
        exhaustive,
        note: (!notes.is_empty()).then(|| notes.join("; ")),
    }
}

/// All permutations of `0..n` in lexicographic order.
fn permutations(n: usize) -> Vec<Vec<usize>> {
    let mut current: Vec<usize> = (0..n).collect();
    let mut out = vec![current.clone()];
    // Next lexicographic permutation (Knuth, TAOCP 4A, Algorithm 7.2.1.2 L).
    loop {
        let Some(i) = (1..current.len())
            .rev()
            .find(|&i| current[i - 1] < current[i])
        else {
            return out;
        };
        let pivot = i - 1;
        let Some(j) = (i..current.len())
            .rev()
            .find(|&j| current[j] > current[pivot])
        else {
            return out;
        };
        current.swap(pivot, j);
        current[i..].reverse();
        out.push(current.clone());
    }
}

/// The scheduler itself, sharing one cache across the orders of [`best_order`].
fn schedule_with(scenario: &Scenario, cache: &mut PairCache<'_>, order: &[usize]) -> OrderResult {
    let n = cache.tracks.robots();
    let mut delays: Vec<Option<usize>> = vec![None; n];
    let mut seen = vec![false; n];
    let mut is_permutation = order.len() == n;
    for &r in order {
        match seen.get_mut(r) {
            Some(slot) if !*slot => *slot = true,
            _ => is_permutation = false,
        }
    }
    if !is_permutation {
        return OrderResult {
            order: order.to_vec(),
            delays,
            makespan: None,
            blocked: Some(format!(
                "the order {order:?} does not list each of the {n} robots (0-based) exactly once"
            )),
        };
    }
    let max_delay = scenario.max_delay;
    let mut scheduled: Vec<(usize, usize)> = Vec::with_capacity(n);
    for &r in order {
        // Beyond every scheduled robot's end, larger delays change nothing (module docs).
        let scan_to = scheduled
            .iter()
            .map(|&(s, ds)| ds + cache.tracks.duration(s))
            .max()
            .unwrap_or(0)
            .min(max_delay);
        let found =
            (0..=scan_to).find(|&d| scheduled.iter().all(|&(s, ds)| !cache.collide(r, d, s, ds)));
        let Some(d) = found else {
            let blocked = explain_blocked(scenario, cache, r, scan_to, &scheduled);
            return OrderResult {
                order: order.to_vec(),
                delays,
                makespan: None,
                blocked: Some(blocked),
            };
        };
        if let Some(slot) = delays.get_mut(r) {
            *slot = Some(d);
        }
        scheduled.push((r, d));
    }
    let makespan = scheduled
        .iter()
        .map(|&(r, d)| d + cache.tracks.duration(r))
        .max()
        .unwrap_or(0);
    OrderResult {
        order: order.to_vec(),
        delays,
        makespan: Some(makespan),
        blocked: None,
    }
}

/// Says why robot `r` has no free delay, looking at `d_last`, which stands for every delay from
/// there up to `max_delay` (module docs).
fn explain_blocked(
    scenario: &Scenario,
    cache: &mut PairCache<'_>,
    r: usize,
    d_last: usize,
    scheduled: &[(usize, usize)],
) -> String {
    let tracks = cache.tracks;
    let name_r = robot_name(scenario, r);
    let max_delay = scenario.max_delay;
    let blockers: Vec<usize> = scheduled
        .iter()
        .filter(|&&(s, ds)| (0..=d_last).any(|d| cache.collide(r, d, s, ds)))
        .map(|&(s, _)| s)
        .collect();
    let names = blockers
        .iter()
        .map(|&s| robot_name(scenario, s))
        .collect::<Vec<_>>()
        .join(", ");
    let tail = format!(
        "no delay of {name_r} in 0..={max_delay} keeps it clear of the robots scheduled before it \
         (it collides with {names})"
    );
    let Some((s, ds, k)) = scheduled
        .iter()
        .find_map(|&(s, ds)| first_collision(tracks, r, d_last, s, ds).map(|k| (s, ds, k)))
    else {
        return tail;
    };
    let name_s = robot_name(scenario, s);
    let sr = tracks.local_sample(r, d_last, k);
    let ss = tracks.local_sample(s, ds, k);
    let pair = tracks
        .pairs_between(r, sr, s, ss)
        .filter(PairDistance::collided)
        .min_by(|p, q| p.clearance_mm().total_cmp(&q.clearance_mm()));
    let pair_text = pair.map_or_else(String::new, |p| format!(": {}", pair_words(scenario, &p)));
    let r_done = k >= d_last + tracks.duration(r);
    let s_done = k >= ds + tracks.duration(s);
    let r_waiting = k <= d_last;
    let reason = if r_done && s_done {
        format!("the end poses of {name_r} and {name_s} collide, so no delay can help")
    } else if s_done && r_waiting {
        format!("{name_r}'s start pose collides with {name_s}'s end pose")
    } else if s_done {
        format!("{name_s}'s end pose lies on {name_r}'s path (at {name_r}'s sample {sr})")
    } else if r_waiting {
        format!(
            "{name_r}'s start pose lies on {name_s}'s path (at {name_s}'s sample {ss}), so \
             waiting there collides"
        )
    } else {
        format!("even at delay {d_last} it collides with {name_s} at global sample {k}")
    };
    format!("{name_r} cannot clear {name_s}: {reason}{pair_text}; {tail}")
}

/// The first global sample where `a` at delay `da` and `b` at delay `db` collide, checking
/// only the samples where either moves and the final poses once.
fn first_collision(tracks: &Tracks, a: usize, da: usize, b: usize, db: usize) -> Option<usize> {
    let from = da.min(db);
    let to = (da + tracks.duration(a)).max(db + tracks.duration(b));
    (from..=to).find(|&k| {
        tracks.robots_collide(
            a,
            tracks.local_sample(a, da, k),
            b,
            tracks.local_sample(b, db, k),
        )
    })
}

/// A robot's name, or "robot N" (1-based) when the scenario has no such robot.
fn robot_name(scenario: &Scenario, r: usize) -> String {
    scenario
        .robots
        .get(r)
        .map_or_else(|| format!("robot {}", r + 1), |x| x.name.clone())
}

/// "robot 1 links 3-4 vs robot 2 links 5-6 (12.0 mm apart, threshold 292.9 mm)".
fn pair_words(scenario: &Scenario, p: &PairDistance) -> String {
    let vol = |id: crate::collision::VolumeId| {
        scenario
            .robots
            .get(id.robot)
            .and_then(|r| r.model.volumes.get(id.volume))
            .map_or_else(|| format!("volume {}", id.volume + 1), |v| v.name.clone())
    };
    format!(
        "{} {} vs {} {} ({:.1} mm apart, threshold {:.1} mm)",
        robot_name(scenario, p.a.robot),
        vol(p.a),
        robot_name(scenario, p.b.robot),
        vol(p.b),
        p.distance_mm,
        p.threshold_mm
    )
}

/// Pair answers by offset, and the pair maps' cells, filled on demand.
struct PairCache<'a> {
    tracks: &'a Tracks,
    /// Per unordered pair `(a, b)`, `a < b`.
    pairs: HashMap<(usize, usize), PairEntry>,
}

/// One unordered pair's caches. Cell and offset values: 0 unknown, 1 clear, 2 collides.
struct PairEntry {
    /// `cells[sa * (T_b + 1) + sb]`, or empty when the map would be too large to keep.
    cells: Vec<u8>,
    /// `by_offset[δ + T_b]` for the clamped offset `δ = d_b − d_a ∈ [−T_b, T_a]`.
    by_offset: Vec<u8>,
}

impl<'a> PairCache<'a> {
    fn new(tracks: &'a Tracks) -> Self {
        Self {
            tracks,
            pairs: HashMap::new(),
        }
    }

    /// Whether robot `r` at delay `d` and robot `s` at delay `ds` collide at any global sample.
    fn collide(&mut self, r: usize, d: usize, s: usize, ds: usize) -> bool {
        if r == s {
            return false;
        }
        let (a, da, b, db) = if r < s { (r, d, s, ds) } else { (s, ds, r, d) };
        let tracks = self.tracks;
        let (ta, tb) = (tracks.duration(a), tracks.duration(b));
        let entry = self.pairs.entry((a, b)).or_insert_with(|| {
            let cells = (ta + 1)
                .checked_mul(tb + 1)
                .filter(|&n| n <= MAX_CACHED_CELLS)
                .map_or_else(Vec::new, |n| vec![0; n]);
            PairEntry {
                cells,
                by_offset: vec![0; ta + tb + 1],
            }
        });
        // Offsets at or beyond ±T visit the same cells (module docs), so they share one answer.
        let offset = if db >= da {
            (db - da).min(ta) + tb
        } else {
            tb - (da - db).min(tb)
        };
        match entry.by_offset.get(offset).copied() {
            Some(1) => return false,
            Some(2) => return true,
            _ => {}
        }
        // Walk the representative delays of this offset class, with the earlier start at 0.
        let (wa, wb) = if offset >= tb {
            (0, offset - tb)
        } else {
            (tb - offset, 0)
        };
        let end = (wa + ta).max(wb + tb);
        let mut hit = false;
        for k in 0..=end {
            let sa = tracks.local_sample(a, wa, k);
            let sb = tracks.local_sample(b, wb, k);
            let cell = sa * (tb + 1) + sb;
            let collided = match entry.cells.get(cell).copied() {
                Some(1) => false,
                Some(2) => true,
                known => {
                    let c = tracks.robots_collide(a, sa, b, sb);
                    if known.is_some()
                        && let Some(slot) = entry.cells.get_mut(cell)
                    {
                        *slot = if c { 2 } else { 1 };
                    }
                    c
                }
            };
            if collided {
                hit = true;
                break;
            }
        }
        if let Some(slot) = entry.by_offset.get_mut(offset) {
            *slot = if hit { 2 } else { 1 };
        }
        hit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::parse_scenario;

    /// The cached, offset-class answer equals a plain walk over every global sample.
    #[test]
    fn pair_cache_matches_a_direct_walk_at_every_pair_of_delays() {
        let text = include_str!("../configs/three-arms.toml");
        let Ok(s) = parse_scenario(std::path::Path::new("three-arms.toml"), text) else {
            panic!("configs/three-arms.toml does not parse");
        };
        let tracks = Tracks::new(&s);
        let mut cache = PairCache::new(&tracks);
        let mut collided = 0;
        for r in 0..3 {
            for q in 0..3 {
                for d in (0..=110).step_by(3) {
                    for dq in (0..=110).step_by(5) {
                        let end = (d + tracks.duration(r)).max(dq + tracks.duration(q));
                        let direct = r != q
                            && (0..=end).any(|k| {
                                tracks.robots_collide(
                                    r,
                                    tracks.local_sample(r, d, k),
                                    q,
                                    tracks.local_sample(q, dq, k),
                                )
                            });
                        assert_eq!(cache.collide(r, d, q, dq), direct, "{r}@{d} vs {q}@{dq}");
                        collided += usize::from(direct);
                    }
                }
            }
        }
        // Both answers occur, so the comparison means something.
        assert!(collided > 100 && collided < 6 * 37 * 23 - 100, "{collided}");
    }

    #[test]
    fn permutations_are_lexicographic_and_complete() {
        let p = permutations(3);
        assert_eq!(
            p,
            vec![
                vec![0, 1, 2],
                vec![0, 2, 1],
                vec![1, 0, 2],
                vec![1, 2, 0],
                vec![2, 0, 1],
                vec![2, 1, 0]
            ]
        );
        assert_eq!(permutations(5).len(), 120);
        assert_eq!(permutations(0), vec![Vec::<usize>::new()]);
    }
}
