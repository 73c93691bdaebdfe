//! The analysis of one scenario: everything its check produces, made in one place.
//!
//! [`Analysis::new`] runs forward kinematics once ([`Tracks`], and the finer [`Substeps`]
//! tracks when the scenario asks for instants between samples), resolves which robot waits,
//! runs the paper's blind and heuristic searches and the exact one through one freedom
//! predicate ([`DelayFreedom`]), compares with delaying each other robot instead, explains a
//! plan no delay repairs, schedules three or more robots by priority, and certifies the plans
//! between samples. The terminal app and every command read the same `Analysis`, so they can
//! never disagree; the rerun keys only choose which stored result to show and apply.

use std::sync::Arc;

use crate::collision::delays::Delays;
use crate::collision::path::PairPath;
use crate::collision::substeps::Substeps;
use crate::collision::{CollisionMap, MapCache, MapError, PairDistance, Tracks};
use crate::input::scenario::{DelayedRobot, RangeWarning, Scenario};
use crate::plan::certify::{Certification, Certifier};
use crate::plan::search::heuristic::{HeuristicWarning, heuristic_by, judge};
use crate::plan::search::holds::{HoldsPlan, plan_holds};
use crate::plan::search::priority::{Schedule, best_order_with};
use crate::plan::search::priority_holds::{self, HoldsSchedule};
use crate::plan::search::waiting_robot::best_waiting_robot;
use crate::plan::search::{
    BlindResult, DelayFreedom, DelayProblem, ExactResult, HeuristicResult, NoDelayReason,
    PairFreedom, SearchKind, blind::blind_by, exact::from_intervals, explain::first_collision,
    explain_no_delay,
};

/// Which robot waits, and who chose it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Waiting {
    /// The delayed robot, 0-based.
    pub robot: usize,
    /// Who chose it.
    pub chosen_by: ChosenBy,
}

/// Who chose the waiting robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ChosenBy {
    /// The scenario (or a flag) names it.
    Scenario,
    /// The scenario leaves it open; the robot with the shorter wait was chosen (ties: the
    /// later robot, as the paper delays robot 2).
    Planner,
}

/// The plan as programmed (no delay).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AsProgrammed {
    /// No collision at any sample (nor, with substeps, at any instant checked between them).
    pub collision_free: bool,
    /// The smallest clearance over every pair and global sample, and where; `None` without
    /// volume pairs.
    pub worst: Option<(usize, PairDistance)>,
}

impl AsProgrammed {
    /// The smallest clearance at delay 0, mm (+∞ without volume pairs).
    #[must_use]
    pub fn min_clearance_mm(&self) -> f64 {
        self.worst.map_or(f64::INFINITY, |(_, p)| p.clearance_mm())
    }
}

/// The result of delaying a robot other than the waiting one.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AlternativeDelay {
    /// 0-based robot index.
    pub delayed_robot: usize,
    /// Its minimal free delay (exact), or None.
    pub delay: Option<usize>,
}

/// Certifications between samples of the plans the analysis proposes.
#[derive(Debug, Clone, PartialEq)]
pub struct Certifications {
    /// The plan as programmed.
    pub as_programmed: Certification,
    /// With the exact minimal delay applied, when there is one.
    pub at_delay: Option<Certification>,
    /// With the heuristic's delay applied, when it differs from the exact one.
    pub at_heuristic_delay: Option<Certification>,
    /// With the prioritized schedule applied, for three or more robots.
    pub with_schedule: Option<Certification>,
}

/// Why an analysis refuses its scenario: its answers are not to be read (they call nothing
/// free), and every command exits 2 with the reason.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refusal {
    /// The motions change so much between samples that the collision maps' bounds decide
    /// almost nothing, and deciding the cells one by one would exceed the budget.
    TooIrregular {
        /// The budget of cells decided one by one.
        budget: u64,
    },
}

