//! `plan --json`: the whole analysis of one scenario as one document, and its JSON Schema.

use schemars::JsonSchema;
use serde::Serialize;

use crate::input::scenario::Scenario;
use crate::plan::analysis::{Analysis, ChosenBy};
use crate::plan::certify::Certification;
use crate::plan::search::NoDelayReason;
use crate::plan::search::heuristic::{FreeShape, HeuristicWarning};
use crate::plan::search::priority::{OrderResult, Schedule};
use crate::report::holds::{HoldsReport, holds_report};
use crate::report::json::{Measured, Mm, RobotRef, VolumeRef};
use crate::report::output::pretty;
use crate::report::text;
use crate::report::verdict::Verdict;

/// The version of the `plan --json` document; bumped when a key changes meaning or goes away.
pub const PLAN_SCHEMA: &str = "workcell.plan/1";

/// `plan --json`: the whole analysis of one scenario.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct PlanReport {
    /// `workcell.plan/1`.
    pub schema: &'static str,
    /// Scenario name.
    pub scenario: String,
    /// T, samples.
    pub samples: usize,
    /// The margin, mm.
    pub margin_mm: f64,
    /// The largest delay tried, samples.
    pub max_delay: usize,
    /// Instants checked between samples.
    pub substeps: usize,
    /// The robot whose start is delayed.
    pub delayed_robot: RobotRef,
    /// Who chose it.
    pub delayed_robot_chosen_by: ChosenBy,
    /// What the exit status says (see the README's exit codes).
    pub verdict: Verdict,
    /// No collision at any sample as programmed (with substeps: at no substep either).
    pub collision_free_at_zero_delay: bool,
    /// The smallest clearance over every pair and sample as programmed, mm.
    pub min_clearance_at_zero_delay_mm: Mm,
    /// Where it is.
    pub worst_at_zero_delay: Option<WorstReport>,
    /// The paper's blind search.
    pub blind: SearchReport,
    /// The paper's heuristic (halving) search.
    pub heuristic: HeuristicReport,
    /// Every free delay.
    pub exact: ExactReport,
    /// Whether the heuristic's delay equals the exact minimum.
    pub heuristic_reliable: bool,
    /// Why the heuristic is not to be trusted.
    pub heuristic_warning: Option<Explained>,
    /// Why no delay of the delayed robot works.
    pub no_delay_reason: Option<Explained>,
    /// Delaying each other robot instead.
    pub other_robots: Vec<OtherRobotReport>,
    /// Joint values outside their ranges.
    pub warnings: Vec<RangeWarningReport>,
    /// What reading the scenario noticed (a timed log resampled, log columns ignored).
    pub load_warnings: Vec<String>,
    /// Whether the plan at the exact minimal delay is certified clear between samples.
    pub certified_clear: bool,
    /// The smallest free delay certified clear between samples.
    pub certified_delay: Option<usize>,
    /// Safety between samples of each proposed plan.
    pub certification: CertificationsReport,
    /// The prioritized schedule, for three or more robots.
    pub schedule: Option<ScheduleReport>,
    /// Holds at via points, for two robots (null for three or more).
    pub holds: Option<HoldsReport>,
}

/// A typed reason with its words.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Explained {
    /// What kind of reason, for scripts.
    pub kind: &'static str,
    /// The reason in words.
    pub text: String,
}

/// Where the smallest clearance at delay 0 is.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct WorstReport {
    /// Global sample.
    pub k: usize,
    /// The first volume (lower robot index).
    pub a: VolumeRef,
    /// The second volume.
    pub b: VolumeRef,
    /// Its numbers.
    #[serde(flatten)]
    pub measured: Measured,
}

/// The blind search.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SearchReport {
    /// The minimal free delay it found, or null.
    pub delay: Option<usize>,
    /// Checks after the initial d = 0 check.
    pub checks: usize,
}

/// One check of the heuristic search.
#[derive(Debug, Clone, Copy, Serialize, JsonSchema)]
pub struct TraceEntry {
    /// The delay checked.
    pub delay: usize,
    /// Whether it was free (the same sense as `free_delays`).
    pub free: bool,
}

/// The heuristic search.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct HeuristicReport {
    /// Its delay, or null.
    pub delay: Option<usize>,
    /// Step-4 checks.
    pub checks: usize,
    /// Each step-4 check, in order.
    pub trace: Vec<TraceEntry>,
}

/// A closed interval of delays.
#[derive(Debug, Clone, Copy, Serialize, JsonSchema)]
pub struct Interval {
    /// First delay.
    pub from: usize,
    /// Last delay (included).
    pub to: usize,
}

