//! Delay against base distance (the paper's simulation 2, Fig. 4.3).
//!
//! The two bases move apart along the line between them, keeping their midpoint; at every
//! distance the plan is searched again.

use crate::collision::substeps::Substeps;
use crate::collision::{MapCache, Tracks};
use crate::input::scenario::Scenario;
use crate::plan::search::DelayFreedom;
use crate::plan::search::blind::blind_by;

/// One distance of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepRow {
    /// Distance between the two bases, mm.
    pub base_distance_mm: f64,
    /// Minimal free delay of the delayed robot, or None when no delay up to max_delay works.
    pub delay: Option<usize>,
}

/// Why a sweep cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The scenario does not have exactly two robots.
    #[error("a base-distance sweep needs exactly two robots; this scenario has {0}")]
    NotTwoRobots(usize),
    /// The two bases coincide, so there is no line between them.
    #[error("the two bases are at the same point, so there is no line to move them along")]
    SameBase,
    /// At this distance the analysis refuses the scenario ([`crate::plan::analysis::Refusal`]).
    #[error(
        "at {distance_mm} mm apart the motions move the arms so far between samples that the \
         exact check would have to decide more than {} sample pairs one by one",
        crate::input::limits::MAX_KERNEL_CELLS
    )]
    TooIrregular {
        /// The base distance, mm.
        distance_mm: f64,
    },
    /// Moving the bases that far apart would put one outside the cell's coordinates.
    #[error(
        "at {distance_mm} mm apart a base would leave the cell (coordinates within ±{} mm)",
        crate::input::limits::COORDINATE_MM.max
    )]
    OutsideCell {
        /// The base distance asked for, mm.
        distance_mm: f64,
    },
    /// from/to/step make no range.
    #[error("from {from} to {to} in steps of {step}: {problem}")]
    BadRange {
        /// The first value.
        from: f64,
        /// The last value.
        to: f64,
        /// The step.
        step: f64,
        /// What is wrong with them.
        problem: RangeProblem,
    },
}

/// What is wrong with a sweep's range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum RangeProblem {
    /// A value is NaN or infinite.
    #[error("values must be finite numbers")]
    NotFinite,
    /// The step is zero or negative.
    #[error("the step must be > 0")]
    StepNotPositive,
    /// The range is backwards or negative.
    #[error("need 0 <= from <= to")]
    Backwards,
    /// Too many points.
    #[error("more than {MAX_POINTS} points")]
    TooMany,
    /// Beyond the cell: two bases at opposite edges are at most this far apart.
    #[error("base distances are at most {MAX_BASE_DISTANCE_MM} mm")]
    TooFar,
}

/// Two bases at opposite edges of the largest cell are at most this far apart, mm.
pub const MAX_BASE_DISTANCE_MM: f64 = 2.0 * crate::input::limits::COORDINATE_MM.max;

/// The most points one range may have.
pub const MAX_POINTS: usize = 100_000;

/// The distances `from, from + step, …` up to `to` (inclusive, with a small tolerance).
///
/// # Errors
/// Non-finite values, a step ≤ 0, to < from, negative distances, or more than 100 000 points.
pub fn distances(from: f64, to: f64, step: f64) -> Result<Vec<f64>, SweepError> {
    let bad = |problem| SweepError::BadRange {
        from,
        to,
        step,
        problem,
    };
    if !(from.is_finite() && to.is_finite() && step.is_finite()) {
        return Err(bad(RangeProblem::NotFinite));
    }
    if step <= 0.0 {
        return Err(bad(RangeProblem::StepNotPositive));
    }
    if from < 0.0 || to < from {
        return Err(bad(RangeProblem::Backwards));
    }
    if to > MAX_BASE_DISTANCE_MM {
        return Err(bad(RangeProblem::TooFar));
    }
    let count = ((to - from) / step + 1e-9).floor();
    if count >= crate::input::motion::to_f64(MAX_POINTS) {
        return Err(bad(RangeProblem::TooMany));
    }
    // count is a small non-negative whole number here.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let n = count as usize;
    Ok((0..=n)
        .map(|i| from + step * crate::input::motion::to_f64(i))
        .collect())
}

/// The scenario with its two bases `distance_mm` apart, midpoint and direction kept.
///
/// # Errors
/// Not two robots, or both bases at one point.
pub fn with_base_distance(scenario: &Scenario, distance_mm: f64) -> Result<Scenario, SweepError> {
    let [a, b] = scenario.robots.as_slice() else {
        return Err(SweepError::NotTwoRobots(scenario.robots.len()));
    };
    let mid = (a.base_mm + b.base_mm) / 2.0;
    let along = b.base_mm - a.base_mm;
    let norm = along.norm();
    if norm <= f64::EPSILON {
        return Err(SweepError::SameBase);
    }
    let half = along / norm * (distance_mm / 2.0);
    let (first, second) = (mid - half, mid + half);
    if !first
        .iter()
        .chain(second.iter())
        .all(|&x| crate::input::limits::COORDINATE_MM.contains(x))
    {
        return Err(SweepError::OutsideCell { distance_mm });
    }
    let mut out = scenario.clone();
    out.robots[0].base_mm = first;
    out.robots[1].base_mm = second;
    Ok(out)
}

/// Re-plans the delay of `robot` (0-based) at every distance, the distances spread over the
/// cores (rows in input order).
///
/// Each distance builds its own tracks and collision map (and the tracks between samples when
/// the scenario asks for substeps); the blind search then asks the same freedom predicate as
/// every other search.
///
/// # Errors
/// As [`with_base_distance`] (the same error at every distance, so it does not matter which
/// one reports it).
pub fn sweep(
    scenario: &Scenario,
    robot: usize,
    distances: &[f64],
) -> Result<Vec<SweepRow>, SweepError> {
    use rayon::prelude::*;
    distances
        .par_iter()
        .map(|&d| {
            let moved = with_base_distance(scenario, d)?;
            let delay =
                delay_at(&moved, robot).ok_or(SweepError::TooIrregular { distance_mm: d })?;
            Ok(SweepRow {
                base_distance_mm: d,
                delay,
            })
        })
        .collect()
}

/// The minimal free delay of `robot` in `scenario`, by the blind search (`Some(None)` when no
/// delay works); `None` when the analysis would refuse the scenario (its maps ran out of
/// their budget).
#[must_use]
pub fn delay_at(scenario: &Scenario, robot: usize) -> Option<Option<usize>> {
    let tracks = Tracks::new(scenario);
    let substeps = Substeps::new(scenario, scenario.substeps);
    let (maps, fine_maps) = (MapCache::new(), MapCache::new());
    let freedom = DelayFreedom::new(
        &tracks,
        &maps,
        substeps.as_ref().map(|s| (s, &fine_maps)),
        robot,
    );
    let delay = blind_by(scenario.max_delay, |d| freedom.is_free(d)).delay;
    (!maps.exceeded() && !fine_maps.exceeded()).then_some(delay)
}

/// The smallest swept distance from which every row is collision-free without delay.
#[must_use]
pub fn collision_free_from_mm(rows: &[SweepRow]) -> Option<f64> {
    let mut from = None;
    for row in rows {
        if row.delay == Some(0) {
            from = from.or(Some(row.base_distance_mm));
        } else {
            from = None;
        }
    }
    from
}