/// Everything one scenario's check produces.
#[derive(Debug, Clone)]
pub struct Analysis {
    scenario: Arc<Scenario>,
    tracks: Tracks,
    /// The collision maps of `tracks`, built on first use.
    maps: Arc<MapCache>,
    substeps: Option<Substeps>,
    /// The collision maps of the substeps' fine tracks.
    fine_maps: Arc<MapCache>,
    /// Which robot waits.
    pub waiting: Waiting,
    /// The plan as programmed.
    pub as_programmed: AsProgrammed,
    /// The paper's blind search.
    pub blind: BlindResult,
    /// The paper's heuristic (halving) search.
    pub heuristic: HeuristicResult,
    /// Every free delay.
    pub exact: ExactResult,
    /// Why the heuristic is not to be trusted, when it is not.
    pub heuristic_warning: Option<HeuristicWarning>,
    /// Why no delay works, when none does.
    pub no_delay_reason: Option<NoDelayReason>,
    /// Delaying each other robot instead (exact), in index order.
    pub other_robots: Vec<AlternativeDelay>,
    /// The prioritized schedule over every order, for three or more robots.
    pub schedule: Option<Schedule>,
    /// Holds at via points (two robots): the best plan, beside the best start delay and the
    /// idealized bound.
    pub holds: Option<HoldsPlan>,
    /// The prioritized schedule with holds at via points, for three or more robots.
    pub holds_schedule: Option<HoldsSchedule>,
    /// Safety between samples of each proposed plan.
    pub certification: Certifications,
    /// The smallest free delay that is also certified clear between samples.
    pub certified_delay: Option<usize>,
    /// Joint values outside their ranges.
    pub range_warnings: Vec<RangeWarning>,
    /// Why the scenario is refused, when it is: then nothing above is an answer.
    pub refusal: Option<Refusal>,
    /// The last few clearance timelines asked for, by their delays.
    timelines: Timelines,
}

/// A few clearance timelines, kept: drawing asks for the same one every frame.
#[derive(Debug, Default)]
struct Timelines(std::sync::Mutex<Vec<(Delays, Arc<Vec<f64>>)>>);

impl Clone for Timelines {
    fn clone(&self) -> Self {
        Self::default()
    }
}

/// Watches an analysis at work: how far it is, and whether to stop.
pub trait Observer {
    /// The fraction done, 0 to 1.
    fn progress(&self, fraction: f64);
    /// Whether the analysis should stop (its result is no longer wanted).
    fn cancelled(&self) -> bool;
}

/// What a new analysis can take over from a previous one of the same robots: the tracks (at
/// the new margin) and their maps, and the substeps' fine tracks when their count is the same.
/// Nothing here depends on the margin but the maps' keys, so a margin change re-runs no
/// forward kinematics and a margin seen before finds its maps.
#[derive(Debug, Clone)]
pub struct Reuse {
    tracks: Tracks,
    maps: Arc<MapCache>,
    substeps: Option<(Substeps, Arc<MapCache>)>,
}

impl Reuse {
    /// Fresh tracks of `scenario`'s robots, to be analysed with an empty cache.
    #[must_use]
    pub fn tracks(tracks: Tracks) -> Self {
        Self {
            tracks,
            maps: Arc::new(MapCache::new()),
            substeps: None,
        }
    }
}

impl Analysis {
    /// Analyses `scenario` as given.
    #[must_use]
    pub fn new(scenario: &Scenario) -> Self {
        Self::with_tracks(scenario, Tracks::new(scenario))
    }

    /// Analyses `scenario` with its precomputed tracks (they must belong to it).
    #[must_use]
    pub fn with_tracks(scenario: &Scenario, tracks: Tracks) -> Self {
        Self::reusing(scenario, Some(Reuse::tracks(tracks)))
    }

    /// Analyses `scenario`, taking over what `reuse` holds.
    #[must_use]
    pub fn reusing(scenario: &Scenario, reuse: Option<Reuse>) -> Self {
        let mut never = |_: f64| Ok::<(), std::convert::Infallible>(());
        match Self::compute(scenario, reuse, &mut never) {
            Ok(a) => a,
            Err(never) => match never {},
        }
    }

    /// What an analysis of `scenario` can take over from `previous`: everything geometric,
    /// when the robots (models, bases, motions) are the same.
    #[must_use]
    pub fn reusable(previous: &Self, scenario: &Scenario) -> Option<Reuse> {
        if previous.scenario().robots != scenario.robots
            || previous.scenario().ignore_pairs != scenario.ignore_pairs
        {
            return None;
        }
        let substeps = previous
            .substeps
            .as_ref()
            .filter(|_| previous.scenario().substeps == scenario.substeps)
            .map(|s| {
                (
                    Substeps {
                        tracks: s.tracks.with_margin(scenario.margin_mm),
                        parts: s.parts,
                    },
                    Arc::clone(&previous.fine_maps),
                )
            });
        Some(Reuse {
            tracks: previous.tracks.with_margin(scenario.margin_mm),
            maps: Arc::clone(&previous.maps),
            substeps,
        })
    }

    /// Analyses `scenario` (taking over what `reuse` holds), reporting progress to `observer`
    /// and stopping with `None` as soon as it asks to cancel.
    #[must_use]
    pub fn observed(
        scenario: &Scenario,
        reuse: Option<Reuse>,
        observer: &dyn Observer,
    ) -> Option<Self> {
        let mut check = |fraction: f64| {
            observer.progress(fraction);
            if observer.cancelled() {
                Err(())
            } else {
                Ok(())
            }
        };
        Self::compute(scenario, reuse, &mut check).ok()
    }

