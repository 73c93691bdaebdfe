//! Everything the searches say about one scenario: the [`Plan`].

use crate::collision::path::PairPath;
use crate::collision::{PairDistance, Tracks};
use crate::scenario::Scenario;
use crate::search::{
    BlindResult, DelayProblem, ExactResult, HeuristicResult, blind_search, exact_search,
    explain_no_delay, heuristic_search,
};
use crate::search::{blind::blind_by, exact::intervals, heuristic::heuristic_by};

/// The result of delaying a robot other than the chosen one.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AlternativeDelay {
    /// 0-based robot index.
    pub delayed_robot: usize,
    /// Its minimal free delay (exact), or None.
    pub delay: Option<usize>,
}

/// All search results for one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// 0-based index of the delayed robot.
    pub delayed_robot: usize,
    /// Largest delay tried.
    pub max_delay: usize,
    /// Whether the plan as programmed is already collision-free.
    pub collision_free_at_zero_delay: bool,
    /// Minimum over samples and pairs of distance − threshold at delay 0, mm.
    pub min_clearance_mm: f64,
    /// The global sample and pair of that minimum.
    pub worst_at_zero: Option<(usize, PairDistance)>,
    /// Blind search.
    pub blind: BlindResult,
    /// Heuristic search.
    pub heuristic: HeuristicResult,
    /// Exact search.
    pub exact: ExactResult,
    /// Delaying each other robot instead.
    pub other_robots: Vec<AlternativeDelay>,
    /// Why no delay works, when none does.
    pub no_delay_reason: Option<String>,
    /// Whether the heuristic's delay equals the exact minimum.
    pub heuristic_reliable: bool,
    /// Why the heuristic is not to be trusted, when it is not.
    pub heuristic_warning: Option<String>,
}

impl Plan {
    /// Plans the scenario as given (its delayed robot, margin and max delay).
    #[must_use]
    pub fn new(scenario: &Scenario) -> Self {
        let tracks = Tracks::new(scenario);
        Self::with_tracks(scenario, &tracks)
    }

    /// Plans with precomputed tracks (they must belong to `scenario`).
    #[must_use]
    pub fn with_tracks(scenario: &Scenario, tracks: &Tracks) -> Self {
        let delayed_robot = scenario.delayed_robot;
        let max_delay = scenario.max_delay;
        let problem = DelayProblem {
            tracks,
            delayed_robot,
        };
        let worst_at_zero = worst_without_delay(tracks);
        let min_clearance_mm = worst_at_zero.map_or(f64::INFINITY, |(_, p)| p.clearance_mm());
        let (blind, heuristic, exact) = if scenario.substeps == 0 {
            (
                blind_search(&problem, max_delay),
                heuristic_search(&problem, scenario.samples),
                exact_search(&problem, max_delay),
            )
        } else {
            // With substeps, a delay is free only if it is also clear at the n instants inside
            // every sampling period; those are checked only for delays free at the samples.
            let n = scenario.substeps;
            let free = |d: usize| {
                problem.is_free(d)
                    && crate::certify::check_substeps(scenario, &problem.delays(d), n).is_none()
            };
            let free_delays = intervals((0..=max_delay).map(free));
            (
                blind_by(max_delay, free),
                heuristic_by(scenario.samples, free),
                ExactResult {
                    delay: free_delays.first().map(|&(from, _)| from),
                    free_delays,
                },
            )
        };
        let other_robots = (0..tracks.robots())
            .filter(|&r| r != delayed_robot)
            .map(|r| AlternativeDelay {
                delayed_robot: r,
                delay: exact_search(
                    &DelayProblem {
                        tracks,
                        delayed_robot: r,
                    },
                    max_delay,
                )
                .delay,
            })
            .collect();
        let no_delay_reason = if exact.delay.is_none() {
            explain_no_delay(&problem, max_delay)
                .map(|r| r.describe(scenario, delayed_robot, max_delay))
        } else {
            None
        };
        let (heuristic_reliable, heuristic_warning) =
            judge_heuristic(&heuristic, &exact, max_delay);
        Self {
            delayed_robot,
            max_delay,
            collision_free_at_zero_delay: worst_at_zero.is_none_or(|(_, p)| !p.collided()),
            min_clearance_mm,
            worst_at_zero,
            blind,
            heuristic,
            exact,
            other_robots,
            no_delay_reason,
            heuristic_reliable,
            heuristic_warning,
        }
    }
}

/// The smallest clearance at delay 0 over every pair and global sample, and where: the first
/// of equal minima in the order (sample, robot pair, volume pair), as a scan of every sample
/// would find it. Each pair's minimum comes from a branch-and-bound over its path, which
/// measures only the chunks whose bounds could beat the best so far.
fn worst_without_delay(tracks: &Tracks) -> Option<(usize, PairDistance)> {
    let data = tracks.data();
    let n = tracks.robots();
    let mut worst: Option<(usize, PairDistance)> = None;
    for ra in 0..n {
        for rb in ra + 1..n {
            let Some((k, p)) = PairPath::new(data, ra, 0, rb, 0).minimum(data) else {
                continue;
            };
            let better = worst.is_none_or(|(wk, w)| {
                p.clearance_mm() < w.clearance_mm()
                    || (p.clearance_mm() == w.clearance_mm() && k < wk)
            });
            if better {
                worst = Some((k, p));
            }
        }
    }
    worst
}

/// Compares the heuristic with the exact answer and says why they differ.
fn judge_heuristic(
    h: &HeuristicResult,
    exact: &ExactResult,
    max_delay: usize,
) -> (bool, Option<String>) {
    if h.delay == exact.delay {
        return (true, None);
    }
    if let Some(h) = h.delay.filter(|&d| d > max_delay) {
        // The paper's steps have no max_delay, so the halving can land past it.
        let truth = exact.delay.map_or_else(
            || format!("no delay up to max_delay {max_delay} is free"),
            |d| format!("the minimum is {d}"),
        );
        return (
            false,
            Some(format!(
                "heuristic answered {h}, beyond max_delay {max_delay} where the exact search does not look; {truth}"
            )),
        );
    }
    let shape = match exact.free_delays.as_slice() {
        [] => format!("no delay up to max_delay {max_delay} is free"),
        [(_, to)] if *to == max_delay => {
            "the free delays form one interval, but integer halving stepped over its start"
                .to_string()
        }
        [(from, to)] => format!(
            "the free delays form one interval {from}..={to} that ends before max_delay, so halving can land beyond it"
        ),
        many => format!(
            "the free delays form {} separate intervals, which the halving search assumes away",
            many.len()
        ),
    };
    let found = h
        .delay
        .map_or_else(|| "no delay".to_string(), |d| format!("{d}"));
    let truth = exact.delay.map_or_else(
        || "no delay works".to_string(),
        |d| format!("the minimum is {d}"),
    );
    (
        false,
        Some(format!("heuristic answered {found} but {truth}: {shape}")),
    )
}
