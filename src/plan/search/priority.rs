//! Prioritized start delays for three or more robots.
//!
//! Robots are scheduled one after another in a priority order. The first starts at once; each
//! next robot takes the smallest delay in `0..=max_delay` that keeps it clear of every robot
//! already scheduled, at their delays. Robots not yet scheduled are ignored. This is the
//! classical prioritized planning of Erdmann and Lozano-Pérez, "On multiple moving objects"
//! (Algorithmica 2, 1987), restricted, as in Lee and Lee, to start delays along fixed paths.
//! [`best_order`] tries every order for up to [`MAX_EXHAUSTIVE_ROBOTS`] robots and keeps the one
//! with the smallest makespan.
//!
//! Time follows the paper's conventions (Lee & Lee, §3.2 and §3.3): a robot delayed by `d`
//! holds its start pose for `d` samples, a finished robot holds its end pose, and a pair
//! collides at a global sample when any of its volume pairs is strictly closer than
//! `r_a + r_b + margin`.
//!
//! # Why every pairwise check is O(1)
//! Whether robots `a` and `b` collide at delays `(d_a, d_b)` depends only on the offset
//! `δ = d_b − d_a`: shifting both delays by the same amount only adds samples at the start
//! where both hold their start poses, a cell every path visits anyway. So the pair collides
//! exactly when delaying the later robot by `|δ|` against the other at 0 collides, which the
//! pair's collision map answers in O(1) from its per-offset summaries ([`PairFreedom`]). Every
//! `δ ≥ T_a` visits the same cells (`a` runs its whole motion while `b` waits, then `b` runs
//! while `a` rests), so once a robot's delay reaches `d_s + T_s` for every scheduled robot `s`,
//! larger delays cannot change any answer and the scan stops there.

use crate::collision::delays::Delays;
use crate::collision::{MapCache, PairDistance, Tracks};
use crate::input::scenario::Scenario;
use crate::plan::search::PairFreedom;

/// Up to this many robots, [`best_order`] tries every priority order (5! = 120).
pub const MAX_EXHAUSTIVE_ROBOTS: usize = 5;

/// One priority order's prioritized schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderResult {
    /// The priority order, 0-based robot indices, highest priority first.
    pub order: Vec<usize>,
    /// Each robot's delay, indexed by robot; `None` for a robot that could not be scheduled
    /// (the blocked one, and every robot after it in the order).
    pub delays: Vec<Option<usize>>,
    /// The end of the last motion, `max_r(d_r + T_r)`, when every robot was scheduled.
    pub makespan: Option<usize>,
    /// Why the order is infeasible.
    pub blocked: Option<Blocked>,
}

/// Why a priority order cannot be scheduled.
#[derive(Debug, Clone, PartialEq)]
pub enum Blocked {
    /// The order does not list each of the robots exactly once.
    NotAPermutation {
        /// The order given (0-based).
        order: Vec<usize>,
        /// How many robots there are.
        robots: usize,
    },
    /// No delay of `robot` in `0..=max_delay` keeps it clear of the robots scheduled before it.
    NoDelay {
        /// The robot that cannot be scheduled (0-based).
        robot: usize,
        /// The scheduled robots it collides with at some delay, in priority order.
        by: Vec<usize>,
        /// The first collision at the last delay that stands for all larger ones, when found.
        at: Option<BlockedAt>,
        /// The largest delay allowed.
        max_delay: usize,
    },
}

/// Where a blocked robot meets a scheduled one, at the delay that stands for every larger one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockedAt {
    /// The scheduled robot it cannot clear (0-based).
    pub other: usize,
    /// The blocked robot's delay there.
    pub delay: usize,
    /// The global sample of the first collision.
    pub sample: usize,
    /// The blocked robot's own sample there.
    pub own_sample: usize,
    /// The other robot's own sample there.
    pub other_sample: usize,
    /// The worst colliding volume pair there, lower robot first.
    pub pair: Option<PairDistance>,
    /// What the two robots are doing there.
    pub cause: BlockCause,
}

/// What two robots that cannot clear each other are doing where they meet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlockCause {
    /// Both have finished: their end poses collide, so no delay can help.
    EndPosesCollide,
    /// The blocked robot still waits at its start and the other has finished.
    StartMeetsEnd,
    /// The other robot's end pose lies on the blocked robot's path.
    EndPoseOnPath,
    /// The blocked robot's start pose lies on the other's path, so waiting there collides.
    StartPoseOnPath,
    /// Both move.
    BothMoving,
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

    /// The same as [`Self::full_delays`], as [`Delays`].
    #[must_use]
    pub fn schedule_delays(&self) -> Option<Delays> {
        self.full_delays().map(Delays::from)
    }

    /// The sum of all delays, when the order is feasible (the first tie-break).
    #[must_use]
    pub fn delay_sum(&self) -> Option<usize> {
        self.full_delays().map(|d| d.iter().sum())
    }
}

/// Something the user should know about how the orders were chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScheduleNote {
    /// More robots than [`MAX_EXHAUSTIVE_ROBOTS`]: only the index order was tried.
    OnlyIndexOrder {
        /// How many robots.
        robots: usize,
    },
    /// No order tried is feasible.
    NoneFeasible {
        /// The largest delay allowed.
        max_delay: usize,
    },
}