/// The exact search.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ExactReport {
    /// The minimal free delay, or null.
    pub delay: Option<usize>,
    /// Every free delay in `0..=max_delay`, as closed ascending intervals.
    pub free_delays: Vec<Interval>,
}

/// Delaying another robot instead.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct OtherRobotReport {
    /// The robot.
    pub robot: RobotRef,
    /// Its minimal free delay, or null.
    pub delay: Option<usize>,
}

/// A joint value outside its range.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct RangeWarningReport {
    /// The robot.
    pub robot: RobotRef,
    /// 1-based joint number.
    pub joint: usize,
    /// The first local sample outside the range.
    pub sample: usize,
    /// The value there, degrees.
    pub value_deg: f64,
    /// The joint's range, degrees.
    pub range_deg: [f64; 2],
    /// More than a full turn beyond the range somewhere: the motion has run away.
    pub runaway: bool,
    /// The warning in words.
    pub text: String,
}

/// The certifications of the proposed plans.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct CertificationsReport {
    /// As programmed.
    pub at_zero_delay: CertificationReport,
    /// At the exact minimal delay.
    pub at_minimal_delay: Option<CertificationReport>,
    /// With the prioritized schedule.
    pub with_schedule: Option<CertificationReport>,
}

/// One robot's largest step between samples.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct StepReport {
    /// The robot.
    pub robot: RobotRef,
    /// The farthest any point of its volumes' cores can move in one sample, mm.
    pub max_step_mm: Mm,
}

/// Where a certification's bound is tightest.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct TightestReport {
    /// The interval's first global sample (the interval is `[k, k + 1]`).
    pub k: usize,
    /// The first volume.
    pub a: VolumeRef,
    /// The second volume.
    pub b: VolumeRef,
}

/// One certification between samples.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct CertificationReport {
    /// No collision at any instant.
    pub certified_clear: bool,
    /// No collision at any sample.
    pub clear_at_samples: bool,
    /// The smallest lower bound on any pair's clearance between samples, mm.
    pub worst_bound_mm: Mm,
    /// Where it is.
    pub tightest: Option<TightestReport>,
    /// The smallest clearance at any sample, mm.
    pub min_clearance_at_samples_mm: Mm,
    /// Per robot, the farthest a volume's core can move in one sample.
    pub steps: Vec<StepReport>,
    /// The verdict in words.
    pub text: String,
}

/// The prioritized schedule.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ScheduleReport {
    /// The best order, or null when none works.
    pub best: Option<OrderReport>,
    /// Whether every order was tried.
    pub exhaustive: bool,
    /// Notes on how the orders were chosen, in words.
    pub notes: Vec<String>,
    /// Every order tried, in lexicographic order.
    pub orders: Vec<OrderReport>,
}

/// One robot's delay in a schedule.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ScheduledDelay {
    /// The robot.
    pub robot: RobotRef,
    /// Its delay, or null when it could not be scheduled.
    pub delay: Option<usize>,
}

/// One priority order.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct OrderReport {
    /// The order, highest priority first.
    pub order: Vec<RobotRef>,
    /// Each robot's delay, in robot order.
    pub delays: Vec<ScheduledDelay>,
    /// The end of the last motion, or null when infeasible.
    pub makespan: Option<usize>,
    /// Why it is infeasible, or null.
    pub blocked: Option<String>,
    /// The order in words.
    pub text: String,
}

fn certification_report(s: &Scenario, c: &Certification) -> CertificationReport {
    CertificationReport {
        certified_clear: c.certified_clear,
        clear_at_samples: c.clear_at_samples,
        worst_bound_mm: Mm(c.worst_bound_mm),
        tightest: c.worst.map(|(k, a, b)| TightestReport {
            k,
            a: VolumeRef::of(s, a),
            b: VolumeRef::of(s, b),
        }),
        min_clearance_at_samples_mm: Mm(c.min_clearance_at_samples_mm),
        steps: c
            .max_step_mm
            .iter()
            .enumerate()
            .map(|(r, &x)| StepReport {
                robot: RobotRef::of(s, r),
                max_step_mm: Mm(x),
            })
            .collect(),
        text: text::certification(s, c),
    }
}

fn order_report(s: &Scenario, o: &OrderResult) -> OrderReport {
    OrderReport {
        order: o.order.iter().map(|&r| RobotRef::of(s, r)).collect(),
        delays: o
            .delays
            .iter()
            .enumerate()
            .map(|(r, &d)| ScheduledDelay {
                robot: RobotRef::of(s, r),
                delay: d,
            })
            .collect(),
        makespan: o.makespan,
        blocked: o.blocked.as_ref().map(|b| text::blocked(s, b)),
        text: text::order_result(s, o),
    }
}