    /// The analysis itself; `check` is told the fraction done at each step and stops the work
    /// by returning an error.
    fn compute<E>(
        scenario: &Scenario,
        reuse: Option<Reuse>,
        check: &mut dyn FnMut(f64) -> Result<(), E>,
    ) -> Result<Self, E> {
        let scenario = Arc::new(scenario.clone());
        let (tracks, maps, reused_substeps) = match reuse {
            Some(r) => (r.tracks, r.maps, r.substeps),
            None => (Tracks::new(&scenario), Arc::new(MapCache::new()), None),
        };
        check(0.2)?;
        let (substeps, fine_maps) = match reused_substeps {
            Some((s, m)) => (Some(s), m),
            None => (
                Substeps::new(&scenario, scenario.substeps),
                Arc::new(MapCache::new()),
            ),
        };
        let fine = substeps.as_ref().map(|s| (s, fine_maps.as_ref()));
        check(0.3)?;
        let max_delay = scenario.max_delay;
        let n = tracks.robots();
        // Every robot's freedom and exact answer: the waiting robot's choice and the
        // comparison with the others come from the same predicate as the searches.
        let freedoms: Vec<DelayFreedom> = (0..n)
            .map(|r| DelayFreedom::new(&tracks, &maps, fine, r))
            .collect();
        let exacts: Vec<ExactResult> = freedoms
            .iter()
            .map(|f| from_intervals(f.free_delays(max_delay)))
            .collect();
        let waiting = match scenario.delayed_robot {
            DelayedRobot::Fixed(r) => Waiting {
                robot: r.min(n.saturating_sub(1)),
                chosen_by: ChosenBy::Scenario,
            },
            DelayedRobot::Auto => Waiting {
                robot: best_waiting_robot(&exacts.iter().map(|e| e.delay).collect::<Vec<_>>())
                    .unwrap_or(n.saturating_sub(1)),
                chosen_by: ChosenBy::Planner,
            },
        };
        check(0.5)?;
        let r = waiting.robot;
        let exact = exacts
            .get(r)
            .cloned()
            .unwrap_or_else(|| from_intervals(Vec::new()));
        let (blind, heuristic) = match freedoms.get(r) {
            Some(f) => (
                blind_by(max_delay, |d| f.is_free(d)),
                heuristic_by(scenario.samples, |d| f.is_free(d)),
            ),
            None => (
                blind_by(max_delay, |_| false),
                heuristic_by(scenario.samples, |_| false),
            ),
        };
        let heuristic_warning = judge(&heuristic, &exact, max_delay);
        let other_robots = (0..n)
            .filter(|&o| o != r)
            .map(|o| AlternativeDelay {
                delayed_robot: o,
                delay: exacts.get(o).and_then(|e| e.delay),
            })
            .collect();
        let no_delay_reason = if exact.delay.is_none() {
            explain(&tracks, substeps.as_ref(), r, max_delay)
        } else {
            None
        };
        let worst = worst_without_delay(&tracks);
        let as_programmed = AsProgrammed {
            // Delay 0 of any robot is the plan as programmed, substeps included.
            collision_free: freedoms.get(r).map_or_else(
                || worst.is_none_or(|(_, p)| !p.collided()),
                |f| f.is_free(0),
            ),
            worst,
        };
        let schedule =
            (n >= 3).then(|| best_order_with(&PairFreedom::new(&tracks, &maps, fine), max_delay));
        check(0.6)?;
        let holds = holds_of(&scenario, &tracks, &maps);
        let holds_schedule = schedule
            .as_ref()
            .map(|sch| holds_schedule_of(&scenario, &tracks, &maps, sch, fine.is_some()));
        check(0.7)?;
        let certifier = Certifier::new(&scenario, &tracks);
        let only = |d: usize| Delays::only(n, r, d);
        let at_heuristic_delay = heuristic
            .delay
            .filter(|&h| Some(h) != exact.delay)
            .map(|h| certifier.certify(&only(h)));
        let certification = Certifications {
            as_programmed: certifier.certify(&Delays::none(n)),
            at_delay: exact.delay.map(|d| certifier.certify(&only(d))),
            at_heuristic_delay,
            with_schedule: schedule
                .as_ref()
                .and_then(|s| s.best.as_ref())
                .and_then(|b| b.schedule_delays())
                .map(|d| certifier.certify(&d)),
        };
        check(0.85)?;
        let certified_delay = smallest_certified(&certifier, &tracks, &exact, n, r, check)?;
        let range_warnings = scenario.range_warnings();
        let refusal = (maps.exceeded() || fine_maps.exceeded()).then_some(Refusal::TooIrregular {
            budget: crate::input::limits::MAX_KERNEL_CELLS,
        });
        check(1.0)?;
        Ok(Self {
            scenario,
            tracks,
            maps,
            substeps,
            fine_maps,
            waiting,
            as_programmed,
            blind,
            heuristic,
            exact,
            heuristic_warning,
            no_delay_reason,
            other_robots,
            schedule,
            holds,
            holds_schedule,
            certification,
            certified_delay,
            range_warnings,
            refusal,
            timelines: Timelines::default(),
        })
    }