/// Every priority order tried, and the best one.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// The best feasible order: smallest makespan, then smallest sum of delays, then the
    /// lexicographically smallest order. `None` when no order tried is feasible.
    pub best: Option<OrderResult>,
    /// Every order tried, in lexicographic order of `order`.
    pub orders: Vec<OrderResult>,
    /// Whether every order was tried (up to [`MAX_EXHAUSTIVE_ROBOTS`] robots).
    pub exhaustive: bool,
    /// What the user should know about how the orders were chosen.
    pub notes: Vec<ScheduleNote>,
}

/// Schedules the robots in `order`, each at its smallest delay clear of those before it.
///
/// `order` must list every robot of `tracks` exactly once; otherwise the result is infeasible
/// and `blocked` says why. `tracks` must belong to `scenario`.
#[must_use]
pub fn schedule_in_order(scenario: &Scenario, tracks: &Tracks, order: &[usize]) -> OrderResult {
    schedule_with(
        &PairFreedom::new(tracks, &MapCache::new(), None),
        scenario.max_delay,
        order,
    )
}

/// Tries every priority order (up to [`MAX_EXHAUSTIVE_ROBOTS`] robots; beyond that only the
/// index order) and picks the best.
#[must_use]
pub fn best_order(scenario: &Scenario, tracks: &Tracks) -> Schedule {
    best_order_with(
        &PairFreedom::new(tracks, &MapCache::new(), None),
        scenario.max_delay,
    )
}

/// [`best_order`] over any pair freedom (with substeps, for one).
#[must_use]
pub fn best_order_with(freedom: &PairFreedom<'_>, max_delay: usize) -> Schedule {
    let n = freedom.tracks().robots();
    let exhaustive = n <= MAX_EXHAUSTIVE_ROBOTS;
    let mut notes = Vec::new();
    let orders: Vec<OrderResult> = if exhaustive {
        permutations(n)
            .iter()
            .map(|order| schedule_with(freedom, max_delay, order))
            .collect()
    } else {
        notes.push(ScheduleNote::OnlyIndexOrder { robots: n });
        let order: Vec<usize> = (0..n).collect();
        vec![schedule_with(freedom, max_delay, &order)]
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
        notes.push(ScheduleNote::NoneFeasible { max_delay });
    }
    Schedule {
        best: best.and_then(|(_, _, i)| orders.get(i).cloned()),
        orders,
        exhaustive,
        notes,
    }
}

/// All permutations of `0..n` in lexicographic order.
pub(crate) fn permutations(n: usize) -> Vec<Vec<usize>> {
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

/// The scheduler itself.
#[must_use]
pub fn schedule_with(freedom: &PairFreedom<'_>, max_delay: usize, order: &[usize]) -> OrderResult {
    let tracks = freedom.tracks();
    let n = tracks.robots();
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
            blocked: Some(Blocked::NotAPermutation {
                order: order.to_vec(),
                robots: n,
            }),
        };
    }
    let mut scheduled: Vec<(usize, usize)> = Vec::with_capacity(n);
    for &r in order {
        // Beyond every scheduled robot's end, larger delays change nothing (module docs).
        let scan_to = scheduled
            .iter()
            .map(|&(s, ds)| ds.saturating_add(tracks.duration(s)))
            .max()
            .unwrap_or(0)
            .min(max_delay);
        let found = (0..=scan_to).find(|&d| {
            scheduled
                .iter()
                .all(|&(s, ds)| freedom.pair_free(r, d, s, ds))
        });
        let Some(d) = found else {
            return OrderResult {
                order: order.to_vec(),
                delays,
                makespan: None,
                blocked: Some(explain_blocked(freedom, r, scan_to, max_delay, &scheduled)),
            };
        };
        if let Some(slot) = delays.get_mut(r) {
            *slot = Some(d);
        }
        scheduled.push((r, d));
    }
    let makespan = scheduled
        .iter()
        .map(|&(r, d)| d.saturating_add(tracks.duration(r)))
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
    freedom: &PairFreedom<'_>,
    r: usize,
    d_last: usize,
    max_delay: usize,
    scheduled: &[(usize, usize)],
) -> Blocked {
    let tracks = freedom.tracks();
    let by: Vec<usize> = scheduled
        .iter()
        .filter(|&&(s, ds)| (0..=d_last).any(|d| !freedom.pair_free(r, d, s, ds)))
        .map(|&(s, _)| s)
        .collect();
    let at = scheduled.iter().find_map(|&(s, ds)| {
        let k = freedom.first_collision(r, d_last, s, ds)?;
        let own_sample = tracks.local_sample(r, d_last, k);
        let other_sample = tracks.local_sample(s, ds, k);
        let pair = tracks
            .pairs_between(r, own_sample, s, other_sample)
            .filter(PairDistance::collided)
            .min_by(|p, q| p.clearance_mm().total_cmp(&q.clearance_mm()));
        let r_done = k >= d_last.saturating_add(tracks.duration(r));
        let s_done = k >= ds.saturating_add(tracks.duration(s));
        let r_waiting = k <= d_last;
        let cause = if r_done && s_done {
            BlockCause::EndPosesCollide
        } else if s_done && r_waiting {
            BlockCause::StartMeetsEnd
        } else if s_done {
            BlockCause::EndPoseOnPath
        } else if r_waiting {
            BlockCause::StartPoseOnPath
        } else {
            BlockCause::BothMoving
        };
        Some(BlockedAt {
            other: s,
            delay: d_last,
            sample: k,
            own_sample,
            other_sample,
            pair,
            cause,
        })
    });
    Blocked::NoDelay {
        robot: r,
        by,
        at,
        max_delay,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