fn schedule_report(s: &Scenario, sch: &Schedule) -> ScheduleReport {
    ScheduleReport {
        best: sch.best.as_ref().map(|b| order_report(s, b)),
        exhaustive: sch.exhaustive,
        notes: sch.notes.iter().map(text::schedule_note).collect(),
        orders: sch.orders.iter().map(|o| order_report(s, o)).collect(),
    }
}

fn no_delay_kind(r: &NoDelayReason) -> &'static str {
    match r {
        NoDelayReason::OthersCollide { .. } => "others_collide",
        NoDelayReason::EndPoseOnPath { .. } => "end_pose_on_path",
        NoDelayReason::StartPoseOnPath { .. } => "start_pose_on_path",
        NoDelayReason::BetweenSamples { .. } => "between_samples",
        NoDelayReason::Other { .. } => "other",
    }
}

fn heuristic_kind(w: &HeuristicWarning) -> &'static str {
    match w {
        HeuristicWarning::BeyondMaxDelay { .. } => "beyond_max_delay",
        HeuristicWarning::Disagrees { shape, .. } => match shape {
            FreeShape::NoneFree => "none_free",
            FreeShape::SteppedOverStart => "stepped_over_start",
            FreeShape::EndsEarly { .. } => "interval_ends_early",
            FreeShape::Separate { .. } => "separate_intervals",
        },
    }
}

/// The plan report of an analysis.
#[must_use]
pub fn plan_report(a: &Analysis, certified: bool) -> PlanReport {
    let s = a.scenario();
    let r = a.delayed_robot();
    let c = &a.certification;
    PlanReport {
        schema: PLAN_SCHEMA,
        scenario: s.name.clone(),
        samples: s.samples,
        margin_mm: s.margin_mm,
        max_delay: a.max_delay(),
        substeps: s.substeps,
        delayed_robot: RobotRef::of(s, r),
        delayed_robot_chosen_by: a.waiting.chosen_by,
        verdict: Verdict::of(a, certified),
        collision_free_at_zero_delay: a.as_programmed.collision_free,
        min_clearance_at_zero_delay_mm: Mm(a.as_programmed.min_clearance_mm()),
        worst_at_zero_delay: a.as_programmed.worst.map(|(k, p)| WorstReport {
            k,
            a: VolumeRef::of(s, p.a),
            b: VolumeRef::of(s, p.b),
            measured: Measured::of(&p),
        }),
        blind: SearchReport {
            delay: a.blind.delay,
            checks: a.blind.checks,
        },
        heuristic: HeuristicReport {
            delay: a.heuristic.delay,
            checks: a.heuristic.checks,
            trace: a
                .heuristic
                .trace
                .iter()
                .map(|&(delay, collided)| TraceEntry {
                    delay,
                    free: !collided,
                })
                .collect(),
        },
        exact: ExactReport {
            delay: a.exact.delay,
            free_delays: a
                .exact
                .free_delays
                .iter()
                .map(|&(from, to)| Interval { from, to })
                .collect(),
        },
        heuristic_reliable: a.heuristic_reliable(),
        heuristic_warning: a.heuristic_warning.as_ref().map(|w| Explained {
            kind: heuristic_kind(w),
            text: text::heuristic_warning(w),
        }),
        no_delay_reason: a.no_delay_reason.as_ref().map(|why| Explained {
            kind: no_delay_kind(why),
            text: text::no_delay_reason(s, why, r, a.max_delay()),
        }),
        other_robots: a
            .other_robots
            .iter()
            .map(|o| OtherRobotReport {
                robot: RobotRef::of(s, o.delayed_robot),
                delay: o.delay,
            })
            .collect(),
        warnings: a
            .range_warnings
            .iter()
            .map(|w| RangeWarningReport {
                robot: RobotRef::of(s, w.robot),
                joint: w.joint + 1,
                sample: w.sample,
                value_deg: w.value_deg,
                range_deg: w.range_deg,
                runaway: w.runaway(),
                text: text::range_warning(s, w),
            })
            .collect(),
        load_warnings: s.load_warnings.clone(),
        certified_clear: c.at_delay.as_ref().is_some_and(|c| c.certified_clear),
        certified_delay: a.certified_delay,
        certification: CertificationsReport {
            at_zero_delay: certification_report(s, &c.as_programmed),
            at_minimal_delay: c.at_delay.as_ref().map(|c| certification_report(s, c)),
            with_schedule: c.with_schedule.as_ref().map(|c| certification_report(s, c)),
        },
        schedule: a.schedule.as_ref().map(|sch| schedule_report(s, sch)),
        holds: holds_report(a),
    }
}

/// The JSON Schema of `plan --json`, as the types above derive it.
#[must_use]
pub fn plan_schema() -> String {
    let schema = schemars::schema_for!(PlanReport);
    pretty(&schema)
}