    /// The scenario analysed.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Every robot's volumes at every sample.
    #[must_use]
    pub fn tracks(&self) -> &Tracks {
        &self.tracks
    }

    /// The collision maps of the tracks (kept; built on first use).
    #[must_use]
    pub fn maps(&self) -> &MapCache {
        &self.maps
    }

    /// The collision map of robots `a` (rows) and `b` (columns, delayed), from the kept ones.
    ///
    /// # Errors
    /// A robot that does not exist, or `a == b`.
    pub fn map(&self, a: usize, b: usize) -> Result<CollisionMap, MapError> {
        self.maps.map(&self.tracks, a, b)
    }

    /// The tracks between samples, when the scenario asks for substeps.
    #[must_use]
    pub fn substeps(&self) -> Option<&Substeps> {
        self.substeps.as_ref()
    }

    /// The delayed robot, 0-based.
    #[must_use]
    pub fn delayed_robot(&self) -> usize {
        self.waiting.robot
    }

    /// The largest delay the searches tried.
    #[must_use]
    pub fn max_delay(&self) -> usize {
        self.scenario.max_delay
    }

    /// Whether the heuristic's delay equals the exact minimum.
    #[must_use]
    pub fn heuristic_reliable(&self) -> bool {
        self.heuristic_warning.is_none()
    }

    /// The delay search `kind` found, and how many checks it made (the exact search checks
    /// every delay in `0..=max_delay`).
    #[must_use]
    pub fn found(&self, kind: SearchKind) -> (Option<usize>, usize) {
        match kind {
            SearchKind::Blind => (self.blind.delay, self.blind.checks),
            SearchKind::Heuristic => (self.heuristic.delay, self.heuristic.checks),
            SearchKind::Exact => (self.exact.delay, self.max_delay().saturating_add(1)),
        }
    }

    /// The delays with the waiting robot delayed by `d` and the others at 0.
    #[must_use]
    pub fn delaying(&self, d: usize) -> Delays {
        Delays::only(self.tracks.robots(), self.waiting.robot, d)
    }

    /// The best prioritized schedule's delays, for three or more robots, when one works.
    #[must_use]
    pub fn schedule_delays(&self) -> Option<Delays> {
        self.schedule
            .as_ref()
            .and_then(|s| s.best.as_ref())
            .and_then(|b| b.schedule_delays())
    }

    /// The last global sample under `delays`: every robot has finished by then.
    #[must_use]
    pub fn horizon(&self, delays: &Delays) -> usize {
        self.tracks.horizon(delays.as_slice())
    }

    /// The smallest clearance over robot pairs at each global sample `0..=horizon` under
    /// `delays`, mm ([`crate::collision::timeline`]); computed once per delays and kept.
    #[must_use]
    pub fn timeline(&self, delays: &Delays) -> Arc<Vec<f64>> {
        const KEPT: usize = 4;
        let mut kept = self
            .timelines
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((_, t)) = kept.iter().find(|(d, _)| d == delays) {
            return Arc::clone(t);
        }
        let t = Arc::new(crate::collision::timeline::clearance_timeline(
            &self.tracks,
            delays.as_slice(),
        ));
        if kept.len() >= KEPT {
            kept.remove(0);
        }
        kept.push((delays.clone(), Arc::clone(&t)));
        t
    }

    /// The certification of `delays`: one of the stored ones when it is one of the plans the
    /// analysis proposed, else computed now (one pass over the plan).
    #[must_use]
    pub fn certification_of(&self, delays: &Delays) -> Certification {
        self.stored_certification(delays)
            .cloned()
            .unwrap_or_else(|| Certifier::new(&self.scenario, &self.tracks).certify(delays))
    }

    /// The stored certification of `delays`, if the analysis made one.
    #[must_use]
    pub fn stored_certification(&self, delays: &Delays) -> Option<&Certification> {
        let c = &self.certification;
        if delays.is_zero() {
            return Some(&c.as_programmed);
        }
        if let Some(sd) = self.schedule_delays()
            && sd == *delays
        {
            return c.with_schedule.as_ref();
        }
        let d = delays.of(self.waiting.robot);
        if *delays != self.delaying(d) {
            return None;
        }
        if Some(d) == self.exact.delay {
            c.at_delay.as_ref()
        } else if Some(d) == self.heuristic.delay {
            c.at_heuristic_delay.as_ref()
        } else {
            None
        }
    }

    /// Whether `delays` is collision-free at every sample (and between samples, with
    /// substeps), by the scalar reference.
    #[must_use]
    pub fn clear_with(&self, delays: &Delays) -> bool {
        !self.tracks.collides(delays.as_slice())
            && self.substeps.as_ref().is_none_or(|s| {
                let fine: Vec<usize> = delays
                    .as_slice()
                    .iter()
                    .map(|&d| d.saturating_mul(s.parts))
                    .collect();
                !s.tracks.collides(&fine)
            })
    }
}

/// Why no delay of `robot` up to `max_delay` works, at the samples or between them.
fn explain(
    tracks: &Tracks,
    substeps: Option<&Substeps>,
    robot: usize,
    max_delay: usize,
) -> Option<NoDelayReason> {
    let problem = DelayProblem {
        tracks,
        delayed_robot: robot,
    };
    if let Some(reason) = explain_no_delay(&problem, max_delay) {
        return Some(reason);
    }
    // Clear at every sample at max_delay, so the collision is between samples.
    let s = substeps?;
    let delays = Delays::only(tracks.robots(), robot, max_delay.saturating_mul(s.parts));
    let (k, pair) = first_collision(&s.tracks, delays.as_slice())?;
    Some(NoDelayReason::BetweenSamples {
        time: s.time_of(k),
        pair,
    })
}

/// The smallest free delay of `robot` that is certified clear between samples.
///
/// Delays at or beyond every other robot's duration visit the same cells (the other robots
/// are all still when the delayed one moves, and vice versa), so they share one verdict and
/// are certified once; below that each free delay is certified in turn, stopping at the
/// first interval that fails.
///
/// Stops with `check`'s error; `Ok(None)` when no free delay is certified.
fn smallest_certified<E>(
    certifier: &Certifier<'_>,
    tracks: &Tracks,
    exact: &ExactResult,
    n: usize,
    robot: usize,
    check: &mut dyn FnMut(f64) -> Result<(), E>,
) -> Result<Option<usize>, E> {
    let saturated = (0..n)
        .filter(|&o| o != robot)
        .map(|o| tracks.duration(o))
        .max()
        .unwrap_or(0);
    for &(from, to) in &exact.free_delays {
        for d in from..=to {
            check(0.85)?;
            let clear = certifier.certified_clear(&Delays::only(n, robot, d));
            if clear {
                return Ok(Some(d));
            }
            if d >= saturated {
                // Every larger delay shares this verdict.
                return Ok(None);
            }
        }
    }
    Ok(None)
}

/// The smallest clearance at delay 0 over every pair and global sample, and where: the first
/// of equal minima in the order (sample, robot pair, volume pair), as a scan of every sample
/// would find it. Each pair's minimum comes from a branch-and-bound over its path, which
/// measures only the chunks whose bounds could beat the best so far.
fn worst_without_delay(tracks: &Tracks) -> Option<(usize, PairDistance)> {
    let data = tracks;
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

/// The holds of a two-robot scenario (None for three or more robots, or when the map cannot
/// be built).
fn holds_of(scenario: &Scenario, tracks: &Tracks, maps: &MapCache) -> Option<HoldsPlan> {
    if scenario.robots.len() != 2 {
        return None;
    }
    let map = maps.map(tracks, 0, 1).ok()?;
    let (ma, mb) = (
        &scenario.robots.first()?.motion,
        &scenario.robots.get(1)?.motion,
    );
    Some(plan_holds(tracks, &map, (ma, mb), scenario.max_delay))
}

/// The schedule with holds of three or more robots: from the start-delay schedule when no
/// robot has via points and it was made at the samples (no substeps), else searched.
fn holds_schedule_of(
    scenario: &Scenario,
    tracks: &Tracks,
    maps: &MapCache,
    schedule: &Schedule,
    with_substeps: bool,
) -> HoldsSchedule {
    if !with_substeps && priority_holds::without_via_points(scenario) {
        return priority_holds::from_start_delays(scenario, tracks, schedule);
    }
    priority_holds::schedule_holds(scenario, tracks, maps, Some(schedule))
}
